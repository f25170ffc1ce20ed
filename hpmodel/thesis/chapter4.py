"""Chapter 4's runs and how their values are read (section 4.3, Figs 4.3-4.9).

The excitations of eqs 4.1-4.3 (the 3 m/s^2 rounded lateral step and the in- and out-of-phase
bumps at 8 m/s), the valves of panels (a), (b), (c), and the measures section 4.3 states: peak
sprung roll, the second positive and the negative sprung acceleration peaks, peak roll
acceleration, and the roll frequency in each way the text may read it. :mod:`hpmodel.reproduce`
sets them beside the thesis' values; :func:`hpmodel.identification.identify_chapter4` fits the
readings the chapter leaves unstated to them.
"""

from __future__ import annotations

import numpy as np

from hpmodel import analysis, configs, excitation, signals, simulation, valves, vehicle
from hpmodel.params import Parameters

__all__ = ["EXCITATIONS", "frequencies", "FREQUENCY_READINGS", "GRID", "measure", "run", "VALVES"]

#: duration and output step of the runs [s]
DURATION, STEP = 5.0, 0.005
EXCITATIONS = {
    "lateral": excitation.LateralStep(),
    "in": excitation.RoadPulse("in"),
    "out": excitation.RoadPulse("out"),
}
#: output times of the runs [s]
GRID = np.arange(0.0, DURATION + STEP / 2, STEP)
#: the valves of Figs 4.3-4.9 (a), (b), (c)
VALVES = {"none": None, "damping": valves.DampingValve(), "interconnection": valves.InterconnectionValve()}


def run(
    p: Parameters,
    name: str,
    model: str,
    valve: str,
    kind: str,
    assumptions: vehicle.Assumptions = vehicle.THESIS,
    source: excitation.Excitation | None = None,
) -> simulation.Result | None:
    """One run of configuration ``name`` under excitation ``kind`` (or ``source`` in its place), or None
    if the model cannot be integrated (the report says why)."""
    system = vehicle.VehicleSystem(configs.get(name), p, model, VALVES[valve], assumptions)
    result = simulation.simulate(system, source or EXCITATIONS[kind], DURATION, STEP)
    return result if result.success else None


def _extrema(y: np.ndarray) -> list[int]:
    """Indices of the local extrema of ``y`` larger than 10 % of its largest magnitude, in time order."""
    d = np.diff(y)
    idx = np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:])) + 1
    return [int(i) for i in idx if abs(y[i]) > 0.1 * np.max(np.abs(y))]


def _second_positive_peak(r: simulation.Result) -> float | None:
    peaks = [i for i in _extrema(r["xdd_s"]) if r["xdd_s"][i] > 0]
    return float(r["xdd_s"][peaks[1]]) if len(peaks) > 1 else None


def _negative_peak(r: simulation.Result) -> float:
    window = (r.time > 0.6) & (r.time < 1.1)
    return float(-np.min(r["xdd_s"][window]))


def measure(r: simulation.Result | None, quantity: str) -> float | None:
    """Section 4.3's ``quantity`` of run ``r`` (None for a failed run): ``peak_roll_rad`` (largest
    ``|theta_s|``, from the dense evaluation, refined between samples), ``second_acceleration_peak``,
    ``negative_acceleration_peak`` (near 0.87 s), ``peak_roll_acceleration``."""
    if r is None:
        return None
    return {
        "peak_roll_rad": lambda: abs(signals.peak(r.dense_time, r.dense_series["theta_s"])[0]),
        "second_acceleration_peak": lambda: _second_positive_peak(r),
        "negative_acceleration_peak": lambda: _negative_peak(r),
        "peak_roll_acceleration": lambda: float(np.max(np.abs(r["thetadd_s"]))),
    }[quantity]()


#: how section 4.3.1's roll frequency may be read (:func:`frequencies`), with the report's label
FREQUENCY_READINGS = (
    ("rest", "linearised"),
    ("deflected", "linearised at the 3 m/s^2 roll"),
    ("response", "step response"),
)


def frequencies(
    p: Parameters,
    name: str,
    model: str,
    assumptions: vehicle.Assumptions,
    step_run: simulation.Result | None,
    lateral: float | None = None,
) -> dict[str, float | None]:
    """Roll frequency [Hz] as section 4.3.1 may read it: ``rest``, the linearisation at rest; ``deflected``,
    the linearisation about the body rolled by the step's steady ``lateral`` acceleration (default
    3 m/s^2); ``response``, the dominant frequency of the step response ``step_run`` itself (zero
    crossings, :func:`hpmodel.signals.dominant_frequency`; None where the run failed)."""
    system = vehicle.VehicleSystem(configs.get(name), p, model, assumptions=assumptions)
    step = EXCITATIONS["lateral"].magnitude if lateral is None else lateral
    try:
        deflected = analysis.roll_frequency(
            system, tuple(analysis.static_state(system, lateral=step)), (0.0, 0.0, 0.0, 0.0, step)
        )
    except (RuntimeError, ValueError):
        deflected = None
    response = (
        None if step_run is None else signals.dominant_frequency(step_run.dense_time, step_run.dense_series["theta_s"])
    )
    return {"rest": analysis.roll_frequency(system), "deflected": deflected, "response": response}
