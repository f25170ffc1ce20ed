"""Values the thesis leaves unstated, identified from its tables with :mod:`hpmodel.fitting`.

Pipe length ``L`` (Table 3.5): the published model's component ratios FDS/FDT, FDC/FDT,
FDL/FDT at the table's pipe diameters and velocities, fitted in ``L`` by Ipopt. The
default ``pipe.length`` of :mod:`hpmodel.params` cites this identification.

Normally-open valve (Table 3.6): the same ratios with the valve in the pipes, fitted in its
minimum opening ``d`` and the velocity at which it reaches ``d``; the defaults of
:data:`hpmodel.valves.DEFAULTS` cite this identification.
"""
from __future__ import annotations

import casadi as ca

from hpmodel import configs, damping, fitting, model as hm, valves
from hpmodel.params import Parameters

#: Table 3.5: (configuration, diameter m, velocity m/s) -> (FDS/FDT, FDC/FDT, FDL/FDT)
TABLE_3_5 = {
    ("IC-I", 0.012, 0.01): (1.70, -0.28, -0.42), ("IC-I", 0.012, 0.05): (1.27, -0.21, -0.06),
    ("IC-IIa", 0.009, 0.01): (5.16, 0.0, -4.16), ("IC-IIa", 0.009, 0.05): (1.19, 0.0, -0.19),
    ("IC-I", 0.03, 0.01): (1.2, -0.2, 0.0), ("IC-I", 0.03, 0.05): (1.2, -0.2, 0.0),
    ("IC-IIa", 0.03, 0.01): (1.0, 0.0, 0.0), ("IC-IIa", 0.03, 0.05): (1.0, 0.0, 0.0),
    ("IC-I", 0.048, 0.01): (1.2, -0.2, 0.0), ("IC-I", 0.048, 0.05): (1.2, -0.2, 0.0),
    ("IC-IIa", 0.051, 0.01): (1.0, 0.0, 0.0), ("IC-IIa", 0.051, 0.05): (1.0, 0.0, 0.0),
}


def component_ratios(config_name: str, params: Parameters, model: str, velocity: float, overrides=None):
    """FDS/FDT, FDC/FDT, FDL/FDT of one strut in vertical mode; ``overrides`` (symbol -> value)
    may hold CasADi symbols."""
    config = configs.get(config_name)
    name = f"forces_{config.layout}"
    vals = {**hm.values(config, params, model), **(overrides or {})}
    p = hm.symbolic_vector(model, name, "p", vals)
    out = hm.function(model, name)(x=[0, 0], v=[velocity, velocity], p=p)
    parts = [out[c][0] for c in damping.COMPONENTS]
    total = parts[0] + parts[1] + parts[2]
    return [c / total for c in parts]


def identify_pipe_length(params: Parameters | None = None) -> fitting.FitResult:
    """Least-squares estimate of ``L`` from every cell of Table 3.5 (published model)."""
    p = params or Parameters()

    def residual(theta):
        return ca.vertcat(*[
            r - t for (cfg, d, v), target in TABLE_3_5.items()
            for r, t in zip(component_ratios(cfg, p, "published", v, {"D": d, "L_p": theta[0]}), target)])

    result = fitting.least_squares(residual, ["pipe.length"], [p.pipe.length], [0.1], [20.0])
    result.extra["cells"] = [
        {"config": cfg, "diameter_m": d, "velocity_m_per_s": v, "thesis": list(target),
         "published": [float(ca.DM(x)) for x in component_ratios(cfg, p, "published", v, {
             "D": d, "L_p": result.estimates["pipe.length"]})]}
        for (cfg, d, v), target in TABLE_3_5.items()]
    return result


#: Table 3.6 (normally-open valves): (configuration, velocity m/s) -> (FDS/FDT, FDC/FDT, FDL/FDT)
TABLE_3_6 = {
    ("IC-I", 0.1): (1.25, -0.20, -0.04), ("IC-I", 0.2): (1.49, -0.25, -0.24),
    ("IC-I", 0.3): (2.27, -0.38, -0.89), ("IC-I", 0.4): (2.48, -0.41, -1.07),
    ("IC-I", 0.5): (3.21, -0.53, -1.67), ("IC-I", 0.6): (3.9, -0.65, -2.24),
    ("IC-IIa", 0.1): (1.03, 0.0, -0.03), ("IC-IIa", 0.2): (1.25, 0.0, -0.25),
    ("IC-IIa", 0.3): (1.98, 0.0, -0.98), ("IC-IIa", 0.4): (2.18, 0.0, -1.18),
    ("IC-IIa", 0.5): (2.89, 0.0, -1.89), ("IC-IIa", 0.6): (3.57, 0.0, -2.57),
}

def identify_interconnection_valve(config_name: str, params: Parameters | None = None,
                                   valve: valves.InterconnectionValve | None = None,
                                   names=("minimum_diameter", "closed_velocity"),
                                   start: dict | None = None) -> fitting.FitResult:
    """Least-squares estimate of the valve settings ``names`` from the ``config_name`` cells of Table 3.6.

    Published model; the residuals are the table's three ratios at its six velocities; the
    settings not estimated keep their value in ``valve`` (default: the exact cosine law,
    pipe sensing, closing at 0.08 m/s as section 3.4.2 states). The problem is not convex: a
    valve that closes fully between two of the table's velocities fits either one, so the
    result depends on ``start`` (default: d = 3 mm, closed at 0.4 m/s).
    """
    p = params or Parameters()
    valve = valve or valves.InterconnectionValve(closing_velocity=0.08)
    config = configs.get(config_name)
    cells = {v: t for (c, v), t in TABLE_3_6.items() if c == config_name}
    if not cells:
        raise fitting.FitError(f"Table 3.6 has no cells for {config_name}; it has IC-I (for IC-I/IC-II) and IC-IIa")
    unknown = [n for n in names if n not in valves.SETTING_RANGES]
    if unknown or not names:
        raise fitting.FitError(f"cannot estimate valve setting(s) {unknown or 'none'}; "
                               f"choose from {', '.join(valves.SETTING_RANGES)}")
    start = {"minimum_diameter": 0.003, "closed_velocity": 0.4, **(start or {})}
    x0 = [start.get(n, valve.settings(config)[n]) for n in names]

    def ratios(settings, v):
        length = valve.effective(config, p, "published", [v, v], **settings)["L_p"]
        return component_ratios(config_name, p, "published", v, {"L_p": length})

    def residual(theta):
        settings = dict(zip(names, ca.vertsplit(theta)))
        return ca.vertcat(*[r - t for v, target in cells.items() for r, t in zip(ratios(settings, v), target)])

    result = fitting.least_squares(residual, list(names), x0, [valves.SETTING_RANGES[n][0] for n in names],
                                   [valves.SETTING_RANGES[n][1] for n in names])
    result.extra["cells"] = [
        {"config": config_name, "velocity_m_per_s": v, "thesis": list(t),
         "published": [float(ca.DM(x)) for x in ratios(result.estimates, v)]} for v, t in cells.items()]
    return result
