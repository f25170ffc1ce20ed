"""The report writer: ``report.md`` (each thesis value beside ours, section by section), one CSV per
group of checks, and ``summary.json``."""
from __future__ import annotations

import json
from pathlib import Path

from hpmodel import design, ride
from hpmodel.reproduce.common import Check, Results, _text, _write_csv
from hpmodel.reproduce.chapter4 import READINGS


def _readings_text(read: dict[str, list[Check]]) -> list[str]:
    """The report's section on the readings of chapter 4: a count per reading, then each reading's values
    (misses in plain 'no': the headline sections above mark the default reading's)."""
    if not read:
        return []
    changes = {k: ", ".join([f"{a} = {b}" for a, b in READINGS[k][0].items()] +
                            [f"{a} = {b:.6g}" for a, b in READINGS[k][1].items()]) or "-" for k in read}
    lines = ["## Chapter 4 readings", "",
             "Section 4.3.1 and section 4.3.2's out-of-phase bump (no valves) under each reading of what chapter 4",
             "leaves unstated (hpmodel.identification.identify_chapter4 for the identified arm).", "",
             "| reading | changes | reproduced (published) |", "|---|---|---|"]
    lines += [f"| {k} | {changes[k]} | {sum(c.ok for c in v)} of {len(v)} |" for k, v in read.items()]
    for k, group in read.items():
        lines += ["", f"### {k}", "", "| item | source | thesis | published | derived | reproduced |", "|---|---|---|---|---|---|"]
        lines += [f"| {c.item} | {c.source} | {c.thesis:.6g} {c.unit} | {_text(c.published)} | {_text(c.derived)} | "
                  f"{'yes' if c.ok else 'no'} |" for c in group]
    return lines + [""]


def _ride_text(rows: list[dict]) -> str:
    """The report's section "Beyond the thesis: ride and roll" (:func:`hpmodel.ride.compare`)."""
    if not rows:
        return ""
    road_class, speed, duration, seed = ride.ROAD
    lines = ["", "## Beyond the thesis: ride and roll", "",
             f"Derived model with the physical limits, ISO 8608 class {road_class} road at {speed:g} m/s for "
             f"{duration:g} s (seed {seed}) and a {ride.MANOEUVRE.label}; ISO 2631-1 weighted sprung "
             "accelerations (Wk vertical, We roll), working space, dynamic tyre load (ride.csv has every metric).", "",
             "| config | valves | Wk RMS [m/s^2] | We RMS [rad/s^2] | 3 sigma stroke / clearance | dynamic tyre load | "
             "peak roll, manoeuvre [rad] | load transfer, manoeuvre | roll gradient [rad per m/s^2] | limits |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    keys = ("road.weighted_rms_vertical_m_per_s2", "road.weighted_rms_roll_rad_per_s2",
            "road.working_space_3sigma_over_clearance", "road.dynamic_tyre_load_ratio", "manoeuvre.peak_roll_rad",
            "manoeuvre.peak_load_transfer_ratio", "roll_gradient_rad_per_m_per_s2")
    for r in rows:
        values = " | ".join(_text(r.get(k)) for k in keys)
        lines.append(f"| {r['config']} | {r['valve']} | {values} | {'; '.join(r['limits']) or 'none'} |"
                     if r["success"] else f"| {r['config']} | {r['valve']} | failed: {r['message']} |")
    return "\n".join(lines) + "\n"


def _design_text(rows: list[dict]) -> str:
    """The report's section "Beyond the thesis: ride-roll design" (:func:`hpmodel.design.fronts`)."""
    if not rows:
        return ""
    _cell = lambda x: "-" if x is None else f"{x:.4g}"          # noqa: E731
    road_class, speed, duration, seed = design.FRONT_ROAD
    lines = ["", "## Beyond the thesis: ride-roll design", "",
             f"Derived model, thesis' assumption set, ISO 8608 class {road_class} at {speed:g} m/s for {duration:g} s "
             f"(seed {seed}); roll: the 3 m/s^2 step. Each configuration's thesis design and, with `--full`, the "
             f"least Wk-weighted RMS over {', '.join(design.FRONT_VARIABLES['damping'])} (the area ratio with the "
             "damping valve) under 1, 1.1 and 1.25 times that design's peak roll (design_fronts.csv, "
             "design_fronts.png).", "",
             "| config | valve | point | roll limit [rad] | peak roll [rad] | Wk RMS [m/s^2] | orifice area [m^2] | "
             "area ratio | status |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['config']} | {r['valve']} | {r['kind']} | {_cell(r.get('roll_limit_rad'))} | "
                     f"{_cell(r.get('peak_roll_rad'))} | {_cell(r.get('weighted_rms_vertical_m_per_s2'))} | "
                     f"{_cell(r.get('strut.orifice_area'))} | {_cell(r.get('valve.area_ratio'))} | {r['status']} |")
    return "\n".join(lines) + "\n"


def _report(checks: dict[str, list[Check]], figure_names: list[str], identified: dict, limits: list[dict],
            read: dict[str, list[Check]]) -> str:
    lines = ["# hpmodel reproduction report", "",
             "Each thesis value beside the published model (the printed equations, which should",
             "reproduce it) and the derived model (from the stated assumptions; see docs/errata.md",
             "for each difference). 'reproduced' means |published - thesis| <= tolerance.",
             f"Gaps: {_gaps(checks)} values our models could not compute (a run that cannot be integrated) or "
             "whose event they never reach, shown as 'never'.", ""]
    for name, group in checks.items():
        lines += [f"## {name}", "", "| item | source | thesis | published | derived | tolerance | reproduced |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {c.item} | {c.source} | {c.thesis:.6g} {c.unit} | {_text(c.published)} | {_text(c.derived)} | "
                  f"{c.tolerance:.3g} | {'yes' if c.ok else '**no**'} |" for c in group]
        lines.append("")
    pipe, valve = identified.get("pipe.length"), identified.get("interconnection valve", {})
    lines += ["## Identified", ""]
    if pipe:
        lines.append(f"- pipe length L = {pipe['pipe_length_m']:.4f} m (standard error {pipe['standard_error_m']:.2g} m, "
                     f"residual norm {pipe['residual_norm']:.3g}) from every cell of Table 3.5, published model")
    for name, fit in valve.items():
        est = ", ".join(f"{k} = {x:.4g} (SE {fit['standard_errors'][k] or float('nan'):.2g})"
                        for k, x in fit["estimates"].items())
        lines.append(f"- normally-open valve, {name}: {est}; residual norm {fit['residual_norm']:.3g} "
                     f"over the {name} cells of Table 3.6 (published model, closing at 0.08 m/s)")
    lines.append("")
    lines += _readings_text(read)
    lines += ["## Figures", ""] + [f"- {n}.png, {n}.csv (published solid, derived dashed)" for n in figure_names]
    if not limits:
        return "\n".join(lines)
    lines += ["", "## Physical limits", "",
              "The values above are reproduced under the thesis' assumption set: oil without a pressure floor,",
              "struts without stops, tyres that never leave the road. Here, for the derived model, whether that",
              "set's operating point is physical (no chamber below the vapour pressure, no stop reached, no tyre",
              "pulling the road), and the physical model's value beside it (chambers held at the vapour pressure;",
              "end stops and tyre lift-off in the time domain). An onset has no thesis-set value; a",
              "transmissibility curve whose steady state reaches no limit is its own physical curve.", "",
              "| item | source | thesis set | physical | unit | limits reached | physical point |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['item']} | {r['source']} | {_text(r['thesis_set']) if r['thesis_set'] is not None else ''} | "
              f"{_text(r['physical']) if r['physical'] is not None else ''} | {r['unit']} | "
              f"{r['limits_reached'].replace('|', '/')} | {'yes' if r['physical_point'] else '**outside**'} |" for r in limits]
    lines.append("")
    return "\n".join(lines)


def _gaps(checks: dict[str, list[Check]]) -> int:
    """Values our models could not compute (a run that cannot be integrated): shown empty, counted."""
    return sum((c.published is None) + (c.derived is None) for group in checks.values() for c in group)



def write(out: Path, results: Results, sections: tuple) -> dict:
    """Write the CSVs, ``report.md`` and ``summary.json`` of ``results`` below ``out``; return the summary."""
    checks, read, comparison, limits = results.checks, results.readings, results.ride, results.limits
    if limits:
        _write_csv(out / "physical_limits.csv", list(limits[0]), [list(r.values()) for r in limits])
    for name, group in checks.items():
        stem = name.lower().replace(" ", "_").replace(".", "_").replace("(", "").replace(")", "").replace(",", "")
        _write_csv(out / f"{stem}.csv", list(group[0].as_dict()), [list(c.as_dict().values()) for c in group])
    if comparison:
        columns = sorted({k for r in comparison for k in r}, key=lambda k: (k not in ("config", "valve"), k))
        _write_csv(out / "ride.csv", columns, [[r.get(k) if k != "limits" else "; ".join(r.get(k, []))
                                                for k in columns] for r in comparison])
    if results.design:
        columns = list(dict.fromkeys(k for r in results.design for k in r))
        _write_csv(out / "design_fronts.csv", columns, [[r.get(k) for k in columns] for r in results.design])
    if read:
        rows = [[reading, *c.as_dict().values()] for reading, group in read.items() for c in group]
        _write_csv(out / "chapter_4_readings.csv", ["reading", *Check("", "", 0.0, None, None, 0.0).as_dict()], rows)
    (out / "report.md").write_text(_report(checks, results.figures, results.identified, limits, read)
                                   + _ride_text(comparison) + _design_text(results.design))
    summary = {
        "out": str(out),
        "sections": list(sections),
        "checks": {k: [c.as_dict() for c in v] for k, v in checks.items()},
        "reproduced": sum(c.ok for v in checks.values() for c in v),
        "total": sum(len(v) for v in checks.values()),
        "gaps": _gaps(checks),
        "figures": results.figures,
        "identified": results.identified,
        "physical_limits": limits,
        "readings": {k: {"reproduced": sum(c.ok for c in v), "total": len(v), "checks": [c.as_dict() for c in v]}
                     for k, v in read.items()},
        "ride": comparison,
        "design": results.design,
        "section_seconds": results.seconds,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary
