"""Aerated oil: one density law, its bulk modulus by differentiation (beyond the thesis).

The thesis takes the oil's bulk modulus ``E`` as constant (section 2.4.3). Real oil carries
undissolved air, whose volume grows steeply as the pressure falls, and it cannot stay below its
vapour pressure. The mixture model used here is the one of the hydraulic simulation tools
(MathWorks Simscape Fluids, *Isothermal Liquid Properties (IL)*, "entrained air"): a unit mass of
mixture holds liquid of constant bulk modulus ``E`` and air of volume fraction ``alpha_0`` at the
reference (atmospheric) pressure ``P_a``,

``V(p) = (1 - alpha_0) exp(-(p - P_a) / E) + alpha_0 ((P_a - p_v) / (p - p_v))^(1 / n_a)``,

the air compressed polytropically (``n_a = 1``: isothermal, the tools' default) with its pressure
counted above the vapour pressure ``p_v``: the gas phase of a bubble is vapour at ``p_v`` plus air,
so the air's volume grows without bound as ``p -> p_v`` and the pressure cannot reach the floor.
The density is ``rho(p) = (rho (1 - alpha_0) + rho_a alpha_0) / V(p)``; the effective bulk modulus
``beta(p) = rho / (d rho / d p)`` is obtained from it by differentiation, not written by hand. With
``alpha_0 = 0`` it is ``E`` exactly; near the floor ``beta -> n_a (p - p_v)``.
"""

from __future__ import annotations

import functools

import sympy as sp

from derive.symbols import E, P_a, P_oil, alpha_0, n_a, p_v, rho, rho_a


def density(p=P_oil):
    """Mixture density [kg/m^3] at absolute pressure ``p`` (module docstring)."""
    volume = (1 - alpha_0) * sp.exp(-(p - P_a) / E) + alpha_0 * ((P_a - p_v) / (p - p_v)) ** (1 / n_a)
    return (rho * (1 - alpha_0) + rho_a * alpha_0) / volume


@functools.lru_cache(maxsize=None)
def _bulk_modulus() -> sp.Expr:
    rho_p = density(P_oil)
    return sp.simplify(rho_p / sp.diff(rho_p, P_oil))


def bulk_modulus(p=P_oil):
    """Effective bulk modulus [Pa] ``rho / (d rho / d p)`` of :func:`density` at ``p`` (simplified once, at
    ``P_oil``)."""
    return _bulk_modulus().xreplace({P_oil: p})
