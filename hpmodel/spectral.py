"""Ride metrics in the frequency domain (issue 24): the response spectra of the statistically linearised vehicle on
an ISO 8608 road, checked against the mean of time-domain runs.

The road (:mod:`hpmodel.excitation`'s model, band-limited as the time-domain roads are): each track's
displacement PSD ``G_d(n) = G_d(n_0) (n / n_0)^-2`` on ISO 8608's band ``0.011 <= n <= 2.83`` cycles/m, driven at
``V`` [m/s], is ``S(f) = G_d(f / V) / V`` [m^2/Hz] (one-sided) on ``0.011 V <= f <= 2.83 V``; the two tracks are
correlated with the coherence ``gamma^2(n)`` of :func:`hpmodel.excitation.road_coherence` and no phase (they share
each sinusoid's phase in the proportion ``gamma``): ``S_lr = gamma S``.

The vehicle (:class:`hpmodel.vehicle.VehicleSystem` with its ride filters, ISO 2631-1) is linearised about its
static state by **statistical (Gaussian) linearisation**: its state matrix is the expectation of the Jacobian of
its right-hand side over the Gaussian strut velocities ``v`` of the response, ``A_eq = E[df/dX]``: along the
struts' velocities by Stein's lemma, ``E[df/dv] = E[f v^T] Sigma_v^-1`` (the least-squares linear fit of the
nonlinear force over that Gaussian; the integrand of the value, not of the slope, so that a law with a kink in
its slope at rest, the exact orifice's, is integrated to 0.3 % by 13 points instead of 6 %), in every other direction
as the mean Jacobian; both by Gauss-Hermite quadrature in the plane of the two strut velocities (:data:`POINTS`
per axis), the algebraic variables solved at each point. For a turbulent orifice ``F = c v |v|`` it gives
``c_eq = E[2 c |v|] = 2 c sqrt(2 / pi) sigma_v``. The
strut velocities' covariance is the response's own: a fixed point, iterated from :data:`START` (each new
covariance averaged with the last) until the RMS strut velocities change by less than ``tolerance``.

Each output's PSD is ``H S H^*`` with ``H(f) = C (j 2 pi f I - A)^-1 B_u T + D_u T`` (``T`` the road's
displacement to the inputs ``(x_ol, x_or, x_ol', x_or', a_y)``), its variance the integral over the band (trapezoid
on :data:`FREQUENCIES` log-spaced points). The metrics carry the names :func:`hpmodel.metrics.of_run` gives a
time-domain run: the weighted RMS of the sprung vertical (Wk) and roll (We) acceleration, the working space (the
larger RMS stroke of the two sides, and three RMS strokes over the smaller stop clearance) and the dynamic tyre
load ratio (the larger RMS tyre force about its static load, over that load).

The answer is a linear (Gaussian) one: where the time-domain runs reach a physical limit (a stop, a tyre off the
road, a chamber at its vapour pressure), or where ``3 sigma`` reaches one, the spectral answer is outside its
assumptions, and :func:`ride` says so in ``warnings``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from hpmodel import configs, console, excitation, inputs, metrics, simulation, valves
from hpmodel import model as hm
from hpmodel.params import Parameters
from hpmodel.vehicle import VehicleError, VehicleSystem

__all__ = [
    "check",
    "CHECK_CLASSES",
    "CHECK_KEYS",
    "CHECK_SPEEDS",
    "FREQUENCIES",
    "gaussian_nodes",
    "MEASURED",
    "POINTS",
    "ride",
    "road_spectrum",
    "spectra",
    "SpectralError",
    "SpectralRide",
    "START",
    "stein_slope",
    "time_domain",
    "transfer",
]

#: Gauss-Hermite points per strut velocity (their square in the plane of the two)
POINTS = 13
#: log-spaced frequencies over the road's band
FREQUENCIES = 3000
#: the RMS strut velocity [m/s] the fixed point starts from
START = 0.1
#: the shortest time [s] a time-domain run measures after its road has faded in
MEASURED = 4.0
#: the outputs the metrics read, in this order
OUTPUTS = ("xdd_s_Wk", "thetadd_s_We", "x_l", "x_r", "F_tl", "F_tr", "v_l", "v_r")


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


def gaussian_nodes(covariance: np.ndarray, points: int = POINTS) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Hermite nodes and weights of the zero-mean Gaussian of ``covariance`` (``k x k``): ``points^k`` nodes
    ``L xi`` (``L L^T`` the covariance, ``xi`` the probabilists' Hermite nodes) and their weights (summing to 1),
    so that ``E[g(v)] = sum w_i g(v_i)`` (exact for polynomials of degree below ``2 points``)."""
    xi, w = np.polynomial.hermite_e.hermegauss(points)
    w = w / w.sum()
    k = covariance.shape[0]
    grid = np.array(np.meshgrid(*[xi] * k, indexing="ij")).reshape(k, -1).T
    weights = np.prod(np.array(np.meshgrid(*[w] * k, indexing="ij")).reshape(k, -1).T, axis=1)
    vals, vecs = np.linalg.eigh((covariance + covariance.T) / 2)
    root = vecs @ np.diag(np.sqrt(np.clip(vals, 0.0, None)))
    return grid @ root.T, weights


def stein_slope(values: np.ndarray, nodes: np.ndarray, weights: np.ndarray, covariance: np.ndarray) -> np.ndarray:
    """``E[g(v) v^T] Sigma^-1``: the statistical slope ``E[dg/dv]`` of a function of a zero-mean Gaussian ``v``
    (Stein's lemma) from its ``values`` at the ``nodes`` and ``weights`` of :func:`gaussian_nodes` (one row per
    node), shape ``(outputs, k)``."""
    return np.linalg.solve(covariance, np.einsum("k,ki,kj->ji", weights, values, nodes)).T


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
    iterations: int
    converged: bool
    warnings: tuple[str, ...]


def _jacobians(system: VehicleSystem):
    """``[X, Z, u, P] ->`` the right-hand side, the residuals and the outputs :data:`OUTPUTS`, and their Jacobians
    in ``X``, ``Z`` and the inputs ``u``; the number of inputs."""
    e = system.expressions
    u = ca.vertcat(e["excitation"]["road"], e["excitation"]["a_y"])
    missing = [k for k in OUTPUTS if k not in e["outputs"]]
    if missing:
        raise SpectralError(f"the vehicle has no output {', '.join(missing)} (ride filters needed)")
    h = ca.vertcat(*[e["outputs"][k] for k in OUTPUTS])
    X, Z, P = e["X"], e["Z"], e["P"]
    parts = [e["ode"], h] + [ca.jacobian(f, v) for f in (e["ode"], e["alg"], h) for v in (X, Z, u)]
    return ca.Function("spectral_jacobians", [X, Z, u, P], parts), u.numel()


def _reduced(parts) -> tuple[np.ndarray, ...]:
    """The values and the Jacobians with the algebraic variables eliminated (``dZ/dX = -g_Z^-1 g_X``)."""
    f, h, fx, fz, fu, gx, gz, gu, hx, hz, hu = (np.array(m.full()) for m in parts)
    if gz.size:
        fx, fu = fx - fz @ np.linalg.solve(gz, gx), fu - fz @ np.linalg.solve(gz, gu)
        hx, hu = hx - hz @ np.linalg.solve(gz, gx), hu - hz @ np.linalg.solve(gz, gu)
    return f.ravel(), h.ravel(), fx, fu, hx, hu


def _algebraic(system: VehicleSystem):
    """A rootfinder of the algebraic variables at a state (still road), or None without them."""
    if not system.algebraic:
        return None
    e = system.expressions
    g = ca.substitute(
        [e["alg"]],
        [e["excitation"]["road"], e["excitation"]["a_y"], e["P"]],
        [ca.DM.zeros(4), 0, ca.reshape(ca.DM(system.free_values), e["P"].numel(), 1)],
    )[0]
    return ca.rootfinder("spectral_drops", "newton", ca.Function("g", [e["Z"], e["X"]], [g]), {"error_on_fail": True})


def ride(
    system: VehicleSystem,
    road_class: str = "C",
    speed: float = 25.0,
    tolerance: float = 1e-4,
    max_iterations: int = 60,
    points: int = POINTS,
) -> SpectralRide:
    """The ride metrics of ``system`` on an ISO 8608 road of ``road_class`` driven at ``speed`` [m/s], in the
    frequency domain (module docstring). The fixed point stops when the RMS strut velocities change by less than
    ``tolerance`` (relative) or after ``max_iterations`` (``converged`` False, and a warning)."""
    inputs.choice(road_class, "road class", tuple(excitation.ROAD_CLASSES), SpectralError)
    inputs.number(speed, "speed", SpectralError, low=0.0, high=100.0, low_open=True, unit="m/s")
    inputs.number(tolerance, "tolerance", SpectralError, low=0.0, high=0.1, low_open=True)
    inputs.integer(max_iterations, "max_iterations", SpectralError, low=1, high=1000)
    inputs.integer(points, "points", SpectralError, low=3, high=41)
    if system.compressible:
        raise SpectralError(
            f"{system.config.name}: the spectral answer is for incompressible struts: it linearises the vehicle "
            "statistically along the struts' velocities, and with compressible oil the orifices' flows follow the "
            "chambers' pressures instead (use the time domain: hpmodel ride without --spectral)"
        )
    if not system.ride_filters:
        system = dataclasses.replace(system, ride_filters=True)
    p = system.params
    jacobians, n_u = _jacobians(system)
    drops = _algebraic(system)
    X0 = np.asarray(system.equilibrium, float)
    low, high = (b * speed for b in excitation.ROAD_BAND)
    f = np.geomspace(low, high, FREQUENCIES)
    road = road_spectrum(road_class, speed, 2 * p.vehicle.tyre_half_track, f)
    T = np.zeros((f.size, n_u, 2), complex)  # road displacement -> (x_ol, x_or, x_ol', x_or', a_y)
    T[:, 0, 0] = T[:, 1, 1] = 1.0
    T[:, 2, 0] = T[:, 3, 1] = 2j * math.pi * f
    P = system.free_values

    def linear(X):
        Z = np.zeros(len(system.algebraic))
        if drops is not None:
            try:
                Z = np.array(console.solve(drops, Z, X).full()).ravel()
            except RuntimeError as err:
                raise hm.ModelError(
                    f"{system.config.name}: its algebraic variables ({', '.join(system.algebraic)}) not found at a "
                    f"point of the statistical linearisation's quadrature: {str(err).splitlines()[-1]}"
                ) from None
        return _reduced(jacobians(X, Z, np.zeros(n_u), P))

    velocity = linear(X0)[4][6:8]  # v = V X: the struts' velocities (OUTPUTS)
    lift = np.linalg.pinv(velocity)
    across = np.eye(len(X0)) - lift @ velocity  # the directions that move no strut
    covariance = START**2 * np.eye(2)
    warnings, converged, sigma = [], False, np.sqrt(np.diag(covariance))
    for iteration in range(1, max_iterations + 1):
        nodes, weights = gaussian_nodes(covariance, points)
        at = [linear(X0 + lift @ node) for node in nodes]
        mean = [sum(w * a[i] for w, a in zip(weights, at)) for i in (2, 3, 4, 5)]
        slope_f = stein_slope(np.array([a[0] for a in at]), nodes, weights, covariance)
        slope_h = stein_slope(np.array([a[1] for a in at]), nodes, weights, covariance)
        A, B = mean[0] @ across + slope_f @ velocity, mean[1]
        C, D = mean[2] @ across + slope_h @ velocity, mean[3]
        poles = np.linalg.eigvals(A)
        if np.max(poles.real) > 1e-9 * np.max(np.abs(poles)):  # a neutral mode (oil volume kept) is no instability
            raise hm.ModelError(
                f"{system.config.name}: the statistically linearised vehicle is unstable at RMS strut velocities "
                f"{sigma[0]:.3g}, {sigma[1]:.3g} m/s (a pole at {poles[np.argmax(poles.real)]:.3g} 1/s)"
            )
        covariances = np.real(np.trapezoid(spectra(transfer(A, B, C, D, f) @ T, road), f, axis=0))
        variance = np.diag(covariances)
        new = covariances[6:8, 6:8]  # the struts' velocities' (v_l, v_r)
        new_sigma = np.sqrt(np.diag(new))
        change = np.max(np.abs(new_sigma / sigma - 1))
        covariance, sigma = (covariance + new) / 2 if iteration > 1 else new, new_sigma
        if change < tolerance:
            converged = True
            break
    if not converged:
        warnings.append(
            f"the statistical linearisation did not converge in {max_iterations} iterations (last change "
            f"{change:.2g} of the RMS strut velocities)"
        )
    rms = dict(zip(OUTPUTS, np.sqrt(variance)))
    load = (p.vehicle.sprung_mass + p.vehicle.unsprung_mass) * p.vehicle.gravity / 2
    clearance = min(p.strut.bump_clearance, p.strut.rebound_clearance)
    stroke = max(rms["x_l"], rms["x_r"])
    out = {
        "weighted_rms_vertical_m_per_s2": float(rms["xdd_s_Wk"]),
        "weighted_rms_roll_rad_per_s2": float(rms["thetadd_s_We"]),
        "working_space_rms_m": float(stroke),
        "working_space_3sigma_over_clearance": float(3 * stroke / clearance),
        "dynamic_tyre_load_ratio": float(max(rms["F_tl"], rms["F_tr"]) / load),
    }
    if system.suspension.states:
        warnings.append(
            f"{system.config.name}'s links carry flows of their own ({', '.join(system.suspension.states)}): the "
            "statistical linearisation along the struts' velocities takes them at their response to those velocities "
            "alone, an approximation"
        )
    if out["working_space_3sigma_over_clearance"] >= 1:
        warnings.append(
            "3 sigma of the stroke reaches a stop: the struts meet their stops, outside the linear answer's assumptions"
        )
    if out["dynamic_tyre_load_ratio"] >= 1 / 3:
        warnings.append(
            "3 sigma of the tyre force reaches the static load: the tyres leave the road, outside the linear answer's "
            "assumptions"
        )
    return SpectralRide(out, tuple(float(s) for s in sigma), iteration, converged, tuple(warnings))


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
        dense = run.dense_series
        rest = {k: float(dense[k][0]) for k in ("x_l", "x_r")}  # the static state the run starts from
        keep = run.dense_time >= excitation.ROAD_FADE
        rows.append(metrics.of_run(run.dense_time[keep], {k: v[keep] for k, v in dense.items()}, system.params, rest))
        limits += [f"seed {seed}: {w}" for w in run.validity["warnings"]]
    keys = [k for k in rows[0] if isinstance(rows[0][k], float)]
    mean = {k: float(np.mean([r[k] for r in rows])) for k in keys}
    error = {k: float(np.std([r[k] for r in rows], ddof=1) / math.sqrt(seeds)) if seeds > 1 else None for k in keys}
    return {"metrics": mean, "standard_error": error, "limits": limits}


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
        for key in CHECK_KEYS:
            a, b = answer.metrics[key], judge["metrics"][key]
            row.update({f"spectral.{key}": a, f"time.{key}": b, f"standard_error.{key}": judge["standard_error"][key]})
            row[f"difference.{key}"] = a / b - 1
        row["limits"] = list(answer.warnings) + judge["limits"]
        row["outside_assumptions"] = bool(row["limits"])
        rows.append(row)
    return rows
