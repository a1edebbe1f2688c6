#!/usr/bin/env bash
# The tests again under sanitizers (scripts/test.sh runs this after the
# Release suite; CI fails on any report):
#  Both leave the per-ISA kernel units uninstrumented (see
#  cmake/sdfmarchPacketScene.cmake: they would take minutes each to build).
#  - AddressSanitizer + UndefinedBehaviorSanitizer: every GoogleTest case,
#    built -O1 -g in build-asan (no benchmarks), the CLI tests included (the
#    CLI is built with them). Left out: the installed-package and ISA-leak
#    tests (they build and inspect other binaries; the leak checker reads
#    instrumented code as leaks). ASAN_EXCLUDE overrides the list, e.g.
#    ASAN_EXCLUDE='isa_leak|consumer_install|Equivalence' to drop the
#    equivalence matrix (the slowest cases) when time is short.
#  - ThreadSanitizer: test_concurrency (render() from plain std::threads,
#    threads=1 each, bytes compared) in build-tsan. TBB's own scheduler is not
#    instrumented and would drown the report in false positives, so only
#    plain-thread tests run there.
# Usage: scripts/sanitizers.sh [asan|tsan|all]   (default all)
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
WHICH="${1:-all}"
# Not run under ASan (see above); a regular expression for ctest -E.
ASAN_EXCLUDE="${ASAN_EXCLUDE:-isa_leak|consumer_install}"
JOBS="$(nproc 2>/dev/null || echo 2)"
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

# Reports are fatal: UBSan stops at the first, LeakSanitizer is on.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"

if [ "$WHICH" = all ] || [ "$WHICH" = asan ]; then
    echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
    SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
    cmake -S "$ROOT" -B "$ROOT/build-asan" -DCMAKE_BUILD_TYPE=Debug "${LAUNCHER[@]}" -DSDFMARCH_BUILD_BENCH=OFF -DSDFMARCH_UNINSTRUMENTED_ISA_UNITS=ON \
        -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_CXX_FLAGS="$SAN" \
        -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" >/dev/null
    cmake --build "$ROOT/build-asan" -j "$JOBS"
    (cd "$ROOT/build-asan" && ctest --output-on-failure -j "$JOBS" -LE install -E "$ASAN_EXCLUDE")
fi

if [ "$WHICH" = all ] || [ "$WHICH" = tsan ]; then
    echo "== ThreadSanitizer (build-tsan): test_concurrency"
    SAN="-fsanitize=thread"
    cmake -S "$ROOT" -B "$ROOT/build-tsan" -DCMAKE_BUILD_TYPE=Debug "${LAUNCHER[@]}" -DSDFMARCH_BUILD_BENCH=OFF -DSDFMARCH_UNINSTRUMENTED_ISA_UNITS=ON \
        -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_CXX_FLAGS="$SAN" \
        -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" >/dev/null
    cmake --build "$ROOT/build-tsan" -j "$JOBS" --target test_concurrency
    "$ROOT/build-tsan/tests/test_concurrency"
fi
