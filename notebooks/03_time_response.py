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
# integrated: the run stops and says where and why (README, findings).

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import configs, excitation, simulation, valves, vehicle
from hpmodel.params import Parameters

p = Parameters()
MODELS = ("published", "derived")
EXCITATIONS = {"lateral": excitation.LateralStep(), "in": excitation.RoadPulse("in"),
               "out": excitation.RoadPulse("out")}


def run(name, model, kind, valve=None, assumptions=vehicle.Assumptions()):
    system = vehicle.VehicleSystem(configs.get(name), p, model, valve, assumptions)
    return simulation.simulate(system, EXCITATIONS[kind], 5.0, output_step=0.005)


VALVES = {"no": None, "damping": valves.DampingValve(), "interconnection": valves.InterconnectionValve()}
runs = {(n, m, v, k): run(n, m, k, VALVES[v]) for n in configs.PRESETS for m in MODELS for v in VALVES
        for k in EXCITATIONS if v != "interconnection" or configs.get(n).interconnected}
failed = {key: r.message for key, r in runs.items() if not r.success}
failed

# %% [markdown]
# ## Figs 4.3-4.9: (a) without valves, (b) with damping valves, (c) IC with interconnection valves

# %%
FIGURES = {"4.3": ("lateral", "theta_s", "sprung roll [rad]"), "4.4": ("lateral", "thetad_s", "sprung roll rate [rad/s]"),
           "4.5": ("lateral", "theta_u", "unsprung roll [rad]"), "4.6": ("in", "x_s", "sprung bounce [m]"),
           "4.7": ("in", "xdd_s", "sprung acceleration [m/s^2]"), "4.8": ("out", "theta_s", "sprung roll [rad]"),
           "4.9": ("out", "thetadd_s", "sprung roll acceleration [rad/s^2]")}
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
# ## Section 4.3.1: which reading of chapter 4 reproduces the stated roll peaks and frequencies?
#
# The thesis does not say whether its vehicle applies the force of one strut or of the
# `N_u = 2` struts of each side, nor whether it kept eq 2.5's gravity term. The linearised roll
# frequency and the peak roll under the 3 m/s^2 step, for each reading (derived model):

# %%
rows = []
for count in (True, False):
    for gravity in (True, False):
        a = vehicle.Assumptions(count, gravity)
        for name, (peak, freq) in {"UC": (0.06, 0.63), "UC-RB": (0.05, 0.68)}.items():
            r = run(name, "derived", "lateral", assumptions=a)
            f = vehicle.VehicleSystem(configs.get(name), p, "derived", assumptions=a).roll_frequency()
            rows.append((name, count, gravity, peak, np.max(np.abs(r["theta_s"])) if r.success else None, freq, f))
print("config  N_u?  gravity  thesis peak  ours   thesis Hz  ours")
for row in rows:
    print(f"{row[0]:6s}  {row[1]!s:5s} {row[2]!s:7s}  {row[3]:.3f}        {row[4] if row[4] is None else round(row[4], 3)}"
          f"   {row[5]:.2f}       {row[6]:.2f}")

# %% [markdown]
# ## Linearisation: modes of IC-I at static equilibrium (AD Jacobian)

# %%
lin = vehicle.VehicleSystem(configs.get("IC-I"), p, "derived").linearise()
[(m["coordinate"], round(m["frequency_hz"], 3), round(m["damping_ratio"], 4)) for m in lin["modes"]]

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
# ## A design sweep: peak roll against the orifice area (one CasADi `map` call, two threads)

# %%
areas = np.linspace(30e-6, 120e-6, 40)
swept = simulation.sweep(vehicle.VehicleSystem(configs.get("IC-I"), p), EXCITATIONS["out"], 5.0,
                         {"strut.orifice_area": areas})
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(areas * 1e6, swept.peak("theta_s"), "o-")
ax.set(xlabel="effective orifice area [mm^2]", ylabel="peak sprung roll [rad]", title="IC-I, out-of-phase bump")
plt.show()

# %% [markdown]
# ## Section 4.3.1's roll frequencies read as the thesis read them
#
# At rest (linearised), about the body rolled by the 3 m/s^2 step (`static_state`, `linearise(at=...)`)
# and from the step response's own zero crossings (`simulation.dominant_frequency`), for each reading
# of chapter 4. The thesis gives 0.63 Hz (UC) and 0.68 Hz (UC-RB).

# %%
step = EXCITATIONS["lateral"]
for name in ("UC", "UC-RB"):
    for count, gravity in ((True, True), (True, False), (False, True), (False, False)):
        a = vehicle.Assumptions(count, gravity, end_stops=False, tyre_lift_off=False)
        system = vehicle.VehicleSystem(configs.get(name), p, "derived", assumptions=a)
        try:        # with the gravity term a soft UC has no rolled equilibrium inside the gas range
            rolled = system.roll_frequency(tuple(system.static_state(lateral=step.magnitude)),
                                           (0, 0, 0, 0, step.magnitude))
        except (ValueError, RuntimeError):
            rolled = None
        r = simulation.simulate(system, step, 8.0)
        response = simulation.dominant_frequency(r.time, r["theta_s"]) if r.success else None
        text = lambda f: "-" if f is None else f"{f:.3f} Hz"  # noqa: E731
        print(f"{name:6} N_u {'2' if count else '1'} gravity {'on ' if gravity else 'off'}: rest "
              f"{text(system.roll_frequency())}, rolled body {text(rolled)}, response {text(response)}")
