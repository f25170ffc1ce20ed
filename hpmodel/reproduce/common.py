"""What every section of the reproduction shares: the thesis' assumption set, a check (a thesis value
beside ours), the results the sections gather, and the CSV and figure writers."""
from __future__ import annotations

import contextlib
import csv
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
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
    """Write ``name``.csv and ``name``.png: one panel per group of series, published solid, derived dashed.
    The PNG is drawn by :func:`_draw`, in the drawing process where :func:`drawing` opened one."""
    header, columns, panels = [xlabel], [np.asarray(x)], {}
    for panel, curves in series.items():
        panels[panel] = []
        for label, by_model in curves.items():
            for model in ("published", "derived"):
                y = np.full(len(x), np.nan) if by_model[model] is None else np.array(
                    [np.nan if v is None else v for v in by_model[model]], dtype=float)   # a failed point is a gap
                panels[panel].append((f"{label} ({model})", model, y * scale))
                header.append(f"{panel}: {label} [{model}]")
                columns.append(y)
    args = (out / f"{name}.png", title, xlabel, ylabel, np.asarray(x), panels)
    if _DRAWING:
        _DRAWING[-1][1].append(_DRAWING[-1][0].submit(_draw, *args))
    else:
        _draw(*args)
    rows = [["" if np.isnan(v) else v for v in row] for row in np.column_stack(columns).tolist()]
    _write_csv(out / f"{name}.csv", header, rows)


def _draw(path: Path, title: str, xlabel: str, ylabel: str, x: np.ndarray, panels: dict[str, list]) -> None:
    """One figure of :func:`_figure`: a panel per entry of ``panels`` (its curves as (label, model, y))."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    entries = max(len(curves) for curves in panels.values())
    fig, axes = plt.subplots(1, len(panels), figsize=(max(7.5, 5.5 * len(panels)), 4 + 0.16 * entries), squeeze=False)
    for ax, (panel, curves) in zip(axes[0], panels.items()):
        for label, model, y in curves:
            ax.plot(x, y, "-" if model == "published" else "--", label=label)
        ax.set(title=panel, xlabel=xlabel, ylabel=ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)   # below: never on the data
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


#: the open drawing processes of :func:`drawing` (innermost last): (executor, pending figures)
_DRAWING: list = []


def processes(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes (not forked: a fork of a process whose CasADi threads
    hold a lock inherits the lock and may hang), each importing hpmodel afresh."""
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))


@contextlib.contextmanager
def drawing():
    """Draw the figures of :func:`_figure` in one separate process while the block runs (the sections'
    integrations leave the second core idle; the 29 figures of a reproduction cost about 10 s to draw),
    every figure written when the block ends; a figure that could not be drawn raises there."""
    with processes(1) as pool:
        _DRAWING.append((pool, []))
        try:
            yield
        finally:
            _, pending = _DRAWING.pop()
        for figure in pending:
            figure.result()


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
