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
# # Displacement transmissibility (section 4.5, Figs 4.10 and 4.13, Tables 4.1-4.4)
#
# Harmonic road input of 0.01 m, in phase (vertical) and out of phase (roll); the magnitude is the
# amplitude of the steady state's fundamental. The steady state is the periodic orbit itself, solved
# by Fourier collocation (harmonic balance, `hpmodel.periodic`) with its Floquet stability checked;
# where no stable orbit is found the nonlinear model is integrated instead (the time march). Published
# model solid, derived dashed.

# %%
import matplotlib.pyplot as plt
import numpy as np

from hpmodel import analysis, configs, vehicle
from hpmodel import transmissibility as tr
from hpmodel.params import Parameters

p = Parameters()
MODELS = ("published", "derived")
curves = {}
for mode, names in (("vertical", ("UC", "IC-I", "IC-IIa")), ("roll", ("UC", "UC-RB", "IC-I", "IC-II"))):
    for name in names:
        for m in MODELS:
            rows = tr.transmissibility(vehicle.VehicleSystem(configs.get(name), p, m), tr.FREQUENCIES, mode)
            curves[(mode, name, m)] = rows
            for line in tr.validity(rows)["warnings"]:  # failed frequencies, physical limits
                print(mode, name, m, line)

# %%
for mode, number in (("vertical", "4.10"), ("roll", "4.13")):
    fig, axes = plt.subplots(1, 2, figsize=(13, 3.5))
    for ax, body in zip(axes, ("sprung", "unsprung")):
        for i, (key, rows) in enumerate((k, v) for k, v in curves.items() if k[0] == mode):
            ax.plot(
                [r["frequency_hz"] for r in rows],
                [np.nan if r[body] is None else r[body] for r in rows],
                "-" if key[2] == "published" else "--",
                color=f"C{i // 2}",
                label=f"{key[1]} {key[2]}",
            )
        ax.set(title=f"Fig {number}: {body} mass", xlabel="frequency [Hz]", ylabel=f"{mode} transmissibility")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    plt.show()

# %% [markdown]
# The periodic orbit against the time march (10 s integrated per frequency, the fundamental fitted over
# the last 4 s) for one curve with damping valves (a DAE: the valve drops are collocated too), with
# each orbit's harmonics, periodicity residual and largest Floquet exponent:

# %%
import time

from hpmodel.thesis import chapter4

system = vehicle.VehicleSystem(configs.get("UC"), p, "derived", chapter4.VALVES["damping"])
few = [0.7, 1.2, 4.0, 9.0, 13.0]
for method in tr.METHODS:
    start = time.perf_counter()
    rows = tr.transmissibility(system, few, "roll", method=method)
    print(
        f"{method:8s} {time.perf_counter() - start:5.2f} s",
        [
            (
                r["frequency_hz"],
                round(r["sprung"], 4),
                r["harmonics"],
                None if r["floquet_exponent_per_s"] is None else round(r["floquet_exponent_per_s"], 2),
            )
            for r in rows
        ],
    )

# %% [markdown]
# Frequencies of the peaks (Tables 4.1-4.4 give 1.2 / 1.0 Hz sprung and 4.5 / 4.2 Hz unsprung in
# the vertical mode, 0.63-0.92 Hz sprung and 3.1-5.6 Hz unsprung in roll). The unsprung value is the
# unsprung mass' own resonance as the tables read it: the largest local peak above 2 Hz
# (`tr.UNSPRUNG_RESONANCE_HZ`), above the body modes where the unsprung curve follows the body:

# %%
{
    key: tuple(
        None if f is None else round(f, 2)
        for f in (tr.peak_frequency(rows, "sprung"), tr.peak_frequency(rows, "unsprung"))
    )
    for key, rows in curves.items()
}

# %% [markdown]
# The linearised response (one eigendecomposition, 1000 frequencies) beside the nonlinear steady state
# at 0.01 m: the quadratic orifices damp the nonlinear body mode more than the linearisation's laminar parts.

# %%
dense = np.linspace(0.5, 15, 1000)
fig, ax = plt.subplots(figsize=(7, 3.5))
for name in ("UC", "IC-I"):
    system = vehicle.VehicleSystem(configs.get(name), p, "derived")
    ax.plot(
        dense, [r["sprung"] for r in tr.linear_transmissibility(system, dense, "vertical")], label=f"{name} linearised"
    )
    rows = curves[("vertical", name, "derived")]
    ax.plot(
        [r["frequency_hz"] for r in rows], [r["sprung"] for r in rows], "o", ms=3, label=f"{name} nonlinear, 0.01 m"
    )
ax.set(xlabel="frequency [Hz]", ylabel="vertical transmissibility X_s/X_e [-]", yscale="log")
ax.grid(alpha=0.3)
ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
plt.show()

# %% [markdown]
# ## Lumping: how many tyres stand under each side?
#
# Table 3.1's masses are the whole bus', its `N_u = 2` struts per side lumped; its `K_t` is one tyre's.
# With one tyre per side the unsprung resonances come out below the tables' (a locked suspension on
# the tyres: 3.0 Hz in bounce); with one tyre under each strut (`vehicle.tyres_per_side = 2`, the
# default) they meet Tables 4.2 and 4.4 (docs/findings.md). The locked-suspension closed form
# `sqrt(2 N_t K_t / (m_s + m_u)) / 2 pi` and the linearised modes for each lumping:

# %%
for tyres in (1, 2):
    q = p.replace({"vehicle.tyres_per_side": tyres})
    locked = np.sqrt(2 * tyres * q.vehicle.tyre_stiffness / (q.vehicle.sprung_mass + q.vehicle.unsprung_mass)) / (
        2 * np.pi
    )
    modes = analysis.linearise(vehicle.VehicleSystem(configs.get("IC-I"), q, "derived")).modes
    print(
        f"{tyres} tyre(s) per side: locked bounce {locked:.2f} Hz; IC-I modes",
        [(m.coordinate, round(m.frequency_hz, 2)) for m in modes],
    )
