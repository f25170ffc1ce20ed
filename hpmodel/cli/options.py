"""The CLI's shared parts: its errors, the parser that records what was given and reads numbers strictly,
the parsers of values several commands take (parameters, valves, assumptions, bounds), the parent parsers, and
the one declarative check of which options each command and mode uses (:class:`Uses`, :func:`check_options`).

Each command group (a module of :mod:`hpmodel.cli`) states its own table ``USES`` and its outputs
``OUTPUTS`` beside its parsers; :mod:`hpmodel.cli` gathers them into :data:`USES` and :data:`OUTPUTS`.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
from collections.abc import Iterable
from pathlib import Path

from hpmodel import circuit as hc
from hpmodel import files, gas, inputs, valves, vehicle
from hpmodel import params as hp
from hpmodel.model import MODELS

__all__ = [
    "assumption_parser",
    "check_options",
    "chosen_assumptions",
    "chosen_valve",
    "chosen_vehicle",
    "CIRCUIT_HELP",
    "common_parser",
    "Failed",
    "gas_parser",
    "GAS_USES",
    "INPUTS",
    "models",
    "NO_PARAMETERS",
    "OUTPUTS",
    "parameters",
    "parsed_bounds",
    "Parser",
    "PLOT_FORMATS",
    "ROAD_OPTIONS",
    "TABLE_FORMATS",
    "UsageError",
    "USES",
    "uses",
    "vehicle_parser",
    "Uses",
    "valve_parser",
    "VALVE_USES",
]


class UsageError(ValueError):
    """Bad command-line input."""


class Failed(Exception):
    """A computation that failed: ``result`` says why and is printed; the exit code is 1."""

    def __init__(self, result, message: str):
        super().__init__(message)
        self.result = result


class _Given:
    """Records each option given on the command line (``namespace._given``, by destination), so that the
    table of :data:`USES` is checked against what the user gave, not against argparse's defaults."""

    def _record(self, parser, namespace, option_string) -> None:
        if getattr(namespace, "_given", None) is None:
            namespace._given = set()
        if self.dest in namespace._given and self.once:
            parser.error(f"{option_string} given twice; give it once")
        namespace._given.add(self.dest)


class _Once(_Given, argparse.Action):
    """Store a value, refusing an option given twice (a second value would silently win)."""

    once = True

    def __call__(self, parser, namespace, values, option_string=None):
        self._record(parser, namespace, option_string)
        setattr(namespace, self.dest, values)


class _Flag(_Given, argparse._StoreTrueAction):
    """A flag (``store_true``), recorded as given."""

    once = False

    def __call__(self, parser, namespace, values, option_string=None):
        self._record(parser, namespace, option_string)
        super().__call__(parser, namespace, values, option_string)


class _Append(_Given, argparse._AppendAction):
    """A repeatable option (``append``), recorded as given."""

    once = False

    def __call__(self, parser, namespace, values, option_string=None):
        self._record(parser, namespace, option_string)
        super().__call__(parser, namespace, values, option_string)


def _strict(parse):
    """The argparse type of an option read by ``parse`` (:func:`hpmodel.inputs.parse_number` or
    :func:`~hpmodel.inputs.parse_integer`: ``1_5`` is not 15), its refusal argparse's own."""

    def read(text: str):
        try:
            return parse(text, "value")
        except inputs.InputError as err:
            raise argparse.ArgumentTypeError(str(err).removeprefix("value: ")) from None

    return read


class Parser(argparse.ArgumentParser):
    """An argument parser whose options record that they were given (single-valued ones refuse to be
    given twice) and whose numbers are read strictly."""

    ACTIONS = {None: _Once, "store_true": _Flag, "append": _Append}
    TYPES = {float: _strict(inputs.parse_number), int: _strict(inputs.parse_integer)}

    def add_argument(self, *args: str, **kwargs: object) -> argparse.Action:
        """Add an option whose action records that it was given (:data:`ACTIONS`) and whose float or int type
        is read strictly (:data:`TYPES`)."""
        kwargs["action"] = self.ACTIONS.get(kwargs.get("action"), kwargs.get("action"))
        if "type" in kwargs:
            kwargs["type"] = self.TYPES.get(kwargs["type"], kwargs["type"])
        return super().add_argument(*args, **kwargs)


#: the help of ``--config`` (alias ``--circuit``): a preset, or a circuit of the user's
CIRCUIT_HELP = f"a preset ({', '.join(hc.presets())}) or a circuit file (.toml; hpmodel circuit derive it first)"


def common_parser() -> Parser:
    """The options every command takes."""
    common = Parser(add_help=False)
    common.add_argument("--json", action="store_true", help="print JSON")
    common.add_argument("--verbose", action="store_true", help="show the solvers' own text (SUNDIALS, Ipopt)")
    common.add_argument("--quiet", action="store_true", help="no progress display")
    common.add_argument(
        "--params",
        help=f"TOML file overriding the thesis parameters, or a shipped set ({', '.join(hp.SETS)})",
    )
    common.add_argument("--set", action="append", metavar="GROUP.FIELD=VALUE", help="override one parameter")
    return common


def valve_parser() -> Parser:
    """The valve options (:func:`chosen_valve`)."""
    parser = Parser(add_help=False)
    parser.add_argument(
        "--valve",
        "--valves",
        choices=("none", "damping", "interconnection"),
        default="none",
        help="damping: shim-stack valve in the main piston (eq 3.6); interconnection: "
        "normally-open valve in the pipes (eqs 2.113-2.114, 3.8-3.11)",
    )
    parser.add_argument("--area-ratio", type=float, default=2.5, help="damping valve area ratio G (Fig 3.8: 2-3)")
    parser.add_argument("--valve-law", choices=valves.LAWS, default="exact", help="exact or smooth valve law")
    parser.add_argument(
        "--opening-law",
        choices=valves.OPENING_LAWS,
        default="cosine",
        help="interconnection valve: cosine (eq 2.114) or linear (eq 2.113)",
    )
    parser.add_argument("--minimum-diameter", type=float, help="interconnection valve d [m] (default identified)")
    parser.add_argument("--closing-velocity", type=float, help="strut velocity [m/s] where it starts to close")
    parser.add_argument("--closed-velocity", type=float, help="strut velocity [m/s] where it reaches d")
    parser.add_argument(
        "--sensing",
        choices=valves.SENSING,
        default="pipe",
        help="what drives the interconnection valve: pipe flow, or total drop (bistable)",
    )
    return parser


def assumption_parser() -> Parser:
    """The physical limits and the readings of chapter 4 a vehicle takes (:func:`chosen_assumptions`)."""
    parser = Parser(add_help=False)
    parser.add_argument("--no-stops", action="store_true", help="no bump and rebound stops (the thesis' struts)")
    parser.add_argument("--no-lift-off", action="store_true", help="linear tyres that may pull the road (the thesis')")
    parser.add_argument(
        "--roll-axis",
        choices=vehicle.ROLL_AXES,
        default="cg",
        help="cg: bodies roll about their cg (the thesis); roll_centre: the sprung mass held "
        "laterally at its roll centre (vehicle.roll_centre_height below its cg)",
    )
    parser.add_argument(
        "--one-strut-per-side", action="store_true", help="apply one strut's force per side instead of N_u struts'"
    )
    parser.add_argument("--no-gravity-roll", action="store_true", help="drop eq 2.5's m_s h_2 g theta_s term")
    return parser


def gas_parser() -> Parser:
    """The gas law of the gas volumes (:mod:`hpmodel.gas`) and its two settings, shortcuts of ``--set gas.*``."""
    parser = Parser(add_help=False)
    parser.add_argument(
        "--gas",
        choices=gas.LAWS,
        default="polytropic",
        help="polytropic: the thesis' P V^n (eq 2.10); thermal: the energy equation with heat transfer to the "
        "wall, ideal nitrogen; thermal-real: the same, Benedict-Webb-Rubin nitrogen (beyond the thesis)",
    )
    parser.add_argument(
        "--thermal-time-constant",
        type=float,
        metavar="S",
        help="thermal gas: m c_v / (h A) [s] (gas.thermal_time_constant)",
    )
    parser.add_argument("--wall-temperature", type=float, metavar="K", help="thermal gas: wall temperature [K]")
    return parser


def parameters(args: argparse.Namespace) -> hp.Parameters:
    """The parameter set of ``--params`` (default: the thesis') with each ``--set NAME=VALUE`` applied, then the gas
    options' (``--thermal-time-constant``, ``--wall-temperature``) where the command has them."""
    p = hp.Parameters.from_toml(args.params) if args.params else hp.Parameters()
    p = p.replace(dict(hp.parse_override(s) for s in args.set or []))
    shortcuts = {
        "gas.thermal_time_constant": getattr(args, "thermal_time_constant", None),
        "gas.wall_temperature": getattr(args, "wall_temperature", None),
    }
    return p.replace({k: v for k, v in shortcuts.items() if v is not None})


def models(choice: str) -> tuple[str, ...]:
    """The models ``--model`` names: both of :data:`hpmodel.model.MODELS` for ``both``, else the one."""
    return MODELS if choice == "both" else (choice,)


def parsed_bounds(option: str, texts: Iterable[str] | None) -> dict[str, tuple[float, float]]:
    """``NAME=LOWER:UPPER`` values of a repeatable ``option``, by name (a name given twice is refused)."""
    bounds = {}
    for text in texts or []:
        key, _, rng = text.partition("=")
        if rng.count(":") != 1:
            raise UsageError(f"{option} {text!r}: use NAME=LOWER:UPPER")
        lo, hi = (inputs.parse_number(v.strip(), f"{option} {text!r}", UsageError) for v in rng.split(":"))
        if key in bounds:
            raise UsageError(f"{option}: {key!r} given twice")
        bounds[key] = (lo, hi)
    return bounds


def chosen_valve(args: argparse.Namespace) -> valves.Valve | None:
    """The valve chosen by ``--valve`` and its options."""
    if args.valve == "damping":
        return valves.DampingValve(area_ratio=args.area_ratio, law=args.valve_law)
    if args.valve == "interconnection":
        return valves.InterconnectionValve(
            minimum_diameter=args.minimum_diameter,
            closing_velocity=args.closing_velocity,
            closed_velocity=args.closed_velocity,
            opening_law=args.opening_law,
            law=args.valve_law,
            sensing=args.sensing,
        )
    return None


def vehicle_parser() -> Parser:
    """``--vehicle``: the vehicle model of a circuit (:data:`hpmodel.vehicle.VEHICLES`)."""
    parser = Parser(add_help=False)
    parser.add_argument(
        "--vehicle",
        choices=tuple(vehicle.VEHICLES),
        help="roll-plane: the thesis' 4-DOF axle (roll-plane circuits); full: the 7-DOF two-axle vehicle, "
        "pitch-plane: its bounce and pitch (four-wheel circuits); default: the circuit's own plane's (roll-plane "
        "or full)",
    )
    return parser


def chosen_vehicle(args: argparse.Namespace, config: hc.Circuit) -> str:
    """The vehicle model of ``--vehicle``, or the one the circuit's plane takes (roll-plane, full)."""
    given = getattr(args, "vehicle", None)
    return given or ("full" if config.plane == "full" else "roll-plane")


def chosen_assumptions(args: argparse.Namespace) -> vehicle.Assumptions:
    """The vehicle assumptions of the command's options (:class:`hpmodel.vehicle.Assumptions`; a command
    without ``--one-strut-per-side`` or ``--no-gravity-roll`` keeps the thesis' choice)."""
    return vehicle.Assumptions(
        not getattr(args, "one_strut_per_side", False),
        not getattr(args, "no_gravity_roll", False),
        not args.no_stops,
        not args.no_lift_off,
        args.roll_axis,
    )


@dataclasses.dataclass(frozen=True)
class Uses:
    """Where an option is used: wherever one of ``alternatives`` holds, each a tuple of terms that all
    hold. A term is ``"--x"`` (given), ``"--x|--y"`` (either given), ``"!--x|--y"`` (neither given),
    ``"--x=a|b"`` (its value, given or default, is a or b; compared without case) or ``"!--x=a"``. No
    alternatives: the command never uses it. ``why`` is added to the refusal."""

    alternatives: tuple
    why: str = ""


def uses(*terms: str, why: str = "") -> Uses:
    """An option used where all of ``terms`` hold (:class:`Uses`)."""
    return Uses((terms,), why)


#: the valve options, by the valve they set
VALVE_USES = {
    "--area-ratio": uses("--valve=damping"),
    "--valve-law": uses("--valve=damping|interconnection"),
    **{
        o: uses("--valve=interconnection")
        for o in ("--opening-law", "--minimum-diameter", "--closing-velocity", "--closed-velocity", "--sensing")
    },
}


#: the thermal gas's settings, used with a thermal gas law only
GAS_USES = {
    o: uses("--gas=thermal|thermal-real", why="the polytropic gas has no temperature")
    for o in ("--thermal-time-constant", "--wall-temperature")
}


#: options of commands that take no parameters
NO_PARAMETERS = {o: Uses((), "it takes no parameters") for o in ("--params", "--set")}


ROAD_OPTIONS = ("--class", "--speed", "--duration", "--seed")


#: the formats of plots (``--plot``), by the extension that names them (matplotlib's names, without the dot)
PLOT_FORMATS = (".png", ".svg", ".pdf")


#: each command's output files and the formats they may take (tables: files.TABLE_FORMATS)
TABLE_FORMATS = files.TABLE_FORMATS


#: input files an output must not overwrite
INPUTS = ("--params", "--data", "--excitation")


#: which options each command and mode uses, gathered from the command groups (:mod:`hpmodel.cli`)
USES: dict = {}
#: each command's output files and the formats they may take, likewise
OUTPUTS: dict = {}


def _shown(option: str, args, options: dict) -> str:
    """``option`` as given: with its value where it has one (``--valves damping``), alone for a flag."""
    value = getattr(args, options[option])
    return f"{option} {value}" if isinstance(value, (str, int, float)) and not isinstance(value, bool) else option


def _unmet(term: str, args, options: dict) -> str | None:
    """Why ``term`` (:class:`Uses`) does not hold for ``args``, or None where it holds."""
    negate, body = term.startswith("!"), term.lstrip("!")
    name, valued, allowed = body.partition("=")
    if valued:
        value = getattr(args, options[name])
        inside = str(value).lower() in allowed.lower().split("|")
        if inside != negate:
            return None
        shown = f"{name} {value}" if value is not None else f"no {name}"
        return (
            f"does not go with {shown}"
            if negate
            else f"goes with {name} {' or '.join(allowed.split('|'))}, not {shown}"
        )
    present = [n for n in name.split("|") if options[n] in args._given]
    if negate:
        return None if not present else f"does not go with {_shown(present[0], args, options)}"
    return None if present else f"goes with {' or '.join(name.split('|'))}"


def check_options(args: argparse.Namespace) -> None:
    """Refuse (:class:`UsageError`) an option the command or its mode does not use (:data:`USES`), an output
    whose extension is not one of its formats (:data:`OUTPUTS`), and two outputs, or an output and an input,
    given the same path; before any work."""
    options = args._options
    for option, rule in USES.get(args.command, {}).items():
        if options[option] not in args._given:
            continue
        unmet = [next((u for u in (_unmet(t, args, options) for t in terms) if u), None) for terms in rule.alternatives]
        if all(unmet):
            given = _shown(option, args, options)
            reason = f"{given} {unmet[0]}" if unmet else f"{given} is not used by hpmodel {args.command}"
            raise UsageError(reason + (f" ({rule.why})" if rule.why else ""))
    outputs = {o: getattr(args, options[o]) for o in OUTPUTS.get(args.command, {})}
    paths = {}
    for option, path in outputs.items():
        if path is not None:
            paths.setdefault(Path(path).resolve(), []).append(option)
    for option in INPUTS:
        path = getattr(args, options[option], None) if option in options else None
        if isinstance(path, str) and option == "--excitation":
            path = path[4:] if path.startswith("csv:") else None
        if path and Path(path).resolve() in paths:
            paths[Path(path).resolve()].append(option)
    for path, given in paths.items():
        if len(given) > 1:
            raise UsageError(f"{' and '.join(given)} name the same file {path}: one would overwrite the other")
    for option, path in outputs.items():
        formats = OUTPUTS[args.command][option]
        if path is not None and Path(path).suffix.lower() not in formats:
            raise UsageError(
                f"{option} {path}: the extension {Path(path).suffix or '(none)'!r} names no format it "
                f"writes; use {', '.join(formats)}"
            )
        if path is not None and Path(path).suffix.lower() == ".parquet" and importlib.util.find_spec("pyarrow") is None:
            raise UsageError(
                f"{option} {path}: Parquet output needs pyarrow: pip install 'hpmodel[parquet]' (or write .csv)"
            )
