"""Derived against printed: the comparisons behind the errata report.

Every printed equation of :mod:`derive.published` is held against its derived
counterpart (after writing ``A_e = A_1 - A_3`` and ``|u| = u sgn(u)``). Printed
equations that carry ``N_u`` are compared with ``N_u`` times the per-strut derived
quantity.

Verdicts come from a numeric zero test (:func:`is_zero`): the difference evaluated in
30-digit arithmetic at seeded random points around the thesis parameters, zero where it
vanishes against the size of both sides at every point. ``simplify`` is used only to
display a difference, within a size budget, and the shortest of the difference as formed,
``cancel(together(...))`` and (within the budget) ``simplify`` is shown. Limits are taken
by substitution; an infinite one (``D -> oo``, ``E -> oo``) by a small parameter
``eps = 1/D`` evaluated at ``1e-40``.

Each entry records the verdict, the symbolic difference, its size at
the thesis parameters, and evidence: the dimensional check of the printed
equation (by :mod:`derive.dimensions`), for strut forces the power balance
``sum F_i v_i - (gas power + sum dp Q)`` of the printed forces, the difference
in limiting cases (pure vertical or roll motion, type-I struts, ``P_a -> 0``,
``D -> oo``, ``E -> oo``), and printed-against-printed consistency checks.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

import sympy as sp

from derive import closed_form, compressible, dimensions, laws, published, struts, vehicle
from derive.cache import ShownStore
from derive.symbols import (
    A_1,
    A_3,
    A_FP,
    P_4,
    P_40,
    P_C,
    V_40,
    V_C,
    A_e,
    C_d,
    D,
    D_v,
    E,
    J,
    K_v,
    L_p,
    L_s,
    N_u,
    P_1l,
    P_a,
    P_ch,
    P_cl,
    Q,
    by_name,
    d_v,
    dp,
    dx_dtheta,
    mu,
    omega,
    rho,
    theta,
    v,
    v_l,
    v_r,
    x,
    x_0,
    x_l,
    x_r,
)
from hpmodel import configs
from hpmodel.params import Parameters

A_FP_OF = {"I": A_1 - A_3, "II": A_1}

LIMITS = {
    "pure vertical": {x_l: x, x_r: x, v_l: v, v_r: v},
    "pure roll": {x_l: -L_s * theta, x_r: L_s * theta, v_l: -L_s * omega, v_r: L_s * omega},
    "type I (A_FP = A_e)": {A_FP: A_1 - A_3},
    "P_a -> 0": {P_a: 0},
    "D -> oo (no pipe)": {D: sp.oo},
    "E -> oo (incompressible)": {E: sp.oo},
    "heave x -> 0": {x: 0, dx_dtheta: 0},
    "one pipe (J = 1)": {J: 1},
    "valve fully open (D_v = D)": {D_v: D},
    "strut at rest position (x_l = 0)": {x_l: 0},
    "no friction, no piston weight, no piston stop": {
        by_name("F_c"): 0,
        by_name("m_f"): 0,
        by_name("k_f"): 0,
        by_name("c_f"): 0,
    },
    # a symmetric vehicle whose unsprung mass only rolls: no bounce force may result
    "unsprung roll only": {
        **{q: 0 for q in vehicle.COORDINATES[:3] + vehicle.VELOCITIES[:3]},
        **{r: 0 for r in vehicle.ROAD + vehicle.SIDE_FORCES},
    },
    # a still vehicle lifted evenly by the road: no roll moment may result
    "in-phase road input only": {
        **{q: 0 for q in vehicle.COORDINATES + vehicle.VELOCITIES},
        vehicle.SIDE_FORCES[0]: 0,
        vehicle.SIDE_FORCES[1]: 0,
        vehicle.ROAD[1]: vehicle.ROAD[0],
        vehicle.ROAD[3]: vehicle.ROAD[2],
    },
    # opposite strut forces: their moment on the unsprung mass must oppose the one on the sprung mass
    "opposite side forces only": {
        **{q: 0 for q in vehicle.COORDINATES + vehicle.VELOCITIES},
        **{r: 0 for r in vehicle.ROAD},
        vehicle.SIDE_FORCES[1]: -vehicle.SIDE_FORCES[0],
    },
    # the roll-centre axis with the roll centre and the unsprung cg on the ground and no arm: the cg axis
    "roll centre at the cg (h_2 = h_r = h_u = 0)": {by_name("h_2"): 0, by_name("h_r"): 0, by_name("h_u"): 0},
}

#: eqs 2.95-2.96 measure the heave x as extension (their gas volume grows with x)
EXTENSION_X = {x: -x, dx_dtheta: -dx_dtheta}

#: state at which sizes are evaluated: mixed motion, so that sign laws differ
STATE = {
    "Q": 1e-4,
    "D_v": 0.01,
    "dp": 3e6,
    "P_cl": 1e6,
    "P_ch": 5e6,
    "d_v": 0.003,
    "K_v": 2.0,
    "x_l": 0.02,
    "x_r": -0.01,
    "v_l": 0.05,
    "v_r": 0.5,
    "x": 0.02,
    "v": 0.3,
    "theta": 0.02,
    "omega": 0.3,
    "dx_dtheta": 0.0,
}


def _closing_range(opening):
    """The branch of a valve law between ``P_cl`` and ``P_ch``, for a positive drop."""
    return opening.args[1][0].subs(sp.Abs(dp), dp)


@dataclass
class Comparison:
    """One printed equation held against its derived counterpart."""

    equation: str
    configs: str
    quantity: str
    derived: sp.Expr
    strut_type: str = "I"
    printed_subs: dict = field(default_factory=dict)
    limits: tuple[str, ...] = ()
    power_pair: tuple[str, str] | None = None
    consistency: tuple[tuple[str, sp.Expr, str], ...] = ()


def canonical(expr) -> sp.Expr:
    """Canonical form in which equal laws compare equal.

    ``A_1`` is written ``A_e + A_3`` (so that ``|A_e v| = A_e |v|``),
    ``sgn(u)`` is written ``|u|/u``, and each ``|u|`` becomes a positive atom,
    which keeps ``simplify`` from splitting the result into cases.
    """
    expr = sp.sympify(expr).subs(A_1, A_e + A_3)
    expr = expr.replace(sp.sign, lambda u: sp.Abs(sp.expand(u)) / u)
    expr = expr.replace(sp.Abs, lambda u: sp.Abs(sp.expand(u)))
    return expr.replace(sp.Abs, _abs_atom)


#: the positive atoms of :func:`canonical` and the expression whose magnitude each stands for
ABS_ATOMS: dict[sp.Symbol, sp.Expr] = {}


def _abs_atom(u) -> sp.Symbol:
    atom = sp.Symbol(f"|{u}|", positive=True)
    ABS_ATOMS[atom] = u
    return atom


def difference(a, b) -> sp.Expr:
    """``a - b`` after :func:`canonical` (not simplified: see :func:`shown`)."""
    return canonical(a) - canonical(b)


#: the numeric zero test: digits, points, seed, and the relative size below which a value is zero
DIGITS, POINTS, SEED, ZERO = 30, 16, 20181, 1e-18
#: largest operation count whose difference ``simplify`` may try to shorten for display
SIMPLIFY_BUDGET = 150
#: the small parameter of an infinite limit
EPSILON = sp.Float("1e-40", 60)


def _points(symbols, strut_type: str) -> list[dict]:
    """Seeded random points around the thesis values (each symbol times a factor in [0.7, 1.3]; symbols
    without a thesis value: in [0.7, 1.3]; signed symbols - motions, flows, drops - over four decades,
    1e-3 to 10 times their thesis size, with a random sign, so that laws that differ only in another
    sign pattern or where one motion outgrows another, ``(A_1 v_r - A_3 v_l)^2 sgn(v_r)`` against
    ``(A_1 v_r - A_3 v_l) |A_1 v_r - A_3 v_l|``, are told apart); the atoms ``|u|`` of
    :func:`canonical` take the magnitude of their ``u`` at the point."""
    base = thesis_values(strut_type)
    rng = random.Random(SEED)
    atoms = [q for q in symbols if q in ABS_ATOMS]
    plain = set(symbols) - set(atoms)
    for a in atoms:
        plain |= ABS_ATOMS[a].free_symbols
    plain = sorted(plain, key=lambda q: q.name)
    points = []
    for _ in range(POINTS):
        point = {
            q: sp.Float(
                (base.get(q) or 1.0) * rng.uniform(0.7, 1.3)
                if q.is_positive or q.is_nonnegative
                else abs(base.get(q) or 1.0) * 10 ** rng.uniform(-3, 1) * rng.choice((-1, 1)),
                DIGITS,
            )
            for q in plain
        }
        point.update({a: abs(sp.N(ABS_ATOMS[a].xreplace(point), DIGITS)) for a in atoms})
        points.append(point)
    return points


def _value(expr, point, digits=DIGITS):
    return sp.N(expr.xreplace(point), digits)


def is_zero(expr, strut_type: str = "I", scale=None) -> bool:
    """Whether ``expr`` vanishes identically, by the numeric zero test (module docstring): at every
    point ``|expr| <= ZERO (|scale| + 1)`` with ``scale`` the size of what was subtracted (default
    ``expr``'s own terms)."""
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    reference = scale if scale is not None else sp.Add(*[abs(t) for t in sp.Add.make_args(expr)])
    reference = sp.sympify(reference)
    for point in _points(expr.free_symbols | reference.free_symbols, strut_type):
        value, size = _value(expr, point), _value(reference, point)
        if not (value.is_number and size.is_number):
            return False
        if abs(complex(value)) > ZERO * (abs(complex(size)) + 1):
            return False
    return True


def shown(expr) -> sp.Expr:
    """The shortest form of ``expr`` for display: as formed, ``cancel(together(...))`` and, within
    :data:`SIMPLIFY_BUDGET` operations, ``simplify``."""
    expr = sp.sympify(expr)
    candidates = [expr, sp.cancel(sp.together(expr))]
    if sp.count_ops(expr) <= SIMPLIFY_BUDGET:
        candidates.append(sp.simplify(expr))
    return min(candidates, key=lambda e: (len(str(e)), str(e)))


def _limit(expr, substitution: dict) -> sp.Expr:
    """``expr`` in the limit ``substitution``; an infinite value by ``1/eps`` at :data:`EPSILON`."""
    finite = {k: value for k, value in substitution.items() if value is not sp.oo}
    out = expr.subs(finite)
    for k, value in substitution.items():
        if value is sp.oo:
            out = out.subs(k, 1 / EPSILON)
    return out


def _scaled(printed, derived):
    return N_u * derived if printed.has(N_u) else derived


def _damping(layout, side):
    m = struts.derive(layout)
    return m.force[side] - m.spring[side]


def _printed_roll_moment(layout):
    """Roll damping moment of the printed forces of ``layout`` in pure roll, per track."""
    f = published.forces(layout)
    damping = {s: N_u * (f["force"][s] - f["spring"][s]) for s in struts.SIDES}
    return struts.roll(L_s * (damping["r"] - damping["l"]), omega)


def _roll_force(layout):
    """Derived damping force of the left strut with ``v_l = v - L_s omega``, ``v_r = v + L_s omega``."""
    return _damping(layout, "l").subs({v_l: v - L_s * omega, v_r: v + L_s * omega})


def _chamber_1_rate():
    """Derived dP_1l/dt of IC-I with the flows written as eq 2.33's symbols, pipe volume left out."""
    from derive.symbols import Q_1l3r, Q_12l

    m = compressible.derive(struts.circuit("cross_13"))
    rate = m.rates[P_1l]
    flows = {m.flows["orifice_12_l"]: Q_12l, m.flows["pipe_1l_3r"]: Q_1l3r}
    return rate.subs(flows).subs(L_p, 0)


def _piston_balance():
    """Derived ``m_f y''`` of the left type-I floating piston (regularised friction, weight left out)."""
    from derive.symbols import m_f, yd_l

    return (m_f * compressible.derive(struts.circuit("cross_13")).rates[yd_l]).subs(A_FP, A_1 - A_3)


def comparisons() -> list[Comparison]:
    """Every comparison of the errata report, in equation order."""
    m = {lay: struts.derive(lay) for lay in struts.LAYOUTS}
    cf = {lay: closed_form.derived(lay) for lay in struts.LAYOUTS}
    eq = published.EQUATIONS
    uc, ic = cf["unconnected"], cf["cross_13"]
    vc = ic["charge_volume"]
    pc = ic["charge_pressure"]
    force_limits = ("pure vertical", "pure roll", "D -> oo (no pipe)")
    generalised = vehicle.generalised_forces()
    q_s, th_s, q_u, th_u = vehicle.COORDINATES
    # the roll-centre axis (issue 11): the printed m_q q'' = Q_q with the rest of M q'' moved right
    centre = {
        q: f + vehicle.inertia_moments("roll_centre")[q] for q, f in vehicle.generalised_forces("roll_centre").items()
    }
    axis_limit = ("roll centre at the cg (h_2 = h_r = h_u = 0)",)
    out = [
        Comparison("2.1", "vehicle", "sprung bounce: generalised force", generalised[q_s]),
        Comparison("2.2", "vehicle", "sprung roll: generalised moment", generalised[th_s]),
        Comparison(
            "2.3", "vehicle", "unsprung bounce: generalised force", generalised[q_u], limits=("unsprung roll only",)
        ),
        Comparison(
            "2.4",
            "vehicle",
            "unsprung roll: generalised moment",
            generalised[th_u],
            limits=("in-phase road input only", "unsprung roll only", "opposite side forces only"),
        ),
        Comparison("2.5", "vehicle", "lateral-acceleration roll moment", vehicle.roll_moment()),
        Comparison(
            "2.2", "vehicle, roll-centre axis", "sprung roll about the roll centre", centre[th_s], limits=axis_limit
        ),
        Comparison(
            "2.4",
            "vehicle, roll-centre axis",
            "unsprung roll carrying the roll centre",
            centre[th_u],
            limits=axis_limit + ("opposite side forces only",),
        ),
        Comparison(
            "2.35",
            "IC-I, IC-II (compressible)",
            "pressure rate of chamber 1 (no pipe volume)",
            _chamber_1_rate(),
            limits=("strut at rest position (x_l = 0)",),
        ),
        Comparison(
            "2.40",
            "type I (compressible)",
            "floating-piston force balance",
            _piston_balance(),
            printed_subs={
                P_4: compressible.derive(struts.circuit("cross_13")).gas_pressure["4l"].subs(A_FP, A_1 - A_3)
            },
            limits=("no friction, no piston weight, no piston stop",),
        ),
        Comparison("2.6", "all", "static load of one strut", ic["load"]),
        Comparison("2.10", "UC, type I", "gas pressure", struts.vertical(m["unconnected"].gas_pressure["4l"]), "I"),
        Comparison(
            "2.10",
            "UC, type II",
            "gas pressure",
            struts.vertical(m["unconnected"].gas_pressure["4l"]),
            "II",
            limits=("type I (A_FP = A_e)",),
        ),
    ]
    for t in ("I", "II"):
        out.append(
            Comparison(
                "2.14",
                f"UC, type {t}",
                "strut force",
                m["unconnected"].force["l"],
                t,
                limits=("P_a -> 0", "type I (A_FP = A_e)"),
                power_pair=("2.14", "2.14"),
            )
        )
    for number, side in (("2.24", "l"), ("2.25", "r")):
        out.append(
            Comparison(
                number,
                "IC-I, IC-II",
                "strut force",
                m["cross_13"].force[side],
                limits=force_limits + ("P_a -> 0",),
                power_pair=("2.24", "2.25"),
            )
        )
    for number, side in (("2.26", "l"), ("2.27", "r")):
        out.append(
            Comparison(number, "IC-I, IC-II", "gas-spring force", m["cross_13"].spring[side], limits=("P_a -> 0",))
        )
    for comp, numbers in (("FDS", ("2.28", "2.29")), ("FDC", ("2.30", "2.31"))):
        for number, side in zip(numbers, struts.SIDES):
            out.append(
                Comparison(
                    number,
                    "IC-I, IC-II",
                    comp,
                    m["cross_13"].components[(comp, side)],
                    limits=("pure vertical", "pure roll"),
                )
            )
    out.append(
        Comparison("2.32", "IC-I, IC-II", "FDL", m["cross_13"].components[("FDL", "l")], limits=("D -> oo (no pipe)",))
    )
    for number, side in (("2.53", "l"), ("2.54", "r")):
        spring_plus_parts = (
            eq["2.26" if side == "l" else "2.27"].rhs
            + eq["2.55" if side == "l" else "2.56"].rhs
            + N_u * eq["2.57"].rhs.subs({v_l: v_l if side == "l" else v_r})
        )
        out.append(
            Comparison(
                number,
                "IC-IIa",
                "strut force",
                m["cross_23"].force[side],
                limits=force_limits + ("P_a -> 0",),
                power_pair=("2.53", "2.54"),
                consistency=(
                    (
                        "2.26/2.27 + 2.55/2.56 + 2.57",
                        spring_plus_parts,
                        "printed total against the sum of its printed components",
                    ),
                ),
            )
        )
    for number, side in (("2.55", "l"), ("2.56", "r")):
        out.append(Comparison(number, "IC-IIa", "FDS", m["cross_23"].components[("FDS", side)]))
    out.append(
        Comparison("2.57", "IC-IIa", "FDL", m["cross_23"].components[("FDL", "l")], limits=("D -> oo (no pipe)",))
    )
    out += [
        Comparison(
            "2.112",
            "IC, J pipes",
            "pipe pressure drop",
            laws.pipe_pressure_drop(Q, D, L_p, mu, J),
            limits=("one pipe (J = 1)",),
        ),
        Comparison("2.65", "all", "static load of one side", ic["load"]),
        Comparison(
            "2.113",
            "IC with valve",
            "linear valve opening, closing range",
            _closing_range(laws.valve_opening(dp, D, d_v, P_cl, P_ch, "linear")),
        ),
        Comparison(
            "2.114",
            "IC with valve",
            "cosine valve opening, closing range",
            _closing_range(laws.valve_opening(dp, D, d_v, P_cl, P_ch, "cosine", K_v)),
        ),
        Comparison(
            "3.11",
            "IC with valve",
            "pipe and valve pressure drop (Q > 0)",
            (laws.orifice_meter_drop(Q, D_v, D, C_d, rho) + laws.pipe_pressure_drop(Q, D, L_p, mu)).subs(sp.Abs(Q), Q),
            limits=("valve fully open (D_v = D)",),
        ),
        Comparison(
            "2.66",
            "all",
            "charge pressure",
            pc,
            printed_subs={V_C: vc},
            consistency=(
                (
                    "3.2, type II",
                    eq["3.2"].rhs.subs({A_FP: A_1, V_C: V_40 + A_1 * x_0}),
                    "both give P_C; 2.66 shrinks the gas by A_e x_0, 3.2 by A_FP x_0",
                ),
            ),
        ),
        Comparison(
            "2.73",
            "type I",
            "compressible vertical rate",
            closed_form.compressible_vertical_rate(),
            limits=("E -> oo (incompressible)",),
        ),
        Comparison("2.74", "type I", "vertical rate", ic["vertical_rate"]),
        Comparison(
            "2.79",
            "type II, IIa",
            "compressible vertical rate",
            closed_form.compressible_vertical_rate(),
            "II",
            limits=("E -> oo (incompressible)",),
        ),
        Comparison(
            "2.80",
            "type II, IIa",
            "vertical rate",
            ic["vertical_rate"],
            "II",
            limits=("type I (A_FP = A_e)",),
            consistency=(
                (
                    "d/dx of 2.26 (vertical)",
                    sp.diff(struts.vertical(eq["2.26"].rhs), x) / N_u,
                    "the printed IC gas-spring force gives A_e^2, not A_FP A_e",
                ),
            ),
        ),
        Comparison(
            "2.82",
            "IC-I, IC-II",
            "vertical damping force",
            struts.vertical(_damping("cross_13", "l")),
            limits=("D -> oo (no pipe)",),
        ),
        Comparison(
            "2.83",
            "IC-IIa",
            "vertical damping force",
            struts.vertical(_damping("cross_23", "l")),
            limits=("D -> oo (no pipe)",),
        ),
        Comparison("2.84", "UC", "vertical damping force", struts.vertical(_damping("unconnected", "l"))),
        Comparison(
            "2.95",
            "IC",
            "roll stiffness along a heave path x(theta)",
            ic["roll_stiffness_path"],
            printed_subs=EXTENSION_X,
        ),
        Comparison(
            "2.96",
            "UC, type I",
            "roll stiffness along a heave path x(theta)",
            uc["roll_stiffness_path"],
            "I",
            printed_subs=EXTENSION_X,
        ),
        Comparison(
            "2.96",
            "UC, type II",
            "roll stiffness along a heave path x(theta)",
            uc["roll_stiffness_path"],
            "II",
            printed_subs=EXTENSION_X,
            limits=("heave x -> 0", "type I (A_FP = A_e)"),
        ),
        Comparison(
            "2.93",
            "IC-I (static, P_4l = P_40)",
            "compressible static roll stiffness",
            closed_form.compressible_roll_static("cross_13"),
            printed_subs={P_4: P_40},
            limits=("E -> oo (incompressible)",),
        ),
        Comparison(
            "2.94",
            "UC (static, P_4l = P_40)",
            "compressible static roll stiffness",
            closed_form.compressible_roll_static("unconnected"),
            printed_subs={P_4: P_40},
            limits=("E -> oo (incompressible)",),
        ),
        Comparison(
            "2.104",
            "IC-II, IC-IIa (static, P_4l = P_40)",
            "compressible static roll stiffness",
            closed_form.compressible_roll_static("cross_23"),
            printed_subs={P_4: P_40},
            limits=("E -> oo (incompressible)",),
        ),
        Comparison(
            "2.97",
            "IC",
            "static roll stiffness",
            ic["roll_stiffness"].subs({x: 0, theta: 0}),
            consistency=(
                (
                    "2.95 at theta = 0",
                    eq["2.95"].rhs.subs({x: 0, dx_dtheta: 0, theta: 0}),
                    "2.97 is stated to follow from 2.95",
                ),
            ),
        ),
        Comparison("2.98", "UC", "static roll stiffness", uc["roll_stiffness"].subs({x: 0, theta: 0})),
        Comparison(
            "2.107",
            "UC",
            "roll damping moment",
            closed_form.roll_damping_moment(struts.circuit("unconnected"), "derived"),
            consistency=(
                (
                    "moment of the printed forces 2.14",
                    _printed_roll_moment("unconnected") / N_u,
                    "L_s (F_r - F_l) of the printed damping forces in pure roll",
                ),
            ),
        ),
        Comparison(
            "2.108", "IC-I, IC-II", "roll-mode damping force", _roll_force("cross_13"), limits=("D -> oo (no pipe)",)
        ),
        Comparison(
            "2.109",
            "IC-I, IC-II",
            "roll damping moment",
            closed_form.roll_damping_moment(struts.circuit("cross_13"), "derived"),
            consistency=(
                (
                    "moment of the printed forces 2.24/2.25",
                    _printed_roll_moment("cross_13"),
                    "L_s (F_r - F_l) of the printed damping forces in pure roll",
                ),
            ),
            limits=("D -> oo (no pipe)",),
        ),
        Comparison(
            "2.110", "IC-IIa", "roll-mode damping force", _roll_force("cross_23"), limits=("D -> oo (no pipe)",)
        ),
        Comparison(
            "2.111",
            "IC-IIa",
            "roll damping moment",
            closed_form.roll_damping_moment(struts.circuit("cross_23"), "derived"),
            consistency=(
                (
                    "moment of the printed forces 2.53/2.54",
                    _printed_roll_moment("cross_23"),
                    "L_s (F_r - F_l) of the printed damping forces in pure roll",
                ),
            ),
            limits=("D -> oo (no pipe)",),
        ),
        Comparison("3.1", "all", "static gas volume", V_40, printed_subs={V_C: vc, P_C: pc}),
    ]
    for t in ("I", "II"):
        lim = ("type I (A_FP = A_e)",) if t == "II" else ()
        out += [
            Comparison(
                "3.2", f"type {t}", "charge pressure", pc, t, printed_subs={V_C: V_40 + A_FP_OF[t] * x_0}, limits=lim
            ),
            Comparison("3.3", f"type {t}", "static vertical rate", ic["vertical_rate"].subs(x, 0), t, limits=lim),
            Comparison(
                "3.4",
                f"type {t}",
                "static deflection (load / static rate)",
                ic["load"] / ic["vertical_rate"].subs(x, 0),
                t,
                limits=lim + ("P_a -> 0",),
            ),
            Comparison(
                "3.5",
                f"type {t}",
                "natural frequency [Hz]",
                ic["natural_frequency"] / (2 * sp.pi),
                t,
                limits=lim + ("P_a -> 0",),
            ),
        ]
    return out


def _printed(c: Comparison) -> sp.Expr:
    e = published.EQUATIONS[c.equation].rhs.subs(c.printed_subs)
    return e.subs(A_FP, A_FP_OF[c.strut_type])


def _numeric(expr, values) -> float | None:
    expr = sp.sympify(expr)
    atoms = {a: sp.Abs(ABS_ATOMS[a]) for a in expr.free_symbols if a in ABS_ATOMS}
    val = expr.xreplace(atoms).xreplace({q: sp.Float(v, DIGITS) for q, v in values.items()})
    try:
        return float(sp.N(val, DIGITS))
    except (TypeError, ValueError):
        return None


def thesis_values(strut_type: str) -> dict[sp.Symbol, float]:
    """Thesis parameters and state ``STATE`` as a symbol -> value map."""
    name = {"I": "IC-I", "II": "IC-II"}[strut_type]
    p = Parameters()
    vals = configs.parameter_values(configs.get(name), p)
    a_fp = vals["A_FP"]
    p40 = vals["W"] / vals["A_e"] + vals["P_a"]
    v40 = vals["n"] * a_fp * vals["x_0"]
    vals.update({"P_40": p40, "V_40": v40, "P_4": 1.2 * p40, "V_C": v40 + a_fp * vals["x_0"]})
    vals.update(STATE)
    return {by_name(k): v for k, v in vals.items()}


def _power_residual(c: Comparison):
    layout = {"2.14": "unconnected", "2.24": "cross_13", "2.53": "cross_23"}[c.power_pair[0]]
    model = struts.derive(layout)
    printed = published.forces(layout)["force"]
    printed = {s: printed[s].subs(A_FP, A_FP_OF[c.strut_type]) for s in printed}
    supplied = sum(printed[s] * struts.VELOCITY[s] for s in struts.SIDES)
    return canonical(supplied - model.gas_power - model.dissipation).subs(A_FP, A_FP_OF[c.strut_type])


def entry(c: Comparison, store: ShownStore) -> dict:
    """Evaluate comparison ``c`` into one errata entry (JSON-ready), its displayed differences by
    way of ``store``."""

    def display(expr) -> str:
        return store.text(expr, shown, f"SIMPLIFY_BUDGET={SIMPLIFY_BUDGET}")

    printed = _printed(c)
    derived = _scaled(published.EQUATIONS[c.equation].rhs, c.derived)
    diff = difference(printed, derived)
    size = abs(canonical(printed)) + abs(canonical(derived))
    agrees = is_zero(diff, c.strut_type, size)
    values = thesis_values(c.strut_type)
    p_val, d_val = _numeric(printed, values), _numeric(derived, values)
    # identical where the zero test says so; otherwise the 30-digit difference, not one of doubles
    gap = 0.0 if agrees else _numeric(printed - derived, values)
    if gap is not None and p_val is not None and d_val is not None and abs(gap) <= ZERO * (abs(p_val) + abs(d_val)):
        gap = 0.0  # zero to the test's precision at the state
    ok, dim_msg = dimensions.check(published.EQUATIONS[c.equation].rhs, published.EQUATIONS[c.equation].dim)
    evidence = {"dimensions": {"consistent": ok, "detail": dim_msg}}
    if c.power_pair:
        res = _power_residual(c)
        holds = is_zero(res, c.strut_type)
        evidence["power_balance"] = {
            "residual": "0" if holds else display(res),
            "residual_at_thesis_state_w": _numeric(res, values),
            "holds": holds,
        }
    if c.limits:
        evidence["limits"] = {}
        for name in c.limits:
            lim = _limit(diff, LIMITS[name])
            vanishes = is_zero(lim, c.strut_type, _limit(size, LIMITS[name]))
            if vanishes:
                text = "0"
            elif any(v is sp.oo for v in LIMITS[name].values()):
                text = (
                    f"{_numeric(lim, values):.6g} at the thesis state"
                    if _numeric(lim, values) is not None
                    else str(lim)
                )
            else:
                text = display(lim)
            evidence["limits"][name] = {"difference": text, "vanishes": vanishes}
    if c.consistency:
        evidence["consistency"] = []
        for other, expr, note in c.consistency:
            d = difference(printed, expr.subs(A_FP, A_FP_OF[c.strut_type]))
            same = is_zero(d, c.strut_type)
            evidence["consistency"].append(
                {"against": other, "note": note, "difference": "0" if same else display(d), "agrees": same}
            )
    return {
        "equation": c.equation,
        "lhs": published.EQUATIONS[c.equation].lhs,
        "configs": c.configs,
        "quantity": c.quantity,
        "verdict": "agrees" if agrees else "differs",
        "difference": "0" if agrees else display(diff),
        "printed_at_thesis": p_val,
        "derived_at_thesis": d_val,
        "difference_at_thesis": None if p_val is None or d_val is None else gap,
        "relative_difference": (
            None if p_val is None or d_val is None or d_val == 0 or gap is None else gap / abs(d_val)
        ),
        "fixes": list(published.EQUATIONS[c.equation].fixes),
        "evidence": evidence,
    }


def report(store: ShownStore | None = None) -> dict:
    """The whole errata report: entries, transcription fixes, evaluation state; displayed differences
    through ``store`` (:mod:`derive.cache`; default an empty one)."""
    store = store if store is not None else ShownStore(None)
    entries = [entry(c, store) for c in comparisons()]
    return {
        "state": STATE,
        "transcription_fixes": [{"equation": e, "fix": f} for e, f in published.FIXES],
        "entries": entries,
        "summary": {
            "compared": len(entries),
            "agree": sum(e["verdict"] == "agrees" for e in entries),
            "differ": sum(e["verdict"] == "differs" for e in entries),
        },
    }


def _num(value) -> str:
    return "n/a" if value is None else f"{value:.6g}"


def markdown(report: dict) -> str:
    """Render ``report`` as the Markdown errata document."""
    out = [
        "# Errata: the thesis' printed equations against the derived model",
        "",
        "Generated by `python -m derive` from `derive/errata.py`; do not edit. Each printed",
        "equation is held against the model derived from the stated assumptions (continuity,",
        "polytropic gas, orifice and pipe laws, force balance). Values are at the thesis",
        f"parameters and the state {report['state']}.",
        "",
        f"Compared: {report['summary']['compared']}; agree: {report['summary']['agree']}; "
        f"differ: {report['summary']['differ']}.",
        "",
        "## Transcription fixes",
        "",
    ]
    out += [f"- eq {f['equation']}: {f['fix']}" for f in report["transcription_fixes"]]
    out += [
        "",
        "## Summary",
        "",
        "| eq | quantity | configurations | verdict | relative difference | dimensions |",
        "|---|---|---|---|---|---|",
    ]
    for e in report["entries"]:
        dims = (
            "ok" if e["evidence"]["dimensions"]["consistent"] else "**" + e["evidence"]["dimensions"]["detail"] + "**"
        )
        out.append(
            f"| {e['equation']} | {e['quantity']} | {e['configs']} | {e['verdict']} | "
            f"{_num(e['relative_difference'])} | {dims} |"
        )
    for e in report["entries"]:
        ev = e["evidence"]
        out += [
            "",
            f"## eq {e['equation']}: {e['lhs']}, {e['configs']} ({e['verdict']})",
            "",
            f"- printed {_num(e['printed_at_thesis'])}, derived {_num(e['derived_at_thesis'])}, "
            f"difference {_num(e['difference_at_thesis'])}",
            f"- printed minus derived: `{e['difference']}`",
            f"- dimensions of the printed equation: {ev['dimensions']['detail']}",
        ]
        if "power_balance" in ev:
            pb = ev["power_balance"]
            out.append(
                f"- power balance of the printed forces, sum F_i v_i - gas power - sum dp Q: "
                f"`{pb['residual']}` ({_num(pb['residual_at_thesis_state_w'])} W at the state)"
            )
        for name, lim in ev.get("limits", {}).items():
            out.append(f"- limit {name}: difference {'vanishes' if lim['vanishes'] else '`' + lim['difference'] + '`'}")
        for c in ev.get("consistency", []):
            verdict = "agrees" if c["agrees"] else f"differs by `{c['difference']}`"
            out.append(f"- against {c['against']} ({c['note']}): {verdict}")
        out += [f"- transcription fix: {f}" for f in e["fixes"]]
    return "\n".join(out) + "\n"
