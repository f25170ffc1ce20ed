"""Spectral ride metrics (hpmodel.spectral): the response spectra against closed forms, the statistical
linearisation of a quadratic damper, the road's spectrum against ISO 8608, and the spectral answer against the
mean of time-domain runs (the judge)."""

import json
import math
import types

import casadi as ca
import numpy as np
import pytest

from hpmodel import configs, excitation, spectral, vehicle
from hpmodel.params import Parameters

P = Parameters()


def test_a_linear_oscillator_under_white_noise_has_the_closed_form_variance():
    # x'' + 2 zeta w x' + w^2 x = u, u of one-sided PSD G_0 [1/Hz]: sigma_x^2 = G_0 / (8 zeta w^3)
    # (int_0^oo |H(W)|^2 dW = pi / (4 zeta w^3), df = dW / 2 pi)
    w, zeta, g0 = 2 * math.pi * 1.5, 0.2, 3.0
    A, B = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]]), np.array([[0.0], [1.0]])
    C, D = np.array([[1.0, 0.0], [0.0, 1.0]]), np.zeros((2, 1))
    f = np.geomspace(1e-6, 1e4, 40000)
    psd = np.real(spectral.spectra(spectral.transfer(A, B, C, D, f), np.full((f.size, 1, 1), g0)))
    variance = np.trapezoid(psd, f, axis=0)
    assert variance[0, 0] == pytest.approx(g0 / (8 * zeta * w**3), rel=1e-4)
    assert variance[1, 1] == pytest.approx(g0 / (8 * zeta * w), rel=1e-4)  # x': w^2 times as much
    assert abs(variance[0, 1]) < 1e-6 * variance[0, 0]  # x and x' uncorrelated in the stationary state


def test_a_quarter_car_under_white_road_velocity_has_the_closed_form_variances():
    # quarter car (m_s, m_u, k, c, k_t), road velocity white of one-sided PSD G [m^2/s^2/Hz] (intensity q = G / 2):
    # the stationary Lyapunov equation's solution in closed form (the form of Gobbi and Mastinu, J. Sound Vib. 245
    # (2001) 457-481): sigma^2(body acceleration) = G (k_t c^2 + k^2 (m_s + m_u)) / (4 c m_s^2) and
    # sigma^2(stroke) = G (m_s + m_u) / (4 c)
    ms, mu, k, c, kt, g = 4000.0, 450.0, 1.6e5, 1.2e4, 1.6e6, 2e-3
    # states: stroke z_s - z_u, body velocity, tyre deflection z_u - z_r, wheel velocity; input the road velocity
    A = np.array(
        [[0, 1, 0, -1], [-k / ms, -c / ms, 0, c / ms], [0, 0, 0, 1], [k / mu, c / mu, -kt / mu, -c / mu]], float
    )
    B = np.array([[0.0], [0.0], [-1.0], [0.0]])
    C = np.vstack([A[1], [1.0, 0, 0, 0]])
    f = np.geomspace(1e-4, 1e3, 20000)
    psd = np.real(spectral.spectra(spectral.transfer(A, B, C, np.zeros((2, 1)), f), np.full((f.size, 1, 1), g)))
    variance = np.trapezoid(psd, f, axis=0)
    assert variance[0, 0] == pytest.approx(g * (kt * c**2 + k**2 * (ms + mu)) / (4 * c * ms**2), rel=1e-4)
    assert variance[1, 1] == pytest.approx(g * (ms + mu) / (4 * c), rel=1e-4)


@pytest.mark.parametrize("sigma", [0.05, 0.3])
def test_the_statistical_linearisation_of_a_quadratic_damper_is_its_closed_form(sigma):
    # F = c v |v| over a Gaussian v: c_eq = E[dF/dv] = 2 c E|v| = 2 c sqrt(2 / pi) sigma (the closed form),
    # by Stein's lemma E[F v] / sigma^2 at the default 13 Gauss-Hermite points: within 0.3 % (E|v|^3 of a kink)
    c = 1.7e5
    xi, weights = spectral.hermite_grid(k=1)
    v = sigma * xi
    slope = spectral.stein_slope(c * v * np.abs(v), xi, weights, np.array([[sigma]]))[0, 0]
    assert slope == pytest.approx(2 * c * math.sqrt(2 / math.pi) * sigma, rel=3e-3)
    # the slope's own mean, the kink integrated, is off by 6 % at those points (why Stein's form)
    direct = np.sum(weights * 2 * c * np.abs(v[0]))
    assert abs(direct / (2 * c * math.sqrt(2 / math.pi) * sigma) - 1) > 0.05


def test_the_nodes_of_the_symmetric_root_carry_their_covariance():
    covariance = np.array([[0.04, 0.01], [0.01, 0.09]])
    r = spectral.symmetric_root(covariance)
    root = np.array([[r[0], r[1]], [r[1], r[2]]])
    assert np.allclose(root @ root, covariance, rtol=1e-12)  # the definition of the symmetric root
    xi, weights = spectral.hermite_grid()
    nodes = root @ xi
    assert weights.sum() == pytest.approx(1.0, rel=1e-12)
    assert np.allclose((nodes * weights) @ nodes.T, covariance, rtol=1e-12)
    # a mirror-symmetric covariance keeps a mirror-symmetric node set (left and right swapped: the same nodes)
    r = spectral.symmetric_root(np.array([[0.04, 0.01], [0.01, 0.04]]))
    nodes = np.array([[r[0], r[1]], [r[1], r[2]]]) @ xi
    assert sorted(map(tuple, np.round(nodes.T, 14))) == sorted(map(tuple, np.round(nodes[::-1].T, 14)))
    # the root's entries as the fixed point's unknowns: the lower triangle by columns, and back
    entries = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    matrix = spectral.root_matrix(entries, 3)
    assert np.array(ca.DM(matrix)).tolist() == [[1, 2, 3], [2, 4, 5], [3, 5, 6]]
    assert np.array(ca.DM(spectral.lower_triangle(ca.DM(matrix)))).ravel().tolist() == entries


def test_the_design_s_root_is_held_positive_definite():
    # Sylvester's criterion: the leading principal minors of a symmetric matrix are all positive iff it is positive
    # definite; their floors (START / 100)^j
    linear = spectral.Linearisation(vehicle.VehicleSystem(configs.get("full-UC"), P), "C", 25.0)
    R = ca.MX.sym("R", 10)
    minors, floor = linear.definite(R)
    f = ca.Function("minors", [R], [minors])
    entries = [2.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 4.0, 0.0, 5.0]  # diag(2, 3, 4, 5)
    assert np.array(f(entries)).ravel().tolist() == [2.0, 6.0, 24.0, 120.0]
    assert np.array(f([1.0, 2.0, 0, 0, 1.0, 0, 0, 1.0, 0, 1.0])).ravel()[1] == pytest.approx(-3.0)  # [[1, 2], [2, 1]]
    assert floor.tolist() == pytest.approx([1e-3, 1e-6, 1e-9, 1e-12])
    # the nominal fixed point is positive definite, well above its floors
    assert np.all(np.array(f(linear.nominal)).ravel() > 100 * floor)
    # the metrics read the four corners' strokes and tyre forces (each over its axle's static load)
    assert linear.outputs[:3] == ("xdd_s", "thetadd_s", "phidd_s") and "v_rr" in linear.outputs


def test_the_road_spectrum_is_iso_8608_s_on_its_band():
    # one track's displacement variance: int G_d(n_0) (n / n_0)^-2 dn over 0.011-2.83 cycles/m
    # = G_d(n_0) n_0^2 (1 / 0.011 - 1 / 2.83), whatever the speed; class C: G_d(n_0) = 256e-6 m^3 (ISO 8608)
    closed = 256e-6 * 0.1**2 * (1 / 0.011 - 1 / 2.83)
    for speed in (15.0, 30.0):
        f = np.geomspace(0.011 * speed, 2.83 * speed, 20000)
        s = spectral.road_spectrum("C", speed, 2.0, f)
        assert np.trapezoid(s[:, 0, 0], f) == pytest.approx(closed, rel=1e-6)
        # the tracks' cross spectrum: the coherence's root of the PSD (they share a phase in that proportion)
        assert np.allclose(s[:, 0, 1] / s[:, 0, 0], np.sqrt(excitation.road_coherence("C", f / speed, 2.0)))
    assert spectral.road_spectrum("C", 25.0, 2.0, np.array([0.1, 80.0]))[:, 0, 0].tolist() == [0.0, 0.0]


@pytest.fixture(scope="module")
def ic_i():
    return spectral.ride(vehicle.VehicleSystem(configs.get("IC-I"), P), "C", 25.0)


def test_the_fixed_point_converges_and_the_struts_mirror(ic_i):
    assert ic_i.iterations < 10  # Newton's
    left, right = ic_i.strut_velocity_rms_m_per_s
    assert left == pytest.approx(right, rel=1e-9)  # a mirror-symmetric vehicle on statistically equal tracks
    assert 0.05 < left < 0.5  # m/s: the order of the thesis' force-velocity range (Figs 3.12-3.13)


def test_a_rougher_road_and_a_higher_speed_ride_worse(ic_i):
    system = vehicle.VehicleSystem(configs.get("IC-I"), P)
    rough = spectral.ride(system, "D", 25.0).metrics
    fast = spectral.ride(system, "C", 30.0).metrics
    for key in ("weighted_rms_vertical_m_per_s2", "dynamic_tyre_load_ratio"):
        assert rough[key] > ic_i.metrics[key] and fast[key] > ic_i.metrics[key]
    # class D's PSD is 4 times class C's: a linear vehicle's response would grow by exactly 2; the orifices'
    # equivalent damping grows with the response and passes more of the road to the body (a harsher ride)
    assert rough["weighted_rms_vertical_m_per_s2"] / ic_i.metrics["weighted_rms_vertical_m_per_s2"] > 2.1


def test_bad_input_is_refused():
    system = vehicle.VehicleSystem(configs.get("IC-I"), P)
    with pytest.raises(spectral.SpectralError, match="unknown road class 'Z'"):
        spectral.ride(system, "Z", 25.0)
    with pytest.raises(spectral.SpectralError, match="speed = -1"):
        spectral.ride(system, "C", -1.0)
    with pytest.raises(spectral.SpectralError, match="points = 2 is out of range"):
        spectral.ride(system, "C", 25.0, points=2)
    pitch_plane = vehicle.VehicleSystem(configs.get("full-UC"), P, vehicle="pitch-plane")
    with pytest.raises(spectral.SpectralError, match="velocities' covariance is singular"):
        spectral.ride(pitch_plane, "C", 25.0)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["UC", "IC-I", "full-UC"])
def test_the_spectral_answer_against_the_mean_of_time_domain_runs(name, request):
    # the judge: 4 roads of 20 s (seeds 1-4) with the physical limits on, the fade-in left out; class C at 25 m/s
    # reaches them (the tyres leave the road), so the linear answer is outside its assumptions here and the bands are
    # those of such cases in the study of docs/ride-roll.md (spectral.check: up to +20 %, -38 %, +14 % on class D; on
    # class C at 15 and 30 m/s within +1 to +5 %, -9 to -12 %, -2 to -1 %), with a margin
    system = vehicle.VehicleSystem(configs.get(name), P)
    spec = spectral.ride(system, "C", 25.0).metrics
    time = spectral.time_domain(system, "C", 25.0, seeds=4, duration=20.0)
    for key, band in (
        ("weighted_rms_vertical_m_per_s2", 0.10),
        ("working_space_rms_m", 0.18),
        ("dynamic_tyre_load_ratio", 0.06),
        *((("weighted_rms_pitch_rad_per_s2", 0.10),) if name.startswith("full") else ()),
    ):
        assert spec[key] == pytest.approx(time["metrics"][key], rel=band), key


@pytest.fixture(scope="module")
def full_uc():
    return spectral.ride(vehicle.VehicleSystem(configs.get("full-UC"), P), "C", 25.0)


def test_two_axles_mirror_and_ride_on_four_tracks(full_uc):
    # four struts (fl, fr, rl, rr): each axle's mirror-symmetric, the rear on the front's road a wheelbase later
    fl, fr, rl, rr = full_uc.strut_velocity_rms_m_per_s
    assert fl == pytest.approx(fr, rel=1e-9) and rl == pytest.approx(rr, rel=1e-9)
    assert 0.05 < fl < 0.5 and 0.05 < rl < 0.5  # m/s: the roll plane's order (UC: 0.16 m/s)
    assert full_uc.iterations < 10
    # the body pitches on the delayed road: its We-weighted pitch acceleration beside the bounce and roll
    assert full_uc.metrics["weighted_rms_pitch_rad_per_s2"] > 0
    roll_plane = spectral.ride(vehicle.VehicleSystem(configs.get("UC-RB"), P), "C", 25.0).metrics
    # the struts' working space of the same axle on the same road: the roll plane's order (within a factor 1.5)
    ratio = full_uc.metrics["working_space_rms_m"] / roll_plane["working_space_rms_m"]
    assert 1 / 1.5 < ratio < 1.5


def test_the_ride_command(capsys):
    from hpmodel.cli import main

    assert main(["ride", "--config", "IC-I", "--spectral", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "spectral" and out["iterations"] >= 1
    # the names hpmodel simulate gives a run's metrics (hpmodel.metrics.of_run)
    assert {"weighted_rms_vertical_m_per_s2", "working_space_rms_m", "dynamic_tyre_load_ratio"} <= set(out["metrics"])
    assert main(["ride", "--config", "IC-I", "--seeds", "2", "--duration", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "time" and out["seeds"] == 2
    assert out["standard_error"]["weighted_rms_vertical_m_per_s2"] >= 0
    # a run too short to measure after the road has faded in (1 s) is refused, saying why
    assert main(["ride", "--config", "IC-I", "--duration", "3"]) == 2
    assert "duration = 3.0 s is out of range: valid range is [5, 3600]" in capsys.readouterr().err
    assert main(["ride", "--config", "IC-I", "--spectral", "--seeds", "3"]) == 2
    assert "--seeds 3 does not go with --spectral" in capsys.readouterr().err
    with pytest.raises(SystemExit) as refused:  # argparse's own refusal of a choice, exit code 2
        main(["ride", "--config", "IC-I", "--class", "Z"])
    assert refused.value.code == 2 and "invalid choice: 'Z'" in capsys.readouterr().err


def test_the_check_keeps_every_case_and_a_failed_one_says_why(monkeypatch):
    real = spectral.ride

    def failing(system, road_class, speed, **kw):
        if system.valve is not None:
            raise spectral.SpectralError("made to fail")
        return real(system, road_class, speed, **kw)

    monkeypatch.setattr(spectral, "ride", failing)
    rows = spectral.check(P, ("UC",), ("C",), (20.0,), seeds=1, duration=5.0)
    assert [(r["config"], r["valve"]) for r in rows] == [("UC", "none"), ("UC", "damping")]
    assert rows[1]["message"] == "made to fail" and "difference.weighted_rms_vertical_m_per_s2" not in rows[1]
    ok = rows[0]
    for key in spectral.CHECK_KEYS:
        assert ok[f"difference.{key}"] == pytest.approx(ok[f"spectral.{key}"] / ok[f"time.{key}"] - 1, rel=1e-12)
    assert isinstance(ok["outside_assumptions"], bool) and ok["outside_assumptions"] == bool(ok["limits"])
    # a four-wheel circuit is checked without valves (the thesis' valves solved at run time are the roll plane's)
    rows = spectral.check(P, ("full-UC",), ("C",), (20.0,), seeds=1, duration=5.0)
    assert [(r["config"], r["valve"]) for r in rows] == [("full-UC", "none")]
    assert rows[0]["spectral.weighted_rms_vertical_m_per_s2"] > 0 and "message" not in rows[0]


def test_the_rear_axle_meets_the_front_s_road_a_wheelbase_later_in_the_spectra():
    # a low-pass of the difference of the front-left and rear-left tracks, y' = a (z_fl - z_rl - y): its transfer
    # from the left track is a / (a + j w) (1 - e^(-j w tau)), tau = wheelbase / speed, so its variance is
    # int a^2 / (a^2 + w^2) 2 (1 - cos w tau) S(f) df (closed form of the delay; S ISO 8608's PSD, the right track
    # not in it), integrated here on a fine grid of its own
    a, speed = 2 * math.pi * 2.0, 25.0
    params = P.replace({"axles.wheelbase": 6.0})
    mechanics = types.SimpleNamespace(corners=("fl", "fr", "rl", "rr"), two_axles=True)
    fake = types.SimpleNamespace(system=types.SimpleNamespace(mechanics=mechanics, params=params))
    B = np.zeros((1, 10))
    B[0, 0], B[0, 2] = a, -a
    variance = spectral.Linearisation._covariance(
        fake, ca.DM([[-a]]), ca.DM(B), ca.DM([[1.0]]), ca.DM.zeros(1, 10), "C", speed, (1.0,)
    )
    f = np.geomspace(0.011 * speed, 2.83 * speed, 400000)
    w, tau = 2 * math.pi * f, 6.0 / speed
    road = 256e-6 * (f / speed / 0.1) ** -2 / speed  # ISO 8608 class C, G_d(n_0) = 256e-6 m^3
    closed = np.trapezoid(a**2 / (a**2 + w**2) * 2 * (1 - np.cos(w * tau)) * road, f)
    assert float(variance) == pytest.approx(closed, rel=2e-3)
    # the front axle alone (no rear input): the delay drops out, a / (a + j w) on the left track
    B[0, 2] = 0.0
    front = spectral.Linearisation._covariance(
        fake, ca.DM([[-a]]), ca.DM(B), ca.DM([[1.0]]), ca.DM.zeros(1, 10), "C", speed, (1.0,)
    )
    alone = np.trapezoid(a**2 / (a**2 + w**2) * road, f)
    assert float(front) == pytest.approx(alone, rel=2e-3)


def test_the_ride_command_answers_a_four_wheel_circuit(capsys):
    from hpmodel.cli import main

    assert main(["ride", "--config", "full-UC", "--spectral", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["strut_velocity_rms_m_per_s"]) == 4  # fl, fr, rl, rr
    assert {"weighted_rms_vertical_m_per_s2", "weighted_rms_pitch_rad_per_s2"} <= set(out["metrics"])
