"""Beyond the thesis: the full vehicle (:mod:`hpmodel.modes`, ``derive/full_vehicle.py``).

The thesis models one axle in the roll plane. This section puts its axle under both ends of a two-axle coach (the
default ``axles.*``) and compares the four-wheel presets: their modal stiffness of bounce, pitch, roll and warp
(suspension alone and with the tyres) with the orifices' equivalent damping ratio, the closed forms that tie
``full-UC`` and ``full-IC-I`` to Table 3.3's axle, and their time responses: peak roll in section 4.2's lateral
step, pitch gradient under braking, the spread of the four wheel loads in a twist ditch and ride on a class-C road.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hpmodel import analysis, configs, excitation, metrics, modes, simulation, spectral, statics, vehicle
from hpmodel.params import Parameters
from hpmodel.thesis import values as thesis
from hpmodel.thesis.reproduce.common import Results, figure, write_csv

__all__ = [
    "closed_forms",
    "comparison",
    "DURATION",
    "equal_roll_gradient",
    "matched_bar",
    "MODAL_FIGURE",
    "ROAD",
    "run",
    "TWIST_FIGURE",
]

MODAL_FIGURE, TWIST_FIGURE = "full_vehicle_modal_stiffness", "full_vehicle_twist_ditch"
#: the manoeuvres' duration [s]
DURATION = 5.0
#: the road of the ride comparison: class, speed [m/s], duration [s], seed
ROAD = ("C", 25.0, 12.0, 1)


def closed_forms(p: Parameters) -> list[dict]:
    """The four-wheel presets' modal stiffness against Table 3.3's axle: ``full-UC``'s bounce is four struts' vertical
    rate, its roll UC-RB's roll stiffness on both axles, ``full-IC-I``'s roll IC-I's on both (one strut pair per
    axle)."""
    rows = []
    for circuit, mode, table, config, factor in (
        ("full-UC", "bounce", "vertical_rate_n_per_m", "UC", 4),
        ("full-UC", "roll", "roll_stiffness_nm_per_rad", "UC-RB", 2),
        ("full-IC-I", "roll", "roll_stiffness_nm_per_rad", "IC-I", 2),
    ):
        ours = modes.modal_stiffness(vehicle.VehicleSystem(configs.get(circuit), p)).suspension[mode]
        reference = factor * thesis.TABLE_3_3[table][config]
        rows.append(
            {
                "item": f"{circuit}: {mode} stiffness of the suspension",
                "ours": ours,
                "reference": reference,
                "unit": modes.UNITS[mode],
                "source": f"{factor} x Table 3.3's {config} ({table.rsplit('_', 3)[0].replace('_', ' ')})",
                "agree": abs(ours / reference - 1) <= 0.005,
            }
        )
    return rows


def _twist_and_road(name: str, p: Parameters, road: excitation.Excitation) -> tuple:
    """The twist ditch's run of preset ``name`` and its metrics, the metrics of its run on ``road`` (the ride
    filters on), and the physical limits both reached."""
    twist = simulation.simulate(vehicle.VehicleSystem(configs.get(name), p), excitation.TwistDitch(), DURATION, 0.01)
    ridden = vehicle.VehicleSystem(configs.get(name), p, ride_filters=True)
    run = simulation.simulate(ridden, road, ROAD[2], output_step=0.01)
    limits = [f"twist ditch: {w}" for w in twist.validity["warnings"]]
    limits += [f"class {ROAD[0]} road: {w}" for w in run.validity["warnings"]]
    return (
        twist,
        metrics.of_run(twist.dense_time, twist.dense_series, p),
        metrics.of_run(run.dense_time, run.dense_series, p),
        limits,
    )


def _road(p: Parameters) -> excitation.Excitation:
    return excitation.random_road(*ROAD[:3], ROAD[3], 2 * p.vehicle.tyre_half_track)


def comparison(p: Parameters, stiffness: list[dict]) -> tuple[list[dict], dict]:
    """One row per four-wheel preset: its modal stiffness (suspension, with the tyres) and equivalent damping ratio
    of each mode (the rows of :func:`hpmodel.modes.compare`, ``stiffness``), peak roll in the lateral step, pitch
    gradient under braking, the wheel-load spread in the twist ditch, ride on :data:`ROAD` (and the spectral answer's
    Wk on its class and speed, :func:`hpmodel.spectral.ride`, with its warnings), and the physical limits the runs
    reached; with the twist ditch's front-right tyre load series for the figure."""
    road = _road(p)
    rows, twist = [], {}
    for name in dict.fromkeys(r["circuit"] for r in stiffness):
        system = vehicle.VehicleSystem(configs.get(name), p)
        row = {"circuit": name}
        for r in (r for r in stiffness if r["circuit"] == name):
            row[f"{r['mode']}_stiffness"] = r["modal_stiffness"]
            row[f"{r['mode']}_stiffness_with_tyres"] = r["with_tyres"]
            row[f"{r['mode']}_damping_ratio"] = r["damping_ratio"]
        step = simulation.simulate(system, excitation.LateralStep(), DURATION, output_step=0.01)
        braking = simulation.simulate(system, excitation.BrakingStep(), DURATION, output_step=0.01)
        ditch, twisted, ride, limits = _twist_and_road(name, p, road)
        row["peak_roll_rad"] = metrics.of_run(step.dense_time, step.dense_series, p)["peak_roll_rad"]
        row["pitch_gradient_rad_per_m_per_s2"] = analysis.pitch_gradient(system)
        row["wheel_load_spread_ratio"] = twisted["wheel_load_spread_ratio"]
        twist = {"time": ditch.time, **twist, name: ditch["tyre_load_fr"]}
        for key in ("weighted_rms_vertical_m_per_s2", "weighted_rms_roll_rad_per_s2", "weighted_rms_pitch_rad_per_s2"):
            row[key] = ride[key]
        row["dynamic_tyre_load_ratio"] = ride["dynamic_tyre_load_ratio"]
        # the frequency-domain answer on the road's class and speed (the rear a wheelbase later), beside the run
        answer = spectral.ride(system, *ROAD[:2])
        row["spectral_weighted_rms_vertical_m_per_s2"] = answer.metrics["weighted_rms_vertical_m_per_s2"]
        row["spectral_warnings"] = list(answer.warnings)
        manoeuvres = (("lateral step", step), ("braking step", braking))
        row["limits"] = [f"{label}: {w}" for label, r in manoeuvres for w in r.validity["warnings"]] + limits
        rows.append(row)
    return rows, twist


def matched_bar(p: Parameters, circuit: str = "full-UC", target: str = "full-warp-free") -> float:
    """The anti-roll bar [N m/rad per strut pair] that gives ``circuit`` the roll gradient of ``target`` (steady
    lateral acceleration, :func:`hpmodel.analysis.roll_gradient`): bisection in the bar's logarithm, the roll
    gradient falling as the bar stiffens."""
    goal = analysis.roll_gradient(vehicle.VehicleSystem(configs.get(target), p))
    gradient = lambda bar: analysis.roll_gradient(  # noqa: E731
        vehicle.VehicleSystem(configs.get(circuit), p.replace({"vehicle.roll_bar_stiffness": bar}))
    )
    low, high = 1e3, 1e8
    if not gradient(high) <= goal <= gradient(low):
        raise ValueError(f"no bar in [{low:g}, {high:g}] N m/rad gives {circuit} the roll gradient of {target}")
    for _ in range(60):
        mid = math.sqrt(low * high)
        low, high = (mid, high) if gradient(mid) > goal else (low, mid)
    return math.sqrt(low * high)


def equal_roll_gradient(p: Parameters) -> list[dict]:
    """The study of issue 23: the warp-free circuit against ``full-UC`` at equal roll gradient (``full-UC``'s bars
    stiffened to the warp-free circuit's roll gradient, :func:`matched_bar`), beside ``full-UC`` with Table 3.3's
    bars: roll and pitch gradients, warp stiffness, the twist ditch's wheel-load spread and ride on :data:`ROAD`."""
    bar = matched_bar(p)
    road = _road(p)
    rows = []
    for label, name, params in (
        ("full-UC (Table 3.3's bars)", "full-UC", p),
        ("full-UC (bars for the warp-free roll gradient)", "full-UC", p.replace({"vehicle.roll_bar_stiffness": bar})),
        ("full-warp-free", "full-warp-free", p),
    ):
        system = vehicle.VehicleSystem(configs.get(name), params)
        _, twisted, ride, limits = _twist_and_road(name, params, road)
        rows.append(
            {
                "design": label,
                "roll_bar_nm_per_rad": statics.bar(system.config, params, system.model),
                "roll_gradient_rad_per_m_per_s2": analysis.roll_gradient(system),
                "pitch_gradient_rad_per_m_per_s2": analysis.pitch_gradient(system),
                "warp_stiffness_n_per_m": modes.modal_stiffness(system).suspension["warp"],
                "wheel_load_spread_ratio": twisted["wheel_load_spread_ratio"],
                "weighted_rms_vertical_m_per_s2": ride["weighted_rms_vertical_m_per_s2"],
                "weighted_rms_roll_rad_per_s2": ride["weighted_rms_roll_rad_per_s2"],
                "limits": limits,
            }
        )
    return rows


def run(out: Path, p: Parameters, results: Results) -> None:
    """The closed forms, the comparison, the modal stiffness bar chart and the twist ditch's wheel loads."""
    results.full_vehicle_checks.extend(closed_forms(p))
    results.full_vehicle_study.extend(equal_roll_gradient(p))
    stiffness = modes.compare(params=p)
    rows, twist = comparison(p, stiffness)
    results.full_vehicle.extend(rows)
    fig = modes.figure(stiffness)
    fig.savefig(out / f"{MODAL_FIGURE}.png", dpi=110)
    columns = list(stiffness[0])
    write_csv(out / f"{MODAL_FIGURE}.csv", columns, [[r[k] for k in columns] for r in stiffness])
    results.figures.append(MODAL_FIGURE)
    time = np.asarray(twist.pop("time"))
    figure(
        out,
        TWIST_FIGURE,
        "Twist ditch (front-left and rear-right up 5 cm, the others down): the front-right tyre's load",
        "time [s]",
        "tyre load [kN]",
        time,
        {"tyre load [kN]": {name: {"published": None, "derived": list(y)} for name, y in twist.items()}},
    )
    results.figures.append(TWIST_FIGURE)
