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
# # Damping: force-velocity components, pipes, roll damping, identification (sections 2.5-2.6, 3.3-3.5)
#
# Both models side by side. The published FDL carries the printed sign (negative); the
# derived FDL is dissipative (positive): a laminar pipe can only take energy out
# (`docs/errata.md`, eqs 2.24, 2.32, 2.57).

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import configs, damping, fitting, valves
from hpmodel.params import Parameters
from hpmodel.thesis import identification

p = Parameters()
MODELS = ("published", "derived")
v = np.linspace(0.0, 0.6, 31)

# %% [markdown]
# ## Figs 3.9, 3.12(a), 3.13(a): vertical force-velocity characteristics without valves

# %%
fig, axes = plt.subplots(1, 3, figsize=(15, 4))
for name in ("IC-I", "IC-II", "IC-IIa"):
    for m, style in zip(MODELS, ("-", "--")):
        axes[0].plot(
            v,
            [r["fdt_n"] / 1e3 for r in damping.characteristics(configs.get(name), p, m, v)],
            style,
            label=f"{name} {m}",
        )
axes[0].set_title("Fig 3.9: FDT")
for ax, name in zip(axes[1:], ("IC-I", "IC-IIa")):
    for m, style in zip(MODELS, ("-", "--")):
        rows = damping.characteristics(configs.get(name), p.replace({"pipe.diameter": 0.012}), m, v)
        for c in ("fds", "fdc", "fdl", "fdt"):
            ax.plot(v, [r[f"{c}_n"] / 1e3 for r in rows], style, label=f"{c.upper()} {m}")
    ax.set_title(f"{name} components, D = 12 mm")
for ax in axes:
    ax.set(xlabel="strut velocity [m/s]", ylabel="force [kN]")
    ax.legend(fontsize=6)

# %% [markdown]
# ## Fig 3.8: shim-stack damping valve in the UC strut (eq 3.6)
#
# The opening depends on the pressure drop, which depends on the opening; each point is
# the root of that implicit relation (CasADi rootfinder), for the exact law and its smooth form.

# %%
uc = configs.get("UC")
fig, axes = plt.subplots(1, 2, figsize=(12, 4))
for g in (2.0, 2.5, 3.0):
    exact, smooth = valves.DampingValve(area_ratio=g), valves.DampingValve(area_ratio=g, law="smooth")
    drops = np.linspace(0, 3e6, 61)
    axes[0].plot(drops / 1e6, valves.area(exact, uc, p, drops) * 1e4, label=f"G = {g}")
    axes[0].plot(drops / 1e6, valves.area(smooth, uc, p, drops) * 1e4, ":", label=f"G = {g} smooth")
    axes[1].plot(
        v, [r["fdt_n"] / 1e3 for r in damping.characteristics(uc, p, "derived", v, valve=exact)], label=f"G = {g}"
    )
axes[1].plot(v, [r["fdt_n"] / 1e3 for r in damping.characteristics(uc, p, "derived", v)], "k--", label="no valve")
axes[0].set(xlabel="pressure drop [MPa]", ylabel="total flow area [cm^2]", title="Fig 3.8(a)")
axes[1].set(xlabel="strut velocity [m/s]", ylabel="FDT [kN]", title="Fig 3.8(b)")
for ax in axes:
    ax.legend(fontsize=7)

# %% [markdown]
# ## Table 3.5 and the pipe length the thesis does not state
#
# Ipopt fits `L` to every cell of Table 3.5 in the published model.

# %%
result = identification.identify_pipe_length(p)
print(
    f"L = {result.estimates['pipe.length']:.4f} m, standard error {result.standard_errors['pipe.length']:.2g} m, "
    f"residual norm {result.residual_norm:.3g}, {result.message}"
)
for cell in result.extra["cells"]:
    derived = [
        float(x)
        for x in identification.component_ratios(
            cell["config"], p, "derived", cell["velocity_m_per_s"], {"D": cell["diameter_m"]}
        )
    ]
    print(
        f"{cell['config']:7s} D={cell['diameter_m']:5.3f} v={cell['velocity_m_per_s']:4.2f}  thesis "
        + " ".join(f"{x:+.2f}" for x in cell["thesis"])
        + "  published "
        + " ".join(f"{x:+.3f}" for x in cell["published"])
        + "  derived "
        + " ".join(f"{x:+.3f}" for x in derived)
    )

# %% [markdown]
# ## Fig 3.14: roll damping moment against roll velocity

# %%
w = np.linspace(0.0, 0.6, 31)
fig, ax = plt.subplots(figsize=(6, 4))
for name in ("UC", "IC-I", "IC-II", "IC-IIa"):
    for m, style in zip(MODELS, ("-", "--")):
        ax.plot(
            w,
            [r["moment_nm"] / 1e3 for r in damping.roll_moment(configs.get(name), p, m, w)],
            style,
            label=f"{name} {m}",
        )
ax.set(xlabel="roll velocity [rad/s]", ylabel="roll damping moment [kN m]")
ax.legend(fontsize=7)
ratio = (
    damping.roll_moment(configs.get("IC-IIa"), p, "derived", [0.6])[0]["moment_nm"]
    / damping.roll_moment(configs.get("IC-I"), p, "derived", [0.6])[0]["moment_nm"]
)
print(f"IC-IIa / IC-I at 0.6 rad/s: {ratio:.3f} (section 3.5: nearly 43 %)")

# %% [markdown]
# The printed moments (eqs 2.107, 2.109, 2.111) have the dimension of a force: the
# derived moment `L_s (F_r - F_l)` is `2 L_s = 1.6 m` times larger.
#
# ## Fitting parameters to force-velocity data
#
# Synthetic data from the derived model (true `L = 3 m`, orifice area `5e-5 m^2`, 0.5 % noise),
# then the fit by Ipopt with the identifiability report.

# %%
rng = np.random.default_rng(1)
narrow = p.replace({"pipe.diameter": 0.009})
vel = np.linspace(0.005, 0.3, 25)
truth = narrow.replace({"pipe.length": 3.0, "strut.orifice_area": 5e-5})
force = np.array([r["fdt_n"] for r in damping.characteristics(configs.get("IC-I"), truth, "derived", vel)])
force *= 1 + 0.005 * rng.standard_normal(len(vel))
data = fitting.ForceData(vel, force, ["vertical"] * len(vel), 1 / force**2)
fit = fitting.fit(configs.get("IC-I"), narrow, "derived", data, ["pipe.length", "strut.orifice_area"])
print(fit.estimates, fit.standard_errors, f"rank {fit.rank}, condition {fit.condition_number:.3g}")

# %% [markdown]
# ## Normally-open valve in the interconnecting pipes (Figs 3.10(b), 3.11, 3.12(b), 3.13(b), 3.15; Table 3.6)
#
# The valve closes from the bore `D` onto `d` as the flow-sensed drop rises (eq 2.114, cosine);
# its drop is an orifice meter with the Stolz coefficient (eqs 3.8-3.10) in series with the
# pipe (eq 3.11). Defaults: starts to close at 0.08 m/s (section 3.4.2), `d` and the closed
# velocity identified from Table 3.6 (IC-IIa `d` = 3 mm as stated).

# %%
valve = valves.InterconnectionValve()
vel = np.linspace(0.0, 0.6, 31)
fig, axes = plt.subplots(1, 3, figsize=(15, 4))
for name in ("IC-I", "IC-IIa"):
    c = configs.get(name)
    states = [valve.state(c, p, "published", valves.pipe_flow(c, p, [v, v])) for v in vel]
    axes[0].plot(vel, [s["total_drop_pa"] / 1e6 for s in states], label=name)
    axes[1].plot(vel, [s["opening_m"] * 1e3 for s in states], label=name)
    for m, style in zip(MODELS, ("-", "--")):
        rows = damping.characteristics(c, p, m, vel, valve=valve)
        axes[2].plot(vel, [r["fdt_n"] / 1e3 for r in rows], style, label=f"{name} FDT {m}")
axes[0].set(xlabel="strut velocity [m/s]", ylabel="total pipe drop [MPa]", title="Fig 3.10(b), published")
axes[1].set(xlabel="strut velocity [m/s]", ylabel="opening [mm]", title="Fig 3.11")
axes[2].set(xlabel="strut velocity [m/s]", ylabel="FDT [kN]", title="Figs 3.12(b), 3.13(b)")
for ax in axes:
    ax.legend(fontsize=7)

# %% [markdown]
# With the valve the derived model's FDL is positive (dissipative): the closing valve raises
# the vertical damping, where the published model (FDL sign of eq 2.24) lowers it.
#
# Table 3.6, identified: the cosine law cannot close fast enough for the 0.1-0.3 m/s rows while
# still closing up to 0.6 m/s; the fit lands on one side. (`scheduler="local:2"` would run each
# configuration's fit on a Dask worker, as `hpmodel identify --table 3.6 --scheduler local:2` does.)

# %%
for name, fit in identification.identify_interconnection_valves(p).items():
    print(
        name,
        {k: f"{x:.4g} +- {fit.standard_errors[k]:.2g}" for k, x in fit.estimates.items()},
        f"residual norm {fit.residual_norm:.3f}",
    )
    for cell in fit.extra["cells"]:
        print(
            f"  v={cell['velocity_m_per_s']:.1f} thesis "
            + " ".join(f"{x:+.2f}" for x in cell["thesis"])
            + "  published "
            + " ".join(f"{x:+.3f}" for x in cell["published"])
        )

# %% [markdown]
# Fig 3.15: roll damping moment without and with valves.

# %%
w = np.linspace(0.0, 0.6, 31)
fig, ax = plt.subplots(figsize=(6, 4))
for name in ("IC-I", "IC-IIa"):
    for v, label in ((None, "no valve"), (valve, "valves")):
        for m, style in zip(MODELS, ("-", "--")):
            ax.plot(
                w,
                [r["moment_nm"] / 1e3 for r in damping.roll_moment(configs.get(name), p, m, w, v)],
                style,
                label=f"{name} {label} {m}",
            )
ax.set(xlabel="roll velocity [rad/s]", ylabel="roll damping moment [kN m]")
ax.legend(fontsize=7)
