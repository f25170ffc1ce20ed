"""Section "Physical limits": where the thesis' operating points leave physics, and the physical
model's values beside the thesis set's."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hpmodel import configs, damping, valves, vehicle
from hpmodel import transmissibility as tr
from hpmodel.params import Parameters
from hpmodel.thesis import chapter4, identification
from hpmodel.thesis.reproduce.common import Results, as_number

__all__ = ["LIMIT_MEASURES", "physical_limits", "run"]

#: what each chapter-4 run is judged by in the physical-limits section
LIMIT_MEASURES = {
    "lateral": ("peak sprung roll", "rad", lambda r: float(np.max(np.abs(r["theta_s"])))),
    "in": ("peak sprung acceleration", "m/s^2", lambda r: float(np.max(np.abs(r["xdd_s"])))),
    "out": ("peak sprung roll", "rad", lambda r: float(np.max(np.abs(r["theta_s"])))),
}


def _limits_text(block: dict) -> str:
    """The limits a validity block reports, in a few words ('none' if none)."""
    return "; ".join(block["warnings"]) or "none"


def physical_limits(p: Parameters, runs: dict, curves: dict) -> list[dict]:
    """Section "Physical limits": for every reproduced figure and table, whether the thesis' operating
    point is physical in the derived model, and the physical model's value beside the thesis set's.

    Quasi-static (Figs 3.8-3.15, Tables 3.5, 3.6): the onset of cavitation of every configuration with
    and without each valve, and the values at the figures' 0.6 m/s (0.6 rad/s) end with the chambers
    held at the vapour pressure. Time responses (Figs 4.3-4.9): each derived run's validity under the
    thesis' set and the run with end stops and tyre lift-off beside it. Transmissibility (Figs
    4.10-4.15): the frequencies whose steady state leaves physics.
    """
    rows = []

    def row(item, source, thesis_set, physical, unit, limits, ok):
        rows.append(
            {
                "item": item,
                "source": source,
                "thesis_set": as_number(thesis_set),
                "physical": as_number(physical),
                "unit": unit,
                "limits_reached": limits,
                "physical_point": bool(ok),
            }
        )

    floor = p.fluid.vapour_pressure
    for name in configs.PRESETS:
        config = configs.get(name)
        for label, valve in valves.variants(config):
            label = "no" if label == "none" else label
            vertical, roll = (damping.cavitation_onset(config, p, mode, valve) for mode in damping.MODES)
            # in roll one strut extends while the other compresses: one onset (mirror symmetry)
            for what, onset in (
                ("vertical compression", vertical["compression"]),
                ("vertical extension", vertical["extension"]),
                ("roll", roll["compression"]),
            ):
                row(
                    f"cavitation onset, {name}, {label} valves, {what}",
                    "Figs 3.8-3.15",
                    None,
                    onset,
                    "m/s",
                    "strut velocity at which a chamber reaches the vapour pressure",
                    onset is None or abs(onset) > 0.6,
                )
            for key, velocity, unit, what, call in (
                ("fdt_n", 0.6, "N", "FDT at 0.6 m/s (vertical, compression)", damping.characteristics),
                ("fdt_n", -0.6, "N", "FDT at -0.6 m/s (vertical, extension)", damping.characteristics),
                ("moment_nm", 0.6, "N m", "roll damping moment at 0.6 rad/s", damping.roll_moment),
            ):
                thesis_row, physical_row = (
                    call(config, p, "derived", [velocity], valve=valve, cavitation=c)[0] for c in (False, True)
                )
                low = thesis_row["min_pressure_pa"]
                row(
                    f"{what}, {name}, {label} valves",
                    "Figs 3.9, 3.12-3.15",
                    thesis_row[key],
                    physical_row[key],
                    unit,
                    f"lowest chamber pressure {low / 1e3:.4g} kPa ({thesis_row['min_pressure_chamber']})"
                    if low < floor
                    else "none",
                    low >= floor,
                )
    cells = [
        (f"D = {d} m", "Table 3.5", cfg, p.replace({"pipe.diameter": d}), v, None)
        for cfg, d, v in identification.TABLE_3_5
    ]
    cells += [
        ("with valve", "Table 3.6", cfg, p, v, valves.InterconnectionValve()) for cfg, v in identification.TABLE_3_6
    ]
    for what, source, cfg, q, v, valve in cells:
        thesis_row, physical_row = (
            damping.characteristics(configs.get(cfg), q, "derived", [v], valve=valve, cavitation=c)[0]
            for c in (False, True)
        )
        low = thesis_row["min_pressure_pa"]
        row(
            f"FDS/FDT {cfg} {what}, v = {v} m/s",
            source,
            thesis_row["fds_n"] / thesis_row["fdt_n"],
            physical_row["fds_n"] / physical_row["fdt_n"],
            "",
            f"lowest chamber pressure {low / 1e3:.4g} kPa ({thesis_row['min_pressure_chamber']})"
            if low < floor
            else "none",
            low >= floor,
        )
    for (n, m, v, kind), r in runs.items():
        if m != "derived" or r is None:
            continue
        label, unit, measure = LIMIT_MEASURES[kind]
        block = r.validity
        physical = chapter4.run(p, n, m, v, kind, vehicle.Assumptions())
        row(
            f"{label}, {n}, {'no' if v == 'none' else v} valves, {chapter4.EXCITATIONS[kind].label}",
            "Figs 4.3-4.9",
            measure(r),
            None if physical is None else measure(physical),
            unit,
            _limits_text(block),
            not block["warnings"],
        )
    for (n, m, v, mode), curve in curves.items():
        if m != "derived" or curve is None:
            continue
        block = tr.validity(curve)
        value = tr.peak_frequency(curve, "sprung")
        # no limit reached: the stops and the lift-off law are exactly zero there, so the physical curve is it
        row(
            f"{mode} transmissibility (sprung peak), {n}, {'no' if v == 'none' else v} valves",
            "Figs 4.10-4.15",
            value,
            None if block["warnings"] else value,
            "Hz",
            _limits_text(block),
            not block["warnings"],
        )
    return rows


def run(out: Path, p: Parameters, results: Results) -> None:
    """The physical limits of what the sections before it computed (the quasi-static values always)."""
    results.limits.extend(physical_limits(p, results.runs, results.curves))
