# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Time responses of the roll-plane vehicle (chapter 4, Figs 4.3-4.9)
#
# The 4-DOF vehicle of section 2.3 (eqs 2.1-2.5 as derived; the printed 2.3-2.4 break the
# mirror symmetry, `docs/errata.md`) with incompressible struts, integrated by CVODES (IDAS with
# damping valves). Published model solid, derived dashed. The published IC-IIa forces cannot be
# integrated: the run stops and says where and why (docs/findings.md).

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import analysis, configs, simulation, valves, vehicle
from hpmodel.params import Parameters
from hpmodel.thesis import chapter4, identification, reproduce

p = Parameters()
MODELS = ("published", "derived")
EXCITATIONS = chapter4.EXCITATIONS


def run(name, model, kind, valve=None, assumptions=vehicle.Assumptions()):
    system = vehicle.VehicleSystem(configs.get(name), p, model, valve, assumptions)
    return simulation.simulate(system, EXCITATIONS[kind], chapter4.DURATION, output_step=chapter4.STEP)


VALVES = {"no": None, "damping": valves.DampingValve(), "interconnection": valves.InterconnectionValve()}
runs = {
    (n, m, v, k): run(n, m, k, VALVES[v])
    for n in configs.PRESETS
    for m in MODELS
    for v in VALVES
    for k in EXCITATIONS
    if v != "interconnection" or configs.get(n).interconnected
}
failed = {key: r.message for key, r in runs.items() if not r.success}
failed

# %% [markdown]
# ## Figs 4.3-4.9: (a) without valves, (b) with damping valves, (c) IC with interconnection valves

# %%
FIGURES = {
    "4.3": ("lateral", "theta_s", "sprung roll [rad]"),
    "4.4": ("lateral", "thetad_s", "sprung roll rate [rad/s]"),
    "4.5": ("lateral", "theta_u", "unsprung roll [rad]"),
    "4.6": ("in", "x_s", "sprung bounce [m]"),
    "4.7": ("in", "xdd_s", "sprung acceleration [m/s^2]"),
    "4.8": ("out", "theta_s", "sprung roll [rad]"),
    "4.9": ("out", "thetadd_s", "sprung roll acceleration [rad/s^2]"),
}
for number, (kind, key, label) in FIGURES.items():
    fig, axes = plt.subplots(1, 3, figsize=(16, 3.5), sharey=True)
    for ax, valve, letter in zip(axes, VALVES, "abc"):
        for i, name in enumerate(configs.PRESETS):
            for m, style in zip(MODELS, ("-", "--")):
                if (name, m, valve, kind) in runs:
                    r = runs[(name, m, valve, kind)]
                    ax.plot(r.time, r[key], style, color=f"C{i}", label=f"{name} {m}")
        ax.set(title=f"Fig {number}({letter}): {valve} valves", xlabel="time [s]", ylabel=label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    plt.show()

# %% [markdown]
# ## Chapter 4's readings: which one reproduces section 4.3?
#
# The thesis leaves open whether the side force is one strut's or the `N_u = 2` struts', whether eq
# 2.5's gravity term is kept, how many tyres a side stands on, and about which axis the body rolls
# (`hpmodel.thesis.reproduce.READINGS`). Section 4.3.1 (peak roll, the roll frequency at rest, about the
# rolled body and from the response) and section 4.3.2's out-of-phase bump under each reading, counted
# as the report counts them (published model within 10 %):

# %%
read = reproduce.readings(p)
for reading, checks in read.items():
    print(f"{reading:38s} {sum(c.ok for c in checks):2d} of {len(checks)}")

# %% [markdown]
# ## The arm of eq 2.5, identified from chapter 4 (`hpmodel identify --table 4`)
#
# Ipopt least squares through the simulations and periodic steady states (central-difference
# sensitivities, Gauss-Newton Hessian) of the arm `h_2` to all of chapter 4's values at once: the 15
# time-domain values of section 4.3 and the 18 transmissibility peaks of section 4.5 without valves.
# With the rise of the step and the UC-RB bar as well, neither is identified (standard errors above
# half the estimate). The stored estimate and our values at it (derived model):

# %%
ours = identification.chapter4_values(p, identification.CHAPTER_4_IDENTIFIED)
print(identification.CHAPTER_4_IDENTIFIED)
for label, value in ours.items():
    target = identification.CHAPTER_4_VALUES[label][3]
    within = "within 10 %" if abs(value / target - 1) <= 0.1 else ""
    print(f"{label:48s} thesis {target:7.3f}  ours {value:7.3f}  {within}")

# %% [markdown]
# ## The roll-centre axis (derived in `derive/vehicle.py`)
#
# The sprung mass held laterally at its roll centre `h_2` below its cg, carried by the unsprung mass:
# the inertia about the roll centre, its coupling with the unsprung roll, and the lateral load transfer
# through the roll centre. Modes of UC and IC-I on both axes (thesis set):

# %%
for name in ("UC", "IC-I"):
    for axis in vehicle.ROLL_AXES:
        system = vehicle.VehicleSystem(
            configs.get(name),
            p,
            "derived",
            assumptions=vehicle.Assumptions(end_stops=False, tyre_lift_off=False, roll_axis=axis),
        )
        print(name, axis, [(m.coordinate, round(m.frequency_hz, 2)) for m in analysis.linearise(system).modes])

# %% [markdown]
# ## Linearisation: modes of IC-I at static equilibrium (AD Jacobian)

# %%
lin = analysis.linearise(vehicle.VehicleSystem(configs.get("IC-I"), p, "derived"))
[(m.coordinate, round(m.frequency_hz, 3), round(m.damping_ratio, 4)) for m in lin.modes]

# %% [markdown]
# ## Compressible struts (derived model): chamber pressures and floating pistons as states
#
# Out-of-phase bump on IC-I with incompressible oil and with E = 7e8 and 7e7 Pa (section 3.2.1);
# as E grows the compressible model returns to the incompressible one.

# %%
bump = EXCITATIONS["out"]
fig, ax = plt.subplots(figsize=(7, 3.5))
plain = simulation.simulate(vehicle.VehicleSystem(configs.get("IC-I"), p), bump, 3.0)
ax.plot(plain.time, plain["theta_s"], "k", label="incompressible")
for modulus in (7e10, 7e8, 7e7):
    system = vehicle.VehicleSystem(configs.get("IC-I"), p.replace({"fluid.bulk_modulus": modulus}), compressible=True)
    r = simulation.simulate(system, bump, 3.0)
    ax.plot(r.time, r["theta_s"], "--", label=f"E = {modulus:.0e} Pa")
ax.set(xlabel="time [s]", ylabel="sprung roll [rad]")
ax.legend()
plt.show()

# %% [markdown]
# Many runs of one system can compile its right-hand side to C first (`jit=True`, `--jit`): about a
# second, then each integration of the compressible model about 16 % faster. Without a C compiler the run goes
# uncompiled and `info["jit"]` says so.

# %%
compressible = vehicle.VehicleSystem(configs.get("IC-I"), p.replace({"fluid.bulk_modulus": 7e8}), compressible=True)
fast = simulation.simulate(compressible, bump, 3.0, jit=True)
slow = simulation.simulate(compressible, bump, 3.0)
fast.info["jit"], float(np.max(np.abs(fast["theta_s"] - slow["theta_s"])))

# %% [markdown]
# ## A design sweep: peak roll against the orifice area (one CasADi `map` call, two threads)

# %%
areas = np.linspace(30e-6, 120e-6, 40)
swept = simulation.sweep(
    vehicle.VehicleSystem(configs.get("IC-I"), p), EXCITATIONS["out"], 5.0, {"strut.orifice_area": areas}
)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(areas * 1e6, swept.peak("theta_s"), "o-")
ax.set(xlabel="effective orifice area [mm^2]", ylabel="peak sprung roll [rad]", title="IC-I, out-of-phase bump")
plt.show()

# %% [markdown]
# The same sweep on Dask workers (`hpmodel.cluster`): a local cluster of two worker processes, the
# designs in chunks of 10, each chunk one thread-mapped CasADi call on a worker; the results come back in
# design order and equal the in-process ones (on a cluster, pass the scheduler's address instead). With
# `sweep_summaries` only one row per design comes back.

# %%
from hpmodel import cluster

on_workers = simulation.sweep(
    vehicle.VehicleSystem(configs.get("IC-I"), p),
    EXCITATIONS["out"],
    5.0,
    {"strut.orifice_area": areas},
    scheduler="local:2",
    chunk=10,
)
print(
    "largest difference in peak roll [rad]:", float(np.max(np.abs(on_workers.peak("theta_s") - swept.peak("theta_s"))))
)
# for big sweeps only the summaries travel: each chunk swept whole (judged, summarised) on a worker
rows = simulation.sweep_summaries(
    vehicle.VehicleSystem(configs.get("IC-I"), p),
    EXCITATIONS["out"],
    5.0,
    {"strut.orifice_area": areas},
    scheduler="local:2",
    chunk=10,
)
print(
    "rows:",
    len(rows),
    "largest difference in peak roll [rad]:",
    max(abs(r["peak_magnitude_theta_s_rad"] - q) for r, q in zip(rows, swept.peak("theta_s"))),
)
cluster.close("local:2")  # the cluster the sweep started (kept per process)

# %% [markdown]
# ## The vehicle in other tools: an FMU checked by another importer
#
# `hpmodel.export` writes the state equation as an FMI 3.0 Model Exchange FMU (CasADi's `export_fmu`,
# compiled here with gcc) for Simulink, Dymola, OpenModelica or a test rig, or as C sources
# (`format="c"`): inputs the road under each tyre, its rate and the lateral acceleration, the states and
# `simulate`'s responses as outputs, the free parameters with their units. FMPy, an FMU importer written
# by others (in the test extra: `pip install fmpy`), integrates it with its own CVODE; its inputs come as a
# table FMPy holds between its solver's stops (`export.input_table`), here from a CSV bump like
# `simulate --excitation csv:FILE` reads. Its roll lies on hpmodel's.

# %%
import tempfile
from pathlib import Path

import fmpy

from hpmodel import excitation, export

folder = Path(tempfile.mkdtemp())
ic1 = vehicle.VehicleSystem(configs.get("IC-I"), p)
report = export.export(ic1, folder / "ic1.fmu", "fmu")
print("inputs:", [r["name"] for r in report["inputs"]])
print("parameters:", [f"{r['name']} = {r['start']:.4g} {r['unit']}" for r in report["parameters"]])
grid = np.arange(0.0, 2.0 + 1e-3, 2e-3)
road = EXCITATIONS["out"].sample(grid)
csv_road = excitation.TimeSeries(tuple(grid), tuple(road["x_ol"]), tuple(road["x_or"]), tuple(0 * grid))
imported = fmpy.simulate_fmu(
    str(folder / "ic1.fmu"),
    stop_time=2.0,
    output_interval=1e-3,
    relative_tolerance=1e-9,
    input=export.input_table(csv_road, [r["name"] for r in report["inputs"]]),
    output=["theta_s", "xdd_s"],
    record_events=False,
)
own = simulation.simulate(ic1, csv_road, 2.0)
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.plot(own.time, own["theta_s"], "k", label="hpmodel (CVODES)")
ax.plot(imported["time"], imported["theta_s"], "--", label="the FMU in FMPy (CVODE)")
ax.set(xlabel="time [s]", ylabel="sprung roll [rad]", title="IC-I, out-of-phase bump from a CSV")
ax.legend()
plt.show()
print(
    "largest difference in roll over its peak:",
    float(np.max(np.abs(imported["theta_s"] - own["theta_s"])) / np.max(np.abs(own["theta_s"]))),
)
