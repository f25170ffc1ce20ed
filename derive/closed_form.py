"""Static properties by differentiation, for the derived and the published model.

Derived model (from :mod:`derive.struts`)
    * load carried by one strut: force balance on the rod at rest,
      ``W = P_40 A_1 - P_40 A_3 - P_a A_e``;
    * vertical rate ``K_x(x) = dF_s/dx`` with ``x_l = x_r = x`` (eq 2.67);
    * roll stiffness ``K_theta = d[L_s (F_sr - F_sl)]/dtheta`` (eqs 2.85, 2.87) per
      strut pair, with the body free to heave (see :func:`roll_properties`);
    * charge state: the gas volume shrinks by the oil the rod displaces
      (continuity), so ``V_C = V_40 + A_e x_0`` and ``P_C = P_40 (V_40/V_C)^n``;
    * natural frequency ``omega_n = sqrt(K_x(0) g / W)`` of the strut carrying
      the sprung mass ``W/g``;
    * static deflection: compression from the charge state, ``(V_C - V_40)/A_e``;
    * compressible vertical rate: the oil volume ``V_2`` compressed in series
      with the gas, ``P (V_40 - A_e x + V_2 (P - P_40)/E)^n = P_40 V_40^n``,
      differentiated implicitly.

Published model
    the printed closed forms: eqs 2.6, 2.80 (2.74 is its type-I case), 3.2, 3.4,
    3.5, and roll stiffness from the printed gas-spring forces by eq 2.87, as
    the thesis states Figs 3.4-3.5 were obtained.

Both models share the design rule of the thesis for the static gas volume,
``V_40 = n A_FP x_0`` (eq 3.4 solved for V_40), so that they describe the same
hardware and differ only in their equations.
"""

from __future__ import annotations

import sympy as sp

from derive import laws, network, published, struts
from derive.symbols import (
    A_1,
    A_3,
    A_FP,
    P_4,
    P_40,
    V_2,
    V_40,
    V_C,
    A_e,
    E,
    L_s,
    P_a,
    dx_dtheta,
    g,
    n,
    omega,
    theta,
    x,
    x_0,
    x_l,
    x_r,
)

#: the thesis' design rule for the static gas volume (eq 3.4 solved for V_40)
DESIGN_GAS_VOLUME = n * A_FP * x_0

A_E = A_1 - A_3


def _with_ae(expr):
    return expr.subs(A_e, A_E)


def derived(layout: str) -> dict[str, sp.Expr]:
    """Derived static properties of ``layout`` as functions of ``x`` and ``theta``."""
    m = struts.derive(layout)
    rest = {s: 0 for s in (struts.v_l, struts.v_r, struts.x_l, struts.x_r)}
    absolute_force_at_rest = m.pressures["1l"].subs(rest) * A_1 - m.pressures["3l"].subs(rest) * A_3 - P_a * A_E
    load = sp.factor(absolute_force_at_rest)
    vertical_rate = sp.simplify(sp.diff(struts.vertical(m.spring["l"]), x))
    charge_volume = V_40 + struts.vertical(m.gas_volume_change["4l"]).subs(x, x_0)
    return {
        "load": load,
        "charge_volume": sp.expand(charge_volume),
        "charge_pressure": laws.polytropic_pressure(P_40, V_40, charge_volume, n),
        "static_deflection": sp.simplify((V_C - V_40) / sp.diff(struts.vertical(m.gas_volume_change["4l"]), x)),
        "vertical_rate": vertical_rate,
        **roll_properties(m.spring),
        "natural_frequency": sp.sqrt(vertical_rate.subs(x, 0) * g / load),
        **_gas_volumes({s: V_40 - m.gas_volume_change[f"4{s}"] for s in struts.SIDES}),
    }


def _gas_volumes(v4: dict) -> dict:
    """Gas volumes under vertical stroke ``x``, and under roll ``theta`` about heave ``x``."""
    return {
        "gas_volume_vertical": sp.expand(struts.vertical(v4["l"])),
        "gas_volume_roll_l": sp.expand(struts.roll(v4["l"], heave=x)),
        "gas_volume_roll_r": sp.expand(struts.roll(v4["r"], heave=x)),
    }


def roll_properties(spring: dict) -> dict:
    """Roll stiffness of the gas-spring forces ``spring`` (eqs 2.85, 2.87), per strut pair.

    Roll ``theta`` about heave ``x`` (``x_l = x - L_s theta``, ``x_r = x + L_s theta``),
    roll moment ``M = L_s (F_sr - F_sl)``, heave force ``G = F_sl + F_sr`` counted from
    its static value (the printed forces carry a constant ``P_a A_e``, see errata 2.14):

    * ``roll_stiffness_path = dM/dtheta + dM/dx dx_dtheta`` for a given heave path;
    * ``roll_stiffness``: the body free to heave at constant load, ``G = 0``,
      so ``dx/dtheta = -G_theta / G_x`` (the ``dx/dtheta`` of eqs 2.95-2.96);
    * ``heave_force`` ``G``, whose root in ``x`` gives the free-heave state.
    """
    moment = struts.roll(L_s * (spring["r"] - spring["l"]), heave=x)
    total = spring["l"] + spring["r"]
    heave = struts.roll(total - total.subs({struts.x_l: 0, struts.x_r: 0}), heave=x)
    m_t, m_x = sp.diff(moment, theta), sp.diff(moment, x)
    return {
        "roll_stiffness_path": m_t + m_x * dx_dtheta,
        "roll_stiffness": m_t - m_x * sp.diff(heave, theta) / sp.diff(heave, x),
        "heave_force": heave,
    }


def published_statics(layout: str) -> dict[str, sp.Expr]:
    """Published static properties of ``layout`` from the printed closed forms."""
    eq = published.EQUATIONS
    spring = published.forces(layout)["spring"]
    return {
        "load": _with_ae(eq["2.6"].rhs),
        "charge_volume": V_40 + A_FP * x_0,  # V_40 = V_C - A_FP x_0 (text after eq 3.1)
        "charge_pressure": _with_ae(eq["3.2"].rhs),
        "static_deflection": eq["3.4"].rhs,
        "vertical_rate": _with_ae(eq["2.80"].rhs),
        **{k: _with_ae(e) for k, e in roll_properties(spring).items()},
        "natural_frequency": 2 * sp.pi * eq["3.5"].rhs,
        **_gas_volumes(_printed_gas_volumes(layout)),
    }


def _printed_gas_volumes(layout: str) -> dict:
    """Gas volumes in the printed gas terms: ``V_40 - A_FP x_i`` (eq 2.14), ``V_40 - A_1 x_l + A_3 x_r`` (eq 2.24)."""
    if layout == "unconnected":
        return {"l": V_40 - A_FP * x_l, "r": V_40 - A_FP * x_r}
    return {"l": V_40 - A_1 * x_l + A_3 * x_r, "r": V_40 - A_1 * x_r + A_3 * x_l}


def statics(layout: str, model: str) -> dict[str, sp.Expr]:
    """Static properties of ``layout`` in ``model`` ("derived" or "published")."""
    return derived(layout) if model == "derived" else published_statics(layout)


ROLL_MOMENT_EQUATION = {"unconnected": "2.107", "cross_13": "2.109", "cross_23": "2.111"}


def roll_damping_moment(circuit, model: str) -> sp.Expr:
    """Roll damping moment [N m] per strut pair at roll velocity ``omega`` (eqs 2.105-2.111).

    Derived: ``L_s (F_dr - F_dl)`` of the circuit's network with ``v_l = -L_s omega``, ``v_r = L_s omega``, so
    that ``M omega = F_l v_l + F_r v_r``. Published: the printed eq 2.107, 2.109 or 2.111 of the circuit's
    thesis layout per strut pair (divided by ``N_u`` where printed with it).
    """
    if model == "published":
        return published.per_strut(published.EQUATIONS[ROLL_MOMENT_EQUATION[circuit.published]].rhs)
    m = network.derive(circuit)
    damping = {s: m.force[s] - m.spring[s] for s in struts.SIDES}
    return struts.roll(L_s * (damping["r"] - damping["l"]), omega)


def compressible_vertical_rate() -> sp.Expr:
    """Derived vertical rate with compressible oil, ``K_x(P_4, x)`` [N/m].

    Implicit differentiation of ``phi = P (V_40 - A_e x + V_2 (P - P_40)/E)^n - P_40 V_40^n``
    gives ``dP/dx = -phi_x / phi_P``, and ``K_x = A_e dP/dx``.
    """
    phi = compressible_gas_pressure_residual()
    return sp.simplify(-A_E * sp.diff(phi, x) / sp.diff(phi, P_4))


COMPRESSIBLE_ROLL_EQUATION = {"unconnected": "2.94", "cross_13": "2.93", "cross_23": "2.104"}


def compressible_roll(layout: str, model: str) -> dict:
    """Roll stiffness with compressible oil, per strut pair (eqs 2.85-2.104; Figs 3.4-3.5).

    Unknowns ``z = (P_4l, P_4r, x)``: the gas pressures and the heave.

    Derived: in each strut the oil ``V_2`` is compressed in series with the gas,
    ``P_4 (V_40 - dV_4 + V_2 (P_4 - P_40)/E)^n = P_40 V_40^n``, with ``dV_4`` from continuity
    for roll ``theta`` about heave ``x``; the body heaves freely (no change of the total
    gas-spring force). ``K = dM/dtheta`` with ``dz/dtheta`` by the implicit function theorem.

    Published: ``psi = 0`` of eq 2.90 (with ``P_4r = 2 P_40 - P_4l``, eq 2.91) and the
    printed closed form eq 2.93, 2.94 or 2.104.
    """
    z = [struts.GAS["l"], struts.GAS["r"], x]
    if model == "published":
        eq = published.EQUATIONS
        area = A_E if layout == "unconnected" else A_1 + A_3
        psi = eq["2.90"].rhs.subs(A_1 + A_3, area).subs(P_4, z[0])
        residual = [psi, z[0] + z[1] - 2 * P_40, x]
        stiffness = _with_ae(eq[COMPRESSIBLE_ROLL_EQUATION[layout]].rhs).subs(P_4, z[0])
        return {"residual": residual, "roll_stiffness": stiffness}
    m = struts.derive(layout)
    residual = [
        struts.roll(
            z[i] * (V_40 - m.gas_volume_change[f"4{s}"] + V_2 * (z[i] - P_40) / E) ** n - P_40 * V_40**n, heave=x
        )
        for i, s in enumerate(struts.SIDES)
    ]
    residual.append(struts.roll(m.spring_of_gas["l"] + m.spring_of_gas["r"], heave=x))
    moment = struts.roll(L_s * (m.spring_of_gas["r"] - m.spring_of_gas["l"]), heave=x)
    jac = sp.Matrix(residual).jacobian(z)
    dz = -jac.LUsolve(sp.Matrix([sp.diff(r, theta) for r in residual]))
    stiffness = sp.diff(moment, theta) + sum(sp.diff(moment, zi) * dzi for zi, dzi in zip(z, dz))
    return {"residual": residual, "roll_stiffness": stiffness}


def compressible_roll_static(layout: str) -> sp.Expr:
    """Derived static compressible roll stiffness: :func:`compressible_roll` at rest."""
    rest = {struts.GAS["l"]: P_40, struts.GAS["r"]: P_40, x: 0, theta: 0}
    return sp.simplify(compressible_roll(layout, "derived")["roll_stiffness"].subs(rest))


def compressible_gas_pressure_residual() -> sp.Expr:
    """``phi(P_4, x)`` whose root is the gas pressure of the compressible strut."""
    return P_4 * (V_40 - A_E * x + V_2 / E * (P_4 - P_40)) ** n - P_40 * V_40**n
