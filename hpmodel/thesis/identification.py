"""Values the thesis leaves unstated, identified from its tables with :mod:`hpmodel.fitting`.

Chapter 4 (:func:`identify_chapter4`): the readings the chapter leaves unstated - the arm ``h_2``
of eq 2.5, the roll centre's height on the roll-centre axis, the rise ``sigma`` of the lateral step,
the UC-RB bar, the tyre rate - fitted to all of its values at once (:data:`CHAPTER_4_VALUES`: the
time-domain values of section 4.3 and the transmissibility peaks of section 4.5 without valves), each
relative to the thesis' value, through simulations and periodic steady states (:mod:`hpmodel.periodic`)
with central-difference sensitivities (:class:`hpmodel.fitting.NumericResidual`).

Pipe length ``L`` (Table 3.5): the published model's component ratios FDS/FDT, FDC/FDT,
FDL/FDT at the table's pipe diameters and velocities, fitted in ``L`` by Ipopt. The
default ``pipe.length`` of :mod:`hpmodel.params` cites this identification.

Normally-open valve (Table 3.6): the same ratios with the valve in the pipes, fitted in its
minimum opening ``d`` and the velocity at which it reaches ``d``; the defaults of
:data:`hpmodel.valves.DEFAULTS` cite this identification.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence

import casadi as ca

from hpmodel import configs, damping, fitting, inputs, statics, valves, vehicle
from hpmodel import model as hm
from hpmodel import transmissibility as tr
from hpmodel.params import Parameters
from hpmodel.thesis import chapter4
from hpmodel.thesis import values as thesis

__all__ = [
    "chapter4_values",
    "CHAPTER_4_DEFAULT",
    "CHAPTER_4_IDENTIFIED",
    "CHAPTER_4_READINGS",
    "CHAPTER_4_TIME_DOMAIN",
    "CHAPTER_4_TRANSMISSIBILITY",
    "CHAPTER_4_VALUES",
    "component_ratios",
    "IDENTIFIED_RELATIVE_ERROR",
    "identify_chapter4",
    "identify_interconnection_valve",
    "identify_interconnection_valves",
    "identify_pipe_length",
    "TABLE_3_5",
    "TABLE_3_6",
    "TABLE_3_6_CONFIGS",
]

#: Table 3.5: (configuration, diameter m, velocity m/s) -> (FDS/FDT, FDC/FDT, FDL/FDT)
TABLE_3_5 = {
    ("IC-I", 0.012, 0.01): (1.70, -0.28, -0.42),
    ("IC-I", 0.012, 0.05): (1.27, -0.21, -0.06),
    ("IC-IIa", 0.009, 0.01): (5.16, 0.0, -4.16),
    ("IC-IIa", 0.009, 0.05): (1.19, 0.0, -0.19),
    ("IC-I", 0.03, 0.01): (1.2, -0.2, 0.0),
    ("IC-I", 0.03, 0.05): (1.2, -0.2, 0.0),
    ("IC-IIa", 0.03, 0.01): (1.0, 0.0, 0.0),
    ("IC-IIa", 0.03, 0.05): (1.0, 0.0, 0.0),
    ("IC-I", 0.048, 0.01): (1.2, -0.2, 0.0),
    ("IC-I", 0.048, 0.05): (1.2, -0.2, 0.0),
    ("IC-IIa", 0.051, 0.01): (1.0, 0.0, 0.0),
    ("IC-IIa", 0.051, 0.05): (1.0, 0.0, 0.0),
}


def component_ratios(
    config_name: str, params: Parameters, model: str, velocity: float, overrides: dict[str, float | ca.SX] | None = None
) -> list[ca.DM | ca.SX]:
    """FDS/FDT, FDC/FDT, FDL/FDT of one strut in vertical mode; ``overrides`` (symbol -> value)
    may hold CasADi symbols."""
    config = configs.get(config_name)
    name = f"forces_{config.key}"
    vals = {**hm.values(config, params, model), **(overrides or {})}
    p = hm.symbolic_vector(model, name, "p", vals)
    out = hm.function(model, name)(x=[0, 0], v=[velocity, velocity], p=p)
    parts = [out[c][0] for c in damping.COMPONENTS]
    total = parts[0] + parts[1] + parts[2]
    return [c / total for c in parts]


def identify_pipe_length(params: Parameters | None = None) -> fitting.FitResult:
    """Least-squares estimate of ``L`` from every cell of Table 3.5 (published model)."""
    p = inputs.parameters(params, fitting.FitError)

    def residual(theta):
        return ca.vertcat(
            *[
                r - t
                for (cfg, d, v), target in TABLE_3_5.items()
                for r, t in zip(component_ratios(cfg, p, "published", v, {"D": d, "L_p": theta[0]}), target)
            ]
        )

    result = fitting.least_squares(residual, ["pipe.length"], [p.pipe.length], [0.1], [20.0])
    result.extra["cells"] = [
        {
            "config": cfg,
            "diameter_m": d,
            "velocity_m_per_s": v,
            "thesis": list(target),
            "published": [
                float(ca.DM(x))
                for x in component_ratios(cfg, p, "published", v, {"D": d, "L_p": result.estimates["pipe.length"]})
            ],
        }
        for (cfg, d, v), target in TABLE_3_5.items()
    ]
    return result


#: Table 3.6 (normally-open valves): (configuration, velocity m/s) -> (FDS/FDT, FDC/FDT, FDL/FDT)
TABLE_3_6 = {
    ("IC-I", 0.1): (1.25, -0.20, -0.04),
    ("IC-I", 0.2): (1.49, -0.25, -0.24),
    ("IC-I", 0.3): (2.27, -0.38, -0.89),
    ("IC-I", 0.4): (2.48, -0.41, -1.07),
    ("IC-I", 0.5): (3.21, -0.53, -1.67),
    ("IC-I", 0.6): (3.9, -0.65, -2.24),
    ("IC-IIa", 0.1): (1.03, 0.0, -0.03),
    ("IC-IIa", 0.2): (1.25, 0.0, -0.25),
    ("IC-IIa", 0.3): (1.98, 0.0, -0.98),
    ("IC-IIa", 0.4): (2.18, 0.0, -1.18),
    ("IC-IIa", 0.5): (2.89, 0.0, -1.89),
    ("IC-IIa", 0.6): (3.57, 0.0, -2.57),
}

#: the configurations of Table 3.6, in its order
TABLE_3_6_CONFIGS = tuple(dict.fromkeys(config for config, _ in TABLE_3_6))


def identify_interconnection_valves(
    params: Parameters | None = None, names: Sequence[str] = TABLE_3_6_CONFIGS, scheduler: str | None = None
) -> dict[str, fitting.FitResult]:
    """:func:`identify_interconnection_valve` for each configuration of ``names`` (Table 3.6's), each fit
    one Dask task with ``scheduler`` (:func:`hpmodel.cluster.map_tasks`; results equal the in-process
    ones); a fit whose worker fails keeps its entry, unsuccessful, with the reason and no estimates."""
    p = inputs.parameters(params, fitting.FitError)
    if scheduler is None:
        return {name: identify_interconnection_valve(name, p) for name in names}
    from hpmodel import cluster

    fits = cluster.map_tasks(
        identify_interconnection_valve, [(name, p) for name in names], scheduler, "identifications"
    )
    return {
        name: fitting.FitResult([], {}, {}, [], None, 0, None, [], False, str(fit), extra={"cells": []})
        if isinstance(fit, cluster.ClusterError)
        else fit
        for name, fit in zip(names, fits)
    }


def identify_interconnection_valve(
    config_name: str,
    params: Parameters | None = None,
    valve: valves.InterconnectionValve | None = None,
    names: Sequence[str] = ("minimum_diameter", "closed_velocity"),
    start: dict | None = None,
) -> fitting.FitResult:
    """Least-squares estimate of the valve settings ``names`` from the ``config_name`` cells of Table 3.6.

    Published model; the residuals are the table's three ratios at its six velocities; the
    settings not estimated keep their value in ``valve`` (default: the exact cosine law,
    pipe sensing, closing at 0.08 m/s as section 3.4.2 states). The problem is not convex: a
    valve that closes fully between two of the table's velocities fits either one, so the
    result depends on ``start`` (default: d = 3 mm, closed at 0.4 m/s).
    """
    p = inputs.parameters(params, fitting.FitError)
    valve = valve or valves.InterconnectionValve(closing_velocity=0.08)
    config = configs.get(config_name)
    cells = {v: t for (c, v), t in TABLE_3_6.items() if c == config_name}
    if not cells:
        raise fitting.FitError(f"Table 3.6 has no cells for {config_name}; it has IC-I (for IC-I/IC-II) and IC-IIa")
    unknown = [n for n in names if n not in valves.SETTING_RANGES]
    if unknown or not names:
        raise fitting.FitError(
            f"cannot estimate valve setting(s) {unknown or 'none'}; choose from {', '.join(valves.SETTING_RANGES)}"
        )
    start = {"minimum_diameter": 0.003, "closed_velocity": 0.4, **(start or {})}
    x0 = [start.get(n, valve.settings(config)[n]) for n in names]

    def ratios(settings, v):
        length = valve.effective(config, p, "published", [v, v], **settings)["L_p"]
        return component_ratios(config_name, p, "published", v, {"L_p": length})

    def residual(theta):
        settings = dict(zip(names, ca.vertsplit(theta)))
        return ca.vertcat(*[r - t for v, target in cells.items() for r, t in zip(ratios(settings, v), target)])

    result = fitting.least_squares(
        residual,
        list(names),
        x0,
        [valves.SETTING_RANGES[n][0] for n in names],
        [valves.SETTING_RANGES[n][1] for n in names],
    )
    result.extra["cells"] = [
        {
            "config": config_name,
            "velocity_m_per_s": v,
            "thesis": list(t),
            "published": [float(ca.DM(x)) for x in ratios(result.estimates, v)],
        }
        for v, t in cells.items()
    ]
    return result


#: section 4.3's values the readings are fitted to: label -> (configuration, excitation kind, measure,
#: thesis value); the roll frequency is read as the linearisation about the rolled body (``deflected``): the
#: zero-crossing reading of the response is a step function of the parameters (its count of crossings),
#: the deflected linearisation its smooth counterpart, equal to it at small amplitude (tested)
CHAPTER_4_TIME_DOMAIN = {
    **{
        f"peak sprung roll, {n}, lateral step": (n, "lateral", "peak_roll_rad", v)
        for n, v in thesis.SECTION_4_3_1["peak_roll_rad"].items()
    },
    **{
        f"roll frequency, {n}, lateral step": (n, "lateral", "roll_frequency_hz", v)
        for n, v in thesis.SECTION_4_3_1["roll_frequency_hz"].items()
    },
    **{
        f"peak sprung roll, {n}, out-of-phase bump": (n, "out", "peak_roll_rad", v)
        for (n, valve), v in thesis.SECTION_4_3_2["peak_roll_rad"].items()
        if not valve
    },
    **{
        f"peak roll acceleration, {n}, out-of-phase bump": (n, "out", "peak_roll_acceleration", v)
        for (n, valve), v in thesis.SECTION_4_3_2["peak_roll_acceleration"].items()
        if not valve
    },
}
#: section 4.5's values without valves: the peak frequencies of Tables 4.1-4.4 (the unsprung one the
#: mass' own resonance, :func:`hpmodel.transmissibility.peak_frequency`) and the stated peak vertical
#: transmissibilities, measured on the curves of :data:`hpmodel.transmissibility.FREQUENCIES`
CHAPTER_4_TRANSMISSIBILITY = {
    **{
        f"{mode} {body} peak frequency, {n}, {table}": (n, f"transmissibility:{mode}", f"{body}_peak_frequency_hz", v)
        for (mode, body), table in (
            (("vertical", "sprung"), "Table 4.1"),
            (("vertical", "unsprung"), "Table 4.2"),
            (("roll", "sprung"), "Table 4.3"),
            (("roll", "unsprung"), "Table 4.4"),
        )
        for (n, valve), v in thesis.SECTION_4_5[(mode, body)].items()
        if valve == "none"
    },
    **{
        f"peak vertical sprung transmissibility, {n}, section 4.5": (n, "transmissibility:vertical", "sprung_peak", v)
        for n, v in thesis.SECTION_4_5_PEAKS.items()
    },
}
#: every chapter-4 value :func:`identify_chapter4` fits to (section 4.3's alone, time responses, cost a
#: few seconds per evaluation; with section 4.5's, about ten)
CHAPTER_4_VALUES = {**CHAPTER_4_TIME_DOMAIN, **CHAPTER_4_TRANSMISSIBILITY}
#: readings :func:`identify_chapter4` can estimate -> (bounds, unit)
CHAPTER_4_READINGS = {
    "vehicle.roll_centre_height": ((0.05, 3.0), "m"),
    "vehicle.roll_centre_ground_height": ((0.05, 3.0), "m"),
    "lateral_step.sigma": ((0.5, 100.0), "1/s"),
    "vehicle.roll_bar_stiffness": ((1e3, 1e7), "N m/rad"),
    "vehicle.tyre_stiffness": ((1e5, 1e8), "N/m"),
}
#: the reading identified from all of :data:`CHAPTER_4_VALUES` (derived model, thesis set, cg axis):
#: ``identify_chapter4(("vehicle.roll_centre_height",))`` gives the arm 0.812 m (SE 0.059 m; Table 3.1:
#: 1.179 m; from section 4.3's 15 time-domain values alone 0.804 m, SE 0.079 m). With the step's rise or
#: the UC-RB bar estimated as well, neither is identified by the time-domain values (standard errors 58 %
#: and 113 % of the estimates), so they keep their defaults (docs/findings.md)
CHAPTER_4_IDENTIFIED = {"vehicle.roll_centre_height": 0.812}
#: largest standard error, relative to the estimate, of a reading the values identify
IDENTIFIED_RELATIVE_ERROR = 0.5
#: what :func:`identify_chapter4` estimates unless told: the one reading chapter 4's values identify
#: (each further one costs two sets of simulations, about 20 s, per Ipopt iteration)
CHAPTER_4_DEFAULT = ("vehicle.roll_centre_height",)


def _reading_values(params: Parameters, readings: dict) -> tuple[Parameters, float]:
    """``params`` with the ``vehicle.*`` readings set, and the step's ``sigma``."""
    sigma = readings.get("lateral_step.sigma", chapter4.EXCITATIONS["lateral"].sigma)
    return params.replace({k: v for k, v in readings.items() if k.startswith("vehicle.")}), sigma


def chapter4_values(
    params: Parameters | None = None,
    readings: dict | None = None,
    model: str = "derived",
    assumptions: vehicle.Assumptions = vehicle.THESIS,
    labels: Iterable[str] | None = None,
) -> dict[str, float | None]:
    """Our value of each chapter-4 value in ``labels`` (default all of :data:`CHAPTER_4_VALUES`) under the
    ``readings`` (names of :data:`CHAPTER_4_READINGS`; the others at their defaults); None where a run
    fails."""
    p, sigma = _reading_values(inputs.parameters(params, fitting.FitError), readings or {})
    labels = list(CHAPTER_4_VALUES) if labels is None else list(labels)
    step = dataclasses.replace(chapter4.EXCITATIONS["lateral"], sigma=sigma)
    runs, curves, out = {}, {}, {}
    for label in labels:
        name, kind, quantity, _ = CHAPTER_4_VALUES[label]
        if kind.startswith("transmissibility:"):
            if (name, kind) not in curves:
                system = vehicle.VehicleSystem(configs.get(name), p, model, None, assumptions)
                curves[(name, kind)] = tr.transmissibility(system, tr.FREQUENCIES, kind.split(":")[1])
            out[label] = _curve_measure(curves[(name, kind)], quantity)
            continue
        if quantity == "roll_frequency_hz":
            out[label] = chapter4.frequencies(p, name, model, assumptions, None, step.magnitude)["deflected"]
            continue
        if (name, kind) not in runs:
            runs[(name, kind)] = chapter4.run(
                p, name, model, "none", kind, assumptions, step if kind == "lateral" else None
            )
        out[label] = chapter4.measure(runs[(name, kind)], quantity)
    return out


def _curve_measure(rows: list[dict], quantity: str) -> float | None:
    """A transmissibility curve's peak frequency [Hz] (``sprung_peak_frequency_hz``,
    ``unsprung_peak_frequency_hz``) or its largest sprung value (``sprung_peak``); None if a frequency failed."""
    if not all(r["success"] for r in rows):
        return None
    if quantity == "sprung_peak":
        return max(r["sprung"] for r in rows)
    return tr.peak_frequency(rows, quantity.split("_")[0])


def identify_chapter4(
    names: Iterable[str] = CHAPTER_4_DEFAULT,
    params: Parameters | None = None,
    targets: dict | None = None,
    model: str = "derived",
    assumptions: vehicle.Assumptions = vehicle.THESIS,
    start: dict | None = None,
) -> fitting.FitResult:
    """Least-squares estimate of the chapter-4 readings ``names`` (of :data:`CHAPTER_4_READINGS`) from the
    ``targets`` (label -> value; default the thesis' :data:`CHAPTER_4_VALUES`), each residual relative to
    its target, with the model ``model`` under ``assumptions`` (default the thesis' set, cg axis).

    A reading the targets cannot see (zero sensitivity: the roll centre's height on the cg axis, the bar
    without a UC-RB value) or two the targets cannot tell apart is refused
    (:class:`hpmodel.fitting.FitError`), not fitted; one whose standard error exceeds
    :data:`IDENTIFIED_RELATIVE_ERROR` of its estimate is fitted but flagged
    ``extra["identified"][name] = False``. ``extra["values"]`` holds, per target, the thesis' value and
    ours before and after, and whether each is within section 4.3's 10 % (:data:`hpmodel.thesis.TIME_REL_TOL`).
    """
    p = inputs.parameters(params, fitting.FitError)
    names = list(names)
    unknown = [n for n in names if n not in CHAPTER_4_READINGS]
    if unknown or not names:
        raise fitting.FitError(
            f"cannot estimate chapter-4 reading(s) {unknown or 'none'}; choose from {', '.join(CHAPTER_4_READINGS)}"
        )
    targets = {k: v[3] for k, v in CHAPTER_4_VALUES.items()} if targets is None else dict(targets)
    bad = [k for k in targets if k not in CHAPTER_4_VALUES]
    if bad or not targets:
        raise fitting.FitError(f"unknown chapter-4 value(s) {bad or 'none'}; valid: {', '.join(CHAPTER_4_VALUES)}")
    nominal = {
        "vehicle.roll_centre_height": p.vehicle.roll_centre_height,
        "vehicle.roll_centre_ground_height": p.vehicle.roll_centre_ground_height,
        "lateral_step.sigma": chapter4.EXCITATIONS["lateral"].sigma,
        "vehicle.roll_bar_stiffness": statics.roll_bar_stiffness(p, model),
        "vehicle.tyre_stiffness": p.vehicle.tyre_stiffness,
    }
    x0 = [{**nominal, **(start or {})}[n] for n in names]
    labels = list(targets)

    def values(theta) -> dict:
        return chapter4_values(p, dict(zip(names, theta)), model, assumptions, labels)

    def residual(theta):
        ours = values(theta)
        failed = [k for k in labels if ours[k] is None or not math.isfinite(ours[k])]
        if failed:
            raise fitting.FitError(
                f"the chapter-4 run for {failed[0]!r} fails at {dict(zip(names, map(float, theta)))}: no value to fit"
            )
        return [ours[k] / targets[k] - 1.0 for k in labels]

    callback = fitting.NumericResidual("chapter4_residual", residual, len(names), len(labels))
    result = fitting.least_squares(
        callback,
        names,
        x0,
        [CHAPTER_4_READINGS[n][0][0] for n in names],
        [CHAPTER_4_READINGS[n][0][1] for n in names],
        numeric=True,
    )
    before, after = values(x0), values([result.estimates[n] for n in names])
    tol = thesis.TIME_REL_TOL
    result.extra["values"] = [
        {
            "value": k,
            "target": targets[k],
            "before": before[k],
            "after": after[k],
            "within_before": before[k] is not None and abs(before[k] - targets[k]) <= tol * targets[k],
            "within_after": after[k] is not None and abs(after[k] - targets[k]) <= tol * targets[k],
        }
        for k in labels
    ]
    # an estimate whose standard error exceeds half of it is not identified by these values: the data
    # cannot tell it from zero at two standard errors
    result.extra["identified"] = {
        n: result.standard_errors[n] is not None
        and result.standard_errors[n] <= IDENTIFIED_RELATIVE_ERROR * abs(result.estimates[n])
        for n in names
    }
    result.extra["roll_axis"] = assumptions.roll_axis
    result.extra["units"] = {n: CHAPTER_4_READINGS[n][1] for n in names}
    return result
