"""Normally-open valve in the interconnecting pipes (eqs 2.113-2.114, 3.8-3.11, Table 3.6)."""

import json
import math

import numpy as np
import pytest

from hpmodel import configs, damping, fitting, valves
from hpmodel import model as hm
from hpmodel.thesis import identification
from tests.conftest import MODELS, POWER_ABS

RHO, MU, D = 912.0, 0.082, 0.03  # Table 3.1
A3 = 0.0024  # Table 3.2
IC = ("IC-I", "IC-II", "IC-IIa")


def _p(d=0.003, p_low=1e5, p_high=5e5, severity=2.0, eps=0.05, length=1.5, taps=(0.0, 0.0)):
    """``p`` of the generated ``interconnection_valve``, from chosen numbers."""
    return [D, d, p_low, p_high, severity, eps, RHO, MU, length, *taps]


def _call(model, dp, q, p):
    out = hm.evaluate(model, "interconnection_valve", dp=dp, Q=q, p=p)
    return {
        k: dict(zip(("linear", "cosine", "linear_smooth", "cosine_smooth"), v)) if len(v) == 4 else v[0]
        for k, v in out.items()
    }


def _stolz(beta, reynolds, l1=0.0, l2=0.0):
    # eq 3.9, transcribed independently
    return (
        0.5959
        + 0.0312 * beta**2.1
        - 0.184 * beta**8
        + 0.0029 * beta**2.5 * (1e6 / reynolds) ** 0.75
        + 0.09 * l1 * beta**4 / (1 - beta**4)
        - 0.0337 * l2 * beta**3
    )


def test_opening_laws_of_eqs_2_113_and_2_114():
    d, lo, hi = 0.003, 1e5, 5e5
    cases = {
        0.5e5: (D, D),
        lo + 0.25 * (hi - lo): (D - 0.25 * (D - d), None),
        lo + 0.5 * (hi - lo): (D - 0.5 * (D - d), (D + d) / 2),  # cos(pi/2) = 0
        hi: (d, d),
        2 * hi: (d, d),
    }
    for dp, (linear, cosine) in cases.items():
        out = _call("derived", dp, 1e-3, _p())["opening"]
        assert out["linear"] == pytest.approx(linear, rel=1e-12)
        if cosine is not None:
            assert out["cosine"] == pytest.approx(cosine, rel=1e-12)
        assert _call("derived", -dp, 1e-3, _p())["opening"] == out  # the valve senses |dp|
    # K = 4: at P_ch the cosine has turned a quarter, (D + d)/2 + 0; above, d (eq 2.114)
    assert _call("derived", hi * (1 - 1e-12), 1e-3, _p(severity=4.0))["opening"]["cosine"] == pytest.approx(
        (D + d) / 2, rel=1e-9
    )


@pytest.mark.parametrize("model", MODELS)
def test_valve_drop_of_eqs_3_8_to_3_11(model):
    q, dp = 2e-3, 3e5  # linear law: opening D - (D - d)/2
    out = _call(model, dp, q, _p(length=1.5, taps=(1.0, 0.47)))
    dv = D - 0.5 * (D - 0.003)
    beta = dv / D
    reynolds = 4 * RHO * q / (math.pi * MU * D)
    cd = _stolz(beta, reynolds, 1.0, 0.47)
    assert out["C_d"]["linear"] == pytest.approx(cd, rel=1e-12)
    valve = 8 * RHO * q**2 * (1 - beta**4) / (cd**2 * math.pi**2 * dv**4)  # eqs 3.8, 3.10
    pipe = 128 * MU * 1.5 * q / (math.pi * D**4)  # eq 2.18
    sections = 2 if model == "published" else 1  # eq 3.11 prints 2 L
    assert out["drop"]["linear"] == pytest.approx(valve + sections * pipe, rel=1e-12)
    assert out["sensed"] == pytest.approx(pipe, rel=1e-12)
    assert _call(model, dp, -q, _p(length=1.5, taps=(1.0, 0.47)))["drop"]["linear"] == pytest.approx(
        -out["drop"]["linear"], rel=1e-12
    )  # odd in the flow


def test_open_valve_has_no_drop_even_with_taps():
    # beta = 1: eq 3.10's factor 1 - beta^4 vanishes; eq 3.9 is evaluated at beta_max (finite)
    out = _call("derived", 0.0, 2e-3, _p(taps=(1.0, 0.47)))
    assert out["drop"]["cosine"] == pytest.approx(128 * MU * 1.5 * 2e-3 / (math.pi * D**4), rel=1e-12)
    assert np.isfinite(out["C_d"]["cosine"])
    assert _call("derived", 0.0, 0.0, _p())["drop"]["cosine"] == 0.0  # no flow, no drop


def test_exact_and_smooth_openings_agree_away_from_the_transitions():
    lo, hi = 1e5, 5e5
    for u in (-0.2, 0.3, 0.5, 0.7, 1.5):
        out = _call("derived", lo + u * (hi - lo), 1e-3, _p(eps=0.02))["opening"]
        for law in ("linear", "cosine"):
            assert out[f"{law}_smooth"] == pytest.approx(out[law], abs=1e-3 * (D - 0.003))
    corner = _call("derived", lo, 1e-3, _p(eps=0.02))["opening"]
    assert 0 < corner["linear"] - corner["linear_smooth"] < 0.02 * (D - 0.003)  # they part at P_cl


def test_pipe_flow_and_thresholds_from_the_velocities(params):
    for name in IC:
        c = configs.get(name)
        assert valves.pipe_flow(c, params, [0.3, 0.3]) == pytest.approx(A3 * 0.3, rel=1e-12)  # chamber 3 volume
        valve = valves.InterconnectionValve(closing_velocity=0.08, closed_velocity=0.6)
        p_low, p_high = (float(t) for t in valve.thresholds(c, params, "published"))
        resistance = 128 * MU * params.pipe.length / (math.pi * D**4)  # sensed: laminar drop, eq 2.18
        assert p_low == pytest.approx(resistance * A3 * 0.08, rel=1e-12)
        assert p_high == pytest.approx(resistance * A3 * 0.6, rel=1e-12)


@pytest.mark.parametrize("name", IC)
def test_fully_open_valve_equals_no_valve(name, params):
    held_open = valves.InterconnectionValve(closing_velocity=100.0, closed_velocity=200.0)
    v = [0.05, 0.3, 0.6]
    c = configs.get(name)
    for mode in damping.MODES:
        a = damping.characteristics(c, params, "derived", v, mode, held_open)
        b = damping.characteristics(c, params, "derived", v, mode)
        for x, y in zip(a, b):
            assert x["min_pressure_chamber"] == y["min_pressure_chamber"] and x["cavitating"] == y["cavitating"]
            for key in ("velocity_m_per_s", "fds_n", "fdc_n", "fdl_n", "fdt_n", "min_pressure_pa"):
                assert x[key] == pytest.approx(y[key], rel=1e-9, abs=1e-6)
    # published: eq 3.11 counts the pipe twice, so an open valve doubles FDL
    a = damping.characteristics(c, params, "published", v, valve=held_open)
    b = damping.characteristics(c, params, "published", v)
    for x, y in zip(a, b):
        assert x["fdl_n"] == pytest.approx(2 * y["fdl_n"], rel=1e-9)


@pytest.mark.parametrize("name", IC)
@pytest.mark.parametrize("opening_law", valves.OPENING_LAWS)
def test_power_balance_with_interconnection_valve(name, opening_law, params, rng):
    c = configs.get(name)
    valve = valves.InterconnectionValve(opening_law=opening_law)
    fn = f"forces_{c.key}"
    for _ in range(4):
        state = damping.strut_velocities(rng.choice(damping.MODES), rng.uniform(-0.8, 0.8))
        vals = {**hm.values(c, params, "derived"), **valve.effective(c, params, "derived", state)}
        out = hm.evaluate("derived", fn, x=[0.0, 0.0], v=state, p=hm.vector("derived", fn, "p", vals))
        assert float(out["F"] @ np.array(state)) == pytest.approx(out["power"].sum(), abs=POWER_ABS)
        assert np.all(out["dp"] * out["Q"] >= 0)  # every restriction dissipates
        pipe = [i for i, k in enumerate(hm.labels("derived", fn, "dp", "outputs")) if k.startswith("dp_pipe")]
        drop = valve.state(c, params, "derived", valves.pipe_flow(c, params, state))["total_drop_pa"]
        assert np.abs(out["dp"][pipe]) == pytest.approx(drop, rel=1e-9)


@pytest.mark.parametrize("model", MODELS)
def test_mirror_symmetry_with_valve(model, params):
    valve = valves.InterconnectionValve()
    for name in ("IC-I", "IC-IIa"):
        c = configs.get(name)
        fn = f"forces_{c.key}"
        for mode in damping.MODES:
            state = damping.strut_velocities(mode, 0.45)
            vals = {**hm.values(c, params, model), **valve.effective(c, params, model, state)}
            out = hm.evaluate(model, fn, x=[0.0, 0.0], v=state, p=hm.vector(model, fn, "p", vals))
            sign = 1 if mode == "vertical" else -1  # roll: right mirrors left
            for key in ("FDS", "FDC", "FDL"):
                assert out[key][0] == pytest.approx(sign * out[key][1], rel=1e-12, abs=1e-9)
        m = damping.roll_moment(c, params, model, [-0.4, 0.4], valve)
        assert m[0]["moment_nm"] == pytest.approx(-m[1]["moment_nm"], rel=1e-12)


def test_valve_adds_damping_in_the_derived_model_and_removes_it_in_the_published(params):
    # the FDL sign (docs/errata.md, eqs 2.24/2.32): the closing valve raises the pipe drop, which resists
    # the motion in the derived model and aids it in the published one
    # (the thesis' oil: with cavitation the closing valve also pulls chamber 3 down to the vapour pressure)
    c, valve = configs.get("IC-I"), valves.InterconnectionValve()
    bare = {m: damping.characteristics(c, params, m, [0.6], cavitation=False)[0] for m in MODELS}
    with_valve = {m: damping.characteristics(c, params, m, [0.6], valve=valve, cavitation=False)[0] for m in MODELS}
    assert with_valve["derived"]["fdl_n"] > 0 and with_valve["derived"]["fdt_n"] > bare["derived"]["fdt_n"]
    assert with_valve["published"]["fdl_n"] < 0 and with_valve["published"]["fdt_n"] < bare["published"]["fdt_n"]
    for m in MODELS:  # FDS and FDC do not see the pipe (section 3.4.2: negligible effect)
        assert with_valve[m]["fds_n"] == pytest.approx(bare[m]["fds_n"], rel=1e-12)


def test_total_drop_sensing_is_bistable(params):
    c = configs.get("IC-I")
    valve = valves.InterconnectionValve(
        sensing="total", opening_law="linear", closing_velocity=0.05, closed_velocity=0.2
    )
    p = valve.parameters(c, params, "derived")
    q = valves.pipe_flow(c, params, [0.6, 0.6])
    drop = hm.function("derived", "interconnection_valve")

    def residual(t):
        return t - float(drop(t, q, p)[0][valve.output])

    open_branch = valve.total_drop(c, params, "derived", q)
    assert residual(open_branch) == pytest.approx(0.0, abs=1e-6 * open_branch)
    laminar = 128 * MU * params.pipe.length * q / (math.pi * D**4)  # eq 2.18
    assert open_branch == pytest.approx(laminar, rel=0.01)  # reached from rest: open
    closed = float(drop(1e12, q, p)[0][valve.output])  # the valve at d
    assert residual(closed) == pytest.approx(0.0, abs=1e-9 * closed)  # ... and shut is a root too
    assert closed > 100 * open_branch


def test_identification_from_table_3_6(params):
    iia = identification.identify_interconnection_valve("IC-IIa", params)
    se = iia.standard_errors["minimum_diameter"]
    assert abs(iia.estimates["minimum_diameter"] - 0.003) < 3 * se  # section 3.4.2: d = 3 mm
    ic1 = identification.identify_interconnection_valve("IC-I", params)
    assert ic1.rank == 2 and ic1.success
    # the documented defaults (hpmodel.valves.DEFAULTS) are these estimates
    assert ic1.estimates["minimum_diameter"] == pytest.approx(valves.DEFAULTS["cross_13"]["minimum_diameter"], rel=2e-3)
    assert ic1.estimates["closed_velocity"] == pytest.approx(valves.DEFAULTS["cross_13"]["closed_velocity"], rel=2e-3)
    assert iia.estimates["closed_velocity"] == pytest.approx(valves.DEFAULTS["cross_23"]["closed_velocity"], rel=2e-3)
    # Table 3.6 at 0.4 m/s (IC-I) is met; the 0.1-0.3 m/s rows are not (reported in docs/findings.md)
    cell = {c["velocity_m_per_s"]: c for c in ic1.extra["cells"]}
    np.testing.assert_allclose(cell[0.4]["published"], (2.48, -0.41, -1.07), atol=0.03)  # Table 3.6
    assert abs(cell[0.2]["published"][2] - (-0.24)) > 0.2  # Table 3.6


def test_fit_recovers_valve_settings_from_noisy_synthetic_data(params, rng, tmp_path):
    truth = {"minimum_diameter": 0.004, "closed_velocity": 0.35}  # chosen, not computed
    c = configs.get("IC-I")
    v = np.linspace(0.05, 0.6, 23)
    rows = damping.characteristics(c, params, "derived", v, valve=valves.InterconnectionValve(law="smooth", **truth))
    force = np.array([r["fdt_n"] for r in rows]) * (1 + 0.003 * rng.standard_normal(len(v)))
    path = tmp_path / "valve.csv"
    path.write_text("velocity,force,weight\n" + "".join(f"{a},{b},{1 / b**2}\n" for a, b in zip(v, force)))
    result = fitting.fit(
        c,
        params,
        "derived",
        fitting.ForceData.from_csv(path),
        ["valve.minimum_diameter", "valve.closed_velocity"],
        valve=valves.InterconnectionValve(law="smooth", minimum_diameter=0.005, closed_velocity=0.4),
    )
    assert result.success and result.rank == 2
    for name, value in truth.items():
        assert result.estimates[f"valve.{name}"] == pytest.approx(value, rel=0.03), name


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"opening_law": "quadratic"}, r"unknown interconnection valve opening_law 'quadratic'; valid: cosine, linear"),
        ({"sensing": "gas"}, r"unknown interconnection valve sensing 'gas'; valid: pipe, total"),
        ({"severity": 0.5}, r"severity = 0.5 is out of range: valid range is \[1, 4\]"),
        ({"minimum_diameter": -0.003}, r"minimum_diameter = -0.003 must be positive"),
        ({"closed_velocity": math.nan}, r"closed_velocity = nan is not finite"),
        ({"taps": (0.0, -1.0)}, r"taps = \(0.0, -1.0\) are out of range"),
    ],
)
def test_bad_valve_settings(kwargs, message):
    with pytest.raises(valves.ValveError, match=message):
        valves.InterconnectionValve(**kwargs)


def test_bad_valve_uses(params, tmp_path):
    valve = valves.InterconnectionValve()
    with pytest.raises(valves.ValveError, match="UC has no interconnecting pipes"):
        damping.characteristics(configs.get("UC"), params, "derived", [0.3], valve=valve)
    with pytest.raises(
        valves.ValveError,
        match=r"minimum_diameter = 0.04 m is out of range: valid range is "
        r"\(0, pipe.diameter = 0.03\) m",
    ):
        damping.characteristics(
            configs.get("IC-I"), params, "derived", [0.3], valve=valves.InterconnectionValve(minimum_diameter=0.04)
        )
    with pytest.raises(valves.ValveError, match="closing_velocity = 0.5 m/s must be below closed_velocity"):
        damping.characteristics(
            configs.get("IC-I"), params, "derived", [0.3], valve=valves.InterconnectionValve(closing_velocity=0.5)
        )
    with pytest.raises(valves.ValveError, match="pipe.count = 2"):
        damping.characteristics(configs.get("IC-I"), params.replace({"pipe.count": 2}), "derived", [0.3], valve=valve)
    path = tmp_path / "d.csv"
    path.write_text("velocity,force\n0.1,1000\n0.2,3000\n0.3,6000\n")
    data = fitting.ForceData.from_csv(path)
    with pytest.raises(fitting.FitError, match="valve.\\* settings need an interconnection valve"):
        fitting.fit(configs.get("IC-I"), params, "derived", data, ["valve.minimum_diameter"])
    with pytest.raises(fitting.FitError, match="sensing='pipe' only"):
        fitting.fit(
            configs.get("IC-I"),
            params,
            "derived",
            data,
            ["valve.minimum_diameter"],
            valve=valves.InterconnectionValve(sensing="total"),
        )
    with pytest.raises(fitting.FitError, match="cannot estimate valve setting"):
        identification.identify_interconnection_valve("IC-I", params, names=("severity",))


def test_cli_interconnection_valve(capsys):
    from hpmodel.cli import main

    assert (
        main(
            [
                "damping",
                "--config",
                "IC-I",
                "--velocity",
                "0.2,0.6",
                "--valve",
                "interconnection",
                "--model",
                "published",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["valve"] == "interconnection"
    rows = out["rows"]
    assert rows[1]["fdl_n"] < rows[1]["fdc_n"] < 0  # Fig 3.12(b): |FDL| > |FDC| at 0.6 m/s
    assert (
        main(
            [
                "damping",
                "--config",
                "IC-IIa",
                "--mode",
                "roll",
                "--velocity",
                "0.3",
                "--valve",
                "interconnection",
                "--opening-law",
                "linear",
                "--minimum-diameter",
                "0.004",
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["rows"][0]["moment_nm"] > 0
    assert main(["identify", "--table", "3.6", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"IC-I", "IC-IIa"} and {"estimates", "standard_errors", "residual_norm"} <= set(out["IC-I"])
    assert main(["damping", "--config", "UC", "--velocity", "0.1", "--valve", "interconnection"]) == 2
    assert "UC has no interconnecting pipes" in capsys.readouterr().err
