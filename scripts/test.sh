#!/usr/bin/env bash
# Set up a Debian 12 machine, build Release and run every test through ctest.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build
cd "$BUILD_DIR"
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@"
