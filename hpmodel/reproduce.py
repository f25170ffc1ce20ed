"""``hpmodel reproduce``: every thesis table and figure reproduced so far.

Writes, below the output folder, one CSV per table and one CSV and PNG per
figure, and ``report.md`` / ``summary.json`` setting each thesis value beside
the published model (which should reproduce it) and the derived model (which
may differ; ``docs/errata.md`` says why).

Reproduced: Tables 3.3, 3.4, 3.5, 3.6; Figs 3.2-3.7 (incompressible and compressible); Figs 3.8
(damping valve), 3.9, 3.10(b), 3.11, 3.12, 3.13, 3.14, 3.15; Figs 4.3-4.9 (a), (b) and (c) with the
peaks and frequencies of section 4.3, and the readings of chapter 4 (N_u, gravity term) beside them;
Figs 4.10-4.15 and Tables 4.1-4.4 (transmissibility).
"""
from __future__ import annotations

import csv
import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hpmodel import (chapter4, configs, console, damping, excitation, identification, ride, simulation, statics, thesis,
                     transmissibility as tr, valves, vehicle)
from hpmodel.model import MODELS
from hpmodel.params import Parameters

#: the thesis' assumption set, under which its values are reproduced: oil without a pressure floor,
#: struts without stops, tyres that never leave the road (the section "Physical limits" says where
#: that set leaves physics and gives the physical model's values beside)
THESIS_OIL = {"cavitation": False}
THESIS = vehicle.THESIS
STROKES = np.linspace(-0.1, 0.1, 41)
ANGLES = np.linspace(-0.1, 0.1, 41)


@dataclass
class Check:
    """One thesis value beside ours; ``None`` where our model never reaches the stated event."""

    item: str
    source: str
    thesis: float
    published: float | None
    derived: float | None
    tolerance: float  # on |published - thesis|
    unit: str = ""

    @property
    def ok(self) -> bool:
        return self.published is not None and bool(abs(self.published - self.thesis) <= self.tolerance)

    def as_dict(self) -> dict:
        return {"item": self.item, "source": self.source, "unit": self.unit, "thesis": self.thesis,
                "published": _value(self.published), "derived": _value(self.derived),
                "tolerance": self.tolerance, "reproduced": bool(self.ok)}


def _value(x: float | None) -> float | None:
    return None if x is None else float(x)


def _text(x: float | None) -> str:
    return "never" if x is None else f"{x:.6g}"


def _write_csv(path: Path, header: list[str], rows) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)


def table_3_3(p: Parameters) -> list[Check]:
    """Table 3.3 checks (load in kg, rates in the table's kN units converted to SI)."""
    checks = []
    rows = {m: {c: statics.static_properties(configs.get(c), p, m) for c in configs.PRESETS} for m in MODELS}
    for field, values in thesis.TABLE_3_3.items():
        for config, value in values.items():
            checks.append(Check(f"{field} {config}", "Table 3.3", value, rows["published"][config][field],
                                rows["derived"][config][field], thesis.REL_TOL * value))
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
            for j, (field, scale, unit, tol) in enumerate((
                    ("natural_frequency_rad_s", 1.0, "rad/s", None),
                    ("static_stiffness_n_per_m", 1e-3, "kN/m", None),
                    ("static_deflection_m", 1.0, "m", 0.005))):
                checks.append(Check(f"{field} {label}", "Table 3.4", ref[j],
                                    res["published"][i][field] * scale, res["derived"][i][field] * scale,
                                    tol if tol else thesis.REL_TOL * ref[j], unit))
    return checks


def text_checks(p: Parameters) -> list[Check]:
    """Statements of section 3.2 with numbers."""
    row = {m: {c: statics.static_properties(configs.get(c), p, m) for c in ("IC-I", "IC-II")} for m in MODELS}
    out = []
    label, source, value = thesis.TEXT["natural_frequency_hz"]
    out.append(Check(label, source, value, row["published"]["IC-I"]["natural_frequency_rad_s"] / (2 * np.pi),
                     row["derived"]["IC-I"]["natural_frequency_rad_s"] / (2 * np.pi), 0.05, "Hz"))
    for key, config in (("gas_volume_type_i_m3", "IC-I"), ("gas_volume_type_ii_m3", "IC-II")):
        label, source, value = thesis.TEXT[key]
        out.append(Check(label, source, value, row["published"][config]["gas_volume_m3"],
                         row["derived"][config]["gas_volume_m3"], 0.00005, "m^3"))
    label, source, value = thesis.TEXT["roll_ic2_below_ic1"]
    drop = {m: 1 - row[m]["IC-II"]["roll_stiffness_nm_per_rad"] / row[m]["IC-I"]["roll_stiffness_nm_per_rad"]
            for m in MODELS}
    out.append(Check(label, source, value, drop["published"], drop["derived"], 0.005))
    for key, modulus in (("roll_ic2_below_ic1_e7e8", 7e8), ("roll_ic2_below_ic1_e7e7", 7e7)):
        label, source, value = thesis.TEXT[key]
        q = p.replace({"fluid.bulk_modulus": modulus})
        drop = {m: 1 - statics.compressible_roll_stiffness(configs.get("IC-II"), q, m, [0.0])[0]
                / statics.compressible_roll_stiffness(configs.get("IC-I"), q, m, [0.0])[0] for m in MODELS}
        out.append(Check(label, source, value, drop["published"], drop["derived"], 0.005))
    return out


def _figure(out: Path, name: str, title: str, xlabel: str, ylabel: str, x, series: dict[str, dict], scale=1e-3):
    """Write ``name``.csv and ``name``.png: one panel per group of series, published solid, derived dashed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    header, columns = [xlabel], [np.asarray(x)]
    entries = max(2 * len(curves) for curves in series.values())
    fig, axes = plt.subplots(1, len(series), figsize=(max(7.5, 5.5 * len(series)), 4 + 0.16 * entries), squeeze=False)
    for ax, (panel, curves) in zip(axes[0], series.items()):
        for label, by_model in curves.items():
            for model, style in (("published", "-"), ("derived", "--")):
                y = np.full(len(x), np.nan) if by_model[model] is None else np.array(
                    [np.nan if v is None else v for v in by_model[model]], dtype=float)   # a failed point is a gap
                ax.plot(x, y * scale, style, label=f"{label} ({model})")
                header.append(f"{panel}: {label} [{model}]")
                columns.append(y)
        ax.set(title=panel, xlabel=xlabel, ylabel=ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)   # below: never on the data
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out / f"{name}.png", dpi=110)
    plt.close(fig)
    rows = [["" if np.isnan(v) else v for v in row] for row in np.column_stack(columns).tolist()]
    _write_csv(out / f"{name}.csv", header, rows)


def _both(fn) -> dict:
    return {m: fn(m) for m in MODELS}


def _area_variant(p: Parameters, factor: float) -> Parameters:
    """A_1 scaled by ``factor`` with A_e held, so A_3 follows (section 3.2.1, Figs 3.6-3.7)."""
    a1 = p.strut.main_piston_area * factor
    return p.replace({"strut.main_piston_area": a1, "strut.annular_area": a1 - p.strut.effective_area})


def figures(out: Path, p: Parameters) -> list[str]:
    """Figs 3.2-3.7 as CSV and PNG; returns their names."""
    uc, ic1, ic2 = configs.get("UC"), configs.get("IC-I"), configs.get("IC-II")
    nominal = statics.nominal_load(p)
    _figure(out, "fig_3_2", "Fig 3.2: vertical rate with ride-height valve, load varied", "stroke x [m]",
            "vertical rate [kN/m]", STROKES,
            {f"type {t}": {f"{f:.2f} W": _both(lambda m: statics.vertical_rate(c, p, m, STROKES, f * nominal, True))
                           for f in thesis.LOAD_FACTORS}
             for t, c in (("I", ic1), ("II", ic2))})
    soft = p.replace({"fluid.bulk_modulus": 7e7})
    _figure(out, "fig_3_3", "Fig 3.3: effect of oil compressibility on the vertical rate", "stroke x [m]",
            "vertical rate [kN/m]", STROKES,
            {f"type {t}": {
                "incompressible": _both(lambda m: statics.vertical_rate(c, p, m, STROKES)),
                "E = 7e8 Pa": _both(lambda m: statics.compressible_vertical_rate(c, p, m, STROKES)),
                "E = 7e7 Pa": _both(lambda m: statics.compressible_vertical_rate(c, soft, m, STROKES)),
            } for t, c in (("I", ic1), ("II", ic2))})
    def roll_curves(c):
        return {"incompressible": _both(lambda m: statics.roll_stiffness(c, p, m, ANGLES)),
                "E = 7e8 Pa": _both(lambda m: statics.compressible_roll_stiffness(c, p, m, ANGLES)),
                "E = 7e7 Pa": _both(lambda m: statics.compressible_roll_stiffness(c, soft, m, ANGLES))}

    _figure(out, "fig_3_4", "Fig 3.4: roll stiffness of the interconnected configurations", "roll angle [rad]",
            "roll stiffness [kN m/rad]", ANGLES, {"IC-I": roll_curves(ic1), "IC-II, IC-IIa": roll_curves(ic2)})
    _figure(out, "fig_3_5", "Fig 3.5: roll stiffness of the unconnected configurations", "roll angle [rad]",
            "roll stiffness [kN m/rad]", ANGLES,
            {c: roll_curves(configs.get(c)) for c in ("UC", "UC-RB")})
    variants = {f"A_1 x {f}": _area_variant(p, f) for f in (0.95, 1.0, 1.05)}
    _figure(out, "fig_3_6", "Fig 3.6: effect of the main piston area on the roll stiffness", "roll angle [rad]",
            "roll stiffness [kN m/rad]", ANGLES,
            {name: {k: _both(lambda m: statics.roll_stiffness(c, v, m, ANGLES)) for k, v in variants.items()}
             for name, c in (("IC-I", ic1), ("IC-II, IC-IIa", ic2))})
    _figure(out, "fig_3_7", "Fig 3.7: effect of the main piston area on the vertical rate", "stroke x [m]",
            "vertical rate [kN/m]", STROKES,
            {"IC-II, IC-IIa": {k: _both(lambda m: statics.vertical_rate(ic2, v, m, STROKES))
                               for k, v in variants.items()},
             "UC (type I)": {k: _both(lambda m: statics.vertical_rate(uc, v, m, STROKES))
                             for k, v in variants.items()}})
    return [f"fig_3_{i}" for i in range(2, 8)]


VELOCITIES = np.linspace(0.0, 0.6, 31)


def table_3_5(p: Parameters) -> tuple[list[Check], dict]:
    """Table 3.5 checks (published model, pipe length identified by least squares), absolute 0.03."""
    result = identification.identify_pipe_length(p)
    checks = []
    for cell in result.extra["cells"]:
        derived = identification.component_ratios(cell["config"], p, "derived", cell["velocity_m_per_s"],
                                                  {"D": cell["diameter_m"]})
        for name, t, pub, der in zip(("FDS/FDT", "FDC/FDT", "FDL/FDT"), cell["thesis"], cell["published"], derived):
            checks.append(Check(f"{name} {cell['config']} D = {cell['diameter_m']} m, v = "
                                f"{cell['velocity_m_per_s']} m/s", "Table 3.5", t, pub, float(der), 0.03))
    return checks, {"pipe_length_m": result.estimates["pipe.length"],
                    "standard_error_m": result.standard_errors["pipe.length"],
                    "residual_norm": result.residual_norm}


def roll_moment_check(p: Parameters) -> list[Check]:
    """Section 3.5: IC-IIa roll damping moment is nearly 43 % of IC-I's at 0.6 rad/s."""
    ratio = {m: damping.roll_moment(configs.get("IC-IIa"), p, m, [0.6], **THESIS_OIL)[0]["moment_nm"]
             / damping.roll_moment(configs.get("IC-I"), p, m, [0.6], **THESIS_OIL)[0]["moment_nm"] for m in MODELS}
    return [Check("roll damping moment IC-IIa / IC-I at 0.6 rad/s", "section 3.5", 0.43,
                  ratio["published"], ratio["derived"], 0.005)]


def _components(p: Parameters, name: str, valve: valves.Valve | None = None) -> dict:
    """FDS, FDC, FDL, FDT of ``name`` over :data:`VELOCITIES`, both models."""
    return {c.upper(): _both(lambda m: [r[f"{c}_n"] for r in damping.characteristics(
        configs.get(name), p, m, VELOCITIES, valve=valve, **THESIS_OIL)]) for c in ("fds", "fdc", "fdl", "fdt")}


def damping_figures(out: Path, p: Parameters) -> list[str]:
    """Figs 3.8, 3.9, 3.12(a), 3.13(a), 3.14 as CSV and PNG."""
    def fdt(name, m, valve=None):
        return [r["fdt_n"] for r in damping.characteristics(configs.get(name), p, m, VELOCITIES, valve=valve, **THESIS_OIL)]

    _figure(out, "fig_3_9", "Fig 3.9: vertical force-velocity characteristics", "strut velocity [m/s]",
            "damping force [kN]", VELOCITIES,
            {"FDT": {c: _both(lambda m: fdt(c, m)) for c in ("IC-I", "IC-II", "IC-IIa")}})
    _figure(out, "fig_3_12", "Figs 3.12(a), 3.13(a): damping force components without valve",
            "strut velocity [m/s]", "force [kN]", VELOCITIES,
            {"IC-I, IC-II": _components(p, "IC-I"), "IC-IIa": _components(p, "IC-IIa")})
    curves = {c: _both(lambda m: [r["moment_nm"] for r in damping.roll_moment(configs.get(c), p, m, VELOCITIES, **THESIS_OIL)])
              for c in ("UC", "IC-I", "IC-II", "IC-IIa")}
    curves["UC, damping valves"] = _both(lambda m: [r["moment_nm"] for r in damping.roll_moment(
        configs.get("UC"), p, m, VELOCITIES, valves.DampingValve(), **THESIS_OIL)])
    _figure(out, "fig_3_14", "Fig 3.14: roll damping moment", "roll velocity [rad/s]", "moment [kN m]",
            VELOCITIES, {"roll damping": curves})
    uc = configs.get("UC")
    drops = np.linspace(0.0, 3e6, 61)
    ratios = (2.0, 2.5, 3.0)
    _figure(out, "fig_3_8a", "Fig 3.8(a): total flow area of the UC strut's damping valve (eq 3.6)",
            "pressure drop [Pa]", "flow area [m^2]", drops,
            {"flow area": {f"G = {g}": {m: valves.area(valves.DampingValve(area_ratio=g), uc, p, drops)
                                        for m in MODELS} for g in ratios}}, scale=1.0)
    fv = {f"G = {g}": _both(lambda m: fdt("UC", m, valves.DampingValve(area_ratio=g))) for g in ratios}
    fv["no valve"] = _both(lambda m: fdt("UC", m))
    _figure(out, "fig_3_8b", "Fig 3.8(b): force-velocity characteristics of the UC strut with damping valves",
            "strut velocity [m/s]", "damping force [kN]", VELOCITIES, {"FDT": fv})
    return ["fig_3_8a", "fig_3_8b", "fig_3_9", "fig_3_12", "fig_3_14"]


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
        identified[name] = {"estimates": fit.estimates, "standard_errors": fit.standard_errors,
                            "residual_norm": fit.residual_norm, "message": fit.message}
        for (cfg, v), target in identification.TABLE_3_6.items():
            if cfg != name:
                continue
            rows = {m: damping.characteristics(configs.get(cfg), p, m, [v], valve=valve, **THESIS_OIL)[0] for m in MODELS}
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
    cross = {m: _crossing(fine, [-r["fdl_n"] for r in with_valve[m]], [-r["fdc_n"] for r in with_valve[m]])
             for m in MODELS}
    moment = {m: {k: np.array([r["moment_nm"] for r in damping.roll_moment(ic1, p, m, fine, v, **THESIS_OIL)])
                  for k, v in (("valve", valve), ("none", None))} for m in MODELS}
    rise = {m: _crossing(fine, moment[m]["valve"], 1.01 * moment[m]["none"]) for m in MODELS}
    return [
        Check("FDT with valve / FDT without at 0.6 m/s", "section 3.4.2", 0.28, share["published"],
              share["derived"], 0.03),
        Check("strut velocity above which FDL exceeds FDC in magnitude, with valve", "section 3.4.2", 0.23, cross["published"],
              cross["derived"], 0.03, "m/s"),
        Check("roll velocity above which valves raise the roll moment (by 1 %)", "section 3.5", 0.28,
              rise["published"], rise["derived"], 0.03, "rad/s"),
    ]


def valve_figures(out: Path, p: Parameters) -> list[str]:
    """Figs 3.10(b), 3.11, 3.12(b), 3.13(b), 3.15 (normally-open valve) as CSV and PNG."""
    valve = valves.InterconnectionValve()

    held = valves.InterconnectionValve(closing_velocity=1e3, closed_velocity=2e3)   # stays at D

    def state(name, m, key, v=valve):
        c = configs.get(name)
        return [v.state(c, p, m, valves.pipe_flow(c, p, [x, x]))[key] for x in VELOCITIES]

    _figure(out, "fig_3_10b", "Fig 3.10(b): total drop across the interconnecting pipe (eq 3.11)",
            "strut velocity [m/s]", "drop [MPa]", VELOCITIES,
            {n: {"with valve": _both(lambda m: state(n, m, "total_drop_pa")),
                 "valve open (D_v = D)": _both(lambda m: state(n, m, "total_drop_pa", held))} for n in ("IC-I", "IC-IIa")}, scale=1e-6)
    _figure(out, "fig_3_11", "Fig 3.11: opening of the normally-open valve (eq 2.114)", "strut velocity [m/s]",
            "opening diameter [mm]", VELOCITIES,
            {"opening": {n: _both(lambda m: state(n, m, "opening_m")) for n in ("IC-I", "IC-IIa")}}, scale=1e3)

    _figure(out, "fig_3_12b", "Figs 3.12(b), 3.13(b): damping force components with normally-open valves",
            "strut velocity [m/s]", "force [kN]", VELOCITIES,
            {"IC-I, IC-II": _components(p, "IC-I", valve), "IC-IIa": _components(p, "IC-IIa", valve)})
    _figure(out, "fig_3_15", "Fig 3.15: roll damping moment without and with valves in the pipes",
            "roll velocity [rad/s]", "moment [kN m]", VELOCITIES,
            {n: {label: _both(lambda m: [r["moment_nm"] for r in damping.roll_moment(
                configs.get(n), p, m, VELOCITIES, v, **THESIS_OIL)]) for label, v in (("no valve", None), ("valves", valve))}
             for n in ("IC-I", "IC-IIa")})
    return ["fig_3_10b", "fig_3_11", "fig_3_12b", "fig_3_15"]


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
def time_responses(out: Path, p: Parameters) -> tuple[dict[str, list[Check]], list[str]]:
    """Figs 4.3-4.9 (a: no valves, b: damping valves, c: interconnection valves) and the values of
    section 4.3."""
    runs = {(n, m, v, k): chapter4.run(p, n, m, v, k) for n in configs.PRESETS for m in MODELS for v in chapter4.VALVES
            for k in chapter4.EXCITATIONS if v != "interconnection" or configs.get(n).interconnected}
    tol = thesis.TIME_REL_TOL
    step = [Check(f"peak sprung roll, {n}", "section 4.3.1", value, chapter4.measure(runs[(n, "published", "none", "lateral")],
                  "peak_roll_rad"), chapter4.measure(runs[(n, "derived", "none", "lateral")], "peak_roll_rad"), tol * value, "rad")
            for n, value in thesis.SECTION_4_3_1["peak_roll_rad"].items()]
    frequency = {(n, m): chapter4.frequencies(p, n, m, THESIS, runs[(n, m, "none", "lateral")])
                 for n in thesis.SECTION_4_3_1["roll_frequency_hz"] for m in MODELS}
    step += [Check(f"roll frequency ({label}), {n}", "section 4.3.1", value, frequency[(n, "published")][how],
                   frequency[(n, "derived")][how], tol * value, "Hz")
             for how, label in chapter4.FREQUENCY_READINGS for n, value in thesis.SECTION_4_3_1["roll_frequency_hz"].items()]
    bumps = []
    for quantity, values in thesis.SECTION_4_3_2.items():
        kind = "out" if quantity.startswith("peak_roll") else "in"
        for (n, valve), value in values.items():
            phase = "in-phase" if kind == "in" else "out-of-phase"
            label = f"{quantity.replace('_', ' ')}, {n}{' with damping valves' if valve else ''}, {phase} bump"
            v = "damping" if valve else "none"
            bumps.append(Check(label, "section 4.3.2", value, chapter4.measure(runs[(n, "published", v, kind)], quantity),
                               chapter4.measure(runs[(n, "derived", v, kind)], quantity), tol * value))
    names = []
    for fig, (kind, key, ylabel) in TIME_FIGURES.items():
        def series(n, m, v):
            r = runs[(n, m, v, kind)]
            return None if r is None else r[key]
        panels = {f"({letter}) {'no' if v == 'none' else v} valves": {n: {m: series(n, m, v) for m in MODELS}
                                                                      for n in configs.PRESETS
                                             if (n, "derived", v, kind) in runs}
                  for letter, v in zip("abc", chapter4.VALVES)}
        exc = chapter4.EXCITATIONS[kind].label
        _figure(out, fig, f"Fig {fig[4:].replace('_', '.')}: {ylabel.split(' [')[0]}, {exc}", "time [s]", ylabel,
                chapter4.GRID, panels, scale=1.0)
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


def readings(p: Parameters) -> dict[str, list[Check]]:
    """The values of section 4.3.1 (peak roll, the roll frequency read three ways) and of section 4.3.2's
    out-of-phase bump without valves, under each of :data:`READINGS`."""
    tol = thesis.TIME_REL_TOL
    out = {}
    for reading, (changes, values) in READINGS.items():
        a = dataclasses.replace(THESIS, **changes)
        q = p.replace(values)
        rows = []
        for n in configs.PRESETS:
            steps = {m: chapter4.run(q, n, m, "none", "lateral", a) for m in MODELS}
            peak = thesis.SECTION_4_3_1["peak_roll_rad"][n]
            rows.append(Check(f"peak sprung roll, {n}", "section 4.3.1", peak, chapter4.measure(steps["published"],
                              "peak_roll_rad"), chapter4.measure(steps["derived"], "peak_roll_rad"), tol * peak, "rad"))
            freq = thesis.SECTION_4_3_1["roll_frequency_hz"][n]
            read = {m: chapter4.frequencies(q, n, m, a, steps[m]) for m in MODELS}
            rows += [Check(f"roll frequency ({label}), {n}", "section 4.3.1", freq, read["published"][how],
                           read["derived"][how], tol * freq, "Hz") for how, label in chapter4.FREQUENCY_READINGS]
        for quantity in ("peak_roll_rad", "peak_roll_acceleration"):
            for (n, valve), value in thesis.SECTION_4_3_2[quantity].items():
                if valve:
                    continue
                bump = {m: chapter4.measure(chapter4.run(q, n, m, "none", "out", a), quantity) for m in MODELS}
                rows.append(Check(f"{quantity.replace('_', ' ')}, {n}, out-of-phase bump", "section 4.3.2", value,
                                  bump["published"], bump["derived"], tol * value))
        out[reading] = rows
    return out


def compressible_figure(out: Path, p: Parameters) -> str:
    """Fig 4.8 with compressible struts (derived model): incompressible, E = 7e8 and 7e7 Pa."""

    def roll(name, modulus):
        system = vehicle.VehicleSystem(configs.get(name), p if modulus is None else p.replace(
            {"fluid.bulk_modulus": modulus, "fluid.entrained_air": 0.0}), "derived", assumptions=THESIS,
            compressible=modulus is not None)
        r = simulation.simulate(system, chapter4.EXCITATIONS["out"], chapter4.DURATION, chapter4.STEP)
        return r["theta_s"] if r.success else None

    panels = {name: {label: {"published": None, "derived": roll(name, e)}
                     for label, e in (("incompressible", None), ("E = 7e8 Pa", 7e8), ("E = 7e7 Pa", 7e7))}
              for name in ("IC-I", "IC-IIa")}
    _figure(out, "fig_4_8_compressible", "Fig 4.8 with compressible struts (derived model, eqs 2.33-2.40)",
            "time [s]", "sprung roll angle [rad]", chapter4.GRID, panels, scale=1.0)
    return "fig_4_8_compressible"


#: Figs 4.10-4.15: (mode, valves) of each figure
TRANSMISSIBILITY_FIGURES = {"fig_4_10": ("vertical", "none"), "fig_4_11": ("vertical", "damping"),
                            "fig_4_12": ("vertical", "interconnection"), "fig_4_13": ("roll", "none"),
                            "fig_4_14": ("roll", "damping"), "fig_4_15": ("roll", "interconnection")}


def _transmissibility(p: Parameters, name: str, model: str, valve: str, mode: str) -> list[dict] | None:
    """One transmissibility curve (a frequency that fails is a gap in it), or None where the model
    cannot even be linearised."""
    system = vehicle.VehicleSystem(configs.get(name), p, model, chapter4.VALVES[valve], THESIS)
    try:
        return tr.transmissibility(system, tr.FREQUENCIES, mode)
    except (simulation.SimulationError, RuntimeError):
        return None


def transmissibility_checks(out: Path, p: Parameters) -> tuple[list[Check], list[str]]:
    """Figs 4.10-4.15 and Tables 4.1-4.4 (peak frequencies), and the peaks stated in section 4.5."""
    vertical = ("UC", "IC-I", "IC-IIa")            # Tables 4.1-4.2: UC = UC-RB, IC-I = IC-II columns
    wanted = {(n, v, mode) for mode, names in (("vertical", vertical), ("roll", tuple(configs.PRESETS)))
              for n in names for v in chapter4.VALVES if v != "interconnection" or configs.get(n).interconnected}
    curves = {(n, m, v, mode): _transmissibility(p, n, m, v, mode) for n, v, mode in sorted(wanted) for m in MODELS}

    def peak(key, body):
        rows = curves[key]
        return None if rows is None else tr.peak_frequency(rows, body)

    checks = []
    table = {("vertical", "sprung"): "Table 4.1", ("vertical", "unsprung"): "Table 4.2",
             ("roll", "sprung"): "Table 4.3", ("roll", "unsprung"): "Table 4.4"}
    for (mode, body), values in thesis.SECTION_4_5.items():
        for (n, v), value in values.items():
            checks.append(Check(f"{mode} {body} peak frequency, {n}, {'no' if v == 'none' else v} valves",
                                table[(mode, body)], value, peak((n, "published", v, mode), body),
                                peak((n, "derived", v, mode), body), thesis.TIME_REL_TOL * value, "Hz"))
    for n, value in thesis.SECTION_4_5_PEAKS.items():
        magnitude = {m: None if curves[(n, m, "none", "vertical")] is None else
                     max((r["sprung"] for r in curves[(n, m, "none", "vertical")] if r["success"]), default=None)
                     for m in MODELS}
        checks.append(Check(f"peak vertical sprung transmissibility, {n}", "section 4.5", value,
                            magnitude["published"], magnitude["derived"], thesis.TIME_REL_TOL * value))
    names = []
    for fig, (mode, valve) in TRANSMISSIBILITY_FIGURES.items():
        chosen = [n for n in (vertical if mode == "vertical" else configs.PRESETS) if (n, "derived", valve, mode) in curves]
        panels = {f"({letter}) {body} mass": {n: {m: None if curves[(n, m, valve, mode)] is None else
                                                  [r[body] for r in curves[(n, m, valve, mode)]] for m in MODELS}
                                              for n in chosen}
                  for letter, body in (("a", "sprung"), ("b", "unsprung"))}
        label = "no" if valve == "none" else valve
        _figure(out, fig, f"Fig {fig[4:].replace('_', '.')}: {mode} transmissibility, {label} valves",
                "frequency [Hz]", f"{mode} transmissibility [-]", tr.FREQUENCIES, panels, scale=1.0)
        names.append(fig)
    return checks, names, curves


#: what each chapter-4 run is judged by in the physical-limits section
LIMIT_MEASURES = {"lateral": ("peak sprung roll", "rad", lambda r: float(np.max(np.abs(r["theta_s"])))),
                  "in": ("peak sprung acceleration", "m/s^2", lambda r: float(np.max(np.abs(r["xdd_s"])))),
                  "out": ("peak sprung roll", "rad", lambda r: float(np.max(np.abs(r["theta_s"]))))}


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
        rows.append({"item": item, "source": source, "thesis_set": _value(thesis_set), "physical": _value(physical),
                     "unit": unit, "limits_reached": limits, "physical_point": bool(ok)})

    floor = p.fluid.vapour_pressure
    for name in configs.PRESETS:
        config = configs.get(name)
        for label, valve in valves.variants(config):
            label = "no" if label == "none" else label
            vertical, roll = (damping.cavitation_onset(config, p, mode, valve) for mode in damping.MODES)
            # in roll one strut extends while the other compresses: one onset (mirror symmetry)
            for what, onset in (("vertical compression", vertical["compression"]),
                                ("vertical extension", vertical["extension"]), ("roll", roll["compression"])):
                row(f"cavitation onset, {name}, {label} valves, {what}", "Figs 3.8-3.15", None, onset, "m/s",
                    "strut velocity at which a chamber reaches the vapour pressure",
                    onset is None or abs(onset) > 0.6)
            for key, velocity, unit, what, call in (
                    ("fdt_n", 0.6, "N", "FDT at 0.6 m/s (vertical, compression)", damping.characteristics),
                    ("fdt_n", -0.6, "N", "FDT at -0.6 m/s (vertical, extension)", damping.characteristics),
                    ("moment_nm", 0.6, "N m", "roll damping moment at 0.6 rad/s", damping.roll_moment)):
                thesis_row, physical_row = (call(config, p, "derived", [velocity], valve=valve, cavitation=c)[0]
                                            for c in (False, True))
                low = thesis_row["min_pressure_pa"]
                row(f"{what}, {name}, {label} valves", "Figs 3.9, 3.12-3.15", thesis_row[key], physical_row[key], unit,
                    f"lowest chamber pressure {low / 1e3:.4g} kPa ({thesis_row['min_pressure_chamber']})"
                    if low < floor else "none", low >= floor)
    cells = [(f"D = {d} m", "Table 3.5", cfg, p.replace({"pipe.diameter": d}), v, None)
             for cfg, d, v in identification.TABLE_3_5]
    cells += [("with valve", "Table 3.6", cfg, p, v, valves.InterconnectionValve()) for cfg, v in identification.TABLE_3_6]
    for what, source, cfg, q, v, valve in cells:
        thesis_row, physical_row = (damping.characteristics(configs.get(cfg), q, "derived", [v], valve=valve,
                                                            cavitation=c)[0] for c in (False, True))
        low = thesis_row["min_pressure_pa"]
        row(f"FDS/FDT {cfg} {what}, v = {v} m/s", source, thesis_row["fds_n"] / thesis_row["fdt_n"],
            physical_row["fds_n"] / physical_row["fdt_n"], "",
            f"lowest chamber pressure {low / 1e3:.4g} kPa ({thesis_row['min_pressure_chamber']})" if low < floor
            else "none", low >= floor)
    for (n, m, v, kind), r in runs.items():
        if m != "derived" or r is None:
            continue
        label, unit, measure = LIMIT_MEASURES[kind]
        block = r.validity
        physical = chapter4.run(p, n, m, v, kind, vehicle.Assumptions())
        row(f"{label}, {n}, {'no' if v == 'none' else v} valves, {chapter4.EXCITATIONS[kind].label}", "Figs 4.3-4.9",
            measure(r),
            None if physical is None else measure(physical), unit, _limits_text(block), not block["warnings"])
    for (n, m, v, mode), curve in curves.items():
        if m != "derived" or curve is None:
            continue
        block = tr.validity(curve)
        value = tr.peak_frequency(curve, "sprung")
        # no limit reached: the stops and the lift-off law are exactly zero there, so the physical curve is it
        row(f"{mode} transmissibility (sprung peak), {n}, {'no' if v == 'none' else v} valves", "Figs 4.10-4.15",
            value, None if block["warnings"] else value, "Hz", _limits_text(block), not block["warnings"])
    return rows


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


#: sections of the reproduction that run alone (``hpmodel reproduce --only``)
SECTIONS = ("chapter3", "chapter4", "transmissibility", "limits", "ride")


def _gaps(checks: dict[str, list[Check]]) -> int:
    """Values our models could not compute (a run that cannot be integrated): shown empty, counted."""
    return sum((c.published is None) + (c.derived is None) for group in checks.values() for c in group)


def reproduce(out: Path, params: Parameters | None = None, only: str | None = None) -> dict:
    """Write every reproduced table and figure below ``out`` (or the section ``only`` of
    :data:`SECTIONS`; "limits" alone judges the quasi-static values); return the summary."""
    if only is not None and only not in SECTIONS:
        raise ValueError(f"unknown section {only!r}; valid: {', '.join(SECTIONS)}")
    p = params or Parameters()
    out.mkdir(parents=True, exist_ok=True)
    wanted = SECTIONS if only is None else (only,)
    checks, names, identified, runs, curves, read, comparison = {}, [], {}, {}, {}, {}, []

    def run_chapter3():
        checks.update({"Table 3.3": table_3_3(p), "Table 3.4 (type I)": table_3_4(p, "IC-I"),
                       "Table 3.4 (type II)": table_3_4(p, "IC-II"), "Section 3.2 text": text_checks(p)})
        checks["Table 3.5"], identified["pipe.length"] = table_3_5(p)
        checks["Section 3.5 text"] = roll_moment_check(p)
        checks["Table 3.6"], identified["interconnection valve"] = table_3_6(p)
        checks["Sections 3.4.2 and 3.5 text (valve)"] = valve_text_checks(p)
        names.extend(figures(out, p) + damping_figures(out, p) + valve_figures(out, p))

    def run_chapter4():
        chapter, time_names, done = time_responses(out, p)
        checks.update(chapter)
        names.extend(time_names)
        runs.update(done)
        read.update(readings(p))

    def run_section_4_5():
        checks["Section 4.5 (transmissibility)"], transmissibility_names, done = transmissibility_checks(out, p)
        names.extend(transmissibility_names)
        curves.update(done)

    steps = [(k, f) for k, f in (("chapter3", run_chapter3), ("chapter4", run_chapter4),
                                 ("transmissibility", run_section_4_5),
                                 ("ride", lambda: comparison.extend(ride.compare(p)))) if k in wanted]
    for name, step in console.progress(steps, description="reproduce"):
        step()
    limits = physical_limits(p, runs, curves) if "limits" in wanted else []
    if limits:
        _write_csv(out / "physical_limits.csv", list(limits[0]), [list(r.values()) for r in limits])
    for name, group in checks.items():
        stem = name.lower().replace(" ", "_").replace(".", "_").replace("(", "").replace(")", "").replace(",", "")
        _write_csv(out / f"{stem}.csv", list(group[0].as_dict()), [list(c.as_dict().values()) for c in group])
    if comparison:
        columns = sorted({k for r in comparison for k in r}, key=lambda k: (k not in ("config", "valve"), k))
        _write_csv(out / "ride.csv", columns, [[r.get(k) if k != "limits" else "; ".join(r.get(k, []))
                                                for k in columns] for r in comparison])
    if read:
        rows = [[reading, *c.as_dict().values()] for reading, group in read.items() for c in group]
        _write_csv(out / "chapter_4_readings.csv", ["reading", *Check("", "", 0.0, None, None, 0.0).as_dict()], rows)
    (out / "report.md").write_text(_report(checks, names, identified, limits, read) + _ride_text(comparison))
    summary = {
        "out": str(out),
        "sections": list(wanted),
        "checks": {k: [c.as_dict() for c in v] for k, v in checks.items()},
        "reproduced": sum(c.ok for v in checks.values() for c in v),
        "total": sum(len(v) for v in checks.values()),
        "gaps": _gaps(checks),
        "figures": names,
        "identified": identified,
        "physical_limits": limits,
        "readings": {k: {"reproduced": sum(c.ok for c in v), "total": len(v), "checks": [c.as_dict() for c in v]}
                     for k, v in read.items()},
        "ride": comparison,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary
