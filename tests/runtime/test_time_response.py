"""Roll-plane vehicle in the time domain (issue 4): equations, invariants, limits, bad input.

Reference values name their source: Table 3.1 (vehicle) and Table 3.3 (strut rates) enter
independent closed forms (two-mass bounce and roll oscillators); everything else is an
invariant (mirror symmetry, energy) or a limit (linearisation, valve with G = 1); the compiled
right-hand side is held against the same run uncompiled.
"""

import json
import math
import os
import shutil

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from derive import vehicle as dv
from derive.symbols import F_l, F_r, K_e, K_t, L_s, L_t
from hpmodel import analysis, cli, configs, excitation, files, signals, simulation, suspension, valves, vehicle
from hpmodel.params import Parameters
from hpmodel.simulation import integration

P = Parameters()
CONFIGS = list(configs.PRESETS)
#: Table 3.1
M_S, I_S, M_U, I_U, K_TYRE, L_TYRE, H_2, G = 17748.0, 32000.0, 2500.0, 3050.0, 3574800.0, 1.03, 1.179, 9.81
#: tyres per side: one under each of Table 3.1's N_u = 2 struts (vehicle.tyres_per_side, the lumping
#: Tables 4.2 and 4.4 support; tests/test_chapter4.py varies it)
N_T = 2
#: Table 3.3, per strut (vertical rate) and per strut pair (roll stiffness)
K_VERTICAL, K_ROLL = {"UC": 406.7e3}, {"UC": 520.6e3, "UC-RB": 851.8e3}


def system(name, model="derived", valve=None, params=P, **assumptions):
    return vehicle.VehicleSystem(configs.get(name), params, model, valve, vehicle.Assumptions(**assumptions))


def two_mass_frequencies(m1, m2, k1, k2, destabilising=0.0):
    """Undamped frequencies [Hz] of body 1 on spring k1 on body 2 on spring k2 to ground."""
    k = np.array([[k1 - destabilising, -k1], [-k1, k1 + k2]])
    lam = np.linalg.eigvals(np.linalg.solve(np.diag([m1, m2]), k))
    return np.sort(np.sqrt(lam.real)) / (2 * math.pi)


# --- equations -------------------------------------------------------------------------------


def test_derived_vehicle_equations_are_newton_euler():
    acc = dv.equations()
    xs, ths, xu, thu = dv.COORDINATES
    # eq 2.1 and 2.2 agree with the printed ones; strut reactions act on the unsprung mass
    assert sp.simplify(acc[xs] * dv.MASSES[0] - (F_l + F_r)) == 0
    unsprung = (acc[thu] * dv.MASSES[3]).subs({s: 0 for s in dv.COORDINATES + dv.VELOCITIES + dv.ROAD})
    assert sp.simplify(unsprung - L_s * (F_l - F_r)) == 0
    # a symmetric vehicle: unsprung roll alone produces no bounce force, tyres resist it
    bounce = (acc[xu] * dv.MASSES[2]).subs({s: 0 for s in (xs, ths, xu) + dv.VELOCITIES + dv.ROAD + (F_l, F_r)})
    assert bounce == 0
    roll = (acc[thu] * dv.MASSES[3]).subs({s: 0 for s in (xs, ths, xu) + dv.VELOCITIES + dv.ROAD + (F_l, F_r)})
    assert sp.simplify(roll + (2 * K_t * L_t**2 + K_e) * thu) == 0


def test_printed_eqs_2_3_and_2_4_break_the_symmetry_the_errata_records():
    from hpmodel.thesis import errata

    entries = {e["equation"]: e for e in errata.report()["entries"] if e["configs"] == "vehicle"}
    assert [entries[k]["verdict"] for k in ("2.1", "2.2", "2.3", "2.4", "2.5")] == [
        "agrees",
        "agrees",
        "differs",
        "differs",
        "agrees",
    ]
    assert entries["2.3"]["evidence"]["limits"]["unsprung roll only"]["vanishes"] is False
    assert entries["2.4"]["evidence"]["limits"]["opposite side forces only"]["vanishes"] is False
    assert entries["2.4"]["evidence"]["limits"]["in-phase road input only"]["vanishes"] is True


@pytest.mark.parametrize("name", ["UC", "UC-RB"])
@pytest.mark.parametrize("count,gravity", [(True, True), (True, False), (False, False)])
def test_linearised_roll_frequency_matches_the_two_mass_closed_form(name, count, gravity):
    # sprung roll on N_u (or 1) times Table 3.3's pair stiffness, on the tyres' 2 N_t K_t L_t^2 (Table 3.1)
    n = 2 if count else 1
    f = two_mass_frequencies(I_S, I_U, n * K_ROLL[name], 2 * N_T * K_TYRE * L_TYRE**2, M_S * G * H_2 if gravity else 0)
    ours = analysis.roll_frequency(system(name, count_struts=count, gravity_roll_moment=gravity))
    assert ours == pytest.approx(f[0], rel=5e-3)


def test_linearised_bounce_frequency_matches_the_two_mass_closed_form():
    # sprung bounce on 2 N_u struts of Table 3.3's vertical rate, on 2 N_t tyres (Table 3.1)
    f = two_mass_frequencies(M_S, M_U, 4 * K_VERTICAL["UC"], 2 * N_T * K_TYRE)
    modes = analysis.linearise(system("UC")).modes
    bounce = max(modes, key=lambda m: m.participation["x_s"])
    assert bounce.frequency_hz == pytest.approx(f[0], rel=5e-3)


# --- invariants ------------------------------------------------------------------------------


def run(name, source, duration=3.0, model="derived", valve=None, params=P, **kw):
    r = simulation.simulate(system(name, model, valve, params), source, duration, **kw)
    assert r.success, r.message
    return r


@pytest.mark.parametrize("model", ["derived", "published"])
@pytest.mark.parametrize("name", CONFIGS)
def test_in_phase_bump_produces_no_roll(name, model):
    if (name, model) == ("IC-IIa", "published"):
        pytest.skip("the published IC-IIa forces cannot be integrated (test_published_ic_iia_is_reported)")
    r = run(name, excitation.RoadPulse("in"), model=model)
    assert np.max(np.abs(r["x_s"])) > 0.01
    assert np.max(np.abs(r["theta_s"])) < 1e-12 and np.max(np.abs(r["theta_u"])) < 1e-12


def _mirrored_pulses(height):
    t = np.linspace(0, 2, 2001)
    road = excitation.RoadPulse("out", height=height).sample(t)
    a = excitation.TimeSeries(tuple(t), tuple(road["x_ol"]), tuple(road["x_or"]), tuple(0 * t))
    b = excitation.TimeSeries(tuple(t), tuple(road["x_or"]), tuple(road["x_ol"]), tuple(0 * t))
    return a, b


@pytest.mark.parametrize("name", ["UC-RB", "IC-I", "IC-IIa"])
def test_out_of_phase_response_is_mirrored_and_its_bounce_vanishes_with_amplitude(name):
    a, b = _mirrored_pulses(0.05)
    ra, rb = run(name, a, 2.0), run(name, b, 2.0)
    scale = np.max(np.abs(ra["theta_s"]))
    assert np.max(np.abs(ra["theta_s"] + rb["theta_s"])) < 1e-5 * scale
    assert np.max(np.abs(ra["x_s"] - rb["x_s"])) < 1e-5 * np.max(np.abs(ra["x_s"]))
    # bounce is even in the input (mirror symmetry) and comes from the nonlinear laws only: at small
    # inputs it shrinks as their square, so bounce / roll falls with the amplitude
    ra = run(name, _mirrored_pulses(0.002)[0], 2.0)
    scale = np.max(np.abs(ra["theta_s"]))
    small = run(name, _mirrored_pulses(0.0002)[0], 2.0)
    ratio_big = np.max(np.abs(ra["x_s"])) / scale
    ratio_small = np.max(np.abs(small["x_s"])) / np.max(np.abs(small["theta_s"]))
    assert ratio_small < 0.2 * ratio_big


@pytest.mark.parametrize("name", ["UC-RB", "IC-I", "IC-IIa"])
def test_energy_is_conserved_without_damping(name):
    # damping removed: orifice drops scale with the density, pipe drops with the viscosity; no tyre
    # damping; the road is still after the bump
    p = P.replace({"fluid.density": 1e-9, "fluid.viscosity": 1e-12, "vehicle.tyre_damping": 0.0})
    bump = excitation.RoadPulse("out", height=0.02, start=0.1)
    r = run(name, bump, 3.0, params=p, rtol=1e-10, atol=1e-12)
    after = r.time > bump.start + bump.duration + 0.01
    energy = r["energy"][after]
    assert np.ptp(energy) < 1e-7 * np.max(np.abs(energy))
    assert np.max(np.abs(r["theta_s"])) > 1e-3


def test_damping_dissipates_energy():
    bump = excitation.RoadPulse("out", height=0.02, start=0.1)
    r = run("IC-I", bump, 3.0)
    after = r.time > bump.start + bump.duration
    assert np.all(np.diff(r["energy"][after]) <= 1e-9 * np.max(r["energy"]))


def test_small_amplitude_response_matches_the_linearisation():
    s = system("IC-I")
    lin = analysis.linearise(s)
    errors = []
    for height in (1e-4, 1e-5):
        bump = excitation.RoadPulse("in", height=height)
        r = run("IC-I", bump, 2.0, rtol=1e-9, atol=1e-12)
        t = ca.SX.sym("t")
        X = ca.SX.sym("X", 8)
        u = ca.vertcat(*bump.road(t), bump.lateral(t))
        f = ca.integrator(
            "linear",
            "cvodes",
            {"t": t, "x": X, "ode": ca.DM(lin.A) @ X + ca.DM(lin.B) @ u},
            0.0,
            r.time[1:],
            {"reltol": 1e-10, "abstol": 1e-14, "max_step_size": 0.01},
        )
        x_lin = np.concatenate([[0.0], np.array(f(x0=np.zeros(8))["xf"].full())[0]])
        errors.append(np.max(np.abs(r["x_s"] - x_lin)) / np.max(np.abs(x_lin)))
    # the quadratic orifice law makes the relative difference proportional to the amplitude
    assert errors[1] < 0.01
    assert errors[0] / errors[1] == pytest.approx(10, rel=0.3)


def test_a_pulse_shorter_than_the_default_step_is_resolved():
    short = excitation.RoadPulse("in", height=1e-3, frequency=250.0, start=0.5)  # 2 ms long
    resolved = run("UC", short, 1.0)
    fine = run("UC", short, 1.0, max_step=5e-5)
    assert np.max(resolved["x_u"]) > 1e-5
    assert np.max(np.abs(resolved["x_u"] - fine["x_u"])) < 0.01 * np.max(fine["x_u"])
    coarse = run("UC", short, 1.0, max_step=0.1)  # a step not tied to the input skips it
    assert np.max(np.abs(coarse["x_u"])) < 0.1 * np.max(fine["x_u"])


# --- valves and models -----------------------------------------------------------------------


@pytest.mark.parametrize("name", ["UC", "IC-I", "IC-IIa"])
def test_a_damping_valve_that_adds_no_area_equals_no_valve(name):
    bump = excitation.RoadPulse("out")
    plain = run(name, bump, 2.0)
    with_valve = run(name, bump, 2.0, valve=valves.DampingValve(area_ratio=1.0))
    assert with_valve.info["solver"] == "idas" and plain.info["solver"] == "cvodes"
    assert np.max(np.abs(with_valve["theta_s"] - plain["theta_s"])) < 1e-4 * np.max(np.abs(plain["theta_s"]))


def test_damping_valves_lower_the_acceleration_peaks():
    # section 4.3.2: damping valves reduce the acceleration response to the in-phase bump
    plain, valved = (
        run("IC-I", excitation.RoadPulse("in")),
        run("IC-I", excitation.RoadPulse("in"), valve=valves.DampingValve()),
    )
    assert np.max(np.abs(valved["xdd_s"])) < np.max(np.abs(plain["xdd_s"]))


def test_published_ic_iia_is_reported_not_returned_as_nan():
    r = simulation.simulate(system("IC-IIa", "published"), excitation.LateralStep(), 2.0)
    assert not r.success and "CVODES failed between t = " in r.message
    assert all(np.all(np.isfinite(v)) for v in r.series.values())


@pytest.mark.parametrize("gravity", [True, False])
def test_static_roll_under_lateral_acceleration_matches_the_closed_form(gravity):
    # theta_s = m_s h_2 a_y / (k - m_s g h_2), k: 2 x Table 3.3's pair stiffness in series with the tyres
    lin = analysis.linearise(system("UC-RB", gravity_roll_moment=gravity))
    x_static = -np.linalg.solve(lin.A, lin.B @ np.array([0, 0, 0, 0, 1.0]))
    k = 1 / (1 / (2 * K_ROLL["UC-RB"]) + 1 / (2 * N_T * K_TYRE * L_TYRE**2))
    assert x_static[1] == pytest.approx(M_S * H_2 / (k - (M_S * G * H_2 if gravity else 0)), rel=5e-3)


# --- bad input -------------------------------------------------------------------------------


@pytest.mark.parametrize("duration", [-1.0, 0.0, math.nan])
def test_bad_duration(duration):
    with pytest.raises(simulation.SimulationError, match="duration"):
        simulation.simulate(system("UC"), excitation.LateralStep(), duration)


def test_unknown_excitation_and_bad_settings():
    with pytest.raises(excitation.ExcitationError, match="unknown excitation 'jump'"):
        excitation.get("jump")
    with pytest.raises(excitation.ExcitationError, match="pulse height"):
        excitation.RoadPulse(height=-0.1)
    with pytest.raises(excitation.ExcitationError, match="unknown phase"):
        excitation.Harmonic(phase="sideways")


@pytest.mark.parametrize(
    "text,match",
    [
        ("t,x_ol\n0,0\n0.1,abc\n", "line 3, column x_ol: 'abc' is not a number"),
        ("t,x_ol\n0,0\n0,0.01\n", "line 3: t = 0 s does not increase on line 2's 0 s: times must increase strictly"),
        ("x_ol\n0\n", "line 1: missing column.s. t"),
        ("t,z\n0,0\n1,0\n", "unknown column.s. 'z'"),
        ("t,x_ol\n0,0\n", "at least two samples"),
    ],
)
def test_malformed_csv(tmp_path, text, match):
    path = tmp_path / "road.csv"
    path.write_text(text)
    with pytest.raises(excitation.ExcitationError, match=match):
        excitation.get(f"csv:{path}")


def test_csv_input_drives_the_vehicle(tmp_path):
    path = tmp_path / "road.csv"
    t = np.linspace(0, 1, 101)
    path.write_text("t,x_ol,x_or\n" + "".join(f"{a},{0.01 * math.sin(6 * a)},{0.0}\n" for a in t))
    r = run("IC-I", excitation.get(f"csv:{path}"), 1.0)
    assert np.max(np.abs(r["theta_s"])) > 1e-4
    assert r["x_ol"][500] == pytest.approx(0.01 * math.sin(3.0), rel=1e-6)


def test_a_stroke_that_collapses_the_gas_volume_is_an_error_not_nan():
    stiff = P.replace({"vehicle.tyre_stiffness": 1e9, "vehicle.tyres_per_side": 1})
    r = simulation.simulate(system("UC", params=stiff), excitation.RoadPulse("in", height=1.0, frequency=20.0), 1.0)
    assert not r.success
    assert "gas volume of the left strut fell to" in r.message and "valid: volumes above 5% of static" in r.message
    assert all(np.all(np.isfinite(v)) for v in r.series.values())


def test_interconnection_valve_uses_that_cannot_be_simulated_are_refused():
    with pytest.raises(vehicle.VehicleError, match="flow-sensed"):
        system("IC-I", valve=valves.InterconnectionValve(sensing="total"))
    with pytest.raises(vehicle.VehicleError, match="incompressible struts only"):
        vehicle.VehicleSystem(configs.get("IC-I"), P, valve=valves.InterconnectionValve(), compressible=True)
    with pytest.raises(valves.ValveError, match="no interconnecting pipes"):
        system("UC", valve=valves.InterconnectionValve())


OPEN = valves.InterconnectionValve(closing_velocity=1e3, closed_velocity=2e3)  # stays at the bore D
EARLY = valves.InterconnectionValve(closing_velocity=0.005, closed_velocity=0.05)  # shut by 0.05 m/s


@pytest.mark.parametrize("name", ["IC-I", "IC-IIa"])
def test_a_fully_open_interconnection_valve_equals_no_valve(name):
    # derived model: the open valve is the pipe itself (eq 3.11 as derived; the published one doubles it)
    bump = excitation.RoadPulse("out")
    plain, open_ = run(name, bump, 2.0), run(name, bump, 2.0, valve=OPEN)
    assert np.max(np.abs(open_["theta_s"] - plain["theta_s"])) < 1e-6 * np.max(np.abs(plain["theta_s"]))


@pytest.mark.parametrize("name", ["IC-I", "IC-IIa"])
def test_a_closing_interconnection_valve_dissipates_and_keeps_the_symmetry(name):
    bump = excitation.RoadPulse("out", start=0.1)
    plain, shut = run(name, bump, 3.0), run(name, bump, 3.0, valve=EARLY)
    # the valve acts (the pipes close) and, the derived valve-and-pipe drop being dissipative, the
    # energy never grows once the road is still; whether it damps the roll better than the open pipe
    # depends on the vehicle (with one tyre per side it did, with two it does not: the closed pipes
    # stiffen the struts)
    assert np.max(np.abs(shut["theta_s"] - plain["theta_s"])) > 0.05 * np.max(np.abs(plain["theta_s"]))
    after = shut.time > bump.start + bump.duration
    assert np.all(np.diff(shut["energy"][after]) <= 1e-9 * np.max(shut["energy"]))
    in_phase = run(name, excitation.RoadPulse("in"), 2.0, valve=EARLY)
    assert np.max(np.abs(in_phase["theta_s"])) < 1e-12


def test_interconnection_valve_in_both_models_through_the_cli(capsys):
    for model in ("derived", "published"):
        assert (
            cli.main(
                [
                    "simulate",
                    "--config",
                    "IC-II",
                    "--excitation",
                    "bump-in-phase",
                    "--valves",
                    "interconnection",
                    "--model",
                    model,
                    "--duration",
                    "1",
                    "--json",
                ]
            )
            == 0
        )
        assert json.loads(capsys.readouterr().out)["valve"] == "interconnection"


# --- result and CLI ----------------------------------------------------------------------------


def test_result_exports_csv(tmp_path):
    r = run("UC", excitation.RoadPulse("in"), 1.0, output_step=0.01)
    path = r.to_csv(tmp_path / "run.csv")
    data = np.genfromtxt(path, delimiter=",", names=True)
    assert len(data) == 101 and data["t"][-1] == pytest.approx(1.0)
    assert np.allclose(data["x_s"], r["x_s"])


def test_result_exports_parquet_or_says_what_it_needs(tmp_path):
    r = run("UC", excitation.RoadPulse("in"), 0.5, output_step=0.01)
    try:
        import pyarrow.parquet as pq
    except ImportError:
        with pytest.raises(files.FileFormatError, match="Parquet output needs pyarrow"):
            r.to_parquet(tmp_path / "run.parquet")
        return
    table = pq.read_table(r.to_parquet(tmp_path / "run.parquet"))
    assert np.allclose(table.column("x_s").to_numpy(), r["x_s"])


def test_cli_simulate_json(capsys, tmp_path):
    code = cli.main(
        [
            "simulate",
            "--config",
            "IC-I",
            "--excitation",
            "bump-out-of-phase",
            "--duration",
            "2",
            "--out",
            str(tmp_path / "r.csv"),
            "--plot",
            str(tmp_path / "r.png"),
            "--json",
        ]
    )
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["success"] and summary["config"] == "IC-I" and summary["solver"] == "cvodes"
    assert summary["responses"]["theta_s"]["peak_signed_rad"] != 0
    assert (tmp_path / "r.png").stat().st_size > 0 and (tmp_path / "r.csv").stat().st_size > 0


def test_cli_out_of_phase_harmonic_rolls_without_bouncing_in_the_linear_range(capsys):
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "UC-RB",
                "--excitation",
                "harmonic",
                "--phase",
                "out",
                "--amplitude",
                "0.001",
                "--frequency",
                "2",
                "--duration",
                "3",
                "--json",
            ]
        )
        == 0
    )
    responses = json.loads(capsys.readouterr().out)["responses"]
    # bounce (from the springs' nonlinearity only) below 5 % of the roll motion at the struts (L_s = 0.8 m,
    # Table 3.1)
    assert responses["x_s"]["peak_magnitude_m"] < 0.05 * 0.8 * responses["theta_s"]["peak_magnitude_rad"]


def test_cli_simulate_errors(capsys):
    assert cli.main(["simulate", "--config", "IC-I", "--excitation", "jump"]) == 2
    assert "unknown excitation 'jump'" in capsys.readouterr().err
    # a run that fails is a failed computation (exit 1), with the result and where and why it failed
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-IIa",
                "--model",
                "published",
                "--excitation",
                "lateral-step",
                "--duration",
                "1",
            ]
        )
        == 1
    )
    assert "CVODES failed between" in capsys.readouterr().err


# --- compressible struts ---------------------------------------------------------------------


def compressible(name, params=P, valve=None, assumptions=vehicle.Assumptions()):
    return vehicle.VehicleSystem(configs.get(name), params, "derived", valve, assumptions, compressible=True)


@pytest.mark.parametrize("name", ["UC", "IC-I", "IC-IIa"])
def test_compressible_struts_recover_the_incompressible_model_as_e_grows(name):
    # the thesis' struts: no stops (the incompressible model has no floating-piston travel limit)
    bump = excitation.RoadPulse("out")
    plain = simulation.simulate(system(name, end_stops=False), bump, 2.0)
    errors = []
    for modulus in (7e8, 7e10):
        # the thesis' constant-E oil: no entrained air (with air the modulus stays finite as E grows)
        p = P.replace({"fluid.bulk_modulus": modulus, "strut.seal_friction": 0.0, "fluid.entrained_air": 0.0})
        r = simulation.simulate(compressible(name, p, assumptions=vehicle.Assumptions(end_stops=False)), bump, 2.0)
        assert r.success, r.message
        errors.append(np.max(np.abs(r["theta_s"] - plain["theta_s"])) / np.max(np.abs(plain["theta_s"])))
    assert errors[1] < 2e-3 and errors[1] < 0.2 * errors[0]


def test_soft_oil_changes_the_response():
    # E = 7e7 Pa (section 3.2.1's soft case) softens the struts: a visible difference from 7e8 Pa
    bump = excitation.RoadPulse("out")
    stiff = simulation.simulate(compressible("IC-I"), bump, 2.0)
    soft = simulation.simulate(compressible("IC-I", P.replace({"fluid.bulk_modulus": 7e7})), bump, 2.0)
    assert stiff.success and soft.success
    assert np.max(np.abs(soft["theta_s"] - stiff["theta_s"])) > 0.02 * np.max(np.abs(stiff["theta_s"]))


@pytest.mark.parametrize("name", ["UC-RB", "IC-II", "IC-IIa"])
def test_compressible_in_phase_bump_produces_no_roll(name):
    r = simulation.simulate(compressible(name), excitation.RoadPulse("in"), 2.0)
    assert r.success, r.message
    assert np.max(np.abs(r["theta_s"])) < 1e-12
    # equal to the solver's absolute tolerance on pressures: atol 1e-8 times their 1e6 Pa scale
    assert np.max(np.abs(r["P_1l"] - r["P_1r"])) < 1e-8 * suspension.STATE_SCALE["P_"]


def test_compressible_dissipation_is_never_negative():
    from hpmodel import model as hm

    f = hm.function("derived", "compressible_cross_13")
    p = hm.vector("derived", "compressible_cross_13", "p", hm.values(configs.get("IC-I"), P, "derived"))
    rng = np.random.default_rng(1)
    for _ in range(200):
        s = np.concatenate([3.7e6 + rng.normal(0, 5e5, 6), rng.normal(0, 0.01, 2), rng.normal(0, 0.3, 2)])
        assert float(f(rng.normal(0, 0.02, 2), rng.normal(0, 0.3, 2), s, p)[5]) >= 0


def test_compressible_damping_valve_is_explicit():
    r = simulation.simulate(compressible("IC-I", valve=valves.DampingValve()), excitation.RoadPulse("in"), 2.0)
    assert r.success and r.info["solver"] == "cvodes" and r.info["compressible"]
    plain = simulation.simulate(compressible("IC-I"), excitation.RoadPulse("in"), 2.0)
    assert np.max(np.abs(r["xdd_s"])) < np.max(np.abs(plain["xdd_s"]))


def test_an_emptied_chamber_is_reported():
    # without stops a UC strut extends 8 cm under the 3 m/s^2 step: more than its 1 L chamber 2 can give
    # (it empties at V_2 / A_FP = 1e-3 / 0.01194 = 8.4 cm)
    bare = vehicle.VehicleSystem(
        configs.get("UC"), P, "derived", compressible=True, assumptions=vehicle.Assumptions(end_stops=False)
    )
    r = simulation.simulate(bare, excitation.LateralStep(), 3.0)
    assert not r.success and "oil volume of chamber 2 of the right strut fell to" in r.message
    assert all(np.all(np.isfinite(v)) for v in r.series.values())
    # the rebound stop (met at 6 cm) holds it
    r = simulation.simulate(compressible("UC"), excitation.LateralStep(), 3.0)
    assert r.success, r.message
    assert r.validity["stop_contacts"]["count"] >= 1 and np.min(r["x_l"]) > -0.084


def test_compressible_published_model_is_refused():
    with pytest.raises(vehicle.VehicleError, match="derived model only"):
        vehicle.VehicleSystem(configs.get("IC-I"), P, "published", compressible=True)


def test_cli_simulate_compressible(capsys):
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-IIa",
                "--excitation",
                "bump-in-phase",
                "--compressible",
                "--duration",
                "1",
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["compressible"] is True


def test_runs_from_two_threads_give_the_serial_results_and_keep_the_terminal(capfd):
    # the solvers' text capture redirects the process' file descriptors: two threads take turns, so
    # neither restores the other's sink (before, the terminal's output was lost after such runs)
    from concurrent.futures import ThreadPoolExecutor

    step = excitation.LateralStep()
    systems = [system(n) for n in ("UC", "IC-I", "IC-IIa")]
    serial = [simulation.simulate(s, step, 2.0, 0.01)["theta_s"] for s in systems]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(lambda s: simulation.simulate(s, step, 2.0, 0.01)["theta_s"], systems * 2))
    assert all(np.array_equal(a, b) for a, b in zip(serial * 2, threaded))
    print("the terminal is still there")
    assert "the terminal is still there" in capfd.readouterr().out


# --- sweeps ----------------------------------------------------------------------------------


def test_a_sweep_gives_what_single_runs_give():
    areas = [40e-6, 58e-6, 90e-6]
    bump = excitation.RoadPulse("out")
    swept = simulation.sweep(system("IC-I"), bump, 2.0, {"strut.orifice_area": areas}, output_step=0.01)
    assert swept.states["theta_s"].shape == (3, 201)
    for i, area in enumerate(areas):
        single = run("IC-I", bump, 2.0, params=P.replace({"strut.orifice_area": area}), output_step=0.01)
        assert np.max(np.abs(swept.states["theta_s"][i] - single["theta_s"])) < 1e-7
    # smaller orifices damp more: the roll after the bump decays faster
    assert swept.peak("thetad_s")[0] != swept.peak("thetad_s")[2]


def test_a_sweep_reports_designs_past_their_step_budget():
    # one internal step cannot cross the first 10 ms output interval (CVODES starts with a small step and grows
    # it): every design says so, none is dropped
    bump = excitation.RoadPulse("out")
    swept = simulation.sweep(system("IC-I"), bump, 0.5, {"strut.orifice_area": [40e-6, 58e-6]}, max_steps=1)
    assert len(swept.messages) == 2
    assert all("too many internal steps" in m and "between t = 0 s" in m for m in swept.messages)
    with pytest.raises(simulation.SimulationError, match="max_steps = 0 is out of range"):
        simulation.sweep(system("IC-I"), bump, 0.5, {"strut.orifice_area": [40e-6]}, max_steps=0)


@pytest.mark.skipif(shutil.which("gcc") is None, reason="no C compiler (CasADi's default, gcc)")
def test_a_compiled_right_hand_side_gives_the_uncompiled_run(tmp_path, monkeypatch, capsys):
    # reference: the same compressible run uncompiled (same integrator and tolerances); nothing left in
    # the working directory
    monkeypatch.chdir(tmp_path)
    s = vehicle.VehicleSystem(configs.get("IC-I"), P, "derived", compressible=True)
    bump = excitation.RoadPulse("out")
    plain, compiled = (simulation.simulate(s, bump, 1.5, 1e-3, jit=j) for j in (False, True))
    assert (plain.info["jit"], compiled.info["jit"]) == ("off", "compiled") and compiled.success
    # within twice the integrator's relative tolerance (1e-7) of the peak roll: the compiled code rounds
    # differently (-O2), so CVODES takes other steps
    assert np.max(np.abs(compiled["theta_s"] - plain["theta_s"])) < 2e-7 * np.max(np.abs(plain["theta_s"]))
    swept = simulation.sweep(system("IC-I"), bump, 0.5, {"strut.orifice_area": [40e-6, 58e-6]}, jit=True)
    assert swept.jit == "compiled" and all(swept.success)
    assert os.listdir(tmp_path) == []
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-out-of-phase",
                "--duration",
                "0.5",
                "--jit",
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["jit"] == "compiled"


def test_without_a_compiler_the_run_goes_uncompiled_and_says_so(monkeypatch, capsys):
    monkeypatch.setattr(integration, "JIT_COMPILER", "no-such-compiler")
    integration.integrator.cache_clear()
    integration.compiled_problem.cache_clear()
    bump = excitation.RoadPulse("out")
    r = simulation.simulate(system("IC-I"), bump, 0.5, 1e-3, jit=True)
    assert (
        r.success
        and r.info["jit"].startswith("not compiled: Compilation failed")
        and "no-such-compiler" in r.info["jit"]
    )
    plain = simulation.simulate(system("IC-I"), bump, 0.5, 1e-3)
    assert np.array_equal(r["theta_s"], plain["theta_s"])
    assert (
        cli.main(["simulate", "--config", "IC-I", "--excitation", "bump-out-of-phase", "--duration", "0.5", "--jit"])
        == 0
    )
    assert (
        "warning: --jit: the right-hand side ran uncompiled (not compiled: Compilation failed"
        in capsys.readouterr().err
    )
    with pytest.raises(simulation.SimulationError, match="jit goes with in-process sweeps"):
        simulation.sweep(system("IC-I"), bump, 0.5, {"strut.orifice_area": [40e-6]}, jit=True, scheduler="local:2")
    integration.integrator.cache_clear()
    integration.compiled_problem.cache_clear()


def test_bad_sweeps():
    bump = excitation.RoadPulse("out")
    with pytest.raises(vehicle.VehicleError, match="cannot sweep vehicle.sprung_mass"):
        simulation.sweep(system("IC-I"), bump, 1.0, {"vehicle.sprung_mass": [1e4, 2e4]})
    with pytest.raises(ValueError, match="pipe.length = -1.0 m is out of range"):
        simulation.sweep(system("IC-I"), bump, 1.0, {"pipe.length": [1.0, -1.0]})
    with pytest.raises(simulation.SimulationError, match="same number"):
        simulation.sweep(system("IC-I"), bump, 1.0, {"pipe.length": [1.0], "pipe.diameter": [0.02, 0.03]})
    with pytest.raises(vehicle.VehicleError, match="pipe.length cannot be free with the interconnection valve"):
        simulation.sweep(system("IC-I", valve=valves.InterconnectionValve()), bump, 1.0, {"pipe.length": [1.0]})
    with pytest.raises(ValueError, match="minimum_diameter = 0.05 m is out of range"):
        simulation.sweep(
            system("IC-I", valve=valves.InterconnectionValve()), bump, 1.0, {"valve.minimum_diameter": [0.05]}
        )
    with pytest.raises(vehicle.VehicleError, match="valve.area_ratio can be free only with a DampingValve"):
        simulation.sweep(system("IC-I"), bump, 1.0, {"valve.area_ratio": [2.0]})
    with pytest.raises(ValueError, match="area_ratio = 30.0 is out of range"):
        simulation.sweep(system("IC-I", valve=valves.DampingValve()), bump, 1.0, {"valve.area_ratio": [30.0]})


def test_cli_sweep(capsys):
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-IIa",
                "--excitation",
                "bump-out-of-phase",
                "--duration",
                "1",
                "--sweep",
                "pipe.length=1:3:3",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert (out["config"], out["swept"]) == ("IC-IIa", "pipe.length")
    rows = out["rows"]
    assert [r["pipe.length"] for r in rows] == [1.0, 2.0, 3.0] and all(
        r["peak_magnitude_theta_s_rad"] > 0 for r in rows
    )


@pytest.mark.parametrize("suffix", ["csv", "parquet"])
def test_sweep_summaries_and_series_to_tables(capsys, tmp_path, suffix):
    # simulate --sweep --summaries/--series: the JSON rows, one per design, and every design's states on
    # the output grid in one long table; read back (reference: the sweep's own JSON rows and its arrays)
    summaries, series = tmp_path / f"designs.{suffix}", tmp_path / f"states.{suffix}"
    assert (
        cli.main(
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-out-of-phase",
                "--duration",
                "0.5",
                "--sweep",
                "strut.orifice_area=5e-5:1e-4:3",
                "--summaries",
                str(summaries),
                "--series",
                str(series),
                "--json",
            ]
        )
        == 0
    )
    rows = json.loads(capsys.readouterr().out)["rows"]
    if suffix == "parquet":
        pq = pytest.importorskip("pyarrow.parquet")
        table, long = pq.read_table(summaries).to_pydict(), pq.read_table(series).to_pydict()
    else:
        import csv

        read = lambda path: {k: [r[k] for r in list(csv.DictReader(open(path)))] for k in next(csv.reader(open(path)))}  # noqa: E731
        table, long = read(summaries), read(series)
    assert [float(v) for v in table["strut.orifice_area"]] == [r["strut.orifice_area"] for r in rows]
    assert [float(v) for v in table["peak_magnitude_theta_s_rad"]] == [r["peak_magnitude_theta_s_rad"] for r in rows]
    designs = [int(d) for d in long["design"]]
    assert sorted(set(designs)) == [0, 1, 2] and designs.count(0) == 501  # 0 to 0.5 s by simulate's 1 ms
    first = [float(v) for d, v in zip(designs, long["theta_s"]) if d == 0]
    swept = simulation.sweep(system("IC-I"), excitation.RoadPulse("out"), 0.5, {"strut.orifice_area": [5e-5]}, 0.001)
    assert np.allclose(first, np.asarray(swept.states["theta_s"][0]), rtol=1e-9, atol=1e-12)
    assert (
        cli.main(["simulate", "--config", "IC-I", "--excitation", "bump-out-of-phase", "--summaries", str(summaries)])
        == 2
    )
    assert "goes with --sweep" in capsys.readouterr().err


# --- transmissibility (section 4.5) ------------------------------------------------------------

#: a hundredfold viscosity makes the (linear) pipe damping dominate at small amplitude, so that the
#: start transient dies out within the run
VISCOUS = P.replace({"fluid.viscosity": 8.2})


def test_small_amplitude_transmissibility_is_the_linearised_frequency_response():
    from hpmodel import transmissibility as tr

    s = system("IC-I", params=VISCOUS)
    lin = analysis.linearise(s)
    frequencies = [1.0, 3.0, 8.0]
    rows = tr.transmissibility(s, frequencies, "vertical", amplitude=1e-6)
    for f, row in zip(frequencies, rows):
        w = 2 * math.pi * f
        u = np.array([1, 1, 1j * w, 1j * w, 0])  # in-phase road, unit amplitude
        h = np.linalg.solve(1j * w * np.eye(8) - lin.A, lin.B @ u)
        assert row["settled"]
        assert row["sprung"] == pytest.approx(abs(h[0]), rel=0.01)
        assert row["unsprung"] == pytest.approx(abs(h[2]), rel=0.01)


def test_roll_transmissibility_uses_the_suspension_track():
    from hpmodel import transmissibility as tr

    s = system("IC-I", params=VISCOUS)
    lin = analysis.linearise(s)
    w = 2 * math.pi * 2.0
    u = np.array([1, -1, 1j * w, -1j * w, 0])  # out of phase
    h = np.linalg.solve(1j * w * np.eye(8) - lin.A, lin.B @ u)
    row = tr.transmissibility(s, [2.0], "roll", amplitude=1e-6)[0]
    assert row["sprung"] == pytest.approx(2 * 0.8 * abs(h[1]), rel=0.01)  # T = 2 L_s, Table 3.1


def test_transmissibility_bad_input_and_cli(capsys):
    from hpmodel import transmissibility as tr

    with pytest.raises(tr.TransmissibilityError, match="unknown mode"):
        tr.transmissibility(system("UC"), [1.0], "pitch")
    with pytest.raises(tr.TransmissibilityError, match="out of range"):
        tr.transmissibility(system("UC"), [0.1], "vertical", method="march")  # two periods in the window
    with pytest.raises(tr.TransmissibilityError, match="out of range"):
        tr.transmissibility(system("UC"), [60.0], "vertical")
    assert cli.main(["transmissibility", "--config", "UC", "--frequencies", "fast"]) == 2
    assert "frequency values 'fast': 'fast' is not a number" in capsys.readouterr().err
    assert cli.main(["transmissibility", "--config", "IC-II", "--frequencies", "1,2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["frequency_hz"] for r in out["rows"]] == [1.0, 2.0] and out["rows"][0]["sprung"] > 1


def test_linear_frequency_response_is_one_eigendecomposition_of_the_direct_solve(capsys):
    # independent: (j w I - A)^-1 B u solved at each frequency, u the unit road sine (in/out of phase)
    from hpmodel import transmissibility as tr

    s = system("IC-I")
    lin = analysis.linearise(s)
    f = np.array([0.3, 1.1, 4.0, 12.0])
    for mode, sign, body, scale in (("vertical", 1, 0, 1.0), ("roll", -1, 1, 2 * 0.8)):
        rows = tr.linear_transmissibility(s, f, mode)
        for fi, row in zip(f, rows):
            w = 2 * math.pi * fi
            u = np.array([1, sign, 1j * w, sign * 1j * w, 0])
            h = np.linalg.solve(1j * w * np.eye(8) - lin.A, lin.B @ u)
            assert row["sprung"] == pytest.approx(scale * abs(h[body]), rel=1e-9)
    assert cli.main(["transmissibility", "--config", "UC", "--linear", "--frequencies", "0.5:15:1000", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["rows"]) == 1000 and out["method"].startswith("linearised")
    assert 1.0 < out["peak_frequency_hz"]["sprung"] < 1.5  # Table 4.1: UC near 1.2 Hz


def test_compressible_runs_at_bdf_order_3_stay_within_their_stated_error():
    # integration.COMPRESSIBLE_MAX_ORDER: within 1e-7 rad of a reference integrated at rtol 1e-10
    bump = excitation.RoadPulse("out")
    system = compressible("IC-I")
    reference = simulation.simulate(system, bump, 3.0, rtol=1e-10, atol=1e-11)
    run_ = simulation.simulate(system, bump, 3.0)
    assert integration.COMPRESSIBLE_MAX_ORDER == 3
    assert np.max(np.abs(run_["theta_s"] - reference["theta_s"])) < 1e-7


# --- frequencies read off responses (issue 11, in part) ---------------------------------------


def test_dominant_frequency_recovers_a_damped_sine():
    # closed form: e^(-0.3 t) sin(2 pi 0.8 t) crosses zero upwards every 1/0.8 s
    t = np.linspace(0, 10, 4001)
    assert signals.dominant_frequency(t, np.exp(-0.3 * t) * np.sin(2 * math.pi * 0.8 * t)) == pytest.approx(
        0.8, rel=0.01
    )
    assert signals.dominant_frequency(t, 1 - np.exp(-t)) is None  # no oscillation: no frequency


def test_a_small_step_oscillates_at_the_linearised_roll_frequency():
    s = system("UC-RB", end_stops=False, tyre_lift_off=False)
    r = simulation.simulate(s, excitation.LateralStep(magnitude=0.01), 8.0)
    roll = max(analysis.linearise(s).modes, key=lambda m: m.participation["theta_s"])
    assert r.summary()["responses"]["theta_s"]["dominant_frequency_hz"] == pytest.approx(
        roll.damped_frequency_hz, rel=0.03
    )


def test_linearisation_about_a_deflected_state():
    s = system("UC-RB", end_stops=False, tyre_lift_off=False)
    at_rest = analysis.linearise(s, tuple(s.equilibrium), (0.0,) * 5)
    assert np.allclose(at_rest.A, analysis.linearise(s).A, rtol=1e-12, atol=1e-12)
    # the static roll under a_y is the linear closed form of the test above at small a_y (a linear spring)
    small = analysis.static_state(s, lateral=0.01)
    lin = analysis.linearise(s)
    linear = -np.linalg.solve(lin.A, lin.B @ np.array([0, 0, 0, 0, 0.01]))
    assert small[1] == pytest.approx(linear[1], rel=1e-3)
    # under 3 m/s^2 the gas springs are asymmetric: the roll mode softens (section 4.3.1 reads its
    # frequencies from that state)
    rolled = analysis.static_state(s, lateral=3.0)
    assert analysis.roll_frequency(s, tuple(rolled), (0, 0, 0, 0, 3.0)) < 0.95 * analysis.roll_frequency(s)
    with pytest.raises(vehicle.VehicleError, match="finite state"):
        analysis.linearise(s, (0.0, 1.0), (0.0,) * 5)
