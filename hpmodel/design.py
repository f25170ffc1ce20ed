"""Suspension design by nonlinear programming (issue 10): Ipopt through the integrator.

The design variables (any subset of :data:`VARIABLES`, each within bounds) are left symbolic in the state
equation (``VehicleSystem(free=...)``). The objective is the Wk-weighted RMS sprung vertical acceleration
on an ISO 8608 road (:data:`hpmodel.ride.ROAD` by default): the ride filters ride along in the state
equation and ``int a_w^2 dt`` is a quadrature of the same integrator (CVODES). The constraint is the
sprung roll under the 3 m/s^2 lateral step, ``|theta_s(t_k)| <= roll_limit`` at every output time of a
second integrator (CVODES on a grid). Gradients: CasADi differentiates both integrators by CVODES'
forward sensitivities (one sensitivity system per design variable: a gradient costs about ``1 + n``
simulations, where central differences would cost ``2 n``); Ipopt approximates the Hessian by limited-memory
updates (second-order sensitivities would cost ``n^2`` more). The optimum is re-simulated by
:func:`hpmodel.simulation.simulate` to confirm the optimiser's numbers.

The optimisation runs the thesis' assumption set (no stops, linear tyres: with stops a design could buy
its ride from them); the re-simulation also runs the optimum with the physical limits on and reports the
limits it reaches.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from hpmodel import configs, console, excitation, metrics, model as hm, ride, simulation, vehicle
from hpmodel.fitting import FITTABLE, IterationProgress
from hpmodel.params import Parameters

#: design variables (names of :data:`hpmodel.fitting.FITTABLE`) and their widest bounds
VARIABLES = {"strut.orifice_area": (1e-5, 5e-4), "pipe.diameter": (0.005, 0.06), "pipe.length": (0.2, 10.0)}
#: the lateral step of the roll constraint, its duration and the constraint's time step [s]
STEP, STEP_DURATION, STEP_GRID = excitation.LateralStep(), 5.0, 0.02
#: integrator tolerances of the design problem (the re-simulation uses simulate's own)
RTOL, ATOL = 1e-7, 1e-8


class DesignError(ValueError):
    """A design request that cannot be posed (unknown or empty variables, bounds outside the valid range)."""


class OptimisationError(RuntimeError):
    """An optimisation that stopped because a run at one of its designs could not be integrated."""


@dataclass
class DesignResult:
    """The optimum, the metrics before and after, Ipopt's status and the re-simulation's check."""

    config: str
    variables: dict[str, float]
    start: dict[str, float]
    bounds: dict[str, tuple[float, float]]
    objective_before: float
    objective_after: float
    peak_roll_before_rad: float
    peak_roll_after_rad: float
    roll_limit_rad: float | None
    success: bool
    status: str
    iterations: int
    primal_infeasibility: float
    dual_infeasibility: float
    resimulated: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        return {"config": self.config, "variables": self.variables, "start": self.start,
                "bounds": {k: list(v) for k, v in self.bounds.items()},
                "objective": "Wk-weighted RMS sprung vertical acceleration [m/s^2]",
                "weighted_rms_vertical_before_m_per_s2": self.objective_before,
                "weighted_rms_vertical_after_m_per_s2": self.objective_after,
                "peak_roll_before_rad": self.peak_roll_before_rad, "peak_roll_after_rad": self.peak_roll_after_rad,
                "roll_limit_rad": self.roll_limit_rad, "success": self.success, "status": self.status,
                "iterations": self.iterations, "primal_infeasibility": self.primal_infeasibility,
                "dual_infeasibility": self.dual_infeasibility, "resimulated": self.resimulated}


def _bounds(bounds: dict) -> dict[str, tuple[float, float]]:
    if not bounds:
        raise DesignError(f"no design variables; choose from {', '.join(VARIABLES)}")
    out = {}
    for name, (lo, hi) in bounds.items():
        if name not in VARIABLES:
            raise DesignError(f"cannot design {name!r}; valid: {', '.join(VARIABLES)}")
        low, high = VARIABLES[name]
        if not (math.isfinite(lo) and math.isfinite(hi) and low <= lo < hi <= high):
            raise DesignError(f"bounds of {name} = [{lo}, {hi}] are out of range: valid range is [{low}, {high}] "
                              "with lower < upper")
        out[name] = (float(lo), float(hi))
    return out


class Problem:
    """The objective and the roll constraint of a design as CasADi functions of the design variables."""

    def __init__(self, config: str, params: Parameters, names: tuple[str, ...], road: excitation.Excitation,
                 duration: float, model: str = "derived"):
        self.names = names
        base = dict(params=params, model=model, assumptions=vehicle.THESIS, free=names)
        self.ride = vehicle.VehicleSystem(configs.get(config), ride_filters=True, **base)
        self.roll = vehicle.VehicleSystem(configs.get(config), **base)
        self.duration = duration
        self.objective = self._objective(road, duration)
        self.peak_roll = self._roll()

    @staticmethod
    def _options(source: excitation.Excitation) -> dict:
        return {"reltol": RTOL, "abstol": ATOL, "max_num_steps": 200000, "disable_internal_warnings": True,
                "show_eval_warnings": False,
                "max_step_size": simulation.STEP_FRACTION * source.shortest_feature}

    def _objective(self, road, duration) -> ca.Function:
        """``P -> (1/T int a_w^2 dt)^(1/2)`` (quadrature of the ride integrator)."""
        problem, _ = simulation.problem(self.ride, road)
        f = self.ride.functions(road)
        rows = f.output_names
        scale = ca.DM(self.ride.scale)
        t0 = problem["p"][0]
        weighted = f.outputs(problem["t"] + t0, problem["x"] * scale, ca.DM(0, 1), problem["p"][1:])[
            rows.index("xdd_s_Wk")]
        F = ca.integrator("ride", "cvodes", {**problem, "quad": weighted**2}, 0.0, duration, self._options(road))
        P = ca.MX.sym("P", len(self.names))
        x0 = ca.DM(np.asarray(self.ride.equilibrium) / np.asarray(self.ride.scale))
        out = F(x0=x0, p=ca.vertcat(0.0, P))
        return ca.Function("objective", [P], [ca.sqrt(out["qf"] / duration)], ["P"], ["weighted_rms"])

    def _roll(self) -> ca.Function:
        """``P -> theta_s`` at every :data:`STEP_GRID` of the lateral step (CVODES on a grid)."""
        problem, _ = simulation.problem(self.roll, STEP)
        grid = np.arange(STEP_GRID, STEP_DURATION + STEP_GRID / 2, STEP_GRID)
        F = ca.integrator("roll", "cvodes", problem, 0.0, grid, self._options(STEP))
        P = ca.MX.sym("P", len(self.names))
        x0 = ca.DM(np.asarray(self.roll.equilibrium) / np.asarray(self.roll.scale))
        xf = F(x0=x0, p=ca.vertcat(0.0, P))["xf"]
        theta = xf[self.roll.states.index("theta_s"), :].T * self.roll.scale[self.roll.states.index("theta_s")]
        return ca.Function("roll", [P], [theta], ["P"], ["theta_s"])


def nominal(config: str, names, params: Parameters) -> dict[str, float]:
    """The nominal design as the model sees it (``strut.orifice_area = 0`` stands for the configuration's own)."""
    values = hm.values(configs.get(config), params, "derived")
    return {n: values[FITTABLE[n][0]] for n in names}


def _road(road: tuple, params: Parameters) -> tuple[excitation.Excitation, float]:
    road_class, speed, duration, seed = road
    return excitation.random_road(road_class, speed, duration, seed, 2 * params.vehicle.tyre_half_track), duration


def optimise(config: str, bounds: dict, params: Parameters | None = None, roll_limit: float | None = None,
             road: tuple = ride.ROAD, start: dict | None = None, max_iterations: int = 50) -> DesignResult:
    """Minimise the Wk-weighted RMS sprung vertical acceleration of ``config`` on the ISO 8608 ``road``
    (class, speed, duration, seed) over the design variables ``bounds`` (name -> (lower, upper), names of
    :data:`VARIABLES`), subject to ``|theta_s| <= roll_limit`` [rad] under the 3 m/s^2 step (None: no
    constraint), from ``start`` (default the nominal design, clipped into the bounds), by Ipopt.

    An infeasible limit comes back with ``success = False`` and Ipopt's status (for example
    ``Infeasible_Problem_Detected``), never as an optimum."""
    p = params or Parameters()
    b = _bounds(bounds)
    names = tuple(b)
    pipes = [n for n in names if n.startswith("pipe.")]
    if pipes and not configs.get(config).interconnected:
        raise DesignError(f"{', '.join(pipes)} cannot change {config}: it has no interconnecting pipes")
    if roll_limit is not None and not (math.isfinite(roll_limit) and 0 < roll_limit < 0.35):
        raise DesignError(f"roll limit {roll_limit!r} rad is out of range: valid range is (0, 0.35)")
    source, duration = _road(road, p)
    problem = Problem(config, p, names, source, duration)
    x0 = np.array([min(max((start or {}).get(n, v), b[n][0]), b[n][1]) for n, v in nominal(config, names, p).items()])
    scale = x0.copy()
    z = ca.MX.sym("z", len(names))
    f = problem.objective(z * scale)
    nlp = {"x": z, "f": f}
    if roll_limit is not None:
        nlp["g"] = problem.peak_roll(z * scale)
    options = {"ipopt.print_level": 5 if console.verbose() else 0, "ipopt.sb": "yes", "print_time": False,
               "ipopt.hessian_approximation": "limited-memory", "ipopt.tol": 1e-6, "ipopt.max_iter": max_iterations,
               "ipopt.acceptable_tol": 1e-4}
    lbx = np.array([b[n][0] for n in names]) / scale
    ubx = np.array([b[n][1] for n in names]) / scale
    args = {"x0": np.ones(len(names)), "lbx": lbx, "ubx": ubx}
    if roll_limit is not None:
        args.update(lbg=-roll_limit, ubg=roll_limit)
    progress = console.progress(total=max_iterations, description="Ipopt iterations")
    callback = IterationProgress("design_progress", len(names), progress)      # alive until the solve ends
    solver = ca.nlpsol("design", "ipopt", nlp, {**options, "iteration_callback": callback})
    try:
        with console.captured():
            sol = solver(**args)
    except RuntimeError as err:
        raise OptimisationError(f"{config}: a run at one of the designs Ipopt tried could not be integrated "
                                f"({str(err).splitlines()[-1]})") from None
    finally:
        progress.close()
    stats = solver.stats()
    zs = np.array(sol["x"].full()).ravel()
    optimum = dict(zip(names, (zs * scale).tolist()))
    before_roll = float(np.max(np.abs(problem.peak_roll(x0).full())))
    after_roll = float(np.max(np.abs(problem.peak_roll(zs * scale).full())))
    iterations = stats.get("iterations", {})
    result = DesignResult(
        config=config, variables=optimum, start=dict(zip(names, x0.tolist())), bounds=b,
        objective_before=float(problem.objective(x0)), objective_after=float(problem.objective(zs * scale)),
        peak_roll_before_rad=before_roll, peak_roll_after_rad=after_roll, roll_limit_rad=roll_limit,
        success=bool(stats["success"]), status=str(stats["return_status"]),
        iterations=int(stats.get("iter_count", 0)),
        primal_infeasibility=float(iterations["inf_pr"][-1]) if iterations.get("inf_pr") else 0.0,
        dual_infeasibility=float(iterations["inf_du"][-1]) if iterations.get("inf_du") else 0.0)
    result.resimulated = resimulate(config, p.replace(optimum), source, duration)
    return result


def resimulate(config: str, params: Parameters, road: excitation.Excitation, duration: float) -> dict:
    """The design re-run by :func:`hpmodel.simulation.simulate` (the thesis' set, as optimised): its
    weighted RMS and peak roll under the step, and the physical limits the physical model reaches."""
    system = vehicle.VehicleSystem(configs.get(config), params, "derived", assumptions=vehicle.THESIS,
                                   ride_filters=True)
    on_road = simulation.simulate(system, road, duration)
    step = simulation.simulate(vehicle.VehicleSystem(configs.get(config), params, "derived",
                                                     assumptions=vehicle.THESIS), STEP, STEP_DURATION)
    physical = simulation.simulate(vehicle.VehicleSystem(configs.get(config), params, "derived",
                                                         ride_filters=True), road, duration)
    return {"success": on_road.success and step.success, "message": f"road: {on_road.message}; step: {step.message}",
            "weighted_rms_vertical_m_per_s2": metrics.rms(on_road.dense_time, on_road.dense_series["xdd_s_Wk"])
            if on_road.success else None,
            "peak_roll_rad": float(np.max(np.abs(step.dense_series["theta_s"]))) if step.success else None,
            "physical_limits_on_road": physical.validity["warnings"] if len(physical.time) else []}


def pareto(config: str, bounds: dict, limits, params: Parameters | None = None, road: tuple = ride.ROAD,
           max_iterations: int = 50) -> tuple[dict, list[DesignResult]]:
    """The ride-roll front of ``config`` by the epsilon-constraint method: :func:`optimise` under each roll
    limit of ``limits`` [rad] (ascending). The problem is not convex: IC-I's peak roll is nearly flat in the
    orifice area about the nominal design (0.04595-0.04598 rad from 55 to 70 mm^2, where the step's
    overshoot takes over from its steady roll), and from there Ipopt stops at a point of local
    infeasibility for a tighter limit that smaller areas meet. So each limit is tried from
    the previous optimum, the nominal design and the lower corner of the bounds in turn until one succeeds;
    a limit none of them meets comes back with ``success = False`` (the last attempt's status). Returns the
    nominal design's point (``variables``, ``weighted_rms_vertical_m_per_s2``, ``peak_roll_rad``; clipped into
    the bounds) and one result per limit."""
    values = sorted(float(v) for v in limits)
    if not values:
        raise DesignError("a front needs at least one roll limit")
    b = _bounds(bounds)
    p = params or Parameters()
    source, duration = _road(road, p)
    problem = Problem(config, p, tuple(b), source, duration)
    x = [min(max(v, b[n][0]), b[n][1]) for n, v in nominal(config, tuple(b), p).items()]
    point = {"variables": dict(zip(b, x)), "weighted_rms_vertical_m_per_s2": float(problem.objective(x)),
             "peak_roll_rad": float(np.max(np.abs(problem.peak_roll(x).full())))}
    corner = {n: lo for n, (lo, _) in b.items()}
    results, previous = [], None
    for limit in values:
        for start in ([previous] if previous else []) + [None, corner]:
            result = optimise(config, b, params, limit, road, start, max_iterations)
            if result.success:
                previous = result.variables
                break
        results.append(result)
    return point, results
