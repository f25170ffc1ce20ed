"""Ride metrics in the frequency domain (issue 24): the response spectra of the statistically linearised vehicle on
an ISO 8608 road, checked against the mean of time-domain runs.

The road (:mod:`hpmodel.excitation`'s model, band-limited as the time-domain roads are): each track's
displacement PSD ``G_d(n) = G_d(n_0) (n / n_0)^-2`` on ISO 8608's band ``0.011 <= n <= 2.83`` cycles/m, driven at
``V`` [m/s], is ``S(f) = G_d(f / V) / V`` [m^2/Hz] (one-sided) on ``0.011 V <= f <= 2.83 V``; the two tracks are
correlated with the coherence ``gamma^2(n)`` of :func:`hpmodel.excitation.road_coherence` and no phase (they share
each sinusoid's phase in the proportion ``gamma``): ``S_lr = gamma S``.

The vehicle (:class:`hpmodel.vehicle.VehicleSystem`) is linearised about its static state by **statistical
(Gaussian) linearisation**: its state matrix is the expectation of the Jacobian of its right-hand side over the
Gaussian strut velocities ``v`` of the response, ``A_eq = E[df/dX]``: along the struts' velocities by Stein's
lemma, ``E[df/dv] = E[f v^T] Sigma_v^-1`` (the least-squares linear fit of the nonlinear force over that Gaussian;
the integrand of the value, not of the slope, so that a law with a kink in its slope at rest, the exact orifice's,
is integrated to 0.3 % by 13 points instead of 6 %), in every other direction as the mean Jacobian; both by
Gauss-Hermite quadrature in the plane of the two strut velocities (:data:`POINTS` per axis, the nodes ``R xi`` with
``R`` the covariance's symmetric root), the algebraic variables solved at each point. For a turbulent orifice
``F = c v |v|`` it gives ``c_eq = E[2 c |v|] = 2 c sqrt(2 / pi) sigma_v``. The strut velocities' covariance is the
response's own: a fixed point in ``R``, solved by Newton's method from the nominal design's root (that one from
:data:`START`), so that the whole answer is one CasADi function of the design variables with exact derivatives
(:class:`Linearisation`).

Each output's PSD is ``H S H^*`` with ``H(f) = C (j 2 pi f I - A)^-1 B_u T + D_u T`` (``T`` the road's
displacement to the inputs ``(x_ol, x_or, x_ol', x_or', a_y)``), its variance the integral over the band (trapezoid
on :data:`FREQUENCIES` log-spaced points); the accelerations' transfers are scaled by the ISO 2631-1 weightings'
gains (:func:`hpmodel.metrics.gain`), the same weighted variance the filters' states would give. The metrics carry
the names :func:`hpmodel.metrics.of_run` gives a time-domain run: the weighted RMS of the sprung vertical (Wk) and
roll (We) acceleration, the working space (the larger RMS stroke of the two sides, and three RMS strokes over the
smaller stop clearance) and the dynamic tyre load ratio (the larger RMS tyre force about its static load, over that
load).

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
from hpmodel.params import Parameters
from hpmodel.vehicle import VehicleError, VehicleSystem, static_tyre_load

__all__ = [
    "check",
    "CHECK_CLASSES",
    "CHECK_KEYS",
    "CHECK_SPEEDS",
    "FREQUENCIES",
    "hermite_grid",
    "Linearisation",
    "MAX_SWEEP",
    "MEASURED",
    "POINTS",
    "RAW_OUTPUTS",
    "ride",
    "ride_metrics",
    "road_spectrum",
    "spectra",
    "SpectralError",
    "SpectralRide",
    "outside",
    "SECONDS_PER_DESIGN",
    "sweep",
    "SWEEP_CHUNK",
    "SWEEP_LIMIT",
    "sweep_work",
    "START",
    "START_ROOT",
    "stationary_metrics",
    "stein_slope",
    "symmetric_root",
    "time_domain",
    "transfer",
]

#: Gauss-Hermite points per strut velocity (their square in the plane of the two)
POINTS = 13
#: log-spaced frequencies over the road's band (200: the metrics within 1e-4 of 3000's, IC-I and UC with damping
#: valves on class C at 25 m/s; the statistical linearisation's own error is percents)
FREQUENCIES = 200
#: the RMS strut velocity [m/s] the fixed point starts from (uncorrelated struts), and its root ``(R_ll, R_lr, R_rr)``
START = 0.1
START_ROOT = (START, 0.0, START)
#: the shortest time [s] a time-domain run measures after its road has faded in
MEASURED = 4.0
#: the outputs the metrics read, in this order (the accelerations weighted by their ISO 2631-1 gains)
RAW_OUTPUTS = ("xdd_s", "thetadd_s", "x_l", "x_r", "F_tl", "F_tr", "v_l", "v_r")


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


def hermite_grid(points: int = POINTS, k: int = 2) -> tuple[np.ndarray, np.ndarray]:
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

    The unknown of the fixed point is the symmetric root ``R`` of the struts' velocities' covariance (its entries
    ``(R_ll, R_lr, R_rr)``): :attr:`residual` ``(R, P) -> root(Sigma(R)) - R``, with ``Sigma(R)`` the response's
    covariance of the vehicle linearised at ``R``; :attr:`solver` its Newton rootfinder (the derivatives of its root
    in ``P`` by the implicit function theorem: exact); :attr:`response` ``(R, P) ->`` the RMS of each of
    :data:`RAW_OUTPUTS` and the state matrix; :attr:`function` ``P -> (rms, A, R)``, all of it one function of the
    design variables ``P`` (the system's ``free``) with exact first and second derivatives; :meth:`screening`
    ``P -> (rms, A, residual)`` the same without raising where Newton fails (:func:`sweep`). The ride filters are
    applied to the accelerations' spectra by their gains (:func:`hpmodel.metrics.gain`): the same weighted RMS as
    the filters' states would give, without them in the state matrix."""

    def __init__(self, system: VehicleSystem, road_class: str, speed: float, points: int = POINTS):
        inputs.choice(road_class, "road class", tuple(excitation.ROAD_CLASSES), SpectralError)
        inputs.number(speed, "speed", SpectralError, low=0.0, high=100.0, low_open=True, unit="m/s")
        inputs.integer(points, "points", SpectralError, low=3, high=41)
        if system.mechanics.two_axles:
            raise SpectralError(
                f"{system.config.name}: the spectral answer is written for the roll plane's two tracks; the "
                f"{system.vehicle} vehicle's four (the rear delayed) are not in it yet: use the time domain"
            )
        if system.compressible:
            raise SpectralError(
                f"{system.config.name}: the spectral answer is for incompressible struts: it linearises the vehicle "
                "statistically along the struts' velocities, and with compressible oil the orifices' flows follow "
                "the chambers' pressures instead (use the time domain: hpmodel ride --seeds N, without --spectral "
                "or --sweep)"
            )
        self.system = dataclasses.replace(system, ride_filters=False)
        e = self.system.expressions
        missing = [k for k in RAW_OUTPUTS if k not in e["outputs"]]
        if missing:
            raise SpectralError(f"the vehicle has no output {', '.join(missing)}")
        P = ca.MX.sym("P", e["P"].numel())
        R = ca.MX.sym("R", 3)
        A, B, C, D = self._linear(R, P, points)
        velocity = self._covariance(A, B, C[6:8, :], D[6:8, :], road_class, speed, (1.0, 1.0))
        self.residual = ca.Function("spectral_residual", [R, P], [ca.vertcat(*symmetric_root(velocity)) - R])
        self.solver = ca.rootfinder(
            "spectral_fixed_point", "newton", self.residual, {"error_on_fail": True, "abstol": 1e-10}
        )
        gains = ("Wk", "We") + (1.0,) * (len(RAW_OUTPUTS) - 2)
        rms = ca.sqrt(ca.diag(self._covariance(A, B, C, D, road_class, speed, gains)))
        self.response = ca.Function("spectral_response", [R, P], [rms, A], ["R", "P"], ["rms", "A"])
        #: the fixed point at the nominal design, the start of Newton's iterations at any other
        self.nominal = self._nominal()
        root = self.solver(ca.DM(self.nominal), P)
        self.function = ca.Function("spectral_ride", [P], [*self.response(root, P), root], ["P"], ["rms", "A", "R"])
        # the same without raising where Newton fails, its residual beside it: a sweep keeps the other designs
        # (CasADi's fast_newton, which C code generation takes, for screening(jit=True))
        tolerant = ca.rootfinder(
            "spectral_fixed_point_tolerant",
            "fast_newton",
            self.residual,
            {"error_on_fail": False, "abstol": 1e-10, "max_iter": 30},
        )
        root = tolerant(ca.DM(self.nominal), P)
        self._screened_outputs = (P, [*self.response(root, P), ca.norm_inf(self.residual(root, P))])

    def screening(self, jit: bool = False) -> ca.Function:
        """``P -> (rms, A, residual)``: :attr:`function` without raising where Newton fails, the fixed point's
        residual beside it (:func:`sweep`); with ``jit`` compiled to C and loaded (about 20 s once; each design
        then 8 times as fast), RuntimeError where the compiler fails."""
        P, outputs = self._screened_outputs
        options = simulation.jit_options("hpmodel_spectral_screening") if jit else {}
        with console.captured():
            return ca.Function("spectral_screening", [P], outputs, ["P"], ["rms", "A", "residual"], options)

    def _nominal(self) -> tuple[float, float, float]:
        """The fixed point's root at the system's nominal design, from :data:`START_ROOT`."""
        try:
            with console.captured():
                root = self.solver(ca.DM(START_ROOT), self.system.free_values)
        except RuntimeError as err:
            raise hm.ModelError(
                f"{self.system.config.name}: no fixed point of the statistical linearisation from RMS strut "
                f"velocities {START:g} m/s ({str(err).splitlines()[-1]})"
            ) from None
        #: Newton's iterations to the nominal design's fixed point
        self.iterations = int(self.solver.stats().get("iter_count", 0))
        return tuple(np.array(root.full()).ravel())

    def _linear(self, R: ca.MX, P: ca.MX, points: int) -> tuple[ca.MX, ...]:
        """``A, B, C, D`` (inputs the road's displacements and velocities and ``a_y``, outputs :data:`RAW_OUTPUTS`)
        of the vehicle linearised statistically over the Gaussian strut velocities of root ``R``: along them the
        Stein slopes of the right-hand side and the outputs, in every other direction their mean Jacobians, the
        algebraic variables solved at each node and eliminated (``dZ/dX = -g_Z^-1 g_X``)."""
        e = self.system.expressions
        X, Z, Ps = e["X"], e["Z"], e["P"]
        u = ca.vertcat(e["excitation"]["road"], e["excitation"]["a_y"])
        still = ca.DM.zeros(u.numel())
        full = (e["ode"], e["alg"], ca.vertcat(*[e["outputs"][k] for k in RAW_OUTPUTS]))
        f, g, h = (ca.substitute(x, u, still) for x in full)  # the still road: the inputs enter through B, D
        du = [ca.substitute(ca.jacobian(x, u), u, still) for x in full]
        parts = [f, h] + [ca.jacobian(x, v) for x in (f, g, h) for v in (X, Z)]
        jacobians = ca.Function("spectral_jacobians", [X, Z, Ps], parts + du)
        X0 = np.asarray(self.system.equilibrium, float)
        hx = np.array(ca.Function("velocity", [X, Z, Ps], [ca.jacobian(h[6:8], X)])(X0, 0, self.system.free_values))
        lift = np.linalg.pinv(hx)  # v = hx X: the struts' velocities (RAW_OUTPUTS), linear in the states
        across = ca.DM(np.eye(X0.size) - lift @ hx)  # the directions that move no strut
        xi, weight = ca.MX.sym("xi", 2), ca.MX.sym("w")
        root = ca.vertcat(ca.horzcat(R[0], R[1]), ca.horzcat(R[1], R[2]))
        state = ca.DM(X0) + ca.DM(lift) @ (root @ xi)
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
        grid, weights = hermite_grid(points)
        mean_fx, B, mean_hx, D, moment_f, moment_h = node.map(
            "spectral_nodes", "serial", grid.shape[1], [0, 3], list(range(6))
        )(R, ca.DM(grid), ca.DM(weights).T, P)
        along = ca.inv(root) @ ca.DM(hx)  # E[g xi^T] R^-1 v(X): the Stein slope along the struts' velocities
        return mean_fx @ across + moment_f @ along, B, mean_hx @ across + moment_h @ along, D

    def _covariance(self, A, B, C, D, road_class: str, speed: float, gains: tuple) -> ca.MX:
        """The outputs' covariance ``int Re(H S H^*) df`` over the road's band (trapezoid on :data:`FREQUENCIES`
        log-spaced points), each output's transfer scaled by ``gains`` (a weighting's name, its gain; or 1).
        ``(j w - A)^-1 = (-A - j w)(A^2 + w^2 I)^-1``: one real solve per frequency."""
        n, m = A.shape[0], C.shape[0]
        low, high = (b * speed for b in excitation.ROAD_BAND)
        freq = np.geomspace(low, high, FREQUENCIES)
        trapezoid = np.zeros(freq.size)
        trapezoid[1:] += np.diff(freq) / 2
        trapezoid[:-1] += np.diff(freq) / 2
        road = road_spectrum(road_class, speed, 2 * self.system.params.vehicle.tyre_half_track, freq)
        scale = np.array([metrics.gain(g, freq) if isinstance(g, str) else np.full(freq.size, g) for g in gains])
        a, b, c, d = (
            ca.SX.sym("A", n, n),
            ca.SX.sym("B", n, B.shape[1]),
            ca.SX.sym("C", m, n),
            ca.SX.sym("D", m, D.shape[1]),
        )
        w, dw, coherence, gain = ca.SX.sym("w"), ca.SX.sym("dw"), ca.SX.sym("gamma"), ca.SX.sym("gain", m)
        y = ca.solve(a @ a + w**2 * ca.SX.eye(n), ca.horzcat(b[:, 0:2], w * b[:, 2:4]))
        real = (c @ (w * y[:, 2:4] - a @ y[:, 0:2]) + d[:, 0:2]) * ca.repmat(gain, 1, 2)
        imag = (c @ (-a @ y[:, 2:4] - w * y[:, 0:2]) + w * d[:, 2:4]) * ca.repmat(gain, 1, 2)
        S = ca.vertcat(ca.horzcat(1, coherence), ca.horzcat(coherence, 1))
        one = ca.Function(
            "spectral_frequency", [a, b, c, d, w, dw, coherence, gain], [dw * (real @ S @ real.T + imag @ S @ imag.T)]
        )
        return one.map("spectral_frequencies", "serial", freq.size, [0, 1, 2, 3], [0])(
            A,
            B,
            C,
            D,
            ca.DM(2 * math.pi * freq).T,
            ca.DM(trapezoid * road[:, 0, 0]).T,
            ca.DM(np.divide(road[:, 0, 1], road[:, 0, 0], out=np.zeros(freq.size), where=road[:, 0, 0] > 0)).T,
            ca.DM(scale),
        )


def ride(system: VehicleSystem, road_class: str = "C", speed: float = 25.0, points: int = POINTS) -> SpectralRide:
    """The ride metrics of ``system`` on an ISO 8608 road of ``road_class`` driven at ``speed`` [m/s], in the
    frequency domain (module docstring), at the system's nominal design."""
    linear = Linearisation(system, road_class, speed, points)
    R = np.array(linear.nominal)
    rms, A = (np.array(x.full()) for x in linear.response(R, linear.system.free_values))
    covariance = np.array([[R[0], R[1]], [R[1], R[2]]]) @ np.array([[R[0], R[1]], [R[1], R[2]]])
    sigma = np.sqrt(np.diag(covariance))
    pole = _unstable_pole(A)
    if pole is not None:
        raise hm.ModelError(
            f"{system.config.name}: the statistically linearised vehicle is unstable at RMS strut velocities "
            f"{sigma[0]:.3g}, {sigma[1]:.3g} m/s (a pole at {pole:.3g} 1/s)"
        )
    out = ride_metrics(rms.ravel(), system.params)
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
    """Where the spectral ``metrics`` (:func:`ride_metrics`) say the linear answer is outside its assumptions: 3
    sigma of the stroke at a stop, 3 sigma of the tyre force at the static load."""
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


#: largest number of designs of one sweep, and the designs per mapped call (one progress step)
MAX_SWEEP, SWEEP_CHUNK = 100_000, 64
#: seconds a design of a sweep takes on 2 threads, uncompiled and compiled (benchmarks ``--only spectral-sweep``:
#: 7 and 46 designs a second, rounded up), and the largest estimated work [s] of one sweep (refused above)
SECONDS_PER_DESIGN, SWEEP_LIMIT = {False: 0.15, True: 0.025}, 4 * 3600.0


def sweep_work(designs: int, jit: bool) -> float:
    """The estimated seconds of a sweep's screening of ``designs`` designs (:data:`SECONDS_PER_DESIGN`)."""
    return designs * SECONDS_PER_DESIGN[bool(jit)]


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
    and the time domain's check (:func:`time_domain`, ``seeds`` roads of ``duration`` s) of the ``best`` of them.
    One call of the mapped :meth:`Linearisation.screening` per :data:`SWEEP_CHUNK` designs over ``threads``
    threads (with ``jit`` compiled to C first, where a compiler works); a design whose fixed point fails, or whose
    linearisation is unstable, keeps its row with its ``message`` and never takes the others with it. Returns
    ``designs``, ``seconds`` (the screening's), ``jit`` ("off", "compiled" or "not compiled: ..." and why) with
    ``compile_seconds``, ``rows`` (every design, ranked, the failed ones last) and ``best`` (the checked ones, with
    ``time.*``, ``difference.*`` and ``limits``)."""
    names = tuple(inputs.mapping(grid, "grid", SpectralError))
    if names != tuple(system.free):
        raise SpectralError(f"the grid's variables {names} must be the system's free ones {tuple(system.free)}")
    values = [inputs.numbers(grid[n], f"values of {n}", SpectralError, low=0.0, low_open=True) for n in names]
    count = math.prod(len(v) for v in values)
    inputs.integer(count, "designs", SpectralError, low=1, high=MAX_SWEEP)
    inputs.integer(best, "best", SpectralError, low=0, high=min(count, 20))
    inputs.integer(threads, "threads", SpectralError, low=1, high=64)
    inputs.flag(jit, "jit", SpectralError)
    if sweep_work(count, jit) > SWEEP_LIMIT:
        raise SpectralError(
            f"{count:,} designs would take about {sweep_work(count, jit) / 3600:.2g} h to screen "
            f"({SECONDS_PER_DESIGN[bool(jit)]:g} s each{'' if jit else '; --jit compiles the screening first'}; "
            f"limit {SWEEP_LIMIT / 3600:g} h): take fewer values"
        )
    linear = Linearisation(system, road_class, speed)
    n = linear.system.expressions["X"].numel()
    began, compiled = clock.perf_counter(), "off"
    if jit:
        try:
            screening, compiled = linear.screening(jit=True), "compiled"
        except RuntimeError as err:
            compiled = f"not compiled: {str(err).splitlines()[-1]}"
    if compiled != "compiled":
        screening = linear.screening()
    compile_seconds = clock.perf_counter() - began
    designs = np.array(list(itertools.product(*values)), float).reshape(count, len(names))
    began = clock.perf_counter()
    rms, A, residual = (np.empty((count, k)) for k in (len(RAW_OUTPUTS), n * n, 1))
    for start in console.progress(range(0, count, SWEEP_CHUNK), description="spectral sweep"):
        part = slice(start, min(start + SWEEP_CHUNK, count))
        try:
            with console.captured():
                rms[part], A[part], residual[part] = simulation.mapped_call(screening, (designs[part],), threads)
        except RuntimeError:  # an algebraic variable not found at a node raises: then the chunk's designs one by one
            for i in range(part.start, part.stop):
                rms[i], A[i], residual[i] = _screened_alone(screening, designs[i])
    seconds = clock.perf_counter() - began
    rows = [_screened(dict(zip(names, x.tolist())), *at, n, system.params) for x, *at in zip(designs, rms, A, residual)]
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


def _unstable_pole(A: np.ndarray) -> complex | None:
    """The pole of the state matrix ``A`` with the largest real part where that part is positive (a neutral mode,
    the oil volume kept, is no instability), else None."""
    poles = np.linalg.eigvals(A)
    pole = poles[np.argmax(poles.real)]
    return pole if pole.real > 1e-9 * np.max(np.abs(poles)) else None


def _screened_alone(screening: ca.Function, design: np.ndarray) -> tuple[np.ndarray, ...]:
    """One design's screening outputs, NaN where its evaluation raised (an algebraic variable not found)."""
    try:
        with console.captured():
            return tuple(np.array(x.full()).ravel(order="F") for x in screening(design))
    except RuntimeError:
        return np.full(screening.numel_out(0), np.nan), np.full(screening.numel_out(1), np.nan), np.array([np.nan])


def _screened(row: dict, rms: np.ndarray, A: np.ndarray, residual: np.ndarray, n: int, params: Parameters) -> dict:
    """One design's row of :func:`sweep` from its screening (the RMS, the state matrix by columns, the fixed
    point's residual): its spectral metrics, or why it has none."""
    if not (np.isfinite(residual[0]) and residual[0] < 1e-8 and np.all(np.isfinite(rms)) and np.all(np.isfinite(A))):
        return {**row, "message": f"no fixed point of the statistical linearisation (residual {residual[0]:.2g} m/s)"}
    pole = _unstable_pole(A.reshape(n, n, order="F"))
    if pole is not None:
        return {**row, "message": f"the statistically linearised vehicle is unstable (a pole at {pole:.3g} 1/s)"}
    out = ride_metrics(rms, params)
    return {**row, **{f"spectral.{k}": v for k, v in out.items()}, "warnings": outside(out)}


def ride_metrics(rms: np.ndarray, params: Parameters) -> dict:
    """The metrics of :func:`hpmodel.metrics.of_run`'s names from the RMS of :data:`RAW_OUTPUTS` (module
    docstring)."""
    load = static_tyre_load(params)
    clearance = min(params.strut.bump_clearance, params.strut.rebound_clearance)
    stroke = max(rms[2], rms[3])
    return {
        "weighted_rms_vertical_m_per_s2": float(rms[0]),
        "weighted_rms_roll_rad_per_s2": float(rms[1]),
        "working_space_rms_m": float(stroke),
        "working_space_3sigma_over_clearance": float(3 * stroke / clearance),
        "dynamic_tyre_load_ratio": float(max(rms[4], rms[5]) / load),
    }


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
    names: tuple[str, ...] = tuple(configs.PRESETS),
    classes: tuple[str, ...] = CHECK_CLASSES,
    speeds: tuple[float, ...] = CHECK_SPEEDS,
    seeds: int = 2,
    duration: float = 20.0,
) -> list[dict]:
    """The spectral answer against the time domain's mean (:func:`time_domain`) for each configuration of ``names``
    without and with damping valves, on each road class and speed: one row per case with each metric of
    :data:`CHECK_KEYS` both ways (``spectral.*``, ``time.*``), their relative difference (``difference.*``), the
    time domain's standard errors (``standard_error.*``) and ``outside_assumptions`` where the runs reached a
    physical limit or the spectral answer says it is outside its assumptions (``limits``). A case that fails keeps
    its row, with its ``message``; the others go on."""
    rows = []
    cases = list(itertools.product(names, (("none", None), ("damping", valves.DampingValve())), classes, speeds))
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
