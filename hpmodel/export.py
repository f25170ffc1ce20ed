"""Models for other tools: a vehicle system as an FMI 3.0 Model Exchange FMU, or as plain C.

The state equation ``X' = f(X, u, P)`` of a :class:`hpmodel.vehicle.VehicleSystem` (its
``expressions``: the generated CasADi builders composed, section 2.3 with 2.4-2.6 and 3.3) leaves
hpmodel with the excitation as inputs ``u`` (:data:`INPUTS`: the road under each tyre, its rate where
the tyre damping needs it, and the lateral acceleration, named as in ``simulate``'s CSV), the states
and the responses of ``simulate``'s CSV as outputs, and the free parameters ``P`` (:data:`hpmodel.suspension.FREE`)
as tunable parameters with their units and nominal values:

* :func:`export_fmu`: CasADi's own FMU export (``DaeBuilder.export_fmu``, ``compile_fmu`` with the
  machine's C compiler and the FMI 3.0 headers shipped in ``hpmodel/fmi3`` (Modelica Association, 2-Clause
  BSD, as in CasADi's ``external_packages/FMI-Standard-3.0``), ``pack_fmu``): C code of the equations
  with their forward and adjoint directional derivatives, the FMI wrapper, the binary for this platform
  and the serialised CasADi oracle. The importer integrates; the states start at the system's
  :attr:`~hpmodel.vehicle.VehicleSystem.equilibrium` (``simulate``'s start), their nominal values are
  the system's state scales (an importer's absolute tolerances follow them). The model description
  carries the build stamp (:func:`build_stamp`) in its ``version`` and an annotation, and a
  ``UnitDefinitions`` entry (SI base units) for every unit used.
* :func:`export_c`: the right-hand side, its Jacobian ``df/dX`` (dense) and the outputs as one C file
  with its header (CasADi's code generator), with the start state, the nominal parameters and the
  names, for hardware-in-the-loop use.

Which parameters are exported: those of ``system.free`` or, if it has none, every name of
:data:`~hpmodel.suspension.FREE` the system can take, less those the model does not depend on and those
that move the rest state the model starts from (the published model's static offset follows the
static deflection, errata 2.14, 2.24): an FMU given another value of such a parameter would start away
from its equilibrium, so that value is exported again with ``--set`` instead. The rest state is probed
at :data:`REST_PROBES` times each nominal value.

What cannot be exported is refused before anything is written (:class:`ExportError`): a DAE (the
damping valve with incompressible struts: its drops are algebraic, an FMU from CasADi holds an ODE;
``--compressible`` makes the valve explicit) and a law whose value jumps (the exact cosine law of the
interconnection valve with a severity other than 2, eq 2.114: an importer locates such a switch only
through event indicators, which this export does not declare; the smooth law has none). Exact laws
with kinks (eq 2.113's linear opening, eq 3.6) stay continuous and are integrated without events, as
hpmodel's own CVODES does. Every file is written atomically (:func:`hpmodel.files.atomic_write`).

Any system with :class:`~hpmodel.vehicle.VehicleSystem`'s interface exports the same way: its
``expressions`` (``X``, ``P``, ``ode``, ``outputs``, ``excitation``), ``states``, ``scale``,
``equilibrium``, ``algebraic``, ``free`` and ``free_values`` (with the checks ``dataclasses.replace(system,
free=...)`` runs), ``config``, ``model``, ``valve``, ``compressible`` and ``assumptions``. CasADi writes,
compiles and packs an FMU in the working directory: :func:`export_fmu` moves into a private temporary
folder for it, so two threads must not export at once.
"""

from __future__ import annotations

import contextlib
import dataclasses
import re
import shutil
import tempfile
import xml.etree.ElementTree as ElementTree
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import casadi as ca
import numpy as np

import hpmodel
from hpmodel import console, files, stamp, suspension, valves
from hpmodel import model as hm
from hpmodel import params as hp
from hpmodel import vehicle as hv
from hpmodel.excitation import TimeSeries
from hpmodel.simulation import integration

__all__ = [
    "base_unit",
    "BASE_UNITS",
    "build_stamp",
    "CompileError",
    "export",
    "export_c",
    "export_fmu",
    "ExportError",
    "FORMATS",
    "HEADERS",
    "identifier",
    "input_table",
    "INPUTS",
    "Interface",
    "interface",
    "SETTINGS",
    "title",
    "unit",
    "UNITS",
]

#: export formats and the suffix of the file each writes
FORMATS = {"fmu": ".fmu", "c": ".c"}
#: the excitation as inputs, in the order of ``expressions["excitation"]`` (road, then ``a_y``): unit, description
INPUTS = {
    "x_ol": ("m", "road displacement under the left tyre"),
    "x_or": ("m", "road displacement under the right tyre"),
    "xd_ol": ("m/s", "rate of the road displacement under the left tyre"),
    "xd_or": ("m/s", "rate of the road displacement under the right tyre"),
    "a_y": ("m/s^2", "lateral acceleration acting on the vehicle"),
}
#: units of states and outputs by name (``simulate``'s CSV names); a name none matches is listed as without unit
UNITS = (
    (r"theta_[su]", "rad"),
    (r"thetad_[su]", "rad/s"),
    (r"thetadd_[su](_We)?", "rad/s^2"),
    (r"x_[sulr]|y_[lr]", "m"),
    (r"(xd|yd)_[sulr]|v_[lr]", "m/s"),
    (r"xdd_[su](_Wk)?", "m/s^2"),
    (r"P_\w+", "Pa"),
    (r"(F|tyre_load)_\w+", "N"),
    (r"V_\w+", "m^3"),
    (r"energy", "J"),
)
#: units and meaning of the valve settings among :data:`hpmodel.suspension.FREE`
SETTINGS = {
    "valve.area_ratio": ("1", "damping valve: full over orifice flow area G (eq 3.6)"),
    "valve.transition_velocity": ("m/s", "damping valve: strut velocity at which it starts to open"),
    "valve.full_open_velocity": ("m/s", "damping valve: strut velocity at which it is fully open"),
    "valve.minimum_diameter": ("m", "interconnection valve: smallest opening d (eqs 2.113-2.114)"),
    "valve.closing_velocity": ("m/s", "interconnection valve: strut velocity at which it starts to close"),
    "valve.closed_velocity": ("m/s", "interconnection valve: strut velocity at which it reaches d"),
}
#: SI base units (FMI 3.0 ``BaseUnit`` exponents) of the unit words used
BASE_UNITS = {
    "1": {},
    "kg": {"kg": 1},
    "m": {"m": 1},
    "s": {"s": 1},
    "rad": {"rad": 1},
    "N": {"kg": 1, "m": 1, "s": -2},
    "Pa": {"kg": 1, "m": -1, "s": -2},
    "J": {"kg": 1, "m": 2, "s": -2},
}
#: factors of a parameter's nominal value at which the rest state is probed, and the largest rate of a
#: state there (per unit of its scale, 1/s) that still counts as rest
REST_PROBES, REST_TOLERANCE = (0.8, 1.25), 1e-6
#: the default experiment written into an FMU: ``simulate``'s relative tolerance and duration
DEFAULT_TOLERANCE, DEFAULT_STOP_TIME = 1e-7, 5.0
#: the FMI 3.0 headers the FMU wrapper is compiled against
HEADERS = Path(__file__).resolve().parent / "fmi3"


class ExportError(ValueError):
    """A model that cannot be exported (a DAE, a law that needs events), no C compiler, or a bad output name."""


class CompileError(RuntimeError):
    """The C compiler failed on the exported sources (its text in the message)."""


def unit(name: str) -> str | None:
    """The unit of a state or output ``name`` (:data:`UNITS`), or None."""
    return next((u for pattern, u in UNITS if re.fullmatch(pattern, name)), None)


def base_unit(text: str) -> dict[str, int]:
    """SI base-unit exponents of a unit such as ``"N s/m"`` or ``"kg/m^3"``: words of :data:`BASE_UNITS`
    with optional integer powers ``^n``, multiplied by spaces, at most one ``/``."""
    exponents: dict[str, int] = {}
    for sign, part in zip((1, -1), text.split("/", 1)):
        for word in part.split():
            base, _, power = word.partition("^")
            if base not in BASE_UNITS:
                raise ExportError(f"unit {text!r}: unknown word {base!r}; known: {', '.join(BASE_UNITS)}")
            for k, n in BASE_UNITS[base].items():
                exponents[k] = exponents.get(k, 0) + sign * n * int(power or 1)
    return {k: n for k, n in exponents.items() if n}


def _parameter_fields() -> dict[str, dict]:
    """Unit, range and source of every parameter of :class:`hpmodel.params.Parameters`."""
    return {
        f"{group.name}.{f.name}": f.metadata
        for group in dataclasses.fields(hp.Parameters)
        for f in dataclasses.fields(group.default_factory)
    }


def build_stamp(system: hv.VehicleSystem) -> dict:
    """What built an exported model: the hpmodel and casadi versions and the stamp (source hash,
    versions, content hash: :mod:`hpmodel.stamp`) of each generated module the system's equations
    come from (the shared laws, the derived model whose flows and pressures every system reports, and
    the system's own model)."""
    modules = {}
    for name in dict.fromkeys((hm.COMMON, "derived", system.model)):
        fields, _ = stamp.parse(Path(hm.module(name).__file__).read_text())
        modules[name] = dict(fields)
    return {"hpmodel": hpmodel.__version__, "casadi": ca.__version__, "generated": modules}


def _refusal(system: hv.VehicleSystem) -> str | None:
    """Why ``system`` cannot be exported (module docstring), or None."""
    if system.algebraic:
        why = f"it has algebraic states ({', '.join(system.algebraic)}) and an FMU or C export holds an ODE"
        if isinstance(system.valve, valves.DampingValve):
            return (
                f"the damping valve with incompressible struts is a DAE: {why} (the valve drops, solved with "
                "the state by IDAS); export the ODE form, --compressible (hpmodel.vehicle.VehicleSystem("
                "compressible=True)), where the valve is explicit in the chamber pressures"
            )
        return why
    valve = system.valve
    if (
        isinstance(valve, valves.InterconnectionValve)
        and valve.law == "exact"
        and valve.opening_law == "cosine"
        and valve.severity != 2.0
    ):
        return (
            f"the exact cosine law of the interconnection valve with severity {valve.severity:g} (eq 2.114) jumps "
            "to d where the control drop reaches P_ch: a switch an importer can locate only through event "
            "indicators, which this export does not declare; use the smooth law (--valve-law smooth, "
            "InterconnectionValve(law='smooth')) or severity 2"
        )
    return None


@dataclass(frozen=True)
class Interface:
    """What an exported model holds: ``system`` with the exported parameters as its ``free`` ones, the
    inputs (names of :data:`INPUTS` the model depends on), the outputs (the responses that are not
    states) and, by name, why each other candidate parameter is not exported."""

    system: hv.VehicleSystem
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    not_exported: dict

    @cached_property
    def function(self) -> ca.Function:
        """``(X, u, P) -> (ode, y)``: the state rates and the outputs (SX)."""
        e = self.system.expressions
        u = _inputs(e)
        chosen = [u[list(INPUTS).index(n)] for n in self.inputs]
        rows = e["outputs"]
        y = ca.vertcat(*[rows[n] for n in self.outputs])
        return ca.Function(
            "vehicle", [e["X"], ca.vertcat(*chosen), e["P"]], [e["ode"], y], ["X", "u", "P"], ["ode", "y"]
        )

    def describe(self) -> dict:
        """Inputs, states (with start and nominal), outputs and parameters (with unit, start, range and
        meaning), as the JSON of ``hpmodel export`` lists them."""
        s = self.system
        fields = _parameter_fields()
        parameters = []
        for name, value in zip(s.free, s.free_values):
            meta = fields.get(name)
            u, meaning = (meta["unit"], meta["source"]) if meta else SETTINGS[name]
            low, high = (
                (meta["low"], meta["high"])
                if meta
                else valves.SETTING_RANGES.get(name.removeprefix("valve."), (None, None))
            )
            parameters.append(
                {
                    "name": name,
                    "unit": u,
                    "start": value,
                    "min": low,
                    "max": high if high is None or np.isfinite(high) else None,
                    "description": meaning,
                }
            )
        return {
            "inputs": [{"name": n, "unit": INPUTS[n][0], "description": INPUTS[n][1]} for n in self.inputs],
            "states": [
                {"name": n, "unit": unit(n), "start": float(x), "nominal": float(k)}
                for n, x, k in zip(s.states, s.equilibrium, s.scale)
            ],
            "outputs": [{"name": n, "unit": unit(n)} for n in self.outputs],
            "parameters": parameters,
            "not_exported": dict(self.not_exported),
        }


def _inputs(expressions: dict) -> list:
    """The excitation symbols in the order of :data:`INPUTS`."""
    road = expressions["excitation"]["road"]
    return [road[i] for i in range(road.numel())] + [expressions["excitation"]["a_y"]]


def interface(system: hv.VehicleSystem) -> Interface:
    """The :class:`Interface` of ``system``: its free parameters, or every one it can take that the model
    depends on and that keeps its rest state (module docstring); refuses a system that cannot be
    exported (:class:`ExportError`, saying why and what to export instead)."""
    why = _refusal(system)
    if why:
        raise ExportError(f"{system.config.name} ({system.model}) cannot be exported: {why}")
    candidates = system.free or tuple(n for n in suspension.FREE if _takes(system, n))
    free = dataclasses.replace(system, free=candidates)
    e = free.expressions
    X0, scale, nominal = free.equilibrium, np.array(free.scale), np.array(free.free_values)
    signals = _inputs(e)
    everything = ca.vertcat(e["ode"], *e["outputs"].values())
    rates = ca.Function("rest", [e["X"], ca.vertcat(*signals), e["P"]], [e["ode"]])
    not_exported = {}
    for i, name in enumerate(candidates):
        if not ca.depends_on(everything, e["P"][i]):
            not_exported[name] = "the model does not depend on it"
            continue
        for factor in REST_PROBES:
            P = nominal.copy()
            P[i] = P[i] * factor if P[i] else factor - 1
            rest = np.max(np.abs(np.array(rates(X0, np.zeros(len(signals)), P).full()).ravel() / scale))
            if not rest <= REST_TOLERANCE:
                not_exported[name] = (
                    "it moves the rest state the model starts from (the rates there reach "
                    f"{rest:.3g} state scales per second at {factor:g} times its nominal "
                    f"{nominal[i]:.6g}): export that value with --set instead"
                )
                break
    kept = tuple(n for n in candidates if n not in not_exported)
    inputs = tuple(n for n, sym in zip(INPUTS, signals) if ca.depends_on(everything, sym))
    outputs = tuple(n for n in e["outputs"] if n not in free.states)
    return Interface(dataclasses.replace(system, free=kept), inputs, outputs, not_exported)


def _takes(system: hv.VehicleSystem, name: str) -> bool:
    """Whether ``system`` can leave ``name`` free (:class:`~hpmodel.vehicle.VehicleSystem`'s own checks)."""
    try:
        dataclasses.replace(system, free=(name,))
    except hv.VehicleError:
        return False
    return True


def identifier(path: str | Path) -> str:
    """The C identifier an export at ``path`` is named by (its file stem, other characters as ``_``): the
    FMU's ``modelIdentifier`` and binary, the C functions' prefix."""
    name = re.sub(r"\W", "_", Path(path).stem, flags=re.ASCII)
    return name if re.match(r"[A-Za-z_]", name) else f"m_{name}"


def _target(path: str | Path, fmt: str) -> Path:
    if fmt not in FORMATS:
        raise ExportError(f"unknown format {fmt!r}; valid: {', '.join(FORMATS)}")
    path = Path(path)
    if path.suffix != FORMATS[fmt]:
        raise ExportError(f"--out {path}: --format {fmt} writes a {FORMATS[fmt]} file")
    if not path.parent.is_dir():
        raise ExportError(f"--out {path}: no folder {path.parent}")
    return path


def _compiler() -> str:
    """The C compiler of the machine (that of :data:`hpmodel.integration.JIT_COMPILER`, default gcc)."""
    name = integration.JIT_COMPILER or "gcc"
    if shutil.which(name) is None:
        raise ExportError(
            f"an FMU is compiled for this platform with a C compiler, and {name!r} is not on the PATH: "
            "install one (Debian: apt-get install gcc), or export the C sources with --format c"
        )
    return name


def title(system: hv.VehicleSystem) -> str:
    """What an exported model is, in one line (the FMU's description, the C header's first line)."""
    return (
        f"hpmodel {hpmodel.__version__}: roll-plane vehicle (Sundaresan 2018), {system.config.name}, "
        f"{system.model} model, {_valve_words(system)}, "
        f"{'compressible' if system.compressible else 'incompressible'} struts"
    )


def _valve_words(system: hv.VehicleSystem) -> str:
    kind = valves.name(system.valve)
    return "no valve" if kind == "none" else f"{kind} valve"


def _report(iface: Interface, fmt: str, written: list[Path], name: str) -> dict:
    s = iface.system
    return {
        "format": fmt,
        "files": [str(f) for f in written],
        "identifier": name,
        "config": s.config.name,
        "model": s.model,
        "valve": valves.name(s.valve),
        "compressible": s.compressible,
        **dataclasses.asdict(s.assumptions),
        **iface.describe(),
        "stamp": build_stamp(s),
    }


def export_fmu(system: hv.VehicleSystem, path: str | Path) -> dict:
    """Write ``system`` as an FMI 3.0 Model Exchange FMU at ``path`` (``.fmu``), compiled for this platform.

    Returns what was written (:func:`export`). Raises :class:`ExportError` before any work if the system
    cannot be exported or no C compiler is found, :class:`CompileError` if the compiler fails; nothing is
    written under ``path`` then.
    """
    path = _target(path, "fmu")
    compiler = _compiler()
    iface = interface(system)
    name = identifier(path)
    dae = _builder(iface, name)
    options = {
        "include_dirs": [str(HEADERS)],
        "compiler_options": {"compiler": compiler, "linker": compiler, "flags": list(integration.JIT_FLAGS)},
    }
    with tempfile.TemporaryDirectory(prefix="hpmodel_fmu_") as folder:
        with contextlib.chdir(folder):  # CasADi writes, compiles and packs in the working directory
            sources = dae.export_fmu({"no_warning": True})
            _describe(Path("modelDescription.xml"), iface)
            failure = None
            with console.captured() as text:
                try:
                    sources = dae.compile_fmu(sources, options)
                except RuntimeError as err:
                    failure = str(err).strip().splitlines()[-1]
            if failure is not None:  # the compiler's own text (not CasADi's clean-up warnings), on one line
                said = [line for line in text.text.splitlines() if line.strip() and not line.startswith("CasADi - ")]
                raise CompileError(
                    f"{compiler} failed on the exported sources of {name}: "
                    + " ".join(" ".join(said or [failure]).split())
                )
            packed = Path(folder, dae.pack_fmu(sources, {"path": f"{name}.fmu"}))
        files.atomic_write(path, lambda fh: fh.write(packed.read_bytes()), binary=True)
    return _report(iface, "fmu", [path], name)


def _builder(iface: Interface, name: str) -> ca.DaeBuilder:
    """The DaeBuilder of ``iface``: states (outputs too), inputs, tunable parameters and outputs, their
    units, starts and nominals, each state's rate and each output bound to :attr:`Interface.function`."""
    described = iface.describe()
    dae = ca.DaeBuilder(name)
    with_unit = lambda row, **more: {**more, **({"unit": row["unit"]} if row["unit"] else {})}  # noqa: E731
    X = [
        dae.add(r["name"], "output", with_unit(r, start=r["start"], initial="exact", nominal=r["nominal"]))
        for r in described["states"]
    ]
    u = [
        dae.add(r["name"], "input", with_unit(r, start=0.0, description=r["description"])) for r in described["inputs"]
    ]
    P = [
        dae.add(
            r["name"],
            "parameter",
            "tunable",
            with_unit(
                r,
                start=r["start"],
                description=r["description"],
                **{k: float(r[k]) for k in ("min", "max") if r[k] is not None},
            ),
        )
        for r in described["parameters"]
    ]
    ode, y = iface.function(ca.vertcat(*X), ca.vertcat(*u), ca.vertcat(*P))
    for i, x in enumerate(X):
        dae.eq(dae.der(x), ode[i])
    for i, r in enumerate(described["outputs"]):
        dae.eq(dae.add(r["name"], "output", with_unit(r)), y[i])
    dae.set_start_time(0.0)
    dae.set_stop_time(DEFAULT_STOP_TIME)
    dae.set_tolerance(DEFAULT_TOLERANCE)
    return dae


def _describe(path: Path, iface: Interface) -> None:
    """Complete CasADi's ``modelDescription.xml`` at ``path``: the model's description and version (the
    build stamp), the flat naming convention (CasADi names its binding equations ``__assign__der(x)__``,
    not a structured name), the start values to full precision (CasADi writes 6 digits), no initial
    unknown that the importer sets (CasADi lists every output, the states with their exact start among
    them; FMI 3.0 section 2.4.8 lists those of initial approx or calculated only), a ``UnitDefinitions``
    entry per unit used and the stamp as an annotation."""
    tree = ElementTree.parse(path)
    root = tree.getroot()
    s, built = iface.system, build_stamp(iface.system)
    root.set("description", title(s))
    root.set("version", f"hpmodel {built['hpmodel']}, generated {built['generated'][s.model]['content-hash'][:12]}")
    root.set("generationTool", f"hpmodel {built['hpmodel']} with CasADi {built['casadi']}")
    root.set("variableNamingConvention", "flat")
    described = iface.describe()
    starts = {r["name"]: r["start"] for r in described["states"] + described["parameters"]}
    for v in root.find("ModelVariables"):
        if v.get("name") in starts:
            v.set("start", repr(float(starts[v.get("name")])))
    exact = {v.get("valueReference") for v in root.find("ModelVariables") if v.get("initial") == "exact"}
    structure = root.find("ModelStructure")
    for known in [u for u in structure.findall("InitialUnknown") if u.get("valueReference") in exact]:
        structure.remove(known)
    units = ElementTree.Element("UnitDefinitions")
    for name in sorted({v.get("unit") for v in root.iter() if v.get("unit")}):
        ElementTree.SubElement(
            ElementTree.SubElement(units, "Unit", name=name),
            "BaseUnit",
            {k: str(n) for k, n in base_unit(name).items()},
        )
    root.insert(list(root).index(root.find("ModelExchange")) + 1, units)
    annotations = ElementTree.SubElement(root, "Annotations")
    note = ElementTree.SubElement(annotations, "Annotation", type="org.hpmodel.build")
    ElementTree.SubElement(
        note,
        "hpmodel",
        {
            "version": built["hpmodel"],
            "casadi": built["casadi"],
            "config": s.config.name,
            "model": s.model,
            "valve": valves.name(s.valve),
            "compressible": str(s.compressible).lower(),
            **{k: str(v).lower() for k, v in dataclasses.asdict(s.assumptions).items()},
        },
    )
    for module, fields in built["generated"].items():
        ElementTree.SubElement(note, "generated", {"module": module, **fields})
    ElementTree.indent(tree)
    tree.write(path, encoding="UTF-8", xml_declaration=True)


def export_c(system: hv.VehicleSystem, path: str | Path) -> dict:
    """Write the state equation of ``system`` as C at ``path`` (``.c``) with its header beside it (``.h``).

    Three functions of CasADi's C API (``NAME_rhs``, ``NAME_jacobian``, ``NAME_outputs``, ``NAME`` the
    file stem, :func:`identifier`), each of ``(x, u, p)``: the state rates, their dense Jacobian
    ``df/dx`` (column-major) and the outputs; ``NAME_x0`` and ``NAME_p0`` hold the start state and the
    nominal parameters, ``NAME_STATES`` ... the names in order (a comma-separated string each), and the
    header's first comment the build stamp. Needs no compiler. Returns what was written (:func:`export`).
    """
    path = _target(path, "c")
    iface = interface(system)
    name = identifier(path)
    f = iface.function
    X, u, P = (ca.SX.sym(k, f.sparsity_in(i)) for i, k in enumerate(("x", "u", "p")))
    ode, y = f(X, u, P)
    gen = ca.CodeGenerator(f"{name}.c", {"with_header": True})
    for suffix, value, label in (
        ("rhs", ode, "xdot"),
        ("jacobian", ca.densify(ca.jacobian(ode, X)), "dxdot_dx"),
        ("outputs", y, "y"),
    ):
        gen.add(ca.Function(f"{name}_{suffix}", [X, u, P], [value], ["x", "u", "p"], [label]))
    with tempfile.TemporaryDirectory(prefix="hpmodel_c_") as folder:
        gen.generate(folder + "/")
        source, header = (Path(folder, f"{name}{ext}").read_text() for ext in (".c", ".h"))
    described = iface.describe()
    data, declarations = _c_data(iface, name, described)
    built = build_stamp(iface.system)
    stamps = "".join(
        f"\n * generated/{m}.py: " + ", ".join(f"{k} {v}" for k, v in fields.items())
        for m, fields in built["generated"].items()
    )
    header = (
        f"/* {title(iface.system)}\n * built with hpmodel {built['hpmodel']}, casadi {built['casadi']}{stamps} */\n"
        + _before_end(header, declarations)
    )
    written = [path.with_suffix(".h"), path]
    for target, text in zip(written, (header, _before_end(source, data))):
        files.atomic_write(target, lambda fh, text=text: fh.write(text))
    return _report(iface, "c", written, name)


def _c_data(iface: Interface, name: str, described: dict) -> tuple[str, str]:
    """Definitions (for the ``.c``) and declarations (for the ``.h``) of the sizes, names, start state and
    nominal parameters."""
    groups = {
        (symbol, word.upper()): described[word]
        for symbol, word in (("X", "states"), ("U", "inputs"), ("Y", "outputs"), ("P", "parameters"))
    }
    lines = [
        f"/* {k.lower()} {s}: " + ", ".join(f"{r['name']} [{r['unit'] or '-'}]" for r in rows) + " */"
        for (s, k), rows in groups.items()
    ]
    lines += [f"#define {name}_N{s} {len(rows)}" for (s, _), rows in groups.items()]
    lines += [f'#define {name}_{k} "{",".join(r["name"] for r in rows)}"' for (_, k), rows in groups.items()]
    values = {"x0": [r["start"] for r in described["states"]], "p0": [r["start"] for r in described["parameters"]]}
    declarations = "\n".join(
        lines + [f"extern const casadi_real {name}_{k}[{len(v)}];" for k, v in values.items() if v]
    )
    data = "\n".join(
        f"const casadi_real {name}_{k}[{len(v)}] = {{{', '.join(repr(float(x)) for x in v)}}};"
        for k, v in values.items()
        if v
    )
    return data + "\n", declarations + "\n"


def _before_end(text: str, block: str) -> str:
    """``text`` (a CasADi-generated C file) with ``block`` inserted before its closing ``extern "C"`` guard."""
    head, guard, tail = text.rpartition("#ifdef __cplusplus")
    return f"{head}{block}\n{guard}{tail}"


def input_table(series: TimeSeries, inputs: Sequence[str] = tuple(INPUTS), substeps: int = 4) -> np.ndarray:
    """The inputs ``inputs`` (names of :data:`INPUTS`) of a time series (a CSV of ``simulate --excitation
    csv:FILE``, linearly interpolated) as a table for an importer that holds each input between its
    solver's stops, as FMPy does (``fmpy.simulate_fmu(..., input=table)``): each sample interval is split
    into ``substeps`` parts, each held at the midpoint value of the linear interpolation (road rates: the
    interval's slope, as :class:`~hpmodel.excitation.TimeSeries` has them), each step marked by its time
    repeated (FMPy stops there). Held this way the inputs differ from the interpolation by at most its
    slope times half a part, with zero mean over each part. Returns a structured array with ``time``
    first."""
    if series.interpolation != "linear":
        raise ExportError(f"{series.source}: input_table holds a linear interpolation, not {series.interpolation!r}")
    if not (isinstance(substeps, int) and 1 <= substeps <= 1000):
        raise ExportError(f"substeps = {substeps!r} is out of range: a whole number in [1, 1000]")
    unknown = [n for n in inputs if n not in INPUTS]
    if unknown:
        raise ExportError(f"unknown inputs {', '.join(unknown)}; valid: {', '.join(INPUTS)}")
    t = np.asarray(series.time, float)
    fine = np.concatenate([np.linspace(a, b, substeps + 1)[:-1] for a, b in zip(t[:-1], t[1:])] + [t[-1:]])
    columns = {n: np.interp(fine, t, np.asarray(getattr(series, n), float)) for n in ("x_ol", "x_or", "a_y")}
    held = {n: (v[1:] + v[:-1]) / 2 for n, v in columns.items()}
    held.update(
        {f"xd_{n[2:]}": np.repeat(np.diff(getattr(series, n)) / np.diff(t), substeps) for n in ("x_ol", "x_or")}
    )
    table = np.zeros(2 * len(fine) - 2, dtype=[("time", float)] + [(n, float) for n in inputs])
    table["time"] = np.repeat(fine, 2)[1:-1]
    for n in inputs:
        table[n] = np.repeat(held[n], 2)
    return table


def export(system: hv.VehicleSystem, path: str | Path, fmt: str = "fmu") -> dict:
    """Export ``system`` at ``path`` in format ``fmt`` (:data:`FORMATS`: :func:`export_fmu`, :func:`export_c`).

    Returns
    -------
    dict
        ``format``, the ``files`` written, the ``identifier``, what was exported (configuration, model,
        valve, compressibility, assumptions), its ``inputs``, ``states`` (start, nominal), ``outputs``
        and ``parameters`` (unit, start, range, meaning), the candidate parameters ``not_exported`` with
        the reason, and the build ``stamp`` (:func:`build_stamp`).
    """
    _target(path, fmt)
    return (export_fmu if fmt == "fmu" else export_c)(system, path)
