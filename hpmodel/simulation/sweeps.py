"""Many designs over one output grid (:func:`sweep`), in process on threads or on Dask workers, each judged as
one run is (:func:`hpmodel.simulation.integration.judge`): one failed design never discards the others."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from numpy.typing import ArrayLike

from hpmodel import console, inputs
from hpmodel import vehicle as hv
from hpmodel.excitation import Excitation
from hpmodel.simulation import integration, results

__all__ = ["CHUNK_PER_THREAD", "sweep", "sweep_summaries", "SWEEP_SUMMARY_STEP"]

#: designs per thread in one threaded map call of a sweep (a progress step)
CHUNK_PER_THREAD = 4


#: spacing [s] of a sweep's evaluation when its output grid is coarser (peaks per design come from it)
SWEEP_SUMMARY_STEP = 0.01


def sweep_summaries(
    system: hv.VehicleSystem,
    excitation: Excitation,
    duration: float,
    values: dict[str, list[float]],
    output_step: float = 0.01,
    threads: int = 2,
    rtol: float = 1e-7,
    atol: float = 1e-8,
    excitation_values: ArrayLike | None = None,
    scheduler: str | None = None,
    chunk: int | None = None,
    time_limit: float = integration.TIME_LIMIT,
) -> list[dict]:
    """:meth:`Sweep.summaries` of :func:`sweep`, one row per design in design order; with ``scheduler``
    each chunk of ``chunk`` designs is swept whole on a Dask worker (integration, judging and summaries:
    :func:`hpmodel.cluster.map_summaries`) and only its rows travel back, not the designs' histories
    (64 kB a design at 10 ms output). A chunk whose worker fails leaves its designs' rows with the reason."""
    if scheduler is None:
        return sweep(
            system,
            excitation,
            duration,
            values,
            output_step,
            threads,
            rtol,
            atol,
            excitation_values=excitation_values,
            time_limit=time_limit,
        ).summaries()
    from hpmodel import cluster

    return cluster.map_summaries(
        system,
        excitation,
        duration,
        values,
        output_step,
        rtol,
        atol,
        excitation_values,
        scheduler,
        cluster.CHUNK if chunk is None else chunk,
        time_limit,
    )


def sweep(
    system: hv.VehicleSystem,
    excitation: Excitation,
    duration: float,
    values: dict[str, list[float]],
    output_step: float = 0.01,
    threads: int = 2,
    rtol: float = 1e-7,
    atol: float = 1e-8,
    excitation_values: ArrayLike | None = None,
    start: ArrayLike | None = None,
    scheduler: str | None = None,
    chunk: int | None = None,
    max_steps: int = integration.MAX_STEPS,
    jit: bool = False,
    time_limit: float = integration.TIME_LIMIT,
) -> results.Sweep:
    """Integrate ``system`` for every design in one call of CasADi's ``map`` over ``threads``
    threads, from the nominal static equilibrium. A design sets the strut parameters of
    ``values`` (equal-length lists keyed by :data:`hpmodel.suspension.FREE` names; may be empty)
    and, for an excitation with symbolic parameters, their values (``excitation_values``, one
    row per design). ``start`` gives each design's initial states (one row per design; default:
    the static equilibrium). Each design has the budget of :func:`simulate`: at most ``max_steps`` internal
    solver steps per interval and ``time_limit`` seconds of wall clock (more is reported as a failure
    there). ``jit`` compiles the right-hand side first, as in
    :func:`simulate` (in-process only; :attr:`Sweep.jit` says whether it was).

    Every design is judged as :func:`simulate` judges a run (the same range checks): one that fails
    says where and why in ``messages`` and never discards the others.

    With ``scheduler`` (``"local"``, ``"local:N"`` or a Dask scheduler's address) the designs run in
    chunks of ``chunk`` (default :data:`hpmodel.cluster.CHUNK`) on Dask workers, one CasADi call per
    chunk (:mod:`hpmodel.cluster`), results in design order; without it Dask is not imported.

    Raises
    ------
    integration.SimulationError
        For a design outside a parameter's valid range, or settings that cannot be swept.
    """
    integration.check(system, excitation, duration, output_step, rtol, atol, jit, time_limit, max_steps)
    names = tuple(inputs.mapping(values, "values", integration.SimulationError))
    columns = [inputs.numbers(values[k], f"values of {k}", integration.SimulationError, scalar=True) for k in names]
    if excitation.symbols:
        given = inputs.numbers(
            np.ravel(excitation_values)
            if isinstance(excitation_values, (list, tuple, np.ndarray))
            else excitation_values,
            "excitation_values",
            integration.SimulationError,
        )
        columns += list(given.reshape(-1, len(excitation.symbols)).T)
    elif excitation_values is not None:
        raise integration.SimulationError(f"{excitation.label} has no symbolic parameters for excitation_values")
    if not columns or len({c.size for c in columns}) != 1 or columns[0].size == 0:
        raise integration.SimulationError(
            "sweep values: give one or more parameters with the same number (> 0) of designs"
        )
    designs = np.column_stack(columns)
    for row in designs:  # every design must be a valid parameter set
        system.with_design({k: float(v) for k, v in zip(names, row)})
    if not np.all(np.isfinite(designs)):
        raise integration.SimulationError("sweep values must be finite")
    inputs.integer(threads, "threads", integration.SimulationError, low=1, high=64)
    if jit and scheduler is not None:
        raise integration.SimulationError(
            "jit goes with in-process sweeps: a worker would need the compiler and the "
            "compiled library's folder; leave out jit or the scheduler"
        )
    swept = _swept(system, names)
    max_step = integration.default_max_step(excitation, duration, output_step)
    # sweeps evaluate no finer than SWEEP_SUMMARY_STEP (their default grid), peaks refined between samples
    key = (duration, output_step, SWEEP_SUMMARY_STEP if output_step > SWEEP_SUMMARY_STEP else None)
    integration.check_size(integration.samples(*key), integration.sweep_columns(swept), len(designs), excitation)
    f = swept.functions(excitation)
    time, output = integration.times(*key)
    calls, _, compiled = integration.plan(swept, excitation, time, rtol, atol, max_step, max_steps, jit)
    scale = np.array(swept.scale)
    x0 = np.tile(swept.equilibrium, (len(designs), 1)) if start is None else np.asarray(start, dtype=float)
    if x0.shape != (len(designs), len(scale)) or not np.all(np.isfinite(x0)):
        raise integration.SimulationError(f"start: need finite initial states of shape {(len(designs), len(scale))}")
    x0 = x0 / scale
    p = np.column_stack([np.zeros(len(designs)), designs])
    z0 = np.zeros((len(designs), len(swept.algebraic)))
    watch = integration.watch(swept)
    if scheduler is not None:
        from hpmodel import cluster

        X, Z, errors, stopped = cluster.map_designs(
            calls, time, x0, z0, p, scheduler, cluster.CHUNK if chunk is None else chunk, 1, time_limit, watch
        )
    else:
        # chunks of CHUNK_PER_THREAD designs per thread, marched side by side, so that progress shows
        size, parts = CHUNK_PER_THREAD * threads, []
        for start_at in console.progress(range(0, len(designs), size), description=f"{len(designs)} designs"):
            part = slice(start_at, start_at + size)
            parts.append(integration.march(calls, time, x0[part], z0[part], p[part], threads, time_limit, watch))
        X, Z = (np.concatenate([part[i] for part in parts]) for i in (0, 1))
        errors, stopped = ([e for part in parts for e in part[i]] for i in (2, 3))
    judged = [
        integration.judge(swept, excitation, f, time, X[d], Z[d], p[d], errors[d], rtol, atol, max_step, stopped[d])
        for d in range(len(designs))
    ]  # the checks of simulate, design by design
    reached, messages = [n for n, _ in judged], [m for _, m in judged]
    X = X.transpose(0, 2, 1) * scale[None, :, None]
    return results.Sweep(
        time,
        swept.states,
        designs,
        X,
        np.asarray(Z).transpose(0, 2, 1) if np.size(Z) else None,
        (f.outputs, f.output_names),
        (swept.params, swept.assumptions),
        output,
        reached,
        messages,
        names,
        compiled,
    )


@functools.lru_cache(maxsize=16)
def _swept(system: hv.VehicleSystem, names: tuple) -> hv.VehicleSystem:
    """``system`` with ``names`` free (one instance per request, so its built functions are reused)."""
    return dataclasses.replace(system, free=names)
