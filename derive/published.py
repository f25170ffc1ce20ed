"""The thesis' equations as printed, with their numbers.

Transcription rules
-------------------
* ``u_2 a_12`` and ``u_3 a_13`` (number of orifices times orifice area) are
  written as the effective areas ``A_12`` and ``A_13``.
* ``A_2`` where it multiplies the static load or a type-I flow is written
  ``A_e``: the thesis defines ``A_2 = A_1 - A_3 = A_e`` for type I (text after
  eq 2.11) and uses the same symbol for every strut type.
* Relative velocity ``x_s' - x_u'`` (eqs 2.106-2.111) is written ``v`` and roll
  velocity ``theta'`` is written ``omega``; ``sgn(x_i')`` of a pure roll moment
  is written ``sgn(omega)``.
* Eqs 2.95-2.96 measure the heave ``x`` as extension (their gas volumes
  ``V_40 + x A_e ...`` grow with ``x``); they are compared with ``x -> -x``.
* ``P_2i - P_2o`` in the compressible rates (eqs 2.73, 2.79) is written
  ``P_4 - P_40``: the floating piston is massless and frictionless there.
* The pipe terms of the printed forces use eq 2.112's resistance
  ``128 mu L J / (pi D^4)`` for ``J`` pipes (``J = 1`` gives eq 2.18).
* Printed forces that carry ``N_u`` are per track (``N_u`` struts); the
  published per-strut force is the printed one divided by ``N_u``.

Everything else is kept as printed, including what the derivation disputes;
only evident OCR slips are fixed, each listed in :data:`FIXES`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from derive.symbols import (
    A_1,
    A_3,
    A_12,
    A_13,
    A_FP,
    FORCE,
    LENGTH,
    MOMENT,
    P_4,
    P_40,
    P_C,
    PRESSURE,
    V_2,
    V_40,
    V_C,
    VOLUME,
    A_e,
    C_d,
    C_t,
    D,
    D_v,
    E,
    F_c,
    F_l,
    F_r,
    J,
    K_e,
    K_t,
    K_v,
    L_p,
    L_s,
    L_t,
    N_u,
    P_2l,
    P_a,
    P_ch,
    P_cl,
    Q,
    Q_1l3r,
    Q_12l,
    a_y,
    d_v,
    dp,
    dx_dtheta,
    g,
    h_2,
    m_f,
    m_s,
    mu,
    n,
    omega,
    rho,
    theta,
    theta_s,
    theta_u,
    thetad_u,
    v,
    v_l,
    v_r,
    x,
    x_0,
    x_10,
    x_l,
    x_ol,
    x_or,
    x_r,
    x_u,
    xd_ol,
    xd_or,
    xd_u,
    yd_l,
)

STIFFNESS = (1, 0, -2)
ROLL_STIFFNESS = MOMENT
FREQUENCY = (0, 0, -1)

#: pipe resistance of the printed FDL terms; with J pipes eq 2.112 multiplies it by J
R_pipe = 128 * mu * L_p * J / (sp.pi * D**4)


@dataclass(frozen=True)
class Printed:
    """One printed equation: right-hand side, the dimension its left side must have."""

    number: str
    lhs: str
    rhs: sp.Expr
    dim: tuple
    fixes: tuple[str, ...] = field(default_factory=tuple)


def _gas_pair(a, b):
    """``P_40 V_40^n {A_1/(V_40 - A_1 a + A_3 b)^n - A_3/(V_40 - A_1 b + A_3 a)^n}`` (eqs 2.24, 2.53)."""
    return P_40 * V_40**n * (A_1 / (V_40 - A_1 * a + A_3 * b) ** n - A_3 / (V_40 - A_1 * b + A_3 * a) ** n)


def _ic13_orifice(a, b, va, vb):
    """Orifice terms of eq 2.24 for the strut moving at ``va`` beside one at ``vb``."""
    return (
        rho
        / (2 * C_d**2)
        * (
            ((A_1 * va - A_3 * vb) / A_12) ** 2 * A_1 * sp.sign(va)
            - ((A_1 * vb - A_3 * va) / A_12) ** 2 * A_3 * sp.sign(vb)
        )
    )


_SLIP_DOT = "velocity dots on x_l, x_r in the gas-spring terms read as displacements"

EQUATIONS: dict[str, Printed] = {}


def _add(number, lhs, rhs, dim, *fixes):
    EQUATIONS[number] = Printed(number, lhs, rhs, dim, tuple(fixes))


# roll-plane vehicle, eqs 2.1-2.5: a symmetric vehicle (K_tl = K_tr = K_t, C_tl = C_tr = C_t,
# L_tl = L_tr = L_t, L_sl = L_sr = L_s, Table 3.1); T_R written K_e (theta_s - theta_u), T_theta by eq 2.5
T_R = K_e * (theta_s - theta_u)
_add("2.5", "T_theta", m_s * a_y * h_2 + m_s * theta_s * h_2 * g, MOMENT)
_add("2.1", "m_s x_s''", F_l + F_r, FORCE)
_add("2.2", "I_s theta_s''", -F_l * L_s + F_r * L_s + EQUATIONS["2.5"].rhs - T_R, MOMENT)
_add(
    "2.3",
    "m_u x_u''",
    -K_t * (x_u - x_ol + L_t * theta_u)
    - K_t * (x_u - x_or + L_t * theta_u)
    - C_t * (xd_u - L_t * thetad_u - xd_ol)
    - C_t * (xd_u - L_t * thetad_u - xd_or)
    - F_l
    - F_r,
    FORCE,
)
_add(
    "2.4",
    "I_u theta_u''",
    K_t * L_t * (x_u - x_ol + L_t * theta_u)
    - K_t * L_t * (x_u - x_or + L_t * theta_u)
    + C_t * L_t * (xd_u + L_t * thetad_u - xd_ol)
    - C_t * L_t * (xd_u + L_t * thetad_u - xd_or)
    - F_l * L_s
    + F_r * L_s
    + T_R,
    MOMENT,
)
# eq 2.35 with eq 2.33's Q_1l = -A_1 x_l'
_add("2.35", "dP_1l/dt", -E * (-A_1 * v_l + Q_12l + Q_1l3r) / (A_1 * x_10 + A_1 * x_l), (1, -1, -3))
# eq 2.40 solved for m_f x_2'': floating-piston area A_2 written A_FP, x_2s' (piston relative to the
# rod) written yd_l
_add("2.40", "m_f x_2''", P_2l * A_FP - P_4 * A_FP - m_f * g - F_c * sp.sign(yd_l), FORCE)
_add("2.6", "W_i", (P_40 - P_a) * A_e, FORCE)
_add("2.10", "P_4i", P_40 * V_40**n / (V_40 - A_FP * x) ** n, PRESSURE)
_add(
    "2.14",
    "F_l (UC)",
    N_u
    * (
        P_40 * V_40**n / (V_40 - A_FP * x_l) ** n * A_e
        + rho / 2 * (-A_e * v_l / (C_d * A_12)) ** 2 * A_e * sp.sign(v_l)
        + rho / 2 * (-A_3 * v_l / (C_d * A_13)) ** 2 * A_3 * sp.sign(v_l)
        - (P_40 - P_a) * A_e
    ),
    FORCE,
)
for _num, _side, _a, _b, _va, _vb in (("2.24", "l", x_l, x_r, v_l, v_r), ("2.25", "r", x_r, x_l, v_r, v_l)):
    _add(
        _num,
        f"F_{_side} (IC-I, IC-II)",
        N_u * (_gas_pair(_a, _b) - (P_40 - P_a) * A_e + _ic13_orifice(_a, _b, _va, _vb) - A_3**2 * _va * R_pipe),
        FORCE,
        _SLIP_DOT,
    )
for _num, _side, _a, _b in (("2.26", "l", x_l, x_r), ("2.27", "r", x_r, x_l)):
    _add(_num, f"F_s{_side} (IC-I, IC-II)", N_u * (_gas_pair(_a, _b) - (P_40 - P_a) * A_e), FORCE, _SLIP_DOT)
for _num, _side, _va, _vb in (("2.28", "l", v_l, v_r), ("2.29", "r", v_r, v_l)):
    _add(
        _num,
        f"FDS_{_side} (IC-I, IC-II)",
        rho * N_u / (2 * C_d**2) * ((A_1 * _va - A_3 * _vb) / A_12) ** 2 * A_1 * sp.sign(_va),
        FORCE,
    )
for _num, _side, _va, _vb in (("2.30", "l", v_l, v_r), ("2.31", "r", v_r, v_l)):
    _add(
        _num,
        f"FDC_{_side} (IC-I, IC-II)",
        -rho * N_u / (2 * C_d**2) * ((A_1 * _vb - A_3 * _va) / A_12) ** 2 * A_3 * sp.sign(_vb),
        FORCE,
    )
_add("2.32", "FDL_l (IC-I, IC-II)", -(A_3**2) * v_l * R_pipe, FORCE)
for _num, _side, _a, _b, _va in (("2.53", "l", x_l, x_r, v_l), ("2.54", "r", x_r, x_l, v_r)):
    _add(
        _num,
        f"F_{_side} (IC-IIa)",
        N_u
        * (
            _gas_pair(_a, _b)
            - (P_40 - P_a) * A_e
            - rho / (2 * C_d**2) * (A_1 * _va / A_12) ** 2 * A_1 * sp.sign(_va)
            - A_3**2 * _va * R_pipe
        ),
        FORCE,
    )
for _num, _side, _va in (("2.55", "l", v_l), ("2.56", "r", v_r)):
    _add(_num, f"FDS_{_side} (IC-IIa)", rho * N_u / (2 * C_d**2) * (A_1 * _va / A_12) ** 2 * A_1 * sp.sign(_va), FORCE)
_add("2.57", "FDL_l (IC-IIa)", -(A_3**2) * v_l * R_pipe, FORCE)
_add("2.112", "Delta P (J pipes)", 128 * mu * L_p * Q * J / (sp.pi * D**4), PRESSURE)
_add("2.113", "D (linear valve, closing range)", D - (D - d_v) * (dp - P_cl) / (P_ch - P_cl), LENGTH)
_add(
    "2.114",
    "D (cosine valve, closing range)",
    (D - d_v) / 2 * sp.cos(2 * sp.pi / (K_v * (P_ch - P_cl))) * (dp - P_cl) + (D + d_v) / 2,
    LENGTH,
)
_add(
    "3.11",
    "Delta P_Total (pipe with valve)",
    8 * rho * Q**2 / (C_d**2 * sp.pi**2 * D_v**4) * (1 - D_v**4 / D**4) + 2 * (128 * mu * L_p * Q / (sp.pi * D**4)),
    PRESSURE,
)
_add("2.65", "W (per side)", N_u * (P_40 - P_a) * A_e, FORCE)
_add("2.66", "P_C", P_40 * ((V_C - A_e * x_0) / V_C) ** n, PRESSURE)
_add("2.73", "K_x (type I, compressible)", n * P_4 * A_e**2 / (V_40 - A_e * x + V_2 / E * (P_4 - P_40)), STIFFNESS)
_add(
    "2.79",
    "K_x (type II, IIa, compressible)",
    n * P_4 * A_e * A_FP / (V_40 - A_e * x + V_2 / (E * A_e) * (P_4 - P_40)),
    STIFFNESS,
)
_add("2.74", "K_x (type I)", n * P_40 * V_40**n * A_e**2 / (V_40 - A_e * x) ** (n + 1), STIFFNESS)
_add("2.80", "K_x (type II, IIa)", n * P_40 * V_40**n * A_FP * A_e / (V_40 - A_FP * x) ** (n + 1), STIFFNESS)
_add(
    "2.82",
    "F_Dx (IC-I, IC-II, vertical)",
    N_u
    * (
        rho / 2 * (A_e * v / (C_d * A_12)) ** 2 * A_1 * sp.sign(v)
        - rho / 2 * (A_e * v / (C_d * A_12)) ** 2 * A_3 * sp.sign(v)
        - A_3**2 * v * R_pipe
    ),
    FORCE,
)
_add(
    "2.83",
    "F_Dx (IC-IIa, vertical)",
    N_u * (rho / 2 * (A_1 * v / (C_d * A_12)) ** 2 * A_1 * sp.sign(v) - A_3 * v * R_pipe * A_3),
    FORCE,
)
_add(
    "2.84",
    "F_Dx (UC, vertical)",
    N_u
    * (
        rho / 2 * (-A_e * v / (C_d * A_12)) ** 2 * A_e * sp.sign(v)
        + rho / 2 * (-A_3 * v / (C_d * A_13)) ** 2 * A_3 * sp.sign(v)
    ),
    FORCE,
)
_add(
    "2.95",
    "K_theta (IC)",
    n
    * N_u
    * P_40
    * V_40**n
    * (A_1 + A_3)
    * L_s
    * (
        ((A_1 + A_3) * L_s - (A_1 - A_3) * dx_dtheta)
        / (V_40 + (x - L_s * theta) * A_1 - (x + L_s * theta) * A_3) ** (n + 1)
        + ((A_1 + A_3) * L_s + (A_1 - A_3) * dx_dtheta)
        / (V_40 + (x + L_s * theta) * A_1 - (x - L_s * theta) * A_3) ** (n + 1)
    ),
    ROLL_STIFFNESS,
)
_add(
    "2.96",
    "K_theta (UC)",
    n
    * N_u
    * P_40
    * V_40**n
    * A_FP**2
    * L_s**2
    * (
        (1 - dx_dtheta / L_s) / (V_40 + (x - L_s * theta) * A_FP) ** (n + 1)
        + (1 + dx_dtheta / L_s) / (V_40 + (x + L_s * theta) * A_FP) ** (n + 1)
    ),
    ROLL_STIFFNESS,
)
_P4 = P_4  # P_4l of eqs 2.90-2.104
_psi_bracket = ((P_40 / _P4) ** (1 / n) - (P_40 / (2 * P_40 - _P4)) ** (1 / n)) * V_40
_add(
    "2.90",
    "psi(P_4l, theta) (IC-I)",
    _psi_bracket + 2 * L_s * theta * (A_1 + A_3) - 2 * V_2 / E * (_P4 - P_40),
    VOLUME,
    "V_4l of the compressibility term read as the chamber-2 oil volume V_2",
)
_SLIP_93 = (
    "bracket read as the derivative of psi (eq 2.90): [(2 P_40 - P_4l)^-(1/n+1) + P_4l^-(1/n+1)] "
    "V_40 P_40^(1/n) / n + 2 V_4l / E (printed with a minus and the terms run together)"
)
_bracket = ((2 * P_40 - _P4) ** (-(1 / n + 1)) + _P4 ** (-(1 / n + 1))) * V_40 * P_40 ** (1 / n) / n + 2 * V_2 / E
_add(
    "2.93",
    "K_theta (IC-I, compressible)",
    4 * L_s**2 * (A_1 + A_3) ** 2 / _bracket,
    ROLL_STIFFNESS,
    _SLIP_93,
    "V_4l read as the chamber-2 oil volume V_2",
)
_add(
    "2.94",
    "K_theta (UC, compressible)",
    4 * L_s**2 * A_e**2 / _bracket,
    ROLL_STIFFNESS,
    _SLIP_93,
    "V_4l read as the chamber-2 oil volume V_2",
)
_add(
    "2.104",
    "K_theta (IC-II, IC-IIa, compressible)",
    4 * L_s**2 * (A_1 + A_3) ** 2 / _bracket,
    ROLL_STIFFNESS,
    _SLIP_93 + "; (P_4l - 2 P_40) read as (2 P_40 - P_4l) as in eq 2.93",
    "(A_1 + A_3) squared as in eq 2.93 (printed unsquared: a stiffness per m^2, dimensionally impossible)",
    "V_4l read as the chamber-2 oil volume V_2",
)
_add("2.97", "K_theta^o (IC)", 2 * n * P_40 * (A_1 + A_3) ** 2 * L_s**2 / V_40, ROLL_STIFFNESS)
_add("2.98", "K_theta^o (UC)", 2 * n * P_40 * A_e**2 * L_s**2 / V_40, ROLL_STIFFNESS)
_add("2.107", "M_d (UC)", rho / 2 * (L_s * omega / (C_d * A_12)) ** 2 * (A_e + A_3) ** 3 * sp.sign(omega), MOMENT)
_v_left, _v_right = v - L_s * omega, v + L_s * omega
_add(
    "2.108",
    "F_dphi (IC-I, IC-II)",
    N_u
    * (
        rho / 2 * ((A_1 * _v_left - A_3 * _v_right) / (C_d * A_12)) ** 2 * A_1 * sp.sign(_v_left)
        - rho / 2 * ((A_1 * _v_right - A_3 * _v_left) / (C_d * A_12)) ** 2 * A_3 * sp.sign(_v_left)
        - A_3**2 * _v_left * R_pipe
    ),
    FORCE,
)
_add(
    "2.109",
    "M_d (IC-I, IC-II)",
    N_u
    * (rho / 2 * (L_s * omega / (C_d * A_12)) ** 2 * (A_1 + A_3) ** 3 * sp.sign(omega) + A_3**2 * L_s * omega * R_pipe),
    MOMENT,
)
_add(
    "2.110",
    "F_dphi (IC-IIa)",
    N_u * (rho / 2 * (A_1 * _v_left / (C_d * A_12)) ** 2 * A_1 * sp.sign(_v_left) - A_3 * _v_left * R_pipe * A_3),
    FORCE,
)
_add(
    "2.111",
    "M_d (IC-IIa)",
    N_u * (rho / 2 * (L_s * omega / (C_d * A_12)) ** 2 * A_1**3 * sp.sign(omega) + A_3**2 * L_s * omega * R_pipe),
    MOMENT,
)
_add("3.1", "V_40", V_C * (P_C / P_40) ** (1 / n), VOLUME)
_add("3.2", "P_C", P_40 * ((V_C - A_FP * x_0) / V_C) ** n, PRESSURE)
_add("3.3", "K_x0", n * P_40 * A_FP * A_e / V_40, STIFFNESS)
_add("3.4", "x_0", V_40 / (n * A_FP), LENGTH)
_add("3.5", "f_n", sp.sqrt(n * A_FP * g / V_40) / (2 * sp.pi), FREQUENCY)

#: the transcription fixes, one line each: (equation, what was changed)
FIXES: tuple[tuple[str, str], ...] = tuple((p.number, f) for p in EQUATIONS.values() for f in p.fixes)


def per_strut(rhs: sp.Expr) -> sp.Expr:
    """A printed per-track expression (carrying ``N_u``) divided by ``N_u``."""
    return rhs / N_u if rhs.has(N_u) else rhs


# published model of each layout: per-strut forces built from the printed equations
def _left_right(number_l, number_r):
    return {"l": per_strut(EQUATIONS[number_l].rhs), "r": per_strut(EQUATIONS[number_r].rhs)}


def _mirror(expr):
    return expr.subs({x_l: x_r, x_r: x_l, v_l: v_r, v_r: v_l}, simultaneous=True)


def forces(layout: str) -> dict[str, dict[str, sp.Expr]]:
    """Per-strut force and its printed decomposition for ``layout``.

    Returns ``{"force": {side: F}, "spring": ..., "FDS": ..., "FDC": ..., "FDL": ...}``.
    UC (eq 2.14) has no printed right-strut equation; it is the mirror image.
    The printed FDS of UC (eq 2.84) is the sum of both orifice terms.
    """
    zero = {"l": sp.S.Zero, "r": sp.S.Zero}
    if layout == "unconnected":
        f = per_strut(EQUATIONS["2.14"].rhs)
        spring = f.subs({v_l: 0})
        force = {"l": f, "r": _mirror(f)}
        springs = {"l": spring, "r": _mirror(spring)}
        fds = {s: force[s] - springs[s] for s in force}
        return {"force": force, "spring": springs, "FDS": fds, "FDC": zero, "FDL": zero}
    if layout == "cross_13":
        return {
            "force": _left_right("2.24", "2.25"),
            "spring": _left_right("2.26", "2.27"),
            "FDS": _left_right("2.28", "2.29"),
            "FDC": _left_right("2.30", "2.31"),
            "FDL": {"l": EQUATIONS["2.32"].rhs, "r": _mirror(EQUATIONS["2.32"].rhs)},
        }
    if layout == "cross_23":
        force = _left_right("2.53", "2.54")
        return {
            "force": force,
            "spring": {s: force[s].subs({v_l: 0, v_r: 0}) for s in force},
            "FDS": _left_right("2.55", "2.56"),
            "FDC": zero,
            "FDL": {"l": EQUATIONS["2.57"].rhs, "r": _mirror(EQUATIONS["2.57"].rhs)},
        }
    raise KeyError(f"unknown layout {layout!r}")
