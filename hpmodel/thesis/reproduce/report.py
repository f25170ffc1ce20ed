"""The report writer: ``report.html``, ``report.md``, one CSV per group of checks, and ``summary.json``.

``report.html`` is one self-contained page (its figures embedded as data URIs, its style inline, no
script, nothing fetched): the headline ("N of M thesis values reproduced"), a table of the sections
with their counts and times, then each section: its groups of checks (thesis value, published model,
derived model, tolerance, verdict), each group's misses explained beside it by the sections' notes
(:class:`~hpmodel.thesis.reproduce.common.Note`), its figures, and the findings beyond the thesis (ride and
roll, ride-roll design, physical limits) as their own sections; last, the errata entries the notes cite.
Those come from the installed package (:func:`hpmodel.errata.report`, the data ``docs/errata.md`` is
generated from) and are linked within the page, so the links hold for an installed package, where no
``docs/`` exists. ``report.md`` is the same document as text, rendered from the same blocks
(:func:`_blocks`), the figures named.
"""

from __future__ import annotations

import base64
import html
import json
import re
from pathlib import Path

from hpmodel import design, files, ride
from hpmodel.thesis import errata
from hpmodel.thesis.reproduce.common import NOTE_KINDS, Check, Note, Results, shown, write_csv
from hpmodel.thesis.reproduce.section_4_3 import READINGS

__all__ = ["EXTRAS", "FIGURE_KEY", "findings", "headline", "STYLE", "TITLES", "write"]

#: each section's title (the sections of :data:`hpmodel.thesis.reproduce.SECTIONS`)
TITLES = {
    "chapter3": "Chapter 3: statics, damping and valves (Tables 3.3-3.6, Figs 3.2-3.15)",
    "chapter4": "Chapter 4: time responses (section 4.3, Figs 4.3-4.9)",
    "transmissibility": "Section 4.5: transmissibility (Tables 4.1-4.4, Figs 4.10-4.15)",
    "ride": "Beyond the thesis: ride and roll",
    "design": "Beyond the thesis: ride-roll design",
    "circuits": "Beyond the thesis: circuits as data",
    "gas": "Beyond the thesis: gas thermodynamics",
    "vehicle": "Beyond the thesis: the full vehicle",
    "limits": "Beyond the thesis: physical limits",
}

#: what every figure shows (drawn by :func:`hpmodel.thesis.reproduce.common._draw`)
FIGURE_KEY = (
    "Published model solid, derived dashed, one colour per configuration or case; curves that "
    "coincide on the figure are drawn once, their legend entry naming them all; the thesis' values "
    "of the plotted quantity as black-edged diamonds in their curve's colour, a peak frequency the "
    "thesis gives alone as a triangle on the axis; a panel's title names a curve our model has no "
    "result for."
)


class _Em(str):
    """A table cell to stand out: a miss ("no"), a point outside physics ("outside")."""


class _Ref(str):
    """A cell or word linking to ``anchor`` in the page (plain text in report.md)."""

    def __new__(cls, text: str, anchor: str):
        ref = super().__new__(cls, text)
        ref.anchor = anchor
        return ref


def _anchor(text: str) -> str:
    return re.sub(r"[^a-z0-9.]+", "-", text.lower()).strip("-")


def _counts(group: list[Check]) -> tuple[int, int]:
    return sum(c.ok for c in group), len(group)


def _section_counts(results: Results, sections: tuple) -> dict:
    """Thesis values reproduced per section: {section: {"reproduced", "total"}} (zero for the sections beyond
    the thesis)."""
    out = {}
    for name in sections:
        counts = [_counts(results.checks[g]) for g in results.parts[name]["groups"]]
        out[name] = {"reproduced": sum(r for r, _ in counts), "total": sum(t for _, t in counts)}
    return out


def findings(summary: dict, name: str) -> str:
    """What section ``name`` beyond the thesis found, in a few words, from the ``summary`` of
    :func:`write` (the report's section table, the terminal); "" for the others."""
    limits, rides, designs = summary["physical_limits"], summary["ride"], summary["design"]
    if name == "limits" and limits:
        return (
            f"{sum(not r['physical_point'] for r in limits)} of {len(limits)} operating points of the "
            "thesis' set outside physics"
        )
    if name == "ride" and rides:
        return f"{sum(r['success'] for r in rides)} of {len(rides)} configurations and valves run"
    if name == "design" and designs:
        return f"{len(designs)} designs on the ride-roll plane"
    if name == "gas" and summary["gas"]:
        slow, body = summary["gas"][:2]  # UC's vertical rate at a slow load and at the body's frequencies
        return (
            f"the thermal gas's vertical rate {slow['thermal'] / slow['thesis'] - 1:+.0%} (slow) and "
            f"{body['thermal'] / body['thesis'] - 1:+.0%} (1 Hz) of the thesis'"
        )
    if name == "vehicle" and summary["full_vehicle"]:
        spread = {r["circuit"]: r["wheel_load_spread_ratio"] for r in summary["full_vehicle"]}
        agree = summary["full_vehicle_checks"]
        return (
            f"{sum(r['agree'] for r in agree)} of {len(agree)} closed forms; twist-ditch wheel-load spread "
            f"{min(spread.values()):.2f} ({min(spread, key=spread.get)}) to {max(spread.values()):.2f}"
        )
    checked = [r for r in summary["circuits"] if r["closed_form"] is not None]
    if name == "circuits" and checked:
        return f"{sum(r['agree'] for r in checked)} of {len(checked)} circuit values equal their references"
    return ""


def _why(results: Results, groups: list[str]) -> dict[str, int]:
    """The misses of ``groups`` by the kind of the first note that covers each ("unexplained" for none)."""
    kinds: dict[str, int] = {}
    for g in groups:
        for c in results.checks[g]:
            if not c.ok:
                kind = next((n.kind for n in results.notes.get(g, []) if n.covers(c)), "unexplained")
                kinds[kind] = kinds.get(kind, 0) + 1
    return {k: kinds[k] for k in (*NOTE_KINDS, "unexplained") if k in kinds}


def _group(name: str, group: list[Check], notes: list[Note]) -> list:
    """One group of checks: a heading with its count, the notes on its misses (tagged a, b, ...), the table
    whose misses name their notes."""
    anchor = _anchor(name)
    ok, total = _counts(group)
    blocks = [("heading", 3, f"{name}: {ok} of {total} reproduced", anchor)]
    covered = [(n, rows) for n in notes if (rows := [c for c in group if not c.ok and n.covers(c)])]
    covered = [(chr(ord("a") + i), n, rows) for i, (n, rows) in enumerate(covered)]
    if covered:
        blocks.append(("notes", anchor, covered))
    rows = [
        [
            c.item,
            c.source,
            f"{c.thesis:.6g} {c.unit}".strip(),
            shown(c.published),
            shown(c.derived),
            f"{c.tolerance:.3g}",
            "yes" if c.ok else _Em("no"),
            tuple(_Ref(tag, f"{anchor}-{tag}") for tag, n, _ in covered if not c.ok and n.covers(c)),
        ]
        for c in group
    ]
    blocks.append(
        ("table", ["item", "source", "thesis", "published", "derived", "tolerance", "reproduced", "why"], rows)
    )
    return blocks


def _identified(results: Results) -> list:
    """The identifications of chapter 3: the pipe length (Table 3.5), the valve settings (Table 3.6)."""
    pipe, valve = results.identified.get("pipe.length"), results.identified.get("interconnection valve", {})
    items = []
    if pipe:
        items.append(
            f"pipe length L = {pipe['pipe_length_m']:.4f} m (standard error {pipe['standard_error_m']:.2g} m, "
            f"residual norm {pipe['residual_norm']:.3g}) from every cell of Table 3.5, published model"
        )
    for name, fit in valve.items():
        est = ", ".join(
            f"{k} = {x:.4g} (SE {fit['standard_errors'][k] or float('nan'):.2g})" for k, x in fit["estimates"].items()
        )
        items.append(
            f"normally-open valve, {name}: {est}; residual norm {fit['residual_norm']:.3g} "
            f"over the {name} cells of Table 3.6 (published model, closing at 0.08 m/s)"
        )
    return [("heading", 3, "Identified", "identified"), ("list", items)] if items else []


def _readings(results: Results) -> list:
    """Chapter 4's readings: a count per reading, then each reading's values (its misses in plain 'no':
    the groups above mark the default reading's)."""
    read = results.readings
    if not read:
        return []
    changes = {
        k: ", ".join(
            [f"{a} = {b}" for a, b in READINGS[k][0].items()] + [f"{a} = {b:.6g}" for a, b in READINGS[k][1].items()]
        )
        or "-"
        for k in read
    }
    blocks = [
        ("heading", 3, "Chapter 4 readings", "chapter-4-readings"),
        (
            "text",
            "Section 4.3.1 and section 4.3.2's out-of-phase bump (no valves) under each reading of what "
            "chapter 4 leaves unstated (hpmodel.identification.identify_chapter4 for the identified arm).",
        ),
        (
            "table",
            ["reading", "changes", "reproduced (published)"],
            [[k, changes[k], "{} of {}".format(*_counts(v))] for k, v in read.items()],
        ),
    ]
    for k, group in read.items():
        blocks += [
            ("heading", 4, f"Reading: {k}", _anchor(f"reading {k}")),
            (
                "table",
                ["item", "source", "thesis", "published", "derived", "reproduced"],
                [
                    [
                        c.item,
                        c.source,
                        f"{c.thesis:.6g} {c.unit}".strip(),
                        shown(c.published),
                        shown(c.derived),
                        "yes" if c.ok else "no",
                    ]
                    for c in group
                ],
            ),
        ]
    return blocks


def _ride(results: Results) -> list:
    """The section "Beyond the thesis: ride and roll" (:func:`hpmodel.ride.compare`)."""
    rows = results.ride
    if not rows:
        return []
    road_class, speed, duration, seed = ride.ROAD
    keys = (
        "road.weighted_rms_vertical_m_per_s2",
        "spectral.weighted_rms_vertical_m_per_s2",
        "road.weighted_rms_roll_rad_per_s2",
        "road.working_space_3sigma_over_clearance",
        "road.dynamic_tyre_load_ratio",
        "manoeuvre.peak_roll_rad",
        "manoeuvre.peak_load_transfer_ratio",
        "roll_gradient_rad_per_m_per_s2",
    )
    return [
        (
            "text",
            f"Derived model with the physical limits, ISO 8608 class {road_class} road at {speed:g} m/s for "
            f"{duration:g} s (seed {seed}) and a {ride.MANOEUVRE.label}; ISO 2631-1 weighted sprung "
            "accelerations (Wk vertical, We roll), working space, dynamic tyre load (ride.csv has every "
            "metric, and the spectral answer's of each: hpmodel.spectral, the statistically linearised vehicle on "
            "the road's spectrum, beside the one run; docs/ride-roll.md compares it with the mean of several).",
        ),
        (
            "table",
            [
                "config",
                "valves",
                "Wk RMS [m/s^2]",
                "Wk RMS, spectral [m/s^2]",
                "We RMS [rad/s^2]",
                "3 sigma stroke / clearance",
                "dynamic tyre load",
                "peak roll, manoeuvre [rad]",
                "load transfer, manoeuvre",
                "roll gradient [rad per m/s^2]",
                "limits",
            ],
            [
                [r["config"], r["valve"], *(shown(r.get(k)) for k in keys), "; ".join(r["limits"]) or "none"]
                if r["success"]
                else [r["config"], r["valve"], _Em(f"failed: {r['message']}")]
                for r in rows
            ],
        ),
        *_spectral_check(results.spectral),
    ]


def _spectral_check(rows: list[dict]) -> list:
    """The spectral answer against the time domain's mean over classes and speeds (``--full``), if it ran."""
    if not rows:
        return []
    heads = {"weighted_rms_vertical_m_per_s2": "Wk RMS", "weighted_rms_roll_rad_per_s2": "We RMS"}
    heads.update({"working_space_rms_m": "working space RMS", "dynamic_tyre_load_ratio": "dynamic tyre load"})
    return [
        (
            "text",
            "The spectral answer against the mean of time-domain runs (hpmodel.spectral.check: 2 roads of 20 s "
            "each; spectral_check.csv has both values and the runs' standard errors): the relative difference of "
            "each metric, the statistical linearisation's error and what the runs reach that a linear answer "
            "cannot (outside its assumptions).",
        ),
        (
            "table",
            ["config", "valves", "class", "speed [m/s]", *(f"{h}, difference" for h in heads.values()), "outside"],
            [
                [r["config"], r["valve"], r["road_class"], shown(r["speed_m_per_s"])]
                + (
                    [f"{100 * r[f'difference.{k}']:+.1f} %" for k in heads] + [str(r["outside_assumptions"])]
                    if "message" not in r
                    else [_Em(f"failed: {r['message']}")]
                )
                for r in rows
            ],
        ),
    ]


def _design(results: Results) -> list:
    """The section "Beyond the thesis: ride-roll design" (:func:`hpmodel.design.fronts`)."""
    rows = results.design
    if not rows:
        return []
    cell = lambda x: "-" if x is None else f"{x:.4g}"  # noqa: E731
    road_class, speed, duration, seed = design.FRONT_ROAD
    return [
        (
            "text",
            f"Derived model, thesis' assumption set, ISO 8608 class {road_class} at {speed:g} m/s for "
            f"{duration:g} s (seed {seed}); roll: the 3 m/s^2 step. Each configuration's thesis design and, "
            f"with --full, the least Wk-weighted RMS over {', '.join(design.FRONT_VARIABLES['damping'])} "
            "(the area ratio with the damping valve) under 1, 1.1 and 1.25 times that design's peak roll "
            "(design_fronts.csv, design_fronts.png). Rows of method spectral: the optimum by the spectral ride "
            "metrics (hpmodel.spectral, exact Hessian), its Wk RMS the spectral one and, beside it, the road run's "
            "at that optimum (re-simulated, the judge); their thesis-design row is the spectral answer at the "
            "thesis design.",
        ),
        (
            "table",
            [
                "config",
                "valve",
                "method",
                "point",
                "roll limit [rad]",
                "peak roll [rad]",
                "Wk RMS [m/s^2]",
                "re-simulated Wk RMS [m/s^2]",
                "orifice area [m^2]",
                "area ratio",
                "status",
            ],
            [
                [
                    r["config"],
                    r["valve"],
                    r.get("method", "time"),
                    r["kind"],
                    cell(r.get("roll_limit_rad")),
                    cell(r.get("peak_roll_rad")),
                    cell(r.get("weighted_rms_vertical_m_per_s2")),
                    cell(r.get("judged_weighted_rms_vertical_m_per_s2")),
                    cell(r.get("strut.orifice_area")),
                    cell(r.get("valve.area_ratio")),
                    r["status"],
                ]
                for r in rows
            ],
        ),
    ]


def _limits(results: Results) -> list:
    """The section "Beyond the thesis: physical limits" (:func:`hpmodel.thesis.reproduce.limits.physical_limits`)."""
    rows = results.limits
    if not rows:
        return []
    value = lambda x: "" if x is None else shown(x)  # noqa: E731
    return [
        (
            "text",
            "The values above are reproduced under the thesis' assumption set: oil without a pressure "
            "floor, struts without stops, tyres that never leave the road. Here, for the derived model, "
            "whether that set's operating point is physical (no chamber below the vapour pressure, no stop "
            "reached, no tyre pulling the road), and the physical model's value beside it (chambers held "
            "at the vapour pressure; end stops and tyre lift-off in the time domain). An onset has no "
            "thesis-set value; a transmissibility curve whose steady state reaches no limit is its own "
            "physical curve.",
        ),
        (
            "table",
            ["item", "source", "thesis set", "physical", "unit", "limits reached", "physical point"],
            [
                [
                    r["item"],
                    r["source"],
                    value(r["thesis_set"]),
                    value(r["physical"]),
                    r["unit"],
                    r["limits_reached"],
                    "yes" if r["physical_point"] else _Em("outside"),
                ]
                for r in rows
            ],
        ),
    ]


def _circuits(results: Results) -> list:
    """The section "Beyond the thesis: circuits as data" (:mod:`hpmodel.thesis.reproduce.circuits`)."""
    rows = results.circuits
    if not rows:
        return []
    checked = [r for r in rows if r["closed_form"] is not None]
    beside = [r for r in rows if r["closed_form"] is None]
    return [
        (
            "text",
            "Every configuration is a circuit file (hpmodel/circuits/*.toml, docs/circuits.md) derived by one "
            "mechanism (derive/network.py). The thesis' configurations through their files give the rates "
            "of the thesis' closed forms (derived model, at rest); the thesis' valves as branches of a file (UC-DV, "
            "IC-I-NOV: `hpmodel circuit export UC --valve damping`) give the damping forces of the thesis' valve "
            "path, which solves the valves at run time; IC-I-ACC, a circuit beyond the thesis "
            "(IC-I with a 1 L accumulator on each cross line behind an orifice), gives its own closed "
            "form's, and its roll damping and peak roll are set beside IC-I's (thesis' assumption set: oil without "
            "a pressure floor, struts without stops; docs/circuits.md gives the physical model's).",
        ),
        (
            "table",
            ["item", "reference", "circuit", "unit", "relative difference", "equal", "source"],
            [
                [
                    r["item"],
                    shown(r["closed_form"]),
                    shown(r["circuit"]),
                    r["unit"],
                    f"{r['relative_difference']:.1e}",
                    "yes" if r["agree"] else _Em("no"),
                    r["source"],
                ]
                for r in checked
            ],
        ),
        (
            "table",
            ["item", "IC-I-ACC", "IC-I", "unit"],
            [[r["item"], shown(r["circuit"]), shown(r["IC-I"]), r["unit"]] for r in beside],
        ),
    ]


def _gas(results: Results) -> list:
    """The section "Beyond the thesis: gas thermodynamics" (:mod:`hpmodel.thesis.reproduce.gas`)."""
    rows = results.gas
    if not rows:
        return []
    return [
        (
            "text",
            "The thesis' gas is polytropic (eq 2.10, n = 1.38): one rate at every frequency. The thermal gas (`--gas "
            "thermal`, ideal nitrogen; `thermal-real`, Benedict-Webb-Rubin nitrogen) adds the energy equation with "
            "heat transfer to the wall (thermal time constant gas.thermal_time_constant, 7 s by default, an "
            "estimate): isothermal when slow, adiabatic when fast, and a loss between. Rates of the gas alone, from "
            "its periodic steady state (`hpmodel static --gas thermal --frequencies`), 5 mm stroke (UC) or its "
            "roll angle (IC-I); docs/gas.md.",
        ),
        (
            "table",
            ["item", "thesis", "thermal", "thermal-real", "unit", "thesis' source"],
            [
                [r["item"], shown(r["thesis"]), shown(r["thermal"]), shown(r["thermal-real"]), r["unit"], r["source"]]
                for r in rows
            ],
        ),
    ]


def _full_vehicle(results: Results) -> list:
    """The section "Beyond the thesis: the full vehicle" (:mod:`hpmodel.thesis.reproduce.full_vehicle`)."""
    rows, checks = results.full_vehicle, results.full_vehicle_checks
    if not rows:
        return []
    limited = [r for r in rows if r["limits"]]
    return [
        (
            "text",
            "The thesis' axle under both ends of a two-axle coach (Table 3.1's masses and counts split over two "
            "axles, a 6 m wheelbase, the cg mid-wheelbase: axles.*, estimates; docs/full-vehicle.md), the 7-DOF "
            "vehicle derived by Lagrange. Modal stiffness of the suspension (`hpmodel modes --compare`) against "
            "Table 3.3's axle:",
        ),
        (
            "table",
            ["item", "ours", "reference", "unit", "reference's source", "agree"],
            [
                [
                    r["item"],
                    shown(r["ours"]),
                    shown(r["reference"]),
                    r["unit"],
                    r["source"],
                    "yes" if r["agree"] else _Em("no"),
                ]
                for r in checks
            ],
        ),
        (
            "text",
            "Each four-wheel preset: stiffness of the suspension [MN/m, MN m/rad], the equivalent damping ratio of "
            "its orifices at 0.1 m/s, peak roll in section 4.2's 3 m/s^2 lateral step, pitch gradient under a 3 "
            "m/s^2 braking step, the largest spread of the four wheel loads over their mean static load in a 5 cm "
            "twist ditch, and the ISO 2631-1 weighted RMS on a class-C road at 25 m/s (12 s) beside the spectral "
            "answer's on that class and speed (hpmodel ride --spectral; its error against 4 roads per preset in "
            "docs/ride-roll.md; marked where 3 sigma of a stroke or tyre force reaches a limit).",
        ),
        (
            "table",
            [
                "circuit",
                "bounce",
                "pitch",
                "roll",
                "warp",
                "damping (roll)",
                "peak roll [rad]",
                "pitch gradient [rad per m/s^2]",
                "wheel-load spread",
                "Wk vertical [m/s^2]",
                "Wk spectral [m/s^2]",
                "limits",
            ],
            [
                [
                    r["circuit"],
                    *(shown(r[f"{m}_stiffness"] / 1e6) for m in ("bounce", "pitch", "roll", "warp")),
                    shown(r["roll_damping_ratio"]),
                    shown(r["peak_roll_rad"]),
                    shown(r["pitch_gradient_rad_per_m_per_s2"]),
                    shown(r["wheel_load_spread_ratio"]),
                    shown(r["weighted_rms_vertical_m_per_s2"]),
                    _Em(f"{shown(r['spectral_weighted_rms_vertical_m_per_s2'])} (outside its assumptions)")
                    if r["spectral_warnings"]
                    else shown(r["spectral_weighted_rms_vertical_m_per_s2"]),
                    _Em(f"{len(r['limits'])} reached") if r["limits"] else "none",
                ]
                for r in rows
            ],
        ),
        (
            "text",
            "The warp-free circuit against full-UC at equal roll gradient: full-UC's two bars stiffened until its "
            "steady roll per unit lateral acceleration is the warp-free circuit's (bisection), beside full-UC with "
            "Table 3.3's bars; the twist ditch and the class-C road as above.",
        ),
        (
            "table",
            [
                "design",
                "bar [N m/rad per pair]",
                "roll gradient",
                "pitch gradient",
                "warp [N/m]",
                "wheel-load spread",
                "Wk vertical [m/s^2]",
                "limits",
            ],
            [
                [
                    r["design"],
                    shown(r["roll_bar_nm_per_rad"]),
                    shown(r["roll_gradient_rad_per_m_per_s2"]),
                    shown(r["pitch_gradient_rad_per_m_per_s2"]),
                    shown(r["warp_stiffness_n_per_m"]),
                    shown(r["wheel_load_spread_ratio"]),
                    shown(r["weighted_rms_vertical_m_per_s2"]),
                    _Em(f"{len(r['limits'])} reached") if r["limits"] else "none",
                ]
                for r in results.full_vehicle_study
            ],
        ),
        (
            "text",
            "Physical limits the runs reached (each run's warnings): "
            + ("; ".join(f"{r['circuit']}: {', '.join(r['limits'])}" for r in limited) if limited else "none")
            + ".",
        ),
    ]


#: what each section adds after its groups of checks
EXTRAS = {
    "chapter3": _identified,
    "chapter4": _readings,
    "ride": _ride,
    "design": _design,
    "circuits": _circuits,
    "gas": _gas,
    "vehicle": _full_vehicle,
    "limits": _limits,
}


def headline(summary: dict) -> str:
    """The report's first line: "N of M thesis values reproduced" (or that the sections run hold none)."""
    if not summary["total"]:
        return "No thesis values in the sections run (beyond the thesis)"
    return f"{summary['reproduced']} of {summary['total']} thesis values reproduced"


def _blocks(results: Results, sections: tuple, summary: dict) -> list:
    """The report as blocks, rendered by :func:`_markdown` and :func:`_html`: ("heading", level, text,
    anchor), ("headline", text, detail), ("text", text), ("list", items), ("table", header, rows),
    ("notes", anchor, [(tag, note, rows covered)]), ("figures", names), ("errata", equations)."""
    counts, seconds = summary["section_counts"], summary["section_seconds"]
    why = {n: _why(results, results.parts[n]["groups"]) for n in sections}
    unexplained = sum(w.get("unexplained", 0) for w in why.values())
    reasons = lambda w: ", ".join(f"{k} {v}" for k, v in w.items())  # noqa: E731
    explained = (
        f"{unexplained} misses have no explanation yet; the others are explained"
        if unexplained
        else "Every miss is explained"
    )
    detail = (
        (
            "by the published model (the thesis' printed equations), each within its tolerance, under the "
            "thesis' assumption set; the derived model (from the stated assumptions) beside it, the errata "
            "saying why the two differ. Values our models cannot give (a run that cannot be integrated, an "
            f"event never reached): {summary['gaps']}, shown as 'never'. {explained} beside its group. "
            "report.html and report.md hold the same; every value is also in summary.json and the CSVs "
            "beside them."
        )
        if summary["total"]
        else ""
    )
    blocks = [
        ("heading", 1, "hpmodel reproduction report", "top"),
        ("headline", headline(summary), detail),
        (
            "table",
            ["section", "thesis values reproduced", "misses by reason", "time [s]", "beyond the thesis"],
            [
                [
                    _Ref(TITLES[n], n),
                    "{reproduced} of {total}".format(**counts[n]) if counts[n]["total"] else "-",
                    reasons(why[n]),
                    f"{seconds[n]:.1f}",
                    findings(summary, n),
                ]
                for n in sections
            ]
            + [
                [
                    "total",
                    "{} of {}".format(summary["reproduced"], summary["total"]),
                    reasons(_why(results, list(results.checks))),
                    f"{sum(seconds.values()):.1f}",
                    "",
                ]
            ]
            * (len(sections) > 1),
        ),
    ]
    for name in sections:
        part = results.parts[name]
        blocks.append(("heading", 2, TITLES[name], name))
        for g in part["groups"]:
            blocks += _group(g, results.checks[g], results.notes.get(g, []))
        blocks += EXTRAS.get(name, lambda _: [])(results)
        if part["figures"]:
            blocks += [("heading", 3, "Figures", f"{name}-figures"), ("text", FIGURE_KEY), ("figures", part["figures"])]
    cited = [eq for kind, *rest in blocks if kind == "notes" for _, note, _ in rest[1] for eq in note.equations]
    if cited:
        blocks += [
            ("heading", 2, "Errata cited", "errata"),
            (
                "text",
                "The printed equations the notes above rest on, against the derivation (the data "
                "docs/errata.md is generated from; `hpmodel errata --json` gives every entry).",
            ),
            ("errata", list(dict.fromkeys(cited))),
        ]
    return blocks


def _errata_entries(equations: list[str]) -> dict[str, list[dict]]:
    entries = errata.report()["entries"]
    return {eq: [e for e in entries if e["equation"] == eq] for eq in equations}


def _entry_text(e: dict) -> str:
    """One errata entry in a line: what, verdict, the evidence."""
    evidence = e["evidence"]
    parts = [f"{e['lhs']}, {e['configs']}: {e['verdict']}"]
    if e.get("relative_difference") is not None:
        parts.append(f"relative difference at the thesis' state {e['relative_difference']:.3g}")
    dims = evidence["dimensions"]
    parts.append("dimensions consistent" if dims["consistent"] else f"dimensions: {dims['detail']}")
    if "power_balance" in evidence:
        parts.append("power balance holds" if evidence["power_balance"]["holds"] else "power balance fails")
    parts += [f"transcription fix: {fix}" for fix in e.get("fixes", [])]
    return "; ".join(parts)


def _note_head(tag: str, note: Note, rows: list[Check]) -> str:
    return f"({tag}) {note.kind.capitalize()}, {len(rows)} {'row' if len(rows) == 1 else 'rows'}: "


def _markdown(blocks: list) -> str:
    """``report.md``: the blocks as Markdown, misses in bold, notes before their tables."""

    def cell(c) -> str:
        text = (", ".join(c) if isinstance(c, tuple) else str(c)).replace("|", "/")
        return f"**{text}**" if isinstance(c, _Em) else text

    lines = []
    for kind, *rest in blocks:
        if kind == "heading":
            level, text, _ = rest
            lines += ["#" * level + " " + text, ""]
        elif kind == "headline":
            lines += [f"**{rest[0]}**" + (f", {rest[1]}" if rest[1] else ""), ""]
        elif kind == "text":
            lines += [rest[0], ""]
        elif kind == "list":
            lines += [f"- {item}" for item in rest[0]] + [""]
        elif kind == "table":
            header, rows = rest
            lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
            lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows] + [""]
        elif kind == "notes":
            lines += ["Why not reproduced:", ""]
            lines += [
                f"- {_note_head(tag, note, rows)}{note.text}"
                + (
                    f" Errata: {', '.join('eq ' + eq for eq in note.equations)} (Errata cited, below)."
                    if note.equations
                    else ""
                )
                for tag, note, rows in rest[1]
            ] + [""]
        elif kind == "figures":
            lines += [f"- {n}.png (data: {n}.csv)" for n in rest[0]] + [""]
        elif kind == "errata":
            for eq, entries in _errata_entries(rest[0]).items():
                lines += (
                    [f"### eq {eq}", ""]
                    + [f"- {_entry_text(e)}; printed minus derived: `{e['difference']}`" for e in entries]
                    + [""]
                )
    return "\n".join(lines)


#: the page's style (no external sheet, no script)
STYLE = """
body { font: 15px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1400px; padding: 1em 2em; color: #222; }
h1 { margin: 0.2em 0; font-size: 1.6em; }
.headline { font-size: 2.4em; font-weight: 700; margin: 0.2em 0 0.1em; }
.detail { color: #555; max-width: 70em; margin-top: 0; }
h2 { border-bottom: 2px solid #ccc; margin-top: 2.2em; padding-bottom: 0.2em; }
h3 { margin: 1.6em 0 0.5em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.88em; }
th, td { border: 1px solid #ddd; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; }
tr.miss td { background: #fdecea; }
td strong { color: #b3261e; }
.notes { border-left: 4px solid #b3261e; background: #fff8f6; padding: 0.4em 1em; margin: 0.5em 0; max-width: 70em; }
.notes p { margin: 0.4em 0; }
.kind { font-weight: 700; }
.eqs { color: #555; }
figure { margin: 1em 0 2em; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { color: #555; font-size: 0.9em; }
code { font-size: 0.85em; word-break: break-all; }
"""


def _html(blocks: list, out: Path) -> str:
    """``report.html``: the blocks as one page, the figures of ``out`` embedded as data URIs."""
    esc = html.escape

    def cell(c) -> str:
        if isinstance(c, tuple):  # the "why" column: the notes' tags, each a link
            return ", ".join(cell(r) for r in c)
        if isinstance(c, _Em):
            return f"<strong>{esc(c)}</strong>"
        if isinstance(c, _Ref):
            return f'<a href="#{c.anchor}">{esc(c)}</a>'
        return esc(str(c))

    body = []
    for kind, *rest in blocks:
        if kind == "heading":
            level, text, anchor = rest
            body.append(f'<h{level} id="{anchor}">{esc(text)}</h{level}>')
        elif kind == "headline":
            body += [f'<p class="headline">{esc(rest[0])}</p>', f'<p class="detail">{esc(rest[1])}</p>']
        elif kind == "text":
            body.append(f"<p>{esc(rest[0])}</p>")
        elif kind == "list":
            body.append("<ul>" + "".join(f"<li>{esc(item)}</li>" for item in rest[0]) + "</ul>")
        elif kind == "table":
            header, rows = rest
            lines = ["<table>", "<tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>"]
            for row in rows:
                miss = ' class="miss"' if any(isinstance(c, _Em) for c in row) else ""
                lines.append(f"<tr{miss}>" + "".join(f"<td>{cell(c)}</td>" for c in row) + "</tr>")
            body.append("\n".join(lines + ["</table>"]))
        elif kind == "notes":
            anchor, covered = rest
            notes = []
            for tag, note, rows in covered:
                eqs = ", ".join(f'<a href="#eq-{eq}">eq {eq}</a>' for eq in note.equations)
                notes.append(
                    f'<p id="{anchor}-{tag}" title="{esc(NOTE_KINDS[note.kind])}">'
                    f'<span class="kind">{esc(_note_head(tag, note, rows))}</span>{esc(note.text)}'
                    + (f' <span class="eqs">Errata: {eqs}.</span>' if eqs else "")
                    + "</p>"
                )
            body.append('<div class="notes">' + "".join(notes) + "</div>")
        elif kind == "figures":
            for name in rest[0]:
                data = base64.b64encode((out / f"{name}.png").read_bytes()).decode("ascii")
                body.append(
                    f'<figure><img src="data:image/png;base64,{data}" alt="{esc(name)}">'
                    f'<figcaption>{esc(name)}.png, data: <a href="{esc(name)}.csv">{esc(name)}.csv</a>'
                    "</figcaption></figure>"
                )
        elif kind == "errata":
            for eq, entries in _errata_entries(rest[0]).items():
                body.append(
                    f'<h3 id="eq-{eq}">eq {eq}</h3><ul>'
                    + "".join(
                        f"<li>{esc(_entry_text(e))}; printed minus derived: <code>{esc(e['difference'])}</code></li>"
                        for e in entries
                    )
                    + "</ul>"
                )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>hpmodel reproduction report</title><style>{STYLE}</style></head><body>\n"
        + "\n".join(body)
        + "\n</body></html>\n"
    )


def write(out: Path, results: Results, sections: tuple) -> dict:
    """Write the CSVs, ``report.html``, ``report.md`` and ``summary.json`` of ``results`` below ``out``;
    return the summary."""
    checks, read, comparison, limits = results.checks, results.readings, results.ride, results.limits
    if limits:
        write_csv(out / "physical_limits.csv", list(limits[0]), [list(r.values()) for r in limits])
    for name, group in checks.items():
        stem = name.lower().replace(" ", "_").replace(".", "_").replace("(", "").replace(")", "").replace(",", "")
        write_csv(out / f"{stem}.csv", list(group[0].as_dict()), [list(c.as_dict().values()) for c in group])
    if comparison:
        columns = sorted({k for r in comparison for k in r}, key=lambda k: (k not in ("config", "valve"), k))
        write_csv(
            out / "ride.csv",
            columns,
            [[r.get(k) if k != "limits" else "; ".join(r.get(k, [])) for k in columns] for r in comparison],
        )
    for name, rows in (
        ("design_fronts", results.design),
        ("circuits", results.circuits),
        ("gas", results.gas),
        (
            "full_vehicle",
            [
                {**r, "limits": "; ".join(r["limits"]), "spectral_warnings": "; ".join(r["spectral_warnings"])}
                for r in results.full_vehicle
            ],
        ),
        ("full_vehicle_checks", results.full_vehicle_checks),
        ("full_vehicle_study", [{**r, "limits": "; ".join(r["limits"])} for r in results.full_vehicle_study]),
        ("spectral_check", results.spectral),
    ):
        if not rows:
            continue
        columns = list(dict.fromkeys(k for r in rows for k in r))
        write_csv(out / f"{name}.csv", columns, [[r.get(k) for k in columns] for r in rows])
    if read:
        rows = [[reading, *c.as_dict().values()] for reading, group in read.items() for c in group]
        write_csv(out / "chapter_4_readings.csv", ["reading", *Check("", "", 0.0, None, None, 0.0).as_dict()], rows)
    summary = {
        "out": str(out),
        "report": str(out / "report.html"),
        "sections": list(sections),
        "checks": {k: [c.as_dict() for c in v] for k, v in checks.items()},
        "reproduced": sum(c.ok for v in checks.values() for c in v),
        "total": sum(len(v) for v in checks.values()),
        "gaps": _gaps(checks),
        "section_counts": _section_counts(results, sections),
        "notes": {g: [n.as_dict(checks[g]) for n in notes] for g, notes in results.notes.items()},
        "figures": results.figures,
        "identified": results.identified,
        "physical_limits": limits,
        "readings": {
            k: {"reproduced": sum(c.ok for c in v), "total": len(v), "checks": [c.as_dict() for c in v]}
            for k, v in read.items()
        },
        "ride": comparison,
        "spectral_check": results.spectral,
        "design": results.design,
        "circuits": results.circuits,
        "gas": results.gas,
        "full_vehicle": results.full_vehicle,
        "full_vehicle_checks": results.full_vehicle_checks,
        "full_vehicle_study": results.full_vehicle_study,
        "section_seconds": results.seconds,
    }
    blocks = _blocks(results, sections, summary)
    files.atomic_write(out / "report.md", lambda fh: fh.write(_markdown(blocks)))
    files.atomic_write(out / "report.html", lambda fh: fh.write(_html(blocks, out)))
    files.atomic_write(out / "summary.json", lambda fh: fh.write(json.dumps(summary, indent=1)))
    return summary


def _gaps(checks: dict[str, list[Check]]) -> int:
    """Values our models could not compute (a run that cannot be integrated): shown as 'never', counted."""
    return sum((c.published is None) + (c.derived is None) for group in checks.values() for c in group)
