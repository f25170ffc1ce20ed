"""Derived 4-DOF roll-plane vehicle (section 2.3, Figs 2.2-2.4): Newton-Euler by virtual work.

Coordinates ``q = (x_s, theta_s, x_u, theta_u)``: bounce (up) and roll (right side up, small
angles) of the sprung and unsprung masses, each about its cg, from static equilibrium. A point
at lateral position ``y`` (right positive) of a body moves ``x + y theta``. The struts sit at
``y = -/+ L_s`` on both bodies, the tyres at ``y = -/+ L_t`` on the unsprung mass. From the
stated assumptions:

* strut compression ``x_i = z_u(y_i) - z_s(y_i)`` (positive in bump, as in :mod:`derive.struts`);
  the side force ``F_i`` (strut forces of that side) pushes the sprung point up and the unsprung
  point down;
* point-contact tyres: force ``K_t (x_oi - z_t) + C_t (x_oi' - z_t')`` up on the unsprung mass;
  beyond the thesis, a tyre that cannot pull the road (:func:`tyre_contact_force`: the tyre's
  total load ``W_t + F`` through :func:`derive.laws.unilateral`);
* anti-roll bar (UC-RB): moment ``T_R = K_e (theta_s - theta_u)``, ``-T_R`` on the sprung and
  ``+T_R`` on the unsprung mass (the signs of eqs 2.2 and 2.4);
* lateral-acceleration roll moment on the sprung mass, eq 2.5,
  ``T_theta = m_s a_y h_2 + m_s h_2 g theta_s``.

The generalised force of each coordinate is ``sum f dz/dq`` over the point forces plus the
moments; the mass matrix is ``diag(m_s, I_s, m_u, I_u)``. Energies (kinetic, tyre, bar and the
gravity term's ``-m_s g h_2 theta_s^2 / 2``) are returned for the energy balance.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from derive import laws
from derive.symbols import (
    C_t, F_l, F_r, F_tl, F_tr, W_t, w_t, I_s, I_u, K_e, K_t, L_s, L_t, a_y, g, h_2, m_s, m_u, theta_s, theta_u, thetad_s,
    thetad_u, x_ol, x_or, x_s, x_u, xd_ol, xd_or, xd_s, xd_u,
)

COORDINATES = (x_s, theta_s, x_u, theta_u)
VELOCITIES = (xd_s, thetad_s, xd_u, thetad_u)
ROAD = (x_ol, x_or, xd_ol, xd_or)
SIDE_FORCES = (F_l, F_r)
MASSES = (m_s, I_s, m_u, I_u)
#: lateral position of the struts and tyres, by side
STRUT_Y = {"l": -L_s, "r": L_s}
TYRE_Y = {"l": -L_t, "r": L_t}
ROAD_OF = {"l": (x_ol, xd_ol), "r": (x_or, xd_or)}
FORCE_OF = {"l": F_l, "r": F_r}
TYRE_FORCES = (F_tl, F_tr)


def _rate(expr):
    """Time derivative of an expression linear in the coordinates."""
    return sum((sp.diff(expr, q) * qd for q, qd in zip(COORDINATES, VELOCITIES)), sp.S.Zero)


def sprung_point(y):
    return x_s + y * theta_s


def unsprung_point(y):
    return x_u + y * theta_u


def strut_compression(side: str) -> sp.Expr:
    """``x_i``: compression of the strut(s) of ``side`` [m]."""
    y = STRUT_Y[side]
    return unsprung_point(y) - sprung_point(y)


def tyre_force(side: str) -> sp.Expr:
    """Upward tyre force on the unsprung mass [N]."""
    z = unsprung_point(TYRE_Y[side])
    road, road_rate = ROAD_OF[side]
    return K_t * (road - z) + C_t * (road_rate - _rate(z))


def tyre_contact_force(side: str) -> sp.Expr:
    """Upward tyre force on the unsprung mass [N], minus the static load ``W_t``, for a tyre that
    cannot pull: ``unilateral(W_t + F, w_t) - W_t`` with ``F`` of :func:`tyre_force`. It equals
    :func:`tyre_force` while the tyre carries more than ``w_t``, and ``-W_t`` once it has left."""
    return laws.unilateral(W_t + tyre_force(side), w_t) - W_t


def bar_moment() -> sp.Expr:
    """``T_R`` of eqs 2.2 and 2.4 [N m]."""
    return K_e * (theta_s - theta_u)


def roll_moment() -> sp.Expr:
    """``T_theta`` of eq 2.5 [N m]."""
    return m_s * a_y * h_2 + m_s * theta_s * h_2 * g


@cache
def equations(tyre_inputs: bool = False) -> dict[sp.Symbol, sp.Expr]:
    """Accelerations ``{q: q''}``: generalised forces from the virtual work of every force and
    moment, divided by the mass or inertia of the coordinate. With ``tyre_inputs`` the tyre
    forces are the symbols :data:`TYRE_FORCES` (any tyre law) instead of :func:`tyre_force`."""
    tyre = {s: (dict(zip("lr", TYRE_FORCES))[s] if tyre_inputs else tyre_force(s)) for s in ("l", "r")}
    accelerations = {}
    for q, mass in zip(COORDINATES, MASSES):
        total = (roll_moment() - bar_moment()) * sp.diff(theta_s, q) + bar_moment() * sp.diff(theta_u, q)
        for s in ("l", "r"):
            y = STRUT_Y[s]
            total += FORCE_OF[s] * (sp.diff(sprung_point(y), q) - sp.diff(unsprung_point(y), q))
            total += tyre[s] * sp.diff(unsprung_point(TYRE_Y[s]), q)
        accelerations[q] = sp.expand(total) / mass
    return accelerations


def energies() -> dict[str, sp.Expr]:
    """Kinetic energy, tyre and bar potential energy, and the potential of the gravity term of
    eq 2.5 (``-m_s g h_2 theta_s^2 / 2``) [J]; with the gas energy of the struts their sum is
    conserved when nothing dissipates and the road and ``a_y`` are still."""
    kinetic = sum((m * qd**2 for m, qd in zip(MASSES, VELOCITIES)), sp.S.Zero) / 2
    tyre = sum((K_t * (unsprung_point(TYRE_Y[s]) - ROAD_OF[s][0])**2 for s in ("l", "r")), sp.S.Zero) / 2
    return {"kinetic": kinetic, "tyre": tyre, "bar": K_e * (theta_s - theta_u)**2 / 2,
            "gravity_roll": -m_s * g * h_2 * theta_s**2 / 2}
