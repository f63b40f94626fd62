"""SlidingModeController from Python: a loop written here around the paper's nominal plant
gives the simulator's trace bit for bit; faults hold the command; reset() starts over."""

import math

import numpy as np
import pytest

import adrcsm

T = 1e-3


def nominal_rate(x1, x2, u, b):
    """The nominal plant (eq. 57): x1' = x2, x2' = sin(x1) + x2 + b u, in the order the
    simulator evaluates it (g = 0 is added)."""
    return x2 + 0.0, (math.sin(x1) + x2) + b * u


def rk4(x1, x2, u, b, h):
    k1 = nominal_rate(x1, x2, u, b)
    k2 = nominal_rate(x1 + 0.5 * h * k1[0], x2 + 0.5 * h * k1[1], u, b)
    k3 = nominal_rate(x1 + 0.5 * h * k2[0], x2 + 0.5 * h * k2[1], u, b)
    k4 = nominal_rate(x1 + h * k3[0], x2 + h * k3[1], u, b)
    return (x1 + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            x2 + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]))


def python_loop(ctl, n, b=1.0, x0=(0.0, 0.0)):
    """The documented sampled loop: sample, update, hold u over T with one RK4 step."""
    x1, x2 = x0
    us, e3_hats, x1s = [], [], []
    for k in range(n):
        t = k * T
        xd, xd_dot, xd_ddot = math.sin(t), math.cos(t), -math.sin(t)
        y_dot = x2 + 0.0
        u = ctl.update(xd, xd_dot, xd_ddot, x1, y_dot, T, e3_model=-(math.sin(x1) + x2))
        assert ctl.faults == 0
        us.append(u)
        e3_hats.append(ctl.state["e3_hat"])
        x1s.append(x1)
        x1, x2 = rk4(x1, x2, u, b, T)
    return np.array(us), np.array(e3_hats), np.array(x1s)


def scenario(law, observer, n, b=1.0, c1=10.0, u_max=None):
    ctl = {"name": "C", "c1": c1, "law": {"type": law.key, **law.params},
           "observer": {"type": observer.key, **observer.params}}
    if u_max is not None:
        ctl["u_max"] = u_max
    return {"name": "python-loop", "simulation": {"duration": n * T, "sample_time": T},
            "plant": {"model": "paper-nominal", "b": b},
            "reference": {"signal": "sine", "amplitude": 1.0, "omega": 1.0},
            "metrics": {"steady_window": n * T / 2}, "controller": [ctl]}


@pytest.mark.parametrize("law,observer,u_max", [
    (adrcsm.Brl(epsilon=30, a=0.5), adrcsm.Reso(omega0=10), None),
    (adrcsm.Sprl(epsilon=30, alpha=0.5, delta=0.5), adrcsm.Usde(k=0.05, method="zoh"), 40.0),
    (adrcsm.Crl(epsilon=20), adrcsm.Leso(omega0=30), None),
    (adrcsm.Prl(epsilon=30, alpha=0.5), adrcsm.ModelObserver(), None),
], ids=["brl-reso", "sprl-usde-zoh-saturated", "crl-leso", "prl-model"])
def test_a_python_loop_equals_the_simulators_loop_bit_for_bit(law, observer, u_max):
    n = 2000
    kw = {} if u_max is None else {"u_max": u_max}
    ctl = adrcsm.SlidingModeController(c1=10.0, b0=1.0, law=law, observer=observer, **kw)
    us, e3_hats, x1s = python_loop(ctl, n)
    run = adrcsm.simulate(scenario(law, observer, n, u_max=u_max)).controllers["C"]
    assert run.completed
    for name, ours in (("u", us), ("e3_hat", e3_hats), ("x1", x1s)):
        np.testing.assert_array_equal(ours.view(np.uint64), run.trace[name].view(np.uint64),
                                      err_msg=name)
    if u_max is not None:
        assert np.max(np.abs(us)) == u_max  # the saturation was reached and held


@pytest.mark.parametrize("sampled", [
    {"sampled_safe": True},
    {"sampled_safe": True, "kappa": 40.0, "layer": 0.01},
    {"sampled_safe": True, "layer": 0.01},
    {"sampled_safe": True, "kappa": 40.0},
    {"discretization": "implicit"},
], ids=["deadbeat", "kappa-layer", "layer-alone", "kappa-alone", "implicit"])
def test_the_sampled_forms_equal_the_simulators_bit_for_bit(sampled):
    # The controller's keywords are the scenario law table's keys, the rule included (kappa
    # = 5 c1 beside a layer alone, the layer inf beside kappa alone).
    n = 2000
    law, observer = adrcsm.Brl(epsilon=30, a=0.5), adrcsm.Reso(omega0=10)
    ctl = adrcsm.SlidingModeController(c1=10.0, law=law, observer=observer, **sampled)
    us, _, _ = python_loop(ctl, n)
    sc = scenario(law, observer, n)
    sc["controller"][0]["law"].update(sampled)
    run = adrcsm.simulate(sc).controllers["C"]
    np.testing.assert_array_equal(us.view(np.uint64), run.trace["u"].view(np.uint64))
    plain = python_loop(adrcsm.SlidingModeController(c1=10.0, law=law, observer=observer), n)[0]
    assert not np.array_equal(us, plain), "the sampled form changed nothing"
    expected = {"deadbeat": (50.0, 0.0), "kappa-layer": (40.0, 0.01), "layer-alone": (50.0, 0.01),
                "kappa-alone": (40.0, math.inf)}
    if ctl.sampled_safe:
        key = {(True, True): "kappa-layer", (False, True): "layer-alone",
               (True, False): "kappa-alone", (False, False): "deadbeat"}[
                   ("kappa" in sampled, "layer" in sampled)]
        assert (ctl.kappa, ctl.layer) == expected[key]
    else:
        assert ctl.discretization == "implicit"


@pytest.mark.parametrize("given,message", [
    ({"kappa": 50.0}, "SlidingModeController: kappa belongs to the sampled-safe cap: "
                      "pass sampled_safe=True with it"),
    ({"layer": 0.01}, "SlidingModeController: layer belongs to the sampled-safe cap: "
                      "pass sampled_safe=True with it"),
    ({"sampled_safe": True, "discretization": "implicit"},
     "SlidingModeController: choose one: sampled_safe=True (the cap) or "
     "discretization='implicit', which never crosses the surface by itself"),
    ({"sampled_safe": True, "layer": -1.0},
     "sampled law: layer = -1 is outside the allowed range [0, inf]"),
    ({"discretization": "backward"},
     "sampled law: discretization = 'backward' is not one of 'explicit', 'implicit'"),
], ids=["kappa-without-cap", "layer-without-cap", "cap-and-implicit", "bad-layer", "bad-choice"])
def test_the_sampled_forms_refuse_what_a_scenario_refuses(given, message):
    with pytest.raises(ValueError) as e:
        adrcsm.SlidingModeController(c1=10, law=adrcsm.Brl(), observer=adrcsm.Reso(omega0=10),
                                     **given)
    assert str(e.value) == message


def test_none_is_a_sampled_keyword_not_given():
    ok = adrcsm.SlidingModeController(c1=10, law=adrcsm.Brl(), observer=adrcsm.Reso(omega0=10),
                                      kappa=None, layer=None)
    assert not ok.sampled_safe and ok.discretization == "explicit"


def test_reset_starts_over_and_faults_hold_the_command():
    ctl = adrcsm.SlidingModeController(c1=10, law=adrcsm.Brl(epsilon=30), observer=adrcsm.Reso(omega0=10))
    first = [ctl.update(0.1 * k, 1.0, 0.0, 0.0, 0.0, T) for k in range(5)]
    held = ctl.update(0.0, 1.0, 0.0, float("nan"), 0.0, T)
    assert held == first[-1]
    assert ctl.faults == adrcsm.FAULT_MEASUREMENT
    assert ctl.update(0.0, 1.0, 0.0, 0.0, 0.0, -1.0) == first[-1]
    assert ctl.faults == adrcsm.FAULT_MEASUREMENT | adrcsm.FAULT_SAMPLE_TIME
    ctl.reset()
    assert ctl.faults == 0 and ctl.state["u"] == 0.0
    again = [ctl.update(0.1 * k, 1.0, 0.0, 0.0, 0.0, T) for k in range(5)]
    assert again == first


def test_controller_parameters_and_errors():
    ctl = adrcsm.SlidingModeController(c1=5, b0=2, u_max=10, law=adrcsm.Crl(),
                                       observer=adrcsm.Leso(omega0=20), sampled_safe=True)
    assert (ctl.c1, ctl.b0, ctl.u_max, ctl.sampled_safe, ctl.needs_rate) == (5, 2, 10, True, False)
    assert repr(ctl).startswith("SlidingModeController(c1=5.0, b0=2.0, u_max=10.0, law=Crl(")
    with pytest.raises(TypeError, match="missing required keyword argument 'c1'"):
        adrcsm.SlidingModeController(law=adrcsm.Crl(), observer=adrcsm.Reso(omega0=1))
    with pytest.raises(TypeError, match="missing required keyword argument 'omega0'"):
        adrcsm.Reso()
    with pytest.raises(ValueError) as e:
        adrcsm.SlidingModeController(c1=5, b0=0, law=adrcsm.Crl(), observer=adrcsm.Reso(omega0=1))
    assert str(e.value) == "controller: b0 = 0 is outside the allowed range finite and nonzero"
    with pytest.raises(TypeError, match="law must be one of adrcsm.LAWS"):
        adrcsm.SlidingModeController(c1=5, law=adrcsm.Reso(omega0=1), observer=adrcsm.Reso(omega0=1))
    with pytest.raises(ValueError) as e:
        adrcsm.Reso(omega0=10, method="rk4")
    assert str(e.value) == "RESO: method = 'rk4' is not one of 'euler', 'zoh'"
