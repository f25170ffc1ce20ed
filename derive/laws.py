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


def polytropic_energy(p0, v0, compression, n):
    """Energy [J] stored in a gas spring compressed by volume ``compression`` from ``(p0, v0)``,
    relative to the static load: ``integral_0^c (p(v0 - s) - p0) ds`` with ``p`` of eq 2.10,
    ``p0 v0^n ((v0 - c)^(1-n) - v0^(1-n)) / (n - 1) - p0 c``."""
    return p0 * v0**n * ((v0 - compression) ** (1 - n) - v0 ** (1 - n)) / (n - 1) - p0 * compression


def orifice_flow(dp, area, cd, rho, p_eps=None):
    """Turbulent orifice flow ``Q = C_d a sqrt(2 |dp| / rho) sgn(dp)`` (eq 2.8) [m^3/s].

    With ``p_eps`` the signed root is replaced by :func:`regularised_root`.
    """
    if p_eps is not None:
        return cd * area * sp.sqrt(2 / rho) * regularised_root(dp, p_eps)
    return cd * area * sp.sqrt(2 * sp.Abs(dp) / rho) * sp.sign(dp)


def regularised_root(dp, p_eps):
    """``sgn(dp) sqrt(|dp|)`` made smooth at zero drop: ``dp / (dp^2 + p_eps^2)^(1/4)``.

    Odd, C-infinity, with the finite slope ``1 / sqrt(p_eps)`` at zero (a laminar-like law below
    ``p_eps``); relative error ``p_eps^2 / (4 dp^2)`` above it.
    """
    return dp / (dp**2 + p_eps**2) ** sp.Rational(1, 4)


def seal_friction(velocity, force, width):
    """Coulomb seal friction ``F_c sgn(v)`` (eqs 2.40, 2.46) regularised as ``F_c tanh(v / width)``."""
    return force * sp.tanh(velocity / width)


def orifice_pressure_drop(flow, area, cd, rho):
    """Inverse of :func:`orifice_flow`: ``dp = rho Q |Q| / (2 C_d^2 a^2)`` [Pa]."""
    return rho * flow * sp.Abs(flow) / (2 * cd**2 * area**2)


def smooth_unit_clamp(u, eps):
    """``min(max(u, 0), 1)`` smoothed over a width ``eps``: C-infinity, exact as ``eps -> 0``.

    ``0.5 (u + sqrt(u^2 + eps^2)) - 0.5 ((u - 1) + sqrt((u - 1)^2 + eps^2))``; it differs from
    the clamp by at most ``eps / 2`` at the corners and by ``O(eps^2)`` away from them.
    """
    return (u + sp.sqrt(u**2 + eps**2)) / 2 - ((u - 1) + sp.sqrt((u - 1) ** 2 + eps**2)) / 2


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


def valve_opening(dp, pipe_diameter, minimum, p_low, p_high, law, severity=2, eps=None):
    """Opening diameter of the normally-open interconnection valve (eqs 2.113, 2.114) [m].

    Full pipe diameter below ``p_low``; ``minimum`` above ``p_high``; in between linear
    (eq 2.113) or ``(D - d)/2 cos(2 pi (|dp| - p_low) / (K (p_high - p_low))) + (D + d)/2``
    (eq 2.114, continuous at ``p_high`` for ``K = 2``). With ``eps`` the normalised drop is
    passed through :func:`smooth_unit_clamp` (C-infinity form; for the cosine law the
    severity is then 2).
    """
    u = (sp.Abs(dp) - p_low) / (p_high - p_low)
    if eps is not None:
        u, severity = smooth_unit_clamp(u, eps), 2
    if law == "linear":
        shape = pipe_diameter - (pipe_diameter - minimum) * u
    else:
        shape = (pipe_diameter - minimum) / 2 * sp.cos(2 * sp.pi * u / severity) + (pipe_diameter + minimum) / 2
    if eps is not None:
        return shape
    return sp.Piecewise((pipe_diameter, u < 0), (shape, u < 1), (minimum, True))


def stolz_discharge_coefficient(beta, reynolds, l1, l2):
    """Discharge coefficient of an orifice meter, Stolz equation (eq 3.9, ISO 5167).

    ``beta`` opening over pipe diameter, ``reynolds`` pipe Reynolds number, ``l1``, ``l2`` tap
    distances over pipe diameter. ISO 5167 states it for ``Re_D`` of several thousand and up.
    """
    return (
        0.5959
        + 0.0312 * beta ** sp.Rational(21, 10)
        - 0.184 * beta**8
        + 0.0029 * beta ** sp.Rational(5, 2) * (10**6 / reynolds) ** sp.Rational(3, 4)
        + 0.09 * l1 * beta**4 / (1 - beta**4)
        - 0.0337 * l2 * beta**3
    )


#: largest diameter ratio at which eq 3.9 is evaluated: at beta = 1 its term
#: L_1 beta^4/(1 - beta^4) is infinite (0/0 for corner taps, L_1 = 0). The drop of eq 3.10
#: carries the factor 1 - beta^4 of the uncapped ratio, so a valve open to the bore has none.
BETA_MAX = sp.Rational(999, 1000)


def valve_discharge_coefficient(flow, opening, pipe_diameter, rho, mu, l1, l2, beta_max=BETA_MAX):
    """Stolz coefficient (eq 3.9) of the valve at ``min(D_v / D, beta_max)`` and the pipe
    Reynolds number ``4 rho |Q| / (pi mu D)`` (plus 1e-9: no flow gives no drop, not 0/0)."""
    reynolds = 4 * rho * sp.Abs(flow) / (sp.pi * mu * pipe_diameter) + sp.Rational(1, 10**9)
    return stolz_discharge_coefficient(sp.Min(opening / pipe_diameter, beta_max), reynolds, l1, l2)


def orifice_meter_drop(flow, opening, pipe_diameter, cd, rho):
    """Signed drop ``8 rho Q|Q| (1 - beta^4) / (C_d^2 pi^2 D_v^4)`` across a restriction of
    diameter ``D_v`` in a pipe of diameter ``D`` (eqs 3.8, 3.10 with ``A_v = pi D_v^2 / 4``) [Pa]."""
    beta = opening / pipe_diameter
    return 8 * rho * flow * sp.Abs(flow) * (1 - beta**4) / (cd**2 * sp.pi**2 * opening**4)


def pipe_resistance(diameter, length, mu):
    """Hagen-Poiseuille resistance ``128 mu L / (pi D^4)`` [Pa s/m^3] (eq 2.18)."""
    return 128 * mu * length / (sp.pi * diameter**4)


def pipe_pressure_drop(flow, diameter, length, mu, count=1):
    """Laminar pressure drop of ``count`` equal pipes in parallel carrying ``flow`` in all [Pa].

    Each pipe carries ``flow / count``: ``dp = 128 mu L Q / (pi D^4 J)`` (eq 2.18; eq 2.112
    prints ``J`` as a factor instead).
    """
    return pipe_resistance(diameter, length, mu) * flow / count


def positive_part(u, eps):
    """``max(u, 0)`` as ``(u + sqrt(u^2 + eps^2)) / 2``: exact at ``eps = 0``, C-infinity for
    ``eps > 0`` (it exceeds the exact law by ``eps / 2`` at ``u = 0`` and by ``eps^2 / (4 |u|)``
    away from it)."""
    return (u + sp.sqrt(u**2 + eps**2)) / 2


def chamber_state(w, p_min, eps, scale):
    """Pressure and cavity growth of a chamber that cannot fall below ``p_min``.

    One unknown ``w`` per chamber [Pa] carries the complementarity of cavitation: the chamber is
    full at ``P = p_min + max(w, 0)`` or cavitating at ``P = p_min`` with its cavity growing at
    ``scale max(-w, 0)`` [m^3/s]; both through :func:`positive_part` (exact at ``eps = 0``).
    """
    return p_min + positive_part(w, eps), scale * positive_part(-w, eps)


def end_stop_force(x, velocity, clearance, stiffness, engagement, damping):
    """Force [N] of a progressive elastomer stop met at compression ``x = clearance`` (extension
    stops: pass ``-x``, ``-velocity`` and negate the result).

    Penetration ``d = max(x - clearance, 0)``; ``F = max(k d^2 + c v d, 0) / (d + l)``: zero
    inside the clearance, with zero force and stiffness at contact (C^1 onset in ``x``), tangent
    stiffness rising to ``k`` and damping to ``c`` over the engagement length ``l``; the elastomer
    pushes and never pulls (the damping part cannot make the force negative on a fast release).
    """
    d = sp.Max(x - clearance, 0)
    return sp.Max(stiffness * d**2 + damping * velocity * d, 0) / (d + engagement)


def end_stop_energy(x, clearance, stiffness, engagement):
    """Energy [J] stored in the stop of :func:`end_stop_force`: the integral of its elastic part,
    ``k (d^2 / 2 - l d + l^2 ln(1 + d / l))``."""
    d = sp.Max(x - clearance, 0)
    return stiffness * (d**2 / 2 - engagement * d + engagement**2 * sp.log(1 + d / engagement))


def unilateral(force, width):
    """A contact force that cannot pull: ``max(f, 0)`` blended over ``|f| < width`` by the C^1
    quadratic ``(f + width)^2 / (4 width)``; exactly ``f`` above ``width``, 0 below ``-width``."""
    return sp.Piecewise((0, force <= -width), ((force + width) ** 2 / (4 * width), force < width), (force, True))
