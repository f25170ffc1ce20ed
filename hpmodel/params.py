"""Parameters of the thesis (Tables 3.1, 3.2 and the text of 3.2-3.3), in SI units.

Every field names its source. Values the thesis leaves unstated carry a
documented default and say so. Parameters are frozen and validated on
construction; they are overridden from a TOML file (``[vehicle]``, ``[fluid]``,
``[strut]``, ``[pipe]``, ``[gas]``, ``[axles]`` tables) or from ``"group.field=value"`` strings.

Examples
--------
>>> p = Parameters().replace({"strut.static_deflection": 0.12})
>>> p.strut.static_deflection
0.12
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

from hpmodel import inputs

__all__ = [
    "Axles",
    "Fluid",
    "Gas",
    "MAX_HEIGHT_TRACKS",
    "names",
    "ParameterError",
    "Parameters",
    "parse_override",
    "Pipe",
    "SETS",
    "Strut",
    "Vehicle",
]


class ParameterError(ValueError):
    """A parameter is unknown or outside its valid range."""


def _field(default, unit: str, source: str, low=0.0, high=math.inf, low_inclusive=False):
    return field(
        default=default,
        metadata={
            "unit": unit,
            "source": source,
            "low": low,
            "high": high,
            "low_inclusive": low_inclusive,
        },
    )


class _Group:
    """Validation shared by the parameter groups."""

    def __post_init__(self):
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            name = f"{self._group}.{f.name}"
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ParameterError(f"{name} must be a number, got {value!r}")
            low, high = f.metadata["low"], f.metadata["high"]
            ok_low = value >= low if f.metadata["low_inclusive"] else value > low
            if not math.isfinite(value) or not ok_low or value > high:
                bracket = "[" if f.metadata["low_inclusive"] else "("
                close = "]" if math.isfinite(high) else ")"
                unit = "" if f.metadata["unit"] == "1" else f" {f.metadata['unit']}"
                raise ParameterError(
                    f"{name} = {value!r}{unit} is out of range: valid range is {bracket}{low}, {high}{close}"
                )

    @classmethod
    def describe(cls) -> list[dict]:
        """One row per field: name, default, unit, source."""
        return [
            {
                "name": f"{cls._group}.{f.name}",
                "default": f.default,
                "unit": f.metadata["unit"],
                "source": f.metadata["source"],
            }
            for f in dataclasses.fields(cls)
        ]


@dataclass(frozen=True)
class Vehicle(_Group):
    """Roll-plane vehicle, Table 3.1 (highway bus of ref. [65])."""

    _group = "vehicle"
    sprung_mass: float = _field(17748.0, "kg", "Table 3.1 m_s")
    unsprung_mass: float = _field(2500.0, "kg", "Table 3.1 m_u")
    sprung_roll_inertia: float = _field(32000.0, "kg m^2", "Table 3.1 I_s")
    unsprung_roll_inertia: float = _field(3050.0, "kg m^2", "Table 3.1 I_u")
    tyre_stiffness: float = _field(3574800.0, "N/m", "Table 3.1 K_tl, K_tr")
    tyre_damping: float = _field(12000.0, "N s/m", "Table 3.1 C_tl, C_tr", low_inclusive=True)
    strut_half_track: float = _field(0.8, "m", "Table 3.1 L_sl, L_sr")
    tyre_half_track: float = _field(1.03, "m", "Table 3.1 L_tl, L_tr")
    roll_centre_height: float = _field(
        1.179,
        "m",
        "Table 3.1 h_2, read as eq 2.5 and the nomenclature read it: the arm from the roll centre "
        "up to the sprung-mass cg",
        low_inclusive=True,
    )
    roll_centre_ground_height: float = _field(
        1.179,
        "m",
        "Table 3.1's own description of h_2 (roll centre above the ground); used by the "
        "roll-centre axis only (vehicle.Assumptions.roll_axis)",
        low_inclusive=True,
    )
    unsprung_cg_height: float = _field(
        0.5,
        "m",
        "not stated; the axle height of a bus on 22.5-inch tyres (their loaded radius, about "
        "0.5 m); used by the roll-centre axis only",
        low_inclusive=True,
    )
    struts_per_side: int = _field(2, "1", "Table 3.1 N_u", high=64)
    tyres_per_side: int = _field(
        2,
        "1",
        "not stated; one tyre of Table 3.1's K_t, C_t under each of the N_u struts of a side (the "
        "masses of Table 3.1 are the whole vehicle's): the unsprung resonances of Tables 4.2 and 4.4 "
        "support it (README, findings)",
        high=64,
    )
    roll_bar_stiffness: float = _field(
        0.0,
        "N m/rad",
        "UC-RB anti-roll bar per strut pair; 0 = Table 3.3's (IC-II's static roll stiffness minus UC's)",
        low_inclusive=True,
        high=1e8,
    )
    gravity: float = _field(9.81, "m/s^2", "not stated; standard value that reproduces Table 3.3")
    lift_off_width: float = _field(
        500.0,
        "N",
        "not stated (beyond the thesis): width of the smooth tyre lift-off law, 0.5 % of "
        "the static load of one side's tyres",
        high=1e5,
    )

    def __post_init__(self):
        super().__post_init__()
        for name in ("struts_per_side", "tyres_per_side"):
            value = getattr(self, name)
            if value != int(value):
                raise ParameterError(f"vehicle.{name} = {value!r} must be a whole number in [1, 64]")


@dataclass(frozen=True)
class Axles(_Group):
    """The roll plane's vehicle (:class:`Vehicle`: its masses, inertias, tracks, struts and tyres are the whole
    vehicle's) on two axles, for the pitch-plane and full vehicles (beyond the thesis, which models one axle)."""

    _group = "axles"
    wheelbase: float = _field(
        6.0, "m", "not stated; a 12 m two-axle highway coach's wheelbase is about 6 m (an estimate)", high=50.0
    )
    front_share: float = _field(
        0.5,
        "1",
        "not stated; share of the sprung weight on the front axle (the cg's place: l_f = (1 - share) wheelbase); "
        "0.5 puts the thesis' axle under both ends, a loaded coach carries more on the rear",
        high=1.0,
    )
    front_unsprung_share: float = _field(
        0.5,
        "1",
        "not stated; share of vehicle.unsprung_mass and vehicle.unsprung_roll_inertia on the front axle",
        high=1.0,
    )
    pitch_inertia: float = _field(
        230000.0,
        "kg m^2",
        "not stated; the sprung mass as a uniform 12 m by 3.5 m box, m_s (12^2 + 3.5^2) / 12 (an estimate)",
        high=1e8,
    )
    yaw_inertia: float = _field(
        220000.0,
        "kg m^2",
        "not stated; the sprung mass as a uniform 12 m by 2.55 m box, m_s (12^2 + 2.55^2) / 12 (an estimate); used "
        "by the roll-centre axis only (axles rolling apart steer the body)",
        high=1e8,
    )
    pitch_centre_height: float = _field(
        1.2,
        "m",
        "not stated; height h_p of the sprung cg above the pitch axis, taken as vehicle.roll_centre_height's "
        "value (1.179 m) rounded: the arm of the braking moment on the springs (no anti-dive geometry)",
        low_inclusive=True,
        high=20.0,
    )

    def __post_init__(self):
        super().__post_init__()
        for name in ("front_share", "front_unsprung_share"):
            if not 0.0 < getattr(self, name) < 1.0:
                raise ParameterError(f"axles.{name} = {getattr(self, name)!r} is out of range: valid range is (0, 1)")


@dataclass(frozen=True)
class Fluid(_Group):
    """Oil and gas, Table 3.1 (fluid properties of ref. [7])."""

    _group = "fluid"
    discharge_coefficient: float = _field(0.7, "1", "Table 3.1 C_d", high=1.0)
    polytropic_index: float = _field(1.38, "1", "Table 3.1 n", low=1.0, high=1.67, low_inclusive=True)
    atmospheric_pressure: float = _field(101325.0, "Pa", "Table 3.1 p_a", low_inclusive=True, high=1e6)
    viscosity: float = _field(0.082, "Pa s", "Table 3.1 mu")
    density: float = _field(912.0, "kg/m^3", "Table 3.1 rho")
    bulk_modulus: float = _field(7e8, "Pa", "section 3.2.1, nominal E (7e7 is the soft case)")
    flow_regularisation_pressure: float = _field(
        1e3,
        "Pa",
        "not stated; width p_eps of the regularised orifice law at zero drop (compressible "
        "struts): below it the flow is laminar-like, above it within p_eps^2/(4 dp^2) of eq 2.8",
        high=1e6,
    )
    vapour_pressure: float = _field(
        2e3,
        "Pa",
        "not stated (beyond the thesis): absolute pressure p_v below which no chamber can go; "
        "a few kPa, the cavitation threshold commonly used for mineral oil",
        low_inclusive=True,
        high=1e6,
    )
    entrained_air: float = _field(
        0.005,
        "1",
        "not stated (beyond the thesis): volume fraction alpha_0 of undissolved air at "
        "atmospheric pressure, 0.5 % (mineral oil in service carries 0.1-1 %); 0 gives the thesis' "
        "constant-E oil",
        low_inclusive=True,
        high=0.999,
    )
    air_polytropic_index: float = _field(
        1.0,
        "1",
        "not stated (beyond the thesis): n_a of the entrained air, 1 = isothermal (small "
        "bubbles exchange heat quickly; the hydraulic tools' default)",
        low=1.0,
        high=1.4,
        low_inclusive=True,
    )
    air_density: float = _field(1.2, "kg/m^3", "air at 20 C and atmospheric pressure (density law only)", high=100.0)
    cavitation_smoothing: float = _field(
        1e4, "Pa", "width eps_c of the smooth cavitation law (the exact law is eps_c = 0)", high=1e6
    )

    def __post_init__(self):
        super().__post_init__()
        _below(
            "fluid.vapour_pressure",
            self.vapour_pressure,
            "fluid.atmospheric_pressure",
            self.atmospheric_pressure,
            "Pa",
            "oil whose vapour pressure is above the atmosphere boils at rest",
        )


@dataclass(frozen=True)
class Strut(_Group):
    """Strut geometry, Table 3.2 and section 3.2.

    ``orifice_area`` is the effective area ``u_2 a_12`` (and ``u_3 a_13`` for UC
    struts, taken equal as eq 2.107 assumes); 0 selects the configuration's
    value from section 3.3 (UC 0.75e-4, IC-I/IC-II 58e-6, IC-IIa 70e-6 m^2).
    """

    _group = "strut"
    main_piston_area: float = _field(0.01434, "m^2", "Table 3.2 A_1")
    annular_area: float = _field(0.0024, "m^2", "Table 3.2 A_3")
    static_deflection: float = _field(0.11, "m", "section 3.2 text after Table 3.4 (x_o)")
    chamber2_oil_volume_type_i: float = _field(
        1.0e-3,
        "m^3",
        "not stated; 1 L, more than type II as section 3.2.1 says; with 0.5 L for type II "
        "it reproduces section 3.2.1's 14.7-16.5 % IC-II/IC-I roll-stiffness gap",
        high=1.0,
    )
    chamber2_oil_volume_type_ii: float = _field(
        0.5e-3, "m^3", "not stated; 0.5 L, less than type I as section 3.2.1 says", high=1.0
    )
    orifice_area: float = _field(0.0, "m^2", "section 3.3; 0 = configuration default", low_inclusive=True, high=1.0)
    chamber1_length: float = _field(
        0.15,
        "m",
        "not stated (x_10 of eq 2.35); half of a 0.3 m stroke, more than the 0.15 m that "
        "empties the gas of a type-I strut",
        high=10.0,
    )
    chamber3_length: float = _field(0.15, "m", "not stated; the annulus over the same half stroke", high=10.0)
    floating_piston_mass: float = _field(
        2.0, "kg", "not stated (m_f of eqs 2.40, 2.46); a 15 mm steel disc of the main-piston bore", high=100.0
    )
    seal_friction: float = _field(
        100.0,
        "N",
        "not stated (F_c of eqs 2.40, 2.46); a typical O-ring on a 135 mm bore at 4 MPa",
        low_inclusive=True,
        high=1e4,
    )
    friction_velocity: float = _field(
        0.01, "m/s", "not stated; width of the regularised seal friction F_c tanh(y'/v_f)", high=1.0
    )
    bump_clearance: float = _field(
        0.10,
        "m",
        "not stated (beyond the thesis): compression at which the bump stop is met; 5 cm "
        "before the gas of a type-I strut would vanish (0.152 m) and chamber 1 empty (0.15 m)",
        high=10.0,
    )
    rebound_clearance: float = _field(
        0.06,
        "m",
        "not stated (beyond the thesis): extension at which the rebound stop is met; before "
        "the 1 L chamber 2 of a type-I strut empties (8.4 cm)",
        high=10.0,
    )
    stop_stiffness: float = _field(
        5e6, "N/m", "not stated (beyond the thesis): tangent stiffness of a fully engaged elastomer stop", high=1e10
    )
    stop_engagement: float = _field(
        0.02, "m", "not stated (beyond the thesis): length over which the stop's stiffness builds up", high=1.0
    )
    stop_damping: float = _field(
        5e3, "N s/m", "not stated (beyond the thesis): damping of a fully engaged stop", low_inclusive=True, high=1e8
    )
    max_pressure: float = _field(
        35e6,
        "Pa",
        "not stated (beyond the thesis): highest static gas pressure of hydro-pneumatic practice "
        "(accumulator and strut ratings of 35 MPa); a design above it is flagged",
        high=1e9,
    )
    piston_stop_volume_fraction: float = _field(
        0.2,
        "1",
        "not stated (beyond the thesis; compressible struts): share of chamber 2's oil left when "
        "the floating piston meets its stop",
        high=0.9,
    )
    piston_stop_stiffness: float = _field(
        2e8,
        "N/m",
        "not stated (beyond the thesis): stiffness of the floating piston's stop, enough to hold "
        "the gas force P_40 A_FP (54 kN) within 2 mm",
        high=1e11,
    )
    piston_stop_engagement: float = _field(
        0.002, "m", "not stated (beyond the thesis): engagement length of the floating piston's stop", high=0.1
    )
    piston_stop_damping: float = _field(
        2e4,
        "N s/m",
        "not stated (beyond the thesis): damping of the floating piston's stop (about half "
        "critical on the 2 kg piston)",
        low_inclusive=True,
        high=1e8,
    )

    def __post_init__(self):
        super().__post_init__()
        _below(
            "strut.annular_area",
            self.annular_area,
            "strut.main_piston_area",
            self.main_piston_area,
            "m^2",
            "the annulus is the main piston less its rod",
        )
        if self.orifice_area:
            _below(
                "strut.orifice_area",
                self.orifice_area,
                "strut.annular_area",
                self.annular_area,
                "m^2",
                "the orifices pass through the piston, whose smaller face is the annulus",
            )

    @property
    def effective_area(self) -> float:
        """Rod area ``A_e = A_1 - A_3`` [m^2] (Table 3.2: 0.01194)."""
        return self.main_piston_area - self.annular_area


@dataclass(frozen=True)
class Pipe(_Group):
    """Interconnecting pipes, Table 3.1 and section 3.4."""

    _group = "pipe"
    diameter: float = _field(0.03, "m", "Table 3.1 D")
    length: float = _field(
        1.539,
        "m",
        "not stated; identified from Table 3.5 (published model, Ipopt least squares, "
        "hpmodel.identification.identify_pipe_length: 1.539 m, standard error 0.0003 m)",
        high=100.0,
    )
    count: int = _field(
        1, "1", "section 2.6, eq 2.112: number J of parallel pipes (1 in the thesis' tables)", high=1000
    )

    def __post_init__(self):
        super().__post_init__()
        if self.count != int(self.count):
            raise ParameterError(f"pipe.count = {self.count!r} must be a whole number in [1, 1000]")


@dataclass(frozen=True)
class Gas(_Group):
    """The gas volumes beyond the thesis' polytropic law (:mod:`hpmodel.gas`: used by the thermal gas laws only)."""

    _group = "gas"
    thermal_time_constant: float = _field(
        7.0,
        "s",
        "not stated (beyond the thesis); estimate m c_v / (h A) of the thesis' static gas (P_40, V_40, 293 K) in a "
        "cylinder of equal diameter and length with h = 100 W/(m^2 K), assumed natural convection; fit it to a "
        "measured loop (hpmodel fit --gas thermal)",
        high=1e4,
    )
    wall_temperature: float = _field(
        293.15,
        "K",
        "not stated; 20 C, the temperature at which the gas is at rest (the range is the real gas's, hpmodel.gas)",
        low=250.0,
        high=400.0,
        low_inclusive=True,
    )


def _below(name: str, value: float, other: str, limit: float, unit: str, why: str) -> None:
    """Refuse ``value`` of ``name`` unless it is below ``limit``, the value of ``other`` (a cross-check:
    each may be in its own range and still impossible beside the other)."""
    if not value < limit:
        raise ParameterError(
            f"{name} = {value:g} {unit} is out of range beside {other} = {limit:g} {unit}: "
            f"valid range is below it ({why})"
        )


#: how far from the vehicle a height may lie, in tyre tracks (a road vehicle is about as tall as it is wide,
#: a tall bus twice)
MAX_HEIGHT_TRACKS = 2.0

#: the shipped parameter sets, by name (``--params NAME``): ``hpmodel/vehicles/NAME.toml``
SETS = {p.stem: p for p in sorted((Path(__file__).parent / "vehicles").glob("*.toml"))}

_GROUPS = {"vehicle": Vehicle, "fluid": Fluid, "strut": Strut, "pipe": Pipe, "gas": Gas, "axles": Axles}


@dataclass(frozen=True)
class Parameters:
    """All model parameters. Defaults reproduce the thesis."""

    vehicle: Vehicle = field(default_factory=Vehicle)
    fluid: Fluid = field(default_factory=Fluid)
    strut: Strut = field(default_factory=Strut)
    pipe: Pipe = field(default_factory=Pipe)
    gas: Gas = field(default_factory=Gas)
    axles: Axles = field(default_factory=Axles)

    def __post_init__(self):
        for name, value in (
            ("strut", self.strut),
            ("pipe", self.pipe),
            ("gas", self.gas),
            ("vehicle", self.vehicle),
            ("fluid", self.fluid),
            ("axles", self.axles),
        ):
            if not isinstance(value, _GROUPS[name]):
                raise ParameterError(f"Parameters.{name} must be a {_GROUPS[name].__name__}, got {value!r}")
        v = self.vehicle
        track = 2 * v.tyre_half_track
        for name in ("roll_centre_height", "roll_centre_ground_height", "unsprung_cg_height"):
            _below(
                f"vehicle.{name}",
                getattr(v, name),
                f"{MAX_HEIGHT_TRACKS:g} tyre tracks (vehicle.tyre_half_track = {v.tyre_half_track:g} m)",
                MAX_HEIGHT_TRACKS * track,
                "m",
                "far outside the vehicle",
            )

    def replace(self, overrides: dict[str, float]) -> "Parameters":
        """Return a copy with ``{"group.field": value}`` overrides applied and validated."""
        grouped: dict[str, dict[str, float]] = {}
        for key, value in inputs.mapping(overrides, "overrides", ParameterError).items():
            group, _, name = key.partition(".")
            if group not in _GROUPS or name not in {f.name for f in dataclasses.fields(_GROUPS[group])}:
                raise ParameterError(f"unknown parameter {key!r}; valid names: {', '.join(names())}")
            grouped.setdefault(group, {})[name] = value
        return dataclasses.replace(
            self, **{g: dataclasses.replace(getattr(self, g), **vals) for g, vals in grouped.items()}
        )

    @classmethod
    def from_toml(cls, path: str | Path) -> "Parameters":
        """Thesis defaults overridden by the tables of the TOML file ``path`` (:func:`hpmodel.inputs.read_toml`), or
        of the shipped parameter set of that name (:data:`SETS`: ``passenger-car``); every error names the file."""
        if str(path) in SETS:
            path = SETS[str(path)]
        if not Path(path).is_file():
            raise ParameterError(f"{path}: no such parameter file (the shipped sets: {', '.join(SETS)})")
        try:
            data = inputs.read_toml(path)
        except inputs.InputError as err:
            raise ParameterError(str(err)) from None
        flat = {}
        for group, table in data.items():
            if not isinstance(table, dict):
                raise ParameterError(f"{path}: top-level key {group!r} must be a table [{group}]")
            flat.update({f"{group}.{k}": v for k, v in table.items()})
        try:
            return cls().replace(flat)
        except ParameterError as err:
            raise ParameterError(f"{path}: {err}") from None

    def as_dict(self) -> dict[str, float]:
        """Flat ``{"group.field": value}`` view."""
        return {
            f"{g}.{f.name}": getattr(getattr(self, g), f.name) for g in _GROUPS for f in dataclasses.fields(_GROUPS[g])
        }

    def value(self, name: str) -> float:
        """The value of parameter ``name`` (``"group.field"``)."""
        group, _, field_name = name.partition(".")
        return getattr(getattr(self, group), field_name)


def names() -> list[str]:
    """All valid ``group.field`` parameter names."""
    return [row["name"] for cls in _GROUPS.values() for row in cls.describe()]


def parse_override(text: str) -> tuple[str, float]:
    """Parse ``"group.field=value"`` into ``(name, float)``, the value strictly
    (:func:`hpmodel.inputs.parse_number`: ``1_5`` is not 15)."""
    key, sep, value = text.partition("=")
    if not sep:
        raise ParameterError(f"override {text!r} must look like group.field=value")
    return key.strip(), inputs.parse_number(value, f"override {text!r}", ParameterError)
