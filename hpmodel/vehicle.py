"""The roll-plane vehicle with its suspension as one CasADi system (section 2.3 with 2.4-2.6, 3.3).

The generated ``suspension_motion`` gives the strut compressions and velocities of the vehicle
coordinates; the suspension (:class:`hpmodel.suspension.Suspension`: the circuit's fluid model in the
chosen model) gives the strut forces; the generated ``vehicle_dynamics`` (eqs 2.1-2.5 as derived,
``derive/vehicle.py``) gives the accelerations. Composed symbolically they form the state equation ``X' = f(t, X)`` with
``X = (q, q')``, ``q = (x_s, theta_s, x_u, theta_u)``; CasADi differentiates it exactly (AD)
for the integrator's Jacobian and for :func:`linearise`. The printed eqs 2.3-2.4 are not used:
their tyre and strut terms break the mirror symmetry of a symmetric vehicle (errata 2.3, 2.4).

Assumptions the thesis leaves open (:class:`Assumptions`):

* ``count_struts``: the side force is ``N_u`` times the strut force (``N_u = 2`` struts per
  side, Table 3.1; the anti-roll bar likewise acts ``N_u`` times the per-pair bar of Table 3.3).
  ``False`` applies one strut's force per side, as a per-pair reading of chapter 4 would.
* ``gravity_roll_moment``: eq 2.5's ``m_s h_2 g theta_s`` term. ``False`` drops it.
* ``roll_axis``: ``"cg"``, the thesis' bodies rolling about their own cg (section 2.3), or
  ``"roll_centre"``, the sprung mass held laterally at a roll centre ``h_2`` below its cg
  (``vehicle.roll_centre_height``) and ``h_r`` above the ground (``vehicle.roll_centre_ground_height``)
  carried by the unsprung mass (cg ``h_u`` above the ground, ``vehicle.unsprung_cg_height``),
  derived in ``derive/vehicle.py`` (generated ``vehicle_dynamics_roll_centre``).

The first two default to ``True``, the physically complete model, the axis to the thesis' ``"cg"``
(docs/findings.md: which reading reproduces chapter 4).

Lumping (Table 3.1's masses and inertias are the whole vehicle's): each side carries
``vehicle.struts_per_side`` struts and ``vehicle.tyres_per_side`` tyres of Table 3.1's ``K_t, C_t``
(default one under each strut, the reading Tables 4.2 and 4.4 support), and UC-RB one anti-roll bar
of Table 3.3's per-pair stiffness per strut pair.

Physical limits beyond the thesis (also :class:`Assumptions`, each on by default, off for the
thesis' own set):

* ``end_stops``: bump and rebound stops on every strut (generated ``end_stops``, a progressive
  elastomer law met at ``strut.bump_clearance`` and ``strut.rebound_clearance``); their elastic
  energy enters the energy series. Compressible struts also get the floating piston's stop
  (``strut.piston_stop_*``, ``derive/compressible.py``).
* ``tyre_lift_off``: tyres that cannot pull the road (generated ``tyres``, output ``contact``).

The suspension's own states (compressible struts; the volumes a circuit's links pass) follow the
vehicle's, and its algebraic variables (the damping valve's drops; the links' flows) make the system a DAE
of index 1, integrated by IDAS (:mod:`hpmodel.suspension`). Equilibrium, linearisation and modes are
in :mod:`hpmodel.analysis`.

``free`` leaves strut parameters symbolic (the vector ``P``) so that one integrator serves a
sweep over designs (:func:`hpmodel.simulation.sweep`; :data:`hpmodel.suspension.FREE`).
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, NamedTuple

import casadi as ca
import numpy as np

from hpmodel import inputs, metrics, statics, valves
from hpmodel import model as hm
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters
from hpmodel.suspension import Suspension, SuspensionError

if TYPE_CHECKING:
    from hpmodel.excitation import Excitation

__all__ = [
    "Assumptions",
    "axle_values",
    "FULL_COORDINATES",
    "Mechanics",
    "COORDINATES",
    "dynamics_name",
    "Functions",
    "MIN_VOLUME_FRACTION",
    "RATES",
    "RIDE_FILTERS",
    "ROLL_AXES",
    "STATE_SCALE",
    "STATES",
    "static_tyre_load",
    "THESIS",
    "vehicle_values",
    "VehicleError",
    "VEHICLES",
    "VehicleSystem",
]

COORDINATES = ("x_s", "theta_s", "x_u", "theta_u")
RATES = ("xd_s", "thetad_s", "xd_u", "thetad_u")
STATES = COORDINATES + RATES
#: typical magnitudes of the states, for the integrator's scaled tolerances [m, rad, m/s, rad/s]
STATE_SCALE = (0.05, 0.05, 0.01, 0.01, 0.5, 0.5, 0.5, 0.5)
#: ride filters (``ride_filters=True``) of the roll plane: weighting and the acceleration it weights (ISO 2631-1,
#: :mod:`hpmodel.metrics`)
RIDE_FILTERS = (("Wk", "xdd_s"), ("We", "thetadd_s"))


@dataclass(frozen=True)
class Mechanics:
    """A vehicle model: its coordinates, the circuit plane it takes, its corners and its generated functions."""

    name: str
    #: the plane of the circuits it takes (:data:`hpmodel.circuit.PLANES`)
    plane: str
    coordinates: tuple[str, ...]
    #: the corners' suffixes, in the plane's order
    corners: tuple[str, ...]
    #: ride filters: (weighting, weighted acceleration)
    ride_filters: tuple[tuple[str, str], ...]
    #: the generated dynamics about the cg axis (another roll axis's: :func:`dynamics_name`)
    dynamics: str
    description: str

    @property
    def rates(self) -> tuple[str, ...]:
        """Names of the coordinates' rates (``xd_s``, ``thetad_s``, ...)."""
        return tuple(c.replace("_", "d_", 1) for c in self.coordinates)

    @property
    def accelerations(self) -> tuple[str, ...]:
        """Names of the coordinates' accelerations (``xdd_s``, ...), the outputs of the dynamics."""
        return tuple(c.replace("_", "dd_", 1) for c in self.coordinates)

    @property
    def states(self) -> tuple[str, ...]:
        """The vehicle's states: coordinates and rates."""
        return self.coordinates + self.rates

    @property
    def scale(self) -> tuple[float, ...]:
        """Typical magnitudes of the states [m, rad; m/s, rad/s]: the body's 0.05, an axle's 0.01, every rate 0.5."""
        return tuple(0.05 if c.endswith("_s") else 0.01 for c in self.coordinates) + (0.5,) * len(self.coordinates)

    @property
    def two_axles(self) -> bool:
        """Whether the model has two axles (pitch plane, full vehicle)."""
        return self.plane == "full"


#: the full vehicle's coordinates (``derive/full_vehicle.py``): the body's bounce, roll, pitch; each axle's bounce, roll
FULL_COORDINATES = ("x_s", "theta_s", "phi_s", "x_uf", "theta_uf", "x_ur", "theta_ur")
#: vehicle models by name (``--vehicle``)
VEHICLES = {
    "roll-plane": Mechanics(
        "roll-plane",
        "roll",
        COORDINATES,
        ("l", "r"),
        RIDE_FILTERS,
        "vehicle_dynamics",
        "the thesis' 4-DOF roll plane (section 2.3): bounce and roll of the body and of one axle",
    ),
    "pitch-plane": Mechanics(
        "pitch-plane",
        "full",
        ("x_s", "phi_s", "x_uf", "x_ur"),
        ("fl", "fr", "rl", "rr"),
        (("Wk", "xdd_s"), ("We", "phidd_s")),
        "vehicle_dynamics_pitch",
        "bounce and pitch of the body, bounce of each axle: the full vehicle with left and right moving together",
    ),
    "full": Mechanics(
        "full",
        "full",
        FULL_COORDINATES,
        ("fl", "fr", "rl", "rr"),
        (("Wk", "xdd_s"), ("We", "thetadd_s"), ("We", "phidd_s")),
        "vehicle_dynamics_full",
        "the 7-DOF full vehicle: bounce, roll and pitch of the body, bounce and roll of each axle",
    ),
}
#: roll axes of :class:`Assumptions` (``derive/vehicle.py``, ``ROLL_AXES``)
ROLL_AXES = ("cg", "roll_centre")
#: the simulation stops when a gas or oil volume falls below this fraction of its static value
MIN_VOLUME_FRACTION = 0.05

#: a vehicle that cannot be built is a suspension that cannot be (one error for both)
VehicleError = SuspensionError


@dataclass(frozen=True)
class Assumptions:
    """Readings of chapter 4 the thesis does not state (module docstring)."""

    count_struts: bool = True
    gravity_roll_moment: bool = True
    end_stops: bool = True
    tyre_lift_off: bool = True
    roll_axis: str = "cg"

    def __post_init__(self):
        for name in ("count_struts", "gravity_roll_moment", "end_stops", "tyre_lift_off"):
            inputs.flag(getattr(self, name), f"Assumptions.{name}", VehicleError)
        inputs.choice(self.roll_axis, "roll axis", ROLL_AXES, VehicleError)


#: the thesis' own assumption set, under which its values are reproduced: struts without stops, tyres
#: that never leave the road (the readings of chapter 4 as the defaults)
THESIS = Assumptions(end_stops=False, tyre_lift_off=False)


def _side_count(params: Parameters, assumptions: Assumptions) -> float:
    return float(params.vehicle.struts_per_side) if assumptions.count_struts else 1.0


def _corner_count(params: Parameters, assumptions: Assumptions) -> float:
    """Struts per corner of a two-axle vehicle: a side's ``N_u`` over its two axles."""
    return params.vehicle.struts_per_side / 2 if assumptions.count_struts else 1.0


def _axle_bars(config: Circuit, params: Parameters, model: str) -> dict[str, float]:
    """The anti-roll bar of each axle of a four-wheel circuit [N m/rad per strut pair] (0 where it has none)."""
    bars = {"f": 0.0, "r": 0.0}
    for link in config.links:
        axles = {corner.split("_")[0][0] for corner in link.corners}
        sides = {corner.split("_")[1] for corner in link.corners}
        if len(axles) != 1 or len(sides) != 2:
            raise VehicleError(
                f"{config.source}: the anti-roll bar {link.name} joins {' and '.join(link.corners)}; on the two-axle "
                "vehicles a bar joins the left and right corners of one axle"
            )
        bars[axles.pop()] = statics.bar(config, params, model)
    return bars


def axle_values(config: Circuit, params: Parameters, model: str, assumptions: Assumptions = Assumptions()) -> dict:
    """Symbol values of the two-axle vehicle's generated functions (``derive/full_vehicle.py``): the roll plane's
    vehicle (whole-vehicle masses, inertias, counts) split over the axles by ``axles.front_share`` (the sprung
    weight) and ``axles.front_unsprung_share``; each corner carries half a side's struts and tyres."""
    v, a = params.vehicle, params.axles
    for name in ("struts_per_side", "tyres_per_side"):
        if getattr(v, name) % 2:
            raise VehicleError(
                f"vehicle.{name} = {getattr(v, name)} must be even on the two-axle vehicles (half of a side's on "
                "each axle)"
            )
    share = {"f": a.front_share, "r": 1 - a.front_share}
    unsprung = {"f": a.front_unsprung_share, "r": 1 - a.front_unsprung_share}
    tyres = v.tyres_per_side / 2
    bars = _axle_bars(config, params, model)
    count = _corner_count(params, assumptions)
    out = {
        "m_s": v.sprung_mass,
        "I_s": v.sprung_roll_inertia,
        "I_p": a.pitch_inertia,
        "L_s": v.strut_half_track,
        "L_t": v.tyre_half_track,
        "l_f": share["r"] * a.wheelbase,
        "l_r": share["f"] * a.wheelbase,
        "h_2": v.roll_centre_height,
        "h_p": a.pitch_centre_height,
        "g": v.gravity if assumptions.gravity_roll_moment else 0.0,
        "w_t": v.lift_off_width / 2,
        "h_rf": v.roll_centre_ground_height,
        "h_rr": v.roll_centre_ground_height,
        "h_u": v.unsprung_cg_height,
        "I_z": a.yaw_inertia,
    }
    for axle in "fr":
        out.update(
            {
                f"m_u{axle}": unsprung[axle] * v.unsprung_mass,
                f"I_u{axle}": unsprung[axle] * v.unsprung_roll_inertia,
                f"K_t{axle}": tyres * v.tyre_stiffness,
                f"C_t{axle}": tyres * v.tyre_damping,
                f"K_e{axle}": count * bars[axle],
                f"W_t{axle}": (share[axle] * v.sprung_mass + unsprung[axle] * v.unsprung_mass) * v.gravity / 2,
            }
        )
    return out


def _chamber_order(label: str, corners: tuple[str, ...] = ("l", "r")) -> tuple:
    """Chamber pressures chamber by chamber across the corners (``P_1l, P_1r, P_2l, ...``), then the other nodes'."""
    strut = label[:2] == "P_" and label[2:3] in ("1", "2", "3") and label[3:] in corners
    return (0, label[2], corners.index(label[3:])) if strut else (1, "", 0)


def vehicle_values(
    config: Circuit, params: Parameters, model: str, assumptions: Assumptions = Assumptions()
) -> dict[str, float]:
    """Symbol values of ``vehicle_dynamics`` (Table 3.1; bar of Table 3.3 for UC-RB)."""
    v = params.vehicle
    bar = statics.bar(config, params, model)
    return {
        "m_s": v.sprung_mass,
        "I_s": v.sprung_roll_inertia,
        "m_u": v.unsprung_mass,
        "I_u": v.unsprung_roll_inertia,
        "K_t": v.tyres_per_side * v.tyre_stiffness,
        "C_t": v.tyres_per_side * v.tyre_damping,
        "L_s": v.strut_half_track,
        "L_t": v.tyre_half_track,
        "h_2": v.roll_centre_height,
        "h_r": v.roll_centre_ground_height,
        "h_u": v.unsprung_cg_height,
        "K_e": _side_count(params, assumptions) * bar,
        "g": v.gravity if assumptions.gravity_roll_moment else 0.0,
        "W_t": static_tyre_load(params),
        "w_t": v.lift_off_width,
    }


def dynamics_name(assumptions: Assumptions, vehicle: str = "roll-plane") -> str:
    """The generated dynamics of the vehicle model ``vehicle`` (:data:`VEHICLES`) on the assumptions' roll axis."""
    base = VEHICLES[vehicle].dynamics
    return base if assumptions.roll_axis == "cg" else f"{base}_{assumptions.roll_axis}"


def static_tyre_load(params: Parameters) -> float:
    """Static load [N] on the tyres of one side: half the weight of sprung and unsprung masses."""
    v = params.vehicle
    return (v.sprung_mass + v.unsprung_mass) * v.gravity / 2


class Functions(NamedTuple):
    """What :meth:`VehicleSystem.functions` builds for one excitation."""

    dae: dict
    outputs: ca.Function
    output_names: list
    volumes: tuple  # (offset, matrix): volumes and strut compressions = offset + matrix @ X
    volume_names: list
    #: the offset of ``volumes`` as a function of the free parameters ``P`` (a free static deflection
    #: moves the static gas volume; the matrix never depends on them)
    volume_offset: ca.Function


@dataclass(frozen=True)
class VehicleSystem:
    """The state equation of one circuit, model, valve and set of assumptions: the roll-plane vehicle's
    mechanics with the suspension of :class:`hpmodel.suspension.Suspension`."""

    config: Circuit
    params: Parameters
    model: str = "derived"
    valve: valves.Valve | None = None
    assumptions: Assumptions = Assumptions()
    compressible: bool = False
    #: parameters (names of :data:`hpmodel.suspension.FREE`) left as the parameter vector ``P`` of the state
    #: equation, for sweeps; their values in ``params`` are the nominal ones
    free: tuple[str, ...] = ()
    #: append the ISO 2631-1 filters of :data:`RIDE_FILTERS` to the state equation (outputs
    #: ``xdd_s_Wk``, ``thetadd_s_We``: the weighted sprung accelerations, :mod:`hpmodel.metrics`)
    ride_filters: bool = False
    #: the gas law of the suspension (:data:`hpmodel.gas.LAWS`; a thermal gas adds a temperature state per gas volume)
    gas: str = "polytropic"
    #: the vehicle model (:data:`VEHICLES`): the thesis' roll plane, or the pitch plane or full vehicle of a
    #: four-wheel circuit; None: the one its circuit's plane takes (roll-plane, or full for a four-wheel circuit)
    vehicle: str | None = None
    #: values in place of the circuit file's own (:attr:`hpmodel.suspension.Suspension.settings`)
    settings: tuple[tuple[str, float], ...] = ()

    def __post_init__(self):
        inputs.model_arguments(self.config, self.params, self.model, self.valve, VehicleError)
        if isinstance(self.config, str):
            raise VehicleError(f"config must be a circuit (configs.get({self.config!r})), got {self.config!r}")
        if self.vehicle is None:
            object.__setattr__(self, "vehicle", "full" if self.config.plane == "full" else "roll-plane")
        inputs.choice(self.vehicle, "vehicle", tuple(VEHICLES), VehicleError)
        plane = self.mechanics.plane
        if self.config.plane != plane:
            wanted = (
                'a four-wheel circuit (plane = "full", e.g. full-UC)' if plane == "full" else "a roll-plane circuit"
            )
            fits = "--vehicle full or pitch-plane" if self.config.plane == "full" else "--vehicle roll-plane"
            raise VehicleError(
                f"the {self.vehicle} vehicle takes {wanted}; {self.config.name} is a {self.config.plane}-plane "
                f"circuit ({fits})"
            )
        if self.mechanics.two_axles:
            if self.assumptions.roll_axis != "cg" and self.vehicle == "pitch-plane":
                raise VehicleError(
                    f"the pitch plane's rolls are locked: roll axis {self.assumptions.roll_axis!r} moves nothing in "
                    "it (--vehicle full, or the cg axis)"
                )
            if self.valve is not None:
                raise VehicleError(
                    "the thesis' valves solved at run time are written for its roll-plane pair; on a four-wheel "
                    "circuit put the valve in the file as a branch (damping_valve, normally_open_valve)"
                )
            axle_values(self.config, self.params, self.model, self.assumptions)  # refuses what cannot be split
        inputs.instance(self.assumptions, "assumptions", Assumptions, VehicleError, "vehicle.Assumptions(...)")
        inputs.flag(self.compressible, "compressible", VehicleError)
        inputs.flag(self.ride_filters, "ride_filters", VehicleError)
        if not isinstance(self.free, tuple) or not all(isinstance(n, str) for n in self.free):
            raise VehicleError(f"free must be a tuple of parameter names, got {self.free!r}")
        _ = self.suspension  # built now, so that the suspension's own checks refuse bad input here

    @property
    def mechanics(self) -> Mechanics:
        """The vehicle model (:data:`VEHICLES`)."""
        return VEHICLES[self.vehicle]

    @cached_property
    def suspension(self) -> Suspension:
        """The circuit's fluid model in this system's model, valve, oil and free parameters."""
        return Suspension(
            self.config,
            self.params,
            self.model,
            self.valve,
            self.compressible,
            self.free,
            piston_stops=self.assumptions.end_stops,
            gas=self.gas,
            settings=self.settings,
        )

    @property
    def _values(self) -> dict[str, float]:
        return self.suspension.values

    @property
    def forces_name(self) -> str:
        """Name of the generated strut-force function of the suspension's circuit."""
        return self.suspension.forces_name

    @property
    def free_symbols(self) -> ca.SX:
        """The parameter vector ``P`` of the state equation (one entry per name in ``free``)."""
        return self.suspension.free_symbols

    @property
    def free_values(self) -> list[float]:
        """Nominal values of ``free`` (:attr:`hpmodel.suspension.Suspension.free_values`)."""
        return self.suspension.free_values

    def with_design(self, design: dict[str, float]) -> "VehicleSystem":
        """Copy of this system with the values of ``design`` (names of :data:`hpmodel.suspension.FREE` -> value) in its
        parameters and valve, none of them free (:meth:`hpmodel.suspension.Suspension.with_design`)."""
        s = self.suspension.with_design(design)
        return dataclasses.replace(self, params=s.params, valve=s.valve, free=(), settings=s.settings)

    @property
    def algebraic(self) -> tuple[str, ...]:
        """Names of the algebraic variables (the suspension's)."""
        return self.suspension.algebraic

    @property
    def states(self) -> tuple[str, ...]:
        """Names of the differential states: the vehicle's, the suspension's, the ride filters'."""
        return self.mechanics.states + self.suspension.states + self._filter_states

    @property
    def scale(self) -> tuple[float, ...]:
        """Typical magnitude of each state (the integrator's tolerances apply to state / scale)."""
        return self.mechanics.scale + self.suspension.scale + (1.0,) * len(self._filter_states)

    @property
    def _filter_states(self) -> tuple[str, ...]:
        """States of the ride filters (scaled to the magnitude of their input, :func:`metrics.state_space`)."""
        if not self.ride_filters:
            return ()
        return tuple(
            f"{signal}_{w}_{i}"
            for w, signal in self.mechanics.ride_filters
            for i in range(metrics.state_space(w).order)
        )

    @cached_property
    def expressions(self) -> dict:
        """Symbols ``t``, ``X``, ``Z`` and the expressions ``ode``, ``alg`` and named outputs."""
        t = ca.SX.sym("t")
        X = ca.SX.sym("X", len(self.states))
        Z = ca.SX.sym("Z", len(self.algebraic))
        n, n_strut = len(self.mechanics.coordinates), len(self.suspension.states)
        q, qd, S, W = X[:n], X[n : 2 * n], X[2 * n : 2 * n + n_strut], X[2 * n + n_strut :]
        exc = self._excitation_symbols
        corners = self.mechanics.corners
        body = self._axles(q, qd, exc) if self.mechanics.two_axles else self._roll_plane(q, qd, exc)
        x, v, tyre, linear = body["x"], body["v"], body["tyre"], body["linear"]
        accel = ca.SX.sym("a_strut", len(corners))  # the struts' compression accelerations (the oil's inertia)
        out = self.suspension.output(x, v, S, Z, accel)
        stop_p = hm.vector("common", "end_stops", "p", self._values)
        stops = [
            hm.function("common", "end_stops")(x=x[i : i + 2], v=v[i : i + 2], p=stop_p)
            for i in range(0, len(corners), 2)
        ]
        stop = ca.vertcat(*[st["F"] for st in stops]) if self.assumptions.end_stops else ca.DM.zeros(len(corners))
        count = self.strut_count
        corner_force = count * (out.force + stop)
        dyn = body["dynamics"](corner_force)
        if ca.depends_on(corner_force, accel):
            resolved = _added_mass(dyn, corner_force, accel, q, qd, v)
            dyn = {**dyn, "qdd": resolved["qdd"]}
            corner_force = ca.substitute(corner_force, accel, resolved["a"])
            out = _substituted(out, accel, resolved["a"])
        rows = {name: dyn["qdd"][i] for i, name in enumerate(self.mechanics.accelerations)}
        for i, c in enumerate(corners):
            rows.update(
                {
                    f"x_{c}": x[i],
                    f"v_{c}": v[i],
                    f"F_{c}": corner_force[i],
                    f"F_t{c}": tyre[i],
                    f"tyre_load_{c}": self.static_tyre_loads[i] + tyre[i],
                    f"tyre_load_linear_{c}": self.static_tyre_loads[i] + linear[i],
                    f"F_stop_{c}": stop[i],
                    **{k: out.gas[k] for k in (f"V_4{c}",) if k in out.gas},
                }
            )
        rows.update(out.gas)  # the accumulators' after the struts'
        rows.update(sorted(out.pressure.items(), key=lambda kv: _chamber_order(kv[0], corners)))
        if out.seat is not None:
            rows.update({f"F_seat_{c}": out.seat[i] for i, c in enumerate(corners)})
        rows.update(out.oil)
        if out.energy is not None:
            stop_energy = sum(st["energy"] for st in stops) if self.assumptions.end_stops else 0
            rows["energy"] = ca.sum1(dyn["energy"]) + count * (out.energy + stop_energy)
        filter_rate, start = [], 0
        for weighting, signal in self.mechanics.ride_filters if self.ride_filters else ():
            order = metrics.state_space(weighting).order
            rate, rows[f"{signal}_{weighting}"] = metrics.filter_expressions(
                weighting, rows[signal], W[start : start + order]
            )
            filter_rate.append(rate)
            start += order
        ode = ca.vertcat(qd, dyn["qdd"], out.rate, *filter_rate)
        return {
            "t": t,
            "X": X,
            "Z": Z,
            "P": self.free_symbols,
            "ode": ode,
            "alg": out.residual,
            "outputs": rows,
            "excitation": exc,
        }

    def _roll_plane(self, q, qd, exc) -> dict:
        """The roll plane's mechanics (``derive/vehicle.py``): strut motion, tyres, and the dynamics of side forces."""
        vals = vehicle_values(self.config, self.params, self.model, self.assumptions)
        if "vehicle.roll_bar_stiffness" in self.free:
            vals["K_e"] = _side_count(self.params, self.assumptions) * self.suspension.free_symbol(
                "vehicle.roll_bar_stiffness"
            )
        dynamics = dynamics_name(self.assumptions)
        vp = hm.symbolic_vector("common", dynamics, "p", vals)
        motion = hm.function("common", "suspension_motion")(
            q=q, qd=qd, p=hm.vector("common", "suspension_motion", "p", vals)
        )
        tyres = hm.function("common", "tyres")(q=q, qd=qd, road=exc["road"], p=hm.vector("common", "tyres", "p", vals))
        tyre = self._tyre_choice(tyres)
        return {
            "x": motion["x"],
            "v": motion["v"],
            "tyre": tyre,
            "linear": tyres["linear"],
            "dynamics": lambda F: hm.function("common", dynamics)(
                q=q, qd=qd, road=exc["road"], F=F, F_t=tyre, a_y=exc["a_y"], p=vp
            ),
        }

    def _tyre_choice(self, tyres: dict):
        """The tyre forces of the assumptions: tyres that cannot pull the road, or the thesis' linear ones."""
        return tyres["contact"] if self.assumptions.tyre_lift_off else tyres["linear"]

    @property
    def strut_count(self) -> float:
        """The struts whose force acts at each side (roll plane: ``N_u``) or corner (two axles: half a side's); one
        where the assumptions apply one strut's force (``count_struts=False``)."""
        if self.mechanics.two_axles:
            return _corner_count(self.params, self.assumptions)
        return _side_count(self.params, self.assumptions)

    @cached_property
    def static_tyre_loads(self) -> list[float]:
        """The static load [N] on the tyres of each side (roll plane) or corner (two axles)."""
        if not self.mechanics.two_axles:
            return [static_tyre_load(self.params)] * 2
        vals = axle_values(self.config, self.params, self.model, self.assumptions)
        return [vals["W_tf"]] * 2 + [vals["W_tr"]] * 2

    def _axles(self, q, qd, exc) -> dict:
        """The two-axle mechanics (``derive/full_vehicle.py``); the pitch plane's coordinates enter the full vehicle's
        motion and tyres with the rolls at zero."""
        vals = axle_values(self.config, self.params, self.model, self.assumptions)
        if "vehicle.roll_bar_stiffness" in self.free:
            bar = _corner_count(self.params, self.assumptions) * self.suspension.free_symbol(
                "vehicle.roll_bar_stiffness"
            )
            vals.update({f"K_e{a}": bar for a in "fr" if vals[f"K_e{a}"]})
        full = FULL_COORDINATES
        index = [self.mechanics.coordinates.index(c) if c in self.mechanics.coordinates else None for c in full]
        q7 = ca.vertcat(*[q[i] if i is not None else 0 for i in index])
        qd7 = ca.vertcat(*[qd[i] if i is not None else 0 for i in index])
        motion = hm.function("full", "full_motion")(q=q7, qd=qd7, p=hm.vector("full", "full_motion", "p", vals))
        tyres = hm.function("full", "full_tyres")(
            q=q7, qd=qd7, road=exc["road"], p=hm.vector("full", "full_tyres", "p", vals)
        )
        dynamics = dynamics_name(self.assumptions, self.vehicle)
        vp = hm.symbolic_vector("full", dynamics, "p", vals)
        tyre = self._tyre_choice(tyres)
        return {
            "x": motion["x"],
            "v": motion["v"],
            "tyre": tyre,
            "linear": tyres["linear"],
            "dynamics": lambda F: hm.function("full", dynamics)(
                q=q,
                qd=qd,
                road=exc["road"],
                F=F,
                F_t=tyre,
                a=ca.vertcat(exc["a_y"], exc["a_x"]),
                p=vp,
            ),
        }

    @cached_property
    def _excitation_symbols(self) -> dict:
        tracks = 2 * len(self.mechanics.corners)
        return {"road": ca.SX.sym("road", tracks), "a_y": ca.SX.sym("a_y"), "a_x": ca.SX.sym("a_x")}

    def axle_delay(self, excitation: Excitation) -> float:
        """Time [s] the rear axle meets the road after the front: ``axles.wheelbase`` over the excitation's speed (0
        for an input without one, a four-post rig's)."""
        return 0.0 if excitation.speed is None else self.params.axles.wheelbase / excitation.speed

    @property
    def road_names(self) -> tuple[str, ...]:
        """The road inputs under the tyres (``x_ol``, ``x_or``; ``x_ofl``, ... on two axles)."""
        return tuple(f"x_o{c}" for c in self.mechanics.corners)

    @property
    def output_names(self) -> list[str]:
        """Names of the output rows of :meth:`functions`, whatever the excitation (the inputs last: the road under
        each tyre, ``a_y`` and, on two axles, ``a_x``)."""
        return [*self.expressions["outputs"], *self.road_names, "a_y", *(("a_x",) if self.mechanics.two_axles else ())]

    def functions(self, excitation: Excitation) -> "Functions":
        """The DAE with ``excitation`` inserted, and its outputs: the outputs function gives one
        row per name (accelerations, strut motions and forces, tyre forces, volumes, energy,
        inputs). The gas and oil volumes and the strut compressions (the range checks of a run)
        are affine in the states by continuity: ``volumes`` holds their offset and matrix."""
        return _functions(self, excitation)

    @cached_property
    def equilibrium(self) -> np.ndarray:
        """Static state ``X`` with still road and no lateral acceleration (:func:`hpmodel.analysis.static_state`).
        Zero in the derived model; the published forces carry a static offset ``P_a A_e`` (errata 2.14, 2.24), so
        its equilibrium sits slightly extended. Compressible struts start from their nominal state: every oil
        pressure at its region's static pressure, pistons at 0."""
        if self.compressible:
            vehicle = [0.0] * len(self.mechanics.states)
            return np.array(vehicle + self.suspension.equilibrium + [0.0] * len(self._filter_states))
        from hpmodel import analysis

        return analysis.static_state(self)


def _substituted(out, symbol: ca.SX, value: ca.SX):
    """The suspension's output ``out`` with ``value`` in place of ``symbol`` in every expression it holds."""

    def put(item):
        if isinstance(item, dict):
            return {k: put(e) for k, e in item.items()}
        return item if item is None else ca.substitute(item, symbol, value)

    return type(out)(*(put(item) for item in out))


def _added_mass(dyn: dict, force: ca.SX, accel: ca.SX, q: ca.SX, qd: ca.SX, v: ca.SX) -> dict:
    """The accelerations where the side forces ``force`` are linear in the struts' compression accelerations
    ``accel`` (the oil's inertia: ``F = F_0 + M_a a``, an added mass). The vehicle's equations are linear in the
    forces, so ``qdd = qdd_0 + G a`` with ``G = dqdd/da``; with ``a = (dv/dq) qd + (dv/dqd) qdd`` of the struts'
    velocities ``v(q, qd)``, ``(I - G dv/dqd) qdd = qdd_0 + G (dv/dq) qd``. Returns ``qdd`` and ``a``."""
    qdd = dyn["qdd"]
    if ca.depends_on(ca.jacobian(force, accel), accel):
        raise VehicleError("the strut forces are expected to be linear in the struts' accelerations (oil inertia)")
    gain = ca.jacobian(qdd, accel)
    at_rest = ca.substitute(qdd, accel, ca.DM.zeros(accel.numel()))
    slope, bias = ca.jacobian(v, qd), ca.jtimes(v, q, qd)
    solved = ca.solve(ca.SX.eye(qdd.numel()) - gain @ slope, at_rest + gain @ bias)
    return {"qdd": solved, "a": bias + slope @ solved}


@functools.lru_cache(maxsize=16)
def _functions(system: VehicleSystem, excitation) -> Functions:
    """:meth:`VehicleSystem.functions`, cached per system and excitation (equal systems share them)."""
    e = system.expressions
    t = e["t"]
    two_axles = system.mechanics.two_axles
    if excitation.two_axles and not two_axles:
        raise VehicleError(
            f"the {excitation.label} needs two axles (--vehicle full or pitch-plane, a four-wheel circuit)"
        )
    road = ca.vertcat(*(excitation.corners(t, system.axle_delay(excitation)) if two_axles else excitation.road(t)))
    a_y, a_x = excitation.lateral(t), excitation.longitudinal(t)
    symbols, values = e["excitation"], {"road": road, "a_y": a_y, "a_x": a_x}
    sub = lambda expr: ca.substitute([expr], [symbols[k] for k in values], [ca.vertcat(values[k]) for k in values])[0]
    ode, alg = sub(e["ode"]), sub(e["alg"])
    P = ca.vertcat(e["P"], *excitation.symbols)
    inputs_ = [road[i] for i in range(len(system.road_names))] + [a_y] + ([a_x] if two_axles else [])
    rows = dict(zip(system.output_names, [*e["outputs"].values(), *inputs_]))
    outputs = ca.Function(
        "outputs", [t, e["X"], e["Z"], P], [sub(ca.vertcat(*rows.values()))], ["t", "X", "Z", "P"], ["rows"]
    )
    volumes = [k for k in rows if k.startswith("V_")] + [f"x_{c}" for c in system.mechanics.corners]
    guard = ca.vertcat(*[rows[k] for k in volumes])
    slope = ca.jacobian(guard, e["X"])
    if ca.depends_on(slope, ca.vertcat(t, e["X"], e["Z"], P)) or ca.depends_on(
        guard, ca.vertcat(t, e["Z"], *excitation.symbols)
    ):
        raise VehicleError("the volumes of the struts are expected to be affine in the states (continuity)")
    at_zero = ca.Function(
        "volume_offset", [e["P"]], [ca.substitute(guard, e["X"], ca.DM.zeros(e["X"].numel()))], ["P"], ["offset"]
    )
    matrix = np.array(ca.Function("slope", [], [slope])()["o0"].full())
    offset = np.array(at_zero(system.free_values).full()).ravel()
    return Functions(
        {"t": t, "x": e["X"], "z": e["Z"], "p": P, "ode": ode, "alg": alg},
        outputs,
        list(rows),
        (offset, matrix),
        volumes,
        at_zero,
    )
