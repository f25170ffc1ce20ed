"""Time responses of the roll-plane vehicle (chapter 4): CasADi CVODES, or IDAS for DAEs.

The state equation of :class:`hpmodel.vehicle.VehicleSystem` is integrated on scaled states
(``X / system.scale``) with relative tolerance ``rtol`` and absolute tolerance ``atol`` on the
scaled states, exact Jacobians by AD, and a maximum step of a quarter of the excitation's
shortest feature (a rise time, pulse length, period or sample interval), so that no input can
be stepped over. The grid goes in buffered calls of :data:`CALL_SPAN` simulated seconds (no per-step
Python; one integrator, cached per system, excitation and grid, serves every call), and every run is
bounded: between calls its wall-clock budget (:data:`TIME_LIMIT`) is read and a run past the model's
range stops; within a call each interval has its step budget (:data:`MAX_STEPS`). Only after a failure
is one interval repeated alone, to say why it failed.

A run that fails says where and why (``Result.success``, ``Result.message``) and keeps the
time series up to the last output time it reached; it never returns NaNs.
"""

from __future__ import annotations

import atexit
import dataclasses
import functools
import math
import os
import re
import shutil
import tempfile
import time as clock

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from hpmodel import console, inputs, valves
from hpmodel import vehicle as hv
from hpmodel.excitation import Excitation
from hpmodel.simulation import results, vectorised
from hpmodel.simulation.errors import SimulationError

__all__ = [
    "call",
    "CALL_SPAN",
    "check",
    "check_size",
    "compile_rhs",
    "compiled_problem",
    "COMPRESSIBLE_MAX_ORDER",
    "default_max_step",
    "dense_spacing",
    "FLAGS",
    "integrator",
    "jit_options",
    "judge",
    "LOCATE_STEPS",
    "march",
    "MAX_BYTES",
    "MAX_ROLL",
    "MAX_STEPS",
    "plan",
    "problem",
    "run_columns",
    "samples",
    "simulate",
    "STEP_FRACTION",
    "SUMMARY_STEP",
    "sweep_columns",
    "TIME_LIMIT",
    "times",
    "watch",
]

#: maximum step as a fraction of the shortest input feature
STEP_FRACTION = 0.25


#: the simulation stops beyond this sprung or unsprung roll [rad]: eq 2.5 and the kinematics
#: assume small angles
MAX_ROLL = 0.35


def check(
    system: hv.VehicleSystem,
    excitation: Excitation,
    duration: float,
    output_step: float,
    rtol: float,
    atol: float,
    jit: bool,
    time_limit: float,
    max_steps: int,
) -> None:
    """The arguments :func:`simulate` and :func:`sweep` share, checked at the boundary (:mod:`hpmodel.inputs`)."""
    inputs.instance(system, "system", hv.VehicleSystem, SimulationError, "vehicle.VehicleSystem(...)")
    inputs.instance(
        excitation,
        "excitation",
        Excitation,
        SimulationError,
        "an hpmodel.excitation input, e.g. excitation.get('bump-in-phase')",
    )
    inputs.number(duration, "duration", SimulationError, low=0.0, low_open=True, unit="s")
    inputs.number(output_step, "output step", SimulationError, low=0.0, high=duration, low_open=True, unit="s")
    for name, tol in (("rtol", rtol), ("atol", atol)):
        inputs.number(tol, name, SimulationError, low=0.0, high=1.0, low_open=True, high_open=True)
    inputs.flag(jit, "jit", SimulationError)
    inputs.number(time_limit, "time_limit", SimulationError, low=0.0, low_open=True, unit="s")
    inputs.integer(max_steps, "max_steps", SimulationError, low=1)


#: highest BDF order for compressible struts: once the seal friction saturates, the floating piston on
#: the chamber-2 oil is a lightly damped 1-1.3 kHz mode outside the stability wedges of orders 4 and 5,
#: which make CVODES cut its step; order 3 takes 30 % fewer steps, 1.8 times faster, within 1e-7 rad
#: of a reference at rtol 1e-10 (IC-I, out-of-phase bump, 10 s; tests/runtime/test_time_response.py)
COMPRESSIBLE_MAX_ORDER = 3


#: internal solver steps allowed per interval of the integration grid (CVODES' and IDAS' max_num_steps,
#: the step budget): the published IC-I with damping valves needs 50,000-70,000 in one 5 ms interval of
#: the lateral step
MAX_STEPS = 100000


#: simulated time [s] of one integrator call: a run goes call by call, so that its wall-clock budget is
#: read between calls and a run that left the model's range (roll) stops there instead of integrating a
#: diverging state to the end. The solver restarts at each call: the 10 s bump costs 9-15 % more CPU time
#: than in one call (least of 15 runs; the benchmarks' budget group), 19 % with calls of 1 s; a road run
#: nothing to speak of
CALL_SPAN = 2.0


#: wall-clock budget [s] of one run, and of each design of a sweep (a chunk of designs side by side on
#: ``threads`` threads has its designs' per thread), read between calls of :data:`CALL_SPAN`
TIME_LIMIT = 600.0


#: internal steps allowed when one failed interval is re-run to learn why it failed
LOCATE_STEPS = 10000


#: the C compiler of compiled right-hand sides (``jit``; None: CasADi's default, ``gcc``) and its flags
JIT_COMPILER, JIT_FLAGS = None, ("-O2",)


#: spacing [s] of the internal evaluation that summaries (peaks, RMS, validity) are taken from, at most
SUMMARY_STEP = 5e-3


#: largest memory [bytes] a run's arrays may take before it is refused up front
MAX_BYTES = 2 * 1024**3


def _grid(duration: float, output_step: float) -> np.ndarray:
    """Output times from 0 by ``output_step``, ending exactly at ``duration``."""
    n = int(math.floor(duration / output_step + 1e-9))
    time = np.arange(n + 1) * output_step
    if duration - time[-1] > 1e-9 * duration:
        time = np.append(time, duration)
    time[-1] = duration
    return time


def samples(duration: float, output_step: float, spacing: float | None) -> int:
    """Number of times :func:`times` gives, without building them (for :func:`check_size`, before any work)."""
    gaps = math.ceil(duration / output_step - 1e-9)
    return gaps * (1 if spacing is None else max(1, math.ceil(output_step / spacing - 1e-9))) + 1


@functools.lru_cache(maxsize=64)
def times(duration: float, output_step: float, spacing: float | None) -> tuple[np.ndarray, np.ndarray]:
    """Integration times and the indices of the output times among them: the output grid
    (:func:`_grid`) with every interval split so that no gap exceeds ``spacing`` (None: not split)."""
    output = _grid(duration, output_step)
    gaps = np.diff(output)
    k = np.ones(len(gaps), dtype=int) if spacing is None else np.maximum(1, np.ceil(gaps / spacing - 1e-9).astype(int))
    index = np.concatenate([[0], np.cumsum(k)])
    within = (np.arange(index[-1]) - np.repeat(index[:-1], k) + 1) / np.repeat(k, k)  # 1/k, 2/k, ..., 1
    time = np.concatenate([output[:1], np.repeat(output[:-1], k) + within * np.repeat(gaps, k)])
    time[index] = output  # the output times exactly
    time.setflags(write=False)
    index.setflags(write=False)
    return time, index


def dense_spacing(max_step: float) -> float:
    """Largest gap [s] of the evaluation that a run's summaries come from: ``min(SUMMARY_STEP, max_step / 2)``."""
    return min(SUMMARY_STEP, max_step / 2)


def run_columns(system: hv.VehicleSystem) -> int:
    """Values a run of :func:`simulate` holds per time of its dense grid: the marched states and algebraic
    variables, the states again scaled back, every output series of its dense evaluation
    (:attr:`~hpmodel.vehicle.VehicleSystem.output_names`), and the integrator's work of one call (about the
    states again: the call's outputs before they are copied into place)."""
    return 3 * len(system.states) + 2 * len(system.algebraic) + len(system.output_names)


def sweep_columns(system: hv.VehicleSystem) -> int:
    """Values a sweep holds per design and time of its grid: the marched and rescaled states and algebraic
    variables (the series of one design at a time are evaluated when asked for)."""
    return 2 * (len(system.states) + len(system.algebraic))


def check_size(samples: int, columns: int, designs: int = 1, excitation: Excitation | None = None) -> None:
    """Refuse up front a run whose arrays would need more than :data:`MAX_BYTES` (8 bytes a value: ``samples``
    times of ``columns`` values per design, :func:`run_columns` and :func:`sweep_columns`, and the
    ``excitation``'s own tables, :attr:`hpmodel.excitation.Excitation.nbytes`), with the estimate."""
    table = excitation.nbytes if excitation is not None else 0
    need = 8.0 * samples * columns * designs + table
    if need > MAX_BYTES:
        raise SimulationError(
            f"this run would hold {samples:,} time samples x {columns} values x {designs} "
            f"design(s){' and its input table' if table else ''} = {need / 1024**3:.3g} GiB "
            f"(limit {MAX_BYTES / 1024**3:.0f} GiB): shorten the duration, coarsen the output step "
            "or split the sweep"
        )


def default_max_step(excitation: Excitation, duration: float, output_step: float) -> float:
    """``STEP_FRACTION`` of the input's shortest feature, at most 100 output steps and the duration."""
    return min(STEP_FRACTION * excitation.shortest_feature, 100 * output_step, duration)


def simulate(
    system: hv.VehicleSystem,
    excitation: Excitation,
    duration: float,
    output_step: float = 1e-3,
    rtol: float = 1e-7,
    atol: float = 1e-8,
    max_step: float | None = None,
    jit: bool = False,
    time_limit: float = TIME_LIMIT,
    max_steps: int = MAX_STEPS,
) -> results.Result:
    """Integrate ``system`` under ``excitation`` from its static equilibrium for ``duration`` [s].

    The output grid runs from 0 by ``output_step`` and ends exactly at ``duration``; the solution is
    also evaluated in between (no gap above ``min(SUMMARY_STEP, max_step / 2)``), and summaries and
    validity are taken from that denser evaluation, so that they do not depend on the output grid.

    Parameters
    ----------
    output_step : float
        Spacing of the output grid [s].
    rtol, atol : float
        CVODES/IDAS tolerances; ``atol`` applies to the states divided by ``system.scale``.
    max_step : float or None
        Largest internal step [s]; None: ``STEP_FRACTION`` of the excitation's shortest feature
        (and at most one output step times 100).
    jit : bool
        Compile the right-hand side to C first (:func:`compile_rhs`; about 1 s, then each compressible
        integration about 16 % faster: for many runs of one system). Where no compiler works the run
        goes uncompiled and ``info["jit"]`` says why ("off", "compiled" or "not compiled: ...").
    time_limit, max_steps : float, int
        The run's budget: wall-clock seconds, read between integrator calls of :data:`CALL_SPAN`
        simulated seconds, and internal solver steps per interval of the integration grid. A run that
        spends either stops there and says where (``success`` False, ``message``), keeping what it reached.

    Every integration is bounded: by the budget, and by the model's range, read between calls too (a run
    past :data:`MAX_ROLL` stops at the end of that call, not after integrating a diverging state to the
    end). ``info["shortfalls"]`` says where the run holds less than its input (cut before a manoeuvre
    ends, samples that do not cover it, a road's fade-in: :meth:`hpmodel.excitation.Excitation.shortfalls`).
    """
    check(system, excitation, duration, output_step, rtol, atol, jit, time_limit, max_steps)
    if excitation.symbols:
        raise SimulationError(
            f"{excitation.label}: an excitation with symbolic parameters is swept (sweep), not simulated"
        )
    if max_step is None:
        max_step = default_max_step(excitation, duration, output_step)
    inputs.number(max_step, "max_step", SimulationError, low=0.0, low_open=True, unit="s")
    key = (duration, output_step, dense_spacing(max_step))
    check_size(samples(*key), run_columns(system), excitation=excitation)  # before any function is built
    f = system.functions(excitation)
    time, dense_index = times(*key)
    calls, solver, compiled = plan(system, excitation, time, rtol, atol, max_step, max_steps, jit)
    scale = np.array(system.scale)
    x0, z0 = system.equilibrium / scale, np.zeros(len(system.algebraic))
    p = np.array([0.0, *system.free_values])
    X, Z, errors, stopped = march(calls, time, x0[None], z0[None], p[None], 1, time_limit, watch(system))
    reached, message = judge(system, excitation, f, time, X[0], Z[0], p, errors[0], rtol, atol, max_step, stopped[0])
    success = message == "completed"
    time, X, Z = time[:reached], X[0, :reached] * scale, Z[0, :reached]
    states = {name: X[:, i] for i, name in enumerate(system.states)}
    info = {
        "config": system.config.name,
        "model": system.model,
        "solver": solver,
        "valve": valves.name(system.valve),
        "excitation": excitation.label,
        "compressible": system.compressible,
        "gas": system.gas,
        **dataclasses.asdict(system.assumptions),
        "max_step_s": max_step,
        "rtol": rtol,
        "atol": atol,
        "output_step_s": output_step,
        "duration_s": float(time[-1]) if len(time) else 0.0,
        "requested_duration_s": duration,
        "jit": compiled,
        "time_limit_s": time_limit,
        "max_steps": max_steps,
        "shortfalls": excitation.shortfalls(duration),
    }
    keep = dense_index[dense_index < len(time)]
    return results.Result(
        time,
        states,
        success,
        message,
        info,
        rows=lambda: vectorised.rows(f.outputs, f.output_names, time, X, Z, system.free_values),
        limits=(system.params, system.assumptions),
        output=keep,
    )


def judge(
    system: hv.VehicleSystem,
    excitation: Excitation,
    f: hv.Functions,
    time: np.ndarray,
    X: np.ndarray,
    Z: np.ndarray,
    p: np.ndarray,
    error: str | None,
    rtol: float,
    atol: float,
    max_step: float,
    stopped: str | None = None,
) -> tuple[int, str]:
    """How far one design got (rows of ``time``) and how it ended, the same for every path: the model's
    range checks on its finite prefix (roll, gas and oil volumes, aerated-oil pressures); else the budget
    that stopped it (``stopped``, :func:`march`); else, past its prefix, where and why the solver failed
    (``error``: its own solver text)."""
    n = _finite_rows(X, Z)
    scale = np.array(system.scale)
    states = {name: X[:n, i] * scale[i] for i, name in enumerate(system.states)}
    offset = np.array(f.volume_offset(np.asarray(p, dtype=float)[1 : 1 + len(system.free)]).full()).ravel()
    vols = dict(zip(f.volume_names, offset[:, None] + f.volumes[1] @ (X[:n] * scale).T))
    aerated = system.compressible and system.params.fluid.entrained_air > 0
    cut, why = _range_check(time[:n], states, vols, system.params.fluid.vapour_pressure if aerated else None)
    if cut is not None:
        return cut, why
    message = "completed"
    if stopped is not None:
        message = stopped
    elif n < len(time) or error is not None:
        message = _locate_failure(system, excitation, time, X[n - 1], Z[n - 1], n - 1, p, rtol, atol, max_step, error)
    if message != "completed" and n:
        message += "; " + _smallest_volume(vols)
    return n, message


def _finite_rows(X: np.ndarray, Z: np.ndarray) -> int:
    """Number of leading rows of ``X`` (and ``Z``) that are finite: how far a run got."""
    bad = ~np.all(np.isfinite(X), axis=1)
    if Z.size:
        bad |= ~np.all(np.isfinite(Z), axis=1)
    return int(np.argmax(bad)) if np.any(bad) else len(X)


@functools.lru_cache(maxsize=32)
def problem(system: hv.VehicleSystem, excitation: Excitation) -> tuple[dict, str]:
    """The integrator's problem on scaled states (``X = x * scale``, :attr:`VehicleSystem.scale`);
    parameters: the start time ``t0``, then ``P``; and the solver it needs (CVODES, or IDAS for a DAE)."""
    dae = system.functions(excitation).dae
    scale = ca.DM(system.scale)
    t0, xi = ca.SX.sym("t0"), ca.SX.sym("xi", len(system.states))
    sub = lambda e: ca.substitute([e], [dae["t"], dae["x"]], [dae["t"] + t0, xi * scale])[0]
    problem = {"t": dae["t"], "x": xi, "p": ca.vertcat(t0, dae["p"]), "ode": sub(dae["ode"]) / scale}
    if dae["z"].numel():
        problem.update(z=dae["z"], alg=sub(dae["alg"]))
        return problem, "idas"
    return problem, "cvodes"


@functools.lru_cache(maxsize=32)
def compiled_problem(system: hv.VehicleSystem, excitation: Excitation, jit: bool = False) -> tuple[dict, str, str]:
    """:func:`problem`, with ``jit`` its right-hand side compiled (:func:`compile_rhs`, once per system and
    excitation): the problem, its solver's name and whether it was compiled ("off", "compiled" or
    "not compiled: why")."""
    dae, solver = problem(system, excitation)
    compiled = "off"
    if jit:
        try:
            dae, compiled = compile_rhs(dae), "compiled"
        except RuntimeError as err:
            compiled = f"not compiled: {str(err).strip().splitlines()[-1].split(': ', 1)[-1]}"
    return dae, solver, compiled


@functools.lru_cache(maxsize=32)
def integrator(
    system: hv.VehicleSystem,
    excitation: Excitation,
    grid: tuple,
    rtol: float,
    atol: float,
    max_step: float,
    max_steps: int = MAX_STEPS,
    jit: bool = False,
) -> tuple[ca.Function, str, str]:
    """An integrator from 0 (cached: repeated runs reuse it) over the times ``grid`` (a tuple, from the start
    time ``t0`` of its parameters); at most ``max_steps`` internal steps per interval. With ``jit`` the
    right-hand side is compiled first (:func:`compiled_problem`). Returns the integrator, its solver's name and
    whether it was compiled ("off", "compiled" or "not compiled: why")."""
    dae, solver, compiled = compiled_problem(system, excitation, jit)
    opts = {
        "reltol": rtol,
        "abstol": atol,
        "max_step_size": max_step,
        "max_num_steps": max_steps,
        **({"max_order": COMPRESSIBLE_MAX_ORDER} if system.compressible else {}),
        "disable_internal_warnings": True,
        "show_eval_warnings": False,
    }
    return ca.integrator("vehicle", solver, dae, 0.0, np.array(grid), opts), solver, compiled


def plan(
    system: hv.VehicleSystem,
    excitation: Excitation,
    time: np.ndarray,
    rtol: float,
    atol: float,
    max_step: float,
    max_steps: int,
    jit: bool,
) -> tuple[list, str, str]:
    """The calls that integrate over ``time`` (:func:`march`): ``(first, last, integrator)`` rows of
    :data:`CALL_SPAN` simulated seconds each (the grid's uniform part shares one integrator, started at
    each call's time), the rest in one last call; the solver's name and whether it was compiled."""
    h = time[1] - time[0]
    uneven = np.flatnonzero(np.abs(np.diff(time) - h) > 1e-6 * h)
    uniform = int(uneven[0]) if uneven.size else len(time) - 1  # intervals of spacing h from 0
    span = max(1, int(round(CALL_SPAN / h)))
    options = (rtol, atol, max_step, max_steps, jit)
    calls, first = [], 0
    if span < uniform:
        step, solver, compiled = integrator(system, excitation, tuple(np.arange(1, span + 1) * h), *options)
        while first + span <= uniform and first + span < len(time) - 1:
            calls.append((first, first + span, step))
            first += span
    rest, solver, compiled = integrator(system, excitation, tuple(time[first + 1 :] - time[first]), *options)
    return calls + [(first, len(time) - 1, rest)], solver, compiled


def watch(system: hv.VehicleSystem) -> tuple[list[int], np.ndarray]:
    """The rolls :func:`march` watches between calls (:data:`MAX_ROLL`): their indices among the states
    and their scales."""
    index = [system.states.index(k) for k in _angles(system.mechanics.coordinates)]
    return index, np.array(system.scale)[index]


def _angles(names) -> list[str]:
    """The rolls and pitches among ``names`` (the coordinates :func:`watch` and the range check bound)."""
    return [k for k in names if k.startswith(("theta_", "phi_"))]


def march(
    calls: list,
    time: np.ndarray,
    x0: np.ndarray,
    z0: np.ndarray,
    p: np.ndarray,
    threads: int,
    time_limit: float,
    watch: tuple,
) -> tuple[np.ndarray, np.ndarray, list, list]:
    """Designs (rows of the scaled ``x0``, ``z0`` and of ``p``) integrated side by side over ``time``, call by
    call (:func:`plan`; a call of several designs is one ``map`` over ``threads`` threads). Between calls
    a design leaves the march when it failed, or rolled past :data:`MAX_ROLL` (``watch``, :func:`watch`;
    :func:`judge` then cuts it there), and every design still marching stops, saying where, once the
    designs' wall-clock budget (``time_limit`` each, per thread) is spent. A map call that failed loses
    its designs' results (CasADi's map): its designs are run again one by one, so that each keeps its own
    result and solver text. Returns ``X``, ``Z`` (designs, times, values; NaN where not reached), each
    design's solver text (None where it did not fail) and why it was stopped (None where it was not)."""
    designs = len(x0)
    X = np.full((designs, len(time), x0.shape[1]), np.nan)
    Z = np.full((designs, len(time), z0.shape[1]), np.nan)
    X[:, 0], Z[:, 0] = x0, z0
    errors, stopped = [None] * designs, [None] * designs
    alive = list(range(designs))
    budget, began = time_limit * math.ceil(designs / threads), clock.monotonic()
    for first, last, integrator in calls:
        spent = clock.monotonic() - began
        if alive and first and spent > budget:  # read between calls: the first always runs
            for d in alive:
                stopped[d] = (
                    f"stopped at t = {time[first]:.6g} s of {time[-1]:.6g} s: its wall-clock budget was "
                    f"spent ({spent:.3g} s for {designs} design(s) on {threads} thread(s), time_limit = "
                    f"{time_limit:g} s each)"
                )
            break
        if not alive:
            break
        at = np.array(alive)
        start = np.array(p[at], dtype=float)
        start[:, 0] = time[first]
        run = vectorised.mapped(integrator, len(at), threads) if len(at) > 1 else integrator
        x, z, error = call(run, X[at, first], Z[at, first], start)
        texts = [error] * len(at)
        if error is not None and len(at) > 1:
            parts = [call(integrator, X[d, first], Z[d, first], start[j]) for j, d in enumerate(at)]
            x, z = (np.concatenate([part[i] for part in parts]) for i in (0, 1))
            texts = [part[2] for part in parts]
        X[at, first : last + 1], Z[at, first : last + 1] = x, z
        alive = []
        for j, d in enumerate(at):
            if texts[j] is not None or not (np.all(np.isfinite(x[j])) and np.all(np.isfinite(z[j]))):
                errors[d] = texts[j]
            elif np.max(np.abs(x[j][:, watch[0]] * watch[1])) <= MAX_ROLL:
                alive.append(d)
    return X, Z, errors, stopped


def compile_rhs(dae: dict) -> dict:
    """``dae`` with its right-hand side compiled to C and loaded (CasADi's JIT through the ``shell``
    compiler, :data:`JIT_COMPILER` with :data:`JIT_FLAGS`), behind an MX oracle that calls the compiled
    function, so that the integrator's Jacobians come from the compiled function's derivatives (the
    integrator's own ``jit`` options are refused by CVODES and IDAS). The C, object and library files
    go to a private temporary folder, removed at exit (CasADi's own clean-up, at its unloading, would
    come after that and complain; the working directory stays clean). Raises RuntimeError where the
    compiler fails (its text captured)."""
    names = [k for k in ("t", "x", "z", "p") if k in dae]
    outputs = [k for k in ("ode", "alg") if k in dae]
    with console.captured():
        rhs = ca.Function("hpmodel_rhs", [dae[k] for k in names], [dae[k] for k in outputs], jit_options("hpmodel_rhs"))
    symbols = {k: ca.MX.sym(k, dae[k].sparsity()) for k in names}
    values = rhs.call([symbols[k] for k in names])
    return {**symbols, **dict(zip(outputs, values))}


def jit_options(name: str) -> dict:
    """CasADi's options of a function compiled to C and loaded under ``name``: its ``shell`` compiler
    (:data:`JIT_COMPILER`, :data:`JIT_FLAGS`), its files in the private folder of :func:`_jit_directory`."""
    options = {"flags": list(JIT_FLAGS), "verbose": False, "directory": _jit_directory(), "cleanup": False}
    if JIT_COMPILER is not None:
        options["compiler"] = JIT_COMPILER
    return {"jit": True, "compiler": "shell", "jit_name": name, "jit_cleanup": False, "jit_options": options}


@functools.lru_cache(maxsize=1)
def _jit_directory() -> str:
    """The private temporary folder of the compiled right-hand sides (removed at exit)."""
    folder = tempfile.mkdtemp(prefix="hpmodel_jit_")
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    return folder + os.sep


def call(
    integrator: ca.Function, x0: ArrayLike, z0: ArrayLike, p: ArrayLike
) -> tuple[np.ndarray, np.ndarray, str | None]:
    """One evaluation of ``integrator`` (or of its ``map`` over the rows of ``x0``, ``z0``, ``p``)
    writing straight into numpy arrays: CasADi's buffered call, no conversion of the outputs, the
    solvers' text captured (:mod:`hpmodel.console`). Returns arrays ``(designs, n_out + 1, n)`` (the
    start state, then one row per output time; rows a design did not reach are NaN) and the solver
    text when the call failed (None when it succeeded)."""
    x0, z0, p = (np.ascontiguousarray(np.atleast_2d(a), dtype=float) for a in (x0, z0, p))
    designs = x0.shape[0]
    n_out = integrator.size_out(0)[1] // designs  # xf: one column per grid time (and design)
    X = np.empty((designs, n_out + 1, x0.shape[1]))
    Z = np.empty((designs, n_out + 1, z0.shape[1]))
    X[:, 0], Z[:, 0] = x0, z0
    # CasADi stores an (n, m) matrix column by column: a row-major (m, n) array is the same bytes
    out_x = np.full((designs, n_out, x0.shape[1]), np.nan)
    out_z = np.full((designs, n_out, z0.shape[1]), np.nan)
    buffer, evaluate = integrator.buffer()
    vectorised.bind(buffer, (x0, z0, p), (out_x, out_z))
    error = None
    with console.captured() as text:
        try:
            evaluate()
            failed = buffer.ret() != 0  # a threaded map reports a failed design here instead of raising
        except RuntimeError as err:
            failed, error = True, str(err)
    if failed:
        error = "\n".join(x for x in (error, text.text) if x) or "the integrator failed"
    X[:, 1:], Z[:, 1:] = out_x, out_z
    return X, Z, error


def _locate_failure(system, excitation, time, x, z, k, p, rtol, atol, max_step, error) -> str:
    """Where and why a run failed: the buffered call reached row ``k`` (states ``x``, ``z``, scaled),
    so it failed in the interval after it. Why: the solver's flag in ``error`` when it names one
    (all its flags alike); otherwise the interval is re-run alone (at most LOCATE_STEPS steps) for it."""
    if k + 1 >= len(time):
        return f"the integrator failed after t = {time[k]:.6g} s: {_reason(error)}"
    _, solver = problem(system, excitation)
    flags = set(re.findall(r"(?:CV|IDA)_[A-Z_]+", error or ""))
    if len(flags) != 1:
        step, _, _ = integrator(system, excitation, (time[k + 1] - time[k],), rtol, atol, max_step, LOCATE_STEPS)
        _, _, again = call(step, x, z, np.array([time[k], *p[1:]]))
        error = again or error or ""
    return f"{solver.upper()} failed between t = {time[k]:.6g} s and {time[k + 1]:.6g} s: {_reason(error)}"


def _range_check(time, states, volumes, floor=None) -> tuple[int | None, str]:
    """First output index at which the run leaves the model's range, and why (None if it does not).
    ``floor``: the vapour pressure that the pressure states (aerated compressible oil) must stay above."""
    if not len(time):
        return None, ""
    # every volume against its start (an accumulator's oil side holds none at rest: its gas is checked instead)
    fractions = {k: v / v[0] for k, v in volumes.items() if k.startswith("V_") and v[0] > 0}
    low = np.min(np.array(list(fractions.values())), axis=0)
    events = []
    for k in _angles(states):  # each roll and pitch against the small-angle range
        angle = np.abs(states[k])
        if np.any(angle > MAX_ROLL):
            i = int(np.flatnonzero(angle > MAX_ROLL)[0])
            word = "pitch" if k.startswith("phi") else "roll"
            events.append(
                (
                    i,
                    f"{word} reached {angle[i]:.3g} rad at t = {time[i]:.4g} s, beyond the small-angle range of eq "
                    f"2.5 (valid: |{word}| <= {MAX_ROLL} rad); the vehicle rolls over or the model is unstable",
                )
            )
    if np.any(low < hv.MIN_VOLUME_FRACTION):
        i = int(np.flatnonzero(low < hv.MIN_VOLUME_FRACTION)[0])
        k = min(fractions, key=lambda name: fractions[name][i])
        corner = _corner(k)
        stroke = f", stroke {volumes['x_' + corner][i]:.4g} m" if corner is not None else ""
        events.append(
            (
                i,
                f"{_volume_label(k)} fell to {volumes[k][i]:.4g} m^3 ({fractions[k][i]:.1%} of "
                f"its static {volumes[k][0]:.4g} m^3) at t = {time[i]:.4g} s{stroke}: beyond the strut's range "
                f"(the model has no stops, or they did not hold it; valid: volumes above "
                f"{hv.MIN_VOLUME_FRACTION:.0%} of static)",
            )
        )
    pressures = {k: v for k, v in states.items() if k.startswith("P_")}
    if floor is not None and pressures:
        lowest = np.min(np.array(list(pressures.values())), axis=0)
        if np.any(lowest <= floor):
            i = int(np.flatnonzero(lowest <= floor)[0])
            k = min(pressures, key=lambda name: pressures[name][i])
            events.append(
                (
                    i,
                    f"the pressure of chamber {k[2:]} reached {lowest[i]:.4g} Pa at t = {time[i]:.4g} s, "
                    f"at or below the vapour pressure {floor:.4g} Pa: the integrator left the aerated "
                    "oil's domain (reduce rtol or max_step)",
                )
            )
    return min(events) if events else (None, "")


#: the corners' names by their suffixes (the roll plane's sides, the two axles' corners)
_CORNER_NAMES = {
    "fl": "front-left",
    "fr": "front-right",
    "rl": "rear-left",
    "rr": "rear-right",
    "l": "left",
    "r": "right",
}


def _corner(name: str) -> str | None:
    """The corner suffix of a strut volume's name (``"V_4fl"`` -> ``"fl"``); None for an accumulator's gas."""
    if name[2] not in "1234":
        return None
    return next((c for c in _CORNER_NAMES if name[3:] == c), None)


def _volume_label(name: str) -> str:
    """``"V_4l"`` -> "the gas volume of the left strut", ``"V_2rr"`` -> "the oil volume of chamber 2 of the rear-right
    strut", ``"V_acc_l"`` -> "the gas volume of accumulator acc_l"."""
    corner = _corner(name)
    if corner is None:
        return f"the gas volume of accumulator {name[2:]}"
    what = "the gas volume" if name[2] == "4" else f"the oil volume of chamber {name[2]}"
    return f"{what} of the {_CORNER_NAMES[corner]} strut"


def _smallest_volume(series: dict[str, np.ndarray]) -> str:
    """Which gas or oil volume is smallest, relative to static, at the last recorded point."""
    fractions = {k: v[-1] / v[0] for k, v in series.items() if k.startswith("V_")}
    k = min(fractions, key=fractions.get)
    return (
        f"at the last good point (t shown above) the smallest volume is {_volume_label(k)}, "
        f"{fractions[k]:.1%} of static"
    )


#: what the SUNDIALS return flags mean for this model
FLAGS = {
    "TOO_MUCH_WORK": "too many internal steps: the response grows without bound or is extremely stiff",
    "RHSFUNC": "the model evaluated to NaN or Inf (a law outside its domain, e.g. a gas volume at or below zero)",
    "RESFUNC": "the model evaluated to NaN or Inf (a law outside its domain, e.g. a gas volume at or below zero)",
    "ERR_FAIL": "the error test failed repeatedly: a discontinuity or a singular force",
    "CONV_FAIL": "the Newton iteration did not converge: a singular Jacobian or an algebraic loop without root",
}


def _reason(err: RuntimeError) -> str:
    """The SUNDIALS flag in ``err`` and what it means here."""
    flag = re.search(r"(CV|IDA)_[A-Z_]+", str(err))
    if not flag:
        return str(err).strip().splitlines()[-1] if str(err).strip() else "unknown error"
    meaning = next((v for k, v in FLAGS.items() if k in flag.group(0)), "see the SUNDIALS documentation")
    return f"{flag.group(0)} ({meaning})"
