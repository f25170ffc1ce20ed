"""Incompressible strut pair whose chambers cannot fall below the oil's minimum pressure.

Beyond the thesis (its oil has no pressure floor). The same layouts and laws as
:mod:`derive.struts`, with the chamber pressures as unknowns instead of the kinematic flows.
Chambers 1 and 3 of each strut may cavitate; chamber 2 sits on the massless floating piston
at the gas pressure ``P_4`` of the strut's position (continuity with no cavity yet, so these are
the quasi-static characteristics at the instant a cavity opens). Each chamber ``c`` has one unknown
``w_c`` (:func:`derive.laws.chamber_state`): it is either full, at ``P_c = p_v + max(w_c, 0)``,
or cavitating at ``P_c = p_v`` with a vapour/air cavity growing at ``s_c = k_c max(-w_c, 0)``.
Continuity of the liquid in the chamber,

``sum Q_in - sum Q_out - dV_c/dt + s_c = 0``  (``dV_1/dt = -A_1 v``, ``dV_3/dt = A_3 v``),

and one law per restriction, ``P_up - P_down = dp_r(Q_r)`` (the orifice law eq 2.8 in its
inverse form, the pipe law eq 2.18), close the system: the flow into a cavitating chamber is set by
``P_up - p_v``. Where no chamber reaches ``p_v`` the root is the explicit model of
:mod:`derive.struts` (``s = 0``). The strut force stays ``F = P_1 A_1 - P_3 A_3 - P_40 A_e`` and
splits into FDS, FDC and FDL with the coefficients of the explicit derivation (the pressures still
differ by the restriction drops along the same paths). Power: with ``s_c`` the cavity growth,

``sum F_i v_i = gas power + sum dp Q + (P_40 - p_v) sum s_c``,

the last term the work the static pressure does in opening the cavities (the cavity itself, at
``p_v``, takes no work relative to the floor).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from derive import laws, struts
from derive.symbols import A_1, A_3, P_40, PRESSURE, declare, eps_c, k_c, p_v

#: chambers that may cavitate, in the order of the unknowns ``w``
CHAMBERS = (("1", "l"), ("1", "r"), ("3", "l"), ("3", "r"))
UNKNOWNS = tuple(declare(f"w_{c}{s}", PRESSURE, "Pa", f"chamber {c}{s}: pressure above p_v, or cavity growth / k_c",
                         real=True) for c, s in CHAMBERS)


@dataclass(frozen=True)
class CavitatingPair:
    """Symbolic residuals and outputs of one layout (per single strut)."""

    flows: tuple[sp.Symbol, ...]            # restriction flow unknowns, in layout order
    continuity: dict[tuple[str, str], sp.Expr]  # chamber -> residual [m^3/s]
    law: dict[str, sp.Expr]                 # restriction -> P_up - P_down - dp_r(Q_r) [Pa]
    drops: dict[str, sp.Expr]               # restriction -> P_up - P_down [Pa]
    pressures: dict[tuple[str, str], sp.Expr]
    cavity_rate: dict[tuple[str, str], sp.Expr]
    force: dict[str, sp.Expr]
    spring: dict[str, sp.Expr]
    components: dict[tuple[str, str], sp.Expr]
    gas_power: sp.Expr
    dissipation: sp.Expr
    cavity_power: sp.Expr


@cache
def derive(layout: str) -> CavitatingPair:
    """Residuals and outputs of the cavitating strut pair of ``layout`` (module docstring)."""
    explicit = struts.derive(layout)
    restrictions = explicit.restrictions
    q = {r.name: declare(f"Q_{r.name}", (0, 3, -1), "m^3/s", f"flow through {r.name}, upstream to downstream",
                         real=True) for r in restrictions}
    pressures, cavity = {}, {}
    for (c, s), w in zip(CHAMBERS, UNKNOWNS):
        pressures[(c, s)], cavity[(c, s)] = laws.chamber_state(w, p_v, eps_c, k_c)
    for s in struts.SIDES:
        pressures[("2", s)] = pressures[("4", s)] = explicit.gas_pressure[s]
    rate = {"1": lambda s: -A_1 * struts.VELOCITY[s], "3": lambda s: A_3 * struts.VELOCITY[s]}

    def net_inflow(chamber):
        return (sum((q[r.name] for r in restrictions if r.downstream == chamber), sp.S.Zero)
                - sum((q[r.name] for r in restrictions if r.upstream == chamber), sp.S.Zero))

    continuity = {(c, s): net_inflow((c, s)) - rate[c](s) + cavity[(c, s)] for c, s in CHAMBERS}
    drops = {r.name: pressures[r.upstream] - pressures[r.downstream] for r in restrictions}
    law = {r.name: drops[r.name] - r.pressure_drop(q[r.name]) for r in restrictions}
    components, force = struts.split_force(restrictions, explicit.drop_coefficients, explicit.spring, drops)
    return CavitatingPair(
        flows=tuple(q.values()),
        continuity=continuity,
        law=law,
        drops=drops,
        pressures=pressures,
        cavity_rate=cavity,
        force=force,
        spring=explicit.spring,
        components=components,
        gas_power=sum((explicit.gas_pressure[s] - P_40) * net_inflow(("2", s)) for s in struts.SIDES),
        dissipation=sum(drops[k] * q[k] for k in q),
        cavity_power=(P_40 - p_v) * sum(cavity.values()),
    )


def force_identity_residual(layout: str) -> sp.Expr:
    """``F - (P_1 A_1 - P_3 A_3 - P_40 A_e)`` per side, which must vanish identically: the
    component split of the explicit derivation holds with the cavitating pressures."""
    m = derive(layout)
    return [sp.simplify(m.force[s] - (m.pressures[("1", s)] * A_1 - m.pressures[("3", s)] * A_3
                                      - P_40 * (A_1 - A_3)))
            for s in struts.SIDES]
