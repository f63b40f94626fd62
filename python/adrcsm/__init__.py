"""adrcsm: active disturbance rejection control with sliding modes and the brachistochrone
reaching law, from Python with numpy arrays.

The laws (``LAWS``: one class per law of the core, e.g. Brl), the observers (``OBSERVERS``),
``SlidingModeController`` and ``simulate()`` come from the same C++ core and simulator as
the ``adrcsm`` command. docs/python.md documents them.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from . import _core
from ._core import *  # noqa: F401,F403  (the laws, observers, controller and constants)
from ._core import LAWS, OBSERVERS, brl_constant, numeric_reaching_time, to_toml

__all__ = [c.__name__ for c in LAWS + OBSERVERS] + [
    "LAWS",
    "OBSERVERS",
    "SlidingModeController",
    "brl_constant",
    "numeric_reaching_time",
    "simulate",
    "MAX_TRACE_BYTES",
    "sweep",
    "Sweep",
    "tune",
    "Tune",
    "to_toml",
    "Simulation",
    "ControllerRun",
    "ChannelRun",
    "FAULT_MEASUREMENT",
    "FAULT_REFERENCE",
    "FAULT_SAMPLE_TIME",
    "FAULT_ESTIMATE",
    "FAULT_OBSERVER_RESTART",
]


@dataclass
class ChannelRun:
    """One channel of a controller's run: its trace and metrics."""

    name: str
    trace: Dict[str, np.ndarray]
    metrics: Dict[str, Any]


@dataclass
class ControllerRun:
    """One controller of a scenario, as metrics.json and its trace CSV record it.

    ``trace`` maps each column of the trace CSV (t, x1, x2, xd, e1, e2, s, u, e3_hat, e3,
    y_meas, y_dot_meas, u_applied: docs/simulation.md) to a numpy array; ``metrics`` has metrics.json's keys (None where a metric is undefined).
    On a multi-channel plant (the joint pair) they are the first channel's, and
    ``channels`` holds every channel by name.
    """

    name: str
    law: str
    observer: str
    sampled_safe: bool
    kappa: float  # the cap's slope limit [1/s] as resolved (inf for a law without the cap)
    layer: float  # where it acts, |s| <= layer [unit of s]; 0 or kappa = inf: the deadbeat cap
    discretization: str  # "explicit" or "implicit"
    completed: bool
    stopped: Optional[str]
    reason: str
    channels: Dict[str, ChannelRun] = field(default_factory=dict)

    @property
    def trace(self) -> Dict[str, np.ndarray]:
        return next(iter(self.channels.values())).trace

    @property
    def metrics(self) -> Dict[str, Any]:
        return next(iter(self.channels.values())).metrics


@dataclass
class Simulation:
    """What simulate() returns: every controller's run by name."""

    scenario: str
    band: Optional[float]
    controllers: Dict[str, ControllerRun]

    @property
    def completed(self) -> bool:
        """Whether every controller's run reached the end."""
        return all(c.completed for c in self.controllers.values())


MAX_TRACE_BYTES = 2**30
"""simulate()'s default max_trace_bytes: 1 GiB of traces (about 10^7 rows of one controller)."""


def simulate(scenario, overrides=None, decimate: int = 1,
             max_trace_bytes: Optional[int] = MAX_TRACE_BYTES) -> Simulation:
    """Runs every controller of a closed-loop scenario, in memory.

    scenario: a path to a scenario file, or a dict with the file's structure (controllers
    as a list under "controller"). overrides: "key=value" strings as ``adrcsm run --set``
    takes them, or a dict {key: value}. decimate: keep every decimate-th trace row (the
    metrics use every sample). max_trace_bytes: traces that would take more (13 columns of
    8 bytes a kept row, for every controller and channel) raise ValueError before the run,
    naming the samples, the bytes and the decimate that fits; None: no limit. Scenario
    errors raise ValueError with the FILE:LINE text of ``adrcsm check``. The GIL is
    released while the simulation runs; on the main thread Ctrl-C stops it with
    KeyboardInterrupt (signals are checked every 16384 trace rows).
    """
    raw = _core._simulate(scenario, overrides, decimate, max_trace_bytes)
    controllers: Dict[str, ControllerRun] = {}
    for c in raw["controllers"]:
        run = ControllerRun(
            name=c["name"],
            law=c["law"],
            observer=c["observer"],
            sampled_safe=c["sampled_safe"],
            kappa=c["kappa"],
            layer=c["layer"],
            discretization=c["discretization"],
            completed=c["completed"],
            stopped=c["stopped"],
            reason=c["reason"],
        )
        for ch in c["channels"]:
            run.channels[ch["name"]] = ChannelRun(ch["name"], ch["trace"], ch["metrics"])
        controllers[run.name] = run
    return Simulation(raw["scenario"], raw["band"], controllers)


@dataclass
class Sweep:
    """What sweep() returns.

    ``runs`` holds sweep.csv as {column: numpy array}, one row per run, controller and
    channel: floats for the swept keys and the metrics (nan where a metric is undefined),
    ``run`` as integers, ``completed`` as booleans, the rest (controller, channel, reason)
    as strings. ``stats`` is stats.json as a dict. ``out_dir`` is where the files are, or
    None when they went to a temporary folder that is gone.
    """

    runs: Dict[str, np.ndarray]
    stats: Dict[str, Any]
    out_dir: Optional[Path]

    @property
    def completed(self) -> bool:
        """Whether every run reached the end."""
        return bool(np.all(self.runs["completed"]))


_TEXT_COLUMNS = ("controller", "channel", "reason", "stage")


def _read_sweep_csv(path: Path) -> Dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out: Dict[str, np.ndarray] = {}
    for i, name in enumerate(header):
        values = [r[i] for r in body]
        if name in ("run", "evaluation", "failed_draws"):
            out[name] = np.array([int(v) for v in values], dtype=np.int64)
        elif name in ("completed", "feasible"):
            out[name] = np.array([v == "true" for v in values], dtype=bool)
        elif name in _TEXT_COLUMNS:
            out[name] = np.array(values, dtype=str)
        else:
            out[name] = np.array([float(v) if v else np.nan for v in values], dtype=np.float64)
    return out


def _specs(given, form: str, grid: bool = False) -> List[str]:
    """KEY=... strings from a list of them or a dict {key: value}; a grid's dict value may
    be a (start, stop, count) tuple."""
    if given is None:
        return []
    if isinstance(given, str):
        raise TypeError(f"expected a list of '{form}' strings or a dict, not a string")
    if isinstance(given, dict):
        out = []
        for key, value in given.items():
            if grid and isinstance(value, (tuple, list)):
                if len(value) != 3 or int(value[2]) != value[2]:
                    raise ValueError(f"grid {key}: expected (start, stop, count) with an integer "
                                     f"count, got {value!r}")
                value = f"{float(value[0])!r}:{float(value[1])!r}:{int(value[2])}"
            out.append(f"{key}={value}")
        return out
    return [str(g) for g in given]


def _scenario_file(scenario, tmp: Path) -> Path:
    """The path of a scenario file, or of a dict scenario written as TOML into tmp."""
    if isinstance(scenario, dict):
        path = tmp / "scenario.toml"
        path.write_text(to_toml(scenario))
        return path
    return Path(os.fsdecode(scenario))


def _names(given) -> List[str]:
    """A name, a comma-separated list of names or a list of them."""
    if given is None:
        return []
    if isinstance(given, str):
        return [given]
    return [str(g) for g in given]


def _jobs(command: str, jobs) -> int:
    """jobs as an int, refused as ``adrcsm sweep --jobs`` and ``adrcsm tune --jobs`` refuse
    it outside 1 to 1024 (before a C++ int could not hold it)."""
    jobs = int(jobs)
    if not 1 <= jobs <= _core._MAX_JOBS:
        raise ValueError(f"{command}: jobs: Value {jobs} not in range 1 to {_core._MAX_JOBS}")
    return jobs


def sweep(scenario, grid=None, vary=None, samples: int = 0, seed: int = 1, jobs: int = 1,
          sets=None, metrics=None, controllers=None, out_dir=None, figures: bool = False,
          log: bool = False) -> Sweep:
    """Runs a scenario over a grid and/or Monte Carlo draws, as ``adrcsm sweep`` does.

    grid: "KEY=START:STOP:COUNT" strings, or {key: (start, stop, count)}; vary:
    "KEY=uniform(A,B)" / "KEY=normal(MEAN,SD)" strings, or {key: "normal(0,1)"}, with
    samples draws per grid point; sets: overrides for every run (as simulate()'s); metrics,
    controllers: a name, a comma-separated list or a list of names, as --metric and
    --controllers take them. A dict scenario is written to a temporary file first, which its
    errors name. The runs go on `jobs` threads, 1 to 1024 as ``--jobs`` takes them; the
    results are the same for any jobs. out_dir keeps the files (sweep.csv,
    stats.json, summary.md and, with figures=True, the figures); without it they go to a
    temporary folder. Bad input raises ValueError with the command's message.
    """
    with tempfile.TemporaryDirectory(prefix="adrcsm-sweep-") as tmp:
        path = _scenario_file(scenario, Path(tmp))
        target = Path(out_dir) if out_dir is not None else Path(tmp) / "sweep"
        _core._sweep(str(path), sets, _specs(grid, "KEY=START:STOP:COUNT", grid=True),
                     _specs(vary, "KEY=DIST"), int(samples), int(seed), _jobs("sweep", jobs), str(target),
                     _names(metrics), _names(controllers), bool(figures), bool(log))
        runs = _read_sweep_csv(target / "sweep.csv")
        stats = json.loads((target / "stats.json").read_text())
    return Sweep(runs, stats, Path(out_dir) if out_dir is not None else None)


@dataclass
class Tune:
    """What tune() returns.

    ``best`` maps each free key to its tuned value (None when no evaluation met every
    constraint; ``result["closest"]`` then holds the least violating values); ``objective``
    is its objective. ``result`` is tune.json as a dict (the history of every evaluation,
    the constraints' g, the metrics of the scenario's and the tuned point); ``history``
    holds history.csv as {column: numpy array}; ``tuned_toml`` is the text of tuned.toml
    (None when infeasible). ``out_dir`` is where the files are, or None.
    """

    best: Optional[Dict[str, float]]
    objective: Optional[float]
    feasible: bool
    result: Dict[str, Any]
    history: Dict[str, np.ndarray]
    tuned_toml: Optional[str]
    out_dir: Optional[Path]


def _free_specs(free) -> List[str]:
    """KEY=LO:HI strings from a list of them or a dict {key: (lo, hi)} or (lo, hi, "log")."""
    if isinstance(free, dict):
        out = []
        for key, value in free.items():
            if not isinstance(value, (tuple, list)) or len(value) not in (2, 3):
                raise ValueError(f"free {key}: expected (lo, hi) or (lo, hi, 'log'|'linear'), "
                                 f"got {value!r}")
            spec = f"{key}={float(value[0])!r}:{float(value[1])!r}"
            out.append(spec + (f":{value[2]}" if len(value) == 3 else ""))
        return out
    return _specs(free, "KEY=LO:HI")


def tune(scenario, free, objective: str, constraints=None, controller: Optional[str] = None,
         vary=None, samples: int = 0, statistic: Optional[str] = None, budget: int = 100,
         seed: int = 1, jobs: int = 1, sets=None, out_dir=None, figures: bool = False) -> Tune:
    """Finds the values of the free keys that minimise `objective`, as ``adrcsm tune`` does.

    free: "KEY=LO:HI[:log|:linear]" strings, or {key: (lo, hi)} / {key: (lo, hi, "log")};
    objective: a formula in the metric names ("itae + 1e-4*tv_u"); constraints: a string or
    a list of "LHS <= RHS" / "LHS >= RHS"; vary and samples: Monte Carlo draws per
    evaluation (the same draws for each), reduced by statistic ("mean", "p95", "max"), on
    `jobs` threads (1 to 1024); sets: overrides for every run (as simulate()'s). A dict scenario is written to a
    temporary file first. out_dir keeps the files (tune.json, history.csv, summary.md,
    tuned.toml, tuned/ and, with figures=True, the figures). Bad input raises ValueError with
    the command's message; constraints no evaluation meets give feasible=False.
    docs/tuning.md describes the method.
    """
    if isinstance(constraints, str):
        constraints = [constraints]
    with tempfile.TemporaryDirectory(prefix="adrcsm-tune-") as tmp:
        path = _scenario_file(scenario, Path(tmp))
        target = Path(out_dir) if out_dir is not None else Path(tmp) / "tune"
        code = _core._tune(str(path), _free_specs(free), str(objective),
                           [str(c) for c in (constraints or [])], controller or "", sets,
                           _specs(vary, "KEY=DIST"), int(samples), statistic or "", int(budget),
                           int(seed), _jobs("tune", jobs), str(target), bool(figures))
        result = json.loads((target / "tune.json").read_text())
        if code != 0 and result["feasible"]:
            warnings.warn("tune: an output failed (the tuned run stopped early or a figure "
                          "failed); the command's message is on stderr", RuntimeWarning)
        history = _read_sweep_csv(target / "history.csv")
        tuned = target / "tuned.toml"
        tuned_toml = tuned.read_text() if tuned.exists() else None
    return Tune(result["best"], result["objective"]["value"], bool(result["feasible"]), result,
                history, tuned_toml, Path(out_dir) if out_dir is not None else None)
