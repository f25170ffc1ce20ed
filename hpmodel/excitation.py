"""Excitations of the roll-plane vehicle (section 4.2, eqs 4.1-4.3; section 4.5).

Every excitation is a CasADi expression of time, so that the integrator evaluates it inside
its own loop (no Python call per step), and states its shortest feature (a rise time, a pulse
length, a period, a sample interval): the integrator's maximum step is tied to it so that no
input can be stepped over.

Choices where the thesis is silent (docs/defaults.md):

* eq 4.2's ``f`` and ``tau_s`` appear only as ``sigma = pi / (f tau_s)``; the default
  ``sigma = 2 pi 1/s`` (``f tau_s = 0.5 s``) lets the acceleration reach 90 % of its
  magnitude in 0.62 s, a steering input well below the 0.6-0.9 Hz roll modes of section 4.3.1.
* eq 4.3 is printed ``a sin(2 pi gamma) (t - b_o)``; read as the half sine
  ``a sin(2 pi gamma (t - b_o))`` on ``b_o <= t <= b_e = b_o + 1/(2 gamma)`` (a bump 0.05 m high
  and 0.375 s long, 3 m at 8 m/s). ``b_o = 0.5 s``: the wheel leaves the bump at 0.875 s, the
  time of the sprung acceleration's negative peak that section 4.3.2 reports "near 0.87 s".
* out of phase: the right tyre meets the mirror image (a dip) while the left one meets the
  bump, ``x_or = -x_ol``.

Random roads (beyond the thesis, :func:`road_profile`, :func:`random_road`): ISO 8608 displacement PSD
``G_d(n) = G_d(n_0) (n / n_0)^-2``, ``n_0 = 0.1`` cycles/m, with the geometric mean of each class
(:data:`ROAD_CLASSES`), synthesised as a sum of sinusoids with random phases on the discrete Fourier grid
of the road's length (amplitude ``sqrt(2 G_d(n_k) dn)`` at every ``n_k`` in ISO 8608's band 0.011-2.83
cycles/m; one inverse FFT), seeded. The two tracks share each sinusoid's phase in the proportion
``gamma(n)`` and take an independent one for the rest, so that their magnitude-squared coherence is
``gamma^2(n) = [1 + (2 pi n b / Omega_p)^2]^-p`` (``b`` the tyre track; the presets ``(Omega_p, p)`` per
class of Project Chrono's random terrain, :data:`ROAD_COHERENCE`; ISO 8608 defines none). At a speed
``v`` the profile is sampled in time and interpolated inside the integrator (:class:`TimeSeries`),
faded in over its first :data:`ROAD_FADE` seconds so that the vehicle starts on a level road.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from hpmodel import inputs

__all__ = [
    "BrakingStep",
    "CHECK_SEGMENTS",
    "cross_spectral_density",
    "Excitation",
    "ExcitationError",
    "get",
    "Harmonic",
    "LateralStep",
    "NAMES",
    "PHASES",
    "random_road",
    "road_check",
    "ROAD_CLASSES",
    "ROAD_COHERENCE",
    "road_coherence",
    "ROAD_FADE",
    "road_length",
    "road_profile",
    "ROAD_SPACING",
    "RoadPulse",
    "SineWithDwell",
    "SWEPT_FREQUENCY",
    "SweptHarmonic",
    "TimeSeries",
    "TwistDitch",
    "welch_segments",
]

PHASES = ("in", "out")
NAMES = (
    "lateral-step",
    "braking-step",
    "twist-ditch",
    "sine-with-dwell",
    "bump-in-phase",
    "bump-out-of-phase",
    "harmonic",
    "iso8608:CLASS",
    "csv:FILE",
)
#: ISO 8608 road classes: G_d(n_0) [m^3], the geometric mean of each class, 16 * 4^k 1e-6 m^3
ROAD_CLASSES = {c: 16e-6 * 4**k for k, c in enumerate("ABCDEFGH")}
#: ISO 8608's reference spatial frequency [cycles/m] and the band of its classification [cycles/m]
ROAD_N0, ROAD_BAND = 0.1, (0.011, 2.83)
#: spatial sample interval of a synthesised road [m]: 7 samples in the shortest wave of the band
ROAD_SPACING = 0.05
#: left/right coherence presets (Omega_p [rad/m], p) per class (Project Chrono's random terrain; F-H, for
#: which none is given, take E's)
ROAD_COHERENCE = {"A": (8.5, 3.5), "B": (5.3, 2.2), "C": (3.0, 1.3), "D": (1.6, 0.8), **{c: (0.8, 0.5) for c in "EFGH"}}
#: fade-in of a random road in time [s]
ROAD_FADE = 1.0


class ExcitationError(ValueError):
    """An excitation that cannot be built: unknown name, bad setting or malformed file."""


def _positive(name: str, value: float, high: float = math.inf) -> float:
    return inputs.number(value, name, ExcitationError, low=0.0, high=high, low_open=True)


def _phase_word(phase: str) -> str:
    return "in" if phase == "in" else "out-of"


def _phase(phase: str) -> float:
    return 1.0 if inputs.choice(phase, "phase", PHASES, ExcitationError) == "in" else -1.0


def _start(name: str, value: float) -> float:
    return inputs.number(value, f"{name} start [s]", ExcitationError, low=0.0)


@dataclass(frozen=True)
class Excitation:
    """Base: no road input and no lateral acceleration.

    ``symbols`` are parameters of the input left symbolic (appended to the parameter vector of the
    state equation), so that one integrator serves a sweep over them (:class:`SweptHarmonic`).
    """

    symbols = ()
    #: whether the input needs two axles (a longitudinal acceleration, a twist of the road under four tyres)
    two_axles = False
    #: the speed [m/s] at which the vehicle drives over the input, for a two-axle vehicle's rear axle to meet it
    #: ``axles.wheelbase / speed`` after the front (:meth:`corners`); None: every axle at once (a four-post rig)
    speed = None

    def road(self, t: ca.SX) -> tuple[ca.SX | float, ...]:
        """``(x_ol, x_or, x_ol', x_or')`` [m, m/s] at time ``t`` (CasADi expression)."""
        return (0.0, 0.0, 0.0, 0.0)

    def corners(self, t: ca.SX, delay: float) -> tuple[ca.SX | float, ...]:
        """The road under the four tyres of a two-axle vehicle and its rates, ``(x_ofl, x_ofr, x_orl, x_orr,
        x_ofl', ...)`` [m, m/s]: the front axle on :meth:`road` at ``t``, the rear on it at ``t - delay``."""
        tau = ca.SX.sym("tau")  # the road of a symbol, then at t - delay (a table's rates differentiate in time)
        front = self.road(t)
        rear = [ca.substitute(ca.SX(e), tau, t - delay) for e in self.road(tau)]
        return (front[0], front[1], rear[0], rear[1], front[2], front[3], rear[2], rear[3])

    def lateral(self, t: ca.SX) -> ca.SX | float:
        """Lateral acceleration ``a_y`` [m/s^2] at time ``t`` (CasADi expression)."""
        return 0.0

    def longitudinal(self, t: ca.SX) -> ca.SX | float:
        """Longitudinal acceleration ``a_x`` [m/s^2] at time ``t`` (forward positive; two-axle vehicles only)."""
        return 0.0

    @property
    def shortest_feature(self) -> float:
        """Shortest time [s] over which the input changes appreciably."""
        return math.inf

    @property
    def label(self) -> str:
        """Name of the input in messages and reports (here the class name)."""
        return type(self).__name__

    @property
    def nbytes(self) -> int:
        """Memory [bytes] the input's own tables take in a run (:func:`hpmodel.simulation.check_size`)."""
        return 0

    @property
    def end(self) -> float:
        """Time [s] at which the input has done what it does (a bump passed, a manoeuvre completed): a run
        shorter than that cuts it (:meth:`shortfalls`); 0 for an input that is the same all along."""
        return 0.0

    def shortfalls(self, duration: float) -> list[str]:
        """Why a run of ``duration`` [s] under this input gives statistics of less than the input: cut before
        the input's :attr:`end`; for a table, samples that do not cover the run or a run inside its fade-in
        (:class:`TimeSeries`). Empty when the run holds the whole input."""
        if duration < self.end:
            return [
                f"the run ends at {duration:g} s, before the {self.label} ends at {self.end:.4g} s: its peaks "
                "and metrics are of the part it reached"
            ]
        return []

    def sample(self, times: Sequence[float] | np.ndarray) -> dict[str, np.ndarray]:
        """The input at ``times`` [s]: road inputs, their rates, ``a_y`` and ``a_x``."""
        t = ca.SX.sym("t")
        f = ca.Function("input", [t], [ca.vertcat(*self.road(t), self.lateral(t), self.longitudinal(t))])
        values = np.array(f.map(len(times))(np.asarray(times, float)).full())
        return dict(zip(("x_ol", "x_or", "xd_ol", "xd_or", "a_y", "a_x"), values))


def _rounded_step(magnitude: float, sigma: float, t: ca.SX) -> ca.SX:
    """Eq 4.2's rounded step ``X (1 - e^(-sigma t) (1 + sigma t))``."""
    return magnitude * (1 - ca.exp(-sigma * t) * (1 + sigma * t))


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

    def lateral(self, t: ca.SX) -> ca.SX | float:
        """``a_y`` [m/s^2] at time ``t``: eq 4.2's rounded step."""
        return _rounded_step(self.magnitude, self.sigma, t)

    @property
    def shortest_feature(self) -> float:
        """``1 / sigma`` [s], the time constant of the rise."""
        return 1.0 / self.sigma

    @property
    def end(self) -> float:
        """When the step has risen to 99 % of its magnitude: ``e^(-x) (1 + x) = 0.01`` at ``x = sigma t = 6.64``."""
        return 6.64 / self.sigma

    @property
    def label(self) -> str:
        """Name in messages: the step and its magnitude [m/s^2]."""
        return f"lateral step {self.magnitude:g} m/s^2"


@dataclass(frozen=True)
class BrakingStep(LateralStep):
    """Rounded step of deceleration (beyond the thesis; two-axle vehicles): eq 4.2's shape in the longitudinal
    acceleration, ``a_x = -X (1 - e^(-sigma t) (1 + sigma t))``, ``X`` [m/s^2] (default 3, a firm stop) and ``sigma``
    as :class:`LateralStep`'s."""

    two_axles = True

    def __post_init__(self):
        _positive("braking step magnitude [m/s^2]", self.magnitude, 20.0)
        _positive("braking step sigma [1/s]", self.sigma, 1e4)

    def lateral(self, t: ca.SX) -> ca.SX | float:
        """No lateral acceleration."""
        return 0.0

    def longitudinal(self, t: ca.SX) -> ca.SX | float:
        """``a_x`` [m/s^2] at time ``t``: the rounded step of deceleration."""
        return -_rounded_step(self.magnitude, self.sigma, t)

    @property
    def label(self) -> str:
        """Name in messages: the step and its magnitude [m/s^2]."""
        return f"braking step {self.magnitude:g} m/s^2"


@dataclass(frozen=True)
class TwistDitch(Excitation):
    """A twist ditch (beyond the thesis; two-axle vehicles): from ``start`` the front-left and rear-right tyres rise
    by ``height`` [m] and the front-right and rear-left fall by it, each along a half-cosine ramp of ``ramp`` [s], held
    ``hold`` [s], then back along the same ramp: a pure warp input, the road under the diagonals against each other.
    Defaults: 0.05 m (a 0.1 m twist between the diagonals, within the thesis' struts' rebound clearance on the coach's
    beam axles), 1 s ramps, 2 s held."""

    two_axles = True
    height: float = 0.05
    ramp: float = 1.0
    hold: float = 2.0
    start: float = 0.5

    def __post_init__(self):
        _positive("twist ditch height [m]", self.height, 1.0)
        _positive("twist ditch ramp [s]", self.ramp, 100.0)
        _positive("twist ditch hold [s]", self.hold, 1000.0)
        _start("twist ditch", self.start)

    def _profile(self, t: ca.SX) -> tuple[ca.SX, ca.SX]:
        up, down = self.start + self.ramp + self.hold, self.start + 2 * self.ramp + self.hold
        w = math.pi / self.ramp
        rise = (1 - ca.cos(w * (t - self.start))) / 2
        fall = (1 + ca.cos(w * (t - up))) / 2
        shape = ca.if_else(
            t < self.start,
            0.0,
            ca.if_else(t < self.start + self.ramp, rise, ca.if_else(t < up, 1.0, ca.if_else(t < down, fall, 0.0))),
        )
        return self.height * shape, ca.jacobian(self.height * shape, t)

    def road(self, t: ca.SX) -> tuple[ca.SX | float, ...]:
        """The front axle's part, ``(h, -h, h', -h')``."""
        z, rate = self._profile(t)
        return z, -z, rate, -rate

    def corners(self, t: ca.SX, delay: float) -> tuple[ca.SX | float, ...]:
        """The four tyres at once (no delay: the vehicle stands on the ditch): fl, rr up and fr, rl down."""
        z, rate = self._profile(t)
        return z, -z, -z, z, rate, -rate, -rate, rate

    @property
    def shortest_feature(self) -> float:
        """A quarter of the ramp [s]."""
        return self.ramp / 4

    @property
    def end(self) -> float:
        """When the tyres are level again [s]."""
        return self.start + 2 * self.ramp + self.hold

    @property
    def label(self) -> str:
        """Name in messages: the height [m]."""
        return f"twist ditch {self.height:g} m"


@dataclass(frozen=True)
class SineWithDwell(Excitation):
    """Sine-with-dwell lateral acceleration (beyond the thesis; the steering profile of FMVSS 126 carried
    over to the lateral acceleration of the roll plane): from ``start`` one sine of ``frequency`` and
    ``magnitude`` [m/s^2], held at its second (negative) peak for ``dwell`` [s] before it completes,
    ``a_y = A sin(2 pi f (t - t_0))`` up to ``t_0 + 3 / (4 f)``, ``-A`` for the dwell, then
    ``A sin(2 pi f (t - t_0 - dwell))`` until ``t_0 + dwell + 1 / f``, zero otherwise: continuous with a
    continuous rate (the dwell starts and ends where the sine is flat). Defaults: 3 m/s^2 (section
    4.2's step), 0.7 Hz and 0.5 s (FMVSS 126's dwell), from 0.5 s.
    """

    magnitude: float = 3.0
    frequency: float = 0.7
    dwell: float = 0.5
    start: float = 0.5

    def __post_init__(self):
        _positive("sine-with-dwell magnitude [m/s^2]", self.magnitude, 20.0)
        _positive("sine-with-dwell frequency [Hz]", self.frequency, 10.0)
        _positive("sine-with-dwell dwell [s]", self.dwell, 100.0)
        _start("sine-with-dwell", self.start)

    def lateral(self, t: ca.SX) -> ca.SX | float:
        """``a_y`` [m/s^2] at time ``t``: the sine, its dwell at ``-A``, then its last quarter (class docstring)."""
        w, t0 = 2 * math.pi * self.frequency, self.start
        hold = t0 + 0.75 / self.frequency
        resume = hold + self.dwell
        end = t0 + self.dwell + 1.0 / self.frequency
        first = self.magnitude * ca.sin(w * (t - t0))
        last = self.magnitude * ca.sin(w * (t - t0 - self.dwell))
        return ca.if_else(
            t < t0,
            0.0,
            ca.if_else(t < hold, first, ca.if_else(t < resume, -self.magnitude, ca.if_else(t < end, last, 0.0))),
        )

    @property
    def shortest_feature(self) -> float:
        """A quarter period ``1 / (4 f)`` [s]: the rise from zero to the first peak."""
        return 0.25 / self.frequency

    @property
    def end(self) -> float:
        """Time [s] at which the sine completes, ``t_0 + dwell + 1 / f``."""
        return self.start + self.dwell + 1.0 / self.frequency

    @property
    def label(self) -> str:
        """Name in messages: magnitude [m/s^2], frequency [Hz] and dwell [s]."""
        return f"sine with dwell {self.magnitude:g} m/s^2, {self.frequency:g} Hz, {self.dwell:g} s dwell"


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
    #: the speed [m/s] over the bump (section 4.2: 3 m at 8 m/s), for a two-axle vehicle's rear axle
    speed: float = 8.0

    def __post_init__(self):
        _phase(self.phase)
        _positive("pulse speed [m/s]", self.speed, 100.0)
        _positive("pulse height [m]", self.height, 1.0)
        _positive("pulse frequency [Hz]", self.frequency, 1e4)
        _start("pulse", self.start)

    @property
    def duration(self) -> float:
        """``b_e - b_o`` [s]."""
        return 0.5 / self.frequency

    @property
    def end(self) -> float:
        """Time ``b_e`` [s] at which the tyres leave the bump."""
        return self.start + self.duration

    def road(self, t: ca.SX) -> tuple[ca.SX | float, ...]:
        """``(x_ol, x_or, x_ol', x_or')`` [m, m/s]: eq 4.3's half sine and its rate (mirrored out of phase)."""
        w = 2 * math.pi * self.frequency
        inside = ca.logic_and(t >= self.start, t <= self.start + self.duration)
        x = ca.if_else(inside, self.height * ca.sin(w * (t - self.start)), 0.0)
        xd = ca.if_else(inside, self.height * w * ca.cos(w * (t - self.start)), 0.0)
        s = _phase(self.phase)
        return (x, s * x, xd, s * xd)

    @property
    def shortest_feature(self) -> float:
        """The pulse's :attr:`duration` [s]."""
        return self.duration

    @property
    def label(self) -> str:
        """Name in messages: the phase and height [m] of the bump."""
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

    def road(self, t: ca.SX) -> tuple[ca.SX | float, ...]:
        """``(x_ol, x_or, x_ol', x_or')`` [m, m/s]: ``X sin(2 pi f t)`` and its rate (mirrored out of phase)."""
        w = self._omega()
        x, xd = self.amplitude * ca.sin(w * t), self.amplitude * w * ca.cos(w * t)
        s = _phase(self.phase)
        return (x, s * x, xd, s * xd)

    @property
    def shortest_feature(self) -> float:
        """The period ``1 / f`` [s]."""
        return 1.0 / self.frequency

    @property
    def label(self) -> str:
        """Name in messages: phase, amplitude [m] and frequency [Hz]."""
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
        """Name in messages: phase, amplitude [m] and the highest frequency swept [Hz]."""
        return f"{_phase_word(self.phase)}-phase harmonic {self.amplitude:g} m, swept up to {self.frequency:g} Hz"


@dataclass(frozen=True)
class TimeSeries(Excitation):
    """A measured or designed input: samples interpolated linearly (or, with ``interpolation =
    "bspline"``, by the cubic spline through them: a smooth input such as a random road then has no
    kink at every sample for the integrator to stop at).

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
    interpolation: str = "linear"
    #: time [s] over which the input is faded in from zero (a random road's :data:`ROAD_FADE`; 0: none)
    fade: float = 0.0
    #: the speed [m/s] the samples were driven at (a random road's; None: a table under every axle at once)
    speed: float | None = None

    def __post_init__(self):
        for name in ("time", "x_ol", "x_or", "a_y"):
            inputs.numbers(getattr(self, name), f"{self.source}: column {name}", ExcitationError)
        inputs.number(self.fade, f"{self.source}: fade", ExcitationError, low=0.0)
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
        if self.interpolation not in ("linear", "bspline"):
            raise ExcitationError(
                f"{self.source}: unknown interpolation {self.interpolation!r}; valid: linear, bspline"
            )
        if np.any(np.diff(t) <= 0):
            bad = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1
            raise ExcitationError(f"{self.source}: time must increase strictly (sample {bad}: {t[bad]} s)")

    def _interp(self, t, values):
        """Interpolation of ``values`` at ``t`` held inside the span (no extrapolation), by a CasADi
        interpolant (a binary search per evaluation, whatever the number of samples)."""
        held = ca.fmin(ca.fmax(t, self.time[0]), self.time[-1])
        return ca.interpolant("samples", self.interpolation, [np.asarray(self.time, float)], np.asarray(values, float))(
            held
        )

    def road(self, t: ca.SX) -> tuple[ca.SX | float, ...]:
        """``(x_ol, x_or, x_ol', x_or')`` [m, m/s] at time ``t``: the interpolated samples and their slopes."""
        left, right = self._interp(t, self.x_ol), self._interp(t, self.x_or)
        # rates: the slopes of the interpolation, zero outside the span where the input is held
        return left, right, ca.jacobian(left, t), ca.jacobian(right, t)

    def lateral(self, t: ca.SX) -> ca.SX | float:
        """``a_y`` [m/s^2] at time ``t``, interpolated (0 for a table without lateral acceleration)."""
        return self._interp(t, self.a_y) if any(self.a_y) else 0.0  # a road has none: no spline to build

    @property
    def shortest_feature(self) -> float:
        """The smallest sample interval [s]."""
        return float(np.min(np.diff(self.time)))

    @property
    def label(self) -> str:
        """The table's ``source``: its file, or the road it was synthesised as."""
        return self.source

    #: the share of a run a fade-in may take before the run's statistics are flagged as the fade's
    FADE_SHARE = 0.1
    #: memory [bytes] a sample takes in a run: four tuple columns of Python floats (32 bytes a value) and
    #: up to three CasADi interpolants with their rates (8 bytes a value each)
    SAMPLE_BYTES = 4 * 32 + 3 * 2 * 8

    @property
    def nbytes(self) -> int:
        """Memory [bytes] of the samples in a run, :data:`SAMPLE_BYTES` each."""
        return len(self.time) * self.SAMPLE_BYTES

    def shortfalls(self, duration: float) -> list[str]:
        """Samples that do not cover the run (the input is held at the first or last sample there), and a
        run whose fade-in is more than :data:`FADE_SHARE` of it."""
        out = []
        if self.time[0] > 0:
            out.append(
                f"{self.source}: the samples start at {self.time[0]:g} s: the input is held at its first sample before"
            )
        if self.time[-1] < duration:
            out.append(
                f"{self.source}: the samples end at {self.time[-1]:g} s, before the run's {duration:g} s: "
                "the input is held at its last sample for the rest"
            )
        if self.fade > self.FADE_SHARE * duration:
            out.append(
                f"{self.source}: the road fades in over its first {self.fade:g} s, {self.fade / duration:.0%} "
                f"of this {duration:g} s run: the ride metrics understate the road (run at least "
                f"{self.fade / self.FADE_SHARE:g} s)"
            )
        return out

    @classmethod
    def from_csv(cls, path: str | Path) -> "TimeSeries":
        """Read columns ``t`` [s] and any of ``x_ol``, ``x_or`` [m], ``a_y`` [m/s^2] (absent: 0) by
        :func:`hpmodel.inputs.read_csv`; times must increase strictly (a line that does not is refused by
        its number, never sorted or dropped)."""
        try:
            columns, lines = inputs.read_csv(path, ("t",), ("x_ol", "x_or", "a_y"))
        except inputs.InputError as err:
            raise ExcitationError(str(err)) from None
        if len(columns) < 2:
            raise ExcitationError(f"{path}: only a column t; give any of x_ol, x_or, a_y beside it")
        t = np.array(columns["t"])
        back = np.flatnonzero(np.diff(t) <= 0)
        if back.size:
            i = int(back[0])
            raise ExcitationError(
                f"{path}, line {lines[i + 1]}: t = {t[i + 1]:g} s does not increase on line "
                f"{lines[i]}'s {t[i]:g} s: times must increase strictly"
            )
        zero = (0.0,) * len(t)
        return cls(tuple(t), *(tuple(columns.get(k, zero)) for k in ("x_ol", "x_or", "a_y")), source=str(path))


def _road_class(road_class: str) -> str:
    if road_class not in ROAD_CLASSES:
        raise ExcitationError(f"unknown ISO 8608 road class {road_class!r}; valid: {', '.join(ROAD_CLASSES)}")
    return road_class


def road_coherence(road_class: str, n: ArrayLike, track: float) -> np.ndarray:
    """Magnitude-squared coherence ``gamma^2(n)`` of the two tracks ``track`` [m] apart at spatial
    frequencies ``n`` [cycles/m] (module docstring)."""
    omega_p, p = ROAD_COHERENCE[_road_class(road_class)]
    return (1 + (2 * math.pi * np.asarray(n, float) * track / omega_p) ** 2) ** -p


def road_profile(
    road_class: str, length: float, seed: int, track: float, spacing: float = ROAD_SPACING
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance ``x`` [m] and the left and right profiles [m] of an ISO 8608 road of ``road_class``,
    ``length`` [m] long, tracks ``track`` [m] apart, from the random phases of ``seed`` (module
    docstring)."""
    g0 = ROAD_CLASSES[_road_class(road_class)]
    _positive("road length [m]", length, 1e6)
    _positive("track [m]", track, 10.0)
    inputs.integer(seed, "seed", ExcitationError, low=0)
    n_samples = 2 * math.ceil(length / spacing / 2)
    if n_samples * spacing * ROAD_BAND[0] < 1:
        raise ExcitationError(
            f"road length {length} m is too short: an ISO 8608 road needs at least "
            f"{1 / ROAD_BAND[0]:.0f} m (one wave of its longest wavelength)"
        )
    dn = 1.0 / (n_samples * spacing)
    n = np.arange(n_samples // 2 + 1) * dn
    band = (n >= ROAD_BAND[0]) & (n <= ROAD_BAND[1])
    amplitude = np.where(band, np.sqrt(2 * g0 * (np.where(band, n, ROAD_N0) / ROAD_N0) ** -2 * dn), 0.0)
    rng = np.random.default_rng(seed)
    shared, own = (np.exp(2j * math.pi * rng.random(n.size)) for _ in range(2))
    gamma = np.sqrt(road_coherence(road_class, n, track))
    scale = n_samples / 2 * amplitude
    left = np.fft.irfft(scale * shared, n=n_samples)
    right = np.fft.irfft(scale * (gamma * shared + np.sqrt(1 - gamma**2) * own), n=n_samples)
    return np.arange(n_samples) * spacing, left, right


def road_length(speed: float, duration: float) -> float:
    """Length [m] of the profile :func:`random_road` drives: ``speed * duration`` (at least one wave of the
    band's longest wavelength) and one sample more."""
    _positive("vehicle speed [m/s]", speed, 100.0)
    _positive("road duration [s]", duration, 3600.0)
    return max(speed * duration, 1 / ROAD_BAND[0]) + ROAD_SPACING


def random_road(road_class: str, speed: float, duration: float, seed: int, track: float) -> "TimeSeries":
    """The ISO 8608 road of :func:`road_profile` driven at ``speed`` [m/s] for ``duration`` [s], as a
    :class:`TimeSeries` (faded in over :data:`ROAD_FADE` s)."""
    x, left, right = road_profile(road_class, road_length(speed, duration), seed, track)
    t = x / speed
    keep = t <= duration + ROAD_SPACING / speed
    fade = np.where(t < ROAD_FADE, (1 - np.cos(math.pi * np.minimum(t / ROAD_FADE, 1.0))) / 2, 1.0)
    t, left, right, fade = t[keep], left[keep], right[keep], fade[keep]
    return TimeSeries(
        tuple(t),
        tuple(fade * left),
        tuple(fade * right),
        tuple(0 * t),
        source=f"ISO 8608 class {road_class} road at {speed:g} m/s (seed {seed})",
        interpolation="bspline",
        fade=ROAD_FADE,
        speed=speed,
    )


def cross_spectral_density(
    x: np.ndarray, y: np.ndarray, spacing: float, segment: float
) -> tuple[np.ndarray, np.ndarray]:
    """One-sided cross spectral density of ``x`` and ``y`` sampled ``spacing`` apart: Hann-windowed
    segments ``segment`` long, half overlapping (Welch)."""
    m = int(segment / spacing)
    if m > x.size:
        raise ExcitationError(f"the profile ({x.size * spacing:.0f} m) is shorter than one PSD segment ({segment:g} m)")
    window = np.hanning(m)
    starts = range(0, x.size - m + 1, m // 2)
    X = np.array([np.fft.rfft(window * x[i : i + m]) for i in starts])
    Y = np.array([np.fft.rfft(window * y[i : i + m]) for i in starts])
    density = 2 * spacing * np.mean(X * np.conj(Y), axis=0) / np.sum(window**2)
    return np.fft.rfftfreq(m, spacing), density


#: band [cycles/m] and segment length [m] of :func:`road_check`
CHECK_BAND, CHECK_SEGMENT = (0.02, 2.0), 200.0
#: fewest Welch segments :func:`road_check` averages before it reports a coherence: the estimate of one
#: segment is exactly 1 at every frequency, and its bias towards 1 falls only as 1/segments
CHECK_SEGMENTS = 8


def welch_segments(samples: int, spacing: float, segment: float = CHECK_SEGMENT) -> int:
    """Number of half-overlapping segments :func:`cross_spectral_density` averages over ``samples``."""
    m = int(segment / spacing)
    return 0 if m > samples else (samples - m) // (m // 2) + 1


def road_check(road_class: str, x: np.ndarray, left: np.ndarray, right: np.ndarray, track: float) -> dict:
    """The realised PSD of each track against ISO 8608: ``G_d(n_0)`` and the waviness ``w`` of a
    least-squares line through ``log G_d`` against ``log n`` (Welch, :data:`CHECK_SEGMENT` segments,
    averaged in tenth-decade bins over :data:`CHECK_BAND`), and the realised coherence beside the model's
    at 0.05, 0.1, 0.2 and 0.5 cycles/m. A road too short for them says so in ``warnings``: shorter than
    one segment, no PSD (``None``); fewer than :data:`CHECK_SEGMENTS` segments, a PSD flagged as scattered
    and no realised coherence (``None``)."""
    spacing = float(x[1] - x[0])
    segments = welch_segments(x.size, spacing)
    length = x.size * spacing
    out = {
        "road_class": road_class,
        "g_d_n0_class_m3": ROAD_CLASSES[_road_class(road_class)],
        "waviness_class": 2.0,
        "band_cycles_per_m": list(CHECK_BAND),
        "segments": segments,
        "tracks": {},
        "warnings": [],
    }
    model = [(f, float(road_coherence(road_class, f, track))) for f in (0.05, 0.1, 0.2, 0.5)]
    if not segments:
        out["warnings"].append(
            f"the road is {length:.0f} m, shorter than one {CHECK_SEGMENT:g} m PSD segment: "
            f"its PSD and coherence are not checked (drive at least {CHECK_SEGMENT:g} m)"
        )
        out["tracks"] = {k: {"g_d_n0_m3": None, "waviness": None} for k in ("left", "right")}
        out["coherence"] = [{"n_cycles_per_m": f, "realised": None, "model": m} for f, m in model]
        return out
    enough = (CHECK_SEGMENTS + 1) * CHECK_SEGMENT / 2
    if segments < CHECK_SEGMENTS:
        out["warnings"].append(
            f"the road is {length:.0f} m: {segments} Welch segment(s) of {CHECK_SEGMENT:g} m, fewer than "
            f"{CHECK_SEGMENTS}: its PSD scatters by about {1 / math.sqrt(segments):.0%} per frequency and its "
            f"coherence is not reported (one segment gives exactly 1; drive at least {enough:.0f} m)"
        )
    n, pll = cross_spectral_density(left, left, spacing, CHECK_SEGMENT)
    _, prr = cross_spectral_density(right, right, spacing, CHECK_SEGMENT)
    _, plr = cross_spectral_density(left, right, spacing, CHECK_SEGMENT)
    edges = 10 ** np.arange(math.log10(CHECK_BAND[0]), math.log10(CHECK_BAND[1]) + 1e-9, 0.1)
    for name, p in (("left", pll.real), ("right", prr.real)):
        centres, means = [], []
        for lo, hi in zip(edges[:-1], edges[1:]):
            inside = (n >= lo) & (n < hi)
            if np.any(inside):
                centres.append(math.sqrt(lo * hi))
                means.append(float(np.mean(p[inside])))
        slope, intercept = np.polyfit(np.log10(np.array(centres) / ROAD_N0), np.log10(means), 1)
        out["tracks"][name] = {"g_d_n0_m3": float(10**intercept), "waviness": float(-slope)}
    coherence = np.abs(plr) ** 2 / (pll.real * prr.real)
    out["coherence"] = [
        {
            "n_cycles_per_m": f,
            "model": m,
            "realised": float(np.interp(f, n, coherence)) if segments >= CHECK_SEGMENTS else None,
        }
        for f, m in model
    ]
    return out


def get(
    name: str,
    amplitude: float | None = None,
    frequency: float | None = None,
    phase: str | None = None,
    speed: float | None = None,
    seed: int | None = None,
    duration: float | None = None,
    track: float | None = None,
) -> Excitation:
    """The excitation ``name`` of ``hpmodel simulate --excitation`` (see :data:`NAMES`).

    ``amplitude`` and ``frequency`` set the harmonic input (defaults 0.01 m, 1 Hz; section
    4.5's amplitude; ``phase`` in or out, default in), the pulse height and ``gamma``, or the
    lateral step's magnitude. A setting the excitation does not use is refused, naming it.
    ``iso8608:CLASS`` takes ``speed`` [m/s] (default 25) and ``seed`` (default 1), and needs the run's
    ``duration`` [s] and the tyre ``track`` [m] (:func:`random_road`).
    """
    inputs.instance(name, "excitation name", str, ExcitationError, f"one of {', '.join(NAMES)}")
    uses = {
        "lateral-step": ("amplitude",),
        "braking-step": ("amplitude",),
        "twist-ditch": ("amplitude",),
        "sine-with-dwell": ("amplitude", "frequency"),
        "bump-in-phase": ("amplitude", "frequency"),
        "bump-out-of-phase": ("amplitude", "frequency"),
        "harmonic": ("amplitude", "frequency", "phase"),
        "iso8608": ("speed", "seed"),
    }
    given = {
        k: v
        for k, v in (
            ("amplitude", amplitude),
            ("frequency", frequency),
            ("phase", phase),
            ("speed", speed),
            ("seed", seed),
        )
        if v is not None
    }
    kind = name.partition(":")[0]
    unused = [k for k in given if k not in uses.get(kind, given)]
    if unused:
        raise ExcitationError(
            f"{name} does not use {', '.join(unused)} (--{' --'.join(unused)}); "
            f"it takes {', '.join(uses.get(name, ())) or 'no settings (the file holds them)'}"
        )
    if name.startswith("csv:"):
        return TimeSeries.from_csv(name[4:])
    if kind == "iso8608":
        if duration is None or track is None:
            raise ExcitationError("an ISO 8608 road needs the run's duration and the tyre track")
        return random_road(
            _road_class(name.partition(":")[2]),
            25.0 if speed is None else speed,
            duration,
            1 if seed is None else seed,
            track,
        )
    if name == "lateral-step":
        return LateralStep(magnitude=3.0 if amplitude is None else amplitude)
    if name == "braking-step":
        return BrakingStep(magnitude=3.0 if amplitude is None else amplitude)
    if name == "twist-ditch":
        return TwistDitch(height=0.05 if amplitude is None else amplitude)
    if name == "sine-with-dwell":
        return SineWithDwell(
            magnitude=3.0 if amplitude is None else amplitude, frequency=0.7 if frequency is None else frequency
        )
    if name in ("bump-in-phase", "bump-out-of-phase"):
        return RoadPulse(
            phase="in" if name == "bump-in-phase" else "out",
            height=0.05 if amplitude is None else amplitude,
            frequency=1.333 if frequency is None else frequency,
        )
    if name == "harmonic":
        return Harmonic(
            amplitude=0.01 if amplitude is None else amplitude,
            frequency=1.0 if frequency is None else frequency,
            phase=phase or "in",
        )
    raise ExcitationError(f"unknown excitation {name!r}; valid: {', '.join(NAMES)}")
