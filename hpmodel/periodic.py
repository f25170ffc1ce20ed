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
frequencies in one mapped call. The valve drops of a DAE enter no derivative, so they are eliminated
point by point (a Schur complement of each point's block) and the dense system in the ``N n_x`` state
unknowns is factorised by LAPACK's LU (``scipy.linalg.lu_factor``, one BLAS thread, the chunk's
frequencies on ``threads`` threads), about a millisecond for ``N n_x`` ~ 300 unknowns. A factorisation
is reused (chord steps) while each step cuts the residual norm to at most :data:`CHORD_CONTRACTION` of
its previous value. Steps are damped by backtracking until the residual norm (differential rows over
``omega``) decreases; a point outside the model's domain (NaN) counts as an increase. A DAE starts
from the valve drops consistent with its start states (pointwise Newton on ``g``).

**Converged** when a full step (Newton or chord) moves no scaled state by more than :data:`TOLERANCE`;
``residual`` is then the largest scaled residual (differential rows over ``omega``), the
periodicity error. **Resolved** when the harmonics above ``2H/3`` carry at most
:data:`TAIL_TOLERANCE` of the oscillation's amplitude (``tail``, over all scaled states); if not,
the orbit is interpolated to :data:`REFINEMENT` times the harmonics and solved again, up to
:data:`MAX_HARMONICS`.

**Continuation in frequency.** Each frequency starts from the caller's guess (for
transmissibility the linearised steady state), or from the orbit last converged at a lower frequency
where that fits better (a smaller residual); one that does not converge is tried again from the
orbits of its nearest converged neighbours below and above.

**Stability.** The largest Floquet exponent of every converged orbit, from the monodromy matrix of
the variational equation along it (:func:`_floquet`); an orbit that still needs more harmonics but is
unstable beyond doubt (exponent above :data:`FLOQUET_UNSTABLE`) is not refined: no motion settles on
it, and its caller falls back to the time march. The time march finds the attracting orbit; the tests
compare both where both converge.
"""

from __future__ import annotations

import functools
import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import NamedTuple

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import lu_factor, lu_solve
from threadpoolctl import threadpool_limits

from hpmodel import console, simulation
from hpmodel import vehicle as hv
from hpmodel.excitation import SWEPT_FREQUENCY, Excitation

__all__ = [
    "CHORD_CONTRACTION",
    "CHUNK",
    "COMPRESSIBLE",
    "differentiation_matrix",
    "expm",
    "FLOQUET_UNSTABLE",
    "MONODROMY_STEPS",
    "PeriodicError",
    "REFINEMENT",
    "resample",
    "steady_states",
    "SteadyState",
    "TAIL_TOLERANCE",
    "TOLERANCE",
]

#: harmonics of the first attempt, and the most the resolution check may double them to
HARMONICS, MAX_HARMONICS = 16, 64
#: factor by which the harmonics grow when an orbit is not resolved: the thesis' orbits' tails fall ~12
#: times from 16 to 32 harmonics, and most of those that need more than 16 are resolved at 24
REFINEMENT = 1.5
#: Newton has converged when a full step (Newton or chord) moves no scaled state by more than this
TOLERANCE = 1e-9
#: the orbit is resolved when its harmonics above 2H/3 carry at most this share of its amplitude
TAIL_TOLERANCE = 1e-3
#: Newton iterations per attempt, and step halvings per iteration
MAX_ITERATIONS, MAX_HALVINGS = 40, 12
#: a factorised Newton matrix is reused (chord steps) while each step cuts the residual norm to at
#: most this share of its previous value
CHORD_CONTRACTION = 0.3
#: steps of the monodromy product along one period (exponential midpoint rule, :func:`_floquet`): the
#: exponents of the thesis' orbits differ by < 0.5 % between 129 and 257 steps
MONODROMY_STEPS = 129
#: an orbit that still needs more harmonics is first screened for stability: one whose Floquet
#: exponent exceeds this [1/s] is unstable beyond doubt and is not refined (no motion settles on it)
FLOQUET_UNSTABLE = 1.0
#: frequencies solved together (one mapped call, their LUs side by side on the threads): memory grows
#: as CHUNK (N n_x)^2
CHUNK = 8


#: why compressible struts are not solved for their orbits
COMPRESSIBLE = (
    "compressible struts conserve the oil mass of each circuit, so their periodic orbits form a family "
    "(one per oil mass) that only the start selects: Newton does not converge on one"
)


class PeriodicError(ValueError):
    """An excitation or start that has no periodic steady state to solve for."""


@dataclass
class SteadyState:
    """The periodic orbit at one frequency: states (unscaled, order of :attr:`VehicleSystem.states`)
    and algebraic variables at the ``N`` collocation times of one period, and how it was found. Where
    Newton did not converge (``success`` False) they are its last iterate, which is finite (a step to a
    point outside the model's domain is never accepted) but no orbit."""

    frequency_hz: float
    time: np.ndarray  # (N,) [s], t_k = k T / N
    states: np.ndarray  # (N, n_x)
    algebraic: np.ndarray  # (N, n_z)
    harmonics: int
    residual: float | None
    tail: float | None
    iterations: int
    success: bool
    message: str
    #: largest real part [1/s] of the orbit's Floquet exponents (its monodromy matrix; None if not found)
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
        return (
            np.arange(points) * period / points,
            resample(self.states, points),
            resample(self.algebraic, points) if self.algebraic.size else np.zeros((points, 0)),
        )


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
    out[..., : keep + 1, :] = c[..., : keep + 1, :]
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
        self.n, self.points, self.threads = self.nx + self.nz, points, threads
        jacobian = ca.jacobian(rate, w)
        self.rate = ca.Function("rate", args, [rate])
        self.rate_jacobian = ca.Function("rate_jacobian", args, [rate, jacobian.nz[:]])
        rows, cols = jacobian.sparsity().get_triplet()
        self.pattern = np.array(rows), np.array(cols)
        if z.numel():  # the valve drops alone, for consistent starts
            alg = problem["alg"]
            self.algebraic = ca.Function("drops", args, [alg, ca.vec(ca.densify(ca.jacobian(alg, z)))])
        self.D = differentiation_matrix(points)
        self.differential = np.r_[np.ones(self.nx), np.zeros(self.nz)]
        self.K = np.kron(self.D, np.eye(self.nx))
        k = np.arange(points)[:, None, None] * self.nx
        a = np.arange(self.nx)
        self.rows, self.cols = k + a[None, :, None], k + a[None, None, :]
        self.free = np.asarray(system.free_values, dtype=float)

    def call(self, function: ca.Function, frequencies: np.ndarray, y: np.ndarray) -> list[np.ndarray]:
        """``function`` at every point of the orbits ``y`` (frequencies, points, unknowns), in one mapped
        call (:func:`hpmodel.simulation.mapped_call`). Returns its outputs, each of shape (frequencies,
        points, values)."""
        F, points = y.shape[:2]
        t = (np.arange(points)[None, :] / (points * frequencies[:, None])).ravel()
        p = np.column_stack(
            [np.zeros(t.size), np.repeat(self.free[None, :], t.size, axis=0), np.repeat(frequencies, points)]
        )
        out = simulation.mapped_call(function, (t, y.reshape(-1, self.n), p), self.threads)
        return [o.reshape(F, points, -1) for o in out]

    def blocks(self, nonzeros: np.ndarray) -> np.ndarray:
        """The dense Jacobian blocks (frequencies, points, n, n) from their structural non-zeros."""
        blocks = np.zeros(nonzeros.shape[:2] + (self.n, self.n))
        blocks[:, :, self.pattern[0], self.pattern[1]] = nonzeros
        return blocks

    def evaluate(self, frequencies: np.ndarray, y: np.ndarray, jacobian: bool = False):
        """Scaled residuals (F, N, n), differential rows over omega, and (with ``jacobian``) the Jacobian
        blocks (F, N, n, n) of the same scaling."""
        omega = 2 * math.pi * frequencies
        out = self.call(self.rate_jacobian if jacobian else self.rate, frequencies, y)
        dydt = np.einsum("kj,fjn->fkn", self.D, y) * self.differential
        weight = np.where(self.differential > 0, 1.0 / omega[:, None], 1.0)[:, None, :]  # (F, 1, n)
        residual = dydt - out[0] * weight
        if not jacobian:
            return residual
        return residual, self.blocks(out[1]) * weight[..., None]

    def factor(self, blocks: np.ndarray) -> tuple:
        """The Newton matrix of one frequency from its Jacobian blocks (N, n, n), factorised: the valve
        drops eliminated point by point (:func:`_eliminated`), the state matrix
        ``K - blockdiag(B_xx - B_xz B_zz^-1 B_zx)`` by LU. Returns what :meth:`solve` needs."""
        reduced, coupling = _eliminated(blocks, self.nx)
        matrix = self.K.copy()
        matrix[self.rows, self.cols] -= reduced
        lu = lu_factor(matrix, check_finite=False)
        if not np.all(np.isfinite(lu[0])) or np.min(np.abs(np.diagonal(lu[0]))) == 0:
            raise np.linalg.LinAlgError("singular Newton matrix")
        return lu, blocks, coupling

    def solve(self, factor: tuple, residual: np.ndarray) -> np.ndarray:
        """The step ``dy`` of one frequency with ``M dy = -R`` for its residual (N, n) and a factorised
        Newton matrix ``M`` (:meth:`factor`): ``(K - blockdiag(B_xx - B_xz B_zz^-1 B_zx)) dx = -R_x +
        B_xz B_zz^-1 R_z`` and ``dz = B_zz^-1 R_z - (B_zz^-1 B_zx) dx``."""
        lu, blocks, coupling = factor
        x = slice(0, self.nx)
        rhs = -residual[:, x]
        if self.nz:
            z = slice(self.nx, None)
            drops = np.linalg.solve(blocks[:, z, z], residual[:, z, None])[..., 0]  # B_zz^-1 R_z
            rhs = rhs + (blocks[:, x, z] @ drops[..., None])[..., 0]
        dx = lu_solve(lu, rhs.ravel(), check_finite=False).reshape(self.points, self.nx)
        if not self.nz:
            return dx
        return np.concatenate([dx, drops - (coupling @ dx[..., None])[..., 0]], axis=1)


def _eliminated(blocks: np.ndarray, nx: int) -> tuple[np.ndarray, np.ndarray | None]:
    """The state blocks with the algebraic variables eliminated, ``J_xx - J_xz J_zz^-1 J_zx`` (a Schur
    complement of each block, over any leading axes), and the coupling ``J_zz^-1 J_zx`` (None without
    algebraic variables)."""
    if blocks.shape[-1] == nx:
        return blocks, None
    x, z = slice(0, nx), slice(nx, None)
    coupling = np.linalg.solve(blocks[..., z, z], blocks[..., z, x])
    return blocks[..., x, x] - blocks[..., x, z] @ coupling, coupling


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
    for _ in range(MAX_ITERATIONS):
        g, slope = c.call(c.algebraic, frequencies, y)
        slope = slope.reshape(slope.shape[:2] + (c.nz, c.nz)).swapaxes(-1, -2)  # column-major blocks
        with np.errstate(all="ignore"):
            try:
                step = -np.linalg.solve(slope, g[..., None])[..., 0]
            except np.linalg.LinAlgError:
                break
        step = np.clip(np.nan_to_num(step), -1.0, 1.0)
        y[:, :, c.nx :] += step
        if np.max(np.abs(step)) < 1e-6:
            break
    return y


def _newton(c: _Collocation, frequencies: np.ndarray, y: np.ndarray):
    """Damped Newton on one chunk from ``y`` (scaled), each factorised Newton matrix reused while its
    steps cut the residual norm to at most :data:`CHORD_CONTRACTION` of its previous value (chord
    steps; a damped step, or a chord step that finds no decrease, asks for a new matrix). Returns
    the iterate, per-frequency converged flag, residual and iteration count."""
    F = len(frequencies)
    residual = c.evaluate(frequencies, y)
    norm = _norm(residual)
    done = np.zeros(F, dtype=bool)
    failed = ~np.isfinite(norm)
    iterations = np.zeros(F, dtype=int)
    factors: list = [None] * F
    contraction = np.ones(F)  # of the last step: > CHORD_CONTRACTION asks for a new matrix

    def factor_of(i):
        try:
            return c.factor(blocks[i])
        except np.linalg.LinAlgError:
            return None

    with ThreadPoolExecutor(c.threads) as pool:  # LAPACK releases the GIL: frequencies side by side
        for _ in range(MAX_ITERATIONS):
            active = ~(done | failed)
            if not active.any():
                break
            fresh = active & (contraction > CHORD_CONTRACTION)
            if fresh.any():
                _, blocks = c.evaluate(frequencies[fresh], y[fresh], jacobian=True)
                blocks = dict(zip(np.flatnonzero(fresh), blocks))
                for i, found in zip(blocks, pool.map(factor_of, list(blocks))):
                    factors[i] = found
                    failed[i] |= found is None
            go = np.flatnonzero(active & ~failed)
            step = np.zeros_like(y)
            for i, found in zip(go, pool.map(lambda i: c.solve(factors[i], residual[i]), go)):
                step[i] = found
            iterations[active] += 1
            alpha = np.ones(F)
            accepted = ~(active & ~failed)
            for _ in range(MAX_HALVINGS):
                at = np.flatnonzero(~accepted)  # only the frequencies still searching are evaluated
                trial = y[at] + alpha[at, None, None] * step[at]
                trial_residual = c.evaluate(frequencies[at], trial)
                new = _norm(trial_residual)
                # a step already below the tolerance cannot lower the residual any further: accept it
                small = alpha[at] * np.max(np.abs(step[at]), axis=(1, 2)) < TOLERANCE
                ok = (new <= (1 - 1e-4 * alpha[at]) * norm[at]) | small
                took = at[ok]
                contraction[took] = np.where(alpha[took] == 1.0, new[ok] / np.maximum(norm[took], 1e-300), 1.0)
                y[took], norm[took], residual[took] = trial[ok], new[ok], trial_residual[ok]
                done[took] |= (alpha[took] == 1.0) & small[ok]
                accepted[took] = True
                stalled = ~accepted & ~fresh  # a chord step is not damped: a new matrix instead
                contraction[stalled] = 1.0
                accepted |= stalled
                if accepted.all():
                    break
                alpha[~accepted] /= 2
            failed |= ~accepted
    residual = c.evaluate(frequencies, y)
    return y, done, np.max(np.abs(residual), axis=(1, 2)), iterations


def _floquet(c: _Collocation, frequencies: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Largest Floquet exponent [1/s] of each orbit: ``ln|rho| / T`` of the eigenvalues ``rho`` of the
    monodromy matrix of the variational equation ``p' = A(t) p`` along the orbit, with the valve
    drops eliminated pointwise (``A = J_xx - J_xz J_zz^-1 J_zx``, :func:`_eliminated`).

    The monodromy matrix is the product ``prod_k exp(h A(t_k))`` over ``M`` =
    :data:`MONODROMY_STEPS` steps ``h = T / M`` centred on ``t_k = k h`` (the exponential midpoint
    rule, second order; its period starts at ``-h / 2``, which leaves the multipliers unchanged), with
    ``A`` on the orbit's trigonometric interpolant. The matrix exponential keeps the stiff hydraulic
    modes (``h lambda`` ~ -100) decaying, where Hill's method on the collocation grid would have to
    sort the exponents of the fundamental strip from their copies and its spurious eigenvalues
    (Moore, *Floquet theory as a computational tool*, SIAM J. Numer. Anal. 42, 2005)."""
    M = MONODROMY_STEPS
    _, nonzeros = c.call(c.rate_jacobian, frequencies, resample(y, M))
    A, _ = _eliminated(c.blocks(nonzeros), c.nx)  # (F, M, n_x, n_x) [1/s]
    propagators = expm(A / (M * frequencies)[:, None, None, None])
    monodromy = propagators[:, 0]
    for k in range(1, M):
        monodromy = propagators[:, k] @ monodromy
    with np.errstate(divide="ignore"):
        exponents = np.log(np.abs(np.linalg.eigvals(monodromy))) * frequencies[:, None]
    return np.max(exponents, axis=1)


#: the Pade [13/13] approximant's coefficients and the 1-norm up to which it is exact to double
#: precision without scaling (Higham 2005, Table 2.3 and eq 2.1)
_PADE = (
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
)
_THETA_13 = 5.371920351148152


def expm(A: np.ndarray) -> np.ndarray:
    """Matrix exponential of each matrix of a stack ``A`` (..., n, n), by scaling and squaring with
    the Pade [13/13] approximant (Higham, *The scaling and squaring method for the matrix exponential
    revisited*, SIAM J. Matrix Anal. Appl. 26, 2005, Algorithm 2.3 at its largest degree): the stack
    scaled by ``2^-s`` until every 1-norm is at most ``theta_13``, ``r = (V - U)^-1 (V + U)`` and
    squared ``s`` times (one ``s`` for the stack: a matrix scaled further than it needs loses only
    the rounding of its extra squarings). Batched in numpy: ``scipy.linalg.expm`` loops over a stack
    in Python, 5 times slower for the 2,000 8 x 8 matrices of a monodromy chunk."""
    norm = float(np.max(np.sum(np.abs(A), axis=-2), initial=0.0))
    squarings = max(0, math.ceil(math.log2(norm / _THETA_13))) if norm > 0 else 0
    A = A / 2.0**squarings
    b = _PADE
    eye = np.broadcast_to(np.eye(A.shape[-1]), A.shape)
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A4 @ A2
    U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye
    r = np.linalg.solve(V - U, V + U)
    for _ in range(squarings):
        r = r @ r
    return r


def _tail(c: _Collocation, y: np.ndarray) -> np.ndarray:
    """Share of the oscillation's amplitude in the harmonics above 2H/3, per frequency."""
    spectrum = np.abs(np.fft.fft(y[:, :, : c.nx], axis=1)) ** 2
    h = (c.points - 1) // 2
    total = np.sum(spectrum[:, 1 : h + 1], axis=(1, 2))
    high = np.sum(spectrum[:, 2 * h // 3 + 1 : h + 1], axis=(1, 2))
    return np.sqrt(high / np.where(total > 0, total, 1.0))


def steady_states(
    system: hv.VehicleSystem,
    excitation: Excitation,
    frequencies: ArrayLike,
    start: np.ndarray,
    harmonics: int = HARMONICS,
    threads: int = 2,
) -> list[SteadyState]:
    """Periodic steady states of ``system`` under ``excitation`` at each of ``frequencies`` [Hz]
    (module docstring).

    ``excitation`` has the swept frequency :data:`hpmodel.excitation.SWEPT_FREQUENCY` as its only
    symbol (:class:`hpmodel.excitation.SweptHarmonic`). ``start`` holds each frequency's first
    guess of the states (unscaled) at an odd number of equally spaced times of its period, shape
    (frequencies, times, states). A frequency that is not found keeps its entry with ``success``
    False and the reason, and never takes the others with it.
    """
    if tuple(excitation.symbols) != (SWEPT_FREQUENCY,):
        raise PeriodicError(
            f"{excitation.label}: a periodic steady state needs the swept frequency as the "
            "excitation's only parameter (SweptHarmonic)"
        )
    if system.compressible:
        raise PeriodicError(COMPRESSIBLE)
    f = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise PeriodicError(f"frequencies {f.tolist()} are out of range: valid range is (0, inf) Hz")
    if not (isinstance(harmonics, int) and 1 <= harmonics <= MAX_HARMONICS):
        raise PeriodicError(f"harmonics = {harmonics!r} is out of range: valid range is [1, {MAX_HARMONICS}]")
    scale = np.array(system.scale)
    start = np.asarray(start, dtype=float)
    if (
        start.ndim != 3
        or start.shape[0] != f.size
        or start.shape[2] != scale.size
        or start.shape[1] % 2 == 0
        or not np.all(np.isfinite(start))
    ):
        raise PeriodicError(f"start: need finite states of shape ({f.size}, odd number of times, {scale.size})")
    order = np.argsort(f)
    nz = len(system.algebraic)
    solved: dict[int, tuple] = {}
    pending = {int(i): (resample(start[i] / scale, 2 * harmonics + 1), harmonics) for i in order}
    pending = {i: (np.concatenate([y, np.zeros((len(y), nz))], axis=1), h) for i, (y, h) in pending.items()}
    tried_from: dict[int, set] = {i: set() for i in pending}
    # one BLAS thread: the matrices are small, and BLAS threads spinning beside CasADi's (or another
    # process') make the solves many times slower on a busy machine
    with (
        console.progress(total=f.size, description=f"{f.size} periodic steady states") as bar,
        threadpool_limits(limits=1, user_api="blas"),
    ):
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
            for i, result in failed.items():  # continuation: from the nearest converged neighbours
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
        out.append(
            SteadyState(
                float(fi),
                np.arange(len(a.y)) / (len(a.y) * fi),
                a.y[:, : len(scale)] * scale,
                a.y[:, len(scale) :],
                a.harmonics,
                a.residual if a.converged else None,
                a.tail if a.converged else None,
                a.iterations,
                a.converged,
                a.message,
                a.floquet,
            )
        )
    return out


def _attempt(system, excitation, f, pending: dict, threads: int) -> dict:
    """Newton from each pending start, refining the harmonics until the orbit is resolved."""
    results = {}
    groups: dict[int, list] = {}
    for i, (_, h) in pending.items():
        groups.setdefault(h, []).append(i)
    while groups:
        h = min(groups)
        members = sorted(groups.pop(h), key=lambda i: f[i])
        c = _collocation(system, excitation, 2 * h + 1, threads)
        previous = None  # the last orbit converged at these harmonics
        for at in range(0, len(members), CHUNK):
            chunk = members[at : at + CHUNK]
            y0 = _consistent(c, f[chunk], np.stack([resample(pending[i][0], c.points) for i in chunk]))
            if previous is not None:  # continuation: the neighbour's orbit where it fits better
                near = _consistent(c, f[chunk], np.repeat(previous[None], len(chunk), axis=0))
                better = _norm(c.evaluate(f[chunk], near)) < _norm(c.evaluate(f[chunk], y0))
                y0[better] = near[better]
            y, done, residual, iterations = _newton(c, f[chunk], y0)
            tail = _tail(c, y)
            exponent = np.full(len(chunk), np.nan)
            if done.any():
                previous = y[np.flatnonzero(done)[-1]]
                exponent[done] = _floquet(c, f[chunk][done], y[done])
            # an orbit unstable beyond doubt is not worth refining: no motion settles on it
            finer = min(math.ceil(REFINEMENT * h), MAX_HARMONICS)
            refine = done & (tail > TAIL_TOLERANCE) & (h < MAX_HARMONICS) & ~(exponent > FLOQUET_UNSTABLE)
            for k, i in enumerate(chunk):
                if refine[k]:
                    groups.setdefault(finer, []).append(i)
                    pending[i] = (y[k], finer)
                    continue
                if done[k] and tail[k] > TAIL_TOLERANCE and h < MAX_HARMONICS:
                    message = (
                        f"converged at H = {h}, not resolved ({tail[k]:.2g} of the amplitude in the highest "
                        f"harmonics) and not refined: unstable (Floquet exponent {exponent[k]:+.3g} 1/s)"
                    )
                elif done[k]:
                    message = (
                        "converged"
                        if tail[k] <= TAIL_TOLERANCE
                        else f"converged, but {tail[k]:.2g} of the amplitude lies in the highest harmonics at H = {h}"
                    )
                else:
                    message = (
                        f"Newton did not converge from this start with {h} harmonics (residual "
                        f"{residual[k]:.3g} after {iterations[k]} iterations)"
                    )
                results[i] = _Attempt(
                    y[k],
                    bool(done[k]),
                    float(residual[k]),
                    int(iterations[k]),
                    h,
                    float(tail[k]),
                    message,
                    float(exponent[k]) if done[k] else None,
                )
    return results
