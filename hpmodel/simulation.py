"""Time responses of the roll-plane vehicle (chapter 4): CasADi CVODES, or IDAS for DAEs.

The state equation of :class:`hpmodel.vehicle.VehicleSystem` is integrated on scaled states
(``X / STATE_SCALE``) with relative tolerance ``rtol`` and absolute tolerance ``atol`` on the
scaled states, exact Jacobians by AD, and a maximum step of a quarter of the excitation's
shortest feature (a rise time, pulse length, period or sample interval), so that no input can
be stepped over. The output grid is integrated in segments of ``SEGMENT`` seconds, each one
buffered call of one integrator (no per-step Python), which lets a failure be located.

A run that fails says where and why (``Result.success``, ``Result.message``) and keeps the
time series up to the last completed segment; it never returns NaNs.
"""
from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from hpmodel import valves, vehicle as hv
from hpmodel.excitation import Excitation

#: output seconds per integrator call
SEGMENT = 1.0
#: maximum step as a fraction of the shortest input feature
STEP_FRACTION = 0.25
#: the simulation stops beyond this sprung or unsprung roll [rad]: eq 2.5 and the kinematics
#: assume small angles
MAX_ROLL = 0.35


class SimulationError(ValueError):
    """Settings that cannot be simulated (duration, output step, tolerances)."""


@dataclass
class Result:
    """Named time series of one simulation and how it ended.

    ``series`` maps names to arrays over ``time``: the coordinates and rates of
    :data:`hpmodel.vehicle.STATES`, accelerations ``xdd_s``, ``thetadd_s``, ``xdd_u``,
    ``thetadd_u``, strut compressions and velocities ``x_l``, ``x_r``, ``v_l``, ``v_r``, side
    forces ``F_l``, ``F_r``, dynamic tyre forces ``F_tl``, ``F_tr``, gas volumes ``V_4l``,
    ``V_4r``, the energy (derived-model springs) and the inputs ``x_ol``, ``x_or``, ``a_y``.
    """

    time: np.ndarray
    series: dict[str, np.ndarray]
    success: bool
    message: str
    info: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.series[name]
        except KeyError:
            raise KeyError(f"no series {name!r}; valid: {', '.join(self.series)}") from None

    def to_csv(self, path: str | Path) -> Path:
        """Write ``t`` and every series, one row per output time."""
        path = Path(path)
        names = list(self.series)
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["t"] + names)
            for i, t in enumerate(self.time):
                w.writerow([repr(float(t))] + [repr(float(self.series[k][i])) for k in names])
        return path

    def to_parquet(self, path: str | Path) -> Path:
        """Write a Parquet file (needs pyarrow)."""
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise SimulationError("Parquet export needs pyarrow (pip install pyarrow); use CSV instead") from None
        table = pa.table({"t": self.time, **self.series})
        pq.write_table(table, str(path))
        return Path(path)

    def summary(self) -> dict:
        """Peaks, RMS values and the 2 % settling time of the main responses, and the status."""
        out = {"success": self.success, "message": self.message, **self.info, "responses": {}}
        for name in ("theta_s", "thetad_s", "thetadd_s", "x_s", "xdd_s", "theta_u", "x_u"):
            y = self.series[name]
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
    spread = band * np.max(np.abs(y - final)) if np.any(y != final) else 0.0
    outside = np.flatnonzero(np.abs(y - final) > max(spread, band * np.max(np.abs(y))))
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


def simulate(system: hv.VehicleSystem, excitation: Excitation, duration: float, output_step: float = 1e-3,
             rtol: float = 1e-7, atol: float = 1e-8, max_step: float | None = None) -> Result:
    """Integrate ``system`` under ``excitation`` from its static equilibrium for ``duration`` [s].

    Parameters
    ----------
    output_step : float
        Spacing of the output grid [s].
    rtol, atol : float
        CVODES/IDAS tolerances; ``atol`` applies to the states scaled by
        :data:`hpmodel.vehicle.STATE_SCALE`.
    max_step : float or None
        Largest internal step [s]; None: ``STEP_FRACTION`` of the excitation's shortest feature
        (and at most one output step times 100).
    """
    _check(duration, output_step, rtol, atol)
    if max_step is None:
        max_step = min(STEP_FRACTION * excitation.shortest_feature, 100 * output_step, duration)
    if not (math.isfinite(max_step) and max_step > 0):
        raise SimulationError(f"max_step = {max_step!r} s is out of range: valid range is (0, inf)")
    dae, outputs, v40 = system.functions(excitation)
    scale = ca.DM(system.scale)
    n_x = len(system.states)
    t0 = ca.SX.sym("t0")
    tau = dae["t"]
    shifted = lambda e: ca.substitute(e, tau, tau + t0)
    problem = {"t": tau, "x": dae["x"], "p": t0, "ode": shifted(dae["ode"]) / scale}
    problem["x"] = ca.SX.sym("xi", n_x)
    sub = lambda e: ca.substitute(shifted(e), dae["x"], problem["x"] * scale)
    problem["ode"] = sub(dae["ode"]) / scale
    solver = "cvodes"
    if dae["z"].numel():
        solver = "idas"
        problem.update(z=dae["z"], alg=sub(dae["alg"]))
    n_out = int(round(duration / output_step))
    time = np.linspace(0.0, n_out * output_step, n_out + 1)
    per = max(1, min(n_out, int(round(SEGMENT / output_step))))
    grid = time[1:per + 1]
    opts = {"reltol": rtol, "abstol": atol, "max_step_size": max_step, "max_num_steps": 100000,
            "disable_internal_warnings": True, "show_eval_warnings": False}
    integrator = ca.integrator("vehicle", solver, problem, 0.0, grid, opts)
    start_state = system.equilibrium / np.array(system.scale)
    states, algebraic = [start_state], [np.zeros(dae["z"].numel())]
    xi, z = start_state, np.zeros(dae["z"].numel())
    message, success, done = "completed", True, 0
    while done < n_out:
        start = time[done]
        count = min(per, n_out - done)
        try:
            res = integrator(x0=xi, z0=z, p=start)
        except RuntimeError:
            # locate the failure: redo the segment one output step at a time, keeping what succeeds
            step = ca.integrator("vehicle_step", solver, problem, 0.0, [output_step], opts)
            for k in range(count):
                try:
                    one = step(x0=xi, z0=z, p=start + k * output_step)
                except RuntimeError as err:
                    success = False
                    message = (f"{solver.upper()} failed between t = {start + k * output_step:.6g} s and "
                               f"{start + (k + 1) * output_step:.6g} s: {_reason(err)}")
                    break
                xi = np.array(one["xf"].full()).ravel()
                z = np.array(one["zf"].full()).ravel() if z.size else z
                states.append(xi)
                algebraic.append(z)
            break
        xs = np.array(res["xf"].full())[:, :count].T
        zs = np.array(res["zf"].full())[:, :count].T if z.size else np.zeros((count, 0))
        if not np.all(np.isfinite(xs)):
            success, message = False, f"non-finite state between t = {start:.4g} s and {start + count * output_step:.4g} s"
            break
        states.extend(xs)
        algebraic.extend(zs)
        xi, z = xs[-1], (zs[-1] if z.size else z)
        done += count
        if count < per:
            break
    time = time[:len(states)]
    X = np.array(states) * np.array(system.scale)
    series = _series(outputs, system.states, time, X, np.array(algebraic))
    roll = np.maximum(np.abs(series["theta_s"]), np.abs(series["theta_u"])) if len(time) else np.zeros(0)
    beyond = np.flatnonzero(roll > MAX_ROLL)
    if beyond.size:
        i = int(beyond[0])
        success = False
        message = (f"roll reached {roll[i]:.3g} rad at t = {time[i]:.4g} s, beyond the small-angle range of "
                   f"eq 2.5 (valid: |roll| <= {MAX_ROLL} rad); the vehicle rolls over or the model is unstable")
        time, series = time[:i], {k: v[:i] for k, v in series.items()}
    if not success and len(time):
        message += "; " + _smallest_volume(series)
    if "V_1l" in series and len(time):
        names = [f"V_{c}{side}" for c in "123" for side in "lr"]
        fraction = np.array([series[k] / series[k][0] for k in names])
        empty = np.flatnonzero(fraction.min(axis=0) < hv.MIN_VOLUME_FRACTION)
        if empty.size:
            i = int(empty[0])
            k = names[int(np.argmin(fraction[:, i]))]
            side = "left" if k.endswith("l") else "right"
            success = False
            message = (f"chamber {k[2]} of the {side} strut emptied: its oil volume fell to {series[k][i]:.4g} m^3 "
                       f"({fraction[:, i].min():.1%} of static) at t = {time[i]:.4g} s, stroke "
                       f"{series['x_' + side[0]][i]:.4g} m: beyond the strut's range (valid: oil volumes above "
                       f"{hv.MIN_VOLUME_FRACTION:.0%} of static; strut.chamber*_length, the chamber-2 oil volume)")
            time, series = time[:i], {key: val[:i] for key, val in series.items()}
    volumes = np.minimum(series["V_4l"], series["V_4r"]) if len(time) else np.zeros(0)
    low = np.flatnonzero(volumes < hv.MIN_VOLUME_FRACTION * v40)
    if low.size:
        i = int(low[0])
        side = "left" if series["V_4l"][i] <= series["V_4r"][i] else "right"
        stroke = series["x_l" if side == "left" else "x_r"][i]
        success = False
        message = (f"the gas volume of the {side} strut fell to {volumes[i]:.4g} m^3 "
                   f"({volumes[i] / v40:.1%} of its static {v40:.4g} m^3) at t = {time[i]:.4g} s, stroke "
                   f"{stroke:.4g} m: beyond the strut's range (the model has no bump stops; valid: gas volume "
                   f"above {hv.MIN_VOLUME_FRACTION:.0%} of static)")
        time, series = time[:i], {k: v[:i] for k, v in series.items()}
    info = {"config": system.config.name, "model": system.model, "solver": solver,
            "valve": {type(None): "none", valves.DampingValve: "damping",
                      valves.InterconnectionValve: "interconnection"}[type(system.valve)],
            "excitation": excitation.label,
            "compressible": system.compressible,
            "count_struts": system.assumptions.count_struts,
            "gravity_roll_moment": system.assumptions.gravity_roll_moment,
            "max_step_s": max_step, "rtol": rtol, "atol": atol, "duration_s": float(time[-1]) if len(time) else 0.0}
    return Result(time, series, success, message, info)


def _smallest_volume(series: dict[str, np.ndarray]) -> str:
    """Which gas or oil volume is smallest, relative to static, at the last recorded point."""
    names = [k for k in ("V_4l", "V_4r", *(f"V_{c}{s}" for c in "123" for s in "lr")) if k in series]
    fractions = {k: series[k][-1] / series[k][0] for k in names}
    k = min(fractions, key=fractions.get)
    what = "gas" if k[2] == "4" else f"chamber {k[2]} oil"
    return (f"at the last good point (t shown above) the smallest volume is the {what} of the "
            f"{'left' if k.endswith('l') else 'right'} strut, {fractions[k]:.1%} of static")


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


def _series(outputs: ca.Function, names, time, X, Z) -> dict[str, np.ndarray]:
    n = len(time)
    if n == 0:
        return {}
    Zt = Z.T if Z.size else np.zeros((0, n))
    out = outputs.map(n)(time, X.T, Zt)
    v = {k: np.array(m.full()) for k, m in zip(outputs.name_out(), out)}
    series = {name: X[:, i] for i, name in enumerate(names)}
    series.update({c.replace("_", "dd_", 1): v["qdd"][i] for i, c in enumerate(hv.COORDINATES)})
    series.update({"x_l": v["x_strut"][0], "x_r": v["x_strut"][1], "v_l": v["v_strut"][0],
                   "v_r": v["v_strut"][1], "F_l": v["F_side"][0], "F_r": v["F_side"][1],
                   "F_tl": v["F_tyre"][0], "F_tr": v["F_tyre"][1], "V_4l": v["V_4"][0], "V_4r": v["V_4"][1],
                   "x_ol": v["road"][0], "x_or": v["road"][1], "a_y": v["a_y"][0]})
    if "energy" in v:
        series["energy"] = v["energy"][0]
    if "V_oil" in v:
        series.update({f"V_{c}{side}": v["V_oil"][2 * i + j] for i, c in enumerate("123")
                       for j, side in enumerate("lr")})
    return series
