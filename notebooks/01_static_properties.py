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
# # Static properties of the hydro-pneumatic struts (thesis section 3.2)
#
# Tables 3.3 and 3.4 and Figs 3.2-3.7 in both models: **published** (the printed
# equations, which reproduce the thesis) and **derived** (from the stated assumptions;
# `docs/errata.md` explains every difference). Everything below comes from the
# generated CasADi functions through the `hpmodel` API.

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import configs, statics
from hpmodel.params import Parameters
from hpmodel.thesis import errata
from hpmodel.thesis import values as thesis

p = Parameters()
MODELS = ("published", "derived")

# %% [markdown]
# ## Table 3.3: load capacity, vertical rate, static roll stiffness (per strut pair)

# %%
print(
    f"{'config':8s} {'model':10s} {'load kg':>9s} {'K_x kN/m':>9s} {'K_theta kNm/rad':>16s} "
    f"{'thesis':>8s} {'omega_n rad/s':>14s}"
)
for name, config in configs.PRESETS.items():
    for m in MODELS:
        r = statics.static_properties(config, p, m)
        print(
            f"{name:8s} {m:10s} {r['load_capacity_kg']:9.2f} {r['vertical_rate_n_per_m'] / 1e3:9.1f} "
            f"{r['roll_stiffness_nm_per_rad'] / 1e3:16.1f} "
            f"{thesis.TABLE_3_3['roll_stiffness_nm_per_rad'][name] / 1e3:8.1f} {r['natural_frequency_rad_s']:14.2f}"
        )

# %% [markdown]
# The derived type-II rate is lower: with incompressible oil the gas volume shrinks by
# the rod volume `A_e x` whatever the floating-piston area, so `K_x = n P_40 A_e^2 / V_40`
# (eq 2.80 and eq 3.3 use `A_FP A_e`). The derived natural frequency uses the gauge load
# `(P_40 - P_a) A_e`; eq 3.5 takes `P_40 A_e`.

# %% [markdown]
# ## Table 3.4: load range with and without the ride-height valve (type I)

# %%
nominal = statics.nominal_load(p)
loads = [f * nominal for f in thesis.LOAD_FACTORS]
for rhv in (True, False):
    print("with RHV" if rhv else "without RHV")
    for m in MODELS:
        for row, (kn, cells) in zip(
            statics.load_range(configs.get("IC-I"), p, m, loads, rhv), thesis.TABLE_3_4.items()
        ):
            ref = cells[0 if rhv else 1]
            print(
                f"  {m:9s} {kn:5.1f} kN  omega {row['natural_frequency_rad_s']:6.2f} ({ref[0]:5.2f})  "
                f"K {row['static_stiffness_n_per_m'] / 1e3:6.1f} ({ref[1]:6.1f})  "
                f"x {row['static_deflection_m']:6.3f} ({ref[2]:4.2f})"
            )

# %% [markdown]
# Without the valve the derived deflection (compression from the charge state) grows
# with the load; the table's deflection is the equivalent linear one, `V_40 / (n A_FP)`
# (eq 3.4), which shrinks as the spring hardens.

# %% [markdown]
# ## Figs 3.2, 3.3, 3.7: vertical rate against stroke

# %%
x = np.linspace(-0.1, 0.1, 41)
fig, axes = plt.subplots(1, 3, figsize=(15, 4))
for f in thesis.LOAD_FACTORS:
    for m, style in zip(MODELS, ("-", "--")):
        axes[0].plot(
            x, statics.vertical_rate(configs.get("IC-II"), p, m, x, f * nominal) / 1e3, style, label=f"{f} W {m}"
        )
axes[0].set_title("Fig 3.2: type II, ride-height valve")
soft = p.replace({"fluid.bulk_modulus": 7e7})
for m, style in zip(MODELS, ("-", "--")):
    axes[1].plot(x, statics.vertical_rate(configs.get("IC-I"), p, m, x) / 1e3, style, label=f"incompressible {m}")
    axes[1].plot(
        x, statics.compressible_vertical_rate(configs.get("IC-I"), soft, m, x) / 1e3, style, label=f"E = 7e7 Pa {m}"
    )
axes[1].set_title("Fig 3.3(a): type I, compressibility")
for factor in (0.95, 1.0, 1.05):
    a1 = p.strut.main_piston_area * factor
    variant = p.replace({"strut.main_piston_area": a1, "strut.annular_area": a1 - p.strut.effective_area})
    for m, style in zip(MODELS, ("-", "--")):
        axes[2].plot(
            x, statics.vertical_rate(configs.get("IC-II"), variant, m, x) / 1e3, style, label=f"A_1 x {factor} {m}"
        )
axes[2].set_title("Fig 3.7: type II, main piston area")
for ax in axes:
    ax.set(xlabel="stroke x [m]", ylabel="vertical rate [kN/m]")
    ax.legend(fontsize=6)

# %% [markdown]
# ## Figs 3.4-3.6: roll stiffness against roll angle (body free to heave)

# %%
theta = np.linspace(-0.1, 0.1, 41)
fig, ax = plt.subplots(figsize=(6, 4))
for name in configs.PRESETS:
    k = statics.roll_stiffness(configs.get(name), p, "derived", theta)
    ax.plot(theta, k / 1e3, label=name)
ax.set(
    xlabel="roll angle [rad]",
    ylabel="roll stiffness per strut pair [kN m/rad]",
    title="Figs 3.4, 3.5 (both models agree here)",
)
ax.legend()

# %% [markdown]
# ## Static equations in the errata report

# %%
for row in errata.rows():
    if row["equation"] in ("2.6", "2.65", "2.66", "2.74", "2.80", "2.97", "2.98", "3.1", "3.2", "3.3", "3.4", "3.5"):
        print(f"eq {row['equation']:5s} {row['configs']:16s} {row['verdict']:8s} {row['quantity']}")
