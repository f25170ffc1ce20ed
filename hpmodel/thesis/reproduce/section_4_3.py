"""Chapter 4 in the time domain: Figs 4.3-4.9 with the peaks and frequencies of section 4.3 (its peaks
drawn on them; and Fig 4.8 with compressible struts), and the readings of what chapter 4 leaves unstated."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from hpmodel import configs, simulation, vehicle
from hpmodel.model import MODELS
from hpmodel.params import Parameters
from hpmodel.thesis import chapter4, identification
from hpmodel.thesis import values as thesis
from hpmodel.thesis.reproduce.common import THESIS, Check, Note, Results, figure

__all__ = [
    "BUMPS",
    "compressible_figure",
    "FAILED",
    "READING",
    "READINGS",
    "readings",
    "run",
    "THESIS_VALUES",
    "TIME_FIGURES",
    "time_responses",
    "UC_FREQUENCY",
]

#: figure -> (excitation, series, axis label)
TIME_FIGURES = {
    "fig_4_3": ("lateral", "theta_s", "sprung roll angle [rad]"),
    "fig_4_4": ("lateral", "thetad_s", "sprung roll rate [rad/s]"),
    "fig_4_5": ("lateral", "theta_u", "unsprung roll angle [rad]"),
    "fig_4_6": ("in", "x_s", "sprung bounce [m]"),
    "fig_4_7": ("in", "xdd_s", "sprung vertical acceleration [m/s^2]"),
    "fig_4_8": ("out", "theta_s", "sprung roll angle [rad]"),
    "fig_4_9": ("out", "thetadd_s", "sprung roll acceleration [rad/s^2]"),
}
#: section 4.3's values of the figures' quantities: figure -> [(measure, {(configuration, damping valves?): value})]
#: (the roll frequencies are no plotted quantity)
THESIS_VALUES = {
    "fig_4_3": [("peak_roll_rad", {(n, False): v for n, v in thesis.SECTION_4_3_1["peak_roll_rad"].items()})],
    "fig_4_7": [(q, thesis.SECTION_4_3_2[q]) for q in ("second_acceleration_peak", "negative_acceleration_peak")],
    "fig_4_8": [("peak_roll_rad", thesis.SECTION_4_3_2["peak_roll_rad"])],
    "fig_4_9": [("peak_roll_acceleration", thesis.SECTION_4_3_2["peak_roll_acceleration"])],
}


def _reached(r: simulation.Result, key: str, value: float) -> tuple[float, float]:
    """Where series ``key`` of run ``r`` comes nearest, in magnitude, to ``value`` (our measure of it):
    the sample's time and sign."""
    i = int(np.argmin(np.abs(np.abs(r[key]) - value)))
    return float(r.time[i]), float(np.sign(r[key][i]))


def _thesis_points(fig: str, runs: dict, panels: dict[str, str]) -> dict:
    """:data:`THESIS_VALUES` of ``fig`` as points of its ``panels`` (valves -> panel): each value at the time
    where our run (published, else derived) reaches our measure of it, with its sign."""
    kind, key, _ = TIME_FIGURES[fig]
    points: dict = {}
    for quantity, values in THESIS_VALUES.get(fig, []):
        for (n, valve), value in values.items():
            v = "damping" if valve else "none"
            r = runs[(n, "published", v, kind)]
            r = runs[(n, "derived", v, kind)] if r is None else r
            if r is not None:
                t, sign = _reached(r, key, chapter4.measure(r, quantity))
                points.setdefault(panels[v], {}).setdefault(n, []).append((t, sign * value))
    return points


def time_responses(out: Path, p: Parameters) -> tuple[dict[str, list[Check]], list[str]]:
    """Figs 4.3-4.9 (a: no valves, b: damping valves, c: interconnection valves) and the values of
    section 4.3, its peaks drawn on the figures (:data:`THESIS_VALUES`)."""
    runs = {
        (n, m, v, k): chapter4.run(p, n, m, v, k)
        for n in configs.PRESETS
        for m in MODELS
        for v in chapter4.VALVES
        for k in chapter4.EXCITATIONS
        if v != "interconnection" or configs.get(n).interconnected
    }
    tol = thesis.TIME_REL_TOL
    step = [
        Check(
            f"peak sprung roll, {n}",
            "section 4.3.1",
            value,
            chapter4.measure(runs[(n, "published", "none", "lateral")], "peak_roll_rad"),
            chapter4.measure(runs[(n, "derived", "none", "lateral")], "peak_roll_rad"),
            tol * value,
            "rad",
        )
        for n, value in thesis.SECTION_4_3_1["peak_roll_rad"].items()
    ]
    frequency = {
        (n, m): chapter4.frequencies(p, n, m, THESIS, runs[(n, m, "none", "lateral")])
        for n in thesis.SECTION_4_3_1["roll_frequency_hz"]
        for m in MODELS
    }
    step += [
        Check(
            f"roll frequency ({label}), {n}",
            "section 4.3.1",
            value,
            frequency[(n, "published")][how],
            frequency[(n, "derived")][how],
            tol * value,
            "Hz",
        )
        for how, label in chapter4.FREQUENCY_READINGS
        for n, value in thesis.SECTION_4_3_1["roll_frequency_hz"].items()
    ]
    bumps = []
    for quantity, values in thesis.SECTION_4_3_2.items():
        kind = "out" if quantity.startswith("peak_roll") else "in"
        for (n, valve), value in values.items():
            phase = "in-phase" if kind == "in" else "out-of-phase"
            label = f"{quantity.replace('_', ' ')}, {n}{' with damping valves' if valve else ''}, {phase} bump"
            v = "damping" if valve else "none"
            bumps.append(
                Check(
                    label,
                    "section 4.3.2",
                    value,
                    chapter4.measure(runs[(n, "published", v, kind)], quantity),
                    chapter4.measure(runs[(n, "derived", v, kind)], quantity),
                    tol * value,
                )
            )
    names = []
    for fig, (kind, key, ylabel) in TIME_FIGURES.items():

        def series(n, m, v):
            r = runs[(n, m, v, kind)]
            return None if r is None else r[key]

        titles = {v: f"({letter}) {'no' if v == 'none' else v} valves" for letter, v in zip("abc", chapter4.VALVES)}
        panels = {
            titles[v]: {
                n: {m: series(n, m, v) for m in MODELS} for n in configs.PRESETS if (n, "derived", v, kind) in runs
            }
            for v in chapter4.VALVES
        }
        exc = chapter4.EXCITATIONS[kind].label
        drawn = " (thesis: section 4.3, at our peaks' times)" if fig in THESIS_VALUES else ""
        figure(
            out,
            fig,
            f"Fig {fig[4:].replace('_', '.')}: {ylabel.split(' [')[0]}, {exc}{drawn}",
            "time [s]",
            ylabel,
            chapter4.GRID,
            panels,
            scale=1.0,
            thesis=_thesis_points(fig, runs, titles),
        )
        names.append(fig)
    names.append(compressible_figure(out, p))
    return {"Section 4.3.1 (lateral step)": step, "Section 4.3.2 (bumps)": bumps}, names, runs


#: readings of chapter 4: the default (the thesis' set on the cg axis with N_u struts and tyres per side and
#: eq 2.5's gravity term) and those set beside it: name -> (assumptions changed, parameters changed)
READINGS = {
    "default": ({}, {}),
    "one strut per side": ({"count_struts": False}, {}),
    "no gravity term": ({"gravity_roll_moment": False}, {}),
    "one strut per side, no gravity term": ({"count_struts": False, "gravity_roll_moment": False}, {}),
    "one tyre per side": ({}, {"vehicle.tyres_per_side": 1}),
    "roll-centre axis": ({"roll_axis": "roll_centre"}, {}),
    "identified arm (cg axis)": ({}, identification.CHAPTER_4_IDENTIFIED),
}


def readings(p: Parameters, runs: dict | None = None) -> dict[str, list[Check]]:
    """The values of section 4.3.1 (peak roll, the roll frequency read three ways) and of section 4.3.2's
    out-of-phase bump without valves, under each of :data:`READINGS`; ``runs`` (keyed as
    :func:`time_responses` keys them) are chapter 4's runs under the default reading, not run again."""
    tol = thesis.TIME_REL_TOL
    out = {}
    for reading, (changes, values) in READINGS.items():
        a = dataclasses.replace(THESIS, **changes)
        q = p.replace(values)
        known = runs if runs is not None and not changes and not values else {}

        def run(n, m, kind):
            key = (n, m, "none", kind)
            return known[key] if key in known else chapter4.run(q, n, m, "none", kind, a)

        rows = []
        for n in configs.PRESETS:
            steps = {m: run(n, m, "lateral") for m in MODELS}
            peak = thesis.SECTION_4_3_1["peak_roll_rad"][n]
            rows.append(
                Check(
                    f"peak sprung roll, {n}",
                    "section 4.3.1",
                    peak,
                    chapter4.measure(steps["published"], "peak_roll_rad"),
                    chapter4.measure(steps["derived"], "peak_roll_rad"),
                    tol * peak,
                    "rad",
                )
            )
            freq = thesis.SECTION_4_3_1["roll_frequency_hz"][n]
            read = {m: chapter4.frequencies(q, n, m, a, steps[m]) for m in MODELS}
            rows += [
                Check(
                    f"roll frequency ({label}), {n}",
                    "section 4.3.1",
                    freq,
                    read["published"][how],
                    read["derived"][how],
                    tol * freq,
                    "Hz",
                )
                for how, label in chapter4.FREQUENCY_READINGS
            ]
        for quantity in ("peak_roll_rad", "peak_roll_acceleration"):
            for (n, valve), value in thesis.SECTION_4_3_2[quantity].items():
                if valve:
                    continue
                bump = {m: chapter4.measure(run(n, m, "out"), quantity) for m in MODELS}
                rows.append(
                    Check(
                        f"{quantity.replace('_', ' ')}, {n}, out-of-phase bump",
                        "section 4.3.2",
                        value,
                        bump["published"],
                        bump["derived"],
                        tol * value,
                    )
                )
        out[reading] = rows
    return out


def compressible_figure(out: Path, p: Parameters) -> str:
    """Fig 4.8 with compressible struts (derived model): incompressible, E = 7e8 and 7e7 Pa."""

    def roll(name, modulus):
        system = vehicle.VehicleSystem(
            configs.get(name),
            p if modulus is None else p.replace({"fluid.bulk_modulus": modulus, "fluid.entrained_air": 0.0}),
            "derived",
            assumptions=THESIS,
            compressible=modulus is not None,
        )
        r = simulation.simulate(system, chapter4.EXCITATIONS["out"], chapter4.DURATION, chapter4.STEP)
        return r["theta_s"] if r.success else None

    panels = {
        name: {
            label: {"published": None, "derived": roll(name, e)}
            for label, e in (("incompressible", None), ("E = 7e8 Pa", 7e8), ("E = 7e7 Pa", 7e7))
        }
        for name in ("IC-I", "IC-IIa")
    }
    figure(
        out,
        "fig_4_8_compressible",
        "Fig 4.8 with compressible struts (derived model, eqs 2.33-2.40)",
        "time [s]",
        "sprung roll angle [rad]",
        chapter4.GRID,
        panels,
        scale=1.0,
    )
    return "fig_4_8_compressible"


#: why section 4.3.1's values are missed
READING = Note(
    "unstated reading",
    "Chapter 4 leaves its vehicle partly unstated: whether its forces count the N_u = 2 struts "
    "and the tyres of each side, the roll axis (eq 2.5 rolls the body about a point h_2 below its cg, section 2.3 "
    "about the cg), the gravity term of eq 2.5 and the rise of the lateral step (eq 4.2). No reading tried meets "
    "these values: Chapter 4 readings (below) counts each over the same values, among them the arm h_2 "
    "identified from all of chapter 4 (hpmodel identify --table 4). Nor does the text say how it read the roll "
    "frequency: three readings are rows here.",
    ("2.5", "2.2", "2.4"),
)
#: the published configurations that cannot be integrated
FAILED = Note(
    "gap",
    "The published IC-IIa cannot be integrated: its printed strut forces supply power in roll (eqs 2.53, "
    "2.54: the power balance fails), and its right-hand side leaves its domain. The published IC-II does not "
    "integrate under the 3 m/s^2 step: about the rolled body its linearisation has an unstable mode, from the "
    "printed FDL's negative damping (eq 2.32).",
    ("2.53", "2.54", "2.32"),
    lambda c: c.published is None and "IC-II" in c.item,
)
#: UC's roll frequencies that neither model gives
UC_FREQUENCY = Note(
    "gap",
    "The published UC has no physical equilibrium rolled by 3 m/s^2 (its roll still grows at 5 s, Fig 4.3 "
    "(a)), so no linearisation there; in neither model does UC's step response oscillate about a level it "
    "reaches, so it has no frequency to read.",
    (),
    lambda c: c.item.endswith(", UC") and c.published is None,
)
#: why section 4.3.2's values are missed
BUMPS = Note(
    "open",
    "No reading of chapter 4 meets the bumps (Chapter 4 readings, below, counts the out-of-phase values "
    "under each): out of phase our UC and UC-RB roll less and the IC configurations' roll accelerations are "
    "larger, in phase our accelerations are smaller. The bump itself is a reading: eq 4.3 as a half sine of "
    "0.375 s (3 m at 8 m/s) from 0.5 s.",
)


def run(out: Path, p: Parameters, results: Results) -> None:
    """Section 4.3's values and Figs 4.3-4.9, the readings, and the notes on the misses."""
    checks, names, runs = time_responses(out, p)
    results.checks.update(checks)
    results.notes.update(
        {"Section 4.3.1 (lateral step)": [READING, FAILED, UC_FREQUENCY], "Section 4.3.2 (bumps)": [BUMPS, FAILED]}
    )
    results.figures.extend(names)
    results.runs.update(runs)
    results.readings.update(readings(p, runs))
