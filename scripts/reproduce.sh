#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: the paper reproduction.
# Writes out/reproduction/report.md with its figures; extra arguments go to
# `adrcsm reproduce` (e.g. -o DIR).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
adrcsm_install_missing
adrcsm_build
"$BUILD/apps/adrcsm/adrcsm" reproduce -o "$ROOT/out/reproduction" "$@"
