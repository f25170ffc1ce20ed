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

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

PHASES = ("in", "out")
NAMES = ("lateral-step", "sine-with-dwell", "bump-in-phase", "bump-out-of-phase", "harmonic", "iso8608:CLASS",
         "csv:FILE")
#: ISO 8608 road classes: G_d(n_0) [m^3], the geometric mean of each class, 16 * 4^k 1e-6 m^3
ROAD_CLASSES = {c: 16e-6 * 4**k for k, c in enumerate("ABCDEFGH")}
#: ISO 8608's reference spatial frequency [cycles/m] and the band of its classification [cycles/m]
ROAD_N0, ROAD_BAND = 0.1, (0.011, 2.83)
#: spatial sample interval of a synthesised road [m]: 7 samples in the shortest wave of the band
ROAD_SPACING = 0.05
#: left/right coherence presets (Omega_p [rad/m], p) per class (Project Chrono's random terrain; F-H, for
#: which none is given, take E's)
ROAD_COHERENCE = {"A": (8.5, 3.5), "B": (5.3, 2.2), "C": (3.0, 1.3), "D": (1.6, 0.8),
                  **{c: (0.8, 0.5) for c in "EFGH"}}
#: fade-in of a random road in time [s]
ROAD_FADE = 1.0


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
        if not (math.isfinite(self.start) and self.start >= 0):
            raise ExcitationError(f"sine-with-dwell start = {self.start!r} s is out of range: valid range is [0, inf)")

    def lateral(self, t):
        w, t0 = 2 * math.pi * self.frequency, self.start
        hold = t0 + 0.75 / self.frequency
        resume = hold + self.dwell
        end = t0 + self.dwell + 1.0 / self.frequency
        first = self.magnitude * ca.sin(w * (t - t0))
        last = self.magnitude * ca.sin(w * (t - t0 - self.dwell))
        return ca.if_else(t < t0, 0.0, ca.if_else(t < hold, first, ca.if_else(t < resume, -self.magnitude,
                                                                                 ca.if_else(t < end, last, 0.0))))

    @property
    def shortest_feature(self) -> float:
        return 0.25 / self.frequency

    @property
    def label(self) -> str:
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
        if self.interpolation not in ("linear", "bspline"):
            raise ExcitationError(f"{self.source}: unknown interpolation {self.interpolation!r}; valid: linear, bspline")
        if np.any(np.diff(t) <= 0):
            bad = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1
            raise ExcitationError(f"{self.source}: time must increase strictly (sample {bad}: {t[bad]} s)")

    def _interp(self, t, values):
        """Interpolation of ``values`` at ``t`` held inside the span (no extrapolation), by a CasADi
        interpolant (a binary search per evaluation, whatever the number of samples)."""
        held = ca.fmin(ca.fmax(t, self.time[0]), self.time[-1])
        return ca.interpolant("samples", self.interpolation, [np.asarray(self.time, float)],
                              np.asarray(values, float))(held)

    def road(self, t):
        left, right = self._interp(t, self.x_ol), self._interp(t, self.x_or)
        # rates: the slopes of the interpolation, zero outside the span where the input is held
        return left, right, ca.jacobian(left, t), ca.jacobian(right, t)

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


def _road_class(road_class: str) -> str:
    if road_class not in ROAD_CLASSES:
        raise ExcitationError(f"unknown ISO 8608 road class {road_class!r}; valid: {', '.join(ROAD_CLASSES)}")
    return road_class


def road_coherence(road_class: str, n, track: float) -> np.ndarray:
    """Magnitude-squared coherence ``gamma^2(n)`` of the two tracks ``track`` [m] apart at spatial
    frequencies ``n`` [cycles/m] (module docstring)."""
    omega_p, p = ROAD_COHERENCE[_road_class(road_class)]
    return (1 + (2 * math.pi * np.asarray(n, float) * track / omega_p) ** 2) ** -p


def road_profile(road_class: str, length: float, seed: int, track: float,
                 spacing: float = ROAD_SPACING) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance ``x`` [m] and the left and right profiles [m] of an ISO 8608 road of ``road_class``,
    ``length`` [m] long, tracks ``track`` [m] apart, from the random phases of ``seed`` (module
    docstring)."""
    g0 = ROAD_CLASSES[_road_class(road_class)]
    _positive("road length [m]", length, 1e6)
    _positive("track [m]", track, 10.0)
    n_samples = 2 * math.ceil(length / spacing / 2)
    if n_samples * spacing * ROAD_BAND[0] < 1:
        raise ExcitationError(f"road length {length} m is too short: an ISO 8608 road needs at least "
                              f"{1 / ROAD_BAND[0]:.0f} m (one wave of its longest wavelength)")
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


def random_road(road_class: str, speed: float, duration: float, seed: int, track: float) -> "TimeSeries":
    """The ISO 8608 road of :func:`road_profile` driven at ``speed`` [m/s] for ``duration`` [s], as a
    :class:`TimeSeries` (faded in over :data:`ROAD_FADE` s)."""
    _positive("vehicle speed [m/s]", speed, 100.0)
    _positive("road duration [s]", duration, 3600.0)
    length = max(speed * duration, 1 / ROAD_BAND[0]) + ROAD_SPACING
    x, left, right = road_profile(road_class, length, seed, track)
    t = x / speed
    keep = t <= duration + ROAD_SPACING / speed
    fade = np.where(t < ROAD_FADE, (1 - np.cos(math.pi * np.minimum(t / ROAD_FADE, 1.0))) / 2, 1.0)
    t, left, right, fade = t[keep], left[keep], right[keep], fade[keep]
    return TimeSeries(tuple(t), tuple(fade * left), tuple(fade * right), tuple(0 * t),
                      source=f"ISO 8608 class {road_class} road at {speed:g} m/s (seed {seed})",
                      interpolation="bspline")


def cross_spectral_density(x: np.ndarray, y: np.ndarray, spacing: float,
                           segment: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided cross spectral density of ``x`` and ``y`` sampled ``spacing`` apart: Hann-windowed
    segments ``segment`` long, half overlapping (Welch)."""
    m = int(segment / spacing)
    if m > x.size:
        raise ExcitationError(f"the profile ({x.size * spacing:.0f} m) is shorter than one PSD segment ({segment:g} m)")
    window = np.hanning(m)
    starts = range(0, x.size - m + 1, m // 2)
    X = np.array([np.fft.rfft(window * x[i:i + m]) for i in starts])
    Y = np.array([np.fft.rfft(window * y[i:i + m]) for i in starts])
    density = 2 * spacing * np.mean(X * np.conj(Y), axis=0) / np.sum(window**2)
    return np.fft.rfftfreq(m, spacing), density


#: band [cycles/m] and segment length [m] of :func:`road_check`
CHECK_BAND, CHECK_SEGMENT = (0.02, 2.0), 200.0


def road_check(road_class: str, x: np.ndarray, left: np.ndarray, right: np.ndarray, track: float) -> dict:
    """The realised PSD of each track against ISO 8608: ``G_d(n_0)`` and the waviness ``w`` of a
    least-squares line through ``log G_d`` against ``log n`` (Welch, :data:`CHECK_SEGMENT` segments,
    averaged in tenth-decade bins over :data:`CHECK_BAND`), and the realised coherence beside the model's
    at 0.05, 0.1, 0.2 and 0.5 cycles/m."""
    spacing = float(x[1] - x[0])
    out = {"road_class": road_class, "g_d_n0_class_m3": ROAD_CLASSES[_road_class(road_class)],
           "waviness_class": 2.0, "band_cycles_per_m": list(CHECK_BAND), "tracks": {}}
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
    out["coherence"] = [{"n_cycles_per_m": f, "realised": float(np.interp(f, n, coherence)),
                         "model": float(road_coherence(road_class, f, track))} for f in (0.05, 0.1, 0.2, 0.5)]
    return out


def get(name: str, amplitude: float | None = None, frequency: float | None = None,
        phase: str | None = None, speed: float | None = None, seed: int | None = None,
        duration: float | None = None, track: float | None = None) -> Excitation:
    """The excitation ``name`` of ``hpmodel simulate --excitation`` (see :data:`NAMES`).

    ``amplitude`` and ``frequency`` set the harmonic input (defaults 0.01 m, 1 Hz; section
    4.5's amplitude; ``phase`` in or out, default in), the pulse height and ``gamma``, or the
    lateral step's magnitude. A setting the excitation does not use is refused, naming it.
    ``iso8608:CLASS`` takes ``speed`` [m/s] (default 25) and ``seed`` (default 1), and needs the run's
    ``duration`` [s] and the tyre ``track`` [m] (:func:`random_road`).
    """
    uses = {"lateral-step": ("amplitude",), "sine-with-dwell": ("amplitude", "frequency"),
            "bump-in-phase": ("amplitude", "frequency"),
            "bump-out-of-phase": ("amplitude", "frequency"), "harmonic": ("amplitude", "frequency", "phase"),
            "iso8608": ("speed", "seed")}
    given = {k: v for k, v in (("amplitude", amplitude), ("frequency", frequency), ("phase", phase),
                               ("speed", speed), ("seed", seed)) if v is not None}
    kind = name.partition(":")[0]
    unused = [k for k in given if k not in uses.get(kind, given)]
    if unused:
        raise ExcitationError(f"{name} does not use {', '.join(unused)} (--{' --'.join(unused)}); "
                              f"it takes {', '.join(uses.get(name, ())) or 'no settings (the file holds them)'}")
    if name.startswith("csv:"):
        return TimeSeries.from_csv(name[4:])
    if kind == "iso8608":
        if duration is None or track is None:
            raise ExcitationError("an ISO 8608 road needs the run's duration and the tyre track")
        return random_road(_road_class(name.partition(":")[2]), 25.0 if speed is None else speed, duration,
                           1 if seed is None else seed, track)
    if name == "lateral-step":
        return LateralStep(magnitude=3.0 if amplitude is None else amplitude)
    if name == "sine-with-dwell":
        return SineWithDwell(magnitude=3.0 if amplitude is None else amplitude,
                             frequency=0.7 if frequency is None else frequency)
    if name in ("bump-in-phase", "bump-out-of-phase"):
        return RoadPulse(phase="in" if name == "bump-in-phase" else "out",
                         height=0.05 if amplitude is None else amplitude,
                         frequency=1.333 if frequency is None else frequency)
    if name == "harmonic":
        return Harmonic(amplitude=0.01 if amplitude is None else amplitude,
                        frequency=1.0 if frequency is None else frequency, phase=phase or "in")
    raise ExcitationError(f"unknown excitation {name!r}; valid: {', '.join(NAMES)}")
