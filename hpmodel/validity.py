"""Where a result stops being physical: one place that turns series and rows into a validity block.

A number outside physics is never printed as a normal result without saying so. The limits:

* **pressure**: no oil chamber can fall below the oil's vapour pressure ``fluid.vapour_pressure``
  (absolute). The thesis' incompressible oil has no floor, so its chamber pressures may go below
  it (or below zero): the block gives each chamber's lowest absolute pressure and when, and
  ``cavitation_s``, the time some chamber spends at or below the floor (``fluid.vapour_pressure``
  plus ``fluid.cavitation_smoothing``, the aerated oil's approach to it);
* **stroke**: with end stops, ``stop_contacts`` counts the contacts and their peak force (compressible
  struts: ``piston_stop_contacts``, the floating piston seated on a nearly empty chamber 2); without,
  ``stroke_exceeded_s`` is the time a strut spends past a stop's clearance (a stroke the strut does
  not have);
* **tyres**: ``tyre_lift_off_s`` is the time a tyre has left the road (with the lift-off law), or
  would have had to pull it (linear tyres: ``tyre_pulls_road``);
* **gas** (a thermal gas, :mod:`hpmodel.gas`): ``gas_temperature_k`` holds the gases' lowest and highest
  temperatures, and a warning says where a temperature, or a gas strut's chamber-2 pressure (its gas's),
  leaves the range where the real gas was identified (:data:`hpmodel.gas.TEMPERATURE_RANGE`,
  :data:`hpmodel.gas.PRESSURE_RANGE`).

``warnings`` holds one line per limit reached; the CLI prints them to stderr.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from hpmodel.params import Parameters
    from hpmodel.vehicle import Assumptions

__all__ = ["characteristics", "CORNERS", "corners", "oil_chambers", "time_domain"]

#: the corners' suffixes of every vehicle model: the roll plane's sides, the two axles' corners
CORNERS = ("l", "r", "fl", "fr", "rl", "rr")


def corners(series: dict) -> list[str]:
    """The corners of the run ``series`` holds (those with a strut compression ``x_<corner>``)."""
    return [c for c in CORNERS if f"x_{c}" in series]


def oil_chambers(series: dict) -> list[str]:
    """The struts' oil chamber pressures among ``series`` (``P_1l`` ... ``P_3rr``)."""
    return [f"P_{k}{c}" for k in "123" for c in corners(series) if f"P_{k}{c}" in series]


def _duration(time: np.ndarray, flag: np.ndarray) -> float:
    """Time [s] over which ``flag`` holds, each sample standing for its share of the grid."""
    if len(time) < 2:
        return 0.0
    weights = np.gradient(time)
    return float(np.sum(weights[flag]))


def _episodes(flag: np.ndarray) -> int:
    """Number of runs of consecutive ``True`` in ``flag``."""
    flag = np.asarray(flag, dtype=bool)
    return int(np.count_nonzero(flag[1:] & ~flag[:-1]) + (1 if flag.size and flag[0] else 0))


def time_domain(time: ArrayLike, series: dict, params: Parameters, assumptions: Assumptions) -> dict:
    """Validity block of a time response (module docstring); ``series`` by name, as in a result, of a
    system with ``params`` and :class:`hpmodel.vehicle.Assumptions` ``assumptions`` (its stops and tyres)."""
    end_stops, tyre_lift_off = assumptions.end_stops, assumptions.tyre_lift_off
    time = np.asarray(time)
    floor = params.fluid.vapour_pressure
    warnings = []
    pressures = {}
    chambers = oil_chambers(series)
    for k in chambers:
        y = np.asarray(series[k])
        i = int(np.argmin(y)) if y.size else 0
        pressures[k] = {"pa": float(y[i]) if y.size else None, "time_s": float(time[i]) if y.size else None}
    lowest = np.min([series[k] for k in chambers], axis=0) if len(time) else np.zeros(0)
    below = lowest <= floor + params.fluid.cavitation_smoothing
    cavitation = _duration(time, below)
    if np.any(below):
        worst = min(pressures, key=lambda k: pressures[k]["pa"])
        warnings.append(
            f"oil pressure {pressures[worst]['pa'] / 1e3:.4g} kPa (absolute) in chamber {worst[2:]} at "
            f"t = {pressures[worst]['time_s']:.4g} s: at or below the vapour pressure "
            f"{floor / 1e3:.4g} kPa for {cavitation:.4g} s (the oil would cavitate)"
        )
    block = {
        "pressures": "absolute",
        "min_pressure_pa": pressures,
        "vapour_pressure_pa": floor,
        "cavitation_s": cavitation,
    }
    sides = corners(series)
    x = {s: np.asarray(series[f"x_{s}"]) for s in sides}
    if end_stops:
        force = np.max([np.abs(series[f"F_stop_{s}"]) for s in sides], axis=0) if len(time) else np.zeros(0)
        contacts = sum(_episodes(np.abs(series[f"F_stop_{s}"]) > 0) for s in sides)
        block["stop_contacts"] = {"count": contacts, "peak_force_n": float(force.max()) if force.size else 0.0}
        if contacts:
            warnings.append(
                f"end stops met {contacts} time(s), "
                f"peak stop force {block['stop_contacts']['peak_force_n'] / 1e3:.4g} kN per strut"
            )
        if any(f"F_seat_{s}" in series for s in sides):  # compressible struts: the floating piston's own stop
            seated = sum(_episodes(np.asarray(series[f"F_seat_{s}"]) > 0) for s in sides if f"F_seat_{s}" in series)
            block["piston_stop_contacts"] = seated
            if seated:
                warnings.append(
                    f"a floating piston met its stop {seated} time(s): chamber 2 ran nearly empty "
                    "(its oil no longer held at the gas pressure)"
                )
    else:
        past = np.zeros(len(time), dtype=bool)
        for s in sides:
            past |= (x[s] > params.strut.bump_clearance) | (-x[s] > params.strut.rebound_clearance)
        block["stroke_exceeded_s"] = _duration(time, past)
        if np.any(past):
            warnings.append(
                f"a strut went past its stop clearances (bump {params.strut.bump_clearance} m, rebound "
                f"{params.strut.rebound_clearance} m) for {block['stroke_exceeded_s']:.4g} s, with no stops modelled"
            )
    load = np.min([series[f"tyre_load_linear_{s}"] for s in sides], axis=0) if len(time) else np.zeros(0)
    off = load < 0
    block["tyre_lift_off_s"] = _duration(time, off)
    if np.any(off):
        if tyre_lift_off:
            warnings.append(f"a tyre left the road for {block['tyre_lift_off_s']:.4g} s")
        else:
            block["tyre_pulls_road"] = True
            warnings.append(
                f"a tyre pulled the road for {block['tyre_lift_off_s']:.4g} s (linear tyres cannot lift off)"
            )
    temperatures = [np.asarray(series[k]) for k in series if k.startswith("T_")]
    if temperatures and len(time):
        _gas(block, warnings, temperatures, [np.asarray(series[f"P_2{s}"]) for s in sides if f"P_2{s}" in series])
    block["warnings"] = warnings
    return block


def _gas(block: dict, warnings: list, temperatures: list, pressures: list) -> None:
    """The thermal gas's part of a validity block (module docstring)."""
    from hpmodel.gas import PRESSURE_RANGE, TEMPERATURE_RANGE

    low, high = float(min(t.min() for t in temperatures)), float(max(t.max() for t in temperatures))
    block["gas_temperature_k"] = {"min": low, "max": high}
    if low < TEMPERATURE_RANGE[0] or high > TEMPERATURE_RANGE[1]:
        warnings.append(
            f"gas temperature {low:.4g}-{high:.4g} K: outside [{TEMPERATURE_RANGE[0]:g}, {TEMPERATURE_RANGE[1]:g}] K, "
            "where the gas laws were identified"
        )
    peak = max((float(p.max()) for p in pressures), default=0.0)
    if peak > PRESSURE_RANGE[1]:
        warnings.append(
            f"gas pressure {peak / 1e6:.4g} MPa: above {PRESSURE_RANGE[1] / 1e6:g} MPa, "
            "where the real gas was identified"
        )


def characteristics(rows: list[dict], floor: float) -> dict:
    """Validity block of quasi-static rows that carry ``min_pressure_pa``, ``min_pressure_chamber``
    and ``cavitating``: the lowest pressure of all rows and the velocities at which a chamber is at or
    below the vapour pressure ``floor``."""
    if not rows:
        return {"warnings": []}
    key = next(k for k in rows[0] if k.endswith("velocity_m_per_s") or k.endswith("velocity_rad_per_s"))
    worst = min(rows, key=lambda r: r["min_pressure_pa"])
    at_floor = [r[key] for r in rows if r["min_pressure_pa"] < floor or r["cavitating"]]
    block = {
        "pressures": "absolute",
        "min_pressure_pa": worst["min_pressure_pa"],
        "min_pressure_chamber": worst["min_pressure_chamber"],
        "vapour_pressure_pa": floor,
        "cavitating_at": at_floor,
        "warnings": [],
    }
    if at_floor:
        unit = "rad/s" if key.endswith("rad_per_s") else "m/s"
        block["warnings"].append(
            f"chamber pressures reach the vapour pressure ({floor / 1e3:.4g} kPa) at {len(at_floor)} of {len(rows)} "
            f"velocities ({min(at_floor, key=abs):.4g} {unit} and beyond); lowest "
            f"{worst['min_pressure_pa'] / 1e3:.4g} kPa in {worst['min_pressure_chamber']}"
        )
    return block
