"""Time responses of the roll-plane vehicle (chapter 4): CasADi CVODES, or IDAS for DAEs.

The state equation of :class:`hpmodel.vehicle.VehicleSystem` is integrated on scaled states
(``X / system.scale``) with relative tolerance ``rtol`` and absolute tolerance ``atol`` on the
scaled states, exact Jacobians by AD, and a maximum step of a quarter of the excitation's
shortest feature (a rise time, pulse length, period or sample interval), so that no input can
be stepped over. The whole output grid is one buffered call of one integrator (no per-step
Python; integrators are cached per system, excitation and grid); only after a failure is the run
repeated one output interval at a time, to say where it failed.

A run that fails says where and why (``Result.success``, ``Result.message``) and keeps the
time series up to the last output time it reached; it never returns NaNs.
"""
from __future__ import annotations

import csv
import dataclasses
import functools
import math
import re
from pathlib import Path

import casadi as ca
import numpy as np

from hpmodel import validity, valves, vehicle as hv
from hpmodel.excitation import Excitation

#: maximum step as a fraction of the shortest input feature
STEP_FRACTION = 0.25
#: the simulation stops beyond this sprung or unsprung roll [rad]: eq 2.5 and the kinematics
#: assume small angles
MAX_ROLL = 0.35


class SimulationError(ValueError):
    """Settings that cannot be simulated (duration, output step, tolerances)."""


class Result:
    """Named time series of one simulation and how it ended.

    ``series`` maps names to arrays over ``time``: the states of the system (coordinates and rates
    of :data:`hpmodel.vehicle.STATES`, with compressible struts also their pressures and pistons),
    accelerations ``xdd_s``, ``thetadd_s``, ``xdd_u``, ``thetadd_u``, strut compressions and
    velocities ``x_l``, ``x_r``, ``v_l``, ``v_r``, side forces ``F_l``, ``F_r``, dynamic tyre forces
    ``F_tl``, ``F_tr``, gas volumes ``V_4l``, ``V_4r`` (and oil volumes ``V_1l`` ... ``V_3r``), the
    energy (incompressible struts: vehicle and derived gas springs) and the inputs ``x_ol``,
    ``x_or``, ``a_y``. The states are kept as integrated; the other series are evaluated from
    them, in one vectorised call, when first asked for.
    """

    def __init__(self, time, states: dict[str, np.ndarray], success: bool, message: str, info: dict,
                 rows=None, limits=None):
        self.time, self.states, self.success, self.message, self.info = time, states, success, message, info
        self._rows = rows
        self._series = None
        self._limits = limits

    @property
    def validity(self) -> dict:
        """Where the run left physics (:func:`hpmodel.validity.time_domain`): chamber pressures against
        the vapour pressure, stop contacts or strokes past the stops, tyres off the road."""
        params, assumptions = self._limits
        return validity.time_domain(self.time, self.series, params, assumptions.end_stops, assumptions.tyre_lift_off)

    @property
    def series(self) -> dict[str, np.ndarray]:
        if self._series is None:
            series = {**self.states, **(self._rows() if self._rows and len(self.time) else {})}
            bad = [k for k, v in series.items() if not np.all(np.isfinite(v))]
            if bad:
                first = int(np.flatnonzero(~np.isfinite(series[bad[0]]))[0])
                raise SimulationError(f"{', '.join(bad)} not finite from t = {self.time[first]:.6g} s: the model "
                                      "left its domain there")
            self._series = series
        return self._series

    def __getitem__(self, name: str) -> np.ndarray:
        if name in self.states:
            return self.states[name]
        try:
            return self.series[name]
        except KeyError:
            raise KeyError(f"no series {name!r}; valid: {', '.join(self.series)}") from None

    def to_csv(self, path: str | Path) -> Path:
        """Write ``t`` and every series, one row per output time."""
        path = Path(path)
        names = list(self.series)
        columns = np.column_stack([self.time] + [self.series[k] for k in names])
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["t"] + names)
            w.writerows(columns.tolist())
        return path

    def to_parquet(self, path: str | Path) -> Path:
        """Write a Parquet file (needs pyarrow)."""
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise SimulationError("Parquet export needs pyarrow (pip install pyarrow); use CSV instead") from None
        pq.write_table(pa.table({"t": self.time, **self.series}), str(path))
        return Path(path)

    def summary(self) -> dict:
        """Peaks, RMS values and the 2 % settling time of the main responses, and the status."""
        out = {"success": self.success, "message": self.message, **self.info, "responses": {}}
        if not len(self.time):
            return out
        if self._limits is not None:
            out["validity"] = self.validity
        for name in ("theta_s", "thetad_s", "thetadd_s", "x_s", "xdd_s", "theta_u", "x_u"):
            y = self[name]
            peak = int(np.argmax(np.abs(y)))
            out["responses"][name] = {"peak": float(y[peak]), "peak_time_s": float(self.time[peak]),
                                      "rms": float(np.sqrt(np.mean(y**2))),
                                      "settling_time_s": settling_time(self.time, y)}
        return out


def settling_time(time: np.ndarray, y: np.ndarray, band: float = 0.02) -> float | None:
    """Last time ``y`` is outside ``band`` times its peak about its final value (None if it
    never settles within the run; 0 for a response that is zero to rounding)."""
    if np.max(np.abs(y)) < 1e-12:
        return 0.0
    final = y[-1]
    outside = np.flatnonzero(np.abs(y - final) > band * max(np.max(np.abs(y - final)), np.max(np.abs(y))))
    if not outside.size:
        return 0.0
    if outside[-1] >= len(y) - 1:
        return None
    return float(time[outside[-1] + 1])


def _check(duration: float, output_step: float, rtol: float, atol: float):
    if not (math.isfinite(duration) and duration > 0):
        raise SimulationError(f"duration = {duration!r} s is out of range: valid range is (0, inf)")
    if not (math.isfinite(output_step) and 0 < output_step <= duration):
        raise SimulationError(f"output step = {output_step!r} s is out of range: valid range is "
                              f"(0, duration = {duration}]")
    for name, tol in (("rtol", rtol), ("atol", atol)):
        if not (math.isfinite(tol) and 0 < tol < 1):
            raise SimulationError(f"{name} = {tol!r} is out of range: valid range is (0, 1)")


def _grid(duration: float, output_step: float) -> tuple[int, np.ndarray]:
    """Number of output steps and the output times, from 0."""
    n_out = int(round(duration / output_step))
    return n_out, np.linspace(0.0, n_out * output_step, n_out + 1)


def _default_max_step(excitation: Excitation, duration: float, output_step: float) -> float:
    """``STEP_FRACTION`` of the input's shortest feature, at most 100 output steps and the duration."""
    return min(STEP_FRACTION * excitation.shortest_feature, 100 * output_step, duration)


def simulate(system: hv.VehicleSystem, excitation: Excitation, duration: float, output_step: float = 1e-3,
             rtol: float = 1e-7, atol: float = 1e-8, max_step: float | None = None) -> Result:
    """Integrate ``system`` under ``excitation`` from its static equilibrium for ``duration`` [s].

    Parameters
    ----------
    output_step : float
        Spacing of the output grid [s].
    rtol, atol : float
        CVODES/IDAS tolerances; ``atol`` applies to the states divided by ``system.scale``.
    max_step : float or None
        Largest internal step [s]; None: ``STEP_FRACTION`` of the excitation's shortest feature
        (and at most one output step times 100).
    """
    _check(duration, output_step, rtol, atol)
    if excitation.symbols:
        raise SimulationError(f"{excitation.label}: an excitation with symbolic parameters is swept (sweep), "
                              "not simulated")
    if max_step is None:
        max_step = _default_max_step(excitation, duration, output_step)
    if not (math.isfinite(max_step) and max_step > 0):
        raise SimulationError(f"max_step = {max_step!r} s is out of range: valid range is (0, inf)")
    n_out, time = _grid(duration, output_step)
    whole, solver = _integrator(system, excitation, n_out, output_step, rtol, atol, max_step)
    scale = np.array(system.scale)
    x0, z0 = system.equilibrium / scale, np.zeros(len(system.algebraic))
    success, message = True, "completed"
    try:
        X, Z = (a[0] for a in _call(whole, x0, z0, np.array([0.0, *system.free_values]), n_out))
    except RuntimeError:
        X, Z, message = _locate_failure(system, excitation, time, x0, z0, rtol, atol, max_step)
        success = False
    if not np.all(np.isfinite(X)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(X), axis=1))[0])
        X, Z, success = X[:bad], Z[:bad], False
        message = f"{solver.upper()} returned a non-finite state at t = {time[bad]:.6g} s"
    time, X = time[:len(X)], X * scale
    f = system.functions(excitation)
    states = {name: X[:, i] for i, name in enumerate(system.states)}
    offset, matrix = f.volumes
    vols = dict(zip(f.volume_names, (offset[:, None] + matrix @ X.T) if len(time) else
                    np.zeros((len(offset), 0))))
    aerated = system.compressible and system.params.fluid.entrained_air > 0
    cut, why = _range_check(time, states, vols, system.params.fluid.vapour_pressure if aerated else None)
    if cut is not None:
        success, message = False, why
        time, X, Z = time[:cut], X[:cut], Z[:cut]
        states = {k: v[:cut] for k, v in states.items()}
    elif not success and len(time):
        message += "; " + _smallest_volume(vols)
    info = {"config": system.config.name, "model": system.model, "solver": solver,
            "valve": valves.name(system.valve),
            "excitation": excitation.label, "compressible": system.compressible,
            **dataclasses.asdict(system.assumptions),
            "max_step_s": max_step, "rtol": rtol, "atol": atol, "duration_s": float(time[-1]) if len(time) else 0.0}
    return Result(time, states, success, message, info,
                  rows=lambda: _rows(f.outputs, f.output_names, time, X, Z, system.free_values),
                  limits=(system.params, system.assumptions))


class Sweep:
    """States of many designs over one output grid (:func:`sweep`).

    ``states[name]`` has one row per design; ``designs`` the swept values, one row per design.
    :meth:`series` gives every output series of one design, :meth:`validity` its validity block.
    """

    def __init__(self, time, names, designs, X, Z=None, outputs=None, limits=None):
        self.time, self.names, self.designs = time, names, designs
        self.states = {name: X[:, i, :] for i, name in enumerate(names)}
        self._X, self._Z, self._outputs, self._limits = X, Z, outputs, limits

    def series(self, design: int) -> dict[str, np.ndarray]:
        """Every output series of design number ``design`` (states and the system's named outputs)."""
        function, names = self._outputs
        Z = self._Z[design].T if self._Z is not None and self._Z.size else np.zeros((len(self.time), 0))
        rows = _rows(function, names, self.time, self._X[design].T, Z, self.designs[design])
        return {**{k: v[design] for k, v in self.states.items()}, **rows}

    def validity(self, design: int) -> dict:
        """Validity block (:func:`hpmodel.validity.time_domain`) of design number ``design``."""
        params, assumptions = self._limits
        return validity.time_domain(self.time, self.series(design), params, assumptions.end_stops,
                                    assumptions.tyre_lift_off)

    def peak(self, name: str) -> np.ndarray:
        """Largest magnitude of state ``name`` over the run, per design."""
        return np.max(np.abs(self.states[name]), axis=1)


def sweep(system: hv.VehicleSystem, excitation: Excitation, duration: float, values: dict[str, list[float]],
          output_step: float = 0.01, threads: int = 2, rtol: float = 1e-7, atol: float = 1e-8,
          excitation_values=None, start=None) -> Sweep:
    """Integrate ``system`` for every design in one call of CasADi's ``map`` over ``threads``
    threads, from the nominal static equilibrium. A design sets the strut parameters of
    ``values`` (equal-length lists keyed by :data:`hpmodel.fitting.FITTABLE` names; may be empty)
    and, for an excitation with symbolic parameters, their values (``excitation_values``, one
    row per design). ``start`` gives each design's initial states (one row per design; default:
    the static equilibrium).

    Raises
    ------
    SimulationError
        For a design outside a parameter's valid range, or when the integrator fails for any
        design (then simulate the designs one at a time to find which).
    """
    _check(duration, output_step, rtol, atol)
    names = tuple(values)
    columns = [np.asarray(values[k], dtype=float).ravel() for k in names]
    if excitation.symbols:
        inputs = np.asarray(excitation_values, dtype=float).reshape(-1, len(excitation.symbols))
        columns += list(inputs.T)
    elif excitation_values is not None:
        raise SimulationError(f"{excitation.label} has no symbolic parameters for excitation_values")
    if not columns or len({c.size for c in columns}) != 1 or columns[0].size == 0:
        raise SimulationError("sweep values: give one or more parameters with the same number (> 0) of designs")
    designs = np.column_stack(columns)
    for row in designs:                                    # every design must be a valid parameter set
        system.params.replace({k: float(v) for k, v in zip(names, row)})
    if not np.all(np.isfinite(designs)):
        raise SimulationError("sweep values must be finite")
    if not (isinstance(threads, int) and 1 <= threads <= 64):
        raise SimulationError(f"threads = {threads!r} is out of range: valid range is [1, 64]")
    swept = _swept(system, names)
    n_out, time = _grid(duration, output_step)
    max_step = _default_max_step(excitation, duration, output_step)
    one, solver = _integrator(swept, excitation, n_out, output_step, rtol, atol, max_step)
    many = _threaded(one, len(designs), threads)
    scale = np.array(swept.scale)
    x0 = np.tile(swept.equilibrium, (len(designs), 1)) if start is None else np.asarray(start, dtype=float)
    if x0.shape != (len(designs), len(scale)) or not np.all(np.isfinite(x0)):
        raise SimulationError(f"start: need finite initial states of shape {(len(designs), len(scale))}")
    x0 = x0 / scale
    p = np.column_stack([np.zeros(len(designs)), designs])
    try:
        X, Z = _call(many, x0, np.zeros((len(designs), len(swept.algebraic))), p, n_out)
    except RuntimeError as err:
        raise SimulationError(f"{solver.upper()} failed for at least one design: {_reason(err)}; "
                              "simulate the designs one at a time to find which") from None
    X = X.transpose(0, 2, 1) * scale[None, :, None]
    if not np.all(np.isfinite(X)):
        raise SimulationError("the integrator returned non-finite states for at least one design")
    f = swept.functions(excitation)
    return Sweep(time, swept.states, designs, X, np.asarray(Z).transpose(0, 2, 1) if np.size(Z) else None,
                 (f.outputs, f.output_names), (swept.params, swept.assumptions))


@functools.lru_cache(maxsize=16)
def _swept(system: hv.VehicleSystem, names: tuple) -> hv.VehicleSystem:
    """``system`` with ``names`` free (one instance per request, so its built functions are reused)."""
    return dataclasses.replace(system, free=names)


@functools.lru_cache(maxsize=16)
def _threaded(integrator: ca.Function, designs: int, threads: int) -> ca.Function:
    return integrator.map(designs, "thread", threads)


@functools.lru_cache(maxsize=32)
def _problem(system: hv.VehicleSystem, excitation: Excitation) -> tuple[dict, str]:
    """The integrator's problem on scaled states; parameters: the start time ``t0``, then ``P``."""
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
def _integrator(system, excitation, n_out: int, output_step: float, rtol, atol, max_step) -> tuple[ca.Function, str]:
    """An integrator from 0 over ``n_out`` output steps (cached: repeated runs reuse it)."""
    problem, solver = _problem(system, excitation)
    grid = np.linspace(output_step, n_out * output_step, n_out)
    opts = {"reltol": rtol, "abstol": atol, "max_step_size": max_step, "max_num_steps": 100000,
            "disable_internal_warnings": True, "show_eval_warnings": False}
    return ca.integrator("vehicle", solver, problem, 0.0, grid, opts), solver


def _call(integrator: ca.Function, x0, z0, p, n_out: int) -> tuple[np.ndarray, np.ndarray]:
    """One evaluation of ``integrator`` (or of its ``map`` over the rows of ``x0``, ``z0``, ``p``)
    writing straight into numpy arrays: CasADi's buffered call, no conversion of the outputs.
    Returns arrays ``(designs, n_out + 1, n)``: the start state, then one row per output time."""
    x0, z0, p = (np.ascontiguousarray(np.atleast_2d(a), dtype=float) for a in (x0, z0, p))
    designs = x0.shape[0]
    X = np.empty((designs, n_out + 1, x0.shape[1]))
    Z = np.empty((designs, n_out + 1, z0.shape[1]))
    X[:, 0], Z[:, 0] = x0, z0
    # CasADi stores an (n, m) matrix column by column: a row-major (m, n) array is the same bytes
    out_x = np.full((designs, n_out, x0.shape[1]), np.nan)
    out_z = np.full((designs, n_out, z0.shape[1]), np.nan)
    buffer, evaluate = integrator.buffer()
    for i, a in enumerate((x0, z0, p)):
        buffer.set_arg(i, memoryview(a))
    buffer.set_res(0, memoryview(out_x))
    if z0.shape[1]:
        buffer.set_res(1, memoryview(out_z))
    evaluate()
    if buffer.ret() != 0:        # a threaded map reports a failed design here instead of raising
        raise RuntimeError("a design failed inside the threaded map (its SUNDIALS flag is printed on stderr)")
    X[:, 1:], Z[:, 1:] = out_x, out_z
    return X, Z


def _locate_failure(system, excitation, time, x0, z0, rtol, atol, max_step):
    """After a failed run: step one output interval at a time from the start, keeping what
    succeeds, to say where it fails. Returns scaled states, algebraic states and the message."""
    step, solver = _integrator(system, excitation, 1, time[1] - time[0], rtol, atol, max_step)
    X, Z = [x0], [z0]
    for k in range(len(time) - 1):
        try:
            one = step(x0=X[-1], z0=Z[-1], p=[time[k], *system.free_values])
        except RuntimeError as err:
            return (np.array(X), np.array(Z).reshape(len(Z), -1),
                    f"{solver.upper()} failed between t = {time[k]:.6g} s and {time[k + 1]:.6g} s: {_reason(err)}")
        X.append(np.array(one["xf"].full()).ravel())
        Z.append(np.array(one["zf"].full()).ravel() if z0.size else z0)
    return np.array(X), np.array(Z).reshape(len(Z), -1), f"{solver.upper()} failed, but not when stepped alone"


def _rows(function: ca.Function, names, time, X, Z, P) -> dict[str, np.ndarray]:
    """Rows of ``function`` evaluated at every output time in one vectorised call."""
    if not len(time):
        return {k: np.zeros(0) for k in names}
    Zt = Z.T if Z.size else np.zeros((0, len(time)))
    Pt = np.tile(np.reshape(P, (-1, 1)), (1, len(time)))
    return dict(zip(names, np.array(_mapped(function, len(time))(time, X.T, Zt, Pt).full())))


@functools.lru_cache(maxsize=64)
def _mapped(function: ca.Function, n: int) -> ca.Function:
    return function.map(n)


def _range_check(time, states, volumes, floor=None) -> tuple[int | None, str]:
    """First output index at which the run leaves the model's range, and why (None if it does not).
    ``floor``: the vapour pressure that the pressure states (aerated compressible oil) must stay above."""
    if not len(time):
        return None, ""
    roll = np.maximum(np.abs(states["theta_s"]), np.abs(states["theta_u"]))
    fractions = {k: v / v[0] for k, v in volumes.items() if k.startswith("V_")}
    low = np.min(np.array(list(fractions.values())), axis=0)
    events = []
    if np.any(roll > MAX_ROLL):
        i = int(np.flatnonzero(roll > MAX_ROLL)[0])
        events.append((i, f"roll reached {roll[i]:.3g} rad at t = {time[i]:.4g} s, beyond the small-angle range "
                          f"of eq 2.5 (valid: |roll| <= {MAX_ROLL} rad); the vehicle rolls over or the model is unstable"))
    if np.any(low < hv.MIN_VOLUME_FRACTION):
        i = int(np.flatnonzero(low < hv.MIN_VOLUME_FRACTION)[0])
        k = min(fractions, key=lambda name: fractions[name][i])
        side = "left" if k.endswith("l") else "right"
        events.append((i, f"{_volume_label(k)} fell to {volumes[k][i]:.4g} m^3 ({fractions[k][i]:.1%} of "
                          f"its static {volumes[k][0]:.4g} m^3) at t = {time[i]:.4g} s, stroke "
                          f"{volumes['x_' + side[0]][i]:.4g} m: beyond the strut's range (the model has no "
                          f"stops, or they did not hold it; valid: volumes above {hv.MIN_VOLUME_FRACTION:.0%} of static)"))
    pressures = {k: v for k, v in states.items() if k.startswith("P_")}
    if floor is not None and pressures:
        lowest = np.min(np.array(list(pressures.values())), axis=0)
        if np.any(lowest <= floor):
            i = int(np.flatnonzero(lowest <= floor)[0])
            k = min(pressures, key=lambda name: pressures[name][i])
            events.append((i, f"the pressure of chamber {k[2:]} reached {lowest[i]:.4g} Pa at t = {time[i]:.4g} s, "
                              f"at or below the vapour pressure {floor:.4g} Pa: the integrator left the aerated "
                              "oil's domain (reduce rtol or max_step)"))
    return min(events) if events else (None, "")


def _volume_label(name: str) -> str:
    """``"V_4l"`` -> "the gas volume of the left strut", ``"V_2r"`` -> "the oil volume of chamber 2 of ..."."""
    what = "the gas volume" if name[2] == "4" else f"the oil volume of chamber {name[2]}"
    return f"{what} of the {'left' if name.endswith('l') else 'right'} strut"


def _smallest_volume(series: dict[str, np.ndarray]) -> str:
    """Which gas or oil volume is smallest, relative to static, at the last recorded point."""
    fractions = {k: v[-1] / v[0] for k, v in series.items() if k.startswith("V_")}
    k = min(fractions, key=fractions.get)
    return (f"at the last good point (t shown above) the smallest volume is {_volume_label(k)}, "
            f"{fractions[k]:.1%} of static")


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
