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
# # Ride and roll beyond the thesis: ISO 8608 roads, ISO 2631-1 weightings, a sine with dwell
#
# The thesis judges its designs on a bump and a step. A suspension engineer judges them on a standard
# road at highway speed and in a manoeuvre. This notebook builds an ISO 8608 road, checks its realised
# spectrum against the class, shows the ISO 2631-1 weightings against the standard's tables, and compares
# every configuration on a class-C road at 25 m/s and in a sine with dwell (derived model, physical limits on).

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import excitation, metrics, ride
from hpmodel.params import Parameters

p = Parameters()
track = 2 * p.vehicle.tyre_half_track

# %% [markdown]
# ## An ISO 8608 class-C road: two tracks, their spectrum and coherence

# %%
x, left, right = excitation.road_profile("C", 2000.0, 1, track)
check = excitation.road_check("C", x, left, right, track)
print(
    {k: {q: round(v, 6) for q, v in t.items()} for k, t in check["tracks"].items()}, "class:", check["g_d_n0_class_m3"]
)
print([(c["n_cycles_per_m"], round(c["realised"], 2), round(c["model"], 2)) for c in check["coherence"]])
n, psd = excitation.cross_spectral_density(left, left, x[1] - x[0], excitation.CHECK_SEGMENT)
fig, axes = plt.subplots(1, 2, figsize=(12, 3.5))
axes[0].plot(x[:4000], left[:4000] * 1e3, label="left track")
axes[0].plot(x[:4000], right[:4000] * 1e3, label="right track")
axes[0].set(xlabel="distance [m]", ylabel="profile [mm]", title="ISO 8608 class C, seed 1")
axes[0].legend(fontsize=7)
band = (n > 0.01) & (n < 3)
axes[1].loglog(n[band], psd.real[band], lw=0.7, label="realised (Welch)")
axes[1].loglog(n[band], check["g_d_n0_class_m3"] * (n[band] / 0.1) ** -2, "k--", label="ISO 8608 class C")
axes[1].set(xlabel="spatial frequency [cycles/m]", ylabel="G_d [m^3]", title="displacement PSD")
axes[1].legend(fontsize=7)
plt.show()

# %% [markdown]
# ## Too little road, and runs that hold less than their input (issue 20)
#
# A 200 m road holds one 200 m Welch segment: its coherence would be exactly 1 at every frequency, so the
# check withholds it and says why. A run whose road fade-in is a third of it is flagged, and a class-H road
# at 40 m/s that rolls the bus over stops at the integrator call past the small-angle range, not after
# integrating the diverging state for the rest of the 10 s.

# %%
from hpmodel import configs, simulation, vehicle

short = excitation.road_check("C", *excitation.road_profile("C", excitation.road_length(20.0, 10.0), 1, track), track)
print(short["segments"], "segment:", short["warnings"][0])
print([c["realised"] for c in short["coherence"]])
bus = vehicle.VehicleSystem(configs.get("IC-I"), p, ride_filters=True)
print(excitation.random_road("C", 25.0, 3.0, 1, track).shortfalls(3.0))
rough = simulation.simulate(bus, excitation.random_road("H", 40.0, 10.0, 1, track), 10.0)
print(f"ended at {rough.info['duration_s']:.3g} s of 10 s:", rough.message[:90])

# %% [markdown]
# ## ISO 2631-1 weightings (the standard's filter cascade) against its tables

# %%
f = np.logspace(-1, 2, 300)
fig, ax = plt.subplots(figsize=(7, 3.5))
for name, points in (("Wk", {1: 0.482, 4: 0.967, 6.3: 1.054, 16: 0.768}), ("We", {1: 0.880, 4: 0.253, 16: 0.0625})):
    ax.loglog(f, metrics.gain(name, f), label=f"{name} ({metrics.USES[name]})")
    ax.loglog(list(points), list(points.values()), "o", label=f"{name}, ISO 2631-1 tables")
ax.set(xlabel="frequency [Hz]", ylabel="weighting [-]")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
plt.show()

# %% [markdown]
# ## Every configuration on the road and in the manoeuvre (`hpmodel reproduce --only ride`)

# %%
rows = ride.compare(p)
print(f"{'config':7s} {'valves':8s} {'Wk RMS':>8s} {'We RMS':>8s} {'DTL':>6s} {'roll':>7s} {'LTR':>6s}")
for r in rows:
    print(
        f"{r['config']:7s} {r['valve']:8s} {r['road.weighted_rms_vertical_m_per_s2']:8.3f} "
        f"{r['road.weighted_rms_roll_rad_per_s2']:8.3f} {r['road.dynamic_tyre_load_ratio']:6.3f} "
        f"{r['manoeuvre.peak_roll_rad']:7.4f} {r['manoeuvre.peak_load_transfer_ratio']:6.3f}"
    )

# %% [markdown]
# Ride against roll control: Wk-weighted vertical acceleration on the road against the peak roll in the
# sine with dwell (lower left is better on both).

# %%
fig, ax = plt.subplots(figsize=(6, 4))
for i, name in enumerate(dict.fromkeys(r["config"] for r in rows)):
    for r in (r for r in rows if r["config"] == name):
        ax.plot(
            r["manoeuvre.peak_roll_rad"],
            r["road.weighted_rms_vertical_m_per_s2"],
            "o" if r["valve"] == "none" else "s",
            color=f"C{i}",
            label=f"{name}, {r['valve']} valves",
        )
ax.set(xlabel="peak sprung roll, sine with dwell [rad]", ylabel="Wk-weighted RMS, class C at 25 m/s [m/s^2]")
ax.grid(alpha=0.3)
ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
plt.show()

# %% [markdown]
# ## A design by Ipopt through the integrator (`hpmodel optimise`)
#
# IC-I's orifice area for the least Wk-weighted acceleration on the road (a 2 s stretch here, to keep
# the notebook quick), with the sprung roll under the 3 m/s^2 step held to 0.05 rad. Gradients by CVODES'
# sensitivities (adjoint for the objective, forward for the roll constraints, as CasADi chooses); the optimum
# re-simulated by `simulate`.

# %%
from hpmodel import design  # noqa: E402

result = design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, p, roll_limit=0.05, road=("C", 25.0, 2.0, 1))
print(result.status, result.iterations, "iterations")
print("orifice area", result.start, "->", result.variables)
print(
    f"Wk RMS {result.weighted_rms_before:.3f} -> {result.weighted_rms_after:.3f} m/s^2 "
    f"(re-simulated {result.resimulated['weighted_rms_vertical_m_per_s2']:.3f}); "
    f"peak roll {result.peak_roll_before_rad:.4f} -> {result.peak_roll_after_rad:.4f} rad"
)

# %% [markdown]
# ## With the damping valve, its area ratio and limits on the road
#
# The same question with the damping valve of eq 3.6 (an IDAS run: the valve drops are algebraic), its
# area ratio free beside the orifice area, and a limit on the road run besides the roll: three RMS
# strokes within the stop clearance (`limits` also takes `tyre_load` and `min_pressure`, every oil
# chamber's absolute pressure at every 5 ms, which costs a second integrator on that grid).

# %%
valved = design.optimise(
    "IC-I",
    {"strut.orifice_area": (2e-5, 3e-4), "valve.area_ratio": (1.0, 3.5)},
    p,
    roll_limit=0.05,
    road=("C", 25.0, 1.0, 1),
    valve="damping",
    limits={"working_space": 1.0},
)
print(valved.status, valved.variables)
print({k: (round(c["before"], 4), round(c["after"], 4), c["met"]) for k, c in valved.constraints.items()})
print(
    f"Wk RMS {valved.weighted_rms_before:.3f} -> {valved.weighted_rms_after:.3f} m/s^2, re-simulated "
    f"{valved.resimulated['weighted_rms_vertical_m_per_s2']:.3f}"
)

# %% [markdown]
# ## The thesis' designs on the ride-roll plane, and one front
#
# Every configuration's own design, without and with the damping valve (`design.fronts` without factors;
# `hpmodel optimise --fronts` and `hpmodel reproduce --full` add every front, the optimum under 1, 1.1 and
# 1.25 times each design's peak roll, about 6 minutes: docs/ride-roll.md), with the valved optimum above.

# %%
rows = design.fronts(factors=(), road=("C", 25.0, 1.0, 1), params=p)
rows.append(
    {
        "config": "IC-I",
        "valve": "damping",
        "kind": "optimum",
        "peak_roll_rad": valved.peak_roll_after_rad,
        "weighted_rms_vertical_m_per_s2": valved.weighted_rms_after,
        "success": valved.success,
    }
)
for r in rows:
    print(
        r["config"], r["valve"], r["kind"], round(r["peak_roll_rad"], 4), round(r["weighted_rms_vertical_m_per_s2"], 3)
    )
design.front_figure(rows, "Thesis designs and IC-I's valved optimum under 0.05 rad (class C, 25 m/s, 1 s)")
plt.show()

# %% [markdown]
# ## Design by the spectral metrics (issue 24): exact Hessian, seconds, the time domain as the judge
#
# `method="spectral"` replaces the road run by the spectral ride metrics of the statistically linearised vehicle
# on the road's class and speed (`hpmodel.spectral`): explicit functions of the design, so Ipopt can run with the
# exact Hessian (the fixed point's root an unknown of the NLP, its residual a constraint; with one variable, as
# here, limited-memory updates, which capture its scalar reduced Hessian at a quarter of the cost). The same IC-I
# question as above, spectral and then `spectral+time` (the spectral optimum as the time domain's start), on a 6 s
# road; each optimum re-simulated on it, its difference from the optimiser's number reported (for the spectral
# method the run after its 1 s fade-in: the stationary response the spectral answer is of).

# %%
import time  # noqa: E402

for method in ("spectral", "spectral+time"):
    began = time.perf_counter()
    r = design.optimise(
        "IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, p, roll_limit=0.05, road=("C", 25.0, 6.0, 1), method=method
    )
    print(
        f"{method}: {r.status} in {r.iterations} iterations, {time.perf_counter() - began:.1f} s; area "
        f"{r.variables['strut.orifice_area'] * 1e6:.1f} mm^2, Wk RMS {r.weighted_rms_after:.3f} m/s^2, re-simulated "
        f"{r.resimulated['weighted_rms_vertical_m_per_s2']:.3f} "
        f"({r.resimulated['weighted_rms_vertical_difference']:+.1%})"
    )
    if r.spectral_start:
        print("  spectral stage:", r.spectral_start["status"], r.spectral_start["iterations"], "iterations")

# %% [markdown]
# ## A faster front: IC-I's orifice area under two roll limits by the spectral method
#
# The spectral front's optima re-simulated on the road (crosses) beside the time method's front of the same
# limits (a 1 s road, as above). Each front is one NLP for all its limits, each limit from the previous optimum
# (warm-started with its multipliers where its roll limit was inactive); the benchmark's 10-point front takes
# 12.5 s by the spectral method against 147 s by the time method (`python -m benchmarks.run --only spectral-front`).

# %%
began = time.perf_counter()
spectral_rows = design.fronts(("IC-I",), ("none",), (1.1, 1.25), ("C", 25.0, 1.0, 1), p, method="spectral")
spectral_seconds = time.perf_counter() - began
began = time.perf_counter()
time_rows = design.fronts(("IC-I",), ("none",), (1.1, 1.25), ("C", 25.0, 1.0, 1), p)
print(f"spectral front {spectral_seconds:.0f} s, time front {time.perf_counter() - began:.0f} s")
for r in spectral_rows + time_rows:
    if r["kind"] == "optimum":
        judged = r.get("judged_weighted_rms_vertical_m_per_s2")
        print(r["method"], round(r["roll_limit_rad"], 4), round(r["weighted_rms_vertical_m_per_s2"], 3), judged)
design.front_figure(time_rows + spectral_rows, "IC-I's front by the time method and by the spectral method")
plt.show()
