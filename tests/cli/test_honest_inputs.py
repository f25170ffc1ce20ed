"""Honest results, second round (issue 20): bounded work, no ignored options, outputs that never clobber,
readers that name the problem, values outside any geometry, statistics from too little data, the Python
API's own errors, a fit with the damping valve.

Every refusal is asserted by its exit code (or error class), by a message that names the problem, and,
where a file was given, by that file left as it was. Reference values name their source: closed forms
(an ODE's solution, the static design of eq 3.4, Welch's segment count, an input's own timing) or the
inputs a synthetic fit was made from; everything else is a behaviour the issue defines.
"""

import json
import math
import os

import casadi as ca
import numpy as np
import pytest

from hpmodel import (
    cli,
    cluster,
    configs,
    damping,
    design,
    excitation,
    files,
    fitting,
    inputs,
    metrics,
    simulation,
    statics,
    transmissibility,
    valves,
    vehicle,
)
from hpmodel.params import ParameterError, Parameters
from hpmodel.simulation import integration

P = Parameters()
BUMP = ["simulate", "--config", "IC-I", "--excitation", "bump-out-of-phase", "--duration", "0.5"]


def run(capsys, *argv):
    try:
        code = cli.main(list(argv))
    except SystemExit as stop:  # argparse refuses a malformed number itself
        code = stop.code
    out, err = capsys.readouterr()
    return code, out, err


def earlier(path):
    """A file holding an earlier result, to show that a refused command leaves it as it was."""
    path.write_text("earlier result\n")
    return path


# --- 1. bounded work ------------------------------------------------------------------------------------


def test_a_road_that_rolls_the_bus_over_ends_at_once_and_keeps_its_partial_series(capsys, tmp_path):
    out = earlier(tmp_path / "run.csv")
    code, stdout, err = run(
        capsys,
        "simulate",
        "--config",
        "IC-I",
        "--excitation",
        "iso8608:H",
        "--speed",
        "40",
        "--duration",
        "10",
        "--out",
        str(out),
        "--json",
    )
    result = json.loads(stdout)
    assert code == 1 and "roll reached 0.35 rad" in err and "small-angle range" in result["message"]
    assert result["duration_s"] < 2.0  # stopped at the call past the range, not at 10 s
    assert out.read_text() == "earlier result\n" and (tmp_path / "run.partial.csv").exists()


def test_a_spent_wall_clock_budget_stops_the_run_and_says_where(capsys):
    # the clock is read between calls of CALL_SPAN simulated seconds: the first call always runs
    span = simulation.CALL_SPAN
    r = simulation.simulate(
        vehicle.VehicleSystem(configs.get("IC-I"), P), excitation.RoadPulse("out"), 2 * span, time_limit=1e-6
    )
    assert (
        not r.success and f"stopped at t = {span:g} s of {2 * span:g} s: its wall-clock budget was spent" in r.message
    )
    assert r.time[-1] == pytest.approx(span) and np.all(np.isfinite(r["theta_s"]))  # the first call kept
    swept = simulation.sweep(
        vehicle.VehicleSystem(configs.get("IC-I"), P),
        excitation.RoadPulse("out"),
        2 * span,
        {"strut.orifice_area": [5e-5, 8e-5]},
        time_limit=1e-6,
    )
    assert not swept.success.any() and all("wall-clock budget" in m for m in swept.messages)
    assert np.ma.is_masked(swept.states["theta_s"][0]) and swept.states["theta_s"][0].count() > 0
    code, _, err = run(capsys, *BUMP[:-1], str(2 * span), "--time-limit", "1e-6")
    assert code == 1 and "wall-clock budget was spent" in err
    code, _, err = run(capsys, *BUMP, "--time-limit", "0")
    assert code == 2 and "time_limit = 0.0 s is out of range" in err


def test_a_spent_step_budget_says_where_and_why():
    r = simulation.simulate(
        vehicle.VehicleSystem(configs.get("IC-I"), P), excitation.RoadPulse("out"), 1.0, max_steps=2
    )
    assert not r.success and "failed between t = " in r.message and "TOO_MUCH_WORK" in r.message


def test_a_failed_design_in_a_threaded_map_keeps_the_others():
    # x' = k x^2, x(0) = 1: x = 1 / (1 - k t), which blows up at t = 1 / k (closed form); the map of three
    # designs loses every result when one fails, so the march re-runs them one by one
    x, t0, k = ca.SX.sym("x"), ca.SX.sym("t0"), ca.SX.sym("k")
    time = np.linspace(0.0, 1.5, 7)
    grid = tuple(time[1:])
    f = ca.integrator(
        "toy",
        "cvodes",
        {"x": x, "p": ca.vertcat(t0, k), "ode": k * x**2},
        0.0,
        np.array(grid),
        {"disable_internal_warnings": True, "show_eval_warnings": False},
    )
    k_values = np.array([0.1, 1.0, 0.2])
    X, _, errors, stopped = integration.march(
        [(0, 6, f)],
        time,
        np.ones((3, 1)),
        np.zeros((3, 0)),
        np.column_stack([np.zeros(3), k_values]),
        2,
        60.0,
        ([0], np.ones(1)),
    )
    for d in (0, 2):
        assert X[d, :, 0] == pytest.approx(1 / (1 - k_values[d] * time), rel=1e-5) and errors[d] is None
    assert not np.all(np.isfinite(X[1])) and "CV_" in errors[1] and stopped == [None] * 3


def test_the_memory_guard_counts_what_a_road_run_holds(capsys):
    # an hour of class-C road at 5 m/s: 2.88 M dense times x (3 x 22 states + 54 series) passed the old guard
    # (22 states + 54 series: 1.6 GiB), the road's own table on top
    code, _, err = run(
        capsys, "simulate", "--config", "IC-I", "--excitation", "iso8608:C", "--speed", "5", "--duration", "3600"
    )
    assert code == 2 and "GiB" in err and "limit 2 GiB" in err and "its input table" in err


def test_optimise_estimates_its_work_before_it_starts(capsys, tmp_path):
    # the road's samples: (speed x duration + one 5 cm sample) / 5 cm (excitation.road_length)
    w = design.work(("C", 40.0, 3000.0, 1), 1, 50)
    assert w["samples"] == int((40.0 * 3000.0 + 0.05) / 0.05)
    assert w["seconds"] == pytest.approx(50 * 3 * w["samples"] * design.SECONDS_PER_SAMPLE)
    plot = earlier(tmp_path / "front.png")
    code, _, err = run(
        capsys,
        "optimise",
        "--config",
        "IC-I",
        "--vary",
        "strut.orifice_area=2e-5:3e-4",
        "--duration",
        "3000",
        "--speed",
        "40",
        "--pareto",
        "0.04,0.05",
        "--plot",
        str(plot),
    )
    assert code == 2 and "would take up to about" in err and "shorten the road's duration" in err
    assert plot.read_text() == "earlier result\n"
    with pytest.raises(design.DesignError, match="would take up to about"):
        design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, road=("C", 40.0, 3000.0, 1))


def test_a_local_cluster_never_has_more_workers_than_cores_or_tasks():
    cores = os.cpu_count()
    assert cluster.workers("local:64") == cores and cluster.workers("local") == cores
    assert cluster.workers("local:64", 1) == 1 and cluster.workers("local:1", 8) == 1
    assert cluster.workers("local:64", 3) == min(cores, 3) and cluster.workers("tcp://10.0.0.1:8786", 3) is None


# --- 2. options accepted and ignored --------------------------------------------------------------------

VARY = ["--config", "IC-I", "--vary", "strut.orifice_area=2e-5:3e-4"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["optimise", *VARY, "--pareto", "0.04,0.05", "--objective", "tyre_load"],
            "--objective tyre_load does not go with --pareto 0.04,0.05",
        ),
        (
            ["optimise", *VARY, "--pareto", "0.04", "--roll-limit", "0.04"],
            "--roll-limit 0.04 does not go with --pareto",
        ),
        (["optimise", "--fronts", "--vary", "strut.orifice_area=2e-5:3e-4"], "--vary"),
        (["optimise", "--fronts", "--class", "D"], "--class D does not go with --fronts"),
        (["optimise", "--fronts", "--speed", "10"], "--speed 10.0 does not go with --fronts"),
        (["optimise", "--fronts", "--valves", "damping"], "--valves damping does not go with --fronts"),
        (["optimise", *VARY, "--configs", "UC"], "--configs UC goes with --fronts"),
        (["optimise", *VARY, "--scheduler", "local:2"], "--scheduler local:2 goes with --fronts"),
        (["optimise", *VARY, "--plot", "x.png"], "--plot x.png goes with --pareto or --fronts"),
        (
            ["simulate", "--config", "IC-I", "--excitation", "bump-in-phase", "--area-ratio", "2"],
            "--area-ratio 2.0 goes with --valve damping, not --valve none",
        ),
        (
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-in-phase",
                "--valves",
                "damping",
                "--sensing",
                "pipe",
            ],
            "--sensing pipe goes with --valve interconnection, not --valve damping",
        ),
        (
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-in-phase",
                "--sweep",
                "pipe.length=1,2",
                "--ride-metrics",
            ],
            "--ride-metrics does not go with --sweep",
        ),
        (
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-in-phase",
                "--sweep",
                "pipe.length=1,2",
                "--chunk",
                "5",
            ],
            "--chunk 5 goes with --scheduler",
        ),
        (
            [
                "simulate",
                "--config",
                "IC-I",
                "--excitation",
                "bump-in-phase",
                "--sweep",
                "pipe.length=1,2",
                "--output-step",
                "1e-4",
            ],
            "--output-step 0.0001 with --sweep: at least 0.001 s",
        ),
        (
            ["damping", "--config", "UC", "--velocity", "0:1:3", "--pipes", "2"],
            "--pipes: UC has no pipe that takes the parameter set's pipe.diameter",
        ),
        (
            ["damping", "--config", "IC-I", "--velocity", "0:1:3", "--model", "published", "--no-cavitation"],
            "--no-cavitation goes with --model derived, not --model published",
        ),
        (
            ["damping", "--config", "IC-I", "--velocity", "0:1:3", "--no-cavitation", "--cavitation-law", "smooth"],
            "--cavitation-law smooth does not go with --no-cavitation",
        ),
        (
            ["transmissibility", "--config", "IC-I", "--linear", "--method", "march"],
            "--method march does not go with --linear",
        ),
        (["identify", "--estimate", "vehicle.roll_centre_height"], "goes with --table 4, not --table 3.5"),
        (
            ["identify", "--table", "4", "--scheduler", "local:2"],
            "--scheduler local:2 goes with --table 3.6, not --table 4",
        ),
        (["weighting", "Wk", "--set", "pipe.length=2"], "--set is not used by hpmodel weighting"),
        (["errata", "--params", "p.toml"], "--params p.toml is not used by hpmodel errata"),
        (["reproduce", "--only", "chapter3", "--full"], "--full does not go with --only chapter3"),
        (["static", "--ride-height-valve"], "--ride-height-valve goes with --load-range"),
    ],
)
def test_an_option_its_mode_does_not_use_is_refused_naming_both(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and message in err and out == ""


def test_every_option_in_the_table_is_an_option_of_its_command():
    # the table's keys and every option its terms name exist in that command's parser (no silent typo)
    commands = cli.parser()._subparsers._group_actions[0].choices
    commands = {
        **commands,
        **{f"circuit {k}": v for k, v in commands["circuit"]._subparsers._group_actions[0].choices.items()},
    }
    for command, rules in cli.options.USES.items():
        options = {o for a in commands[command]._actions for o in a.option_strings}
        named = {
            o
            for rule in rules.values()
            for terms in rule.alternatives
            for t in terms
            for o in t.lstrip("!").partition("=")[0].split("|")
        }
        assert set(rules) | named <= options, command


def test_a_refused_option_leaves_the_outputs_alone(capsys, tmp_path):
    out, plot = earlier(tmp_path / "run.csv"), earlier(tmp_path / "run.png")
    code, _, err = run(capsys, *BUMP, "--sweep", "pipe.length=1,2", "--out", str(out), "--plot", str(plot))
    assert code == 2 and "does not go with --sweep" in err
    assert out.read_text() == plot.read_text() == "earlier result\n"


# --- 3. outputs that clobber or lie about their format --------------------------------------------------


def test_two_outputs_or_an_output_and_an_input_on_one_path_are_refused(capsys, tmp_path):
    same = earlier(tmp_path / "x.csv")
    code, _, err = run(capsys, *BUMP, "--out", str(same), "--plot", str(same))
    assert code == 2 and "--out and --plot name the same file" in err and same.read_text() == "earlier result\n"
    code, _, err = run(
        capsys, *BUMP, "--sweep", "pipe.length=1,2", "--summaries", str(same), "--series", str(tmp_path / "." / "x.csv")
    )
    assert code == 2 and "--summaries and --series name the same file" in err
    road = tmp_path / "road.csv"
    road.write_text("t,x_ol\n0,0\n1,0.01\n")
    code, _, err = run(
        capsys, "simulate", "--config", "IC-I", "--excitation", f"csv:{road}", "--duration", "1", "--out", str(road)
    )
    assert code == 2 and "--out and --excitation name the same file" in err and road.read_text().startswith("t,x_ol")
    data = tmp_path / "d.csv"
    data.write_text("velocity,force\n0.1,1000\n0.2,2000\n0.3,3000\n")
    code, _, err = run(
        capsys, "fit", "--config", "IC-I", "--data", str(data), "--estimate", "pipe.length", "--plot", str(data)
    )
    assert code == 2 and "--plot and --data name the same file" in err and data.read_text().startswith("velocity")


@pytest.mark.parametrize(
    "argv, option",
    [
        (["--plot", "run.jpg"], "--plot"),
        (["--out", "run.txt"], "--out"),
        (["--plot", "run"], "--plot"),
        (["--out", "run.xlsx"], "--out"),
    ],
)
def test_an_extension_that_names_no_format_is_refused_before_any_work(capsys, tmp_path, argv, option):
    code, out, err = run(capsys, *BUMP, argv[0], str(tmp_path / argv[1]))
    assert code == 2 and f"{option} " in err and "names no format it writes" in err and out == ""
    assert not list(tmp_path.iterdir())


def test_each_file_takes_the_format_its_extension_names(capsys, tmp_path):
    code, _, _ = run(capsys, *BUMP, "--plot", str(tmp_path / "r.svg"), "--out", str(tmp_path / "r.json"))
    assert code == 0 and (tmp_path / "r.svg").read_bytes().lstrip().startswith(b"<?xml")
    table = json.loads((tmp_path / "r.json").read_text())
    assert table["t"][0] == 0.0 and table["t"][-1] == 0.5 and len(table["theta_s"]) == len(table["t"])
    code, _, _ = run(capsys, *BUMP, "--plot", str(tmp_path / "r.pdf"))
    assert code == 0 and (tmp_path / "r.pdf").read_bytes().startswith(b"%PDF")
    code, _, _ = run(
        capsys,
        "road",
        "--class",
        "C",
        "--speed",
        "20",
        "--duration",
        "12",
        "--out",
        str(tmp_path / "road.json"),
        "--json",
    )
    assert code == 0 and list(json.loads((tmp_path / "road.json").read_text())) == ["t", "x_ol", "x_or"]
    with pytest.raises(files.FileFormatError, match="names no table format"):
        files.write_table(tmp_path / "t.txt", {"t": [0.0]})


# --- 4. readers that blame the wrong thing or alter data ------------------------------------------------

ROWS = [(0.05, 2000.0), (0.1, 4500.0), (0.2, 9800.0), (0.3, 16000.0)]


def _force_file(path, text: str, encoding="utf-8"):
    path.write_bytes(text.encode(encoding))
    return path


@pytest.mark.parametrize(
    "text, encoding",
    [
        ("\ufeffvelocity,force\r\n" + "".join(f"{v}, {f}\r\n" for v, f in ROWS), "utf-8"),  # BOM, CRLF, spaces
        ("velocity;force\n" + "".join(f"{v};{f}\n" for v, f in ROWS), "utf-8"),  # semicolons
        ("velocity\tforce\n" + "".join(f"{v}\t{f}\n" for v, f in ROWS) + "\n\n", "utf-8"),  # tabs, blank lines
        ("velocity,force\n" + "".join(f"{v},{f}\n" for v, f in ROWS), "utf-16"),  # UTF-16 with BOM
    ],
)
def test_spreadsheet_exports_are_read_as_they_are(tmp_path, text, encoding):
    data = fitting.ForceData.from_csv(_force_file(tmp_path / "d.csv", text, encoding))
    assert data.velocity.tolist() == [v for v, _ in ROWS] and data.force.tolist() == [f for _, f in ROWS]
    assert data.mode == ["vertical"] * 4 and data.weight.tolist() == [1.0] * 4


@pytest.mark.parametrize(
    "text, message",
    [
        ("velocity;force\n0,1;2000\n0,2;4500\n", "line 2, column velocity: '0,1' is not a number: a decimal comma"),
        ("velocity,force,force\n0.1,1,2\n", "line 1: column 'force' appears 2 times"),
        ("velocity,force\n0.1,1000\n0.2,2000,3\n", "line 3: 3 field(s) where the header has 2"),
        ("velocity,force\n0.1,1000\n0.2\n", "line 3: 1 field(s) where the header has 2"),
        ("velocity,force\n0.1,\n", "line 2: column force is empty"),
        ("velocity,force,\n0.1,1000,\n", "line 1: column 3 has no name (a trailing delimiter?)"),
        ("velocity,force\n0.1,1_000\n", "line 2, column force: '1_000' is not a number: no digit separators"),
        (
            "velocity,force,mode\n0.1,1000,sideways\n0.2,2000,roll\n",
            "line 2: mode 'sideways' is not one of vertical, roll",
        ),
        ("velocity,force,weight\n0.1,1000,-1\n", "line 2: weight = -1.0 is out of range"),
        ("speed,force\n0.1,1000\n", "unknown column(s) 'speed'"),
        ("velocity force\n0.1 1000\n", "unknown column(s) 'velocity force'"),
        ("", "empty file"),
    ],
)
def test_a_malformed_data_file_is_refused_naming_file_line_and_problem(capsys, tmp_path, text, message):
    path = _force_file(tmp_path / "d.csv", text)
    with pytest.raises(fitting.FitError) as err:
        fitting.ForceData.from_csv(path)
    assert str(path) in str(err.value) and message in str(err.value)
    code, _, stderr = run(capsys, "fit", "--config", "IC-I", "--data", str(path), "--estimate", "pipe.length")
    assert code == 2 and message in stderr and path.read_text() == text


def test_another_encoding_is_named_as_the_problem(tmp_path):
    path = tmp_path / "d.csv"
    path.write_bytes("velocity,force\n0.1,1000\n0.2,2000 # mesur\xe9\n".encode("latin-1"))
    with pytest.raises(fitting.FitError, match=r"d.csv, line 3: not UTF-8 text \(byte 0xe9\)"):
        fitting.ForceData.from_csv(path)


def test_excitation_tables_refuse_unordered_times_and_flag_samples_that_do_not_cover_the_run(capsys, tmp_path):
    road = tmp_path / "road.csv"
    road.write_text("t,x_ol\n0,0\n0.5,0.01\n0.4,0.02\n1,0\n")
    code, _, err = run(capsys, "simulate", "--config", "IC-I", "--excitation", f"csv:{road}", "--duration", "1")
    assert code == 2 and f"{road}, line 4: t = 0.4 s does not increase on line 3's 0.5 s" in err
    road.write_text("\ufefft; x_ol\r\n0.2; 0\r\n1; 0.01\r\n")  # late start, early end, exported
    code, out, err = run(
        capsys, "simulate", "--config", "IC-I", "--excitation", f"csv:{road}", "--duration", "2", "--json"
    )
    flags = json.loads(out)["shortfalls"]
    assert (
        code == 0
        and "the samples start at 0.2 s" in flags[0]
        and "the samples end at 1 s, before the run's 2 s" in flags[1]
        and "held at its last sample" in err
    )


def test_parameter_files_and_typed_numbers_name_the_problem(capsys, tmp_path):
    toml = tmp_path / "p.toml"
    toml.write_bytes("\ufeff[vehicle]\r\nsprung_mass = 8874.0\r\n".encode())  # BOM and CRLF: read
    code, out, _ = run(capsys, "static", "--config", "UC", "--params", str(toml), "--json")
    assert code == 0 and json.loads(out)[0]["load_capacity_kg"] == pytest.approx(8874.0 / 4)  # m_s / (2 N_u)
    for text, message in (
        ("[vehicle\nsprung_mass = 1\n", "not valid TOML"),
        ('[pipe]\nlength = "2"\n', "pipe.length must be a number, got '2'"),
        ("[pipe]\nlenght = 2\n", "unknown parameter 'pipe.lenght'"),
    ):
        toml.write_text(text)
        code, _, err = run(capsys, "static", "--params", str(toml))
        assert code == 2 and str(toml) in err and message in err and toml.read_text() == text
    code, _, err = run(capsys, "static", "--params", str(tmp_path / "[vehicle\nsprung_mass"))
    assert code == 2
    for argv, message in (
        (["static", "--set", "pipe.length=1_5"], "'1_5' is not a number: no digit separators"),
        ([*BUMP[:-1], "1_0"], "argument --duration: '1_0' is not a number"),
        (["static", "--load-range", "10:20:1_0"], "'1_0' is not a whole number"),
        (["damping", "--config", "UC", "--velocity", "0,5"], None),
        (["damping", "--config", "UC", "--velocity", "0:1:100000"], "N = 100000 is out of range"),
        (["static", "--load-range", "nan"], "load = nan kN is out of range"),
    ):
        code, _, err = run(capsys, *argv)
        assert (code == 0) if message is None else (code == 2 and message in err), argv


@pytest.mark.parametrize(
    "text, reason",
    [
        ("1_5", "digit separators"),
        ("0,5", "decimal comma"),
        (" 3", "spaces"),
        ("0x10", None),
        ("\u0661\u0662", None),
        ("", None),
        ("1e", None),
        ("--1", None),
    ],
)
def test_numbers_are_read_strictly(text, reason):
    with pytest.raises(inputs.InputError, match=reason or "is not a number"):
        inputs.parse_number(text, "value")
    assert [inputs.parse_number(t, "v") for t in ("1e-5", "-.5", "+3.", "2E3")] == [1e-5, -0.5, 3.0, 2000.0]
    assert math.isnan(inputs.parse_number("nan", "v")) and inputs.parse_number("-inf", "v") == -math.inf


# --- 5. values outside any geometry or physics ----------------------------------------------------------

#: n P_40 of the nominal strut: P_40 = W / A_e + p_a (eq 3.1), W = m_s g / (2 N_u) = 17748 * 9.81 / 4 N,
#: A_e = 0.01194 m^2 (Table 3.2), n = 1.38 (Table 3.1)
GAS_MODULUS = 1.38 * (17748 * 9.81 / 4 / 0.01194 + 101325.0)
#: the lightest sprung mass whose type-I gas charge is atmospheric: P_C = P_40 (V_40 / V_C)^n with
#: V_40 = n A_e x_0 (eq 3.4) and V_C = V_40 + A_e x_0, so P_C = P_40 (n / (n + 1))^n = p_a at
#: W / A_e = p_a ((n + 1) / n)^n - p_a
LIGHTEST = 4 * 0.01194 * 101325.0 * ((2.38 / 1.38) ** 1.38 - 1) / 9.81


@pytest.mark.parametrize(
    "override, names",
    [
        ({"strut.orifice_area": 0.003}, ("strut.orifice_area", "strut.annular_area")),
        ({"strut.annular_area": 0.02}, ("strut.annular_area", "strut.main_piston_area")),
        ({"fluid.atmospheric_pressure": 1000.0}, ("fluid.vapour_pressure", "fluid.atmospheric_pressure")),
        ({"vehicle.roll_centre_height": 50.0}, ("vehicle.roll_centre_height", "tyre tracks")),
        ({"vehicle.unsprung_cg_height": 5.0}, ("vehicle.unsprung_cg_height", "vehicle.tyre_half_track")),
    ],
)
def test_parameters_impossible_beside_each_other_are_refused_naming_both(capsys, override, names):
    with pytest.raises(ParameterError) as err:
        P.replace(override)
    assert all(n in str(err.value) for n in names)
    ((key, value),) = override.items()
    code, _, stderr = run(capsys, "static", "--config", "IC-I", "--set", f"{key}={value}")
    assert code == 2 and all(n in stderr for n in names)


def test_a_gas_charge_below_the_atmosphere_and_oil_softer_than_the_gas_are_refused():
    uc = configs.get("UC")
    statics.static_properties(uc, P.replace({"vehicle.sprung_mass": 1.02 * LIGHTEST}))
    with pytest.raises(ParameterError, match="gas charge pressure P_C = .* is below fluid.atmospheric_pressure"):
        statics.static_properties(uc, P.replace({"vehicle.sprung_mass": 0.98 * LIGHTEST}))
    statics.static_properties(uc, P.replace({"fluid.bulk_modulus": 1.02 * GAS_MODULUS}))
    with pytest.raises(ParameterError, match="fluid.bulk_modulus = .* above the static gas's own bulk modulus"):
        statics.static_properties(uc, P.replace({"fluid.bulk_modulus": 0.98 * GAS_MODULUS}))


# --- 6. statistics from too little data -----------------------------------------------------------------


def test_a_road_too_short_for_its_check_says_so_instead_of_a_coherence_of_one(capsys):
    code, out, err = run(capsys, "road", "--class", "C", "--speed", "20", "--duration", "10", "--json")
    check = json.loads(out)
    # Welch: (N - m) // (m / 2) + 1 segments of m = 200 m / 5 cm samples in the 200.05 m road: one
    assert code == 0 and check["segments"] == 1 and "fewer than 8" in err
    assert all(c["realised"] is None for c in check["coherence"]) and check["tracks"]["left"]["g_d_n0_m3"] > 0
    code, out, err = run(capsys, "road", "--class", "C", "--speed", "20", "--duration", "60", "--json")
    check = json.loads(out)
    assert code == 0 and check["segments"] == (24001 - 4000) // 2000 + 1 and check["warnings"] == [] and err == ""
    assert all(0 < c["realised"] < 1 for c in check["coherence"])
    code, out, err = run(capsys, "road", "--class", "C", "--speed", "5", "--duration", "10", "--json")
    assert code == 0 and "shorter than one 200 m PSD segment" in err and json.loads(out)["segments"] == 0


def test_the_road_checked_is_the_road_written():
    track = 2 * P.vehicle.tyre_half_track
    road = excitation.random_road("C", 20.0, 60.0, 3, track)
    x, left, _ = excitation.road_profile("C", excitation.road_length(20.0, 60.0), 3, track)
    fade = np.asarray(road.time) >= excitation.ROAD_FADE
    assert np.array_equal(np.asarray(road.x_ol)[fade], left[: len(road.time)][fade])


def test_runs_shorter_than_their_input_are_flagged(capsys):
    # the sine with dwell ends at t_0 + dwell + 1 / f = 0.5 + 0.5 + 1 / 0.7 s, the bump at b_o + 1 / (2 gamma)
    # = 0.5 + 1 / 2.666 s (eq 4.3), the step rises to 99 % at sigma t = 6.64: e^-6.64 (1 + 6.64) = 0.0100
    assert excitation.SineWithDwell().end == pytest.approx(0.5 + 0.5 + 1 / 0.7)
    assert excitation.RoadPulse().end == pytest.approx(0.5 + 1 / (2 * 1.333))
    assert math.exp(-6.64) * 7.64 == pytest.approx(0.01, rel=2e-3)
    code, out, err = run(
        capsys, "simulate", "--config", "UC", "--excitation", "sine-with-dwell", "--duration", "2", "--json"
    )
    assert code == 0 and "before the sine with dwell" in json.loads(out)["shortfalls"][0] and "ends at 2.429 s" in err
    code, out, err = run(
        capsys, "simulate", "--config", "IC-I", "--excitation", "iso8608:C", "--duration", "3", "--json"
    )
    assert code == 0 and "fades in over its first 1 s, 33% of this 3 s run" in err and json.loads(out)["metrics"]
    assert excitation.random_road("C", 25.0, 10.0, 1, 2.06).shortfalls(10.0) == []
    assert excitation.LateralStep().shortfalls(5.0) == [] and excitation.Harmonic().shortfalls(0.1) == []


# --- 7. the Python API ----------------------------------------------------------------------------------

SYSTEM = vehicle.VehicleSystem(configs.get("IC-I"), P)
IC_I = configs.get("IC-I")


@pytest.mark.parametrize(
    "call, error, names",
    [
        (lambda: simulation.simulate(SYSTEM, excitation.RoadPulse(), "1"), simulation.SimulationError, "duration"),
        (lambda: simulation.simulate(SYSTEM, "bump-in-phase", 1.0), simulation.SimulationError, "excitation"),
        (lambda: simulation.simulate("IC-I", excitation.RoadPulse(), 1.0), simulation.SimulationError, "system"),
        (lambda: simulation.simulate(SYSTEM, excitation.RoadPulse(), True), simulation.SimulationError, "duration"),
        (lambda: simulation.simulate(SYSTEM, excitation.RoadPulse(), 1.0, jit="no"), simulation.SimulationError, "jit"),
        (lambda: simulation.sweep(SYSTEM, excitation.RoadPulse(), 1.0, [1e-5]), simulation.SimulationError, "values"),
        (
            lambda: simulation.sweep(SYSTEM, excitation.RoadPulse(), 1.0, {"strut.orifice_area": "1e-5"}),
            simulation.SimulationError,
            "values of strut.orifice_area",
        ),
        (
            lambda: simulation.sweep(SYSTEM, excitation.RoadPulse(), 1.0, {"strut.orifice_area": [5e-5]}, threads=2.0),
            simulation.SimulationError,
            "threads",
        ),
        (lambda: excitation.LateralStep("3"), excitation.ExcitationError, "lateral step magnitude"),
        (lambda: excitation.Harmonic(None), excitation.ExcitationError, "harmonic amplitude"),
        (lambda: excitation.get(3), excitation.ExcitationError, "excitation name"),
        (lambda: excitation.random_road("C", 25.0, 10.0, 1.5, 2.0), excitation.ExcitationError, "seed"),
        (
            lambda: excitation.TimeSeries("abc", (1, 2, 3), (1, 2, 3), (1, 2, 3)),
            excitation.ExcitationError,
            "column time",
        ),
        (lambda: vehicle.VehicleSystem("IC-I", P), vehicle.VehicleError, "config"),
        (lambda: vehicle.VehicleSystem(IC_I, {}), vehicle.VehicleError, "params"),
        (lambda: vehicle.VehicleSystem(IC_I, P, compressible="no"), vehicle.VehicleError, "compressible"),
        (lambda: vehicle.Assumptions(end_stops=0), vehicle.VehicleError, "end_stops"),
        (lambda: statics.static_properties(IC_I, None), statics.StaticsError, "params"),
        (lambda: statics.load_range(IC_I, P, "derived", [4e4], "yes"), statics.StaticsError, "ride_height_valve"),
        (lambda: damping.characteristics(IC_I, P, "derived", "0.1"), damping.DampingInputError, "velocity"),
        (
            lambda: damping.characteristics(IC_I, P, "derived", [0.1], valve="damping"),
            damping.DampingInputError,
            "valve",
        ),
        (
            lambda: damping.characteristics(IC_I, P, "derived", [0.1], cavitation="no"),
            damping.DampingInputError,
            "cavitation",
        ),
        (lambda: fitting.fit(IC_I, P, "derived", "d.csv", ["pipe.length"]), fitting.FitError, "data"),
        (
            lambda: fitting.fit(
                IC_I, P, "derived", fitting.ForceData([0.1, 0.2], [1e3, 2e3], ["vertical"] * 2, [1, 1]), "pipe.length"
            ),
            fitting.FitError,
            "names",
        ),
        (lambda: design.optimise("IC-I", [1, 2]), design.DesignError, "bounds"),
        (
            lambda: design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, roll_limit="0.04"),
            design.DesignError,
            "roll limit",
        ),
        (lambda: design.optimise("IC-I", {"strut.orifice_area": ("2e-5", 3e-4)}), design.DesignError, "bounds of"),
        (
            lambda: design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, road=("C", 25)),
            design.DesignError,
            "road",
        ),
        (
            lambda: transmissibility.transmissibility(SYSTEM, "1,2"),
            transmissibility.TransmissibilityError,
            "frequencies",
        ),
        (
            lambda: transmissibility.transmissibility(SYSTEM, [1.0], amplitude="0.01"),
            transmissibility.TransmissibilityError,
            "amplitude",
        ),
        (lambda: metrics.gain("Wk", "1"), metrics.MetricsError, "frequencies"),
        (lambda: P.replace([("pipe.length", 2.0)]), ParameterError, "overrides"),
        (lambda: valves.DampingValve("2"), valves.ValveError, "area_ratio"),
        (lambda: valves.InterconnectionValve(minimum_diameter="0.003"), valves.ValveError, "minimum_diameter"),
    ],
)
def test_public_functions_refuse_wrong_types_with_their_own_error_naming_the_argument(call, error, names):
    with pytest.raises(error) as err:
        call()
    assert isinstance(err.value, ValueError) and names in str(err.value)


# --- 8. carried over: a fit with the damping valve ------------------------------------------------------


def test_a_fit_with_the_damping_valve_recovers_the_pipe_length_it_was_made_with(capsys, tmp_path):
    # synthetic data: FDT of IC-I with the damping valve at pipe.length = 2.0 m (the value to recover)
    valve = valves.DampingValve()
    truth = P.replace({"pipe.length": 2.0})
    v = np.linspace(0.05, 0.5, 10)
    rows = damping.characteristics(IC_I, truth, "derived", v, valve=valve, cavitation=False)
    data = tmp_path / "d.csv"
    data.write_text("velocity,force\n" + "".join(f"{float(x)!r},{r['fdt_n']!r}\n" for x, r in zip(v, rows)))
    code, out, err = run(
        capsys,
        "fit",
        "--config",
        "IC-I",
        "--data",
        str(data),
        "--valve",
        "damping",
        "--estimate",
        "pipe.length",
        "--json",
    )
    result = json.loads(out)
    assert code == 0 and result["valve"] == "damping"
    assert result["estimates"]["pipe.length"] == pytest.approx(2.0, rel=1e-6)
    code, _, err = run(
        capsys, "fit", "--config", "IC-I", "--data", str(data), "--valve", "damping", "--estimate", "strut.orifice_area"
    )
    assert code == 2 and "strut.orifice_area cannot be estimated with the damping valve" in err
    assert "Traceback" not in err and "sensing" not in err
