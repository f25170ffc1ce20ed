"""Buffered CasADi calls: a function at many points through its ``map``, straight into numpy arrays."""

from __future__ import annotations

import functools
from collections.abc import Sequence

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

__all__ = ["MAP_CHUNK", "bind", "mapped", "mapped_call", "rows"]

#: points per call of :func:`mapped_call`
MAP_CHUNK = 4096


def mapped_call(function: ca.Function, args: tuple, threads: int = 1) -> list[np.ndarray]:
    """``function`` at each of ``count`` points by its ``map`` (over ``threads`` threads), writing straight
    into numpy arrays: each argument an array of ``count`` rows (or a vector of ``count`` values), each
    output returned as an array (count, values). CasADi's buffered call: it stores an (n, m) matrix
    column by column, the bytes of a row-major (m, n) array, so nothing is converted (``DM.full()``
    cost a fifth of a dense evaluation). The points go :data:`MAP_CHUNK` at a time: CasADi builds a
    map in time proportional to its size (30 ms for the 40,001 points of a 10 s road's dense grid)."""
    args = [np.ascontiguousarray(np.reshape(a, (len(a), -1)), dtype=float) for a in args]
    count = len(args[0])
    out = [np.empty((count, function.numel_out(i))) for i in range(function.n_out())]
    for start in range(0, count, MAP_CHUNK):
        part = slice(start, min(start + MAP_CHUNK, count))
        buffer, evaluate = mapped(function, part.stop - part.start, threads).buffer()
        bind(buffer, [a[part] for a in args], [o[part] for o in out])
        evaluate()
    return out


def bind(buffer: ca.FunctionBuffer, args: Sequence[np.ndarray], results: Sequence[np.ndarray]) -> None:
    """Point a CasADi function buffer's inputs and outputs at numpy arrays (C-contiguous, float). An
    empty array is left unbound (a null pointer, which CasADi reads as zeros and skips as an output):
    the address numpy gives an empty array is arbitrary, and CasADi refuses one that falls inside its
    work vector ("Memory corruption detected for input ..."), at random from run to run."""
    for i, a in enumerate(args):
        if a.size:
            buffer.set_arg(i, memoryview(a))
    for i, o in enumerate(results):
        if o.size:
            buffer.set_res(i, memoryview(o))


@functools.lru_cache(maxsize=128)
def mapped(function: ca.Function, n: int, threads: int = 1) -> ca.Function:
    """``function`` mapped over ``n`` points (a sweep's designs, a grid's times) on ``threads`` threads,
    built once per size."""
    return function.map(n, "thread", threads) if threads > 1 else function.map(n)


def rows(
    function: ca.Function, names: Sequence[str], time: np.ndarray, X: np.ndarray, Z: np.ndarray, P: ArrayLike
) -> dict[str, np.ndarray]:
    """Rows of ``function`` evaluated at every output time in one vectorised call."""
    if not len(time):
        return {k: np.zeros(0) for k in names}
    Zt = Z if Z.size else np.zeros((len(time), 0))
    (out,) = mapped_call(function, (time, X, Zt, np.tile(np.ravel(P), (len(time), 1))))
    return dict(zip(names, out.T))
