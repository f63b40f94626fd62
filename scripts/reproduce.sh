#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
adrcsm_install_missing
adrcsm_build
"$BUILD/examples/reaching_time_table"
