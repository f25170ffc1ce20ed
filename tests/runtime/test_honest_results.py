"""Honest results (issue 12): exit codes, summaries, spans, files, ignored inputs, shared checks,
tracebacks, unbounded work, absurd states, self-describing output, quiet solvers and progress.

Reference values name their source: a sine's peak and RMS (closed form), the output grid's own
arithmetic; everything else is a behaviour the issue defines (exit codes 0/1/2, messages).
"""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hpmodel import cli, configs, excitation, files, fitting, signals, simulation, statics, vehicle
from hpmodel.params import Parameters

P = Parameters()
ROOT = Path(__file__).resolve().parents[2]


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# --- 1. exit codes and success ----------------------------------------------------------------


def test_exit_codes_of_success_failure_and_bad_input(capsys, monkeypatch, tmp_path):
    data = tmp_path / "d.csv"
    data.write_text("velocity,force\n" + "".join(f"{v},{1e5 * v}\n" for v in np.linspace(0.01, 0.3, 12)))
    code, out, err = run(
        capsys,
        "fit",
        "--config",
        "IC-I",
        "--data",
        str(data),
        "--estimate",
        "pipe.length",
        "--bounds",
        "strut.orifice_area=1e-5:1e-4",
    )
    assert code == 2 and "'strut.orifice_area' is not estimated" in err
    # a fit whose optimum lies beyond the bounds: solved, but the estimate sits on a bound and says so
    code, out, err = run(
        capsys,
        "fit",
        "--config",
        "IC-I",
        "--data",
        str(data),
        "--estimate",
        "pipe.length",
        "--bounds",
        "pipe.length=1.5:1.6",
        "--json",
    )
    result = json.loads(out)
    assert code == 0 and result["at_bounds"] == ["pipe.length"] and "at its bound" in err
    # a fit Ipopt did not solve: exit 1, the result printed with success false and the reason
    real = fitting.least_squares

    def unsolved(*args, **kw):
        r = real(*args, **kw)
        r.success, r.message = False, "Maximum_Iterations_Exceeded"
        return r

    monkeypatch.setattr(fitting, "least_squares", unsolved)
    code, out, err = run(capsys, "fit", "--config", "IC-I", "--data", str(data), "--estimate", "pipe.length")
    assert code == 1 and "success" in out and "False" in out and "Maximum_Iterations_Exceeded" in err


# --- 2. summaries from the solution, not the output grid --------------------------------------


def test_summaries_do_not_depend_on_the_output_step():
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, "derived")
    bump = excitation.RoadPulse("out")
    fine = simulation.simulate(system, bump, 3.0, output_step=1e-3).summary()["responses"]
    coarse = simulation.simulate(system, bump, 3.0, output_step=0.7).summary()["responses"]
    for name in ("theta_s", "thetadd_s", "x_s"):
        for key in fine[name]:
            if key.startswith(("peak_signed", "peak_magnitude", "rms")):
                assert coarse[name][key] == pytest.approx(fine[name][key], rel=2e-3), (name, key)


def test_sweep_peaks_do_not_depend_on_the_output_step():
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, "derived")
    bump = excitation.RoadPulse("out")
    values = {"strut.orifice_area": [5e-5, 8e-5]}
    fine = simulation.sweep(system, bump, 3.0, values, output_step=0.01).peak("theta_s")
    coarse = simulation.sweep(system, bump, 3.0, values, output_step=0.5)
    assert coarse.time[-1] == 3.0 and len(coarse.time) == 7
    assert coarse.peak("theta_s") == pytest.approx(fine, rel=1e-4)


def test_duration_is_exact_and_a_sine_that_never_settles_has_no_settling_time():
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, "derived")
    r = simulation.simulate(system, excitation.Harmonic(0.005, 2.0, "out"), 3.05, output_step=0.1)
    assert r.time[-1] == 3.05 and r.info["duration_s"] == 3.05
    assert r.summary()["responses"]["theta_s"]["settling_time_s"] is None


def test_peak_and_rms_of_a_sine_from_a_coarse_grid():
    # closed form: sin(2 pi t) on [0, 1] has peak 1 at t = 0.25 and RMS 1/sqrt(2)
    t = np.linspace(0, 1, 41)
    peak, when = signals.peak(t, np.sin(2 * np.pi * t + 0.3))
    assert peak == pytest.approx(1.0, abs=1e-4) and when == pytest.approx((0.25 - 0.3 / (2 * np.pi)), abs=1e-3)
    t = np.linspace(0, 1, 2001)
    rms = math.sqrt(signals.trapezoid(np.sin(2 * np.pi * t) ** 2, t))
    assert rms == pytest.approx(1 / math.sqrt(2), rel=1e-6)


# --- 3. inputs outside their span -------------------------------------------------------------


def test_a_table_is_held_outside_its_span_with_zero_rate():
    series = excitation.TimeSeries((1.0, 2.0, 3.0), (0.01, 0.03, 0.02), (0.0, 0.0, 0.0), (0.0, 1.0, 2.0))
    sample = series.sample(np.array([0.0, 0.5, 1.5, 3.5, 10.0]))
    assert list(sample["x_ol"]) == pytest.approx([0.01, 0.01, 0.02, 0.02, 0.02])
    assert list(sample["xd_ol"]) == pytest.approx([0.0, 0.0, 0.02, 0.0, 0.0])
    assert list(sample["a_y"]) == pytest.approx([0.0, 0.0, 0.5, 2.0, 2.0])


# --- 4. files ---------------------------------------------------------------------------------


def test_a_failed_run_never_overwrites_out(capsys, tmp_path):
    out = tmp_path / "run.csv"
    out.write_text("earlier result\n")
    code, _, err = run(
        capsys,
        "simulate",
        "--config",
        "IC-IIa",
        "--model",
        "published",
        "--excitation",
        "lateral-step",
        "--duration",
        "1",
        "--out",
        str(out),
    )
    assert code == 1 and out.read_text() == "earlier result\n"
    partial = tmp_path / "run.partial.csv"
    assert partial.exists() and "(partial)" in err and str(partial) in err
    assert not list(tmp_path.glob(".*.tmp"))


def test_atomic_write_leaves_no_truncated_file(tmp_path):
    path = tmp_path / "a.csv"
    path.write_text("old\n")

    def broken(fh):
        fh.write("half")
        raise OSError("disk full")

    with pytest.raises(OSError):
        files.atomic_write(path, broken)
    assert path.read_text() == "old\n" and not list(tmp_path.glob(".*.tmp"))


# --- 5. inputs silently ignored ---------------------------------------------------------------


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--excitation", "bump-in-phase", "--phase", "out"], "does not use phase"),
        (["--excitation", "lateral-step", "--frequency", "2"], "does not use frequency"),
        (["--excitation", "lateral-step", "--config", "UC"], "--config given twice"),
        (
            ["--excitation", "bump-in-phase", "--sweep", "pipe.length=1,2", "--sweep", "pipe.length=3,4"],
            "--sweep given twice",
        ),
        (
            ["--excitation", "bump-in-phase", "--sweep", "pipe.length=1,2", "--out", "x.csv"],
            "--out x.csv does not go with --sweep",
        ),
    ],
)
def test_ignored_inputs_are_refused(capsys, argv, message):
    try:
        code = cli.main(["simulate", "--config", "IC-I", "--duration", "0.5", *argv])
    except SystemExit as stop:  # argparse refuses a repeated option itself
        code = stop.code
    assert code == 2 and message in capsys.readouterr().err


# --- 6. one set of checks for every path ------------------------------------------------------


def test_a_sweep_applies_the_range_checks_of_simulate(capfd):
    system = vehicle.VehicleSystem(configs.get("UC"), P, "derived")
    step = excitation.LateralStep(magnitude=9.0)  # rolls the UC over (docs/findings.md)
    alone = simulation.simulate(
        vehicle.VehicleSystem(configs.get("UC"), P.replace({"pipe.length": 2.0}), "derived"), step, 3.0
    )
    swept = simulation.sweep(system, step, 3.0, {"strut.orifice_area": [0.75e-4, 3e-4]})
    assert not alone.success and "small-angle range" in alone.message
    assert list(swept.success) == [False, False] and all("small-angle range" in m for m in swept.messages)
    assert np.ma.is_masked(swept.states["theta_s"][0])
    out, err = capfd.readouterr()
    assert "CasADi" not in out + err and "CVODE" not in out + err


def test_one_failed_design_never_discards_the_others(capfd):
    # UC-RB in a 9 m/s^2 step: without a bar (and with a 1 kN m/rad one) it rolls past eq 2.5's small-angle range
    # of 0.35 rad (the UC rolls over, docs/findings.md); with Table 3.3's bar rate of about 3.3e5 N m/rad and more
    # it stays upright. One sweep of the three: the failures say where, the survivor is whole.
    system = vehicle.VehicleSystem(configs.get("UC-RB"), P, "derived")
    step, bars = excitation.LateralStep(magnitude=9.0), [0.0, 2e6, 1e3]
    swept = simulation.sweep(system, step, 2.0, {"vehicle.roll_bar_stiffness": bars})
    assert list(swept.success) == [False, True, False]
    assert all("small-angle range" in swept.messages[i] and "t = " in swept.messages[i] for i in (0, 2))
    assert swept.messages[1] == "completed"
    # the survivor equals the same design run alone, to the integrators' tolerance
    alone = simulation.simulate(
        vehicle.VehicleSystem(configs.get("UC-RB"), P.replace({"vehicle.roll_bar_stiffness": 2e6}), "derived"),
        step,
        2.0,
        output_step=0.01,  # the sweep's output step
    )
    mine = swept.series(1)
    assert len(mine["theta_s"]) == len(alone["theta_s"])
    assert np.allclose(mine["theta_s"], alone["theta_s"], rtol=1e-5, atol=1e-7)
    # the failed designs keep what they reached, up to where they stopped
    assert 0 < len(swept.series(0)["theta_s"]) < len(mine["theta_s"])
    out, err = capfd.readouterr()
    assert "CV_" not in out + err and "CasADi" not in out + err  # no solver text on the terminal


# --- 7. no tracebacks on ordinary mistakes ----------------------------------------------------


def test_ordinary_mistakes_are_one_line_messages(capsys, tmp_path):
    code, out, err = run(
        capsys,
        "simulate",
        "--config",
        "IC-I",
        "--excitation",
        "bump-in-phase",
        "--duration",
        "0.5",
        "--out",
        str(tmp_path / "no" / "such" / "run.csv"),
        "--json",
    )
    assert code == 2 and json.loads(out)["success"] and "cannot write" in err  # the result is not lost
    code, out, err = run(
        capsys,
        "simulate",
        "--config",
        "IC-I",
        "--excitation",
        "bump-in-phase",
        "--duration",
        "0.5",
        "--plot",
        str(tmp_path / "no" / "plot.png"),
    )
    assert code == 2 and "theta_s" in out and "cannot write" in err
    code, _, err = run(capsys, "static", "--params", str(tmp_path / "missing.toml"))
    assert code == 2 and "missing.toml" in err and "Traceback" not in err
    code, _, err = run(
        capsys, "fit", "--config", "IC-I", "--data", str(tmp_path / "missing.csv"), "--estimate", "pipe.length"
    )
    assert code == 2 and "missing.csv" in err
    (tmp_path / "file").write_text("")
    code, _, err = run(capsys, "reproduce", "--out", str(tmp_path / "file"))
    assert code == 2 and "is a file" in err


def test_output_piped_into_head_ends_quietly():
    script = Path(sys.executable).parent / "hpmodel"
    done = subprocess.run(
        f"'{script}' static --load-range 10:80:400 | head -n 2", shell=True, capture_output=True, text=True, cwd=ROOT
    )
    assert len(done.stdout.splitlines()) == 2 and "Traceback" not in done.stderr and "Error" not in done.stderr


# --- 8. unbounded work ------------------------------------------------------------------------


def test_work_that_needs_gigabytes_is_refused_up_front(capsys):
    code, _, err = run(capsys, "simulate", "--config", "IC-I", "--excitation", "lateral-step", "--duration", "1e7")
    assert code == 2 and "GiB" in err and "shorten the duration" in err


# --- 9. absurd states -------------------------------------------------------------------------


def test_static_states_outside_the_geometry_are_flagged(capsys):
    rows = statics.load_range(configs.get("UC"), P, "derived", [5e3, 20e3], ride_height_valve=False)
    assert any("tops out" in x for x in rows[0]["limits"]) and rows[1]["limits"] == []
    code, _, err = run(capsys, "static", "--config", "IC-II", "--set", "strut.static_deflection=2")
    assert code == 0 and "longer than the stroke" in err
    code, _, err = run(capsys, "static", "--config", "UC", "--load-range", "2000")
    assert "above 35 MPa" in err


# --- 10. self-describing output ---------------------------------------------------------------


def test_json_fields_carry_units_and_what_was_computed(capsys):
    code, out, _ = run(
        capsys, "simulate", "--config", "IC-I", "--excitation", "bump-out-of-phase", "--duration", "1", "--json"
    )
    summary = json.loads(out)
    assert (summary["config"], summary["model"], summary["valve"]) == ("IC-I", "derived", "none")
    assert {"peak_signed_rad", "peak_magnitude_rad", "rms_rad", "peak_time_s"} <= set(summary["responses"]["theta_s"])
    assert "peak_magnitude_m_per_s2" in summary["responses"]["xdd_s"]
    code, out, _ = run(capsys, "transmissibility", "--config", "UC", "--frequencies", "1,2", "--json")
    curve = json.loads(out)
    assert (curve["config"], curve["valve"], curve["amplitude_m"]) == ("UC", "none", 0.01)
    assert all(r["success"] for r in curve["rows"])
    assert cli.output.description(configs.get("IC-I"), "published", None) == "IC-I, published model, no valve"


# --- quiet solvers and progress ---------------------------------------------------------------


def test_verbose_passes_the_solver_text_through(capfd):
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
                "--verbose",
            ]
        )
        == 1
    )
    assert "CV_" in capfd.readouterr().err


def _on_a_terminal(argv) -> str:
    """Run ``argv`` with stderr (and stdout) on a pseudo-terminal of 100 x 30 characters; return what
    it showed there."""
    fcntl, termios, struct = (pytest.importorskip(m) for m in ("fcntl", "termios", "struct"))
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 30, 100, 0, 0))
    proc = subprocess.Popen(argv, stdin=slave, stdout=slave, stderr=slave, close_fds=True)
    os.close(slave)
    shown = b""
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:  # the terminal closed with the process
            break
        if not data:
            break
        shown += data
    proc.wait(timeout=120)
    os.close(master)
    return shown.decode(errors="replace")


@pytest.mark.slow  # a pseudo-terminal run of 20 designs, 7 s
def test_progress_shows_on_a_terminal_only():
    script = str(Path(sys.executable).parent / "hpmodel")
    argv = [
        script,
        "simulate",
        "--config",
        "IC-I",
        "--excitation",
        "bump-out-of-phase",
        "--duration",
        "1",
        "--sweep",
        "strut.orifice_area=4e-5:1e-4:20",
    ]
    assert "20 designs" in _on_a_terminal(argv)
    assert "20 designs" not in _on_a_terminal(argv + ["--quiet"])
    piped = subprocess.run(argv + ["--json"], capture_output=True, text=True)
    assert piped.returncode == 0 and "20 designs" not in piped.stderr
    assert json.loads(piped.stdout)["rows"][0]["success"]  # stdout is clean JSON
