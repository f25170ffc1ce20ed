"""Sweeps beyond one process: the designs of :func:`hpmodel.simulation.sweep` in chunks on Dask workers.

``scheduler`` is ``"local"`` (a ``distributed.LocalCluster`` of worker processes, one per core),
``"local:N"`` (``N`` worker processes) or the address of a running Dask scheduler (``tcp://host:8786``;
start one with ``dask scheduler`` and ``dask worker tcp://host:8786 --nthreads 1`` on each machine).

Each chunk of :data:`CHUNK` designs is one call of the integrator mapped over the chunk's designs with
CasADi's ``thread`` map on one worker, as in-process. The integrator travels once per worker as CasADi's
own serialisation (``Function.serialize``: no Python callbacks in it), and each worker deserialises it
once and keeps it (keyed by the text's hash). Worker and client must run the same CasADi (hpmodel pins
``casadi==3.8.*``; a worker with another version refuses the chunk, saying both versions). Workers
started here run with ``OMP_NUM_THREADS=1`` and one BLAS thread; the parallelism is the workers' and
CasADi's threads.

Results come back in design order and equal the in-process ones to the solver's tolerance. A chunk
whose worker fails is retried by Dask on another worker (``distributed.scheduler.allowed-failures``);
one that still fails leaves its designs marked failed with the reason, never silently missing, and
never takes the other chunks with it. Dask is imported only when a scheduler is asked for (the
optional extra ``hpmodel[dask]``).
"""
from __future__ import annotations

import functools
import hashlib
import logging
import os
import pickle

import casadi as ca
import numpy as np

from hpmodel import console

#: designs per chunk (one task, one mapped CasADi call on a worker)
CHUNK = 100
#: environment of the worker processes started here
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
#: deserialised integrators kept by a worker process, by the hash of their serialisation
_FUNCTIONS: dict[str, ca.Function] = {}
#: systems and excitations kept by a worker process for summary chunks, by the hash of their pickle
_SYSTEMS: dict[str, tuple] = {}


class SchedulerError(ValueError):
    """A ``--scheduler`` or chunk size that means nothing."""


class ClusterError(RuntimeError):
    """A scheduler that cannot be reached or started, Dask missing, or a worker that cannot run a chunk."""


def _dask():
    try:
        import distributed
    except ImportError:
        raise ClusterError("--scheduler needs Dask: pip install 'hpmodel[dask]' (dask[distributed])") from None
    return distributed


def parse(scheduler: str) -> tuple[str, int | None]:
    """``("local", workers)`` or ``("address", None)`` for a ``--scheduler`` value."""
    if not isinstance(scheduler, str) or not scheduler:
        raise SchedulerError(f"scheduler {scheduler!r}: use local, local:WORKERS or a scheduler address")
    if scheduler == "local":
        return "local", None
    if scheduler.startswith("local:"):
        count = scheduler.split(":", 1)[1]
        if not count.isdigit() or not 1 <= int(count) <= 256:
            raise SchedulerError(f"scheduler {scheduler!r}: WORKERS must be a whole number in [1, 256]")
        return "local", int(count)
    if "://" not in scheduler and ":" not in scheduler:
        raise SchedulerError(f"scheduler {scheduler!r}: use local, local:WORKERS or an address such as "
                             "tcp://host:8786")
    return scheduler, None


@functools.lru_cache(maxsize=4)
def client(scheduler: str):
    """A Dask client for ``scheduler`` (module docstring), started once per process and kept."""
    kind, workers = parse(scheduler)
    distributed = _dask()
    try:
        if kind == "local":
            cluster = distributed.LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1,
                                               processes=True, dashboard_address=None, silence_logs=logging.ERROR,
                                               env=WORKER_ENV)
            return distributed.Client(cluster)
        return distributed.Client(kind, timeout="10s")
    except (OSError, TimeoutError) as err:
        raise ClusterError(f"scheduler {scheduler!r} cannot be reached: {err}") from None


def _same_casadi(version: str) -> None:
    """On a worker: refuse a chunk from a client with another casadi (their functions and results differ)."""
    if version != ca.__version__:
        raise ClusterError(f"casadi {version} on the client but {ca.__version__} on this worker: install the "
                           "same casadi on both (hpmodel pins casadi==3.8.*)")


def _check_chunk(chunk) -> None:
    if not (isinstance(chunk, int) and chunk >= 1):
        raise SchedulerError(f"chunk = {chunk!r} is out of range: valid range is [1, inf) designs")


def _run_chunk(serialized: str, key: str, version: str, x0, z0, p, threads: int):
    """On a worker: the chunk's designs through the integrator (deserialised once per worker)."""
    from hpmodel import simulation

    _same_casadi(version)
    if key not in _FUNCTIONS:
        _FUNCTIONS[key] = ca.Function.deserialize(serialized)
    return simulation._call(simulation._mapped(_FUNCTIONS[key], len(x0), threads), x0, z0, p)


def map_designs(integrator: ca.Function, x0: np.ndarray, z0: np.ndarray, p: np.ndarray, scheduler: str,
                chunk: int = CHUNK, threads: int = 1) -> tuple[np.ndarray, np.ndarray, list]:
    """``simulation._call`` of ``integrator`` for every design (rows of ``x0``, ``z0``, ``p``), in chunks of
    ``chunk`` designs on the workers of ``scheduler``. Returns ``X``, ``Z`` (design order) and each
    design's solver text (None where it succeeded) or the reason its chunk failed."""
    _check_chunk(chunk)
    dask_client = client(scheduler)
    serialized = integrator.serialize()
    key = hashlib.sha256(serialized.encode()).hexdigest()
    shared = dask_client.scatter(serialized, broadcast=True)
    parts = [slice(i, i + chunk) for i in range(0, len(x0), chunk)]
    futures = [dask_client.submit(_run_chunk, shared, key, ca.__version__, x0[s], z0[s], p[s], threads, pure=False)
               for s in parts]
    n_out = integrator.size_out(0)[1]
    X = np.full((len(x0), n_out + 1, x0.shape[1]), np.nan)
    Z = np.full((len(x0), n_out + 1, z0.shape[1]), np.nan)
    errors: list = [None] * len(x0)
    order = {f.key: s for f, s in zip(futures, parts)}
    done = _dask().as_completed(futures, with_results=False)
    for future in console.progress(done, total=len(futures), description=f"{len(x0)} designs on {scheduler}"):
        s = order[future.key]
        try:
            x, z, error = future.result()
        except Exception as err:        # noqa: BLE001 - a chunk's failure, whatever it is, is its designs'
            errors[s] = [f"the chunk's worker failed: {type(err).__name__}: {err}"] * len(range(*s.indices(len(x0))))
            X[s, 0], Z[s, 0] = x0[s], z0[s]
            continue
        X[s], Z[s] = x, z
        errors[s] = [error] * len(x)
    return X, Z, errors


def map_tasks(function, tasks: list[tuple], scheduler: str, description: str) -> list:
    """``function(*task)`` for every task of ``tasks`` on the workers of ``scheduler`` (each task one Dask
    task: whole studies, such as one ride-roll front, rather than designs of one integrator), results in
    task order. A task that still fails after Dask's retries gives a :class:`ClusterError` saying why in
    its place, never taking the others with it. ``function`` must be importable on the workers (a
    module-level function of hpmodel)."""
    dask_client = client(scheduler)
    futures = [dask_client.submit(function, *task, pure=False) for task in tasks]
    index = {f.key: i for i, f in enumerate(futures)}
    results: list = [None] * len(tasks)
    done = _dask().as_completed(futures, with_results=False)
    for future in console.progress(done, total=len(futures), description=f"{description} on {scheduler}"):
        i = index[future.key]
        try:
            results[i] = future.result()
        except Exception as err:        # noqa: BLE001 - a task's failure, whatever it is, is its own
            results[i] = ClusterError(f"the task's worker failed: {type(err).__name__}: {err}")
    return results


def _summarise_chunk(pickled: bytes, key: str, version: str, duration: float, values: dict, output_step: float,
                     rtol: float, atol: float, excitation_values) -> list[dict]:
    """On a worker: one chunk's designs swept whole (:func:`hpmodel.simulation.sweep`: integration, judging,
    summaries) with the system and excitation unpickled once per worker and kept (so are their built
    integrators); only the summary rows return."""
    from hpmodel import simulation

    _same_casadi(version)
    if key not in _SYSTEMS:
        _SYSTEMS[key] = pickle.loads(pickled)
    system, excitation = _SYSTEMS[key]
    return simulation.sweep(system, excitation, duration, values, output_step, 1, rtol, atol,
                            excitation_values=excitation_values).summaries()


def map_summaries(system, excitation, duration: float, values: dict, output_step: float, rtol: float, atol: float,
                  excitation_values, scheduler: str, chunk: int = CHUNK) -> list[dict]:
    """The summary rows of :func:`hpmodel.simulation.sweep_summaries`, each chunk of ``chunk`` designs swept
    on a worker of ``scheduler`` (one Dask task). Rows in design order; a chunk that still fails after
    Dask's retries gives its designs rows that say why, never missing."""
    from hpmodel import simulation

    _check_chunk(chunk)
    columns = {k: np.asarray(v, dtype=float).ravel() for k, v in values.items()}
    inputs = None if excitation_values is None else np.asarray(excitation_values, dtype=float).reshape(
        -1, len(excitation.symbols))
    count = len(next(iter(columns.values()))) if columns else len(inputs)
    pickled = pickle.dumps((system, excitation))
    key = hashlib.sha256(pickled).hexdigest()
    parts = [slice(i, min(i + chunk, count)) for i in range(0, count, chunk)]
    tasks = [(pickled, key, ca.__version__, duration, {k: v[s] for k, v in columns.items()}, output_step, rtol, atol,
              None if inputs is None else inputs[s]) for s in parts]
    rows = []
    for part, result in zip(parts, map_tasks(_summarise_chunk, tasks, scheduler, f"{count} designs")):
        if isinstance(result, ClusterError):
            rows += [simulation.summary_row({k: v[i] for k, v in columns.items()}, str(result))
                     for i in range(part.start, part.stop)]
        else:
            rows += result
    return rows
