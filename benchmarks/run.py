"""``python -m benchmarks.run [--out FILE] [--repeat N]``: hpmodel's CasADi/CVODES simulation
against a baseline of the same equations evaluated with ``sympy.lambdify`` and integrated by
``scipy.integrate.solve_ivp`` (RK45), in one process; medians and ratios go to a JSON file.

The case: IC-I (derived model, incompressible), out-of-phase bump of eq 4.3, 10 s with 1 ms
output, the same tolerances (rtol 1e-7, atol 1e-8 on the scaled states) and the same maximum
step. Needs scipy (``pip install -e ".[bench]"``). Timings are wall-clock medians; they belong
in this file's output, never in tests.
"""
from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np
import sympy as sp

from derive import struts, vehicle as dv
from derive.symbols import by_name
from hpmodel import configs, excitation, model as hm, simulation, vehicle
from hpmodel.params import Parameters

DURATION, OUTPUT_STEP = 10.0, 1e-3


def baseline(config_name: str, params: Parameters):
    """The derived strut forces and vehicle equations, numbers substituted, lambdified."""
    config = configs.get(config_name)
    values = {by_name(k): v for k, v in hm.values(config, params, "derived").items() if k != "A_e"}
    values.update({by_name(k): v for k, v in vehicle.vehicle_values(config, params, "derived").items()})
    pair = struts.derive(config.layout)
    count = params.vehicle.struts_per_side
    motion = {struts.POSITION[s]: dv.strut_compression(s) for s in struts.SIDES}
    motion.update({struts.VELOCITY[s]: dv._rate(dv.strut_compression(s)) for s in struts.SIDES})
    side = {dv.FORCE_OF[s]: count * pair.force[s].subs(motion) for s in struts.SIDES}
    acc = [dv.equations()[q].subs(side).subs(by_name("A_e"), by_name("A_1") - by_name("A_3")).subs(values)
           for q in dv.COORDINATES]
    args = list(dv.COORDINATES) + list(dv.VELOCITIES) + list(dv.ROAD) + [by_name("a_y")]
    return sp.lambdify(args, acc, "numpy")


def run_baseline(f, source: excitation.Excitation, max_step: float):
    from scipy.integrate import solve_ivp

    import casadi as ca
    t = ca.SX.sym("t")
    road = ca.Function("road", [t], [ca.vertcat(*source.road(t), source.lateral(t))])
    scale = np.array(vehicle.STATE_SCALE)

    def rhs(t, xi):
        X = xi * scale
        u = np.array(road(t).full()).ravel()
        return np.concatenate([X[4:], f(*X, *u)]) / scale

    grid = np.arange(0.0, DURATION + OUTPUT_STEP / 2, OUTPUT_STEP)
    return solve_ivp(rhs, (0.0, DURATION), np.zeros(8), "RK45", t_eval=grid, rtol=1e-7, atol=1e-8,
                     max_step=max_step)


def median_time(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="benchmarks/results.json")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    p = Parameters()
    source = excitation.RoadPulse("out")
    system = vehicle.VehicleSystem(configs.get("IC-I"), p, "derived")
    max_step = simulation.STEP_FRACTION * source.shortest_feature
    ours, result = median_time(lambda: simulation.simulate(system, source, DURATION, OUTPUT_STEP), args.repeat)
    f = baseline("IC-I", p)
    theirs, base = median_time(lambda: run_baseline(f, source, max_step), max(1, args.repeat // 3))
    agreement = float(np.max(np.abs(base.y[1] * vehicle.STATE_SCALE[1] - result["theta_s"])))
    report = {
        "case": "IC-I derived, incompressible, out-of-phase bump, 10 s, 1 ms output",
        "machine": platform.platform(), "python": platform.python_version(),
        "hpmodel_cvodes_s": ours, "baseline_lambdify_rk45_s": theirs, "speedup": theirs / ours,
        "max_roll_difference_rad": agreement, "target_speedup": 60,
        "not_measured": "compressible struts (not modelled yet) and the 100-design casadi-map sweep",
    }
    Path(args.out).write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
