"""Derived two-axle vehicle: the 7-DOF full vehicle and its pitch plane, by Lagrange's equations.

The roll plane of :mod:`derive.vehicle` is one axle; a vehicle has two. Coordinates ``q = (x_s,
theta_s, phi_s, x_uf, theta_uf, x_ur, theta_ur)`` from static equilibrium: the body's bounce (up),
roll (right side up) and pitch (nose down, ISO 8855's sign), and the bounce and roll of each axle's
unsprung mass (a beam axle, as the thesis' roll plane has; independent wheels are the same
equations with the axle's roll inertia ``I_u = m_u L_t^2`` of two wheel masses at the tyres: the
axle's two coordinates are then the two wheels' in other words). A point of the body at
longitudinal position ``xi`` (forward of the cg) and lateral ``y`` (right) moves ``x_s + y theta_s -
xi phi_s`` (small angles); the front axle sits at ``xi = l_f``, the rear at ``xi = -l_r``; on each
axle the struts at ``y = -/+ L_s``, the tyres at ``y = -/+ L_t`` (the roll plane's geometry on both).
From the stated assumptions, each as in the roll plane:

* strut compression ``x_c = z_u(c) - z_s(c)`` at each corner ``c`` (fl, fr, rl, rr); its force ``F_c``
  (the corner's struts together) pushes the body up and the axle down;
* point-contact tyres at each corner, ``K_t (x_oc - z) + C_t (x_oc' - z')`` up on the axle, per axle
  ``K_tf, C_tf`` and ``K_tr, C_tr``; beyond the thesis, tyres that cannot pull the road
  (:func:`derive.laws.unilateral` of the corner's total load ``W_t + F``);
* one anti-roll bar per axle, ``T_a = K_ea (theta_s - theta_ua)`` between the body and that axle;
* eq 2.5's roll moment on the body, ``m_s a_y h_2 + m_s h_2 g theta_s``, and its pitch twin
  ``-m_s a_x h_p + m_s h_p g phi_s``: the D'Alembert force ``-m_s a_x`` of a longitudinal acceleration
  ``a_x`` (forward positive, braking negative) at the cg ``h_p`` above the pitch axis, and the static
  strut loads acting ``h_p`` below the cg on the pitched body (the ``g`` terms are the named
  assumption ``gravity`` of the runtime, as in the roll plane). The bodies rotate about their own cg
  (the thesis' roll axis, section 2.3); the unsprung masses' own inertia forces go to the ground
  through the tyres (not modelled, as the roll plane leaves them out).

The kinetic energy is ``(m_s x_s'^2 + I_s theta_s'^2 + I_p phi_s'^2 + sum_a m_ua x_ua'^2 + I_ua
theta_ua'^2) / 2``. The **pitch plane** is the same Lagrangian with the rolls locked (``theta_s =
theta_uf = theta_ur = 0``: left and right move together, :data:`LOCKED`): its four coordinates
``(x_s, phi_s, x_uf, x_ur)`` take the full vehicle's forces at every corner.

Two roll axes (:data:`ROLL_AXES`), as in the roll plane (:mod:`derive.vehicle`):

* ``cg``: the bodies rotate about their own cg (above); nothing holds them laterally.
* ``roll_centre``: the body is held laterally at a roll centre on each axle, ``h_2`` below its cg and ``h_ra``
  above the ground, carried by that axle, whose tyres do not slip laterally at the ground ``h_u`` below its cg.
  The body's lateral displacement at axle ``a`` is then ``-(h_2 theta_s + h_ra theta_ua)``; the two axles fix
  its lateral displacement at the cg, ``y_s = -h_2 theta_s - (l_r h_rf theta_uf + l_f h_rr theta_ur) / (l_f +
  l_r)``, and its yaw, ``psi = (h_rr theta_ur - h_rf theta_uf) / (l_f + l_r)`` (axles rolling apart steer the
  body); an axle moves ``y_ua = -h_u theta_ua``. The kinetic energy gains ``m_s y_s'^2 / 2 + I_z psi'^2 / 2 + sum
  m_ua y_ua'^2 / 2`` and the lateral acceleration does its work on the lateral displacements, ``-a_y (m_s dy_s +
  sum m_ua dy_ua)``, in place of eq 2.5's ``a_y`` term. With both axles alike and rolling alike it is the roll
  plane's roll-centre model; the pitch plane, whose rolls are locked, has no lateral motion.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from derive import laws
from derive.symbols import LENGTH, NONE, VELOCITY, I_s, L_s, L_t, a_y, declare, g, h_2, h_u, m_s, w_t

MASS, INERTIA, STIFF, DAMP = (1, 0, 0), (1, 2, 0), (1, 0, -2), (1, 0, -1)
FORCE, MOMENT = (1, 1, -2), (1, 2, -2)

#: corners in the order of the full plane (hpmodel.circuit.PLANES["full"]): axle, side
CORNERS = ("fl", "fr", "rl", "rr")
AXLES = ("f", "r")


def _coordinate(name: str, angle: bool, what: str):
    dim = NONE if angle else LENGTH
    unit = "rad" if angle else "m"
    rate_dim = (0, 0, -1) if angle else VELOCITY
    acc_dim = (0, 0, -2) if angle else (0, 1, -2)
    head, tail = name.split("_", 1)
    return (
        declare(name, dim, unit, what, real=True),
        declare(f"{head}d_{tail}", rate_dim, f"{unit}/s", f"rate of {what}", real=True),
        declare(f"{head}dd_{tail}", acc_dim, f"{unit}/s^2", f"acceleration of {what}", real=True),
    )


_SPEC = (
    ("x_s", False, "body bounce (up)"),
    ("theta_s", True, "body roll (right side up)"),
    ("phi_s", True, "body pitch (nose down)"),
    ("x_uf", False, "front axle bounce (up)"),
    ("theta_uf", True, "front axle roll (right side up)"),
    ("x_ur", False, "rear axle bounce (up)"),
    ("theta_ur", True, "rear axle roll (right side up)"),
)
_TRIPLES = [_coordinate(*s) for s in _SPEC]
COORDINATES = tuple(t[0] for t in _TRIPLES)
VELOCITIES = tuple(t[1] for t in _TRIPLES)
ACCELERATIONS = tuple(t[2] for t in _TRIPLES)
x_s, theta_s, phi_s, x_uf, theta_uf, x_ur, theta_ur = COORDINATES

#: the models and the coordinates each locks at zero
LOCKED = {"full": (), "pitch": (theta_s, theta_uf, theta_ur)}

I_p = declare("I_p", INERTIA, "kg m^2", "body pitch moment of inertia")
h_p = declare("h_p", LENGTH, "m", "height of the body cg above its pitch axis")
a_x = declare("a_x", (0, 1, -2), "m/s^2", "longitudinal acceleration (forward positive)", real=True)
l_a = {
    "f": declare("l_f", LENGTH, "m", "front axle ahead of the body cg"),
    "r": declare("l_r", LENGTH, "m", "rear axle behind the body cg"),
}
m_ua = {a: declare(f"m_u{a}", MASS, "kg", f"unsprung mass of the {a} axle") for a in AXLES}
I_ua = {a: declare(f"I_u{a}", INERTIA, "kg m^2", f"roll inertia of the {a} axle") for a in AXLES}
K_ta = {a: declare(f"K_t{a}", STIFF, "N/m", f"tyre stiffness per corner, {a} axle") for a in AXLES}
C_ta = {a: declare(f"C_t{a}", DAMP, "N s/m", f"tyre damping per corner, {a} axle", nonnegative=True) for a in AXLES}
K_ea = {a: declare(f"K_e{a}", MOMENT, "N m/rad", f"anti-roll bar of the {a} axle", nonnegative=True) for a in AXLES}
W_ta = {a: declare(f"W_t{a}", FORCE, "N", f"static load on one corner's tyres, {a} axle") for a in AXLES}
COORD_OF = {"f": (x_uf, theta_uf), "r": (x_ur, theta_ur)}
h_ra = {a: declare(f"h_r{a}", LENGTH, "m", f"roll centre of the {a} axle above the ground") for a in AXLES}
I_z = declare("I_z", INERTIA, "kg m^2", "body yaw moment of inertia (roll-centre axis)")
#: the roll axes and the parameters each adds (module docstring)
ROLL_AXES = {"cg": (), "roll_centre": (h_ra["f"], h_ra["r"], h_u, I_z)}
ROAD = tuple(declare(f"x_o{c}", LENGTH, "m", f"road input under the {c} tyre", real=True) for c in CORNERS)
ROAD_RATES = tuple(declare(f"xd_o{c}", VELOCITY, "m/s", f"road input velocity, {c} tyre", real=True) for c in CORNERS)
FORCES = tuple(declare(f"F_{c}", FORCE, "N", f"suspension force of corner {c} on the body", real=True) for c in CORNERS)
TYRE_FORCES = tuple(
    declare(f"F_t{c}", FORCE, "N", f"tyre force at {c}, up, minus its static load", real=True) for c in CORNERS
)
MASSES = (m_s, I_s, I_p, m_ua["f"], I_ua["f"], m_ua["r"], I_ua["r"])
#: vehicle parameters of the generated dynamics, in order
PARAMETERS = (
    m_s,
    I_s,
    I_p,
    *m_ua.values(),
    *I_ua.values(),
    *K_ta.values(),
    *C_ta.values(),
    L_s,
    L_t,
    l_a["f"],
    l_a["r"],
    h_2,
    h_p,
    *K_ea.values(),
    g,
)
TYRE_PARAMETERS = (*K_ta.values(), *C_ta.values(), L_t, l_a["f"], l_a["r"], *W_ta.values(), w_t)
SIDE_Y = {"l": -1, "r": 1}


def _lock(expr, model: str):
    """``expr`` with the coordinates ``model`` locks, and their rates, at zero."""
    rates = {q: qd for q, qd in zip(COORDINATES, VELOCITIES)}
    return expr.subs({s: 0 for q in LOCKED[model] for s in (q, rates[q])})


def coordinates(model: str) -> tuple[sp.Symbol, ...]:
    """The coordinates of ``model`` (``full``, ``pitch``): the full vehicle's but those it locks."""
    if model not in LOCKED:
        raise ValueError(f"unknown vehicle model {model!r}; valid: {', '.join(LOCKED)}")
    return tuple(q for q in COORDINATES if q not in LOCKED[model])


def time_rate(expr):
    """Time derivative of an expression linear in the coordinates."""
    return sum((sp.diff(expr, q) * qd for q, qd in zip(COORDINATES, VELOCITIES)), sp.S.Zero)


def body_point(corner: str, y) -> sp.Expr:
    """Upward displacement [m] of the body at the axle of ``corner``, lateral position ``y`` [m]."""
    xi = l_a["f"] if corner[0] == "f" else -l_a["r"]
    return x_s + y * theta_s - xi * phi_s


def axle_point(corner: str, y) -> sp.Expr:
    """Upward displacement [m] of the axle of ``corner`` at lateral position ``y`` [m]."""
    x, theta = COORD_OF[corner[0]]
    return x + y * theta


def strut_compression(corner: str) -> sp.Expr:
    """``x_c``: compression [m] of the strut(s) at ``corner``."""
    y = SIDE_Y[corner[1]] * L_s
    return axle_point(corner, y) - body_point(corner, y)


def tyre_force(corner: str) -> sp.Expr:
    """Upward tyre force on the axle at ``corner`` [N], linear point contact."""
    i, axle = CORNERS.index(corner), corner[0]
    z = axle_point(corner, SIDE_Y[corner[1]] * L_t)
    return K_ta[axle] * (ROAD[i] - z) + C_ta[axle] * (ROAD_RATES[i] - time_rate(z))


def tyre_contact_force(corner: str) -> sp.Expr:
    """:func:`tyre_force` for a tyre that cannot pull: ``unilateral(W_t + F, w_t) - W_t``."""
    W = W_ta[corner[0]]
    return laws.unilateral(W + tyre_force(corner), w_t) - W


def bar_moment(axle: str) -> sp.Expr:
    """Anti-roll bar moment of ``axle`` [N m], ``K_ea (theta_s - theta_ua)``."""
    return K_ea[axle] * (theta_s - COORD_OF[axle][1])


def body_moments() -> tuple[sp.Expr, sp.Expr]:
    """Roll (eq 2.5) and pitch moments on the body [N m] of the lateral and longitudinal accelerations."""
    return m_s * a_y * h_2 + m_s * h_2 * g * theta_s, -m_s * a_x * h_p + m_s * h_p * g * phi_s


def _axis(roll_axis: str) -> None:
    if roll_axis not in ROLL_AXES:
        raise ValueError(f"unknown roll axis {roll_axis!r}; valid: {', '.join(ROLL_AXES)}")


def lateral_motion(roll_axis: str = "cg") -> dict[str, sp.Expr]:
    """The lateral displacements [m] of the body's cg (``body``) and of each axle's (``f``, ``r``) and the body's yaw
    ``psi`` [rad] (module docstring; all zero about the cg axis)."""
    _axis(roll_axis)
    if roll_axis == "cg":
        return {"body": sp.S.Zero, "f": sp.S.Zero, "r": sp.S.Zero, "psi": sp.S.Zero}
    wheelbase = l_a["f"] + l_a["r"]
    return {
        "body": -h_2 * theta_s - (l_a["r"] * h_ra["f"] * theta_uf + l_a["f"] * h_ra["r"] * theta_ur) / wheelbase,
        "f": -h_u * theta_uf,
        "r": -h_u * theta_ur,
        "psi": (h_ra["r"] * theta_ur - h_ra["f"] * theta_uf) / wheelbase,
    }


def kinetic_energy(roll_axis: str = "cg") -> sp.Expr:
    """``T`` [J] of the full vehicle: its vertical and rotational motion, and on the roll-centre axis its lateral
    motion and yaw."""
    lateral = lateral_motion(roll_axis)
    own = sum((m * qd**2 for m, qd in zip(MASSES, VELOCITIES)), sp.S.Zero)
    own += m_s * time_rate(lateral["body"]) ** 2 + I_z * time_rate(lateral["psi"]) ** 2
    own += sum((m_ua[a] * time_rate(lateral[a]) ** 2 for a in AXLES), sp.S.Zero)
    return own / 2


def mass_matrix(roll_axis: str = "cg") -> sp.Matrix:
    """``M = d^2 T / dq' dq'`` (constant: small angles)."""
    T = kinetic_energy(roll_axis)
    n = len(COORDINATES)
    return sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(T, VELOCITIES[i], VELOCITIES[j])))


def generalised_forces(roll_axis: str = "cg") -> dict[sp.Symbol, sp.Expr]:
    """``Q``: the virtual work of the strut and tyre forces (the symbols :data:`FORCES`, :data:`TYRE_FORCES`), the
    bars and the body moments, on every coordinate of the full vehicle; on the roll-centre axis the lateral
    acceleration's work on the lateral displacements in place of eq 2.5's ``a_y`` term."""
    roll, pitch = body_moments()
    lateral = lateral_motion(roll_axis)
    if roll_axis != "cg":
        roll = m_s * h_2 * g * theta_s
    out = {}
    for q in COORDINATES:
        total = roll * sp.diff(theta_s, q) + pitch * sp.diff(phi_s, q)
        total -= a_y * (m_s * sp.diff(lateral["body"], q) + sum((m_ua[a] * sp.diff(lateral[a], q) for a in AXLES), 0))
        for axle in AXLES:
            total += bar_moment(axle) * (sp.diff(COORD_OF[axle][1], q) - sp.diff(theta_s, q))
        for c, F, F_t in zip(CORNERS, FORCES, TYRE_FORCES):
            total -= F * sp.diff(strut_compression(c), q)
            total += F_t * sp.diff(axle_point(c, SIDE_Y[c[1]] * L_t), q)
        out[q] = sp.expand(total)
    return out


@cache
def equations(model: str = "full", roll_axis: str = "cg") -> dict[sp.Symbol, sp.Expr]:
    """Accelerations ``{q: q''}`` of ``model`` on ``roll_axis`` from Lagrange's equations of the Lagrangian with its
    locked coordinates at zero, ``M q'' = Q`` (``M`` diagonal about the cg axis)."""
    Q = generalised_forces(roll_axis)
    qs = coordinates(model)
    index = [COORDINATES.index(q) for q in qs]
    M = mass_matrix(roll_axis).extract(index, index)
    if M.is_diagonal():
        return {q: _lock(Q[q], model) / M[i, i] for i, q in enumerate(qs)}
    inverse = M.inv().applyfunc(sp.factor)
    return {
        q: sum((inverse[i, j] * _lock(Q[p], model) for j, p in enumerate(qs) if inverse[i, j] != 0), sp.S.Zero)
        for i, q in enumerate(qs)
    }


def energies(model: str = "full", roll_axis: str = "cg") -> dict[str, sp.Expr]:
    """Kinetic, tyre and bar energies and the potential of the body moments' gravity terms [J]."""
    tyre = (
        sum(
            (K_ta[c[0]] * (axle_point(c, SIDE_Y[c[1]] * L_t) - ROAD[i]) ** 2 for i, c in enumerate(CORNERS)),
            sp.S.Zero,
        )
        / 2
    )
    bars = sum((K_ea[a] * (theta_s - COORD_OF[a][1]) ** 2 for a in AXLES), sp.S.Zero) / 2
    gravity = -m_s * g * (h_2 * theta_s**2 + h_p * phi_s**2) / 2
    return {
        k: _lock(e, model)
        for k, e in {
            "kinetic": kinetic_energy(roll_axis),
            "tyre": tyre,
            "bar": bars,
            "gravity_moments": gravity,
        }.items()
    }
