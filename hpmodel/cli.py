"""The ``hpmodel`` command.

``hpmodel static``      static properties (Table 3.3) or a load range (Table 3.4)
``hpmodel damping``     force-velocity characteristics and roll damping moments
``hpmodel limits``      strut velocities at which each configuration starts to cavitate
``hpmodel fit``         estimate parameters from measured force-velocity data (Ipopt)
``hpmodel identify``    the pipe length the thesis leaves unstated, from Table 3.5
``hpmodel simulate``    time response of the roll-plane vehicle (chapter 4)
``hpmodel transmissibility``  vertical or roll displacement transmissibility (section 4.5)
``hpmodel export``      the vehicle as an FMI 3.0 Model Exchange FMU or as C sources, for other tools
``hpmodel errata``      the printed equations against the derivation
``hpmodel regenerate``  regenerate ``generated/`` (``python -m derive``), or check it
``hpmodel reproduce``   every reproduced thesis table and figure, with a report

Every command takes ``--json``; parameters come from ``--params FILE.toml`` and
``--set group.field=value``; ``--verbose`` shows the solvers' own text, ``--quiet`` hides progress.

Exit codes: 0 success; 1 a computation that failed (a fit Ipopt did not solve, a run that stopped or
spent its budget, a sweep or curve with failed designs), after printing the result that says why; 2
bad input (an unknown name, a value out of range, a missing, unwritable or malformed file, an option
the command or its mode does not use, or one that contradicts another (the table :data:`USES`), an
output whose extension names no format or whose path another file of the command has), with a
one-line message, before any work.
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from hpmodel import files
from hpmodel import (analysis, configs, console, damping, design, excitation, export, fitting, inputs, metrics,
                     params as hp, ride, simulation, statics, suspension, transmissibility, validity, valves, vehicle)
from hpmodel.thesis import errata, identification, reproduce as rp, values as thesis
from hpmodel.model import MODELS


EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class UsageError(ValueError):
    """Bad command-line input."""


class Failed(Exception):
    """A computation that failed: ``result`` says why and is printed; the exit code is 1."""

    def __init__(self, result, message: str):
        super().__init__(message)
        self.result = result


class _Given:
    """Records each option given on the command line (``namespace._given``, by destination), so that the
    table of :data:`USES` is checked against what the user gave, not against argparse's defaults."""

    def _record(self, parser, namespace, option_string) -> None:
        if getattr(namespace, "_given", None) is None:
            namespace._given = set()
        if self.dest in namespace._given and self.once:
            parser.error(f"{option_string} given twice; give it once")
        namespace._given.add(self.dest)


class _Once(_Given, argparse.Action):
    """Store a value, refusing an option given twice (a second value would silently win)."""

    once = True

    def __call__(self, parser, namespace, values, option_string=None):
        self._record(parser, namespace, option_string)
        setattr(namespace, self.dest, values)


class _Flag(_Given, argparse._StoreTrueAction):
    """A flag (``store_true``), recorded as given."""

    once = False

    def __call__(self, parser, namespace, values, option_string=None):
        self._record(parser, namespace, option_string)
        super().__call__(parser, namespace, values, option_string)


class _Append(_Given, argparse._AppendAction):
    """A repeatable option (``append``), recorded as given."""

    once = False

    def __call__(self, parser, namespace, values, option_string=None):
        self._record(parser, namespace, option_string)
        super().__call__(parser, namespace, values, option_string)


def _strict(parse):
    """The argparse type of an option read by ``parse`` (:func:`hpmodel.inputs.parse_number` or
    :func:`~hpmodel.inputs.parse_integer`: ``1_5`` is not 15), its refusal argparse's own."""
    def read(text: str):
        try:
            return parse(text, "value")
        except inputs.InputError as err:
            raise argparse.ArgumentTypeError(str(err).removeprefix("value: ")) from None
    return read


class _Parser(argparse.ArgumentParser):
    """An argument parser whose options record that they were given (single-valued ones refuse to be
    given twice) and whose numbers are read strictly."""

    ACTIONS = {None: _Once, "store_true": _Flag, "append": _Append}
    TYPES = {float: _strict(inputs.parse_number), int: _strict(inputs.parse_integer)}

    def add_argument(self, *args, **kwargs):
        kwargs["action"] = self.ACTIONS.get(kwargs.get("action"), kwargs.get("action"))
        if "type" in kwargs:
            kwargs["type"] = self.TYPES.get(kwargs["type"], kwargs["type"])
        return super().add_argument(*args, **kwargs)


def _save(args, path: str, write, binary: bool = False) -> None:
    """Write ``path`` atomically; a failure is kept (``args.file_errors``) and reported after the result
    is printed, so that what was computed is not lost."""
    try:
        files.atomic_write(path, write, binary)
    except OSError as err:
        args.file_errors.append(f"cannot write {path}: {err.strerror or err}")


def _tabled(args, path: str, write) -> None:
    """``write()`` of a table at ``path`` (:func:`hpmodel.files.write_table`): a format that needs a
    missing library is bad input; a failed write is kept and reported after the result, as :func:`_save`."""
    try:
        write()
    except (files.FileFormatError, simulation.SimulationError) as err:
        raise UsageError(str(err)) from None
    except OSError as err:
        args.file_errors.append(f"cannot write {path}: {err.strerror or err}")


def _parameters(args) -> hp.Parameters:
    p = hp.Parameters.from_toml(args.params) if args.params else hp.Parameters()
    return p.replace(dict(hp.parse_override(s) for s in args.set or []))


def _models(choice: str) -> tuple[str, ...]:
    return MODELS if choice == "both" else (choice,)


def _loads(text: str, nominal: float) -> list[float]:
    """Loads [N] from ``"table"`` (Table 3.4), ``"a,b,c"`` or ``"start:stop:n"`` in kN."""
    if text == "table":
        return [f * nominal for f in thesis.LOAD_FACTORS]
    what = f"--load-range {text!r}"
    parts = text.split(":")
    if len(parts) == 3:
        count = inputs.parse_integer(parts[2].strip(), f"{what}: N", UsageError)
        if not 1 <= count <= damping.MAX_POINTS:
            raise UsageError(f"{what}: N = {count} is out of range: valid range is [1, {damping.MAX_POINTS}]")
        values = np.linspace(*(inputs.parse_number(v.strip(), what, UsageError) for v in parts[:2]), count)
    elif len(parts) == 1:
        values = [inputs.parse_number(v.strip(), what, UsageError) for v in text.split(",")]
    else:
        raise UsageError(f"{what}: use kN values a,b,c or START:STOP:N")
    return [1e3 * inputs.number(float(v), f"{what}: load", UsageError, low=0.0, low_open=True, unit="kN")
            for v in values]


def _table(rows: list[dict]) -> str:
    if not rows:
        return "(no rows)"
    keys = list(dict.fromkeys(k for r in rows for k in r))       # every column, in order of appearance
    def fmt(v):
        if isinstance(v, list):          # a row's limits: told in full on stderr
            return f"{len(v)} limit(s)" if v else "-"
        return f"{v:.6g}" if isinstance(v, float) else "-" if v is None else str(v)
    cells = [[fmt(r[k]) if k in r else "" for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    line = lambda vals: "  ".join(v.rjust(w) for v, w in zip(vals, widths))  # noqa: E731
    return "\n".join([line(keys)] + [line(c) for c in cells])


def cmd_static(args) -> object:
    p = _parameters(args)
    names = args.config or list(configs.PRESETS)
    chosen = [configs.get(n) for n in names]
    if args.load_range is None:
        rows = [statics.static_properties(c, p, m) for m in _models(args.model) for c in chosen]
        _static_warnings(rows)
        return rows
    loads = _loads(args.load_range, statics.nominal_load(p))
    rows = [row for m in _models(args.model) for c in chosen
            for row in statics.load_range(c, p, m, loads, args.ride_height_valve)]
    _static_warnings(rows)
    return rows


def _static_warnings(rows: list[dict]) -> None:
    """One warning line per static row outside the strut's geometry (its ``limits``)."""
    for r in rows:
        load = f", {r['static_load_n'] / 1e3:.4g} kN" if "static_load_n" in r else ""
        for line in r["limits"]:
            print(f"hpmodel static: warning: {r['config']} ({r['model']}{load}): {line}", file=sys.stderr)


#: the formats of plots (``--plot``), by the extension that names them (matplotlib's names, without the dot)
PLOT_FORMATS = (".png", ".svg", ".pdf")


def _figure(args, fig) -> None:
    """Write ``fig`` to ``args.plot`` in the format its extension names (:data:`PLOT_FORMATS`), atomically."""
    _save(args, args.plot, lambda fh: fig.savefig(fh, format=Path(args.plot).suffix[1:].lower(), dpi=110),
          binary=True)


def _plot(args, title: str, x, panels: dict[str, dict], xlabel: str, points=None) -> None:
    """A plot at ``args.plot`` (:func:`_figure`): one panel per y axis label (one unit each), ``title``
    naming what is shown, legends beside the axes (never over the data)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 3.2 * len(panels)), squeeze=False, sharex=True)
    for ax, (ylabel, series) in zip(axes[:, 0], panels.items()):
        for label, y in series.items():
            ax.plot(x, [np.nan if v is None else v for v in y], label=label)
        if points is not None:
            ax.plot(*points, "k.", label="data")
        ax.set(ylabel=ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0)
    axes[-1, 0].set(xlabel=xlabel)
    fig.suptitle(title)
    fig.tight_layout()
    _figure(args, fig)
    plt.close(fig)


def _what(config, model: str, valve) -> str:
    """``"IC-I, derived model, no valve"``: what a plot shows."""
    kind = valves.name(valve)
    return f"{config.name}, {model} model, {'no' if kind == 'none' else kind} valve"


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
        series = {"roll damping moment": [r["moment_nm"] for r in rows]}
        xlabel = "roll velocity [rad/s]"
    else:
        rows = damping.characteristics(config, p, args.model, v, "vertical", valve, **cavitation)
        series = {c.upper(): [r[f"{c}_n"] for r in rows] for c in ("fds", "fdc", "fdl", "fdt")}
        xlabel = "strut velocity [m/s]"
    block = validity.characteristics(rows, p.fluid.vapour_pressure)
    _warn("damping", block)
    if args.plot:
        floor = ", vapour-pressure floor" if args.model == "derived" and not args.no_cavitation else ""
        _plot(args, f"Damping, {args.mode} mode: {_what(config, args.model, valve)}{floor}", v,
              {"moment [N m]" if args.mode == "roll" else "force [N]": series}, xlabel)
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


def _bounds(option: str, texts) -> dict[str, tuple[float, float]]:
    """``NAME=LOWER:UPPER`` values of a repeatable ``option``, by name (a name given twice is refused)."""
    bounds = {}
    for text in texts or []:
        key, _, rng = text.partition("=")
        if rng.count(":") != 1:
            raise UsageError(f"{option} {text!r}: use NAME=LOWER:UPPER")
        lo, hi = (inputs.parse_number(v.strip(), f"{option} {text!r}", UsageError) for v in rng.split(":"))
        if key in bounds:
            raise UsageError(f"{option}: {key!r} given twice")
        bounds[key] = (lo, hi)
    return bounds


def cmd_fit(args) -> object:
    p = _parameters(args)
    data = fitting.ForceData.from_csv(args.data)
    names = [n.strip() for n in args.estimate.split(",") if n.strip()]
    bounds = _bounds("--bounds", args.bounds)
    for key in bounds:
        if key not in names:
            raise UsageError(f"--bounds: {key!r} is not estimated; estimated: {', '.join(names)}")
    config = configs.get(args.config)
    valve = _valve(args)
    result = fitting.fit(config, p, args.model, data, names, bounds, valve)
    _warn("fit", result.extra["validity"])
    for n in result.at_bounds:
        print(f"hpmodel fit: warning: {n} = {result.estimates[n]:.6g} is at its bound: the optimum may lie beyond "
              "(widen --bounds)", file=sys.stderr)
    if args.plot:
        fitted = p.replace({k: x for k, x in result.estimates.items() if k not in suspension.INTERCONNECTION_SETTINGS})
        settings = {k.removeprefix("valve."): x for k, x in result.estimates.items() if k in suspension.INTERCONNECTION_SETTINGS}
        if settings:
            valve = dataclasses.replace(valve, **settings)
        v = np.linspace(min(data.velocity), max(data.velocity), 60)
        rows = damping.characteristics(config, fitted, args.model, v, data.mode[0], valve, cavitation=False)
        _plot(args, f"Fit: {_what(config, args.model, valve)}", v, {"force [N]": {"fitted FDT": [r["fdt_n"] for r in rows]}},
              "velocity [m/s]", (data.velocity, data.force))
    out = {"config": config.name, "model": args.model, "valve": valves.name(valve), **result.as_dict()}
    if not args.json:
        out = [{"parameter": n, "estimate": result.estimates[n], "standard_error": result.standard_errors[n],
                "at_bound": n in result.at_bounds, "residual_norm_n": result.residual_norm,
                "condition_number": result.condition_number, "success": result.success} for n in result.names]
    if not result.success:
        raise Failed(out, f"Ipopt did not solve the fit: {result.message}")
    return out


def cmd_identify(args) -> object:
    if args.table == "4":
        return _identify_chapter4(args)
    if args.table == "3.6":
        results = identification.identify_interconnection_valves(_parameters(args), scheduler=args.scheduler)
        failed = [f"{c}: {r.message}" for c, r in results.items() if not r.success]
        if args.json:
            out = {c: r.as_dict() for c, r in results.items()}
            if failed:
                raise Failed(out, "Ipopt did not solve " + "; ".join(failed))
            return out
        return [{"config": c["config"], "velocity_m_per_s": c["velocity_m_per_s"],
                 "thesis": " ".join(f"{t:+.2f}" for t in c["thesis"]),
                 "published": " ".join(f"{t:+.3f}" for t in c["published"])}
                for r in results.values() for c in r.extra["cells"]] + [
            {"config": name, "velocity_m_per_s": "", "thesis": ", ".join(
                f"{k} = {x:.4g} +- {r.standard_errors[k] or float('nan'):.2g}" for k, x in r.estimates.items()),
             "published": r.message if r.residual_norm is None else f"residual norm {r.residual_norm:.3f}, {r.message}"}
            for name, r in results.items()]
    result = identification.identify_pipe_length(_parameters(args))
    if args.json:
        if not result.success:
            raise Failed(result.as_dict(), f"Ipopt did not solve the identification: {result.message}")
        return result.as_dict()
    return [{"config": c["config"], "diameter_m": c["diameter_m"], "velocity_m_per_s": c["velocity_m_per_s"],
             "thesis": " ".join(f"{t:+.2f}" for t in c["thesis"]),
             "published": " ".join(f"{t:+.3f}" for t in c["published"])} for c in result.extra["cells"]] + [
        {"config": f"L = {result.estimates['pipe.length']:.4f} m +- {result.standard_errors['pipe.length']:.4f}",
         "diameter_m": "", "velocity_m_per_s": "", "thesis": "", "published": result.message}]


def _identify_chapter4(args) -> object:
    """``identify --table 4``: the readings chapter 4 leaves unstated, fitted to its values."""
    names = tuple(n.strip() for n in args.estimate.split(",")) if args.estimate else identification.CHAPTER_4_DEFAULT
    assumptions = dataclasses.replace(vehicle.THESIS, roll_axis=args.roll_axis)
    targets = ({k: v[3] for k, v in identification.CHAPTER_4_TIME_DOMAIN.items()}
               if args.time_domain else None)
    try:
        result = identification.identify_chapter4(names, _parameters(args), targets, assumptions=assumptions)
    except fitting.FitError as err:
        raise UsageError(str(err)) from None
    out = result.as_dict()
    if args.json:
        if not result.success:
            raise Failed(out, f"Ipopt did not solve the identification: {result.message}")
        return out
    rows = [{"value": v["value"], "thesis": v["target"], "before": v["before"], "after": v["after"],
             "within_10_percent": "yes" if v["within_after"] else "no"} for v in result.extra["values"]]
    rows += [{"value": f"{k} = {x:.4g} {result.extra['units'][k]}", "thesis": "",
              "before": f"SE {result.standard_errors[k]:.2g}" if result.standard_errors[k] is not None else "SE -",
              "after": "identified" if result.extra["identified"][k] else "not identified by these values",
              "within_10_percent": result.message} for k, x in result.estimates.items()]
    if not result.success:
        raise Failed(rows, f"Ipopt did not solve the identification: {result.message}")
    return rows


def cmd_road(args) -> object:
    """``hpmodel road``: two ISO 8608 tracks at a speed, as the CSV ``--excitation csv:FILE`` reads, and
    the realised PSD and coherence of the same road against the class (flagged where it is too short)."""
    track = 2 * _parameters(args).vehicle.tyre_half_track
    road = excitation.random_road(args.road_class, args.speed, args.duration, args.seed, track)
    x, left, right = excitation.road_profile(args.road_class, excitation.road_length(args.speed, args.duration),
                                             args.seed, track)
    check = {"speed_m_per_s": args.speed, "duration_s": args.duration, "seed": args.seed, "track_m": track,
             "samples": len(road.time), **excitation.road_check(args.road_class, x, left, right, track)}
    _warn("road", check)
    if args.out:
        _tabled(args, args.out, lambda: files.write_table(args.out, {"t": road.time, "x_ol": road.x_ol,
                                                                           "x_or": road.x_or}))
        check["out"] = args.out
    if args.plot:
        _plot(args, road.label, road.time, {"road profile [m]": {"left track": road.x_ol, "right track": road.x_or}},
              "time [s]")
    if args.json:
        return check
    rows = [{"track": k, "g_d_n0_m3": v["g_d_n0_m3"], "class_g_d_n0_m3": check["g_d_n0_class_m3"],
             "waviness": v["waviness"], "class_waviness": 2.0} for k, v in check["tracks"].items()]
    return rows + [{"track": f"coherence at {c['n_cycles_per_m']} cycles/m", "g_d_n0_m3": c["realised"],
                    "class_g_d_n0_m3": c["model"], "waviness": "", "class_waviness": ""} for c in check["coherence"]]


def cmd_weighting(args) -> object:
    """``hpmodel weighting``: the gain of an ISO 2631-1 weighting at the given frequencies."""
    f = damping.parse_velocities(args.frequencies, "frequencies")
    return [{"weighting": args.weighting, "frequency_hz": float(fi), "gain": float(g)}
            for fi, g in zip(f, metrics.gain(args.weighting, f))]


def cmd_optimise(args) -> object:
    """``hpmodel optimise``: the design of least Wk-weighted vertical acceleration on a road under a roll limit."""
    if args.fronts:
        return _fronts(args)
    if not args.config or not args.vary:
        raise UsageError("optimise needs --config and --vary (or --fronts for every configuration's front)")
    bounds = _bounds("--vary", args.vary)
    road = (args.road_class, args.speed, args.duration, args.seed)
    limits = {k: v for k, v in (("working_space", args.max_working_space), ("tyre_load", args.max_tyre_load),
                                ("min_pressure", args.min_pressure)) if v is not None}
    if args.pareto:
        return _pareto(args, bounds, road, limits)
    _work(args, road, len(bounds), 1)
    result = _designed(args, lambda: design.optimise(args.config, bounds, _parameters(args), args.roll_limit, road,
                                                     valve=args.valves, limits=limits, objective=args.objective))
    out = result.as_dict()
    if not args.json:
        out = [{"quantity": k, "start": result.start[k], "optimum": v} for k, v in result.variables.items()] + [
            {"quantity": "Wk-weighted RMS [m/s^2]", "start": result.objective_before,
             "optimum": result.objective_after},
            *([{"quantity": f"objective: {design.OBJECTIVES[result.goal]}", "start": result.goal_values[0],
                "optimum": result.goal_values[1]}] if result.goal != "weighted_rms" else []),
            {"quantity": "peak roll, 3 m/s^2 step [rad]", "start": result.peak_roll_before_rad,
             "optimum": result.peak_roll_after_rad},
            {"quantity": "re-simulated Wk RMS / peak roll", "start": "",
             "optimum": f"{result.resimulated['weighted_rms_vertical_m_per_s2']} / "
                        f"{result.resimulated['peak_roll_rad']}"},
            *({"quantity": f"{name} (limit {c['limit']:g}, {c['sense']})", "start": c["before"], "optimum": c["after"]}
              for name, c in result.constraints.items()),
            {"quantity": "Ipopt", "start": f"{result.iterations} iterations", "optimum": result.status}]
    for line in result.resimulated["physical_limits_on_road"]:
        print(f"hpmodel optimise: warning: the optimum on the road with the physical limits: {line}", file=sys.stderr)
    if not result.success:
        raise Failed(out, f"Ipopt did not find an optimum: {result.status}")
    return out


def _work(args, road: tuple, variables: int, solves: int) -> None:
    """Warn before a design starts whose work (:func:`hpmodel.design.work`, 50 Ipopt iterations at most)
    may exceed :data:`hpmodel.design.WORK_WARNING` (one above :data:`hpmodel.design.WORK_LIMIT` is refused
    by the design itself)."""
    w = _designed(args, lambda: design.work(road, variables, 50, solves))
    if design.WORK_WARNING < w["seconds"] <= design.WORK_LIMIT:
        print(f"hpmodel optimise: warning: this design may take up to {w['seconds'] / 60:.3g} min ({solves} solve(s) "
              f"x 50 Ipopt iterations x {2 + variables} road runs of {w['samples']:,} road samples, about "
              f"{w['seconds_per_run']:.2g} s each)", file=sys.stderr)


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
        configs.get(name)                                   # an unknown name is bad input
    valve_names = design.FRONT_VALVES + (("interconnection",) if args.valves == "interconnection" else ())
    rows = _designed(args, lambda: design.fronts(names, valve_names, params=_parameters(args),
                                                 scheduler=args.scheduler))
    if args.plot:
        fig = design.front_figure(rows, "Ride-roll fronts and thesis designs, derived model, class {} at {:g} m/s, "
                                        "{:g} s".format(*design.FRONT_ROAD[:3]))
        _figure(args, fig)
    failed = [f"{r['config']} ({r['valve']}): {r['status']}" for r in rows if not r["success"]]
    out = {"road": list(design.FRONT_ROAD), "factors": list(design.FRONT_FACTORS), "rows": rows} if args.json else rows
    if failed:
        raise Failed(out, f"{len(failed)} of {len(rows)} points without an optimum (the others are complete): "
                     + failed[0])
    return out


def _pareto(args, bounds: dict, road: tuple, road_limits: dict) -> object:
    """``optimise --pareto L1,L2,...``: the ride-roll front (epsilon constraint over the roll limit)."""
    limits = damping.parse_velocities(args.pareto, "roll limits")
    _work(args, road, len(bounds), len(limits))
    point, results = _designed(args, lambda: design.pareto(args.config, bounds, limits, _parameters(args), road,
                                                           valve=args.valves, road_limits=road_limits))
    rows = [{"roll_limit_rad": r.roll_limit_rad, "weighted_rms_vertical_m_per_s2": r.objective_after,
             "peak_roll_rad": r.peak_roll_after_rad, **r.variables, "success": r.success, "status": r.status}
            for r in results]
    if args.plot:
        _plot(args, f"Ride-roll front, {args.config} (derived model, class {road[0]} at {road[1]:g} m/s)",
              [r["peak_roll_rad"] for r in rows],
              {"Wk-weighted RMS [m/s^2]": {"optimum under each roll limit": [
                  r["weighted_rms_vertical_m_per_s2"] if r["success"] else None for r in rows]}},
              "peak sprung roll under the 3 m/s^2 step [rad]",
              points=([point["peak_roll_rad"]], [point["weighted_rms_vertical_m_per_s2"]]))
    out = {"config": args.config, "road": list(road), "nominal": point, "front": rows} if args.json else rows
    failed = [f"{r['roll_limit_rad']:g} rad: {r['status']}" for r in rows if not r["success"]]
    if failed:
        raise Failed(out, f"{len(failed)} of {len(rows)} limits without an optimum (the others are complete): "
                     + failed[0])
    return out


def cmd_errata(args) -> object:
    return errata.report() if args.json else errata.rows()


def checkout(start: Path | None = None) -> Path | None:
    """The hpmodel checkout holding ``start`` (default: the working directory) or this package: the
    nearest folder upwards with ``derive/__main__.py`` and ``generated/``; None if there is none."""
    for origin in ([start] if start else [Path.cwd(), Path(__file__).resolve().parent]):
        for folder in (origin, *origin.parents):
            if (folder / "derive" / "__main__.py").is_file() and (folder / "generated").is_dir():
                return folder
    return None


def cmd_regenerate(args) -> object:
    root = checkout()
    if root is None:
        raise UsageError(f"regenerate works in a checkout of hpmodel (a folder with derive/ and generated/); none "
                         f"holds {Path.cwd()} or the installed package {Path(__file__).resolve().parent}: run it from "
                         "the repository")
    try:
        import sympy  # noqa: F401
    except ImportError:
        raise UsageError("regenerate needs sympy: pip install '.[derive]' (or '.[test]')") from None
    cmd = [sys.executable, "-m", "derive"] + (["--check"] if args.check else []) + (["--no-cache"] if args.no_cache else [])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(root), os.environ.get("PYTHONPATH")]))}
    done = subprocess.run(cmd, cwd=root, capture_output=True, text=True, env=env)
    result = {"command": " ".join(cmd), "checkout": str(root), "returncode": done.returncode,
              "output": (done.stdout + done.stderr).strip()}
    if done.returncode:
        raise Failed(result, result["output"] or f"{result['command']} failed")
    return result


def _assumptions(args) -> vehicle.Assumptions:
    return vehicle.Assumptions(not getattr(args, "one_strut_per_side", False), not getattr(args, "no_gravity_roll", False),
                               not args.no_stops, not args.no_lift_off, args.roll_axis)


def _partial(path: str) -> str:
    """``run.csv`` -> ``run.partial.csv``: where a failed run's series go, so that ``--out`` never holds
    a truncated result under its own name."""
    stem, dot, suffix = path.rpartition(".")
    return f"{stem}.partial.{suffix}" if dot and stem else f"{path}.partial"


#: what the time-response plot shows, by the unit of its axis
PLOT_RESPONSES = {"bounce [m]": ("x_s", "x_u"), "roll [rad]": ("theta_s", "theta_u")}


def _response_table(responses: dict) -> list[dict]:
    """One table row per response, its unit in a column (the JSON names each field with its unit)."""
    rows = []
    for name, fields in responses.items():
        unit = simulation.RESPONSES[name]
        rows.append({"response": name, "unit": unit.replace("_per_", "/").replace("s2", "s^2"),
                     "peak_signed": fields[f"peak_signed_{unit}"], "peak_magnitude": fields[f"peak_magnitude_{unit}"],
                     "peak_time_s": fields["peak_time_s"], "rms": fields[f"rms_{unit}"],
                     "settling_time_s": fields["settling_time_s"],
                     "dominant_frequency_hz": fields["dominant_frequency_hz"]})
    return rows


def cmd_simulate(args) -> object:
    p = _parameters(args)
    config = configs.get(args.config)
    source = excitation.get(args.excitation, args.amplitude, args.frequency, args.phase, args.speed, args.seed,
                            args.duration, 2 * p.vehicle.tyre_half_track)
    # the ISO 2631-1 filters ride along on roads (and on request): they cost a few linear states
    ride = args.ride_metrics or args.excitation.startswith("iso8608:")
    system = vehicle.VehicleSystem(config, p, args.model, _valve(args), _assumptions(args),
                                   compressible=args.compressible, ride_filters=ride and not args.sweep)
    if args.sweep:
        return _sweep(args, system, source)
    result = simulation.simulate(system, source, args.duration, args.output_step, jit=args.jit,
                                 time_limit=args.time_limit)
    _compiled(args, result.info["jit"])
    summary = result.summary()
    if result.success:
        summary["metrics"] = metrics.of_run(result.dense_time, result.dense_series, p)
        if isinstance(source, excitation.LateralStep) and not system.compressible:
            summary["metrics"]["roll_gradient_rad_per_m_per_s2"] = analysis.roll_gradient(system)
    _warn("simulate", summary.get("validity", {}))       # also what a failed run reached before it stopped
    _warn("simulate", {"warnings": result.info["shortfalls"]})
    if args.out and len(result.time):
        out = args.out if result.success else _partial(args.out)
        _tabled(args, out, lambda: files.write_table(out, {"t": result.time, **result.series}))
        if not args.file_errors:
            summary["out"] = out
    if args.plot and len(result.time):
        _plot(args, f"{source.label}: {_what(config, args.model, system.valve)}", result.time,
              {label: {k: result[k] for k in names} for label, names in PLOT_RESPONSES.items()}, "time [s]")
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
        raise UsageError(f"--output-step {args.output_step:g} with --sweep: at least {SWEEP_STEP:g} s (every design "
                         "holds the whole grid)")
    step, jit = args.output_step, "off"
    _warn("simulate", {"warnings": source.shortfalls(args.duration)})
    if args.scheduler and not args.series:          # only the summary rows travel back from the workers
        rows = simulation.sweep_summaries(system, source, args.duration, {name: values}, step,
                                          scheduler=args.scheduler, chunk=args.chunk, time_limit=args.time_limit)
    else:
        result = simulation.sweep(system, source, args.duration, {name: values}, step, scheduler=args.scheduler,
                                  chunk=args.chunk, jit=args.jit, time_limit=args.time_limit)
        _compiled(args, result.jit)
        rows, jit = result.summaries(), result.jit
    for row in rows:
        for line in row.pop("warnings"):
            print(f"hpmodel simulate: warning: design {name} = {row[name]:.6g}: {line}", file=sys.stderr)
    if args.summaries:
        _tabled(args, args.summaries, lambda: simulation.write_summaries(args.summaries, rows))
    if args.series:
        _tabled(args, args.series, lambda: result.write_series(args.series))
    out = rows
    if args.json:
        out = {"config": system.config.name, "model": system.model, "valve": valves.name(system.valve),
               "excitation": source.label, "swept": name, "pressures": "absolute", "jit": jit,
               "shortfalls": source.shortfalls(args.duration), "rows": rows}
    failed = [f"{name} = {r[name]:.6g}: {r['message']}" for r in rows if not r["success"]]
    if failed:
        raise Failed(out, f"{len(failed)} of {len(rows)} designs failed (the others are complete): " + failed[0])
    return out


def _compiled(args, how: str) -> None:
    """Say on stderr when ``--jit`` asked for a compiled right-hand side and did not get one."""
    if args.jit and how != "compiled":
        print(f"hpmodel simulate: warning: --jit: the right-hand side ran uncompiled ({how})", file=sys.stderr)


def cmd_transmissibility(args) -> object:
    config = configs.get(args.config)
    system = vehicle.VehicleSystem(config, _parameters(args), args.model, _valve(args), _assumptions(args))
    frequencies = (damping.parse_velocities(args.frequencies, "frequency") if args.frequencies
                   else transmissibility.FREQUENCIES)
    if args.linear:
        rows = transmissibility.linear_transmissibility(system, frequencies, args.mode)
    else:
        rows = transmissibility.transmissibility(system, frequencies, args.mode, args.amplitude, method=args.method,
                                                 scheduler=args.scheduler)
        block = transmissibility.validity(rows)
        _warn("transmissibility", block)
    if args.plot:
        how = ", linearised" if args.linear else ""
        _plot(args, f"{args.mode.capitalize()} transmissibility{how}: {_what(config, args.model, system.valve)}",
              [r["frequency_hz"] for r in rows],
              {"transmissibility [-]": {k: [r[k] for r in rows] for k in ("sprung", "unsprung")}}, "frequency [Hz]")
    if args.linear:
        out = {"config": config.name, "model": args.model, "mode": args.mode, "valve": valves.name(system.valve),
               "method": "linearised at the static equilibrium (small amplitude)", "rows": rows,
               "peak_frequency_hz": {b: transmissibility.peak_frequency(rows, b) for b in ("sprung", "unsprung")}}
        return out if args.json else rows
    out = rows
    if args.json:
        out = {"config": config.name, "model": args.model, "mode": args.mode, "valve": valves.name(system.valve),
               "amplitude_m": args.amplitude, "method": args.method, "rows": rows, "validity": block,
               "peak_frequency_hz": {b: transmissibility.peak_frequency(rows, b) for b in ("sprung", "unsprung")}}
    if block["failed_frequencies_hz"]:
        raise Failed(out, block["warnings"][0] + "; the other frequencies are complete")
    return out


def cmd_export(args) -> object:
    """``hpmodel export``: the vehicle system as an FMU or C sources (:mod:`hpmodel.export`), with what it holds."""
    system = vehicle.VehicleSystem(configs.get(args.config), _parameters(args), args.model, _valve(args),
                                   _assumptions(args), compressible=args.compressible)
    try:
        result = export.export(system, args.out, args.format)
    except export.CompileError as err:
        row = {"format": args.format, "out": args.out, "success": False, "message": str(err)}
        raise Failed(row if args.json else [row], str(err)) from None
    if args.json:
        return result
    rows = [{"kind": kind, "name": r["name"], "unit": r["unit"] or "-", "start": r.get("start", "")}
            for kind in ("inputs", "states", "outputs", "parameters") for r in result[kind]]
    rows += [{"kind": "not exported", "name": name, "unit": "", "start": why} for name, why in result["not_exported"].items()]
    return rows + [{"kind": "written", "name": ", ".join(result["files"]), "unit": "", "start": ""}]


def cmd_reproduce(args) -> object:
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {args.out}: is a file; give a folder (it is created if missing)")
    summary = rp.reproduce(out, _parameters(args), args.only, args.full)
    if args.json:
        return summary
    counts = summary["section_counts"]        # each section's count and time, what those beyond the thesis found
    sections = [{"section": n, "reproduced": "{reproduced} of {total}".format(**counts[n]) if counts[n]["total"]
                 else "-", "time_s": f"{summary['section_seconds'][n]:.1f}",
                 **({"beyond the thesis": found} if (found := rp.report.findings(summary, n)) else {})}
                for n in summary["sections"]]
    gaps = summary["gaps"]
    lines = [rp.report.headline(summary) + (f" (published model, each within its tolerance; {gaps} "
                                            f"{'gap' if gaps == 1 else 'gaps'}: values our models cannot give)"
                                            if summary["total"] else ""), "", _table(sections), "",
             f"report: {summary['report']} (beside it report.md, summary.json, a CSV per table and figure"
             + ("" if args.verbose else "; --verbose prints every value here") + ")"]
    if args.verbose:
        lines[:0] = [_table([{k: c[k] for k in ("item", "source", "thesis", "published", "derived", "reproduced")}
                             for group in summary["checks"].values() for c in group]), ""]
    return {"output": "\n".join(lines)}


# --- which options each command and mode uses, and what its outputs may be (issue 20) ---------------------
# One table, checked once and generically (:func:`_check_options`) against the options the user gave
# (recorded by the actions of :class:`_Parser`, never argparse's defaults), before any work: an option its
# command or mode does not use, or one that contradicts another, is refused naming both.


@dataclasses.dataclass(frozen=True)
class _Uses:
    """Where an option is used: wherever one of ``alternatives`` holds, each a tuple of terms that all
    hold. A term is ``"--x"`` (given), ``"--x|--y"`` (either given), ``"!--x|--y"`` (neither given),
    ``"--x=a|b"`` (its value, given or default, is a or b; compared without case) or ``"!--x=a"``. No
    alternatives: the command never uses it. ``why`` is added to the refusal."""

    alternatives: tuple
    why: str = ""


def _uses(*terms: str, why: str = "") -> _Uses:
    """An option used where all of ``terms`` hold (:class:`_Uses`)."""
    return _Uses((terms,), why)


#: the valve options, by the valve they set
VALVE_USES = {"--area-ratio": _uses("--valve=damping"), "--valve-law": _uses("--valve=damping|interconnection"),
              **{o: _uses("--valve=interconnection") for o in ("--opening-law", "--minimum-diameter",
                                                              "--closing-velocity", "--closed-velocity", "--sensing")}}
#: options of commands that take no parameters
NO_PARAMETERS = {o: _Uses((), "it takes no parameters") for o in ("--params", "--set")}
_ROAD = ("--class", "--speed", "--duration", "--seed")
USES = {
    "static": {"--ride-height-valve": _uses("--load-range")},
    "damping": {**VALVE_USES, "--no-cavitation": _uses("--model=derived", why="the published model has no floor"),
                "--cavitation-law": _uses("--model=derived", "!--no-cavitation"),
                **{o: _uses("--config=IC-I|IC-II|IC-IIa", why="unconnected struts have no pipes")
                   for o in ("--pipe-diameter", "--pipes")}},
    "fit": VALVE_USES,
    "identify": {"--scheduler": _uses("--table=3.6", why="tables 3.5 and 4 are one optimisation each"),
                 **{o: _uses("--table=4") for o in ("--estimate", "--roll-axis", "--time-domain")}},
    "simulate": {**VALVE_USES, **{o: _uses("--sweep") for o in ("--summaries", "--series", "--scheduler")},
                 "--chunk": _uses("--scheduler"),
                 "--jit": _uses("!--scheduler", why="a worker would need the compiler and the compiled library's "
                                                    "folder: --jit goes with in-process sweeps"),
                 **{o: _uses("!--sweep", why="they go with a single run") for o in ("--out", "--plot")},
                 "--ride-metrics": _uses("!--sweep", why="a sweep reports peaks, not ride metrics")},
    "transmissibility": {**VALVE_USES, **{o: _uses("!--linear", why="the linearised response has no amplitude, "
                                                                     "method or time march")
                                          for o in ("--amplitude", "--method", "--scheduler")}},
    "optimise": {**{o: _uses("!--fronts", why="--fronts runs its own study: design.FRONT_ROAD and FRONT_VARIABLES")
                    for o in ("--config", "--vary", "--pareto", "--max-working-space", "--max-tyre-load",
                              "--min-pressure", *_ROAD)},
                 **{o: _uses("!--fronts|--pareto", why="a front minimises the weighted RMS under each roll limit")
                    for o in ("--objective", "--roll-limit")},
                 **{o: _uses("--fronts") for o in ("--configs", "--scheduler")},
                 "--valves": _Uses((("!--fronts",), ("--valves=none|interconnection",)),
                                   "--fronts runs without and with the damping valve; --valves interconnection adds "
                                   "the normally-open valve's fronts"),
                 "--plot": _uses("--pareto|--fronts", why="a single optimisation has no front to draw")},
    "weighting": NO_PARAMETERS, "errata": NO_PARAMETERS, "regenerate": NO_PARAMETERS,
    "reproduce": {"--full": _Uses((("!--only",), ("--only=design",)), "--full adds the design section's fronts")},
}

#: each command's output files and the formats they may take (tables: files.TABLE_FORMATS)
TABLE_FORMATS = files.TABLE_FORMATS
OUTPUTS = {"simulate": {"--out": TABLE_FORMATS, "--plot": PLOT_FORMATS, "--summaries": TABLE_FORMATS,
                        "--series": TABLE_FORMATS},
           "road": {"--out": TABLE_FORMATS, "--plot": PLOT_FORMATS},
           **{c: {"--plot": PLOT_FORMATS} for c in ("damping", "fit", "transmissibility", "optimise")}}
#: input files an output must not overwrite
INPUTS = ("--params", "--data", "--excitation")


def _shown(option: str, args, options: dict) -> str:
    """``option`` as given: with its value where it has one (``--valves damping``), alone for a flag."""
    value = getattr(args, options[option])
    return f"{option} {value}" if isinstance(value, (str, int, float)) and not isinstance(value, bool) else option


def _unmet(term: str, args, options: dict) -> str | None:
    """Why ``term`` (:class:`_Uses`) does not hold for ``args``, or None where it holds."""
    negate, body = term.startswith("!"), term.lstrip("!")
    name, valued, allowed = body.partition("=")
    if valued:
        value = getattr(args, options[name])
        inside = str(value).lower() in allowed.lower().split("|")
        if inside != negate:
            return None
        shown = f"{name} {value}" if value is not None else f"no {name}"
        return f"does not go with {shown}" if negate else \
            f"goes with {name} {' or '.join(allowed.split('|'))}, not {shown}"
    present = [n for n in name.split("|") if options[n] in args._given]
    if negate:
        return None if not present else f"does not go with {_shown(present[0], args, options)}"
    return None if present else f"goes with {' or '.join(name.split('|'))}"


def _check_options(args) -> None:
    """Refuse (:class:`UsageError`) an option the command or its mode does not use (:data:`USES`), an output
    whose extension is not one of its formats (:data:`OUTPUTS`), and two outputs, or an output and an input,
    given the same path; before any work."""
    options = args._options
    for option, rule in USES.get(args.command, {}).items():
        if options[option] not in args._given:
            continue
        unmet = [next((u for u in (_unmet(t, args, options) for t in terms) if u), None) for terms in rule.alternatives]
        if all(unmet):
            given = _shown(option, args, options)
            reason = f"{given} {unmet[0]}" if unmet else f"{given} is not used by hpmodel {args.command}"
            raise UsageError(reason + (f" ({rule.why})" if rule.why else ""))
    outputs = {o: getattr(args, options[o]) for o in OUTPUTS.get(args.command, {})}
    paths = {}
    for option, path in outputs.items():
        if path is not None:
            paths.setdefault(Path(path).resolve(), []).append(option)
    for option in INPUTS:
        path = getattr(args, options[option], None) if option in options else None
        if isinstance(path, str) and option == "--excitation":
            path = path[4:] if path.startswith("csv:") else None
        if path and Path(path).resolve() in paths:
            paths[Path(path).resolve()].append(option)
    for path, given in paths.items():
        if len(given) > 1:
            raise UsageError(f"{' and '.join(given)} name the same file {path}: one would overwrite the other")
    for option, path in outputs.items():
        formats = OUTPUTS[args.command][option]
        if path is not None and Path(path).suffix.lower() not in formats:
            raise UsageError(f"{option} {path}: the extension {Path(path).suffix or '(none)'!r} names no format it "
                             f"writes; use {', '.join(formats)}")
        if path is not None and Path(path).suffix.lower() == ".parquet" and importlib.util.find_spec("pyarrow") is None:
            raise UsageError(f"{option} {path}: Parquet output needs pyarrow: pip install 'hpmodel[parquet]' (or "
                             "write .csv)")


def parser() -> argparse.ArgumentParser:
    top = _Parser(prog="hpmodel", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="command", required=True)
    common = _Parser(add_help=False)
    common.add_argument("--json", action="store_true", help="print JSON")
    common.add_argument("--verbose", action="store_true", help="show the solvers' own text (SUNDIALS, Ipopt)")
    common.add_argument("--quiet", action="store_true", help="no progress display")
    common.add_argument("--params", help="TOML file overriding the thesis parameters")
    common.add_argument("--set", action="append", metavar="GROUP.FIELD=VALUE", help="override one parameter")

    s = sub.add_parser("static", parents=[common], help="static properties (Tables 3.3, 3.4)")
    s.add_argument("--config", action="append", help=f"one of {', '.join(configs.PRESETS)} (repeatable)")
    s.add_argument("--model", choices=(*MODELS, "both"), default="derived")
    s.add_argument("--load-range", nargs="?", const="table", metavar="KN",
                   help="loads in kN (a,b,c or START:STOP:N); alone: the loads of Table 3.4")
    s.add_argument("--ride-height-valve", action="store_true", help="with --load-range: gas volume held")
    s.set_defaults(run=cmd_static)

    valve = _Parser(add_help=False)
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
    d.add_argument("--plot", help="write a plot to this file (.png, .svg or .pdf)")
    d.add_argument("--no-cavitation", action="store_true",
                   help="the thesis' oil: chamber pressures without the vapour-pressure floor (derived model)")
    d.add_argument("--cavitation-law", choices=("exact", "smooth"), default="exact",
                   help="exact or smooth (fluid.cavitation_smoothing) cavitation law")
    d.set_defaults(run=cmd_damping)

    lim = sub.add_parser("limits", parents=[common],
                         help="strut velocities at which each configuration starts to cavitate")
    lim.add_argument("--config", action="append", help=f"one of {', '.join(configs.PRESETS)} (repeatable; default all)")
    lim.set_defaults(run=cmd_limits)

    limits = _Parser(add_help=False)
    limits.add_argument("--no-stops", action="store_true", help="no bump and rebound stops (the thesis' struts)")
    limits.add_argument("--no-lift-off", action="store_true", help="linear tyres that may pull the road (the thesis')")
    limits.add_argument("--roll-axis", choices=vehicle.ROLL_AXES, default="cg",
                        help="cg: bodies roll about their cg (the thesis); roll_centre: the sprung mass held "
                             "laterally at its roll centre (vehicle.roll_centre_height below its cg)")

    f = sub.add_parser("fit", parents=[common, valve], help="estimate parameters from force-velocity data (Ipopt)")
    f.add_argument("--config", required=True)
    f.add_argument("--data", required=True, help="CSV with velocity, force [, mode, weight]")
    f.add_argument("--estimate", required=True, help="comma-separated names from "
                   f"{', '.join(suspension.STRUT_FREE)} and, with --valve interconnection, {', '.join(suspension.INTERCONNECTION_SETTINGS)}")
    f.add_argument("--bounds", action="append", metavar="NAME=LOWER:UPPER")
    f.add_argument("--model", choices=MODELS, default="derived")
    f.add_argument("--plot", help="write data and fitted curve to this plot (.png, .svg or .pdf)")
    f.set_defaults(run=cmd_fit)

    i = sub.add_parser("identify", parents=[common], help="identify unstated values from Table 3.5 or 3.6")
    i.add_argument("--table", choices=("3.5", "3.6", "4"), default="3.5",
                   help="3.5: pipe length; 3.6: normally-open valve d and closed velocity; 4: the readings "
                        "chapter 4 leaves unstated, from its values (section 4.3's time responses and section "
                        "4.5's transmissibility peaks)")
    i.add_argument("--time-domain", action="store_true",
                   help="with --table 4: fit to section 4.3's time-domain values only (faster)")
    i.add_argument("--estimate", help="with --table 4: comma-separated readings from "
                   f"{', '.join(identification.CHAPTER_4_READINGS)} (default "
                   f"{', '.join(identification.CHAPTER_4_DEFAULT)})")
    i.add_argument("--roll-axis", choices=vehicle.ROLL_AXES, default="cg", help="with --table 4: the roll axis")
    i.add_argument("--scheduler", metavar="local[:WORKERS]|ADDRESS",
                   help="with --table 3.6: each configuration's fit on a Dask worker (needs hpmodel[dask])")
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
    t.add_argument("--time-limit", type=float, default=simulation.TIME_LIMIT, metavar="SECONDS",
                   help=f"wall-clock budget of the run, or of each design of a sweep (default "
                        f"{simulation.TIME_LIMIT:g}; read between integrator calls of {simulation.CALL_SPAN:g} s "
                        "simulated)")
    t.add_argument("--amplitude", type=float, help="step magnitude [m/s^2], bump height or harmonic amplitude [m]")
    t.add_argument("--frequency", type=float, help="bump gamma or harmonic frequency [Hz]")
    t.add_argument("--phase", choices=excitation.PHASES, help="harmonic input in or out of phase (default in)")
    t.add_argument("--speed", type=float, help="iso8608:CLASS: vehicle speed [m/s] (default 25)")
    t.add_argument("--seed", type=int, help="iso8608:CLASS: seed of the road's random phases (default 1)")
    t.add_argument("--ride-metrics", action="store_true",
                   help="append the ISO 2631-1 Wk and We filters for any excitation (on for iso8608 roads)")
    t.add_argument("--one-strut-per-side", action="store_true",
                   help="apply one strut's force per side instead of N_u struts'")
    t.add_argument("--no-gravity-roll", action="store_true", help="drop eq 2.5's m_s h_2 g theta_s term")
    t.add_argument("--sweep", metavar="NAME=START:STOP:N|NAME=V1,V2,...",
                   help=f"peak responses of N designs, NAME one of {', '.join(suspension.FREE)} (valve.area_ratio "
                        "with --valves damping; no interconnection valve)")
    t.add_argument("--summaries", metavar="FILE.csv|FILE.json|FILE.parquet",
                   help="with --sweep: one row per design (the JSON rows) to a table (.csv, .json, or .parquet with "
                        "hpmodel[parquet])")
    t.add_argument("--series", metavar="FILE.csv|FILE.json|FILE.parquet",
                   help="with --sweep: every design's states on the output grid, one long table (design, t, states)")
    t.add_argument("--scheduler", metavar="local[:WORKERS]|ADDRESS",
                   help="with --sweep: run the designs on Dask workers (a local cluster of processes, or a running "
                        "scheduler's address); needs hpmodel[dask]")
    t.add_argument("--chunk", type=int, help="with --scheduler: designs per task (default 100)")
    t.add_argument("--jit", action="store_true",
                   help="compile the right-hand side to C first (about 1 s, then each compressible run ~16 %% faster; needs a C "
                        "compiler, else it runs uncompiled and says so; not with --scheduler)")
    t.add_argument("--out", help="write the time series to this table (.csv, .json, or .parquet with pyarrow)")
    t.add_argument("--plot", help="write a plot of the main responses (.png, .svg or .pdf)")
    t.set_defaults(run=cmd_simulate)

    x = sub.add_parser("transmissibility", parents=[common, valve, limits],
                       help="vertical or roll displacement transmissibility (section 4.5)")
    x.add_argument("--config", required=True, help=f"one of {', '.join(configs.PRESETS)}")
    x.add_argument("--mode", choices=tuple(transmissibility.MODES), default="vertical",
                   help="vertical: in-phase road input; roll: out of phase")
    x.add_argument("--model", choices=MODELS, default="derived")
    x.add_argument("--amplitude", type=float, default=0.01, help="road amplitude X_e [m] (section 4.5: 0.01)")
    x.add_argument("--frequencies", metavar="F1,F2,...|START:STOP:N", help="frequencies [Hz] (default 0.5:15 by 0.25)")
    x.add_argument("--plot", help="write a plot to this file (.png, .svg or .pdf)")
    x.add_argument("--method", choices=transmissibility.METHODS, default="periodic",
                   help="periodic: the steady orbit by harmonic balance (a time march where none is found); "
                        "march: 10 s integrated per frequency, the fundamental fitted over the last 4 s")
    x.add_argument("--scheduler", metavar="local[:WORKERS]|ADDRESS",
                   help="the time march's frequencies on Dask workers, one per task (needs hpmodel[dask])")
    x.add_argument("--linear", action="store_true",
                   help="the linearised response (one eigendecomposition, any number of frequencies) instead of "
                        "the nonlinear steady state")
    x.set_defaults(run=cmd_transmissibility)

    rd = sub.add_parser("road", parents=[common], help="two ISO 8608 random road tracks as a CSV excitation")
    rd.add_argument("--class", dest="road_class", required=True, choices=tuple(excitation.ROAD_CLASSES),
                    help="ISO 8608 road class (A smoothest ... H)")
    rd.add_argument("--speed", type=float, default=25.0, help="vehicle speed [m/s]")
    rd.add_argument("--duration", type=float, default=60.0, help="driven time [s]")
    rd.add_argument("--seed", type=int, default=1, help="seed of the random phases (same seed, same road)")
    rd.add_argument("--out", help="write t, x_ol, x_or to this table (.csv, read by simulate --excitation csv:FILE; "
                    ".json or .parquet)")
    rd.add_argument("--plot", help="write a plot of both tracks (.png, .svg or .pdf)")
    rd.set_defaults(run=cmd_road)

    w = sub.add_parser("weighting", parents=[common], help="gain of an ISO 2631-1 frequency weighting")
    w.add_argument("weighting", choices=tuple(metrics.WEIGHTINGS), help="Wk vertical, Wd horizontal, We rotational")
    w.add_argument("--frequencies", default="0.5,1,2,4,8,16,31.5,63", metavar="F1,F2,...|START:STOP:N",
                   help="frequencies [Hz]")
    w.set_defaults(run=cmd_weighting)

    o = sub.add_parser("optimise", parents=[common],
                       help="least Wk-weighted vertical acceleration on a road under a roll limit (Ipopt)")
    o.add_argument("--config", help=f"one of {', '.join(configs.PRESETS)}")
    o.add_argument("--vary", action="append", metavar="NAME=LOWER:UPPER",
                   help=f"a design variable and its bounds (repeatable): {', '.join(design.VARIABLES)}")
    o.add_argument("--valves", choices=("none", "damping", "interconnection"), default="none",
                   help="the damping valve of eq 3.6 (its settings may then be varied: valve.area_ratio, "
                        "valve.transition_velocity, valve.full_open_velocity) or the normally-open valve of section "
                        "3.4 (valve.minimum_diameter, valve.closing_velocity, valve.closed_velocity); with --fronts: "
                        "add the normally-open valve's fronts")
    o.add_argument("--objective", choices=tuple(design.OBJECTIVES), default="weighted_rms",
                   help="what to minimise on the road: " + "; ".join(f"{k}: {v}" for k, v in design.OBJECTIVES.items()))
    o.add_argument("--roll-limit", type=float, help="largest |sprung roll| [rad] under the 3 m/s^2 step")
    o.add_argument("--max-working-space", type=float, metavar="RATIO",
                   help="road limit: 3 RMS strokes over the stop clearance <= RATIO (1: stops about 0.3 %% of the time)")
    o.add_argument("--max-tyre-load", type=float, metavar="RATIO",
                   help="road limit: RMS dynamic tyre load over the static load <= RATIO (1/3: lift-off about 0.3 %%)")
    o.add_argument("--min-pressure", type=float, metavar="PA",
                   help="road limit: every oil chamber's absolute pressure >= PA at every 5 ms of the road run")
    o.add_argument("--fronts", action="store_true",
                   help="every configuration's ride-roll front without and with the damping valve, with the "
                        "thesis' designs (several minutes; --configs to choose)")
    o.add_argument("--configs", metavar="C1,C2,...", help="with --fronts: the configurations (default: all)")
    o.add_argument("--scheduler", metavar="local[:WORKERS]|ADDRESS",
                   help="with --fronts: one front per task on Dask workers (needs hpmodel[dask])")
    o.add_argument("--pareto", metavar="L1,L2,...|START:STOP:N",
                   help="the ride-roll front: one optimum per roll limit [rad] (epsilon constraint)")
    o.add_argument("--plot", help="with --pareto or --fronts: write the front(s) and the nominal design(s) to this "
                   "plot (.png, .svg or .pdf)")
    o.add_argument("--class", dest="road_class", default=ride.ROAD[0], choices=tuple(excitation.ROAD_CLASSES),
                   help="ISO 8608 road class")
    o.add_argument("--speed", type=float, default=ride.ROAD[1], help="vehicle speed [m/s]")
    o.add_argument("--duration", type=float, default=ride.ROAD[2], help="driven time [s]")
    o.add_argument("--seed", type=int, default=ride.ROAD[3], help="seed of the road")
    o.set_defaults(run=cmd_optimise)

    e = sub.add_parser("errata", parents=[common], help="printed equations against the derivation")
    e.set_defaults(run=cmd_errata)

    g = sub.add_parser("regenerate", parents=[common], help="regenerate generated/ (python -m derive)")
    g.add_argument("--check", action="store_true", help="fail if generated/ is stale")
    g.add_argument("--no-cache", action="store_true", help="recompute every displayed errata difference "
                   "(ignore derive/shown.json)")
    g.set_defaults(run=cmd_regenerate)

    ex = sub.add_parser("export", parents=[common, valve, limits],
                        help="the vehicle as an FMI 3.0 Model Exchange FMU or as C sources, for other tools")
    ex.add_argument("--config", required=True, help=f"one of {', '.join(configs.PRESETS)}")
    ex.add_argument("--model", choices=MODELS, default="derived")
    ex.add_argument("--compressible", action="store_true",
                    help="chamber pressures and floating pistons as states (derived model; the damping valve explicit)")
    ex.add_argument("--one-strut-per-side", action="store_true",
                    help="apply one strut's force per side instead of N_u struts'")
    ex.add_argument("--no-gravity-roll", action="store_true", help="drop eq 2.5's m_s h_2 g theta_s term")
    ex.add_argument("--format", choices=tuple(export.FORMATS), default="fmu",
                    help="fmu: compiled for this platform (needs a C compiler); c: rhs, Jacobian and outputs as C")
    ex.add_argument("--out", required=True, metavar="NAME.fmu|NAME.c",
                    help="the file to write (with --format c its header NAME.h beside it)")
    ex.set_defaults(run=cmd_export)

    r = sub.add_parser("reproduce", parents=[common], help="every reproduced table and figure")
    r.add_argument("--out", default="reproduction", help="output folder (default: reproduction)")
    r.add_argument("--only", choices=rp.SECTIONS, help="one section: chapter3 (Tables 3.3-3.6, Figs 3.2-3.15), "
                   "chapter4 (Figs 4.3-4.9), transmissibility (Figs 4.10-4.15), limits (quasi-static physical limits), "
                   "ride (beyond the thesis: each configuration on an ISO 8608 road and in a sine with dwell), "
                   "design (beyond the thesis: the thesis' designs on the ride-roll plane, with --full their fronts)")
    r.add_argument("--full", action="store_true",
                   help="add the heavier studies: every configuration's ride-roll front (about 6 minutes more)")
    r.set_defaults(run=cmd_reproduce)
    for command in sub.choices.values():            # each command's option strings, for _check_options
        command.set_defaults(_options={o: a.dest for a in command._actions for o in a.option_strings})
    return top


def _print(args, result) -> None:
    if args.json:
        print(json.dumps(result, indent=1))
    elif isinstance(result, list):
        print(_table(result))
    else:
        print(result.get("output", result))


def main(argv: list[str] | None = None) -> int:
    """Run one command; return its exit code (module docstring: 0, 1 or 2)."""
    args = parser().parse_args(argv)
    args.file_errors = []
    args._given = getattr(args, "_given", None) or set()
    console.set_verbose(args.verbose)
    console.set_quiet(args.quiet)
    code, failure = EXIT_OK, None
    try:
        _check_options(args)
        result = args.run(args)
    except Failed as err:
        result, code, failure = err.result, EXIT_FAILED, str(err)
    except OSError as err:           # a missing or unreadable input file, an unwritable folder
        where = f"{err.filename}: " if err.filename else ""
        print(f"hpmodel {args.command}: error: {where}{err.strerror or err}", file=sys.stderr)
        return EXIT_USAGE
    except ValueError as err:        # parameter, configuration and input errors
        print(f"hpmodel {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except RuntimeError as err:      # a model or solver that failed without a result
        print(f"hpmodel {args.command}: failed: {err}", file=sys.stderr)
        return EXIT_FAILED
    try:
        _print(args, result)
        sys.stdout.flush()
    except BrokenPipeError:          # the reader (e.g. head) has what it wanted
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return code
    if failure:
        print(f"hpmodel {args.command}: failed: {failure}", file=sys.stderr)
    for line in args.file_errors:
        print(f"hpmodel {args.command}: error: {line}", file=sys.stderr)
    return EXIT_USAGE if args.file_errors else code


if __name__ == "__main__":
    sys.exit(main())
