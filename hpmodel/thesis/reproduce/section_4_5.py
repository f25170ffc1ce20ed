"""Section 4.5: Figs 4.10-4.15 and the peak frequencies of Tables 4.1-4.4 (periodic steady states), the
tables' values drawn on the figures."""

from __future__ import annotations

import os
from pathlib import Path

from hpmodel import configs, simulation, vehicle
from hpmodel import transmissibility as tr
from hpmodel.model import MODELS
from hpmodel.params import Parameters
from hpmodel.thesis import chapter4
from hpmodel.thesis import values as thesis
from hpmodel.thesis.reproduce.common import THESIS, Check, Note, Results, figure, processes

__all__ = [
    "CURVE_PROCESSES",
    "DAMPED",
    "OTHERS",
    "run",
    "SECTION_4_5_PEAKS",
    "transmissibility_checks",
    "TRANSMISSIBILITY_FIGURES",
    "UNSTABLE",
]

#: Figs 4.10-4.15: (mode, valves) of each figure
TRANSMISSIBILITY_FIGURES = {
    "fig_4_10": ("vertical", "none"),
    "fig_4_11": ("vertical", "damping"),
    "fig_4_12": ("vertical", "interconnection"),
    "fig_4_13": ("roll", "none"),
    "fig_4_14": ("roll", "damping"),
    "fig_4_15": ("roll", "interconnection"),
}


def _transmissibility(
    p: Parameters, name: str, model: str, valve: str, mode: str, threads: int = 2
) -> list[dict] | None:
    """One transmissibility curve (a frequency that fails is a gap in it), or None where the model
    cannot even be linearised."""
    system = vehicle.VehicleSystem(configs.get(name), p, model, chapter4.VALVES[valve], THESIS)
    try:
        return tr.transmissibility(system, tr.FREQUENCIES, mode, threads=threads)
    except (simulation.SimulationError, RuntimeError):
        return None


#: most processes for the curves: each holds its own CasADi functions, and beyond 8 the slowest curve
#: (3-4 s, the published IC-IIa with normally-open valves) bounds the section anyway
CURVE_PROCESSES = 8


def _curves(p: Parameters, keys: list[tuple]) -> dict[tuple, list[dict] | None]:
    """The curves of ``keys`` (name, model, valve, mode) on one process per core (at most
    :data:`CURVE_PROCESSES`), one thread each: the periodic solver keeps about one core busy (its Python
    between the threaded solves), and the curves are independent (rows of plain numbers travel back)."""
    workers = min(len(keys), os.cpu_count() or 1, CURVE_PROCESSES)
    if workers < 2:
        return {k: _transmissibility(p, *k) for k in keys}
    with processes(workers) as pool:
        futures = {k: pool.submit(_transmissibility, p, *k, threads=1) for k in keys}
        return {k: f.result() for k, f in futures.items()}


def transmissibility_checks(out: Path, p: Parameters) -> tuple[list[Check], list[str]]:
    """Figs 4.10-4.15 and Tables 4.1-4.4 (peak frequencies), and the peaks stated in section 4.5."""
    vertical = ("UC", "IC-I", "IC-IIa")  # Tables 4.1-4.2: UC = UC-RB, IC-I = IC-II columns
    wanted = {
        (n, v, mode)
        for mode, names in (("vertical", vertical), ("roll", tuple(configs.PRESETS)))
        for n in names
        for v in chapter4.VALVES
        if v != "interconnection" or configs.get(n).interconnected
    }
    curves = _curves(p, [(n, m, v, mode) for n, v, mode in sorted(wanted) for m in MODELS])

    def peak(key, body):
        rows = curves[key]
        return None if rows is None else tr.peak_frequency(rows, body)

    checks = []
    table = {
        ("vertical", "sprung"): "Table 4.1",
        ("vertical", "unsprung"): "Table 4.2",
        ("roll", "sprung"): "Table 4.3",
        ("roll", "unsprung"): "Table 4.4",
    }
    for (mode, body), values in thesis.SECTION_4_5.items():
        for (n, v), value in values.items():
            checks.append(
                Check(
                    f"{mode} {body} peak frequency, {n}, {'no' if v == 'none' else v} valves",
                    table[(mode, body)],
                    value,
                    peak((n, "published", v, mode), body),
                    peak((n, "derived", v, mode), body),
                    thesis.TIME_REL_TOL * value,
                    "Hz",
                )
            )
    for n, value in thesis.SECTION_4_5_PEAKS.items():
        magnitude = {
            m: None
            if curves[(n, m, "none", "vertical")] is None
            else max((r["sprung"] for r in curves[(n, m, "none", "vertical")] if r["success"]), default=None)
            for m in MODELS
        }
        checks.append(
            Check(
                f"peak vertical sprung transmissibility, {n}",
                "section 4.5",
                value,
                magnitude["published"],
                magnitude["derived"],
                thesis.TIME_REL_TOL * value,
            )
        )
    names = []
    for fig, (mode, valve) in TRANSMISSIBILITY_FIGURES.items():
        chosen = [
            n for n in (vertical if mode == "vertical" else configs.PRESETS) if (n, "derived", valve, mode) in curves
        ]
        titles = {body: f"({letter}) {body} mass" for letter, body in (("a", "sprung"), ("b", "unsprung"))}
        panels = {
            titles[body]: {
                n: {
                    m: None if curves[(n, m, valve, mode)] is None else [r[body] for r in curves[(n, m, valve, mode)]]
                    for m in MODELS
                }
                for n in chosen
            }
            for body in titles
        }
        # Tables 4.1-4.4 give the peak frequency alone (on the axis), section 4.5 two peaks with their value
        thesis_points = {
            titles[body]: {
                n: [(f, SECTION_4_5_PEAKS.get((mode, body, n, v)))]
                for (n, v), f in values.items()
                if v == valve and n in chosen
            }
            for (m, body), values in thesis.SECTION_4_5.items()
            if m == mode
        }
        label = "no" if valve == "none" else valve
        figure(
            out,
            fig,
            f"Fig {fig[4:].replace('_', '.')}: {mode} transmissibility, {label} valves (thesis: "
            f"{', '.join(table[(mode, body)] for body in titles)})",
            "frequency [Hz]",
            f"{mode} transmissibility [-]",
            tr.FREQUENCIES,
            panels,
            scale=1.0,
            thesis=thesis_points,
        )
        names.append(fig)
    return checks, names, curves


#: section 4.5's stated peaks (vertical, sprung, no valves) by (mode, body, configuration, valves)
SECTION_4_5_PEAKS = {("vertical", "sprung", n, "none"): value for n, value in thesis.SECTION_4_5_PEAKS.items()}


#: the published IC-IIa's curves without valves
UNSTABLE = Note(
    "gap",
    "The published IC-IIa without valves has periodic orbits, but unstable ones (largest Floquet exponent "
    "positive: its printed strut forces supply power in roll, eqs 2.53, 2.54); the periodic solver refuses them "
    "and leaves gaps, and where one frequency is left its 'peak' is no resonance.",
    ("2.53", "2.54"),
    lambda c: ", IC-IIa, no valves" in c.item,
)
#: the unsprung peaks with damping valves
DAMPED = Note(
    "open",
    "Not explained: with the damping valves the thesis' unsprung peaks are not ours, and some of our "
    "unsprung curves have no peak above 2 Hz, where the tables' unsprung resonance is read ('never'). The valves' "
    "thresholds beyond the stated transition velocities are themselves unstated.",
    (),
    lambda c: "unsprung" in c.item and "damping valves" in c.item,
)
#: the rest
OTHERS = Note(
    "open",
    "Not explained: IC-I's vertical sprung peak, UC-RB's roll peak (as section 4.3.1's UC-RB roll "
    "frequency, higher than the printed 0.68 Hz with Table 3.3's anti-roll bar) and IC-IIa's unsprung peaks "
    "with the normally-open valves.",
    (),
    lambda c: not UNSTABLE.covers(c) and not DAMPED.covers(c),
)


def run(out: Path, p: Parameters, results: Results) -> None:
    """Section 4.5's values and Figs 4.10-4.15, and the notes on the misses."""
    results.checks["Section 4.5 (transmissibility)"], names, curves = transmissibility_checks(out, p)
    results.notes["Section 4.5 (transmissibility)"] = [UNSTABLE, DAMPED, OTHERS]
    results.figures.extend(names)
    results.curves.update(curves)
