"""Ride and handling metrics (beyond the thesis): ISO 2631-1 frequency weightings and what is measured with them.

Weightings (ISO 2631-1:1997, Annex A): ``W(p) = H_h H_l H_t H_s`` with ``p = j 2 pi f`` and ``w_i = 2 pi f_i``,

* band limiting, high pass ``H_h = p^2 / (p^2 + w_1 p / Q_1 + w_1^2)`` and low pass
  ``H_l = w_2^2 / (p^2 + w_2 p / Q_2 + w_2^2)``, ``Q_1 = Q_2 = 1 / sqrt(2)``;
* acceleration-velocity transition ``H_t = (1 + p / w_3) / (1 + p / (Q_4 w_4) + p^2 / w_4^2)``;
* upward step ``H_s = (p^2 + w_5 p / Q_5 + w_5^2) / (p^2 + w_6 p / Q_6 + w_6^2)`` (Wk only),

with the standard's constants (:data:`WEIGHTINGS`): Wk for vertical, Wd for horizontal and We for
rotational (roll) acceleration. Each section is realised as a second-order state-space filter whose
states are scaled to the magnitude of its input (:func:`state_space`), so that the cascade can be
appended to the vehicle's state equation (:class:`hpmodel.vehicle.VehicleSystem` with
``ride_filters=True``), integrates with CVODES and is differentiable like the rest.

Metrics of a weighted signal ``a_w(t)`` over a run: RMS ``(1/T int a_w^2 dt)^(1/2)``, vibration dose
value ``VDV = (int a_w^4 dt)^(1/4)`` [m s^-1.75] and crest factor ``max |a_w| / RMS`` (the RMS method
holds for crest factors up to 9, section 6.2.1 of the standard).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from hpmodel import inputs, validity
from hpmodel.params import Parameters

__all__ = [
    "BAND_Q",
    "crest_factor",
    "filter_expressions",
    "gain",
    "MetricsError",
    "of_run",
    "rms",
    "sections",
    "state_space",
    "StateSpace",
    "USES",
    "vdv",
    "WEIGHTINGS",
]

#: ISO 2631-1:1997 Table A.2: f1, f2, f3, f4 [Hz], Q4, f5 [Hz], Q5, f6 [Hz], Q6 (None: no upward step)
WEIGHTINGS = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None),
    "We": (0.4, 100.0, 1.0, 1.0, 0.63, None, None, None, None),
}
#: what each weighting is for
USES = {"Wk": "vertical acceleration", "Wd": "horizontal acceleration", "We": "rotational (roll) acceleration"}
BAND_Q = 1 / math.sqrt(2)


class MetricsError(ValueError):
    """An unknown weighting or a signal a metric cannot be taken of."""


def _check(name: str) -> tuple:
    return WEIGHTINGS[inputs.choice(name, "weighting", tuple(WEIGHTINGS), MetricsError)]


def sections(name: str) -> list[tuple[tuple[float, float, float], tuple[float, float]]]:
    """The cascade of weighting ``name`` as second-order sections ``((b2, b1, b0), (a1, a0))``:
    ``(b2 p^2 + b1 p + b0) / (p^2 + a1 p + a0)`` (module docstring)."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6 = _check(name)
    w1, w2, w3, w4 = (2 * math.pi * f for f in (f1, f2, f3, f4))
    out = [
        ((1.0, 0.0, 0.0), (w1 / BAND_Q, w1**2)),  # H_h
        ((0.0, 0.0, w2**2), (w2 / BAND_Q, w2**2)),  # H_l
        ((0.0, w4**2 / w3, w4**2), (w4 / q4, w4**2)),
    ]  # H_t = (w4^2 / w3) (p + w3) / (...)
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        out.append(((1.0, w5 / q5, w5**2), (w6 / q6, w6**2)))  # H_s
    return out


def gain(name: str, frequencies: ArrayLike) -> np.ndarray:
    """``|W(j 2 pi f)|`` of weighting ``name`` at each frequency [Hz] (the standard's tables list it as
    the weighting factor)."""
    f = inputs.numbers(frequencies, "frequencies", MetricsError, low=0.0, low_open=True, unit="Hz", scalar=True)
    p = 2j * math.pi * f
    total = np.ones_like(p)
    for (b2, b1, b0), (a1, a0) in sections(name):
        total = total * (b2 * p**2 + b1 * p + b0) / (p**2 + a1 * p + a0)
    return np.abs(total)


@dataclass(frozen=True)
class StateSpace:
    """``x' = A x + B u``, ``y = C x + D u`` of one weighting (single input, single output)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: float

    @property
    def order(self) -> int:
        """Number of states of the filter (the size of ``A``)."""
        return self.A.shape[0]


def _section(b, a) -> StateSpace:
    """One section ``(b2 p^2 + b1 p + b0) / (p^2 + a1 p + a0)`` with the scaled states ``s1 = a0 z``,
    ``s2 = sqrt(a0) z'`` of ``z'' + a1 z' + a0 z = u``: both of the order of ``u`` near the section's
    corner ``sqrt(a0)``, whatever its frequency."""
    (b2, b1, b0), (a1, a0) = b, a
    r = math.sqrt(a0)
    A = np.array([[0.0, r], [-r, -a1]])
    B = np.array([0.0, r])
    # y = b0 z + b1 z' + b2 z'' with z'' = u - a1 z' - a0 z
    C = np.array([b0 / a0 - b2, (b1 - b2 * a1) / r])
    return StateSpace(A, B, C, b2)


def state_space(name: str) -> StateSpace:
    """The cascade of :func:`sections` of weighting ``name`` as one state-space filter."""
    A, B, C, D = np.zeros((0, 0)), np.zeros(0), np.zeros(0), 1.0
    for b, a in sections(name):
        s = _section(b, a)
        n = A.shape[0]
        # input of the new section: the output so far, C x + D u
        A = np.block([[A, np.zeros((n, 2))], [np.outer(s.B, C), s.A]])
        B = np.concatenate([B, s.B * D])
        C = np.concatenate([s.D * C, s.C])
        D = s.D * D
    return StateSpace(A, B, C, D)


def filter_expressions(name: str, u: ca.SX, x: ca.SX) -> tuple[ca.SX, ca.SX]:
    """CasADi rate ``x'`` and output ``y`` of weighting ``name`` for input ``u`` and states ``x``."""
    s = state_space(name)
    return ca.mtimes(ca.DM(s.A), x) + ca.DM(s.B) * u, ca.dot(ca.DM(s.C), x) + s.D * u


def _signal(time, y) -> tuple[np.ndarray, np.ndarray]:
    t, y = np.asarray(time, dtype=float), np.asarray(y, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size < 2 or np.any(np.diff(t) <= 0):
        raise MetricsError("a metric needs a signal of at least two samples on strictly increasing times")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise MetricsError("a metric needs a finite signal")
    return t, y


def _integral(t: np.ndarray, y: np.ndarray) -> float:
    return float(np.sum((y[1:] + y[:-1]) * np.diff(t)) / 2)


def rms(time: ArrayLike, y: ArrayLike) -> float:
    """``(1/T int y^2 dt)^(1/2)`` (trapezoidal rule)."""
    t, y = _signal(time, y)
    return math.sqrt(_integral(t, y**2) / (t[-1] - t[0]))


def vdv(time: ArrayLike, y: ArrayLike) -> float:
    """Vibration dose value ``(int y^4 dt)^(1/4)``."""
    t, y = _signal(time, y)
    return _integral(t, y**4) ** 0.25


def crest_factor(time: ArrayLike, y: ArrayLike) -> float:
    """``max |y| / RMS`` (infinite for a zero signal with a nonzero peak cannot occur: 0 / 0 gives 0)."""
    value = rms(time, y)
    return float(np.max(np.abs(y)) / value) if value > 0 else 0.0


def of_run(time: ArrayLike, series: dict, params: Parameters, rest: dict | None = None) -> dict:
    """The metrics a run's dense ``series`` (:attr:`hpmodel.simulation.Result.dense_series`) allows.

    Each is named with its unit:

    * with the ride filters (``xdd_s_Wk``, ``thetadd_s_We``): weighted RMS, VDV and crest factor of the
      sprung vertical (Wk) and roll (We) acceleration;
    * suspension working space: the larger RMS and peak stroke of the two sides, and three RMS strokes
      over the smaller stop clearance (``strut.bump_clearance``, ``strut.rebound_clearance``: 1 or more
      means the struts reach their stops about 0.3 % of the time or more);
    * dynamic tyre load: the largest RMS of a side's (corner's) tyre force about its static load, over that load
      (1/3 or more: the tyres leave the road about 0.3 % of the time or more);
    * roll: peak sprung roll and peak lateral load transfer ratio ``(F_zr - F_zl) / (F_zr + F_zl)``
      (over the instants when the tyres carry at least 1 % of the static load: airborne, it is undefined);
    * two axles (``phi_s``): peak pitch, weighted pitch acceleration (``phidd_s_We``) and the wheel-load spread,
      the largest difference between the four tyre loads over their mean static load (a twist ditch's
      wheel-load equalisation: 0 for loads that stay equal, 1 for a corner that has lost a mean load against
      another), and under ``corners`` each corner's RMS stroke and dynamic tyre load ratio.

    The strokes are taken about ``rest`` (``{"x_l": ..., "x_r": ...}``: their static values), or about their first
    values (a run from the static state).
    """
    t = np.asarray(time, dtype=float)
    out = {}
    for key, word, unit in (
        ("xdd_s_Wk", "vertical", ("m_per_s2", "m_per_s1_75")),
        ("thetadd_s_We", "roll", ("rad_per_s2", "rad_per_s1_75")),
        ("phidd_s_We", "pitch", ("rad_per_s2", "rad_per_s1_75")),
    ):
        if key in series:
            y = series[key]
            out.update(
                {
                    f"weighted_rms_{word}_{unit[0]}": rms(t, y),
                    f"vdv_{word}_{unit[1]}": vdv(t, y),
                    f"crest_factor_{word}": crest_factor(t, y),
                }
            )
    sides = validity.corners(series)
    stroke = [series[f"x_{c}"] for c in sides]
    clearance = min(params.strut.bump_clearance, params.strut.rebound_clearance)
    start = [x[0] for x in stroke] if rest is None else [rest[f"x_{c}"] for c in sides]
    spread = max(rms(t, x - x0) for x, x0 in zip(stroke, start))
    static = {c: float(np.median(series[f"tyre_load_{c}"] - series[f"F_t{c}"])) for c in sides}  # constant: W_t
    loads = {c: np.asarray(series[f"tyre_load_{c}"]) for c in sides}
    right = sum(loads[c] for c in sides if c.endswith("r"))
    left = sum(loads[c] for c in sides if c.endswith("l"))
    total = right + left
    carried = total > 0.01 * sum(static.values())  # the ratio is undefined while every tyre is off the road
    transfer = (right - left)[carried] / total[carried]
    out.update(
        {
            "working_space_rms_m": spread,
            "working_space_peak_m": float(max(np.max(np.abs(x)) for x in stroke)),
            "working_space_3sigma_over_clearance": 3 * spread / clearance,
            "dynamic_tyre_load_ratio": max(rms(t, series[f"F_t{c}"]) / static[c] for c in sides),
            "peak_roll_rad": float(np.max(np.abs(series["theta_s"]))) if "theta_s" in series else 0.0,
            "peak_load_transfer_ratio": float(np.max(np.abs(transfer))) if transfer.size else None,
        }
    )
    if "phi_s" in series:  # two axles: pitch, the spread of the four wheel loads, each corner's stroke and tyre
        out["corners"] = {
            c: {
                "working_space_rms_m": rms(t, x - x0),
                "dynamic_tyre_load_ratio": rms(t, series[f"F_t{c}"]) / static[c],
            }
            for c, x, x0 in zip(sides, stroke, start)
        }
        mean = sum(static.values()) / len(static)
        corner_loads = np.array([loads[c] for c in sides])
        out["peak_pitch_rad"] = float(np.max(np.abs(series["phi_s"])))
        out["wheel_load_spread_ratio"] = float(np.max(corner_loads.max(axis=0) - corner_loads.min(axis=0)) / mean)
    return out
