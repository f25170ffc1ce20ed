"""The ride metrics of one design on an ISO 8608 road: ``hpmodel ride`` (:mod:`hpmodel.spectral`).

``--spectral``: the statistically linearised vehicle's response spectra (seconds); else the mean of time-domain
runs over ``--seeds`` roads of ``--duration`` seconds (the judge), with each mean's standard error. ``--sweep``:
the spectral metrics of every design of a grid, ranked, the ``--best`` of them checked in the time domain.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from hpmodel import configs, design, excitation, inputs, spectral, valves, vehicle
from hpmodel.cli.options import (
    CIRCUIT_HELP,
    GAS_USES,
    VALVE_USES,
    UsageError,
    chosen_assumptions,
    chosen_valve,
    parameters,
    uses,
)
from hpmodel.cli.output import table, warn
from hpmodel.model import MODELS

__all__ = ["add_parsers", "cmd_ride", "USES"]

USES = {
    "ride": {
        **VALVE_USES,
        **{
            o: uses("!--spectral", why="the spectral answer drives no road (with --sweep: the best ones' check)")
            for o in ("--seeds", "--duration")
        },
        "--best": uses("--sweep", why="it is the number of a sweep's designs checked in the time domain"),
        "--jit": uses("--sweep", why="it compiles a sweep's screening"),
        "--sweep": uses(
            "!--spectral", "!--check", why="a sweep is spectral, its best designs checked in the time domain"
        ),
        **{
            o: uses(
                "!--check",
                why="the check runs every preset (the four-wheel ones too) without and with damping valves, "
                "classes B-D at 15 and 30 m/s, spectral and in the time domain",
            )
            for o in ("--config", "--valve", "--class", "--speed", "--spectral", "--model", "--compressible", "--gas")
        },
        **GAS_USES,
    }
}


def cmd_ride(args: argparse.Namespace) -> object:
    """``hpmodel ride``: the ride metrics of one design, spectral or as the mean of time-domain runs; with
    ``--check``, the spectral answer against the time domain over the presets, valves, classes and speeds."""
    if args.check:
        rows = spectral.check(parameters(args), seeds=args.seeds, duration=args.duration)
        if args.json:
            return rows
        keys = spectral.CHECK_KEYS
        return [
            {
                "config": r["config"],
                "valve": r["valve"],
                "class": r["road_class"],
                "speed_m_per_s": r["speed_m_per_s"],
                **(
                    {f"{k}_difference": r[f"difference.{k}"] for k in keys} | {"outside": r["outside_assumptions"]}
                    if "message" not in r
                    else {"message": r["message"]}
                ),
            }
            for r in rows
        ]
    if args.config is None:
        raise UsageError("give --config NAME|FILE (or --check)")
    config = configs.get(args.config)
    grid = _grid(args.sweep)
    design.applicable(tuple(grid), config.name, chosen_valve(args), UsageError)
    fixed = [n for n in grid if any(s.partition("=")[0].strip() == n for s in args.set or [])]
    if fixed:
        raise UsageError(f"--sweep varies {', '.join(fixed)}, which --set also sets: give it one way")
    system = vehicle.VehicleSystem(
        config,
        parameters(args),
        args.model,
        chosen_valve(args),
        chosen_assumptions(args),
        compressible=args.compressible,
        ride_filters=True,
        free=tuple(grid),
        gas=args.gas,
    )
    if grid:
        return _sweep(args, system, grid)
    head = {
        "config": config.name,
        "valve": valves.name(system.valve),
        "gas": system.gas,
        "model": args.model,
        "road_class": args.road_class,
        "speed_m_per_s": args.speed,
    }
    if args.spectral:
        r = spectral.ride(system, args.road_class, args.speed)
        result = {
            **head,
            "method": "spectral",
            "metrics": r.metrics,
            "strut_velocity_rms_m_per_s": list(r.strut_velocity_rms_m_per_s),
            "iterations": r.iterations,
            "warnings": list(r.warnings),
        }
        error = {}
    else:
        r = spectral.time_domain(system, args.road_class, args.speed, args.seeds, args.duration)
        result = {
            **head,
            "method": "time",
            "seeds": args.seeds,
            "duration_s": args.duration,
            "metrics": r["metrics"],
            "standard_error": r["standard_error"],
            "warnings": r["limits"],
        }
        error = r["standard_error"]
    warn("ride", result)
    if not args.json:
        rows = [
            {"metric": k, "value": v, **({"standard_error": error.get(k)} if error else {})}
            for k, v in result["metrics"].items()
        ]
        runs = f"{args.seeds} runs" if args.seeds > 1 else "1 run"
        how = "spectral (statistical linearisation)" if args.spectral else f"mean of {runs} of {args.duration:g} s"
        result["output"] = f"{config.name}: ISO 8608 class {args.road_class} at {args.speed:g} m/s, {how}\n" + table(
            rows
        )
    return result


def _grid(texts: list[str] | None) -> dict[str, np.ndarray]:
    """``NAME=LOWER:UPPER:N`` values of ``--sweep``: ``N`` evenly spaced values of a design variable (a name of
    :data:`hpmodel.design.VARIABLES`, within its range)."""
    grid = {}
    for text in texts or []:
        name, _, spec = text.partition("=")
        name, parts = name.strip(), spec.split(":")
        if len(parts) != 3:
            raise UsageError(f"--sweep {text!r}: use NAME=LOWER:UPPER:N")
        if name not in design.VARIABLES:
            raise UsageError(f"--sweep: cannot vary {name!r}; valid: {', '.join(design.VARIABLES)}")
        low, high = (inputs.parse_number(v.strip(), f"--sweep {text!r}", UsageError) for v in parts[:2])
        count = inputs.parse_integer(parts[2].strip(), f"--sweep {text!r}: N", UsageError)
        count = inputs.integer(count, f"--sweep {name}'s N", UsageError, low=1, high=spectral.MAX_SWEEP)
        lo, hi = design.VARIABLES[name]
        if not (lo <= low <= hi and lo <= high <= hi):
            raise UsageError(f"--sweep {name} = [{low:g}, {high:g}] is out of range: valid range is [{lo:g}, {hi:g}]")
        if (low < high) != (count > 1):
            raise UsageError(
                f"--sweep {text!r}: give LOWER < UPPER with N > 1 values (or LOWER = UPPER with N = 1)"
                if low <= high
                else f"--sweep {text!r}: LOWER {low:g} is above UPPER {high:g}"
            )
        if name in grid:
            raise UsageError(f"--sweep: {name!r} given twice")
        grid[name] = np.linspace(low, high, count)
    return grid


def _sweep(args: argparse.Namespace, system: vehicle.VehicleSystem, grid: dict) -> object:
    """``ride --sweep``: every design's spectral metrics, ranked, the best ones checked in the time domain."""
    count = int(np.prod([len(v) for v in grid.values()]))
    seconds = spectral.sweep_work(count, args.jit, len(system.mechanics.corners))
    if design.WORK_WARNING < seconds <= spectral.SWEEP_LIMIT:
        print(
            f"hpmodel ride: warning: screening {count:,} designs may take about {seconds / 60:.3g} min",
            file=sys.stderr,
        )
    result = spectral.sweep(
        system, grid, args.road_class, args.speed, args.best, args.seeds, args.duration, jit=args.jit
    )
    if result["jit"].startswith("not compiled"):
        print(f"hpmodel ride: warning: the screening ran uncompiled ({result['jit']})", file=sys.stderr)
    failed = [r for r in result["rows"] if "message" in r]
    outside = [r for r in result["rows"] if r.get("warnings")]
    out = {
        "config": system.config.name,
        "valve": valves.name(system.valve),
        "gas": system.gas,
        "model": args.model,
        "road_class": args.road_class,
        "speed_m_per_s": args.speed,
        "designs": result["designs"],
        "seconds": result["seconds"],
        "designs_per_second": result["designs"] / result["seconds"],
        "jit": result["jit"],
        "compile_seconds": result["compile_seconds"],
        "failed": len(failed),
        "outside_assumptions": len(outside),
        "rows": result["rows"],
        "best": result["best"],
    }
    for row in result["best"]:
        for line in row["limits"]:
            print(f"hpmodel ride: warning: a best design's road run: {line}", file=sys.stderr)
    if failed:
        print(
            f"hpmodel ride: warning: {len(failed)} of {result['designs']} designs have no spectral answer "
            f"(rows with a message), e.g. {failed[0]['message']}",
            file=sys.stderr,
        )
    if outside:
        print(
            f"hpmodel ride: warning: {len(outside)} of {result['designs']} designs are outside the spectral answer's "
            f"assumptions (rows with warnings), e.g. {outside[0]['warnings'][0]}",
            file=sys.stderr,
        )
    if args.json:
        return out
    key = "weighted_rms_vertical_m_per_s2"
    checked = {tuple(r[n] for n in grid): r for r in result["best"]}
    rows = []
    for r in result["rows"][:SHOWN]:
        judge = checked.get(tuple(r[n] for n in grid), {})
        rows.append(
            {
                **{n: r[n] for n in grid},
                f"spectral {key}": r.get(f"spectral.{key}", r.get("message", "")),
                "outside assumptions": "yes" if r.get("warnings") else "",
                f"time {key}": judge.get(f"time.{key}", judge.get("message", "")),
                "difference": f"{judge[f'difference.{key}']:+.1%}" if f"difference.{key}" in judge else "",
            }
        )
    shown = f"the first {len(rows)} of the ranking" if len(rows) < result["designs"] else "the ranking"
    out["output"] = (
        f"{system.config.name} ({valves.name(system.valve)}): {result['designs']} designs in "
        f"{result['seconds']:.3g} s (spectral, {result['jit']}), class {args.road_class} at {args.speed:g} m/s; "
        f"{shown}, the best {len(checked)} against the mean of {args.seeds} runs of {args.duration:g} s\n" + table(rows)
    )
    return out


#: the ranked designs ``ride --sweep`` shows on the terminal (all of them with --json)
SHOWN = 20


def add_parsers(sub: argparse._SubParsersAction, parents: dict) -> None:
    """The ``ride`` command."""
    r = sub.add_parser(
        "ride",
        parents=[parents["common"], parents["valve"], parents["assumptions"], parents["gas"]],
        help="ride metrics of one design on an ISO 8608 road: spectral, or the mean of time-domain runs",
    )
    r.add_argument("--config", "--circuit", metavar="NAME|FILE", help=CIRCUIT_HELP)
    r.add_argument("--class", dest="road_class", choices=tuple(excitation.ROAD_CLASSES), default="C")
    r.add_argument("--speed", type=float, default=25.0, help="vehicle speed [m/s] (default 25)")
    r.add_argument("--spectral", action="store_true", help="the frequency-domain answer (hpmodel.spectral)")
    r.add_argument("--seeds", type=int, default=4, help="time domain: the number of roads (seeds 1..N; default 4)")
    r.add_argument("--duration", type=float, default=20.0, help="time domain: each run's duration [s] (default 20)")
    r.add_argument("--model", choices=MODELS, default="derived")
    r.add_argument("--compressible", action="store_true", help="compressible oil (derived model)")
    r.add_argument(
        "--sweep",
        action="append",
        metavar="NAME=LOWER:UPPER:N",
        help="the spectral metrics of every design of a grid (repeatable; the Cartesian product), ranked by the "
        f"weighted vertical RMS: {', '.join(design.VARIABLES)}",
    )
    r.add_argument("--best", type=int, default=3, help="with --sweep: the designs checked in the time domain")
    r.add_argument(
        "--jit",
        action="store_true",
        help="with --sweep: compile the screening to C first (a C compiler; about 1 s once in the roll plane, 5 s on "
        "two axles; each design then about 6 times as fast)",
    )
    r.add_argument(
        "--check",
        action="store_true",
        help="the spectral answer against the time domain: every preset, without and with damping valves, "
        "classes B-D at 15 and 30 m/s (minutes)",
    )
    r.set_defaults(run=cmd_ride)
