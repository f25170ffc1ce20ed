"""Displacement transmissibility of the roll-plane vehicle (section 4.5, Figs 4.10-4.15, Tables 4.1-4.4).

Harmonic road input ``X_e sin(2 pi f t)`` under both tyres, in phase (vertical mode) or out of
phase (roll mode), with ``X_e = 0.01 m``; section 4.5's transmissibilities are the amplitudes of
the steady response's fundamental over ``X_e``:

* vertical: ``Z_xs = X_s / X_e``, ``Z_xu = X_u / X_e``;
* roll: ``Z_theta_s = T theta_s / X_e``, ``Z_theta_u = T theta_u / X_e`` with the suspension track
  ``T = 2 L_s``.

Two methods find the steady state (``method``):

* ``"periodic"`` (default): the periodic orbit itself, by Fourier collocation (harmonic balance,
  :mod:`hpmodel.periodic`), from the linearised steady state (scaled down to strokes of
  ``START_STROKE``) with continuation in frequency. ``residual`` is the orbit's periodicity error
  (largest scaled residual), ``harmonics`` the harmonics it needed and ``floquet_exponent_per_s`` its
  largest Floquet exponent; ``settled`` says that Newton converged and the harmonics resolve the orbit
  (:data:`hpmodel.periodic.TAIL_TOLERANCE`). A frequency whose orbit is not found, or is unstable (a
  positive exponent: no motion settles on it, as in the published IC-IIa), is computed by the time
  march instead, its row saying why; so is every frequency of compressible struts
  (:data:`hpmodel.periodic.COMPRESSIBLE`).
* ``"march"``: the nonlinear model integrated for ``DURATION`` (every frequency in one CasADi ``map``
  call, :func:`hpmodel.simulation.sweep`) from the linearised steady state at ``t = 0`` (so that lightly
  damped modes do not leave a start transient in the window; a DAE, with damping valves, starts from
  rest, since its valve drops would have to start consistent), the fundamental fitted over the last
  ``WINDOW`` seconds; ``settled`` says whether its amplitude over the two halves of the window agrees
  to 2 % (``residual``: their relative difference). The reference the periodic orbits are tested
  against.

Each row also says whether the steady state is physical (over one period, or the march's window:
:func:`hpmodel.validity.time_domain`): its lowest absolute chamber pressure ``min_pressure_pa``,
``cavitation_s``, ``stop_contacts`` and ``tyre_lift_off_s``; :func:`validity` gathers them for a curve.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from hpmodel import analysis, excitation, inputs, periodic, simulation
from hpmodel import validity as hvalid
from hpmodel import vehicle as hv
from hpmodel.simulation import vectorised

__all__ = [
    "FREQUENCIES",
    "linear_frequency_response",
    "linear_transmissibility",
    "MARCH_MAX_STEPS",
    "METHODS",
    "MODES",
    "peak_frequency",
    "START_STROKE",
    "transmissibility",
    "TransmissibilityError",
    "UNSPRUNG_RESONANCE_HZ",
    "validity",
    "VALIDITY_POINTS",
]

MODES = {"vertical": ("in", "x_s", "x_u"), "roll": ("out", "theta_s", "theta_u")}
METHODS = ("periodic", "march")
#: points per period at which a periodic orbit is judged physical (its trigonometric interpolant)
VALIDITY_POINTS = 257
#: largest strut stroke [m] of the linear start: near resonance a lightly damped linearisation
#: predicts strokes the gas spring cannot make, so the start is scaled down to this
START_STROKE = 0.03
#: duration and steady-state window [s], output step [s]
DURATION, WINDOW, STEP = 10.0, 4.0, 0.004
#: internal solver steps allowed per output step of the time march: a steady state takes at most ~40
#: (IDAS with damping valves at 15 Hz); a diverging run (the published IC-IIa) failed in its first
#: output step after 0.14 s per frequency at the default 100,000 (:data:`hpmodel.simulation.MAX_STEPS`)
MARCH_MAX_STEPS = 5000
#: lower end [Hz] of the band in which :func:`peak_frequency` looks for the unsprung resonance: above
#: the body modes of the bus (0.6-1.5 Hz) and below its unsprung modes (3-13 Hz, Tables 4.2, 4.4)
UNSPRUNG_RESONANCE_HZ = 2.0
#: the frequencies of section 4.5's figures [Hz]: 0.1 Hz apart up to 2 Hz, where the body modes
#: lie (the roll resonances below the figures' 1 Hz start), 0.5 Hz apart above
FREQUENCIES = np.concatenate([np.arange(0.5, 1.95, 0.1), np.arange(2.0, 15.01, 0.5)])


class TransmissibilityError(ValueError):
    """Frequencies or a mode that cannot be evaluated."""


def _fundamental(time: np.ndarray, y: np.ndarray, frequency: float) -> float:
    """Amplitude of the component of ``y`` at ``frequency`` (least squares with an offset)."""
    w = 2 * math.pi * frequency
    basis = np.column_stack([np.sin(w * time), np.cos(w * time), np.ones_like(time)])
    (a, b, _), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(math.hypot(a, b))


def transmissibility(
    system: hv.VehicleSystem,
    frequencies: ArrayLike,
    mode: str = "vertical",
    amplitude: float = 0.01,
    threads: int = 2,
    method: str = "periodic",
    scheduler: str | None = None,
) -> list[dict]:
    """Sprung and unsprung transmissibility at each frequency [Hz] by ``method`` (module docstring);
    the time march's frequencies on Dask workers with ``scheduler`` (:func:`hpmodel.simulation.sweep`).

    Returns rows with ``frequency_hz``, ``sprung``, ``unsprung``, ``method``, ``settled``,
    ``residual``, ``harmonics``, ``success`` and ``message``: a frequency whose run failed keeps its
    row, with ``None`` magnitudes and the reason, and never takes the others with it.
    """
    inputs.instance(system, "system", hv.VehicleSystem, TransmissibilityError, "vehicle.VehicleSystem(...)")
    inputs.choice(mode, "mode", tuple(MODES), TransmissibilityError)
    inputs.choice(method, "method", METHODS, TransmissibilityError)
    inputs.number(amplitude, "amplitude", TransmissibilityError, low=0.0, high=1.0, low_open=True, unit="m")
    inputs.integer(threads, "threads", TransmissibilityError, low=1, high=64)
    f = inputs.numbers(frequencies, "frequencies", TransmissibilityError, unit="Hz", scalar=True)
    march = method == "march"
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f > 50) or np.any(f < 2 / WINDOW if march else f <= 0):
        valid = f"[{2 / WINDOW}, 50] Hz (two periods in the {WINDOW:g} s window)" if march else "(0, 50] Hz"
        raise TransmissibilityError(f"frequencies {f.tolist()} are out of range: valid range is {valid}")
    if march or system.compressible:
        rows = _march(system, f, mode, amplitude, threads, scheduler)
        if not march:
            for row in rows:
                row["message"] = f"time march: {row['message']} ({periodic.COMPRESSIBLE})"
        return rows
    rows = _periodic(system, f, mode, amplitude, threads)
    failed = [i for i, r in enumerate(rows) if not r["success"]]
    if failed and np.all(f[failed] >= 2 / WINDOW):  # the time march where no orbit was found
        for i, row in zip(failed, _march(system, f[failed], mode, amplitude, threads, scheduler)):
            row["message"] = f"time march: {row['message']} (no periodic steady state: {rows[i]['message']})"
            rows[i] = row
    return rows


def _rows(system: hv.VehicleSystem, frequency: float, z: dict, time, series: dict, **how) -> dict:
    """One row: magnitudes ``z``, how they were found, and the validity of the steady state's ``series``."""
    block = hvalid.time_domain(time, series, system.params, system.assumptions)
    return {
        "frequency_hz": float(frequency),
        "sprung": z["sprung"],
        "unsprung": z["unsprung"],
        **how,
        "min_pressure_pa": min(m["pa"] for m in block["min_pressure_pa"].values()),
        "cavitation_s": block["cavitation_s"],
        "stop_contacts": block.get("stop_contacts", {}).get("count", 0),
        "tyre_lift_off_s": block["tyre_lift_off_s"],
    }


def _failed(frequency: float, method: str, message: str) -> dict:
    return {
        "frequency_hz": float(frequency),
        "sprung": None,
        "unsprung": None,
        "method": method,
        "settled": False,
        "residual": None,
        "harmonics": None,
        "floquet_exponent_per_s": None,
        "success": False,
        "message": message,
        "min_pressure_pa": None,
        "cavitation_s": None,
        "stop_contacts": None,
        "tyre_lift_off_s": None,
    }


def _periodic(system: hv.VehicleSystem, f: np.ndarray, mode: str, amplitude: float, threads: int) -> list[dict]:
    """Rows from the periodic orbits (:func:`hpmodel.periodic.steady_states`)."""
    phase, sprung, unsprung = MODES[mode]
    source = excitation.SweptHarmonic(amplitude, float(f.max()), phase)
    start = _linear_start(system, source, f, amplitude, phase, 2 * periodic.HARMONICS + 1)
    orbits = periodic.steady_states(system, source, f, start, threads=threads)
    scale = (2 * system.params.vehicle.strut_half_track if mode == "roll" else 1.0) / amplitude
    functions = system.functions(source)
    rows = []
    for orbit in orbits:
        if not orbit.success or not orbit.stable:
            why = (
                orbit.message
                if not orbit.success
                else f"the periodic orbit is unstable (Floquet exponent {orbit.floquet:+.3g} 1/s): "
                "no steady state attracts it"
            )
            rows.append(_failed(orbit.frequency_hz, "periodic", why))
            continue
        time, X, Z = orbit.resampled(VALIDITY_POINTS)
        P = np.r_[system.free_values, orbit.frequency_hz]
        series = {
            **dict(zip(system.states, X.T)),
            **vectorised.rows(functions.outputs, functions.output_names, time, X, Z, P),
        }
        z = {
            k: scale * orbit.amplitude(system.states.index(name))
            for k, name in (("sprung", sprung), ("unsprung", unsprung))
        }
        rows.append(
            _rows(
                system,
                orbit.frequency_hz,
                z,
                time,
                series,
                method="periodic",
                settled=orbit.tail <= periodic.TAIL_TOLERANCE,
                residual=orbit.residual,
                harmonics=orbit.harmonics,
                floquet_exponent_per_s=orbit.floquet,
                success=True,
                message=orbit.message,
            )
        )
    return rows


def _march(
    system: hv.VehicleSystem, f: np.ndarray, mode: str, amplitude: float, threads: int, scheduler: str | None = None
) -> list[dict]:
    """Rows from the time march (module docstring)."""
    phase, sprung, unsprung = MODES[mode]
    source = excitation.SweptHarmonic(amplitude, float(f.max()), phase)
    start = None if system.algebraic else _linear_start(system, source, f, amplitude, phase)[:, 0]
    run = simulation.sweep(
        system,
        source,
        DURATION,
        {},
        STEP,
        threads,
        excitation_values=f,
        start=start,
        scheduler=scheduler,
        chunk=1 if scheduler else None,
        max_steps=MARCH_MAX_STEPS,
    )
    scale = 2 * system.params.vehicle.strut_half_track if mode == "roll" else 1.0
    window = run.time >= DURATION - WINDOW
    half = run.time >= DURATION - WINDOW / 2
    rows = []
    for i, fi in enumerate(f):
        if not run.success[i]:
            rows.append(_failed(fi, "march", run.messages[i]))
            continue
        z, change = {}, 0.0
        for key, name in (("sprung", sprung), ("unsprung", unsprung)):
            y = run.states[name][i].data
            z[key] = scale * _fundamental(run.time[window], y[window], fi) / amplitude
            late = scale * _fundamental(run.time[half], y[half], fi) / amplitude
            change = max(change, abs(late - z[key]) / max(z[key], 1e-12))
        series = {k: y[window] for k, y in run.series(i).items()}
        rows.append(
            _rows(
                system,
                fi,
                z,
                run.time[window],
                series,
                method="march",
                settled=bool(change <= 0.02),
                residual=float(change),
                harmonics=None,
                floquet_exponent_per_s=None,
                success=True,
                message="completed",
            )
        )
    return rows


def validity(rows: list[dict]) -> dict:
    """Validity of a transmissibility curve: the frequencies whose steady state cavitates, meets the
    stops or lifts a tyre, with one warning per limit reached."""
    good = [r for r in rows if r["success"]]
    block = {
        "min_pressure_pa": min((r["min_pressure_pa"] for r in good), default=None),
        "failed_frequencies_hz": [r["frequency_hz"] for r in rows if not r["success"]],
        "warnings": [],
    }
    if block["failed_frequencies_hz"]:
        block["warnings"].append(
            f"{len(block['failed_frequencies_hz'])} of {len(rows)} frequencies failed "
            f"({next(r['message'] for r in rows if not r['success'])})"
        )
    rows = good
    for key, what in (
        ("cavitation_s", "a chamber reaches the vapour pressure"),
        ("stop_contacts", "a strut meets its end stops"),
        ("tyre_lift_off_s", "a tyre leaves the road"),
    ):
        at = [r["frequency_hz"] for r in rows if r[key] > 0]
        block[key.removesuffix("_s") + "_frequencies_hz"] = at
        if at:
            block["warnings"].append(
                f"{what} in the steady state at {len(at)} of {len(rows)} frequencies "
                f"({', '.join(f'{f:.3g}' for f in at[:6])}{' ...' if len(at) > 6 else ''} Hz)"
            )
    return block


def _road(mode_or_phase: str, w: np.ndarray) -> np.ndarray:
    """The input vector ``u = (x_ol, x_or, x_ol', x_or', a_y)`` of a unit road sine at ``w`` [rad/s],
    in phase or out of phase: one column per frequency."""
    sign = 1.0 if mode_or_phase == "in" else -1.0
    one = np.ones_like(w)
    return np.array([one, sign * one, 1j * w, sign * 1j * w, 0 * w], dtype=complex)


def linear_frequency_response(system: hv.VehicleSystem, frequencies: ArrayLike, mode: str = "vertical") -> dict:
    """Frequency response of the linearised system to a unit road sine (in phase for ``vertical``,
    out of phase for ``roll``) at every frequency [Hz], from one eigendecomposition of the state matrix:
    ``H(jw) = V diag(1 / (jw - lambda)) V^-1 B u``. Returns ``{"frequency_hz", "states"}`` with one complex
    row per state (order of :attr:`VehicleSystem.states`) and one column per frequency."""
    inputs.instance(system, "system", hv.VehicleSystem, TransmissibilityError, "vehicle.VehicleSystem(...)")
    inputs.choice(mode, "mode", tuple(MODES), TransmissibilityError)
    f = inputs.numbers(
        frequencies, "frequencies", TransmissibilityError, low=0.0, low_open=True, unit="Hz", scalar=True
    )
    lin = analysis.linearise(system)
    lam, vectors = np.linalg.eig(lin.A)
    w = 2 * math.pi * f
    u = lin.B @ _road(MODES[mode][0], w)
    if np.linalg.cond(vectors) > 1e10:  # (nearly) defective: no modal basis, one solve per frequency
        n = lin.A.shape[0]
        states = np.column_stack([np.linalg.solve(1j * wi * np.eye(n) - lin.A, u[:, i]) for i, wi in enumerate(w)])
    else:
        states = vectors @ (np.linalg.solve(vectors, u) / (1j * w[None, :] - lam[:, None]))
    return {"frequency_hz": f, "states": states}


def linear_transmissibility(system: hv.VehicleSystem, frequencies: ArrayLike, mode: str = "vertical") -> list[dict]:
    """Rows like :func:`transmissibility`'s from the linearised system (small amplitude): ``sprung`` and
    ``unsprung`` magnitudes with the same definitions (roll: ``T theta / X_e``, ``T = 2 L_s``)."""
    response = linear_frequency_response(system, frequencies, mode)
    _, sprung, unsprung = MODES[mode]
    scale = 2 * system.params.vehicle.strut_half_track if mode == "roll" else 1.0
    states = list(system.states)
    h = {
        k: scale * np.abs(response["states"][states.index(name)])
        for k, name in (("sprung", sprung), ("unsprung", unsprung))
    }
    return [
        {
            "frequency_hz": float(fi),
            "sprung": float(h["sprung"][i]),
            "unsprung": float(h["unsprung"][i]),
            "settled": True,
            "success": True,
            "message": "linearised",
        }
        for i, fi in enumerate(response["frequency_hz"])
    ]


def _linear_start(
    system: hv.VehicleSystem,
    source: excitation.Excitation,
    frequencies: np.ndarray,
    amplitude: float,
    phase: str,
    points: int = 1,
) -> np.ndarray:
    """States of the linearised system's steady response to ``X_e sin(2 pi f t)`` at ``points``
    equally spaced times of each period from ``t = 0``: ``Im(H(j w) U e^(j w t)) X_e``
    (:func:`linear_frequency_response`), shape (frequencies, points, states), scaled down to strokes
    of :data:`START_STROKE`."""
    mode = "vertical" if phase == "in" else "roll"
    response = linear_frequency_response(system, frequencies, mode)["states"].T * amplitude  # (F, n)
    turn = np.exp(2j * math.pi * np.arange(points) / points)
    x = (response[:, None, :] * turn[None, :, None]).imag  # (F, N, n)
    functions = system.functions(source)
    # the strut compressions are affine in the states: their rows of the volumes map
    strokes = functions.volumes[1][[functions.volume_names.index(k) for k in ("x_l", "x_r")]]
    stroke = np.max(np.abs(x @ strokes.T), axis=(1, 2))
    factor = np.where(stroke > 0, np.minimum(1.0, START_STROKE / np.where(stroke > 0, stroke, 1.0)), 1.0)
    return x * factor[:, None, None] + system.equilibrium


def peak_frequency(rows: list[dict], body: str, lowest: float | None = None) -> float | None:
    """Frequency [Hz] of the resonance of ``body`` ("sprung" or "unsprung") among the frequencies that
    succeeded, refined by a parabola through the largest value and its neighbours.

    ``sprung``: the largest transmissibility. ``unsprung``: the unsprung mass' own resonance, as
    Tables 4.2 and 4.4 read it (3-13 Hz, where the unsprung curve is not largest: it follows the body
    at its modes): the largest local maximum at or above ``lowest`` (default
    :data:`UNSPRUNG_RESONANCE_HZ`, above every body mode). None if no frequency succeeded or no local
    maximum lies in the band.
    """
    if lowest is None:
        lowest = UNSPRUNG_RESONANCE_HZ if body == "unsprung" else 0.0
    rows = [r for r in rows if r["success"]]
    f = np.array([r["frequency_hz"] for r in rows])
    z = np.array([r[body] for r in rows])
    if lowest > 0:
        peaks = [k for k in range(1, len(z) - 1) if z[k] > z[k - 1] and z[k] >= z[k + 1] and f[k] >= lowest]
        if not peaks:
            return None
        i = max(peaks, key=lambda k: z[k])
    elif rows:
        i = int(np.argmax(z))
    else:
        return None
    if 0 < i < len(z) - 1:
        a, b, _ = np.polyfit(f[i - 1 : i + 2], z[i - 1 : i + 2], 2)
        if a < 0:
            return float(-b / (2 * a))
    return float(f[i])
