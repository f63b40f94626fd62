"""examples/python/compare_laws.py writes its PNG and prints the metrics of every law, the
values simulate() gives."""

import os
import subprocess
import sys

import adrcsm
from conftest import SCENARIOS, SOURCE_DIR


def test_compare_laws_writes_the_figure_and_the_table(tmp_path):
    png = tmp_path / "laws.png"
    p = subprocess.run([os.environ.get("ADRCSM_PYTHON", sys.executable),
                        str(SOURCE_DIR / "examples" / "python" / "compare_laws.py"), "-o", str(png)],
                       capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000
    sim = adrcsm.simulate(SCENARIOS / "table2-sine.toml")
    lines = p.stdout.splitlines()
    for name, run in sim.controllers.items():
        row = next(line for line in lines if line.startswith(f"| {name} |"))
        assert f"| {run.metrics['itae']:.4g} |" in row
