"""Measures of a signal over time, as a person reads them off a response: peaks, RMS, frequency, settling."""

from __future__ import annotations

import numpy as np

__all__ = ["dominant_frequency", "peak", "settling_time", "trapezoid"]


def trapezoid(y: np.ndarray, t: np.ndarray) -> float:
    """Integral of ``y`` over the times ``t`` by the trapezoidal rule (in the units of ``y`` times [s])."""
    return float(np.sum((y[1:] + y[:-1]) * np.diff(t)) / 2)


def peak(t: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """The value of largest magnitude and its time, refined by a parabola through the largest sample
    and its neighbours (the solution is smooth between samples)."""
    i = int(np.argmax(np.abs(y)))
    if 0 < i < len(y) - 1:
        (t0, t1, t2), (y0, y1, y2) = t[i - 1 : i + 2], y[i - 1 : i + 2]
        a, b, c = np.polyfit([t0 - t1, 0.0, t2 - t1], [y0, y1, y2], 2)
        if a != 0 and (y1 - y0) * (y2 - y1) < 0:
            dt = -b / (2 * a)
            if t0 - t1 <= dt <= t2 - t1:
                return float(c - b * b / (4 * a)), float(t1 + dt)
    return float(y[i]), float(t[i])


def dominant_frequency(time: np.ndarray, y: np.ndarray, start: float | None = None) -> float | None:
    """Frequency [Hz] of the oscillation in ``y`` as a person reads it off a response: the mean spacing
    of its upward crossings of its own linear trend, from ``start`` (default: the time of its largest
    excursion, so that the free oscillation after an input is measured) until it has decayed below
    1e-3 of that excursion; crossings placed by linear interpolation. None with fewer than two
    crossings (less than one period)."""
    t, y = np.asarray(time, float), np.asarray(y, float)
    if len(t) < 4:
        return None
    begin = t[int(np.argmax(np.abs(y - y[0])))] if start is None else start
    keep = t >= begin
    t, y = t[keep], y[keep]
    if len(t) < 4:
        return None
    d = y - np.polyval(np.polyfit(t, y, 1), t)
    live = np.flatnonzero(np.abs(d) > 1e-3 * max(np.max(np.abs(d)), 1e-300))
    if not live.size:
        return None
    t, d = t[: live[-1] + 1], d[: live[-1] + 1]
    up = np.flatnonzero((d[:-1] < 0) & (d[1:] >= 0))
    if len(up) < 2:
        return None
    crossings = t[up] - d[up] * (t[up + 1] - t[up]) / (d[up + 1] - d[up])
    return float((len(crossings) - 1) / (crossings[-1] - crossings[0]))


def settling_time(time: np.ndarray, y: np.ndarray, band: float = 0.02, hold: float = 0.1) -> float | None:
    """Last time ``y`` is outside ``band`` times its largest excursion about its final value, if it then
    stays inside for at least the last ``hold`` share of the run; None if it does not settle within the
    run (a sustained oscillation, a response still moving at the end); 0 for a response that is zero to
    rounding."""
    if np.max(np.abs(y)) < 1e-12:
        return 0.0
    final = y[-1]
    outside = np.flatnonzero(np.abs(y - final) > band * max(np.max(np.abs(y - final)), np.max(np.abs(y))))
    if not outside.size:
        return 0.0
    settled = float(time[outside[-1] + 1]) if outside[-1] + 1 < len(time) else float(time[-1])
    if time[-1] - settled < hold * (time[-1] - time[0]):
        return None
    return settled
