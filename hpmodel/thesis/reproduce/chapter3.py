"""Chapter 3: Tables 3.3-3.6, the values stated in sections 3.2-3.5, Figs 3.2-3.15 (statics, damping
components, valves; the tables' values drawn on them) and the identifications of Tables 3.5 and 3.6."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hpmodel import configs, damping, statics, valves
from hpmodel.model import MODELS
from hpmodel.params import Parameters
from hpmodel.thesis import identification
from hpmodel.thesis import values as thesis
from hpmodel.thesis.reproduce.common import THESIS_OIL, Check, Note, Results, both, figure

__all__ = [
    "ANGLES",
    "damping_figures",
    "DEFLECTION",
    "figures",
    "PANELS",
    "roll_moment_check",
    "run",
    "STROKES",
    "table_3_3",
    "table_3_4",
    "table_3_5",
    "table_3_6",
    "text_checks",
    "valve_figures",
    "VALVE_TABLE",
    "VALVE_TEXT",
    "valve_text_checks",
    "VELOCITIES",
]

STROKES = np.linspace(-0.1, 0.1, 41)
ANGLES = np.linspace(-0.1, 0.1, 41)


def table_3_3(p: Parameters) -> list[Check]:
    """Table 3.3 checks (load in kg, rates in the table's kN units converted to SI)."""
    checks = []
    rows = {m: {c: statics.static_properties(configs.get(c), p, m) for c in configs.PRESETS} for m in MODELS}
    for field, values in thesis.TABLE_3_3.items():
        for config, value in values.items():
            checks.append(
                Check(
                    f"{field} {config}",
                    "Table 3.3",
                    value,
                    rows["published"][config][field],
                    rows["derived"][config][field],
                    thesis.REL_TOL * value,
                )
            )
    return checks


def table_3_4(p: Parameters, strut: str = "IC-I") -> list[Check]:
    """Table 3.4 checks; deflections to the table's precision (0.005 m)."""
    nominal = statics.nominal_load(p)
    loads = [f * nominal for f in thesis.LOAD_FACTORS]
    checks = []
    for rhv, column in ((True, 0), (False, 1)):
        res = {m: statics.load_range(configs.get(strut), p, m, loads, rhv) for m in MODELS}
        for i, (kn, cells) in enumerate(thesis.TABLE_3_4.items()):
            ref = cells[column]
            label = f"{kn} kN, {'with' if rhv else 'without'} RHV"
            for j, (field, scale, unit, tol) in enumerate(
                (
                    ("natural_frequency_rad_s", 1.0, "rad/s", None),
                    ("static_stiffness_n_per_m", 1e-3, "kN/m", None),
                    ("static_deflection_m", 1.0, "m", 0.005),
                )
            ):
                checks.append(
                    Check(
                        f"{field} {label}",
                        "Table 3.4",
                        ref[j],
                        res["published"][i][field] * scale,
                        res["derived"][i][field] * scale,
                        tol if tol else thesis.REL_TOL * ref[j],
                        unit,
                    )
                )
    return checks


def text_checks(p: Parameters) -> list[Check]:
    """Statements of section 3.2 with numbers."""
    row = {m: {c: statics.static_properties(configs.get(c), p, m) for c in ("IC-I", "IC-II")} for m in MODELS}
    out = []
    label, source, value = thesis.TEXT["natural_frequency_hz"]
    out.append(
        Check(
            label,
            source,
            value,
            row["published"]["IC-I"]["natural_frequency_rad_s"] / (2 * np.pi),
            row["derived"]["IC-I"]["natural_frequency_rad_s"] / (2 * np.pi),
            0.05,
            "Hz",
        )
    )
    for key, config in (("gas_volume_type_i_m3", "IC-I"), ("gas_volume_type_ii_m3", "IC-II")):
        label, source, value = thesis.TEXT[key]
        out.append(
            Check(
                label,
                source,
                value,
                row["published"][config]["gas_volume_m3"],
                row["derived"][config]["gas_volume_m3"],
                0.00005,
                "m^3",
            )
        )
    label, source, value = thesis.TEXT["roll_ic2_below_ic1"]
    drop = {
        m: 1 - row[m]["IC-II"]["roll_stiffness_nm_per_rad"] / row[m]["IC-I"]["roll_stiffness_nm_per_rad"]
        for m in MODELS
    }
    out.append(Check(label, source, value, drop["published"], drop["derived"], 0.005))
    for key, modulus in (("roll_ic2_below_ic1_e7e8", 7e8), ("roll_ic2_below_ic1_e7e7", 7e7)):
        label, source, value = thesis.TEXT[key]
        q = p.replace({"fluid.bulk_modulus": modulus})
        drop = {
            m: 1
            - statics.compressible_roll_stiffness(configs.get("IC-II"), q, m, [0.0])[0]
            / statics.compressible_roll_stiffness(configs.get("IC-I"), q, m, [0.0])[0]
            for m in MODELS
        }
        out.append(Check(label, source, value, drop["published"], drop["derived"], 0.005))
    return out


def _area_variant(p: Parameters, factor: float) -> Parameters:
    """A_1 scaled by ``factor`` with A_e held, so A_3 follows (section 3.2.1, Figs 3.6-3.7)."""
    a1 = p.strut.main_piston_area * factor
    return p.replace({"strut.main_piston_area": a1, "strut.annular_area": a1 - p.strut.effective_area})


def figures(out: Path, p: Parameters) -> list[str]:
    """Figs 3.2-3.7 as CSV and PNG; returns their names."""
    uc, ic1, ic2 = configs.get("UC"), configs.get("IC-I"), configs.get("IC-II")
    nominal = statics.nominal_load(p)
    rate, roll = thesis.TABLE_3_3["vertical_rate_n_per_m"], thesis.TABLE_3_3["roll_stiffness_nm_per_rad"]
    loads = {
        f"{f:.2f} W": [(0.0, with_rhv[1] * 1e3)]  # Table 3.4: K with RHV at each load
        for f, (with_rhv, _) in zip(thesis.LOAD_FACTORS, thesis.TABLE_3_4.values())
    }
    figure(
        out,
        "fig_3_2",
        "Fig 3.2: vertical rate with ride-height valve, load varied (thesis: Table 3.4)",
        "stroke x [m]",
        "vertical rate [kN/m]",
        STROKES,
        {
            f"type {t}": {
                f"{f:.2f} W": both(lambda m: statics.vertical_rate(c, p, m, STROKES, f * nominal, True))
                for f in thesis.LOAD_FACTORS
            }
            for t, c in (("I", ic1), ("II", ic2))
        },
        thesis={"type I": loads, "type II": loads},
    )
    soft = p.replace({"fluid.bulk_modulus": 7e7})
    figure(
        out,
        "fig_3_3",
        "Fig 3.3: effect of oil compressibility on the vertical rate (thesis: Table 3.3)",
        "stroke x [m]",
        "vertical rate [kN/m]",
        STROKES,
        {
            f"type {t}": {
                "incompressible": both(lambda m: statics.vertical_rate(c, p, m, STROKES)),
                "E = 7e8 Pa": both(lambda m: statics.compressible_vertical_rate(c, p, m, STROKES)),
                "E = 7e7 Pa": both(lambda m: statics.compressible_vertical_rate(c, soft, m, STROKES)),
            }
            for t, c in (("I", ic1), ("II", ic2))
        },
        thesis={f"type {t}": {"incompressible": [(0.0, rate[c])]} for t, c in (("I", "IC-I"), ("II", "IC-II"))},
    )

    def roll_curves(c):
        return {
            "incompressible": both(lambda m: statics.roll_stiffness(c, p, m, ANGLES)),
            "E = 7e8 Pa": both(lambda m: statics.compressible_roll_stiffness(c, p, m, ANGLES)),
            "E = 7e7 Pa": both(lambda m: statics.compressible_roll_stiffness(c, soft, m, ANGLES)),
        }

    # Table 3.3 at rest (0 rad, 0 m) on the nominal curves: the incompressible one, A_1 x 1.0
    figure(
        out,
        "fig_3_4",
        "Fig 3.4: roll stiffness of the interconnected configurations (thesis: Table 3.3)",
        "roll angle [rad]",
        "roll stiffness [kN m/rad]",
        ANGLES,
        {"IC-I": roll_curves(ic1), "IC-II, IC-IIa": roll_curves(ic2)},
        thesis={
            panel: {"incompressible": [(0.0, roll[c])]} for panel, c in (("IC-I", "IC-I"), ("IC-II, IC-IIa", "IC-II"))
        },
    )
    figure(
        out,
        "fig_3_5",
        "Fig 3.5: roll stiffness of the unconnected configurations (thesis: Table 3.3)",
        "roll angle [rad]",
        "roll stiffness [kN m/rad]",
        ANGLES,
        {c: roll_curves(configs.get(c)) for c in ("UC", "UC-RB")},
        thesis={c: {"incompressible": [(0.0, roll[c])]} for c in ("UC", "UC-RB")},
    )
    variants = {f"A_1 x {f}": _area_variant(p, f) for f in (0.95, 1.0, 1.05)}
    figure(
        out,
        "fig_3_6",
        "Fig 3.6: effect of the main piston area on the roll stiffness (thesis: Table 3.3)",
        "roll angle [rad]",
        "roll stiffness [kN m/rad]",
        ANGLES,
        {
            name: {k: both(lambda m: statics.roll_stiffness(c, v, m, ANGLES)) for k, v in variants.items()}
            for name, c in (("IC-I", ic1), ("IC-II, IC-IIa", ic2))
        },
        thesis={panel: {"A_1 x 1.0": [(0.0, roll[c])]} for panel, c in (("IC-I", "IC-I"), ("IC-II, IC-IIa", "IC-II"))},
    )
    figure(
        out,
        "fig_3_7",
        "Fig 3.7: effect of the main piston area on the vertical rate (thesis: Table 3.3)",
        "stroke x [m]",
        "vertical rate [kN/m]",
        STROKES,
        {
            "IC-II, IC-IIa": {
                k: both(lambda m: statics.vertical_rate(ic2, v, m, STROKES)) for k, v in variants.items()
            },
            "UC (type I)": {k: both(lambda m: statics.vertical_rate(uc, v, m, STROKES)) for k, v in variants.items()},
        },
        thesis={
            panel: {"A_1 x 1.0": [(0.0, rate[c])]} for panel, c in (("IC-II, IC-IIa", "IC-II"), ("UC (type I)", "UC"))
        },
    )
    return [f"fig_3_{i}" for i in range(2, 8)]


VELOCITIES = np.linspace(0.0, 0.6, 31)


def table_3_5(p: Parameters) -> tuple[list[Check], dict]:
    """Table 3.5 checks (published model, pipe length identified by least squares), absolute 0.03."""
    result = identification.identify_pipe_length(p)
    checks = []
    for cell in result.extra["cells"]:
        derived = identification.component_ratios(
            cell["config"], p, "derived", cell["velocity_m_per_s"], {"D": cell["diameter_m"]}
        )
        for name, t, pub, der in zip(("FDS/FDT", "FDC/FDT", "FDL/FDT"), cell["thesis"], cell["published"], derived):
            checks.append(
                Check(
                    f"{name} {cell['config']} D = {cell['diameter_m']} m, v = {cell['velocity_m_per_s']} m/s",
                    "Table 3.5",
                    t,
                    pub,
                    float(der),
                    0.03,
                )
            )
    return checks, {
        "pipe_length_m": result.estimates["pipe.length"],
        "standard_error_m": result.standard_errors["pipe.length"],
        "residual_norm": result.residual_norm,
    }


def roll_moment_check(p: Parameters) -> list[Check]:
    """Section 3.5: IC-IIa roll damping moment is nearly 43 % of IC-I's at 0.6 rad/s."""
    ratio = {
        m: damping.roll_moment(configs.get("IC-IIa"), p, m, [0.6], **THESIS_OIL)[0]["moment_nm"]
        / damping.roll_moment(configs.get("IC-I"), p, m, [0.6], **THESIS_OIL)[0]["moment_nm"]
        for m in MODELS
    }
    return [
        Check(
            "roll damping moment IC-IIa / IC-I at 0.6 rad/s",
            "section 3.5",
            0.43,
            ratio["published"],
            ratio["derived"],
            0.005,
        )
    ]


def _components(p: Parameters, name: str, valve: valves.Valve | None = None) -> dict:
    """FDS, FDC, FDL, FDT of ``name`` over :data:`VELOCITIES`, both models."""
    return {
        c.upper(): both(
            lambda m: [
                r[f"{c}_n"]
                for r in damping.characteristics(configs.get(name), p, m, VELOCITIES, valve=valve, **THESIS_OIL)
            ]
        )
        for c in ("fds", "fdc", "fdl", "fdt")
    }


def _ratios(components: dict) -> dict:
    """FDS/FDT, FDC/FDT, FDL/FDT of :func:`_components` (None at rest, where FDT is zero)."""
    return {
        f"{c}/FDT": {m: [a / t if t else None for a, t in zip(components[c][m], components["FDT"][m])] for m in MODELS}
        for c in ("FDS", "FDC", "FDL")
    }


#: the panels of Figs 3.12 and 3.13 by the configuration of Tables 3.5 and 3.6
PANELS = {"IC-I": "IC-I, IC-II", "IC-IIa": "IC-IIa"}


def _table_points(cells: dict) -> dict:
    """Tables 3.5 and 3.6 as the points of :func:`_ratios`' panels: (configuration, velocity) -> ratios."""
    points: dict = {}
    for (config, v), ratios in cells.items():
        for name, r in zip(("FDS/FDT", "FDC/FDT", "FDL/FDT"), ratios):
            points.setdefault(PANELS[config], {}).setdefault(name, []).append((v, r))
    return points


def damping_figures(out: Path, p: Parameters) -> list[str]:
    """Figs 3.8, 3.9, 3.12(a), 3.13(a) (forces, and their ratios with Table 3.5's cells at the pipe's
    diameter), 3.14 as CSV and PNG."""

    def fdt(name, m, valve=None):
        return [
            r["fdt_n"] for r in damping.characteristics(configs.get(name), p, m, VELOCITIES, valve=valve, **THESIS_OIL)
        ]

    figure(
        out,
        "fig_3_9",
        "Fig 3.9: vertical force-velocity characteristics",
        "strut velocity [m/s]",
        "damping force [kN]",
        VELOCITIES,
        {"FDT": {c: both(lambda m: fdt(c, m)) for c in ("IC-I", "IC-II", "IC-IIa")}},
    )
    components = {"IC-I, IC-II": _components(p, "IC-I"), "IC-IIa": _components(p, "IC-IIa")}
    figure(
        out,
        "fig_3_12",
        "Figs 3.12(a), 3.13(a): damping force components without valve",
        "strut velocity [m/s]",
        "force [kN]",
        VELOCITIES,
        components,
    )
    figure(
        out,
        "fig_3_12_ratios",
        f"Figs 3.12(a), 3.13(a) as ratios to FDT (thesis: Table 3.5, D = {p.pipe.diameter:g} m)",
        "strut velocity [m/s]",
        "ratio to FDT [-]",
        VELOCITIES,
        {panel: _ratios(c) for panel, c in components.items()},
        scale=1.0,
        thesis=_table_points({(c, v): r for (c, d, v), r in identification.TABLE_3_5.items() if d == p.pipe.diameter}),
    )
    curves = {
        c: both(lambda m: [r["moment_nm"] for r in damping.roll_moment(configs.get(c), p, m, VELOCITIES, **THESIS_OIL)])
        for c in ("UC", "IC-I", "IC-II", "IC-IIa")
    }
    curves["UC, damping valves"] = both(
        lambda m: [
            r["moment_nm"]
            for r in damping.roll_moment(configs.get("UC"), p, m, VELOCITIES, valves.DampingValve(), **THESIS_OIL)
        ]
    )
    figure(
        out,
        "fig_3_14",
        "Fig 3.14: roll damping moment",
        "roll velocity [rad/s]",
        "moment [kN m]",
        VELOCITIES,
        {"roll damping": curves},
    )
    uc = configs.get("UC")
    drops = np.linspace(0.0, 3e6, 61)
    ratios = (2.0, 2.5, 3.0)
    figure(
        out,
        "fig_3_8a",
        "Fig 3.8(a): total flow area of the UC strut's damping valve (eq 3.6)",
        "pressure drop [Pa]",
        "flow area [m^2]",
        drops,
        {
            "flow area": {
                f"G = {g}": {m: valves.area(valves.DampingValve(area_ratio=g), uc, p, drops) for m in MODELS}
                for g in ratios
            }
        },
        scale=1.0,
    )
    fv = {f"G = {g}": both(lambda m: fdt("UC", m, valves.DampingValve(area_ratio=g))) for g in ratios}
    fv["no valve"] = both(lambda m: fdt("UC", m))
    figure(
        out,
        "fig_3_8b",
        "Fig 3.8(b): force-velocity characteristics of the UC strut with damping valves",
        "strut velocity [m/s]",
        "damping force [kN]",
        VELOCITIES,
        {"FDT": fv},
    )
    return ["fig_3_8a", "fig_3_8b", "fig_3_9", "fig_3_12", "fig_3_12_ratios", "fig_3_14"]


def _crossing(x, a, b) -> float | None:
    """First ``x`` where ``a - b`` turns positive (linear interpolation); ``None`` if never."""
    d = np.asarray(a) - np.asarray(b)
    i = np.flatnonzero((d[:-1] <= 0) & (d[1:] > 0))
    if not i.size:
        return None
    k = i[0]
    return float(x[k] - d[k] * (x[k + 1] - x[k]) / (d[k + 1] - d[k]))


def table_3_6(p: Parameters) -> tuple[list[Check], dict]:
    """Table 3.6 with the identified valve defaults (published and derived), absolute 0.03."""
    checks, identified = [], {}
    valve = valves.InterconnectionValve()
    for name in ("IC-I", "IC-IIa"):
        fit = identification.identify_interconnection_valve(name, p)
        identified[name] = {
            "estimates": fit.estimates,
            "standard_errors": fit.standard_errors,
            "residual_norm": fit.residual_norm,
            "message": fit.message,
        }
        for (cfg, v), target in identification.TABLE_3_6.items():
            if cfg != name:
                continue
            rows = {
                m: damping.characteristics(configs.get(cfg), p, m, [v], valve=valve, **THESIS_OIL)[0] for m in MODELS
            }
            for label, key, t in zip(("FDS/FDT", "FDC/FDT", "FDL/FDT"), ("fds_n", "fdc_n", "fdl_n"), target):
                if cfg == "IC-IIa" and key == "fdc_n":
                    continue
                pub, der = (rows[m][key] / rows[m]["fdt_n"] for m in ("published", "derived"))
                checks.append(Check(f"{label} {cfg} with valve, v = {v} m/s", "Table 3.6", t, pub, der, 0.03))
    return checks, identified


def valve_text_checks(p: Parameters) -> list[Check]:
    """Section 3.4.2 and 3.5 statements on the normally-open valve (IC-I/IC-II)."""
    ic1, valve = configs.get("IC-I"), valves.InterconnectionValve()
    fine = np.linspace(0.02, 0.6, 59)
    with_valve = {m: damping.characteristics(ic1, p, m, fine, valve=valve, **THESIS_OIL) for m in MODELS}
    without = {m: damping.characteristics(ic1, p, m, [0.6], **THESIS_OIL)[0]["fdt_n"] for m in MODELS}
    share = {m: with_valve[m][-1]["fdt_n"] / without[m] for m in MODELS}
    cross = {
        m: _crossing(fine, [-r["fdl_n"] for r in with_valve[m]], [-r["fdc_n"] for r in with_valve[m]]) for m in MODELS
    }
    moment = {
        m: {
            k: np.array([r["moment_nm"] for r in damping.roll_moment(ic1, p, m, fine, v, **THESIS_OIL)])
            for k, v in (("valve", valve), ("none", None))
        }
        for m in MODELS
    }
    rise = {m: _crossing(fine, moment[m]["valve"], 1.01 * moment[m]["none"]) for m in MODELS}
    return [
        Check(
            "FDT with valve / FDT without at 0.6 m/s", "section 3.4.2", 0.28, share["published"], share["derived"], 0.03
        ),
        Check(
            "strut velocity above which FDL exceeds FDC in magnitude, with valve",
            "section 3.4.2",
            0.23,
            cross["published"],
            cross["derived"],
            0.03,
            "m/s",
        ),
        Check(
            "roll velocity above which valves raise the roll moment (by 1 %)",
            "section 3.5",
            0.28,
            rise["published"],
            rise["derived"],
            0.03,
            "rad/s",
        ),
    ]


def valve_figures(out: Path, p: Parameters) -> list[str]:
    """Figs 3.10(b), 3.11, 3.12(b), 3.13(b) (forces, and their ratios with Table 3.6), 3.15
    (normally-open valve) as CSV and PNG."""
    valve = valves.InterconnectionValve()

    held = valves.InterconnectionValve(closing_velocity=1e3, closed_velocity=2e3)  # stays at D

    def state(name, m, key, v=valve):
        c = configs.get(name)
        return [v.state(c, p, m, valves.pipe_flow(c, p, [x, x]))[key] for x in VELOCITIES]

    figure(
        out,
        "fig_3_10b",
        "Fig 3.10(b): total drop across the interconnecting pipe (eq 3.11)",
        "strut velocity [m/s]",
        "drop [MPa]",
        VELOCITIES,
        {
            n: {
                "with valve": both(lambda m: state(n, m, "total_drop_pa")),
                "valve open (D_v = D)": both(lambda m: state(n, m, "total_drop_pa", held)),
            }
            for n in ("IC-I", "IC-IIa")
        },
        scale=1e-6,
    )
    figure(
        out,
        "fig_3_11",
        "Fig 3.11: opening of the normally-open valve (eq 2.114)",
        "strut velocity [m/s]",
        "opening diameter [mm]",
        VELOCITIES,
        {"opening": {n: both(lambda m: state(n, m, "opening_m")) for n in ("IC-I", "IC-IIa")}},
        scale=1e3,
    )

    components = {"IC-I, IC-II": _components(p, "IC-I", valve), "IC-IIa": _components(p, "IC-IIa", valve)}
    figure(
        out,
        "fig_3_12b",
        "Figs 3.12(b), 3.13(b): damping force components with normally-open valves",
        "strut velocity [m/s]",
        "force [kN]",
        VELOCITIES,
        components,
    )
    figure(
        out,
        "fig_3_12b_ratios",
        "Figs 3.12(b), 3.13(b) as ratios to FDT (thesis: Table 3.6)",
        "strut velocity [m/s]",
        "ratio to FDT [-]",
        VELOCITIES,
        {panel: _ratios(c) for panel, c in components.items()},
        scale=1.0,
        thesis=_table_points(identification.TABLE_3_6),
    )
    figure(
        out,
        "fig_3_15",
        "Fig 3.15: roll damping moment without and with valves in the pipes",
        "roll velocity [rad/s]",
        "moment [kN m]",
        VELOCITIES,
        {
            n: {
                label: both(
                    lambda m: [
                        r["moment_nm"] for r in damping.roll_moment(configs.get(n), p, m, VELOCITIES, v, **THESIS_OIL)
                    ]
                )
                for label, v in (("no valve", None), ("valves", valve))
            }
            for n in ("IC-I", "IC-IIa")
        },
    )
    return ["fig_3_10b", "fig_3_11", "fig_3_12b", "fig_3_12b_ratios", "fig_3_15"]


#: why Table 3.4's lightest load without the ride-height valve is missed (both strut types)
DEFLECTION = Note(
    "erratum",
    "The table's deflections are the load over the static stiffness, (P_40 - P_a) V_40 / (n P_40 A_FP) "
    "by eqs 3.2-3.3; eq 3.4, which the published model evaluates, prints V_40 / (n A_FP), the same only if the "
    "load were P_40 A_e (the absolute pressure, as eq 3.5 also takes it). The two part by P_a / P_40, most at the "
    "lightest load, where this cell leaves the table's 0.005 m precision.",
    ("3.4", "3.5"),
    lambda c: c.item.startswith("static_deflection_m"),
)
#: why Table 3.6 is missed
VALVE_TABLE = Note(
    "unstated reading",
    "The normally-open valve's minimum opening and pressure thresholds are unstated; identified "
    "from this table (Identified, below), no setting of eqs 2.113-2.114 meets it: once the valve is at its minimum "
    "opening its turbulent drop grows as Q^2, like the orifices', so the ratios stop changing, while the table's "
    "keep growing up to 0.6 m/s and already move at 0.1-0.2 m/s (an opening that falls to about 6 mm by 0.1 m/s "
    "and keeps shrinking to 3 mm at 0.6 m/s). The derived model gives FDL the derivation's sign, "
    "dissipative: there the closing valve raises FDT, and the ratios fall below 1.",
    ("2.113", "2.114", "3.11", "2.32"),
)
#: why the statements of sections 3.4.2 and 3.5 on the valve are missed
VALVE_TEXT = Note(
    "unstated reading",
    "The three statements rest on the valve of Table 3.6 (above): with the settings identified "
    "from that table the published valve closes later than they say. In the derived model, with FDL's sign from the "
    "derivation, the closing valve raises FDT instead of lowering it, and FDL never exceeds FDC in the "
    "magnitude the statement compares.",
    ("2.113", "2.114", "2.32"),
)


def run(out: Path, p: Parameters, results: Results) -> None:
    """Chapter 3's tables, stated values, identifications and figures, and the notes on its misses."""
    results.checks.update(
        {
            "Table 3.3": table_3_3(p),
            "Table 3.4 (type I)": table_3_4(p, "IC-I"),
            "Table 3.4 (type II)": table_3_4(p, "IC-II"),
            "Section 3.2 text": text_checks(p),
        }
    )
    results.checks["Table 3.5"], results.identified["pipe.length"] = table_3_5(p)
    results.checks["Section 3.5 text"] = roll_moment_check(p)
    results.checks["Table 3.6"], results.identified["interconnection valve"] = table_3_6(p)
    results.checks["Sections 3.4.2 and 3.5 text (valve)"] = valve_text_checks(p)
    results.notes.update(
        {
            "Table 3.4 (type I)": [DEFLECTION],
            "Table 3.4 (type II)": [DEFLECTION],
            "Table 3.6": [VALVE_TABLE],
            "Sections 3.4.2 and 3.5 text (valve)": [VALVE_TEXT],
        }
    )
    results.figures.extend(figures(out, p) + damping_figures(out, p) + valve_figures(out, p))
