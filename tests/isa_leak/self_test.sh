#!/usr/bin/env bash
# The leak checker must flag exactly the known leaks of fixture.cpp and pass
# its clean functions: a checker that sees nothing would pass any library.
#   self_test.sh <check_isa_leaks.sh> <libsdfmarch_isa_leak_fixture.so>
set -uo pipefail
fail() { echo "self-test: $*" >&2; exit 1; }
for mode in default strict; do
    if [ "$mode" = strict ]; then out=$(bash "$1" --strict "$2" 2>&1); else out=$(bash "$1" "$2" 2>&1); fi
    rc=$?
    echo "$out"
    [ "$rc" -eq 1 ] || fail "$mode: expected exit status 1 (leaks found), got $rc"
    expect() { grep -q -- "$1" <<<"$out" || fail "$mode: not reported: $1"; }
    expect "LEAK: avx512 instruction in a function allowed only base: plain_wide_sum"
    expect "LEAK: avx2 instruction in a function allowed only base: plain_fma"
    expect "LEAK: avx512 instruction in a function allowed only avx2: sdfmarch::isa_avx2::too_wide"
    if [ "$mode" = strict ]; then
        expect "LEAK: sse4 instruction in a function allowed only base: plain_round"
        want=4
    else
        expect "WARN: sse4 instruction in a function allowed only base: plain_round"
        want=3
    fi
    for ok in fine_wide fine_fma fine_round plain_scalar; do
        grep -q "^\(LEAK\|WARN\).*$ok" <<<"$out" && fail "$mode: false alarm on $ok"
    done
    [ "$(grep -c '^LEAK' <<<"$out")" -eq "$want" ] || fail "$mode: expected exactly $want leaks"
done
echo "self-test: the checker finds the planted leaks (3 failing + 1 sse4 warning, 4 with --strict) and nothing else"
