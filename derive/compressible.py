"""Derived compressible strut pair: chamber pressures as states (sections 2.4.3, 2.4.5, 2.4.7).

The same layouts as :mod:`derive.struts`, without its incompressible shortcut. For every oil
chamber ``c`` of each strut, continuity with bulk modulus ``E`` (eqs 2.33-2.34 generalised):

``(V_c / beta(P_c)) dP_c/dt = sum Q_in - sum Q_out - dV_c/dt``,

with ``beta`` the effective bulk modulus of the aerated oil (:mod:`derive.fluid`; ``E`` exactly when
the entrained-air fraction ``alpha_0`` is zero, the thesis' constant-``E`` oil). With air the
modulus falls as ``n_a (P_c - p_v)`` near the vapour pressure ``p_v``, so ``P_c - p_v`` can only
decay towards zero: no chamber reaches the floor, and an implicit (BDF) step keeps the sign of
``P_c - p_v``, since the rate is proportional to it there.

with ``V_1 = A_1 (x_10 - x)``, ``V_3 = A_3 (x_30 + x)``, ``V_2 = V_20 + A_FP y`` and each pipe's
oil volume split equally between the chambers it joins. Each restriction's flow follows from its
pressure drop: the orifices through the regularised inverse of eq 2.8 (:func:`laws.orifice_flow`
with ``p_eps``), the pipes through eq 2.18. The floating piston (eqs 2.40, 2.46) moves ``y`` into
the gas under ``m_f y'' = (P_2 - P_4) A_FP - F_c tanh(y' / v_f)``, with the polytropic gas of
eq 2.10, ``P_4 = P_40 V_40^n / (V_40 - A_FP y)^n``; its weight (``m_f g / A_FP``, about 2 kPa) is
left out so that the static state is ``P_c = P_40``, ``y = 0`` at ``x = 0``. Beyond the thesis, the
piston meets a stop (:func:`laws.end_stop_force`, stiffness ``k_f``, engagement ``l_f``, damping ``c_f``)
when chamber 2 holds the fraction ``f_f`` of its oil: from there chamber 2 is no longer held at the
gas pressure and can fall towards the vapour pressure, instead of emptying (``k_f = c_f = 0``: no stop,
the thesis' piston). The strut force is
``F = P_1 A_1 - P_3 A_3 - P_40 A_e``, as in the incompressible derivation.

As ``E -> oo`` (with ``alpha_0 = 0``) and ``m_f, F_c -> 0`` the pressures follow the incompressible model.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from derive import fluid, laws, struts
from derive.symbols import (
    A_1, A_3, A_FP, C_d, D, F_c, J, L_p, c_f, f_f, k_f, l_f, P_1l, P_1r, P_2l, P_2r, P_3l, P_3r, P_40, V_2, V_40, m_f, mu,
    n, p_eps, rho, v_f, x_10, x_30, y_l, y_r, yd_l, yd_r,
)

PRESSURES = {("1", "l"): P_1l, ("1", "r"): P_1r, ("2", "l"): P_2l, ("2", "r"): P_2r,
             ("3", "l"): P_3l, ("3", "r"): P_3r}
TRAVEL = {"l": y_l, "r": y_r}
TRAVEL_RATE = {"l": yd_l, "r": yd_r}
#: state order of the generated function
STATES = (P_1l, P_1r, P_2l, P_2r, P_3l, P_3r, y_l, y_r, yd_l, yd_r)


@dataclass(frozen=True)
class CompressiblePair:
    """Symbolic state equations of one layout (per single strut)."""

    rates: dict[sp.Symbol, sp.Expr]     # state -> time derivative
    force: dict[str, sp.Expr]           # side -> F [N]
    gas_pressure: dict[str, sp.Expr]    # side -> P_4 [Pa]
    gas_volume: dict[str, sp.Expr]      # side -> V_4 [m^3]
    oil_volume: dict[tuple[str, str], sp.Expr]  # (chamber, side) -> oil volume [m^3]
    flows: dict[str, sp.Expr]           # restriction -> flow [m^3/s]
    dissipation: sp.Expr                # sum dp Q [W]
    seat: dict[str, sp.Expr]            # side -> force of the floating piston's stop [N]


def _pipe_volume():
    return sp.pi * D**2 / 4 * L_p * J


@cache
def derive(layout: str) -> CompressiblePair:
    restrictions = struts.LAYOUTS[layout]
    flows, drops = {}, {}
    for r in restrictions:
        dp = PRESSURES[r.upstream] - PRESSURES[r.downstream]
        if r.kind == "orifice":
            flows[r.name] = laws.orifice_flow(dp, r.area, C_d, rho, p_eps)
        else:
            flows[r.name] = dp / laws.pipe_resistance(D, L_p, mu) * J
        drops[r.name] = dp
    rates, oil_volume = {}, {}
    gas_volume, gas_pressure, force, seats = {}, {}, {}, {}
    for s in struts.SIDES:
        x, v = struts.POSITION[s], struts.VELOCITY[s]
        y, yd = TRAVEL[s], TRAVEL_RATE[s]
        gas_volume[s] = V_40 - A_FP * y
        gas_pressure[s] = laws.polytropic_pressure(P_40, V_40, gas_volume[s], n)
        volume = {"1": A_1 * (x_10 - x), "2": V_2 + A_FP * y, "3": A_3 * (x_30 + x)}
        change = {"1": -A_1 * v, "2": A_FP * yd, "3": A_3 * v}
        for c in "123":
            pipes = sum((1 for r in restrictions if r.kind == "pipe" and (c, s) in (r.upstream, r.downstream)), 0)
            inflow = sum((flows[r.name] for r in restrictions if r.downstream == (c, s)), sp.S.Zero)
            outflow = sum((flows[r.name] for r in restrictions if r.upstream == (c, s)), sp.S.Zero)
            oil_volume[(c, s)] = volume[c] + pipes * _pipe_volume() / 2
            modulus = fluid.bulk_modulus(PRESSURES[(c, s)])
            rates[PRESSURES[(c, s)]] = modulus / oil_volume[(c, s)] * (inflow - outflow - change[c])
        rates[y] = yd
        seats[s] = laws.end_stop_force(-y, -yd, (1 - f_f) * V_2 / A_FP, k_f, l_f, c_f)
        rates[yd] = ((PRESSURES[("2", s)] - gas_pressure[s]) * A_FP - laws.seal_friction(yd, F_c, v_f) + seats[s]) / m_f
        force[s] = PRESSURES[("1", s)] * A_1 - PRESSURES[("3", s)] * A_3 - P_40 * (A_1 - A_3)
    return CompressiblePair(rates, force, gas_pressure, gas_volume, oil_volume, flows,
                            sum(drops[k] * flows[k] for k in flows), seats)
