"""Periodic steady states of the roll-plane vehicle by Fourier collocation (harmonic balance).

Under an input of period ``T = 1 / f`` the response settles on a periodic orbit. Instead of
integrating until the start transient has died away (the time march of
:func:`hpmodel.transmissibility.transmissibility`, 10 s per frequency), the orbit is solved for
directly: the scaled states ``x_k`` (and algebraic variables ``z_k``, the valve drops of a DAE) at
``N = 2H + 1`` equally spaced times ``t_k = k T / N`` of one period are the unknowns of

    omega (D x)_k - f(t_k, x_k, z_k) = 0,    g(t_k, x_k, z_k) = 0,    k = 0 ... N - 1,

with ``omega = 2 pi f`` and ``D`` the differentiation matrix of the trigonometric interpolant
through the ``N`` points (exact for harmonics 0 ... H; Trefethen, *Spectral Methods in MATLAB*,
SIAM 2000, ch. 3, odd ``N``). This is harmonic balance with ``H`` harmonics written at the
collocation times, so the nonlinear laws (quadratic orifices, valves, stops, tyre contact) are
evaluated pointwise and never expanded in harmonics.

**Solver.** Newton's method with the exact Jacobian ``omega D (x) E - blockdiag(J_k)``: the
state equation and its Jacobian ``J_k`` (CasADi AD) are evaluated at every point of a chunk of
frequencies in one mapped call, and the dense system is solved by LAPACK's LU (numpy, batched over
the chunk, one BLAS thread), a few milliseconds for ``N n`` ~ 500 unknowns. Steps are damped by backtracking
until the residual norm (differential rows over ``omega``) decreases; a point outside the model's
domain (NaN) counts as an increase. A DAE starts from the valve drops consistent with its start
states (pointwise Newton on ``g``).

**Converged** when a full Newton step moves no scaled state by more than :data:`TOLERANCE`;
``residual`` is then the largest scaled residual (differential rows over ``omega``), the
periodicity error. **Resolved** when the harmonics above ``2H/3`` carry at most
:data:`TAIL_TOLERANCE` of the oscillation's amplitude (``tail``, over all scaled states); if not,
the orbit is interpolated to twice the harmonics and solved again, up to :data:`MAX_HARMONICS`.

**Continuation in frequency.** Each frequency starts from the caller's guess (for
transmissibility the linearised steady state), or from the orbit last converged at a lower frequency
where that fits better (a smaller residual); one that does not converge is tried again from the
orbits of its nearest converged neighbours below and above.

**Stability.** The largest Floquet exponent of every orbit (Hill's method, :func:`_floquet`), first at
:data:`FLOQUET_HARMONICS` and repeated at the orbit's own harmonics near the limit; an orbit that still
needs more harmonics but is unstable beyond doubt (exponent above :data:`FLOQUET_UNSTABLE` at the
coarse check) is not refined: no motion settles on it, and its caller falls back to the time march.
The time march finds the attracting orbit; the tests compare both where both converge.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import NamedTuple

import casadi as ca
import numpy as np
from threadpoolctl import threadpool_limits

from hpmodel import console, simulation, vehicle as hv
from hpmodel.excitation import Excitation, SWEPT_FREQUENCY

#: harmonics of the first attempt, and the most the resolution check may double them to
HARMONICS, MAX_HARMONICS = 16, 64
#: Newton has converged when a full step moves no scaled state by more than this
TOLERANCE = 1e-9
#: the orbit is resolved when its harmonics above 2H/3 carry at most this share of its amplitude
TAIL_TOLERANCE = 1e-3
#: Newton iterations per attempt, and step halvings per iteration
MAX_ITERATIONS, MAX_HALVINGS = 40, 12
#: harmonics of the Floquet check (Hill's method), and the exponent [1/s] above which it is
#: repeated with the orbit's own harmonics (close to the stability limit the coarse one may err)
FLOQUET_HARMONICS, FLOQUET_RECHECK = 8, -1.0
#: an orbit that still needs more harmonics is first screened by the coarse Floquet check: one whose
#: exponent exceeds this [1/s] is unstable beyond doubt and is not refined (no motion settles on it)
FLOQUET_UNSTABLE = 1.0
#: frequencies solved together (one mapped call, one batched LU): memory grows as CHUNK (N n)^2
CHUNK = 8


#: why compressible struts are not solved for their orbits
COMPRESSIBLE = ("compressible struts conserve the oil mass of each circuit, so their periodic orbits form a family "
                "(one per oil mass) that only the start selects: Newton does not converge on one")


class PeriodicError(ValueError):
    """An excitation or start that has no periodic steady state to solve for."""


@dataclass
class SteadyState:
    """The periodic orbit at one frequency: states (unscaled, order of :attr:`VehicleSystem.states`)
    and algebraic variables at the ``N`` collocation times of one period, and how it was found. Where
    Newton did not converge (``success`` False) they are its last iterate, which is finite (a step to a
    point outside the model's domain is never accepted) but no orbit."""

    frequency_hz: float
    time: np.ndarray            # (N,) [s], t_k = k T / N
    states: np.ndarray          # (N, n_x)
    algebraic: np.ndarray       # (N, n_z)
    harmonics: int
    residual: float | None
    tail: float | None
    iterations: int
    success: bool
    message: str
    #: largest real part [1/s] of the orbit's Floquet exponents (Hill's method; None if not found)
    floquet: float | None = None

    @property
    def stable(self) -> bool:
        """Whether the orbit attracts nearby motions (every Floquet exponent in the left half-plane)."""
        return self.floquet is not None and self.floquet < 0

    def amplitude(self, index: int) -> float:
        """Amplitude of the fundamental of state ``index`` (``|c_1| 2 / N`` of its DFT)."""
        c = np.fft.fft(self.states[:, index])
        return float(2 * abs(c[1]) / len(c))

    def resampled(self, points: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Times, states and algebraic variables on ``points`` (odd) equally spaced times of the
        period, by trigonometric interpolation of the orbit."""
        period = 1.0 / self.frequency_hz
        return (np.arange(points) * period / points, resample(self.states, points),
                resample(self.algebraic, points) if self.algebraic.size else np.zeros((points, 0)))


class _Attempt(NamedTuple):
    """How Newton ended at one frequency: the scaled iterate (states and algebraic variables) and its
    measures."""

    y: np.ndarray
    converged: bool
    residual: float
    iterations: int
    harmonics: int
    tail: float
    message: str
    floquet: float | None


def differentiation_matrix(points: int) -> np.ndarray:
    """Periodic spectral differentiation matrix on ``points`` (odd) equally spaced nodes of
    ``[0, 2 pi)``: ``D_jk = (-1)^(j-k) / (2 sin((j - k) h / 2))``, ``h = 2 pi / points``, zero
    diagonal (Trefethen 2000, eq 3.10 for odd N)."""
    if points < 3 or points % 2 == 0:
        raise PeriodicError(f"points = {points} must be odd and at least 3")
    h = 2 * math.pi / points
    d = np.subtract.outer(np.arange(points), np.arange(points))
    with np.errstate(divide="ignore"):
        D = 0.5 * (-1.0) ** d / np.sin(d * h / 2)
    D[d == 0] = 0.0
    return D


def resample(values: np.ndarray, points: int) -> np.ndarray:
    """Trigonometric interpolation of ``values`` (rows: an odd number of equally spaced times of
    one period; any leading axes before them) onto ``points`` (odd) equally spaced times."""
    n = values.shape[-2]
    if n == points:
        return values.copy()
    c = np.fft.fft(values, axis=-2)
    h, hp = (n - 1) // 2, (points - 1) // 2
    keep = min(h, hp)
    out = np.zeros(values.shape[:-2] + (points, values.shape[-1]), dtype=complex)
    out[..., :keep + 1, :] = c[..., :keep + 1, :]
    if keep:
        out[..., -keep:, :] = c[..., -keep:, :]
    return np.real(np.fft.ifft(out, axis=-2)) * points / n


class _Collocation:
    """The collocated residual of one system and excitation at ``N`` points per period, over a
    chunk of frequencies."""

    def __init__(self, system: hv.VehicleSystem, excitation: Excitation, points: int, threads: int):
        problem, _ = simulation.problem(system, excitation)
        z = problem.get("z", ca.SX(0, 1))
        rate = ca.vertcat(problem["ode"], problem.get("alg", ca.SX(0, 1)))
        w = ca.vertcat(problem["x"], z)
        args = [problem["t"], w, problem["p"]]
        self.nx, self.nz = problem["x"].numel(), z.numel()
        self.n, self.points = self.nx + self.nz, points
        jacobian = ca.jacobian(rate, w)
        self.residual = _mapped(ca.Function("rate", args, [rate]), points * CHUNK, threads)
        self.jacobian = _mapped(ca.Function("rate_jacobian", args, [rate, jacobian.nz[:]]), points * CHUNK, threads)
        rows, cols = jacobian.sparsity().get_triplet()
        self.pattern = np.array(rows), np.array(cols)
        if z.numel():                         # the valve drops alone, for consistent starts
            alg = problem["alg"]
            self.algebraic = _mapped(ca.Function("drops", args, [alg, ca.densify(ca.jacobian(alg, z))]),
                                     points * CHUNK, threads)
        self.D = differentiation_matrix(points)
        self.differential = np.r_[np.ones(self.nx), np.zeros(self.nz)]
        self.K = np.kron(self.D, np.diag(self.differential))
        k = np.arange(points)[:, None, None] * self.n
        a = np.arange(self.n)
        self.rows = np.broadcast_to(k + a[None, :, None], (points, self.n, self.n))
        self.cols = np.broadcast_to(k + a[None, None, :], (points, self.n, self.n))
        self.free = np.asarray(system.free_values, dtype=float)

    def inputs(self, frequencies: np.ndarray, y: np.ndarray):
        """Times, stacked unknowns and parameters of a chunk (padded to CHUNK frequencies)."""
        pad = CHUNK - len(frequencies)
        f = np.r_[frequencies, np.repeat(frequencies[-1:], pad)]
        y = np.concatenate([y, np.repeat(y[-1:], pad, axis=0)])
        t = (np.arange(self.points)[None, :] / (self.points * f[:, None])).ravel()
        p = np.vstack([np.zeros((1, t.size)), np.repeat(self.free[:, None], t.size, axis=1),
                       np.repeat(f, self.points)[None, :]])
        return t, y.reshape(-1, self.n).T, p

    def evaluate(self, frequencies: np.ndarray, y: np.ndarray, jacobian: bool = False):
        """Scaled residuals (F, N, n), differential rows over omega, and (with ``jacobian``) the
        Newton matrices (F, N n, N n) of the same scaling."""
        F, omega = len(frequencies), 2 * math.pi * frequencies
        t, w, p = self.inputs(frequencies, y)
        out = (self.jacobian if jacobian else self.residual)(t, w, p)
        rate = np.array((out[0] if jacobian else out).full()).T[:F * self.points].reshape(F, self.points, self.n)
        dydt = np.einsum("kj,fjn->fkn", self.D, y) * self.differential
        weight = np.where(self.differential > 0, 1.0 / omega[:, None], 1.0)[:, None, :]   # (F, 1, n)
        residual = dydt - rate * weight
        if not jacobian:
            return residual
        nonzeros = np.array(out[1].full()).T[:F * self.points].reshape(F, self.points, -1)
        blocks = np.zeros((F, self.points, self.n, self.n))
        blocks[:, :, self.pattern[0], self.pattern[1]] = nonzeros
        blocks *= weight[:, :, :, None]
        matrix = np.repeat(self.K[None], F, axis=0)
        matrix[:, self.rows, self.cols] -= blocks
        return residual, matrix


@functools.lru_cache(maxsize=16)
def _mapped(function: ca.Function, count: int, threads: int) -> ca.Function:
    return function.map(count, "thread", threads)


@functools.lru_cache(maxsize=8)
def _collocation(system: hv.VehicleSystem, excitation: Excitation, points: int, threads: int) -> _Collocation:
    return _Collocation(system, excitation, points, threads)


def _norm(residual: np.ndarray) -> np.ndarray:
    """Residual norm per frequency (inf where not finite)."""
    norm = np.sqrt(np.sum(residual.reshape(len(residual), -1) ** 2, axis=1))
    return np.where(np.isfinite(norm), norm, np.inf)


def _consistent(c: _Collocation, frequencies: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``y`` with its algebraic variables solved pointwise for its states (Newton on ``g``; the drops are
    normalised, so each step is clipped to 1 and 1e-6 is converged enough for a start)."""
    if not c.nz:
        return y
    y = y.copy()
    F = len(frequencies)
    for _ in range(MAX_ITERATIONS):
        g, slope = (np.array(m.full()) for m in c.algebraic(*c.inputs(frequencies, y)))
        g = g.T[:F * c.points].reshape(F, c.points, c.nz)
        slope = slope.reshape(c.nz, -1, c.nz)[:, :F * c.points].transpose(1, 0, 2).reshape(F, c.points, c.nz, c.nz)
        with np.errstate(all="ignore"):
            try:
                step = -np.linalg.solve(slope, g[..., None])[..., 0]
            except np.linalg.LinAlgError:
                break
        step = np.clip(np.nan_to_num(step), -1.0, 1.0)
        y[:, :, c.nx:] += step
        if np.max(np.abs(step)) < 1e-6:
            break
    return y


def _newton(c: _Collocation, frequencies: np.ndarray, y: np.ndarray):
    """Damped Newton on one chunk from ``y`` (scaled). Returns the iterate, per-frequency converged
    flag, residual and iteration count."""
    F = len(frequencies)
    residual = c.evaluate(frequencies, y)
    norm = _norm(residual)
    done = np.zeros(F, dtype=bool)
    failed = ~np.isfinite(norm)
    iterations = np.zeros(F, dtype=int)
    for _ in range(MAX_ITERATIONS):
        active = ~(done | failed)
        if not active.any():
            break
        residual, matrix = c.evaluate(frequencies, y, jacobian=True)
        step = np.zeros_like(y)
        for i in np.flatnonzero(active):
            try:
                step[i] = np.linalg.solve(matrix[i], -residual[i].ravel()).reshape(c.points, c.n)
            except np.linalg.LinAlgError:
                failed[i] = True
        iterations[active] += 1
        alpha = np.where(active & ~failed, 1.0, 0.0)
        accepted = ~(active & ~failed)
        for _ in range(MAX_HALVINGS):
            trial = y + alpha[:, None, None] * step
            new = _norm(c.evaluate(frequencies, trial))
            ok = ~accepted & (new <= (1 - 1e-4 * alpha) * norm)
            # a step already below the tolerance cannot lower the residual any further: accept it
            ok |= ~accepted & (alpha * np.max(np.abs(step), axis=(1, 2)) < TOLERANCE)
            y[ok], norm[ok] = trial[ok], new[ok]
            done |= ok & (alpha == 1.0) & (np.max(np.abs(step), axis=(1, 2)) < TOLERANCE)
            accepted |= ok
            if accepted.all():
                break
            alpha[~accepted] /= 2
        failed |= ~accepted
    residual = c.evaluate(frequencies, y)
    return y, done, np.max(np.abs(residual), axis=(1, 2)), iterations


def _floquet(c: _Collocation, frequencies: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Largest real part [1/s] of the orbits' Floquet exponents, by Hill's method: the exponents
    ``mu`` of the variational equation ``p' = J(t) p`` solve ``(D - J / omega) p = -(mu / omega) p``
    on the collocation grid, so they are ``-omega`` times the eigenvalues of the Newton matrix, the
    valve drops eliminated first (their rows carry no derivative: a Schur complement, pointwise).
    Of its ``N n_x`` eigenvalues the ``n_x`` with the smallest imaginary part are the exponents in
    the fundamental strip ``|Im mu| <= omega / 2``; the others are their copies shifted by multiples of
    ``omega`` and the truncation's spurious ones (Moore, *Floquet theory as a computational tool*,
    SIAM J. Numer. Anal. 42, 2005)."""
    _, matrix = c.evaluate(frequencies, y, jacobian=True)
    x = (np.arange(c.points)[:, None] * c.n + np.arange(c.nx)[None, :]).ravel()
    out = np.empty(len(frequencies))
    for i, m in enumerate(matrix):
        reduced = m[np.ix_(x, x)]
        if c.nz:
            z = (np.arange(c.points)[:, None] * c.n + c.nx + np.arange(c.nz)[None, :]).ravel()
            reduced = reduced - m[np.ix_(x, z)] @ np.linalg.solve(m[np.ix_(z, z)], m[np.ix_(z, x)])
        lam = np.linalg.eigvals(reduced)
        strip = lam[np.argsort(np.abs(lam.imag))[:c.nx]]
        out[i] = float(np.max(-2 * math.pi * frequencies[i] * strip.real))
    return out


def _tail(c: _Collocation, y: np.ndarray) -> np.ndarray:
    """Share of the oscillation's amplitude in the harmonics above 2H/3, per frequency."""
    spectrum = np.abs(np.fft.fft(y[:, :, :c.nx], axis=1)) ** 2
    h = (c.points - 1) // 2
    total = np.sum(spectrum[:, 1:h + 1], axis=(1, 2))
    high = np.sum(spectrum[:, 2 * h // 3 + 1:h + 1], axis=(1, 2))
    return np.sqrt(high / np.where(total > 0, total, 1.0))


def steady_states(system: hv.VehicleSystem, excitation: Excitation, frequencies, start: np.ndarray,
                  harmonics: int = HARMONICS, threads: int = 2) -> list[SteadyState]:
    """Periodic steady states of ``system`` under ``excitation`` at each of ``frequencies`` [Hz]
    (module docstring).

    ``excitation`` has the swept frequency :data:`hpmodel.excitation.SWEPT_FREQUENCY` as its only
    symbol (:class:`hpmodel.excitation.SweptHarmonic`). ``start`` holds each frequency's first
    guess of the states (unscaled) at an odd number of equally spaced times of its period, shape
    (frequencies, times, states). A frequency that is not found keeps its entry with ``success``
    False and the reason, and never takes the others with it.
    """
    if tuple(excitation.symbols) != (SWEPT_FREQUENCY,):
        raise PeriodicError(f"{excitation.label}: a periodic steady state needs the swept frequency as the "
                            "excitation's only parameter (SweptHarmonic)")
    if system.compressible:
        raise PeriodicError(COMPRESSIBLE)
    f = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise PeriodicError(f"frequencies {f.tolist()} are out of range: valid range is (0, inf) Hz")
    if not (isinstance(harmonics, int) and 1 <= harmonics <= MAX_HARMONICS):
        raise PeriodicError(f"harmonics = {harmonics!r} is out of range: valid range is [1, {MAX_HARMONICS}]")
    scale = np.array(system.scale)
    start = np.asarray(start, dtype=float)
    if start.ndim != 3 or start.shape[0] != f.size or start.shape[2] != scale.size or start.shape[1] % 2 == 0 \
            or not np.all(np.isfinite(start)):
        raise PeriodicError(f"start: need finite states of shape ({f.size}, odd number of times, {scale.size})")
    order = np.argsort(f)
    nz = len(system.algebraic)
    solved: dict[int, tuple] = {}
    pending = {int(i): (resample(start[i] / scale, 2 * harmonics + 1), harmonics) for i in order}
    pending = {i: (np.concatenate([y, np.zeros((len(y), nz))], axis=1), h) for i, (y, h) in pending.items()}
    tried_from: dict[int, set] = {i: set() for i in pending}
    # one BLAS thread: the matrices are small, and BLAS threads spinning beside CasADi's (or another
    # process') make the solves many times slower on a busy machine
    with console.progress(total=f.size, description=f"{f.size} periodic steady states") as bar, \
            threadpool_limits(limits=1, user_api="blas"):
        while pending:
            results = _attempt(system, excitation, f, pending, threads)
            failed = {}
            for i, result in results.items():
                if result.converged:
                    solved[i] = result
                    bar.update(1)
                else:
                    failed[i] = result
            pending = {}
            for i, result in failed.items():          # continuation: from the nearest converged neighbours
                below = [j for j in solved if f[j] < f[i] and solved[j].converged]
                above = [j for j in solved if f[j] > f[i] and solved[j].converged]
                near = [max(below, key=lambda j: f[j])] if below else []
                near += [min(above, key=lambda j: f[j])] if above else []
                near = [j for j in near if j not in tried_from[i]]
                if near:
                    tried_from[i].add(near[0])
                    pending[i] = (solved[near[0]].y, solved[near[0]].harmonics)
                else:
                    solved[i] = result
                    bar.update(1)
    out = []
    for i, fi in enumerate(f):
        a = solved[i]
        out.append(SteadyState(float(fi), np.arange(len(a.y)) / (len(a.y) * fi), a.y[:, :len(scale)] * scale,
                               a.y[:, len(scale):], a.harmonics, a.residual if a.converged else None,
                               a.tail if a.converged else None, a.iterations, a.converged, a.message, a.floquet))
    return out


def _stability(system, excitation, c: _Collocation, frequencies: np.ndarray, y: np.ndarray, threads: int
               ) -> np.ndarray:
    """Largest Floquet exponent [1/s] of each orbit: by :func:`_floquet` at :data:`FLOQUET_HARMONICS`,
    repeated at the orbit's own harmonics where it exceeds :data:`FLOQUET_RECHECK`."""
    h = (c.points - 1) // 2
    if h <= FLOQUET_HARMONICS:
        return _floquet(c, frequencies, y)
    coarse = _collocation(system, excitation, 2 * FLOQUET_HARMONICS + 1, threads)
    exponent = _floquet(coarse, frequencies, resample(y, coarse.points))
    near = np.flatnonzero(exponent > FLOQUET_RECHECK)
    if near.size:
        exponent[near] = _floquet(c, frequencies[near], y[near])
    return exponent


def _attempt(system, excitation, f, pending: dict, threads: int) -> dict:
    """Newton from each pending start, refining the harmonics until the orbit is resolved."""
    results = {}
    groups: dict[int, list] = {}
    for i, (y, h) in pending.items():
        groups.setdefault(h, []).append(i)
    while groups:
        h = min(groups)
        members = sorted(groups.pop(h), key=lambda i: f[i])
        c = _collocation(system, excitation, 2 * h + 1, threads)
        previous = None                        # the last orbit converged at these harmonics
        for at in range(0, len(members), CHUNK):
            chunk = members[at:at + CHUNK]
            y0 = _consistent(c, f[chunk], np.stack([resample(pending[i][0], c.points) for i in chunk]))
            if previous is not None:           # continuation: the neighbour's orbit where it fits better
                near = _consistent(c, f[chunk], np.repeat(previous[None], len(chunk), axis=0))
                better = _norm(c.evaluate(f[chunk], near)) < _norm(c.evaluate(f[chunk], y0))
                y0[better] = near[better]
            y, done, residual, iterations = _newton(c, f[chunk], y0)
            tail = _tail(c, y)
            if done.any():
                previous = y[np.flatnonzero(done)[-1]]
            refine = done & (tail > TAIL_TOLERANCE) & (2 * h <= MAX_HARMONICS)
            exponent = np.full(len(chunk), np.nan)
            if refine.any() and h > FLOQUET_HARMONICS:       # unstable beyond doubt: not worth refining
                coarse = _collocation(system, excitation, 2 * FLOQUET_HARMONICS + 1, threads)
                ask = np.flatnonzero(refine)
                screen = _floquet(coarse, f[chunk][ask], resample(y[ask], coarse.points))
                unstable = ask[screen > FLOQUET_UNSTABLE]
                exponent[unstable] = screen[screen > FLOQUET_UNSTABLE]
                refine[unstable] = False
            final = np.flatnonzero(done & ~refine & np.isnan(exponent))
            if final.size:
                exponent[final] = _stability(system, excitation, c, f[chunk][final], y[final], threads)
            for k, i in enumerate(chunk):
                if refine[k]:
                    groups.setdefault(2 * h, []).append(i)
                    pending[i] = (y[k], 2 * h)
                    continue
                if done[k] and tail[k] > TAIL_TOLERANCE and 2 * h <= MAX_HARMONICS:
                    message = f"converged at H = {h}, not resolved ({tail[k]:.2g} of the amplitude in the highest " \
                              f"harmonics) and not refined: unstable (Floquet exponent {exponent[k]:+.3g} 1/s at " \
                              f"H = {FLOQUET_HARMONICS})"
                elif done[k]:
                    message = "converged" if tail[k] <= TAIL_TOLERANCE else \
                        f"converged, but {tail[k]:.2g} of the amplitude lies in the highest harmonics at H = {h}"
                else:
                    message = f"Newton did not converge from this start with {h} harmonics (residual " \
                              f"{residual[k]:.3g} after {iterations[k]} iterations)"
                results[i] = _Attempt(y[k], bool(done[k]), float(residual[k]), int(iterations[k]), h, float(tail[k]),
                                      message, float(exponent[k]) if done[k] else None)
    return results
