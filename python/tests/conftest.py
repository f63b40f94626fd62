"""Shared by the Python tests: where the command, the sources and the build are (CTest sets
them; python/CMakeLists.txt), and the command run in a temporary folder."""

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

SOURCE_DIR = Path(os.environ.get("ADRCSM_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SCENARIOS = SOURCE_DIR / "scenarios" / "paper"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("ADRCSM_CLI")
    if not path:
        pytest.fail("ADRCSM_CLI is not set: run the tests through CTest")
    return path


def run_cli(cli, *args, check=True):
    """Runs the adrcsm command; returns the completed process (text output)."""
    p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"adrcsm {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p


def read_trace_csv(path):
    """A trace CSV as {column: float64 array}, every value parsed exactly (shortest
    round-trip text)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}
