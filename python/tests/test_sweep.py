"""sweep(): the command's sweep.csv and stats.json, the same for any number of threads, and
its errors."""

import json

import numpy as np
import pytest

import adrcsm
from conftest import SCENARIOS, run_cli

SETS = ["simulation.duration=1", "metrics.steady_window=0.5"]
GRID = ["controller.BRL.law.epsilon=50:100:3"]
VARY = ["plant.b=uniform(0.8,1.2)"]


def test_a_sweep_gives_the_commands_files(cli, tmp_path):
    path = SCENARIOS / "table2-sine.toml"
    args = ["sweep", path, "-o", tmp_path / "cli", "--no-figures", "--quiet", "--samples", 4,
            "--seed", 7]
    for s in SETS:
        args += ["--set", s]
    args += ["--grid", GRID[0], "--vary", VARY[0], "--controllers", "BRL,CRL"]
    run_cli(cli, *args)
    ours = adrcsm.sweep(path, grid=GRID, vary=VARY, samples=4, seed=7, sets=SETS,
                        controllers=["BRL,CRL"], out_dir=tmp_path / "py")
    assert ours.out_dir == tmp_path / "py" and ours.completed
    assert (tmp_path / "py" / "sweep.csv").read_text() == (tmp_path / "cli" / "sweep.csv").read_text()
    assert ours.stats == json.loads((tmp_path / "cli" / "stats.json").read_text())
    runs = ours.runs
    assert len(runs["run"]) == 3 * 4 * 2  # grid points x draws x controllers
    assert set(runs["controller"]) == {"BRL", "CRL"}
    assert runs["run"].dtype == np.int64 and runs["completed"].dtype == bool
    assert runs["itae"].dtype == np.float64 and np.all(np.isfinite(runs["itae"]))
    np.testing.assert_array_equal(np.unique(runs["controller.BRL.law.epsilon"]), [50, 75, 100])
    assert np.all((runs["plant.b"] >= 0.8) & (runs["plant.b"] <= 1.2))


def test_the_same_seed_gives_the_same_runs_on_any_number_of_threads():
    path = SCENARIOS / "table2-sine.toml"
    one = adrcsm.sweep(path, grid=GRID, vary=VARY, samples=3, sets=SETS, jobs=1)
    two = adrcsm.sweep(path, grid={"controller.BRL.law.epsilon": (50, 100, 3)}, vary=VARY,
                       samples=3, sets=SETS, jobs=2)
    assert one.out_dir is None
    for col, values in one.runs.items():
        if values.dtype == np.float64:
            np.testing.assert_array_equal(values.view(np.uint64), two.runs[col].view(np.uint64))
        else:
            np.testing.assert_array_equal(values, two.runs[col])


def test_bad_sweeps_raise_the_commands_message(cli, tmp_path):
    path = SCENARIOS / "table2-sine.toml"
    bad = "controller.BRL.law.epsilom=50:100:3"
    p = run_cli(cli, "sweep", path, "--grid", bad, "-o", tmp_path, "--quiet", check=False)
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        adrcsm.sweep(path, grid=[bad])
    assert str(e.value) == p.stderr.strip()
    assert "epsilom" in str(e.value)
    with pytest.raises(ValueError, match="nothing to sweep"):
        adrcsm.sweep(path)
    with pytest.raises(TypeError, match="not a string"):
        adrcsm.sweep(path, grid=GRID[0])


def test_sweep_arguments_in_their_python_forms():
    path = SCENARIOS / "table2-sine.toml"
    a = adrcsm.sweep(path, grid=GRID, sets={"simulation.duration": 1.0,
                                            "metrics.steady_window": 0.5,
                                            "metrics.window": [0.0, 1.0]},
                     metrics="itae", controllers="BRL")
    b = adrcsm.sweep(path, grid=GRID, sets=SETS + ["metrics.window=[0.0, 1.0]"],
                     metrics=["itae"], controllers=["BRL"])
    for col, values in a.runs.items():
        np.testing.assert_array_equal(values, b.runs[col])
    assert set(a.runs["controller"]) == {"BRL"} and "itae" in a.runs
    with pytest.raises(ValueError, match="integer count"):
        adrcsm.sweep(path, grid={"controller.BRL.law.epsilon": (50, 100, 2.7)})


def test_a_drawn_physical_parameter_is_another_plant_in_every_draw():
    # b = K / J: every draw of K is another input gain, so every run's iau differs.
    path = SCENARIOS.parent / "examples" / "dc-motor.toml"
    runs = adrcsm.sweep(path, vary=["plant.parameters.K=uniform(0.35,0.65)"], samples=5,
                        controllers=["BRL"],
                        sets=["simulation.duration=1", "metrics.steady_window=0.5"]).runs
    assert len(np.unique(runs["plant.parameters.K"])) == 5
    assert len(np.unique(runs["iau"])) == 5
    # A parameter no expression uses is refused with the command's words.
    with pytest.raises(ValueError) as e:
        adrcsm.sweep(path, grid=["plant.parameters.K=0.4:0.6:2"], sets=["plant.parameters.L=1"])
    assert str(e.value) == ("sweep: --set plant.parameters.L=1: plant.parameters.L: not used by any "
                            "expression of the plant (used: B, J, K, load)")


def test_jobs_outside_the_commands_range_are_refused(cli, tmp_path):
    # adrcsm sweep --jobs and adrcsm tune --jobs take 1 to 1024: the same range, the same words.
    path = SCENARIOS / "table2-sine.toml"
    for command, extra in (("sweep", []), ("tune", ["--free", "controller.BRL.c1=3:300",
                                                    "--objective", "itae"])):
        for jobs in (0, 1025, 10**6):
            p = run_cli(cli, command, path, *extra, "--jobs", jobs, check=False)
            assert p.returncode == 2
            message = p.stderr.splitlines()[0].replace("--jobs", "jobs")
            with pytest.raises(ValueError) as e:
                if command == "sweep":
                    adrcsm.sweep(path, grid=GRID, sets=SETS, jobs=jobs, out_dir=tmp_path / "s")
                else:
                    adrcsm.tune(path, {"controller.BRL.c1": (3, 300)}, "itae", controller="BRL",
                                sets=SETS, budget=2, jobs=jobs, out_dir=tmp_path / "t")
            assert str(e.value) == f"{command}: {message}"
            assert not (tmp_path / "s").exists() and not (tmp_path / "t").exists()
    # Past what a C++ int holds: the same ValueError, not a TypeError of the binding.
    with pytest.raises(ValueError, match=r"^sweep: jobs: Value 100000000000000000000 not in "
                                         r"range 1 to 1024$"):
        adrcsm.sweep(path, grid=GRID, sets=SETS, jobs=10**20)
