"""Each constitutive law alone, against independent closed forms."""
import sympy as sp

from derive import laws

p0, v0, v, n, a, cd, rho, mu, L, D, Q = sp.symbols("p0 v0 v n a cd rho mu L D Q", positive=True)


def test_polytropic_law_keeps_p_v_to_the_n():
    # closed form: p V^n = p0 V0^n (polytropic process)
    assert sp.simplify(laws.polytropic_pressure(p0, v0, v, n) * v**n - p0 * v0**n) == 0


def test_polytropic_law_is_boyle_for_n_equal_one():
    # closed form: isothermal ideal gas, p = p0 V0 / V
    assert sp.simplify(laws.polytropic_pressure(p0, v0, v, 1) - p0 * v0 / v) == 0


def test_orifice_flow_is_bernoulli_with_discharge_coefficient():
    # closed form: u = sqrt(2 dp / rho) through the vena contracta, Q = C_d a u (eq 2.8)
    dp = sp.Symbol("dp", positive=True)
    assert sp.simplify(laws.orifice_flow(dp, a, cd, rho) - cd * a * sp.sqrt(2 * dp / rho)) == 0
    assert sp.simplify(laws.orifice_flow(-dp, a, cd, rho) + cd * a * sp.sqrt(2 * dp / rho)) == 0


def test_orifice_pressure_drop_inverts_the_flow_law_in_both_directions():
    # closed form: the inverse of eq 2.8, dp = rho Q |Q| / (2 C_d^2 a^2)
    for dp in (sp.Rational(3, 2) * 10**5, -2 * 10**4):
        q = laws.orifice_flow(dp, a, cd, rho)
        assert sp.simplify(laws.orifice_pressure_drop(q, a, cd, rho) - dp) == 0


def test_pipe_law_is_hagen_poiseuille_in_radius_form():
    # closed form: Q = pi R^4 dp / (8 mu L) with R = D / 2
    R = D / 2
    assert sp.simplify(laws.pipe_pressure_drop(Q, D, L, mu) - 8 * mu * L * Q / (sp.pi * R**4)) == 0
