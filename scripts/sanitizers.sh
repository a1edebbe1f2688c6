#!/usr/bin/env bash
# The tests again under sanitizers (scripts/test.sh runs this after the
# Release suite; CI fails on any report):
#  Both leave the kernel units uninstrumented (see
#  cmake/sdfmarchPacketScene.cmake: under ASan they take minutes each to build)
#  and do not compile them at all: they link the Release build's objects
#  (target sdfmarch_kernels in $BUILD_DIR, default build/, built first here if
#  needed, and $BUILD_DIR configured if absent; SDFMARCH_PREBUILT_KERNELS in
#  CMakeLists.txt). Compiled a second and third time they were most of this
#  stage's time. So these builds run Release (-O3) kernels; the rest is -O1.
#  - AddressSanitizer + UndefinedBehaviorSanitizer: the GoogleTest suites of
#    $ASAN_TESTS (scene files and their fuzz test, pruned tapes, the tape compiler, output files, settings,
#    CLI, cameras, the SDF vocabulary, frames), built -O1 -g1 (line tables: enough for reports) in build-asan with
#    the CLI they drive; LeakSanitizer on (scripts/lsan.supp: what OpenImageIO
#    and TBB keep until exit). The suites that spend their time in the
#    uninstrumented kernels (equivalence, images, threads) stay in the Release
#    run. ASAN_TESTS overrides the list.
#  - ThreadSanitizer: test_concurrency (render() from plain std::threads,
#    threads=1 each, bytes compared) in build-tsan. TBB's own scheduler is not
#    instrumented and would drown the report in false positives, so only
#    plain-thread tests run there.
# Usage: scripts/sanitizers.sh [asan|tsan|all]   (default all)
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
WHICH="${1:-all}"
# The GoogleTest executables run under ASan + UBSan (see below).
# (Longest first: two at a time, they then end close together.)
ASAN_TESTS="${ASAN_TESTS:-test_cli test_failsafe test_scene_file test_scene_load test_pruned_tapes test_tape_jit test_frames test_validation test_sdf_vocab test_image_io test_setting_names test_memory test_settings test_camera test_sdf test_lanes test_scenes test_public_api}"
JOBS="$(nproc 2>/dev/null || echo 2)"
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# Ninja builds all the named targets in one parallel graph (make, given
# several targets, builds them one after another).
GEN=()
command -v ninja >/dev/null && GEN=(-G Ninja)

# The kernel objects of the Release build, up to date (a no-op after scripts/test.sh's build).
echo "== kernel units from the Release build ($BUILD_DIR)"
[ -f "$BUILD_DIR/CMakeCache.txt" ] || configure_release
cmake --build "$BUILD_DIR" -j "$JOBS" --target sdfmarch_kernels
KERNELS=(-DSDFMARCH_PREBUILT_KERNELS="$BUILD_DIR/sdfmarch_kernels.cmake")

# Reports are fatal: UBSan stops at the first, LeakSanitizer is on.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# fast_unwind_on_malloc=0: full allocation stacks, so that the suppressions
# (which name a library anywhere in the stack) see past frames without frame
# pointers (libstdc++'s string assignment inside OpenImageIO's PNG reader).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:fast_unwind_on_malloc=0"
export LSAN_OPTIONS="suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"

if [ "$WHICH" = all ] || [ "$WHICH" = asan ]; then
    echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
    SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
    cmake "${GEN[@]}" -S "$ROOT" -B "$ROOT/build-asan" -DCMAKE_BUILD_TYPE=Debug "${LAUNCHER[@]}" "${KERNELS[@]}" -DSDFMARCH_BUILD_BENCH=OFF -DSDFMARCH_UNINSTRUMENTED_ISA_UNITS=ON \
        -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DCMAKE_CXX_FLAGS="$SAN" \
        -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" >/dev/null
    # The suites of the code ASan can judge here (the kernels are not
    # instrumented, so the equivalence, image and thread matrices, which spend
    # their time there, stay in the Release run): scene files with the fuzz
    # test, output files, settings, CLI, cameras, vocabulary, frames.
    cmake --build "$ROOT/build-asan" -j "$JOBS" --target sdfmarch_cli $ASAN_TESTS
    # $JOBS suites at a time (they are parallel-safe: ctest -j runs them so
    # too), each to its own log, shown whole when the suite fails.
    logs="$ROOT/build-asan/suite-logs"
    mkdir -p "$logs"
    start=$(date +%s)
    printf '%s\n' $ASAN_TESTS | xargs -P "$JOBS" -I{} bash -c '
        t={}; s0=$(date +%s)
        if "$0/tests/$t" --gtest_brief=1 >"$1/$t.log" 2>&1; then echo "-- $t: passed ($(( $(date +%s) - s0 )) s)"
        else echo "-- $t: FAILED"; cat "$1/$t.log"; echo "FAILED $t" >>"$1/failed"; fi' "$ROOT/build-asan" "$logs"
    echo "-- ASan/UBSan suites: $(( $(date +%s) - start )) s"
    if [ -s "$logs/failed" ]; then echo "ASan/UBSan: $(tr '\n' ' ' <"$logs/failed")"; rm -f "$logs/failed"; exit 1; fi
fi

if [ "$WHICH" = all ] || [ "$WHICH" = tsan ]; then
    echo "== ThreadSanitizer (build-tsan): test_concurrency"
    SAN="-fsanitize=thread"
    cmake "${GEN[@]}" -S "$ROOT" -B "$ROOT/build-tsan" -DCMAKE_BUILD_TYPE=Debug "${LAUNCHER[@]}" "${KERNELS[@]}" -DSDFMARCH_BUILD_BENCH=OFF -DSDFMARCH_UNINSTRUMENTED_ISA_UNITS=ON \
        -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DCMAKE_CXX_FLAGS="$SAN" \
        -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" >/dev/null
    cmake --build "$ROOT/build-tsan" -j "$JOBS" --target test_concurrency
    "$ROOT/build-tsan/tests/test_concurrency"
fi
