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
# # Design your own circuit: IC-I with an accumulator on each cross line
#
# A circuit is a TOML file (`docs/circuits.md`): struts at the corners, accumulators, junctions,
# branches between the chambers (orifices, check valves, pipes) and anti-roll bars. The thesis'
# configurations are presets in that format, and `IC-I-ACC` is a shipped example that is not a thesis
# layout: the IC-I cross lines (Fig 2.6) split at a T-piece, with a 1 L accumulator on each T-piece
# behind a damping orifice. This notebook reads it, checks and draws it, compares it with IC-I
# (statics, force-velocity, roll damping, a lateral step), checks its statics against the closed form,
# then edits the file and derives the edited circuit the way a user does (`hpmodel circuit derive`).

# %%
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hpmodel import circuit as hc
from hpmodel import configs, damping, excitation, schematic, simulation, statics, valves, vehicle
from hpmodel.params import Parameters

p = Parameters()
ic, acc = configs.get("IC-I"), configs.get("IC-I-ACC")
print(hc.PRESET_FOLDER.joinpath("IC-I-ACC.toml").read_text())

# %% [markdown]
# ## What the circuit holds: its regions (one pressure each at rest) and its schematic

# %%
for region in acc.describe()["regions"]:
    print(region)
schematic.figure(acc)

# %% [markdown]
# ## Statics: the accumulators soften roll and bounce
#
# At rest each region is one gas spring: the struts' gas and its accumulator in one region act as
# their summed volume. Roll moves oil from one region into the other, so the roll stiffness of an
# interconnected pair scales with the inverse of the region's gas volume (eq 2.10 linearised:
# `dP/dV = -n P / V`): `K_roll(IC-I-ACC) = K_roll(IC-I) V_40 / (V_40 + V_acc)`.

# %%
static = {c.name: statics.static_properties(c, p) for c in (ic, acc)}
for name, row in static.items():
    print(
        f"{name:9s} vertical rate {row['vertical_rate_n_per_m']:9.0f} N/m, "
        f"roll stiffness {row['roll_stiffness_nm_per_rad']:9.0f} N m/rad per pair"
    )
V40, Vacc = static["IC-I"]["gas_volume_m3"], 1e-3
closed = static["IC-I"]["roll_stiffness_nm_per_rad"] * V40 / (V40 + Vacc)
print(f"closed form {closed:.0f} N m/rad; derived {static['IC-I-ACC']['roll_stiffness_nm_per_rad']:.0f} N m/rad")
assert abs(static["IC-I-ACC"]["roll_stiffness_nm_per_rad"] / closed - 1) < 1e-9

# %% [markdown]
# ## Force-velocity characteristics and the roll damping moment
#
# FDS is the strut's own orifice, FDC the other strut's, FDL every other branch (the pipes, the
# accumulators' orifices). In roll, oil now also flows into and out of the accumulators.

# %%
v = np.linspace(0.0, 0.6, 25)
roll_rates = np.linspace(0.0, 0.6, 25)
fig, axes = plt.subplots(1, 2, figsize=(12, 4))
for c, style in ((ic, "-"), (acc, "--")):
    rows = damping.characteristics(c, p, "derived", v)
    for comp in ("fds", "fdl", "fdt"):
        axes[0].plot(v, [r[f"{comp}_n"] / 1e3 for r in rows], style, label=f"{comp.upper()} {c.name}")
    axes[1].plot(
        roll_rates,
        [r["moment_nm"] / 1e3 for r in damping.roll_moment(c, p, "derived", roll_rates)],
        style,
        label=c.name,
    )
axes[0].set(xlabel="strut velocity [m/s]", ylabel="force [kN]", title="vertical mode")
axes[1].set(xlabel="roll velocity [rad/s]", ylabel="roll damping moment [kN m]", title="roll mode, per strut pair")
for ax in axes:
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)

# %% [markdown]
# ## A lateral step of 0.3 g (chapter 4's manoeuvre)

# %%
step = excitation.LateralStep()
fig, ax = plt.subplots(figsize=(7, 4))
for c in (ic, acc):
    r = simulation.simulate(vehicle.VehicleSystem(c, p), step, 4.0, output_step=0.01)
    assert r.success, r.message
    ax.plot(r.time, r["theta_s"], label=f"{c.name}: peak {np.max(np.abs(r['theta_s'])):.4f} rad")
ax.set(xlabel="time [s]", ylabel="sprung roll [rad]", title="lateral step")
ax.legend()
ax.grid(alpha=0.3)

# %% [markdown]
# ## Your own variation: edit the file, derive it, use it
#
# Copy the example (`hpmodel circuit export IC-I-ACC --out mine.toml`), edit it, then
# `hpmodel circuit derive mine.toml` derives it in sympy into the user cache (`$HPMODEL_CACHE`, else
# `~/.cache/hpmodel`; here a temporary folder) and every command takes `--circuit mine.toml`. Here the
# accumulators are halved to 0.5 L.

# %%
folder = Path(tempfile.mkdtemp())
os.environ["HPMODEL_CACHE"] = str(folder / "cache")
mine = folder / "mine.toml"
mine.write_text(
    hc.PRESET_FOLDER.joinpath("IC-I-ACC.toml")
    .read_text()
    .replace('name = "IC-I-ACC"', 'name = "half accumulators"')
    .replace("gas_volume = 1e-3", "gas_volume = 0.5e-3")
)
for command in (["circuit", "derive", str(mine)], ["static", "--circuit", str(mine)]):
    done = subprocess.run([sys.executable, "-m", "hpmodel", *command], capture_output=True, text=True)
    print(f"$ hpmodel {' '.join(command)}\n{done.stdout}{done.stderr}")
    assert done.returncode == 0

# %%
half = configs.get(str(mine))
k = statics.static_properties(half, p)["roll_stiffness_nm_per_rad"]
expected = closed * (V40 + Vacc) / (V40 + 0.5e-3)  # the closed form above, V_acc = 0.5 L
print(f"0.5 L accumulators: {k:.0f} N m/rad per pair; closed form {expected:.0f} N m/rad")
assert abs(k / expected - 1) < 1e-9

# %% [markdown]
# ## The thesis' valves as branches of the file
#
# The thesis' damping valve (eq 3.6) and its normally-open valve in the pipes (eqs 2.113-2.114,
# 3.8-3.11) are branch kinds too, `damping_valve` and `normally_open_valve`.
# `hpmodel circuit export UC --valve damping --out uc-dv.toml` writes the thesis' UC with its valves as
# branches, at the thresholds the thesis' valve sets (section 3.3's transition and full-open velocities as
# pressures); the preset `UC-DV` is that file. Derived from the file, its forces are those of the thesis'
# valve path, which solves the valve's drop at run time.

# %%
uc_dv = configs.get("UC-DV")
print(next(b for b in uc_dv.describe()["branches"] if b["kind"] == "damping_valve"))
speeds = np.linspace(0.01, 0.6, 12)
from_file = [r["fdt_n"] for r in damping.characteristics(uc_dv, p, "derived", speeds)]
thesis_path = [
    r["fdt_n"] for r in damping.characteristics(configs.get("UC"), p, "derived", speeds, valve=valves.DampingValve())
]
plain = [r["fdt_n"] for r in damping.characteristics(configs.get("UC"), p, "derived", speeds)]
fig, ax = plt.subplots()
ax.plot(speeds, np.array(plain) / 1e3, label="UC, orifices alone")
ax.plot(speeds, np.array(thesis_path) / 1e3, "o", label="UC with the thesis' damping valve")
ax.plot(speeds, np.array(from_file) / 1e3, "-", label="UC-DV: the valves as branches")
ax.set(xlabel="strut velocity [m/s]", ylabel="damping force [kN]")
ax.legend()
print(f"largest relative difference: {max(abs(a / b - 1) for a, b in zip(from_file, thesis_path)):.1e}")
assert max(abs(a / b - 1) for a, b in zip(from_file, thesis_path)) < 1e-9

# %% [markdown]
# ## The oil's inertance in the pipes
#
# With `inertance = true` a pipe's drop adds `I dQ/dt`, `I = rho L / (pi D^2 / 4)`. In IC-I each pipe's
# flow is `A_3 v` of the strut it feeds, so the oil in it is an added mass of that strut,
# `rho L A_3^2 / (pi D^2 / 4)`: 11.4 kg for the thesis' 1.54 m of 30 mm pipe, and four times that with a
# 15 mm bore. Against the vehicle's masses that is little: in an out-of-phase bump with 15 mm pipes the wheels'
# peak roll moves by 0.04 % and the body's peak bounce acceleration by about 3 %.

# %%
inert = folder / "inert.toml"
inert.write_text(
    hc.PRESET_FOLDER.joinpath("IC-I.toml")
    .read_text()
    .replace('name = "IC-I"', 'name = "IC-I with inertance"')
    .replace('published = "cross_13"\n', "")
    .replace('kind = "pipe"', 'kind = "pipe"\ninertance = true')
)
done = subprocess.run(
    [sys.executable, "-m", "hpmodel", "circuit", "derive", str(inert)], capture_output=True, text=True
)
assert done.returncode == 0, done.stderr
bump = excitation.RoadPulse("out")
runs = {
    name: simulation.simulate(vehicle.VehicleSystem(configs.get(c), p.replace({"pipe.diameter": 0.015})), bump, 2.0)
    for name, c in (("IC-I", "IC-I"), ("with inertance", str(inert)))
}
fig, ax = plt.subplots()
for name, run in runs.items():
    ax.plot(run.time, run["theta_u"], label=name)
ax.set(xlabel="time [s]", ylabel="unsprung roll [rad]", title="0.05 m out-of-phase bump, 15 mm pipes")
ax.legend()
for name, run in runs.items():
    peaks = np.max(np.abs(run["theta_u"])), np.max(np.abs(run["xdd_s"]))
    print(f"{name}: peak unsprung roll {peaks[0]:.5f} rad, peak bounce acceleration {peaks[1]:.4f} m/s^2")
