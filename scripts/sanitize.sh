#!/usr/bin/env bash
# The sanitizer stage of scripts/test.sh: builds everything with clang under
# AddressSanitizer + UndefinedBehaviorSanitizer into build-sanitize/ (or
# $ADRCSM_SANITIZE_BUILD_DIR) and runs the tests there. Any sanitizer report fails its test.
# Extra arguments go to ctest (e.g. -R scenario). docs/testing.md says what runs and why.
# Left out: the find_package consumer (it builds a project of its own) and the main job
# (label main-job, the whole paper reproduction: the other tests cover its code here).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
adrcsm_install_missing
adrcsm_sanitize_configure
cmake --build "$SANITIZE_BUILD" -j "$(nproc)"

# Every report stops the process with an error. Child processes (the tests run the adrcsm
# command, sweep_test also through mpirun) inherit the options.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# Leak checking is on everywhere; only the MPI ranks, which sweep_test starts through
# scripts/mpiexec-sanitize.sh, suppress the leaks of Open MPI's own (lsan-openmpi.supp).
# find_package_consumer builds and runs an uninstrumented consumer of the installed
# headers with the default compiler: nothing of it runs under the sanitizers.
ctest --test-dir "$SANITIZE_BUILD" -j "$(nproc)" --output-on-failure \
  -E '^find_package_consumer$' -LE '^main-job$' "$@"
