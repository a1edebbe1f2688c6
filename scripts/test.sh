#!/usr/bin/env bash
# Set up a Debian 12 machine, build Release and run every test through ctest;
# then the tests again under AddressSanitizer + UBSan and ThreadSanitizer
# (scripts/sanitizers.sh: about 5.5 minutes on 2 cores, as it links the
# Release build's kernel objects instead of compiling them twice more; the
# whole run about 17 minutes from a fresh clone). SDFMARCH_SANITIZERS=0 skips them.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build
start=$(date +%s)
(cd "$BUILD_DIR" && ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@")
echo "== Release tests: $(( $(date +%s) - start )) s"
if [ "${SDFMARCH_SANITIZERS:-1}" != 0 ]; then
    start=$(date +%s)
    bash "$ROOT/scripts/sanitizers.sh" all
    echo "== sanitizer builds and tests: $(( $(date +%s) - start )) s"
fi
