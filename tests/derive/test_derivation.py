"""The derived model in sympy: continuity, power balance, symmetry, closed forms."""

import pytest
import sympy as sp

from derive import closed_form, dimensions, network, published, struts
from derive.symbols import (
    A_1,
    A_3,
    A_12,
    A_13,
    A_FP,
    FORCE,
    P_40,
    V_40,
    C_d,
    D,
    J,
    L_p,
    mu,
    n,
    rho,
    theta,
    v_l,
    v_r,
    x,
    x_l,
    x_r,
)

A_e = A_1 - A_3
R = 128 * mu * L_p / (sp.pi * D**4 * J)  # J pipes in parallel


def _mirror(e):
    return e.subs({x_l: x_r, x_r: x_l, v_l: v_r, v_r: v_l}, simultaneous=True)


@pytest.mark.parametrize(
    "layout, expected",
    [
        # eqs 2.7, 2.9: chamber 3 of a UC strut is fed through the 1-3 orifice, the rest goes to chamber 2
        ("unconnected", {"orifice_12_l": A_e * v_l, "orifice_13_l": A_3 * v_l}),
        # eqs 2.15, 2.21: chamber 3 of the other strut is fed through the pipe
        ("cross_13", {"orifice_12_l": A_1 * v_l - A_3 * v_r, "pipe_1l_3r": A_3 * v_r, "pipe_1r_3l": A_3 * v_l}),
        # eqs 2.49-2.50: chamber 1 exchanges only with chamber 2; chamber 3 with chamber 2 of the other
        ("cross_23", {"orifice_12_l": A_1 * v_l, "pipe_2l_3r": A_3 * v_r, "pipe_2r_3l": A_3 * v_l}),
    ],
)
def test_continuity_flows(layout, expected):
    flows = struts.derive(layout).flows
    for name, q in expected.items():
        assert sp.expand(flows[name] - q) == 0, name


@pytest.mark.parametrize(
    "layout, expected",
    [
        ("unconnected", A_e * x_l),  # sealed strut: gas shrinks by the rod volume (eq 2.11)
        ("cross_13", A_1 * x_l - A_3 * x_r),  # eq 2.21
        ("cross_23", A_1 * x_l - A_3 * x_r),  # eq 2.21 with the 2-3 layout
    ],
)
def test_gas_volume_change(layout, expected):
    assert sp.expand(struts.derive(layout).gas_volume_change["4l"] - expected) == 0


@pytest.mark.parametrize("layout", list(struts.LAYOUTS))
def test_power_balance_holds_identically(layout):
    # sum F_i v_i = gas-spring power + sum over restrictions of dp Q
    assert sp.simplify(network.power_balance_residual(struts.derive(layout))) == 0


@pytest.mark.parametrize("layout", list(struts.LAYOUTS))
def test_dissipation_is_a_sum_of_nonnegative_terms(layout):
    m = struts.derive(layout)
    for r in m.elements:
        for sv in ({v_l: 1, v_r: -2}, {v_l: -1, v_r: 3}, {v_l: 0.5, v_r: 0.5}):
            val = sp.N(
                m.pressure_drops[r.name].subs(sv) * m.flows[r.name].subs(sv),
                subs={
                    A_1: 0.014,
                    A_3: 0.0024,
                    A_12: 6e-5,
                    A_13: 6e-5,
                    C_d: 0.7,
                    rho: 900,
                    mu: 0.08,
                    L_p: 1.5,
                    D: 0.03,
                    J: 2,
                },
            )
            assert float(val) >= 0, r.name


@pytest.mark.parametrize("layout", list(struts.LAYOUTS))
def test_left_right_mirror_symmetry(layout):
    m = struts.derive(layout)
    assert sp.simplify(_mirror(m.force["l"]) - m.force["r"]) == 0


def test_components_add_up_to_the_damping_force():
    for layout in struts.LAYOUTS:
        m = struts.derive(layout)
        for s in struts.SIDES:
            total = m.spring[s] + sum(m.components[(c, s)] for c in ("FDS", "FDC", "FDL"))
            assert sp.simplify(total - m.force[s]) == 0


def test_fdl_is_dissipative_laminar_pipe_force():
    # closed form: the pipe feeding chamber 3 carries A_3 v; its drop R A_3 v acts on A_3 with the
    # sign of the velocity, FDL = + R A_3^2 v (eq 2.32 prints the opposite sign)
    for layout in ("cross_13", "cross_23"):
        fdl = struts.derive(layout).components[("FDL", "l")]
        assert sp.simplify(fdl - R * A_3**2 * v_l) == 0
        assert sp.simplify((published.EQUATIONS["2.32"].rhs + fdl).subs(J, 1)) == 0  # one pipe


@pytest.mark.parametrize("layout", list(struts.LAYOUTS))
def test_derived_forces_are_dimensionally_consistent(layout):
    m = struts.derive(layout)
    for s in struts.SIDES:
        assert dimensions.check(m.force[s], FORCE)[0]


def test_vertical_rate_by_differentiation_equals_eq_2_74():
    # simplify(derived - printed) == 0 for eq 2.74 (type I)
    derived = closed_form.derived("cross_13")["vertical_rate"]
    printed = published.EQUATIONS["2.74"].rhs.subs(published.A_e, A_e)
    assert sp.simplify(derived - printed) == 0


def test_vertical_rate_differs_from_eq_2_80_for_type_ii():
    # continuity: the gas shrinks by A_e x whatever A_FP is, so K_x = n P_40 A_e^2 / V_40 at x = 0
    derived = closed_form.derived("cross_13")["vertical_rate"].subs(x, 0)
    assert sp.simplify(derived - n * P_40 * A_e**2 / V_40) == 0
    printed = published.EQUATIONS["2.80"].rhs.subs({published.A_e: A_e, A_FP: A_1, x: 0})
    assert sp.simplify(derived - printed) != 0


@pytest.mark.parametrize("layout, number", [("cross_13", "2.97"), ("cross_23", "2.97"), ("unconnected", "2.98")])
def test_static_roll_stiffness_equals_printed(layout, number):
    derived = closed_form.derived(layout)["roll_stiffness"].subs({x: 0, theta: 0})
    printed = published.EQUATIONS[number].rhs.subs(published.A_e, A_e)
    assert sp.simplify(derived - printed) == 0


def test_load_capacity_and_natural_frequency_closed_forms():
    d = closed_form.derived("unconnected")
    # eq 2.6: W = (P_40 - P_a) A_e
    assert sp.simplify(d["load"] - published.EQUATIONS["2.6"].rhs.subs(published.A_e, A_e)) == 0
    # sqrt(K g / W) differs from eq 3.5 (which takes W = P_40 A_e) unless P_a = 0
    printed = 2 * sp.pi * published.EQUATIONS["3.5"].rhs.subs(A_FP, A_e)
    assert sp.simplify((d["natural_frequency"] - printed).subs(published.P_a, 0)) == 0
    assert sp.simplify(d["natural_frequency"] - printed) != 0


def test_compressible_rate_tends_to_incompressible_as_bulk_modulus_grows():
    k = closed_form.compressible_vertical_rate()
    incompressible = n * published.P_4 * A_e**2 / (V_40 - A_e * x)
    assert sp.simplify(sp.limit(k, published.E, sp.oo) - incompressible) == 0


def test_errata_verdicts_by_the_numeric_zero_test():
    # verdicts come from the numeric zero test (derive.errata.is_zero), limits by substitution or a small
    # parameter; the two entries the symbolic simplification got wrong are right now
    from generated.errata import REPORT

    entries = {(e["equation"], e["configs"]): e for e in REPORT["entries"]}
    # 61 comparisons of session 4 and the two roll-centre-axis entries of eqs 2.2 and 2.4 (issue 11)
    assert REPORT["summary"] == {"compared": 63, "agree": 22, "differ": 41}
    # eqs 2.26/2.27 carry the constant P_a A_e per strut (N_u struts): exactly that, gone as P_a -> 0
    for eq in ("2.26", "2.27"):
        e = entries[(eq, "IC-I, IC-II")]
        assert sp.simplify(sp.sympify(e["difference"]) - sp.sympify("A_e*N_u*P_a")) == 0
        assert e["evidence"]["limits"]["P_a -> 0"]["vanishes"] is True
    # the E -> oo limits of eqs 2.73/2.79 are evaluated (they came out nan): 2.73 tends to the
    # incompressible rate, 2.79 does not (its type-II rate uses A_FP A_e)
    assert entries[("2.73", "type I")]["evidence"]["limits"]["E -> oo (incompressible)"]["vanishes"] is True
    limit = entries[("2.79", "type II, IIa")]["evidence"]["limits"]["E -> oo (incompressible)"]
    assert limit["vanishes"] is False and "nan" not in limit["difference"]


def test_numeric_zero_test_tells_sign_laws_apart():
    # (A_1 v_r - A_3 v_l)^2 sgn(v_r) and (A_1 v_r - A_3 v_l)|A_1 v_r - A_3 v_l| agree unless A_3 v_l
    # outgrows A_1 v_r (eq 2.29 against the derivation): the zero test must find that region
    from derive import errata
    from derive.symbols import A_1, A_3, v_l, v_r

    u = A_1 * v_r - A_3 * v_l
    assert not errata.is_zero(errata.difference(u**2 * sp.sign(v_r), u * sp.Abs(u)), "I")
    assert errata.is_zero(errata.difference(u * sp.Abs(u), sp.Abs(u) * u), "I")
    assert errata.is_zero(errata.difference(sp.sign(u) * u**2, u * sp.Abs(u)), "I")


def test_shown_store_is_content_addressed(tmp_path):
    # derive.cache: an entry is found only for the same expression, compute code and salt; saving keeps
    # just the entries used, sorted, so the store regenerates to identical bytes
    from derive.cache import ShownStore
    from derive.symbols import A_1, A_3

    path = tmp_path / "shown.json"
    store = ShownStore(path)
    assert store.text(A_1 + A_3, sp.factor) == "A_1 + A_3"
    assert store.text(A_1 * A_3 + A_1, sp.factor) == "A_1*(A_3 + 1)"
    store.save()
    first = path.read_bytes()

    def fail(expr):
        raise AssertionError("recomputed although stored")

    warm = ShownStore(path)
    assert warm.key(A_1 + A_3, fail) != warm.key(A_1 + A_3, sp.factor)  # another compute code
    assert warm.key(A_1 + A_3, sp.factor, "budget=1") != warm.key(A_1 + A_3, sp.factor)
    warm.stored = {warm.key(e, fail): t for e, t in ((A_1 + A_3, "A_1 + A_3"),)}
    assert warm.text(A_1 + A_3, fail) == "A_1 + A_3" and warm.hits == {warm.key(A_1 + A_3, fail)}
    again = ShownStore(path)
    again.text(A_1 * A_3 + A_1, sp.factor)
    again.text(A_1 + A_3, sp.factor)
    again.save()
    assert path.read_bytes() == first and again.hits == set(again.used)
    assert ShownStore(None).stored == {} and ShownStore(tmp_path / "absent.json").stored == {}


def test_committed_store_equals_a_fresh_computation():
    # the committed derive/shown.json holds what derive.errata.shown computes: three entries evaluated
    # with the store and with none give the same report entry (the full check: the slow regeneration
    # test, which runs python -m derive --no-cache)
    from derive import errata
    from derive.cache import ShownStore

    store = ShownStore()
    chosen = [c for c in errata.comparisons() if c.equation in ("2.26", "2.112", "3.11")]
    assert len(chosen) == 3
    for c in chosen:
        warm = errata.entry(c, store)
        assert errata.entry(c, ShownStore(None)) == warm and warm["verdict"] == "differs"
    assert store.hits, "the committed store missed every displayed difference: run python -m derive"
