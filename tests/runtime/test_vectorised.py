"""The buffered, mapped CasADi call (hpmodel.simulation.vectorised)."""

import casadi as ca
import numpy as np

from hpmodel import simulation
from hpmodel.simulation import vectorised


def _function():
    """f(t, x, z, p) = t * p + sum(x), an input z with no entries (a model without algebraic states)."""
    t, x, z, p = ca.SX.sym("t"), ca.SX.sym("x", 2), ca.SX.sym("z", 0), ca.SX.sym("p")
    return ca.Function("f", [t, x, z, p], [ca.vertcat(t * p + ca.sum1(x), 2 * p)])


def test_mapped_call_matches_pointwise_closed_form_with_empty_input():
    # reference: the closed form t * p + x0 + x1 and 2 p at each point. Bound, an empty array failed at
    # random (its address inside CasADi's work vector, CI of 2026-12-17): repeated calls only give that a
    # chance to show, so test_bind_leaves_empty_arrays_unbound checks the mechanism itself
    f = _function()
    n = vectorised.MAP_CHUNK + 7  # two chunks
    t = np.linspace(0.0, 1.0, n)
    x = np.column_stack([t**2, -t])
    p = np.full((n, 1), 3.0)
    for _ in range(200):
        (out,) = simulation.mapped_call(f, (t, x, np.zeros((n, 0)), p))
    np.testing.assert_allclose(out[:, 0], 3.0 * t + t**2 - t, rtol=0, atol=1e-15)
    np.testing.assert_allclose(out[:, 1], 6.0, rtol=0, atol=0)


def test_bind_leaves_empty_arrays_unbound():
    # an unbound input reads as zeros, an unbound output is skipped: f's second input has no entries
    f = _function()
    buffer, evaluate = f.buffer()
    args = [np.array([2.0]), np.array([1.0, 4.0]), np.zeros(0), np.array([0.5])]
    res = [np.empty(2)]
    vectorised.bind(buffer, args, res)
    evaluate()
    np.testing.assert_array_equal(res[0], [2.0 * 0.5 + 5.0, 1.0])  # closed form t p + x0 + x1, 2 p
