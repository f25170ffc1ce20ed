"""Static properties in both models against Tables 3.3-3.4 and independent closed forms."""

import math

import numpy as np
import pytest

from hpmodel import configs, statics
from hpmodel import model as hm
from tests.conftest import CONFIGS, MODELS, POWER_ABS, TABLE_REL

# Table 3.3 (per strut; roll stiffness per strut pair)
TABLE_3_3_LOAD_KG = 4437.04
TABLE_3_3_RATE = 406.7e3
TABLE_3_3_ROLL = {"UC": 520.6e3, "UC-RB": 851.8e3, "IC-I": 1023e3, "IC-II": 851.8e3, "IC-IIa": 851.8e3}

# Table 3.4 (type-I and type-II struts alike): load kN -> (RHV: omega, K kN/m, x; no RHV: omega, K, x)
TABLE_3_4 = {
    65.3: ((9.44, 604.5, 0.11), (10.90, 805.7, 0.08)),
    54.4: ((9.44, 505.6, 0.11), (10.21, 592.0, 0.09)),
    43.5: ((9.44, 406.7, 0.11), (9.44, 406.7, 0.11)),
    32.6: ((9.44, 307.7, 0.11), (8.53, 251.4, 0.13)),
    21.8: ((9.44, 208.8, 0.11), (7.41, 128.8, 0.17)),
}
FACTORS = {65.3: 1.5, 54.4: 1.25, 43.5: 1.0, 32.6: 0.75, 21.8: 0.5}  # section 3.2: +-25 %, +-50 %


def close(a, b, rel=TABLE_REL):
    return abs(a - b) <= rel * abs(b)


@pytest.mark.parametrize("config", CONFIGS)
def test_table_3_3_published(config, params):
    row = statics.static_properties(configs.get(config), params, "published")
    assert close(row["load_capacity_kg"], TABLE_3_3_LOAD_KG)
    assert close(row["vertical_rate_n_per_m"], TABLE_3_3_RATE)
    assert close(row["roll_stiffness_nm_per_rad"], TABLE_3_3_ROLL[config])
    assert row["roll_stiffness_vehicle_nm_per_rad"] == pytest.approx(2 * row["roll_stiffness_nm_per_rad"])


@pytest.mark.parametrize("config", CONFIGS)
def test_derived_static_properties_against_closed_forms(config, params):
    row = statics.static_properties(configs.get(config), params, "derived")
    n, pa, g = 1.38, 101325.0, 9.81  # Table 3.1, standard g
    a1, a3 = 0.01434, 0.0024  # Table 3.2
    ae = a1 - a3
    w = 17748 * g / 4  # a quarter of the sprung weight
    p40 = w / ae + pa  # eq 2.6
    a_fp = ae if configs.get(config).strut_type == "I" else a1
    v40 = n * a_fp * 0.11  # design rule eq 3.4 with x_0 = 0.11 m
    k = n * p40 * ae**2 / v40  # gas shrinks by A_e x (continuity)
    assert row["static_pressure_abs_pa"] == pytest.approx(p40)
    assert row["gas_volume_m3"] == pytest.approx(v40)
    assert row["vertical_rate_n_per_m"] == pytest.approx(k)
    assert row["natural_frequency_rad_s"] == pytest.approx(math.sqrt(k * g / w))
    assert row["charge_pressure_abs_pa"] == pytest.approx(p40 * (v40 / (v40 + ae * 0.11)) ** n)
    assert row["static_deflection_m"] == pytest.approx(0.11)
    assert close(row["roll_stiffness_nm_per_rad"], TABLE_3_3_ROLL[config])  # eqs 2.97, 2.98 agree


@pytest.mark.parametrize("strut", ["IC-I", "IC-II"])
@pytest.mark.parametrize("rhv", [True, False])
def test_table_3_4_published(strut, rhv, params):
    nominal = 17748 * 9.81 / 4
    rows = statics.load_range(configs.get(strut), params, "published", [FACTORS[kn] * nominal for kn in TABLE_3_4], rhv)
    for row, (kn, cells) in zip(rows, TABLE_3_4.items()):
        omega, k, deflection = cells[0 if rhv else 1]
        assert abs(row["static_load_n"] / 1e3 - kn) < 0.05
        assert close(row["natural_frequency_rad_s"], omega), kn
        assert close(row["static_stiffness_n_per_m"] / 1e3, k), kn
        if not (not rhv and kn == 21.8):
            assert abs(row["static_deflection_m"] - deflection) <= 0.005, kn  # printed to 0.01 m


@pytest.mark.xfail(strict=True, reason="Table 3.4 prints 0.17 m; eq 3.4 gives V_40/(n A_FP) = 0.178 m")
def test_table_3_4_deflection_at_half_load_without_rhv(params):
    row = statics.load_range(configs.get("IC-I"), params, "published", [0.5 * 17748 * 9.81 / 4], False)[0]
    assert abs(row["static_deflection_m"] - 0.17) <= 0.005


def test_derived_deflection_grows_with_load_without_rhv(params):
    # closed form: the fixed gas mass is compressed further by a larger load (P V^n constant)
    rows = statics.load_range(configs.get("IC-I"), params, "derived", [30e3, 43.5e3, 60e3], False)
    deflections = [r["static_deflection_m"] for r in rows]
    assert deflections[0] < deflections[1] < deflections[2]
    ae, n, pa = 0.01194, 1.38, 101325.0
    p40 = 60e3 / ae + pa
    v40_nominal = n * ae * 0.11
    pc, vc = (43527.0 / ae + pa) * (v40_nominal / (v40_nominal + ae * 0.11)) ** n, v40_nominal + ae * 0.11
    v = vc * (pc / p40) ** (1 / n)
    assert rows[2]["static_deflection_m"] == pytest.approx((vc - v) / ae, rel=1e-3)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("config", CONFIGS)
def test_mirror_symmetry_of_generated_forces(config, model, params, rng):
    c = configs.get(config)
    vals = hm.values(c, params, model)
    name = f"forces_{c.key}"
    p = hm.vector(model, name, "p", vals)
    for _ in range(5):
        x, v = rng.uniform(-0.05, 0.05, 2), rng.uniform(-0.8, 0.8, 2)
        a = hm.evaluate(model, name, x=x, v=v, p=p)
        b = hm.evaluate(model, name, x=x[::-1], v=v[::-1], p=p)
        for key in ("F", "F_spring", "FDS", "FDC", "FDL"):
            np.testing.assert_allclose(a[key], b[key][::-1], rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("config", CONFIGS)
def test_power_balance_of_derived_forces(config, params, rng):
    c = configs.get(config)
    vals = hm.values(c, params, "derived")
    name = f"forces_{c.key}"
    p = hm.vector("derived", name, "p", vals)
    for _ in range(20):
        x, v = rng.uniform(-0.05, 0.05, 2), rng.uniform(-1.0, 1.0, 2)
        out = hm.evaluate("derived", name, x=x, v=v, p=p)
        gas_power, dissipation = out["power"]
        assert float(out["F"] @ v) == pytest.approx(gas_power + dissipation, abs=POWER_ABS)
        assert np.all(out["dp"] * out["Q"] >= 0)  # every restriction dissipates
        assert dissipation >= 0
        parts = out["FDS"] + out["FDC"] + out["FDL"]
        np.testing.assert_allclose(out["F"] - out["F_spring"], parts, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("config", ["IC-I", "IC-II", "IC-IIa"])
def test_huge_pipe_diameter_removes_fdl(config, model, params):
    c = configs.get(config)
    big = params.replace({"pipe.diameter": 10.0})
    vals = hm.values(c, big, model)
    out = hm.evaluate(
        model, f"forces_{c.key}", x=[0.0, 0.0], v=[0.3, 0.3], p=hm.vector(model, f"forces_{c.key}", "p", vals)
    )
    fds = abs(out["FDS"][0])
    assert abs(out["FDL"][0]) < 1e-6 * fds  # 128 mu L Q / (pi D^4) -> 0 as D grows


@pytest.mark.parametrize("model", MODELS)
def test_compressible_rate_tends_to_incompressible(model, params):
    c = configs.get("IC-I")
    strokes = [-0.05, 0.0, 0.05]
    stiff = params.replace({"fluid.bulk_modulus": 1e15})
    np.testing.assert_allclose(
        statics.compressible_vertical_rate(c, stiff, model, strokes),
        statics.vertical_rate(c, params, model, strokes),
        rtol=1e-6,
    )
    soft = statics.compressible_vertical_rate(c, params.replace({"fluid.bulk_modulus": 7e7}), "derived", [0.0])
    # series springs: 1/K = V_40/(n P_40 A_e^2) + V_2/(E A_e^2)
    ae, n = 0.01194, 1.38
    p40, v40, v2 = 43527.0 / ae + 101325.0, n * ae * 0.11, 1e-3
    assert soft[0] == pytest.approx(ae**2 / (v40 / (n * p40) + v2 / 7e7), rel=1e-3)


def test_roll_stiffness_curve_is_symmetric_and_peaks_at_zero(params):
    angles = np.array([-0.08, -0.04, 0.0, 0.04, 0.08])
    for config in CONFIGS:
        k = statics.roll_stiffness(configs.get(config), params, "derived", angles)
        np.testing.assert_allclose(k, k[::-1], rtol=1e-9)
        assert k[2] == pytest.approx(TABLE_3_3_ROLL[config], rel=TABLE_REL)
        assert k[2] > k[1] > k[0]  # section 3.2.1: stiffness falls with roll deflection


def test_gas_volume_driven_to_zero_is_an_error(params):
    with pytest.raises(statics.GasVolumeError, match=r"stroke x = 0.2 m.*\|x\| < 0.15"):
        statics.vertical_rate(configs.get("IC-I"), params, "derived", [0.2])
    with pytest.raises(statics.GasVolumeError, match=r"\|theta\| < 0.13"):
        statics.roll_stiffness(configs.get("IC-I"), params, "derived", [0.2])


def test_unknown_configuration_and_model(params):
    with pytest.raises(configs.ConfigurationError, match="valid: UC, UC-RB, IC-I, IC-II, IC-IIa"):
        configs.get("IC-III")
    with pytest.raises(ValueError, match="valid: derived, published"):
        statics.static_properties(configs.get("UC"), params, "exact")


def test_non_finite_results_are_errors(params):
    c = configs.get("IC-I")
    vals = hm.values(c, params, "derived")
    with pytest.raises(hm.ModelError, match="non-finite"):
        hm.evaluate(
            "derived",
            "forces_cross_13",
            x=[float("nan"), 0.0],
            v=[0.0, 0.0],
            p=hm.vector("derived", "forces_cross_13", "p", vals),
        )


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("config", CONFIGS)
def test_compressible_roll_stiffness_limits(config, model, params):
    c = configs.get(config)
    angles = [-0.06, 0.0, 0.05]
    stiff = params.replace({"fluid.bulk_modulus": 1e15})
    np.testing.assert_allclose(
        statics.compressible_roll_stiffness(c, stiff, model, angles),
        statics.roll_stiffness(c, params, model, angles),
        rtol=1e-6,
    )  # E -> oo


@pytest.mark.parametrize("config, area", [("IC-I", 0.01434 + 0.0024), ("IC-II", 0.01434 + 0.0024), ("UC", 0.01194)])
def test_compressible_static_roll_stiffness_is_a_series_spring(config, area, params):
    # closed form: gas and oil compliances in series, K = 2 L_s^2 a^2 / (V_40/(n P_40) + V_2/E)
    n, ls, e = 1.38, 0.8, 7e7
    p40 = 43527.0 / 0.01194 + 101325.0
    a_fp = 0.01194 if configs.get(config).strut_type == "I" else 0.01434
    v40, v2 = n * a_fp * 0.11, (1e-3 if configs.get(config).strut_type == "I" else 0.5e-3)
    expected = 2 * ls**2 * area**2 / (v40 / (n * p40) + v2 / e)
    got = statics.compressible_roll_stiffness(
        configs.get(config), params.replace({"fluid.bulk_modulus": e}), "derived", [0.0]
    )[0]
    assert got == pytest.approx(expected, rel=1e-3)  # 43527 N: the load rounded to 1 N
