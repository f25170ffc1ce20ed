"""Values the thesis leaves unstated, identified from its tables with :mod:`hpmodel.fitting`.

Pipe length ``L`` (Table 3.5): the published model's component ratios FDS/FDT, FDC/FDT,
FDL/FDT at the table's pipe diameters and velocities, fitted in ``L`` by Ipopt. The
default ``pipe.length`` of :mod:`hpmodel.params` cites this identification.
"""
from __future__ import annotations

import casadi as ca

from hpmodel import configs, damping, fitting, model as hm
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


def component_ratios(config_name: str, params: Parameters, model: str, diameter: float, velocity: float,
                     length=None):
    """FDS/FDT, FDC/FDT, FDL/FDT of one strut in vertical mode; ``length`` may be symbolic."""
    config = configs.get(config_name)
    name = f"forces_{config.layout}"
    vals = dict(hm.values(config, params, model), D=diameter)
    if length is not None:
        vals["L_p"] = length
    p = ca.vertcat(*[vals[k] for k in hm.labels(model, name, "p")])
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
            for r, t in zip(component_ratios(cfg, p, "published", d, v, theta[0]), target)])

    result = fitting.least_squares(residual, ["pipe.length"], [p.pipe.length], [0.1], [20.0])
    result.extra["cells"] = [
        {"config": cfg, "diameter_m": d, "velocity_m_per_s": v, "thesis": list(target),
         "published": [float(ca.DM(x)) for x in component_ratios(cfg, p.replace(
             {"pipe.length": result.estimates["pipe.length"]}), "published", d, v)]}
        for (cfg, d, v), target in TABLE_3_5.items()]
    return result
