"""What every section of the reproduction shares: the thesis' assumption set, a check (a thesis value
beside ours), the results the sections gather, and the CSV and figure writers."""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hpmodel import vehicle
from hpmodel.model import MODELS


#: the thesis' assumption set, under which its values are reproduced: oil without a pressure floor,
#: struts without stops, tyres that never leave the road (the section "Physical limits" says where
#: that set leaves physics and gives the physical model's values beside)
THESIS_OIL = {"cavitation": False}
THESIS = vehicle.THESIS


@dataclass
class Check:
    """One thesis value beside ours; ``None`` where our model never reaches the stated event."""

    item: str
    source: str
    thesis: float
    published: float | None
    derived: float | None
    tolerance: float  # on |published - thesis|
    unit: str = ""

    @property
    def ok(self) -> bool:
        return self.published is not None and bool(abs(self.published - self.thesis) <= self.tolerance)

    def as_dict(self) -> dict:
        return {"item": self.item, "source": self.source, "unit": self.unit, "thesis": self.thesis,
                "published": _value(self.published), "derived": _value(self.derived),
                "tolerance": self.tolerance, "reproduced": bool(self.ok)}


def _value(x: float | None) -> float | None:
    return None if x is None else float(x)


def _text(x: float | None) -> str:
    return "never" if x is None else f"{x:.6g}"


def _write_csv(path: Path, header: list[str], rows) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)


def _figure(out: Path, name: str, title: str, xlabel: str, ylabel: str, x, series: dict[str, dict], scale=1e-3):
    """Write ``name``.csv and ``name``.png: one panel per group of series, published solid, derived dashed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    header, columns = [xlabel], [np.asarray(x)]
    entries = max(2 * len(curves) for curves in series.values())
    fig, axes = plt.subplots(1, len(series), figsize=(max(7.5, 5.5 * len(series)), 4 + 0.16 * entries), squeeze=False)
    for ax, (panel, curves) in zip(axes[0], series.items()):
        for label, by_model in curves.items():
            for model, style in (("published", "-"), ("derived", "--")):
                y = np.full(len(x), np.nan) if by_model[model] is None else np.array(
                    [np.nan if v is None else v for v in by_model[model]], dtype=float)   # a failed point is a gap
                ax.plot(x, y * scale, style, label=f"{label} ({model})")
                header.append(f"{panel}: {label} [{model}]")
                columns.append(y)
        ax.set(title=panel, xlabel=xlabel, ylabel=ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)   # below: never on the data
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out / f"{name}.png", dpi=110)
    plt.close(fig)
    rows = [["" if np.isnan(v) else v for v in row] for row in np.column_stack(columns).tolist()]
    _write_csv(out / f"{name}.csv", header, rows)


def _both(fn) -> dict:
    return {m: fn(m) for m in MODELS}


@dataclass
class Results:
    """What the sections of one reproduction gather: checks by group, the figures written, and what later
    sections and the report use (the identifications, chapter 4's runs and curves, its readings, the ride
    comparison, the physical limits), with each section's time [s]."""

    checks: dict = field(default_factory=dict)
    figures: list = field(default_factory=list)
    identified: dict = field(default_factory=dict)
    runs: dict = field(default_factory=dict)
    curves: dict = field(default_factory=dict)
    readings: dict = field(default_factory=dict)
    ride: list = field(default_factory=list)
    design: list = field(default_factory=list)
    limits: list = field(default_factory=list)
    seconds: dict = field(default_factory=dict)
    #: run the heavier studies too (``hpmodel reproduce --full``: every ride-roll front)
    full: bool = False
