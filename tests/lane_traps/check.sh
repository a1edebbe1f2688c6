#!/usr/bin/env bash
# check.sh <c++ compiler> <include dir> <xsimd include dir>: compiles traps.cpp
# (syntax only) for ScalarLane and for an SSE2 batch; the control must compile
# for both, every trap must fail for both.
set -uo pipefail
CXX="$1" INC="$2" XSIMD="$3"
HERE="$(cd "$(dirname "$0")" && pwd)"
fails=0
for lane in scalar batch; do
    defs=()
    [ "$lane" = batch ] && defs+=(-DLANE_IS_BATCH)
    for trap in 0 1 2 3 4 5 6; do
        if "$CXX" -std=c++17 -fsyntax-only -I"$INC" -I"$XSIMD" "${defs[@]}" -DTRAP=$trap "$HERE/traps.cpp" 2>/tmp/lane_trap_$$.log; then
            got=compiles
        else
            got=rejected
        fi
        want=rejected
        [ $trap = 0 ] && want=compiles
        if [ $got = $want ]; then
            echo "ok   $lane trap $trap: $got"
        else
            echo "FAIL $lane trap $trap: $got, expected $want"
            cat /tmp/lane_trap_$$.log | head -20
            fails=$((fails + 1))
        fi
    done
done
rm -f /tmp/lane_trap_$$.log
exit $fails
