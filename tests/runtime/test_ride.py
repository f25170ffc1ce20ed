"""Ride and handling (issue 10, first part): ISO 8608 roads, ISO 2631-1 weightings and metrics, the
sine-with-dwell manoeuvre, the ride filters in the state equation.

Reference values name their source: ISO 8608 (class G_d(n_0), waviness 2), ISO 2631-1:1997 Tables 3 and 4
(weighting factors at the one-third-octave band centres), closed forms of a sine's RMS, VDV and crest
factor, Table 3.1 and Table 3.3 in the static roll of a linear vehicle.
"""

import json
import math

import numpy as np
import pytest

from hpmodel import analysis, cli, configs, excitation, metrics, simulation, vehicle
from hpmodel.params import Parameters

P = Parameters()
TRACK = 2 * 1.03  # Table 3.1: tyres 1.03 m either side of the unsprung cg
#: ISO 8608: G_d(n_0) of classes A and C [m^3] (geometric means), waviness w = 2
G_A, G_C = 16e-6, 256e-6
#: ISO 2631-1:1997 Table 3 (Wk, Wd) and Table 4 (We): weighting factors x 1000 at band centres [Hz]
ISO_2631 = {
    "Wk": {0.5: 418, 1.0: 482, 2.0: 531, 4.0: 967, 6.3: 1054, 8.0: 1036, 12.5: 902, 16.0: 768, 31.5: 405, 80.0: 132},
    "Wd": {0.5: 853, 1.0: 1011, 2.0: 890, 4.0: 512, 8.0: 253, 16.0: 125, 31.5: 63.2, 80.0: 21.1},
    "We": {0.5: 862, 1.0: 880, 2.0: 512, 4.0: 253, 8.0: 125, 16.0: 62.5, 31.5: 31.6, 80.0: 10.5},
}


# --- roads -------------------------------------------------------------------------------------


@pytest.mark.parametrize("road_class,g_d", [("A", G_A), ("C", G_C)])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_road_psd_follows_iso_8608(road_class, g_d, seed):
    x, left, right = excitation.road_profile(road_class, 3000.0, seed, TRACK)
    check = excitation.road_check(road_class, x, left, right, TRACK)
    for track in ("left", "right"):
        assert check["tracks"][track]["g_d_n0_m3"] == pytest.approx(g_d, rel=0.15)
        assert check["tracks"][track]["waviness"] == pytest.approx(2.0, abs=0.1)


def test_road_tracks_have_the_documented_coherence():
    # gamma^2(n) = [1 + (2 pi n b / Omega_p)^2]^-p with class C's (Omega_p, p) = (3.0, 1.3): closed form
    x, left, right = excitation.road_profile("C", 40000.0, 7, TRACK)
    for row in excitation.road_check("C", x, left, right, TRACK)["coherence"]:
        expected = (1 + (2 * math.pi * row["n_cycles_per_m"] * TRACK / 3.0) ** 2) ** -1.3
        assert row["model"] == pytest.approx(expected, rel=1e-12)
        assert row["realised"] == pytest.approx(expected, abs=0.08)


def test_same_seed_same_road():
    a, b, c = (excitation.road_profile("D", 500.0, s, TRACK) for s in (5, 5, 6))
    assert np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])
    assert not np.allclose(a[1], c[1])


def test_a_road_at_speed_is_the_profile_in_time_faded_in():
    road = excitation.random_road("C", 20.0, 10.0, 1, TRACK)
    x, left, _ = excitation.road_profile("C", 200.0 + excitation.ROAD_SPACING, 1, TRACK)
    t = np.asarray(road.time)
    assert t[-1] >= 10.0 and road.x_ol[0] == 0.0
    late = t > excitation.ROAD_FADE
    assert np.allclose(np.asarray(road.x_ol)[late], left[: t.size][late], atol=1e-12)
    assert np.allclose(t, x[: t.size] / 20.0)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"road_class": "Z"}, "unknown ISO 8608 road class 'Z'; valid: A, B, C, D, E, F, G, H"),
        ({"speed": -5.0}, r"vehicle speed \[m/s\] = -5.0 is out of range"),
        ({"duration": math.nan}, r"road duration \[s\] = nan is out of range"),
    ],
)
def test_bad_road_settings_are_refused(kwargs, match):
    settings = {"road_class": "C", "speed": 20.0, "duration": 10.0, "seed": 1, "track": TRACK, **kwargs}
    with pytest.raises(excitation.ExcitationError, match=match):
        excitation.random_road(**settings)


def test_a_road_shorter_than_its_longest_wave_is_refused():
    with pytest.raises(excitation.ExcitationError, match="too short"):
        excitation.road_profile("C", 20.0, 1, TRACK)


# --- weightings and metrics --------------------------------------------------------------------


@pytest.mark.parametrize("name", list(ISO_2631))
def test_weighting_gains_match_the_standards_tables(name):
    f = np.array(list(ISO_2631[name]))
    assert np.allclose(metrics.gain(name, f), np.array(list(ISO_2631[name].values())) / 1000, rtol=0.01)


@pytest.mark.parametrize("name", list(ISO_2631))
def test_weighting_state_space_has_the_standards_gains(name):
    s = metrics.state_space(name)
    for f, factor in ISO_2631[name].items():
        p = 2j * math.pi * f
        response = s.C @ np.linalg.solve(p * np.eye(s.order) - s.A, s.B) + s.D
        assert abs(response) == pytest.approx(factor / 1000, rel=0.01)
    assert np.all(np.linalg.eigvals(s.A).real < 0)  # a stable filter


def test_metrics_of_a_sine_equal_their_closed_forms():
    # a_w = A sin(2 pi f t) over whole periods: RMS A / sqrt 2, VDV A (3 T / 8)^(1/4), crest factor sqrt 2
    A, f, T = 1.7, 3.0, 4.0
    t = np.linspace(0.0, T, 40001)
    y = A * np.sin(2 * math.pi * f * t)
    assert metrics.rms(t, y) == pytest.approx(A / math.sqrt(2), rel=1e-6)
    assert metrics.vdv(t, y) == pytest.approx(A * (3 * T / 8) ** 0.25, rel=1e-6)
    assert metrics.crest_factor(t, y) == pytest.approx(math.sqrt(2), rel=1e-6)


def test_metrics_refuse_bad_signals_and_weightings():
    with pytest.raises(metrics.MetricsError, match="unknown weighting 'Wz'; valid: Wk, Wd, We"):
        metrics.gain("Wz", [1.0])
    with pytest.raises(metrics.MetricsError, match="finite"):
        metrics.rms([0.0, 1.0], [0.0, math.nan])
    with pytest.raises(metrics.MetricsError, match="frequencies"):
        metrics.gain("Wk", [0.0])


def test_ride_filters_in_the_state_equation_weight_the_sprung_acceleration():
    # a 4 Hz road sine: in the steady state the Wk output is the sprung acceleration scaled by the
    # weighting factor of ISO 2631-1 Table 3 at 4 Hz (0.967)
    road = excitation.Harmonic(amplitude=0.002, frequency=4.0)
    s = vehicle.VehicleSystem(configs.get("IC-I"), P, "derived", assumptions=vehicle.THESIS, ride_filters=True)
    r = simulation.simulate(s, road, 8.0, 0.001)
    assert r.success, r.message
    late = r.time > 6.0
    ratio = np.ptp(r["xdd_s_Wk"][late]) / np.ptp(r["xdd_s"][late])
    assert ratio == pytest.approx(0.967, rel=0.02)
    plain = simulation.simulate(
        vehicle.VehicleSystem(configs.get("IC-I"), P, "derived", assumptions=vehicle.THESIS), road, 8.0, 0.001
    )
    # the filters only observe: the motion is unchanged to the solver tolerance (their states change the steps)
    assert np.max(np.abs(plain["x_s"] - r["x_s"])) < 1e-4 * np.max(np.abs(plain["x_s"]))


def test_roll_gradient_matches_the_linear_closed_form():
    # UC-RB at 0.1 m/s^2: theta / a_y = m_s h_2 / (k - m_s g h_2), k: N_u = 2 pairs of Table 3.3's 851.8 kN m/rad
    # in series with the 2 N_t K_t L_t^2 of two tyres per side (Table 3.1)
    k = 1 / (1 / (2 * 851.8e3) + 1 / (2 * 2 * 3574800.0 * 1.03**2))
    s = vehicle.VehicleSystem(configs.get("UC-RB"), P, "derived", assumptions=vehicle.THESIS)
    assert analysis.roll_gradient(s, 0.1) == pytest.approx(17748.0 * 1.179 / (k - 17748.0 * 9.81 * 1.179), rel=5e-3)


def test_sine_with_dwell_profile():
    # 3 m/s^2, 0.7 Hz, 0.5 s dwell from 0.5 s: peaks +-3 at 0.5 + 1/(4 f) and over the dwell, zero after
    s = excitation.SineWithDwell()
    t = np.array([0.2, 0.5 + 0.25 / 0.7, 0.5 + 0.75 / 0.7 + 0.25, 0.5 + 0.5 + 1 / 0.7 + 0.1])
    assert np.allclose(s.sample(t)["a_y"], [0.0, 3.0, -3.0, 0.0], atol=1e-12)
    dense = s.sample(np.linspace(0, 4, 40001))["a_y"]
    assert np.max(np.abs(np.diff(dense))) < 2 * math.pi * 0.7 * 3.0 * 1e-4 * 1.01  # continuous, rate <= A w


# --- CLI -----------------------------------------------------------------------------------------


def test_road_cli_writes_a_csv_simulate_reads(capsys, tmp_path):
    out = tmp_path / "road.csv"
    assert (
        cli.main(
            ["road", "--class", "C", "--speed", "20", "--duration", "12", "--seed", "1", "--out", str(out), "--json"]
        )
        == 0
    )
    check = json.loads(capsys.readouterr().out)
    assert check["tracks"]["left"]["g_d_n0_m3"] == pytest.approx(G_C, rel=0.35)  # 240 m: few segments
    assert out.read_text().splitlines()[0] == "t,x_ol,x_or"
    assert cli.main(["simulate", "--config", "IC-I", "--excitation", f"csv:{out}", "--duration", "2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["success"]


def test_simulate_on_an_iso_road_reports_ride_metrics(capsys):
    code = cli.main(
        [
            "simulate",
            "--config",
            "IC-I",
            "--excitation",
            "iso8608:B",
            "--speed",
            "20",
            "--seed",
            "2",
            "--duration",
            "4",
            "--json",
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert code == 0
    for field in (
        "weighted_rms_vertical_m_per_s2",
        "vdv_vertical_m_per_s1_75",
        "crest_factor_vertical",
        "weighted_rms_roll_rad_per_s2",
        "working_space_rms_m",
        "dynamic_tyre_load_ratio",
        "peak_load_transfer_ratio",
    ):
        assert out["metrics"][field] is not None and out["metrics"][field] >= 0, field
    assert out["excitation"] == "ISO 8608 class B road at 20 m/s (seed 2)"


def test_simulate_refuses_road_settings_elsewhere(capsys):
    assert cli.main(["simulate", "--config", "UC", "--excitation", "lateral-step", "--speed", "20"]) == 2
    assert "does not use speed" in capsys.readouterr().err


def test_weighting_cli_rows(capsys):
    assert cli.main(["weighting", "Wk", "--frequencies", "1,4,6.3", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["frequency_hz"] for r in rows] == [1.0, 4.0, 6.3]
    assert [round(r["gain"], 2) for r in rows] == [0.48, 0.97, 1.05]  # ISO 2631-1 Table 3
