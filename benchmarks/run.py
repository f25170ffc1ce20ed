"""``python -m benchmarks.run [--out FILE] [--repeat N] [--designs N] [--only GROUP]``: hpmodel's CasADi
simulations against a baseline of the same equations evaluated with ``sympy.lambdify`` and
integrated by ``scipy.integrate.solve_ivp``, in one process; medians and ratios go to a JSON file.

Cases (IC-I, derived model, out-of-phase bump of eq 4.3, 10 s):

* incompressible, 1 ms output: ``simulation.simulate`` (CVODES) against RK45;
* compressible (chamber pressures and floating pistons as states), 1 ms output: CVODES against
  Radau (the stiff case);
* a sweep of ``--designs`` orifice areas, 10 ms output: ``simulation.sweep`` (CasADi ``map`` over
  two threads) against a Python loop of the RK45 baseline;
* the linear frequency response at 1000 frequencies (one eigendecomposition), first call with the
  linearisation of a new system, and again;
* transmissibility curves (section 4.5's 42 frequencies) by the periodic orbit against the time march,
  without valves, with damping valves (a DAE) and with normally-open valves, and their largest difference;
* ``--cluster-designs`` (10,000) designs of the sweep in-process against a two-process Dask
  ``LocalCluster`` in chunks of 10, 100 and 1000 designs (designs per second; needs ``hpmodel[dask]``);
* ``hpmodel reproduce``, with the time of each section;
* design (issue 10): the objective on a 20 s road, its gradient by CVODES' adjoint sensitivities and by central
  differences, one 3-variable optimisation, a 10-point ride-roll front, the thesis' designs on the plane,
  and two fronts in-process against a two-process ``LocalCluster``;
* ``python -m derive`` with the committed store of displayed differences and without (``--no-cache``);
* circuits (issue 22): ``hpmodel circuit derive`` of a user's circuit (IC-I-ACC renamed: a file of its own)
  in a fresh process, and again (reused from the cache); a lateral step of the presets against the example
  IC-I-ACC (its links: a DAE); the thesis' valves at run time against the valves as branches, and the oil's
  inertance;
* spectral (issue 24): the spectral ride metrics of one design against the time domain's mean of 4 roads;
* spectral-design (issue 24): the spectral function of 3 design variables, its exact gradient and Hessian; the
  benchmark's 3-variable design by the spectral method and by spectral+time, beside the time method's record;
  the time method's gradient by adjoint sensitivities (CasADi's choice) against forward ones forced;
* spectral-front (issue 24): the 10-point front of the design group by the spectral and the time method;
* spectral-sweep (issue 24): ``hpmodel ride --sweep``'s screening of 64 designs (the roll plane's and two axles'),
  uncompiled and compiled to C, and of 10^4 designs (compiled);
* spectral-four-wheel (issue 24): the spectral answer of a four-wheel circuit against the time domain's mean of 4
  roads, and a 6-variable design of the warp-free circuit by the spectral method;
* the compressible run's bare integrator: CVODES (steps), CVODES with a compiled right-hand side, and
  CasADi's L-stable collocation (Radau IIA), each against a tight reference;
* export (issue 26): IC-I as an FMU and as C, and FMPy's CVODE run of the FMU under a CSV bump against
  hpmodel's CVODES run (inputs held as ``export.input_table`` gives them, or as a plain table);
* budgets (issue 20): the road that rolls the bus over (class H at 40 m/s, 10 s: where and when it ends),
  the cost of integrating in calls of ``simulation.CALL_SPAN`` against one call, and the peak memory a
  road run grows by per simulated second (a fresh process each) against ``simulation.check_size``'s count.

Both sides use the same tolerances (rtol 1e-7, atol 1e-8 on the scaled states) and the same
maximum step, and the same equations: the thesis' assumption set (no end stops, linear tyres; the
baseline is the derivation's equations as they stand). Needs sympy (``pip install -e ".[bench]"``).
Timings are wall-clock medians; they belong in this file's output, never in tests.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np
import sympy as sp

from derive import compressible as dc
from derive import network, struts
from derive import vehicle as dv
from derive.symbols import by_name
from hpmodel import cluster, configs, design, excitation, signals, simulation, transmissibility, vehicle
from hpmodel import model as hm
from hpmodel.params import Parameters
from hpmodel.simulation import integration
from hpmodel.thesis import chapter4

DURATION, OUTPUT_STEP, SWEEP_STEP = 10.0, 1e-3, 1e-2
CONFIG = "IC-I"
#: the baseline's equations: no stops, tyres that never leave the road
THESIS = vehicle.THESIS


def baseline(params: Parameters, compressible: bool = False, free: tuple = ()):
    """The derived strut pair and vehicle equations with numbers substituted, lambdified:
    ``f(X, u, *free)`` for states ``X`` (vehicle, then strut states) and inputs ``u``."""
    config = configs.get(CONFIG)
    values = {by_name(k): v for k, v in hm.values(config, params, "derived").items() if k != "A_e"}
    values.update({by_name(k): v for k, v in vehicle.vehicle_values(config, params, "derived").items()})
    for name in free:
        values.pop(by_name(name), None)
    count = params.vehicle.struts_per_side
    motion = {struts.POSITION[s]: dv.strut_compression(s) for s in struts.SIDES}
    motion.update({struts.VELOCITY[s]: dv._rate(dv.strut_compression(s)) for s in struts.SIDES})
    A_e = {by_name("A_e"): by_name("A_1") - by_name("A_3")}
    if compressible:
        pair = dc.derive(config)
        force, extra = pair.force, [pair.rates[s] for s in pair.states]
        states = list(pair.states)
    else:
        pair = network.derive(config)
        force, extra, states = pair.force, [], []
    side = {dv.FORCE_OF[s]: count * force[s].subs(motion) for s in struts.SIDES}
    rhs = [dv.equations()[q].subs(side) for q in dv.COORDINATES] + [e.subs(motion) for e in extra]
    # the state rates are (q'', strut state rates); the caller prepends q' = X[4:8]
    rhs = [e.subs(A_e).subs(values) for e in rhs]
    args = list(dv.COORDINATES) + list(dv.VELOCITIES) + states + list(dv.ROAD) + [by_name("a_y")]
    return sp.lambdify(args + [by_name(n) for n in free], rhs, "numpy")


def run_baseline(f, source, scale, x0, method: str, max_step: float, step: float, extra=()):
    from scipy.integrate import solve_ivp

    t = ca.SX.sym("t")
    inputs = ca.Function("inputs", [t], [ca.vertcat(*source.road(t), source.lateral(t))])

    def rhs(t, xi):
        X = xi * scale
        u = np.array(inputs(t).full()).ravel()
        return np.concatenate([X[4:8], f(*X, *u, *extra)]) / scale

    grid = np.arange(0.0, DURATION + step / 2, step)
    with np.errstate(invalid="ignore"):  # trial stages of the explicit method may leave the gas range
        return solve_ivp(rhs, (0.0, DURATION), x0 / scale, method, t_eval=grid, rtol=1e-7, atol=1e-8, max_step=max_step)


def median_time(fn, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), out


def design_costs(p: Parameters, repeat: int) -> dict:
    """Issue 10: the objective (a 20 s class-C road at 25 m/s), its gradient by CVODES' adjoint sensitivities
    (CasADi's choice for a scalar output; ``spectral_design_costs`` forces forward ones against them)
    and by central differences in 3 design variables, and one optimisation of the 3 under a roll limit."""
    names = ("strut.orifice_area", "pipe.diameter", "pipe.length")
    x = np.array([58e-6, 0.03, 1.539])
    road = excitation.random_road("C", 25.0, 20.0, 1, 2 * p.vehicle.tyre_half_track)
    problem = design.Problem(CONFIG, p, names, road, 20.0)
    z = ca.MX.sym("z", 3)
    gradient = ca.Function("gradient", [z], [ca.gradient(problem.objective(z), z)])
    value, _ = median_time(lambda: problem.objective(x), repeat)
    sensitivities, _ = median_time(lambda: gradient(x), max(1, repeat // 2))
    start = time.perf_counter()
    result = design.optimise(CONFIG, {n: design.VARIABLES[n] for n in names}, p, 0.05, ("C", 25.0, 20.0, 1))
    out = {
        "case": f"{CONFIG}, 3 variables, class C at 25 m/s for 20 s, peak roll <= 0.05 rad",
        "objective_s": value,
        "gradient_adjoint_sensitivities_s": sensitivities,
        "gradient_central_differences_s_estimated": 2 * len(names) * value,
        "gradient_over_objective": sensitivities / value,
        "optimisation_s": time.perf_counter() - start,
        "optimisation_status": result.status,
        "iterations": result.iterations,
    }
    limits = np.linspace(0.045, 0.07, 10)
    start = time.perf_counter()
    _, front = design.pareto(CONFIG, {"strut.orifice_area": (2e-5, 3e-4)}, limits, p, ("C", 25.0, 2.0, 1))
    out["front_10_points"] = {
        "case": f"{CONFIG}, orifice area, class C at 25 m/s for 2 s, roll limits 0.045-0.07 rad",
        "s": time.perf_counter() - start,
        "found": sum(r.success for r in front),
    }
    start = time.perf_counter()
    rows = design.fronts(factors=(), params=p)
    out["thesis_designs_on_the_plane_s"] = time.perf_counter() - start
    try:
        import distributed  # noqa: F401
    except ImportError:
        return out
    pair = ("IC-I", "IC-II")
    start = time.perf_counter()
    design.fronts(pair, ("damping",), (1.1,), params=p)
    here = time.perf_counter() - start
    design.fronts(pair[:1], ("none",), (), params=p, scheduler="local:2")  # start the cluster
    start = time.perf_counter()
    design.fronts(pair, ("damping",), (1.1,), params=p, scheduler="local:2")
    out["two_fronts_in_process_vs_local_cluster_2"] = {
        "in_process_s": here,
        "cluster_s": time.perf_counter() - start,
        "rows": len(rows),
    }
    return out


def integrator_costs(p: Parameters, repeat: int) -> dict:
    """Issue 13: the compressible run (IC-I, out-of-phase bump, 10 s, 1 ms output) by the bare integrator:
    CVODES as ``simulation`` builds it (BDF order <= 3) with its step count; the same with the right-hand
    side compiled (``integration.compile_rhs``, what ``--jit`` runs, where a C compiler exists); and CasADi's
    L-stable collocation integrator (Radau IIA, fixed step: one element per output interval, degree 3 and
    5). Each against a reference at rtol 1e-11, as the largest sprung-roll difference [rad]."""
    system = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived", assumptions=THESIS, compressible=True)
    source = excitation.RoadPulse("out")
    dae, _ = simulation.problem(system, source)
    grid = np.arange(1, int(round(DURATION / OUTPUT_STEP)) + 1) * OUTPUT_STEP
    opts = {
        "reltol": 1e-7,
        "abstol": 1e-8,
        "max_step_size": simulation.STEP_FRACTION * source.shortest_feature,
        "max_num_steps": 100000,
        "max_order": integration.COMPRESSIBLE_MAX_ORDER,
        "disable_internal_warnings": True,
        "show_eval_warnings": False,
    }
    x0 = ca.DM(system.equilibrium / np.array(system.scale))
    p0 = ca.DM.zeros(dae["p"].numel())
    i = system.states.index("theta_s")

    def run(F, times):
        F(x0=x0, p=p0)
        seconds, out = median_time(lambda: F(x0=x0, p=p0), times)
        return seconds, np.array(out["xf"].full())[i] * system.scale[i]

    reference = run(
        ca.integrator(
            "reference", "cvodes", dae, 0.0, grid, {**opts, "reltol": 1e-11, "abstol": 1e-12, "max_num_steps": 10**7}
        ),
        1,
    )[1]
    plain = ca.integrator("cvodes", "cvodes", dae, 0.0, grid, opts)
    seconds, theta = run(plain, repeat)
    out = {
        "case": f"{CONFIG} compressible, out-of-phase bump, {DURATION:g} s, {OUTPUT_STEP * 1e3:g} ms output",
        "cvodes": {
            "s": seconds,
            "steps": int(plain.stats()["nsteps"]),
            "max_roll_error_rad": float(np.max(np.abs(theta - reference))),
        },
    }
    start = time.perf_counter()
    try:  # the compiled right-hand side of simulate(..., jit=True)
        jitted = ca.integrator("jit", "cvodes", integration.compile_rhs(dae), 0.0, grid, opts)
        built = time.perf_counter() - start
        seconds, theta = run(jitted, repeat)
        out["cvodes_jit"] = {
            "s": seconds,
            "compile_s": built,
            "max_roll_error_rad": float(np.max(np.abs(theta - reference))),
        }
    except RuntimeError as err:  # no compiler: the plain integrator is what runs
        out["cvodes_jit"] = {"error": str(err).splitlines()[-1]}
    for degree in (3, 5):
        radau = ca.integrator(
            "radau",
            "collocation",
            dae,
            0.0,
            grid,
            {
                "number_of_finite_elements": 1,
                "interpolation_order": degree,
                "collocation_scheme": "radau",
                "rootfinder": "fast_newton",
            },
        )
        seconds, theta = run(radau, 1)
        out[f"collocation_radau_{degree}"] = {
            "s": seconds,
            "max_roll_error_rad": float(np.max(np.abs(theta - reference))),
        }
    return out


def derive_costs() -> dict:
    """Issue 13: ``python -m derive`` into a temporary folder with the committed store of displayed
    differences (warm) and without it (``--no-cache``, cold), each in its own process."""
    import subprocess
    import sys
    import tempfile

    out = {}
    for label, extra in (("warm_s", []), ("cold_no_cache_s", ["--no-cache"])):
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            subprocess.run([sys.executable, "-m", "derive", "--out", tmp, *extra], check=True, capture_output=True)
            out[label] = time.perf_counter() - start
    out["target_s"] = 30.0
    return out


def circuit_costs(p: Parameters, repeat: int) -> dict:
    """Issue 22: the derivation of a user's circuit by ``hpmodel circuit derive`` in a fresh process (its module
    written into an empty cache), the same call again (the module reused), and the 4 s lateral step of IC-I
    (the preset, the thesis' functions) against IC-I-ACC (a circuit whose links are algebraic: IDAS); the 2 s
    out-of-phase bump of the thesis' valves solved at run time (UC and IC-I with the valve) against the same
    valves as branches of the file (UC-DV: the valves' drops algebraic; IC-I-NOV: explicit), and of IC-I against
    IC-I with the oil's inertance in its pipes (an added mass the vehicle solves with its accelerations)."""
    import subprocess
    import sys

    from hpmodel import circuit as hc
    from hpmodel import valves

    out = {}
    old = os.environ.get("HPMODEL_CACHE")
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["HPMODEL_CACHE"] = str(Path(tmp) / "cache")
        try:
            path = Path(tmp) / "mine.toml"
            path.write_text(
                (hc.PRESET_FOLDER / "IC-I-ACC.toml").read_text().replace('name = "IC-I-ACC"', 'name = "mine"')
            )
            for label in ("derive_new_circuit_s", "derive_again_reused_s"):
                start = time.perf_counter()
                subprocess.run([sys.executable, "-m", "hpmodel", "circuit", "derive", str(path)], check=True)
                out[label] = time.perf_counter() - start
            inert = Path(tmp) / "inert.toml"
            inert.write_text(
                (hc.PRESET_FOLDER / "IC-I.toml")
                .read_text()
                .replace('name = "IC-I"', 'name = "IC-I inertance"')
                .replace('published = "cross_13"\n', "")
                .replace('kind = "pipe"', 'kind = "pipe"\ninertance = true')
            )
            subprocess.run([sys.executable, "-m", "hpmodel", "circuit", "derive", str(inert)], check=True)
            cases = {
                "lateral_step_4s": (excitation.LateralStep(), 4.0, (("IC-I", None), ("IC-I-ACC", None))),
                "bump_2s": (
                    excitation.RoadPulse("out"),
                    2.0,
                    (
                        ("UC", valves.DampingValve()),
                        ("UC-DV", None),
                        ("IC-I", valves.InterconnectionValve()),
                        ("IC-I-NOV", None),
                        ("IC-I", None),
                        (str(inert), None),
                    ),
                ),
            }
            for label, (source, duration, runs) in cases.items():
                for name, valve in runs:
                    circuit = configs.get(name)
                    system = vehicle.VehicleSystem(circuit, p, "derived", valve, vehicle.THESIS)
                    simulation.simulate(system, source, duration, output_step=0.01)  # built and compiled once
                    case = f"{circuit.name.replace(' ', '_')}{'_valve_at_run_time' if valve else ''}"
                    out[f"{label}_{case}_s"], _ = median_time(
                        lambda: simulation.simulate(system, source, duration, output_step=0.01), repeat
                    )
        finally:
            if old is None:
                del os.environ["HPMODEL_CACHE"]
            else:
                os.environ["HPMODEL_CACHE"] = old
    return out


#: the transmissibility curves timed per method: no valves, damping valves (a DAE), normally-open valves
CURVES = (("IC-I", "vertical", "none"), ("UC", "roll", "damping"), ("IC-II", "roll", "interconnection"))


def transmissibility_costs(p: Parameters, repeat: int) -> dict:
    """Issue 13: one transmissibility curve at section 4.5's 42 frequencies by the periodic orbit and by
    the time march (each built once, then timed), 30 frequencies without valves by the orbit, and all
    of Figs 4.10-4.15 (section 4.5's 42 curves with their figures, as ``hpmodel reproduce`` runs them)."""
    out = {"frequencies": len(transmissibility.FREQUENCIES)}
    for name, mode, valve in CURVES:
        system = vehicle.VehicleSystem(configs.get(name), p, "derived", chapter4.VALVES[valve], THESIS)
        row = {}
        for method in transmissibility.METHODS:
            curve = lambda: transmissibility.transmissibility(
                system,
                transmissibility.FREQUENCIES,
                mode,  # noqa: E731
                method=method,
            )
            curve()
            row[f"{method}_s"], rows = median_time(curve, max(1, repeat // 2))
            row[f"{method}_rows"] = rows
        row["speedup"] = row["march_s"] / row["periodic_s"]
        row["max_relative_difference"] = max(
            abs(a[k] / b[k] - 1)
            for a, b in zip(row.pop("periodic_rows"), row.pop("march_rows"))
            for k in ("sprung", "unsprung")
        )
        out[f"{name} {mode}, {valve} valves"] = row
    system = vehicle.VehicleSystem(configs.get("IC-I"), p, "derived", assumptions=THESIS)
    thirty = np.linspace(0.5, 15.0, 30)
    transmissibility.transmissibility(system, thirty)
    out["IC-I vertical, 30 frequencies, periodic_s"], _ = median_time(
        lambda: transmissibility.transmissibility(system, thirty), repeat
    )
    out["target_30_frequencies_s"] = 1.0
    from hpmodel.thesis.reproduce import section_4_5 as section

    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        section.transmissibility_checks(Path(folder), p)
        out["figs_4_10_to_4_15_s"] = time.perf_counter() - start  # 42 curves, both models, and the figures
    out["target_figs_4_10_to_4_15_s"] = 20.0
    return out


def simulation_costs(p: Parameters, args) -> dict:
    """Issue 4's cases: incompressible and compressible runs (the compressible one also with its
    right-hand side compiled, ``jit=True``) and a sweep, each against the baseline, and the linear
    frequency response."""
    source = excitation.RoadPulse("out")
    max_step = simulation.STEP_FRACTION * source.shortest_feature
    report = {}
    for label, compressible, method, target in (
        ("incompressible", False, "RK45", 60),
        ("compressible", True, "Radau", 700),
    ):
        system = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived", assumptions=THESIS, compressible=compressible)
        simulation.simulate(system, source, DURATION, OUTPUT_STEP)  # build and cache
        ours, result = median_time(lambda: simulation.simulate(system, source, DURATION, OUTPUT_STEP), args.repeat)
        f = baseline(p, compressible)
        scale = np.array(system.scale)
        # the baseline timed as many times as ours (issue 13)
        theirs, base = median_time(
            lambda: run_baseline(f, source, scale, system.equilibrium, method, max_step, OUTPUT_STEP), args.repeat
        )
        report[label] = {
            "hpmodel_cvodes_s": ours,
            f"baseline_lambdify_{method.lower()}_s": theirs,
            "speedup": theirs / ours,
            "target_speedup": target,
            "baseline_status": base.message,
            "repeats": args.repeat,
            "max_roll_difference_rad": float(np.max(np.abs(base.y[1] * scale[1] - result["theta_s"]))),
        }
        if compressible:  # the same with the compiled right-hand side (--jit)
            start = time.perf_counter()
            first = simulation.simulate(system, source, DURATION, OUTPUT_STEP, jit=True)
            report[label].update(jit=first.info["jit"], jit_first_run_with_compile_s=time.perf_counter() - start)
            if first.info["jit"] == "compiled":
                jitted, _ = median_time(
                    lambda: simulation.simulate(system, source, DURATION, OUTPUT_STEP, jit=True), args.repeat
                )
                report[label].update(hpmodel_cvodes_jit_s=jitted, speedup_jit=theirs / jitted)
    system = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived", assumptions=THESIS)
    areas = np.linspace(0.5, 2.0, args.designs) * configs.get(CONFIG).orifice_area
    sweep = lambda: simulation.sweep(system, source, DURATION, {"strut.orifice_area": areas}, SWEEP_STEP)  # noqa: E731
    sweep()
    ours, swept = median_time(sweep, max(1, args.repeat // 2))
    f = baseline(p, free=("A_12", "A_13"))
    scale = np.array(system.scale)
    start = time.perf_counter()
    runs = [run_baseline(f, source, scale, system.equilibrium, "RK45", max_step, SWEEP_STEP, (a, a)) for a in areas]
    # peaks refined between samples as hpmodel's are (signals.peak), so that both compare alike
    peaks = [abs(signals.peak(r.t, r.y[1] * scale[1])[0]) for r in runs]
    theirs = time.perf_counter() - start
    report["sweep"] = {
        "designs": args.designs,
        "hpmodel_map_threads_s": ours,
        "baseline_python_loop_s": theirs,
        "speedup": theirs / ours,
        "target_speedup": 60,
        "max_peak_roll_difference_rad": float(np.max(np.abs(np.array(peaks) - swept.peak("theta_s")))),
    }
    build = time.perf_counter()
    fresh = vehicle.VehicleSystem(configs.get(CONFIG), p.replace({"pipe.length": 1.5}), "derived")  # nothing cached
    frequencies = np.linspace(0.1, 15.0, 1000)
    transmissibility.linear_transmissibility(fresh, frequencies, "vertical")
    first = time.perf_counter() - build
    again, _ = median_time(lambda: transmissibility.linear_transmissibility(fresh, frequencies, "roll"), args.repeat)
    report["linear_frf"] = {
        "frequencies": len(frequencies),
        "first_call_with_linearisation_s": first,
        "after_linearisation_s": again,
        "target_s": 0.05,
    }
    return report


def cluster_costs(p: Parameters, designs: int) -> dict:
    """Issue 13: ``designs`` orifice areas of the 10 s bump (10 ms output) in-process (CasADi ``map``, two
    threads) and on a two-process ``LocalCluster`` in chunks of 10, 100 and 1000 designs, and with only the
    summary rows travelling back (``sweep_summaries``, chunks of 100)."""
    system = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived", assumptions=THESIS)
    source = excitation.RoadPulse("out")
    areas = np.linspace(0.5, 2.0, designs) * configs.get(CONFIG).orifice_area
    run = lambda **kw: simulation.sweep(system, source, DURATION, {"strut.orifice_area": areas}, SWEEP_STEP, **kw)  # noqa: E731
    simulation.sweep(system, source, DURATION, {"strut.orifice_area": areas[:4]}, SWEEP_STEP)  # build
    start = time.perf_counter()
    here = run()
    out = {"designs": designs, "in_process_designs_per_s": designs / (time.perf_counter() - start)}
    cluster.client("local:2")  # started once, outside the timings
    for chunk in (10, 100, 1000):
        start = time.perf_counter()
        there = run(scheduler="local:2", chunk=chunk)
        out[f"local_cluster_2_processes_chunk_{chunk}_designs_per_s"] = designs / (time.perf_counter() - start)
        out[f"chunk_{chunk}_max_peak_roll_difference_rad"] = float(
            np.max(np.abs(there.peak("theta_s") - here.peak("theta_s")))
        )
    start = time.perf_counter()  # only the summary rows travel (swept whole on the workers)
    rows = simulation.sweep_summaries(
        system, source, DURATION, {"strut.orifice_area": areas}, SWEEP_STEP, scheduler="local:2", chunk=100
    )
    out["summaries_only_chunk_100_designs_per_s"] = designs / (time.perf_counter() - start)
    out["summaries_only_max_peak_roll_difference_rad"] = float(
        np.max(np.abs(np.array([r["peak_magnitude_theta_s_rad"] for r in rows]) - here.peak("theta_s")))
    )
    return out


def budget_costs(p: Parameters, repeat: int) -> dict:
    """Issue 20: the road that rolls the bus over, the calls of ``CALL_SPAN`` against one call (the bump,
    10 s: least CPU time and largest difference of the roll), and a class-C road's peak memory per simulated second
    (20 and 40 s at 25 m/s, a fresh process each: the difference over the 20 s between them) against the
    count of ``simulation.check_size``."""
    import subprocess
    import sys

    out = {}
    system = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived", ride_filters=True)
    road = excitation.get("iso8608:H", speed=40.0, duration=10.0, track=2 * p.vehicle.tyre_half_track)
    start = time.perf_counter()
    run = simulation.simulate(system, road, 10.0)
    out["rolled_over_road"] = {
        "wall_s": time.perf_counter() - start,
        "ended_at_s": run.info["duration_s"],
        "message": run.message,
    }
    bump = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived", assumptions=THESIS)
    source = excitation.RoadPulse("out")

    def cpu(span: float) -> tuple[float, simulation.Result]:
        """The least CPU time of ``3 * repeat`` runs with calls of ``span`` (a shared machine's load barely
        touches it), and the run."""
        saved, simulation.CALL_SPAN = simulation.CALL_SPAN, span
        try:
            simulation.simulate(bump, source, DURATION, OUTPUT_STEP)  # build
            times = []
            for _ in range(3 * repeat):
                start = time.process_time()
                run = simulation.simulate(bump, source, DURATION, OUTPUT_STEP)
                times.append(time.process_time() - start)
            return min(times), run
        finally:
            simulation.CALL_SPAN = saved

    out["calls_cpu_s"], calls = cpu(simulation.CALL_SPAN)
    out["one_call_cpu_s"], one = cpu(1e9)
    out["calls_max_roll_difference_rad"] = float(np.max(np.abs(calls["theta_s"] - one["theta_s"])))
    script = (
        "import resource, sys; from hpmodel import configs, excitation, simulation, vehicle; "
        "from hpmodel.params import Parameters; p = Parameters(); d = float(sys.argv[1]); "
        "s = vehicle.VehicleSystem(configs.get('IC-I'), p, ride_filters=True); "
        "r = excitation.get('iso8608:C', speed=25.0, duration=d, track=2 * p.vehicle.tyre_half_track); "
        "x = simulation.simulate(s, r, d, 0.01); x.summary(); "
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)"
    )
    peak = {
        d: float(
            subprocess.run([sys.executable, "-c", script, str(d)], capture_output=True, text=True, check=True).stdout
        )
        for d in (20.0, 40.0)
    }
    counted = {}
    for d in peak:
        r = excitation.get("iso8608:C", speed=25.0, duration=d, track=2 * p.vehicle.tyre_half_track)
        key = (d, 0.01, integration.dense_spacing(integration.default_max_step(r, d, 0.01)))
        counted[d] = 8.0 * integration.samples(*key) * integration.run_columns(system) + r.nbytes
    out["road_memory_per_simulated_s_mb"] = {
        "measured": (peak[40.0] - peak[20.0]) / 20 / 1e6,
        "counted": (counted[40.0] - counted[20.0]) / 20 / 1e6,
    }
    return out


def reproduce_costs(p: Parameters) -> dict:
    """Issue 13: ``hpmodel reproduce`` into a temporary folder, with the time of each section."""
    import tempfile

    from hpmodel.thesis import reproduce

    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        summary = reproduce.reproduce(Path(folder), p)
    return {
        "total_s": time.perf_counter() - start,
        "section_s": summary["section_seconds"],
        "target_s": 60,
        "reproduced": summary["reproduced"],
        "values": summary["total"],
    }


def export_costs(p: Parameters, repeat: int) -> dict:
    """Issue 26: ``export.export`` of IC-I as an FMU (compiled by gcc -O2) and as C, incompressible and
    compressible; FMPy's CVODE run of the FMU under the out-of-phase bump from a CSV (2 ms samples, 10 s)
    against ``simulation.simulate`` (CVODES) of the same CSV: with the inputs held as ``export.input_table``
    gives them (FMPy stops at each of its 4 parts per sample; relative tolerance 1e-9 and 1e-7, the absolute
    ones that times the system's scales) and with the samples as a plain table (FMPy then holds them over its
    own steps), each with its largest difference in roll."""
    import fmpy

    from hpmodel import export

    out = {}
    with tempfile.TemporaryDirectory() as folder:
        for label, compressible in (("incompressible", False), ("compressible", True)):
            system = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived", compressible=compressible)
            for fmt in export.FORMATS:
                path = Path(folder, f"{label}{export.FORMATS[fmt]}")
                seconds, _ = median_time(lambda: export.export(system, path, fmt), max(1, repeat // 2))
                out[f"{fmt}_{label}_s"] = seconds
        system = vehicle.VehicleSystem(configs.get(CONFIG), p, "derived")
        grid = np.arange(0.0, DURATION + 1e-3, 2e-3)
        road = excitation.RoadPulse("out").sample(grid)
        series = excitation.TimeSeries(tuple(grid), tuple(road["x_ol"]), tuple(road["x_or"]), tuple(0 * grid))
        path = Path(folder, "incompressible.fmu")
        own, reference = median_time(lambda: simulation.simulate(system, series, DURATION), repeat)
        out["case"] = f"{CONFIG} derived, out-of-phase bump from a CSV of 2 ms samples, {DURATION:g} s, 1 ms output"
        out["hpmodel_cvodes_s"] = own
        names = list(export.INPUTS)
        plain = np.zeros(len(grid), dtype=[("time", float)] + [(n, float) for n in names])
        plain["time"], plain["x_ol"], plain["x_or"] = grid, road["x_ol"], road["x_or"]
        plain["xd_ol"], plain["xd_or"] = road["xd_ol"], road["xd_or"]
        for label, table, rtol in (
            ("held_rtol_1e-9", export.input_table(series, names), 1e-9),
            ("held_rtol_1e-7", export.input_table(series, names), 1e-7),
            ("plain_table_rtol_1e-7", plain, 1e-7),
        ):
            run = lambda: fmpy.simulate_fmu(
                str(path),
                stop_time=DURATION,
                output_interval=1e-3,  # noqa: E731
                relative_tolerance=rtol,
                input=table,
                output=["theta_s"],
                record_events=False,
            )
            seconds, result = median_time(run, max(1, repeat // 2))
            out[f"fmpy_cvode_{label}_s"] = seconds
            out[f"fmpy_cvode_{label}_max_roll_difference_over_peak"] = float(
                np.max(np.abs(result["theta_s"] - reference["theta_s"])) / np.max(np.abs(reference["theta_s"]))
            )
    return out


#: the groups of cases ``--only`` can choose
GROUPS = (
    "simulation",
    "transmissibility",
    "design",
    "cluster",
    "reproduce",
    "derive",
    "integrators",
    "export",
    "budget",
    "circuits",
    "spectral",
    "spectral-design",
    "spectral-front",
    "spectral-sweep",
    "spectral-four-wheel",
    "gas",
    "full-vehicle",
)


def spectral_costs(p: Parameters, repeat: int) -> dict:
    """Issue 24: the spectral ride metrics of IC-I on a class-C road at 25 m/s (``hpmodel.spectral.ride``, the
    statistical linearisation's fixed point) against the time domain's mean of 4 roads of 20 s, and the two
    answers' weighted vertical accelerations."""
    out, answer = _spectral_against_time("IC-I", p, repeat)
    return {**out, "iterations": answer.iterations}


def _spectral_against_time(config: str, p: Parameters, repeat: int) -> tuple[dict, object]:
    """The spectral ride of ``config`` on class C at 25 m/s (``repeat`` times, the median) and the time domain's
    mean of 4 roads of 20 s: their times and weighted vertical accelerations, and the spectral answer."""
    from hpmodel import spectral

    system = vehicle.VehicleSystem(configs.get(config), p, ride_filters=True)
    out = {}
    out["spectral_s"], answer = median_time(lambda: spectral.ride(system, "C", 25.0), repeat)
    out["time_domain_4x20s_s"], judge = median_time(lambda: spectral.time_domain(system, "C", 25.0, 4, 20.0), 1)
    out["weighted_rms_vertical_spectral_m_per_s2"] = answer.metrics["weighted_rms_vertical_m_per_s2"]
    out["weighted_rms_vertical_time_m_per_s2"] = judge["metrics"]["weighted_rms_vertical_m_per_s2"]
    return out, answer


def spectral_design_costs(p: Parameters, repeat: int) -> dict:
    """Issue 24: design by the spectral metrics (``design.optimise(method=...)``) on the benchmark's case, the
    spectral function's own costs and the time method's gradient by adjoint against forward sensitivities."""
    from hpmodel import spectral

    names = ("strut.orifice_area", "pipe.diameter", "pipe.length")
    x = np.array([58e-6, 0.03, 1.539])
    linear = spectral.Linearisation(vehicle.VehicleSystem(configs.get(CONFIG), p, free=names), "C", 25.0)
    z = ca.MX.sym("z", 3)
    wk = linear.function(z)[0][0]
    out = {"case": f"{CONFIG}, 3 variables, class C at 25 m/s, peak roll <= 0.05 rad (judge: 20 s, seed 1)"}
    for key, expr in (("function_s", wk), ("gradient_s", ca.gradient(wk, z)), ("hessian_s", ca.hessian(wk, z)[0])):
        f = ca.Function(key, [z], [expr])
        out[key], _ = median_time(lambda f=f: f(x * 1.1), repeat)
    for method in ("spectral", "spectral+time"):
        start = time.perf_counter()
        result = design.optimise(
            CONFIG, {n: design.VARIABLES[n] for n in names}, p, 0.05, ("C", 25.0, 20.0, 1), method=method
        )
        out[method] = {
            "s": time.perf_counter() - start,
            "status": result.status,
            "iterations": result.iterations,
            "variables": result.variables,
            "weighted_rms_after": result.weighted_rms_after,
            "resimulated_difference": result.resimulated["weighted_rms_vertical_difference"],
            "spectral_stage": result.spectral_start,
        }
    road = excitation.random_road("C", 25.0, 5.0, 1, 2 * p.vehicle.tyre_half_track)
    problem = design.Problem(CONFIG, p, names, road, 5.0)
    gradient = ca.Function("gradient", [z], [ca.gradient(problem.objective(z), z)])
    out["time_gradient_5s_road_adjoint_s"], _ = median_time(lambda: gradient(x), 1)
    forced = problem.objective.forward(3)  # forward sensitivities, one direction per variable
    forward = ca.Function("forward", [z], [forced(z, problem.objective(z), ca.DM.eye(3))])
    out["time_gradient_5s_road_forward_s"], _ = median_time(lambda: forward(x), 1)
    return out


def spectral_front_costs(p: Parameters) -> dict:
    """Issue 24: the 10-point ride-roll front of ``design_costs`` (IC-I's orifice area, class C at 25 m/s, a 2 s
    road, roll limits 0.045-0.07 rad) by the spectral method and by the time method, side by side: each one NLP for
    all its limits, warm-started (``design.pareto``); the seconds, the points found, each point's Ipopt iterations
    and the optima judged (the distinct ones: a limit the previous optimum meets shares its judge)."""
    limits = np.linspace(0.045, 0.07, 10)
    out = {"case": f"{CONFIG}, orifice area, class C at 25 m/s for 2 s, roll limits 0.045-0.07 rad, 10 points"}
    for method in ("spectral", "time"):
        start = time.perf_counter()
        _, front = design.pareto(
            CONFIG, {"strut.orifice_area": (2e-5, 3e-4)}, limits, p, ("C", 25.0, 2.0, 1), method=method
        )
        out[method] = {
            "s": time.perf_counter() - start,
            "found": sum(r.success for r in front),
            "iterations": [r.iterations for r in front],
            "hessian": front[0].hessian,
            "judged": len({tuple(r.variables.items()) for r in front}),
        }
    return out


#: the 10^4-design screening (issue 24's target: under 10 s): IC-I's orifice area, pipe diameter and length,
#: SWEEP_VALUES log-spaced values each over these ranges
SWEEP_GRID = {"strut.orifice_area": (2e-5, 3e-4), "pipe.diameter": (0.006, 0.04), "pipe.length": (0.5, 10.0)}
SWEEP_VALUES = 22


def spectral_sweep_costs(p: Parameters) -> dict:
    """Issue 24: the spectral screening (``spectral.sweep``, 2 threads) of 64 designs of IC-I's orifice area and of
    full-UC's, uncompiled and compiled to C (``jit``, its compilation timed apart); and of 10^4 designs of IC-I
    (:data:`SWEEP_GRID`, compiled): the screening's seconds and the whole call's (the linearisation built, the
    screening compiled, the rows ranked)."""
    from hpmodel import spectral

    out = {}
    for config in (CONFIG, "full-UC"):
        system = vehicle.VehicleSystem(configs.get(config), p, free=("strut.orifice_area",))
        grid = {"strut.orifice_area": np.linspace(2e-5, 3e-4, 64)}
        case = out.setdefault(config, {"case": f"{config}, 64 orifice areas, class C at 25 m/s, 2 threads"})
        for jit in (False, True):
            result = spectral.sweep(system, grid, "C", 25.0, best=0, jit=jit)
            case["compiled" if jit else "uncompiled"] = {
                "jit": result["jit"],
                "compile_s": result["compile_seconds"],
                "screening_s": result["seconds"],
                "designs_per_second": result["designs"] / result["seconds"],
                "without_an_answer": sum("message" in r for r in result["rows"]),
            }
    system = vehicle.VehicleSystem(configs.get(CONFIG), p, free=tuple(SWEEP_GRID))
    grid = {k: np.geomspace(*bounds, SWEEP_VALUES) for k, bounds in SWEEP_GRID.items()}
    start = time.perf_counter()
    result = spectral.sweep(system, grid, "C", 25.0, best=0, jit=True)
    out["designs_10_4"] = {
        "case": f"{CONFIG}, {' x '.join([str(SWEEP_VALUES)] * 3)} designs of {', '.join(SWEEP_GRID)}, class C at "
        "25 m/s, 2 threads, compiled",
        "designs": result["designs"],
        "jit": result["jit"],
        "compile_s": result["compile_seconds"],
        "screening_s": result["seconds"],
        "whole_call_s": time.perf_counter() - start,
        "without_an_answer": sum("message" in r for r in result["rows"]),
    }
    return out


#: the 6-variable design of a four-wheel circuit (issue 24's target: converged within 10 minutes): the warp-free
#: circuit's side and axle accumulators and orifices, the pipes' diameter and length, within these bounds
FOUR_WHEEL_DESIGN = {
    "circuit.acc_side_*.gas_volume": (1e-3, 8e-3),
    "circuit.acc_axle_*.gas_volume": (1e-4, 2e-3),
    "circuit.orifice_side_*.area": (2e-5, 2e-3),
    "circuit.orifice_axle_*.area": (2e-5, 2e-3),
    "pipe.diameter": (0.01, 0.05),
    "circuit.pipe_*.length": (1.0, 6.0),
}


def spectral_four_wheel_costs(p: Parameters) -> dict:
    """Issue 24 on two axles: full-UC's spectral ride on class C at 25 m/s against the time domain's mean of 4 roads
    of 20 s, and the 6-variable design of ``full-warp-free`` (:data:`FOUR_WHEEL_DESIGN`) by the spectral method
    under full-UC's peak roll of docs/full-vehicle.md (0.0589 rad) and a working space of 0.8, judged on a 5 s road
    (seed 1)."""
    out, _ = _spectral_against_time("full-UC", p, 1)
    start = time.perf_counter()
    result = design.optimise(
        "full-warp-free",
        FOUR_WHEEL_DESIGN,
        p,
        0.0589,
        ("C", 25.0, 5.0, 1),
        method="spectral",
        limits={"working_space": 0.8},
    )
    out["design_6_variables"] = {
        "case": "full-warp-free, 6 variables, class C at 25 m/s, peak roll <= 0.0589 rad, working space <= 0.8",
        "s": time.perf_counter() - start,
        "status": result.status,
        "iterations": result.iterations,
        "variables": result.variables,
        "weighted_rms_before": result.weighted_rms_before,
        "weighted_rms_after": result.weighted_rms_after,
        "peak_roll_after_rad": result.peak_roll_after_rad,
        "working_space_after": result.constraints["working_space"]["after"],
        "resimulated_difference": result.resimulated["weighted_rms_vertical_difference"],
    }
    return out


def gas_costs(p: Parameters, repeat: int) -> dict:
    """Issue 25: a 10 s run of IC-I's out-of-phase bump (the benchmark's case) with the thermal gases against the
    polytropic one, the gas spring's dynamic rate at 13 frequencies, and a p-x loop fit of the time constant."""
    from hpmodel import gas

    source = excitation.get("bump-out-of-phase")
    out = {"case": f"{CONFIG}, out-of-phase bump, 10 s (ideal and real nitrogen, one temperature per gas volume)"}
    for law in gas.LAWS:
        system = vehicle.VehicleSystem(configs.get(CONFIG), p, gas=law)
        out[f"run_10s_{law}_s"], run = median_time(lambda s=system: simulation.simulate(s, source, 10.0), repeat)
        out[f"run_10s_{law}_peak_roll_rad"] = float(np.max(np.abs(run["theta_s"])))
    f = np.geomspace(0.01, 10.0, 13)
    out["dynamic_rate_13_frequencies_s"], _ = median_time(
        lambda: gas.dynamic_rates(configs.get("UC"), p, "thermal", f), 1
    )
    t = np.linspace(0.0, 20.0, 161)
    x = 0.03 * np.sin(2 * np.pi * 0.1 * t)
    loop = gas.Loop(t, x, np.full_like(t, 4e6))
    measured = np.array(
        gas.loop_pressure(configs.get("UC"), p.replace({"gas.thermal_time_constant": 3.0}), "thermal", loop)
    )
    loop = gas.Loop(t, x, measured.ravel())
    out["fit_161_samples_s"], result = median_time(
        lambda: gas.fit_loop(configs.get("UC"), p, "thermal", loop, ["gas.thermal_time_constant"]), 1
    )
    out["fit_estimate_s"] = result.estimates["gas.thermal_time_constant"]
    return out


def full_vehicle_costs(p: Parameters, repeat: int, designs: int) -> dict:
    """Issue 23: a 10 s run of the 7-DOF full vehicle (full-IC-I, its out-of-phase bump reaching the rear axle
    wheelbase / speed later) against the roll plane's (IC-I), the pitch plane's, the modal analysis of one circuit,
    and a sweep of ``designs`` full-vehicle designs (strut.orifice_area, 2 threads; 5 s of the lateral step)."""
    from hpmodel import modes

    source = excitation.get("bump-out-of-phase")
    out = {"case": "out-of-phase bump, 10 s: full-IC-I (full and pitch plane) against IC-I (roll plane)"}
    for label, name, model in (
        ("roll_plane", CONFIG, None),
        ("full", "full-IC-I", "full"),
        ("pitch_plane", "full-IC-I", "pitch-plane"),
    ):
        system = vehicle.VehicleSystem(configs.get(name), p, vehicle=model)
        out[f"run_10s_{label}_s"], _ = median_time(lambda s=system: simulation.simulate(s, source, 10.0), repeat)
        out[f"{label}_states"] = len(system.states)
    full = vehicle.VehicleSystem(configs.get("full-IC-I"), p)
    out["modes_table_s"], _ = median_time(lambda: modes.table(full), repeat)
    swept = vehicle.VehicleSystem(configs.get("full-IC-I"), p, free=("strut.orifice_area",))
    grid = list(np.geomspace(2e-5, 3e-4, designs))
    out[f"sweep_{designs}_designs_5s_s"], result = median_time(
        lambda: simulation.sweep(swept, excitation.LateralStep(), 5.0, {"strut.orifice_area": grid}, 0.01), 1
    )
    out[f"sweep_{designs}_designs_completed"] = int(np.sum(result.success))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="benchmarks/results.json")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--designs", type=int, default=100)
    parser.add_argument("--cluster-designs", type=int, default=10000)
    parser.add_argument("--sweep-designs", type=int, default=1000, help="designs of the full vehicle's sweep")
    parser.add_argument("--only", choices=GROUPS, help="run one group of cases and update its entries in --out")
    args = parser.parse_args(argv)
    p = Parameters()
    path = Path(args.out)
    report = json.loads(path.read_text()) if args.only and path.exists() else {}
    report.update(
        {
            "case": f"{CONFIG} derived, out-of-phase bump, {DURATION:g} s",
            "machine": platform.platform(),
            "cores": os.cpu_count(),
            "python": platform.python_version(),
            "casadi": ca.__version__,
        }
    )
    if args.only in (None, "simulation"):
        report.update(simulation_costs(p, args))
    if args.only in (None, "transmissibility"):
        report["transmissibility"] = transmissibility_costs(p, args.repeat)
    if args.only in (None, "design"):
        report["design"] = design_costs(p, args.repeat)
    if args.only in (None, "cluster"):
        report["cluster"] = cluster_costs(p, args.cluster_designs)
    if args.only in (None, "reproduce"):
        report["reproduce"] = reproduce_costs(p)
    if args.only in (None, "derive"):
        report["derive"] = derive_costs()
    if args.only in (None, "circuits"):
        report["circuits"] = circuit_costs(p, args.repeat)
    if args.only in (None, "integrators"):
        report["integrators"] = integrator_costs(p, args.repeat)
    if args.only in (None, "export"):
        report["export"] = export_costs(p, args.repeat)
    if args.only in (None, "budget"):
        report["budget"] = budget_costs(p, args.repeat)
    if args.only in (None, "spectral"):
        report["spectral"] = spectral_costs(p, args.repeat)
    if args.only in (None, "spectral-design"):
        report["spectral_design"] = spectral_design_costs(p, args.repeat)
    if args.only in (None, "spectral-front"):
        report["spectral_front"] = spectral_front_costs(p)
    if args.only in (None, "spectral-sweep"):
        report["spectral_sweep"] = spectral_sweep_costs(p)
    if args.only in (None, "spectral-four-wheel"):
        report["spectral_four_wheel"] = spectral_four_wheel_costs(p)
    if args.only in (None, "gas"):
        report["gas"] = gas_costs(p, args.repeat)
    if args.only in (None, "full-vehicle"):
        report["full_vehicle"] = full_vehicle_costs(p, args.repeat, args.sweep_designs)
    path.write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
