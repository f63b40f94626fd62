#!/usr/bin/env bash
# Installs what is missing, builds everything and runs every test; then the same tests
# under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh) and each fuzz
# target for ADRCSM_FUZZ_SECONDS (default 10) seconds (scripts/fuzz.sh). docs/testing.md.
# The sanitizer build here is -O0 (ADRCSM_SANITIZE_OPT): it compiles in less than half the
# time of -O1, which long fuzz runs (scripts/fuzz.sh alone) keep for their speed.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
export ADRCSM_SANITIZE_OPT=${ADRCSM_SANITIZE_OPT:--O0}
adrcsm_install_missing
adrcsm_build
ctest --test-dir "$BUILD" -j "$(nproc)" --output-on-failure "$@"
"$ROOT/scripts/sanitize.sh"
"$ROOT/scripts/fuzz.sh" all "${ADRCSM_FUZZ_SECONDS:-10}"
