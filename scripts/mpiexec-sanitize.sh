#!/bin/sh
# mpiexec for the tests of the sanitizer build (scripts/sanitize.sh configures it as
# MPIEXEC_EXECUTABLE): the ranks get full malloc stacks, so that LeakSanitizer can tell Open
# MPI's own allocations, kept until exit, from ours, and suppress only those
# (lsan-openmpi.supp: leaks with an Open MPI or libevent frame in their stack).
here=$(cd "$(dirname "$0")" && pwd)
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0"
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$here/lsan-openmpi.supp"
exec mpiexec "$@"
