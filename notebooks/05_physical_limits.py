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
# # Physical limits: cavitation, aerated oil, end stops, tyre lift-off
#
# The thesis' oil has no pressure floor, its struts no stops and its tyres never leave the road.
# This notebook shows where that assumption set stops being physical and what the physical model
# (the derived model's default) gives instead: chambers held at the vapour pressure in the
# force-velocity characteristics, aerated oil in the compressible struts, progressive end stops and
# tyres that cannot pull in the time domain.

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import configs, damping, excitation, simulation, valves, vehicle
from hpmodel import model as hm
from hpmodel.params import Parameters

p = Parameters()

# %% [markdown]
# ## Aerated oil: the effective bulk modulus against pressure (`derive/fluid.py`)

# %%
props = hm.function("common", "fluid_properties")
pressures = np.geomspace(2.5e3, 2e7, 200)
fig, ax = plt.subplots(figsize=(6, 4))
for alpha in (0.0, 0.001, 0.005, 0.02):
    values = [
        p.fluid.density,
        p.fluid.air_density,
        p.fluid.bulk_modulus,
        alpha,
        p.fluid.air_polytropic_index,
        p.fluid.vapour_pressure,
        p.fluid.atmospheric_pressure,
    ]
    beta = [float(props(P=x, p=values)["bulk_modulus"]) for x in pressures]
    ax.loglog(pressures / 1e6, np.array(beta) / 1e6, label=f"alpha_0 = {alpha:g}")
ax.set(
    xlabel="absolute pressure [MPa]",
    ylabel="effective bulk modulus [MPa]",
    title="Aerated oil (E = 700 MPa, vapour pressure 2 kPa)",
)
ax.grid(True, which="both", alpha=0.3)
ax.legend()
plt.show()

# %% [markdown]
# ## Where each configuration starts to cavitate (`hpmodel limits`)
#
# The strut velocity at which the thesis' pair first brings a chamber to the vapour pressure.
# Below it the physical model is the thesis' exactly.

# %%
rows = []
for name in configs.PRESETS:
    c = configs.get(name)
    for label, valve in valves.variants(c):
        vertical = damping.cavitation_onset(c, p, "vertical", valve)
        roll = damping.cavitation_onset(c, p, "roll", valve)
        rows.append((name, label, vertical["compression"], vertical["extension"], roll["compression"]))
print(f"{'config':8} {'valve':16} {'compression':>12} {'extension':>10} {'roll':>8}  [m/s]")
for name, label, comp, ext, roll in rows:
    fmt = lambda v: "-" if v is None else f"{v:.3f}"  # noqa: E731
    print(f"{name:8} {label:16} {fmt(comp):>12} {fmt(ext):>10} {fmt(roll):>8}")

# %% [markdown]
# ## Force-velocity characteristics with and without the pressure floor (Fig 3.9 extended to rebound)

# %%
v = np.linspace(-1.0, 1.0, 41)
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for name in ("IC-I", "IC-IIa"):
    for cav, style in ((False, "--"), (True, "-")):
        rows = damping.characteristics(configs.get(name), p, "derived", v, cavitation=cav)
        label = f"{name}, {'vapour-pressure floor' if cav else 'thesis oil'}"
        axes[0].plot(v, [r["fdt_n"] / 1e3 for r in rows], style, label=label)
        axes[1].plot(v, [r["min_pressure_pa"] / 1e6 for r in rows], style, label=label)
axes[0].set(xlabel="strut velocity [m/s]", ylabel="FDT [kN]", title="Damping force, derived model, no valves")
axes[1].axhline(p.fluid.vapour_pressure / 1e6, color="k", lw=0.8)
axes[1].set(
    xlabel="strut velocity [m/s]",
    ylabel="lowest absolute chamber pressure [MPa]",
    title="The thesis' oil goes below zero",
)
for ax in axes:
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Roll damping moment (Fig 3.14) with the floor

# %%
w = np.linspace(0, 0.8, 17)
fig, ax = plt.subplots(figsize=(6, 4))
for name in ("UC", "IC-I", "IC-IIa"):
    for cav, style in ((False, "--"), (True, "-")):
        m = [r["moment_nm"] / 1e3 for r in damping.roll_moment(configs.get(name), p, "derived", w, cavitation=cav)]
        ax.plot(w, m, style, label=f"{name}{'' if cav else ' (thesis oil)'}")
ax.set(xlabel="roll velocity [rad/s]", ylabel="roll damping moment [kN m]", title="Derived model, no valves")
ax.grid(True, alpha=0.3)
ax.legend(fontsize=7)
plt.show()

# %% [markdown]
# ## Time domain: a 0.25 m out-of-phase bump, thesis set against the physical model
#
# The incompressible run reports its chamber pressures (the derived model's at the same motion) and
# says where they fall below the vapour pressure; the compressible struts with aerated oil keep
# every chamber above it by themselves.

# %%
bump = excitation.RoadPulse("out", height=0.25)
thesis = vehicle.Assumptions(end_stops=False, tyre_lift_off=False)
runs = {
    "incompressible, thesis set": vehicle.VehicleSystem(configs.get("IC-I"), p, "derived", assumptions=thesis),
    "incompressible, stops and lift-off": vehicle.VehicleSystem(configs.get("IC-I"), p, "derived"),
    "compressible, aerated oil": vehicle.VehicleSystem(configs.get("IC-I"), p, "derived", compressible=True),
}
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for label, system in runs.items():
    r = simulation.simulate(system, bump, 1.5)
    print(f"{label}: {r.message}")
    for line in r.validity["warnings"]:
        print("   ", line)
    axes[0].plot(r.time, r["theta_s"], label=label)
    axes[1].plot(r.time, np.minimum(r["P_1l"], r["P_3r"]) / 1e6, label=label)
axes[1].axhline(p.fluid.vapour_pressure / 1e6, color="k", lw=0.8)
axes[0].set(xlabel="time [s]", ylabel="sprung roll [rad]", title="IC-I, 0.25 m out-of-phase bump")
axes[1].set(xlabel="time [s]", ylabel="min(P_1l, P_3r) [MPa]", title="Chamber pressure (absolute)")
for ax in axes:
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## A lateral step of 9 m/s^2: the right tyres leave the road and the bus rolls over

# %%
r = simulation.simulate(
    vehicle.VehicleSystem(configs.get("UC"), p, "derived"), excitation.LateralStep(magnitude=9.0), 3.0
)
print(r.message)
print(r.validity["warnings"])
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(r.time, r["tyre_load_l"] / 1e3, label="left tyre")
ax.plot(r.time, r["tyre_load_r"] / 1e3, label="right tyre")
ax.plot(r.time, r["tyre_load_linear_r"] / 1e3, ":", label="right tyre, if it could pull")
ax.set(xlabel="time [s]", ylabel="tyre load [kN]", title="UC, 9 m/s^2 lateral step (derived)")
ax.grid(True, alpha=0.3)
ax.legend(fontsize=7)
plt.show()
