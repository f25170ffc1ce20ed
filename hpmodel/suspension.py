"""The suspension's fluid model: one circuit's strut forces as CasADi expressions of the motion.

A :class:`Suspension` is a circuit (:mod:`hpmodel.circuit`; the thesis' configurations are presets) in a
model (derived or published) with an optional valve of the thesis (:mod:`hpmodel.valves`), incompressible
or compressible oil, and the names of the parameters left free for sweeps and designs (:data:`FREE`).
:meth:`Suspension.output` gives, at strut compressions ``x`` and velocities ``v``, each strut's force and
what it carries with it: the rates of the suspension's own states, the residuals of its algebraic
variables, the chamber pressures and the gas and oil volumes. The vehicle (:mod:`hpmodel.vehicle`) adds
its mechanics.

The suspension's own states and algebraic variables:

* incompressible struts: none for the thesis' circuits (every flow follows from the strut velocities);
  a circuit where oil can go more than one way integrates the volumes its links pass (states ``V_<link>``)
  with the links' flows as algebraic variables (``Q_<link>``, :mod:`derive.network`);
* compressible struts (derived model, ``derive/compressible.py``): every node's pressure and each
  floating piston's travel and velocity;
* the damping valve of eq 3.6 with incompressible struts: the drop across the 1-2 orifices of each strut is
  an algebraic variable, the root of ``dp A(dp)^2 = rho Q |Q| / (2 C_d^2)`` with the orifice flow ``Q`` of
  the strut's velocity (continuity): each strut's own component (FDS) uses its own valve area, the cross
  component (FDC) the other strut's. With compressible struts the valve is explicit in ``P_1 - P_2``.
* the normally-open interconnection valve (flow-sensed, :class:`hpmodel.valves.InterconnectionValve`): each
  strut's pipe component follows the valve-and-pipe drop of the generated ``interconnection_valve`` (explicit).

Every suspension reports the absolute pressure of each oil chamber (``P_1l`` ...): states of the
compressible struts; for incompressible struts the derived model's pressures at the same motion (the
printed model gives none), which may fall below the vapour pressure (:mod:`hpmodel.validity` says so).
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import casadi as ca

from hpmodel import gas, inputs, statics, valves
from hpmodel import model as hm
from hpmodel.circuit import Circuit, OwnSetting
from hpmodel.params import Parameters

__all__ = [
    "DAMPING_SETTINGS",
    "algebraic_scale",
    "FLOW_SCALE",
    "FREE",
    "INTERCONNECTION_SETTINGS",
    "Output",
    "PRESSURE_SCALE",
    "STATE_SCALE",
    "STRUT_FREE",
    "Suspension",
    "SuspensionError",
]

#: strut and fluid parameters a fit, a sweep or a design may leave free, by the symbols they set
STRUT_FREE = {
    "pipe.length": ("L_p",),
    "pipe.diameter": ("D",),
    "strut.orifice_area": ("A_12", "A_13"),
    "fluid.discharge_coefficient": ("C_d",),
    "fluid.density": ("rho",),
    "fluid.viscosity": ("mu",),
}
#: the damping valve's settings that may be free (by the valve's field names after ``valve.``)
DAMPING_SETTINGS = ("valve.area_ratio", "valve.transition_velocity", "valve.full_open_velocity")
#: the interconnection valve's settings that may be free (``d``, closing and closed velocity)
INTERCONNECTION_SETTINGS = ("valve.minimum_diameter", "valve.closing_velocity", "valve.closed_velocity")
#: every parameter a sweep or a design may leave free, by the symbols it sets: :data:`STRUT_FREE`, the static
#: gas volume through the static deflection ``x_0`` (the static design ``P_40``, ``V_40`` follows), the UC-RB
#: anti-roll bar ``K_e`` (the vehicle's) and the valves' settings (their thresholds follow them)
FREE = {
    **STRUT_FREE,
    "strut.static_deflection": ("x_0",),
    "vehicle.roll_bar_stiffness": ("K_e",),
    **{name: () for name in DAMPING_SETTINGS + INTERCONNECTION_SETTINGS},
}
#: typical magnitude of a suspension state, by the start of its name, for the integrator's scaled tolerances
STATE_SCALE = {"P_": 1e6, "y_": 0.01, "yd_": 0.5, "V_": 1e-4, "Q_": 1e-3, "T_": 300.0}
#: typical magnitude of a link flow [m^3/s], the scale of its residual
FLOW_SCALE = 1e-3
#: typical magnitude of a valve's drop [Pa] where it is an unknown (a damping valve of a circuit's tree)
PRESSURE_SCALE = 1e6


def algebraic_scale(labels: tuple[str, ...]) -> ca.DM:
    """The typical magnitude of each algebraic unknown of a circuit, by its label (a link's flow ``Q_<branch>``
    [m^3/s], :data:`FLOW_SCALE`; a valve's drop ``dp_<branch>`` [Pa], :data:`PRESSURE_SCALE`): the scale of its
    residual (:meth:`derive.network.Element.law`, whose unit is the unknown's)."""
    return ca.DM([PRESSURE_SCALE if label.startswith("dp_") else FLOW_SCALE for label in labels])


class SuspensionError(ValueError):
    """A suspension that cannot be built (a valve on a circuit without its branches, ...)."""


class Output(NamedTuple):
    """What :meth:`Suspension.output` gives at one motion of the struts (per strut, not yet per side)."""

    force: ca.SX  # strut forces minus their static loads [N]
    rate: ca.SX  # rates of the suspension's states
    residual: ca.SX  # residuals of its algebraic variables (scaled)
    pressure: dict  # absolute chamber pressures by label (``P_1l`` ...) [Pa]
    gas: dict  # gas volumes by label (``V_4l``, ``V_<accumulator>``) [m^3]
    oil: dict  # oil volumes by label (compressible struts) [m^3]
    seat: ca.SX | None  # forces of the floating pistons' stops (compressible struts) [N]
    energy: ca.SX | None  # energy stored in the gases (incompressible, derived) [J]


@dataclass(frozen=True)
class Suspension:
    """The fluid model of one circuit, model, valve and oil (module docstring)."""

    config: Circuit
    params: Parameters
    model: str = "derived"
    valve: valves.Valve | None = None
    compressible: bool = False
    #: parameters (names of :data:`FREE`) left as the parameter vector ``P``, for sweeps and designs
    free: tuple[str, ...] = ()
    #: the floating pistons' stops of compressible struts (beyond the thesis)
    piston_stops: bool = True
    #: the gas law (:data:`hpmodel.gas.LAWS`): the thesis' polytropic gas, or a thermal gas (beyond the thesis)
    gas: str = "polytropic"
    #: values in place of the circuit file's own (``circuit.ELEMENT.SETTING`` -> value,
    #: :meth:`hpmodel.circuit.Circuit.own_setting`): a design's accumulator volumes, branch areas, ...
    settings: tuple[tuple[str, float], ...] = ()

    def __post_init__(self):
        hm.check_model(self.model)
        inputs.choice(self.gas, "gas law", gas.LAWS, SuspensionError)
        if self.gas != "polytropic":
            refused = (
                "the published model: the thesis prints its equations with the polytropic gas"
                if self.model != "derived"
                else "the thesis' valves solved at run time with incompressible oil: give the valve as a branch of "
                "the circuit (hpmodel circuit export --valve), whose thermal model is derived"
                if self.valve is not None and not self.compressible
                else None
            )
            if refused:
                raise SuspensionError(f"the {self.gas} gas law is not available with {refused}")
            hm.register(self.config)
            name = self.compressible_name if self.compressible else self.forces_name
            if not hm.has("derived", name):
                raise SuspensionError(
                    f"the {self.gas} gas law is not available for {self.config.name}"
                    + (" with compressible oil" if self.compressible else "")
                    + ": the thermal gas is derived for circuits whose pipes have no inertance (derive/network.py) "
                    "and, with compressible oil, for the struts' gases without accumulators (derive/compressible.py)"
                    + (
                        ""
                        if self.config.is_preset
                        else f"; derive it: hpmodel circuit derive {self.config.source} --gas thermal"
                    )
                )
        unknown = [n for n in self.free if n not in FREE and not n.startswith("circuit.")]
        if unknown:
            raise SuspensionError(
                f"cannot sweep {', '.join(unknown)}; valid: {', '.join(FREE)}, or a value of the circuit file's own, "
                "circuit.ELEMENT.SETTING"
            )
        for name in [n for n in self.free if n.startswith("circuit.")] + [n for n, _ in self.settings]:
            self.own_setting(name)  # refuses a value the file does not set
        pipes = [n for n in self.free if n.startswith("pipe.")]
        if pipes and isinstance(self.valve, valves.InterconnectionValve):
            raise SuspensionError(
                f"{', '.join(pipes)} cannot be free with the interconnection valve: its thresholds "
                "are solved for the nominal pipe (free its settings, valve.minimum_diameter ...)"
            )
        for kind, names in (
            (valves.DampingValve, DAMPING_SETTINGS),
            (valves.InterconnectionValve, INTERCONNECTION_SETTINGS),
        ):
            settings = [n for n in self.free if n in names]
            if settings and not isinstance(self.valve, kind):
                raise SuspensionError(
                    f"{', '.join(settings)} can be free only with a {kind.__name__} (valve={kind.__name__}())"
                )
        if "vehicle.roll_bar_stiffness" in self.free and not self.config.anti_roll_bar:
            raise SuspensionError(
                f"vehicle.roll_bar_stiffness cannot change {self.config.name}: it has no anti-roll bar (UC-RB has)"
            )
        if self.compressible and self.model != "derived":
            raise SuspensionError(
                "compressible struts exist in the derived model only: the thesis prints the "
                "pressure rate of chamber 1 alone (eqs 2.33-2.37, 2.58-2.59), not a whole model"
            )
        inputs.model_arguments(self.config, self.params, self.model, self.valve, SuspensionError)
        valved = [b.name for b in self.config.branches if b.kind == "normally_open_valve" and not b.option("inertance")]
        if self.compressible and valved:
            raise SuspensionError(
                f"{self.config.source}: its normally-open valves ({', '.join(valved)}) are modelled with "
                "incompressible oil only, as the thesis' interconnection valve: their opening follows their flow, and "
                "pressure-driven flow would need their drop law inverted (with inertance = true their flows are states)"
            )
        if isinstance(self.valve, valves.InterconnectionValve):
            self.valve.settings(self.config)  # refuses a configuration without pipes
            if self.valve.sensing != "pipe":
                raise SuspensionError(
                    "in the time domain the interconnection valve is flow-sensed (sensing='pipe'): "
                    "driven by the total drop it is bistable (README, findings) and would need "
                    "valve dynamics the thesis does not give"
                )
            if self.compressible:
                raise SuspensionError(
                    "the interconnection valve is modelled with incompressible struts only: with "
                    "pressure-driven pipe flow its drop law would have to be inverted"
                )

    # ---- names ------------------------------------------------------------------------------
    @property
    def forces_name(self) -> str:
        """Name of the generated strut-force function of this circuit (incompressible; ``_thermal`` with a thermal
        gas)."""
        return f"forces_{self.config.key}" + ("" if self.gas == "polytropic" else "_thermal")

    @property
    def compressible_name(self) -> str:
        """Name of the generated compressible model of this circuit (node pressures as states; ``_thermal`` with a
        thermal gas)."""
        return f"compressible_{self.config.key}" + ("" if self.gas == "polytropic" else "_thermal")

    @cached_property
    def links(self) -> tuple[str, ...]:
        """The algebraic unknowns of an incompressible circuit: the flows of its links where oil can go more than one
        way (``Q_<branch>``), the drops of the damping valves that are the only way for their oil (``dp_<branch>``)."""
        inputs = hm.signature("derived", self.forces_name)["inputs"]
        return tuple(label for label, _ in inputs["z"]) if "z" in inputs else ()

    @property
    def states(self) -> tuple[str, ...]:
        """The suspension's own states (module docstring)."""
        if self.compressible:
            return tuple(hm.labels("derived", self.compressible_name, "s"))
        if "s" in hm.signature("derived", self.forces_name)["inputs"]:
            return tuple(hm.labels("derived", self.forces_name, "s"))
        return ()

    @property
    def scale(self) -> tuple[float, ...]:
        """Typical magnitude of each state (:data:`STATE_SCALE`)."""
        return tuple(next(v for k, v in STATE_SCALE.items() if s.startswith(k)) for s in self.states)

    @property
    def algebraic(self) -> tuple[str, ...]:
        """The suspension's algebraic variables: the normalised valve drops of incompressible struts, or the
        flows of a circuit's links."""
        if self.compressible:
            return ()
        if isinstance(self.valve, valves.DampingValve):
            return ("dp_12_l", "dp_12_r")
        return self.links

    @property
    def equilibrium(self) -> list[float]:
        """The suspension's states at static equilibrium: every pressure at its region's static pressure,
        the pistons and the links' volumes at 0."""
        vals = self.values
        labels = {n.label: n.name for n in self.config.nodes}
        out = []
        for s in self.states:
            if s.startswith("P_"):
                out.append(hm.static_pressure(self.config, vals, labels[s[2:]]))
            elif s.startswith("T_"):  # a thermal gas at rest: at the wall's temperature
                out.append(vals["T_w"])
            else:
                out.append(0.0)
        return out

    # ---- values -----------------------------------------------------------------------------
    @cached_property
    def values(self) -> dict[str, float]:
        """Symbol values of the circuit in this model, with the nominal static design (:func:`hpmodel.model.values`)
        and, with a thermal gas, its values (:func:`hpmodel.gas.thermal_values`)."""
        vals = self._circuit_values(self.model)
        if self.gas != "polytropic":
            vals.update(gas.thermal_values(self.config, vals, self.params, self.gas))
        return vals

    def own_setting(self, name: str) -> OwnSetting:
        """The circuit's own value ``name`` (:meth:`hpmodel.circuit.Circuit.own_setting`), refused as a
        :class:`SuspensionError`."""
        try:
            return self.config.own_setting(name)
        except ValueError as err:
            raise SuspensionError(str(err)) from None

    def _circuit_values(self, model: str) -> dict:
        """The symbol values of the circuit in ``model`` with :attr:`settings` in place of the file's own."""
        vals = hm.values(self.config, self.params, model)
        for name, value in self.settings:
            vals.update({symbol: value for symbol in self.own_setting(name).symbols})
        return vals

    @cached_property
    def free_symbols(self) -> ca.SX:
        """The parameter vector ``P`` (one entry per name in ``free``)."""
        return ca.SX.sym("P", len(self.free))

    def free_symbol(self, name: str) -> ca.SX | None:
        """The symbol of free parameter ``name``, or None where it is not free."""
        return self.free_symbols[self.free.index(name)] if name in self.free else None

    @property
    def free_values(self) -> list[float]:
        """Nominal values of ``free``: from ``params``, the valve's settings, the anti-roll bar of
        :func:`hpmodel.statics.roll_bar_stiffness` and the circuit's own orifice area where
        ``strut.orifice_area`` is 0."""
        flat = self.params.as_dict()
        nominal = {
            "valve.area_ratio": lambda: self.valve.area_ratio,
            "valve.transition_velocity": lambda: self.valve.transition(self.config),
            "valve.full_open_velocity": lambda: self.valve.full_open_velocity,
            **{
                n: functools.partial(lambda k: self.valve.settings(self.config)[k], n.removeprefix("valve."))
                for n in INTERCONNECTION_SETTINGS
            },
            "vehicle.roll_bar_stiffness": lambda: statics.roll_bar_stiffness(self.params, self.model),
            "strut.orifice_area": lambda: self.config.effective_orifice_area(self.params),
        }
        own = dict(self.settings)
        for name in self.free:
            if name.startswith("circuit."):
                nominal[name] = functools.partial(lambda n: own.get(n, self.own_setting(n).value), name)
        return [float(nominal[name]() if name in nominal else flat[name]) for name in self.free]

    def with_design(self, design: dict[str, float]) -> "Suspension":
        """Copy of this suspension with the values of ``design`` (names of :data:`FREE` -> value) in its parameters and
        valve, none of them free; a name it cannot take refused as ``free`` refuses it, a value outside its
        valid range naming it (the parameters through :meth:`Parameters.replace`, the valve's settings through
        the valve's own checks and thresholds)."""
        dataclasses.replace(self, free=tuple(design))  # the names: __post_init__'s checks
        own = {k: v for k, v in design.items() if k.startswith("circuit.")}
        for name, value in own.items():
            setting = self.own_setting(name)
            if not setting.low < value <= setting.high:
                raise SuspensionError(
                    f"{name} = {value!r} is out of range: valid range is ({setting.low:g}, {setting.high:g}]"
                )
        settings = tuple(sorted({**dict(self.settings), **own}.items()))
        design = {k: v for k, v in design.items() if not k.startswith("circuit.")}
        params = self.params.replace({k: v for k, v in design.items() if not k.startswith("valve.")})
        valve_settings = {k.removeprefix("valve."): v for k, v in design.items() if k.startswith("valve.")}
        valve = dataclasses.replace(self.valve, **valve_settings) if valve_settings else self.valve
        if isinstance(valve, valves.DampingValve):
            valves.thresholds(valve, self.config, params)
        elif isinstance(valve, valves.InterconnectionValve):
            valve.parameters(self.config, params, self.model)
        return dataclasses.replace(self, params=params, valve=valve, free=(), settings=settings)

    def _free(self, values: dict, model: str) -> dict:
        """``values`` with the ``free`` parameters' symbols in place of their nominal values; a free
        static deflection carries the static design of ``model`` (``P_40``, ``V_40``, ...) with it."""
        vals = dict(values)
        for i, name in enumerate(self.free):
            labels = self.own_setting(name).symbols if name.startswith("circuit.") else FREE[name]
            vals.update({label: self.free_symbols[i] for label in labels})
        if "strut.static_deflection" in self.free:
            design = "design" if self.config.published else f"design_{self.config.key}"
            state = hm.function(model, design)(hm.symbolic_vector(model, design, "p", vals))
            vals.update(zip(hm.labels(model, design, "state", "outputs"), ca.vertsplit(state)))
            if self.gas != "polytropic":  # the gases' masses follow their static pressures
                vals.update(gas.thermal_values(self.config, vals, self.params, self.gas))
        return vals

    @cached_property
    def _symbol_values(self) -> dict:
        """Symbol values of the strut functions, with the ``free`` ones symbolic."""
        return self._free(self.values, self.model)

    @cached_property
    def _derived_values(self) -> dict:
        """Symbol values of the derived model (its design), with the ``free`` ones symbolic."""
        return self._free(self._circuit_values("derived"), "derived")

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
        p = valves.damping_valve_parameters(self.valve, self.config, self.params)
        free = [self.free_symbol(n) for n in ("strut.orifice_area", *DAMPING_SETTINGS)]
        if all(f is None for f in free):
            return p[0], p, valves.LAWS.index(self.valve.law), p[3]
        nominal = (p[0], p[1], self.valve.transition(self.config), self.valve.full_open_velocity)
        a, g, v_cl, v_ch = (n if f is None else f for n, f in zip(nominal, free))
        low = p[2] * (p[0] * v_cl / (a * nominal[2])) ** 2
        high = ca.fmax(p[3] * (p[0] * p[1] * v_ch / (a * g * nominal[3])) ** 2, low * (1 + 1e-9))
        return p[0], ca.vertcat(a, g, low, high, p[4]), valves.LAWS.index(self.valve.law), p[3]

    # ---- the forces ---------------------------------------------------------------------------
    def output(self, x: ca.SX, v: ca.SX, S: ca.SX, Z: ca.SX, a: ca.SX | None = None) -> Output:
        """Strut forces and what they carry at compressions ``x``, velocities ``v``, the suspension's states ``S``
        and algebraic variables ``Z`` (:attr:`states`, :attr:`algebraic`), and the struts' compression accelerations
        ``a`` (the oil's inertia in a circuit's pipes with ``inertance = true``: forces linear in them, an added
        mass; None: a steady motion, ``a = 0``)."""
        if self.compressible:
            return self._compressible(x, v, S)
        if isinstance(self.valve, valves.DampingValve):
            force, residual, pressure = self._with_valve(x, v, Z)
            return Output(
                force,
                ca.SX(0, 1),
                residual,
                pressure,
                self._gas(self._derived(x, v)),
                {},
                None,
                self._derived(x, v)["energy"],
            )
        taken = hm.signature(self.model, self.forces_name)["inputs"]
        extra = {k: u for k, u in (("s", S), ("z", Z), ("a", ca.DM.zeros(2) if a is None else a)) if k in taken}
        if extra:  # a circuit's own states, algebraic unknowns or the struts' accelerations (derived model)
            out = hm.function(self.model, self.forces_name)(x=x, v=v, p=self._force_p(), **extra)
            derived = out
            residual = out["residual"] / algebraic_scale(self.links) if self.links else ca.SX(0, 1)
            rate = out["rate"] if self.states else ca.SX(0, 1)
        else:
            out = hm.function(self.model, self.forces_name)(x=x, v=v, p=self._force_p())
            derived = self._derived(x, v)
            residual, rate = ca.SX(0, 1), ca.SX(0, 1)
        force = out["F"]
        pressure = self._pressures(derived)
        if self.valve is not None:
            force, pressure = self._with_interconnection_valve(x, v, out, pressure)
        return Output(force, rate, residual, pressure, self._gas(out), {}, None, ca.sum1(derived["energy"]))

    def _gas(self, out) -> dict:
        return dict(zip(hm.labels(self.model, self.forces_name, "V_4", "outputs"), ca.vertsplit(out["V_4"])))

    def _compressible(self, x, v, S) -> Output:
        """Strut forces, state rates, gas and oil volumes, chamber pressures and floating-piston stop forces
        of the compressible circuit; with a damping valve each strut's 1-2 orifice takes the valve area of its
        own drop ``P_1 - P_2`` (explicit)."""
        name = self.compressible_name
        f = hm.function("derived", name)
        vals = self._symbol_values
        if not self.piston_stops:  # the thesis' floating piston: no stop
            vals = {**vals, "k_f": 0.0, "c_f": 0.0}
        labels = hm.labels("derived", name, "s")
        pressure = {label: S[i] for i, label in enumerate(labels) if label.startswith("P_")}
        if self.valve is None:
            out = f(x=x, v=v, s=S, p=hm.symbolic_vector("derived", name, "p", vals))
            rate, first = out["rate"], out
        else:
            _, p, law, _ = self._valve_law
            area = hm.function("common", "damping_valve")
            calls = {}
            for side in "lr":
                drop = S[labels.index(f"P_1{side}")] - S[labels.index(f"P_2{side}")]
                calls[side] = f(
                    x=x, v=v, s=S, p=hm.symbolic_vector("derived", name, "p", {**vals, "A_12": area(drop, p)[law]})
                )
            rate = ca.vertcat(
                *[
                    calls[label[-1]]["rate"][i] if label[2] in "12" else calls["l"]["rate"][i]
                    for i, label in enumerate(labels)
                ]
            )
            first = calls["l"]
        gas = dict(zip(hm.labels("derived", name, "V_4", "outputs"), ca.vertsplit(first["V_4"])))
        oil = dict(zip(hm.labels("derived", name, "V_oil", "outputs"), ca.vertsplit(first["V_oil"])))
        return Output(first["F"], rate, ca.SX(0, 1), pressure, gas, oil, first["F_seat"], None)

    def _derived(self, x, v, area=None) -> dict:
        """The derived pair at the motion (its flows follow from continuity in both models)."""
        vals = self._derived_values if area is None else {**self._derived_values, "A_12": area}
        return hm.function("derived", self.forces_name)(
            x=x, v=v, p=hm.symbolic_vector("derived", self.forces_name, "p", vals)
        )

    def _derived_flows(self, x, v) -> dict:
        """Restriction flows by label (continuity: the same in both models)."""
        q = self._derived(x, v)["Q"]
        return {k: q[i] for i, k in enumerate(hm.labels("derived", self.forces_name, "Q", "outputs"))}

    def _pressures(self, out) -> dict:
        """Absolute chamber pressures by label (``P_1l`` ...) of the derived model's output ``out`` (the gas
        pressures ``P_4`` left out: the gas volumes say what the gas does)."""
        labels = hm.labels("derived", self.forces_name, "P", "outputs")
        return {k: out["P"][i] for i, k in enumerate(labels) if not k.startswith("P_4")}

    def _with_interconnection_valve(self, x, v, out, pressure):
        """Forces with the normally-open valve in each pipe (eqs 2.113-2.114, 3.8-3.11).

        Each strut's FDL comes from the pipe that feeds its chamber 3 (continuity: its flow is
        ``A_3`` times the strut's own velocity) and is linear in that pipe's drop, ``FDL = B dp``;
        the valve replaces the laminar drop by the valve-and-pipe drop of the generated
        ``interconnection_valve`` at the pipe's flow, with the opening set by the flow-sensed control drop.
        Chamber 3 of that strut then sits below its upstream chamber by the derived model's
        valve-and-pipe drop instead of the laminar one (``pressure`` is corrected accordingly).
        """
        valve = self.valve
        f = hm.function(self.model, "interconnection_valve")
        settings = {n.removeprefix("valve."): self.free_symbol(n) for n in INTERCONNECTION_SETTINGS if n in self.free}
        p = valve.parameters(self.config, self.params, self.model, **settings)
        nominal = valve.parameters(self.config, self.params, self.model) if settings else p  # B's laminar drop
        flows = self._derived_flows(x, v)
        derived = hm.function("derived", "interconnection_valve")
        derived_p = valve.parameters(self.config, self.params, "derived", **settings)
        fdl, pressure = [], dict(pressure)
        for side in "lr":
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
        fdl = hm.evaluate(
            self.model,
            self.forces_name,
            x=[0.0, 0.0],
            v=unit,
            p=hm.vector(self.model, self.forces_name, "p", self.values),
        )["FDL"]["lr".index(side)]
        q = hm.evaluate(
            "derived",
            self.forces_name,
            x=[0.0, 0.0],
            v=unit,
            p=hm.vector("derived", self.forces_name, "p", hm.values(self.config, self.params, "derived")),
        )["Q"]
        flow = q[hm.labels("derived", self.forces_name, "Q", "outputs").index(label)]
        laminar = float(hm.function(self.model, "interconnection_valve")(0.0, flow, p)[3])
        return float(fdl) / laminar

    def _with_valve(self, x, v, Z):
        """Forces with each strut's valve area, the residuals of the valve drops, and the chamber pressures of
        each strut at its own valve area."""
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
        side = [
            at[0]["F_spring"][0] + at[0]["FDS"][0] + at[1]["FDC"][0] + at[0]["FDL"][0],
            at[1]["F_spring"][1] + at[1]["FDS"][1] + at[0]["FDC"][1] + at[1]["FDL"][1],
        ]
        # chambers 1 and 2 follow their own strut's valve; chamber 3 the strut whose chamber feeds it
        # (its own in UC, the other strut's through the pipe when interconnected)
        at_area = [self._pressures(self._derived(x, v, a)) for a in areas]
        feeding = {"1": "lr", "2": "lr", "3": "rl" if self.config.interconnected else "lr"}
        pressure = {k: at_area[feeding[k[2]].index(k[-1])][k] for k in at_area[0]}
        return ca.vertcat(*side), ca.vertcat(*residuals), pressure
