"""Ride and roll of each configuration beyond the thesis' bump and step (issue 10).

:func:`compare` runs every configuration, without and with damping valves, on an ISO 8608 road at a
highway speed (:data:`ROAD`: class C at 25 m/s for 10 s, seed 1; the ride filters of ISO 2631-1 in
the state equation) and through a sine-with-dwell of lateral acceleration (:data:`MANOEUVRE`), and
reports the metrics of :func:`hpmodel.metrics.of_run` with the roll gradient, under the physical
model (stops and tyre lift-off on; what the runs reach is in each row's ``limits``), and beside them the
frequency-domain answer on the same road class and speed (:func:`hpmodel.spectral.ride`, ``spectral.*``).
"""

from __future__ import annotations

from collections.abc import Iterable

from hpmodel import analysis, configs, excitation, inputs, metrics, simulation, spectral, valves, vehicle
from hpmodel import model as hm
from hpmodel.params import Parameters

__all__ = ["compare", "ROAD", "VALVES"]

#: the road of :func:`compare`: ISO 8608 class, speed [m/s], duration [s], seed
ROAD = ("C", 25.0, 10.0, 1)
#: the manoeuvre of :func:`compare` and its duration [s]
MANOEUVRE, MANOEUVRE_DURATION = excitation.SineWithDwell(), 5.0
#: the valves compared
VALVES = {"none": None, "damping": valves.DampingValve()}


def compare(
    params: Parameters | None = None,
    names: Iterable[str] = tuple(configs.PRESETS),
    model: str = "derived",
    assumptions: vehicle.Assumptions = vehicle.Assumptions(),
) -> list[dict]:
    """One row per configuration and valve: ``config``, ``valve``, ``success``, ``message``, the road's
    metrics (``road.*``), the manoeuvre's peak roll and load transfer (``manoeuvre.*``), the roll gradient
    and the limits either run reached. A run that fails keeps its row, with its message and no metrics."""
    p = inputs.parameters(params)
    inputs.instance(assumptions, "assumptions", vehicle.Assumptions)
    road_class, speed, duration, seed = ROAD
    road = excitation.random_road(road_class, speed, duration, seed, 2 * p.vehicle.tyre_half_track)
    rows = []
    for name in names:
        for label, valve in VALVES.items():
            row = {"config": name, "valve": label}
            system = vehicle.VehicleSystem(configs.get(name), p, model, valve, assumptions, ride_filters=True)
            runs = {
                "road": simulation.simulate(system, road, duration, 0.01),
                "manoeuvre": simulation.simulate(system, MANOEUVRE, MANOEUVRE_DURATION, 0.01),
            }
            failed = [f"{k}: {r.message}" for k, r in runs.items() if not r.success]
            row.update(
                {
                    "success": not failed,
                    "message": "; ".join(failed) or "completed",
                    "limits": [f"{k}: {w}" for k, r in runs.items() if len(r.time) for w in r.validity["warnings"]],
                }
            )
            if runs["road"].success:
                row.update(
                    {
                        f"road.{k}": v
                        for k, v in metrics.of_run(runs["road"].dense_time, runs["road"].dense_series, p).items()
                    }
                )
            if runs["manoeuvre"].success:
                m = metrics.of_run(runs["manoeuvre"].dense_time, runs["manoeuvre"].dense_series, p)
                row.update(
                    {
                        "manoeuvre.peak_roll_rad": m["peak_roll_rad"],
                        "manoeuvre.peak_load_transfer_ratio": m["peak_load_transfer_ratio"],
                    }
                )
            row["roll_gradient_rad_per_m_per_s2"] = analysis.roll_gradient(system)
            try:  # the frequency-domain answer on the same road class and speed (hpmodel.spectral)
                answer = spectral.ride(system, road_class, speed)
                row.update({f"spectral.{k}": v for k, v in answer.metrics.items()})
            except (spectral.SpectralError, hm.ModelError) as err:  # one failed answer keeps the row, saying why
                row["spectral.message"] = str(err)
            rows.append(row)
    return rows
