#!/usr/bin/env bash
# Set up a Debian 12 machine, build Release, render the hero scene to hero.png
# and print the time and step cost.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build
"$BUILD_DIR/sdfmarch" render --scene hero --width 1280 --height 720 --out "${OUT:-hero.png}"
