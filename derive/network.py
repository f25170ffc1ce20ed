"""Derived model of any circuit (:mod:`hpmodel.circuit`): continuity in every node, the gas law in
every gas volume, one law per branch, the force balance on every piston.

Incompressible oil. The unknowns are the flow ``Q_b`` of every branch and the displacement rate
``y_g'`` of every gas piston: a strut's floating piston (area ``A_FP``) moving ``y`` into its gas, an
accumulator's piston (area 1: ``y`` is the oil volume it has taken in). Continuity of every node ``n``,

``sum_{b into n} Q_b - sum_{b out of n} Q_b = dV_n/dt``,

with ``dV/dt = -A_1 v`` for a strut's chamber 1, ``+A_3 v`` for its annulus (chamber 3), ``A_FP y'``
for its chamber 2, ``y'`` for an accumulator and 0 for a junction, is linear (eqs 2.7, 2.15-2.16,
2.43-2.44, 2.49-2.50 are instances). Its solution is the kinematic flows plus a combination of
``k = B + G - N`` free flows (B branches, G gases, N nodes): ``k = 0`` for the thesis' layouts, where
every flow follows from the strut velocities; ``k > 0`` where oil can go more than one way (an
accumulator behind an orifice, branches in parallel). The free flows (the links of the solution's
spanning tree) are algebraic unknowns ``z`` of the model, and the gas displacements that depend on
them are integrated as states ``s`` (the volumes the links have passed, reduced to independent ones).

Pressures. A node on a gas sits at its polytropic pressure (massless piston, eq 2.10:
``P = P_0 V_0^n / (V_0 - a y)^n``); every other node follows along the tree branches from
``P_up - P_down = dp_b(Q_b)`` (eq 2.8's inverse for orifices, eq 2.18 for laminar pipes, Blasius'
friction where a pipe's ``friction = "turbulent"``), and each link adds the residual
``z_b - Q_b(P_up - P_down)``, its law as a flow of its drop (an orifice's regularised at zero drop with
``p_eps``, as the compressible struts' are: with the exact law ``dp = k Q |Q|`` a link of orifices would have
no slope at rest, and the flow through it no equation there).

Force. ``F_i = P_1 A_1 - P_3 A_3 - (p_1 A_1 - p_3 A_3)``, ``p`` the static pressures of the chambers'
regions (at rest each region holds one pressure: the static load the strut carries); linear in the
tree drops, so it splits exactly into the gas-spring part and one part per branch, grouped as the
thesis groups them: FDS (the strut's own branches), FDC (another strut's), FDL (every other branch:
pipes, accumulators, lines). The power the struts take in equals the power stored in the gases plus
``sum dp Q`` over every branch (:func:`power_balance_residual`).

Valves and inertance. A damping valve (eq 3.6) gives its flow of its drop: as a tree branch its drop is an
algebraic unknown ``dp_<branch>`` with its law the residual (:meth:`Element.law`); a normally-open valve
(flow-sensed, eqs 2.113-2.114, 3.8-3.11) gives its drop of its flow, and as a link its law is its residual in
that form. A pipe with ``inertance = true`` adds ``I dQ/dt`` (``I = rho L / (J pi D^2 / 4)``) to its drop: it is a
link where it can be (its flow then a state, ``I dQ/dt = P_up - P_down - dp(Q)``), else its flow is the pistons'
(``sum c_i v_i``) and its drop adds ``I sum c_i a_i``: the struts' forces depend on their accelerations ``a``
(an added mass, which :mod:`hpmodel.vehicle` solves with the vehicle's equations); the oil's kinetic power is in
the balance (``kinetic_power``), its energy beside the gases' (``kinetic_energy``).

The thesis' presets derive to the per-layout models of the thesis (``forces_<layout>``): their symbols
are the thesis' (``A_12``, ``D``, ``L_p``, ``P_40``, ``V_40``, ...) because their values come from the
parameter set (:meth:`hpmodel.circuit.Circuit.branch_symbol`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from derive import gas as thermo
from derive import laws
from derive.symbols import (
    AREA,
    LENGTH,
    NONE,
    P_40,
    PRESSURE,
    V_40,
    VELOCITY,
    VOLUME,
    C_d,
    P_a,
    W,
    by_name,
    declare,
    mu,
    n,
    p_eps,
    rho,
)
from hpmodel import circuit as hc

COMPONENTS = ("FDS", "FDC", "FDL")
#: the gas laws of the derivation: the thesis' polytropic gas (eq 2.10), and the energy equation with heat transfer
#: to the wall (:mod:`derive.gas`, one temperature state per gas volume; ideal or real gas by its constants)
GAS_LAWS = ("polytropic", "thermal")


def check_gas_law(gas: str) -> None:
    """Refuse a gas law that is not one of :data:`GAS_LAWS`."""
    if gas not in GAS_LAWS:
        raise ValueError(f"unknown gas law {gas!r}; valid: {', '.join(GAS_LAWS)}")


#: dimension of a circuit setting's unit
DIMENSIONS = {
    "m^2": AREA,
    "m": LENGTH,
    "m^3": VOLUME,
    "Pa": PRESSURE,
    "1": NONE,
    "N m/rad": (1, 2, -2),
    "m/s": VELOCITY,
    "m/s^2": (0, 1, -2),
}
FLOW = (0, 3, -1)
#: Blasius' turbulent Darcy friction factor ``0.3164 Re^(-1/4)`` (smooth pipes, 4e3 < Re < 1e5); the larger of it
#: and the laminar law is taken (they cross at Re = 1188)
BLASIUS = sp.Rational(3164, 10000)


def symbol(name: str, unit: str, description: str, **assumptions) -> sp.Symbol:
    """The registered symbol ``name`` (the thesis' own where it exists), else a new one of ``unit``."""
    try:
        return by_name(name)
    except KeyError:
        return declare(name, DIMENSIONS.get(unit, NONE), unit, description, **assumptions)


def position(suffix: str) -> sp.Symbol:
    """Compression ``x_<suffix>`` [m] of the strut at a corner (``x_l``, ``x_r``)."""
    return symbol(f"x_{suffix}", "m", f"strut compression, corner {suffix}", real=True)


def velocity(suffix: str) -> sp.Symbol:
    """Compression velocity ``v_<suffix>`` [m/s] of the strut at a corner."""
    return symbol(f"v_{suffix}", "m/s", f"strut compression velocity, corner {suffix}", real=True)


def acceleration(suffix: str) -> sp.Symbol:
    """Compression acceleration ``a_<suffix>`` [m/s^2] of the strut at a corner (the oil's inertia)."""
    return symbol(f"a_{suffix}", "m/s^2", f"strut compression acceleration, corner {suffix}", real=True)


@dataclass(frozen=True)
class Element:
    """A branch with its law's symbols."""

    branch: hc.Branch
    kind: str
    upstream: hc.Node
    downstream: hc.Node
    symbols: dict

    @property
    def name(self) -> str:
        """The branch's name in the circuit file."""
        return self.branch.name

    @property
    def inertance(self) -> sp.Expr | None:
        """The fluid inertance ``rho L / (J A)`` [kg/m^4] of a pipe (or a normally-open valve's pipe) whose file sets
        ``inertance = true``, the oil's momentum in it: the drop ``I dQ/dt`` that accelerates the flow; None where
        it is not set (the thesis: a pipe's drop is its friction's alone)."""
        if self.kind not in ("pipe", "normally_open_valve") or not self.branch.option("inertance"):
            return None
        s = self.symbols
        return rho * s["length"] / (s.get("count", sp.S.One) * _bore(s))

    @property
    def law_form(self) -> str:
        """How the branch's law is written: ``drop`` (the drop as a function of the flow: orifices, pipes, the
        flow-sensed normally-open valve) or ``flow`` (the flow as a function of the drop: a check valve, and a
        damping valve, whose area follows its drop)."""
        return "flow" if self.kind in ("check_valve", "damping_valve") else "drop"

    @property
    def law_unit(self) -> str:
        """The unit of :meth:`law`: ``m^3/s`` for a check valve, else ``Pa``."""
        return "m^3/s" if self.kind == "check_valve" else "Pa"

    def link_law(self, flow, drop):
        """The law of a link (a branch whose flow is an algebraic unknown) as its residual: the flow less its flow
        of its drop (:meth:`flow_of_drop`) [m^3/s], or where it has none (a normally-open valve) :meth:`law` [Pa]."""
        return self.law(flow, drop) if self.kind == "normally_open_valve" else flow - self.flow_of_drop(drop)

    @property
    def link_unit(self) -> str:
        """The unit of :meth:`link_law`."""
        return "Pa" if self.kind == "normally_open_valve" else "m^3/s"

    def pressure_drop(self, flow):
        """``P_up - P_down`` for a flow ``flow`` from upstream to downstream [Pa] (the branches whose
        :attr:`law_form` is ``drop``): eq 2.8's inverse, the laminar pipe of eq 2.18 or the larger of it and
        Blasius' turbulent drop, the normally-open valve's orifice meter and pipe (eqs 3.8-3.11)."""
        s = self.symbols
        if self.kind == "orifice":
            return laws.orifice_pressure_drop(flow, s["area"], s["discharge_coefficient"], rho)
        if self.kind == "normally_open_valve":
            return self._valve_drop(flow)
        laminar = laws.pipe_pressure_drop(flow, s["diameter"], s["length"], mu, s["count"])
        if self.branch.friction == "laminar":
            return laminar
        each = flow / (s["count"] * _bore(s))  # mean velocity in each pipe
        return sp.sign(flow) * sp.Max(sp.Abs(laminar), _blasius(s) * sp.Abs(each) ** sp.Rational(7, 4))

    def _valve_drop(self, flow):
        """The normally-open valve in its pipe, flow-sensed as :class:`hpmodel.valves.InterconnectionValve`: the
        control drop is the open pipe's laminar drop (eq 2.18), the opening follows it (eq 2.114 cosine or eq
        2.113 linear), the drop is the orifice meter's with the Stolz coefficient (eqs 3.8-3.10) plus the pipe's."""
        s, law = self.symbols, self.branch.option("law")
        laminar = laws.pipe_pressure_drop(flow, s["diameter"], s["length"], mu)
        opening = laws.valve_opening(
            laminar,
            s["diameter"],
            s["minimum_diameter"],
            s["closing_pressure"],
            s["closed_pressure"],
            self.branch.option("opening_law"),
            s["severity"],
            s["smoothing"] if law == "smooth" else None,
        )
        cd = laws.valve_discharge_coefficient(
            flow, opening, s["diameter"], rho, mu, s["upstream_tap"], s["downstream_tap"]
        )
        return laws.orifice_meter_drop(flow, opening, s["diameter"], cd, rho) + laminar

    def valve_area(self, drop):
        """The total flow area of a damping valve at the drop ``drop`` (eq 3.6, exact or smooth) [m^2]."""
        s = self.symbols
        eps = s["smoothing"] if self.branch.option("law") == "smooth" else None
        return laws.damping_valve_area(
            drop, s["area"], s["area_ratio"], s["opening_pressure"], s["full_open_pressure"], eps
        )

    def law(self, flow, drop):
        """The branch's law as a residual, zero where ``flow`` and ``drop`` obey it: a check valve's
        ``Q - Q_cv(dp)`` [m^3/s]; a damping valve's ``dp - rho Q |Q| / (2 C_d^2 A(dp)^2)`` [Pa] (eq 3.6 in eq
        2.8's inverse: exact, with the slope 1 in ``dp`` at rest); every other ``dp - dp(Q)`` [Pa]."""
        if self.kind == "check_valve":
            return flow - self.flow(drop)
        if self.kind == "damping_valve":
            s = self.symbols
            return drop - laws.orifice_pressure_drop(flow, self.valve_area(drop), s["discharge_coefficient"], rho)
        return drop - self.pressure_drop(flow)

    def flow_of_drop(self, drop):
        """The flow through the branch at the drop ``drop`` (the compressible model's form of its law): the
        orifice law regularised at zero drop with ``p_eps`` (eq 2.8; a damping valve's at its area of eq 3.6), a
        check valve's above its cracking pressure, the laminar pipe's ``drop / R`` (eq 2.18), or the smaller of
        it and Blasius' turbulent flow. A normally-open valve has none: its opening follows its flow."""
        s = self.symbols
        if self.kind in ("orifice", "damping_valve"):
            area = s["area"] if self.kind == "orifice" else self.valve_area(drop)
            return laws.orifice_flow(drop, area, s["discharge_coefficient"], rho, p_eps)
        if self.kind == "check_valve":
            return self.flow(drop)
        if self.kind == "normally_open_valve":
            raise hc.CircuitError(
                f"{self.branch.name}: a normally-open valve's opening follows its flow, so its flow is not a "
                "function of its drop, as the compressible model needs (its valve is modelled with incompressible "
                "oil, as the thesis' interconnection valve)"
            )
        laminar = drop / laws.pipe_resistance(s["diameter"], s["length"], mu) * s["count"]
        if self.branch.friction == "laminar":
            return laminar
        turbulent = s["count"] * _bore(s) * (sp.Abs(drop) / _blasius(s)) ** sp.Rational(4, 7)
        return sp.sign(drop) * sp.Min(sp.Abs(laminar), turbulent)

    def flow(self, drop, regularised: bool = True):
        """The flow through a check valve at the drop ``drop``: the orifice law above the cracking pressure,
        none below (regularised at zero drop with ``p_eps`` unless ``regularised`` is False)."""
        s = self.symbols
        opening = drop - s["cracking_pressure"]
        if not regularised:
            return laws.orifice_flow(sp.Max(opening, 0), s["area"], s["discharge_coefficient"], rho)
        return laws.orifice_flow(laws.positive_part(opening, p_eps), s["area"], s["discharge_coefficient"], rho, p_eps)

    def component(self, strut: str) -> str:
        """The damping component (FDS, FDC, FDL) this branch adds to the strut named ``strut``."""
        up, down = self.upstream.strut, self.downstream.strut
        if up is None or up != down:
            return "FDL"
        return "FDS" if up == strut else "FDC"


def _bore(s):
    return sp.pi * s["diameter"] ** 2 / 4


def _blasius(s):
    """``c`` of Blasius' turbulent drop ``dp = c u^(7/4)`` of one pipe (mean velocity ``u``):
    ``0.3164 Re^(-1/4) (L/D) rho u^2 / 2`` with ``Re = rho u D / mu``."""
    return BLASIUS * (rho * s["diameter"] / mu) ** sp.Rational(-1, 4) * s["length"] / s["diameter"] * rho / 2


@dataclass(frozen=True)
class Network:
    """Symbolic result of the derivation of one circuit (per strut; labels as the runtime names them)."""

    circuit: hc.Circuit
    elements: tuple[Element, ...]
    suffixes: tuple[str, ...]  # corner suffixes, in the plane's order
    flows: dict[str, sp.Expr]  # branch -> flow [m^3/s]
    pressure_drops: dict[str, sp.Expr]  # branch -> P_up - P_down [Pa] (a link's law: its residual)
    gas_volume_change: dict[str, sp.Expr]  # gas label (4l, or the accumulator's name) -> V_0 - V [m^3]
    gas_volume: dict[str, sp.Expr]  # gas label -> V [m^3]
    gas_pressure: dict[str, sp.Expr]  # gas label -> P [Pa]
    pressures: dict[str, sp.Expr]  # node and gas label -> absolute pressure [Pa]
    force: dict[str, sp.Expr]  # suffix -> F [N]
    spring: dict[str, sp.Expr]  # suffix -> gas-spring part [N]
    components: dict[tuple[str, str], sp.Expr]  # (FDS|FDC|FDL, suffix) -> [N]
    drop_coefficients: dict[tuple[str, str], sp.Expr]  # (suffix, branch) -> dF/d(dp) [m^2]
    spring_of_gas: dict[str, sp.Expr]  # suffix -> gas-spring part in the gas pressure symbols [N]
    gas_symbols: dict[str, sp.Symbol]  # gas label -> its pressure as a symbol (spring_of_gas)
    gas_power: sp.Expr  # sum (P - P_0) (-dV/dt) [W]
    dissipation: sp.Expr  # sum dp Q over every branch, dp its law's drop (the pressures' difference but inertia) [W]
    energy: sp.Expr  # energy stored in the gases, 0 at rest [J] (thermal gas: internal energy + P_0 (V - V_0))
    heat_flow: sp.Expr  # heat from the gases to their walls [W] (0 for the polytropic gas)
    kinetic_power: sp.Expr  # sum I Q dQ/dt over the branches with inertance [W]
    kinetic_energy: sp.Expr  # sum I Q^2 / 2 over them, the oil's kinetic energy [J]
    accelerations: tuple[sp.Symbol, ...]  # the struts' accelerations the forces depend on (the oil's inertia)
    static_pressure: dict[str, sp.Expr]  # region -> static pressure symbol [Pa]
    static_volume: dict[str, sp.Expr]  # gas label -> static volume symbol [m^3]
    states: tuple[sp.Symbol, ...]  # volumes passed by the links that move gas [m^3], the inertant links' flows
    rates: dict[sp.Symbol, sp.Expr]  # state -> rate [m^3/s]
    algebraic: tuple[sp.Symbol, ...]  # link flows [m^3/s], then the drops of the damping valves in the tree [Pa]
    residuals: tuple[sp.Expr, ...]  # one law per algebraic unknown (Element.law, or a link's z - Q(dp))
    residual_units: tuple[str, ...]  # the unit of each residual
    tree: tuple[str, ...]  # branches whose flows follow from continuity

    def label(self, node_name: str) -> str:
        """The pressure label of the node ``node_name`` (``1l`` for ``left.1``): ``P_<label>``."""
        return self.circuit.node(node_name).label


def elements(circuit: hc.Circuit) -> tuple[Element, ...]:
    """Every branch of ``circuit`` with the symbols of its law (:meth:`~hpmodel.circuit.Circuit.branch_symbol`)."""
    out = []
    for b in circuit.branches:
        settings = hc.BRANCH_SETTINGS[b.kind]
        syms = {
            key: symbol(circuit.branch_symbol(b, key), s.unit, f"{s.description} of {b.name}")
            for key, s in settings.items()
        }
        if "discharge_coefficient" in syms and circuit.branch_symbol(b, "discharge_coefficient") == "C_d":
            syms["discharge_coefficient"] = C_d
        out.append(Element(b, b.kind, circuit.node(b.upstream), circuit.node(b.downstream), syms))
    return tuple(out)


def strut_symbols(circuit: hc.Circuit, strut: hc.Strut) -> dict[str, sp.Symbol]:
    """``A_1``, ``A_3`` and (with gas) ``A_FP`` of ``strut`` (:meth:`~hpmodel.circuit.Circuit.strut_symbol`)."""
    keys = ("main_piston_area", "annular_area") + (("floating_piston_area",) if strut.has_gas else ())
    return {
        k: symbol(circuit.strut_symbol(strut, k), "m^2", f"{hc.STRUT_SETTINGS[k].description} of {strut.name}")
        for k in keys
    }


def _gas_pressure_symbol(circuit: hc.Circuit, gas: str) -> sp.Symbol:
    if gas in {s.name for s in circuit.struts}:
        return symbol(f"P_{circuit.gas_label(gas)}", "Pa", f"gas pressure of strut {gas}")
    return symbol(f"P_g_{gas}", "Pa", f"gas pressure of accumulator {gas}")


def node_pressure_symbol(node: hc.Node) -> sp.Symbol:
    """``P_<label>``: the (absolute) pressure of a node as an unknown."""
    return symbol(f"P_{node.label}", "Pa", f"oil pressure of {node.name}", real=True)


def _volume_rate(circuit, node, strut_syms, rate_of, gas_rate):
    """``dV_n/dt`` of ``node`` for strut rates ``rate_of`` (velocities or positions) and gas rates."""
    if node.kind == "chamber":
        s = strut_syms[node.strut]
        suffix = circuit.strut_by_name(node.strut).suffix
        if node.chamber == "1":
            return -s["main_piston_area"] * rate_of[suffix]
        if node.chamber == "3":
            return s["annular_area"] * rate_of[suffix]
        return s["floating_piston_area"] * gas_rate[node.strut]
    if node.kind == "accumulator":
        return gas_rate[node.name]
    return sp.S.Zero


def _continuity(circuit, elems, strut_syms, rate_of, flow_syms, gas_rate):
    equations = []
    for node in circuit.nodes:
        inflow = sum((flow_syms[e.name] for e in elems if e.downstream.name == node.name), sp.S.Zero)
        outflow = sum((flow_syms[e.name] for e in elems if e.upstream.name == node.name), sp.S.Zero)
        equations.append(sp.Eq(_volume_rate(circuit, node, strut_syms, rate_of, gas_rate), inflow - outflow))
    return equations


def _solve(circuit, elems, strut_syms, rate_of):
    """Branch flows and gas displacement rates that satisfy continuity for strut rates ``rate_of``: unique for
    ``k = 0``; else in terms of the flows of the links (returned)."""
    q = {e.name: sp.Symbol(f"Q_{e.name}", real=True) for e in elems}
    y = {g: sp.Symbol(f"ydot_{g}", real=True) for g in circuit.gases}
    equations = _continuity(circuit, elems, strut_syms, rate_of, q, y)
    # gases first, then orifices, pipes, valves, check valves last: the free (link) flows are the non-pivot
    # columns, so that a check valve (whose law gives its flow, not its drop) is a link before a damping valve
    # (likewise, but with a drop of its own where it is a tree branch), a valve before a pipe (whose exact law
    # is linear at rest), and a pipe before an orifice (whose law is regularised at zero flow)
    # (and a branch with fluid inertance a link before everything: its flow a state, its law its rate)
    rank = {"orifice": 0, "pipe": 1, "normally_open_valve": 1, "damping_valve": 2, "check_valve": 3}
    ordered = list(y.values()) + [
        q[e.name] for e in sorted(elems, key=lambda e: 4 if e.inertance is not None else rank[e.kind])
    ]
    k = len(q) + len(y) - len(circuit.nodes)
    if k == 0:
        sol = sp.solve(equations, list(q.values()) + list(y.values()), dict=True)
        if len(sol) != 1 or set(sol[0]) != set(q.values()) | set(y.values()):
            raise hc.CircuitError(f"{circuit.source}: continuity does not determine every flow")
        sol = sol[0]
        return ({k_: sp.expand(sol[s]) for k_, s in q.items()}, {k_: sp.expand(sol[s]) for k_, s in y.items()}, ())
    matrix, rhs = sp.linear_eq_to_matrix([e.lhs - e.rhs for e in equations], ordered)
    solution, params = matrix.gauss_jordan_solve(rhs)
    pivots = matrix.rref()[1]
    free = [u for i, u in enumerate(ordered) if i not in pivots]  # gauss_jordan_solve's tau, in this order
    if any(f in y.values() for f in free):
        raise hc.CircuitError(f"{circuit.source}: a gas volume's rate is not determined by continuity")
    links = tuple(sorted((e for e in elems if q[e.name] in free), key=lambda e: free.index(q[e.name])))
    tau = dict(zip(params, (q[e.name] for e in links)))
    value = {u: sp.expand(solution[i].subs(tau)) for i, u in enumerate(ordered)}
    return ({k_: value[s] for k_, s in q.items()}, {k_: value[s] for k_, s in y.items()}, links)


def region_of(circuit: hc.Circuit) -> dict[str, hc.Region]:
    """The region of every node, by node name."""
    return {node: r for r in circuit.regions for node in r.nodes}


def strut_load(circuit: hc.Circuit, strut: hc.Strut) -> sp.Symbol:
    """The static load of one strut at the corner of ``strut``: ``W`` in the roll plane (one strut of a side's
    ``N_u``), ``W_f`` or ``W_r`` on the front or rear axle of the full plane (one strut of a corner's)."""
    if circuit.plane == "roll":
        return W
    axle = strut.suffix[0]
    return symbol(f"W_{axle}", "N", f"static load of one strut, {'front' if axle == 'f' else 'rear'} axle")


def static_solution(circuit: hc.Circuit, strut_syms: dict) -> dict[str, sp.Expr]:
    """The static pressure of every region from the force balance of every strut at rest under its load
    (:func:`strut_load`): ``p_1 A_1 - p_3 A_3 - P_a (A_1 - A_3) = W``."""
    regions = region_of(circuit)
    unknown = {r.name: sp.Symbol(f"p_{r.name}") for r in circuit.regions}
    preset = {}  # the regions whose accumulator sets their static pressure (a precharge the loads leave open)
    for acc in circuit.accumulators:
        if "static_pressure" in dict(acc.settings):
            name = circuit.accumulator_symbol(acc, "static_pressure")
            preset[regions[acc.name].name] = symbol(name, "Pa", f"static pressure set by accumulator {acc.name}")
    equations = []
    for strut in circuit.ordered_struts:
        s = strut_syms[strut.name]
        p1, p3 = (unknown[regions[f"{strut.name}.{c}"].name] for c in ("1", "3"))
        equations.append(
            p1 * s["main_piston_area"]
            - p3 * s["annular_area"]
            - P_a * (s["main_piston_area"] - s["annular_area"])
            - strut_load(circuit, strut)
        )
    equations = [e.subs({unknown[r]: p for r, p in preset.items()}) for e in equations]
    open_ = [u for r, u in unknown.items() if r not in preset]
    sol = sp.solve(equations, open_, dict=True)
    if len(sol) != 1 or set(sol[0]) != set(open_):
        raise hc.CircuitError(
            f"{circuit.source}: the static pressures of its regions ({', '.join(unknown)}) are not "
            "determined by the struts' loads: every region must reach a piston, and the pistons "
            "must carry the loads at one pressure per region (where struts are preloaded against each "
            "other, set static_pressure on an accumulator of a region the loads leave open)"
        )
    return {r: preset[r] if r in preset else sp.simplify(sol[0][u]) for r, u in unknown.items()}


def static_pressures(circuit: hc.Circuit, strut_syms: dict) -> dict[str, sp.Symbol]:
    """The symbol of every region's static pressure (:func:`static_solution`): ``P_40`` where every region's is the
    thesis' ``P_40 = P_a + W / A_e`` (eq 2.6 solved), else ``P_0_<region>``."""
    solved = static_solution(circuit, strut_syms)
    thesis = {
        sp.simplify(p - (P_a + W / (s["main_piston_area"] - s["annular_area"]))) == 0
        for p in solved.values()
        for s in strut_syms.values()
    }
    if thesis == {True}:
        return {r: P_40 for r in solved}
    return {r: symbol(f"P_0_{r}", "Pa", f"static pressure of region {r}") for r in solved}


def static_volumes(circuit: hc.Circuit) -> dict[str, sp.Symbol]:
    """Static gas volume of every gas: ``V_40`` for the gas struts when they share it (one floating-piston
    area, the thesis' design rule), else ``V_40_<strut>``; ``V_0_<accumulator>`` for the accumulators."""
    out = {}
    gas_struts = [s for s in circuit.ordered_struts if s.has_gas]
    shared = len({circuit.strut_symbol(s, "floating_piston_area") for s in gas_struts}) == 1 and not any(
        "static_gas_volume" in dict(s.settings) for s in gas_struts
    )
    for s in gas_struts:
        out[s.name] = V_40 if shared else symbol(f"V_40_{s.name}", "m^3", f"static gas volume of strut {s.name}")
    for a in circuit.accumulators:
        out[a.name] = symbol(f"V_0_{a.name}", "m^3", f"static gas volume of accumulator {a.name}")
    return out


def polytropic_index(circuit: hc.Circuit, gas: str) -> sp.Symbol:
    """``n`` of a gas (an accumulator may set its own)."""
    for a in circuit.accumulators:
        if a.name == gas and "polytropic_index" in dict(a.settings):
            return symbol(circuit.accumulator_symbol(a, "polytropic_index"), "1", f"polytropic index of {gas}")
    return n


def split_force(elems, coefficients, spring, drops, struts) -> tuple[dict, dict]:
    """``(components, force)``: each damping component of each strut, ``sum dF/d(dp_b) dp_b`` over its branches
    (:meth:`Element.component`), and the force, the gas-spring part plus all three. The force is linear in
    the drops, so the split is exact for any drops that the pressures obey."""
    components = {
        (comp, s.suffix): sum(
            (
                coefficients[(s.suffix, e.name)] * drops[e.name]
                for e in elems
                if (s.suffix, e.name) in coefficients and e.component(s.name) == comp
            ),
            sp.S.Zero,
        )
        for s in struts
        for comp in COMPONENTS
    }
    force = {s.suffix: spring[s.suffix] + sum(components[(comp, s.suffix)] for comp in COMPONENTS) for s in struts}
    return components, force


@cache
def derive(circuit: hc.Circuit, gas: str = "polytropic") -> Network:
    """Derive the incompressible model of ``circuit`` (module docstring) with the gas law ``gas`` (:data:`GAS_LAWS`:
    ``thermal`` adds a temperature state ``T_<label>`` per gas volume, :func:`_thermal_gas`)."""
    check_gas_law(gas)
    struts = circuit.ordered_struts
    suffixes = tuple(s.suffix for s in struts)
    strut_syms = {s.name: strut_symbols(circuit, s) for s in struts}
    elems = elements(circuit)
    velocities = {sfx: velocity(sfx) for sfx in suffixes}
    positions = {sfx: position(sfx) for sfx in suffixes}
    flows, ydot, links = _solve(circuit, elems, strut_syms, velocities)
    _, travel, _ = _solve(circuit, elems, strut_syms, positions)
    link_flows = {
        e.name: declare(f"Q_{e.name}", FLOW, "m^3/s", f"flow through {e.name}, upstream to downstream", real=True)
        for e in links
    }
    # the gas displacements: their kinematic part by continuity on positions, the links' part integrated
    gas_link = sp.Matrix([[sp.diff(ydot[g], link_flows[e.name]) for e in links] for g in circuit.gases])
    states, rates, link_part = _link_states(circuit, links, link_flows, gas_link)
    travel = {g: sp.expand(travel[g].subs({q: 0 for q in link_flows.values()}) + link_part[g]) for g in circuit.gases}
    area = {g: strut_syms[g]["floating_piston_area"] if g in strut_syms else sp.S.One for g in circuit.gases}
    regions = region_of(circuit)
    p_static = static_pressures(circuit, strut_syms)
    v_static = static_volumes(circuit)
    gas_region = {g: regions[next(nd.name for nd in circuit.nodes if nd.gas == g)].name for g in circuit.gases}
    p0 = {g: p_static[gas_region[g]] for g in circuit.gases}
    dv = {g: sp.expand(area[g] * travel[g]) for g in circuit.gases}
    index = {g: polytropic_index(circuit, g) for g in circuit.gases}
    p_gas = {g: laws.polytropic_pressure(p0[g], v_static[g], v_static[g] - dv[g], index[g]) for g in circuit.gases}
    energy = sum(laws.polytropic_energy(p0[g], v_static[g], dv[g], index[g]) for g in circuit.gases)
    heat = sp.S.Zero
    if gas == "thermal":
        rate_of_volume = {g: -area[g] * ydot[g] for g in circuit.gases}
        p_gas, temperature, energy, heat = _thermal_gas(circuit, p0, v_static, dv, rate_of_volume)
        states += tuple(temperature)
        rates = {**rates, **temperature}
    tree = tuple(e for e in elems if e not in links)
    for e in tree:
        if e.kind == "check_valve":
            raise hc.CircuitError(
                f"{circuit.source}: check valve {e.name} is the only way for the oil its pistons "
                "move: it would lock them in one direction (give the oil another path)"
            )
    # a tree branch whose law gives its flow (a damping valve) has its drop as an unknown, its law the residual
    implicit = {
        e.name: declare(f"dp_{e.name}", PRESSURE, "Pa", f"pressure drop across {e.name}", real=True)
        for e in tree
        if e.law_form == "flow"
    }
    law_drops = {e.name: implicit[e.name] if e.name in implicit else e.pressure_drop(flows[e.name]) for e in tree}
    accelerations = {sfx: acceleration(sfx) for sfx in suffixes}
    # the inertant links' flow rates, unknowns until their laws give them (a linear system: below)
    qdot = {
        link_flows[e.name]: declare(f"Qdot_{e.name}", (0, 3, -2), "m^3/s^2", f"rate of the flow through {e.name}")
        for e in links
        if e.inertance is not None
    }
    motion = (velocities, accelerations)
    drops = {
        e.name: law_drops[e.name] + _inertial_drop(circuit, e, flows[e.name], link_flows, qdot, *motion) for e in tree
    }

    # pressures from each gas node at its gas pressure and one equation per tree branch, each drop symbolic
    dp = {e.name: sp.Symbol(f"dp_{e.name}", real=True) for e in tree}
    gas_symbol = {g: _gas_pressure_symbol(circuit, g) for g in circuit.gases}
    P = {nd.label: node_pressure_symbol(nd) for nd in circuit.nodes}
    equations = [sp.Eq(P[nd.label], gas_symbol[nd.gas]) for nd in circuit.nodes if nd.gas]
    equations += [sp.Eq(P[e.upstream.label] - P[e.downstream.label], dp[e.name]) for e in tree]
    sol = sp.solve(equations, list(P.values()), dict=True)
    if len(sol) != 1:
        raise hc.CircuitError(f"{circuit.source}: the node pressures are not determined")
    at_rest = {d: 0 for d in dp.values()}
    static = {s.suffix: static_force(circuit, s, strut_syms[s.name], p_static) for s in struts}

    def strut_force(pressure, s):
        a = strut_syms[s.name]
        return sp.expand(
            pressure[P[f"1{s.suffix}"]] * a["main_piston_area"]
            - pressure[P[f"3{s.suffix}"]] * a["annular_area"]
            - static[s.suffix]
        )

    spring_of_gas = {s.suffix: strut_force(sol[0], s).subs(at_rest) for s in struts}
    gas = {gas_symbol[g]: p_gas[g] for g in circuit.gases}
    pressures_dp = {label: sol[0][sym].subs(gas) for label, sym in P.items()}
    force_dp = {s.suffix: strut_force({P[k]: v for k, v in pressures_dp.items()}, s) for s in struts}
    spring = {sfx: force_dp[sfx].subs(at_rest) for sfx in suffixes}
    coefficients = {(sfx, e.name): sp.diff(force_dp[sfx], dp[e.name]) for sfx in suffixes for e in tree}
    subs = {dp[k]: drops[k] for k in dp}
    pressures = {k: e.subs(subs) for k, e in pressures_dp.items()}
    if qdot:  # the oil's momentum in the inertant links: I dQ/dt = P_up - P_down - dp(Q), linear in the rates
        balances = [
            pressures[e.upstream.label] - pressures[e.downstream.label] - e.pressure_drop(z) - e.inertance * qdot[z]
            for e in links
            for z in [link_flows[e.name]]
            if e.inertance is not None
        ]
        solved = sp.solve(balances, list(qdot.values()), dict=True)
        if len(solved) != 1:
            raise hc.CircuitError(f"{circuit.source}: the inertant links' flow rates are not determined")
        rate_of = {s: sp.expand(v) for s, v in solved[0].items()}
        drops = {k: sp.expand(v.subs(rate_of)) for k, v in drops.items()}
        pressures = {k: sp.expand(v.subs(rate_of)) for k, v in pressures.items()}
    components, force = split_force(tree, coefficients, spring, drops, struts)
    residuals, momentum = [], {}
    for e in links:  # a link's drop is the pressures' difference; its law, as a flow of it, the residual
        drops[e.name] = drop = pressures[e.upstream.label] - pressures[e.downstream.label]
        z = link_flows[e.name]
        if e.inertance is not None:  # the oil's momentum: the flow a state, accelerated by what its law leaves
            law_drops[e.name] = e.pressure_drop(z)
            momentum[z] = rate_of[qdot[z]]
            continue
        law_drops[e.name] = drop
        residuals.append(e.link_law(z, drop))
    residuals += [e.law(flows[e.name], implicit[e.name]) for e in tree if e.name in implicit]
    inertial = [e for e in elems if e.inertance is not None]
    all_flows = {**flows, **{e.name: link_flows[e.name] for e in links}}
    label = {g: circuit.gas_label(g) for g in circuit.gases}
    pressures.update({label[g]: p_gas[g] for g in circuit.gases})
    return Network(
        circuit=circuit,
        elements=elems,
        suffixes=suffixes,
        flows={e.name: all_flows[e.name] for e in elems},
        pressure_drops={e.name: drops[e.name] for e in elems},
        gas_volume_change={label[g]: dv[g] for g in circuit.gases},
        gas_volume={label[g]: v_static[g] - dv[g] for g in circuit.gases},
        gas_pressure={label[g]: p_gas[g] for g in circuit.gases},
        pressures=pressures,
        force=force,
        spring=spring,
        components=components,
        drop_coefficients=coefficients,
        spring_of_gas=spring_of_gas,
        gas_symbols={label[g]: gas_symbol[g] for g in circuit.gases},
        gas_power=sum((p_gas[g] - p0[g]) * area[g] * ydot[g] for g in circuit.gases),
        dissipation=sum(law_drops[e.name] * all_flows[e.name] for e in elems),
        energy=energy,
        heat_flow=heat,
        kinetic_power=sum(((drops[e.name] - law_drops[e.name]) * all_flows[e.name] for e in inertial), sp.S.Zero),
        kinetic_energy=sum((e.inertance * all_flows[e.name] ** 2 / 2 for e in inertial), sp.S.Zero),
        accelerations=tuple(a for a in accelerations.values() if any(d.has(a) for d in drops.values())),
        static_pressure=p_static,
        static_volume={label[g]: v_static[g] for g in circuit.gases},
        states=states + tuple(momentum),
        rates={**rates, **momentum},
        algebraic=tuple(link_flows[e.name] for e in links if e.inertance is None) + tuple(implicit.values()),
        residuals=tuple(residuals),
        residual_units=tuple(e.link_unit for e in links if e.inertance is None) + tuple("Pa" for _ in implicit),
        tree=tuple(e.name for e in tree),
    )


def _inertial_drop(
    circuit: hc.Circuit,
    e: Element,
    flow: sp.Expr,
    link_flows: dict,
    rates: dict,
    velocities: dict,
    accelerations: dict,
) -> sp.Expr:
    """``I dQ/dt`` of a tree branch with inertance whose flow ``flow`` is the struts' and the inertant links'
    (``sum c_i v_i + sum e_l Q_l``, constant coefficients): ``I (sum c_i a_i + sum e_l dQ_l/dt)`` with the links'
    rates ``rates`` (symbols, solved with the links' laws); 0 without inertance. Its flow never depends on a link
    without inertance (an algebraic unknown, whose rate the model has not): the spanning tree is the greedy one of
    the branches ranked inertant last (:func:`_solve`), so a link's fundamental loop holds no tree branch ranked above
    it."""
    if e.inertance is None:
        return sp.S.Zero
    assert not flow.free_symbols & (set(link_flows.values()) - set(rates)), f"{circuit.source}: {e.name}'s flow"
    pistons = sum(sp.diff(flow, velocities[sfx]) * a for sfx, a in accelerations.items())
    return e.inertance * (pistons + sum(sp.diff(flow, q) * rate for q, rate in rates.items()))


def static_force(circuit: hc.Circuit, strut: hc.Strut, a: dict, p_static: dict) -> sp.Expr:
    """The absolute force ``strut`` carries at rest, ``p_1 A_1 - p_3 A_3`` with its chambers' static pressures
    (``P_40 A_e`` where both are ``P_40``, eq 2.6)."""
    regions = region_of(circuit)
    p1, p3 = (p_static[regions[f"{strut.name}.{c}"].name] for c in ("1", "3"))
    if p1 == p3:
        return p1 * (a["main_piston_area"] - a["annular_area"])
    return p1 * a["main_piston_area"] - p3 * a["annular_area"]


def thermal_symbols(label: str) -> tuple[sp.Symbol, sp.Symbol]:
    """``(T_<label>, rho_0_<label>)``: the temperature of the thermal gas ``label`` (a state) and its density at rest
    at the wall temperature (a parameter: its mass over its static volume)."""
    return (
        declare(f"T_{label}", thermo.TEMPERATURE, "K", f"temperature of gas {label}", positive=True),
        declare(f"rho_0_{label}", thermo.DENSITY, "kg/m^3", f"density of gas {label} at rest, at T_w"),
    )


def _thermal_gas(circuit, p0, v_static, dv, rate_of_volume):
    """The thermal gas of every gas volume ``g`` (:mod:`derive.gas`): its mass ``m = rho_0 V_0`` (``rho_0`` the
    density at its static pressure and the wall temperature, a parameter ``rho_0_<label>``), its pressure
    ``p(m / V, T)``, its temperature's rate, the energy ``sum m (u - u_0) + P_0 (V - V_0)`` (zero at rest) and the
    heat flow to the walls. Returns ``(pressures, {T: dT/dt}, energy, heat flow)``."""
    pressures, rates, energy, heat = {}, {}, sp.S.Zero, sp.S.Zero
    for g in circuit.gases:
        T, rho_0 = thermal_symbols(circuit.gas_label(g))
        volume = v_static[g] - dv[g]
        density = rho_0 * v_static[g] / volume
        pressures[g] = thermo.pressure(density, T)
        rates[T] = thermo.temperature_rate(density, T, rate_of_volume[g] / volume)
        mass = rho_0 * v_static[g]
        energy += mass * (thermo.internal_energy(density, T) - thermo.internal_energy(rho_0, thermo.T_w))
        energy -= p0[g] * dv[g]
        heat += thermo.heat_flow(mass, density, T)
    return pressures, rates, energy, heat


def _link_states(circuit, links, link_flows, gas_link):
    """States ``s`` (independent combinations of the volumes the links pass) with their rates, and the part of
    each gas displacement they carry: ``y_g = y_kinematic + (C s)_g`` with ``G = C T``, ``s' = T z``."""
    if not links or gas_link.is_zero_matrix:
        return (), {}, {g: sp.S.Zero for g in circuit.gases}
    basis = gas_link.columnspace()
    C = sp.Matrix.hstack(*basis)
    T = sp.simplify((C.T * C).inv() * C.T * gas_link)
    z = sp.Matrix([link_flows[e.name] for e in links])
    states, rates = [], {}
    for i in range(T.rows):
        row = list(T.row(i))
        nonzero = [j for j, t in enumerate(row) if t != 0]
        name = f"V_{links[nonzero[0]].name}" if len(nonzero) == 1 and row[nonzero[0]] == 1 else f"V_link_{i}"
        s = declare(name, VOLUME, "m^3", "oil volume passed by the circuit's links since rest", real=True)
        states.append(s)
        rates[s] = sp.expand((T.row(i) * z)[0])
    part = C * sp.Matrix(states)
    return tuple(states), rates, {g: sp.expand(part[i]) for i, g in enumerate(circuit.gases)}


def power_balance_residual(model: Network) -> sp.Expr:
    """``sum F_i v_i - (gas power + sum dp Q + the oil's kinetic power)``, which must vanish identically (Tellegen's
    theorem: with links, ``dp`` is the pressures' difference across each branch, the branch's law holding at the
    residuals' roots; an inertant link's flow accelerated by the difference its law leaves)."""
    supplied = sum(model.force[sfx] * velocity(sfx) for sfx in model.suffixes)
    return supplied - model.gas_power - model.dissipation - model.kinetic_power


def power_balance_error(model: Network, samples: int = 4, seed: int = 0) -> float:
    """Largest ``|power_balance_residual| / sum |F_i v_i|`` at ``samples`` random points (positive parameters,
    small motions): the balance checked numerically where sympy cannot merge the gas terms' powers."""
    import random

    residual = power_balance_residual(model)
    supplied = sum(sp.Abs(model.force[sfx] * velocity(sfx)) for sfx in model.suffixes)
    symbols = sorted(residual.free_symbols | supplied.free_symbols, key=lambda s: s.name)
    evaluate = sp.lambdify(symbols, (residual, supplied), modules="math")
    rng, worst = random.Random(seed), 0.0
    small = {*(position(s) for s in model.suffixes), *model.states, *model.algebraic}
    fast = {velocity(s) for s in model.suffixes}
    for _ in range(samples):
        point = [
            rng.uniform(-1e-3, 1e-3) if s in small else rng.uniform(-0.3, 0.3) if s in fast else rng.uniform(0.5, 2.0)
            for s in symbols
        ]
        r, total = evaluate(*point)
        worst = max(worst, abs(r) / total)
    return worst


def stiffness(circuit: hc.Circuit) -> sp.Matrix:
    """Quasi-static stiffness matrix [N/m] at the corners, small motion about rest: at zero frequency no oil
    flows, so each region ``r`` is one gas spring of compliance ``C_r = sum_g V_g / (n_g p_r)`` over its gases
    on the pistons it reaches, ``a_ri`` the oil corner ``i``'s pistons displace into it per unit compression
    (``+A_1`` for chamber 1, ``-A_3`` for the annulus): ``K = sum_r a_r a_r^T / C_r``."""
    strut_syms = {s.name: strut_symbols(circuit, s) for s in circuit.struts}
    p_static, v_static = static_pressures(circuit, strut_syms), static_volumes(circuit)
    corners = circuit.corners
    K = sp.zeros(len(corners), len(corners))
    for r in circuit.regions:
        compliance = sum(v_static[g] / (polytropic_index(circuit, g) * p_static[r.name]) for g in r.gases)
        a = sp.zeros(len(corners), 1)
        for corner, _, sign in r.pistons:
            strut = circuit.strut(corner)
            key = "main_piston_area" if sign > 0 else "annular_area"
            a[corners.index(corner)] += sign * strut_syms[strut.name][key]
        K += a * a.T / compliance
    return K.applyfunc(sp.simplify)
