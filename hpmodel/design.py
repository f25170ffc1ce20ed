"""Suspension design by nonlinear programming (issue 10): Ipopt through the integrator.

The design variables (any subset of :data:`VARIABLES`, each within bounds: orifice areas, pipe diameter
and length, the static gas volume through the static deflection, the UC-RB anti-roll bar, the damping
valve's area ratio and transition and full-open velocities, the normally-open valve's minimum diameter
and closing and closed velocities) are left symbolic in the state equation (``VehicleSystem(free=...)``),
without a valve, with the damping valve of eq 3.6 or with the normally-open valve of section 3.4. The
objective is the Wk-weighted RMS sprung vertical acceleration (or another road metric of
:data:`OBJECTIVES`) on an ISO 8608 road (:data:`hpmodel.ride.ROAD` by default): the ride filters ride along in the state
equation and ``int a_w^2 dt`` is a quadrature of the same integrator (CVODES, or IDAS with the valve).
Constraints: the sprung roll under the 3 m/s^2 lateral step, ``|theta_s(t_k)| <= roll_limit`` at every
output time of a second integrator; and on the road run (:data:`ROAD_LIMITS`) the working space (three
RMS strokes over the stop clearance), the dynamic tyre load ratio (both by quadratures, as
:func:`hpmodel.metrics.of_run` defines them) and the lowest absolute oil-chamber pressure at every
:data:`PRESSURE_GRID` of the run. Gradients: CasADi differentiates both integrators by the solvers' own
sensitivities, choosing the direction by the outputs against the inputs: the scalar objective's gradient by
the road run's adjoint (backward) sensitivities, one backward run whatever the number of variables (measured
in ``benchmarks`` against forward sensitivities forced, one direction per variable: 2.2 s against 5.0 s for 3
variables on a 5 s road), the step's hundreds of roll constraints by forward sensitivities; Ipopt approximates
the Hessian by limited-memory updates (second-order sensitivities would cost ``n^2`` more). The optimum is
re-simulated by :func:`hpmodel.simulation.simulate` to confirm the optimiser's numbers.

``method="spectral"`` replaces the road run by the spectral ride metrics of the statistically linearised
vehicle on the road's class and speed (:class:`hpmodel.spectral.Linearisation`): explicit functions of the
design with exact first and second derivatives, so Ipopt runs with the exact Hessian (from two variables on:
:meth:`Problem.hessian`); ``"spectral+time"`` starts the time-domain optimisation at the spectral optimum. Either
way the re-simulation judges the optimum on the road and reports the difference. A front (:func:`pareto`) solves
one NLP for all its roll limits (:class:`Nlp`), each limit from the previous optimum, warm-started where it holds.

The optimisation runs the thesis' assumption set (no stops, linear tyres: with stops a design could buy
its ride from them); the re-simulation also runs the optimum with the physical limits on and reports the
limits it reaches.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from hpmodel import (
    configs,
    console,
    excitation,
    inputs,
    metrics,
    ride,
    simulation,
    spectral,
    suspension,
    validity,
    valves,
    vehicle,
)
from hpmodel import model as hm
from hpmodel.fitting import IterationProgress
from hpmodel.params import Parameters
from hpmodel.thesis import chapter4

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "CHAMBERS",
    "chambers_of",
    "COMPRESSIBLE_STATES",
    "DesignError",
    "DesignResult",
    "FRONT_FACTORS",
    "front_figure",
    "FRONT_ROAD",
    "FRONT_VALVES",
    "FRONT_VARIABLES",
    "fronts",
    "HESSIANS",
    "IPOPT",
    "METHODS",
    "Nlp",
    "OBJECTIVES",
    "OptimisationError",
    "optimise",
    "pareto",
    "PRESSURE_GRID",
    "Problem",
    "resimulate",
    "ROAD_LIMITS",
    "ROAD_OUTPUTS",
    "SECONDS_PER_SAMPLE",
    "VARIABLES",
    "variable_range",
    "WARM_START",
    "applicable",
    "work",
]

#: design variables (names of :data:`hpmodel.suspension.FREE`) and their widest bounds: the damping valve's
#: area ratio up to 3.5 because UC's valve opens fully at 4 (0.6 / 0.15 m/s, :func:`hpmodel.valves.thresholds`)
VARIABLES = {
    "strut.orifice_area": (1e-5, 5e-4),
    "pipe.diameter": (0.005, 0.06),
    "pipe.length": (0.2, 10.0),
    "strut.static_deflection": (0.06, 0.2),
    "vehicle.roll_bar_stiffness": (1e4, 2e6),
    "valve.area_ratio": (1.0, 3.5),
    "valve.transition_velocity": (0.01, 0.3),
    "valve.full_open_velocity": (0.35, 1.5),
    "valve.minimum_diameter": (0.001, 0.012),
    "valve.closing_velocity": (0.01, 0.3),
    "valve.closed_velocity": (0.35, 1.5),
}
#: constraints on the road run: name -> (what is limited, "max" or "min", valid range of the limit)
ROAD_LIMITS = {
    "working_space": (
        "3 RMS strokes over the smaller stop clearance (working_space_3sigma_over_clearance)",
        "max",
        (0.0, 10.0),
    ),
    "tyre_load": ("RMS dynamic tyre load over the static load (dynamic_tyre_load_ratio)", "max", (0.0, 10.0)),
    "min_pressure": (
        "lowest absolute oil-chamber pressure [Pa] at every PRESSURE_GRID of the road run",
        "min",
        (0.0, 1e6),
    ),
}
#: what a design may minimise on the road run (default the first): name -> what it is; the two-sided ratios
#: as the RMS of both sides (smooth where their maximum is not)
OBJECTIVES = {
    "weighted_rms": "Wk-weighted RMS sprung vertical acceleration [m/s^2]",
    "working_space": "3 RMS strokes over the stop clearance, RMS of both sides [-]",
    "tyre_load": "RMS dynamic tyre load over the static load, RMS of both sides [-]",
}
#: the outputs of a problem's road run (:attr:`Problem.road`), in order: the weighted RMS and the
#: working space and tyre load ratios (left, right)
ROAD_OUTPUTS = ("weighted_rms", "working_space", "tyre_load")
#: time step [s] of the road run's pressure constraint (simulate's dense spacing, so that the re-simulated
#: minimum is the constrained one)
PRESSURE_GRID = 0.005
#: oil chambers whose pressure the constraint holds
CHAMBERS = tuple(f"P_{c}{side}" for c in "123" for side in "lr")


def chambers_of(system: vehicle.VehicleSystem) -> list[str]:
    """The oil chambers' pressure rows of ``system`` (:data:`CHAMBERS` in the roll plane; every corner's chambers 1-3
    its struts have on two axles)."""
    names = set(system.output_names)
    return [f"P_{c}{side}" for c in "123" for side in system.mechanics.corners if f"P_{c}{side}" in names]


#: the lateral step of the roll constraint, its duration and the constraint's time step [s]
STEP, STEP_DURATION, STEP_GRID = excitation.LateralStep(), 5.0, 0.02
#: integrator tolerances of the design problem (the re-simulation uses simulate's own)
RTOL, ATOL = 1e-7, 1e-8
#: Ipopt's options: limited-memory Hessian (second-order sensitivities would cost n^2 more), and its
#: tolerances
IPOPT = {"ipopt.hessian_approximation": "limited-memory", "ipopt.tol": 1e-6, "ipopt.acceptable_tol": 1e-4}
#: Ipopt's warm start along a front (each limit from the previous limit's optimum and multipliers): the start kept
#: (bound pushes of 1e-9) and a small barrier parameter, so that a limit the previous optimum already meets is met at
#: once (Ipopt's documented recipe; a cold start takes 10-20 iterations to the same point)
WARM_START = {
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-9,
    "ipopt.warm_start_bound_frac": 1e-9,
    "ipopt.warm_start_slack_bound_push": 1e-9,
    "ipopt.warm_start_slack_bound_frac": 1e-9,
    "ipopt.warm_start_mult_bound_push": 1e-9,
    "ipopt.mu_init": 1e-6,
}
#: Ipopt's Hessian of a design (:func:`optimise`'s ``hessian``; :meth:`Problem.hessian`)
HESSIANS = {
    "auto": "exact for the spectral method with two variables or more (not with a DAE roll step), else limited-memory",
    "exact": "second-order derivatives (the spectral method; not with a DAE roll step: valves or links)",
    "limited-memory": "Ipopt's quasi-Newton updates",
}
#: how a design's road metrics are computed (:func:`optimise`'s ``method``)
METHODS = {
    "time": "the road run integrated with its sensitivities (adjoint for the objective), limited-memory Hessian",
    "spectral": "the spectral metrics of the statistically linearised vehicle (hpmodel.spectral), exact Hessian "
    "(limited-memory for one variable or where the roll step is a DAE)",
    "spectral+time": "the spectral optimum as the start of the time-domain optimisation",
}


#: seconds one road run of a design problem takes per road sample (the profile's 5 cm spacing driven at
#: the road's speed), measured on 2 shared cores: 1-3 s for the 5,000 samples of the default road (IC-I,
#: class C at 25 m/s for 10 s), so 4e-4 s a sample at the upper end
SECONDS_PER_SAMPLE = 4e-4
#: largest estimated work [s] of an optimisation (or a front's) before it is refused up front, and the
#: work above which the command line warns before it starts (the estimate is an upper bound: Ipopt takes
#: 10-20 of its 50 iterations on the default road)
WORK_LIMIT, WORK_WARNING = 4 * 3600.0, 600.0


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
    #: the ISO 2631-1 Wk-weighted vertical RMS [m/s^2] at the start and at the optimum (whatever was minimised)
    weighted_rms_before: float
    weighted_rms_after: float
    peak_roll_before_rad: float
    peak_roll_after_rad: float
    roll_limit_rad: float | None
    success: bool
    status: str
    iterations: int
    primal_infeasibility: float
    dual_infeasibility: float
    resimulated: dict = field(default_factory=dict)
    valve: str = "none"
    #: each road limit of :data:`ROAD_LIMITS` asked for: its limit, value before and after, and met
    constraints: dict = field(default_factory=dict)
    #: what was minimised (a name of :data:`OBJECTIVES`) and its value before and after
    objective: str = "weighted_rms"
    objective_values: tuple = ()
    #: how the road metrics were computed (a name of :data:`METHODS`)
    method: str = "time"
    #: the gas law of the struts (:data:`hpmodel.gas.LAWS`)
    gas: str = "polytropic"
    #: with "spectral+time": the spectral stage's optimum, status, iterations and seconds
    spectral_start: dict | None = None
    #: Ipopt's Hessian: "exact" or "limited-memory" (:meth:`Problem.hessian`)
    hessian: str = "limited-memory"

    def as_dict(self) -> dict:
        """JSON-ready record of the optimum (the ``--json`` output of ``hpmodel design``)."""
        return {
            "config": self.config,
            "valve": self.valve,
            "gas": self.gas,
            "variables": self.variables,
            "start": self.start,
            "bounds": {k: list(v) for k, v in self.bounds.items()},
            "objective": OBJECTIVES[self.objective],
            "objective_name": self.objective,
            "objective_before": self.objective_values[0] if self.objective_values else self.weighted_rms_before,
            "objective_after": self.objective_values[1] if self.objective_values else self.weighted_rms_after,
            "weighted_rms_vertical_before_m_per_s2": self.weighted_rms_before,
            "weighted_rms_vertical_after_m_per_s2": self.weighted_rms_after,
            "peak_roll_before_rad": self.peak_roll_before_rad,
            "peak_roll_after_rad": self.peak_roll_after_rad,
            "roll_limit_rad": self.roll_limit_rad,
            "road_limits": self.constraints,
            "success": self.success,
            "status": self.status,
            "iterations": self.iterations,
            "primal_infeasibility": self.primal_infeasibility,
            "dual_infeasibility": self.dual_infeasibility,
            "resimulated": self.resimulated,
            "method": self.method,
            "hessian": self.hessian,
            "spectral_start": self.spectral_start,
        }


def _bounds(bounds: dict, config: str, valve) -> dict[str, tuple[float, float]]:
    if not inputs.mapping(bounds, "bounds", DesignError):
        raise DesignError(f"no design variables; choose from {', '.join(VARIABLES)}")
    out = {}
    for name, pair in bounds.items():
        if name not in VARIABLES and not str(name).startswith("circuit."):
            raise DesignError(
                f"cannot design {name!r}; valid: {', '.join(VARIABLES)}, or a value the circuit file sets, "
                "circuit.ELEMENT.SETTING"
            )
        if len(inputs.numbers(pair, f"bounds of {name}", DesignError)) != 2:
            raise DesignError(f"bounds of {name} must be (lower, upper), got {pair!r}")
        (lo, hi), (low, high) = pair, variable_range(name, config)
        if not low <= lo < hi <= high:
            raise DesignError(
                f"bounds of {name} = [{lo}, {hi}] are out of range: valid range is [{low}, {high}] with lower < upper"
            )
        out[name] = (float(lo), float(hi))
    applicable(tuple(out), config, valve)
    return out


def variable_range(name: str, config: str) -> tuple[float, float]:
    """The range a design variable may take: :data:`VARIABLES`' or, for a value of the circuit file's own
    (``circuit.ELEMENT.SETTING``, :meth:`hpmodel.circuit.Circuit.own_setting`), its setting's."""
    if name in VARIABLES:
        return VARIABLES[name]
    try:
        setting = configs.get(config).own_setting(name)
    except ValueError as err:
        raise DesignError(str(err)) from None
    return setting.low, setting.high


def applicable(
    names: tuple[str, ...], config: str, valve: valves.Valve | None, error: type[Exception] = DesignError
) -> None:
    """Refuse (``error``) design variables of :data:`VARIABLES` that ``config`` with ``valve`` does not have: pipes
    without interconnecting pipes, the anti-roll bar without one, a valve's settings without that valve, the
    pipes with the normally-open valve (its thresholds are solved for the nominal pipe)."""
    c = configs.get(config)
    pipes = [n for n in names if n.startswith("pipe.")]
    if pipes and not c.interconnected:
        raise error(f"{', '.join(pipes)} cannot change {config}: it has no interconnecting pipes")
    if "vehicle.roll_bar_stiffness" in names and not c.anti_roll_bar:
        raise error(f"vehicle.roll_bar_stiffness cannot change {config}: it has no anti-roll bar (UC-RB has)")
    for kind, label, owned in (
        (valves.DampingValve, "damping", suspension.DAMPING_SETTINGS),
        (valves.InterconnectionValve, "interconnection", suspension.INTERCONNECTION_SETTINGS),
    ):
        settings = [n for n in names if n in owned]
        if settings and not isinstance(valve, kind):
            raise error(
                f"{', '.join(settings)} needs the {label} valve (valve='{label}' in Python; on the command line "
                f"--valves {label} for optimise, --valve {label} for ride)"
            )
    if isinstance(valve, valves.InterconnectionValve):
        if not c.interconnected:
            raise error(f"the interconnection valve needs pipes: {config} has none")
        if pipes:
            raise error(
                f"{', '.join(pipes)} cannot change with the interconnection valve (its thresholds are "
                "solved for the nominal pipe): vary its settings instead"
            )


def _road_limits(limits: dict | None) -> dict[str, float]:
    out = {}
    for name, value in inputs.mapping(limits or {}, "limits", DesignError).items():
        if name not in ROAD_LIMITS:
            raise DesignError(f"unknown road limit {name!r}; valid: {', '.join(ROAD_LIMITS)}")
        low, high = ROAD_LIMITS[name][2]
        out[name] = inputs.number(
            value, f"{name} limit", DesignError, low=low, high=high, low_open=True, high_open=True
        )
    return out


class Problem:
    """The objective and the constraints of a design as CasADi functions of the design variables:
    :attr:`objective` (``P -> weighted RMS``), :attr:`road` (``P ->`` the road run's weighted RMS, working
    space ratio and tyre load ratio per side; with ``spectrum`` (ISO 8608 class, speed [m/s]) their spectral
    values on that road, :mod:`hpmodel.spectral`), :attr:`pressures` (the chamber pressures at every
    :data:`PRESSURE_GRID`) and :attr:`peak_roll` (``P -> theta_s`` at every :data:`STEP_GRID` of the step)."""

    def __init__(
        self,
        config: str,
        params: Parameters,
        names: tuple[str, ...],
        road: excitation.Excitation,
        duration: float,
        model: str = "derived",
        valve: valves.Valve | None = None,
        spectrum: tuple[str, float] | None = None,
        gas: str = "polytropic",
        hessian: str = "auto",
    ):
        self.names = names
        self.params = params
        #: the Hessian asked for (a name of :data:`HESSIANS`; :meth:`hessian`)
        self.hessian_choice = inputs.choice(hessian, "hessian", tuple(HESSIANS), DesignError)
        if hessian == "exact" and spectrum is None:
            raise DesignError(
                "the exact Hessian goes with the spectral method (the time method's would take the road run's "
                "second-order sensitivities): use hessian auto or limited-memory"
            )
        #: the gas law of the struts (:data:`hpmodel.gas.LAWS`)
        self.gas = gas
        base = dict(params=params, model=model, valve=valve, assumptions=vehicle.THESIS, free=names, gas=gas)
        self.ride = vehicle.VehicleSystem(configs.get(config), ride_filters=True, **base)
        self.roll = vehicle.VehicleSystem(configs.get(config), **base)
        #: the road run: its excitation and duration [s]
        self.source = (road, duration)
        #: "spectral" or "time": how :attr:`road` computes the metrics
        self.method = "time" if spectrum is None else "spectral"
        self.road = self._road(*self.source) if spectrum is None else self._spectral(*spectrum)
        P = ca.MX.sym("P", len(names))
        self.objective = ca.Function("objective", [P], [self.road(P)[0]], ["P"], ["weighted_rms"])
        self.peak_roll = self._roll()
        self._nlps: dict[tuple, Nlp] = {}
        #: the re-simulations (:func:`resimulate`) of the optima solved so far, by their variables
        self.judged: dict[tuple, dict] = {}

    @staticmethod
    def _goal_of(name: str, road):
        """The road metric ``name`` of :data:`OBJECTIVES` from the outputs ``road`` of :attr:`road`
        (symbolic or numeric)."""
        if name == "weighted_rms":
            return road[0]
        ratios = road[ROAD_OUTPUTS.index(name)]
        return ca.sqrt(ca.sumsqr(ratios) / ratios.numel())

    def hessian(self, roll_limit: float | None) -> str:
        """Ipopt's Hessian of this problem: "exact" for the spectral method with two design variables or more (the
        objective and the road limits are explicit functions of the design, the roll limit's step run by
        second-order sensitivities: the benchmark's 3-variable design converges in 20 iterations, and exceeds 50
        with limited-memory updates along its flat valley) unless that step run is a DAE, with valves or links
        (IDAS's second-order sensitivities fail there: Invalid_Number_Detected); else "limited-memory": the time
        method, and the spectral method of one variable, whose Hessian reduced to the fixed point's constraints is a
        scalar the secant updates capture (IC-I's 10-point front: about as many iterations at 0.16 s each against
        0.5 s exact ones, the same optima to 1e-7). That is ``"auto"``; ``"exact"`` and ``"limited-memory"`` asked for
        (:data:`HESSIANS`) are taken as they are, the exact one refused (:class:`DesignError`) where the roll step is
        a DAE."""
        dae = roll_limit is not None and bool(self.roll.algebraic)
        if self.hessian_choice == "exact" and dae:
            raise DesignError(
                f"{self.roll.config.name}: no exact Hessian under a roll limit with valves or links (IDAS gives no "
                "second-order sensitivities of the step run): use hessian auto or limited-memory"
            )
        if self.hessian_choice != "auto":
            return self.hessian_choice
        exact = self.method == "spectral" and len(self.names) > 1 and not dae
        return "exact" if exact else "limited-memory"

    def formulation(self, P: ca.MX) -> tuple:
        """The road outputs of the NLP at the design ``P`` and the unknowns they add, ``(road, Y, lby, uby, h, lbh,
        ubh)``: for the time method :attr:`road` at ``P`` and none; for the spectral method the fixed point's root
        ``R`` (:class:`hpmodel.spectral.Linearisation`) as unknowns ``Y`` of the NLP, its residual ``= 0`` and the
        root's positive definiteness (:meth:`hpmodel.spectral.Linearisation.definite`) as constraints ``h`` and the
        outputs explicit in ``(P, R)`` (the simultaneous form: no rootfinder inside the NLP's functions, whose
        derivatives are then those of explicit expressions); their start :meth:`root_start`."""
        if self.method == "time":
            return self.road(P), ca.MX(0, 1), [], [], ca.MX(0, 1), [], []
        R = ca.MX.sym("R", len(self.linear.nominal))
        road = self._spectral_outputs(self.linear.response(R, P)[0])
        residual = self.linear.residual(R, P)
        definite, floor = self.linear.definite(R)
        h = ca.vertcat(residual, definite)
        lbh = np.concatenate([np.zeros(residual.numel()), floor])
        ubh = np.concatenate([np.zeros(residual.numel()), np.full(floor.size, np.inf)])
        return road, R, *self.linear.root_bounds, h, lbh, ubh

    def root_start(self, start: np.ndarray) -> np.ndarray:
        """The start of :meth:`formulation`'s unknowns at the design ``start``: none for the time method; for the
        spectral method the fixed point's root there (the nominal design's where Newton's method finds none there:
        Ipopt's constraints find it)."""
        if self.method == "time":
            return np.zeros(0)
        try:
            with console.captured():
                return np.array(self.linear.function(start)[2].full()).ravel()
        except RuntimeError:
            return np.array(self.linear.nominal)

    def clipped(self, b: dict, start: dict | None = None) -> np.ndarray:
        """The design ``start`` (names -> values; the nominal design's value where it names none) clipped into the
        bounds ``b``, in the order of ``b``."""
        nominal = dict(zip(self.names, self.ride.free_values))
        return np.array([min(max((start or {}).get(n, nominal[n]), lo), hi) for n, (lo, hi) in b.items()])

    def nlp(self, b: dict, roll: bool, road_limits: dict, objective: str, max_iterations: int, warm: bool) -> Nlp:
        """The NLP of this problem over the bounds ``b``, with the roll limit or without (``roll``), under the
        ``road_limits``, minimising ``objective``: built once for each of these and kept (:class:`Nlp`; a front
        solves one for all its limits), ``warm`` for Ipopt's warm start (:data:`WARM_START`)."""
        key = (tuple(b.items()), roll, tuple(road_limits.items()), objective, max_iterations, warm)
        if key not in self._nlps:
            self._nlps[key] = Nlp(self, b, roll, road_limits, objective, max_iterations, warm)
        return self._nlps[key]

    @staticmethod
    def _options(source: excitation.Excitation) -> dict:
        return {
            "reltol": RTOL,
            "abstol": ATOL,
            "max_num_steps": 200000,
            "disable_internal_warnings": True,
            "show_eval_warnings": False,
            "max_step_size": simulation.STEP_FRACTION * source.shortest_feature,
        }

    def _start(self, system: vehicle.VehicleSystem) -> ca.DM:
        return ca.DM(np.asarray(system.equilibrium) / np.asarray(system.scale))

    def _road(self, road, duration) -> ca.Function:
        """``P -> (weighted RMS, working space ratio (l, r), tyre load ratio (l, r))``: the quadratures
        ``int a_w^2``, ``int (x - x_0)^2`` and ``int F_t^2`` of the ride integrator over the whole run."""
        problem, solver = simulation.problem(self.ride, road)
        at = self._rows(road, problem)
        names = self.ride.functions(road).output_names
        rest = self._rest(road)
        corners = self.ride.mechanics.corners
        strokes = [at(f"x_{s}") - rest[names.index(f"x_{s}")] for s in corners]
        quad = ca.vertcat(at("xdd_s_Wk") ** 2, *[x**2 for x in strokes], *[at(f"F_t{s}") ** 2 for s in corners])
        F = ca.integrator("ride", solver, {**problem, "quad": quad}, 0.0, duration, self._options(road))
        P = ca.MX.sym("P", len(self.names))
        rms = ca.sqrt(F(x0=self._start(self.ride), p=ca.vertcat(0.0, P))["qf"] / duration)
        n = len(corners)
        return ca.Function(
            "road", [P], self._ratios(rms[0], rms[1 : 1 + n], rms[1 + n : 1 + 2 * n]), ["P"], list(ROAD_OUTPUTS)
        )

    def _spectral(self, road_class: str, speed: float) -> ca.Function:
        """``P -> (weighted RMS, working space ratio (l, r), tyre load ratio (l, r))`` of the statistically
        linearised vehicle on the ISO 8608 road of ``road_class`` at ``speed`` (:class:`hpmodel.spectral.Linearisation`:
        exact first and second derivatives)."""
        try:
            #: the statistically linearised vehicle (the spectral method)
            self.linear = spectral.Linearisation(self.ride, road_class, speed)
        except (spectral.SpectralError, hm.ModelError) as err:
            raise DesignError(f"no spectral method for this design: {err}") from None
        P = ca.MX.sym("P", len(self.names))
        return ca.Function("road", [P], self._spectral_outputs(self.linear.function(P)[0]), ["P"], list(ROAD_OUTPUTS))

    def _spectral_outputs(self, rms) -> list:
        """:data:`ROAD_OUTPUTS` from the RMS of :attr:`hpmodel.spectral.Linearisation.outputs`."""
        at = self.linear.outputs.index
        corners = self.ride.mechanics.corners
        return self._ratios(
            rms[0],
            ca.vertcat(*[rms[at(f"x_{c}")] for c in corners]),
            ca.vertcat(*[rms[at(f"F_t{c}")] for c in corners]),
        )

    def _ratios(self, weighted, strokes, tyres) -> list:
        """:data:`ROAD_OUTPUTS` from the weighted RMS and the RMS strokes and tyre forces (per side, or per corner on
        two axles): three strokes over the smaller stop clearance, the tyre force over its static load (as
        :func:`hpmodel.metrics.of_run` defines them)."""
        clearance = min(self.params.strut.bump_clearance, self.params.strut.rebound_clearance)
        return [weighted, 3 * strokes / clearance, tyres / ca.DM(self.ride.static_tyre_loads)]

    def _rows(self, road, problem):
        """The ride system's output rows by name, as expressions of the integrator problem's symbols."""
        f = self.ride.functions(road)
        z = problem.get("z", ca.SX(0, 1))
        row = f.outputs(problem["t"] + problem["p"][0], problem["x"] * ca.DM(self.ride.scale), z, problem["p"][1:])
        return lambda key: row[f.output_names.index(key)]

    def _rest(self, road) -> list[float]:
        """The ride system's output rows at its static equilibrium."""
        f = self.ride.functions(road)
        z = ca.DM.zeros(len(self.ride.algebraic))
        return np.array(f.outputs(0.0, ca.DM(self.ride.equilibrium), z, self.ride.free_values).full()).ravel().tolist()

    @cached_property
    def pressures(self) -> ca.Function:
        """``P ->`` the chamber pressures (rows :func:`chambers_of`) at every :data:`PRESSURE_GRID` of the road run
        (a second integrator on that grid, built only where a pressure limit asks for it)."""
        road, duration = self.source
        problem, solver = simulation.problem(self.ride, road)
        at = self._rows(road, problem)
        z = problem.get("z", ca.SX(0, 1))
        grid = np.arange(PRESSURE_GRID, duration + PRESSURE_GRID / 2, PRESSURE_GRID)
        F = ca.integrator("ride_grid", solver, problem, 0.0, grid, self._options(road))
        chambers = chambers_of(self.ride)
        rows = ca.Function(
            "pressures", [problem["t"], problem["x"], z, problem["p"]], [ca.vertcat(*[at(k) for k in chambers])]
        )
        P = ca.MX.sym("P", len(self.names))
        p = ca.vertcat(0.0, P)
        out = F(x0=self._start(self.ride), p=p)
        zf = out["zf"] if z.numel() else ca.MX(0, len(grid))
        return ca.Function(
            "pressures",
            [P],
            [rows.map(len(grid))(ca.DM(grid).T, out["xf"], zf, ca.repmat(p, 1, len(grid)))],
            ["P"],
            ["pressures"],
        )

    def _roll(self) -> ca.Function:
        """``P -> theta_s`` at every :data:`STEP_GRID` of the lateral step (CVODES or IDAS on a grid)."""
        problem, solver = simulation.problem(self.roll, STEP)
        grid = np.arange(STEP_GRID, STEP_DURATION + STEP_GRID / 2, STEP_GRID)
        F = ca.integrator("roll", solver, problem, 0.0, grid, self._options(STEP))
        P = ca.MX.sym("P", len(self.names))
        xf = F(x0=self._start(self.roll), p=ca.vertcat(0.0, P))["xf"]
        theta = xf[self.roll.states.index("theta_s"), :].T * self.roll.scale[self.roll.states.index("theta_s")]
        return ca.Function("roll", [P], [theta], ["P"], ["theta_s"])

    def constraints(
        self, P: ca.MX, roll_limit: float | None, limits: dict[str, float], road: list
    ) -> tuple[ca.MX, np.ndarray, np.ndarray]:
        """``(g, lbg, ubg)`` of the roll limit and the road ``limits`` at the design ``P``, whose road outputs
        are ``road`` (:meth:`formulation`)."""
        g, lo, hi = [], [], []
        if roll_limit is not None:
            theta = self.peak_roll(P)
            g.append(theta)
            lo.append(np.full(theta.numel(), -roll_limit))
            hi.append(np.full(theta.numel(), roll_limit))
        for name, value in limits.items():  # as value / limit against 1: scaled alike
            expr = ca.vec(self.pressures(P) if name == "min_pressure" else road[ROAD_OUTPUTS.index(name)]) / value
            g.append(expr)
            lo.append(np.full(expr.numel(), 1.0 if ROAD_LIMITS[name][1] == "min" else -np.inf))
            hi.append(np.full(expr.numel(), 1.0 if ROAD_LIMITS[name][1] == "max" else np.inf))
        if not g:
            return ca.MX(0, 1), np.zeros(0), np.zeros(0)
        return ca.vertcat(*g), np.concatenate(lo), np.concatenate(hi)

    def measure(
        self, x: np.ndarray, objective: str, limits: Iterable[str], root: np.ndarray | None = None
    ) -> dict[str, float]:
        """At design ``x``, from one road run: the weighted RMS, the ``objective`` (as ``"objective"``) and
        the road limits ``limits`` (the larger side of each ratio, the lowest pressure: a second run); for the
        spectral method at the fixed point's ``root`` where given (the NLP's: Newton's method from the nominal
        design's root need not find it at a distant design), else at the one :attr:`road` solves for."""
        if root is None or self.method == "time":
            road = self.road(x)
        else:
            road = self._spectral_outputs(self.linear.response(root, x)[0])
        values = {
            "working_space": lambda: float(np.max(road[ROAD_OUTPUTS.index("working_space")].full())),
            "tyre_load": lambda: float(np.max(road[ROAD_OUTPUTS.index("tyre_load")].full())),
            "min_pressure": lambda: float(np.min(self.pressures(x).full())),
        }
        return {
            "weighted_rms": float(road[0]),
            "objective": float(self._goal_of(objective, road)),
            **{name: values[name]() for name in limits},
        }


class Nlp:
    """One NLP of a :class:`Problem` for Ipopt (:meth:`Problem.nlp`), built once and solved from any start under any
    roll limit: the variables scaled by the nominal design clipped into the bounds (:attr:`scale`), the road outputs'
    unknowns after them (:meth:`Problem.formulation`), the roll limit's rows first among the constraints (their
    bounds at each solve, :meth:`bounds`), the others' bounds fixed; Ipopt's Hessian :meth:`Problem.hessian`."""

    def __init__(
        self,
        problem: Problem,
        b: dict,
        roll: bool,
        road_limits: dict,
        objective: str,
        max_iterations: int,
        warm: bool,
    ):
        names = tuple(b)
        #: the variables' scale: the nominal design clipped into the bounds
        self.scale = problem.clipped(b)
        z = ca.MX.sym("z", len(names))
        road, Y, lby, uby, h, lbh, ubh = problem.formulation(z * self.scale)
        g, lbg, ubg = problem.constraints(z * self.scale, 1.0 if roll else None, road_limits, road)
        #: the roll limit's rows, the first of the constraints
        self.rolls = problem.peak_roll.numel_out(0) if roll else 0
        self._lbg, self._ubg = np.concatenate([lbg, lbh]), np.concatenate([ubg, ubh])
        self.lbx = np.concatenate([[b[n][0] for n in names] / self.scale, lby])
        self.ubx = np.concatenate([[b[n][1] for n in names] / self.scale, uby])
        options = {
            "ipopt.print_level": 5 if console.verbose() else 0,
            "ipopt.sb": "yes",
            "print_time": False,
            **IPOPT,
            "ipopt.hessian_approximation": problem.hessian(1.0 if roll else None),
            "ipopt.max_iter": max_iterations,
            **(WARM_START if warm else {}),
        }
        #: the per-iteration callback, its progress bar set at each solve (kept alive with the solver)
        self.callback = IterationProgress("design_progress", self.lbx.size, None)
        nlp = {"x": ca.vertcat(z, Y), "f": problem._goal_of(objective, road), "g": ca.vertcat(g, h)}
        self.solver = ca.nlpsol("design", "ipopt", nlp, {**options, "iteration_callback": self.callback})

    def bounds(self, roll_limit: float | None) -> dict[str, np.ndarray]:
        """``lbg``, ``ubg`` under the roll limit ``roll_limit`` [rad]."""
        lbg, ubg = self._lbg.copy(), self._ubg.copy()
        if self.rolls:
            lbg[: self.rolls], ubg[: self.rolls] = -roll_limit, roll_limit
        return {"lbg": lbg, "ubg": ubg}


def _road(road: tuple, params: Parameters) -> tuple[excitation.Excitation, float]:
    road_class, speed, duration, seed = _road_tuple(road)
    return excitation.random_road(road_class, speed, duration, seed, 2 * params.vehicle.tyre_half_track), duration


def _road_tuple(road) -> tuple:
    """``road`` checked: (ISO 8608 class, speed [m/s], duration [s], seed)."""
    if not (isinstance(road, (tuple, list)) and len(road) == 4):
        raise DesignError(f"road must be (class, speed [m/s], duration [s], seed), got {road!r}")
    road_class, speed, duration, seed = road
    inputs.choice(road_class, "road class", tuple(excitation.ROAD_CLASSES), DesignError)
    inputs.number(speed, "road speed", DesignError, low=0.0, high=100.0, low_open=True, unit="m/s")
    inputs.number(duration, "road duration", DesignError, low=0.0, high=3600.0, low_open=True, unit="s")
    inputs.integer(seed, "road seed", DesignError, low=0)
    return tuple(road)


def work(road: tuple, variables: int, iterations: int, solves: int = 1) -> dict:
    """The work of ``solves`` design optimisations of ``variables`` design variables on ``road`` (class,
    speed, duration, seed), each of at most ``iterations`` Ipopt iterations, estimated before any of it:
    each iteration costs about ``2 + variables`` road runs (the objective, its line search and the
    gradient's forward sensitivities, one per variable), each :data:`SECONDS_PER_SAMPLE` a road sample.
    Returns the road's ``samples``, ``seconds_per_run`` and the largest ``seconds`` in all, and the
    ``bytes`` the pressure limit's states and their sensitivities hold."""
    _, speed, duration, _ = _road_tuple(road)
    samples = excitation.road_length(speed, duration) / excitation.ROAD_SPACING
    run = samples * SECONDS_PER_SAMPLE
    states = len(vehicle.STATES) + COMPRESSIBLE_STATES + 8  # with the ride filters, compressible at most
    return {
        "samples": int(samples),
        "seconds_per_run": run,
        "seconds": solves * iterations * (2 + variables) * run,
        "bytes": 8 * (duration / PRESSURE_GRID) * states * (1 + variables),
    }


#: the suspension states of the thesis' compressible strut pair (six pressures, two pistons' travel and velocity)
COMPRESSIBLE_STATES = 10


def _afford(road: tuple, variables: int, iterations: int, solves: int = 1) -> None:
    """Refuse up front (:class:`DesignError`) a design whose :func:`work` exceeds :data:`WORK_LIMIT` or the
    memory of :data:`hpmodel.simulation.MAX_BYTES`, saying how long and how large."""
    w = work(road, variables, iterations, solves)
    if w["seconds"] > WORK_LIMIT:
        raise DesignError(
            f"this design would take up to about {w['seconds'] / 3600:.2g} h ({solves} solve(s) x "
            f"{iterations} Ipopt iterations x {2 + variables} road runs of {w['samples']:,} road "
            f"samples, about {w['seconds_per_run']:.3g} s each; limit {WORK_LIMIT / 3600:g} h): shorten "
            "the road's duration, lower its speed or take fewer variables or limits"
        )
    if w["bytes"] > simulation.MAX_BYTES:
        raise DesignError(
            f"this design would hold {w['bytes'] / 1024**3:.3g} GiB of states and sensitivities "
            f"(limit {simulation.MAX_BYTES / 1024**3:g} GiB): shorten the road's duration"
        )


def _valve(valve) -> valves.Valve | None:
    """The valve of ``valve``: "none" or None, "damping" (:class:`~hpmodel.valves.DampingValve`),
    "interconnection" (the flow-sensed normally-open valve of section 3.4, as chapter 4 runs it), or a
    valve object."""
    if isinstance(valve, str):
        if valve not in chapter4.VALVES:
            raise DesignError(f"unknown valve {valve!r}; valid: {', '.join(chapter4.VALVES)}")
        return chapter4.VALVES[valve]
    return valve


def optimise(
    config: str,
    bounds: dict,
    params: Parameters | None = None,
    roll_limit: float | None = None,
    road: tuple = ride.ROAD,
    start: dict | None = None,
    max_iterations: int = 50,
    valve: str | valves.Valve | None = None,
    limits: dict | None = None,
    objective: str = "weighted_rms",
    method: str = "time",
    gas: str = "polytropic",
    hessian: str = "auto",
) -> DesignResult:
    """Minimise the Wk-weighted RMS sprung vertical acceleration of ``config`` on the ISO 8608 ``road``
    (class, speed, duration, seed) over the design variables ``bounds`` (name -> (lower, upper), names of
    :data:`VARIABLES`), subject to ``|theta_s| <= roll_limit`` [rad] under the 3 m/s^2 step (None: no
    constraint) and the road ``limits`` (names of :data:`ROAD_LIMITS` -> limit), with the damping
    ``valve`` ("damping", "interconnection" or a valve; default none), from ``start`` (default the
    nominal design, clipped into the bounds), by Ipopt. ``objective`` picks another road metric of
    :data:`OBJECTIVES` to minimise instead of the weighted RMS (reported besides it). ``method`` (a name of
    :data:`METHODS`): the road metrics of the road run ("time"), their spectral values on the road's class and
    speed ("spectral": its duration and seed unused; no ``min_pressure`` limit, a spectral answer has RMS values
    only), or the spectral optimum as the start of the time-domain optimisation ("spectral+time"). Either way the
    optimum is re-simulated on the road and ``resimulated`` says by how much its weighted RMS differs from the
    optimiser's. ``gas``: the gas law of the struts (:data:`hpmodel.gas.LAWS`), in the design and its re-simulation.
    ``hessian``: Ipopt's Hessian (:data:`HESSIANS`, :meth:`Problem.hessian`).

    An infeasible limit comes back with ``success = False`` and Ipopt's status (for example
    ``Infeasible_Problem_Detected``), never as an optimum."""
    road_limits = _road_limits(limits)
    _roll_limit(roll_limit)
    inputs.choice(objective, "objective", tuple(OBJECTIVES), DesignError)
    inputs.integer(max_iterations, "max_iterations", DesignError, low=1, high=10000)
    stages = _stages(method, road_limits)
    if "time" in stages:
        _afford(road, len(inputs.mapping(bounds, "bounds", DesignError)), max_iterations)
    problems, b = _problems(config, bounds, params, road, valve, stages, gas, hessian)
    return _staged(problems, b, roll_limit, road_limits, _start(start), max_iterations, objective)[0]


def _stages(method: str, road_limits: dict) -> tuple[str, ...]:
    """The problems ``method`` solves in turn, the road limits checked against it."""
    inputs.choice(method, "method", tuple(METHODS), DesignError)
    if method == "spectral" and "min_pressure" in road_limits:
        raise DesignError(
            "the min_pressure limit has no spectral value (a spectral answer gives RMS values, not a run's lowest "
            "pressure): use method time or spectral+time (which holds it in its time-domain stage)"
        )
    return tuple(method.split("+"))


def _problems(
    config: str,
    bounds: dict,
    p: Parameters | None,
    road: tuple,
    valve,
    stages: tuple[str, ...],
    gas: str,
    hessian: str = "auto",
):
    """``(problems, bounds)``: one :class:`Problem` per stage (:func:`_stages`), built once; the ``hessian`` asked
    for that of the spectral stage where there is one (the time stage after it then limited-memory)."""
    problems = []
    for stage in stages:
        asked = hessian if stage == "spectral" or "spectral" not in stages else "auto"
        problem, b = _problem(config, bounds, p, road, valve, stage, gas, asked)
        problems.append(problem)
    return problems, b


def _staged(
    problems: list[Problem],
    b: dict,
    roll_limit,
    road_limits: dict,
    start,
    max_iterations: int,
    objective: str,
    warm: dict | None = None,
    multipliers: bool = False,
) -> tuple[DesignResult, dict]:
    """One design by its stages: each stage's optimum (where it succeeded) the next one's start; the last one
    re-simulated. A spectral stage holds no ``min_pressure`` limit (the time-domain stage after it does). ``warm``:
    an earlier design's solution of the first stage, which that stage starts from instead of ``start``
    (:func:`_solve`'s, with or without ``multipliers``). Returns the result and the first stage's solution (None
    where it failed)."""
    first, solved = None, None
    for i, problem in enumerate(problems):
        last = i == len(problems) - 1
        held = {k: v for k, v in road_limits.items() if problem.method == "time" or k != "min_pressure"}
        began = time.perf_counter()
        result, solution = _solve(
            problem,
            b,
            roll_limit,
            held,
            start,
            max_iterations,
            objective,
            last,
            *((warm, multipliers) if i == 0 else ()),
        )
        if i == 0 and result.success:
            solved = solution
        if not last:
            first = {
                "variables": result.variables,
                "objective_after": result.objective_values[1],
                "success": result.success,
                "status": result.status,
                "iterations": result.iterations,
                "hessian": result.hessian,
                "seconds": time.perf_counter() - began,
            }
            start = result.variables if result.success else start
    result.method = "+".join(p.method for p in problems)
    result.spectral_start = first
    return result, solved


def _start(start: dict | None) -> dict | None:
    if start is not None:
        for name, value in inputs.mapping(start, "start", DesignError).items():
            inputs.number(value, f"start of {name}", DesignError)
    return start


def _problem(
    config: str,
    bounds: dict,
    p: Parameters | None,
    road: tuple,
    valve,
    method: str = "time",
    gas: str = "polytropic",
    hessian: str = "auto",
):
    """``(problem, bounds)`` of a design request, its configuration (a name or a
    :class:`~hpmodel.circuit.Circuit`), parameters, bounds and valve checked; ``method`` "time" or "spectral"
    (the road's class and speed); ``hessian`` a name of :data:`HESSIANS`."""
    p = inputs.parameters(p, DesignError)
    config = inputs.model_arguments(config, p, "derived", None, DesignError)[0].name
    valve = _valve(valve)
    b = _bounds(bounds, config, valve)
    source, duration = _road(road, p)
    spectrum = tuple(road[:2]) if method == "spectral" else None
    return Problem(config, p, tuple(b), source, duration, valve=valve, spectrum=spectrum, gas=gas, hessian=hessian), b


def _roll_limit(value: float | None) -> None:
    if value is not None:
        inputs.number(value, "roll limit", DesignError, low=0.0, high=0.35, low_open=True, high_open=True, unit="rad")


def _solve(
    problem: Problem,
    b: dict,
    roll_limit,
    road_limits: dict,
    start,
    max_iterations: int,
    objective: str = "weighted_rms",
    judge: bool = True,
    warm: dict | None = None,
    multipliers: bool = False,
) -> tuple[DesignResult, dict]:
    """One Ipopt solve of ``problem`` (:func:`optimise`) by its NLP (:meth:`Problem.nlp`) from ``start``, or given
    ``warm`` (an earlier solve's solution of the same NLP) from that solution: its design, its spectral root and,
    with ``multipliers``, its multipliers (Ipopt's warm start); its result re-simulated (with ``judge``). Returns the
    result and Ipopt's solution (``x``, ``lam_x``, ``lam_g``)."""
    names = tuple(b)
    config, valve = problem.ride.config.name, problem.ride.valve
    multipliers = multipliers and warm is not None
    nlp = problem.nlp(b, roll_limit is not None, road_limits, objective, max_iterations, multipliers)
    if warm is None:
        x0 = problem.clipped(b, start)
        y0 = problem.root_start(x0)
    else:
        x0, y0 = warm["x"][: len(names)] * nlp.scale, warm["x"][len(names) :]
    duals = {"lam_x0": warm["lam_x"], "lam_g0": warm["lam_g"]} if multipliers else {}
    progress = console.progress(total=max_iterations, description="Ipopt iterations")
    nlp.callback.bar = progress
    try:
        with console.captured():
            sol = nlp.solver(
                x0=np.concatenate([x0 / nlp.scale, y0]),
                lbx=nlp.lbx,
                ubx=nlp.ubx,
                **nlp.bounds(roll_limit),
                **duals,
            )
    except RuntimeError as err:
        raise OptimisationError(
            f"{config}: a run at one of the designs Ipopt tried could not be integrated ({str(err).splitlines()[-1]})"
        ) from None
    finally:
        progress.close()
    solver, scale = nlp.solver, nlp.scale
    stats = solver.stats()
    solution = {k: np.array(sol[k].full()).ravel() for k in ("x", "lam_x", "lam_g")}
    x, root = solution["x"][: len(names)] * scale, solution["x"][len(names) :]
    optimum = dict(zip(names, x.tolist()))
    iterations = stats.get("iterations", {})
    # a warm start's root is the fixed point at its design (the earlier solve's)
    before = problem.measure(x0, objective, road_limits, y0 if warm is not None else None)
    after = problem.measure(x, objective, road_limits, root)
    result = DesignResult(
        config=config,
        variables=optimum,
        start=dict(zip(names, x0.tolist())),
        bounds=b,
        weighted_rms_before=before["weighted_rms"],
        weighted_rms_after=after["weighted_rms"],
        peak_roll_before_rad=float(np.max(np.abs(problem.peak_roll(x0).full()))),
        peak_roll_after_rad=float(np.max(np.abs(problem.peak_roll(x).full()))),
        roll_limit_rad=roll_limit,
        success=bool(stats["success"]),
        status=str(stats["return_status"]),
        iterations=int(stats.get("iter_count", 0)),
        primal_infeasibility=float(iterations["inf_pr"][-1]) if iterations.get("inf_pr") else 0.0,
        dual_infeasibility=float(iterations["inf_du"][-1]) if iterations.get("inf_du") else 0.0,
        valve=valves.name(valve),
        constraints={
            k: {
                "limit": v,
                "sense": ROAD_LIMITS[k][1],
                "before": before[k],
                "after": after[k],
                "met": bool(after[k] <= v * (1 + 1e-6) if ROAD_LIMITS[k][1] == "max" else after[k] >= v * (1 - 1e-6)),
            }
            for k, v in road_limits.items()
        },
        objective=objective,
        objective_values=(before["objective"], after["objective"]),
    )
    result.method, result.hessian, result.gas = problem.method, problem.hessian(roll_limit), problem.gas
    if judge:
        if tuple(optimum.items()) not in problem.judged:  # a front's limits that the same optimum meets: run once
            judged = resimulate(config, problem.params, optimum, valve, *problem.source, gas=problem.gas)
            problem.judged[tuple(optimum.items())] = judged
        result.resimulated = dict(problem.judged[tuple(optimum.items())])
        # the time method's objective integrates the whole run, the spectral one is the stationary response's
        stationary = "stationary_" if problem.method == "spectral" else ""
        judged = result.resimulated[f"{stationary}weighted_rms_vertical_m_per_s2"]
        result.resimulated["weighted_rms_vertical_difference"] = (
            judged / result.weighted_rms_after - 1 if judged is not None else None
        )
    return result, solution


def _designed(config: str, params: Parameters, variables: dict, valve, physical: bool = False, **kwargs):
    """The system of ``config`` at the design ``variables`` (:meth:`hpmodel.vehicle.VehicleSystem.with_design`)."""
    return vehicle.VehicleSystem(
        configs.get(config), params, "derived", valve, vehicle.Assumptions() if physical else vehicle.THESIS, **kwargs
    ).with_design(variables)


def resimulate(
    config: str,
    params: Parameters,
    variables: dict,
    valve: valves.Valve | None,
    road: excitation.Excitation,
    duration: float,
    gas: str = "polytropic",
) -> dict:
    """The design re-run by :func:`hpmodel.simulation.simulate` (the thesis' set, as optimised, with the ``gas``
    law): its weighted RMS, road limits and peak roll under the step, and the physical limits the physical model
    reaches on the road; with a road of at least ``ROAD_FADE + spectral.MEASURED`` s also the weighted RMS of
    its stationary part (:func:`hpmodel.spectral.stationary_metrics`, what the spectral method answers)."""
    on_road = simulation.simulate(
        _designed(config, params, variables, valve, ride_filters=True, gas=gas), road, duration
    )
    step = simulation.simulate(_designed(config, params, variables, valve, gas=gas), STEP, STEP_DURATION)
    physical = simulation.simulate(
        _designed(config, params, variables, valve, True, ride_filters=True, gas=gas), road, duration
    )
    out = {
        "success": on_road.success and step.success,
        "message": f"road: {on_road.message}; step: {step.message}",
        "weighted_rms_vertical_m_per_s2": None,
        "working_space_3sigma_over_clearance": None,
        "dynamic_tyre_load_ratio": None,
        "min_pressure_pa": None,
        "stationary_weighted_rms_vertical_m_per_s2": None,
        "peak_roll_rad": float(np.max(np.abs(step.dense_series["theta_s"]))) if step.success else None,
        "physical_limits_on_road": physical.validity["warnings"] if len(physical.time) else [],
    }
    if on_road.success:
        m = metrics.of_run(on_road.dense_time, on_road.dense_series, params)
        out.update(
            {
                k: m[k]
                for k in (
                    "weighted_rms_vertical_m_per_s2",
                    "working_space_3sigma_over_clearance",
                    "dynamic_tyre_load_ratio",
                )
            },
            min_pressure_pa=float(min(np.min(on_road[k]) for k in validity.oil_chambers(on_road.series))),
        )
        if duration >= excitation.ROAD_FADE + spectral.MEASURED:  # long enough to measure after the fade-in
            stationary = spectral.stationary_metrics(on_road, params)["weighted_rms_vertical_m_per_s2"]
            out["stationary_weighted_rms_vertical_m_per_s2"] = stationary
    return out


def pareto(
    config: str,
    bounds: dict,
    limits: Sequence[float] | np.ndarray,
    params: Parameters | None = None,
    road: tuple = ride.ROAD,
    max_iterations: int = 50,
    valve: str | valves.Valve | None = None,
    road_limits: dict | None = None,
    relative: bool = False,
    method: str = "time",
    gas: str = "polytropic",
    hessian: str = "auto",
) -> tuple[dict, list[DesignResult]]:
    """The ride-roll front of ``config`` (with the damping ``valve`` or none) by the epsilon-constraint
    method: :func:`optimise` under each roll limit of ``limits`` [rad] (ascending; with ``relative``,
    factors of the nominal design's own peak roll) and the ``road_limits``, one problem built for all.
    The problem is not convex: IC-I's peak roll is nearly flat in the orifice area about the nominal
    design (0.04595-0.04598 rad from 55 to 70 mm^2, where the step's overshoot takes over from its
    steady roll), and from there Ipopt stops at a point of local infeasibility for a tighter limit that
    smaller areas meet. So each limit is tried from the previous optimum (its first stage's solution: its spectral
    root, and its multipliers where its roll limit was inactive, Ipopt's warm start, :data:`WARM_START`; one NLP for
    every limit, :meth:`Problem.nlp`, a cold and a warm-start solver of it), then from the nominal design and the
    lower corner of the bounds in turn (the corner first under the nominal design's own peak roll) until one
    succeeds; a limit none of them meets comes back with ``success = False`` (the last attempt's status).
    ``method``, ``gas`` and ``hessian`` as :func:`optimise` takes them. Returns the nominal design's point
    (``variables``, ``weighted_rms_vertical_m_per_s2`` by the last stage's method, ``peak_roll_rad``; clipped into the
    bounds) and one result per limit."""
    road_limits = _road_limits(road_limits)
    limits = inputs.numbers(limits, "roll limits", DesignError)
    inputs.flag(relative, "relative", DesignError)
    inputs.integer(max_iterations, "max_iterations", DesignError, low=1, high=10000)
    stages = _stages(method, road_limits)
    if "time" in stages:
        _afford(road, len(inputs.mapping(bounds, "bounds", DesignError)), max_iterations, len(limits))
    problems, b = _problems(config, bounds, params, road, valve, stages, gas, hessian)
    point = _nominal(problems[-1], b)
    values = sorted(float(v) * (point["peak_roll_rad"] if relative else 1.0) for v in limits)
    for value in values:
        _roll_limit(value)
    corner = {n: lo for n, (lo, _) in b.items()}
    results, previous, warm, inactive = [], None, None, False
    for limit in values:
        # under the nominal design's own peak roll the lower corner (for an orifice area the most damped) first
        starts = [None, corner] if limit >= point["peak_roll_rad"] else [corner, None]
        for start in ([previous] if previous else []) + starts:
            result, solution = _staged(
                problems,
                b,
                limit,
                road_limits,
                start,
                max_iterations,
                "weighted_rms",
                *((warm, inactive) if start is previous else (None, False)),
            )
            if result.success:
                # the next limit from this optimum (its root), with its multipliers where its roll limit is
                # inactive: then it is the next one's optimum too, which the warm start confirms at once; where the
                # limit binds, without (the multiplier holds Ipopt to the old active set: 23 iterations against 11
                # on IC-I's front)
                previous, warm = result.variables, solution
                inactive = result.peak_roll_after_rad < limit * (1 - 1e-6)
                break
        results.append(result)
    return point, results


def _nominal(problem: Problem, b: dict) -> dict:
    """The nominal design's point (clipped into the bounds ``b``): variables, weighted RMS, peak roll."""
    x = problem.clipped(b).tolist()
    return {
        "variables": dict(zip(b, x)),
        "weighted_rms_vertical_m_per_s2": float(problem.objective(x)),
        "peak_roll_rad": float(np.max(np.abs(problem.peak_roll(x).full()))),
    }


#: the study of :func:`fronts`: its road (class, speed, duration, seed), roll limits as factors of each
#: design's own peak roll, and the damping variables without and with the damping valve
FRONT_ROAD = ("C", 25.0, 1.0, 1)
FRONT_FACTORS = (1.0, 1.1, 1.25)
FRONT_VARIABLES = {
    "none": {"strut.orifice_area": (2e-5, 3e-4)},
    "damping": {"strut.orifice_area": (2e-5, 3e-4), "valve.area_ratio": (1.0, 3.5)},
    "interconnection": {"strut.orifice_area": (2e-5, 3e-4), "valve.minimum_diameter": (0.001, 0.012)},
}
#: the valves of the default study (the normally-open valve on request: interconnected layouts only)
FRONT_VALVES = ("none", "damping")


def fronts(
    names: Sequence[str] = tuple(configs.PRESETS),
    valve_names: Sequence[str] = FRONT_VALVES,
    factors: Sequence[float] = FRONT_FACTORS,
    road: tuple = FRONT_ROAD,
    params: Parameters | None = None,
    scheduler: str | None = None,
    method: str = "time",
) -> list[dict]:
    """The thesis' question, which interconnection and valves give the best ride for a given roll control,
    as ride-roll fronts: for every configuration of ``names`` and valve of ``valve_names`` (the
    normally-open "interconnection" valve for the interconnected layouts only), the
    thesis' own design (its orifice area, the valve of section 3.3) and the optimum of
    :data:`FRONT_VARIABLES` under each roll limit of ``factors`` times that design's peak roll
    (:func:`pareto`; no ``factors``: the thesis' designs alone). One row per point: ``config``, ``valve``,
    ``kind`` ("thesis design" or "optimum"), ``roll_limit_rad``, ``peak_roll_rad``,
    ``weighted_rms_vertical_m_per_s2``, the variables, ``success`` and ``status``. A front that cannot be
    built keeps its row with the reason and never takes the others with it. ``method`` as :func:`optimise`
    takes it (each row's ``method``).

    With ``scheduler`` (as :func:`hpmodel.simulation.sweep` takes it) each front is one task on a Dask
    worker (:func:`hpmodel.cluster.map_tasks`): one design's integrators run on one thread, so the fronts
    spread over the workers."""
    _stages(method, {})
    for v in valve_names:
        if v not in FRONT_VARIABLES:
            raise DesignError(f"unknown valve {v!r} for a front; valid: {', '.join(FRONT_VARIABLES)}")
    tasks = [
        (n, v, tuple(factors), road, inputs.parameters(params, DesignError), method)
        for n in names
        for v in valve_names
        if v != "interconnection" or configs.get(n).interconnected
    ]
    if scheduler is None:
        parts = [_front(*task) for task in console.progress(tasks, description="ride-roll fronts")]
    else:
        from hpmodel import cluster

        parts = [
            [{"config": task[0], "valve": task[1], "kind": "thesis design", "success": False, "status": str(part)}]
            if isinstance(part, Exception)
            else part
            for task, part in zip(tasks, cluster.map_tasks(_front, tasks, scheduler, "ride-roll fronts"))
        ]
    return [row for part in parts for row in part]


def _front(config: str, valve: str, factors: tuple, road: tuple, p: Parameters, method: str) -> list[dict]:
    """The rows of :func:`fronts` for one configuration and valve."""
    base = {"config": config, "valve": valve, "method": method}
    try:
        if factors:
            point, results = pareto(
                config, FRONT_VARIABLES[valve], factors, p, road, valve=valve, relative=True, method=method
            )
        else:
            problems, b = _problems(config, FRONT_VARIABLES[valve], p, road, valve, _stages(method, {}), "polytropic")
            point, results = _nominal(problems[-1], b), []
    except (OptimisationError, DesignError) as err:
        return [{**base, "kind": "thesis design", "success": False, "status": str(err)}]
    rows = [
        {
            **base,
            "kind": "thesis design",
            "roll_limit_rad": None,
            "peak_roll_rad": point["peak_roll_rad"],
            "weighted_rms_vertical_m_per_s2": point["weighted_rms_vertical_m_per_s2"],
            **point["variables"],
            "success": True,
            "status": "nominal",
        }
    ]
    return rows + [
        {
            **base,
            "kind": "optimum",
            "roll_limit_rad": r.roll_limit_rad,
            "peak_roll_rad": r.peak_roll_after_rad,
            "weighted_rms_vertical_m_per_s2": r.weighted_rms_after,
            "judged_weighted_rms_vertical_m_per_s2": r.resimulated.get("weighted_rms_vertical_m_per_s2"),
            **r.variables,
            "success": r.success,
            "status": r.status,
        }
        for r in results
    ]


def front_figure(rows: list[dict], title: str) -> Figure:
    """The rows of :func:`fronts` in one matplotlib figure: weighted RMS against peak roll, one colour per
    configuration, each front solid without valve, dashed with the damping valve and dotted with the
    normally-open valve, the thesis' designs as markers (circles, triangles, squares). The optima of a spectral
    method are crosses at their re-simulated (road run's) weighted RMS, so that every point of the plane is a
    time-domain one (their thesis designs are the time method's)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.5, 5))
    names = list(dict.fromkeys(r["config"] for r in rows))
    colours = dict(zip(names, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for config, valve, method in dict.fromkeys((r["config"], r["valve"], r.get("method", "time")) for r in rows):
        mine = [
            r
            for r in rows
            if (r["config"], r["valve"], r.get("method", "time")) == (config, valve, method) and r["success"]
        ]
        style, marker = {"none": ("-", "o"), "damping": ("--", "^"), "interconnection": (":", "s")}[valve]
        what = {"none": "no valve", "damping": "damping valve", "interconnection": "normally-open valve"}[valve]
        if method != "time":
            judged = [
                (r["peak_roll_rad"], r["judged_weighted_rms_vertical_m_per_s2"])
                for r in mine
                if r["kind"] == "optimum" and r.get("judged_weighted_rms_vertical_m_per_s2") is not None
            ]
            if judged:
                label = f"{config}, {what}: {method} optimum, re-simulated"
                ax.plot(*zip(*judged), "x", color=colours[config], markersize=9, label=label)
            continue
        front = sorted(
            (r["peak_roll_rad"], r["weighted_rms_vertical_m_per_s2"]) for r in mine if r["kind"] == "optimum"
        )
        if front:
            ax.plot(*zip(*front), style, color=colours[config], label=f"{config}, {what}: optimum")
        for r in mine:
            if r["kind"] == "thesis design":
                ax.plot(
                    r["peak_roll_rad"],
                    r["weighted_rms_vertical_m_per_s2"],
                    marker,
                    color=colours[config],
                    label=f"{config}, {what}: thesis design",
                )
    ax.set(xlabel="peak sprung roll under the 3 m/s^2 step [rad]", ylabel="Wk-weighted RMS sprung acceleration [m/s^2]")
    fig.suptitle(title, fontsize=10)  # over the whole figure: the legend takes the right
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, borderaxespad=0)
    fig.tight_layout()
    return fig
