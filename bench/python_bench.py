#!/usr/bin/env python3
"""The Python module's costs (docs/performance.md, "Python"):

  1. simulate() of a 10^6-sample run (the unmatched plant, BRL + RESO, T = 1 ms, 1000 s)
     against `adrcsm run` of the same scenario, both keeping every 10^6-th trace row, so
     that both time the loop itself (the command also starts a process and loads the file);
     and simulate() keeping every row (the arrays: 10 columns x 10^6 doubles);
  2. one SlidingModeController.update() call from Python;
  3. a vectorised law (BRL) on 10^6 points, against numpy computing the same formula.

    PYTHONPATH=BUILD/python python3 bench/python_bench.py BUILD/apps/adrcsm/adrcsm [ROUNDS]

Each time is the fastest of ROUNDS (default 5) rounds, the two sides of 1 alternating.
"""

import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import adrcsm

# One controller (BRL with a RESO) on the paper's unmatched plant for 1000 s at 1 kHz.
SCENARIO = Path(__file__).with_name("bench-1e6.toml")


def best(f, rounds):
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    cli = sys.argv[1]
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    with tempfile.TemporaryDirectory() as tmp:
        path = SCENARIO
        out = Path(tmp) / "out"

        def run_cli():
            subprocess.run([cli, "run", str(path), "-o", str(out), "--no-figures", "--quiet",
                            "--decimate", "1000000"], check=True)

        def run_py():
            r = adrcsm.simulate(path, decimate=1000000).controllers["BRL"]
            assert r.completed and len(r.trace["t"]) == 1

        def run_py_full():
            r = adrcsm.simulate(path).controllers["BRL"]
            assert len(r.trace["t"]) == 1000000

        cli_times, py_times = [], []
        for _ in range(rounds):
            cli_times.append(best(run_cli, 1))
            py_times.append(best(run_py, 1))
        t_cli, t_py = min(cli_times), min(py_times)
        t_full = best(run_py_full, rounds)

    ctl = adrcsm.SlidingModeController(c1=10, law=adrcsm.Brl(epsilon=30, a=0.5),
                                       observer=adrcsm.Reso(omega0=10))
    n_calls = 200000

    def calls():
        u = ctl.update
        for k in range(n_calls):
            u(0.5, 1.0, 0.0, 0.4, 0.9, 1e-3)

    t_update = best(calls, rounds) / n_calls

    s = np.linspace(-3.0, 3.0, 1000000)
    brl = adrcsm.Brl(epsilon=30, a=0.5)
    t_law = best(lambda: brl(s), rounds)

    def numpy_brl():
        m = np.abs(s)
        two_a = 1.0
        inner = np.minimum(m, two_a)
        b = np.where(m >= two_a, math.pi / 2 * m,
                     np.sqrt(inner * (two_a - inner)) + two_a * np.arcsin(np.sqrt(inner / two_a)))
        return -30.0 * b * np.sign(s)

    np.testing.assert_allclose(numpy_brl(), brl(s), rtol=1e-13, atol=1e-13)
    t_numpy = best(numpy_brl, rounds)

    print(f"simulate(), 1e6 samples, decimate 1e6:  {t_py * 1e3:8.1f} ms "
          f"({t_py / 1e6 * 1e9:.1f} ns a sample)")
    print(f"adrcsm run, the same:                   {t_cli * 1e3:8.1f} ms "
          f"({t_cli / 1e6 * 1e9:.1f} ns a sample)  ratio Python / command {t_py / t_cli:.3f}"
          f"  (target <= 1.1: {'met' if t_py / t_cli <= 1.1 else 'NOT met'})")
    print(f"simulate(), 1e6 samples, every row:     {t_full * 1e3:8.1f} ms "
          f"({t_full / 1e6 * 1e9:.1f} ns a sample)")
    print(f"SlidingModeController.update() call:   {t_update * 1e9:8.1f} ns")
    print(f"Brl on 1e6 points (adrcsm):             {t_law * 1e3:8.2f} ms "
          f"({t_law / 1e6 * 1e9:.1f} ns a point)")
    print(f"Brl on 1e6 points (numpy expression):   {t_numpy * 1e3:8.2f} ms")


if __name__ == "__main__":
    main()
