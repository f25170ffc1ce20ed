"""Parameter estimation by least squares with CasADi and Ipopt.

:func:`least_squares` is the core: residuals as a CasADi expression of the unknowns,
gradients and the Jacobian from CasADi's AD, Ipopt on scaled unknowns with bounds,
and an identifiability report (rank and condition of the sensitivity matrix,
correlations, standard errors from ``s^2 (J^T J)^-1``). :func:`fit` applies it to
measured force-velocity data of any configuration and model.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from hpmodel import console, damping, inputs, validity, valves
from hpmodel import model as hm
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters
from hpmodel.suspension import INTERCONNECTION_SETTINGS, STRUT_FREE

__all__ = [
    "DAMPING_VALVE_INPUTS",
    "fit",
    "FitError",
    "FitResult",
    "ForceData",
    "IterationProgress",
    "least_squares",
    "NUMERIC_ACCEPTABLE",
    "NUMERIC_STEP",
    "NumericResidual",
]

#: what sets the damping valve's opening (eq 3.6: its thresholds and the drop through it): with the damping
#: valve a fit holds the opening of each data velocity at the given values, so these cannot be estimated
#: (the orifice flow it opens to is the pistons' displacement, whatever the pipes and the oil's viscosity)
DAMPING_VALVE_INPUTS = ("strut.orifice_area", "fluid.density", "fluid.discharge_coefficient")


class FitError(ValueError):
    """An ill-posed or unidentifiable estimation request, or a solver failure."""


@dataclass
class FitResult:
    """Estimates with their uncertainty and the identifiability of the problem."""

    names: list[str]
    estimates: dict[str, float]
    standard_errors: dict[str, float]
    residuals: list[float]
    residual_norm: float
    rank: int
    condition_number: float
    correlations: list[list[float]]
    success: bool
    message: str
    #: estimates that ended on a bound (within 1e-6 of its width): the optimum may lie beyond
    at_bounds: list[str] = field(default_factory=list)
    #: unit word of the residuals in field names ("n" for forces in N; "" for ratios, which have none)
    residual_unit: str = ""
    extra: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """JSON-ready record of the fit: estimates, standard errors, residuals (with their unit), identifiability."""
        unit = f"_{self.residual_unit}" if self.residual_unit else ""
        return {
            "estimates": self.estimates,
            "standard_errors": self.standard_errors,
            f"residual_norm{unit}": self.residual_norm,
            f"residuals{unit}": self.residuals,
            "rank": self.rank,
            "condition_number": self.condition_number,
            "correlations": {a: dict(zip(self.names, row)) for a, row in zip(self.names, self.correlations)},
            "at_bounds": self.at_bounds,
            "success": self.success,
            "message": self.message,
            **self.extra,
        }


def _sensitivity(jac: np.ndarray, names: list[str], strict: bool = True) -> tuple[int, float, np.ndarray]:
    """Rank, condition number and correlation matrix of the (scaled) sensitivity matrix.

    ``strict``: raise :class:`FitError` for a zero column or a rank deficit (used at the
    start point, to refuse ill-posed requests); otherwise report them.
    """
    for j, name in enumerate(names):
        if strict and not np.any(jac[:, j]):
            raise FitError(
                f"parameter {name!r} has no effect on these residuals (zero sensitivity): "
                "it cannot be identified from these data"
            )
    s = np.linalg.svd(jac, compute_uv=False)
    rank = int(np.sum(s > s[0] * 1e-10))
    cond = float(s[0] / s[-1]) if s[-1] > 0 else float("inf")
    with np.errstate(invalid="ignore", divide="ignore"):
        norm = jac / np.linalg.norm(jac, axis=0)
    corr = np.nan_to_num(norm.T @ norm)
    if strict and rank < len(names):
        i, j = max(((i, j) for i in range(len(names)) for j in range(i + 1, len(names))), key=lambda ij: abs(corr[ij]))
        raise FitError(
            f"parameters {names[i]!r} and {names[j]!r} are not separately identifiable "
            f"(sensitivity rank {rank} < {len(names)}, correlation {corr[i, j]:+.6f})"
        )
    return rank, cond, corr


#: relative step of the central differences of a :class:`NumericResidual` (of each unknown's current value,
#: or absolute at zero): measures of simulations are smooth in the parameters only to the integrator's
#: tolerance (1e-7), which a 1 % step keeps below 1e-5
NUMERIC_STEP = 1e-2
#: when a numeric fit may stop short of ``tol``: measures of simulations and periodic orbits carry noise
#: of about 1e-4 (the orbits' resolution switches harmonics as the parameters move), which the 1 %
#: difference step turns into gradient noise of about 1e-2, so Ipopt's 1e-6 can stay out of reach while
#: the estimate no longer moves (it then crawls by halved steps); two consecutive iterations with the
#: error below the noise and the objective changing by less than 1e-6 of itself end the fit
NUMERIC_ACCEPTABLE = {"ipopt.acceptable_tol": 1e-2, "ipopt.acceptable_iter": 2, "ipopt.acceptable_obj_change_tol": 1e-6}


class NumericResidual(ca.Callback):
    """A residual vector computed by Python (from simulations, say) as a CasADi function of the unknowns.

    Its Jacobian is taken by central differences of relative step :data:`NUMERIC_STEP`, and the
    Jacobian's own derivatives are declared zero: the Hessian CasADi then gives Ipopt for ``0.5 |r|^2``
    is the Gauss-Newton ``J^T J``, the least-squares Hessian without the residuals' curvature (which a
    simulation cannot offer).
    ``fn`` maps a NumPy vector to the residuals.
    """

    #: residuals kept per point: Ipopt asks for the residual and its Jacobian at one point several times
    #: per iteration (objective, gradient, Gauss-Newton Hessian), and each costs simulations
    CACHE = 32

    def __init__(self, name: str, fn, n_in: int, n_out: int):
        ca.Callback.__init__(self)
        self._fn, self._n_in, self._n_out = fn, n_in, n_out
        self._cache: dict[bytes, np.ndarray] = {}
        self.construct(name, {})

    def get_n_in(self) -> int:
        """CasADi callback protocol: one input, the unknowns."""
        return 1

    def get_n_out(self) -> int:
        """CasADi callback protocol: one output, the residuals."""
        return 1

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        """CasADi callback protocol: the unknowns, a dense vector."""
        return ca.Sparsity.dense(self._n_in)

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        """CasADi callback protocol: the residuals, a dense vector."""
        return ca.Sparsity.dense(self._n_out)

    def eval(self, arg: list[ca.DM]) -> list[ca.DM]:
        """CasADi callback protocol: the residuals at the unknowns ``arg[0]`` (:meth:`residual`)."""
        return [ca.DM(self.residual(np.array(arg[0].full()).ravel()))]

    def residual(self, x: np.ndarray) -> np.ndarray:
        """The residuals of ``fn`` at ``x``, kept for the last :data:`CACHE` points."""
        key = np.asarray(x, dtype=float).tobytes()
        if key not in self._cache:
            if len(self._cache) >= self.CACHE:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = np.asarray(self._fn(x), dtype=float).ravel()
        return self._cache[key]

    def has_jacobian(self) -> bool:
        """CasADi callback protocol: the Jacobian is given (by central differences)."""
        return True

    def get_jacobian(
        self, name: str, inames: list[str], onames: list[str], opts: dict[str, object]
    ) -> _DifferenceJacobian:
        """CasADi callback protocol: the central-difference Jacobian (kept on ``self``: CasADi holds no reference)."""
        self._jacobian = _DifferenceJacobian(name, self)  # the callback must outlive this call
        return self._jacobian


class _DifferenceJacobian(ca.Callback):
    """Central-difference Jacobian of a :class:`NumericResidual`; its own derivatives are zero."""

    def __init__(self, name: str, residual: NumericResidual):
        ca.Callback.__init__(self)
        self._r = residual
        self.construct(name, {})

    def get_n_in(self):
        return 2

    def get_n_out(self):
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self._r._n_in if i == 0 else self._r._n_out)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(self._r._n_out, self._r._n_in)

    def eval(self, arg):
        x = np.array(arg[0].full()).ravel()
        columns = []
        for j in range(len(x)):
            step = np.zeros_like(x)
            step[j] = NUMERIC_STEP * (abs(x[j]) or 1.0)
            columns.append((self._r.residual(x + step) - self._r.residual(x - step)) / (2 * step[j]))
        return [ca.DM(np.column_stack(columns))]

    def has_jacobian(self):
        return True

    def get_jacobian(self, name, inames, onames, opts):
        n, m = self._r._n_in, self._r._n_out
        x, r, j = ca.MX.sym("x", n), ca.MX.sym("r", m), ca.MX.sym("j", m, n)
        return ca.Function(name, [x, r, j], [ca.MX(m * n, n), ca.MX(m * n, m)], inames, onames, opts)


def least_squares(
    residual_fn: Callable[[ca.SX | ca.MX], ca.SX | ca.MX],
    names: list[str],
    x0: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    residual_unit: str = "",
    numeric: bool = False,
) -> FitResult:
    """Minimise ``0.5 |r(theta)|^2`` over ``theta`` within bounds, by Ipopt.

    Parameters
    ----------
    residual_fn : callable
        Maps a CasADi ``SX`` vector ``theta`` (in the units of ``x0``) to the residual vector; with
        ``numeric``, an ``MX`` vector (through a :class:`NumericResidual`: Gauss-Newton Hessian).
    names, x0, lower, upper
        Names, start values and bounds of the unknowns (finite, ``lower < upper``).
    """
    x0, lower, upper = (np.asarray(a, dtype=float) for a in (x0, lower, upper))
    for name, a, lo, hi in zip(names, x0, lower, upper):
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise FitError(f"bounds of {name!r} must be finite with lower < upper, got [{lo}, {hi}]")
        if not lo <= a <= hi:
            raise FitError(f"start value of {name!r} = {a} lies outside its bounds [{lo}, {hi}]")
    scale = np.where(x0 != 0, np.abs(x0), np.maximum(np.abs(lower), np.abs(upper)))
    z = (ca.MX if numeric else ca.SX).sym("z", len(names))
    r = residual_fn(z * scale)
    jac_fn = ca.Function("residual_jacobian", [z], [r, ca.jacobian(r, z)])
    _, jac0 = (np.array(m.full()) for m in jac_fn(np.ones(len(names))))
    _sensitivity(jac0, names)
    progress = console.progress(total=3000, description="Ipopt iterations")
    callback = IterationProgress("fit_progress", len(names), progress)  # alive until the solve ends
    solver = ca.nlpsol(
        "fit",
        "ipopt",
        {"x": z, "f": 0.5 * ca.sumsqr(r)},
        {
            "ipopt.print_level": 5 if console.verbose() else 0,
            "ipopt.sb": "yes",
            "print_time": False,
            "ipopt.tol": 1e-6 if numeric else 1e-12,
            "ipopt.max_iter": 100 if numeric else 3000,
            **(NUMERIC_ACCEPTABLE if numeric else {}),
            "iteration_callback": callback,
        },
    )
    with console.captured():
        sol = solver(x0=np.ones(len(names)), lbx=lower / scale, ubx=upper / scale)
    progress.close()
    stats = solver.stats()
    zs = np.array(sol["x"].full()).ravel()
    res, jac = (np.array(m.full()) for m in jac_fn(zs))
    res = res.ravel()
    if not np.all(np.isfinite(res)):
        raise FitError(f"Ipopt ended at a point where the residuals are not finite ({stats['return_status']})")
    rank, cond, corr = _sensitivity(jac, names, strict=False)
    width = upper - lower
    at_bounds = [
        n for n, v, lo, hi, w in zip(names, zs * scale, lower, upper, width) if v - lo <= 1e-6 * w or hi - v <= 1e-6 * w
    ]
    dof = max(len(res) - len(names), 1)
    se = [None] * len(names)  # None: not identifiable at the optimum
    if rank == len(names):
        se = (np.sqrt(np.diag((res @ res / dof) * np.linalg.inv(jac.T @ jac))) * scale).tolist()
    return FitResult(
        names=list(names),
        estimates={n: float(v) for n, v in zip(names, zs * scale)},
        standard_errors=dict(zip(names, se)),
        residuals=res.tolist(),
        residual_norm=float(np.linalg.norm(res)),
        rank=rank,
        condition_number=cond,
        correlations=corr.round(6).tolist(),
        success=bool(stats["success"]),
        message=str(stats["return_status"]),
        at_bounds=at_bounds,
        residual_unit=residual_unit,
    )


class IterationProgress(ca.Callback):
    """Ipopt's per-iteration callback: advances a progress bar (no solver text)."""

    def __init__(self, name: str, nx: int, bar):
        ca.Callback.__init__(self)
        #: the progress bar it advances (None: none; set anew for each solve of a solver kept for many)
        self._nx, self.bar = nx, bar
        self.construct(name, {})

    def get_n_in(self) -> int:
        """CasADi callback protocol: the inputs are Ipopt's outputs."""
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        """CasADi callback protocol: one output, ignored."""
        return 1

    def get_name_in(self, i: int) -> str:
        """CasADi callback protocol: the name of Ipopt's output ``i``."""
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        """CasADi callback protocol: the output's name."""
        return "ret"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        """CasADi callback protocol: the objective a scalar, ``x`` and ``lam_x`` dense vectors, the rest not taken."""
        n = ca.nlpsol_out(i)
        if n == "f":
            return ca.Sparsity.scalar()
        if n in ("x", "lam_x"):
            return ca.Sparsity.dense(self._nx)
        return ca.Sparsity(0, 0)

    def eval(self, arg: list[ca.DM]) -> list[int]:
        """Advance the progress bar by one iteration; 0 (Ipopt goes on)."""
        if self.bar is not None:
            self.bar.update(1)
        return [0]


@dataclass
class ForceData:
    """Measured force-velocity points of one strut."""

    velocity: np.ndarray
    force: np.ndarray
    mode: list[str]
    weight: np.ndarray

    def __post_init__(self):
        self.velocity = inputs.numbers(self.velocity, "data velocity", FitError, unit="m/s")
        self.force = inputs.numbers(self.force, "data force", FitError, unit="N")
        self.weight = inputs.numbers(self.weight, "data weight", FitError, low=0.0)
        if isinstance(self.mode, str) or not all(m in damping.MODES for m in self.mode):
            raise FitError(f"data mode must be a list of {' or '.join(damping.MODES)} per point, got {self.mode!r}")
        self.mode = list(self.mode)
        if not len(self.velocity) == len(self.force) == len(self.mode) == len(self.weight):
            raise FitError(
                f"data: {len(self.velocity)} velocities, {len(self.force)} forces, {len(self.mode)} "
                f"modes and {len(self.weight)} weights: give one of each per point"
            )

    @classmethod
    def from_csv(cls, path: str | Path) -> "ForceData":
        """Read columns ``velocity`` [m/s], ``force`` [N], optional ``mode`` (vertical or roll) and ``weight``
        (:func:`hpmodel.inputs.read_csv`: every cell filled, numbers read strictly; messages name the file
        and line)."""
        try:
            columns, lines = inputs.read_csv(
                path, ("velocity", "force"), ("mode", "weight"), numeric=("velocity", "force", "weight")
            )
        except inputs.InputError as err:
            raise FitError(str(err)) from None
        count = len(lines)
        mode = columns.get("mode", ["vertical"] * count)
        for line, m in zip(lines, mode):
            if m not in damping.MODES:
                raise FitError(f"{path}, line {line}: mode {m!r} is not one of {', '.join(damping.MODES)}")
        for name in ("velocity", "force", "weight"):
            for line, v in zip(lines, columns.get(name, ())):
                if not np.isfinite(v) or (name == "weight" and v < 0):
                    raise FitError(
                        f"{path}, line {line}: {name} = {v!r} is out of range: valid range is "
                        f"{'[0, inf)' if name == 'weight' else '(-inf, inf)'}"
                    )
        return cls(
            np.array(columns["velocity"]),
            np.array(columns["force"]),
            mode,
            np.array(columns.get("weight", [1.0] * count)),
        )


def fit(
    config: Circuit,
    params: Parameters,
    model: str,
    data: ForceData,
    names: list[str],
    bounds: dict[str, tuple[float, float]] | None = None,
    valve: valves.Valve | None = None,
) -> FitResult:
    """Estimate the parameters ``names`` (from :data:`~hpmodel.suspension.STRUT_FREE`, and with an interconnection
    ``valve`` from :data:`~hpmodel.suspension.INTERCONNECTION_SETTINGS`) from force-velocity data.

    The model force is the total damping force FDT of one strut (vertical rows: both struts
    at the row's velocity; roll rows: out of phase), evaluated with the other parameters
    from ``params``, with ``valve`` if given: a normally-open valve in the pipes (its settings estimable
    for ``sensing="pipe"``), or the damping valve in the main piston at its opening for each data
    velocity (eq 3.6), which is why what sets that opening (:data:`DAMPING_VALVE_INPUTS`) is refused with
    it. Bounds default to a factor 10 either side of the current value (valve settings: within the
    ranges of :data:`hpmodel.valves.SETTING_RANGES`).

    The fit uses the thesis' oil (no pressure floor: the explicit forces, differentiable by AD).
    ``extra["validity"]`` says at which data velocities the fitted model's chambers would fall to
    the vapour pressure (:mod:`hpmodel.cavitation`): there the fit describes a strut that cavitates.
    """
    config, params, model, valve = inputs.model_arguments(config, params, model, valve, FitError)
    inputs.instance(data, "data", ForceData, FitError, "fitting.ForceData.from_csv(path)")
    if isinstance(names, str) or not isinstance(names, (list, tuple)) or not all(isinstance(n, str) for n in names):
        raise FitError(f"names must be a list of parameter names, got {names!r}")
    for name, pair in inputs.mapping(bounds or {}, "bounds", FitError).items():
        inputs.numbers(pair, f"bounds of {name!r}", FitError)
        if len(pair) != 2:
            raise FitError(f"bounds of {name!r} must be (lower, upper), got {pair!r}")
    interconnection_valve = isinstance(valve, valves.InterconnectionValve)
    valid = list(STRUT_FREE) + (list(INTERCONNECTION_SETTINGS) if interconnection_valve else [])
    unknown = [n for n in names if n not in valid]
    if unknown or not names:
        hint = "" if interconnection_valve else " (valve.* settings need an interconnection valve)"
        raise FitError(f"cannot estimate {unknown or 'nothing'}; choose from {', '.join(valid)}{hint}")
    moved = [n for n in names if n in DAMPING_VALVE_INPUTS] if isinstance(valve, valves.DampingValve) else []
    if moved:
        free = [n for n in STRUT_FREE if n not in DAMPING_VALVE_INPUTS]
        raise FitError(
            f"{', '.join(moved)} cannot be estimated with the damping valve: it sets the valve's opening "
            f"(eq 3.6), which the fit holds at each data velocity; estimate {', '.join(free)}, or fit "
            "without the valve"
        )
    if interconnection_valve and valve.sensing != "pipe" and any(n in INTERCONNECTION_SETTINGS for n in names):
        raise FitError(
            "valve settings can be estimated for sensing='pipe' only: with sensing='total' the "
            "drop is the root of a bistable relation"
        )
    if len(set(names)) != len(names):
        raise FitError(f"parameters named twice in {names}")
    if len(data.velocity) <= len(names):
        raise FitError(f"{len(data.velocity)} data points cannot determine {len(names)} parameter(s)")
    hm.check_model(model)
    base = hm.values(config, params, model)
    settings = valve.settings(config) if interconnection_valve else {}
    x0 = np.array(
        [settings[n.removeprefix("valve.")] if n in INTERCONNECTION_SETTINGS else base[STRUT_FREE[n][0]] for n in names]
    )  # the value the model uses now
    default = {
        n: valves.SETTING_RANGES[n.removeprefix("valve.")] if n in INTERCONNECTION_SETTINGS else (v / 10, v * 10)
        for n, v in zip(names, x0)
    }
    bounds = {**default, **(bounds or {})}
    lower = np.array([bounds[n][0] for n in names])
    upper = np.array([bounds[n][1] for n in names])
    name = f"forces_{config.key}"
    f = hm.function(model, name)
    side = [0 if m == "vertical" else 1 for m in data.mode]
    sqrt_w = np.sqrt(data.weight)

    def residual(theta):
        symbol_values = dict(base)
        valve_settings = {}
        for n, t in zip(names, ca.vertsplit(theta)):
            if n in INTERCONNECTION_SETTINGS:
                valve_settings[n.removeprefix("valve.")] = t
            else:
                symbol_values.update({s: t for s in STRUT_FREE[n]})
        out = []
        for v, m, s, w, y in zip(data.velocity, data.mode, side, sqrt_w, data.force):
            velocities = damping.strut_velocities(m, v)
            row = dict(symbol_values)
            if valve is not None:
                row.update(
                    valve.effective(config, params, model, velocities, **valve_settings)
                    if interconnection_valve
                    else valve.effective(config, params, model, velocities)
                )
            p = hm.symbolic_vector(model, name, "p", row)
            res = f(x=[0, 0], v=velocities, p=p)
            fdt = sum(res[c][s] for c in damping.COMPONENTS)
            out.append(w * (fdt - y))
        return ca.vertcat(*out)

    result = least_squares(residual, names, x0, lower, upper, residual_unit="n")
    fitted = params.replace({n: x for n, x in result.estimates.items() if n in STRUT_FREE})
    fitted_valve = valve
    if valve is not None and any(n in INTERCONNECTION_SETTINGS for n in names):
        fitted_valve = dataclasses.replace(
            valve, **{n.removeprefix("valve."): x for n, x in result.estimates.items() if n in INTERCONNECTION_SETTINGS}
        )
    rows = [
        damping.characteristics(config, fitted, model, [v], m, fitted_valve, cavitation=False)[0]
        for v, m in zip(data.velocity, data.mode)
    ]
    result.extra["validity"] = validity.characteristics(rows, params.fluid.vapour_pressure)
    return result
