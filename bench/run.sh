#!/usr/bin/env bash
# Builds the benchmarks in Release and runs them; writes
#   $BUILD/results/core.json, loop.json   Google Benchmark JSON
#   $BUILD/results/loop.txt               loop_bench's console output (with the ratios)
#   $BUILD/results/bench.md               the tables and the machine they ran on
# BUILD is $ADRCSM_BENCH_BUILD, or build-bench/ at the top of the repository.
#
# Environment:
#   ADRCSM_BENCH_BUILD   build directory (default: <repo>/build-bench)
#   CORE_ARGS            arguments for adrcsm_core_bench (default: --benchmark_min_time=0.05
#                        --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true)
#   LOOP_ARGS            arguments for adrcsm_loop_bench (default: --benchmark_min_time=0.05
#                        --benchmark_repetitions=30 --benchmark_enable_random_interleaving=true)
# Repetitions are interleaved in random order so that a change in the machine's load hits
# every benchmark alike; the tables give the fastest repetition and the median.
#   JOBS                 parallel build jobs (default 2)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
build="${ADRCSM_BENCH_BUILD:-$repo/build-bench}"
results="$build/results"
interleave="--benchmark_enable_random_interleaving=true"
core_args="${CORE_ARGS:---benchmark_min_time=0.05 --benchmark_repetitions=5 $interleave}"
loop_args="${LOOP_ARGS:---benchmark_min_time=0.05 --benchmark_repetitions=30 $interleave}"
python=/usr/bin/python3

echo "== configure and build (Release) in $build"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DADRCSM_WITH_PYTHON=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DADRCSM_BUILD_BENCH=ON >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target adrcsm_core_bench adrcsm_loop_bench

bin="$build/bench"
mkdir -p "$results"
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"

echo "== adrcsm_core_bench"
# shellcheck disable=SC2086
"$bin/adrcsm_core_bench" $core_args --benchmark_display_aggregates_only=true \
  --benchmark_out="$results/core.json" --benchmark_out_format=json

echo "== adrcsm_loop_bench"
# shellcheck disable=SC2086
"$bin/adrcsm_loop_bench" $loop_args --benchmark_display_aggregates_only=true \
  --benchmark_out="$results/loop.json" --benchmark_out_format=json | tee "$results/loop.txt"

echo "== $results/bench.md"
PYTHONPATH="$here" "$python" - "$build" "$results" "$load_before" <<'PY'
import json, os, platform, re, shlex, statistics, subprocess, sys

build, results, load_before = sys.argv[1], sys.argv[2], sys.argv[3]

from machine import cpu_model  # bench/machine.py

def cache_value(key):
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith(key + ":"):
                return line.split("=", 1)[1].strip()
    return ""

def compile_flags(source):
    """The flags the build really used for one source, from compile_commands.json."""
    try:
        with open(os.path.join(build, "compile_commands.json")) as f:
            for entry in json.load(f):
                if entry["file"].endswith(source):
                    args = shlex.split(entry["command"])[1:]
                    keep, skip = [], False
                    for a in args:
                        if skip:
                            skip = False
                            continue
                        if a in ("-o", "-c", "-MF", "-MT", "-isystem"):
                            skip = True
                            continue
                        if a.startswith("-I") or a.endswith(".cpp"):
                            continue
                        keep.append(a)
                    return " ".join(keep)
    except (OSError, KeyError, ValueError):
        pass
    return cache_value("CMAKE_CXX_FLAGS_RELEASE")

compiler = cache_value("CMAKE_CXX_COMPILER")
version = subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
cores = os.cpu_count()

def load(name):
    with open(os.path.join(results, name)) as f:
        return json.load(f)

def per_benchmark(data):
    """name -> list of per-repetition real times [ns per iteration] and the counters."""
    out = {}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration" or b.get("error_occurred"):
            continue
        unit = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        e = out.setdefault(b["run_name"], {"real": [], "cpu": [], "rate": [],
                                           "family": b.get("family_index", 0)})
        e["real"].append(b["real_time"] * unit)
        e["cpu"].append(b["cpu_time"] * unit)
        if "samples/s" in b:
            e["rate"].append(b["samples/s"])
    return out

core, loop = load("core.json"), load("loop.json")
ctx = loop["context"]
md = []
md.append("# adrcsm benchmarks\n")
md.append("| machine | |")
md.append("|---|---|")
md.append(f"| CPU | {cpu_model()} |")
md.append(f"| cores | {cores} (logical, as the OS reports) at {ctx.get('mhz_per_cpu', '?')} MHz |")
md.append(f"| compiler | {version} |")
md.append(f"| flags | `{compile_flags('bench/loop_bench.cpp')}` |")
md.append(f"| build type | {cache_value('CMAKE_BUILD_TYPE')} |")
md.append(f"| Google Benchmark | {ctx.get('library_build_type', '?')} build of the system library |")
md.append(f"| load average before the runs | {load_before} |")
md.append(f"| date | {ctx.get('date', '?')} |")
md.append("")

# Core: median of the repetitions.
c = per_benchmark(core)
md.append("## Controller core (adrcsm_core_bench)\n")
md.append("Real time per call [ns]: fastest repetition, median of the repetitions in brackets. "
          "Throughput cost: successive calls are independent (law) or chained only through the "
          "observer state (update), so an out-of-order core overlaps them.\n")
md.append("| benchmark | double [ns] | float [ns] |")
md.append("|---|---:|---:|")
names = []  # in registration order (the runs were interleaved)
for n in sorted(c, key=lambda n: c[n]["family"]):
    stem = n.rsplit("/", 1)[0]
    if stem not in names:
        names.append(stem)
def cell(n):
    if n not in c:
        return "n/a"
    v = c[n]["real"]
    return f"{min(v):.2f} ({statistics.median(v):.2f})"
for stem in names:
    md.append(f"| {stem} | {cell(stem + '/double')} | {cell(stem + '/float')} |")
md.append("")

# Loop: median and ratio to the fused loop.
l = per_benchmark(loop)
md.append("## Closed loop (adrcsm_loop_bench)\n")
md.append("One run = 10 s of the unmatched plant at T = 1 ms = 10000 samples. Fastest "
          f"repetition, median in brackets ({len(l.get('loop/fused', {}).get('real', []))} "
          "repetitions each, interleaved). The verdict uses the fastest repetitions.\n")
md.append("| loop | time per run [us] | ns per sample | samples/s | ratio to fused | target | met? |")
md.append("|---|---:|---:|---:|---:|---:|---|")
fused = l.get("loop/fused")
targets = {"loop/library": 1.25, "loop/expression": 2.0}  # as in loop_bench.cpp
for name in ("loop/fused", "loop/library", "loop/expression", "loop/diag-lean-plant"):
    if name not in l:
        continue
    v = l[name]["real"]
    med, mn = statistics.median(v), min(v)
    rate = 1e4 / (mn * 1e-9)
    if fused and name != "loop/fused":
        r = mn / min(fused["real"])
        rmed = med / statistics.median(fused["real"])
        ratio = f"{r:.2f}x ({rmed:.2f}x)"
        t = targets.get(name)
        if t is None:
            target, met = "diagnostic", ""
        else:
            target = f"<= {t:.2f}x"
            met = (f"yes, {100 * (1 - r / t):.0f}% margin" if r <= t
                   else f"no, missed by {100 * (r / t - 1):.0f}%")
    else:
        ratio, target, met = "1", "", ""
    md.append(f"| {name} | {mn / 1e3:.0f} ({med / 1e3:.0f}) | {mn / 1e4:.1f} ({med / 1e4:.1f}) | "
              f"{rate / 1e6:.2f} M | {ratio} | {target} | {met} |")
md.append("")
with open(os.path.join(results, "loop.txt")) as f:
    agreement = [x.rstrip() for x in f if x.startswith(("final e1", "sum |e1|", "agreement"))]
md.append("Agreement check (loop_bench, before timing):\n")
md.append("```")
md.extend(agreement)
md.append("```")

text = "\n".join(md) + "\n"
with open(os.path.join(results, "bench.md"), "w") as f:
    f.write(text)
print(text)
PY
