"""Analyses of a vehicle system: its static states, its linearisation and its modes.

Plain result objects (:class:`Linearisation`, :class:`Mode`) from a :class:`hpmodel.vehicle.VehicleSystem`;
the system itself only states its equations. Cached per system and arguments (equal systems share them):
treat the results as read-only.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from hpmodel import console
from hpmodel import model as hm
from hpmodel.vehicle import VehicleError, VehicleSystem

__all__ = [
    "Linearisation",
    "linearise",
    "Mode",
    "pitch_gradient",
    "roll_frequency",
    "roll_gradient",
    "static_state",
    "steady_inputs",
]


@dataclass(frozen=True)
class Mode:
    """One oscillatory mode of a linearisation: the coordinate it moves most (shares by the states' scales)."""

    coordinate: str
    participation: dict
    frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float


@dataclass(frozen=True)
class Linearisation:
    """``X' = A X + B u`` about a state, ``u`` ordered as :func:`steady_inputs`, and its modes by frequency."""

    A: np.ndarray
    B: np.ndarray
    modes: tuple[Mode, ...]


def steady_inputs(
    system: VehicleSystem, road: float = 0.0, lateral: float = 0.0, longitudinal: float = 0.0
) -> tuple[float, ...]:
    """The input vector ``u`` of :func:`linearise` for a still road raised by ``road`` [m] under every tyre and steady
    accelerations [m/s^2]: the road under each tyre, their rates, ``a_y`` and, on two axles, ``a_x`` (roll plane:
    ``x_ol, x_or, x_ol', x_or', a_y``)."""
    tyres = len(system.road_names)
    return (road,) * tyres + (0.0,) * tyres + (lateral,) + ((longitudinal,) if system.mechanics.two_axles else ())


def _inputs(system: VehicleSystem) -> ca.SX:
    e = system.expressions["excitation"]
    return ca.vertcat(e["road"], e["a_y"], *((e["a_x"],) if system.mechanics.two_axles else ()))


@functools.lru_cache(maxsize=32)
def static_state(
    system: VehicleSystem, road: float = 0.0, lateral: float = 0.0, longitudinal: float = 0.0
) -> np.ndarray:
    """Static state ``X`` of ``system`` under a still road raised by ``road`` [m] under every tyre, a steady
    lateral acceleration ``lateral`` and (two axles) longitudinal acceleration ``longitudinal`` [m/s^2]: ``q' = 0``
    and the root ``q`` of ``q'' = 0`` (Newton from rest),
    e.g. the rolled body about which section 4.3.1's step response oscillates; where the circuit's links move gas,
    also the volumes they have passed, so that no link carries a drop at rest (``T r(q, s, z = 0) = 0``, ``T``
    the links' share of the states' rates; an inertant link's flow, a state, is zero at rest, and its rate, the
    drop its law leaves over its inertance, its ``r``); a thermal gas at rest is at the wall temperature, so that a
    static state under a steady load is the isothermal one. Incompressible struts (a compressible pair's pressures
    settle only through their flows)."""
    if system.compressible:
        raise VehicleError(
            "static_state: for incompressible struts (compressible ones start from their static pressures)"
        )
    e = system.expressions
    states = system.suspension.states
    n = len(system.mechanics.coordinates)
    flows = [2 * n + i for i, s in enumerate(states) if s.startswith("Q_")]  # the inertant links' flows: 0 at rest
    temperatures = [2 * n + i for i, s in enumerate(states) if s.startswith("T_")]
    volumes = [2 * n + i for i, s in enumerate(states) if not s.startswith(("Q_", "T_"))]
    n_s = len(volumes)
    q = ca.SX.sym("q", n + n_s)
    X = ca.SX.zeros(e["X"].numel())
    X[:n] = q[:n]
    wall = system.params.gas.wall_temperature
    for i in temperatures:
        X[i] = wall
    for k, i in enumerate(volumes):
        X[i] = q[n + k]
    subs = [e["X"], e["Z"], _inputs(system), e["P"]]
    at = [
        X,
        ca.DM.zeros(e["Z"].numel()),
        ca.DM(steady_inputs(system, road, lateral, longitudinal)),
        ca.DM(system.free_values),
    ]
    acc = ca.substitute([e["ode"][n : 2 * n]], subs, at)[0]
    equations = [acc / 1e4]
    if n_s:
        rates = e["ode"][volumes]
        r = ca.mtimes(ca.jacobian(rates, e["Z"]), e["alg"])  # s' = T z: constant
        if flows:
            r += ca.mtimes(ca.jacobian(rates, e["X"][flows]), e["ode"][flows])
        equations.append(ca.substitute([r], subs, at)[0])
    solve = ca.rootfinder(
        "equilibrium",
        "newton",
        ca.Function("static_residual", [q], [ca.vertcat(*equations)]),
        {"abstol": 1e-12, "max_iter": 50},
    )
    try:
        root = np.array(console.solve(solve, np.zeros(n + n_s)).full()).ravel()
    except RuntimeError as err:
        raise hm.ModelError(
            f"{system.config.name} ({system.model}): no static equilibrium found under road "
            f"{road} m and {lateral} m/s^2: {err}"
        ) from None
    if not np.all(np.isfinite(root)):
        raise hm.ModelError(f"{system.config.name} ({system.model}): static equilibrium is not finite: {root}")
    out = np.zeros(len(system.states))
    out[:n], out[volumes], out[temperatures] = root[:n], root[n:], wall
    return out


@functools.lru_cache(maxsize=32)
def linearise(system: VehicleSystem, at: tuple | None = None, inputs: tuple | None = None) -> Linearisation:
    """State matrix ``A = df/dX`` and input matrix ``B = df/du`` of ``system`` at its equilibrium (or at the state
    ``at``, a tuple of its states, under the inputs ``inputs``), ``u`` ordered as :func:`steady_inputs`, with the
    modes' frequencies and damping ratios. About a deflected state (the rolled body under a steady lateral
    acceleration) the gas springs are no longer symmetric and the modes differ from those at rest.

    Algebraic variables (the damping valve's drops, a circuit's link flows) are eliminated
    (``dZ/dX = -g_Z^-1 g_X``), at the values consistent with the state (Newton on their residuals).
    """
    e = system.expressions
    u = _inputs(system)
    args = [e["X"], e["Z"], u, e["P"]]
    jac = ca.Function(
        "linearisation",
        args,
        [
            ca.jacobian(e["ode"], e["X"]),
            ca.jacobian(e["ode"], u),
            ca.jacobian(e["ode"], e["Z"]),
            ca.jacobian(e["alg"], e["X"]),
            ca.jacobian(e["alg"], e["Z"]),
            ca.jacobian(e["alg"], u),
        ],
    )
    X = system.equilibrium if at is None else np.asarray(at, dtype=float)
    m = u.numel()
    U = np.zeros(m) if inputs is None else np.asarray(inputs, dtype=float)
    if X.shape != (len(system.states),) or U.shape != (m,) or not (np.all(np.isfinite(X)) and np.all(np.isfinite(U))):
        raise VehicleError(f"linearise: need a finite state of {len(system.states)} values and {m} inputs")
    Z = np.zeros(len(system.algebraic))
    if system.algebraic and at is not None:
        residual = ca.Function(
            "drops",
            [e["Z"]],
            [ca.substitute([e["alg"]], [e["X"], u, e["P"]], [ca.DM(X), ca.DM(U), ca.DM(system.free_values)])[0]],
        )
        Z = np.array(console.solve(ca.rootfinder("drops", "newton", residual), Z).full()).ravel()
    fx, fu, fz, gx, gz, gu = (np.array(m.full()) for m in jac(X, Z, U, system.free_values))
    if system.algebraic:
        fx = fx - fz @ np.linalg.solve(gz, gx)
        fu = fu - fz @ np.linalg.solve(gz, gu)
    if not (np.all(np.isfinite(fx)) and np.all(np.isfinite(fu))):
        raise hm.ModelError(
            f"{system.config.name} ({system.model}): the linearisation is not finite at this state: "
            "it lies outside the model's domain (a gas volume at or below zero)"
        )
    eig, vec = np.linalg.eig(fx)
    coordinates = system.mechanics.coordinates
    n = len(coordinates)
    modes = []
    for lam, shape in zip(eig, vec.T):
        if lam.imag <= 0:
            continue
        share = np.abs(shape[:n]) / np.array(system.mechanics.scale[:n]) + 1e-300
        share = share / share.sum()
        modes.append(
            Mode(
                coordinates[int(np.argmax(share))],
                dict(zip(coordinates, share.tolist())),
                abs(lam) / (2 * math.pi),
                lam.imag / (2 * math.pi),
                -lam.real / abs(lam),
            )
        )
    return Linearisation(fx, fu, tuple(sorted(modes, key=lambda m: m.frequency_hz)))


def roll_gradient(system: VehicleSystem, lateral: float = 1.0) -> float:
    """Steady sprung roll per unit lateral acceleration [rad per m/s^2] under ``lateral`` [m/s^2]
    (:func:`static_state`; its magnitude: the sign says only which side rises)."""
    return abs(float(static_state(system, lateral=lateral)[1])) / lateral


def pitch_gradient(system: VehicleSystem, longitudinal: float = -1.0) -> float:
    """Steady body pitch per unit deceleration [rad per m/s^2] under ``longitudinal`` [m/s^2] (braking: negative) of
    a two-axle vehicle (:func:`static_state`; nose down positive)."""
    if not system.mechanics.two_axles:
        raise VehicleError(f"pitch_gradient: the {system.vehicle} vehicle does not pitch")
    phi = float(static_state(system, longitudinal=longitudinal)[system.mechanics.coordinates.index("phi_s")])
    return phi / -longitudinal


def roll_frequency(system: VehicleSystem, at: tuple | None = None, inputs: tuple | None = None) -> float:
    """Undamped frequency [Hz] of the mode in which the sprung mass rolls most (linearised at rest, or at the
    state ``at`` under ``inputs``: :func:`linearise`)."""
    return max(linearise(system, at, inputs).modes, key=lambda m: m.participation["theta_s"]).frequency_hz
