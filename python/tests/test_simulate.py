"""simulate(): the same traces and metrics as the command's files, to the last bit; a dict
scenario equal to its file; overrides, decimation, errors and concurrent calls."""

import functools
import json
import signal
import subprocess
import sys
import threading
import time
import tomllib

import numpy as np
import pytest

import adrcsm
from conftest import SCENARIOS, read_trace_csv, run_cli

COLUMNS = ["t", "x1", "x2", "xd", "e1", "e2", "s", "u", "e3_hat", "e3", "y_meas", "y_dot_meas",
           "u_applied"]


def bits(a):
    return np.asarray(a, dtype=np.float64).view(np.uint64)


def assert_same_run(a, b):
    """Two ControllerRuns with equal traces (bit for bit) and metrics."""
    assert a.completed == b.completed and a.channels.keys() == b.channels.keys()
    for name, ch in a.channels.items():
        for col in COLUMNS:
            np.testing.assert_array_equal(bits(ch.trace[col]), bits(b.channels[name].trace[col]))
        assert ch.metrics == b.channels[name].metrics


# 1.5 s of each (the metrics windows shortened with it).
SHORT = ["simulation.duration=1.5", "metrics.steady_window=0.5"]
SHORT_JOINTS = ["simulation.duration=1.5", "metrics.steady_window=0.5", "metrics.window=[0.5, 1.5]"]
QUICK = {"simulation.duration": 1.0, "metrics.steady_window": 0.5}


@pytest.mark.parametrize("scenario,overrides", [("table2-sine", SHORT),
                                                ("fig10-unmatched-sine", SHORT),
                                                ("table4-joints-crl-brl", SHORT_JOINTS)])
def test_arrays_and_metrics_equal_the_commands_files(cli, tmp_path, scenario, overrides):
    path = SCENARIOS / f"{scenario}.toml"
    run_cli(cli, "run", path, "-o", tmp_path, "--no-figures", "--quiet", *(
        a for o in overrides for a in ("--set", o)))
    sim = adrcsm.simulate(path, overrides)
    files = json.loads((tmp_path / "metrics.json").read_text())
    assert sim.scenario == files["scenario"] and sim.band == files["band"]
    assert list(sim.controllers) == [c["name"] for c in files["controllers"]]
    for c in files["controllers"]:
        run = sim.controllers[c["name"]]
        assert (run.law, run.observer, run.completed) == (c["law"], c["observer"], c["completed"])
        assert run.metrics == c["metrics"]
        channels = c.get("channels", [{"name": "", "metrics": c["metrics"]}])
        assert list(run.channels) == [ch["name"] for ch in channels]
        for ch in channels:
            stem = c["name"] + (f"-{ch['name']}" if ch["name"] else "")
            csv = read_trace_csv(tmp_path / f"trace-{stem}.csv")
            assert list(csv) == COLUMNS
            trace = run.channels[ch["name"]].trace
            assert list(trace) == COLUMNS
            for col in COLUMNS:
                assert trace[col].dtype == np.float64
                np.testing.assert_array_equal(bits(trace[col]), bits(csv[col]), err_msg=col)
            assert run.channels[ch["name"]].metrics == ch["metrics"]


def test_a_dict_scenario_runs_as_its_file():
    path = SCENARIOS / "fig10-unmatched-sine.toml"
    with open(path, "rb") as f:
        d = tomllib.load(f)
    d["simulation"]["duration"] = 1.0
    d["metrics"]["steady_window"] = 0.5
    from_dict = adrcsm.simulate(d)
    from_file = adrcsm.simulate(path, QUICK)
    assert list(from_dict.controllers) == list(from_file.controllers)
    for name in from_file.controllers:
        assert_same_run(from_dict.controllers[name], from_file.controllers[name])
    # to_toml() is the text simulate() reads: it parses back to the same dict.
    assert tomllib.loads(adrcsm.to_toml(d)) == d


def test_overrides_as_strings_or_a_dict_are_the_same_edit():
    path = SCENARIOS / "table2-sine.toml"
    as_list = adrcsm.simulate(path, ["simulation.duration=0.5", "metrics.steady_window=0.5",
                                     "controller.BRL.law.epsilon=50"])
    as_dict = adrcsm.simulate(path, {"simulation.duration": 0.5, "metrics.steady_window": 0.5,
                                     "controller.BRL.law.epsilon": 50})
    nominal = adrcsm.simulate(path, {"simulation.duration": 0.5, "metrics.steady_window": 0.5})
    assert_same_run(as_list.controllers["BRL"], as_dict.controllers["BRL"])
    assert len(as_list.controllers["BRL"].trace["t"]) == 500
    assert not np.array_equal(as_list.controllers["BRL"].trace["u"],
                              nominal.controllers["BRL"].trace["u"])
    assert_same_run(as_list.controllers["CRL"], nominal.controllers["CRL"])


def test_decimate_keeps_every_nth_row_and_the_metrics_of_every_sample(cli, tmp_path):
    path = SCENARIOS / "table2-sine.toml"
    full = adrcsm.simulate(path, QUICK)
    every7 = adrcsm.simulate(path, QUICK, decimate=7)
    run_cli(cli, "run", path, "-o", tmp_path, "--no-figures", "--quiet", "--decimate", 7,
            *(a for k, v in QUICK.items() for a in ("--set", f"{k}={v}")))
    csv = read_trace_csv(tmp_path / "trace-BRL.csv")
    for col in COLUMNS:
        np.testing.assert_array_equal(bits(every7.controllers["BRL"].trace[col]), bits(csv[col]))
    for name, run in full.controllers.items():
        for col in COLUMNS:
            np.testing.assert_array_equal(every7.controllers[name].trace[col], run.trace[col][::7])
        assert every7.controllers[name].metrics == run.metrics


def test_scenario_errors_raise_the_text_of_adrcsm_check(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    text = (SCENARIOS / "table2-sine.toml").read_text().replace("sample_time = 0.001",
                                                                "sampel_time = 0.001")
    bad.write_text(text)
    check = run_cli(cli, "check", bad, check=False)
    assert check.returncode == 2
    with pytest.raises(ValueError) as e:
        adrcsm.simulate(bad)
    assert str(e.value) == check.stderr.strip()
    assert "sampel_time" in str(e.value) and str(bad) in str(e.value)
    good = SCENARIOS / "table2-sine.toml"
    check = run_cli(cli, "check", good, "--set", "controller.BRL.law.a=-1", check=False)
    assert check.returncode == 2
    with pytest.raises(ValueError) as e:
        adrcsm.simulate(good, ["controller.BRL.law.a=-1"])
    assert str(e.value) == check.stderr.strip()
    with pytest.raises(ValueError, match="cannot read"):
        adrcsm.simulate(tmp_path / "missing.toml")
    with pytest.raises(TypeError, match="is not a TOML value"):
        adrcsm.simulate({"name": "x", "plant": {"b": object()}})
    with pytest.raises(ValueError, match=r"a \[reaching\] scenario; simulate\(\) runs closed loops"):
        adrcsm.simulate(SCENARIOS / "fig2-reaching-laws.toml")


def test_a_run_that_stops_early_keeps_what_it_computed():
    sim = adrcsm.simulate(SCENARIOS / "table2-sine.toml",
                          {**QUICK, "controller.BRL.b0": -1.0})
    brl = sim.controllers["BRL"]
    assert not brl.completed and not sim.completed
    assert brl.reason == "state-bound" and "bound" in brl.stopped
    assert 0 < len(brl.trace["t"]) < 1000
    assert brl.trace["t"][-1] == pytest.approx((len(brl.trace["t"]) - 1) * 1e-3)
    assert sim.controllers["CRL"].completed and sim.controllers["CRL"].stopped is None


def test_concurrent_calls_give_the_sequential_results():
    path = SCENARIOS / "fig10-unmatched-sine.toml"
    cases = [{**QUICK, "controller.BRL-RESO.law.epsilon": 20.0 + k} for k in range(4)]
    sequential = [adrcsm.simulate(path, c) for c in cases]
    results = [None] * len(cases)

    def work(k):
        results[k] = adrcsm.simulate(path, cases[k])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(cases))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for seq, par in zip(sequential, results):
        for name in seq.controllers:
            assert_same_run(seq.controllers[name], par.controllers[name])


def test_dict_values_keep_their_types():
    path = SCENARIOS / "table2-sine.toml"
    # Strings stay strings (quoted for --set), lists become arrays, numpy numbers their kind.
    a = adrcsm.simulate(path, {**QUICK, "name": "2024", "simulation.substeps": np.int64(2),
                               "metrics.window": [0.0, np.float64(0.5)]})
    b = adrcsm.simulate(path, [*[f"{k}={v}" for k, v in QUICK.items()], 'name="2024"',
                               "simulation.substeps=2", "metrics.window=[0.0, 0.5]"])
    assert a.scenario == b.scenario == "2024"
    for name in a.controllers:
        assert_same_run(a.controllers[name], b.controllers[name])
    assert "substeps = 2\n" in adrcsm.to_toml({"simulation": {"substeps": np.int64(2)}})
    assert "flag = true\n" in adrcsm.to_toml({"flag": np.bool_(True)})


def nested(depth, key="a"):
    """{key: {key: ... {}}}, `depth` dicts below the top level, built without recursion."""
    top = inner = {}
    for _ in range(depth):
        inner[key] = {}
        inner = inner[key]
    return top


def test_a_dict_deeper_than_the_scenario_readers_limit_is_refused_with_its_key_path():
    # scenario::kMaxNesting = 64 levels of tables and arrays, as the text reader counts them:
    # 64 dicts below the top level are the header [a.a. ... .a] of 64 parts, which it takes.
    text = adrcsm.to_toml(nested(64))
    assert "[" + ".".join(["a"] * 64) + "]" in text
    with pytest.raises(ValueError) as e:  # the reader's next word is the unknown key, not depth
        adrcsm.simulate(nested(64))
    assert "nested more than" not in str(e.value)
    limit = ("nested more than 64 levels deep; allowed: at most 64 levels of tables and arrays "
             "(each part of a dotted key or header is one) (does it contain itself?)")
    for depth in (65, 100_000):
        for call in (adrcsm.to_toml, adrcsm.simulate):
            with pytest.raises(ValueError) as e:
                call(nested(depth, "b"))
            assert str(e.value) == "scenario dict: " + ".".join(["b"] * 65) + ": " + limit
    # Lists count as the text's arrays do, and a path names their indices.
    with pytest.raises(ValueError) as e:
        adrcsm.to_toml({"plant": {"b": functools.reduce(lambda x, _: [x], range(64), 1.0)}})
    assert str(e.value) == "scenario dict: plant.b" + "[0]" * 63 + ": " + limit
    within = {"plant": {"b": functools.reduce(lambda x, _: [x], range(63), 1.0)}}
    assert tomllib.loads(adrcsm.to_toml(within)) == within
    with pytest.raises(ValueError) as e:  # plant.b is no such list, but not too deep
        adrcsm.simulate(within)
    assert "nested more than" not in str(e.value)
    d = {"name": "x"}
    d["self"] = d
    with pytest.raises(ValueError, match=r"^scenario dict: self\.self\..*: nested more than 64"):
        adrcsm.to_toml(d)
    loop = []
    loop.append(loop)
    with pytest.raises(ValueError, match=r"^scenario dict: plant\.b\[0\]\[0\].*contain itself"):
        adrcsm.simulate({"name": "x", "plant": {"b": loop}})


def test_values_that_are_not_toml_raise_type_errors():
    with pytest.raises(TypeError, match="does not fit TOML's 64-bit integers"):
        adrcsm.to_toml({"a": 2**70})
    path = SCENARIOS / "table2-sine.toml"
    with pytest.raises(TypeError, match="None is not a value"):
        adrcsm.simulate(path, {"simulation.duration": None})
    with pytest.raises(TypeError, match="a dict is not a value"):
        adrcsm.simulate(path, {"simulation": {"duration": 1.0}})
    with pytest.raises(TypeError, match="'key=value' strings, not of int"):
        adrcsm.simulate(path, [1, 2])
    with pytest.raises(TypeError, match="overrides must be"):
        adrcsm.simulate(path, "simulation.duration=1")


def test_an_override_of_a_parameter_no_expression_uses_is_refused():
    path = SCENARIOS.parent / "examples" / "dc-motor.toml"
    with pytest.raises(ValueError) as e:
        adrcsm.simulate(path, overrides=["plant.parameters.L=1"])
    assert str(e.value).endswith(
        "plant.parameters.L: not used by any expression of the plant (used: B, J, K, load)")
    # A drawn K reaches b = K / J: the command's integral scales as 1 / b.
    lo = adrcsm.simulate(path, overrides={"plant.parameters.K": 0.35, "simulation.duration": 1})
    hi = adrcsm.simulate(path, overrides={"plant.parameters.K": 0.65, "simulation.duration": 1})
    assert lo.controllers["BRL"].metrics["iau"] > hi.controllers["BRL"].metrics["iau"]


def test_traces_larger_than_max_trace_bytes_are_refused_before_the_run():
    path = SCENARIOS / "table2-sine.toml"  # 5 controllers of one channel, T = 1 ms
    # 10^7 samples: 5 x 10^7 rows of 13 doubles, 5.2 GB, over the default 1 GiB.
    with pytest.raises(ValueError) as e:
        adrcsm.simulate(path, {"simulation.duration": 1e4})
    assert str(e.value) == (
        "simulate: the traces would take 5200000000 bytes (10000000 rows of 10000000 samples "
        "with decimate=1, x 13 columns x 8 bytes x 5 controller channels), more than "
        "max_trace_bytes = 1073741824; decimate=5 keeps a trace that fits (every sample still "
        "goes into the metrics), or raise max_trace_bytes (None: no limit)")
    assert adrcsm.MAX_TRACE_BYTES == 2**30
    # The decimate it names fits, one less does not; the bytes are what the arrays take.
    quick = {"simulation.duration": 1.0, "metrics.steady_window": 0.5}  # 1000 samples
    row = 5 * 13 * 8
    with pytest.raises(ValueError, match=r"^simulate: the traces would take 520000 bytes .* "
                                         r"more than max_trace_bytes = 100000; decimate=6 keeps"):
        adrcsm.simulate(path, quick, max_trace_bytes=100_000)
    with pytest.raises(ValueError, match=r"take 86840 bytes \(167 rows of 1000 samples "
                                         r"with decimate=6.*= 86839; decimate=7 keeps"):
        adrcsm.simulate(path, quick, decimate=6, max_trace_bytes=167 * row - 1)
    sim = adrcsm.simulate(path, quick, decimate=6, max_trace_bytes=167 * row)
    assert sum(a.nbytes for c in sim.controllers.values() for a in c.trace.values()) == 167 * row
    assert adrcsm.simulate(path, quick, max_trace_bytes=None).completed
    with pytest.raises(ValueError, match=r"max_trace_bytes = 0; raise max_trace_bytes"):
        adrcsm.simulate(path, quick, max_trace_bytes=0)
    # Each channel of a joint pair is a trace of its own (3 controllers x 2 joints).
    with pytest.raises(ValueError, match=r"\(75398 rows of 75398 samples with decimate=1, x 13 "
                                         r"columns x 8 bytes x 6 controller channels\)"):
        adrcsm.simulate(SCENARIOS / "table4-joints-crl-brl.toml", max_trace_bytes=1000)
    with pytest.raises(ValueError, match="max_trace_bytes must be >= 0"):
        adrcsm.simulate(path, quick, max_trace_bytes=-1)
    with pytest.raises(TypeError, match="max_trace_bytes must be an int or None"):
        adrcsm.simulate(path, quick, max_trace_bytes=1e9)


INTERRUPTED_CHILD = r"""
import sys
import adrcsm
path, quick = sys.argv[1], {"simulation.duration": 1.0, "metrics.steady_window": 0.5}
print("started", flush=True)
try:
    # 10^8 samples of five controllers (minutes), 100 rows kept of each.
    adrcsm.simulate(path, {"simulation.duration": 1e5}, decimate=10**6)
    print("returned", flush=True)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    print("afterwards", adrcsm.simulate(path, quick).completed, flush=True)
"""


def test_ctrl_c_interrupts_a_long_simulation():
    p = subprocess.Popen([sys.executable, "-c", INTERRUPTED_CHILD,
                          str(SCENARIOS / "table2-sine.toml")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline() == "started\n"
        time.sleep(1.0)  # inside simulate(), in its C++ loop
        p.send_signal(signal.SIGINT)
        # A generous bound: without the check, the run went on for minutes.
        out, err = p.communicate(timeout=30)
    finally:
        p.kill()
        p.wait()
    assert out == "KeyboardInterrupt\nafterwards True\n", err
    assert p.returncode == 0, err
