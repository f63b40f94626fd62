"""tune(): the command's tune.json and tuned.toml, the free keys as strings or a dict, an
infeasible tune reported, and its errors."""

import json

import numpy as np
import pytest

import adrcsm
from conftest import SCENARIOS, run_cli

FREE = ["controller.BRL.c1=3:300", "controller.BRL.law.epsilon=10:1000"]
SETS = ["simulation.duration=2"]


def test_a_tune_gives_the_commands_files(cli, tmp_path):
    path = SCENARIOS / "figs3-4-step.toml"
    args = ["tune", path, "--controller", "BRL", "--objective", "itae", "--constraint",
            "u_max_abs <= 1000", "--budget", 20, "-o", tmp_path / "cli", "--no-figures", "--quiet"]
    for f in FREE:
        args += ["--free", f]
    for s in SETS:
        args += ["--set", s]
    run_cli(cli, *args)
    ours = adrcsm.tune(path, {"controller.BRL.c1": (3, 300), "controller.BRL.law.epsilon": (10, 1000)},
                       "itae", constraints="u_max_abs <= 1000", controller="BRL", budget=20,
                       sets=SETS, out_dir=tmp_path / "py")
    for name in ("tune.json", "history.csv", "tuned.toml"):
        assert (tmp_path / "py" / name).read_text() == (tmp_path / "cli" / name).read_text(), name
    assert ours.feasible and ours.result == json.loads((tmp_path / "cli" / "tune.json").read_text())
    assert ours.best == ours.result["best"] and set(ours.best) == {k.split("=")[0] for k in FREE}
    assert ours.objective == min(e["objective"] for e in ours.result["history"] if e["feasible"])
    h = ours.history
    assert h["evaluation"].dtype == np.int64 and h["feasible"].dtype == bool
    assert h["stage"][0] == "scenario" and len(h["evaluation"]) == ours.result["evaluations"]
    np.testing.assert_array_equal(h["objective"][h["feasible"]].min(), ours.objective)
    assert ours.tuned_toml.startswith("# figs3-4-step.toml tuned by adrcsm tune")


def test_constraints_no_point_meets_give_feasible_false():
    out = adrcsm.tune(SCENARIOS / "figs3-4-step.toml", FREE[:1], "itae",
                      constraints=["u_max_abs <= 1e-9"], controller="BRL", budget=8, sets=SETS)
    assert not out.feasible and out.best is None and out.tuned_toml is None
    assert out.result["closest"].keys() == {"controller.BRL.c1"}


def test_bad_input_raises_value_error_with_the_commands_message():
    path = SCENARIOS / "figs3-4-step.toml"
    with pytest.raises(ValueError, match=r'^tune: --objective "itaee": unknown name "itaee" '
                                         r'\(did you mean "itae"\?\)'):
        adrcsm.tune(path, FREE, "itaee", controller="BRL", sets=SETS)
    # Free keys of two controllers name none of them (those of one would).
    with pytest.raises(ValueError, match=r"^tune: --controller: the scenario has 5 controllers .*"
                                         r"name the one to tune, or free keys of one of them$"):
        adrcsm.tune(path, ["controller.BRL.c1=3:300", "controller.CRL.c1=3:300"], "itae",
                    sets=SETS)
    with pytest.raises(ValueError, match=r"free controller.BRL.c1: expected \(lo, hi\)"):
        adrcsm.tune(path, {"controller.BRL.c1": 3}, "itae", controller="BRL")
