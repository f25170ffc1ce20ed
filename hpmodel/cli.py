"""The ``hpmodel`` command.

``hpmodel static``      static properties (Table 3.3) or a load range (Table 3.4)
``hpmodel damping``     force-velocity characteristics and roll damping moments
``hpmodel limits``      strut velocities at which each configuration starts to cavitate
``hpmodel fit``         estimate parameters from measured force-velocity data (Ipopt)
``hpmodel identify``    the pipe length the thesis leaves unstated, from Table 3.5
``hpmodel simulate``    time response of the roll-plane vehicle (chapter 4)
``hpmodel transmissibility``  vertical or roll displacement transmissibility (section 4.5)
``hpmodel errata``      the printed equations against the derivation
``hpmodel regenerate``  regenerate ``generated/`` (``python -m derive``), or check it
``hpmodel reproduce``   every reproduced thesis table and figure, with a report

Every command takes ``--json``; parameters come from ``--params FILE.toml`` and
``--set group.field=value``.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from hpmodel import (configs, damping, errata, excitation, fitting, identification, params as hp, reproduce as rp,
                     simulation, statics, thesis, transmissibility, validity, valves, vehicle)
from hpmodel.model import MODELS


class UsageError(ValueError):
    """Bad command-line input."""


def _parameters(args) -> hp.Parameters:
    p = hp.Parameters.from_toml(args.params) if args.params else hp.Parameters()
    return p.replace(dict(hp.parse_override(s) for s in args.set or []))


def _models(choice: str) -> tuple[str, ...]:
    return MODELS if choice == "both" else (choice,)


def _loads(text: str, nominal: float) -> list[float]:
    """Loads [N] from ``"table"`` (Table 3.4), ``"a,b,c"`` or ``"start:stop:n"`` in kN."""
    if text == "table":
        return [f * nominal for f in thesis.LOAD_FACTORS]
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            if int(count) < 1:
                raise UsageError(f"--load-range {text!r}: N must be at least 1")
            values = np.linspace(float(start), float(stop), int(count))
        else:
            values = [float(v) for v in text.split(",")]
    except ValueError:
        raise UsageError(f"--load-range {text!r}: use kN values a,b,c or START:STOP:N") from None
    if any(v <= 0 for v in values):
        raise UsageError(f"--load-range {text!r}: loads must be positive (kN)")
    return [1e3 * v for v in values]


def _table(rows: list[dict]) -> str:
    if not rows:
        return "(no rows)"
    keys = list(rows[0])
    fmt = lambda v: f"{v:.6g}" if isinstance(v, float) else "-" if v is None else str(v)  # noqa: E731
    cells = [[fmt(r[k]) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    line = lambda vals: "  ".join(v.rjust(w) for v, w in zip(vals, widths))  # noqa: E731
    return "\n".join([line(keys)] + [line(c) for c in cells])


def cmd_static(args) -> object:
    p = _parameters(args)
    names = args.config or list(configs.PRESETS)
    chosen = [configs.get(n) for n in names]
    if args.load_range is None:
        if args.ride_height_valve:
            raise UsageError("--ride-height-valve goes with --load-range")
        return [statics.static_properties(c, p, m) for m in _models(args.model) for c in chosen]
    loads = _loads(args.load_range, statics.nominal_load(p))
    return [row for m in _models(args.model) for c in chosen
            for row in statics.load_range(c, p, m, loads, args.ride_height_valve)]


def _plot(path: str, x, series: dict, xlabel: str, ylabel: str, points=None) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for label, y in series.items():
        ax.plot(x, y, label=label)
    if points is not None:
        ax.plot(*points, "k.", label="data")
    ax.set(xlabel=xlabel, ylabel=ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _damping_params(args) -> hp.Parameters:
    p = _parameters(args)
    overrides = {}
    if args.pipe_diameter is not None:
        overrides["pipe.diameter"] = args.pipe_diameter
    if args.pipes is not None:
        overrides["pipe.count"] = args.pipes
    return p.replace(overrides)


def _valve(args) -> valves.Valve | None:
    """The valve chosen by ``--valve`` and its options."""
    if args.valve == "damping":
        return valves.DampingValve(area_ratio=args.area_ratio, law=args.valve_law)
    if args.valve == "interconnection":
        return valves.InterconnectionValve(
            minimum_diameter=args.minimum_diameter, closing_velocity=args.closing_velocity,
            closed_velocity=args.closed_velocity, opening_law=args.opening_law, law=args.valve_law,
            sensing=args.sensing)
    return None


def _warn(command: str, block: dict) -> None:
    """Print each warning of a validity block on stderr (never in the JSON on stdout)."""
    for line in block.get("warnings", []):
        print(f"hpmodel {command}: warning: {line}", file=sys.stderr)


def cmd_damping(args) -> object:
    p = _damping_params(args)
    config = configs.get(args.config)
    v = damping.parse_velocities(args.velocity)
    valve = _valve(args)
    cavitation = dict(cavitation=not args.no_cavitation, cavitation_law=args.cavitation_law)
    if args.mode == "roll":
        rows = damping.roll_moment(config, p, args.model, v, valve, **cavitation)
        series = {"moment [N m]": [r["moment_nm"] for r in rows]}
        xlabel = "roll velocity [rad/s]"
    else:
        rows = damping.characteristics(config, p, args.model, v, "vertical", valve, **cavitation)
        series = {c.upper(): [r[f"{c}_n"] for r in rows] for c in ("fds", "fdc", "fdl", "fdt")}
        xlabel = "strut velocity [m/s]"
    block = validity.characteristics(rows, p.fluid.vapour_pressure)
    _warn("damping", block)
    if args.plot:
        _plot(args.plot, v, series, xlabel, "damping [N or N m]")
    if args.json:
        return {"config": config.name, "model": args.model, "mode": args.mode, "valve": valves.name(valve),
                "cavitation": args.model == "derived" and not args.no_cavitation, "rows": rows, "validity": block}
    return rows


def cmd_limits(args) -> object:
    p = _parameters(args)
    names = args.config or list(configs.PRESETS)
    rows = []
    for name in names:
        config = configs.get(name)
        for label, valve in valves.variants(config):
            for mode in damping.MODES:
                onset = damping.cavitation_onset(config, p, mode, valve)
                rows.append({"config": config.name, "valve": label, "mode": mode,
                             "onset_compression_m_per_s": onset["compression"],
                             "onset_extension_m_per_s": onset["extension"]})
    return rows


def cmd_fit(args) -> object:
    p = _parameters(args)
    data = fitting.ForceData.from_csv(args.data)
    names = [n.strip() for n in args.estimate.split(",") if n.strip()]
    bounds = {}
    for text in args.bounds or []:
        key, _, rng = text.partition("=")
        try:
            lo, hi = (float(b) for b in rng.split(":"))
        except ValueError:
            raise UsageError(f"--bounds {text!r}: use NAME=LOWER:UPPER") from None
        bounds[key] = (lo, hi)
    config = configs.get(args.config)
    valve = _valve(args)
    result = fitting.fit(config, p, args.model, data, names, bounds, valve)
    _warn("fit", result.extra["validity"])
    if args.plot:
        fitted = p.replace({k: x for k, x in result.estimates.items() if k not in fitting.FITTABLE_VALVE})
        settings = {k.removeprefix("valve."): x for k, x in result.estimates.items() if k in fitting.FITTABLE_VALVE}
        if settings:
            valve = dataclasses.replace(valve, **settings)
        v = np.linspace(min(data.velocity), max(data.velocity), 60)
        rows = damping.characteristics(config, fitted, args.model, v, data.mode[0], valve)
        _plot(args.plot, v, {"fitted FDT": [r["fdt_n"] for r in rows]}, "velocity [m/s]", "force [N]",
              (data.velocity, data.force))
    return result.as_dict() if args.json else [
        {"parameter": n, "estimate": result.estimates[n], "standard_error": result.standard_errors[n],
         "residual_norm": result.residual_norm, "condition_number": result.condition_number}
        for n in result.names]


def cmd_identify(args) -> object:
    if args.table == "3.6":
        results = {c: identification.identify_interconnection_valve(c, _parameters(args))
                   for c in ("IC-I", "IC-IIa")}
        if args.json:
            return {c: r.as_dict() for c, r in results.items()}
        return [{"config": c["config"], "velocity_m_per_s": c["velocity_m_per_s"],
                 "thesis": " ".join(f"{t:+.2f}" for t in c["thesis"]),
                 "published": " ".join(f"{t:+.3f}" for t in c["published"])}
                for r in results.values() for c in r.extra["cells"]] + [
            {"config": name, "velocity_m_per_s": "", "thesis": ", ".join(
                f"{k} = {x:.4g} +- {r.standard_errors[k] or float('nan'):.2g}" for k, x in r.estimates.items()),
             "published": f"residual norm {r.residual_norm:.3f}, {r.message}"} for name, r in results.items()]
    result = identification.identify_pipe_length(_parameters(args))
    if args.json:
        return result.as_dict()
    return [{"config": c["config"], "diameter_m": c["diameter_m"], "velocity_m_per_s": c["velocity_m_per_s"],
             "thesis": " ".join(f"{t:+.2f}" for t in c["thesis"]),
             "published": " ".join(f"{t:+.3f}" for t in c["published"])} for c in result.extra["cells"]] + [
        {"config": f"L = {result.estimates['pipe.length']:.4f} m +- {result.standard_errors['pipe.length']:.4f}",
         "diameter_m": "", "velocity_m_per_s": "", "thesis": "", "published": result.message}]


def cmd_errata(args) -> object:
    return errata.report() if args.json else errata.rows()


def cmd_regenerate(args) -> object:
    root = Path(__file__).resolve().parent.parent
    if not (root / "derive" / "__main__.py").exists():
        raise UsageError("regenerate needs the repository checkout (derive/) and sympy: pip install '.[derive]'")
    cmd = [sys.executable, "-m", "derive"] + (["--check"] if args.check else [])
    done = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    result = {"command": " ".join(cmd), "returncode": done.returncode,
              "output": (done.stdout + done.stderr).strip()}
    if done.returncode:
        raise UsageError(result["output"] or f"{result['command']} failed")
    return result


def _assumptions(args) -> vehicle.Assumptions:
    return vehicle.Assumptions(not getattr(args, "one_strut_per_side", False), not getattr(args, "no_gravity_roll", False),
                               not args.no_stops, not args.no_lift_off)


def cmd_simulate(args) -> object:
    p = _parameters(args)
    system = vehicle.VehicleSystem(configs.get(args.config), p, args.model, _valve(args), _assumptions(args),
                                   compressible=args.compressible)
    source = excitation.get(args.excitation, args.amplitude, args.frequency, args.phase)
    if args.sweep:
        return _sweep(args, system, source)
    result = simulation.simulate(system, source, args.duration, args.output_step)
    if args.out and len(result.time):
        (result.to_parquet if args.out.endswith(".parquet") else result.to_csv)(args.out)
    if args.plot and len(result.time):
        names = ("theta_s", "theta_u") if "lateral" in source.label or args.excitation.endswith("out-of-phase") \
            else ("x_s", "x_u")
        _plot(args.plot, result.time, {k: result[k] for k in names}, "time [s]", "[m or rad]")
    summary = result.summary()
    _warn("simulate", summary.get("validity", {}))       # also what a failed run reached before it stopped
    if not result.success:
        raise simulation.SimulationError(result.message)
    if args.json:
        return summary
    return [{"response": k, **v} for k, v in summary["responses"].items()]


def _sweep(args, system, source) -> list[dict]:
    """``--sweep NAME=START:STOP:N`` (or ``NAME=V1,V2,...``): peaks of the states for each design
    (casadi map, threads)."""
    name, sep, grid = args.sweep.partition("=")
    if not sep:
        raise UsageError(f"--sweep {args.sweep!r}: use NAME=START:STOP:N")
    values = damping.parse_velocities(grid, name)
    result = simulation.sweep(system, source, args.duration, {name: values}, max(args.output_step, 1e-3))
    peaks = {k: result.peak(k) for k in ("theta_s", "thetad_s", "x_s", "xd_s", "theta_u")}
    rows = []
    for i, v in enumerate(values):
        block = result.validity(i)
        for line in block["warnings"]:
            print(f"hpmodel simulate: warning: design {name} = {v:.6g}: {line}", file=sys.stderr)
        low = min(block["min_pressure_pa"].values(), key=lambda m: m["pa"])["pa"]
        rows.append({name: float(v), **{f"peak_{k}": float(peaks[k][i]) for k in peaks},
                     "min_pressure_pa": low, "cavitation_s": block["cavitation_s"],
                     "tyre_lift_off_s": block["tyre_lift_off_s"], "limits_reached": len(block["warnings"])})
    return rows


def cmd_transmissibility(args) -> object:
    system = vehicle.VehicleSystem(configs.get(args.config), _parameters(args), args.model, _valve(args),
                                   _assumptions(args))
    frequencies = (damping.parse_velocities(args.frequencies, "frequency") if args.frequencies
                   else transmissibility.FREQUENCIES)
    rows = transmissibility.transmissibility(system, frequencies, args.mode, args.amplitude)
    block = transmissibility.validity(rows)
    _warn("transmissibility", block)
    if args.plot:
        _plot(args.plot, [r["frequency_hz"] for r in rows], {k: [r[k] for r in rows] for k in ("sprung", "unsprung")},
              "frequency [Hz]", f"{args.mode} transmissibility [-]")
    if args.json:
        return {"config": args.config, "model": args.model, "mode": args.mode, "valve": valves.name(system.valve),
                "rows": rows, "validity": block,
                "peak_frequency_hz": {b: transmissibility.peak_frequency(rows, b) for b in ("sprung", "unsprung")}}
    return rows


def cmd_reproduce(args) -> object:
    summary = rp.reproduce(Path(args.out), _parameters(args))
    if args.json:
        return summary
    return [{"item": c["item"], "source": c["source"], "thesis": c["thesis"], "published": c["published"],
             "derived": c["derived"], "reproduced": c["reproduced"]}
            for group in summary["checks"].values() for c in group] + [
        {"item": f"{summary['reproduced']} of {summary['total']} values reproduced; report: "
                 f"{Path(args.out) / 'report.md'}", "source": "", "thesis": "", "published": "",
         "derived": "", "reproduced": ""}]


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(prog="hpmodel", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--json", action="store_true", help="print JSON")
    common.add_argument("--params", help="TOML file overriding the thesis parameters")
    common.add_argument("--set", action="append", metavar="GROUP.FIELD=VALUE", help="override one parameter")

    s = sub.add_parser("static", parents=[common], help="static properties (Tables 3.3, 3.4)")
    s.add_argument("--config", action="append", help=f"one of {', '.join(configs.PRESETS)} (repeatable)")
    s.add_argument("--model", choices=(*MODELS, "both"), default="derived")
    s.add_argument("--load-range", nargs="?", const="table", metavar="KN",
                   help="loads in kN (a,b,c or START:STOP:N); alone: the loads of Table 3.4")
    s.add_argument("--ride-height-valve", action="store_true", help="with --load-range: gas volume held")
    s.set_defaults(run=cmd_static)

    valve = argparse.ArgumentParser(add_help=False)
    valve.add_argument("--valve", "--valves", choices=("none", "damping", "interconnection"), default="none",
                       help="damping: shim-stack valve in the main piston (eq 3.6); interconnection: "
                            "normally-open valve in the pipes (eqs 2.113-2.114, 3.8-3.11)")
    valve.add_argument("--area-ratio", type=float, default=2.5, help="damping valve area ratio G (Fig 3.8: 2-3)")
    valve.add_argument("--valve-law", choices=valves.LAWS, default="exact", help="exact or smooth valve law")
    valve.add_argument("--opening-law", choices=valves.OPENING_LAWS, default="cosine",
                       help="interconnection valve: cosine (eq 2.114) or linear (eq 2.113)")
    valve.add_argument("--minimum-diameter", type=float, help="interconnection valve d [m] (default identified)")
    valve.add_argument("--closing-velocity", type=float, help="strut velocity [m/s] where it starts to close")
    valve.add_argument("--closed-velocity", type=float, help="strut velocity [m/s] where it reaches d")
    valve.add_argument("--sensing", choices=valves.SENSING, default="pipe",
                       help="what drives the interconnection valve: pipe flow, or total drop (bistable)")

    d = sub.add_parser("damping", parents=[common, valve], help="force-velocity characteristics, roll damping moment")
    d.add_argument("--config", required=True, help=f"one of {', '.join(configs.PRESETS)}")
    d.add_argument("--mode", choices=damping.MODES, default="vertical")
    d.add_argument("--velocity", required=True, metavar="V1,V2,...|START:STOP:N",
                   help="strut velocities [m/s] (vertical) or roll velocities [rad/s] (roll)")
    d.add_argument("--pipe-diameter", type=float, help="interconnecting pipe diameter [m]")
    d.add_argument("--pipes", type=int, help="number J of parallel pipes (eq 2.112)")
    d.add_argument("--model", choices=MODELS, default="derived")
    d.add_argument("--plot", help="write a PNG plot to this file")
    d.add_argument("--no-cavitation", action="store_true",
                   help="the thesis' oil: chamber pressures without the vapour-pressure floor (derived model)")
    d.add_argument("--cavitation-law", choices=("exact", "smooth"), default="exact",
                   help="exact or smooth (fluid.cavitation_smoothing) cavitation law")
    d.set_defaults(run=cmd_damping)

    lim = sub.add_parser("limits", parents=[common],
                         help="strut velocities at which each configuration starts to cavitate")
    lim.add_argument("--config", action="append", help=f"one of {', '.join(configs.PRESETS)} (repeatable; default all)")
    lim.set_defaults(run=cmd_limits)

    limits = argparse.ArgumentParser(add_help=False)
    limits.add_argument("--no-stops", action="store_true", help="no bump and rebound stops (the thesis' struts)")
    limits.add_argument("--no-lift-off", action="store_true", help="linear tyres that may pull the road (the thesis')")

    f = sub.add_parser("fit", parents=[common, valve], help="estimate parameters from force-velocity data (Ipopt)")
    f.add_argument("--config", required=True)
    f.add_argument("--data", required=True, help="CSV with velocity, force [, mode, weight]")
    f.add_argument("--estimate", required=True, help="comma-separated names from "
                   f"{', '.join(fitting.FITTABLE)} and, with --valve interconnection, {', '.join(fitting.FITTABLE_VALVE)}")
    f.add_argument("--bounds", action="append", metavar="NAME=LOWER:UPPER")
    f.add_argument("--model", choices=MODELS, default="derived")
    f.add_argument("--plot", help="write data and fitted curve to this PNG")
    f.set_defaults(run=cmd_fit)

    i = sub.add_parser("identify", parents=[common], help="identify unstated values from Table 3.5 or 3.6")
    i.add_argument("--table", choices=("3.5", "3.6"), default="3.5",
                   help="3.5: pipe length; 3.6: normally-open valve d and closed velocity")
    i.set_defaults(run=cmd_identify)

    t = sub.add_parser("simulate", parents=[common, valve, limits], help="time response of the roll-plane vehicle (chapter 4)")
    t.add_argument("--config", required=True, help=f"one of {', '.join(configs.PRESETS)}")
    t.add_argument("--excitation", required=True, metavar="|".join(excitation.NAMES),
                   help="rounded lateral step (eqs 4.1-4.2), bump (eq 4.3), harmonic road input, or a CSV "
                        "with columns t and any of x_ol, x_or, a_y")
    t.add_argument("--model", choices=MODELS, default="derived")
    t.add_argument("--compressible", action="store_true",
                   help="chamber pressures and floating pistons as states (derived model; fluid.bulk_modulus)")
    t.add_argument("--duration", type=float, default=5.0, help="simulated time [s]")
    t.add_argument("--output-step", type=float, default=1e-3, help="output spacing [s]")
    t.add_argument("--amplitude", type=float, help="step magnitude [m/s^2], bump height or harmonic amplitude [m]")
    t.add_argument("--frequency", type=float, help="bump gamma or harmonic frequency [Hz]")
    t.add_argument("--phase", choices=excitation.PHASES, default="in", help="harmonic input in or out of phase")
    t.add_argument("--one-strut-per-side", action="store_true",
                   help="apply one strut's force per side instead of N_u struts'")
    t.add_argument("--no-gravity-roll", action="store_true", help="drop eq 2.5's m_s h_2 g theta_s term")
    t.add_argument("--sweep", metavar="NAME=START:STOP:N|NAME=V1,V2,...",
                   help=f"peak responses of N designs, NAME one of {', '.join(fitting.FITTABLE)} (no valves)")
    t.add_argument("--out", help="write the time series to this CSV (or .parquet, with pyarrow)")
    t.add_argument("--plot", help="write a PNG of the main responses")
    t.set_defaults(run=cmd_simulate)

    x = sub.add_parser("transmissibility", parents=[common, valve, limits],
                       help="vertical or roll displacement transmissibility (section 4.5)")
    x.add_argument("--config", required=True, help=f"one of {', '.join(configs.PRESETS)}")
    x.add_argument("--mode", choices=tuple(transmissibility.MODES), default="vertical",
                   help="vertical: in-phase road input; roll: out of phase")
    x.add_argument("--model", choices=MODELS, default="derived")
    x.add_argument("--amplitude", type=float, default=0.01, help="road amplitude X_e [m] (section 4.5: 0.01)")
    x.add_argument("--frequencies", metavar="F1,F2,...|START:STOP:N", help="frequencies [Hz] (default 0.5:15 by 0.25)")
    x.add_argument("--plot", help="write a PNG plot to this file")
    x.set_defaults(run=cmd_transmissibility)

    e = sub.add_parser("errata", parents=[common], help="printed equations against the derivation")
    e.set_defaults(run=cmd_errata)

    g = sub.add_parser("regenerate", parents=[common], help="regenerate generated/ (python -m derive)")
    g.add_argument("--check", action="store_true", help="fail if generated/ is stale")
    g.set_defaults(run=cmd_regenerate)

    r = sub.add_parser("reproduce", parents=[common], help="every reproduced table and figure")
    r.add_argument("--out", default="reproduction", help="output folder (default: reproduction)")
    r.set_defaults(run=cmd_reproduce)
    return top


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        result = args.run(args)
    except (ValueError, RuntimeError) as err:  # parameter, configuration, input and model errors
        print(f"hpmodel {args.command}: error: {err}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, indent=1))
    elif isinstance(result, list):
        print(_table(result))
    else:
        print(result.get("output", result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
