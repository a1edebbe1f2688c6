#!/usr/bin/env bash
# The leak checker must flag exactly the known leaks of fixture.cpp and pass
# its clean functions: a checker that sees nothing would pass any library.
#   self_test.sh <check_isa_leaks.sh> <libsdfmarch_isa_leak_fixture.so>
set -uo pipefail
out=$(bash "$1" "$2" 2>&1)
rc=$?
echo "$out"
fail() { echo "self-test: $*" >&2; exit 1; }
[ "$rc" -eq 1 ] || fail "expected exit status 1 (leaks found), got $rc"
expect() { grep -q -- "$1" <<<"$out" || fail "not reported: $1"; }
expect "LEAK: avx512 instruction in a function allowed only base: plain_wide_sum"
expect "LEAK: avx2 instruction in a function allowed only base: plain_fma"
expect "LEAK: sse4 instruction in a function allowed only base: plain_round"
expect "LEAK: avx512 instruction in a function allowed only avx2: sdfmarch::isa_avx2::too_wide"
for ok in fine_wide fine_fma fine_round plain_scalar; do
    grep -q "LEAK.*$ok" <<<"$out" && fail "false alarm on $ok"
done
[ "$(grep -c '^LEAK' <<<"$out")" -eq 4 ] || fail "expected exactly 4 leaks"
echo "self-test: the checker finds the 4 planted leaks and nothing else"
