"""The roll-plane vehicle with its suspension as one CasADi system (section 2.3 with 2.4-2.6, 3.3).

The generated ``suspension_motion`` gives the strut compressions and velocities of the vehicle
coordinates; the generated ``forces_<layout>`` of the chosen model gives the strut forces;
the generated ``vehicle_dynamics`` (eqs 2.1-2.5 as derived, ``derive/vehicle.py``) gives the
accelerations. Composed symbolically they form the state equation ``X' = f(t, X)`` with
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
(README, findings: which reading reproduces chapter 4).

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

Every system reports the absolute pressure of each oil chamber (``P_1l`` ... ``P_3r``): states of
the compressible struts; for incompressible struts the derived model's pressures at the same
motion (the printed model gives none), which may fall below the vapour pressure - the validity
block of a result says so (:mod:`hpmodel.validity`).

With a normally-open valve in the pipes (flow-sensed, :class:`hpmodel.valves.InterconnectionValve`)
each strut's pipe component follows the valve-and-pipe drop of the generated ``pipe_valve``
(explicit). With a damping valve (eq 3.6) the drop across the 1-2 orifices of each strut is an algebraic
variable, the root of ``dp A(dp)^2 = rho Q |Q| / (2 C_d^2)`` with the orifice flow ``Q`` of the
strut's velocity (continuity): the system is a DAE of index 1, integrated by IDAS. Each strut's
own component (FDS) uses its own valve area, the cross component (FDC) the other strut's.

With ``compressible=True`` the struts are the generated ``compressible_<layout>`` of the derived
model (``derive/compressible.py``): ten more states per pair (chamber pressures, floating-piston
travel and velocity), and the damping valve becomes explicit in the drop ``P_1 - P_2``.

``free`` leaves strut parameters symbolic (the vector ``P``) so that one integrator serves a
sweep over designs (:func:`hpmodel.simulation.sweep`).
"""
from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import casadi as ca
import numpy as np

from hpmodel import console, inputs, metrics, model as hm, statics, valves
from hpmodel.fitting import FITTABLE
from hpmodel.configs import Configuration
from hpmodel.params import Parameters

#: parameters a sweep or a design may leave free, by the symbols they set: the strut parameters of
#: :data:`hpmodel.fitting.FITTABLE`, the static gas volume through the static deflection ``x_0``
#: (the static design ``P_40``, ``V_40`` follows), the UC-RB anti-roll bar ``K_e`` and the damping
#: valve's area ratio ``G`` and its transition and full-open velocities (eq 3.6, section 3.3: its
#: thresholds follow them and the orifice area), and the normally-open valve's minimum diameter and
#: closing and closed velocities (eqs 2.113-2.114, 3.8-3.11: its thresholds follow them)
#: the damping valve's settings among :data:`FREE` (by the valve's field names after ``valve.``)
DAMPING_SETTINGS = ("valve.area_ratio", "valve.transition_velocity", "valve.full_open_velocity")
#: the normally-open interconnection valve's settings among :data:`FREE` (``d``, closing, closed velocity)
PIPE_VALVE_SETTINGS = ("valve.minimum_diameter", "valve.closing_velocity", "valve.closed_velocity")
FREE = {**FITTABLE, "strut.static_deflection": ("x_0",), "vehicle.roll_bar_stiffness": ("K_e",),
        **{name: () for name in DAMPING_SETTINGS + PIPE_VALVE_SETTINGS}}

COORDINATES = ("x_s", "theta_s", "x_u", "theta_u")
RATES = ("xd_s", "thetad_s", "xd_u", "thetad_u")
STATES = COORDINATES + RATES
#: typical magnitudes of the states, for the integrator's scaled tolerances [m, rad, m/s, rad/s]
STATE_SCALE = (0.05, 0.05, 0.01, 0.01, 0.5, 0.5, 0.5, 0.5)
#: states of the compressible strut pair and their scales [Pa, m, m/s]
STRUT_STATES = ("P_1l", "P_1r", "P_2l", "P_2r", "P_3l", "P_3r", "y_l", "y_r", "yd_l", "yd_r")
STRUT_SCALE = (1e6,) * 6 + (0.01, 0.01, 0.5, 0.5)
#: ride filters (``ride_filters=True``): weighting and the acceleration it weights (ISO 2631-1, :mod:`hpmodel.metrics`)
RIDE_FILTERS = {"Wk": "xdd_s", "We": "thetadd_s"}
#: roll axes of :class:`Assumptions` (``derive/vehicle.py``, ``ROLL_AXES``)
ROLL_AXES = ("cg", "roll_centre")
#: the simulation stops when a gas or oil volume falls below this fraction of its static value
MIN_VOLUME_FRACTION = 0.05


class VehicleError(ValueError):
    """A vehicle system that cannot be built (valve on a configuration without it, ...)."""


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


def vehicle_values(config: Configuration, params: Parameters, model: str,
                   assumptions: Assumptions = Assumptions()) -> dict[str, float]:
    """Symbol values of ``vehicle_dynamics`` (Table 3.1; bar of Table 3.3 for UC-RB)."""
    v = params.vehicle
    bar = statics.roll_bar_stiffness(params, model) if config.anti_roll_bar else 0.0
    return {"m_s": v.sprung_mass, "I_s": v.sprung_roll_inertia, "m_u": v.unsprung_mass,
            "I_u": v.unsprung_roll_inertia, "K_t": v.tyres_per_side * v.tyre_stiffness,
            "C_t": v.tyres_per_side * v.tyre_damping, "L_s": v.strut_half_track, "L_t": v.tyre_half_track,
            "h_2": v.roll_centre_height, "h_r": v.roll_centre_ground_height, "h_u": v.unsprung_cg_height,
            "K_e": _side_count(params, assumptions) * bar,
            "g": v.gravity if assumptions.gravity_roll_moment else 0.0,
            "W_t": static_tyre_load(params), "w_t": v.lift_off_width}


def dynamics_name(assumptions: Assumptions) -> str:
    """The generated vehicle function of the assumptions' roll axis."""
    return "vehicle_dynamics" if assumptions.roll_axis == "cg" else f"vehicle_dynamics_{assumptions.roll_axis}"


def static_tyre_load(params: Parameters) -> float:
    """Static load [N] on the tyres of one side: half the weight of sprung and unsprung masses."""
    v = params.vehicle
    return (v.sprung_mass + v.unsprung_mass) * v.gravity / 2


class Functions(NamedTuple):
    """What :meth:`VehicleSystem.functions` builds for one excitation."""

    dae: dict
    outputs: ca.Function
    output_names: list
    volumes: tuple          # (offset, matrix): volumes and strut compressions = offset + matrix @ X
    volume_names: list
    #: the offset of ``volumes`` as a function of the free parameters ``P`` (a free static deflection
    #: moves the static gas volume; the matrix never depends on them)
    volume_offset: ca.Function


@dataclass(frozen=True)
class VehicleSystem:
    """The state equation of one configuration, model, valve and set of assumptions."""

    config: Configuration
    params: Parameters
    model: str = "derived"
    valve: valves.Valve | None = None
    assumptions: Assumptions = Assumptions()
    compressible: bool = False
    #: parameters (names of :data:`hpmodel.fitting.FITTABLE`) left as the parameter vector ``P`` of
    #: the state equation, for sweeps; their values in ``params`` are the nominal ones
    free: tuple[str, ...] = ()
    #: append the ISO 2631-1 filters of :data:`RIDE_FILTERS` to the state equation (outputs
    #: ``xdd_s_Wk``, ``thetadd_s_We``: the weighted sprung accelerations, :mod:`hpmodel.metrics`)
    ride_filters: bool = False

    def __post_init__(self):
        inputs.model_arguments(self.config, self.params, self.model, self.valve, VehicleError)
        if isinstance(self.config, str):
            raise VehicleError(f"config must be a Configuration (configs.get({self.config!r})), got {self.config!r}")
        inputs.instance(self.assumptions, "assumptions", Assumptions, VehicleError, "vehicle.Assumptions(...)")
        inputs.flag(self.compressible, "compressible", VehicleError)
        inputs.flag(self.ride_filters, "ride_filters", VehicleError)
        if not isinstance(self.free, tuple) or not all(isinstance(n, str) for n in self.free):
            raise VehicleError(f"free must be a tuple of parameter names, got {self.free!r}")
        unknown = [n for n in self.free if n not in FREE]
        if unknown:
            raise VehicleError(f"cannot sweep {', '.join(unknown)}; valid: {', '.join(FREE)}")
        pipes = [n for n in self.free if n.startswith("pipe.")]
        if pipes and isinstance(self.valve, valves.InterconnectionValve):
            raise VehicleError(f"{', '.join(pipes)} cannot be free with the interconnection valve: its thresholds "
                               "are solved for the nominal pipe (free its settings, valve.minimum_diameter ...)")
        for kind, names in ((valves.DampingValve, DAMPING_SETTINGS),
                            (valves.InterconnectionValve, PIPE_VALVE_SETTINGS)):
            settings = [n for n in self.free if n in names]
            if settings and not isinstance(self.valve, kind):
                raise VehicleError(f"{', '.join(settings)} can be free only with a {kind.__name__} "
                                   f"(valve={kind.__name__}())")
        if "vehicle.roll_bar_stiffness" in self.free and not self.config.anti_roll_bar:
            raise VehicleError(f"vehicle.roll_bar_stiffness cannot change {self.config.name}: it has no anti-roll "
                               "bar (UC-RB has)")
        if self.compressible and self.model != "derived":
            raise VehicleError("compressible struts exist in the derived model only: the thesis prints the "
                               "pressure rate of chamber 1 alone (eqs 2.33-2.37, 2.58-2.59), not a whole model")
        if isinstance(self.valve, valves.InterconnectionValve):
            self.valve.settings(self.config)          # refuses a configuration without pipes
            if self.valve.sensing != "pipe":
                raise VehicleError("in the time domain the interconnection valve is flow-sensed (sensing='pipe'): "
                                   "driven by the total drop it is bistable (README, findings) and would need "
                                   "valve dynamics the thesis does not give")
            if self.compressible:
                raise VehicleError("the interconnection valve is modelled with incompressible struts only: with "
                                   "pressure-driven pipe flow its drop law would have to be inverted")

    @cached_property
    def _values(self) -> dict[str, float]:
        return hm.values(self.config, self.params, self.model)

    @property
    def forces_name(self) -> str:
        return f"forces_{self.config.layout}"

    @cached_property
    def free_symbols(self) -> ca.SX:
        """The parameter vector ``P`` of the state equation (one entry per name in ``free``)."""
        return ca.SX.sym("P", len(self.free))

    def with_design(self, design: dict[str, float]) -> "VehicleSystem":
        """This system with the values of ``design`` (names of :data:`FREE` -> value) in its parameters and
        valve, none of them free. A name this system cannot take is refused as ``free`` refuses it, a
        value outside a valid range naming it: the parameters through :meth:`Parameters.replace`, the
        valve's settings through the valve's own checks and its thresholds
        (:func:`hpmodel.valves.thresholds`, :meth:`~hpmodel.valves.InterconnectionValve.parameters`)."""
        dataclasses.replace(self, free=tuple(design))             # the names: __post_init__'s checks
        params = self.params.replace({k: v for k, v in design.items() if not k.startswith("valve.")})
        settings = {k.removeprefix("valve."): v for k, v in design.items() if k.startswith("valve.")}
        valve = dataclasses.replace(self.valve, **settings) if settings else self.valve
        if isinstance(valve, valves.DampingValve):
            valves.thresholds(valve, self.config, params)
        elif isinstance(valve, valves.InterconnectionValve):
            valve.parameters(self.config, params, self.model)
        return dataclasses.replace(self, params=params, valve=valve, free=())

    @property
    def free_values(self) -> list[float]:
        """Nominal values of ``free``: from ``params``, the valve's area ratio, the anti-roll bar of
        :func:`hpmodel.statics.roll_bar_stiffness` and the configuration's own orifice area where
        ``strut.orifice_area`` is 0."""
        flat = self.params.as_dict()
        nominal = {"valve.area_ratio": lambda: self.valve.area_ratio,
                   "valve.transition_velocity": lambda: self.valve.transition(self.config),
                   "valve.full_open_velocity": lambda: self.valve.full_open_velocity,
                   **{n: functools.partial(lambda k: self.valve.settings(self.config)[k], n.removeprefix("valve."))
                      for n in PIPE_VALVE_SETTINGS},
                   "vehicle.roll_bar_stiffness": lambda: statics.roll_bar_stiffness(self.params, self.model),
                   "strut.orifice_area": lambda: self.config.effective_orifice_area(self.params)}
        return [float(nominal[name]() if name in nominal else flat[name]) for name in self.free]

    def _free(self, values: dict, model: str) -> dict:
        """``values`` with the ``free`` parameters' symbols in place of their nominal values; a free
        static deflection carries the static design of ``model`` (``P_40``, ``V_40``, ...) with it."""
        vals = dict(values)
        for i, name in enumerate(self.free):
            vals.update({label: self.free_symbols[i] for label in FREE[name]})
        if "strut.static_deflection" in self.free:
            state = hm.function(model, "design")(hm.symbolic_vector(model, "design", "p", vals))
            vals.update(zip(hm.labels(model, "design", "state", "outputs"), ca.vertsplit(state)))
        return vals

    def _free_symbol(self, name: str):
        """The symbol of free parameter ``name``, or None where it is not free."""
        return self.free_symbols[self.free.index(name)] if name in self.free else None

    @cached_property
    def _symbol_values(self) -> dict:
        """Symbol values of the strut functions, with the ``free`` ones symbolic."""
        return self._free(self._values, self.model)

    def _force_p(self, area=None):
        vals = dict(self._symbol_values)
        if area is not None:
            vals["A_12"] = area
        return hm.symbolic_vector(self.model, self.forces_name, "p", vals)

    @cached_property
    def _valve_law(self):
        """(orifice area, generated valve p, law index, drop scale P_ch) of the damping valve; with the
        orifice area ``A``, the area ratio ``G`` or the transition and full-open velocities ``v_cl``,
        ``v_ch`` free, the thresholds follow them as :func:`hpmodel.valves.thresholds` has them (the
        orifice flow is proportional to the velocity): ``P_cl ~ (v_cl / A)^2``, ``P_ch ~ (v_ch / (G A))^2``."""
        p = valves._valve_p(self.valve, self.config, self.params)
        free = [self._free_symbol(n) for n in ("strut.orifice_area", *DAMPING_SETTINGS)]
        if all(f is None for f in free):
            return p[0], p, valves.LAWS.index(self.valve.law), p[3]
        nominal = (p[0], p[1], self.valve.transition(self.config), self.valve.full_open_velocity)
        a, g, v_cl, v_ch = (n if f is None else f for n, f in zip(nominal, free))
        low = p[2] * (p[0] * v_cl / (a * nominal[2])) ** 2
        high = ca.fmax(p[3] * (p[0] * p[1] * v_ch / (a * g * nominal[3])) ** 2, low * (1 + 1e-9))
        return p[0], ca.vertcat(a, g, low, high, p[4]), valves.LAWS.index(self.valve.law), p[3]

    @property
    def algebraic(self) -> tuple[str, ...]:
        """Names of the algebraic variables (normalised valve drops of the incompressible struts)."""
        damping = isinstance(self.valve, valves.DampingValve)
        return ("dp_12_l", "dp_12_r") if damping and not self.compressible else ()

    @property
    def states(self) -> tuple[str, ...]:
        """Names of the differential states."""
        return STATES + (STRUT_STATES if self.compressible else ()) + self._filter_states

    @property
    def scale(self) -> tuple[float, ...]:
        """Typical magnitude of each state (the integrator's tolerances apply to state / scale)."""
        return STATE_SCALE + (STRUT_SCALE if self.compressible else ()) + (1.0,) * len(self._filter_states)

    @property
    def _filter_states(self) -> tuple[str, ...]:
        """States of the ride filters (scaled to the magnitude of their input, :func:`metrics.state_space`)."""
        if not self.ride_filters:
            return ()
        return tuple(f"{w}_{i}" for w in RIDE_FILTERS for i in range(metrics.state_space(w).order))

    @cached_property
    def expressions(self) -> dict:
        """Symbols ``t``, ``X``, ``Z`` and the expressions ``ode``, ``alg`` and named outputs."""
        t = ca.SX.sym("t")
        X = ca.SX.sym("X", len(self.states))
        Z = ca.SX.sym("Z", len(self.algebraic))
        n_strut = len(STRUT_STATES) if self.compressible else 0
        q, qd, S, W = X[:4], X[4:8], X[8:8 + n_strut], X[8 + n_strut:]
        vals = vehicle_values(self.config, self.params, self.model, self.assumptions)
        if "vehicle.roll_bar_stiffness" in self.free:
            vals["K_e"] = _side_count(self.params, self.assumptions) * self._free_symbol("vehicle.roll_bar_stiffness")
        dynamics = dynamics_name(self.assumptions)
        vp = hm.symbolic_vector("common", dynamics, "p", vals)
        motion = hm.function("common", "suspension_motion")(
            q=q, qd=qd, p=hm.vector("common", "suspension_motion", "p", vals))
        x, v = motion["x"], motion["v"]
        alg, strut_rate = ca.SX(0, 1), ca.SX(0, 1)
        oil = seat = None
        if self.compressible:
            force, strut_rate, gas, oil, pressure, seat = self._compressible(x, v, S)
        else:
            out = hm.function(self.model, self.forces_name)(x=x, v=v, p=self._force_p())
            force, gas = out["F"], out["V_4"]
            pressure = self._derived_pressures(x, v)
            if isinstance(self.valve, valves.DampingValve):
                force, alg, pressure = self._with_valve(x, v, Z)
            elif self.valve is not None:
                force, pressure = self._with_pipe_valve(x, v, out, pressure)
        count = _side_count(self.params, self.assumptions)
        exc = self._excitation_symbols
        tyres = hm.function("common", "tyres")(q=q, qd=qd, road=exc["road"],
                                               p=hm.vector("common", "tyres", "p", vals))
        tyre = tyres["contact"] if self.assumptions.tyre_lift_off else tyres["linear"]
        stops = hm.function("common", "end_stops")(x=x, v=v, p=hm.vector("common", "end_stops", "p", self._values))
        stop = stops["F"] if self.assumptions.end_stops else ca.DM.zeros(2)
        side_force = count * (force + stop)
        dyn = hm.function("common", dynamics)(q=q, qd=qd, road=exc["road"], F=side_force, F_t=tyre,
                                              a_y=exc["a_y"], p=vp)
        rows = {c.replace("_", "dd_", 1): dyn["qdd"][i] for i, c in enumerate(COORDINATES)}
        for i, side in enumerate("lr"):
            rows.update({f"x_{side}": x[i], f"v_{side}": v[i], f"F_{side}": side_force[i],
                         f"F_t{side}": tyre[i], f"tyre_load_{side}": vals["W_t"] + tyre[i],
                         f"tyre_load_linear_{side}": vals["W_t"] + tyres["linear"][i],
                         f"F_stop_{side}": stop[i], f"V_4{side}": gas[i]})
        rows.update({f"P_{c}{side}": pressure[f"P_{c}{side}"] for c in "123" for side in "lr"})
        if seat is not None:
            rows.update({f"F_seat_{side}": seat[i] for i, side in enumerate("lr")})
        if oil is not None:
            rows.update({f"V_{c}{side}": oil[2 * i + j] for i, c in enumerate("123") for j, side in enumerate("lr")})
        if not self.compressible:
            derived = self._derived(x, v)
            stop_energy = stops["energy"] if self.assumptions.end_stops else 0
            rows["energy"] = ca.sum1(dyn["energy"]) + count * (derived["energy"] + stop_energy)
        filter_rate, start = [], 0
        for weighting, signal in RIDE_FILTERS.items() if self.ride_filters else ():
            order = metrics.state_space(weighting).order
            rate, rows[f"{signal}_{weighting}"] = metrics.filter_expressions(weighting, rows[signal],
                                                                             W[start:start + order])
            filter_rate.append(rate)
            start += order
        ode = ca.vertcat(qd, dyn["qdd"], strut_rate, *filter_rate)
        return {"t": t, "X": X, "Z": Z, "P": self.free_symbols, "ode": ode,
                "alg": alg, "outputs": rows, "excitation": exc}

    def _compressible(self, x, v, S):
        """Strut forces, state rates, gas and oil volumes, chamber pressures and floating-piston stop
        forces of the compressible pair; with a damping valve each strut's 1-2 orifice takes the valve
        area of its own drop ``P_1 - P_2`` (explicit)."""
        name = f"compressible_{self.config.layout}"
        f = hm.function("derived", name)
        vals = self._symbol_values
        if not self.assumptions.end_stops:          # the thesis' floating piston: no stop
            vals = {**vals, "k_f": 0.0, "c_f": 0.0}
        labels = hm.labels("derived", name, "s")
        pressure = {label: S[i] for i, label in enumerate(labels) if label.startswith("P_")}
        if self.valve is None:
            out = f(x=x, v=v, s=S, p=hm.symbolic_vector("derived", name, "p", vals))
            return out["F"], out["rate"], out["V_4"], out["V_oil"], pressure, out["F_seat"]
        _, p, law, _ = self._valve_law
        area = hm.function("common", "damping_valve")
        calls = {}
        for side in "lr":
            drop = S[labels.index(f"P_1{side}")] - S[labels.index(f"P_2{side}")]
            calls[side] = f(x=x, v=v, s=S, p=hm.symbolic_vector("derived", name, "p",
                                                                  {**vals, "A_12": area(drop, p)[law]}))
        rate = ca.vertcat(*[calls[label[-1]]["rate"][i] if label[1] in "12" else calls["l"]["rate"][i]
                            for i, label in enumerate(labels)])
        return calls["l"]["F"], rate, calls["l"]["V_4"], calls["l"]["V_oil"], pressure, calls["l"]["F_seat"]

    @cached_property
    def _excitation_symbols(self) -> dict:
        return {"road": ca.SX.sym("road", 4), "a_y": ca.SX.sym("a_y")}

    @cached_property
    def _derived_values(self) -> dict:
        """Symbol values of the derived model (its design), with the ``free`` ones symbolic."""
        return self._free(hm.values(self.config, self.params, "derived"), "derived")

    def _derived(self, x, v, area=None) -> dict:
        """The derived strut pair at the motion (its flows follow from continuity in both models)."""
        vals = self._derived_values if area is None else {**self._derived_values, "A_12": area}
        return hm.function("derived", self.forces_name)(x=x, v=v, p=hm.symbolic_vector(
            "derived", self.forces_name, "p", vals))

    def _derived_flows(self, x, v) -> dict:
        """Restriction flows by label (continuity: the same in both models)."""
        q = self._derived(x, v)["Q"]
        return {k: q[i] for i, k in enumerate(hm.labels("derived", self.forces_name, "Q", "outputs"))}

    def _derived_pressures(self, x, v, area=None) -> dict:
        """Absolute chamber pressures by label (``P_1l`` ...) of the derived pair at the motion."""
        P = self._derived(x, v, area)["P"]
        return {k: P[i] for i, k in enumerate(hm.labels("derived", self.forces_name, "P", "outputs"))}

    def _with_pipe_valve(self, x, v, out, pressure):
        """Side forces with the normally-open valve in each pipe (eqs 2.113-2.114, 3.8-3.11).

        Each strut's FDL comes from the pipe that feeds its chamber 3 (continuity: its flow is
        ``A_3`` times the strut's own velocity) and is linear in that pipe's drop, ``FDL = B dp``;
        the valve replaces the laminar drop by the valve-and-pipe drop of the generated
        ``pipe_valve`` at the pipe's flow, with the opening set by the flow-sensed control drop.
        Chamber 3 of that strut then sits below its upstream chamber by the derived model's
        valve-and-pipe drop instead of the laminar one (``pressure`` is corrected accordingly).
        """
        valve = self.valve
        f = hm.function(self.model, "pipe_valve")
        settings = {n.removeprefix("valve."): self._free_symbol(n) for n in PIPE_VALVE_SETTINGS if n in self.free}
        p = valve.parameters(self.config, self.params, self.model, **settings)
        nominal = valve.parameters(self.config, self.params, self.model) if settings else p   # B's laminar drop
        flows = self._derived_flows(x, v)
        derived = hm.function("derived", "pipe_valve")
        derived_p = valve.parameters(self.config, self.params, "derived", **settings)
        fdl, pressure = [], dict(pressure)
        for i, side in enumerate("lr"):
            label = next(k for k in flows if k.startswith("Q_pipe") and k.endswith(f"_3{side}"))
            q = flows[label]
            control = f(0.0, q, p)[3]
            fdl.append(self._pipe_coefficient(side, label, nominal) * f(control, q, p)[0][valve.output])
            laminar = derived(0.0, q, derived_p)[3]
            pressure[f"P_3{side}"] += laminar - derived(laminar, q, derived_p)[0][valve.output]
        return out["F_spring"] + out["FDS"] + out["FDC"] + ca.vertcat(*fdl), pressure

    def _pipe_coefficient(self, side: str, label: str, p) -> float:
        """``B = FDL / (laminar drop)`` of strut ``side`` (the model's own, sign included)."""
        unit = [1.0, 0.0] if side == "l" else [0.0, 1.0]
        fdl = hm.evaluate(self.model, self.forces_name, x=[0.0, 0.0], v=unit,
                          p=hm.vector(self.model, self.forces_name, "p", self._values))["FDL"]["lr".index(side)]
        q = hm.evaluate("derived", self.forces_name, x=[0.0, 0.0], v=unit, p=hm.vector(
            "derived", self.forces_name, "p", hm.values(self.config, self.params, "derived")))["Q"]
        flow = q[hm.labels("derived", self.forces_name, "Q", "outputs").index(label)]
        laminar = float(hm.function(self.model, "pipe_valve")(0.0, flow, p)[3])
        return float(fdl) / laminar

    def _with_valve(self, x, v, Z):
        """Side forces with each strut's valve area, the residuals of the valve drops, and the
        chamber pressures of each strut at its own valve area."""
        area0, p, law, scale = self._valve_law
        valve_area = hm.function("common", "damping_valve")
        flows = self._derived_flows(x, v)
        rho, cd = self.params.fluid.density, self.params.fluid.discharge_coefficient
        areas, residuals = [], []
        for i, side in enumerate("lr"):
            flow = flows[f"Q_orifice_12_{side}"]
            drop = scale * Z[i]
            a = valve_area(drop, p)[law]
            areas.append(a)
            residuals.append((drop * a**2 - rho * flow * ca.fabs(flow) / (2 * cd**2)) / (scale * area0**2))
        forces = hm.function(self.model, self.forces_name)
        at = [forces(x=x, v=v, p=self._force_p(a)) for a in areas]
        side = [at[0]["F_spring"][0] + at[0]["FDS"][0] + at[1]["FDC"][0] + at[0]["FDL"][0],
                at[1]["F_spring"][1] + at[1]["FDS"][1] + at[0]["FDC"][1] + at[1]["FDL"][1]]
        # chambers 1 and 2 follow their own strut's valve; chamber 3 the strut whose chamber feeds it
        # (its own in UC, the other strut's through the pipe when interconnected)
        at_area = [self._derived_pressures(x, v, a) for a in areas]
        feeding = {"1": "lr", "2": "lr", "4": "lr", "3": "rl" if self.config.interconnected else "lr"}
        pressure = {k: at_area[feeding[k[2]].index(k[-1])][k] for k in at_area[0]}
        return ca.vertcat(*side), ca.vertcat(*residuals), pressure

    @property
    def output_names(self) -> list[str]:
        """Names of the output rows of :meth:`functions`, whatever the excitation (the inputs last)."""
        return [*self.expressions["outputs"], "x_ol", "x_or", "a_y"]

    @functools.lru_cache(maxsize=16)
    def functions(self, excitation) -> "Functions":
        """The DAE with ``excitation`` inserted, and its outputs: the outputs function gives one
        row per name (accelerations, strut motions and forces, tyre forces, volumes, energy,
        inputs). The gas and oil volumes and the strut compressions (the range checks of a run)
        are affine in the states by continuity: ``volumes`` holds their offset and matrix."""
        e = self.expressions
        t = e["t"]
        road = ca.vertcat(*excitation.road(t))
        a_y = excitation.lateral(t)
        sub = lambda expr: ca.substitute([ca.substitute(expr, e["excitation"]["road"], road)],
                                         [e["excitation"]["a_y"]], [a_y])[0]
        ode, alg = sub(e["ode"]), sub(e["alg"])
        P = ca.vertcat(e["P"], *excitation.symbols)
        rows = dict(zip(self.output_names, [*e["outputs"].values(), road[0], road[1], a_y]))
        outputs = ca.Function("outputs", [t, e["X"], e["Z"], P], [sub(ca.vertcat(*rows.values()))],
                              ["t", "X", "Z", "P"], ["rows"])
        volumes = [k for k in rows if k.startswith("V_")] + ["x_l", "x_r"]
        guard = ca.vertcat(*[rows[k] for k in volumes])
        slope = ca.jacobian(guard, e["X"])
        if ca.depends_on(slope, ca.vertcat(t, e["X"], e["Z"], P)) or ca.depends_on(
                guard, ca.vertcat(t, e["Z"], *excitation.symbols)):
            raise VehicleError("the volumes of the struts are expected to be affine in the states (continuity)")
        at_zero = ca.Function("volume_offset", [e["P"]], [ca.substitute(guard, e["X"], ca.DM.zeros(e["X"].numel()))],
                              ["P"], ["offset"])
        matrix = np.array(ca.Function("slope", [], [slope])()["o0"].full())
        offset = np.array(at_zero(self.free_values).full()).ravel()
        return Functions({"t": t, "x": e["X"], "z": e["Z"], "p": P, "ode": ode, "alg": alg}, outputs, list(rows),
                         (offset, matrix), volumes, at_zero)

    @cached_property
    def equilibrium(self) -> np.ndarray:
        """Static state ``X`` with still road and no lateral acceleration (:meth:`static_state`). Zero
        in the derived model; the published forces carry a static offset ``P_a A_e`` (errata 2.14,
        2.24), so its equilibrium sits slightly extended. Compressible struts start from their nominal
        state: every oil pressure ``P_40``, pistons at 0."""
        if self.compressible:
            return np.array([0.0] * 8 + [self._values["P_40"]] * 6 + [0.0] * 4 + [0.0] * len(self._filter_states))
        return self.static_state()

    @functools.lru_cache(maxsize=32)
    def static_state(self, road: float = 0.0, lateral: float = 0.0) -> np.ndarray:
        """Static state ``X`` under a still road raised by ``road`` [m] under both tyres and a steady lateral
        acceleration ``lateral`` [m/s^2]: ``q' = 0`` and the root ``q`` of ``q'' = 0`` (Newton from
        rest), e.g. the rolled body about which section 4.3.1's step response oscillates. Incompressible
        struts (a compressible pair's pressures settle only through their flows)."""
        if self.compressible:
            raise VehicleError("static_state: for incompressible struts (compressible ones start from P_40)")
        e = self.expressions
        q = ca.SX.sym("q", 4)
        acc = ca.substitute([e["ode"][4:8]], [e["X"], e["Z"], e["excitation"]["road"], e["excitation"]["a_y"], e["P"]],
                            [ca.vertcat(q, ca.DM.zeros(e["X"].numel() - 4)), ca.DM.zeros(e["Z"].numel()),
                             ca.DM([road, road, 0.0, 0.0]), lateral, ca.DM(self.free_values)])[0]
        scale = ca.DM([1e4, 1e4, 1e4, 1e4])
        solve = ca.rootfinder("equilibrium", "newton", ca.Function("static_residual", [q], [acc / scale]),
                              {"abstol": 1e-12, "max_iter": 50})
        try:
            root = np.array(console.solve(solve, np.zeros(4)).full()).ravel()
        except RuntimeError as err:
            raise hm.ModelError(f"{self.config.name} ({self.model}): no static equilibrium found under road "
                                f"{road} m and {lateral} m/s^2: {err}") from None
        if not np.all(np.isfinite(root)):
            raise hm.ModelError(f"{self.config.name} ({self.model}): static equilibrium is not finite: {root}")
        return np.concatenate([root, np.zeros(len(self.states) - 4)])

    @functools.lru_cache(maxsize=32)
    def linearise(self, at: tuple | None = None, inputs: tuple | None = None) -> dict:
        """State matrix ``A = df/dX`` and input matrix ``B = df/du`` at :attr:`equilibrium` (or at the
        state ``at``, a tuple of :attr:`states`, under the inputs ``inputs``), ``u = (x_ol, x_or, x_ol',
        x_or', a_y)``, with the modes' frequencies and damping ratios. About a deflected state (the
        rolled body under a steady lateral acceleration) the gas springs are no longer symmetric and the
        modes differ from those at rest.

        With a damping valve the valve drops are eliminated (``dZ/dX = -g_Z^-1 g_X``), at the drops
        consistent with the state (Newton on the valve residuals). Cached per system and state (equal
        systems share it): treat the result as read-only.
        """
        e = self.expressions
        u = ca.vertcat(e["excitation"]["road"], e["excitation"]["a_y"])
        args = [e["X"], e["Z"], u, e["P"]]
        jac = ca.Function("linearisation", args, [ca.jacobian(e["ode"], e["X"]), ca.jacobian(e["ode"], u),
                                       ca.jacobian(e["ode"], e["Z"]), ca.jacobian(e["alg"], e["X"]),
                                       ca.jacobian(e["alg"], e["Z"]), ca.jacobian(e["alg"], u)])
        X = self.equilibrium if at is None else np.asarray(at, dtype=float)
        U = np.zeros(5) if inputs is None else np.asarray(inputs, dtype=float)
        if X.shape != (len(self.states),) or U.shape != (5,) or not (np.all(np.isfinite(X)) and np.all(np.isfinite(U))):
            raise VehicleError(f"linearise: need a finite state of {len(self.states)} values and 5 inputs")
        Z = np.zeros(len(self.algebraic))
        if self.algebraic and at is not None:
            residual = ca.Function("drops", [e["Z"]], [ca.substitute([e["alg"]], [e["X"], u, e["P"]],
                                                                     [ca.DM(X), ca.DM(U), ca.DM(self.free_values)])[0]])
            Z = np.array(console.solve(ca.rootfinder("drops", "newton", residual), Z).full()).ravel()
        fx, fu, fz, gx, gz, gu = (np.array(m.full()) for m in jac(X, Z, U, self.free_values))
        if self.algebraic:
            fx = fx - fz @ np.linalg.solve(gz, gx)
            fu = fu - fz @ np.linalg.solve(gz, gu)
        if not (np.all(np.isfinite(fx)) and np.all(np.isfinite(fu))):
            raise hm.ModelError(f"{self.config.name} ({self.model}): the linearisation is not finite at this state: "
                                "it lies outside the model's domain (a gas volume at or below zero)")
        eig, vec = np.linalg.eig(fx)
        modes = []
        for lam, shape in zip(eig, vec.T):
            if lam.imag <= 0:
                continue
            share = np.abs(shape[:4]) / np.array(STATE_SCALE[:4]) + 1e-300
            share = share / share.sum()
            modes.append({"coordinate": COORDINATES[int(np.argmax(share))],
                          "participation": dict(zip(COORDINATES, share.tolist())),
                          "frequency_hz": abs(lam) / (2 * math.pi),
                          "damped_frequency_hz": lam.imag / (2 * math.pi),
                          "damping_ratio": -lam.real / abs(lam)})
        return {"A": fx, "B": fu, "modes": sorted(modes, key=lambda m: m["frequency_hz"])}

    def roll_gradient(self, lateral: float = 1.0) -> float:
        """Steady sprung roll per unit lateral acceleration [rad per m/s^2] under ``lateral`` [m/s^2]
        (:meth:`static_state`; its magnitude: the sign says only which side rises)."""
        return abs(float(self.static_state(lateral=lateral)[1])) / lateral

    def roll_frequency(self, at: tuple | None = None, inputs: tuple | None = None) -> float:
        """Undamped frequency [Hz] of the mode in which the sprung mass rolls most (linearised at rest,
        or at the state ``at`` under ``inputs``: :meth:`linearise`)."""
        modes = self.linearise(at, inputs)["modes"]
        return max(modes, key=lambda m: m["participation"]["theta_s"])["frequency_hz"]
