"""Derived strut-pair model: continuity, gas law, restriction laws, force balance.

One derivation serves every configuration. A configuration is a strut type
(floating-piston area, hence static gas volume) and a layout: the list of
restrictions (orifices and pipes) that join the chambers of the left and right
struts. From the layout this module writes, and solves in sympy,

* continuity of the incompressible oil in chambers 1, 2 and 3 of each strut
  (eqs 2.7, 2.15-2.16, 2.43-2.44, 2.49-2.50 are instances):
  ``dV_1/dt = -A_1 v``, ``dV_3/dt = +A_3 v``, ``dV_2/dt = A_FP y'``, with the
  restriction flows as unknowns together with the floating-piston velocity y';
* the polytropic gas law in chamber 4 with ``V_4 = V_40 - A_FP y`` (eq 2.10);
* a massless, frictionless floating piston, ``P_2 = P_4``;
* the turbulent orifice law (eq 2.8) and the laminar Hagen-Poiseuille pipe law
  (eq 2.18), each restriction fixing ``P_up - P_down`` from its flow;
* the force balance on main piston and rod,
  ``F = P_1 A_1 - P_3 A_3 - P_a A_e - W`` with ``W = (P_40 - P_a) A_e``.

The strut force is linear in the restriction pressure drops, so it splits
exactly into the gas-spring part and one part per restriction; FDS, FDC and FDL
of strut i collect the restrictions of strut i, of the other strut, and the
pipes. Their sum is the damping force, and their power adds up to the
dissipation (see :func:`power_balance_residual`).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from derive import laws
from derive.symbols import (
    A_1, A_3, A_12, A_13, A_FP, C_d, D, J, L_p, L_s, P_4l, P_4r, P_40, V_40, mu, n, rho, theta,
    v, v_l, v_r, x, x_l, x_r,
)

SIDES = ("l", "r")


@dataclass(frozen=True)
class Restriction:
    """A flow restriction from chamber ``upstream`` to chamber ``downstream``.

    Chambers are written ``(number, side)``, e.g. ``("1", "l")``.
    """

    name: str
    kind: str  # "orifice" or "pipe"
    upstream: tuple[str, str]
    downstream: tuple[str, str]
    area: sp.Symbol | None = None

    def pressure_drop(self, flow):
        """``P_up - P_down`` for a flow ``flow`` from upstream to downstream."""
        if self.kind == "orifice":
            return laws.orifice_pressure_drop(flow, self.area, C_d, rho)
        return laws.pipe_pressure_drop(flow, D, L_p, mu, J)

    def component(self, side: str) -> str:
        """Damping component (FDS, FDC or FDL) this restriction adds to strut ``side``."""
        if self.kind == "pipe":
            return "FDL"
        return "FDS" if self.upstream[1] == side else "FDC"


def _orifices(pairs):
    return [
        Restriction(f"orifice_{a}{b}_{s}", "orifice", (a, s), (b, s), area)
        for a, b, area in pairs
        for s in SIDES
    ]


def _pipes(a, b):
    return [
        Restriction(f"pipe_{a}{s}_{b}{o}", "pipe", (a, s), (b, o))
        for s, o in (("l", "r"), ("r", "l"))
    ]


#: interconnection layouts; the restriction lists define them completely
LAYOUTS: dict[str, tuple[Restriction, ...]] = {
    # UC: orifices 1-2 and 1-3 in every strut, no pipes (Fig 2.5)
    "unconnected": tuple(_orifices([("1", "2", A_12), ("1", "3", A_13)])),
    # IC-I, IC-II: chamber 1 of each strut piped to chamber 3 of the other (Figs 2.6, 2.7)
    "cross_13": tuple(_orifices([("1", "2", A_12)]) + _pipes("1", "3")),
    # IC-IIa: chamber 2 of each strut piped to chamber 3 of the other (Fig 2.8)
    "cross_23": tuple(_orifices([("1", "2", A_12)]) + _pipes("2", "3")),
}

POSITION = {"l": x_l, "r": x_r}
#: gas pressures as unknowns (compressible oil): chamber 4 of each strut
GAS = {"l": P_4l, "r": P_4r}
VELOCITY = {"l": v_l, "r": v_r}


@dataclass(frozen=True)
class StrutPair:
    """Symbolic result of the derivation for one layout (per single strut)."""

    layout: str
    restrictions: tuple[Restriction, ...]
    flows: dict[str, sp.Expr]           # restriction -> flow [m^3/s]
    pressure_drops: dict[str, sp.Expr]  # restriction -> P_up - P_down [Pa]
    gas_volume_change: dict[str, sp.Expr]  # side -> V_40 - V_4 [m^3]
    gas_pressure: dict[str, sp.Expr]    # side -> P_4 [Pa]
    pressures: dict[tuple[str, str], sp.Expr]  # (chamber, side) -> pressure [Pa]
    force: dict[str, sp.Expr]           # side -> F [N]
    spring: dict[str, sp.Expr]          # side -> gas-spring part [N]
    components: dict[tuple[str, str], sp.Expr]  # (FDS|FDC|FDL, side) -> [N]
    drop_coefficients: dict[tuple[str, str], sp.Expr]  # (side, restriction) -> dF/d(dp) [m^2]
    spring_of_gas: dict[str, sp.Expr]   # side -> gas-spring part in terms of GAS pressures [N]
    gas_power: sp.Expr                  # sum (P_4 - P_40) * (-dV_4/dt) [W]
    dissipation: sp.Expr                # sum dp * Q over restrictions [W]


def _chamber_rate(chamber: str, side: str, ydot: dict[str, sp.Symbol], rate: dict[str, sp.Expr]):
    return {"1": -A_1 * rate[side], "3": A_3 * rate[side], "2": A_FP * ydot[side]}[chamber]


def _solve_continuity(restrictions, rate):
    """Flows and floating-piston rates that satisfy continuity for strut rates ``rate``."""
    q = {r.name: sp.Symbol(f"Q_{r.name}", real=True) for r in restrictions}
    ydot = {s: sp.Symbol(f"ydot_{s}", real=True) for s in SIDES}
    equations = []
    for s in SIDES:
        for c in ("1", "2", "3"):
            inflow = sum((q[r.name] for r in restrictions if r.downstream == (c, s)), sp.S.Zero)
            outflow = sum((q[r.name] for r in restrictions if r.upstream == (c, s)), sp.S.Zero)
            equations.append(sp.Eq(_chamber_rate(c, s, ydot, rate), inflow - outflow))
    unknowns = list(q.values()) + list(ydot.values())
    sol = sp.solve(equations, unknowns, dict=True)
    if len(sol) != 1 or set(sol[0]) != set(unknowns):
        raise ValueError("continuity does not determine every flow: the layout is not a valid strut pair")
    sol = sol[0]
    return {k: sp.expand(sol[s]) for k, s in q.items()}, {k: sp.expand(sol[s]) for k, s in ydot.items()}


COMPONENTS = ("FDS", "FDC", "FDL")


def split_force(restrictions, coefficients, spring, drops) -> tuple[dict, dict]:
    """``(components, force)``: each damping component of each strut, ``sum dF/d(dp_r) dp_r`` over its
    restrictions (:meth:`Restriction.component`), and the force, the gas-spring part plus all three.
    The force is linear in the drops, so the split is exact for any drops that the pressures obey."""
    components = {(comp, s): sum((coefficients[(s, r.name)] * drops[r.name] for r in restrictions
                                  if r.component(s) == comp), sp.S.Zero)
                  for s in SIDES for comp in COMPONENTS}
    force = {s: spring[s] + sum(components[(comp, s)] for comp in COMPONENTS) for s in SIDES}
    return components, force


@cache
def derive(layout: str) -> StrutPair:
    """Derive the incompressible strut-pair model of ``layout`` (see module docstring)."""
    restrictions = LAYOUTS[layout]
    flows, ydot = _solve_continuity(restrictions, VELOCITY)
    _, y = _solve_continuity(restrictions, POSITION)
    dv4 = {s: sp.expand(A_FP * y[s]) for s in SIDES}
    p4 = {s: laws.polytropic_pressure(P_40, V_40, V_40 - dv4[s], n) for s in SIDES}
    drops = {r.name: r.pressure_drop(flows[r.name]) for r in restrictions}

    # pressures from P_2 = P_4 and one equation per restriction, each drop kept symbolic
    dp = {r.name: sp.Symbol(f"dp_{r.name}", real=True) for r in restrictions}
    P = {(c, s): sp.Symbol(f"P_{c}{s}", real=True) for c in "123" for s in SIDES}
    equations = [sp.Eq(P[("2", s)], GAS[s]) for s in SIDES]
    equations += [sp.Eq(P[r.upstream] - P[r.downstream], dp[r.name]) for r in restrictions]
    sol = sp.solve(equations, list(P.values()), dict=True)
    if len(sol) != 1:
        raise ValueError(f"layout {layout}: chamber pressures are not determined")
    A_e = A_1 - A_3
    at_rest = {d: 0 for d in dp.values()}
    spring_of_gas = {s: sp.expand(sol[0][P[("1", s)]] * A_1 - sol[0][P[("3", s)]] * A_3 - P_40 * A_e).subs(at_rest)
                     for s in SIDES}
    gas = {GAS[s]: p4[s] for s in SIDES}
    pressures_dp = {k: sol[0][s].subs(gas) for k, s in P.items()}
    force_dp = {
        s: sp.expand(pressures_dp[("1", s)] * A_1 - pressures_dp[("3", s)] * A_3 - P_40 * A_e)
        for s in SIDES
    }
    spring = {s: force_dp[s].subs(at_rest) for s in SIDES}
    coefficients = {(s, r.name): sp.diff(force_dp[s], dp[r.name]) for s in SIDES for r in restrictions}
    components, force = split_force(restrictions, coefficients, spring, drops)
    subs = {dp[k]: drops[k] for k in dp}
    return StrutPair(
        layout=layout,
        restrictions=restrictions,
        flows=flows,
        pressure_drops=drops,
        gas_volume_change=dv4,
        gas_pressure=p4,
        pressures={k: e.subs(subs) for k, e in pressures_dp.items()},
        force=force,
        spring=spring,
        components=components,
        drop_coefficients=coefficients,
        spring_of_gas=spring_of_gas,
        gas_power=sum((p4[s] - P_40) * A_FP * ydot[s] for s in SIDES),
        dissipation=sum(drops[k] * flows[k] for k in flows),
    )


def power_balance_residual(model: StrutPair) -> sp.Expr:
    """``sum F_i v_i - (gas power + sum dp Q)``, which must vanish identically."""
    supplied = sum(model.force[s] * VELOCITY[s] for s in SIDES)
    return sp.simplify(supplied - model.gas_power - model.dissipation)


def vertical(expr):
    """Restrict ``expr`` to pure vertical (in-phase) motion ``x_l = x_r = x``, ``v_l = v_r = v``."""
    return expr.subs({x_l: x, x_r: x, v_l: v, v_r: v})


def roll(expr, omega=None, heave=0):
    """Restrict ``expr`` to roll ``x_l = heave - L_s theta``, ``x_r = heave + L_s theta`` (eq 2.105).

    With ``omega`` given, velocities follow as ``v_l = -L_s omega``, ``v_r = L_s omega``.
    """
    subs = {x_l: heave - L_s * theta, x_r: heave + L_s * theta}
    if omega is not None:
        subs.update({v_l: -L_s * omega, v_r: L_s * omega})
    return expr.subs(subs)
