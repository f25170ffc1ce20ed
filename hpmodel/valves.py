"""Valves: the shim-stack damping valve in the main piston (section 3.3, eq 3.6, Fig 3.8) and
the normally-open valve in the interconnecting pipes (sections 2.6, 3.4.2, eqs 2.113-2.114,
3.8-3.11, Figs 3.10-3.11; :class:`InterconnectionValve`). Both enter the force functions
through the symbol values they set (``A_12``, or the equivalent pipe length ``L_p``).

Damping valve.

The valve adds flow area to the orifices between chambers 1 and 2 as the pressure drop
across them grows: the total area rises from the orifice area ``A`` at ``P_cl`` to
``G A`` at ``P_ch`` (eq 3.6). The thresholds follow from the thesis' statements: the valve
starts to open at the transition velocity (0.15 m/s for UC, 0.045 m/s for IC struts) and is
fully open near 0.6 m/s, so ``P_cl`` is the orifice drop at the transition velocity and
``P_ch`` the drop through the full area ``G A`` at the full-open velocity.

The opening depends on the drop, and the drop on the opening: for a flow ``Q`` the drop is
the root of ``dp A(dp)^2 - rho Q^2 / (2 C_d^2) = 0``, found by CasADi's Newton rootfinder.
The law comes in two forms: ``exact`` (eq 3.6 as printed, piecewise, continuously
differentiable) and ``smooth`` (C-infinity, the normalised drop passed through a smooth
clamp of width ``smoothing``), for integrators and Ipopt. They agree to ``O(smoothing^2)``
away from the two transitions.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from hpmodel import circuit as hc
from hpmodel import console, inputs
from hpmodel import model as hm
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters

__all__ = [
    "area",
    "as_branches",
    "BRANCH_SUFFIX",
    "damping_valve_parameters",
    "DampingValve",
    "DEFAULTS",
    "effective_area",
    "INTERCONNECTION_VALVE_LAWS",
    "InterconnectionValve",
    "LAWS",
    "name",
    "OPENING_LAWS",
    "orifice_flow",
    "pipe_flow",
    "SENSING",
    "SETTING_RANGES",
    "thresholds",
    "TRANSITION_VELOCITY",
    "Valve",
    "ValveError",
    "variants",
]

LAWS = ("exact", "smooth")
#: transition velocities of section 3.3 [m/s]
TRANSITION_VELOCITY = {"unconnected": 0.15, "interconnected": 0.045}


class ValveError(ValueError):
    """Invalid valve settings, or a drop that cannot be solved for."""


@dataclass(frozen=True)
class DampingValve:
    """Settings of the shim-stack valve (section 3.3).

    Parameters
    ----------
    area_ratio : float
        ``G``: full valve-plus-orifice area over orifice area; Fig 3.8 uses 2, 2.5 and 3.
        ``G = 1`` is a valve that never adds area, the same as no valve.
    transition_velocity : float or None
        Strut velocity [m/s] at which the valve starts to open; None: 0.15 (UC), 0.045 (IC).
    full_open_velocity : float
        Strut velocity [m/s] at which the valve is fully open (section 3.3: near 0.6).
    law : {"exact", "smooth"}
    smoothing : float
        Width of the smooth law, as a fraction of ``P_ch - P_cl``.
    """

    area_ratio: float = 2.5
    transition_velocity: float | None = None
    full_open_velocity: float = 0.6
    law: str = "exact"
    smoothing: float = 0.05

    def __post_init__(self):
        inputs.number(self.area_ratio, "valve area_ratio", ValveError, low=1.0, high=20.0)
        inputs.choice(self.law, "valve law", LAWS, ValveError)
        inputs.number(self.smoothing, "valve smoothing", ValveError, low=0.0, high=0.5, low_open=True)
        inputs.number(
            self.full_open_velocity, "valve full_open_velocity", ValveError, low=0.0, low_open=True, unit="m/s"
        )
        v = self.transition_velocity
        if (
            v is not None
            and not 0 < inputs.number(v, "valve transition_velocity", ValveError) < self.full_open_velocity
        ):
            raise ValveError(
                f"valve transition_velocity = {v} m/s is out of range: valid range is "
                f"(0, full_open_velocity = {self.full_open_velocity}) m/s"
            )

    def transition(self, config: Circuit) -> float:
        """Transition velocity [m/s] for ``config`` (section 3.3)."""
        if self.transition_velocity is not None:
            return self.transition_velocity
        return TRANSITION_VELOCITY["interconnected" if config.interconnected else "unconnected"]

    def effective(self, config: Circuit, params: Parameters, model: str, velocities: Sequence[float]) -> dict:
        """Symbol values that put the valve at its opening for strut velocities ``velocities``."""
        area, _ = effective_area(self, config, params, orifice_flow(config, params, velocities))
        return {"A_12": area}


def orifice_flow(config: Circuit, params: Parameters, velocities: Sequence[float]) -> float:
    """|flow| [m^3/s] through the 1-2 orifices of the right strut at strut velocities ``[v_l, v_r]``.

    In vertical and roll motion both struts' orifices carry the same magnitude.
    """
    return _right_flow(config, params, velocities, lambda k: k == "Q_orifice_12_r")


def thresholds(valve: DampingValve, config: Circuit, params: Parameters) -> tuple[float, float]:
    """``(P_cl, P_ch)`` [Pa] from the transition and full-open velocities."""
    rho, cd = params.fluid.density, params.fluid.discharge_coefficient
    area = config.effective_orifice_area(params)
    v_low, v_high = valve.transition(config), valve.full_open_velocity
    q_low = orifice_flow(config, params, [v_low, v_low])
    q_high = orifice_flow(config, params, [v_high, v_high])
    p_low = rho / 2 * (q_low / (cd * area)) ** 2
    p_high = rho / 2 * (q_high / (cd * valve.area_ratio * area)) ** 2
    if valve.area_ratio > 1 and not p_high > p_low:
        raise ValveError(
            f"valve opens fully below its transition: P_ch = {p_high:.4g} Pa <= P_cl = {p_low:.4g} Pa; "
            "lower area_ratio or raise full_open_velocity"
        )
    return p_low, max(p_high, p_low * (1 + 1e-9))


def damping_valve_parameters(valve: DampingValve, config: Circuit, params: Parameters) -> list[float]:
    """The parameter vector ``p`` of the generated ``damping_valve`` law (eq 3.6): the effective orifice area
    [m^2], the area ratio G, the opening and fully-open drops [Pa] (:func:`thresholds`) and the smoothing."""
    p_low, p_high = thresholds(valve, config, params)
    return [config.effective_orifice_area(params), valve.area_ratio, p_low, p_high, valve.smoothing]


def area(valve: DampingValve, config: Circuit, params: Parameters, drops: Iterable[float]) -> np.ndarray:
    """Total flow area [m^2] at each pressure drop [Pa] (eq 3.6, Fig 3.8(a))."""
    p = damping_valve_parameters(valve, config, params)
    index = LAWS.index(valve.law)
    return np.array([hm.evaluate(hm.COMMON, "damping_valve", dp=d, p=p)["area"][index] for d in drops])


def effective_area(valve: DampingValve, config: Circuit, params: Parameters, flow: float) -> tuple[float, float]:
    """``(area, drop)`` at orifice flow ``flow`` [m^3/s]: the root of the implicit relation."""
    rho, cd = params.fluid.density, params.fluid.discharge_coefficient
    p = damping_valve_parameters(valve, config, params)
    target = rho * flow**2 / (2 * cd**2)
    if target == 0:
        return p[0], 0.0
    d = ca.SX.sym("dp")
    a = hm.function(hm.COMMON, "damping_valve")(d, p)[LAWS.index(valve.law)]
    scale = target / p[0] ** 2  # the drop through the bare orifices
    residual = ca.Function("valve_residual", [d], [(d * a**2 - target) / (scale * p[0] ** 2)])
    solve = ca.rootfinder("valve_drop", "newton", residual, {"abstol": 1e-12, "max_iter": 100})
    try:
        drop = float(console.solve(solve, scale))
    except RuntimeError as err:
        raise hm.ModelError(f"damping valve: no pressure drop found for flow {flow:.4g} m^3/s: {err}") from None
    if not (math.isfinite(drop) and drop > 0):
        raise hm.ModelError(f"damping valve: the root for flow {flow:.4g} m^3/s is {drop}, not a positive drop")
    return float(hm.evaluate(hm.COMMON, "damping_valve", dp=drop, p=p)["area"][LAWS.index(valve.law)]), drop


#: orders of the generated ``interconnection_valve`` outputs: (opening law, form)
INTERCONNECTION_VALVE_LAWS = (("linear", "exact"), ("cosine", "exact"), ("linear", "smooth"), ("cosine", "smooth"))
OPENING_LAWS = ("cosine", "linear")
SENSING = ("pipe", "total")
#: ranges of the settings that fits may estimate (bounds of :mod:`hpmodel.fitting`)
SETTING_RANGES = {"minimum_diameter": (0.001, 0.029), "closing_velocity": (0.001, 0.5), "closed_velocity": (0.05, 1.5)}


@dataclass(frozen=True)
class InterconnectionValve:
    """Normally-open valve in each interconnecting pipe (sections 2.6, 3.4.2, eqs 2.113-2.114, 3.8-3.11).

    The opening falls from the pipe bore ``D`` to ``d`` as the control drop rises from
    ``P_cl`` to ``P_ch`` (eq 2.113 linear, eq 2.114 cosine); the flow through it is an
    orifice meter with the Stolz coefficient (eqs 3.8-3.10) in series with the laminar pipe
    (eq 3.11). The thresholds are set, as section 3.4.2 sets them, by strut velocities in
    vertical mode: the valve starts to close at ``closing_velocity`` and reaches ``d`` at
    ``closed_velocity``.

    Parameters
    ----------
    minimum_diameter : float or None
        ``d`` [m]; None: the identified default of the layout (:data:`DEFAULTS`).
    closing_velocity, closed_velocity : float or None
        Strut velocities [m/s] that fix ``P_cl`` and ``P_ch``; None: :data:`DEFAULTS`.
    severity : float
        ``K`` of eq 2.114; 2 closes monotonically onto ``d`` (the smooth form always uses 2).
    opening_law : {"cosine", "linear"}
    law : {"exact", "smooth"}
        Exact piecewise law, or the C-infinity form (smooth clamp of width ``smoothing``).
    sensing : {"pipe", "total"}
        What drives the valve. ``"pipe"``: the laminar drop of the open pipe, a signal
        proportional to the pipe flow (a flow-sensing valve); the drop is explicit in the
        flow. ``"total"``: the total drop across pipe and valve, which itself depends on the
        opening; the drop is the root of ``T = drop(opening(T), Q)``, found by CasADi's Newton
        rootfinder on the branch reached from rest (the lowest root). That loop is bistable: its
        gain ``4 T (D - d) / (D_v (P_ch - P_cl))`` (linear law) exceeds 1 near closure, so the
        valve snaps shut instead of closing progressively (see docs/findings.md).
    taps : (float, float)
        Tap distances ``L_1``, ``L_2`` over the pipe diameter in eq 3.9; the thesis does not
        state them: corner taps (0, 0).
    """

    minimum_diameter: float | None = None
    closing_velocity: float | None = None
    closed_velocity: float | None = None
    severity: float = 2.0
    opening_law: str = "cosine"
    law: str = "exact"
    smoothing: float = 0.05
    sensing: str = "pipe"
    taps: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self):
        for name, value, valid in (
            ("opening_law", self.opening_law, OPENING_LAWS),
            ("law", self.law, LAWS),
            ("sensing", self.sensing, SENSING),
        ):
            inputs.choice(value, f"interconnection valve {name}", valid, ValveError)
        inputs.number(self.severity, "valve severity", ValveError, low=1.0, high=4.0)
        inputs.number(self.smoothing, "valve smoothing", ValveError, low=0.0, high=0.5, low_open=True)
        for name in ("minimum_diameter", "closing_velocity", "closed_velocity"):
            value = getattr(self, name)
            if value is not None and not inputs.number(value, f"valve {name}", ValveError) > 0:
                raise ValveError(f"valve {name} = {value} must be positive and finite")
        taps = inputs.numbers(self.taps, "valve taps", ValveError)
        if len(taps) != 2 or any(not 0 <= t <= 10 for t in taps):
            raise ValveError(f"valve taps = {self.taps} are out of range: two values in [0, 10]")

    @property
    def output(self) -> int:
        """Index of this law among the outputs of the generated ``interconnection_valve``."""
        return INTERCONNECTION_VALVE_LAWS.index((self.opening_law, self.law))

    def settings(self, config: Circuit) -> dict[str, float]:
        """``d`` [m], closing and closed velocities [m/s] for ``config``, defaults filled in."""
        if not config.interconnected:
            raise ValveError(f"{config.name} has no interconnecting pipes for an interconnection valve")
        given = {
            "minimum_diameter": self.minimum_diameter,
            "closing_velocity": self.closing_velocity,
            "closed_velocity": self.closed_velocity,
        }
        out = {k: DEFAULTS[config.key][k] if v is None else v for k, v in given.items()}
        if not out["closing_velocity"] < out["closed_velocity"]:
            raise ValveError(
                f"valve closing_velocity = {out['closing_velocity']} m/s must be below "
                f"closed_velocity = {out['closed_velocity']} m/s"
            )
        return out

    def _p(self, params: Parameters, d, p_low, p_high):
        return ca.vertcat(
            params.pipe.diameter,
            d,
            p_low,
            p_high,
            self.severity,
            self.smoothing,
            params.fluid.density,
            params.fluid.viscosity,
            params.pipe.length,
            *self.taps,
        )

    def thresholds(self, config: Circuit, params: Parameters, model: str, **settings: float | ca.SX) -> tuple:
        """``(P_cl, P_ch)`` [Pa]: the control drop at the closing velocity with the valve open,
        and at the closed velocity with the valve at ``d``. ``settings`` (``minimum_diameter``,
        ``closing_velocity``, ``closed_velocity``) may be CasADi symbols."""
        s = {**self.settings(config), **settings}
        unit = pipe_flow(config, params, [1.0, 1.0])  # pipe flow per unit strut velocity
        low, high = unit * s["closing_velocity"], unit * s["closed_velocity"]
        f = hm.function(model, "interconnection_valve")
        p = self._p(params, s["minimum_diameter"], 0.0, 1.0)  # unit thresholds: dp = 0 open, 1e6 at d
        if self.sensing == "pipe":
            return f(0.0, low, p)[3], f(0.0, high, p)[3]
        return f(0.0, low, p)[0][self.output], f(1e6, high, p)[0][self.output]

    def parameters(self, config: Circuit, params: Parameters, model: str, **settings: float | ca.SX) -> ca.DM | ca.SX:
        """The ``p`` input of the generated ``interconnection_valve`` (``settings`` as for :meth:`thresholds`)."""
        if params.pipe.count != 1:
            raise ValveError(
                f"the interconnection valve is modelled in a single pipe; pipe.count = {params.pipe.count} (valid: 1)"
            )
        s = {**self.settings(config), **settings}
        if isinstance(s["minimum_diameter"], float) and not s["minimum_diameter"] < params.pipe.diameter:
            raise ValveError(
                f"valve minimum_diameter = {s['minimum_diameter']} m is out of range: valid range "
                f"is (0, pipe.diameter = {params.pipe.diameter}) m"
            )
        return self._p(params, s["minimum_diameter"], *self.thresholds(config, params, model, **settings))

    def _solve(self, config: Circuit, params: Parameters, model: str, flow, **settings):
        """``(control, total drop, p)`` at pipe flow ``flow`` >= 0 [m^3/s] (see :meth:`total_drop`)."""
        p = self.parameters(config, params, model, **settings)
        f = hm.function(model, "interconnection_valve")
        if self.sensing == "pipe":
            control = f(0.0, flow, p)[3]
            return control, f(control, flow, p)[0][self.output], p
        if flow == 0:
            return 0.0, 0.0, p
        t = ca.SX.sym("T")
        g = ca.Function("valve_residual", [t], [t - f(t, flow, p)[0][self.output]])
        grid = float(f(0.0, flow, p)[0][self.output]) * np.geomspace(1.0, 1e5, 2000)
        values = np.array(g.map(len(grid))(grid).full()).ravel()
        crossing = np.flatnonzero(np.diff(np.sign(values)) != 0)
        if values[0] >= 0:
            return float(grid[0]), float(grid[0]), p
        if not crossing.size:
            raise hm.ModelError(
                f"interconnection valve: no total drop found for flow {flow:.4g} m^3/s "
                f"between {grid[0]:.4g} and {grid[-1]:.4g} Pa"
            )
        lo, hi = grid[crossing[0]], grid[crossing[0] + 1]
        solve = ca.rootfinder("valve_total_drop", "newton", g, {"abstol": 1e-6, "max_iter": 100})
        try:
            root = float(solve(0.5 * (lo + hi)))
        except RuntimeError as err:
            raise hm.ModelError(f"interconnection valve: Newton failed for flow {flow:.4g} m^3/s: {err}") from None
        if not lo * (1 - 1e-9) <= root <= hi * (1 + 1e-9):
            raise hm.ModelError(
                f"interconnection valve: Newton left the bracket [{lo:.6g}, {hi:.6g}] Pa "
                f"for flow {flow:.4g} m^3/s (root {root:.6g})"
            )
        return root, root, p

    def total_drop(
        self, config: Circuit, params: Parameters, model: str, flow: float | ca.SX, **settings: float | ca.SX
    ) -> float | ca.DM | ca.SX:
        """Total drop [Pa] across valve and pipe at pipe flow ``flow`` >= 0 [m^3/s].

        Explicit for ``sensing="pipe"`` (and then CasADi-symbolic in ``flow`` and ``settings``);
        for ``sensing="total"`` the lowest root of ``T - drop(T, Q)``, bracketed on a grid and
        polished by Newton.
        """
        return self._solve(config, params, model, flow, **settings)[1]

    def state(self, config: Circuit, params: Parameters, model: str, flow: float) -> dict[str, float]:
        """Opening [m], discharge coefficient and drops [Pa] at pipe flow ``flow`` [m^3/s]."""
        flow = abs(float(flow))
        control, drop, p = self._solve(config, params, model, flow)
        control, drop = float(control), float(drop)
        out = hm.function(model, "interconnection_valve")(control, flow, p)
        return {
            "opening_m": float(out[1][self.output]),
            "discharge_coefficient": float(out[2][self.output]),
            "control_pa": control,
            "total_drop_pa": drop,
        }

    def effective(
        self, config: Circuit, params: Parameters, model: str, velocities: Sequence[float], **settings: float | ca.SX
    ) -> dict:
        """Symbol values that put the valve into the force functions at strut velocities
        ``velocities``: the pipe length whose laminar drop (the generated ``sensed``) is the
        valve's total drop."""
        self.settings(config)
        flow = pipe_flow(config, params, velocities)
        if flow == 0:
            return {}
        _, drop, p = self._solve(config, params, model, flow, **settings)
        laminar = hm.function(model, "interconnection_valve")(0.0, flow, p)[3]
        return {"L_p": params.pipe.length * drop / laminar}


def _right_flow(config: Circuit, params: Parameters, velocities, restriction) -> float:
    """|flow| [m^3/s] of the first restriction whose label ``restriction(label)`` accepts, at
    strut velocities ``[v_l, v_r]`` and static equilibrium (derived model)."""
    name = f"forces_{config.key}"
    p = hm.vector("derived", name, "p", hm.values(config, params, "derived"))
    q = hm.evaluate("derived", name, x=[0.0, 0.0], v=velocities, p=p)["Q"]
    labels = hm.labels("derived", name, "Q", "outputs")
    return abs(float(q[next(i for i, k in enumerate(labels) if restriction(k))]))


def pipe_flow(config: Circuit, params: Parameters, velocities: Sequence[float]) -> float:
    """|flow| [m^3/s] in the pipe feeding the right strut's chamber 3 at ``[v_l, v_r]``."""
    return _right_flow(config, params, velocities, lambda k: k.startswith("Q_pipe") and k.endswith("_3r"))


#: defaults per layout. Section 3.4.2 states that the valve starts to close at 0.08 m/s and
#: d = 3 mm for IC-IIa. ``minimum_diameter`` and ``closed_velocity`` are identified from
#: Table 3.6 (published model, exact cosine law, pipe sensing, closing at 0.08 m/s; Ipopt least
#: squares, :func:`hpmodel.identification.identify_interconnection_valve`): IC-I/IC-II
#: d = 3.09 mm (SE 0.02 mm), 0.418 m/s (SE 0.005 m/s); IC-IIa d = 2.97 mm (SE 0.02 mm; the stated
#: 3 mm kept), 0.313 m/s (SE 0.003 m/s). The fits leave most cells of the table unmet (docs/findings.md).
DEFAULTS = {
    "cross_13": {"minimum_diameter": 0.00309, "closing_velocity": 0.08, "closed_velocity": 0.418},
    "cross_23": {"minimum_diameter": 0.003, "closing_velocity": 0.08, "closed_velocity": 0.313},
}

Valve = DampingValve | InterconnectionValve


#: the names of a preset's circuit with the thesis' valve as branches, by valve kind
BRANCH_SUFFIX = {DampingValve: "DV", InterconnectionValve: "NOV"}


def as_branches(valve: Valve, config: Circuit, params: Parameters) -> Circuit:
    """``config`` (a thesis preset) with ``valve`` as branches of its file, at the thresholds ``valve`` sets for
    ``params``: a damping valve (``damping_valve``, eq 3.6) in place of each strut's 1-2 orifices, a normally-open
    valve (``normally_open_valve``, eqs 2.113-2.114, 3.8-3.11, flow-sensed) in place of each pipe. Its derived model
    (:mod:`derive.network`) is the thesis' valve path of :mod:`hpmodel.suspension`, derived instead of solved at run
    time; its thresholds are pressures, fixed, where the thesis' follow the velocities it states."""
    inputs.model_arguments(config, params, "derived", valve, ValveError)  # a thesis preset, and a valve
    if isinstance(valve, InterconnectionValve):
        if valve.sensing != "pipe":
            raise ValveError("a normally-open valve branch is flow-sensed: sensing='pipe' (the time-domain valve)")
        settings = valve.settings(config)
        p_low, p_high = (float(t) for t in valve.thresholds(config, params, "derived"))
        valve.parameters(config, params, "derived")  # refuses pipe.count != 1 and d >= D
        own = {
            "minimum_diameter": settings["minimum_diameter"],
            "closing_pressure": p_low,
            "closed_pressure": p_high,
            "severity": valve.severity,
            "smoothing": valve.smoothing,
            "upstream_tap": valve.taps[0],
            "downstream_tap": valve.taps[1],
        }
        options = (("opening_law", valve.opening_law), ("law", valve.law))
        kind, replaced = "normally_open_valve", [b for b in config.branches if b.kind == "pipe"]
    else:
        p_low, p_high = thresholds(valve, config, params)
        own = {
            "area_ratio": valve.area_ratio,
            "opening_pressure": p_low,
            "full_open_pressure": p_high,
            "smoothing": valve.smoothing,
        }
        options = (("law", valve.law),)
        kind = "damping_valve"
        ends = {b.name: {config.node(n).chamber for n in (b.upstream, b.downstream)} for b in config.branches}
        replaced = [b for b in config.branches if ends[b.name] == {"1", "2"}]
    branches = tuple(
        dataclasses.replace(
            b, name=b.name.replace(b.kind, kind, 1), kind=kind, settings=tuple(own.items()), options=options
        )
        if b in replaced
        else b
        for b in config.branches
    )
    name_ = f"{config.name}-{BRANCH_SUFFIX[type(valve)]}"
    what = "damping valves in the struts" if kind == "damping_valve" else "normally-open valves in the pipes"
    out = dataclasses.replace(
        config,
        name=name_,
        description=f"{config.description}; the thesis' {what} as branches",
        branches=branches,
        published=None,
        source=name_,
    )
    return hc.parse(hc.to_toml(out), name_)


def name(valve: Valve | None) -> str:
    """``"none"``, ``"damping"`` or ``"interconnection"``: the kind of ``valve``, as results name it."""
    return {type(None): "none", DampingValve: "damping", InterconnectionValve: "interconnection"}[type(valve)]


def variants(config: Circuit) -> list[tuple[str, Valve | None]]:
    """``(name, valve)`` for no valve and each valve ``config`` can carry, at their default settings (the thesis'
    valves are set for its own circuits: a circuit of the user's carries none)."""
    if not config.published:
        return [("none", None)]
    choices = [("none", None), ("damping", DampingValve())]
    if config.interconnected:
        choices.append(("interconnection", InterconnectionValve()))
    return choices
