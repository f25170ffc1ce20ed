"""Results of time-domain runs: one run (:class:`Result`) and many designs over one grid (:class:`Sweep`), each
with how it ended, its validity block and its summaries."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from hpmodel import files, signals, validity
from hpmodel.simulation import vectorised
from hpmodel.simulation.errors import SimulationError

__all__ = ["RESPONSES", "Result", "summary_row", "Sweep", "write_summaries"]


class Result:
    """Named time series of one simulation and how it ended.

    ``series`` maps names to arrays over ``time``: the states of the system (coordinates and rates
    of :data:`hpmodel.vehicle.STATES`, with compressible struts also their pressures and pistons),
    accelerations ``xdd_s``, ``thetadd_s``, ``xdd_u``, ``thetadd_u``, strut compressions and
    velocities ``x_l``, ``x_r``, ``v_l``, ``v_r``, side forces ``F_l``, ``F_r``, tyre forces
    ``F_tl``, ``F_tr`` and loads, stop forces, gas volumes ``V_4l``, ``V_4r`` (and oil volumes
    ``V_1l`` ... ``V_3r``), absolute chamber pressures ``P_1l`` ... ``P_3r``, the energy and the
    inputs ``x_ol``, ``x_or``, ``a_y``, all on the output grid. The run itself is kept on a denser
    grid (``dense_time``): :meth:`summary` and :attr:`validity` come from it, so that they do not
    depend on the output step. The other series are evaluated from the states, in one vectorised
    call, when first asked for.
    """

    def __init__(
        self,
        time,
        states: dict[str, np.ndarray],
        success: bool,
        message: str,
        info: dict,
        rows=None,
        limits=None,
        output=None,
    ):
        self.dense_time, self._dense_states = np.asarray(time), states
        self.success, self.message, self.info = success, message, info
        self._output = np.arange(len(self.dense_time)) if output is None else np.asarray(output, dtype=int)
        self._rows, self._dense_series, self._limits = rows, None, limits
        self.time = self.dense_time[self._output]
        self.states = {k: v[self._output] for k, v in states.items()}

    @property
    def dense_series(self) -> dict[str, np.ndarray]:
        """Every series on the dense grid (:attr:`dense_time`); refused if not finite."""
        if self._dense_series is None:
            series = {**self._dense_states, **(self._rows() if self._rows and len(self.dense_time) else {})}
            bad = [k for k, v in series.items() if not np.all(np.isfinite(v))]
            if bad:
                first = int(np.flatnonzero(~np.isfinite(series[bad[0]]))[0])
                raise SimulationError(
                    f"{', '.join(bad)} not finite from t = {self.dense_time[first]:.6g} s: "
                    "the model left its domain there"
                )
            self._dense_series = series
        return self._dense_series

    @property
    def series(self) -> dict[str, np.ndarray]:
        """Every series on the output grid (:attr:`time`)."""
        return {k: v[self._output] for k, v in self.dense_series.items()}

    @property
    def validity(self) -> dict:
        """Where the run left physics (:func:`hpmodel.validity.time_domain`, on the dense grid): chamber
        pressures against the vapour pressure, stop contacts or strokes past the stops, tyres off the road."""
        return validity.time_domain(self.dense_time, self.dense_series, *self._limits)

    def __getitem__(self, name: str) -> np.ndarray:
        if name in self.states:
            return self.states[name]
        try:
            return self.dense_series[name][self._output]
        except KeyError:
            raise KeyError(f"no series {name!r}; valid: {', '.join(self.dense_series)}") from None

    def to_csv(self, path: str | Path) -> Path:
        """Write ``t`` and every series, one row per output time (atomically: a failed write leaves no
        partial file)."""
        series = self.series
        names, columns = list(series), np.column_stack([self.time] + list(series.values()))

        def write(fh):
            w = csv.writer(fh)
            w.writerow(["t"] + names)
            w.writerows(columns.tolist())

        return files.atomic_write(path, write)

    def to_parquet(self, path: str | Path) -> Path:
        """Write a Parquet file (needs pyarrow: ``hpmodel[parquet]``), atomically."""
        return files.write_table(path, {"t": self.time, **self.series})

    def summary(self) -> dict:
        """Signed and magnitude peaks (with their times), RMS, the 2 % settling time and the dominant
        frequency (:func:`dominant_frequency`) of the main responses, from the dense evaluation, each
        field named with its unit; and the status."""
        out = {"success": self.success, "message": self.message, **self.info, "responses": {}}
        if not len(self.time):
            return out
        if self._limits is not None:
            out["validity"] = self.validity
        t = self.dense_time
        for name, unit in RESPONSES.items():
            if name not in self.dense_series:  # the other vehicle model's coordinates
                continue
            y = self.dense_series[name]
            peak, when = signals.peak(t, y)
            rms = float(np.sqrt(signals.trapezoid(y**2, t) / (t[-1] - t[0]))) if len(t) > 1 else float(abs(y[0]))
            settle = signals.settling_time(t, y)
            out["responses"][name] = {
                f"peak_signed_{unit}": peak,
                f"peak_magnitude_{unit}": abs(peak),
                "peak_time_s": when,
                f"rms_{unit}": rms,
                "settling_time_s": settle,
                "dominant_frequency_hz": signals.dominant_frequency(t, y),
            }
        return out


#: the responses of :meth:`Result.summary`, with the unit word used in their field names
RESPONSES = {
    "theta_s": "rad",
    "thetad_s": "rad_per_s",
    "thetadd_s": "rad_per_s2",
    "x_s": "m",
    "xdd_s": "m_per_s2",
    "theta_u": "rad",
    "x_u": "m",
    "phi_s": "rad",
    "phidd_s": "rad_per_s2",
}


class Sweep:
    """Many designs over one output grid (:func:`sweep`), each with its own ``success`` and message.

    ``states[name]`` has one row per design over :attr:`time` as a masked array: the samples a
    failed design did not reach (or reached past the model's range) are masked, never NaN.
    ``designs`` holds the swept values, one row per design; ``success[i]`` and ``messages[i]`` say
    how design ``i`` ended. :meth:`series` gives every output series of one design, :meth:`validity`
    its validity block, :meth:`peak` the largest magnitude of a series per design (from the dense
    evaluation, over what each design reached). ``jit``: whether the right-hand side was compiled
    ("off", "compiled" or "not compiled: ...", :func:`sweep`).
    """

    #: the states whose peaks :meth:`summaries` reports, with the unit words of their field names
    PEAKS = {"theta_s": "rad", "thetad_s": "rad_per_s", "x_s": "m", "xd_s": "m_per_s", "theta_u": "rad"}

    def __init__(self, time, names, designs, X, Z, outputs, limits, output, reached, messages, swept=(), jit="off"):
        self.dense_time, self.names, self.designs, self.swept, self.jit = time, names, designs, tuple(swept), jit
        self._X, self._Z, self._outputs, self._limits = X, Z, outputs, limits
        self._output, self.reached = output, np.asarray(reached)
        self.messages = list(messages)
        self.success = np.array([m == "completed" for m in self.messages])
        self.time = time[output]
        mask = self._output[None, :] >= self.reached[:, None]
        self.states = {name: np.ma.masked_array(np.nan_to_num(X[:, i, output]), mask) for i, name in enumerate(names)}

    def dense_series(self, design: int) -> dict[str, np.ndarray]:
        """Every series of design ``design`` on the dense grid, up to where it got."""
        function, names = self._outputs
        n = int(self.reached[design])
        X = self._X[design][:, :n].T
        Z = self._Z[design][:, :n].T if self._Z is not None else np.zeros((n, 0))
        rows = vectorised.rows(function, names, self.dense_time[:n], X, Z, self.designs[design])
        return {**dict(zip(self.names, X.T)), **rows}

    def series(self, design: int) -> dict[str, np.ndarray]:
        """Every output series of design ``design`` on the output grid, up to where it got."""
        keep = self._output[self._output < self.reached[design]]
        return {k: v[keep] for k, v in self.dense_series(design).items()}

    def validity(self, design: int) -> dict:
        """Validity block (:func:`hpmodel.validity.time_domain`) of design number ``design``."""
        return validity.time_domain(
            self.dense_time[: int(self.reached[design])], self.dense_series(design), *self._limits
        )

    def peak(self, name: str) -> np.ndarray:
        """Largest magnitude of state ``name`` over what each design reached (dense evaluation)."""
        i = self.names.index(name)
        return np.array(
            [
                abs(signals.peak(self.dense_time[:n], self._X[d, i, :n])[0]) if n else 0.0
                for d, n in enumerate(self.reached)
            ]
        )

    def summaries(self) -> list[dict]:
        """One row per design: its swept values, ``success``, ``message``, the peak magnitudes of
        :attr:`PEAKS`, and from its validity block the lowest absolute chamber pressure, the time spent
        cavitating and with a tyre off the road, the number of physical limits reached and their warnings."""
        peaks = {k: self.peak(k) for k in self.PEAKS if k in self.names}
        return [
            summary_row(
                dict(zip(self.swept, self.designs[d])),
                self.messages[d],
                {k: peaks[k][d] for k in peaks},
                self.validity(d),
            )
            for d in range(len(self.designs))
        ]

    def write_summaries(self, path: str | Path, rows: list[dict] | None = None) -> Path:
        """:meth:`summaries` (or ``rows``) as a table (:func:`write_summaries`)."""
        return write_summaries(path, self.summaries() if rows is None else rows)

    def write_series(self, path: str | Path) -> Path:
        """Every design's states on the output grid as one long table (``design``, the swept values, ``t``,
        the states), up to where each design got, in the format the path's extension names (:func:`write_table`)."""
        keep = [np.flatnonzero(self._output < n) for n in self.reached]
        columns = {"design": np.concatenate([np.full(len(k), d) for d, k in enumerate(keep)]).astype(int)}
        for j, name in enumerate(self.swept):
            columns[name] = np.concatenate([np.full(len(k), self.designs[d, j]) for d, k in enumerate(keep)])
        columns["t"] = np.concatenate([self.dense_time[self._output[k]] for k in keep])
        for i, name in enumerate(self.names):
            columns[name] = np.concatenate([self._X[d, i, self._output[k]] for d, k in enumerate(keep)])
        return files.write_table(path, columns)


def summary_row(values: dict, message: str, peaks: dict | None = None, block: dict | None = None) -> dict:
    """One design's row of :meth:`Sweep.summaries`: its swept ``values``, ``success`` (``message`` is
    "completed"), the peak magnitudes of :attr:`Sweep.PEAKS` (``peaks``) and, from its validity
    ``block``, the lowest absolute chamber pressure, the time spent cavitating and with a tyre off the
    road, the number of physical limits reached and their warnings; None where a design has none (a
    chunk that never ran)."""
    block = block or {"min_pressure_pa": {}, "cavitation_s": None, "tyre_lift_off_s": None, "warnings": []}
    pressures = block["min_pressure_pa"]
    return {
        **{k: float(v) for k, v in values.items()},
        "success": message == "completed",
        "message": message,
        **{
            f"peak_magnitude_{k}_{u}": None if peaks is None or k not in peaks else float(peaks[k])
            for k, u in Sweep.PEAKS.items()
        },
        "min_pressure_pa": min(pressures.values(), key=lambda m: m["pa"])["pa"] if pressures else None,
        "cavitation_s": block["cavitation_s"],
        "tyre_lift_off_s": block["tyre_lift_off_s"],
        "limits_reached": len(block["warnings"]),
        "warnings": block["warnings"],
    }


def write_summaries(path: str | Path, rows: list[dict]) -> Path:
    """Summary rows (:func:`summary_row`) as a table, one row per design, in the format the path's extension
    names (:func:`write_table`: CSV, JSON or Parquet); atomically."""
    columns = {k: [("; ".join(r[k]) if k == "warnings" else r[k]) for r in rows] for k in rows[0]} if rows else {}
    return files.write_table(path, columns)
