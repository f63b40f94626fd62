"""The install route of docs/python.md: `cmake --install BUILD --component python --prefix
VENV` puts the package into a fresh virtual environment, which imports it with no
PYTHONPATH."""

import os
import subprocess
import sys

import pytest


def test_cmake_install_into_a_fresh_venv(tmp_path):
    build = os.environ.get("ADRCSM_BUILD_DIR")
    cmake = os.environ.get("ADRCSM_CMAKE", "cmake")
    python = os.environ.get("ADRCSM_PYTHON", sys.executable)
    if not build:
        pytest.fail("ADRCSM_BUILD_DIR is not set: run the tests through CTest")
    venv = tmp_path / "venv"
    # numpy comes from Debian's python3-numpy: the venv sees the system's packages.
    subprocess.run([python, "-m", "venv", "--without-pip", "--system-site-packages", str(venv)],
                   check=True)
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(venv)],
                   check=True, capture_output=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    code = "import adrcsm; print(adrcsm.__file__); print(adrcsm.Brl(epsilon=2.0)(2.0))"
    p = subprocess.run([str(venv / "bin" / "python"), "-c", code], cwd=tmp_path, env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    where, value = p.stdout.split()
    assert where.startswith(str(venv)), where
    assert float(value) == pytest.approx(-2.0 * 3.141592653589793 / 2 * 2.0)
