"""Hydro-pneumatic circuits as data: struts, accumulators, junctions, branches and links.

A circuit is a TOML file (schema below); the thesis' five configurations are presets written in
it (``hpmodel/circuits/*.toml``). This module reads and checks a circuit without sympy: the
runtime uses it to find a circuit's generated functions and parameter values, :mod:`derive.network`
to derive them. A circuit names

* **struts** at the corners of its plane (``plane = "roll"``: ``left``, ``right``; ``plane = "full"``:
  ``front_left``, ``front_right``, ``rear_left``, ``rear_right``), each of a thesis
  type (``I``, ``II``, ``IIa``: the areas of the parameter set, the floating piston on the rod
  area ``A_e`` for type I and on the main piston area ``A_1`` for types II, IIa; section 2.2; ``ram``: those
  areas without a floating piston, no gas) or with
  its own areas; its oil chambers are nodes ``STRUT.1`` (above the main piston), ``STRUT.2`` (on the
  floating piston, loaded by the gas of chamber 4) and ``STRUT.3`` (the annulus); a strut without a
  floating piston has chambers 1 and 3 only;
* **accumulators**: a gas volume on a massless piston, its oil side a node ``NAME``;
* **junctions** (T-pieces): nodes ``NAME`` that hold no gas;
* **branches** between two nodes, oil flowing from ``from`` to ``to`` when positive: ``orifice``
  (turbulent, eq 2.8), ``check_valve`` (an orifice open from ``from`` to ``to`` above its cracking
  pressure, closed the other way), ``pipe`` (laminar Hagen-Poiseuille, eq 2.18, ``count`` pipes in
  parallel; ``friction = "turbulent"`` for Blasius' turbulent friction where the flow is fast; ``inertance =
  true`` for the oil's momentum), ``damping_valve`` (the thesis' shim-stack valve with its orifices, eq 3.6:
  ``area_ratio``, ``opening_pressure``, ``full_open_pressure``, ``law``) and ``normally_open_valve`` (the thesis'
  interconnection valve in its pipe, eqs 2.113-2.114, 3.8-3.11, flow-sensed: ``minimum_diameter``,
  ``closing_pressure``, ``closed_pressure``, ``opening_law``, ``law``; ``inertance``);
* **links**: anti-roll bars between corners.

Values left out come from the parameter set (``--set``, ``--params``): an orifice between two
chambers of one strut takes ``strut.orifice_area`` (0: the circuit's ``orifice_area``, the
thesis' section 3.3 areas for the presets), a pipe ``pipe.diameter``, ``pipe.length``, ``pipe.count``,
the struts' areas ``strut.main_piston_area`` and ``strut.annular_area``, an anti-roll bar
``vehicle.roll_bar_stiffness``. Parameters taken from the parameter set keep the thesis' symbols
(``A_12``, ``D``, ``L_p``, ...); values set in the file get symbols of their element
(``A_<branch>``, ``D_<branch>``, ``V_0_<accumulator>``), so that every value stays a parameter of
the generated functions (sweeps, fits and designs can free it). Misspelt keys, unknown nodes and
values out of range are errors naming the file, the element and the valid choices.

At rest no oil flows, so each hydraulically connected **region** of the circuit holds one pressure;
a region must hold gas (a strut's chamber 2 or an accumulator), or the pistons that reach it would be
locked (:meth:`Circuit.check`).

Schema 1::

    schema = 1
    name = "IC-I"
    description = "..."
    plane = "roll"
    published = "cross_13"        # presets only: the thesis layout of the printed equations
    orifice_area = 58e-6          # m^2, the circuit's default of strut.orifice_area

    [struts.left]                 # STRUT: type = "I" | "II" | "IIa" | "ram", or its own areas:
    type = "I"                    #   main_piston_area, annular_area [, floating_piston_area]
                                  #   [, static_gas_volume]; corner = "left" (default: the name)
    [accumulators.NAME]           # gas_volume (static, at the region's pressure) or
    gas_volume = 1e-3             #   charge_pressure with charge_volume; polytropic_index
    [junctions.NAME]              # no settings
    [[branches]]
    kind = "pipe"                 # orifice: area, discharge_coefficient; check_valve: the same and
    from = "left.1"               #   cracking_pressure; pipe: diameter, length, count, friction, inertance;
                                  #   damping_valve, normally_open_valve: BRANCH_SETTINGS, BRANCH_OPTIONS
    to = "right.3"
    name = "pipe_1l_3r"           # optional (default: from the kind and the node labels)
    [[links]]
    kind = "anti_roll_bar"
    corners = ["left", "right"]   # stiffness [N m/rad per strut pair] optional
"""

from __future__ import annotations

import fnmatch
import hashlib
import json
import math
import re
import tomllib
from dataclasses import dataclass, field
from functools import cache, cached_property
from pathlib import Path

from hpmodel.params import Parameters

__all__ = [
    "Accumulator",
    "ACCUMULATOR_SETTINGS",
    "AREA",
    "Branch",
    "BRANCH_KINDS",
    "BRANCH_OPTIONS",
    "BRANCH_SETTINGS",
    "check",
    "Circuit",
    "CircuitError",
    "FOUR_WHEEL_ORDER",
    "Link",
    "LINK_KINDS",
    "LINK_SETTINGS",
    "load",
    "Node",
    "ORIFICE",
    "OwnSetting",
    "parse",
    "PIPE_FRICTION",
    "PLANES",
    "preset",
    "PRESET_FOLDER",
    "PRESET_ORDER",
    "presets",
    "Region",
    "SCHEMA",
    "Setting",
    "Strut",
    "STRUT_SETTINGS",
    "STRUT_TYPES",
    "SUFFIXES",
    "THESIS_SYMBOLS",
    "to_toml",
    "to_toml_value",
    "VALVE_LAWS",
]

SCHEMA = 1
#: corners of each plane, in the order of the generated functions' entries
PLANES = {"roll": ("left", "right"), "full": ("front_left", "front_right", "rear_left", "rear_right")}
#: the suffix a corner's symbols and labels carry (``x_l``, ``P_1l``)
SUFFIXES = {"left": "l", "right": "r", "front_left": "fl", "front_right": "fr", "rear_left": "rl", "rear_right": "rr"}
#: thesis strut types and the area their floating piston rides on (section 2.2)
#: strut types and the area their floating piston rides on (section 2.2); ``ram``: the thesis' areas without a
#: floating piston (chambers 1 and 3, no gas: a double-acting ram of circuits whose gas is in accumulators)
STRUT_TYPES = {"I": "effective", "II": "main", "IIa": "main", "ram": None}
#: branch kinds
BRANCH_KINDS = ("orifice", "check_valve", "pipe", "damping_valve", "normally_open_valve")
LINK_KINDS = ("anti_roll_bar",)
PIPE_FRICTION = ("laminar", "turbulent")
#: the folder of the shipped presets
PRESET_FOLDER = Path(__file__).resolve().parent / "circuits"
#: the order in which the presets are listed
PRESET_ORDER = ("UC", "UC-RB", "IC-I", "IC-II", "IC-IIa")
#: the four-wheel presets (plane ``full``), in the order they are listed and compared
FOUR_WHEEL_ORDER = ("full-UC", "full-IC-I", "full-IC-IIa", "full-X", "full-anti-pitch", "full-warp-free")
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


class CircuitError(ValueError):
    """A circuit file that cannot be read, or a circuit that cannot describe a suspension."""


@dataclass(frozen=True)
class Setting:
    """One numeric setting of an element: unit, valid range, and where its default comes from."""

    unit: str
    low: float = 0.0
    high: float = math.inf
    low_inclusive: bool = False
    #: the parameter-set field that supplies the value when the file leaves it out (None: no such field)
    default: str | None = None
    description: str = ""
    #: the value taken when the file leaves it out and no parameter-set field supplies it (None: required)
    value: float | None = None

    def check(self, where: str, key: str, value: object) -> float:
        """``value`` as a float, or a :class:`CircuitError` naming ``where``, ``key`` and the range."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CircuitError(f"{where}: {key} must be a number [{self.unit}], got {value!r}")
        ok_low = value >= self.low if self.low_inclusive else value > self.low
        if not (math.isfinite(value) and ok_low and value <= self.high):
            bracket = "[" if self.low_inclusive else "("
            close = "]" if math.isfinite(self.high) else ")"
            unit = "" if self.unit == "1" else f" {self.unit}"  # a dimensionless setting shows no unit
            raise CircuitError(
                f"{where}: {key} = {value!r}{unit} is out of range: valid range is "
                f"{bracket}{self.low:g}, {self.high:g}{close}{unit}"
            )
        return float(value)


AREA = dict(unit="m^2", high=1.0)
STRUT_SETTINGS = {
    "main_piston_area": Setting(**AREA, default="strut.main_piston_area", description="main piston area A_1"),
    "annular_area": Setting(**AREA, default="strut.annular_area", description="annular area A_3 (chamber 3)"),
    "floating_piston_area": Setting(
        **AREA, description="floating piston area A_FP (own struts; a thesis type sets it)"
    ),
    "static_gas_volume": Setting(
        unit="m^3",
        high=1.0,
        description="gas volume at static equilibrium (default: the thesis' design rule n A_FP x_0, eq 3.4)",
    ),
}
ACCUMULATOR_SETTINGS = {
    "gas_volume": Setting(unit="m^3", high=1.0, description="gas volume at static equilibrium"),
    "charge_pressure": Setting(unit="Pa", high=1e9, description="gas charge pressure (absolute), with charge_volume"),
    "charge_volume": Setting(unit="m^3", high=1.0, description="gas volume at the charge pressure"),
    "polytropic_index": Setting(
        unit="1",
        low=1.0,
        high=1.67,
        low_inclusive=True,
        default="fluid.polytropic_index",
        description="polytropic index of the gas",
    ),
    "static_pressure": Setting(
        unit="Pa",
        high=1e9,
        description="static pressure (absolute) of the accumulator's region, its precharge: only where the struts' "
        "loads leave it open (struts preloaded against each other, as in a warp-free circuit)",
    ),
}
ORIFICE = {
    "area": Setting(**AREA, default="strut.orifice_area", description="effective orifice area u a"),
    "discharge_coefficient": Setting(
        unit="1", high=1.0, default="fluid.discharge_coefficient", description="discharge coefficient C_d"
    ),
}
PIPE = {
    "diameter": Setting(unit="m", high=1.0, default="pipe.diameter", description="pipe bore D"),
    "length": Setting(unit="m", high=1000.0, default="pipe.length", description="pipe length L"),
}
SMOOTHING = Setting(
    unit="1", high=0.5, value=0.05, description="width of the smooth law, a fraction of the thresholds' span"
)
BRANCH_SETTINGS = {
    "orifice": ORIFICE,
    "check_valve": {
        **ORIFICE,
        "cracking_pressure": Setting(
            unit="Pa", high=1e8, low_inclusive=True, value=0.0, description="drop at which it opens"
        ),
    },
    "pipe": {
        **PIPE,
        "count": Setting(
            unit="1",
            low=1.0,
            high=1000.0,
            low_inclusive=True,
            default="pipe.count",
            description="number J of equal pipes in parallel",
        ),
    },
    "damping_valve": {
        **ORIFICE,
        "area_ratio": Setting(
            unit="1", low=1.0, high=20.0, low_inclusive=True, description="G: full area over the orifice area"
        ),
        "opening_pressure": Setting(unit="Pa", high=1e8, description="P_cl: drop at which the valve starts to open"),
        "full_open_pressure": Setting(unit="Pa", high=1e8, description="P_ch: drop at which it is fully open"),
        "smoothing": SMOOTHING,
    },
    "normally_open_valve": {
        **PIPE,
        "minimum_diameter": Setting(unit="m", high=1.0, description="d: the valve's opening when closed"),
        "closing_pressure": Setting(unit="Pa", high=1e8, description="P_cl: control drop at which it starts to close"),
        "closed_pressure": Setting(unit="Pa", high=1e8, description="P_ch: control drop at which it is at d"),
        "severity": Setting(
            unit="1", low=1.0, high=4.0, low_inclusive=True, value=2.0, description="K of the cosine law (eq 2.114)"
        ),
        "smoothing": SMOOTHING,
        "upstream_tap": Setting(
            unit="1", high=10.0, low_inclusive=True, value=0.0, description="L_1: upstream tap over the bore (eq 3.9)"
        ),
        "downstream_tap": Setting(
            unit="1", high=10.0, low_inclusive=True, value=0.0, description="L_2: downstream tap over the bore"
        ),
    },
}
#: the branches' options, each with its choices (the first the default)
VALVE_LAWS = ("exact", "smooth")
BRANCH_OPTIONS = {
    "orifice": {},
    "check_valve": {},
    "pipe": {"friction": PIPE_FRICTION, "inertance": (False, True)},
    "damping_valve": {"law": VALVE_LAWS},
    "normally_open_valve": {"opening_law": ("cosine", "linear"), "law": VALVE_LAWS, "inertance": (False, True)},
}
LINK_SETTINGS = {
    "anti_roll_bar": {
        "stiffness": Setting(
            unit="N m/rad",
            high=1e9,
            low_inclusive=True,
            default="vehicle.roll_bar_stiffness",
            description="roll stiffness per strut pair",
        )
    }
}
#: the thesis symbol of each parameter-set field a circuit can take a value from
THESIS_SYMBOLS = {
    "strut.main_piston_area": "A_1",
    "strut.annular_area": "A_3",
    "pipe.diameter": "D",
    "pipe.length": "L_p",
    "pipe.count": "J",
    "fluid.discharge_coefficient": "C_d",
    "fluid.polytropic_index": "n",
}


#: the settings that fix a circuit's state at rest (its static design), not parameters of its motion
_AT_REST = ("charge_pressure", "charge_volume", "static_pressure")


@dataclass(frozen=True)
class OwnSetting:
    """A value a circuit file sets, as a parameter (:meth:`Circuit.own_setting`): its name, the symbols it sets, the
    file's value and the setting's valid range."""

    name: str
    symbols: tuple[str, ...]
    value: float
    low: float
    high: float


@dataclass(frozen=True)
class Strut:
    """A strut at a corner: a thesis type, or its own areas (None: from the parameter set)."""

    name: str
    corner: str
    type: str | None
    settings: tuple[tuple[str, float], ...] = ()

    @property
    def suffix(self) -> str:
        """The suffix of this strut's symbols and labels (``l`` for ``left``)."""
        return SUFFIXES[self.corner]

    @property
    def has_gas(self) -> bool:
        """Whether the strut has a floating piston and gas (chambers 2 and 4)."""
        return (self.type is not None and STRUT_TYPES[self.type] is not None) or "floating_piston_area" in dict(
            self.settings
        )

    @property
    def chambers(self) -> tuple[str, ...]:
        """The strut's oil chambers: 1 and 3, and 2 (under the floating piston) where it has gas."""
        return ("1", "2", "3") if self.has_gas else ("1", "3")


@dataclass(frozen=True)
class Accumulator:
    """A gas volume on a massless piston; its oil side is a node."""

    name: str
    settings: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class Branch:
    """A flow restriction between two nodes; positive flow runs from ``upstream`` to ``downstream``."""

    name: str
    kind: str
    upstream: str
    downstream: str
    settings: tuple[tuple[str, float], ...] = ()
    #: the options the file sets (:data:`BRANCH_OPTIONS`), by name
    options: tuple[tuple[str, object], ...] = ()

    def option(self, key: str) -> object:
        """The option ``key`` of this branch: the file's, or its default (the first choice)."""
        return dict(self.options).get(key, BRANCH_OPTIONS[self.kind][key][0])

    @property
    def friction(self) -> str:
        """A pipe's friction law: ``laminar`` (Hagen-Poiseuille, eq 2.18) or ``turbulent`` (Blasius above it)."""
        return self.option("friction")


@dataclass(frozen=True)
class Link:
    """A mechanical link between corners (an anti-roll bar)."""

    name: str
    kind: str
    corners: tuple[str, ...]
    settings: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class Node:
    """An oil volume of the circuit: a strut chamber, an accumulator's oil side or a junction."""

    name: str  # "left.1", "acc", "j1"
    label: str  # "1l", "acc", "j1": the label of its pressure P_<label>
    kind: str  # "chamber", "accumulator", "junction"
    strut: str | None = None
    chamber: str | None = None

    @property
    def gas(self) -> str | None:
        """The gas volume that loads this node through a massless piston (None: no gas)."""
        if self.kind == "accumulator":
            return self.name
        return self.strut if self.chamber == "2" else None


@dataclass(frozen=True)
class Region:
    """A hydraulically connected part of the circuit: at rest one pressure on every piston it reaches."""

    name: str
    nodes: tuple[str, ...]
    gases: tuple[str, ...]
    #: the oil each piston displaces into the region per unit compression of its corner: (corner, area, sign)
    pistons: tuple[tuple[str, str, int], ...]  # (corner, area symbol name, sign)


@dataclass(frozen=True)
class Circuit:
    """A hydro-pneumatic circuit (module docstring). Build it with :func:`load` or :func:`parse`."""

    name: str
    description: str
    plane: str
    struts: tuple[Strut, ...]
    accumulators: tuple[Accumulator, ...] = ()
    junctions: tuple[str, ...] = ()
    branches: tuple[Branch, ...] = ()
    links: tuple[Link, ...] = ()
    published: str | None = None
    orifice_area: float = 0.0
    source: str = ""
    text: str = field(default="", repr=False, compare=False)

    # ---- structure -------------------------------------------------------------------------
    @property
    def corners(self) -> tuple[str, ...]:
        """The plane's corners, in order (:data:`PLANES`)."""
        return PLANES[self.plane]

    @property
    def key(self) -> str:
        """The name of this circuit's generated functions (``forces_<key>``, ...): the thesis layout for the
        presets (circuits of one layout share them), the name as an identifier for the shipped examples, else
        the name and the hash of the file (two versions of one circuit never share functions)."""
        if self.published:
            return self.published
        slug = re.sub(r"[^a-z0-9]+", "_", self.name.lower()).strip("_") or "circuit"
        return slug if self.is_preset else f"{slug}_{hashlib.sha256(self.text.encode()).hexdigest()[:10]}"

    def strut(self, corner: str) -> Strut:
        """The strut at ``corner``."""
        return next(s for s in self.struts if s.corner == corner)

    @cached_property
    def nodes(self) -> tuple[Node, ...]:
        """The oil volumes: each strut's chambers (in corner order), then the accumulators, then the junctions."""
        out = [
            Node(f"{s.name}.{c}", f"{c}{s.suffix}", "chamber", s.name, c)
            for s in self.ordered_struts
            for c in s.chambers
        ]
        out += [Node(a.name, a.name, "accumulator") for a in self.accumulators]
        out += [Node(j, j, "junction") for j in self.junctions]
        return tuple(out)

    @cached_property
    def ordered_struts(self) -> tuple[Strut, ...]:
        """The struts in the order of the plane's corners."""
        return tuple(self.strut(c) for c in self.corners)

    def node(self, name: str) -> Node:
        """The node called ``name`` (``left.1``, an accumulator's or a junction's name)."""
        return next(n for n in self.nodes if n.name == name)

    @property
    def gases(self) -> tuple[str, ...]:
        """The gas volumes: each gas strut's chamber 4 (by strut name), then each accumulator."""
        return tuple(s.name for s in self.ordered_struts if s.has_gas) + tuple(a.name for a in self.accumulators)

    @property
    def interconnected(self) -> bool:
        """Whether any branch joins nodes of different struts or leaves a strut."""
        return any(
            self.node(b.upstream).strut != self.node(b.downstream).strut or self.node(b.upstream).strut is None
            for b in self.branches
        )

    @property
    def anti_roll_bar(self) -> bool:
        """Whether the circuit has an anti-roll bar among its links."""
        return any(link.kind == "anti_roll_bar" for link in self.links)

    @property
    def regions(self) -> tuple[Region, ...]:
        """Connected parts of the oil network, in node order, each named after its first gas (or node)."""
        parent = {n.name: n.name for n in self.nodes}

        def root(a):
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            return a

        for b in self.branches:
            parent[root(b.upstream)] = root(b.downstream)
        groups: dict[str, list[Node]] = {}
        for n in self.nodes:
            groups.setdefault(root(n.name), []).append(n)
        regions = []
        for members in groups.values():
            gases = tuple(n.gas for n in members if n.gas)
            pistons = tuple(
                (self.strut_by_name(n.strut).corner, *_piston(self.strut_by_name(n.strut), n.chamber))
                for n in members
                if n.kind == "chamber" and n.chamber in ("1", "3")
            )
            regions.append(
                Region(gases[0] if gases else members[0].name, tuple(n.name for n in members), gases, pistons)
            )
        return tuple(regions)

    def gas_label(self, gas: str) -> str:
        """The label of the gas volume ``gas`` (a strut's or an accumulator's name): ``4<suffix>`` for a strut's
        chamber 4, the accumulator's name."""
        return f"4{self.strut_by_name(gas).suffix}" if gas in {s.name for s in self.struts} else gas

    def strut_by_name(self, name: str) -> Strut:
        """The strut called ``name``."""
        return next(s for s in self.struts if s.name == name)

    @property
    def strut_type(self) -> str | None:
        """The thesis type all of this circuit's struts share (None: mixed, or struts of their own)."""
        types = {s.type for s in self.struts}
        return types.pop() if len(types) == 1 else None

    @property
    def is_preset(self) -> bool:
        """Whether this is a shipped preset, whose functions are in the package (``generated/``)."""
        return self.source.startswith("preset ")

    def roll_bar_stiffness(self) -> float | None:
        """The stiffness its anti-roll bars set in the file [N m/rad per strut pair] (None: none set, the parameter
        set's ``vehicle.roll_bar_stiffness`` and the thesis' rule apply; 0 where it has no bar)."""
        bars = [dict(lk.settings).get("stiffness") for lk in self.links if lk.kind == "anti_roll_bar"]
        if not bars:
            return 0.0
        return None if any(b is None for b in bars) else sum(bars)

    def effective_orifice_area(self, params: Parameters) -> float:
        """``u_2 a_12`` [m^2] of the orifices that take the parameter set's area: ``strut.orifice_area`` if set,
        else the circuit's ``orifice_area`` (section 3.3 for the presets)."""
        return params.strut.orifice_area or self.orifice_area

    def floating_piston_area(self, params: Parameters) -> float:
        """``A_FP`` [m^2] of the first gas strut: ``A_e`` for type I, ``A_1`` for types II and IIa (section 2.2); 0
        where no strut has gas."""
        first = next((s for s in self.ordered_struts if s.has_gas), None)
        return 0.0 if first is None else self.strut_value(first, "floating_piston_area", params)

    def chamber2_oil_volume(self, params: Parameters) -> float:
        """Oil volume ``V_2`` [m^3] of chamber 2 (eqs 2.69-2.79; the compressible struts): the parameter set's
        for type I, or for types II and IIa, by the first gas strut's type (a strut of its own: type I's)."""
        first = next((s for s in self.ordered_struts if s.has_gas), None)
        if first is not None and first.type in ("II", "IIa"):
            return params.strut.chamber2_oil_volume_type_ii
        return params.strut.chamber2_oil_volume_type_i

    # ---- parameters --------------------------------------------------------------------------
    def own_setting(self, name: str) -> OwnSetting:
        """The value the file sets that ``name`` names, ``circuit.ELEMENT.SETTING`` (an accumulator's or a branch's
        setting; ``ELEMENT`` may hold ``*`` to take every element it matches, one value for all, as mirrored
        accumulators share one), as a parameter that sweeps, fits and designs can free (:class:`OwnSetting`). Only
        values set in the file, and not those that set its state at rest (an accumulator's charge, from which its
        static volume follows, and its region's precharge ``static_pressure``: free ``gas_volume`` instead)."""
        prefix, _, rest = name.partition(".")
        pattern, _, key = rest.rpartition(".")
        if prefix != "circuit" or not pattern or not key:
            raise CircuitError(f"{name!r}: a circuit's own value is named circuit.ELEMENT.SETTING")
        found = []
        for element, settings, table, symbol in (
            *(
                (a.name, a.settings, ACCUMULATOR_SETTINGS, lambda k, a=a: self.accumulator_symbol(a, k))
                for a in self.accumulators
            ),
            *(
                (b.name, b.settings, BRANCH_SETTINGS[b.kind], lambda k, b=b: self.branch_symbol(b, k))
                for b in self.branches
            ),
        ):
            if fnmatch.fnmatchcase(element, pattern) and key in dict(settings):
                found.append((symbol(key), dict(settings)[key], table[key]))
        if key in _AT_REST:
            raise CircuitError(f"{name}: {key} sets the circuit's state at rest, not a parameter of its motion")
        if not found:
            own = sorted(
                f"circuit.{e.name}.{k}"
                for e in (*self.accumulators, *self.branches)
                for k, v in e.settings
                if isinstance(v, (int, float)) and not isinstance(v, bool) and k not in _AT_REST
            )
            raise CircuitError(
                f"{self.source}: {name} names no value set in the file; its own values: {', '.join(own) or 'none'}"
            )
        values = {v for _, v, _ in found}
        if len(values) != 1:
            raise CircuitError(f"{name}: the elements it matches set different values ({sorted(values)}); name one")
        setting = found[0][2]
        return OwnSetting(name, tuple(sym for sym, _, _ in found), values.pop(), setting.low, setting.high)

    def branch_symbol(self, branch: Branch, key: str) -> str:
        """The symbol of ``key`` of ``branch``: the thesis' own where the value comes from the parameter
        set (``A_12`` for an orifice between chambers 1 and 2 of a strut, ``D`` for a pipe's bore), the
        branch's (``A_<branch>``) where the file sets it."""
        settings = dict(branch.settings)
        if key in settings or (BRANCH_SETTINGS[branch.kind][key].default is None and key != "area"):
            return f"{_STEMS[key]}_{branch.name}"
        if key == "area":
            up, down = self.node(branch.upstream), self.node(branch.downstream)
            return f"A_{''.join(sorted((up.chamber, down.chamber)))}"
        return THESIS_SYMBOLS[BRANCH_SETTINGS[branch.kind][key].default]

    def branch_value(self, branch: Branch, key: str, params: Parameters) -> float:
        """The value of ``key`` of ``branch`` [SI]: the file's, or the parameter set's."""
        settings = dict(branch.settings)
        if key in settings:
            return settings[key]
        if key == "area":
            return params.strut.orifice_area or self.orifice_area
        setting = BRANCH_SETTINGS[branch.kind][key]
        if setting.default is None:
            return setting.value
        return float(params.value(setting.default))

    def strut_symbol(self, strut: Strut, key: str) -> str:
        """``A_1``, ``A_3`` (or ``A_1_<strut>`` where the file sets them) and the floating piston ``A_FP``
        (``A_FP_<strut>`` unless every gas strut's floating piston has one source)."""
        settings = dict(strut.settings)
        if key in ("main_piston_area", "annular_area"):
            stem = {"main_piston_area": "A_1", "annular_area": "A_3"}[key]
            return f"{stem}_{strut.name}" if key in settings else stem
        sources = {self._floating_source(s) for s in self.struts if s.has_gas}
        return "A_FP" if len(sources) == 1 and "floating_piston_area" not in settings else f"A_FP_{strut.name}"

    def _floating_source(self, strut: Strut):
        settings = dict(strut.settings)
        if "floating_piston_area" in settings:
            return ("value", strut.name)
        return ("type", STRUT_TYPES[strut.type], settings.get("main_piston_area"), settings.get("annular_area"))

    def strut_value(self, strut: Strut, key: str, params: Parameters) -> float:
        """The area [m^2] ``key`` of ``strut``: the file's, the parameter set's, or for the floating piston
        the area its type rides on (section 2.2: ``A_1 - A_3`` for type I, else ``A_1``)."""
        settings = dict(strut.settings)
        if key in settings:
            return settings[key]
        if key == "main_piston_area":
            return params.strut.main_piston_area
        if key == "annular_area":
            return params.strut.annular_area
        main, annular = (self.strut_value(strut, k, params) for k in ("main_piston_area", "annular_area"))
        return main - annular if STRUT_TYPES[strut.type] == "effective" else main

    def parameter_values(self, params: Parameters) -> dict[str, float]:
        """Values of the circuit's own symbols (element settings, the floating pistons), by symbol name."""
        vals = {}
        for s in self.struts:
            for key in ("main_piston_area", "annular_area"):
                vals[self.strut_symbol(s, key)] = self.strut_value(s, key, params)
            if s.has_gas:
                vals[self.strut_symbol(s, "floating_piston_area")] = self.strut_value(s, "floating_piston_area", params)
        for b in self.branches:
            for key in BRANCH_SETTINGS[b.kind]:
                vals[self.branch_symbol(b, key)] = self.branch_value(b, key, params)
            if b.kind == "normally_open_valve":
                d, bore = (self.branch_value(b, k, params) for k in ("minimum_diameter", "diameter"))
                _below_bore(f"{self.source}: branch {b.name}", d, bore, " (pipe.diameter where the file sets none)")
        for a in self.accumulators:
            settings = dict(a.settings)
            vals[self.accumulator_symbol(a, "polytropic_index")] = settings.get(
                "polytropic_index", params.fluid.polytropic_index
            )
            for key in ("gas_volume", "charge_pressure", "charge_volume", "static_pressure"):
                if key in settings:
                    vals[self.accumulator_symbol(a, key)] = settings[key]
        return vals

    def accumulator_symbol(self, accumulator: Accumulator, key: str) -> str:
        """The symbol of setting ``key`` of ``accumulator``: ``<stem>_<name>``, or the fluid's ``n`` for a
        polytropic index the file does not set."""
        if key == "polytropic_index" and key not in dict(accumulator.settings):
            return "n"
        return f"{_STEMS[key]}_{accumulator.name}"

    # ---- reading back -------------------------------------------------------------------------
    def describe(self) -> dict:
        """What ``hpmodel circuit check`` reports: nodes, branches, regions and what each gas carries."""
        return {
            "name": self.name,
            "source": self.source,
            "plane": self.plane,
            "corners": list(self.corners),
            "published": self.published,
            "struts": [
                {"name": s.name, "corner": s.corner, "type": s.type, "chambers": list(s.chambers), **dict(s.settings)}
                for s in self.ordered_struts
            ],
            "accumulators": [{"name": a.name, **dict(a.settings)} for a in self.accumulators],
            "junctions": list(self.junctions),
            "branches": [
                {
                    "name": b.name,
                    "kind": b.kind,
                    "from": b.upstream,
                    "to": b.downstream,
                    **{key: b.option(key) for key in BRANCH_OPTIONS[b.kind]},
                    **dict(b.settings),
                }
                for b in self.branches
            ],
            "links": [
                {"name": lk.name, "kind": lk.kind, "corners": list(lk.corners), **dict(lk.settings)}
                for lk in self.links
            ],
            "regions": [
                {
                    "name": r.name,
                    "nodes": list(r.nodes),
                    "gases": list(r.gases),
                    "pistons": [f"{'+' if sign > 0 else '-'}{area} at {corner}" for corner, area, sign in r.pistons],
                }
                for r in self.regions
            ],
        }


#: symbol stems of the settings set in a file
_STEMS = {
    "area": "A",
    "discharge_coefficient": "C_d",
    "cracking_pressure": "P_cr",
    "area_ratio": "G",
    "opening_pressure": "P_cl",
    "full_open_pressure": "P_ch",
    "smoothing": "eps",
    "minimum_diameter": "d",
    "closing_pressure": "P_cl",
    "closed_pressure": "P_ch",
    "severity": "K",
    "upstream_tap": "L_1",
    "downstream_tap": "L_2",
    "diameter": "D",
    "length": "L",
    "count": "J",
    "gas_volume": "V_0",
    "charge_pressure": "P_C",
    "charge_volume": "V_C",
    "polytropic_index": "n",
    "static_pressure": "P_set",
}


def to_toml_value(value: object) -> str:
    """``value`` as TOML writes it (``true``, an exact float, a quoted string)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return json.dumps(value)


def _toml_table(header: str, pairs: dict) -> list[str]:
    return ["", header, *(f"{k} = {to_toml_value(v)}" for k, v in pairs.items())]


def to_toml(circuit: Circuit, comment: str = "") -> str:
    """The circuit file of ``circuit`` (schema 1), ``comment`` on its first lines: :func:`parse` reads it back to
    an equal circuit (every value written exactly)."""
    lines = [f"# {line}".rstrip() for line in comment.splitlines()]
    top = {"schema": SCHEMA, "name": circuit.name, "description": circuit.description, "plane": circuit.plane}
    if circuit.published:
        top["published"] = circuit.published
    if circuit.orifice_area:
        top["orifice_area"] = circuit.orifice_area
    lines += [f"{k} = {to_toml_value(v)}" for k, v in top.items()]
    for s in circuit.struts:
        own = {"type": s.type} if s.type else {}
        corner = {} if s.corner == s.name else {"corner": s.corner}
        lines += _toml_table(f"[struts.{s.name}]", {**own, **corner, **dict(s.settings)})
    for a in circuit.accumulators:
        lines += _toml_table(f"[accumulators.{a.name}]", dict(a.settings))
    for j in circuit.junctions:
        lines += _toml_table(f"[junctions.{j}]", {})
    for b in circuit.branches:
        ends = {"name": b.name, "kind": b.kind, "from": b.upstream, "to": b.downstream}
        lines += _toml_table("[[branches]]", {**ends, **dict(b.options), **dict(b.settings)})
    for lk in circuit.links:
        lines += _toml_table("[[links]]", {"name": lk.name, "kind": lk.kind, **dict(lk.settings)})
        lines.insert(len(lines) - len(lk.settings), f"corners = {json.dumps(list(lk.corners))}")
    return "\n".join(lines) + "\n"


def _piston(strut: Strut, chamber: str) -> tuple[str, int]:
    """(area symbol, sign): the oil a chamber of ``strut`` displaces into its region per unit compression,
    ``+A_1`` for chamber 1 (it shrinks as the strut compresses), ``-A_3`` for the annulus (it grows)."""
    if chamber == "1":
        return ("A_1_" + strut.name if "main_piston_area" in dict(strut.settings) else "A_1"), +1
    return ("A_3_" + strut.name if "annular_area" in dict(strut.settings) else "A_3"), -1


# ---- reading --------------------------------------------------------------------------------
def _keys(where: str, table, allowed) -> None:
    if not isinstance(table, dict):
        raise CircuitError(f"{where} must be a table, got {table!r}")
    unknown = [k for k in table if k not in allowed]
    if unknown:
        raise CircuitError(f"{where}: unknown key {unknown[0]!r}; valid: {', '.join(allowed)}")


def _settings(where: str, table: dict, allowed: dict) -> tuple[tuple[str, float], ...]:
    return tuple((k, allowed[k].check(where, k, table[k])) for k in allowed if k in table)


def _identifier(where: str, name) -> str:
    if not isinstance(name, str) or not _NAME.match(name):
        raise CircuitError(f"{where}: name {name!r} must start with a letter and hold only letters, digits and _")
    return name


def parse(text: str, source: str = "<string>") -> Circuit:
    """The circuit in the TOML ``text`` (``source`` names it in messages), checked (:meth:`Circuit.check`)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise CircuitError(f"{source}: not a TOML file: {err}") from None
    top = (
        "schema",
        "name",
        "description",
        "plane",
        "published",
        "orifice_area",
        "struts",
        "accumulators",
        "junctions",
        "branches",
        "links",
    )
    _keys(source, data, top)
    if data.get("schema") != SCHEMA:
        raise CircuitError(f"{source}: schema = {data.get('schema')!r}; this hpmodel reads schema = {SCHEMA}")
    name = data.get("name")
    if not isinstance(name, str) or not name.strip():
        raise CircuitError(f"{source}: name must be a non-empty string")
    plane = data.get("plane", "roll")
    if plane not in PLANES:
        raise CircuitError(f"{source}: unknown plane {plane!r}; valid: {', '.join(PLANES)}")
    published = data.get("published")
    if published is not None and published not in ("unconnected", "cross_13", "cross_23"):
        raise CircuitError(
            f"{source}: published = {published!r}: the thesis' printed equations describe the "
            "layouts unconnected, cross_13 and cross_23 only"
        )
    orifice_area = (
        ORIFICE["area"].check(source, "orifice_area", data["orifice_area"]) if "orifice_area" in data else 0.0
    )
    struts = []
    for sname, table in (data.get("struts") or {}).items():
        where = f"{source}: [struts.{sname}]"
        _identifier(where, sname)
        _keys(where, table, ("type", "corner", *STRUT_SETTINGS))
        corner = table.get("corner", sname)
        if corner not in PLANES[plane]:
            raise CircuitError(
                f"{where}: corner {corner!r} is not a corner of the {plane} plane; valid: {', '.join(PLANES[plane])}"
            )
        kind = table.get("type")
        if kind is not None and kind not in STRUT_TYPES:
            raise CircuitError(
                f"{where}: unknown type {kind!r}; valid: {', '.join(STRUT_TYPES)} (or leave it out "
                "and give main_piston_area, annular_area [, floating_piston_area])"
            )
        settings = _settings(where, table, STRUT_SETTINGS)
        given = dict(settings)
        if kind is None and not {"main_piston_area", "annular_area"} <= set(given):
            raise CircuitError(f"{where}: a strut without a thesis type needs main_piston_area and annular_area")
        if STRUT_TYPES.get(kind) is not None and "floating_piston_area" in given:
            raise CircuitError(f"{where}: type {kind} sets the floating piston area; leave out floating_piston_area")
        main = given.get("main_piston_area")
        if main is not None and not given.get("annular_area", 0.0) < main:
            raise CircuitError(
                f"{where}: annular_area = {given['annular_area']!r} m^2 is out of range: valid range is (0, "
                f"{main:g}) m^2, below main_piston_area (the annulus is the main piston less the rod)"
            )
        if main is not None and not given.get("floating_piston_area", 0.0) <= main:
            raise CircuitError(
                f"{where}: floating_piston_area = {given['floating_piston_area']!r} m^2 is out of range: valid range "
                f"is (0, {main:g}] m^2, at most main_piston_area (it rides in the rod or in the head above chamber 1)"
            )
        if "static_gas_volume" in given and kind is None and "floating_piston_area" not in given:
            raise CircuitError(f"{where}: static_gas_volume needs a floating piston (floating_piston_area)")
        struts.append(Strut(sname, corner, kind, settings))
    taken = {}
    for s in struts:
        if s.corner in taken:
            raise CircuitError(f"{source}: struts {taken[s.corner]} and {s.name} stand on one corner, {s.corner}")
        taken[s.corner] = s.name
    missing = [c for c in PLANES[plane] if c not in taken]
    if missing:
        raise CircuitError(
            f"{source}: no strut at corner {', '.join(missing)} (the {plane} plane has {', '.join(PLANES[plane])})"
        )
    accumulators = []
    for aname, table in (data.get("accumulators") or {}).items():
        where = f"{source}: [accumulators.{aname}]"
        _identifier(where, aname)
        _keys(where, table, tuple(ACCUMULATOR_SETTINGS))
        settings = _settings(where, table, ACCUMULATOR_SETTINGS)
        given = set(dict(settings))
        if ("gas_volume" in given) == bool({"charge_pressure", "charge_volume"} & given) or (
            "gas_volume" not in given and not {"charge_pressure", "charge_volume"} <= given
        ):
            raise CircuitError(f"{where}: give gas_volume (static, m^3) or both charge_pressure and charge_volume")
        accumulators.append(Accumulator(aname, settings))
    junctions = []
    for jname, table in (data.get("junctions") or {}).items():
        _identifier(f"{source}: [junctions.{jname}]", jname)
        _keys(f"{source}: [junctions.{jname}]", table, ())
        junctions.append(jname)
    names = [s.name for s in struts] + [a.name for a in accumulators] + junctions
    clash = sorted({n for n in names if names.count(n) > 1})
    if clash:
        raise CircuitError(f"{source}: {clash[0]!r} names more than one strut, accumulator or junction")
    circuit = Circuit(
        name,
        str(data.get("description", "")),
        plane,
        tuple(struts),
        tuple(accumulators),
        tuple(junctions),
        (),
        (),
        published,
        orifice_area,
        source,
        text,
    )
    nodes = {n.name: n for n in circuit.nodes}
    branches = []
    for where, table, kind in _elements(data, source, "branches", "branch", BRANCH_KINDS):
        _keys(
            where,
            table,
            ("kind", "name", "from", "to", *BRANCH_SETTINGS[kind], *BRANCH_OPTIONS[kind]),
        )
        ends = []
        for key in ("from", "to"):
            if key not in table:
                raise CircuitError(f"{where} ({kind}): no {key!r} node")
            if table[key] not in nodes:
                raise CircuitError(
                    f"{where} ({kind}): unknown node {table[key]!r} for {key!r}; valid: {', '.join(nodes)}"
                )
            ends.append(nodes[table[key]])
        if ends[0] == ends[1]:
            raise CircuitError(f"{where} ({kind}): joins {ends[0].name} to itself")
        up, down = ends
        default = (
            f"{kind}_{up.chamber}{down.chamber}_{_suffix(circuit, up)}"
            if up.strut and up.strut == down.strut
            else f"{kind}_{up.label}_{down.label}"
        )
        bname = _identifier(where, table.get("name", default))
        options = []
        for key, choices in BRANCH_OPTIONS[kind].items():
            if key in table:
                if table[key] not in choices or isinstance(table[key], bool) != isinstance(choices[0], bool):
                    valid = ", ".join(map(to_toml_value, choices))
                    raise CircuitError(f"{where} ({bname}): unknown {key} {table[key]!r}; valid: {valid}")
                options.append((key, table[key]))
        settings = _settings(f"{where} ({bname})", table, BRANCH_SETTINGS[kind])
        given = dict(settings)
        if "area" in BRANCH_SETTINGS[kind] and "area" not in given and not (up.strut and up.strut == down.strut):
            raise CircuitError(f"{where} ({bname}): an orifice that leaves a strut needs its own area (m^2)")
        required = [k for k, st in BRANCH_SETTINGS[kind].items() if st.default is None and st.value is None]
        missing = [k for k in required if k not in given]
        if missing:
            units = ", ".join(f"{k} [{BRANCH_SETTINGS[kind][k].unit}]" for k in missing)
            raise CircuitError(f"{where} ({bname}): a {kind} needs {units}")
        for low, high in (("opening_pressure", "full_open_pressure"), ("closing_pressure", "closed_pressure")):
            if low in given and not given[low] < given[high]:
                raise CircuitError(
                    f"{where} ({bname}): {high} = {given[high]:g} Pa is out of range: valid range is above "
                    f"{low} = {given[low]:g} Pa"
                )
        if "minimum_diameter" in given and "diameter" in given:
            _below_bore(f"{where} ({bname})", given["minimum_diameter"], given["diameter"])
        branches.append(Branch(bname, kind, up.name, down.name, settings, tuple(options)))
    clash = sorted({b.name for b in branches if [x.name for x in branches].count(b.name) > 1})
    if clash:
        raise CircuitError(f"{source}: two branches are named {clash[0]!r}: give one a name")
    links = []
    for where, table, kind in _elements(data, source, "links", "link", LINK_KINDS):
        _keys(where, table, ("kind", "name", "corners", *LINK_SETTINGS[kind]))
        corners = table.get("corners")
        if (
            not isinstance(corners, list)
            or len(corners) != 2
            or len(set(corners)) != 2
            or any(c not in PLANES[plane] for c in corners)
        ):
            raise CircuitError(
                f"{where} ({kind}): corners must name two different corners of {', '.join(PLANES[plane])}"
            )
        lname = _identifier(where, table.get("name", f"{kind}_{'_'.join(corners)}"))
        links.append(Link(lname, kind, tuple(corners), _settings(where, table, LINK_SETTINGS[kind])))
    circuit = Circuit(
        name,
        circuit.description,
        plane,
        tuple(struts),
        tuple(accumulators),
        tuple(junctions),
        tuple(branches),
        tuple(links),
        published,
        orifice_area,
        source,
        text,
    )
    check(circuit)
    if published and not source.startswith("preset "):
        reference = next(preset(n) for n in presets() if preset(n).published == published)
        if _network(circuit) != _network(reference):
            ours, theirs = (_network(c) for c in (circuit, reference))
            pairs = zip(circuit.branches, reference.branches)
            differ = [b.name for b, r in pairs if _network_branch(b) != _network_branch(r)]
            what = f"branch {differ[0]}" if differ and ours[:3] == theirs[:3] else "its struts or branches"
            raise CircuitError(
                f"{source}: published = {published!r} says the thesis' printed equations of that layout "
                f"describe this circuit, but {what} differ from {reference.name}'s (kind, ends, settings and "
                "options): remove the published line (the derived model is then derived from the file)"
            )
    return circuit


def _network(circuit: Circuit) -> tuple:
    """What the printed equations of a layout fix: thesis struts, and branches by kind and ends, settings unset."""
    return (
        tuple((s.corner, s.type is not None, s.settings) for s in circuit.ordered_struts),
        circuit.accumulators,
        circuit.junctions,
        tuple(_network_branch(b) for b in circuit.branches),
    )


def _below_bore(where: str, minimum: float, bore: float, whence: str = "") -> None:
    """Refuse a normally-open valve's ``minimum_diameter`` at or above its pipe's bore, naming ``where``."""
    if not minimum < bore:
        raise CircuitError(
            f"{where}: minimum_diameter = {minimum:g} m is out of range: valid range is (0, {bore:g}) m, below the "
            f"pipe's diameter{whence}"
        )


def _network_branch(b: Branch) -> tuple:
    return (b.kind, b.upstream, b.downstream, b.settings, b.options)


def _suffix(circuit: Circuit, node: Node) -> str:
    return circuit.strut_by_name(node.strut).suffix


def check(circuit: Circuit) -> None:
    """Refuse a circuit that cannot describe a suspension: a node that no branch reaches, a region of oil
    with no gas (its pistons would be locked), an orifice of a strut with no area to take."""
    used = {b.upstream for b in circuit.branches} | {b.downstream for b in circuit.branches}
    lonely = [n.name for n in circuit.nodes if n.name not in used]
    if lonely:
        raise CircuitError(
            f"{circuit.source}: node {lonely[0]} has no branch: its oil could not move (connect it or remove it)"
        )
    for r in circuit.regions:
        if not r.gases:
            pistons = ", ".join(f"chamber {n}" for n in r.nodes)
            raise CircuitError(
                f"{circuit.source}: region {r.name} ({pistons}) holds no gas: incompressible oil would "
                "lock the pistons that reach it; join it to a strut's chamber 2 or an accumulator"
            )
    area_free = [b for b in circuit.branches if "area" in BRANCH_SETTINGS[b.kind] and "area" not in dict(b.settings)]
    if area_free and not circuit.orifice_area:
        raise CircuitError(
            f"{circuit.source}: branch {area_free[0].name} takes the parameter set's "
            "strut.orifice_area, and the circuit sets no orifice_area for it: give the branch an area"
        )


def _elements(data: dict, source: str, array: str, element: str, kinds: tuple[str, ...]):
    """Each table of the array ``array`` (``branches``, ``links``) as (where it is: the ``element`` and its
    number, the table, its kind), refusing an entry that is not a table or a kind not among ``kinds``."""
    for i, table in enumerate(data.get(array) or []):
        where = f"{source}: {element} {i + 1}"
        if not isinstance(table, dict):
            raise CircuitError(f"{where} must be a table [[{array}]]")
        kind = table.get("kind")
        if kind not in kinds:
            raise CircuitError(f"{where}: unknown kind {kind!r}; valid: {', '.join(kinds)}")
        yield where, table, kind


def load(what: str | Path) -> Circuit:
    """The preset called ``what`` (case-insensitive, :data:`PRESET_ORDER`) or the circuit file at ``what``."""
    text = str(what)
    for name in presets():
        if name.lower() == text.lower():
            return preset(name)
    path = Path(text)
    if not path.suffix == ".toml" and not path.exists():
        raise CircuitError(f"unknown configuration {text!r}; valid: {', '.join(presets())}, or a circuit file (.toml)")
    try:
        content = path.read_text(encoding="utf-8-sig")
    except OSError as err:
        raise CircuitError(f"{path}: cannot read the circuit file: {err.strerror or err}") from None
    except UnicodeDecodeError:
        raise CircuitError(f"{path}: not a UTF-8 text file (a circuit is TOML text)") from None
    return parse(content, str(path))


@cache
def preset(name: str) -> Circuit:
    """The shipped preset ``name`` (exact name, :data:`PRESET_ORDER`)."""
    path = PRESET_FOLDER / f"{name}.toml"
    return parse(path.read_text(encoding="utf-8"), f"preset {name}")


def presets() -> tuple[str, ...]:
    """The names of the shipped presets: the thesis' configurations, the other roll-plane examples, the four-wheel
    circuits."""
    found = sorted(p.stem for p in PRESET_FOLDER.glob("*.toml"))
    ordered = PRESET_ORDER + FOUR_WHEEL_ORDER
    rest = tuple(n for n in found if n not in ordered)
    return tuple(n for n in PRESET_ORDER if n in found) + rest + tuple(n for n in FOUR_WHEEL_ORDER if n in found)
