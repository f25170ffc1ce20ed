"""Physical limits beyond the thesis (issue 9): aerated oil, cavitation, end stops, tyre lift-off, validity.

Reference values name their source: the aerated-oil bulk modulus against the Simscape Isothermal
Liquid closed form; the cavitation onset of the UC strut against the orifice law (eq 2.8) with the
flows of continuity; everything else is an invariant (power balance, mirror symmetry, energy), a
limit (no air, no cavitation, inside the clearances) or a floor (no chamber below the vapour pressure).
"""

import json
import math

import numpy as np
import pytest
import sympy as sp

from derive import cavitation as dc
from derive import fluid, laws, struts
from derive.symbols import E, P_a, P_oil, alpha_0, n_a, p_v
from hpmodel import cli, configs, damping, excitation, simulation, valves, vehicle
from hpmodel import model as hm
from hpmodel.params import ParameterError, Parameters
from tests.conftest import CONFIGS

P = Parameters()
LAYOUTS = ("unconnected", "cross_13", "cross_23")


# --- aerated oil ------------------------------------------------------------------------------


def test_no_air_recovers_the_constant_bulk_modulus_exactly():
    assert sp.simplify(fluid.bulk_modulus().subs(alpha_0, 0) - E) == 0


def test_bulk_modulus_is_the_density_law_differentiated():
    # independent closed form: Simscape Isothermal Liquid with entrained air (p absolute, no vapour
    # floor, r = alpha_0 / (1 - alpha_0)):
    # beta = E [e^-(p-p0)/E + r (p0/p)^(1/n)] / [e^-(p-p0)/E + r E/(n p) (p0/p)^(1/n)]
    r = alpha_0 / (1 - alpha_0)
    x = sp.exp(-(P_oil - P_a) / E)
    g = (P_a / P_oil) ** (1 / n_a)
    simscape = E * (x + r * g) / (x + r * E / (n_a * P_oil) * g)
    ours = fluid.bulk_modulus().subs(p_v, 0)
    rng = np.random.default_rng(9)
    for _ in range(20):
        point = {
            E: 10 ** rng.uniform(8, 10),
            alpha_0: rng.uniform(0, 0.2),
            n_a: rng.uniform(1, 1.4),
            P_a: 101325.0,
            P_oil: 10 ** rng.uniform(3, 7.5),
        }
        assert float(ours.subs(point)) == pytest.approx(float(simscape.subs(point)), rel=1e-12)


def test_bulk_modulus_vanishes_at_the_vapour_pressure_like_the_air():
    # near the floor only the air is compliant: beta -> n_a (p - p_v)
    eps = sp.Symbol("eps", positive=True)
    near = fluid.bulk_modulus().subs(P_oil, p_v + eps)
    assert sp.simplify(sp.limit(near / eps, eps, 0) - n_a) == 0


def test_generated_fluid_properties_match_the_sympy_law():
    f = hm.function("common", "fluid_properties")
    values = [912.0, 1.2, 7e8, 0.005, 1.0, 2e3, 101325.0]
    out = f(P=3e6, p=values)
    expr = fluid.bulk_modulus().subs(dict(zip((E, alpha_0, n_a, p_v, P_a), values[2:]))).subs(P_oil, 3e6)
    assert float(out["bulk_modulus"]) == pytest.approx(float(expr), rel=1e-12)
    assert float(out["bulk_modulus"]) < 7e8  # air makes the oil softer


# --- laws -------------------------------------------------------------------------------------


def test_stops_and_lift_off_vanish_inside_their_clearance():
    stops = hm.function("common", "end_stops")
    p = [0.1, 0.06, 5e6, 0.02, 5e3]
    for x in np.linspace(-0.06, 0.1, 33):
        for v in (-1.0, 0.0, 1.0):
            assert float(stops(x=[x, -x], v=[v, -v], p=p)["F"][0]) == 0.0
    assert float(stops(x=[0.1001, 0], v=[0, 0], p=p)["F"][0]) > 0  # bump stop pushes the body up
    assert float(stops(x=[-0.0601, 0], v=[0, 0], p=p)["F"][0]) < 0  # rebound stop pulls it down
    # C^1 onset: zero stiffness at contact, k d^2 / (d + l) beyond (derive/laws.py)
    d = 1e-4
    assert float(stops(x=[0.1 + d, 0], v=[0, 0], p=p)["F"][0]) == pytest.approx(5e6 * d**2 / (d + 0.02), rel=1e-9)
    tyres = hm.function("common", "tyres")
    for road in np.linspace(-0.02, 0.02, 9):  # in contact: the contact law is the linear tyre (to rounding
        # of (W_t + F) - W_t at W_t = 99 kN)
        out = tyres(q=[0, 0, 0, 0], qd=[0, 0, 0, 0], road=[road, -road, 0, 0], p=[3.5748e6, 1.2e4, 1.03, 99e3, 500.0])
        assert np.max(np.abs(np.array(out["contact"]) - np.array(out["linear"]))) < 1e-9
    out = tyres(q=[0.2, 0, 0.2, 0], qd=[0, 0, 0, 0], road=[0, 0, 0, 0], p=[3.5748e6, 1.2e4, 1.03, 99e3, 500.0])
    assert float(out["contact"][0]) == -99e3  # the wheel has left: the tyre carries nothing


def test_elastomer_stop_never_pulls_on_release():
    x = sp.Symbol("x", real=True)
    force = laws.end_stop_force(x, -10.0, 0.1, 5e6, 0.02, 5e3)
    assert float(force.subs(x, 0.101)) == 0.0  # fast release: damping cannot make it pull


def test_cavitating_force_splits_into_the_explicit_components():
    for layout in LAYOUTS:
        assert dc.force_identity_residual(struts.circuit(layout)) == [0, 0]


# --- quasi-static cavitation ------------------------------------------------------------------


def uc_onset(params):
    """UC extension: chamber 1 = P_40 - rho (A_e v)^2 / (2 C_d^2 A_12^2) (eq 2.8 with the flow A_e v
    of continuity into chamber 1 from chamber 2); it reaches p_v at this velocity."""
    a_e = params.strut.effective_area
    p40 = hm.values(configs.get("UC"), params, "derived")["P_40"]
    area, rho, cd = 0.75e-4, params.fluid.density, params.fluid.discharge_coefficient
    return math.sqrt((p40 - params.fluid.vapour_pressure) * 2 * cd**2 * area**2 / rho) / a_e


def test_cavitation_onset_matches_the_orifice_law():
    onset = damping.cavitation_onset(configs.get("UC"), P, "vertical")
    assert onset["compression"] is None  # compression only raises the pressures
    assert onset["extension"] == pytest.approx(-uc_onset(P), abs=2e-4)


@pytest.mark.parametrize("name", CONFIGS)
def test_below_the_onset_the_physical_model_is_the_thesis_model(name):
    c = configs.get(name)
    onset = damping.cavitation_onset(c, P, "vertical")["extension"]
    v = np.array([0.9, 0.5, 0.1, -0.1]) * abs(onset)
    a = damping.characteristics(c, P, "derived", v, cavitation=True)
    b = damping.characteristics(c, P, "derived", v, cavitation=False)
    assert a == b and not any(r["cavitating"] for r in a)


@pytest.mark.parametrize("law", ["exact", "smooth"])
@pytest.mark.parametrize("name", CONFIGS)
def test_no_chamber_falls_below_the_vapour_pressure_up_to_1_5_m_per_s(name, law):
    c = configs.get(name)
    v = np.linspace(-1.5, 1.5, 13)
    for mode in damping.MODES:
        thesis = damping.characteristics(c, P, "derived", v, mode, cavitation=False)
        rows = damping.characteristics(c, P, "derived", v, mode, cavitation=True, cavitation_law=law)
        assert min(r["min_pressure_pa"] for r in thesis) < 0  # the thesis' oil goes below zero
        floor = P.fluid.vapour_pressure - (0 if law == "exact" else 1e-9)
        assert min(r["min_pressure_pa"] for r in rows) >= floor - 1e-6
        assert any(r["cavitating"] for r in rows)


def test_exact_and_smooth_cavitation_agree_away_from_the_onset():
    c = configs.get("IC-I")
    v = [-1.2, -0.9, -0.6]
    exact = damping.characteristics(c, P, "derived", v, cavitation_law="exact")
    smooth = damping.characteristics(c, P, "derived", v, cavitation_law="smooth")
    for a, b in zip(exact, smooth):
        assert b["fdt_n"] == pytest.approx(a["fdt_n"], rel=0.01)


@pytest.mark.parametrize(
    "valve",
    [None, valves.DampingValve(), valves.InterconnectionValve(), valves.InterconnectionValve(sensing="total")],
    ids=["none", "damping", "interconnection", "total-sensed"],
)
@pytest.mark.parametrize("name", ["UC", "IC-I", "IC-IIa"])
def test_power_balance_closes_with_cavities(name, valve):
    c = configs.get(name)
    if isinstance(valve, valves.InterconnectionValve) and not c.interconnected:
        pytest.skip("no pipes")
    for v in ([-0.9, -0.9], [-0.7, 0.7], [0.6, 0.6], [0.8, -0.8]):
        pair = damping.pair_state(c, P, "derived", v, valve)
        supplied = float(pair.force @ v)
        stored = pair.power["gas_power"] + pair.power["dissipation"] + pair.power["cavity_power"]
        assert supplied == pytest.approx(stored, rel=1e-9, abs=1e-6)
        assert pair.power["dissipation"] >= 0 and pair.power["cavity_power"] >= 0
        assert min(pair.pressures.values()) >= P.fluid.vapour_pressure - 1e-6


@pytest.mark.parametrize("name", ["IC-I", "IC-IIa", "UC"])
def test_cavitating_pair_is_mirror_symmetric(name):
    c = configs.get(name)
    for v in (0.5, 0.9):
        a = damping.pair_state(c, P, "derived", [-v, v])
        b = damping.pair_state(c, P, "derived", [v, -v])
        assert a.force == pytest.approx(b.force[::-1], rel=1e-9)


def test_published_rows_are_flagged_the_same_way():
    rows = damping.characteristics(configs.get("IC-I"), P, "published", [-0.6, 0.3])
    derived = damping.characteristics(configs.get("IC-I"), P, "derived", [-0.6, 0.3], cavitation=False)
    assert rows[0]["cavitating"] and not rows[1]["cavitating"]
    assert rows[0]["min_pressure_pa"] == derived[0]["min_pressure_pa"]


def test_bad_fluid_inputs():
    with pytest.raises(ParameterError, match="fluid.entrained_air"):
        P.replace({"fluid.entrained_air": 1.0})
    with pytest.raises(ParameterError, match="fluid.entrained_air"):
        P.replace({"fluid.entrained_air": -0.1})
    with pytest.raises(ParameterError, match=r"fluid.vapour_pressure = 4000000.0 Pa is out of range"):
        damping.characteristics(configs.get("IC-I"), P.replace({"fluid.vapour_pressure": 4e6}), "derived", [0.1])
    for name in ("strut.bump_clearance", "strut.rebound_clearance", "strut.stop_engagement"):
        with pytest.raises(ParameterError, match=name):
            P.replace({name: 0.0})


def test_cli_damping_reports_validity(capsys):
    assert cli.main(["damping", "--config", "IC-I", "--velocity=-0.6,0.3", "--json"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["cavitation"] is True and out["validity"]["cavitating_at"] == [-0.6]
    assert out["rows"][0]["min_pressure_chamber"] == "P_1l"
    assert "warning: chamber pressures reach the vapour pressure" in captured.err
    assert cli.main(["damping", "--config", "IC-I", "--velocity=-0.6", "--no-cavitation", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["cavitation"] is False and out["rows"][0]["min_pressure_pa"] < 0


def test_cli_limits(capsys):
    assert cli.main(["limits", "--config", "UC", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    plain = next(r for r in rows if r["valve"] == "none" and r["mode"] == "vertical")
    assert plain["onset_extension_m_per_s"] == pytest.approx(-uc_onset(P), abs=2e-4)


# --- time domain ------------------------------------------------------------------------------


def physical(name, params=P, **kw):
    return vehicle.VehicleSystem(configs.get(name), params, "derived", compressible=True, **kw)


@pytest.mark.parametrize("name", ["UC", "IC-I"])
def test_aerated_compressible_struts_agree_with_the_incompressible_where_nothing_cavitates(name):
    bump = excitation.RoadPulse("out")
    plain = simulation.simulate(vehicle.VehicleSystem(configs.get(name), P, "derived"), bump, 2.0)
    aerated = simulation.simulate(physical(name), bump, 2.0)
    assert plain.success and aerated.success
    assert plain.validity["cavitation_s"] == 0
    error = np.max(np.abs(aerated["theta_s"] - plain["theta_s"])) / np.max(np.abs(plain["theta_s"]))
    assert error < 0.05  # the compressible oil's own effect at E = 7e8 Pa is 2.7 % (docs/models.md)


@pytest.mark.parametrize("name", ["UC", "IC-I", "IC-II", "IC-IIa"])
def test_floors_hold_under_extreme_inputs(name):
    # 0.3 m bumps and an 8 m/s^2 step: no chamber at or below the vapour pressure, no gas volume
    # at zero, never a NaN or an emptied chamber. The in-phase bump and the step complete; the out-of-phase
    # 0.3 m bump rolls the axle itself by 0.6 / 2.06 = 0.29 rad (the tyre track, eq 2.5's geometry) and the body
    # past eq 2.5's small-angle range of 0.35 rad, where the run ends saying so
    for exc, completes in (
        (excitation.RoadPulse("in", height=0.3), True),
        (excitation.RoadPulse("out", height=0.3), False),
        (excitation.LateralStep(magnitude=8.0), True),
    ):
        r = simulation.simulate(physical(name), exc, 3.0)
        assert r.success == completes, r.message
        assert r.success or "small-angle range" in r.message, r.message
        for k in ("P_1l", "P_1r", "P_2l", "P_2r", "P_3l", "P_3r"):
            assert np.min(r[k]) > P.fluid.vapour_pressure
        assert np.min(r["V_4l"]) > 0 and np.min(r["V_4r"]) > 0
        assert all(np.all(np.isfinite(v)) for v in r.series.values())


def test_large_bump_goes_through_the_stops_not_the_volume_guard():
    bump = excitation.RoadPulse("in", height=0.3)
    bare = simulation.simulate(
        vehicle.VehicleSystem(configs.get("IC-I"), P, "derived", assumptions=vehicle.Assumptions(end_stops=False)),
        bump,
        3.0,
    )
    r = simulation.simulate(vehicle.VehicleSystem(configs.get("IC-I"), P, "derived"), bump, 3.0)
    assert r.success, r.message
    assert r.validity["stop_contacts"]["count"] >= 1 and np.max(r["x_l"]) < P.strut.bump_clearance + 0.05
    # without stops the strut runs past its stroke: the run completes and its validity block says for how long
    assert bare.success and bare.validity["stroke_exceeded_s"] > 0


def test_energy_is_conserved_through_stop_contact():
    # no damping (orifice drops scale with the density, pipe drops with the viscosity), stops without
    # damping, linear tyres: gas, stop, tyre and kinetic energy together are conserved
    p = P.replace(
        {"fluid.density": 1e-9, "fluid.viscosity": 1e-12, "vehicle.tyre_damping": 0.0, "strut.stop_damping": 0.0}
    )
    bump = excitation.RoadPulse("in", height=0.12, start=0.1)
    system = vehicle.VehicleSystem(
        configs.get("IC-I"), p, "derived", assumptions=vehicle.Assumptions(tyre_lift_off=False)
    )
    r = simulation.simulate(system, bump, 2.0, rtol=1e-10, atol=1e-12)
    assert r.success, r.message
    assert r.validity["stop_contacts"]["count"] >= 1
    after = r.time > bump.start + bump.duration + 0.01
    energy = r["energy"][after]
    assert np.ptp(energy) < 1e-6 * np.max(np.abs(energy))


def test_tyre_lift_off_is_reported_and_the_tyre_never_pulls():
    step = excitation.LateralStep(magnitude=8.0)
    r = simulation.simulate(vehicle.VehicleSystem(configs.get("UC"), P, "derived"), step, 3.0)
    assert r.validity["tyre_lift_off_s"] > 0
    assert np.min(r["tyre_load_r"]) >= 0 and np.min(r["tyre_load_linear_r"]) < 0
    linear = simulation.simulate(
        vehicle.VehicleSystem(configs.get("UC"), P, "derived", assumptions=vehicle.Assumptions(tyre_lift_off=False)),
        step,
        3.0,
    )
    assert linear.validity.get("tyre_pulls_road") and np.min(linear["tyre_load_r"]) < 0


def test_results_are_unchanged_where_no_limit_is_reached():
    bump = excitation.RoadPulse("out")
    thesis = vehicle.Assumptions(end_stops=False, tyre_lift_off=False)
    a = simulation.simulate(vehicle.VehicleSystem(configs.get("IC-II"), P, "derived"), bump, 3.0)
    b = simulation.simulate(vehicle.VehicleSystem(configs.get("IC-II"), P, "derived", assumptions=thesis), bump, 3.0)
    assert a.validity["stop_contacts"]["count"] == 0 and a.validity["tyre_lift_off_s"] == 0
    # equal within the solver tolerance (rtol 1e-7): the tyre law's (W_t + F) - W_t differs by rounding
    assert np.max(np.abs(a["theta_s"] - b["theta_s"])) < 1e-6 * np.max(np.abs(a["theta_s"]))


def test_incompressible_runs_report_chamber_pressures_below_the_floor():
    r = simulation.simulate(
        vehicle.VehicleSystem(configs.get("IC-I"), P, "derived"), excitation.RoadPulse("out", height=0.3), 1.0
    )
    block = r.validity
    assert block["cavitation_s"] > 0 and any("cavitate" in w for w in block["warnings"])
    assert min(m["pa"] for m in block["min_pressure_pa"].values()) < P.fluid.vapour_pressure


def test_mirror_symmetry_with_stops_and_lift_off():
    # the same out-of-phase pulse under the other side: the mirrored response, stops and tyres swapped
    t = np.linspace(0, 1.5, 1501)
    road = excitation.RoadPulse("out", height=0.15).sample(t)
    a = excitation.TimeSeries(tuple(t), tuple(road["x_ol"]), tuple(road["x_or"]), tuple(0 * t))
    b = excitation.TimeSeries(tuple(t), tuple(road["x_or"]), tuple(road["x_ol"]), tuple(0 * t))
    system = vehicle.VehicleSystem(configs.get("IC-IIa"), P, "derived")
    ra, rb = simulation.simulate(system, a, 1.5), simulation.simulate(system, b, 1.5)
    assert ra.success and rb.success
    assert ra.validity["stop_contacts"]["count"] + ra.validity["tyre_lift_off_s"] > 0  # the limits act
    scale = np.max(np.abs(ra["theta_s"]))
    assert np.max(np.abs(ra["theta_s"] + rb["theta_s"])) < 1e-5 * scale
    for left, right in (("F_stop_l", "F_stop_r"), ("tyre_load_l", "tyre_load_r"), ("P_1l", "P_1r")):
        assert np.max(np.abs(ra[left] - rb[right])) <= 1e-5 * max(np.max(np.abs(ra[left])), 1.0)


def test_cli_simulate_prints_warnings_on_stderr_not_in_json(capsys):
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-out-of-phase",
                "--amplitude",
                "0.25",
                "--duration",
                "0.7",
                "--json",
            ]
        )
        == 0
    )
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["validity"]["cavitation_s"] > 0
    assert "hpmodel simulate: warning: oil pressure" in captured.err
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-in-phase",
                "--duration",
                "1",
                "--no-stops",
                "--no-lift-off",
                "--json",
            ]
        )
        == 0
    )
    summary = json.loads(capsys.readouterr().out)
    assert summary["end_stops"] is False and summary["tyre_lift_off"] is False


def test_sweep_designs_carry_the_validity_of_their_single_runs():
    # one set of checks for every path: a design of a sweep is judged as its own run is
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, "derived")
    bump = excitation.RoadPulse("out", height=0.25)
    areas = [4e-5, 1.2e-4]
    result = simulation.sweep(system, bump, 0.7, {"strut.orifice_area": areas}, output_step=1e-3)
    for i, area in enumerate(areas):
        alone = simulation.simulate(
            vehicle.VehicleSystem(configs.get("IC-I"), P.replace({"strut.orifice_area": area}), "derived"), bump, 0.7
        )
        swept, single = result.validity(i), alone.validity
        assert swept["cavitation_s"] == pytest.approx(single["cavitation_s"], abs=2e-3)
        for k, m in single["min_pressure_pa"].items():
            assert swept["min_pressure_pa"][k]["pa"] == pytest.approx(m["pa"], rel=1e-4, abs=100.0)
