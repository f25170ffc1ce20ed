"""Chapter 4 reconciled (issue 11): lumping, the roll-centre axis, the unsprung resonance reading and the
identification of the readings chapter 4 leaves unstated.

Reference values name their source: Table 3.1 (vehicle) and Table 3.3 (strut rates) enter independent
closed forms (two-mass oscillators, the roll block about the roll centre); the identification recovers
readings it was given; everything else is a limit (zero arm) or an invariant (energy).
"""

import json
import math

import numpy as np
import pytest
import sympy as sp

from derive import vehicle as dv
from derive.symbols import I_s, h_2, h_r, h_u, m_s
from hpmodel import analysis, cli, configs, excitation, fitting, simulation, vehicle
from hpmodel import transmissibility as tr
from hpmodel.params import Parameters
from hpmodel.thesis import identification

P = Parameters()
#: Table 3.1
M_S, I_S, M_U, I_U, K_TYRE, C_TYRE, L_TYRE, G = 17748.0, 32000.0, 2500.0, 3050.0, 3574800.0, 12000.0, 1.03, 9.81
H_2 = 1.179
#: Table 3.3, per strut (vertical rate) and per strut pair (roll stiffness), N_u = 2 (Table 3.1)
K_VERTICAL, K_ROLL, N_U = 406.7e3, {"UC": 520.6e3, "UC-RB": 851.8e3}, 2
THESIS = vehicle.Assumptions(end_stops=False, tyre_lift_off=False)


def system(name, params=P, **assumptions):
    return vehicle.VehicleSystem(
        configs.get(name),
        params,
        "derived",
        assumptions=vehicle.Assumptions(end_stops=False, tyre_lift_off=False, **assumptions),
    )


def frequencies(mass, stiffness):
    """Undamped frequencies [Hz] of ``M q'' + K q = 0`` (ascending)."""
    lam = np.linalg.eigvals(np.linalg.solve(np.asarray(mass, float), np.asarray(stiffness, float)))
    return np.sort(np.sqrt(lam.real)) / (2 * math.pi)


def mode(system_, coordinate):
    return max(analysis.linearise(system_).modes, key=lambda m: m.participation[coordinate]).frequency_hz


# --- lumping -----------------------------------------------------------------------------------


@pytest.mark.parametrize("tyres", [1, 2, 3])
def test_tyres_per_side_multiply_the_tyre_rates_in_bounce_and_roll(tyres):
    # bounce: sprung mass on 2 N_u struts of Table 3.3's rate, unsprung on 2 N_t tyres of Table 3.1's
    p = P.replace({"vehicle.tyres_per_side": tyres})
    s = system("UC", p, gravity_roll_moment=False)
    k_s, k_t = 2 * N_U * K_VERTICAL, 2 * tyres * K_TYRE
    bounce = frequencies(np.diag([M_S, M_U]), [[k_s, -k_s], [-k_s, k_s + k_t]])
    assert mode(s, "x_s") == pytest.approx(bounce[0], rel=5e-3)
    assert mode(s, "x_u") == pytest.approx(bounce[1], rel=5e-3)
    # roll: N_u pairs of Table 3.3's roll stiffness, on 2 N_t K_t L_t^2
    k_r, k_tr = N_U * K_ROLL["UC"], 2 * tyres * K_TYRE * L_TYRE**2
    roll = frequencies(np.diag([I_S, I_U]), [[k_r, -k_r], [-k_r, k_r + k_tr]])
    assert mode(s, "theta_s") == pytest.approx(roll[0], rel=5e-3)
    assert mode(s, "theta_u") == pytest.approx(roll[1], rel=5e-3)


def test_tyres_per_side_equal_one_tyre_of_their_summed_rates():
    lumped = system("IC-I", P.replace({"vehicle.tyres_per_side": 3}))
    single = system(
        "IC-I",
        P.replace(
            {"vehicle.tyres_per_side": 1, "vehicle.tyre_stiffness": 3 * K_TYRE, "vehicle.tyre_damping": 3 * C_TYRE}
        ),
    )
    assert np.allclose(analysis.linearise(lumped).A, analysis.linearise(single).A, rtol=1e-12, atol=1e-9)


def test_the_roll_bar_is_lumped_per_strut_pair_and_can_be_set():
    # UC-RB: N_u bars of Table 3.3's per-pair bar (851.8 - 520.6 kN m/rad); a set bar replaces it
    k_tr = 2 * 2 * K_TYRE * L_TYRE**2
    for bar, expected_bar in ((0.0, K_ROLL["UC-RB"] - K_ROLL["UC"]), (2.0e5, 2.0e5)):
        s = system("UC-RB", P.replace({"vehicle.roll_bar_stiffness": bar}), gravity_roll_moment=False)
        k_r = N_U * (K_ROLL["UC"] + expected_bar)
        roll = frequencies(np.diag([I_S, I_U]), [[k_r, -k_r], [-k_r, k_r + k_tr]])
        assert mode(s, "theta_s") == pytest.approx(roll[0], rel=5e-3)


@pytest.mark.parametrize("value", [2.5, 0, 65])
def test_tyres_per_side_must_be_a_whole_number_in_range(value):
    with pytest.raises(ValueError, match="vehicle.tyres_per_side"):
        P.replace({"vehicle.tyres_per_side": value})


# --- the roll-centre axis ----------------------------------------------------------------------


def test_roll_centre_axis_reduces_to_the_cg_axis_at_zero_arm():
    centre, cg = dv.equations(True, "roll_centre"), dv.equations(True, "cg")
    zero = {h_2: 0, h_r: 0, h_u: 0}
    for q in dv.COORDINATES:
        assert sp.simplify(centre[q].subs(zero) - cg[q].subs(zero)) == 0


def test_roll_centre_on_the_ground_adds_the_parallel_axis_inertia_only():
    # h_r = h_u = 0: the sprung mass rolls about a point h_2 below its cg: I_s + m_s h_2^2 (Steiner)
    centre, cg = dv.equations(True, "roll_centre"), dv.equations(True, "cg")
    ground = {h_r: 0, h_u: 0}
    for q in dv.COORDINATES:
        assert sp.simplify(centre[q].subs(ground) - cg[q].subs(I_s, I_s + m_s * h_2**2)) == 0


@pytest.mark.parametrize("name", ["UC", "UC-RB"])
def test_roll_centre_roll_frequencies_equal_the_closed_form(name):
    # roll block about the roll centre (Table 3.1 h_2 = h_r = 1.179 m, h_u 0.5 m, the documented default):
    # M = [[I_s + m_s h^2, m_s h h_r], [m_s h h_r, I_u + m_s h_r^2 + m_u h_u^2]],
    # K = [[k_r - m_s g h, -k_r], [-k_r, k_r + 2 N_t K_t L_t^2]]
    h, hr, hu = H_2, 1.179, 0.5
    mass = [[I_S + M_S * h**2, M_S * h * hr], [M_S * h * hr, I_U + M_S * hr**2 + M_U * hu**2]]
    k_r, k_tr = N_U * K_ROLL[name], 2 * 2 * K_TYRE * L_TYRE**2
    expected = frequencies(mass, [[k_r - M_S * G * h, -k_r], [-k_r, k_r + k_tr]])
    s = system(name, roll_axis="roll_centre")
    assert mode(s, "theta_s") == pytest.approx(expected[0], rel=5e-3)
    assert mode(s, "theta_u") == pytest.approx(expected[1], rel=5e-3)


@pytest.mark.parametrize("name", ["UC-RB", "IC-I"])
def test_roll_centre_axis_conserves_energy_without_damping(name):
    p = P.replace({"fluid.density": 1e-9, "fluid.viscosity": 1e-12, "vehicle.tyre_damping": 0.0})
    bump = excitation.RoadPulse("out", height=0.02, start=0.1)
    r = simulation.simulate(system(name, p, roll_axis="roll_centre"), bump, 3.0, rtol=1e-10, atol=1e-12)
    assert r.success, r.message
    after = r.time > bump.start + bump.duration + 0.01
    energy = r["energy"][after]
    assert np.ptp(energy) < 1e-7 * np.max(np.abs(energy))
    assert np.max(np.abs(r["theta_s"])) > 1e-3


def test_roll_centre_axis_carries_the_lateral_load_transfer_to_the_tyres():
    # steady a_y: the tyres react the whole overturning moment a_y (m_s (h_r + h_2) + m_u h_u) on the
    # roll-centre axis (statics of the free body), only m_s a_y h_2 on the thesis' cg axis
    a_y = 1.0
    for axis, moment in (("cg", M_S * a_y * H_2), ("roll_centre", a_y * (M_S * (1.179 + H_2) + M_U * 0.5))):
        s = system("IC-I", roll_axis=axis, gravity_roll_moment=False)
        X = analysis.static_state(s, lateral=a_y)
        f = s.functions(excitation.LateralStep(magnitude=a_y))
        rows = dict(zip(f.output_names, np.array(f.outputs(100.0, X, [], []).full()).ravel()))
        transfer = (rows["F_tl"] - rows["F_tr"]) * L_TYRE  # a_y > 0 loads the left tyres
        assert transfer == pytest.approx(moment, rel=1e-6)


def test_unknown_roll_axis_is_refused():
    with pytest.raises(ValueError, match="unknown roll axis 'front'; valid: cg, roll_centre"):
        vehicle.Assumptions(roll_axis="front")


def test_errata_compare_the_roll_centre_axis_with_the_printed_roll_equations():
    from hpmodel.thesis import errata

    entries = [e for e in errata.report()["entries"] if e["configs"] == "vehicle, roll-centre axis"]
    assert [(e["equation"], e["verdict"]) for e in entries] == [("2.2", "differs"), ("2.4", "differs")]
    # printed eq 2.2 is the derived cg axis (errata 2.2 agrees): at zero arm the roll-centre axis is too
    assert entries[0]["evidence"]["limits"]["roll centre at the cg (h_2 = h_r = h_u = 0)"]["vanishes"] is True
    assert "thetadd_s" in entries[0]["difference"]


def test_simulate_cli_takes_the_roll_axis(capsys):
    code = cli.main(
        [
            "simulate",
            "--config",
            "IC-I",
            "--excitation",
            "lateral-step",
            "--duration",
            "2",
            "--roll-axis",
            "roll_centre",
            "--no-stops",
            "--no-lift-off",
            "--json",
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["roll_axis"] == "roll_centre"


# --- the unsprung resonance ----------------------------------------------------------------------


def test_unsprung_resonance_is_the_largest_local_peak_above_the_body_modes():
    f = np.arange(0.5, 15.01, 0.25)
    body = 3.0 / np.hypot(1 - (f / 1.2) ** 2, 0.2 * f / 1.2)  # largest, at the body mode
    hop = 1.5 / np.hypot(1 - (f / 9.0) ** 2, 0.3 * f / 9.0)  # the unsprung mass' own, near 9 Hz
    rows = [{"frequency_hz": fi, "unsprung": u, "sprung": u, "success": True} for fi, u in zip(f, body + hop)]
    assert tr.peak_frequency(rows, "sprung") == pytest.approx(1.2, abs=0.1)
    assert tr.peak_frequency(rows, "unsprung") == pytest.approx(9.0, abs=0.5)
    monotone = [{**r, "unsprung": b} for r, b in zip(rows, body)]
    assert tr.peak_frequency(monotone, "unsprung") is None


# --- identification of the readings ------------------------------------------------------------


@pytest.mark.slow
def test_identification_recovers_known_readings_from_synthetic_values():
    known = {"vehicle.roll_centre_height": 0.8, "vehicle.roll_bar_stiffness": 2.5e5}
    targets = identification.chapter4_values(readings=known, labels=identification.CHAPTER_4_TIME_DOMAIN)
    result = identification.identify_chapter4(tuple(known), targets=targets)
    assert result.success, result.message
    for name, value in known.items():
        assert result.estimates[name] == pytest.approx(value, rel=2e-3)
    assert result.residual_norm < 1e-4


@pytest.mark.slow
def test_identification_recovers_a_reading_from_synthetic_transmissibility_peaks():
    # section 4.5's peaks (periodic steady states) see the arm: roll resonances of UC and IC-I
    labels = [
        "roll sprung peak frequency, UC, Table 4.3",
        "roll sprung peak frequency, IC-I, Table 4.3",
        "roll unsprung peak frequency, IC-I, Table 4.4",
    ]
    known = {"vehicle.roll_centre_height": 0.9}
    targets = identification.chapter4_values(readings=known, labels=labels)
    result = identification.identify_chapter4(tuple(known), targets=targets)
    assert result.success, result.message
    assert result.estimates["vehicle.roll_centre_height"] == pytest.approx(0.9, rel=5e-3)


def test_chapter_4_values_hold_section_4_5_without_valves():
    # Tables 4.1-4.4 without valves (3 + 3 + 5 + 5 peak frequencies) and section 4.5's two stated peaks
    table = identification.CHAPTER_4_TRANSMISSIBILITY
    assert len(table) == 18 and set(table) <= set(identification.CHAPTER_4_VALUES)
    assert table["roll sprung peak frequency, UC-RB, Table 4.3"][3] == 0.68  # Table 4.3
    assert table["peak vertical sprung transmissibility, UC, section 4.5"][3] == 2.15  # section 4.5
    assert not set(table) & set(identification.CHAPTER_4_TIME_DOMAIN)


@pytest.mark.slow
def test_the_stored_chapter_4_reading_is_the_least_squares_optimum():
    # hpmodel.identification.CHAPTER_4_IDENTIFIED records the fit to all chapter-4 values
    # (docs/findings.md): it must stay current, i.e. stay the minimum of the sum of squared relative residuals
    # (the full fit, 3 minutes, is what identify --table 4 runs; its recovery of known readings is tested)
    arm = identification.CHAPTER_4_IDENTIFIED["vehicle.roll_centre_height"]
    targets = {k: v[3] for k, v in identification.CHAPTER_4_VALUES.items()}

    def cost(h):
        ours = identification.chapter4_values(readings={"vehicle.roll_centre_height": h})
        return sum((ours[k] / t - 1) ** 2 for k, t in targets.items())

    at, below, above = cost(arm), cost(arm * 0.98), cost(arm * 1.02)
    assert at < below and at < above
    # a parabola through the three points puts the minimum within 0.5 % of the stored arm
    vertex = arm * (1 - 0.02 * (above - below) / (2 * (above - 2 * at + below)))
    assert vertex == pytest.approx(arm, rel=5e-3)


def test_identification_refuses_a_reading_the_values_cannot_see():
    # on the cg axis the roll centre's height above the ground enters nothing
    with pytest.raises(fitting.FitError, match="roll_centre_ground_height.*no effect"):
        identification.identify_chapter4(
            ("vehicle.roll_centre_ground_height",), targets={"peak sprung roll, IC-I, lateral step": 0.027}
        )
    # the bar acts on UC-RB only
    with pytest.raises(fitting.FitError, match="roll_bar_stiffness.*no effect"):
        identification.identify_chapter4(
            ("vehicle.roll_bar_stiffness",), targets={"peak sprung roll, IC-I, lateral step": 0.027}
        )


def test_identification_refuses_unknown_readings_and_values():
    with pytest.raises(fitting.FitError, match="cannot estimate chapter-4 reading"):
        identification.identify_chapter4(("vehicle.wheelbase",))
    with pytest.raises(fitting.FitError, match="unknown chapter-4 value"):
        identification.identify_chapter4(targets={"peak roll, bus": 1.0})
