#!/usr/bin/env bash
# Installs an already-built sdfmarch tree into a scratch prefix, checks that the
# install is complete, builds tests/consumer against it with find_package, runs
# it, and checks that a packet scene's mistakes stop the configure or the build.
# Used by the ctest test in tests/consumer.cmake (examples/ is built by the
# README's own commands: tests/readme.cmake).
#
#   run.sh <build dir> <source dir> <work dir> <libdir> [cmake] [c++ compiler] [isa leak checker]
set -euo pipefail
BUILD="$1" SRC="$2" WORK="$3" LIBDIR="$4"
CMAKE="${5:-cmake}" CXX_COMPILER="${6:-}" LEAK_CHECK="${7:-}"

fail() { echo "consumer test: $*" >&2; exit 1; }

rm -rf "$WORK"
mkdir -p "$WORK/out"
PREFIX="$WORK/prefix"

echo "== cmake --install $BUILD --prefix $PREFIX"
"$CMAKE" --install "$BUILD" --prefix "$PREFIX" >"$WORK/install.log" || { cat "$WORK/install.log"; fail "install failed"; }

echo "== checking the install is complete"
soname=$(readelf -d "$PREFIX/$LIBDIR/libsdfmarch.so" 2>/dev/null | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
[ -n "$soname" ] || fail "$LIBDIR/libsdfmarch.so is missing or has no SONAME"
image_soname=${soname/libsdfmarch/libsdfmarch_image}
missing=()
for h in "$SRC"/include/sdfmarch/*.hpp; do
    [ -f "$PREFIX/include/sdfmarch/$(basename "$h")" ] || missing+=("include/sdfmarch/$(basename "$h")")
done
for f in "$LIBDIR/libsdfmarch.so" "$LIBDIR/$soname" "$LIBDIR/libsdfmarch_image.so" "$LIBDIR/$image_soname" \
         "$LIBDIR/cmake/sdfmarch/sdfmarchConfig.cmake" "$LIBDIR/cmake/sdfmarch/sdfmarchConfigVersion.cmake" \
         "$LIBDIR/cmake/sdfmarch/sdfmarchTargets.cmake" "$LIBDIR/cmake/sdfmarch/sdfmarchPacketScene.cmake" \
         "bin/sdfmarch"; do
    [ -e "$PREFIX/$f" ] || missing+=("$f")
done
[ ${#missing[@]} -eq 0 ] || fail "missing from the install: ${missing[*]}"
# Nothing but the library, its headers, its CMake package, the CLI and the Python package: no test binaries or fixtures.
extra=$(cd "$PREFIX" && find . -type f | grep -v -e '^./include/sdfmarch/' -e "^./$LIBDIR/libsdfmarch\.so" -e "^./$LIBDIR/libsdfmarch_image\.so" \
        -e "^./$LIBDIR/cmake/sdfmarch/" -e '^./bin/sdfmarch$' -e '^./lib/python3\.[0-9]*/[a-z]*-packages/sdfmarch/[^/]*$' || true)
[ -z "$extra" ] || fail "unexpected files installed: $extra"
echo "   $(cd "$PREFIX" && find . -type f | wc -l) files, all expected ones present"

echo "== the installed CLI finds the installed library (no LD_LIBRARY_PATH)"
ldd_out=$(env -u LD_LIBRARY_PATH ldd "$PREFIX/bin/sdfmarch")
! grep -q "not found" <<<"$ldd_out" || { echo "$ldd_out"; fail "bin/sdfmarch has unresolved libraries (install RPATH?)"; }
if readelf -d "$PREFIX/bin/sdfmarch" | grep -q 'NEEDED.*libsdfmarch\.so'; then
    resolved=$(awk '/libsdfmarch\.so/ {print $3}' <<<"$ldd_out")
    echo "   libsdfmarch -> $resolved"
    [ "$(readlink -f "$resolved")" = "$(readlink -f "$PREFIX/$LIBDIR/$soname")" ] ||
        fail "bin/sdfmarch loads $resolved, not the installed $PREFIX/$LIBDIR/$soname"
else
    echo "   note: bin/sdfmarch does not link libsdfmarch"
fi
env -u LD_LIBRARY_PATH "$PREFIX/bin/sdfmarch" --help >"$WORK/cli-help.txt" || fail "installed CLI --help failed"
# It opens lib/libsdfmarch_image.so.<SOVERSION> on first use (dlopen through its RUNPATH).
env -u LD_LIBRARY_PATH "$PREFIX/bin/sdfmarch" render --width 32 --height 18 --out "$WORK/out/cli.png" >/dev/null ||
    fail "installed CLI could not write a PNG (the image library not found next to libsdfmarch?)"

echo "== configure and build the consumer against the install"
args=(-S "$SRC/tests/consumer" -B "$WORK/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$PREFIX")
[ -n "$CXX_COMPILER" ] && args+=(-DCMAKE_CXX_COMPILER="$CXX_COMPILER")
"$CMAKE" "${args[@]}" >"$WORK/configure.log" || { cat "$WORK/configure.log"; fail "configure failed"; }
grep -q "sdfmarch_DIR:PATH=$PREFIX/" "$WORK/build/CMakeCache.txt" || fail "find_package did not find the scratch install"
"$CMAKE" --build "$WORK/build" -j 2 >"$WORK/build.log" 2>&1 || { cat "$WORK/build.log"; fail "build failed"; }
grep -i "warning" "$WORK/build.log" && fail "the consumer build has warnings" || true

echo "== run the consumer"
cd "$WORK/out"
env -u LD_LIBRARY_PATH "$WORK/build/consumer" "$WORK/out" || fail "consumer failed"
for f in consumer_scalar.png consumer_packet.png hero.png; do [ -s "$f" ] || fail "consumer did not write $f"; done

echo "== a HEADER that does not exist stops the configure, naming it"
margs=(-S "$SRC/tests/consumer/mistakes" -B "$WORK/mistake_no_header" -DCMAKE_PREFIX_PATH="$PREFIX" -DMISTAKE=no_header)
[ -n "$CXX_COMPILER" ] && margs+=(-DCMAKE_CXX_COMPILER="$CXX_COMPILER")
if "$CMAKE" "${margs[@]}" >"$WORK/mistake_no_header.configure.log" 2>&1; then
    fail "mistake no_header configured: its build would stop later with 'No rule to make target'"
fi
# (CMake wraps a message's lines: read it as one line.)
no_header_text=$(tr -s ' \n' '  ' <"$WORK/mistake_no_header.configure.log")
grep -q "HEADER no_such_scene.hpp .*no such file: [^ ]*/no_such_scene.hpp" <<<"$no_header_text" ||
    { cat "$WORK/mistake_no_header.configure.log"; fail "no_header failed without naming the missing header"; }
echo "   no_header: $(grep -o "no such file: [^ ]*" <<<"$no_header_text" | head -1)"

echo "== a packet scene's two declarations, each without the other, stop the build"
for mistake in no_declaration no_cmake; do
    margs=(-S "$SRC/tests/consumer/mistakes" -B "$WORK/mistake_$mistake" -DCMAKE_BUILD_TYPE=Release
           -DCMAKE_PREFIX_PATH="$PREFIX" -DMISTAKE=$mistake)
    [ -n "$CXX_COMPILER" ] && margs+=(-DCMAKE_CXX_COMPILER="$CXX_COMPILER")
    "$CMAKE" "${margs[@]}" >"$WORK/mistake_$mistake.configure.log" || { cat "$WORK/mistake_$mistake.configure.log"; fail "configure of mistake $mistake failed"; }
    # -j 1: the sources build in order, so the check unit stops it before any per-ISA unit.
    if "$CMAKE" --build "$WORK/mistake_$mistake" -j 1 >"$WORK/mistake_$mistake.log" 2>&1; then
        fail "mistake $mistake built: its renders would silently take the scalar path"
    fi
done
grep -q "lacks SDFMARCH_PACKET_SCENE(mistakes::Ball)" "$WORK/mistake_no_declaration.log" ||
    { cat "$WORK/mistake_no_declaration.log"; fail "no_declaration failed without the static_assert's message"; }
grep -q "undefined reference to .*sdfmarch_add_packet_scene_missing_for<mistakes::Ball>" "$WORK/mistake_no_cmake.log" ||
    { cat "$WORK/mistake_no_cmake.log"; fail "no_cmake failed without the undefined reference that names the fix"; }
echo "   no_declaration: $(grep -o "sdfmarch_add_packet_scene(TYPE mistakes::Ball).*path" "$WORK/mistake_no_declaration.log" | head -1)"
echo "   no_cmake: $(grep -o "undefined reference to [^']*sdfmarch_add_packet_scene_missing_for<mistakes::Ball>[^']*" "$WORK/mistake_no_cmake.log" | head -1)"

if [ -n "$LEAK_CHECK" ]; then
    echo "== ISA leak check of the consumer's own packet kernels"
    bash "$LEAK_CHECK" "$WORK/build/consumer" || fail "ISA leak in the consumer executable"
fi
echo "consumer test: passed"
