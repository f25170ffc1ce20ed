"""Models for other tools (issue 26): FMUs checked by an importer written by others (FMPy), and the C export
compiled by the system compiler.

FMPy's CVODE holds each input constant between its solver's stops, so the FMU's inputs are given as the
held table of :func:`hpmodel.export.input_table` (four parts per sample of the CSV, each held at its
midpoint; FMPy stops at every step). The reference is ``hpmodel simulate`` (CVODES, rtol 1e-7) of the same
CSV, linearly interpolated. The hold differs from the interpolation by at most its slope times half a part
(zero mean over each part), so the states agree to the integrators' tolerances and an output the input
feeds through directly differs by that gain times the deviation: the sprung roll acceleration by
``m_s h_2 / I_s`` (0.65 s^2/m, Table 3.1) times ``max |a_y'| * 0.25 ms`` (eq 4.2: ``X sigma / e = 6.9
m/s^3``), 1.1e-3 rad/s^2 under the lateral step, 0.25 % of its peak (measured 0.25 %). Tolerances
(relative to each response's peak): :data:`ROLL_REL` for the sprung roll, :data:`ACCELERATION_REL` for the
sprung accelerations; the unsprung accelerations follow the road's hold directly through the tyre
stiffness and are not compared.
"""

import ctypes
import dataclasses
import json
import subprocess
import xml.etree.ElementTree as ElementTree
import zipfile
from pathlib import Path

import casadi as ca
import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

import hpmodel
from hpmodel import configs, excitation, export, simulation, stamp, valves, vehicle
from hpmodel.cli import main
from hpmodel.params import Parameters
from hpmodel.simulation import integration

ROOT = Path(__file__).resolve().parents[2]
#: sprung roll: the integrators' tolerances (measured 3e-6-9e-5 of the peak)
ROLL_REL = 5e-4
#: sprung vertical and roll accelerations: the hold's feedthrough (module docstring; measured 7e-5-7e-4, the
#: roll acceleration under the lateral step 2.5e-3)
ACCELERATION_REL = 5e-3
#: FMPy's CVODE tolerance (its absolute ones: this times each state's nominal, the system's scales)
FMPY_RTOL = 1e-9
#: sample interval of the CSV inputs [s] and the output grid of both runs [s]
SAMPLE, OUTPUT = 2e-3, 1e-3

#: every exported configuration: both models of the five presets, the interconnection valve (exact and
#: smooth), the compressible struts (with the damping valve, explicit there)
CASES = {
    **{f"{c}-{m}": (c, m, None, False) for c in configs.PRESETS for m in ("derived", "published")},
    "IC-I-derived-interconnection": ("IC-I", "derived", valves.InterconnectionValve(), False),
    "IC-IIa-published-interconnection-smooth": (
        "IC-IIa",
        "published",
        valves.InterconnectionValve(law="smooth", opening_law="linear"),
        False,
    ),
    "UC-compressible": ("UC", "derived", None, True),
    "IC-I-compressible-damping": ("IC-I", "derived", valves.DampingValve(), True),
}


def system(case: str, params: Parameters = Parameters()) -> vehicle.VehicleSystem:
    config, model, valve, compressible = CASES[case]
    return vehicle.VehicleSystem(configs.get(config), params, model, valve, compressible=compressible)


_EXPORTED = {}


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    """``fmu(case)``: the FMU of a case and its report, exported once per process."""
    folder = tmp_path_factory.mktemp("fmus")

    def get(case):
        if case not in _EXPORTED:
            _EXPORTED[case] = export.export(system(case), folder / f"{case}.fmu", "fmu")
        return Path(_EXPORTED[case]["files"][0]), _EXPORTED[case]

    return get


@pytest.mark.parametrize("case", CASES)
def test_every_configuration_is_a_valid_fmu(fmu, case):
    path, report = fmu(case)
    assert validate_fmu(str(path)) == []  # FMPy: schema, names, structure, start values, units
    md = fmpy.read_model_description(str(path))
    variables = {v.name: v for v in md.modelVariables}
    s = system(case)
    assert md.fmiVersion == "3.0" and md.modelExchange is not None and md.coSimulation is None
    assert [v.name for v in md.modelVariables if v.causality == "input"] == list(export.INPUTS)
    outputs = {v.name for v in md.modelVariables if v.causality == "output"}
    assert set(s.states) | {"xdd_s", "thetadd_s", "F_l", "F_tr", "P_1l", "P_3r", "V_4l"} <= outputs
    assert not outputs & set(export.INPUTS)
    for name, x0, scale in zip(s.states, s.equilibrium, s.scale):  # simulate's start, the scales as nominals
        assert float(variables[name].start) == pytest.approx(x0, rel=1e-15, abs=1e-300)
        assert float(variables[name].nominal) == scale
    assert (variables["theta_s"].unit, variables["P_1l"].unit, variables["a_y"].unit) == ("rad", "Pa", "m/s^2")
    for p in report["parameters"]:  # the nominal values and the units of hpmodel.params
        assert variables[p["name"]].causality == "parameter" and float(variables[p["name"]].start) == p["start"]
    units = {u.name: u.baseUnit for u in md.unitDefinitions}
    assert (units["N"].kg, units["N"].m, units["N"].s) == (1, 1, -2)
    assert md.version.startswith(f"hpmodel {hpmodel.__version__}")


def test_the_stamp_is_in_the_model_description(fmu):
    path, report = fmu("IC-I-published")
    with zipfile.ZipFile(path) as archive:
        root = ElementTree.fromstring(archive.read("modelDescription.xml"))
    note = root.find("Annotations/Annotation[@type='org.hpmodel.build']")
    assert note.find("hpmodel").attrib["config"] == "IC-I" and note.find("hpmodel").attrib["model"] == "published"
    generated = {g.attrib["module"]: g.attrib for g in note.findall("generated")}
    for module in ("common", "derived", "published"):  # each generated file's own header
        fields, _ = stamp.parse((ROOT / "generated" / f"{module}.py").read_text())
        assert (
            generated[module]["content-hash"]
            == fields["content-hash"]
            == report["stamp"]["generated"][module]["content-hash"]
        )
        assert generated[module]["source-hash"] == fields["source-hash"]


def test_parameters_that_keep_the_rest_state(fmu):
    """Free parameters the model does not use, or that move its equilibrium, are not exported (the published
    model's static offset follows the static deflection, errata 2.14, 2.24)."""
    _, derived = fmu("IC-I-derived")
    assert {p["name"] for p in derived["parameters"]} == {
        "pipe.length",
        "pipe.diameter",
        "strut.orifice_area",
        "fluid.discharge_coefficient",
        "fluid.density",
        "fluid.viscosity",
        "strut.static_deflection",
    } and not derived["not_exported"]
    _, uc = fmu("UC-published")
    assert "moves the rest state" in uc["not_exported"]["strut.static_deflection"]
    assert uc["not_exported"]["pipe.length"] == "the model does not depend on it"  # UC has no pipes
    _, valve = fmu("IC-I-derived-interconnection")
    assert {"valve.minimum_diameter", "valve.closing_velocity", "valve.closed_velocity"} <= {
        p["name"] for p in valve["parameters"]
    }
    _, rb = fmu("UC-RB-derived")
    assert "vehicle.roll_bar_stiffness" in {p["name"] for p in rb["parameters"]}


def _csv(path: Path, time, **columns) -> excitation.TimeSeries:
    """A CSV input as ``simulate --excitation csv:FILE`` reads it."""
    names = list(columns)
    rows = [",".join(["t", *names])] + [",".join(f"{v:.12g}" for v in row) for row in zip(time, *columns.values())]
    path.write_text("\n".join(rows) + "\n")
    return excitation.TimeSeries.from_csv(path)


def _bump(path: Path, duration: float) -> excitation.TimeSeries:
    grid = np.arange(0.0, duration + SAMPLE / 2, SAMPLE)
    road = excitation.RoadPulse("out").sample(grid)  # eq 4.3, out of phase
    return _csv(path, grid, x_ol=road["x_ol"], x_or=road["x_or"])


def _compare(
    path: Path,
    report: dict,
    s: vehicle.VehicleSystem,
    series: excitation.TimeSeries,
    duration: float,
    start_values=None,
) -> dict:
    """FMPy's run of the FMU against ``hpmodel simulate`` of ``s``: the largest difference of each
    compared response over its peak; asserts the tolerances."""
    reference = simulation.simulate(s, series, duration, output_step=OUTPUT)
    assert reference.success, reference.message
    names = ("theta_s", "xdd_s", "thetadd_s")
    run = fmpy.simulate_fmu(
        str(path),
        stop_time=duration,
        output_interval=OUTPUT,
        relative_tolerance=FMPY_RTOL,
        input=export.input_table(series, [r["name"] for r in report["inputs"]]),
        output=list(names),
        start_values=start_values or {},
        record_events=False,
    )
    assert np.allclose(run["time"], reference.time, rtol=0, atol=1e-12)
    errors = {n: float(np.max(np.abs(run[n] - reference[n])) / np.max(np.abs(reference[n]))) for n in names}
    assert errors["theta_s"] <= ROLL_REL, errors
    assert errors["xdd_s"] <= ACCELERATION_REL and errors["thetadd_s"] <= ACCELERATION_REL, errors
    return {"reference": reference, "fmpy": run, "errors": errors}


def test_fmpy_runs_the_bump_as_hpmodel_does(fmu, tmp_path):
    path, report = fmu("IC-I-derived")
    _compare(path, report, system("IC-I-derived"), _bump(tmp_path / "bump.csv", 1.5), 1.5)


def test_fmpy_runs_a_random_road_as_hpmodel_does(fmu, tmp_path, capsys):
    road = tmp_path / "road.csv"
    assert main(["road", "--class", "C", "--speed", "25", "--duration", "1.5", "--seed", "3", "--out", str(road)]) == 0
    capsys.readouterr()
    path, report = fmu("UC-published")
    series = excitation.TimeSeries.from_csv(road)
    _compare(path, report, system("UC-published"), series, float(series.time[-1]))


@pytest.mark.parametrize("case", ["IC-I-derived-interconnection", "IC-I-compressible-damping"])
def test_fmpy_runs_the_lateral_step_as_hpmodel_does(fmu, tmp_path, case):
    duration = 1.5 if case.endswith("interconnection") else 1.0
    grid = np.arange(0.0, duration + SAMPLE / 2, SAMPLE)
    series = _csv(tmp_path / "step.csv", grid, a_y=excitation.LateralStep().sample(grid)["a_y"])  # eqs 4.1-4.2
    path, report = fmu(case)
    _compare(path, report, system(case), series, duration)


def test_fmu_parameters_act_as_set_does(fmu, tmp_path):
    """The FMU's parameters against ``--set`` (Parameters.replace): the same answer, and a different one from
    the nominal (its change in peak roll far beyond the tolerance)."""
    changed = {"strut.orifice_area": 8e-5, "strut.static_deflection": 0.13}
    path, report = fmu("IC-I-derived")
    series = _bump(tmp_path / "bump.csv", 1.5)
    run = _compare(path, report, system("IC-I-derived", Parameters().replace(changed)), series, 1.5, changed)
    nominal = simulation.simulate(system("IC-I-derived"), series, 1.5, output_step=OUTPUT)
    change = np.max(np.abs(run["reference"]["theta_s"] - nominal["theta_s"])) / np.max(np.abs(nominal["theta_s"]))
    assert change > 20 * ROLL_REL


@pytest.mark.parametrize(
    "valve, compressible, words",
    [
        (valves.DampingValve(), False, ["DAE", "dp_12_l", "--compressible"]),
        (valves.InterconnectionValve(severity=3.0), False, ["eq 2.114", "event indicators", "--valve-law smooth"]),
    ],
)
def test_what_cannot_be_exported_is_refused_before_writing(tmp_path, valve, compressible, words):
    s = vehicle.VehicleSystem(configs.get("IC-I"), Parameters(), "derived", valve, compressible=compressible)
    for fmt, name in (("fmu", "x.fmu"), ("c", "x.c")):
        with pytest.raises(export.ExportError) as err:
            export.export(s, tmp_path / name, fmt)
        assert all(w in str(err.value) for w in words)
    assert not list(tmp_path.iterdir())


def test_cli_export_json_and_text(capsys, tmp_path):
    out = tmp_path / "ic1.fmu"
    code = main(
        [
            "export",
            "--config",
            "IC-I",
            "--valves",
            "interconnection",
            "--no-stops",
            "--format",
            "fmu",
            "--out",
            str(out),
            "--json",
        ]
    )
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["files"] == [str(out)] and out.is_file() and validate_fmu(str(out)) == []
    assert (report["identifier"], report["valve"], report["end_stops"]) == ("ic1", "interconnection", False)
    assert [r["name"] for r in report["inputs"]] == list(export.INPUTS)
    assert report["stamp"]["hpmodel"] == hpmodel.__version__ and report["stamp"]["casadi"] == ca.__version__
    code = main(["export", "--config", "UC", "--compressible", "--format", "c", "--out", str(tmp_path / "uc.c")])
    text = capsys.readouterr().out
    assert code == 0 and "theta_s" in text and "strut.orifice_area" in text and "written" in text
    assert (tmp_path / "uc.c").is_file() and (tmp_path / "uc.h").is_file()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--valves", "damping"], "cannot be exported: the damping valve with incompressible struts is a DAE"),
        (["--out", "x.zip"], "--format fmu writes a .fmu file"),
        (["--format", "c", "--out", "x.fmu"], "--format c writes a .c file"),
        (["--format", "c", "--out", "nowhere/x.c"], "no folder nowhere"),
        (["--model", "published", "--compressible"], "compressible struts exist in the derived model only"),
    ],
)
def test_cli_export_errors(capsys, tmp_path, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    args = ["export", "--config", "IC-I", *argv]
    code = main(args + ([] if "--out" in argv else ["--out", "x.fmu"]))
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


def test_no_compiler_and_a_failing_compiler(capsys, tmp_path, monkeypatch):
    out = tmp_path / "m.fmu"
    out.write_bytes(b"an earlier export")
    monkeypatch.setattr(integration, "JIT_COMPILER", "no-such-cc")
    assert main(["export", "--config", "UC", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "'no-such-cc' is not on the PATH" in err and "--format c" in err and len(err.strip().splitlines()) == 1
    monkeypatch.setattr(integration, "JIT_COMPILER", None)
    monkeypatch.setattr(integration, "JIT_FLAGS", ("-fno-such-option",))
    assert main(["export", "--config", "UC", "--out", str(out)]) == 1
    assert "gcc failed on the exported sources" in capsys.readouterr().err
    assert out.read_bytes() == b"an earlier export" and sorted(p.name for p in tmp_path.iterdir()) == ["m.fmu"]


def test_input_table_holds_midpoints_and_slopes():
    series = excitation.TimeSeries((0.0, 1.0, 3.0), (0.0, 2.0, 0.0), (0.0, 0.0, 0.0), (1.0, 1.0, 3.0))
    table = export.input_table(series, ("x_ol", "xd_ol", "a_y"), substeps=2)
    assert table["time"].tolist() == [0, 0.5, 0.5, 1, 1, 2, 2, 3]
    assert table["x_ol"].tolist() == [0.5, 0.5, 1.5, 1.5, 1.5, 1.5, 0.5, 0.5]  # midpoints of the parts
    assert table["xd_ol"].tolist() == [2, 2, 2, 2, -1, -1, -1, -1]  # slopes of the samples
    assert table["a_y"].tolist() == [1, 1, 1, 1, 1.5, 1.5, 2.5, 2.5]


def _casadi_call(library, name: str, args: list, sizes: list) -> list:
    """Call CasADi's C API ``name(arg, res, iw, w, mem)`` of ``library`` (ctypes) with ``args``."""
    real, integer = ctypes.c_double, ctypes.c_longlong
    n = [integer() for _ in range(4)]
    getattr(library, f"{name}_work")(*[ctypes.byref(k) for k in n])
    arg = (ctypes.POINTER(real) * max(n[0].value, len(args)))()
    buffers = [(real * len(a))(*a) for a in args]
    for i, b in enumerate(buffers):
        arg[i] = ctypes.cast(b, ctypes.POINTER(real))
    outs = [(real * k)() for k in sizes]
    res = (ctypes.POINTER(real) * max(n[1].value, len(sizes)))()
    for i, o in enumerate(outs):
        res[i] = ctypes.cast(o, ctypes.POINTER(real))
    assert getattr(library, name)(arg, res, (integer * max(n[2].value, 1))(), (real * max(n[3].value, 1))(), 0) == 0
    return [np.array(o[:]) for o in outs]


def test_c_export_compiles_and_equals_the_casadi_functions(tmp_path, rng):
    s = system("IC-I-compressible-damping")
    report = export.export(s, tmp_path / "hil.c", "c")
    library = tmp_path / "libhil.so"
    subprocess.run(
        ["gcc", "-shared", "-fPIC", "-O1", "-o", str(library), str(tmp_path / "hil.c")], check=True, capture_output=True
    )
    lib = ctypes.CDLL(str(library))
    names = [p["name"] for p in report["parameters"]]
    reference = dataclasses.replace(s, free=tuple(names)).expressions  # the system's own CasADi expressions
    u = ca.vertcat(reference["excitation"]["road"], reference["excitation"]["a_y"])
    args = [reference["X"], u, reference["P"]]
    rhs = ca.Function("rhs", args, [reference["ode"]])
    outputs = ca.Function("y", args, [ca.vertcat(*[reference["outputs"][r["name"]] for r in report["outputs"]])])
    nx, scale = len(s.states), np.array(s.scale)
    assert np.array_equal(np.ctypeslib.as_array((ctypes.c_double * nx).in_dll(lib, "hil_x0")), s.equilibrium)
    header = (tmp_path / "hil.h").read_text()
    assert f'#define hil_STATES "{",".join(s.states)}"' in header and "generated/derived.py: source-hash" in header
    for _ in range(3):
        X = s.equilibrium + 0.2 * scale * rng.standard_normal(nx)
        U = np.array([0.02, -0.01, 0.3, -0.2, 2.0]) * rng.standard_normal(5)
        P = np.array([p["start"] for p in report["parameters"]]) * (1 + 0.1 * rng.standard_normal(len(names)))
        xdot, jac = (
            _casadi_call(lib, "hil_rhs", [X, U, P], [nx])[0],
            _casadi_call(lib, "hil_jacobian", [X, U, P], [nx * nx])[0],
        )
        y = _casadi_call(lib, "hil_outputs", [X, U, P], [len(report["outputs"])])[0]
        expected = np.array(rhs(X, U, P).full()).ravel()
        assert np.allclose(xdot, expected, rtol=1e-12, atol=1e-12 * np.max(np.abs(expected)))
        assert np.allclose(y, np.array(outputs(X, U, P).full()).ravel(), rtol=1e-12, atol=1e-9)
        # the Jacobian against central differences of the CasADi right-hand side (column-major, df/dX)
        h = 1e-6 * scale
        fd = np.column_stack(
            [
                (
                    np.array(rhs(X + h[j] * np.eye(nx)[j], U, P).full()).ravel()
                    - np.array(rhs(X - h[j] * np.eye(nx)[j], U, P).full()).ravel()
                )
                / (2 * h[j])
                for j in range(nx)
            ]
        )
        assert np.allclose(jac.reshape(nx, nx, order="F"), fd, rtol=1e-4, atol=1e-6 * np.max(np.abs(fd)))
