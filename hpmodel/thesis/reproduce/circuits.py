"""Section "Circuits as data": the thesis' configurations read from their circuit files equal the thesis'
closed forms, and a circuit that is not a thesis layout (the shipped example ``IC-I-ACC``) beside IC-I.

The presets are derived by the one mechanism every circuit goes through (:mod:`derive.network`); their
static rates from the circuit's quasi-static stiffness (:func:`hpmodel.statics.stiffness`: each region's gas
as one spring on the pistons that reach it) are set beside the closed forms of eqs 3.1-3.3
(:func:`hpmodel.statics.static_properties`, derived separately in :mod:`derive.closed_form`). The example's
rates are set beside their own closed form: its accumulators add their gas to the regions of IC-I, so
each rate is IC-I's times ``V_40 / (V_40 + V_acc)`` (eq 2.10 linearised, ``dP/dV = -n P / V``). The thesis'
valves as branches of a circuit file (the presets ``UC-DV`` and ``IC-I-NOV``, written by ``hpmodel circuit export
--valve``) give the damping forces of the thesis' valve path (:mod:`hpmodel.valves`, solved at run time).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hpmodel import configs, damping, excitation, schematic, simulation, statics, valves, vehicle
from hpmodel.params import Parameters
from hpmodel.thesis.reproduce.common import THESIS, THESIS_OIL, Results, figure, write_csv

__all__ = [
    "AGREE",
    "BASE",
    "EXAMPLE",
    "equality",
    "example",
    "RATES",
    "roll_moments",
    "ROLL_RATES",
    "run",
    "TABLE_RATES",
    "VALVE_BRANCHES",
    "VALVE_VELOCITIES",
    "valves_as_branches",
]

#: the example circuit beyond the thesis and the thesis layout it extends
EXAMPLE, BASE = "IC-I-ACC", "IC-I"
#: relative difference under which two derivations of one value agree (rounding of the generated code)
AGREE = 1e-9
#: the roll velocities [rad/s] of the example's roll damping comparison (Figs 3.14-3.15's range), and those of
#: its table
ROLL_RATES, TABLE_RATES = np.round(np.linspace(0.0, 0.6, 13), 12), (0.1, 0.3, 0.5)
#: the lateral step and its duration [s] of the example's time-domain comparison (chapter 4's manoeuvre)
STEP, DURATION = excitation.LateralStep(), 4.0
SCHEMATIC, ROLL_FIGURE = "circuit_ic_i_acc", "circuits_roll_damping"
RATES = (("vertical rate", "vertical_rate_n_per_m", "N/m"), ("roll stiffness", "roll_stiffness_nm_per_rad", "N m/rad"))


def _row(item: str, closed: float, circuit: float, unit: str, source: str) -> dict:
    difference = abs(circuit - closed) / abs(closed)
    return {
        "item": item,
        "source": source,
        "closed_form": closed,
        "circuit": circuit,
        "unit": unit,
        "relative_difference": difference,
        "agree": bool(difference <= AGREE),
    }


def equality(p: Parameters) -> list[dict]:
    """Each preset's vertical rate and roll stiffness at rest through its circuit (its quasi-static stiffness,
    and its anti-roll bar) beside the thesis' closed forms (eqs 3.1-3.3), derived model."""
    rows = []
    for name in configs.PRESETS:
        config = configs.get(name)
        k, closed = statics.stiffness(config, p), statics.static_properties(config, p, "derived")
        ours = {
            "vertical_rate_n_per_m": k["vertical_rate"]["K_x_l"],  # the gas, and the circuit's anti-roll bar
            "roll_stiffness_nm_per_rad": k["roll_stiffness"] + closed["anti_roll_bar_nm_per_rad"],
        }
        rows += [
            _row(f"{name}: {what}", closed[key], ours[key], unit, "eqs 3.1-3.3 (closed form)")
            for what, key, unit in RATES
        ]
    return rows


#: the circuits with the thesis' valves as branches, with the preset and the valve of the thesis' path
VALVE_BRANCHES = {"UC-DV": ("UC", valves.DampingValve()), "IC-I-NOV": ("IC-I", valves.InterconnectionValve())}
#: the strut velocities [m/s] of their comparison (vertical mode): below, across and above the valves' transitions
VALVE_VELOCITIES = (0.05, 0.2, 0.6)


def valves_as_branches(p: Parameters) -> list[dict]:
    """The damping force of one strut (vertical mode, the thesis' oil) of each circuit of :data:`VALVE_BRANCHES`
    beside the thesis' valve path on its preset (derived model)."""
    rows = []
    for name, (preset, valve) in VALVE_BRANCHES.items():
        ours = damping.characteristics(configs.get(name), p, "derived", VALVE_VELOCITIES, **THESIS_OIL)
        ref = damping.characteristics(configs.get(preset), p, "derived", VALVE_VELOCITIES, valve=valve, **THESIS_OIL)
        rows += [
            _row(
                f"{name}: damping force at {r['velocity_m_per_s']:g} m/s",
                t["fdt_n"],
                r["fdt_n"],
                "N",
                f"{preset} with the thesis' {valves.name(valve)} valve (hpmodel.valves)",
            )
            for r, t in zip(ours, ref)
        ]
    return rows


def roll_moments(p: Parameters) -> dict[tuple[str, str], list[float]]:
    """The roll damping moment [N m per strut pair] at :data:`ROLL_RATES` of IC-I (both models) and of the example
    (derived), under the thesis' oil (no pressure floor), by (circuit, model)."""
    return {
        (c, m): [r["moment_nm"] for r in damping.roll_moment(configs.get(c), p, m, ROLL_RATES, **THESIS_OIL)]
        for c, m in ((BASE, "published"), (BASE, "derived"), (EXAMPLE, "derived"))
    }


def example(p: Parameters, moments: dict[tuple[str, str], list[float]]) -> list[dict]:
    """The example's rates against their closed form (module docstring), and its roll damping moment (of
    :func:`roll_moments` at :data:`TABLE_RATES`) and peak roll in the lateral step beside IC-I's (no closed form:
    the comparison a designer reads)."""
    base, ext = configs.get(BASE), configs.get(EXAMPLE)
    rows_base, rows_ext = statics.static_properties(base, p), statics.static_properties(ext, p)
    v40 = rows_base["gas_volume_m3"]
    v_acc = rows_ext["gas_volume_acc_l_m3"]  # each region holds one accumulator
    rows = [
        _row(
            f"{EXAMPLE}: {what}",
            rows_base[key] * v40 / (v40 + v_acc),
            rows_ext[key],
            unit,
            f"{BASE}'s times V_40 / (V_40 + V_acc) (eq 2.10)",
        )
        for what, key, unit in RATES
    ]
    for rate in TABLE_RATES:
        i = list(ROLL_RATES).index(rate)
        rows.append(
            {
                "item": f"{EXAMPLE}: roll damping moment at {rate:g} rad/s",
                "source": f"beside {BASE}",
                "closed_form": None,
                "circuit": moments[(EXAMPLE, "derived")][i],
                "unit": "N m",
                BASE: moments[(BASE, "derived")][i],
            }
        )
    peaks = []
    for c in (base, ext):
        run = simulation.simulate(vehicle.VehicleSystem(c, p, assumptions=THESIS), STEP, DURATION, output_step=0.01)
        peaks.append(float(np.max(np.abs(run["theta_s"]))) if run.success else None)
    rows.append(
        {
            "item": f"{EXAMPLE}: peak sprung roll, {STEP.label}",
            "source": f"beside {BASE}",
            "closed_form": None,
            "circuit": peaks[1],
            "unit": "rad",
            BASE: peaks[0],
        }
    )
    return rows


def run(out: Path, p: Parameters, results: Results) -> None:
    """The presets' equality, the example beside IC-I, the example's schematic and roll damping figure."""
    moments = roll_moments(p)
    results.circuits.extend(equality(p) + valves_as_branches(p) + example(p, moments))
    circuit = configs.get(EXAMPLE)
    schematic.figure(circuit).savefig(out / f"{SCHEMATIC}.png", dpi=110)
    write_csv(  # the schematic's data: the branches it draws
        out / f"{SCHEMATIC}.csv",
        ["branch", "kind", "from", "to", "settings"],
        [
            [b.name, b.kind, b.upstream, b.downstream, " ".join(f"{k}={v:g}" for k, v in b.settings)]
            for b in circuit.branches
        ],
    )
    figure(
        out,
        ROLL_FIGURE,
        f"Roll damping moment of {BASE} and {EXAMPLE} (a circuit beyond the thesis), per strut pair",
        "roll velocity [rad/s]",
        "roll damping moment [kN m]",
        ROLL_RATES,
        {"roll damping": {c: {m: moments.get((c, m)) for m in ("published", "derived")} for c in (BASE, EXAMPLE)}},
    )
    results.figures += [SCHEMATIC, ROLL_FIGURE]
