#!/usr/bin/env bash
# The same closed loop written as a user of each peer would write it, run in turn on this
# machine against adrcsm (bench/peers/adrcsm_loop.cpp, the library as in loop_bench (a)):
#
#   python   peer_python.py   plain Python, scalar floats, the math module
#   numpy    peer_numpy.py    Python with a NumPy array for the state, NumPy functions
#   octave   peer_octave.m    GNU Octave, written as a MATLAB user would
#
# Installs python3-numpy and octave with apt-get when they are missing (sudo when not root).
# Each program prints its final e1 (17 significant digits) and its seconds per sample (the
# fastest timed run / 10000); every peer's final e1 must agree with adrcsm's to 1e-9, or this
# script fails. Prints a table and writes it to $BUILD/results/peers.md.
#
# Environment:
#   ADRCSM_BENCH_BUILD   build directory (default: <repo>/build-bench), shared with ../run.sh
#   MIN_SECONDS          timed seconds per program, after one untimed run (default 2)
#   PEERS                which peers to run (default: "python numpy octave")
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${ADRCSM_BENCH_BUILD:-$repo/build-bench}"
results="$build/results"
min_seconds="${MIN_SECONDS:-2}"
peers="${PEERS:-python numpy octave}"
python=/usr/bin/python3
tolerance=1e-9

die() {
  echo "peers/run.sh: $*" >&2
  exit 1
}

# --- Debian packages, only when missing ---------------------------------------------------
missing=()
[[ -x "$python" ]] || missing+=(python3)
if [[ " $peers " == *" numpy "* ]] && ! "$python" -c 'import numpy' 2>/dev/null; then
  missing+=(python3-numpy)
fi
if [[ " $peers " == *" octave "* ]] && ! command -v octave-cli >/dev/null; then
  missing+=(octave)
fi
if ((${#missing[@]})); then
  echo "== installing ${missing[*]} (apt-get)"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || die "not root and no sudo: install ${missing[*]} yourself"
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

# --- adrcsm's side --------------------------------------------------------------------------
echo "== building adrcsm_loop (Release) in $build"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DADRCSM_WITH_PYTHON=OFF -DADRCSM_BUILD_BENCH=ON >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target adrcsm_loop
mkdir -p "$results"

# Runs one program; its output goes to $results/peer-<name>.txt.
run_one() {
  local name="$1"
  shift
  echo "== $name: $*"
  local out="$results/peer-$name.txt"
  # Octave 7 prints "error: ignoring const execution_exception& while preparing to exit" on
  # every exit (upstream bug #62515, harmless, exit status 0): drop that line only.
  if ! "$@" > "$out" 2> >(grep -v 'ignoring const execution_exception& while preparing to exit' >&2); then
    die "$name failed"
  fi
  cat "$out"
}

run_one adrcsm "$build/bench/adrcsm_loop" "$min_seconds"
for p in $peers; do
  case "$p" in
    python) run_one python "$python" "$here/peer_python.py" "$min_seconds" ;;
    numpy) run_one numpy "$python" "$here/peer_numpy.py" "$min_seconds" ;;
    octave)
      run_one octave octave-cli --norc --quiet --no-history \
        --eval "addpath('$here'); peer_octave($min_seconds)"
      ;;
    *) die "unknown peer $p (python, numpy, octave)" ;;
  esac
done

# --- table and agreement check --------------------------------------------------------------
PYTHONPATH="$here/.." "$python" - "$results" "$tolerance" adrcsm $peers <<'PY'
import os, platform, sys

results, tol, names = sys.argv[1], float(sys.argv[2]), sys.argv[3:]

def read(name):
    vals = {}
    with open(os.path.join(results, f"peer-{name}.txt")) as f:
        for line in f:
            if "=" in line:
                k, v = line.split("=", 1)
                vals[k.strip()] = v.strip()
    try:
        return float(vals["final_e1"]), float(vals["seconds_per_sample"]), vals.get("runs", "?")
    except KeyError:
        sys.exit(f"peers/run.sh: {name} did not print final_e1 and seconds_per_sample")

from machine import cpu_model  # bench/machine.py

data = {n: read(n) for n in names}
ref_e1, ref_t, _ = data["adrcsm"]
label = {"adrcsm": "adrcsm (C++, sim::simulate)", "python": "Python, scalar floats",
         "numpy": "Python + NumPy state", "octave": "GNU Octave"}
lines = [f"CPU: {cpu_model()}, {os.cpu_count()} cores; load average {open('/proc/loadavg').read().split()[0]}", "",
         "| peer | time per sample | ratio to adrcsm | final e1 | \\|e1 - e1_adrcsm\\| | timed runs |",
         "|---|---:|---:|---:|---:|---:|"]
bad = []
for n in names:
    e1, t, runs = data[n]
    d = abs(e1 - ref_e1)
    if not d <= tol:
        bad.append(f"{n}: final e1 {e1!r} differs from adrcsm's {ref_e1!r} by {d:.3g} > {tol:g}")
    unit = (f"{t * 1e9:.0f} ns" if t < 1e-6 else f"{t * 1e6:.2f} us")
    lines.append(f"| {label.get(n, n)} | {unit} | {t / ref_t:.1f}x | {e1:.17g} | {d:.2g} | {runs} |")
text = "\n".join(lines) + "\n"
with open(os.path.join(results, "peers.md"), "w") as f:
    f.write(text)
print()
print(text)
if bad:
    print("FAILED: final e1 disagrees with adrcsm:", file=sys.stderr)
    for b in bad:
        print("  " + b, file=sys.stderr)
    sys.exit(1)
print(f"every peer's final e1 agrees with adrcsm's to {tol:g}")
PY
