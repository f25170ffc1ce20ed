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
# # Ride in seconds: the spectral answer against the time domain
#
# An ISO 8608 road is a spectrum: each track's displacement PSD `G_d(n) = G_d(n_0) (n / n_0)^-2`, the two
# tracks correlated by a coherence. `hpmodel.spectral` linearises the vehicle statistically (the
# expectation of its Jacobian over the Gaussian strut velocities of its own response, a fixed point),
# filters the road's spectrum through it and the ISO 2631-1 weightings, and integrates the response
# spectra: the ride metrics of a design in a few seconds, where the time domain averages several runs of
# 20 s. This notebook checks the pieces against closed forms, then the answer against the time domain.

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

from hpmodel import configs, spectral, valves, vehicle
from hpmodel.params import Parameters

p = Parameters()

# %% [markdown]
# ## The statistical linearisation of a turbulent orifice
#
# For `F = c v |v|` over a Gaussian velocity of RMS `sigma`, the equivalent damping is
# `c_eq = E[dF/dv] = 2 c sqrt(2 / pi) sigma`. Stein's lemma gives it from the force's values,
# `E[F v] / sigma^2`, which Gauss-Hermite quadrature integrates well despite the kink of `|v|`.

# %%
c = 1.7e5
for sigma in (0.05, 0.1, 0.3):
    xi, weights = spectral.hermite_grid(k=1)
    v = sigma * xi  # the nodes of the Gaussian of RMS sigma
    slope = spectral.stein_slope(c * v * np.abs(v), xi, weights, np.array([[sigma]]))[0, 0]
    closed = 2 * c * math.sqrt(2 / math.pi) * sigma
    print(f"sigma {sigma:.2f} m/s: c_eq {slope:.1f} N s/m, closed form {closed:.1f} ({slope / closed - 1:+.1e})")

# %% [markdown]
# ## One design: IC-I on a class-C road at 25 m/s

# %%
system = vehicle.VehicleSystem(configs.get("IC-I"), p, ride_filters=True)
answer = spectral.ride(system, "C", 25.0)
print(f"fixed point in {answer.iterations} Newton iterations")
print("RMS strut velocities [m/s]:", answer.strut_velocity_rms_m_per_s)
for k, v in answer.metrics.items():
    print(f"  {k}: {v:.4g}")
print("warnings:", answer.warnings)

# %% [markdown]
# ## Against the time domain: UC and IC-I, without and with damping valves
#
# The judge is the mean of time-domain runs with the physical limits on (two roads of 20 s each here;
# `hpmodel ride --seeds 4` by default). The difference is the statistical linearisation's error, plus
# what the linear answer leaves out: tyres that leave the road, stops, chambers at their vapour pressure.

# %%
rows = []
for name in ("UC", "IC-I"):
    for label, valve in (("none", None), ("damping", valves.DampingValve())):
        s = vehicle.VehicleSystem(configs.get(name), p, "derived", valve, ride_filters=True)
        spec = spectral.ride(s, "C", 25.0).metrics
        time = spectral.time_domain(s, "C", 25.0, seeds=2, duration=20.0)["metrics"]
        rows.append((f"{name}, {label}", spec, time))
keys = ("weighted_rms_vertical_m_per_s2", "working_space_rms_m", "dynamic_tyre_load_ratio")
for label, spec, time in rows:
    print(label, "  ".join(f"{k}: {spec[k]:.4g} vs {time[k]:.4g} ({spec[k] / time[k] - 1:+.1%})" for k in keys))

fig, ax = plt.subplots()
x = np.arange(len(rows))
ax.bar(x - 0.2, [r[2]["weighted_rms_vertical_m_per_s2"] for r in rows], 0.4, label="time domain (mean)")
ax.bar(x + 0.2, [r[1]["weighted_rms_vertical_m_per_s2"] for r in rows], 0.4, label="spectral")
ax.set_xticks(x, [r[0] for r in rows])
ax.set(ylabel="Wk-weighted RMS sprung acceleration [m/s^2]", title="ISO 8608 class C at 25 m/s")
ax.legend()

# %% [markdown]
# ## A screening of designs (`hpmodel ride --sweep`)
#
# The spectral metrics of a grid of IC-I's orifice areas and pipe diameters (their fixed points by Broyden's method
# over a continuation of the grid, the mapped screening function on 2 threads; `jit=True` compiles it to C first,
# about 1 s, each design then about 6 times as fast: 10^4 designs in 6-9 s), ranked by the weighted vertical RMS; the
# best one checked in the time domain (one road of 5 s here).

# %%
grid = {"strut.orifice_area": np.linspace(4e-5, 3e-4, 4), "pipe.diameter": np.array([0.015, 0.03])}
swept = spectral.sweep(
    vehicle.VehicleSystem(configs.get("IC-I"), p, free=tuple(grid)), grid, "C", 25.0, best=1, seeds=1, duration=5.0
)
print(f"{swept['designs']} designs in {swept['seconds']:.1f} s")
for r in swept["rows"]:
    print(r["strut.orifice_area"], r["pipe.diameter"], round(r["spectral.weighted_rms_vertical_m_per_s2"], 3))
best = swept["best"][0]
print("best, time domain:", round(best["time.weighted_rms_vertical_m_per_s2"], 3), best["limits"])

# %% [markdown]
# ## Two axles: the rear on the front's road a wheelbase later
#
# On a four-wheel circuit the rear tyres meet the front ones' road `axles.wheelbase / speed` later: their transfers
# enter multiplied by `e^(-j 2 pi f tau)`, and the body pitches. The statistical linearisation then runs over the
# four struts' velocities (5 Gauss-Hermite points each, 625 nodes). `full-UC` against the mean of two time-domain roads:

# %%
s = vehicle.VehicleSystem(configs.get("full-UC"), p, ride_filters=True)
spec = spectral.ride(s, "C", 25.0)
time = spectral.time_domain(s, "C", 25.0, seeds=2, duration=20.0)["metrics"]
print("RMS strut velocities fl, fr, rl, rr [m/s]:", [round(v, 4) for v in spec.strut_velocity_rms_m_per_s])
for k in ("weighted_rms_vertical_m_per_s2", "weighted_rms_pitch_rad_per_s2", *keys[1:]):
    print(f"  {k}: {spec.metrics[k]:.4g} vs {time[k]:.4g} ({spec.metrics[k] / time[k] - 1:+.1%})")
