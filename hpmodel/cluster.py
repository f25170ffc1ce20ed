"""Sweeps beyond one process: the designs of :func:`hpmodel.simulation.sweep` in chunks on Dask workers.

``scheduler`` is ``"local"`` (a ``distributed.LocalCluster`` of worker processes, one per core),
``"local:N"`` (``N`` worker processes, at most one per core and per task) or the address of a running Dask
scheduler (``tcp://host:8786``;
start one with ``dask scheduler`` and ``dask worker tcp://host:8786 --nthreads 1`` on each machine).

Each chunk of :data:`CHUNK` designs is marched through the integrator's calls on one worker, as
in-process (:func:`hpmodel.integration.march`, with the same budget). The integrators travel once per
worker as CasADi's own serialisation (``Function.serialize``: no Python callbacks in them), and each worker
deserialises them once and keeps them (keyed by the text's hash). Worker and client must run the same
CasADi (hpmodel pins ``casadi==3.8.*``; a worker with another version refuses the chunk, saying both versions). Workers
started here run with ``OMP_NUM_THREADS=1`` and one BLAS thread; the parallelism is the workers' and
CasADi's threads.

Results come back in design order and equal the in-process ones to the solver's tolerance. A chunk
whose worker fails is retried by Dask on another worker (``distributed.scheduler.allowed-failures``);
one that still fails leaves its designs marked failed with the reason, never silently missing, and
never takes the other chunks with it. Dask is imported only when a scheduler is asked for (the
optional extra ``hpmodel[dask]``).
"""

from __future__ import annotations

import hashlib
import logging
import os
import pickle
from collections.abc import Callable
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from hpmodel import console
from hpmodel.simulation import integration

if TYPE_CHECKING:
    import distributed

    from hpmodel.excitation import Excitation
    from hpmodel.vehicle import VehicleSystem

__all__ = [
    "CHUNK",
    "client",
    "close",
    "ClusterError",
    "map_designs",
    "map_summaries",
    "map_tasks",
    "parse",
    "SchedulerError",
    "WORKER_ENV",
    "workers",
]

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
        raise SchedulerError(f"scheduler {scheduler!r}: use local, local:WORKERS or an address such as tcp://host:8786")
    return scheduler, None


#: the clients started or connected by :func:`client`, by scheduler
_CLIENTS: dict = {}


def workers(scheduler: str, tasks: int | None = None) -> int | None:
    """Workers a local ``scheduler`` gets for ``tasks`` tasks: no more than the cores, than ``local:N``
    asks for, or than the tasks (None: as many as it may); None for a running scheduler's address."""
    kind, requested = parse(scheduler)
    if kind != "local":
        return None
    most = min(requested or os.cpu_count() or 1, os.cpu_count() or 1)
    return max(1, min(most, tasks or most))


def client(scheduler: str, tasks: int | None = None) -> distributed.Client:
    """A Dask client for ``scheduler`` (module docstring), started once per process and kept (:func:`close`
    ends it); a local cluster has the :func:`workers` of the ``tasks`` it is started for, and a later call
    with more tasks adds workers up to that bound."""
    kind, _ = parse(scheduler)
    distributed = _dask()
    wanted = workers(scheduler, tasks)
    if scheduler in _CLIENTS:
        known = _CLIENTS[scheduler]
        if kind == "local" and len(known.scheduler_info()["workers"]) < wanted:
            known.cluster.scale(wanted)
            known.wait_for_workers(wanted)
        return known
    try:
        if kind == "local":
            cluster = distributed.LocalCluster(
                n_workers=wanted,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.ERROR,
                env=WORKER_ENV,
            )
            _CLIENTS[scheduler] = distributed.Client(cluster)
        else:
            _CLIENTS[scheduler] = distributed.Client(kind, timeout="10s")
    except (OSError, TimeoutError) as err:
        raise ClusterError(f"scheduler {scheduler!r} cannot be reached: {err}") from None
    return _CLIENTS[scheduler]


def close(scheduler: str) -> None:
    """End the client of ``scheduler`` (:func:`client`) and the local cluster it started, if any."""
    known = _CLIENTS.pop(scheduler, None)
    if known is not None:
        local = known.cluster if parse(scheduler)[0] == "local" else None
        known.close()
        if local is not None:
            local.close()


def _same_casadi(version: str) -> None:
    """On a worker: refuse a chunk from a client with another casadi (their functions and results differ)."""
    if version != ca.__version__:
        raise ClusterError(
            f"casadi {version} on the client but {ca.__version__} on this worker: install the "
            "same casadi on both (hpmodel pins casadi==3.8.*)"
        )


def _check_chunk(chunk) -> None:
    if not (isinstance(chunk, int) and chunk >= 1):
        raise SchedulerError(f"chunk = {chunk!r} is out of range: valid range is [1, inf) designs")


def _run_chunk(
    serialized: list[str],
    keys: list[str],
    calls: list[tuple],
    time,
    version: str,
    x0,
    z0,
    p,
    threads: int,
    time_limit: float,
    watch: tuple,
):
    """On a worker: the chunk's designs marched through the integrators (:func:`hpmodel.integration.march`;
    each integrator deserialised once per worker)."""
    _same_casadi(version)
    for key, text in zip(keys, serialized):
        if key not in _FUNCTIONS:
            _FUNCTIONS[key] = ca.Function.deserialize(text)
    plan = [(first, last, _FUNCTIONS[keys[i]]) for first, last, i in calls]
    return integration.march(plan, time, x0, z0, p, threads, time_limit, watch)


def map_designs(
    calls: list,
    time: np.ndarray,
    x0: np.ndarray,
    z0: np.ndarray,
    p: np.ndarray,
    scheduler: str,
    chunk: int = CHUNK,
    threads: int = 1,
    time_limit: float | None = None,
    watch: tuple = (),
) -> tuple[np.ndarray, np.ndarray, list, list]:
    """:func:`hpmodel.integration.march` of the ``calls`` (:func:`hpmodel.integration.plan`) for every design
    (rows of ``x0``, ``z0``, ``p``), in chunks of ``chunk`` designs on the workers of ``scheduler``, each
    design with its ``time_limit``. Returns ``X``, ``Z`` (design order), each design's solver text (None
    where it succeeded) or the reason its chunk failed, and why it was stopped (None where it was not)."""
    from hpmodel import simulation

    _check_chunk(chunk)
    parts = [slice(i, i + chunk) for i in range(0, len(x0), chunk)]
    dask_client = client(scheduler, len(parts))
    unique = list({id(f): f for _, _, f in calls}.values())
    texts = [f.serialize() for f in unique]
    keys = [hashlib.sha256(t.encode()).hexdigest() for t in texts]
    layout = [(first, last, [id(u) for u in unique].index(id(f))) for first, last, f in calls]
    shared = dask_client.scatter([texts], broadcast=True)[0]  # the list as one object
    limit = simulation.TIME_LIMIT if time_limit is None else time_limit
    futures = [
        dask_client.submit(
            _run_chunk,
            shared,
            keys,
            layout,
            time,
            ca.__version__,
            x0[s],
            z0[s],
            p[s],
            threads,
            limit,
            watch,
            pure=False,
        )
        for s in parts
    ]
    X = np.full((len(x0), len(time), x0.shape[1]), np.nan)
    Z = np.full((len(x0), len(time), z0.shape[1]), np.nan)
    errors: list = [None] * len(x0)
    stopped: list = [None] * len(x0)
    order = {f.key: s for f, s in zip(futures, parts)}
    done = _dask().as_completed(futures, with_results=False)
    for future in console.progress(done, total=len(futures), description=f"{len(x0)} designs on {scheduler}"):
        s = order[future.key]
        try:
            x, z, error, stop = future.result()
        except Exception as err:  # noqa: BLE001 - a chunk's failure, whatever it is, is its designs'
            errors[s] = [f"the chunk's worker failed: {type(err).__name__}: {err}"] * len(range(*s.indices(len(x0))))
            X[s, 0], Z[s, 0] = x0[s], z0[s]
            continue
        X[s], Z[s] = x, z
        errors[s], stopped[s] = error, stop
    return X, Z, errors, stopped


def map_tasks(function: Callable[..., object], tasks: list[tuple], scheduler: str, description: str) -> list:
    """``function(*task)`` for every task of ``tasks`` on the workers of ``scheduler`` (each task one Dask
    task: whole studies, such as one ride-roll front, rather than designs of one integrator), results in
    task order. A task that still fails after Dask's retries gives a :class:`ClusterError` saying why in
    its place, never taking the others with it. ``function`` must be importable on the workers (a
    module-level function of hpmodel)."""
    dask_client = client(scheduler, len(tasks))
    futures = [dask_client.submit(function, *task, pure=False) for task in tasks]
    index = {f.key: i for i, f in enumerate(futures)}
    results: list = [None] * len(tasks)
    done = _dask().as_completed(futures, with_results=False)
    for future in console.progress(done, total=len(futures), description=f"{description} on {scheduler}"):
        i = index[future.key]
        try:
            results[i] = future.result()
        except Exception as err:  # noqa: BLE001 - a task's failure, whatever it is, is its own
            results[i] = ClusterError(f"the task's worker failed: {type(err).__name__}: {err}")
    return results


def _summarise_chunk(
    pickled: bytes,
    key: str,
    version: str,
    duration: float,
    values: dict,
    output_step: float,
    rtol: float,
    atol: float,
    excitation_values,
    time_limit: float,
) -> list[dict]:
    """On a worker: one chunk's designs swept whole (:func:`hpmodel.simulation.sweep`: integration, judging,
    summaries) with the system and excitation unpickled once per worker and kept (so are their built
    integrators); only the summary rows return."""
    from hpmodel import simulation

    _same_casadi(version)
    if key not in _SYSTEMS:
        _SYSTEMS[key] = pickle.loads(pickled)
    system, excitation = _SYSTEMS[key]
    return simulation.sweep(
        system,
        excitation,
        duration,
        values,
        output_step,
        1,
        rtol,
        atol,
        excitation_values=excitation_values,
        time_limit=time_limit,
    ).summaries()


def map_summaries(
    system: VehicleSystem,
    excitation: Excitation,
    duration: float,
    values: dict,
    output_step: float,
    rtol: float,
    atol: float,
    excitation_values: ArrayLike | None,
    scheduler: str,
    chunk: int = CHUNK,
    time_limit: float | None = None,
) -> list[dict]:
    """The summary rows of :func:`hpmodel.simulation.sweep_summaries`, each chunk of ``chunk`` designs swept
    on a worker of ``scheduler`` (one Dask task). Rows in design order; a chunk that still fails after
    Dask's retries gives its designs rows that say why, never missing."""
    from hpmodel import simulation

    _check_chunk(chunk)
    columns = {k: np.asarray(v, dtype=float).ravel() for k, v in values.items()}
    inputs = (
        None
        if excitation_values is None
        else np.asarray(excitation_values, dtype=float).reshape(-1, len(excitation.symbols))
    )
    count = len(next(iter(columns.values()))) if columns else len(inputs)
    pickled = pickle.dumps((system, excitation))
    key = hashlib.sha256(pickled).hexdigest()
    parts = [slice(i, min(i + chunk, count)) for i in range(0, count, chunk)]
    limit = simulation.TIME_LIMIT if time_limit is None else time_limit
    tasks = [
        (
            pickled,
            key,
            ca.__version__,
            duration,
            {k: v[s] for k, v in columns.items()},
            output_step,
            rtol,
            atol,
            None if inputs is None else inputs[s],
            limit,
        )
        for s in parts
    ]
    rows = []
    for part, result in zip(parts, map_tasks(_summarise_chunk, tasks, scheduler, f"{count} designs")):
        if isinstance(result, ClusterError):
            rows += [
                simulation.summary_row({k: v[i] for k, v in columns.items()}, str(result))
                for i in range(part.start, part.stop)
            ]
        else:
            rows += result
    return rows
