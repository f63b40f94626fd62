#!/usr/bin/env python3
"""Compares the reaching laws of the paper's Table 2 on the nominal plant: runs the scenario
with adrcsm.simulate(), plots |e1| (log scale) and u of every law into a PNG and prints the
metrics.

    PYTHONPATH=build/python python3 examples/python/compare_laws.py [-o compare_laws.png]

Every sample is drawn (no decimation, no path simplification), so chattering in u shows as
the band it is.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import adrcsm  # noqa: E402

HERE = Path(__file__).resolve().parent
DEFAULT_SCENARIO = HERE.parents[1] / "scenarios" / "paper" / "table2-sine.toml"
METRICS = ["steady_error", "settling_time", "iau", "tv_u", "chattering_index", "itae"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(DEFAULT_SCENARIO), help="scenario file")
    parser.add_argument("-o", "--output", default="compare_laws.png", help="PNG to write")
    args = parser.parse_args()

    sim = adrcsm.simulate(args.scenario)
    runs = list(sim.controllers.values())

    plt.rcParams["path.simplify"] = False  # draw every sample: chattering must show
    fig, axes = plt.subplots(len(runs), 2, figsize=(11, 2.2 * len(runs)), sharex=True,
                             squeeze=False)
    for row, run in zip(axes, runs):
        t = run.trace["t"]
        row[0].semilogy(t, np.abs(run.trace["e1"]), lw=0.6, color="tab:blue")
        row[0].set_ylabel(f"{run.name}\n|e1| = |xd - x1|")
        row[1].plot(t, run.trace["u"], lw=0.5, color="tab:red")
        row[1].set_ylabel("u")
        for ax in row:
            ax.grid(True, lw=0.3)
    axes[-1][0].set_xlabel("t [s]")
    axes[-1][1].set_xlabel("t [s]")
    fig.suptitle(f"{sim.scenario}: tracking error (log scale) and command of each law, "
                 "every sample drawn")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")

    print("| controller | law | " + " | ".join(METRICS) + " |")
    print("|---|---|" + "---|" * len(METRICS))
    for run in runs:
        cells = ["n/a" if run.metrics[m] is None else f"{run.metrics[m]:.4g}" for m in METRICS]
        print(f"| {run.name} | {run.law} | " + " | ".join(cells) + " |")
    if not sim.completed:
        print("some runs stopped early: " +
              ", ".join(f"{r.name} ({r.stopped})" for r in runs if not r.completed))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
