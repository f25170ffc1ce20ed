"""Time responses and transmissibility: ``hpmodel simulate``, ``hpmodel transmissibility``."""

from __future__ import annotations

import argparse
import sys

from hpmodel import (
    analysis,
    configs,
    damping,
    excitation,
    files,
    metrics,
    simulation,
    suspension,
    transmissibility,
    valves,
    vehicle,
)
from hpmodel.cli.options import (
    CIRCUIT_HELP,
    GAS_USES,
    PLOT_FORMATS,
    TABLE_FORMATS,
    VALVE_USES,
    Failed,
    UsageError,
    chosen_assumptions,
    chosen_valve,
    chosen_vehicle,
    parameters,
    uses,
)
from hpmodel.cli.output import description, partial_path, plot, save_table, warn
from hpmodel.model import MODELS

__all__ = ["add_parsers", "cmd_simulate", "cmd_transmissibility", "OUTPUTS", "PLOT_RESPONSES", "SWEEP_STEP", "USES"]

#: which options each command of this group and its modes use (:class:`hpmodel.cli.options.Uses`)
USES = {
    "simulate": {
        **VALVE_USES,
        **GAS_USES,
        **{o: uses("--sweep") for o in ("--summaries", "--series", "--scheduler")},
        "--chunk": uses("--scheduler"),
        "--jit": uses(
            "!--scheduler",
            why="a worker would need the compiler and the compiled library's folder: --jit goes with in-process sweeps",
        ),
        **{o: uses("!--sweep", why="they go with a single run") for o in ("--out", "--plot")},
        "--ride-metrics": uses("!--sweep", why="a sweep reports peaks, not ride metrics"),
    },
    "transmissibility": {
        **VALVE_USES,
        **GAS_USES,
        **{
            o: uses("!--linear", why="the linearised response has no amplitude, method or time march")
            for o in ("--amplitude", "--method", "--scheduler")
        },
    },
}

#: the outputs of this group's commands and the formats they may take
OUTPUTS = {
    "simulate": {
        "--out": TABLE_FORMATS,
        "--plot": PLOT_FORMATS,
        "--summaries": TABLE_FORMATS,
        "--series": TABLE_FORMATS,
    },
    "transmissibility": {"--plot": PLOT_FORMATS},
}

#: what the time-response plot shows, by the unit of its axis
PLOT_RESPONSES = {
    "bounce [m]": ("x_s", "x_u", "x_uf", "x_ur"),
    "roll [rad]": ("theta_s", "theta_u", "theta_uf", "theta_ur"),
    "pitch [rad]": ("phi_s",),
}


def _response_table(responses: dict) -> list[dict]:
    """One table row per response, its unit in a column (the JSON names each field with its unit)."""
    rows = []
    for name, fields in responses.items():
        unit = simulation.RESPONSES[name]
        rows.append(
            {
                "response": name,
                "unit": unit.replace("_per_", "/").replace("s2", "s^2"),
                "peak_signed": fields[f"peak_signed_{unit}"],
                "peak_magnitude": fields[f"peak_magnitude_{unit}"],
                "peak_time_s": fields["peak_time_s"],
                "rms": fields[f"rms_{unit}"],
                "settling_time_s": fields["settling_time_s"],
                "dominant_frequency_hz": fields["dominant_frequency_hz"],
            }
        )
    return rows


def cmd_simulate(args: argparse.Namespace) -> object:
    """``hpmodel simulate``: a time response of the roll-plane vehicle to ``--excitation`` (chapter 4): the
    peaks of its responses and its ride metrics, the series written to ``--out``; ``--sweep`` runs one per
    design instead."""
    p = parameters(args)
    config = configs.get(args.config)
    chosen = chosen_vehicle(args, config)
    source = excitation.get(
        args.excitation,
        args.amplitude,
        args.frequency,
        args.phase,
        args.speed,
        args.seed,
        args.duration,
        2 * p.vehicle.tyre_half_track,
    )
    # the ISO 2631-1 filters ride along on roads (and on request): they cost a few linear states
    ride = args.ride_metrics or args.excitation.startswith("iso8608:")
    system = vehicle.VehicleSystem(
        config,
        p,
        args.model,
        chosen_valve(args),
        chosen_assumptions(args),
        compressible=args.compressible,
        ride_filters=ride and not args.sweep,
        gas=args.gas,
        vehicle=chosen,
    )
    if args.sweep:
        return _sweep(args, system, source)
    result = simulation.simulate(
        system, source, args.duration, args.output_step, jit=args.jit, time_limit=args.time_limit
    )
    _compiled(args, result.info["jit"])
    summary = result.summary()
    if result.success:
        summary["metrics"] = metrics.of_run(result.dense_time, result.dense_series, p)
        if isinstance(source, excitation.BrakingStep) and not system.compressible:
            summary["metrics"]["pitch_gradient_rad_per_m_per_s2"] = analysis.pitch_gradient(system)
        elif isinstance(source, excitation.LateralStep) and not system.compressible and chosen != "pitch-plane":
            summary["metrics"]["roll_gradient_rad_per_m_per_s2"] = analysis.roll_gradient(system)
    warn("simulate", summary.get("validity", {}))  # also what a failed run reached before it stopped
    warn("simulate", {"warnings": result.info["shortfalls"]})
    if args.out and len(result.time):
        out = args.out if result.success else partial_path(args.out)
        save_table(args, out, lambda: files.write_table(out, {"t": result.time, **result.series}))
        if not args.file_errors:
            summary["out"] = out
    if args.plot and len(result.time):
        plot(
            args,
            f"{source.label}: {description(config, args.model, system.valve)}",
            result.time,
            {
                label: {k: result[k] for k in names if k in result.series}
                for label, names in PLOT_RESPONSES.items()
                if any(k in result.series for k in names)
            },
            "time [s]",
        )
    rows = summary if args.json else _response_table(summary["responses"])
    if not result.success:
        where = f"; the series up to there are in {summary['out']} (partial)" if "out" in summary else ""
        raise Failed(rows, result.message + where)
    return rows


#: the finest output step [s] of a sweep from the command line
SWEEP_STEP = 1e-3


def _sweep(args, system, source) -> object:
    """``--sweep NAME=START:STOP:N`` (or ``NAME=V1,V2,...``): peaks of the states for each design
    (casadi map, threads), with each design's success, message and physical limits."""
    name, sep, grid = args.sweep.partition("=")
    if not sep:
        raise UsageError(f"--sweep {args.sweep!r}: use NAME=START:STOP:N")
    values = damping.parse_velocities(grid, name)
    if args.output_step < SWEEP_STEP:
        raise UsageError(
            f"--output-step {args.output_step:g} with --sweep: at least {SWEEP_STEP:g} s (every design "
            "holds the whole grid)"
        )
    step, jit = args.output_step, "off"
    warn("simulate", {"warnings": source.shortfalls(args.duration)})
    if args.scheduler and not args.series:  # only the summary rows travel back from the workers
        rows = simulation.sweep_summaries(
            system,
            source,
            args.duration,
            {name: values},
            step,
            scheduler=args.scheduler,
            chunk=args.chunk,
            time_limit=args.time_limit,
        )
    else:
        result = simulation.sweep(
            system,
            source,
            args.duration,
            {name: values},
            step,
            scheduler=args.scheduler,
            chunk=args.chunk,
            jit=args.jit,
            time_limit=args.time_limit,
        )
        _compiled(args, result.jit)
        rows, jit = result.summaries(), result.jit
    for row in rows:
        for line in row.pop("warnings"):
            print(f"hpmodel simulate: warning: design {name} = {row[name]:.6g}: {line}", file=sys.stderr)
    if args.summaries:
        save_table(args, args.summaries, lambda: simulation.write_summaries(args.summaries, rows))
    if args.series:
        save_table(args, args.series, lambda: result.write_series(args.series))
    out = rows
    if args.json:
        out = {
            "config": system.config.name,
            "model": system.model,
            "valve": valves.name(system.valve),
            "gas": system.gas,
            "excitation": source.label,
            "swept": name,
            "pressures": "absolute",
            "jit": jit,
            "shortfalls": source.shortfalls(args.duration),
            "rows": rows,
        }
    failed = [f"{name} = {r[name]:.6g}: {r['message']}" for r in rows if not r["success"]]
    if failed:
        raise Failed(out, f"{len(failed)} of {len(rows)} designs failed (the others are complete): " + failed[0])
    return out


def _compiled(args, how: str) -> None:
    """Say on stderr when ``--jit`` asked for a compiled right-hand side and did not get one."""
    if args.jit and how != "compiled":
        print(f"hpmodel simulate: warning: --jit: the right-hand side ran uncompiled ({how})", file=sys.stderr)


def cmd_transmissibility(args: argparse.Namespace) -> object:
    """``hpmodel transmissibility``: the sprung and unsprung displacement transmissibility per frequency
    (section 4.5), from periodic orbits, or linearised at the static equilibrium with ``--linear``."""
    config = configs.get(args.config)
    system = vehicle.VehicleSystem(
        config, parameters(args), args.model, chosen_valve(args), chosen_assumptions(args), gas=args.gas
    )
    frequencies = (
        damping.parse_velocities(args.frequencies, "frequency") if args.frequencies else transmissibility.FREQUENCIES
    )
    if args.linear:
        rows = transmissibility.linear_transmissibility(system, frequencies, args.mode)
    else:
        rows = transmissibility.transmissibility(
            system, frequencies, args.mode, args.amplitude, method=args.method, scheduler=args.scheduler
        )
        block = transmissibility.validity(rows)
        warn("transmissibility", block)
    if args.plot:
        how = ", linearised" if args.linear else ""
        plot(
            args,
            f"{args.mode.capitalize()} transmissibility{how}: {description(config, args.model, system.valve)}",
            [r["frequency_hz"] for r in rows],
            {"transmissibility [-]": {k: [r[k] for r in rows] for k in ("sprung", "unsprung")}},
            "frequency [Hz]",
        )
    if args.linear:
        out = {
            "config": config.name,
            "model": args.model,
            "mode": args.mode,
            "valve": valves.name(system.valve),
            "gas": system.gas,
            "method": "linearised at the static equilibrium (small amplitude)",
            "rows": rows,
            "peak_frequency_hz": {b: transmissibility.peak_frequency(rows, b) for b in ("sprung", "unsprung")},
        }
        return out if args.json else rows
    out = rows
    if args.json:
        out = {
            "config": config.name,
            "model": args.model,
            "mode": args.mode,
            "valve": valves.name(system.valve),
            "gas": system.gas,
            "amplitude_m": args.amplitude,
            "method": args.method,
            "rows": rows,
            "validity": block,
            "peak_frequency_hz": {b: transmissibility.peak_frequency(rows, b) for b in ("sprung", "unsprung")},
        }
    if block["failed_frequencies_hz"]:
        raise Failed(out, block["warnings"][0] + "; the other frequencies are complete")
    return out


def add_parsers(sub: argparse._SubParsersAction, parents: dict) -> None:
    """The sub-commands of this group (their parents: ``common``, ``valve``, ``assumptions``)."""
    t = sub.add_parser(
        "simulate",
        parents=[parents["common"], parents["valve"], parents["assumptions"], parents["gas"], parents["vehicle"]],
        help="time response of the roll-plane vehicle (chapter 4)",
    )
    t.add_argument("--config", "--circuit", required=True, metavar="NAME|FILE", help=CIRCUIT_HELP)
    t.add_argument(
        "--excitation",
        required=True,
        metavar="|".join(excitation.NAMES),
        help="rounded lateral step (eqs 4.1-4.2), bump (eq 4.3), harmonic road input, an ISO 8608 road, a CSV "
        "with columns t and any of x_ol, x_or, a_y; two axles also a braking step and a twist ditch (on two axles "
        "the rear tyres meet a bump or road wheelbase / speed after the front)",
    )
    t.add_argument("--model", choices=MODELS, default="derived")
    t.add_argument(
        "--compressible",
        action="store_true",
        help="chamber pressures and floating pistons as states (derived model; fluid.bulk_modulus)",
    )
    t.add_argument("--duration", type=float, default=5.0, help="simulated time [s]")
    t.add_argument("--output-step", type=float, default=1e-3, help="output spacing [s]")
    t.add_argument(
        "--time-limit",
        type=float,
        default=simulation.TIME_LIMIT,
        metavar="SECONDS",
        help=f"wall-clock budget of the run, or of each design of a sweep (default "
        f"{simulation.TIME_LIMIT:g}; read between integrator calls of {simulation.CALL_SPAN:g} s "
        "simulated)",
    )
    t.add_argument("--amplitude", type=float, help="step magnitude [m/s^2], bump height or harmonic amplitude [m]")
    t.add_argument("--frequency", type=float, help="bump gamma or harmonic frequency [Hz]")
    t.add_argument("--phase", choices=excitation.PHASES, help="harmonic input in or out of phase (default in)")
    t.add_argument("--speed", type=float, help="iso8608:CLASS: vehicle speed [m/s] (default 25)")
    t.add_argument("--seed", type=int, help="iso8608:CLASS: seed of the road's random phases (default 1)")
    t.add_argument(
        "--ride-metrics",
        action="store_true",
        help="append the ISO 2631-1 Wk and We filters for any excitation (on for iso8608 roads)",
    )
    t.add_argument(
        "--sweep",
        metavar="NAME=START:STOP:N|NAME=V1,V2,...",
        help=f"peak responses of N designs, NAME one of {', '.join(suspension.FREE)} (valve.area_ratio "
        "with --valves damping; no interconnection valve), or a value the circuit file sets, circuit.ELEMENT.SETTING",
    )
    t.add_argument(
        "--summaries",
        metavar="FILE.csv|FILE.json|FILE.parquet",
        help="with --sweep: one row per design (the JSON rows) to a table (.csv, .json, or .parquet with "
        "hpmodel[parquet])",
    )
    t.add_argument(
        "--series",
        metavar="FILE.csv|FILE.json|FILE.parquet",
        help="with --sweep: every design's states on the output grid, one long table (design, t, states)",
    )
    t.add_argument(
        "--scheduler",
        metavar="local[:WORKERS]|ADDRESS",
        help="with --sweep: run the designs on Dask workers (a local cluster of processes, or a running "
        "scheduler's address); needs hpmodel[dask]",
    )
    t.add_argument("--chunk", type=int, help="with --scheduler: designs per task (default 100)")
    t.add_argument(
        "--jit",
        action="store_true",
        help="compile the right-hand side to C first (about 1 s, then each compressible run ~16 %% faster; needs a C "
        "compiler, else it runs uncompiled and says so; not with --scheduler)",
    )
    t.add_argument("--out", help="write the time series to this table (.csv, .json, or .parquet with pyarrow)")
    t.add_argument("--plot", help="write a plot of the main responses (.png, .svg or .pdf)")
    t.set_defaults(run=cmd_simulate)

    x = sub.add_parser(
        "transmissibility",
        parents=[parents["common"], parents["valve"], parents["assumptions"], parents["gas"]],
        help="vertical or roll displacement transmissibility (section 4.5)",
    )
    x.add_argument("--config", "--circuit", required=True, metavar="NAME|FILE", help=CIRCUIT_HELP)
    x.add_argument(
        "--mode",
        choices=tuple(transmissibility.MODES),
        default="vertical",
        help="vertical: in-phase road input; roll: out of phase",
    )
    x.add_argument("--model", choices=MODELS, default="derived")
    x.add_argument("--amplitude", type=float, default=0.01, help="road amplitude X_e [m] (section 4.5: 0.01)")
    x.add_argument("--frequencies", metavar="F1,F2,...|START:STOP:N", help="frequencies [Hz] (default 0.5:15 by 0.25)")
    x.add_argument("--plot", help="write a plot to this file (.png, .svg or .pdf)")
    x.add_argument(
        "--method",
        choices=transmissibility.METHODS,
        default="periodic",
        help="periodic: the steady orbit by harmonic balance (a time march where none is found); "
        "march: 10 s integrated per frequency, the fundamental fitted over the last 4 s",
    )
    x.add_argument(
        "--scheduler",
        metavar="local[:WORKERS]|ADDRESS",
        help="the time march's frequencies on Dask workers, one per task (needs hpmodel[dask])",
    )
    x.add_argument(
        "--linear",
        action="store_true",
        help="the linearised response (one eigendecomposition, any number of frequencies) instead of "
        "the nonlinear steady state",
    )
    x.set_defaults(run=cmd_transmissibility)
