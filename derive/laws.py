"""Constitutive laws: polytropic gas, turbulent orifice, laminar pipe.

Each law is written once, from its assumption, and used by the derived strut
model (:mod:`derive.struts`). The incompressible strut model needs the
pressure drop as a function of the flow (flows follow from continuity), so the
orifice law is also given in that inverse form. ``dp = k Q |Q|`` is
continuously differentiable at ``Q = 0`` (derivative ``2 k |Q|``), so the
incompressible model needs no regularisation; the forward law ``Q(dp)`` has an
infinite slope at ``dp = 0`` and is regularised where a model is driven by
pressure (compressible struts).
"""
from __future__ import annotations

import sympy as sp


def polytropic_pressure(p0, v0, volume, n):
    """Gas pressure after a polytropic change ``p V^n = p0 V0^n`` (eq 2.10).

    Parameters
    ----------
    p0, v0 : sympy expressions
        Absolute pressure [Pa] and volume [m^3] of the reference state.
    volume : sympy expression
        Instantaneous gas volume [m^3].
    n : sympy expression
        Polytropic index [-].
    """
    return p0 * v0**n / volume**n


def orifice_flow(dp, area, cd, rho):
    """Turbulent orifice flow ``Q = C_d a sqrt(2 |dp| / rho) sgn(dp)`` (eq 2.8) [m^3/s]."""
    return cd * area * sp.sqrt(2 * sp.Abs(dp) / rho) * sp.sign(dp)


def orifice_pressure_drop(flow, area, cd, rho):
    """Inverse of :func:`orifice_flow`: ``dp = rho Q |Q| / (2 C_d^2 a^2)`` [Pa]."""
    return rho * flow * sp.Abs(flow) / (2 * cd**2 * area**2)


def smooth_unit_clamp(u, eps):
    """``min(max(u, 0), 1)`` smoothed over a width ``eps``: C-infinity, exact as ``eps -> 0``.

    ``0.5 (u + sqrt(u^2 + eps^2)) - 0.5 ((u - 1) + sqrt((u - 1)^2 + eps^2))``; it differs from
    the clamp by at most ``eps / 2`` at the corners and by ``O(eps^2)`` away from them.
    """
    return (u + sp.sqrt(u**2 + eps**2)) / 2 - ((u - 1) + sp.sqrt((u - 1)**2 + eps**2)) / 2


def damping_valve_area(dp, area, ratio, p_low, p_high, eps=None):
    """Total flow area of orifices and shim-stack valve against the pressure drop (eq 3.6) [m^2].

    ``area`` below ``p_low``; ``ratio * area`` above ``p_high``; in between the printed cosine
    ``-(N a) cos(pi (|dp| - p_low)/(p_high - p_low)) + (N + 1) a`` with ``N = (ratio - 1)/2``
    (so that the full opening is ``(2N + 1) a``). Identical in compression and extension.
    With ``eps`` the piecewise opening is replaced by its smooth form, the cosine of a
    :func:`smooth_unit_clamp` of the normalised drop.
    """
    half = (ratio - 1) / 2
    u = (sp.Abs(dp) - p_low) / (p_high - p_low)
    if eps is not None:
        return area + half * area * (1 - sp.cos(sp.pi * smooth_unit_clamp(u, eps)))
    return sp.Piecewise(
        (area, u < 0),
        (-half * area * sp.cos(sp.pi * u) + (half + 1) * area, u < 1),
        (ratio * area, True),
    )


def pipe_resistance(diameter, length, mu):
    """Hagen-Poiseuille resistance ``128 mu L / (pi D^4)`` [Pa s/m^3] (eq 2.18)."""
    return 128 * mu * length / (sp.pi * diameter**4)


def pipe_pressure_drop(flow, diameter, length, mu, count=1):
    """Laminar pressure drop of ``count`` equal pipes in parallel carrying ``flow`` in all [Pa].

    Each pipe carries ``flow / count``: ``dp = 128 mu L Q / (pi D^4 J)`` (eq 2.18; eq 2.112
    prints ``J`` as a factor instead).
    """
    return pipe_resistance(diameter, length, mu) * flow / count
