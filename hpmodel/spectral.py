"""Ride metrics in the frequency domain (issue 24): the response spectra of the statistically linearised vehicle on
an ISO 8608 road, checked against the mean of time-domain runs.

The road (:mod:`hpmodel.excitation`'s model, band-limited as the time-domain roads are): each track's
displacement PSD ``G_d(n) = G_d(n_0) (n / n_0)^-2`` on ISO 8608's band ``0.011 <= n <= 2.83`` cycles/m, driven at
``V`` [m/s], is ``S(f) = G_d(f / V) / V`` [m^2/Hz] (one-sided) on ``0.011 V <= f <= 2.83 V``; the two tracks are
correlated with the coherence ``gamma^2(n)`` of :func:`hpmodel.excitation.road_coherence` and no phase (they share
each sinusoid's phase in the proportion ``gamma``): ``S_lr = gamma S``. On two axles the rear tyres run on the
front ones' tracks ``tau = axles.wheelbase / V`` later (as the time-domain roads do): the rear's transfers enter
multiplied by ``e^(-j 2 pi f tau)``.

The vehicle (:class:`hpmodel.vehicle.VehicleSystem`) is linearised about its static state by **statistical
(Gaussian) linearisation**: its state matrix is the expectation of the Jacobian of its right-hand side over the
Gaussian strut velocities ``v`` of the response, ``A_eq = E[df/dX]``: along the struts' velocities by Stein's
lemma, ``E[df/dv] = E[f v^T] Sigma_v^-1`` (the least-squares linear fit of the nonlinear force over that Gaussian;
the integrand of the value, not of the slope, so that a law with a kink in its slope at rest, the exact orifice's,
is integrated to 0.3 % by 13 points instead of 6 %), in every other direction as the mean Jacobian; both by
Gauss-Hermite quadrature in the space of the strut velocities (two in the roll plane, four on two axles;
:data:`POINTS` per axis, the nodes ``R xi`` with ``R`` a symmetric root of the covariance, ``R R = Sigma``), the
algebraic variables solved at each point. For a turbulent orifice ``F = c v |v|`` it gives
``c_eq = E[2 c |v|] = 2 c sqrt(2 / pi) sigma_v``. The strut velocities' covariance is the response's own: a fixed
point in ``R`` (:func:`fixed_point_residual`), solved by Newton's method from the nominal design's root (that one from
:data:`START` on its diagonal), so that the whole answer is one CasADi function of the design variables with exact
derivatives (:class:`Linearisation`); a sweep (:func:`sweep`) solves its designs' fixed points by Broyden's method
instead, the designs of a step at once over a continuation of its grid.

Each output's PSD is ``H S H^*`` with ``H(f) = C (j 2 pi f I - A)^-1 B_u T + D_u T`` (``T`` the road's
displacement to the inputs: each tyre's road and its rate, ``(x_ol, x_or, x_ol', x_or')`` or the four corners'),
its variance the integral over the band (trapezoid
on :data:`FREQUENCIES` log-spaced points); the accelerations' transfers are scaled by the ISO 2631-1 weightings'
gains (:func:`hpmodel.metrics.gain`), the same weighted variance the filters' states would give. The metrics carry
the names :func:`hpmodel.metrics.of_run` gives a time-domain run: the weighted RMS of the sprung vertical (Wk),
roll (We) and, on two axles, pitch (We) acceleration, the working space (the largest RMS stroke of the sides or
corners, and three RMS strokes over the smaller stop clearance) and the dynamic tyre load ratio (the largest RMS
tyre force about its static load, over that load).

The answer is a linear (Gaussian) one: where the time-domain runs reach a physical limit (a stop, a tyre off the
road, a chamber at its vapour pressure), or where ``3 sigma`` reaches one, the spectral answer is outside its
assumptions, and :func:`ride` says so in ``warnings``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time as clock
from dataclasses import dataclass

import casadi as ca
import numpy as np

from hpmodel import configs, console, excitation, inputs, metrics, simulation, validity, valves
from hpmodel import model as hm
from hpmodel.circuit import FOUR_WHEEL_ORDER
from hpmodel.params import Parameters
from hpmodel.vehicle import VehicleError, VehicleSystem

__all__ = [
    "BROYDEN_ITERATIONS",
    "check",
    "CHECK_CLASSES",
    "CHECK_KEYS",
    "CHECK_SPEEDS",
    "FREQUENCIES",
    "HALVINGS",
    "fixed_point_residual",
    "hermite_grid",
    "Linearisation",
    "lower_triangle",
    "MAX_SWEEP",
    "MEASURED",
    "POINTS",
    "RESIDUAL",
    "raw_outputs",
    "ride",
    "road_spectrum",
    "root_matrix",
    "spectra",
    "SpectralError",
    "SpectralRide",
    "outside",
    "SECONDS_PER_DESIGN",
    "sweep",
    "symmetric_root",
    "SWEEP_CHUNK",
    "SWEEP_LIMIT",
    "sweep_work",
    "START",
    "stationary_metrics",
    "stein_slope",
    "time_domain",
    "TOLERANCE",
    "transfer",
    "WEIGHTED",
]

#: Gauss-Hermite points per strut velocity by the number of struts (their power the nodes in the space of the struts'
#: velocities): 13 in the roll plane (169 nodes: a kinked law's slope, ``E|v|^3``, to 0.3 %), 5 on two axles (625
#: nodes, 2.4 %: the metrics of full-UC on class C at 25 m/s within 1 % of 9 points', in a quarter of 7 points' time)
POINTS = {2: 13, 4: 5}
#: log-spaced frequencies over the road's band (200: the metrics within 1e-4 of 3000's, IC-I and UC with damping
#: valves on class C at 25 m/s; the statistical linearisation's own error is percents)
FREQUENCIES = 200
#: the RMS strut velocity [m/s] the fixed point starts from (uncorrelated struts)
START = 0.1
#: the largest residual of a sweep's fixed point (:func:`fixed_point_residual`) relative to its root's largest entry
#: (of two struts, [m/s]; to its square of four, [m^2/s^2]): where a sweep's Broyden iterations stop and what its
#: rows accept (:func:`_relative`); and Newton's absolute tolerance, of the functions whose derivatives a design
#: takes (by the implicit function theorem, at the root)
RESIDUAL, TOLERANCE = 1e-7, 1e-10
#: Broyden's iterations of a sweep's fixed point at most, and the halvings of a step whose residual is not finite
BROYDEN_ITERATIONS, HALVINGS = 30, 6
#: the shortest time [s] a time-domain run measures after its road has faded in
MEASURED = 4.0
#: the weighted accelerations: output, its ISO 2631-1 weighting and the metric's name (:func:`hpmodel.metrics.of_run`)
WEIGHTED = (
    ("xdd_s", "Wk", "vertical_m_per_s2"),
    ("thetadd_s", "We", "roll_rad_per_s2"),
    ("phidd_s", "We", "pitch_rad_per_s2"),
)


def raw_outputs(system: VehicleSystem) -> tuple[str, ...]:
    """The outputs whose RMS the metrics read, in this order: the weighted accelerations (:data:`WEIGHTED`; pitch
    on two axles), each corner's stroke, tyre force and strut velocity."""
    corners = system.mechanics.corners
    accelerations = tuple(name for name, _, _ in WEIGHTED if name != "phidd_s" or system.mechanics.two_axles)
    return accelerations + tuple(f"{q}{c}" for q in ("x_", "F_t", "v_") for c in corners)


def root_matrix(entries: list | ca.MX, k: int) -> ca.MX | ca.DM:
    """The symmetric ``k x k`` matrix of its lower triangle's ``entries`` by columns (CasADi)."""
    rows = [[None] * k for _ in range(k)]
    index = 0
    for j in range(k):
        for i in range(j, k):
            rows[i][j] = rows[j][i] = entries[index]
            index += 1
    return ca.vertcat(*[ca.horzcat(*row) for row in rows])


def lower_triangle(matrix: ca.MX | ca.DM) -> ca.MX | ca.DM:
    """The lower triangle of a square CasADi matrix by columns (:func:`root_matrix`'s entries)."""
    k = matrix.shape[0]
    return ca.vertcat(*[matrix[i, j] for j in range(k) for i in range(j, k)])


class SpectralError(ValueError):
    """A spectral answer that cannot be given: bad input, an unstable linearisation, no fixed point."""


def road_spectrum(road_class: str, speed: float, track: float, frequencies: np.ndarray) -> np.ndarray:
    """The road's one-sided displacement PSD matrix [m^2/Hz] of the left and right tracks at each of
    ``frequencies`` [Hz] (module docstring), shape ``(len(frequencies), 2, 2)``; zero outside ISO 8608's band."""
    g0 = excitation.ROAD_CLASSES[inputs.choice(road_class, "road class", tuple(excitation.ROAD_CLASSES), SpectralError)]
    speed = inputs.number(speed, "speed", SpectralError, low=0.0, high=100.0, low_open=True, unit="m/s")
    n = np.asarray(frequencies, float) / speed
    low, high = excitation.ROAD_BAND
    psd = np.where((n >= low) & (n <= high), g0 * (n / excitation.ROAD_N0) ** -2 / speed, 0.0)
    gamma = np.sqrt(excitation.road_coherence(road_class, n, track))
    out = np.empty((n.size, 2, 2))
    out[:, 0, 0] = out[:, 1, 1] = psd
    out[:, 0, 1] = out[:, 1, 0] = gamma * psd
    return out


def hermite_grid(points: int = POINTS[2], k: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """The probabilists' Gauss-Hermite rule in ``k`` dimensions: ``points^k`` nodes ``xi`` (shape ``(k, points^k)``)
    of the standard Gaussian and their weights (summing to 1), so that ``E[g(R xi)] = sum w_i g(R xi_i)`` for the
    zero-mean Gaussian of covariance ``R R^T`` (exact for polynomials of degree below ``2 points``)."""
    xi, w = np.polynomial.hermite_e.hermegauss(points)
    w = w / w.sum()
    grid = np.array(np.meshgrid(*[xi] * k, indexing="ij")).reshape(k, -1)
    weights = np.prod(np.array(np.meshgrid(*[w] * k, indexing="ij")).reshape(k, -1), axis=0)
    return grid, weights


def symmetric_root(covariance: np.ndarray | ca.MX) -> tuple:
    """The symmetric square root ``R`` of a 2 x 2 covariance (``R R = Sigma``, ``R = R^T``) in closed form,
    ``R = (Sigma + s I) / t`` with ``s = sqrt(det Sigma)``, ``t = sqrt(tr Sigma + 2 s)``; numpy or CasADi. The
    symmetric root keeps the nodes ``R xi`` of a mirror-symmetric covariance mirror-symmetric (a triangular root
    would not)."""
    a, b, c = covariance[0, 0], covariance[1, 0], covariance[1, 1]
    root_det = (a * c - b * b) ** 0.5
    t = (a + c + 2 * root_det) ** 0.5
    return (a + root_det) / t, b / t, (c + root_det) / t


def fixed_point_residual(root: ca.MX, covariance: ca.MX) -> ca.MX:
    """The fixed point's residual (its lower triangle by columns, :func:`lower_triangle`) between the symmetric
    ``root`` the nodes were placed at and the ``covariance`` of the response it gives: of two struts the closed-form
    root's, ``root(Sigma) - R`` [m/s] (:func:`symmetric_root`: the principal root by construction; Ipopt's
    simultaneous design converges with it where the quadratic form below took more than 50 iterations on the
    benchmark's 3-variable design); of more, where no closed form exists, ``R R - Sigma`` [m^2/s^2] (any symmetric
    root solves it: :meth:`Linearisation.definite` keeps a design's root the principal one)."""
    if root.shape[0] == 2:
        return ca.vertcat(*symmetric_root(covariance)) - lower_triangle(root)
    return lower_triangle(root @ root - covariance)


def stein_slope(values: np.ndarray, xi: np.ndarray, weights: np.ndarray, root: np.ndarray) -> np.ndarray:
    """``E[g(v) v^T] Sigma^-1 = E[g(R xi) xi^T] R^-1``: the statistical slope ``E[dg/dv]`` of a function of a
    zero-mean Gaussian ``v = R xi`` (Stein's lemma) from its ``values`` at the nodes of :func:`hermite_grid` (one
    column per node), shape ``(outputs, k)``."""
    return np.linalg.solve(np.asarray(root).T, (np.asarray(values) * weights) @ np.asarray(xi).T).T


def transfer(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, frequencies: np.ndarray) -> np.ndarray:
    """``H(f) = C (j 2 pi f I - A)^-1 B + D`` of ``x' = A x + B u, y = C x + D u`` at each of ``frequencies`` [Hz],
    shape ``(len(frequencies), outputs, inputs)``."""
    w = 2j * math.pi * np.asarray(frequencies, float)
    solved = np.linalg.solve(w[:, None, None] * np.eye(A.shape[0]) - A, np.broadcast_to(B, (w.size, *B.shape)))
    return C @ solved + D


def spectra(H: np.ndarray, spectrum: np.ndarray) -> np.ndarray:
    """The one-sided cross spectral density matrix ``H S H^*`` of the outputs of ``H`` (:func:`transfer`) driven by
    inputs of PSD matrix ``spectrum`` (one per frequency), shape ``(frequencies, outputs, outputs)``."""
    return np.einsum("fik,fkl,fjl->fij", H, spectrum, np.conj(H))


@dataclass(frozen=True)
class SpectralRide:
    """The spectral ride metrics of one design on one road (:func:`ride`)."""

    metrics: dict
    strut_velocity_rms_m_per_s: tuple[float, float]
    #: Newton iterations of the fixed point
    iterations: int
    warnings: tuple[str, ...]


class Linearisation:
    """The statistically linearised vehicle on one road as CasADi functions of the design (module docstring).

    The unknown of the fixed point is the symmetric root ``R`` of the struts' velocities' covariance, its lower
    triangle by columns (roll plane ``(R_ll, R_lr, R_rr)``; two axles the ten entries of the four corners'):
    :attr:`residual` ``(R, P) ->`` :func:`fixed_point_residual` of ``R`` and ``Sigma(R)``, the response's covariance
    of the vehicle linearised at ``R``; :attr:`solver` its Newton rootfinder (the derivatives of its root in ``P``
    by the implicit function theorem: exact); :attr:`response` ``(R, P) ->`` the RMS of each of :attr:`outputs` and
    the state matrix; :attr:`function` ``P -> (rms, A, R)``, all of it one function of the design variables ``P``
    (the system's ``free``) with exact first and second derivatives; :meth:`screening` ``(R, P) -> (residual, rms,
    A)`` a sweep's evaluation at an iterate of its own (Broyden's) fixed-point iterations (:func:`sweep`). The ride
    filters are applied to the accelerations' spectra by their gains (:func:`hpmodel.metrics.gain`): the same weighted
    RMS as the filters' states would give, without them in the state matrix."""

    def __init__(self, system: VehicleSystem, road_class: str, speed: float, points: int | None = None):
        inputs.choice(road_class, "road class", tuple(excitation.ROAD_CLASSES), SpectralError)
        inputs.number(speed, "speed", SpectralError, low=0.0, high=100.0, low_open=True, unit="m/s")
        corners = system.mechanics.corners
        points = POINTS[len(corners)] if points is None else points
        inputs.integer(points, "points", SpectralError, low=3, high=41)
        if system.vehicle == "pitch-plane":
            raise SpectralError(
                f"{system.config.name}: the pitch plane moves each axle's left and right struts together, so their "
                "velocities' covariance is singular and the statistical linearisation has no slope across them: use "
                "the full vehicle (its pitch among the metrics)"
            )
        if system.compressible:
            raise SpectralError(
                f"{system.config.name}: the spectral answer is for incompressible struts: it linearises the vehicle "
                "statistically along the struts' velocities, and with compressible oil the orifices' flows follow "
                "the chambers' pressures instead (use the time domain: hpmodel ride --seeds N, without --spectral "
                "or --sweep)"
            )
        self.system = dataclasses.replace(system, ride_filters=False)
        #: the RMS outputs, in this order (:func:`raw_outputs`)
        self.outputs = raw_outputs(self.system)
        #: the struts, the dimension of their velocities' Gaussian
        self.struts = len(corners)
        e = self.system.expressions
        missing = [k for k in self.outputs if k not in e["outputs"]]
        if missing:
            raise SpectralError(f"the vehicle has no output {', '.join(missing)}")
        k = self.struts
        P = ca.MX.sym("P", e["P"].numel())
        R = ca.MX.sym("R", k * (k + 1) // 2)
        root = root_matrix(R, k)
        A, B, C, D = self._linear(root, P, points)
        velocities = [self.outputs.index(f"v_{c}") for c in corners]
        velocity = self._covariance(A, B, C[velocities, :], D[velocities, :], road_class, speed, (1.0,) * k)
        self.residual = ca.Function("spectral_residual", [R, P], [fixed_point_residual(root, velocity)])
        self.solver = ca.rootfinder(
            "spectral_fixed_point", "newton", self.residual, {"error_on_fail": True, "abstol": TOLERANCE}
        )
        weightings = {name: weighting for name, weighting, _ in WEIGHTED}
        gains = tuple(weightings.get(name, 1.0) for name in self.outputs)
        covariance = self._covariance(A, B, C, D, road_class, speed, gains)
        rms = ca.sqrt(ca.diag(covariance))
        self.response = ca.Function("spectral_response", [R, P], [rms, A], ["R", "P"], ["rms", "A"])
        #: the fixed point at the nominal design, the start of Newton's iterations at any other
        self.nominal = self._nominal()
        solved = self.solver(ca.DM(self.nominal), P)
        self.function = ca.Function("spectral_ride", [P], [*self.response(solved, P), solved], ["P"], ["rms", "A", "R"])
        # the residual, the RMS and the state matrix from one covariance of every output (the struts' velocities
        # among them, unweighted): a sweep's evaluation at each of its Broyden iterates
        residual = fixed_point_residual(root, covariance[velocities, velocities])
        self._screened_outputs = ([R, P], [residual, rms, A])

    @property
    def root_bounds(self) -> tuple[list[float], list[float]]:
        """Bounds of the root's entries (:attr:`residual`'s ``R``) as unknowns of an NLP: its diagonal (RMS-like
        velocities) not negative, the rest free."""
        k = self.struts
        diagonal = [i == j for j in range(k) for i in range(j, k)]
        return [0.0 if d else -np.inf for d in diagonal], [np.inf] * len(diagonal)

    def definite(self, R: ca.MX) -> tuple[ca.MX, np.ndarray]:
        """The leading principal minors of the root of entries ``R`` (Sylvester's criterion) and their floors
        ``(START / 100)^j``: the root positive definite, the principal one, its inverse in the Stein slope finite (a
        constraint of the design's NLP, whose iterates would otherwise reach singular roots where a circuit's lines
        lock the struts' velocities together); none for two struts, whose closed-form residual holds the principal
        root (:func:`fixed_point_residual`)."""
        k = self.struts
        if k == 2:
            return ca.MX(0, 1), np.zeros(0)
        root = root_matrix(R, k)
        minors = ca.vertcat(*[ca.det(root[:j, :j]) for j in range(1, k + 1)])
        return minors, (START / 100) ** np.arange(1, k + 1)

    def metrics(self, rms: np.ndarray) -> dict:
        """The metrics of :func:`hpmodel.metrics.of_run`'s names from the RMS of :attr:`outputs` (module docstring):
        the weighted RMS accelerations, the working space (the largest RMS stroke of the corners; three of it over
        the smaller stop clearance) and the dynamic tyre load ratio (the largest of a corner's RMS tyre force over
        its static load)."""
        params = self.system.params
        value = dict(zip(self.outputs, np.asarray(rms, float).ravel().tolist()))
        corners = self.system.mechanics.corners
        clearance = min(params.strut.bump_clearance, params.strut.rebound_clearance)
        stroke = max(value[f"x_{c}"] for c in corners)
        loads = self.system.static_tyre_loads
        out = {f"weighted_rms_{metric}": value[name] for name, _, metric in WEIGHTED if name in value}
        return {
            **out,
            "working_space_rms_m": stroke,
            "working_space_3sigma_over_clearance": 3 * stroke / clearance,
            "dynamic_tyre_load_ratio": max(value[f"F_t{c}"] / w for c, w in zip(corners, loads)),
        }

    def screening(self, jit: bool = False) -> ca.Function:
        """``(R, P) -> (residual, rms, A)``: the fixed point's residual (:func:`fixed_point_residual`), the RMS of
        :attr:`outputs` and the state matrix at the root ``R`` of the design ``P``, from one covariance (:func:`sweep`
        evaluates it at every Broyden iterate); with ``jit`` compiled to C and loaded (a second or two in the roll
        plane), RuntimeError where the compiler fails."""
        args, outputs = self._screened_outputs
        options = simulation.jit_options("hpmodel_spectral_screening") if jit else {}
        with console.captured():
            return ca.Function("spectral_screening", args, outputs, ["R", "P"], ["residual", "rms", "A"], options)

    def nominal_jacobian(self) -> np.ndarray:
        """The Jacobian of :attr:`residual` in the root at the nominal design's fixed point (Broyden's first
        estimate in :func:`sweep`)."""
        R, P = ca.MX.sym("R", len(self.nominal)), ca.MX.sym("P", self.system.expressions["P"].numel())
        jacobian = ca.Function("spectral_residual_jacobian", [R, P], [ca.jacobian(self.residual(R, P), R)])
        with console.captured():
            return np.array(jacobian(ca.DM(self.nominal), self.system.free_values).full())

    def _nominal(self) -> tuple[float, ...]:
        """The fixed point's root at the system's nominal design, from :data:`START` on the diagonal."""
        start = lower_triangle(ca.DM.eye(self.struts) * START)
        try:
            with console.captured():
                root = self.solver(start, self.system.free_values)
        except RuntimeError as err:
            raise hm.ModelError(
                f"{self.system.config.name}: no fixed point of the statistical linearisation from RMS strut "
                f"velocities {START:g} m/s ({str(err).splitlines()[-1]})"
            ) from None
        #: Newton's iterations to the nominal design's fixed point
        self.iterations = int(self.solver.stats().get("iter_count", 0))
        return tuple(np.array(root.full()).ravel())

    def _linear(self, root: ca.MX, P: ca.MX, points: int) -> tuple[ca.MX, ...]:
        """``A, B, C, D`` (inputs the road's displacements and velocities under each tyre and the accelerations,
        outputs :attr:`outputs`) of the vehicle linearised statistically over the Gaussian strut velocities of
        symmetric root ``root``: along them the Stein slopes of the right-hand side and the outputs, in every other
        direction their mean Jacobians, the algebraic variables solved at each node and eliminated
        (``dZ/dX = -g_Z^-1 g_X``)."""
        e = self.system.expressions
        X, Z, Ps = e["X"], e["Z"], e["P"]
        u = ca.vertcat(e["excitation"]["road"], e["excitation"]["a_y"], e["excitation"]["a_x"])
        still = ca.DM.zeros(u.numel())
        full = (e["ode"], e["alg"], ca.vertcat(*[e["outputs"][k] for k in self.outputs]))
        f, g, h = (ca.substitute(x, u, still) for x in full)  # the still road: the inputs enter through B, D
        du = [ca.substitute(ca.jacobian(x, u), u, still) for x in full]
        parts = [f, h] + [ca.jacobian(x, v) for x in (f, g, h) for v in (X, Z)]
        jacobians = ca.Function("spectral_jacobians", [X, Z, Ps], parts + du)
        X0 = np.asarray(self.system.equilibrium, float)
        k = root.shape[0]
        velocities = ca.vertcat(*[e["outputs"][f"v_{c}"] for c in self.system.mechanics.corners])
        hx = np.array(ca.Function("velocity", [X, Z, Ps], [ca.jacobian(velocities, X)])(X0, 0, self.system.free_values))
        lift = np.linalg.pinv(hx)  # v = hx X: the struts' velocities, linear in the states
        across = ca.DM(np.eye(X0.size) - lift @ hx)  # the directions that move no strut
        xi, weight = ca.MX.sym("xi", k), ca.MX.sym("w")
        R = ca.MX.sym("R", k, k)
        state = ca.DM(X0) + ca.DM(lift) @ (R @ xi)
        if Z.numel():
            drops = ca.rootfinder(
                "spectral_drops", "newton", ca.Function("g", [Z, X, Ps], [g]), {"error_on_fail": True}
            )
            algebraic = drops(ca.DM.zeros(Z.numel()), state, P)
        else:
            algebraic = ca.MX(0, 1)
        fv, hv, fx, fz, gx, gz, hx_, hz, fu, gu, hu = jacobians(state, algebraic, P)
        if Z.numel():
            sx, su = ca.solve(gz, gx), ca.solve(gz, gu)
            fx, fu, hx_, hu = fx - fz @ sx, fu - fz @ su, hx_ - hz @ sx, hu - hz @ su
        node = ca.Function(
            "spectral_node", [R, xi, weight, P], [weight * m for m in (fx, fu, hx_, hu, fv @ xi.T, hv @ xi.T)]
        )
        grid, weights = hermite_grid(points, k)
        mean_fx, B, mean_hx, D, moment_f, moment_h = node.map(
            "spectral_nodes", "serial", grid.shape[1], [0, 3], list(range(6))
        )(root, ca.DM(grid), ca.DM(weights).T, P)
        along = ca.solve(root, ca.DM(hx))  # E[g xi^T] R^-1 v(X): the Stein slope along the struts' velocities
        return mean_fx @ across + moment_f @ along, B, mean_hx @ across + moment_h @ along, D

    def _covariance(self, A, B, C, D, road_class: str, speed: float, gains: tuple) -> ca.MX:
        """The outputs' covariance ``int Re(G S G^*) df`` over the road's band (trapezoid on :data:`FREQUENCIES`
        log-spaced points), each output's transfer scaled by ``gains`` (a weighting's name, its gain; or 1). ``G``
        the transfer from the road's two tracks (PSD matrix ``S``, :func:`road_spectrum`): each tyre's transfer
        ``H`` on its track, the rear axle's delayed by ``axles.wheelbase / speed`` (``e^(-j w tau)``).
        ``(j w - A)^-1 = (-A - j w)(A^2 + w^2 I)^-1``: one real solve per frequency."""
        n, m = A.shape[0], C.shape[0]
        corners = self.system.mechanics.corners
        tracks = len(corners)
        low, high = (b * speed for b in excitation.ROAD_BAND)
        freq = np.geomspace(low, high, FREQUENCIES)
        trapezoid = np.zeros(freq.size)
        trapezoid[1:] += np.diff(freq) / 2
        trapezoid[:-1] += np.diff(freq) / 2
        road = road_spectrum(road_class, speed, 2 * self.system.params.vehicle.tyre_half_track, freq)
        scale = np.array([metrics.gain(g, freq) if isinstance(g, str) else np.full(freq.size, g) for g in gains])
        two = self.system.mechanics.two_axles
        delay = ca.DM([self.system.params.axles.wheelbase / speed if two and c[0] == "r" else 0.0 for c in corners])
        side = ca.DM([[float(c[-1] == s) for s in "lr"] for c in corners])  # the track under each tyre
        a, squared, b, c, d = (
            ca.SX.sym("A", n, n),
            ca.SX.sym("A2", n, n),
            ca.SX.sym("B", n, B.shape[1]),
            ca.SX.sym("C", m, n),
            ca.SX.sym("D", m, D.shape[1]),
        )
        w, dw, coherence, gain = ca.SX.sym("w"), ca.SX.sym("dw"), ca.SX.sym("gamma"), ca.SX.sym("gain", m)
        shown, rates = slice(0, tracks), slice(tracks, 2 * tracks)
        y = ca.solve(squared + w**2 * ca.SX.eye(n), ca.horzcat(b[:, shown], w * b[:, rates]))
        real = (c @ (w * y[:, rates] - a @ y[:, shown]) + d[:, shown]) * ca.repmat(gain, 1, tracks)
        imag = (c @ (-a @ y[:, rates] - w * y[:, shown]) + w * d[:, rates]) * ca.repmat(gain, 1, tracks)
        cos, sin = ca.diag(ca.cos(w * delay)) @ side, ca.diag(ca.sin(w * delay)) @ side
        real, imag = real @ cos + imag @ sin, imag @ cos - real @ sin
        S = ca.vertcat(ca.horzcat(1, coherence), ca.horzcat(coherence, 1))
        one = ca.Function(
            "spectral_frequency",
            [a, squared, b, c, d, w, dw, coherence, gain],
            [dw * (real @ S @ real.T + imag @ S @ imag.T)],
        )
        return one.map("spectral_frequencies", "serial", freq.size, [0, 1, 2, 3, 4], [0])(
            A,
            A @ A,  # once, not at each frequency
            B,
            C,
            D,
            ca.DM(2 * math.pi * freq).T,
            ca.DM(trapezoid * road[:, 0, 0]).T,
            ca.DM(np.divide(road[:, 0, 1], road[:, 0, 0], out=np.zeros(freq.size), where=road[:, 0, 0] > 0)).T,
            ca.DM(scale),
        )


def ride(system: VehicleSystem, road_class: str = "C", speed: float = 25.0, points: int | None = None) -> SpectralRide:
    """The ride metrics of ``system`` on an ISO 8608 road of ``road_class`` driven at ``speed`` [m/s], in the
    frequency domain (module docstring), at the system's nominal design; ``points`` Gauss-Hermite points per strut
    velocity (:data:`POINTS` by default)."""
    linear = Linearisation(system, road_class, speed, points)
    R = np.array(linear.nominal)
    rms, A = (np.array(x.full()) for x in linear.response(R, linear.system.free_values))
    root = np.array(ca.DM(root_matrix(R.tolist(), linear.struts)))
    sigma = np.sqrt(np.diag(root @ root))
    pole = complex(_unstable_poles(A))
    if not np.isnan(pole):
        raise hm.ModelError(
            f"{system.config.name}: the statistically linearised vehicle is unstable at RMS strut velocities "
            f"{', '.join(f'{x:.3g}' for x in sigma)} m/s (a pole at {pole:.3g} 1/s)"
        )
    out = linear.metrics(rms)
    # a thermal gas's temperatures are linearised about rest like the vehicle's states: no flows of their own
    carried = [s for s in system.suspension.states if not s.startswith("T_")]
    links = (
        [
            f"{system.config.name}'s links carry flows of their own ({', '.join(carried)}): the "
            "statistical linearisation along the struts' velocities takes them at their response to those "
            "velocities alone, an approximation"
        ]
        if carried
        else []
    )
    return SpectralRide(out, tuple(float(s) for s in sigma), linear.iterations, tuple(links + outside(out)))


def outside(metrics: dict) -> list[str]:
    """Where the spectral ``metrics`` (:meth:`Linearisation.metrics`) say the linear answer is outside its
    assumptions: 3 sigma of the stroke at a stop, 3 sigma of the tyre force at the static load."""
    warnings = []
    if metrics["working_space_3sigma_over_clearance"] >= 1:
        warnings.append(
            "3 sigma of the stroke reaches a stop: the struts meet their stops, outside the linear answer's assumptions"
        )
    if metrics["dynamic_tyre_load_ratio"] >= 1 / 3:
        warnings.append(
            "3 sigma of the tyre force reaches the static load: the tyres leave the road, outside the linear answer's "
            "assumptions"
        )
    return warnings


#: largest number of designs of one sweep, and the designs per mapped call
MAX_SWEEP, SWEEP_CHUNK = 100_000, 64
#: seconds a design of a sweep takes on 2 threads by the number of struts, uncompiled and compiled (benchmarks
#: ``--only spectral-sweep``, rounded up: the roll plane 54-58 and 300-380 designs a second over 64 orifice areas,
#: 10^4 designs of three variables in 6.0-9.4 s compiled; two axles, 625 nodes a quadrature, 7.3-8.6 and 38-48 a
#: second: measured on 2 shared cores), and the largest estimated work [s] of one sweep (refused above)
SECONDS_PER_DESIGN = {(2, False): 0.02, (2, True): 0.004, (4, False): 0.2, (4, True): 0.03}
SWEEP_LIMIT = 4 * 3600.0


def sweep_work(designs: int, jit: bool, struts: int = 2) -> float:
    """The estimated seconds of a sweep's screening of ``designs`` designs of a vehicle of ``struts`` struts (2 or 4;
    :data:`SECONDS_PER_DESIGN`)."""
    return designs * SECONDS_PER_DESIGN[struts, bool(jit)]


def sweep(
    system: VehicleSystem,
    grid: dict[str, np.ndarray],
    road_class: str = "C",
    speed: float = 25.0,
    best: int = 3,
    seeds: int = 2,
    duration: float = 20.0,
    threads: int = 2,
    jit: bool = False,
) -> dict:
    """The spectral ride metrics of every design of ``grid`` (names of the system's ``free`` -> values; their
    Cartesian product) on the ISO 8608 road of ``road_class`` at ``speed``, ranked by the weighted vertical RMS,
    and the time domain's check (:func:`time_domain`, ``seeds`` roads of ``duration`` s) of the ``best`` of them
    (at most 20; all of them where there are fewer).
    The fixed points by Broyden's method, every design at once (:func:`_broyden`: the mapped
    :meth:`Linearisation.screening` over ``threads`` threads, with ``jit`` compiled to C first where a compiler
    works); a design whose fixed point fails, or whose linearisation is unstable, keeps its row with its ``message``
    and never takes the others with it. Returns
    ``designs``, ``seconds`` (the screening's), ``jit`` ("off", "compiled" or "not compiled: ..." and why) with
    ``compile_seconds``, ``rows`` (every design, ranked, the failed ones last) and ``best`` (the checked ones, with
    ``time.*``, ``difference.*`` and ``limits``)."""
    names = tuple(inputs.mapping(grid, "grid", SpectralError))
    if names != tuple(system.free):
        raise SpectralError(f"the grid's variables {names} must be the system's free ones {tuple(system.free)}")
    values = [inputs.numbers(grid[n], f"values of {n}", SpectralError, low=0.0, low_open=True) for n in names]
    count = math.prod(len(v) for v in values)
    inputs.integer(count, "designs", SpectralError, low=1, high=MAX_SWEEP)
    best = min(inputs.integer(best, "best", SpectralError, low=0, high=20), count)
    inputs.integer(threads, "threads", SpectralError, low=1, high=64)
    inputs.flag(jit, "jit", SpectralError)
    struts = len(system.mechanics.corners)
    if sweep_work(count, jit, struts) > SWEEP_LIMIT:
        raise SpectralError(
            f"{count:,} designs would take about {sweep_work(count, jit, struts) / 3600:.2g} h to screen "
            f"({SECONDS_PER_DESIGN[struts, bool(jit)]:g} s each"
            f"{'' if jit else '; --jit compiles the screening first'}; "
            f"limit {SWEEP_LIMIT / 3600:g} h): take fewer values"
        )
    linear = Linearisation(system, road_class, speed)
    began, compiled = clock.perf_counter(), "off"
    if jit:
        try:
            screening, compiled = linear.screening(jit=True), "compiled"
        except RuntimeError as err:
            compiled = f"not compiled: {str(err).splitlines()[-1]}"
    if compiled != "compiled":
        if jit and sweep_work(count, False, struts) > SWEEP_LIMIT:
            raise SpectralError(
                f"the screening could not be compiled ({compiled}), and {count:,} designs would take about "
                f"{sweep_work(count, False, struts) / 3600:.2g} h uncompiled (limit {SWEEP_LIMIT / 3600:g} h): "
                "take fewer values"
            )
        screening = linear.screening()
    compile_seconds = clock.perf_counter() - began
    designs = np.array(list(itertools.product(*values)), float).reshape(count, len(names))
    began = clock.perf_counter()
    roots, residual, rms, A = _broyden(linear, screening, values, designs, threads)
    seconds = clock.perf_counter() - began
    verdicts = zip(rms, residual, *_verdicts(linear, roots, A))
    rows = [_screened(dict(zip(names, x.tolist())), *at, linear) for x, at in zip(designs, verdicts)]
    key = "spectral.weighted_rms_vertical_m_per_s2"
    rows.sort(key=lambda r: (key not in r, r.get(key, 0.0)))
    checked = []
    for row in [r for r in rows if key in r][:best]:
        try:
            judge = time_domain(system.with_design({k: row[k] for k in names}), road_class, speed, seeds, duration)
        except (VehicleError, hm.ModelError) as err:  # the other best designs are still checked
            checked.append({**row, "limits": [], "message": f"the time domain's check failed: {err}"})
            continue
        spectral_metrics = {k: row[f"spectral.{k}"] for k in CHECK_KEYS}
        checked.append({**row, "limits": judge["limits"], **_against(spectral_metrics, judge["metrics"])})
    return {
        "designs": count,
        "seconds": seconds,
        "jit": compiled,
        "compile_seconds": compile_seconds,
        "rows": rows,
        "best": checked,
    }


def _against(spectral_metrics: dict, time_metrics: dict) -> dict:
    """The time domain's value (``time.*``) of each metric of :data:`CHECK_KEYS` and the spectral one's relative
    difference from it (``difference.*``)."""
    out = {}
    for key in CHECK_KEYS:
        out[f"time.{key}"] = time_metrics[key]
        out[f"difference.{key}"] = spectral_metrics[key] / time_metrics[key] - 1
    return out


def _unstable_poles(A: np.ndarray) -> np.ndarray:
    """The pole of each state matrix of ``A`` (shape ``(..., n, n)``) with the largest real part where that part is
    positive (a neutral mode, the oil volume kept, is no instability), else NaN."""
    poles = np.linalg.eigvals(A)
    pole = np.take_along_axis(poles, np.argmax(poles.real, axis=-1)[..., None], axis=-1)[..., 0]
    return np.where(pole.real > 1e-9 * np.max(np.abs(poles), axis=-1), pole, np.nan)


def _broyden(
    linear: Linearisation, screening: ca.Function, values: list[np.ndarray], designs: np.ndarray, threads: int
) -> tuple[np.ndarray, ...]:
    """The fixed points of the ``designs``, the Cartesian grid of ``values`` (C order), by Broyden's ("good")
    method, step by step of a continuation over the grid (:func:`_paths`) from the design nearest the nominal one
    (its values' logarithms nearest), which starts from the nominal design's root and its exact Jacobian
    (:meth:`Linearisation.nominal_jacobian`): each step's designs at once, each from the line through its two
    neighbours' roots one and two values back (an error of the spacing squared; the one neighbour's root next to
    the start) and its neighbour's Jacobian estimate. A design still unsolved, its neighbour failed or its
    iterations past :data:`BROYDEN_ITERATIONS`, is tried again from the nominal root and Jacobian, then by Newton's
    method from the nominal root (:attr:`Linearisation.solver`), and where that fails too keeps its residual (its
    row then says so). Returns the roots, the residuals' largest entries, the RMS and the state matrices (by
    columns), one row a design."""
    shape = tuple(len(v) for v in values)
    centre = tuple(int(np.argmin(np.abs(np.log(v / x)))) for v, x in zip(values, linear.system.free_values))
    count, start, jacobian = len(designs), np.asarray(linear.nominal), linear.nominal_jacobian()
    R, B = np.tile(start, (count, 1)), np.tile(jacobian, (count, 1, 1))
    norm = np.full(count, np.inf)
    rms, A = (np.full((count, screening.numel_out(i)), np.nan) for i in (1, 2))
    progress = console.progress(total=count, description="spectral sweep")
    neighbour = np.zeros(count, bool)  # the designs started from a neighbour, not from the nominal root
    for members, parents, grandparents in _paths(shape, centre):
        ok = (parents >= 0) & (norm[parents] <= RESIDUAL)  # from the neighbours that were solved
        line = ok & (grandparents >= 0) & (norm[grandparents] <= RESIDUAL)
        neighbour[members[ok]] = True
        R[members[ok]], B[members[ok]] = R[parents[ok]], B[parents[ok]]
        R[members[line]] = 2 * R[parents[line]] - R[grandparents[line]]  # the line through the two
        R[members], B[members], norm[members], rms[members], A[members] = _broyden_level(
            screening, designs[members], R[members], B[members], threads
        )
        progress.update(members.size)
    # once more from the nominal design's root and Jacobian: those started from a neighbour, unsolved or at a root
    # that is not the principal one
    again = np.flatnonzero(neighbour & (~(norm <= RESIDUAL) | ~(_smallest_eigenvalues(R, linear.struts) > 0)))
    if again.size:
        R[again], B[again], norm[again], rms[again], A[again] = _broyden_level(
            screening, designs[again], np.tile(start, (again.size, 1)), np.tile(jacobian, (again.size, 1, 1)), threads
        )
    progress.close()
    for i in np.flatnonzero(~(norm <= RESIDUAL)):  # Newton's method for what Broyden's left unsolved
        try:
            with console.captured():
                root = np.array(linear.solver(ca.DM(linear.nominal), designs[i]).full()).ravel()
        except RuntimeError:
            continue
        r, rms[i], A[i] = (x[0] for x in _screened_at(screening, root[None], designs[i][None]))
        R[i], norm[i] = root, _relative(r[None], root[None])[0]
    return R, norm, rms, A


def _broyden_level(
    screening: ca.Function, designs: np.ndarray, R: np.ndarray, B: np.ndarray, threads: int
) -> tuple[np.ndarray, ...]:
    """Broyden's iterations of the ``designs`` (rows) at once from their roots ``R`` and Jacobian estimates ``B``:
    each design's estimate updated by its own steps, ``B += (dr - B s) s^T / s^T s``; a step to a residual that is
    not finite halved (:data:`HALVINGS` times at most); a design stops once its residual is at most
    :data:`RESIDUAL`. One evaluation of :meth:`Linearisation.screening` a design and iteration, which gives the RMS
    and the state matrix there too (Newton's method takes the residual's Jacobian besides, 8 evaluations' cost).
    Returns the roots, the estimates, the residuals' largest entries, the RMS and the state matrices."""
    R, B = R.copy(), B.copy()
    r, rms, A = _screened_at(screening, R, designs, threads)
    norm = _relative(r, R)
    for _ in range(BROYDEN_ITERATIONS):
        live = np.flatnonzero((norm > RESIDUAL) & np.isfinite(norm))
        if not live.size:
            break
        step = _broyden_steps(B[live], r[live])
        trial = _screened_at(screening, R[live] + step, designs[live], threads)
        for _ in range(HALVINGS):  # halve the steps whose residual is not finite, those designs only
            again = np.flatnonzero(~np.isfinite(_largest(trial[0])))
            if not again.size:
                break
            step[again] /= 2
            retried = _screened_at(screening, R[live][again] + step[again], designs[live][again], threads)
            for out, value in zip(trial, retried):
                out[again] = value
        change = trial[0] - r[live]
        B[live] += (
            np.einsum("di,dj->dij", change - np.einsum("dij,dj->di", B[live], step), step)
            / np.einsum("di,di->d", step, step)[:, None, None]
        )
        R[live] += step
        r[live], rms[live], A[live] = trial
        norm = _relative(r, R)
    return R, B, norm, rms, A


def _broyden_steps(B: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The steps ``-B^-1 r`` of each design (rows of ``r``, matrices of ``B``), NaN for a design whose ``B`` is
    singular (its trial residual then not finite: the design leaves the iterations, the others go on)."""
    try:
        return -np.linalg.solve(B, r[..., None])[..., 0]
    except np.linalg.LinAlgError:
        steps = np.full(r.shape, np.nan)
        for i, (b, x) in enumerate(zip(B, r)):
            try:
                steps[i] = -np.linalg.solve(b, x)
            except np.linalg.LinAlgError:
                continue
        return steps


def _paths(shape: tuple[int, ...], centre: tuple[int, ...]) -> list[tuple[np.ndarray, ...]]:
    """The designs of a Cartesian grid of ``shape`` (flat indices, C order) by the steps a sweep solves them in, a
    continuation from the design at the indices ``centre`` (the nominal design's nearest): one axis after another,
    every design solved so far moved one value further along the axis (both ways) a step, each from its neighbour
    one value back (``parent``) and the one two back (``grandparent``; -1 where there is none). Returns
    ``(designs, parents, grandparents)`` a step (the first step's the centre alone, without either)."""
    index = np.indices(shape).reshape(len(shape), -1)
    centre = np.array(centre)[:, None]
    steps = [(np.array([np.ravel_multi_index(tuple(centre[:, 0]), shape)]), np.array([-1]), np.array([-1]))]
    for axis, n in enumerate(shape):
        before = np.all(index[axis + 1 :] == centre[axis + 1 :], axis=0)  # the later axes still at the centre
        distance = index[axis] - centre[axis, 0]
        for k in range(1, n):
            on = np.flatnonzero(before & (np.abs(distance) == k))
            if not on.size:
                break
            back = index[:, on].copy()
            back[axis] -= np.sign(distance[on])
            parent = np.ravel_multi_index(tuple(back), shape)
            back[axis] -= np.sign(distance[on])
            grandparent = np.ravel_multi_index(tuple(back), shape) if k > 1 else np.full(on.size, -1)
            steps.append((on, parent, grandparent))
    return steps


def _largest(residual: np.ndarray) -> np.ndarray:
    """The largest absolute entry of each row of ``residual``, infinite where one is not finite."""
    finite = np.all(np.isfinite(residual), axis=1)
    return np.where(finite, np.max(np.abs(np.where(finite[:, None], residual, 0.0)), axis=1), np.inf)


def _relative(residual: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Each design's largest residual (:func:`_largest`) relative to its root's largest entry ``|R|`` (rows of
    ``residual`` and ``R``): over ``|R|`` for two struts (a residual in m/s), over ``|R|^2`` for four (``R R -
    Sigma``, m^2/s^2), so that :data:`RESIDUAL` means the same at any road's RMS velocities."""
    power = 1 if R.shape[1] == 3 else 2
    return _largest(residual) / np.max(np.abs(R), axis=1) ** power


def _screened_at(screening: ca.Function, R: np.ndarray, designs: np.ndarray, threads: int = 1) -> list[np.ndarray]:
    """:meth:`Linearisation.screening` at the roots ``R`` of the ``designs`` (rows), :data:`SWEEP_CHUNK` a mapped call
    over ``threads`` threads; a chunk whose call raises (an algebraic variable not found at a node) then one design
    at a time, NaN for each that raises."""
    out = [np.full((len(R), screening.numel_out(i)), np.nan) for i in range(3)]
    for start in range(0, len(R), SWEEP_CHUNK):
        part = slice(start, min(start + SWEEP_CHUNK, len(R)))
        try:
            with console.captured():
                values = simulation.mapped_call(screening, (R[part], designs[part]), threads)
        except RuntimeError:
            values = [
                np.array(x) for x in zip(*(_screened_alone(screening, *at) for at in zip(R[part], designs[part])))
            ]
        for o, v in zip(out, values):
            o[part] = v
    return out


def _screened_alone(screening: ca.Function, R: np.ndarray, design: np.ndarray) -> tuple[np.ndarray, ...]:
    """One design's screening outputs at the root ``R``, NaN where its evaluation raised (an algebraic variable not
    found)."""
    try:
        with console.captured():
            return tuple(np.array(x.full()).ravel(order="F") for x in screening(R, design))
    except RuntimeError:
        return tuple(np.full(screening.numel_out(i), np.nan) for i in range(3))


def _verdicts(linear: Linearisation, roots: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each design's (rows of ``roots`` and of the state matrices ``A`` by columns) smallest eigenvalue of its root
    and its unstable pole (:func:`_unstable_poles`), NaN where they are not finite."""
    n = linear.system.expressions["X"].numel()
    finite = np.all(np.isfinite(roots), axis=1) & np.all(np.isfinite(A), axis=1)
    poles = np.full(len(roots), np.nan, complex)
    poles[finite] = _unstable_poles(np.transpose(A[finite].reshape(-1, n, n), (0, 2, 1)))
    return np.where(finite, _smallest_eigenvalues(roots, linear.struts), np.nan), poles


def _smallest_eigenvalues(roots: np.ndarray, k: int) -> np.ndarray:
    """The smallest eigenvalue of each symmetric ``k x k`` root (rows of ``roots``: the lower triangles by columns),
    NaN where an entry is not finite."""
    rows, columns = np.tril_indices(k)
    order = np.lexsort((rows, columns))  # the lower triangle by columns, as the root's entries
    finite = np.all(np.isfinite(roots), axis=1)
    matrices = np.zeros((int(finite.sum()), k, k))
    matrices[:, rows[order], columns[order]] = matrices[:, columns[order], rows[order]] = roots[finite]
    smallest = np.full(len(roots), np.nan)
    smallest[finite] = np.linalg.eigvalsh(matrices)[:, 0]
    return smallest


def _screened(
    row: dict, rms: np.ndarray, residual: float, smallest: float, pole: complex, linear: Linearisation
) -> dict:
    """One design's row of :func:`sweep` from its screening (the RMS, the fixed point's largest residual,
    :data:`RESIDUAL` at most, the smallest eigenvalue of its root and its unstable pole, :func:`_verdicts`): its
    spectral metrics, or why it has none."""
    if not (np.isfinite(residual) and residual <= RESIDUAL and np.all(np.isfinite(rms)) and np.isfinite(smallest)):
        return {
            **row,
            "message": f"no fixed point of the statistical linearisation (relative residual {residual:.2g})",
        }
    if smallest <= 0:
        return {**row, "message": "the fixed point's root is not positive definite (not the principal root)"}
    if not np.isnan(pole):
        return {**row, "message": f"the statistically linearised vehicle is unstable (a pole at {pole:.3g} 1/s)"}
    out = linear.metrics(rms)
    return {**row, **{f"spectral.{k}": v for k, v in out.items()}, "warnings": outside(out)}


def time_domain(system: VehicleSystem, road_class: str, speed: float, seeds: int = 4, duration: float = 20.0) -> dict:
    """The mean over ``seeds`` random roads (seeds 1, 2, ...) of the time-domain metrics
    (:func:`hpmodel.metrics.of_run`), each run ``duration`` [s] from the static state, the first
    :data:`hpmodel.excitation.ROAD_FADE` s (the road fading in) left out and the strokes taken about the static
    state; ``standard_error`` the standard error of each mean (None for one road; few roads estimate it
    roughly), ``limits`` what the runs reached."""
    inputs.integer(seeds, "seeds", SpectralError, low=1, high=64)
    shortest = excitation.ROAD_FADE + MEASURED
    inputs.number(duration, "duration", SpectralError, low=shortest, high=3600.0, unit="s")
    if not system.ride_filters:
        system = dataclasses.replace(system, ride_filters=True)
    rows, limits = [], []
    for seed in range(1, seeds + 1):
        road = excitation.random_road(road_class, speed, duration, seed, 2 * system.params.vehicle.tyre_half_track)
        run = simulation.simulate(system, road, duration, 0.01)
        if not run.success:
            raise VehicleError(f"{system.config.name}: the road of seed {seed} failed: {run.message}")
        rows.append(stationary_metrics(run, system.params))
        limits += [f"seed {seed}: {w}" for w in run.validity["warnings"]]
    keys = [k for k in rows[0] if isinstance(rows[0][k], float)]
    mean = {k: float(np.mean([r[k] for r in rows])) for k in keys}
    error = {k: float(np.std([r[k] for r in rows], ddof=1) / math.sqrt(seeds)) if seeds > 1 else None for k in keys}
    return {"metrics": mean, "standard_error": error, "limits": limits}


def stationary_metrics(run: simulation.Result, params: Parameters) -> dict:
    """The metrics of a road run (:func:`hpmodel.metrics.of_run`) over its stationary part, the spectral answer's
    counterpart: the first :data:`hpmodel.excitation.ROAD_FADE` s (the road fading in) left out, the strokes about
    the static state the run starts from."""
    dense = run.dense_series
    rest = {f"x_{c}": float(dense[f"x_{c}"][0]) for c in validity.corners(dense)}
    keep = run.dense_time >= excitation.ROAD_FADE
    return metrics.of_run(run.dense_time[keep], {k: v[keep] for k, v in dense.items()}, params, rest)


#: the study of :func:`check`: ISO 8608 classes, speeds [m/s] and the metrics compared
CHECK_CLASSES, CHECK_SPEEDS = ("B", "C", "D"), (15.0, 30.0)
CHECK_KEYS = (
    "weighted_rms_vertical_m_per_s2",
    "weighted_rms_roll_rad_per_s2",
    "working_space_rms_m",
    "dynamic_tyre_load_ratio",
)


def check(
    params: Parameters,
    names: tuple[str, ...] = tuple(configs.PRESETS) + FOUR_WHEEL_ORDER,
    classes: tuple[str, ...] = CHECK_CLASSES,
    speeds: tuple[float, ...] = CHECK_SPEEDS,
    seeds: int = 2,
    duration: float = 20.0,
) -> list[dict]:
    """The spectral answer against the time domain's mean (:func:`time_domain`) for each configuration of ``names``
    (the thesis' presets and the four-wheel ones) without and with damping valves (the four-wheel circuits without:
    the thesis' valves solved at run time are the roll plane's), on each road class and speed: one row per case with
    each metric of :data:`CHECK_KEYS` both ways (``spectral.*``, ``time.*``), their relative difference
    (``difference.*``), the time domain's standard errors (``standard_error.*``) and ``outside_assumptions`` where the
    runs reached a physical limit or the spectral answer says it is outside its assumptions (``limits``). A case that
    fails keeps its row, with its ``message``; the others go on."""
    rows = []
    with_valves = (("none", None), ("damping", valves.DampingValve()))
    cases = [
        (name, valve, road_class, speed)
        for name in names
        for valve in (with_valves if configs.get(name).plane == "roll" else with_valves[:1])
        for road_class in classes
        for speed in speeds
    ]
    for name, (label, valve), road_class, speed in console.progress(cases, description="spectral check"):
        row = {"config": name, "valve": label, "road_class": road_class, "speed_m_per_s": speed}
        system = VehicleSystem(configs.get(name), params, "derived", valve, ride_filters=True)
        try:
            answer = ride(system, road_class, speed)
            judge = time_domain(system, road_class, speed, seeds, duration)
        except (SpectralError, VehicleError, hm.ModelError) as err:
            rows.append({**row, "message": str(err)})
            continue
        row.update({f"spectral.{key}": answer.metrics[key] for key in CHECK_KEYS})
        row.update({f"standard_error.{key}": judge["standard_error"][key] for key in CHECK_KEYS})
        row.update(_against(answer.metrics, judge["metrics"]))
        row["limits"] = list(answer.warnings) + judge["limits"]
        row["outside_assumptions"] = bool(row["limits"])
        rows.append(row)
    return rows
