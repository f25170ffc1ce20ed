"""Shim-stack damping valve in the main piston (thesis section 3.3, eq 3.6, Fig 3.8).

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

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from hpmodel import model as hm
from hpmodel.configs import Configuration
from hpmodel.params import Parameters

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
        if not (math.isfinite(self.area_ratio) and 1.0 <= self.area_ratio <= 20.0):
            raise ValveError(f"valve area_ratio = {self.area_ratio} is out of range: valid range is [1, 20]")
        if self.law not in LAWS:
            raise ValveError(f"unknown valve law {self.law!r}; valid: {', '.join(LAWS)}")
        if not (math.isfinite(self.smoothing) and 0 < self.smoothing <= 0.5):
            raise ValveError(f"valve smoothing = {self.smoothing} is out of range: valid range is (0, 0.5]")
        if not (math.isfinite(self.full_open_velocity) and self.full_open_velocity > 0):
            raise ValveError(f"valve full_open_velocity = {self.full_open_velocity} m/s must be positive")
        v = self.transition_velocity
        if v is not None and not (math.isfinite(v) and 0 < v < self.full_open_velocity):
            raise ValveError(f"valve transition_velocity = {v} m/s is out of range: valid range is "
                             f"(0, full_open_velocity = {self.full_open_velocity}) m/s")

    def transition(self, config: Configuration) -> float:
        """Transition velocity [m/s] for ``config`` (section 3.3)."""
        if self.transition_velocity is not None:
            return self.transition_velocity
        return TRANSITION_VELOCITY["interconnected" if config.interconnected else "unconnected"]


def orifice_flow(config: Configuration, params: Parameters, velocities) -> float:
    """|flow| [m^3/s] through the 1-2 orifices of the right strut at strut velocities ``[v_l, v_r]``.

    In vertical and roll motion both struts' orifices carry the same magnitude.
    """
    name = f"forces_{config.layout}"
    p = hm.vector("derived", name, "p", hm.values(config, params, "derived"))
    q = hm.evaluate("derived", name, x=[0.0, 0.0], v=velocities, p=p)["Q"]
    return abs(float(q[hm.labels("derived", name, "Q", "outputs").index("Q_orifice_12_r")]))


def thresholds(valve: DampingValve, config: Configuration, params: Parameters) -> tuple[float, float]:
    """``(P_cl, P_ch)`` [Pa] from the transition and full-open velocities."""
    rho, cd = params.fluid.density, params.fluid.discharge_coefficient
    area = config.effective_orifice_area(params)
    v_low, v_high = valve.transition(config), valve.full_open_velocity
    q_low = orifice_flow(config, params, [v_low, v_low])
    q_high = orifice_flow(config, params, [v_high, v_high])
    p_low = rho / 2 * (q_low / (cd * area)) ** 2
    p_high = rho / 2 * (q_high / (cd * valve.area_ratio * area)) ** 2
    if valve.area_ratio > 1 and not p_high > p_low:
        raise ValveError(f"valve opens fully below its transition: P_ch = {p_high:.4g} Pa <= P_cl = {p_low:.4g} Pa; "
                         "lower area_ratio or raise full_open_velocity")
    return p_low, max(p_high, p_low * (1 + 1e-9))


def _valve_p(valve: DampingValve, config: Configuration, params: Parameters) -> list[float]:
    p_low, p_high = thresholds(valve, config, params)
    return [config.effective_orifice_area(params), valve.area_ratio, p_low, p_high, valve.smoothing]


def area(valve: DampingValve, config: Configuration, params: Parameters, drops) -> np.ndarray:
    """Total flow area [m^2] at each pressure drop [Pa] (eq 3.6, Fig 3.8(a))."""
    p = _valve_p(valve, config, params)
    index = LAWS.index(valve.law)
    return np.array([hm.evaluate(hm.COMMON, "damping_valve", dp=d, p=p)["area"][index] for d in drops])


def effective_area(valve: DampingValve, config: Configuration, params: Parameters, flow: float) -> tuple[float, float]:
    """``(area, drop)`` at orifice flow ``flow`` [m^3/s]: the root of the implicit relation."""
    rho, cd = params.fluid.density, params.fluid.discharge_coefficient
    p = _valve_p(valve, config, params)
    target = rho * flow**2 / (2 * cd**2)
    if target == 0:
        return p[0], 0.0
    d = ca.SX.sym("dp")
    a = hm.function(hm.COMMON, "damping_valve")(d, p)[LAWS.index(valve.law)]
    scale = target / p[0] ** 2                      # the drop through the bare orifices
    residual = ca.Function("valve_residual", [d], [(d * a**2 - target) / (scale * p[0] ** 2)])
    solve = ca.rootfinder("valve_drop", "newton", residual, {"abstol": 1e-12, "max_iter": 100})
    try:
        drop = float(solve(scale))
    except RuntimeError as err:
        raise hm.ModelError(f"damping valve: no pressure drop found for flow {flow:.4g} m^3/s: {err}") from None
    if not (math.isfinite(drop) and drop > 0):
        raise hm.ModelError(f"damping valve: the root for flow {flow:.4g} m^3/s is {drop}, not a positive drop")
    return float(hm.evaluate(hm.COMMON, "damping_valve", dp=drop, p=p)["area"][LAWS.index(valve.law)]), drop
