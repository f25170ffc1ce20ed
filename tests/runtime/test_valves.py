"""Shim-stack damping valve (eq 3.6): law, implicit drop, exact against smooth, limits, power."""

import math

import numpy as np
import pytest

from hpmodel import configs, damping, valves
from hpmodel import model as hm
from tests.conftest import MODELS, POWER_ABS

RHO, CD = 912.0, 0.7  # Table 3.1
A1, A3 = 0.01434, 0.0024  # Table 3.2
AE = A1 - A3
A_UC = 0.75e-4  # section 3.3, UC effective orifice area


def test_thresholds_from_the_transition_velocities(params):
    valve = valves.DampingValve(area_ratio=2.0)
    p_low, p_high = valves.thresholds(valve, configs.get("UC"), params)
    # section 3.3: opens at 0.15 m/s through the orifices, full area 2 A at 0.6 m/s; Q_12 = A_e v (eq 2.7)
    assert p_low == pytest.approx(RHO / 2 * (AE * 0.15 / (CD * A_UC)) ** 2, rel=1e-12)
    assert p_high == pytest.approx(RHO / 2 * (AE * 0.6 / (CD * 2 * A_UC)) ** 2, rel=1e-12)
    ic_low, _ = valves.thresholds(valve, configs.get("IC-I"), params)
    assert ic_low == pytest.approx(RHO / 2 * (AE * 0.045 / (CD * 58e-6)) ** 2, rel=1e-12)  # 0.045 m/s for IC


@pytest.mark.parametrize("ratio", [2.0, 2.5, 3.0])
def test_area_law_of_eq_3_6(ratio, params):
    valve = valves.DampingValve(area_ratio=ratio)
    uc = configs.get("UC")
    p_low, p_high = valves.thresholds(valve, uc, params)
    mid = (p_low + p_high) / 2
    a = valves.area(valve, uc, params, [0.5 * p_low, p_low, mid, p_high, 2 * p_high, -mid])
    n = (ratio - 1) / 2  # G = 2N + 1
    expected = [A_UC, A_UC, (n + 1) * A_UC, ratio * A_UC, ratio * A_UC, (n + 1) * A_UC]  # cos(pi/2) = 0
    np.testing.assert_allclose(a, expected, rtol=1e-12)


def test_implicit_drop_satisfies_the_orifice_law(params):
    valve = valves.DampingValve(area_ratio=2.5)
    uc = configs.get("UC")
    for v in (0.05, 0.2, 0.4, 0.8):
        q = AE * v
        area, drop = valves.effective_area(valve, uc, params, q)
        assert drop == pytest.approx(RHO * q**2 / (2 * CD**2 * area**2), rel=1e-9)  # eq 2.8 at the open area
        assert area == pytest.approx(float(valves.area(valve, uc, params, [drop])[0]), rel=1e-12)


@pytest.mark.parametrize("model", MODELS)
def test_fully_open_valve_equals_no_valve(model, params):
    # G = 1: the valve never adds area, so the strut is the bare-orifice strut
    for name in ("UC", "IC-I", "IC-IIa"):
        v = [0.05, 0.3, 0.7]
        a = damping.characteristics(configs.get(name), params, model, v, valve=valves.DampingValve(area_ratio=1.0))
        b = damping.characteristics(configs.get(name), params, model, v)
        assert a == b


def test_exact_and_smooth_laws_agree_away_from_the_transitions(params):
    uc = configs.get("UC")
    exact, smooth = (
        valves.DampingValve(area_ratio=3.0),
        valves.DampingValve(area_ratio=3.0, law="smooth", smoothing=0.02),
    )
    p_low, p_high = valves.thresholds(exact, uc, params)
    span = p_high - p_low
    away = [0.5 * p_low, p_low + 0.3 * span, p_low + 0.7 * span, p_high + 0.5 * span]
    np.testing.assert_allclose(valves.area(smooth, uc, params, away), valves.area(exact, uc, params, away), rtol=2e-3)
    near = valves.area(smooth, uc, params, [p_low]) - valves.area(exact, uc, params, [p_low])
    assert 0 < near[0] < 0.02 * A_UC  # they part at the corner, by at most O(smoothing) of the area
    va, vs = (damping.characteristics(uc, params, "derived", [0.05, 0.35, 1.0], valve=x) for x in (exact, smooth))
    for a, b in zip(va, vs):
        assert b["fdt_n"] == pytest.approx(a["fdt_n"], rel=5e-3)


def test_valve_lowers_high_speed_damping_only(params):
    uc = configs.get("UC")
    with_valve = damping.characteristics(uc, params, "derived", [0.1, 0.6], valve=valves.DampingValve(area_ratio=2.0))
    bare = damping.characteristics(uc, params, "derived", [0.1, 0.6])
    assert with_valve[0]["fdt_n"] == pytest.approx(bare[0]["fdt_n"])  # below 0.15 m/s: closed
    # at 0.6 m/s the 1-2 area is doubled: that drop falls to a quarter (eq 2.8)
    fds12 = RHO / 2 * (AE * 0.6 / (CD * A_UC)) ** 2 * AE
    assert bare[1]["fdt_n"] - with_valve[1]["fdt_n"] == pytest.approx(0.75 * fds12, rel=1e-6)


@pytest.mark.parametrize("config", ["UC", "IC-I", "IC-II", "IC-IIa"])
def test_power_balance_with_damping_valve(config, params, rng):
    c = configs.get(config)
    valve = valves.DampingValve(area_ratio=2.5)
    name = f"forces_{c.key}"
    for _ in range(5):
        mode = rng.choice(damping.MODES)
        state = damping.strut_velocities(mode, rng.uniform(-0.8, 0.8))
        vals = hm.values(c, params, "derived")
        vals["A_12"], drop = valves.effective_area(valve, c, params, valves.orifice_flow(c, params, state))
        out = hm.evaluate("derived", name, x=[0.0, 0.0], v=state, p=hm.vector("derived", name, "p", vals))
        assert float(out["F"] @ np.array(state)) == pytest.approx(out["power"].sum(), abs=POWER_ABS)
        assert np.all(out["dp"] * out["Q"] >= 0)
        labels = hm.labels("derived", name, "dp", "outputs")
        assert abs(out["dp"][labels.index("dp_orifice_12_r")]) == pytest.approx(drop, rel=1e-9)


def test_valve_roll_moment_is_lower(params):
    uc = configs.get("UC")
    with_valve = damping.roll_moment(uc, params, "derived", [0.5], valves.DampingValve())[0]["moment_nm"]
    assert with_valve < damping.roll_moment(uc, params, "derived", [0.5])[0]["moment_nm"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"area_ratio": 0.5}, r"area_ratio = 0.5 is out of range: valid range is \[1, 20\]"),
        ({"law": "linear"}, r"unknown valve law 'linear'; valid: exact, smooth"),
        ({"smoothing": 0.0}, r"smoothing = 0.0 is out of range"),
        ({"transition_velocity": 0.9}, r"transition_velocity = 0.9 m/s is out of range"),
        ({"area_ratio": math.nan}, r"area_ratio = nan"),
    ],
)
def test_bad_valve_settings(kwargs, message):
    with pytest.raises(valves.ValveError, match=message):
        valves.DampingValve(**kwargs)


def test_cli_damping_valve(capsys):
    import json

    from hpmodel.cli import main

    assert (
        main(
            ["damping", "--config", "UC", "--velocity", "0.1,0.6", "--valve", "damping", "--area-ratio", "2", "--json"]
        )
        == 0
    )
    rows = json.loads(capsys.readouterr().out)["rows"]
    # bare UC strut at 0.6 m/s, eq 2.84: both orifice sets through 0.75e-4 m^2
    bare = RHO / 2 * (0.6 / (CD * A_UC)) ** 2 * (AE**3 + A3**3)
    assert rows[1]["fdt_n"] < 0.3 * bare
    assert main(["damping", "--config", "UC", "--velocity", "0.1", "--valve", "damping", "--area-ratio", "0.2"]) == 2
    assert "area_ratio = 0.2 is out of range" in capsys.readouterr().err
