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
# # The full vehicle: four-wheel circuits compared
#
# The thesis models one axle in the roll plane. Interconnected suspensions are designed for whole vehicles: one
# circuit sets bounce, pitch, roll and warp at once. `hpmodel` derives the 7-DOF two-axle vehicle by Lagrange
# (`derive/full_vehicle.py`: bounce, roll and pitch of the body, bounce and roll of each beam axle) and its pitch
# plane (the rolls locked); the four-wheel circuits are files like the roll plane's (`plane = "full"`). The default
# coach puts the thesis' axle under both ends: Table 3.1's whole-vehicle masses and counts split over two axles,
# with a 6 m wheelbase and the cg mid-wheelbase (`axles.*`, documented estimates).

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import analysis, configs, excitation, metrics, modes, simulation, vehicle
from hpmodel import circuit as hc
from hpmodel.cli.output import table
from hpmodel.params import Parameters

p = Parameters()
FOUR_WHEEL = [n for n in hc.presets() if hc.preset(n).plane == "full"]
for name in FOUR_WHEEL:
    print(f"{name:16s} {hc.preset(name).description}")

# %% [markdown]
# ## The check: two equal axles roll as the roll plane
#
# With the cg mid-wheelbase a lateral step does not pitch the body, and each axle carries half of the roll plane's
# vehicle: `full-UC` (the thesis' UC-RB axle front and rear) rolls as UC-RB's roll plane.

# %%
roll_plane = simulation.simulate(vehicle.VehicleSystem(configs.get("UC-RB"), p), excitation.LateralStep(), 4.0)
full = simulation.simulate(vehicle.VehicleSystem(configs.get("full-UC"), p), excitation.LateralStep(), 4.0)
print(
    f"largest roll difference: {np.max(np.abs(full['theta_s'] - roll_plane['theta_s'])):.2e} rad "
    f"of a {np.max(np.abs(roll_plane['theta_s'])):.4f} rad peak"
)

# %% [markdown]
# ## Modal stiffness of the four-wheel circuits
#
# Each circuit's quasi-static corner stiffness projected on the patterns of bounce (all corners alike), pitch (front
# against rear), roll (left against right) and warp (one diagonal against the other); with the tyres: the body's
# stiffness on struts and tyres in series, and warp as the load change per unit twist of the road under the tyres.
# The damping ratio is the orifices' equivalent one at a strut velocity amplitude of 0.1 m/s.

# %%
rows = modes.compare(params=p)
print(table(rows))
modes.figure(rows)
plt.show()

# %% [markdown]
# IC-I front and rear raise roll stiffness 20 % over UC-RB with no bar; the X coupling (IC-I's pipes across the
# diagonals) raises roll as much and doubles pitch, and is as soft in warp as UC without its bars; the
# anti-pitch circuit doubles pitch and leaves roll at UC's without bars. The warp-free circuit has no warp
# stiffness at all, and pays for roll stiffness from its side lines with bounce: each side line sees bounce and
# roll in the same proportion as UC's springs.

# %% [markdown]
# ## Natural modes of full-UC at rest
#
# At rest the turbulent orifices have no slope (eq 2.8): the body modes are nearly undamped in the linearisation;
# the table's damping ratios are the tyres'. The equivalent damping at a stated velocity amplitude is what damps
# them in motion.

# %%
uc = vehicle.VehicleSystem(configs.get("full-UC"), p)
print(table([{k: v for k, v in r.items() if k != "participation"} for r in modes.natural_modes(uc)]))
print(table(modes.equivalent_damping(uc, 0.1)))

# %% [markdown]
# ## Roll, pitch and warp: a lateral step, a braking step and a twist ditch
#
# The lateral step of section 4.2 (3 m/s^2), a braking step of 3 m/s^2 and a twist ditch raising the front-left and
# rear-right tyres by 5 cm and lowering the others as much.

# %%
inputs = {
    "lateral step": excitation.LateralStep(),
    "braking step": excitation.BrakingStep(),
    "twist ditch": excitation.TwistDitch(),
}
summary = []
fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
for name in FOUR_WHEEL:
    system = vehicle.VehicleSystem(configs.get(name), p)
    row = {"circuit": name}
    for (label, source), ax in zip(inputs.items(), axes):
        run = simulation.simulate(system, source, 5.0, output_step=0.01)
        m = metrics.of_run(run.dense_time, run.dense_series, p)
        if label == "lateral step":
            ax.plot(run.time, run["theta_s"], label=name)
            row["peak_roll_rad"] = m["peak_roll_rad"]
        elif label == "braking step":
            ax.plot(run.time, run["phi_s"], label=name)
            row["pitch_gradient_rad_per_m_per_s2"] = analysis.pitch_gradient(system)
        else:
            ax.plot(run.time, run["tyre_load_fr"] / 1e3, label=name)
            row["wheel_load_spread_ratio"] = m["wheel_load_spread_ratio"]
        row.setdefault("warnings", 0)
        row["warnings"] += len(run.validity["warnings"])
    summary.append(row)
for ax, title in zip(
    axes, ("body roll [rad], lateral step", "body pitch [rad], braking", "front-right tyre load [kN], twist ditch")
):
    ax.set(title=title, xlabel="time [s]")
    ax.grid(True, alpha=0.3)
axes[-1].legend(fontsize=7)
fig.tight_layout()
plt.show()
print(table(summary))

# %% [markdown]
# In the twist ditch the warp-free circuit keeps the four wheel loads nearly equal; the others unload the raised
# diagonal's neighbours by a large part of their static load.

# %% [markdown]
# ## Ride on a class-C road at 25 m/s
#
# The ISO 8608 road under the front tyres, the rear ones on the same road 0.24 s later (wheelbase / speed), left and
# right with the class's coherence; the ISO 2631-1 weighted accelerations of bounce (Wk), roll and pitch (We).

# %%
road = excitation.random_road("C", 25.0, 12.0, 1, 2 * p.vehicle.tyre_half_track)
ride = []
for name in FOUR_WHEEL:
    system = vehicle.VehicleSystem(configs.get(name), p, ride_filters=True)
    run = simulation.simulate(system, road, 12.0, output_step=0.01)
    m = metrics.of_run(run.dense_time, run.dense_series, p)
    ride.append(
        {
            "circuit": name,
            **{
                k: m[k]
                for k in (
                    "weighted_rms_vertical_m_per_s2",
                    "weighted_rms_roll_rad_per_s2",
                    "weighted_rms_pitch_rad_per_s2",
                    "working_space_rms_m",
                    "dynamic_tyre_load_ratio",
                )
            },
            "warnings": len(run.validity["warnings"]),
        }
    )
print(table(ride))
