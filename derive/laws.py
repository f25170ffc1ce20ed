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


def pipe_resistance(diameter, length, mu):
    """Hagen-Poiseuille resistance ``128 mu L / (pi D^4)`` [Pa s/m^3] (eq 2.18)."""
    return 128 * mu * length / (sp.pi * diameter**4)


def pipe_pressure_drop(flow, diameter, length, mu, count=1):
    """Laminar pressure drop of ``count`` equal pipes in parallel carrying ``flow`` in all [Pa].

    Each pipe carries ``flow / count``: ``dp = 128 mu L Q / (pi D^4 J)`` (eq 2.18; eq 2.112
    prints ``J`` as a factor instead).
    """
    return pipe_resistance(diameter, length, mu) * flow / count
