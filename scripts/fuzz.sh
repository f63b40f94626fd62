#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (in the sanitizer build, build-sanitize/) and runs
# each for a bounded time:
#   scripts/fuzz.sh [TARGET|all] [SECONDS] [LIBFUZZER_FLAGS...]
# TARGET is scenario, expression, overrides, band or sweep_spec (or fuzz_scenario, ...); all
# (the default) runs the five, as many at a time as there are cores, SECONDS (default 60) each.
# Exits 1
# when a target finds a crash, a leak, a timeout or a sanitizer report; the input is saved under
# build-sanitize/fuzz/artifacts/TARGET/ and replayed once with its full report.
# New corpus entries go to build-sanitize/fuzz/corpus/TARGET/ (fuzz/corpus/ is read only).
#   scripts/fuzz.sh findings
# replays the saved findings of fuzz/findings/TARGET/ with the harnesses' guards off and
# says which still reproduce (exit 1 if any does); fuzz/findings/README.md lists them.
#   ADRCSM_FUZZ_FAST=1 scripts/fuzz.sh TARGET SECONDS [-runs=10000000]
# the fast mode, for long runs: the same harnesses built at -O2 with UndefinedBehaviorSanitizer
# and libFuzzer but without AddressSanitizer (several times faster; no ASan reports, no leak
# checks), in build-fuzz-fast/ (ADRCSM_FUZZ_FAST_BUILD_DIR) in place of build-sanitize/.
# CI and scripts/test.sh use the default (ASan + UBSan) build.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
if [ "${ADRCSM_FUZZ_FAST:-0}" = 1 ]; then
  SANITIZE_BUILD=${ADRCSM_FUZZ_FAST_BUILD_DIR:-$ROOT/build-fuzz-fast}
  export ADRCSM_SANITIZE_OPT=-O2 ADRCSM_SANITIZERS=undefined
fi
ALL_TARGETS=(scenario expression overrides band sweep_spec)
target=${1:-all}
seconds=${2:-60}
shift $(($# > 2 ? 2 : $#))
if [ "$target" = all ] || [ "$target" = findings ]; then
  targets=("${ALL_TARGETS[@]}")
else
  targets=("${target#fuzz_}")
  [[ " ${ALL_TARGETS[*]} " == *" ${targets[0]} "* ]] ||
    { echo "fuzz.sh: unknown target $target; known: ${ALL_TARGETS[*]} all" >&2; exit 2; }
fi

adrcsm_install_missing
adrcsm_sanitize_configure
# adrcsm_cli: `adrcsm keys --dictionary`, the described keys for the dictionaries below.
cmake --build "$SANITIZE_BUILD" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" adrcsm_cli

export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
status=0
if [ "$target" = findings ]; then
  for t in "${targets[@]}"; do
    for f in "$ROOT"/fuzz/findings/"$t"/*; do
      [ -f "$f" ] || continue
      if ADRCSM_FUZZ_NO_GUARDS=1 "$SANITIZE_BUILD/fuzz/fuzz_$t" "$f" >"$SANITIZE_BUILD/fuzz/replay.log" 2>&1; then
        echo "fuzz.sh: fixed:      $t ${f#"$ROOT"/}"
      else
        status=1
        echo "fuzz.sh: reproduces: $t ${f#"$ROOT"/}: $(grep -m1 -E 'ERROR|terminate|runtime error' "$SANITIZE_BUILD/fuzz/replay.log")"
      fi
    done
  done
  exit $status
fi
# One target: fuzz, and on a finding replay its input with everything shown.
fuzz_one() {
  local t=$1 bin=$SANITIZE_BUILD/fuzz/fuzz_$1 work=$SANITIZE_BUILD/fuzz/corpus/$1
  local artifacts=$SANITIZE_BUILD/fuzz/artifacts/$1 dict=()
  mkdir -p "$work" "$artifacts"
  # The scenario and override dictionaries: fuzz/TARGET.dict (syntax, table names, keys no
  # descriptor holds) and every described key, type and choice, generated from the code.
  if [ "$t" = scenario ] || [ "$t" = overrides ]; then
    { cat "$ROOT/fuzz/$t.dict"; "$SANITIZE_BUILD/apps/adrcsm/adrcsm" keys --dictionary; } \
      >"$SANITIZE_BUILD/fuzz/$t.dict"
    dict=(-dict="$SANITIZE_BUILD/fuzz/$t.dict")
  elif [ -f "$ROOT/fuzz/$t.dict" ]; then
    dict=(-dict="$ROOT/fuzz/$t.dict")
  fi
  # -close_fd_mask=2: the code's own stderr (sweep's messages) is dropped; libFuzzer and the
  # sanitizers keep reporting.
  if ! "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -print_final_stats=1 -close_fd_mask=2 -artifact_prefix="$artifacts/" "${dict[@]}" \
      "${flags[@]}" "$work" "$ROOT/fuzz/corpus/$t"; then
    local newest
    newest=$(ls -t "$artifacts"/* 2>/dev/null | head -n 1 || true)
    echo "fuzz.sh: $t: FINDING; input saved as $newest"
    [ -n "$newest" ] && "$bin" "$newest" || true
    return 1
  fi
}

# The targets run at the same time, up to one a core; each one's output goes to
# build-sanitize/fuzz/TARGET.log and is shown (its final lines, or all after a finding)
# when it ends.
flags=("$@")
jobs=$(nproc)
logs=$SANITIZE_BUILD/fuzz
pending=("${targets[@]}")
running=()
declare -A pid_of
show() {
  local t=$1 rc=$2
  if [ "$rc" -eq 0 ]; then
    echo "fuzz.sh: $t: ${seconds} s, no finding"
    grep -E '^#[0-9]+[[:space:]]+DONE|^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' \
      "$logs/$t.log" || true
  else
    status=1
    cat "$logs/$t.log"
  fi
}
while [ ${#pending[@]} -gt 0 ] || [ ${#running[@]} -gt 0 ]; do
  while [ ${#pending[@]} -gt 0 ] && [ ${#running[@]} -lt "$jobs" ]; do
    t=${pending[0]}
    pending=("${pending[@]:1}")
    echo "fuzz.sh: $t for ${seconds} s" >&2
    fuzz_one "$t" >"$logs/$t.log" 2>&1 &
    pid_of[$t]=$!
    running+=("$t")
  done
  t=${running[0]}
  running=("${running[@]:1}")
  rc=0
  wait "${pid_of[$t]}" || rc=$?
  show "$t" "$rc"
done
exit $status
