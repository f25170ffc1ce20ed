"""Ride-roll design by Ipopt: ``hpmodel optimise``."""

from __future__ import annotations

import argparse
import sys

from hpmodel import configs, damping, design, excitation, ride
from hpmodel.cli.options import (
    CIRCUIT_HELP,
    GAS_USES,
    PLOT_FORMATS,
    ROAD_OPTIONS,
    Failed,
    UsageError,
    Uses,
    parameters,
    parsed_bounds,
    uses,
)
from hpmodel.cli.output import plot, save_figure, table

__all__ = ["add_parsers", "cmd_optimise", "OUTPUTS", "USES"]

#: which options each command of this group and its modes use (:class:`hpmodel.cli.options.Uses`)
USES = {
    "optimise": {
        **{
            o: uses("!--fronts", why="--fronts runs its own study: design.FRONT_ROAD and FRONT_VARIABLES")
            for o in (
                "--config",
                "--vary",
                "--pareto",
                "--max-working-space",
                "--max-tyre-load",
                "--min-pressure",
                "--gas",
                "--hessian",
                *ROAD_OPTIONS,
            )
        },
        **GAS_USES,
        **{
            o: uses("!--fronts|--pareto", why="a front minimises the weighted RMS under each roll limit")
            for o in ("--objective", "--roll-limit")
        },
        **{o: uses("--fronts") for o in ("--configs", "--scheduler")},
        "--valves": Uses(
            (("!--fronts",), ("--valves=none|interconnection",)),
            "--fronts runs without and with the damping valve; --valves interconnection adds "
            "the normally-open valve's fronts",
        ),
        "--plot": uses("--pareto|--fronts", why="a single optimisation has no front to draw"),
    },
}

#: the outputs of this group's commands and the formats they may take
OUTPUTS = {"optimise": {"--plot": PLOT_FORMATS}}


def cmd_optimise(args: argparse.Namespace) -> object:
    """``hpmodel optimise``: the design of least Wk-weighted vertical acceleration on a road under a roll limit."""
    if args.fronts:
        return _fronts(args)
    if not args.config or not args.vary:
        raise UsageError("optimise needs --config and --vary (or --fronts for every configuration's front)")
    bounds = parsed_bounds("--vary", args.vary)
    road = (args.road_class, args.speed, args.duration, args.seed)
    limits = {
        k: v
        for k, v in (
            ("working_space", args.max_working_space),
            ("tyre_load", args.max_tyre_load),
            ("min_pressure", args.min_pressure),
        )
        if v is not None
    }
    if args.pareto is not None:
        return _pareto(args, bounds, road, limits)
    _work(args, road, len(bounds), 1)
    result = _designed(
        args,
        lambda: design.optimise(
            args.config,
            bounds,
            parameters(args),
            args.roll_limit,
            road,
            valve=args.valves,
            limits=limits,
            objective=args.objective,
            method=args.method,
            gas=args.gas,
            hessian=args.hessian,
        ),
    )
    out = result.as_dict()
    if not args.json:
        out = [{"quantity": k, "start": result.start[k], "optimum": v} for k, v in result.variables.items()] + [
            {
                "quantity": "Wk-weighted RMS [m/s^2]",
                "start": result.weighted_rms_before,
                "optimum": result.weighted_rms_after,
            },
            *(
                [
                    {
                        "quantity": f"objective: {design.OBJECTIVES[result.objective]}",
                        "start": result.objective_values[0],
                        "optimum": result.objective_values[1],
                    }
                ]
                if result.objective != "weighted_rms"
                else []
            ),
            {
                "quantity": "peak roll, 3 m/s^2 step [rad]",
                "start": result.peak_roll_before_rad,
                "optimum": result.peak_roll_after_rad,
            },
            {
                "quantity": "re-simulated Wk RMS / peak roll",
                "start": "",
                "optimum": " / ".join(
                    "failed (see --json: resimulated.message)" if v is None else f"{v:.6g}"
                    for v in (result.resimulated["weighted_rms_vertical_m_per_s2"], result.resimulated["peak_roll_rad"])
                ),
            },
            {
                "quantity": "re-simulated Wk RMS against the optimiser's"
                + (" (the run after its 1 s fade-in)" if result.method == "spectral" else ""),
                "start": "",
                "optimum": _relative(result.resimulated["weighted_rms_vertical_difference"]),
            },
            *(
                [
                    {
                        "quantity": "spectral stage: Ipopt",
                        "start": f"{result.spectral_start['iterations']} iterations",
                        "optimum": f"{result.spectral_start['status']} ({result.spectral_start['seconds']:.3g} s)",
                    }
                ]
                if result.spectral_start
                else []
            ),
            *(
                {
                    "quantity": f"{name} (limit {c['limit']:g}, {c['sense']})",
                    "start": c["before"],
                    "optimum": c["after"],
                }
                for name, c in result.constraints.items()
            ),
            {
                "quantity": f"Ipopt ({result.method}, {result.hessian} Hessian)",
                "start": f"{result.iterations} iterations",
                "optimum": result.status,
            },
        ]
    for line in result.resimulated["physical_limits_on_road"]:
        print(f"hpmodel optimise: warning: the optimum on the road with the physical limits: {line}", file=sys.stderr)
    for name, value in result.variables.items():
        low, high = result.bounds[name]
        if min(value - low, high - value) <= 1e-6 * (high - low):
            side = "lower" if value - low < high - value else "upper"
            print(
                f"hpmodel optimise: warning: {name} = {value:.6g} is at its {side} bound: a wider range may do better",
                file=sys.stderr,
            )
    if not args.json:
        road_text = f"ISO 8608 class {road[0]} at {road[1]:g} m/s for {road[2]:g} s (seed {road[3]})"
        out = {"output": f"{args.config}, {result.method} method, {road_text}\n" + table(out)}
    if not result.success:
        raise Failed(out, f"Ipopt did not find an optimum: {result.status}")
    return out


def _relative(value: float | None) -> str:
    return "not re-simulated" if value is None else f"{value:+.2%}"


def _work(args, road: tuple, variables: int, solves: int) -> None:
    """Warn before a design starts whose work (:func:`hpmodel.design.work`, 50 Ipopt iterations at most)
    may exceed :data:`hpmodel.design.WORK_WARNING` (one above :data:`hpmodel.design.WORK_LIMIT` is refused
    by the design itself); the spectral method integrates no road run."""
    if "time" not in args.method.split("+"):
        return
    w = _designed(args, lambda: design.work(road, variables, 50, solves))
    if design.WORK_WARNING < w["seconds"] <= design.WORK_LIMIT:
        print(
            f"hpmodel optimise: warning: this design may take up to {w['seconds'] / 60:.3g} min ({solves} solve(s) "
            f"x 50 Ipopt iterations x {2 + variables} road runs of {w['samples']:,} road samples, about "
            f"{w['seconds_per_run']:.2g} s each)",
            file=sys.stderr,
        )


def _designed(args, run):
    """``run()`` of :mod:`hpmodel.design`: a request it cannot pose is bad input (exit 2), a run it could not
    integrate a failed computation (exit 1)."""
    try:
        return run()
    except design.DesignError as err:
        raise UsageError(str(err)) from None
    except design.OptimisationError as err:
        raise Failed({"config": args.config, "success": False, "message": str(err)}, str(err)) from None


def _fronts(args) -> object:
    """``optimise --fronts``: every configuration's ride-roll front, without and with the damping valve."""
    names = tuple(args.configs.split(",")) if args.configs else tuple(configs.PRESETS)
    for name in names:
        configs.get(name)  # an unknown name is bad input
    valve_names = design.FRONT_VALVES + (("interconnection",) if args.valves == "interconnection" else ())
    rows = _designed(
        args,
        lambda: design.fronts(
            names, valve_names, params=parameters(args), scheduler=args.scheduler, method=args.method
        ),
    )
    if args.plot:
        fig = design.front_figure(
            rows,
            "Ride-roll fronts and thesis designs, derived model, class {} at {:g} m/s, {:g} s".format(
                *design.FRONT_ROAD[:3]
            ),
        )
        save_figure(args, fig)
    failed = [f"{r['config']} ({r['valve']}): {r['status']}" for r in rows if not r["success"]]
    out = {"road": list(design.FRONT_ROAD), "factors": list(design.FRONT_FACTORS), "rows": rows} if args.json else rows
    if failed:
        raise Failed(
            out, f"{len(failed)} of {len(rows)} points without an optimum (the others are complete): " + failed[0]
        )
    return out


def _pareto(args, bounds: dict, road: tuple, road_limits: dict) -> object:
    """``optimise --pareto L1,L2,...``: the ride-roll front (epsilon constraint over the roll limit)."""
    limits = damping.parse_velocities(args.pareto, "roll limits")
    _work(args, road, len(bounds), len(limits))
    point, results = _designed(
        args,
        lambda: design.pareto(
            args.config,
            bounds,
            limits,
            parameters(args),
            road,
            valve=args.valves,
            road_limits=road_limits,
            method=args.method,
            gas=args.gas,
            hessian=args.hessian,
        ),
    )
    rows = [
        {
            "roll_limit_rad": r.roll_limit_rad,
            "weighted_rms_vertical_m_per_s2": r.weighted_rms_after,
            "peak_roll_rad": r.peak_roll_after_rad,
            **r.variables,
            "success": r.success,
            "status": r.status,
        }
        for r in results
    ]
    if args.plot:
        plot(
            args,
            f"Ride-roll front, {args.config} (derived model, class {road[0]} at {road[1]:g} m/s)",
            [r["peak_roll_rad"] for r in rows],
            {
                "Wk-weighted RMS [m/s^2]": {
                    "optimum under each roll limit": [
                        r["weighted_rms_vertical_m_per_s2"] if r["success"] else None for r in rows
                    ]
                }
            },
            "peak sprung roll under the 3 m/s^2 step [rad]",
            points=([point["peak_roll_rad"]], [point["weighted_rms_vertical_m_per_s2"]]),
        )
    out = {"config": args.config, "road": list(road), "nominal": point, "front": rows} if args.json else rows
    failed = [f"{r['roll_limit_rad']:g} rad: {r['status']}" for r in rows if not r["success"]]
    if failed:
        raise Failed(
            out, f"{len(failed)} of {len(rows)} limits without an optimum (the others are complete): " + failed[0]
        )
    return out


def add_parsers(sub: argparse._SubParsersAction, parents: dict) -> None:
    """The sub-commands of this group (their parents: ``common``, ``valve``, ``assumptions``)."""
    o = sub.add_parser(
        "optimise",
        parents=[parents["common"], parents["gas"]],
        help="least Wk-weighted vertical acceleration on a road under a roll limit (Ipopt)",
    )
    o.add_argument("--config", "--circuit", metavar="NAME|FILE", help=CIRCUIT_HELP)
    o.add_argument(
        "--vary",
        action="append",
        metavar="NAME=LOWER:UPPER",
        help=f"a design variable and its bounds (repeatable): {', '.join(design.VARIABLES)}, or a value the circuit "
        "file sets, circuit.ELEMENT.SETTING (ELEMENT may hold *: circuit.acc_side_*.gas_volume)",
    )
    o.add_argument(
        "--valves",
        choices=("none", "damping", "interconnection"),
        default="none",
        help="the damping valve of eq 3.6 (its settings may then be varied: valve.area_ratio, "
        "valve.transition_velocity, valve.full_open_velocity) or the normally-open valve of section "
        "3.4 (valve.minimum_diameter, valve.closing_velocity, valve.closed_velocity); with --fronts: "
        "add the normally-open valve's fronts",
    )
    o.add_argument(
        "--objective",
        choices=tuple(design.OBJECTIVES),
        default="weighted_rms",
        help="what to minimise on the road: " + "; ".join(f"{k}: {v}" for k, v in design.OBJECTIVES.items()),
    )
    o.add_argument(
        "--method",
        choices=tuple(design.METHODS),
        default="time",
        help="how the road metrics are computed: " + "; ".join(f"{k}: {v}" for k, v in design.METHODS.items()),
    )
    o.add_argument(
        "--hessian",
        choices=tuple(design.HESSIANS),
        default="auto",
        help="Ipopt's Hessian: " + "; ".join(f"{k}: {v}" for k, v in design.HESSIANS.items()),
    )
    o.add_argument("--roll-limit", type=float, help="largest |sprung roll| [rad] under the 3 m/s^2 step")
    o.add_argument(
        "--max-working-space",
        type=float,
        metavar="RATIO",
        help="road limit: 3 RMS strokes over the stop clearance <= RATIO (1: stops about 0.3 %% of the time)",
    )
    o.add_argument(
        "--max-tyre-load",
        type=float,
        metavar="RATIO",
        help="road limit: RMS dynamic tyre load over the static load <= RATIO (1/3: lift-off about 0.3 %%)",
    )
    o.add_argument(
        "--min-pressure",
        type=float,
        metavar="PA",
        help="road limit: every oil chamber's absolute pressure >= PA at every 5 ms of the road run",
    )
    o.add_argument(
        "--fronts",
        action="store_true",
        help="every configuration's ride-roll front without and with the damping valve, with the "
        "thesis' designs (several minutes; --configs to choose)",
    )
    o.add_argument("--configs", metavar="C1,C2,...", help="with --fronts: the configurations (default: all)")
    o.add_argument(
        "--scheduler",
        metavar="local[:WORKERS]|ADDRESS",
        help="with --fronts: one front per task on Dask workers (needs hpmodel[dask])",
    )
    o.add_argument(
        "--pareto",
        metavar="L1,L2,...|START:STOP:N",
        help="the ride-roll front: one optimum per roll limit [rad] (epsilon constraint)",
    )
    o.add_argument(
        "--plot",
        help="with --pareto or --fronts: write the front(s) and the nominal design(s) to this "
        "plot (.png, .svg or .pdf)",
    )
    o.add_argument(
        "--class",
        dest="road_class",
        default=ride.ROAD[0],
        choices=tuple(excitation.ROAD_CLASSES),
        help="ISO 8608 road class",
    )
    o.add_argument("--speed", type=float, default=ride.ROAD[1], help="vehicle speed [m/s]")
    o.add_argument("--duration", type=float, default=ride.ROAD[2], help="driven time [s]")
    o.add_argument("--seed", type=int, default=ride.ROAD[3], help="seed of the road")
    o.set_defaults(run=cmd_optimise)
