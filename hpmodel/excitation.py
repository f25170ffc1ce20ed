"""Excitations of the roll-plane vehicle (section 4.2, eqs 4.1-4.3; section 4.5).

Every excitation is a CasADi expression of time, so that the integrator evaluates it inside
its own loop (no Python call per step), and states its shortest feature (a rise time, a pulse
length, a period, a sample interval): the integrator's maximum step is tied to it so that no
input can be stepped over.

Choices where the thesis is silent (README, "Defaults"):

* eq 4.2's ``f`` and ``tau_s`` appear only as ``sigma = pi / (f tau_s)``; the default
  ``sigma = 2 pi 1/s`` (``f tau_s = 0.5 s``) lets the acceleration reach 90 % of its
  magnitude in 0.62 s, a steering input well below the 0.6-0.9 Hz roll modes of section 4.3.1.
* eq 4.3 is printed ``a sin(2 pi gamma) (t - b_o)``; read as the half sine
  ``a sin(2 pi gamma (t - b_o))`` on ``b_o <= t <= b_e = b_o + 1/(2 gamma)`` (a bump 0.05 m high
  and 0.375 s long, 3 m at 8 m/s). ``b_o = 0.5 s``: the wheel leaves the bump at 0.875 s, the
  time of the sprung acceleration's negative peak that section 4.3.2 reports "near 0.87 s".
* out of phase: the right tyre meets the mirror image (a dip) while the left one meets the
  bump, ``x_or = -x_ol``.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

PHASES = ("in", "out")
NAMES = ("lateral-step", "bump-in-phase", "bump-out-of-phase", "harmonic", "csv:FILE")


class ExcitationError(ValueError):
    """An excitation that cannot be built: unknown name, bad setting or malformed file."""


def _positive(name: str, value: float, high: float = math.inf) -> float:
    value = float(value)
    if not (math.isfinite(value) and 0 < value <= high):
        bound = "" if math.isinf(high) else f", {high}"
        raise ExcitationError(f"{name} = {value!r} is out of range: valid range is (0{bound or ', inf'})")
    return value


def _phase_word(phase: str) -> str:
    return "in" if phase == "in" else "out-of"


def _phase(phase: str) -> float:
    if phase not in PHASES:
        raise ExcitationError(f"unknown phase {phase!r}; valid: {', '.join(PHASES)}")
    return 1.0 if phase == "in" else -1.0


@dataclass(frozen=True)
class Excitation:
    """Base: no road input and no lateral acceleration.

    ``symbols`` are parameters of the input left symbolic (appended to the parameter vector of the
    state equation), so that one integrator serves a sweep over them (:class:`SweptHarmonic`).
    """

    symbols = ()

    def road(self, t):
        """``(x_ol, x_or, x_ol', x_or')`` [m, m/s] at time ``t`` (CasADi expression)."""
        return (0.0, 0.0, 0.0, 0.0)

    def lateral(self, t):
        """Lateral acceleration ``a_y`` [m/s^2] at time ``t`` (CasADi expression)."""
        return 0.0

    @property
    def shortest_feature(self) -> float:
        """Shortest time [s] over which the input changes appreciably."""
        return math.inf

    @property
    def label(self) -> str:
        return type(self).__name__

    def sample(self, times) -> dict[str, np.ndarray]:
        """The input at ``times`` [s]: road inputs, their rates and ``a_y``."""
        t = ca.SX.sym("t")
        f = ca.Function("input", [t], [ca.vertcat(*self.road(t), self.lateral(t))])
        values = np.array(f.map(len(times))(np.asarray(times, float)).full())
        return dict(zip(("x_ol", "x_or", "xd_ol", "xd_or", "a_y"), values))


@dataclass(frozen=True)
class LateralStep(Excitation):
    """Rounded step of lateral acceleration, eqs 4.1-4.2: ``X (1 - e^(-sigma t) (1 + sigma t))``.

    Parameters
    ----------
    magnitude : float
        ``X_max`` [m/s^2]; section 4.2: 3.
    sigma : float
        ``pi / (f tau_s)`` [1/s]; not stated (module docstring).
    """

    magnitude: float = 3.0
    sigma: float = 2 * math.pi

    def __post_init__(self):
        _positive("lateral step magnitude [m/s^2]", self.magnitude, 20.0)
        _positive("lateral step sigma [1/s]", self.sigma, 1e4)

    def lateral(self, t):
        return self.magnitude * (1 - ca.exp(-self.sigma * t) * (1 + self.sigma * t))

    @property
    def shortest_feature(self) -> float:
        return 1.0 / self.sigma

    @property
    def label(self) -> str:
        return f"lateral step {self.magnitude:g} m/s^2"


@dataclass(frozen=True)
class RoadPulse(Excitation):
    """Half-sine bump under both tyres, eq 4.3 (module docstring for the reading).

    Parameters
    ----------
    phase : {"in", "out"}
        In phase (both tyres) or out of phase (``x_or = -x_ol``).
    height : float
        ``a`` [m]; section 4.2: 0.05.
    frequency : float
        ``gamma`` [Hz]; section 4.2: 1.333. The pulse lasts ``1 / (2 gamma)``.
    start : float
        ``b_o`` [s], when the tyres meet the bump.
    """

    phase: str = "in"
    height: float = 0.05
    frequency: float = 1.333
    start: float = 0.5

    def __post_init__(self):
        _phase(self.phase)
        _positive("pulse height [m]", self.height, 1.0)
        _positive("pulse frequency [Hz]", self.frequency, 1e4)
        if not (math.isfinite(self.start) and self.start >= 0):
            raise ExcitationError(f"pulse start = {self.start!r} s is out of range: valid range is [0, inf)")

    @property
    def duration(self) -> float:
        """``b_e - b_o`` [s]."""
        return 0.5 / self.frequency

    def road(self, t):
        w = 2 * math.pi * self.frequency
        inside = ca.logic_and(t >= self.start, t <= self.start + self.duration)
        x = ca.if_else(inside, self.height * ca.sin(w * (t - self.start)), 0.0)
        xd = ca.if_else(inside, self.height * w * ca.cos(w * (t - self.start)), 0.0)
        s = _phase(self.phase)
        return (x, s * x, xd, s * xd)

    @property
    def shortest_feature(self) -> float:
        return self.duration

    @property
    def label(self) -> str:
        return f"{_phase_word(self.phase)}-phase bump {self.height:g} m"


@dataclass(frozen=True)
class Harmonic(Excitation):
    """Harmonic road input ``X sin(2 pi f t)`` (section 4.5), in or out of phase."""

    amplitude: float = 0.01
    frequency: float = 1.0
    phase: str = "in"

    def __post_init__(self):
        _phase(self.phase)
        _positive("harmonic amplitude [m]", self.amplitude, 1.0)
        _positive("harmonic frequency [Hz]", self.frequency, 1e3)

    def _omega(self):
        return 2 * math.pi * self.frequency

    def road(self, t):
        w = self._omega()
        x, xd = self.amplitude * ca.sin(w * t), self.amplitude * w * ca.cos(w * t)
        s = _phase(self.phase)
        return (x, s * x, xd, s * xd)

    @property
    def shortest_feature(self) -> float:
        return 1.0 / self.frequency

    @property
    def label(self) -> str:
        return f"{_phase_word(self.phase)}-phase harmonic {self.amplitude:g} m at {self.frequency:g} Hz"


#: the frequency [Hz] of :class:`SweptHarmonic`, a parameter of the state equation
SWEPT_FREQUENCY = ca.SX.sym("f_e")


@dataclass(frozen=True)
class SweptHarmonic(Harmonic):
    """:class:`Harmonic` with its frequency the parameter :data:`SWEPT_FREQUENCY`, for frequency
    sweeps (section 4.5); ``frequency`` is the highest one swept, which sets the maximum step."""

    symbols = (SWEPT_FREQUENCY,)

    def _omega(self):
        return 2 * math.pi * SWEPT_FREQUENCY

    @property
    def label(self) -> str:
        return f"{_phase_word(self.phase)}-phase harmonic {self.amplitude:g} m, swept up to {self.frequency:g} Hz"


@dataclass(frozen=True)
class TimeSeries(Excitation):
    """A measured or designed input: samples interpolated linearly.

    ``time`` must increase strictly; ``x_ol``, ``x_or`` [m] and ``a_y`` [m/s^2] hold one
    value per sample. Road rates are the slopes of the interpolation. Outside the table's span
    every input is held at its first (before) or last (after) sample, with zero rate: value and
    rate stay consistent, and nothing is extrapolated.
    """

    time: tuple
    x_ol: tuple
    x_or: tuple
    a_y: tuple
    source: str = "time series"

    def __post_init__(self):
        t = np.asarray(self.time, float)
        if t.size < 2:
            raise ExcitationError(f"{self.source}: need at least two samples, got {t.size}")
        for name in ("time", "x_ol", "x_or", "a_y"):
            values = np.asarray(getattr(self, name), float)
            if values.shape != t.shape:
                raise ExcitationError(f"{self.source}: column {name} has {values.size} values, time has {t.size}")
            if not np.all(np.isfinite(values)):
                bad = int(np.flatnonzero(~np.isfinite(values))[0])
                raise ExcitationError(f"{self.source}: column {name} is not finite at sample {bad}")
        if np.any(np.diff(t) <= 0):
            bad = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1
            raise ExcitationError(f"{self.source}: time must increase strictly (sample {bad}: {t[bad]} s)")

    def _interp(self, t, values):
        held = ca.fmin(ca.fmax(t, self.time[0]), self.time[-1])       # no extrapolation outside the span
        return ca.pw_lin(held, ca.DM(self.time), ca.DM(values))

    def _slope(self, t, values):
        tt, vv = np.asarray(self.time, float), np.asarray(values, float)
        slopes = np.diff(vv) / np.diff(tt)
        return ca.pw_const(t, ca.DM(tt), ca.DM(np.concatenate([[0.0], slopes, [0.0]])))

    def road(self, t):
        return (self._interp(t, self.x_ol), self._interp(t, self.x_or),
                self._slope(t, self.x_ol), self._slope(t, self.x_or))

    def lateral(self, t):
        return self._interp(t, self.a_y)

    @property
    def shortest_feature(self) -> float:
        return float(np.min(np.diff(self.time)))

    @property
    def label(self) -> str:
        return self.source

    @classmethod
    def from_csv(cls, path: str | Path) -> "TimeSeries":
        """Read columns ``t`` [s] and any of ``x_ol``, ``x_or`` [m], ``a_y`` [m/s^2] (absent: 0)."""
        path = Path(path)
        try:
            with path.open(newline="") as fh:
                rows = list(csv.DictReader(fh))
        except OSError as err:
            raise ExcitationError(f"{path}: cannot read ({err.strerror})") from None
        if not rows or "t" not in rows[0]:
            raise ExcitationError(f"{path}: need a header with a column t and any of x_ol, x_or, a_y")
        unknown = set(rows[0]) - {"t", "x_ol", "x_or", "a_y"}
        if unknown:
            raise ExcitationError(f"{path}: unknown columns {', '.join(sorted(map(str, unknown)))}; "
                                  "valid: t, x_ol, x_or, a_y")
        columns = {}
        for name in ("t", "x_ol", "x_or", "a_y"):
            values = []
            for line, row in enumerate(rows, start=2):
                text = row.get(name) if name in rows[0] else "0"
                try:
                    values.append(float(text))
                except (TypeError, ValueError):
                    raise ExcitationError(f"{path}, line {line}: column {name} = {text!r} is not a number") from None
            columns[name] = tuple(values)
        return cls(columns["t"], columns["x_ol"], columns["x_or"], columns["a_y"], source=str(path))


def get(name: str, amplitude: float | None = None, frequency: float | None = None,
        phase: str | None = None) -> Excitation:
    """The excitation ``name`` of ``hpmodel simulate --excitation`` (see :data:`NAMES`).

    ``amplitude`` and ``frequency`` set the harmonic input (defaults 0.01 m, 1 Hz; section
    4.5's amplitude; ``phase`` in or out, default in), the pulse height and ``gamma``, or the
    lateral step's magnitude. A setting the excitation does not use is refused, naming it.
    """
    uses = {"lateral-step": ("amplitude",), "bump-in-phase": ("amplitude", "frequency"),
            "bump-out-of-phase": ("amplitude", "frequency"), "harmonic": ("amplitude", "frequency", "phase")}
    given = {k: v for k, v in (("amplitude", amplitude), ("frequency", frequency), ("phase", phase)) if v is not None}
    unused = [k for k in given if k not in uses.get("csv" if name.startswith("csv:") else name, given)]
    if unused:
        raise ExcitationError(f"{name} does not use {', '.join(unused)} (--{' --'.join(unused)}); "
                              f"it takes {', '.join(uses.get(name, ())) or 'no settings (the file holds them)'}")
    if name.startswith("csv:"):
        return TimeSeries.from_csv(name[4:])
    if name == "lateral-step":
        return LateralStep(magnitude=3.0 if amplitude is None else amplitude)
    if name in ("bump-in-phase", "bump-out-of-phase"):
        return RoadPulse(phase="in" if name == "bump-in-phase" else "out",
                         height=0.05 if amplitude is None else amplitude,
                         frequency=1.333 if frequency is None else frequency)
    if name == "harmonic":
        return Harmonic(amplitude=0.01 if amplitude is None else amplitude,
                        frequency=1.0 if frequency is None else frequency, phase=phase or "in")
    raise ExcitationError(f"unknown excitation {name!r}; valid: {', '.join(NAMES)}")
