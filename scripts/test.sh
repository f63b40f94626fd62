#!/usr/bin/env bash
# Installs what is missing, builds everything and runs every test.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
adrcsm_install_missing
adrcsm_build
ctest --test-dir "$BUILD" -j "$(nproc)" --output-on-failure "$@"
