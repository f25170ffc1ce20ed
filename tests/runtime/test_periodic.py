"""Periodic steady states by Fourier collocation (issue 13): the collocation's parts against closed
forms, the orbits against the time march (an independent method: CVODES/IDAS over 10 s) and the
linearisation, Floquet stability, fall-backs and bad input.

References: the derivative and the interpolant of a trigonometric polynomial (closed form); the time
march of :func:`hpmodel.transmissibility.transmissibility` (``method="march"``), issue 13's 1 %; the
eigenvalues of the linearised state matrix (a time-invariant system's Floquet exponents are its
eigenvalues); CVODES integrating one period from the orbit's own start (periodicity) and its
sensitivities over that period (the monodromy matrix); the matrix exponential of a rotation, a
diagonal and a nilpotent matrix (closed forms).
"""

import json
import math

import casadi as ca
import numpy as np
import pytest

from hpmodel import analysis, cli, configs, excitation, periodic, simulation, vehicle
from hpmodel import transmissibility as tr
from hpmodel.params import Parameters
from hpmodel.thesis import chapter4

P = Parameters()


def system(name, model="derived", valve="none", **kw):
    return vehicle.VehicleSystem(configs.get(name), P, model, chapter4.VALVES[valve], vehicle.THESIS, **kw)


def orbits(s, frequencies, mode="vertical", amplitude=0.01, harmonics=periodic.HARMONICS):
    phase = tr.MODES[mode][0]
    source = excitation.SweptHarmonic(amplitude, float(max(frequencies)), phase)
    start = tr._linear_start(s, source, np.asarray(frequencies, float), amplitude, phase, 2 * harmonics + 1)
    return periodic.steady_states(s, source, frequencies, start, harmonics), source


# --- the collocation ----------------------------------------------------------------------------


def test_differentiation_matrix_is_exact_for_the_resolved_harmonics():
    # closed form: d/dtheta sin(k theta + 0.3) = k cos(k theta + 0.3), k = 0 ... H, N = 2H + 1
    n = 9
    theta = 2 * math.pi * np.arange(n) / n
    D = periodic.differentiation_matrix(n)
    for k in range(5):
        assert D @ np.sin(k * theta + 0.3) == pytest.approx(k * np.cos(k * theta + 0.3), abs=1e-12)
    with pytest.raises(periodic.PeriodicError, match="odd"):
        periodic.differentiation_matrix(8)


def test_resampling_is_the_trigonometric_interpolant():
    # closed form: 1 + 2 cos(theta) - 0.5 sin(3 theta) at 9 nodes, evaluated at 21
    y = lambda th: 1 + 2 * np.cos(th) - 0.5 * np.sin(3 * th)
    coarse, fine = (2 * math.pi * np.arange(n) / n for n in (9, 21))
    out = periodic.resample(y(coarse)[:, None], 21)[:, 0]
    assert out == pytest.approx(y(fine), abs=1e-12)
    assert periodic.resample(out[:, None], 9)[:, 0] == pytest.approx(y(coarse), abs=1e-12)


def test_matrix_exponential_of_a_stack_against_closed_forms():
    # closed forms: exp([[a, b], [-b, a]] t) = e^(a t) [[cos bt, sin bt], [-sin bt, cos bt]];
    # exp(diag(d)) = diag(e^d) (stiff: d = -300); exp(N) = I + N for N^2 = 0
    a, b = -0.4, 25.0
    rotation = np.array([[a, b], [-b, a]])
    stack = np.stack([rotation * 0.01, rotation * 1.0, np.diag([-300.0, 2.0]), np.array([[0.0, 7.0], [0.0, 0.0]])])
    out = periodic.expm(stack)
    for t, got in zip((0.01, 1.0), out[:2]):
        c, s_ = math.cos(b * t), math.sin(b * t)
        assert got == pytest.approx(math.exp(a * t) * np.array([[c, s_], [-s_, c]]), rel=1e-12, abs=1e-14)
    assert out[2] == pytest.approx(np.diag([math.exp(-300.0), math.exp(2.0)]), rel=1e-12, abs=1e-300)
    assert out[3] == pytest.approx(np.array([[1.0, 7.0], [0.0, 1.0]]), rel=1e-14)


def test_floquet_exponent_equals_the_monodromy_of_cvodes_sensitivities():
    # independent: CVODES integrates one period from the orbit's start with forward sensitivities;
    # the eigenvalues of d x(T) / d x(0) are the Floquet multipliers (finite amplitude: a nonlinear orbit)
    s = system("IC-I")
    (orbit,), source = orbits(s, [3.0])
    problem, _ = simulation.problem(s, source)
    period = 1 / 3.0
    flow = ca.integrator("period", "cvodes", problem, 0.0, period, {"reltol": 1e-11, "abstol": 1e-13})
    jacobian = flow.factory("monodromy", ["x0", "p"], ["jac:xf:x0"])
    p = np.r_[0.0, s.free_values, 3.0]
    monodromy = np.array(jacobian(orbit.states[0] / np.array(s.scale), p).full())  # one output: a DM
    exponent = float(np.max(np.log(np.abs(np.linalg.eigvals(monodromy)))) / period)
    assert orbit.floquet == pytest.approx(exponent, rel=0.01)


# --- orbits against the time march ---------------------------------------------------------------


@pytest.mark.parametrize(
    "name, model, valve, mode, frequencies",
    [
        ("IC-I", "derived", "none", "vertical", [0.8, 1.2, 4.0, 9.0]),
        ("UC", "derived", "damping", "roll", [0.7, 4.0, 12.0]),  # a DAE: valve drops collocated
        ("IC-II", "derived", "interconnection", "roll", [1.0, 3.0, 8.0]),
        ("IC-I", "published", "none", "vertical", [1.0, 5.0]),
        ("UC-RB", "derived", "none", "roll", [0.9, 6.0]),
    ],
)
def test_periodic_transmissibility_equals_the_time_march(name, model, valve, mode, frequencies):
    s = system(name, model, valve)
    periodic_rows = tr.transmissibility(s, frequencies, mode)
    march = tr.transmissibility(s, frequencies, mode, method="march")
    for a, b in zip(periodic_rows, march):
        assert a["method"] == "periodic" and a["settled"] and a["success"] and b["settled"]
        assert a["residual"] < 1e-8 and a["floquet_exponent_per_s"] < 0
        for body in ("sprung", "unsprung"):
            assert a[body] == pytest.approx(b[body], rel=0.01)  # issue 13: within 1 %


def test_small_amplitude_orbit_has_the_linearisations_floquet_exponents():
    # a time-invariant system's Floquet exponents are the eigenvalues of its state matrix
    s = system("IC-I")
    lam = np.linalg.eigvals(analysis.linearise(s).A)
    found, _ = orbits(s, [1.0, 5.0], amplitude=1e-7)
    for orbit in found:
        assert orbit.success and orbit.floquet == pytest.approx(float(np.max(lam.real)), rel=0.02)


def test_an_orbit_is_periodic_under_the_integrator():
    # CVODES started on the orbit at t = 0 returns to it one period later (independent integration)
    s = system("IC-I")
    (orbit,), source = orbits(s, [2.0])
    run = simulation.sweep(
        s, source, 0.5, {}, 0.005, 1, rtol=1e-10, atol=1e-12, excitation_values=[2.0], start=orbit.states[:1]
    )
    end = np.array([run.states[name][0].data[-1] for name in s.states])
    # to the orbit's stated resolution: its highest harmonics carry at most TAIL_TOLERANCE of each motion
    size = np.max(np.abs(orbit.states - orbit.states.mean(axis=0)), axis=0)
    assert np.all(np.abs(end - orbit.states[0]) <= periodic.TAIL_TOLERANCE * size + 1e-12)


def test_vertical_orbit_is_mirror_symmetric():
    # in-phase road on a symmetric vehicle: no roll, equal strokes left and right
    (orbit,), _ = orbits(system("UC", valve="damping"), [3.0])
    states = system("UC").states
    assert np.max(np.abs(orbit.states[:, states.index("theta_s")])) < 1e-9
    assert np.max(np.abs(orbit.states[:, states.index("theta_u")])) < 1e-9
    assert orbit.algebraic[:, 0] == pytest.approx(orbit.algebraic[:, 1], abs=1e-9)


def test_resolution_raises_the_harmonics_until_the_tail_is_small(monkeypatch):
    (orbit,), _ = orbits(system("IC-I"), [9.0])
    assert orbit.tail <= periodic.TAIL_TOLERANCE
    monkeypatch.setattr(periodic, "TAIL_TOLERANCE", 1e-14)  # unreachable: up to the most harmonics
    (orbit,), _ = orbits(system("IC-I"), [9.0])
    assert orbit.success and orbit.harmonics == periodic.MAX_HARMONICS and "highest harmonics" in orbit.message
    row = tr.transmissibility(system("IC-I"), [9.0])[0]
    assert not row["settled"] and row["harmonics"] == periodic.MAX_HARMONICS


@pytest.mark.slow  # two processes started, 5-7 s
def test_curves_on_a_process_per_core_equal_the_curves_in_process():
    # hpmodel reproduce solves section 4.5's curves on one process per core, one thread each
    from hpmodel.thesis.reproduce import section_4_5 as section

    keys = [("UC", "derived", "none", "roll"), ("IC-I", "published", "damping", "vertical")]
    spread = section._curves(P, keys)
    for key in keys:
        here = section._transmissibility(P, *key)
        for body in ("sprung", "unsprung"):
            assert [r[body] for r in spread[key]] == pytest.approx([r[body] for r in here], rel=1e-12)


# --- where no orbit is the answer ------------------------------------------------------------------


def test_unstable_orbit_is_not_a_steady_state():
    # the published IC-IIa (printed FDL): orbits exist, with a positive Floquet exponent; no motion
    # settles on them, and the time march (which diverges) is the answer
    (orbit,), _ = orbits(system("IC-IIa", "published"), [4.0])
    assert orbit.success and orbit.floquet > 0 and not orbit.stable
    row = tr.transmissibility(system("IC-IIa", "published"), [4.0])[0]
    assert row["method"] == "march" and "unstable" in row["message"]


def test_orbit_not_found_falls_back_to_the_time_march(monkeypatch):
    monkeypatch.setattr(periodic, "MAX_ITERATIONS", 1)
    (orbit,), _ = orbits(system("UC"), [1.0])
    assert not orbit.success and orbit.residual is None and np.all(np.isfinite(orbit.states))  # never NaN
    rows = tr.transmissibility(system("UC"), [1.0, 2.0])
    assert all(r["method"] == "march" and r["success"] and "Newton did not converge" in r["message"] for r in rows)
    compressible = tr.transmissibility(system("IC-I", compressible=True), [2.0])[0]
    assert compressible["method"] == "march" and "conserve the oil mass" in compressible["message"]


def test_periodic_bad_input(capsys):
    s = system("UC")
    source = excitation.SweptHarmonic(0.01, 2.0, "in")
    start = np.zeros((1, 9, len(s.states)))
    with pytest.raises(periodic.PeriodicError, match="only parameter"):
        periodic.steady_states(s, excitation.Harmonic(0.01, 2.0), [2.0], start)
    with pytest.raises(periodic.PeriodicError, match="harmonics"):
        periodic.steady_states(s, source, [2.0], start, harmonics=0)
    with pytest.raises(periodic.PeriodicError, match="start: need finite states"):
        periodic.steady_states(s, source, [2.0], np.zeros((1, 8, len(s.states))))
    with pytest.raises(periodic.PeriodicError, match="out of range"):
        periodic.steady_states(s, source, [-1.0], start)
    with pytest.raises(periodic.PeriodicError, match="oil mass"):
        periodic.steady_states(system("UC", compressible=True), source, [2.0], start)
    with pytest.raises(tr.TransmissibilityError, match="unknown method"):
        tr.transmissibility(s, [1.0], method="shooting")
    with pytest.raises(tr.TransmissibilityError, match=r"valid range is \(0, 50\]"):
        tr.transmissibility(s, [0.0])
    assert cli.main(["transmissibility", "--config", "UC", "--frequencies", "1,3", "--method", "march", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "march" and [r["method"] for r in out["rows"]] == ["march", "march"]
    assert cli.main(["transmissibility", "--config", "UC", "--frequencies", "0.2,3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "periodic" and all(r["method"] == "periodic" and r["harmonics"] for r in out["rows"])
