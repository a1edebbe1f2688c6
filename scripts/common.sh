# Shared set-up for scripts/demo.sh, scripts/test.sh and scripts/bench.sh.
# Installs the Debian packages the build needs (as root) or says how, then
# configures and builds Release in $BUILD_DIR (default: build/).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
PACKAGES=(cmake g++ make pkg-config libxsimd-dev xtl-dev libopenimageio-dev openimageio-tools libtbb-dev
          libcli11-dev nlohmann-json3-dev libxbyak-dev libgtest-dev libbenchmark-dev gnuplot-nox python3 binutils openmpi-bin libopenmpi-dev
          libsdl2-dev xvfb xauth
          pybind11-dev python3-dev python3-numpy python3-pytest
          ninja-build   # ninja: the sanitizer builds (scripts/sanitizers.sh)
          clang)        # the second compiler of the README embedding test (tests/readme.cmake)

missing_packages() {
    local p missing=()
    for p in "${PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    echo "${missing[@]:-}"
}

install_packages() {
    local missing
    missing="$(missing_packages)"
    [ -z "$missing" ] && return 0
    if [ "$(id -u)" -eq 0 ]; then
        echo "== installing: $missing"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        # shellcheck disable=SC2086
        apt-get install -y -qq $missing >/dev/null  # as verified on these machines (with recommends)
    else
        echo "Missing Debian packages. Run as root:" >&2
        echo "  apt-get update && apt-get install -y $missing" >&2
        exit 1
    fi
}

# Configures Release in $BUILD_DIR; extra arguments go to cmake.
configure_release() {
    cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
}

configure_and_build() {
    local jobs
    jobs="$(nproc 2>/dev/null || echo 2)"
    configure_release "$@"
    cmake --build "$BUILD_DIR" -j "$jobs"
}
