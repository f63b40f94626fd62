"""The reaching laws from Python: vectorised calls against the scalar core, against the laws'
formulas written here, the closed-form reaching times against numeric integration, and the
parameter errors."""

import json
import math

import numpy as np
import pytest

import adrcsm
from conftest import run_cli

S = np.concatenate([
    [0.0, -0.0, 5e-324, -5e-324, 1e-300, 1e-12, -1e-12, 0.999, 1.0, 1.001, 2.0, 6.0, -6.0, 1e6, -1e6],
    np.linspace(-3.0, 3.0, 601),
])


@pytest.mark.parametrize("law_class", adrcsm.LAWS, ids=lambda c: c.__name__)
def test_the_vectorised_law_equals_the_scalar_law_bit_for_bit(law_class):
    law = law_class()
    v = law(S)
    assert isinstance(v, np.ndarray) and v.shape == S.shape and v.dtype == np.float64
    scalar = np.array([law(float(s)) for s in S])
    assert isinstance(law(0.5), float)
    np.testing.assert_array_equal(v.view(np.uint64), scalar.view(np.uint64))
    # Any shape and any array-like: the same values.
    np.testing.assert_array_equal(law(S.reshape(8, -1)), v.reshape(8, -1))
    np.testing.assert_array_equal(law(list(S[:10])), v[:10])
    np.testing.assert_array_equal(law(np.asarray(S[:10], dtype=np.float32)),
                                  law(S[:10].astype(np.float32).astype(np.float64)))


@pytest.mark.parametrize("law_class", adrcsm.LAWS, ids=lambda c: c.__name__)
def test_every_law_is_odd_and_drives_s_to_the_surface(law_class):
    law = law_class()
    s = S[S != 0.0]
    np.testing.assert_array_equal(law(-s), -law(s))
    # s s' < 0 (by signs: the product of two tiny numbers underflows).
    np.testing.assert_array_equal(np.sign(law(s)), -np.sign(s))
    assert law(0.0) == 0.0


def test_the_laws_match_their_formulas_written_here():
    s = np.linspace(-4.0, 4.0, 801)
    sgn = np.sign(s)
    np.testing.assert_allclose(adrcsm.Crl(epsilon=7.0)(s), -7.0 * sgn, rtol=0, atol=0)
    np.testing.assert_allclose(adrcsm.Prl(epsilon=3.0, alpha=0.4)(s),
                               -3.0 * np.abs(s) ** 0.4 * sgn, rtol=1e-15)
    np.testing.assert_allclose(adrcsm.Gao(epsilon=2.0, q=5.0)(s), -5.0 * s - 2.0 * sgn, rtol=1e-15)
    # BRL: B(s) on the cycloid s = a (1 + cos u), B = a (sin u - u + pi), for |s| < 2a; the
    # line (pi/2) |s| beyond. Parametrised by u here, not by the closed form the core uses.
    a, eps = 0.7, 3.0
    # u up to 2.8 (|s| >= 0.04): nearer pi, 1 + cos(u) cancels and the test's s loses digits.
    u = np.linspace(1e-3, 2.8, 500)
    s_c = a * (1.0 + np.cos(u))
    np.testing.assert_allclose(adrcsm.Brl(epsilon=eps, a=a)(s_c),
                               -eps * a * (np.sin(u) - u + math.pi), rtol=1e-12)
    big = np.linspace(2 * a, 10.0, 50)
    np.testing.assert_allclose(adrcsm.Brl(epsilon=eps, a=a)(big), -eps * math.pi / 2 * big,
                               rtol=1e-15)


def test_closed_form_reaching_times_agree_with_numeric_integration():
    for law_class in adrcsm.LAWS:
        law = law_class()
        for s0 in (0.3, 1.0, 6.0, -2.5):
            t = law.reaching_time(s0)
            kind = law.reaching_kind(s0)
            if kind == "asymptotic":
                assert t is None
                continue
            numeric = adrcsm.numeric_reaching_time(law, s0, t_max=100.0)
            assert numeric is not None, (law, s0)
            if kind == "finite":
                assert t == pytest.approx(numeric, rel=1e-6), (law, s0)


def test_simple_reaching_times_are_the_textbook_ones():
    assert adrcsm.Crl(epsilon=4.0).reaching_time(6.0) == pytest.approx(1.5, rel=1e-15)
    alpha, eps, s0 = 0.5, 2.0, 9.0
    assert adrcsm.Prl(epsilon=eps, alpha=alpha).reaching_time(s0) == pytest.approx(
        s0 ** (1 - alpha) / (eps * (1 - alpha)), rel=1e-14)


def test_brl_constant_is_theorem_1s_integral():
    # C = int_0^pi sin(v) / (sin(v) + v) dv by composite Simpson on 20 000 panels.
    n = 20000
    v = np.linspace(0.0, math.pi, n + 1)
    f = np.empty_like(v)
    f[0] = 0.5
    f[1:] = np.sin(v[1:]) / (np.sin(v[1:]) + v[1:])
    h = math.pi / n
    simpson = h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())
    assert adrcsm.brl_constant() == pytest.approx(simpson, rel=1e-12)


def test_parameters_are_keywords_with_the_cpp_defaults():
    law = adrcsm.Brl()
    assert law.params == {"epsilon": 5.0, "a": 0.5}
    assert (law.epsilon, law.a) == (5.0, 0.5)
    assert repr(adrcsm.Brl(epsilon=30, a=0.25)) == "Brl(epsilon=30.0, a=0.25)"
    assert adrcsm.Brl.key == "brl"
    assert "epsilon: gain [1/s], (0, inf), default 5.0" in adrcsm.Brl.__doc__
    # One class per law of the core, named after its key, with the paper's BRL among them.
    keys = [c.key for c in adrcsm.LAWS]
    assert keys == [c.__name__.lower() for c in adrcsm.LAWS]
    assert len(set(keys)) == len(keys) and "brl" in keys


def test_bad_parameters_raise_with_the_cores_message():
    # The core's message: "OWNER: NAME = VALUE is outside the allowed range RANGE".
    with pytest.raises(ValueError) as e:
        adrcsm.Brl(a=-1)
    assert str(e.value) == "BRL: a = -1 is outside the allowed range (0, inf)"
    with pytest.raises(ValueError) as e:
        adrcsm.Prl(alpha=1.0)
    assert str(e.value) == "PRL: alpha = 1 is outside the allowed range (0, 1)"
    with pytest.raises(ValueError) as e:
        adrcsm.Crl(epsilon=float("nan"))
    assert str(e.value) == "CRL: epsilon = nan is outside the allowed range (0, inf)"
    with pytest.raises(TypeError) as e:
        adrcsm.Brl(eps=1)
    assert str(e.value) == ("Brl() got an unexpected keyword argument 'eps'; its parameters are: "
                            "epsilon, a")
    with pytest.raises(TypeError) as e:
        adrcsm.Brl(a="big")
    assert str(e.value) == "Brl: a must be a number, not str"
    with pytest.raises(ValueError, match="s0 must be finite"):
        adrcsm.Brl().reaching_time(float("inf"))


def test_array_likes_are_arrays_and_everything_else_a_type_error():
    import array

    law = adrcsm.Brl(epsilon=3.0)
    expected = law(np.array([0.1, -0.2, 3.0]))
    np.testing.assert_array_equal(law(array.array("d", [0.1, -0.2, 3.0])), expected)
    np.testing.assert_array_equal(law(np.array([0.1, -0.2, 3.0])[::1]), expected)
    np.testing.assert_array_equal(law(np.arange(6).reshape(2, 3)[:, ::2]),
                                  law(np.array([[0.0, 2.0], [3.0, 5.0]])))
    zero_d = law(np.array(0.1))
    assert isinstance(zero_d, float) and zero_d == law(0.1)
    assert law(np.float64(0.1)) == law(0.1) and law(3) == law(3.0)
    for bad in ("abc", None, {}, True, b"1", [["a"]]):
        with pytest.raises(TypeError):
            law(bad)
    with pytest.raises(TypeError, match="does not fit a double"):
        law(10**400)
    with pytest.raises(ValueError, match="does not fit a double"):
        adrcsm.Brl(epsilon=10**400)
    for bad in (np.array([1.0, 2.0]), np.bool_(True), True, "1"):
        with pytest.raises(TypeError, match="must be a number"):
            adrcsm.Brl(epsilon=bad)
    assert adrcsm.Brl(epsilon=np.float32(2.0)).epsilon == 2.0
    with pytest.raises(ValueError, match="s0 must be finite"):
        adrcsm.Brl().reaching_kind(float("nan"))


def test_numeric_reaching_time_refuses_the_s0_the_command_refuses(cli):
    law = adrcsm.Brl()
    for s0 in (5e-324, -1e-310, float("nan"), float("inf")):
        p = run_cli(cli, "reaching-time", "--law", "brl", "--s0", repr(s0), check=False)
        assert p.returncode == 2
        command = p.stderr.strip().removeprefix("reaching-time: --s0 = ")
        with pytest.raises(ValueError) as e:
            adrcsm.numeric_reaching_time(law, s0)
        assert str(e.value) == "numeric_reaching_time: s0 = " + command
    assert str(e.value).endswith("is outside the allowed range 0 or a finite normal number, "
                                 "|x| >= 2.2250738585072014e-308 (subnormals are rejected)")
    # The least normal numbers and 0 are in it.
    assert adrcsm.numeric_reaching_time(law, 0.0) == 0.0
    assert adrcsm.numeric_reaching_time(law, 2.2250738585072014e-308) is not None
    for t_max in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match=r"t_max = .* is outside the allowed range \(0, inf\]"):
            adrcsm.numeric_reaching_time(law, 1.0, t_max=t_max)


def command_numeric(cli, law, s0):
    """What adrcsm reaching-time --json says of the integration of law from s0: its numeric
    keys, and the horizon it integrated to (10 x the closed form + 1 s for a finite-time law,
    100 s otherwise)."""
    flags = [f"--{k}={v if isinstance(v, str) else repr(v)}" for k, v in law.params.items()]
    p = run_cli(cli, "reaching-time", "--law", law.key, *flags, f"--s0={s0!r}", "--json")
    j = json.loads(p.stdout)
    if j["kind"] != "finite":
        horizon = 100.0
    else:  # a closed form past the largest double is null in JSON
        horizon = 10 * j["analytic"] + 1 if j["analytic"] is not None else math.inf
    return j, horizon


def test_numeric_reaching_time_says_why_it_has_no_time(cli):
    # Each case as the command's "numeric" says it: seconds (or a rounded crossing of an
    # asymptotic law) are returned, "not reached" is None, a refusal is ValueError and a
    # given-up integration RuntimeError, each with the command's reason.
    cases = [(adrcsm.Crl(epsilon=1e-300), 1e300),  # s0 / s' overflows: refused
             (adrcsm.Prl(epsilon=1e308), 1e300),   # s' overflows at once
             (adrcsm.Prl(epsilon=1e100), 1e-300),
             (adrcsm.Crl(epsilon=4.0), 6.0), (adrcsm.Sprl(), 6.0), (adrcsm.Dhrl(), 1e-300)]
    seen = set()
    for law, s0 in cases:
        j, horizon = command_numeric(cli, law, s0)
        if j["numeric"] is not None or "numeric_rounded_to_zero" in j:
            seen.add("reached")
            t = j["numeric"] if j["numeric"] is not None else j["numeric_rounded_to_zero"]
            assert adrcsm.numeric_reaching_time(law, s0, t_max=horizon) == t, (law, s0)
        elif "numeric_gave_up_after_steps" in j:
            seen.add("gave up")
            with pytest.raises(RuntimeError) as e:
                adrcsm.numeric_reaching_time(law, s0, t_max=horizon)
            assert str(e.value) == "numeric_reaching_time: " + j["numeric_not_computed"]
            assert "gave up after" in str(e.value)
        elif "numeric_not_computed" in j:
            seen.add("refused")
            with pytest.raises(ValueError) as e:
                adrcsm.numeric_reaching_time(law, s0, t_max=horizon)
            assert str(e.value) == "numeric_reaching_time: refused: " + j["numeric_not_computed"]
        else:
            seen.add("not reached")
            assert adrcsm.numeric_reaching_time(law, s0, t_max=horizon) is None, (law, s0)
    assert {"reached", "refused", "not reached"} <= seen, seen
    # Not reached within t_max is still None, reached still the seconds.
    assert adrcsm.numeric_reaching_time(adrcsm.Sprl(), 6.0, t_max=1.0) is None
    assert adrcsm.numeric_reaching_time(adrcsm.Crl(epsilon=4.0), 6.0) == pytest.approx(1.5)
