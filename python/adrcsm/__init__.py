"""adrcsm: active disturbance rejection control with sliding modes and the brachistochrone
reaching law, from Python with numpy arrays.

The laws (``LAWS``: Crl, Prl, Erl, Sprl, Dhrl, Brl, Gao), the observers (``OBSERVERS``),
``SlidingModeController`` and ``simulate()`` come from the same C++ core and simulator as
the ``adrcsm`` command. docs/python.md documents them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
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

    ``trace`` maps each column of the trace CSV (t, x1, x2, xd, e1, e2, s, u, e3_hat, e3) to
    a numpy array; ``metrics`` has metrics.json's keys (None where a metric is undefined).
    On a multi-channel plant (the joint pair) they are the first channel's, and
    ``channels`` holds every channel by name.
    """

    name: str
    law: str
    observer: str
    sampled_safe: bool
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


def simulate(scenario, overrides=None, decimate: int = 1) -> Simulation:
    """Runs every controller of a closed-loop scenario, in memory.

    scenario: a path to a scenario file, or a dict with the file's structure (controllers
    as a list under "controller"). overrides: "key=value" strings as ``adrcsm run --set``
    takes them, or a dict {key: value}. decimate: keep every decimate-th trace row (the
    metrics use every sample). Scenario errors raise ValueError with the FILE:LINE text of
    ``adrcsm check``. The GIL is released while the simulation runs.
    """
    raw = _core._simulate(scenario, overrides, decimate)
    controllers: Dict[str, ControllerRun] = {}
    for c in raw["controllers"]:
        run = ControllerRun(
            name=c["name"],
            law=c["law"],
            observer=c["observer"],
            sampled_safe=c["sampled_safe"],
            completed=c["completed"],
            stopped=c["stopped"],
            reason=c["reason"],
        )
        for ch in c["channels"]:
            run.channels[ch["name"]] = ChannelRun(ch["name"], ch["trace"], ch["metrics"])
        controllers[run.name] = run
    return Simulation(raw["scenario"], raw["band"], controllers)
