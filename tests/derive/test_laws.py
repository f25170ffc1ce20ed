"""Each constitutive law alone, against independent closed forms."""

import pytest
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


def test_regularised_root_is_odd_smooth_and_close_to_the_exact_root():
    from derive.laws import regularised_root

    dp, eps = sp.symbols("dp eps", positive=True)
    f = regularised_root(dp, eps)
    assert sp.simplify(regularised_root(-dp, eps) + f) == 0  # odd
    assert sp.limit(sp.diff(f, dp), dp, 0) == 1 / sp.sqrt(eps)  # finite slope at zero
    # closed form: at dp = 10 eps the relative error is 1 - 10 / (101^(1/4) sqrt(10)) = 0.248 %,
    # within the stated bound eps^2 / (4 dp^2) = 0.25 %
    ratio = float((f / sp.sqrt(dp)).subs({dp: 10, eps: 1}))
    assert 1 - ratio == pytest.approx(1 - 10 / (101**0.25 * 10**0.5), rel=1e-12)
    assert 1 - ratio < 0.0025


def test_seal_friction_is_a_regularised_coulomb_law():
    from derive.laws import seal_friction

    v, w, fc = sp.symbols("v w F_c", positive=True)
    assert sp.limit(seal_friction(v, fc, w), w, 0) == fc  # F_c sgn(v) as w -> 0
    assert sp.simplify(seal_friction(-v, fc, w) + seal_friction(v, fc, w)) == 0
