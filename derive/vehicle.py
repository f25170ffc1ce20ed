"""Derived 4-DOF roll-plane vehicle (section 2.3, Figs 2.2-2.4): Lagrange's equations.

Coordinates ``q = (x_s, theta_s, x_u, theta_u)``: bounce (up) and roll (right side up, small
angles) of the sprung and unsprung masses from static equilibrium. A point at lateral position
``y`` (right positive) of a body moves ``x + y theta``. The struts sit at ``y = -/+ L_s`` on both
bodies, the tyres at ``y = -/+ L_t`` on the unsprung mass. From the stated assumptions:

* strut compression ``x_i = z_u(y_i) - z_s(y_i)`` (positive in bump, as in :mod:`derive.struts`);
  the side force ``F_i`` (strut forces of that side) pushes the sprung point up and the unsprung
  point down;
* point-contact tyres: force ``K_t (x_oi - z_t) + C_t (x_oi' - z_t')`` up on the unsprung mass;
  beyond the thesis, a tyre that cannot pull the road (:func:`tyre_contact_force`: the tyre's
  total load ``W_t + F`` through :func:`derive.laws.unilateral`);
* anti-roll bar (UC-RB): moment ``T_R = K_e (theta_s - theta_u)``, ``-T_R`` on the sprung and
  ``+T_R`` on the unsprung mass (the signs of eqs 2.2 and 2.4);
* lateral-acceleration roll moment on the sprung mass, eq 2.5,
  ``T_theta = m_s a_y h_2 + m_s h_2 g theta_s``: the D'Alembert force ``-m_s a_y`` at the cg,
  ``h_2`` above the roll centre, and the static strut loads ``m_s g`` acting ``h_2`` below the cg
  on the rolled body.

Two roll axes (:data:`ROLL_AXES`), each derived from its kinetic energy ``T = q'^T M q' / 2`` and
the virtual work of every force and moment, ``M q'' = Q``:

* ``cg`` (the thesis, section 2.3: "roll ... about their roll centers, assumed to be located at
  the respective cg"): ``M = diag(m_s, I_s, m_u, I_u)``; nothing holds the bodies laterally.
* ``roll_centre`` (beyond the thesis, the consistent reading of eq 2.5's arm): the sprung mass is
  held laterally at its roll centre ``h_2`` below its cg and ``h_r`` above the ground, a point
  carried by the unsprung mass, whose tyres do not slip laterally at the ground ``h_u`` below
  its cg. The lateral displacements are then ``y_s = -(h_2 theta_s + h_r theta_u)`` and
  ``y_u = -h_u theta_u``: the kinetic energy gains ``m_s y_s'^2 / 2 + m_u y_u'^2 / 2`` (the
  inertia ``m_s h_2^2`` about the roll centre and the coupling ``m_s h_2 h_r``), and the lateral
  acceleration does work on both rolls: ``Q_theta_s = m_s a_y h_2``, ``Q_theta_u = a_y (m_s h_r
  + m_u h_u)`` (the load transfer through the roll centre). Second-order gravity terms of the
  unsprung roll are left out, as eq 2.5 leaves them out. With ``h_r = h_u = 0`` it is the ``cg``
  model with ``I_s + m_s h_2^2``; with ``h_2 = h_r = h_u = 0`` it is the ``cg`` model itself.

Energies (kinetic, tyre, bar and the gravity term's ``-m_s g h_2 theta_s^2 / 2``) are returned
for the energy balance.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from derive import laws
from derive.symbols import (
    C_t,
    F_l,
    F_r,
    F_tl,
    F_tr,
    I_s,
    I_u,
    K_e,
    K_t,
    L_s,
    L_t,
    W_t,
    a_y,
    g,
    h_2,
    h_r,
    h_u,
    m_s,
    m_u,
    theta_s,
    theta_u,
    thetad_s,
    thetad_u,
    thetadd_s,
    thetadd_u,
    w_t,
    x_ol,
    x_or,
    x_s,
    x_u,
    xd_ol,
    xd_or,
    xd_s,
    xd_u,
    xdd_s,
    xdd_u,
)

COORDINATES = (x_s, theta_s, x_u, theta_u)
VELOCITIES = (xd_s, thetad_s, xd_u, thetad_u)
ROAD = (x_ol, x_or, xd_ol, xd_or)
SIDE_FORCES = (F_l, F_r)
ACCELERATIONS = (xdd_s, thetadd_s, xdd_u, thetadd_u)
MASSES = (m_s, I_s, m_u, I_u)
#: the roll axes of :func:`mass_matrix` (module docstring) and the parameters each adds
ROLL_AXES = {"cg": (), "roll_centre": (h_r, h_u)}
#: lateral position of the struts and tyres, by side
STRUT_Y = {"l": -L_s, "r": L_s}
TYRE_Y = {"l": -L_t, "r": L_t}
ROAD_OF = {"l": (x_ol, xd_ol), "r": (x_or, xd_or)}
FORCE_OF = {"l": F_l, "r": F_r}
TYRE_FORCES = (F_tl, F_tr)


def time_rate(expr):
    """Time derivative of an expression linear in the coordinates."""
    return sum((sp.diff(expr, q) * qd for q, qd in zip(COORDINATES, VELOCITIES)), sp.S.Zero)


def sprung_point(y):
    """Upward displacement [m] of the sprung mass at the lateral position ``y`` [m]: ``x_s + y theta_s``."""
    return x_s + y * theta_s


def unsprung_point(y):
    """Upward displacement [m] of the unsprung mass at the lateral position ``y`` [m]: ``x_u + y theta_u``."""
    return x_u + y * theta_u


def strut_compression(side: str) -> sp.Expr:
    """``x_i``: compression of the strut(s) of ``side`` [m]."""
    y = STRUT_Y[side]
    return unsprung_point(y) - sprung_point(y)


def tyre_force(side: str) -> sp.Expr:
    """Upward tyre force on the unsprung mass [N]."""
    z = unsprung_point(TYRE_Y[side])
    road, road_rate = ROAD_OF[side]
    return K_t * (road - z) + C_t * (road_rate - time_rate(z))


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


def _axis(roll_axis: str) -> None:
    if roll_axis not in ROLL_AXES:
        raise ValueError(f"unknown roll axis {roll_axis!r}; valid: {', '.join(ROLL_AXES)}")


def lateral_displacements(roll_axis: str = "cg") -> tuple[sp.Expr, sp.Expr]:
    """Lateral displacements ``(y_s, y_u)`` of the sprung and unsprung cg [m] (module docstring)."""
    _axis(roll_axis)
    if roll_axis == "cg":
        return sp.S.Zero, sp.S.Zero
    return -(h_2 * theta_s + h_r * theta_u), -h_u * theta_u


def kinetic_energy(roll_axis: str = "cg") -> sp.Expr:
    """``T`` [J]: vertical and roll motion of both bodies plus their lateral motion on the roll axis."""
    y_s, y_u = lateral_displacements(roll_axis)
    own = sum((m * qd**2 for m, qd in zip(MASSES, VELOCITIES)), sp.S.Zero)
    return (own + m_s * time_rate(y_s) ** 2 + m_u * time_rate(y_u) ** 2) / 2


def mass_matrix(roll_axis: str = "cg") -> sp.Matrix:
    """``M = d^2 T / dq' dq'`` (constant: small angles)."""
    T = kinetic_energy(roll_axis)
    return sp.Matrix(4, 4, lambda i, j: sp.expand(sp.diff(T, VELOCITIES[i], VELOCITIES[j])))


def generalised_forces(roll_axis: str = "cg", tyre_inputs: bool = False) -> dict[sp.Symbol, sp.Expr]:
    """``Q``: the virtual work ``sum f dz/dq`` of the strut, tyre and bar forces, eq 2.5's moment
    and the lateral D'Alembert forces ``-m a_y`` on the lateral displacements of the roll axis. With
    ``tyre_inputs`` the tyre forces are the symbols :data:`TYRE_FORCES` (any tyre law) instead of
    :func:`tyre_force`."""
    tyre = {s: (dict(zip("lr", TYRE_FORCES))[s] if tyre_inputs else tyre_force(s)) for s in ("l", "r")}
    y_s, y_u = lateral_displacements(roll_axis)
    # eq 2.5's a_y part is the lateral force's work on the sprung roll about the roll centre: on the
    # roll-centre axis it comes from y_s itself
    sprung_moment = roll_moment() if roll_axis == "cg" else m_s * theta_s * h_2 * g
    forces = {}
    for q in COORDINATES:
        total = (sprung_moment - bar_moment()) * sp.diff(theta_s, q) + bar_moment() * sp.diff(theta_u, q)
        total -= a_y * (m_s * sp.diff(y_s, q) + m_u * sp.diff(y_u, q))
        for s in ("l", "r"):
            y = STRUT_Y[s]
            total += FORCE_OF[s] * (sp.diff(sprung_point(y), q) - sp.diff(unsprung_point(y), q))
            total += tyre[s] * sp.diff(unsprung_point(TYRE_Y[s]), q)
        forces[q] = sp.expand(total)
    return forces


@cache
def equations(tyre_inputs: bool = False, roll_axis: str = "cg") -> dict[sp.Symbol, sp.Expr]:
    """Accelerations ``{q: q''}`` from ``M q'' = Q`` (:func:`mass_matrix`, :func:`generalised_forces`)."""
    Q = generalised_forces(roll_axis, tyre_inputs)
    inverse = mass_matrix(roll_axis).inv().applyfunc(sp.factor)
    return {
        q: sum((inverse[i, j] * Q[p] for j, p in enumerate(COORDINATES) if inverse[i, j] != 0), sp.S.Zero)
        for i, q in enumerate(COORDINATES)
    }


def inertia_moments(roll_axis: str) -> dict[sp.Symbol, sp.Expr]:
    """``Q_q - m_q q''`` at the accelerations :data:`ACCELERATIONS`: what the equation of ``q``
    carries beyond the printed form ``m_q q'' = Q_q`` of eqs 2.1-2.4 once its off-diagonal and
    extra inertia is moved to the right-hand side, ``-(M - diag(MASSES)) q''``."""
    M = mass_matrix(roll_axis) - sp.diag(*MASSES)
    extra = M * sp.Matrix(ACCELERATIONS)
    return {q: sp.expand(-extra[i]) for i, q in enumerate(COORDINATES)}


def energies(roll_axis: str = "cg") -> dict[str, sp.Expr]:
    """Kinetic energy, tyre and bar potential energy, and the potential of the gravity term of
    eq 2.5 (``-m_s g h_2 theta_s^2 / 2``) [J]; with the gas energy of the struts their sum is
    conserved when nothing dissipates and the road and ``a_y`` are still."""
    tyre = sum((K_t * (unsprung_point(TYRE_Y[s]) - ROAD_OF[s][0]) ** 2 for s in ("l", "r")), sp.S.Zero) / 2
    return {
        "kinetic": kinetic_energy(roll_axis),
        "tyre": tyre,
        "bar": K_e * (theta_s - theta_u) ** 2 / 2,
        "gravity_roll": -m_s * g * h_2 * theta_s**2 / 2,
    }
