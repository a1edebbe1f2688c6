#!/usr/bin/env bash
# Installs the build tree into a scratch prefix and imports the installed
# package from there, with nothing of the build tree on the path: the module
# must find the installed libsdfmarch through its RPATH and render.
#   install.sh <build dir> <work dir> <python install dir (relative)> <python> [cmake]
set -euo pipefail
BUILD="$1" WORK="$2" PYDIR="$3" PY="$4" CMAKE="${5:-cmake}"
rm -rf "$WORK"
mkdir -p "$WORK"
"$CMAKE" --install "$BUILD" --prefix "$WORK/prefix" >"$WORK/install.log" || { cat "$WORK/install.log"; exit 1; }
cd "$WORK"
env -u PYTHONPATH PYTHONPATH="$WORK/prefix/$PYDIR" "$PY" - "$WORK/prefix" <<'PYEOF'
import sys
import sdfmarch
prefix = sys.argv[1]
assert sdfmarch.__file__.startswith(prefix + "/"), sdfmarch.__file__
r = sdfmarch.render("hero", width=32, height=18)
assert r.rgba.shape == (18, 32, 4) and r.rgba[..., :3].any()
libs = [l.split()[-1] for l in open("/proc/self/maps") if "libsdfmarch.so" in l]
assert libs and all(l.startswith(prefix + "/") for l in libs), libs
import sdfmarch.image
sdfmarch.image.write_image("x.png", r)
assert (sdfmarch.read_png("x.png") == r.rgba[..., :3]).all()
print("installed module:", sdfmarch.__file__, "library:", libs[0])
PYEOF
