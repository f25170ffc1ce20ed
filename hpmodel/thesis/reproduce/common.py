"""What every section of the reproduction shares: the thesis' assumption set, a check (a thesis value
beside ours) and the note that explains a miss, the results the sections gather, and the CSV and figure
writers."""

from __future__ import annotations

import contextlib
import csv
import multiprocessing
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from hpmodel import vehicle
from hpmodel.model import MODELS

__all__ = [
    "as_number",
    "both",
    "Check",
    "COINCIDE",
    "drawing",
    "figure",
    "LOG_SPAN",
    "Note",
    "NOTE_KINDS",
    "processes",
    "Results",
    "shown",
    "THESIS",
    "THESIS_OIL",
    "write_csv",
]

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
        """Whether the published model's value is within ``tolerance`` of the thesis value (None never is)."""
        return self.published is not None and bool(abs(self.published - self.thesis) <= self.tolerance)

    def as_dict(self) -> dict:
        """JSON-ready record of the check, with whether it is reproduced."""
        return {
            "item": self.item,
            "source": self.source,
            "unit": self.unit,
            "thesis": self.thesis,
            "published": as_number(self.published),
            "derived": as_number(self.derived),
            "tolerance": self.tolerance,
            "reproduced": bool(self.ok),
        }


#: what a :class:`Note` may say of the misses it covers
NOTE_KINDS = {
    "erratum": "a printed equation or value the misses rest on is wrong",
    "unstated reading": "the thesis leaves an input unstated, and no reading tried meets the values",
    "gap": "our model gives no value (a run that cannot be integrated, an event never reached)",
    "open": "no explanation found",
}


@dataclass(frozen=True)
class Note:
    """Why thesis values of a group of checks are not reproduced, set beside the group in the report:
    ``kind`` one of :data:`NOTE_KINDS`, the explanation, the errata entries it rests on (equation numbers
    of ``docs/errata.md``) and the misses it covers (``covers(check)``, every miss by default)."""

    kind: str
    text: str
    equations: tuple[str, ...] = ()
    covers: Callable[[Check], bool] = lambda check: True

    def as_dict(self, group: list[Check]) -> dict:
        """JSON-ready record of the note, with the items of the misses in ``group`` it covers."""
        return {
            "kind": self.kind,
            "text": self.text,
            "equations": list(self.equations),
            "items": [c.item for c in group if not c.ok and self.covers(c)],
        }


def as_number(x: float | None) -> float | None:
    """``x`` as a JSON number (None stays None: a value our model never reaches)."""
    return None if x is None else float(x)


def shown(x: float | None) -> str:
    """``x`` for a report table, to 6 significant digits; ``never`` for None (an event our model never reaches)."""
    return "never" if x is None else f"{x:.6g}"


def write_csv(path: Path, header: list[str], rows: Iterable[Iterable[object]]) -> None:
    """Write ``header`` and ``rows`` as the CSV file ``path``."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)


def figure(
    out: Path,
    name: str,
    title: str,
    xlabel: str,
    ylabel: str,
    x: ArrayLike,
    series: dict[str, dict],
    scale: float = 1e-3,
    thesis: dict[str, dict] | None = None,
) -> None:
    """Write ``name``.csv and ``name``.png: one panel per group of series, published solid, derived dashed,
    and the thesis' values of the plotted quantity as points, ``thesis[panel][label]`` a list of (x, y)
    in the series' units (y None: an abscissa alone, such as a peak frequency, marked on the axis).
    The PNG is drawn by :func:`_draw`, in the drawing process where :func:`drawing` opened one."""
    header, columns, panels = [xlabel], [np.asarray(x)], {}
    for panel, curves in series.items():
        panels[panel] = []
        for label, by_model in curves.items():
            for model in ("published", "derived"):
                y = (
                    np.full(len(x), np.nan)
                    if by_model[model] is None
                    else np.array([np.nan if v is None else v for v in by_model[model]], dtype=float)
                )  # a failed point is a gap
                panels[panel].append((label, model, y * scale))
                header.append(f"{panel}: {label} [{model}]")
                columns.append(y)
    points = {
        panel: {
            label: [(px, None if py is None else py * scale) for px, py in marks] for label, marks in labels.items()
        }
        for panel, labels in (thesis or {}).items()
    }
    args = (out / f"{name}.png", title, xlabel, ylabel, np.asarray(x), panels, points)
    if _DRAWING:
        _DRAWING[-1][1].append(_DRAWING[-1][0].submit(_draw, *args))
    else:
        _draw(*args)
    rows = [["" if np.isnan(v) else v for v in row] for row in np.column_stack(columns).tolist()]
    write_csv(out / f"{name}.csv", header, rows)


#: abscissae (all positive) spanning this ratio or more are drawn on a log axis (the gas's frequencies)
LOG_SPAN = 100.0
#: curves of a panel that differ by at most this fraction of the panel's range look like one (about a
#: third of a line's width at the figures' size) and are drawn once, their legend entry naming them all
COINCIDE = 0.003


def _coinciding(curves: list[tuple[str, str, np.ndarray]]) -> list[tuple[list[tuple[str, str]], np.ndarray]]:
    """The curves (label, model, y) of one panel that have a value, gathered into those that look like one
    (:data:`COINCIDE`, the same gaps): each as its members (label, model) and the y drawn."""
    finite = [y[np.isfinite(y)] for _, _, y in curves if np.isfinite(y).any()]
    span = float(np.ptp(np.concatenate(finite))) if finite else 0.0
    groups: list[tuple[list[tuple[str, str]], np.ndarray]] = []
    for label, model, y in curves:
        if not np.isfinite(y).any():
            continue
        for members, drawn in groups:
            if np.array_equal(np.isnan(drawn), np.isnan(y)) and np.nanmax(np.abs(drawn - y)) <= COINCIDE * span:
                members.append((label, model))
                break
        else:
            groups.append(([(label, model)], y))
    return groups


def _legend(members: list[tuple[str, str]]) -> str:
    """A legend entry for curves drawn as one: 'IC-I, IC-II (published = derived)', 'UC (derived)'."""
    models: dict[str, list[str]] = {}
    for label, model in members:
        models.setdefault(label, []).append(model)
    if len({tuple(m) for m in models.values()}) == 1:
        return f"{', '.join(models)} ({' = '.join(next(iter(models.values())))})"
    return ", ".join(f"{label} ({' = '.join(m)})" for label, m in models.items())


def _draw(
    path: Path, title: str, xlabel: str, ylabel: str, x: np.ndarray, panels: dict[str, list], thesis: dict[str, dict]
) -> None:
    """One figure of :func:`figure`: a panel per entry of ``panels`` (its curves as (label, model, y)), each
    label in one colour, published solid and derived dashed, curves that look like one drawn once
    (:func:`_coinciding`), a value without a neighbour as a dot; the thesis' points in their label's colour
    (diamonds, or triangles on the axis for an abscissa alone); abscissae over :data:`LOG_SPAN` on a log axis.
    The legend lists what is drawn; a curve
    without a value whose model the figure draws for another label is named in the panel's title ("no
    result")."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    groups = {panel: _coinciding(curves) for panel, curves in panels.items()}
    drawn_models = {model for g in groups.values() for members, _ in g for _, model in members}
    marks = {
        panel: {"^" if y is None else "D" for points in thesis.get(panel, {}).values() for _, y in points}
        for panel in panels
    }
    entries = max(len(groups[p]) + len(marks[p]) for p in panels)
    fig, axes = plt.subplots(1, len(panels), figsize=(max(7.5, 5.5 * len(panels)), 4 + 0.16 * entries), squeeze=False)
    for ax, (panel, curves) in zip(axes[0], panels.items()):
        labels = list(dict.fromkeys(label for label, _, _ in curves))
        colour = {}
        for members, y in groups[panel]:
            c = f"C{labels.index(members[0][0]) % 10}"
            solid = any(model == "published" for _, model in members)
            finite = np.isfinite(y)
            alone = np.flatnonzero(finite & ~np.r_[False, finite[:-1]] & ~np.r_[finite[1:], False])  # no line
            ax.plot(
                x,
                y,
                "-" if solid else "--",
                color=c,
                label=_legend(members),
                **({"marker": "o", "ms": 3, "markevery": alone.tolist()} if alone.size else {}),
            )
            for member in members:
                colour[member] = c
        for label, points in thesis.get(panel, {}).items():
            c = colour.get((label, "published"), colour.get((label, "derived"), f"C{labels.index(label) % 10}"))
            for px, py in points:
                if py is None:  # on the axis: a blended transform, x in data, y in axes fraction
                    ax.plot(
                        px, 0.02, "^", ms=8, mfc=c, mec="black", mew=0.8, transform=ax.get_xaxis_transform(), zorder=5
                    )
                else:
                    ax.plot(px, py, "D", ms=6, mfc=c, mec="black", mew=0.8, zorder=5)
        missing = [
            f"{label} ({model})" for label, model, _ in curves if model in drawn_models and (label, model) not in colour
        ]
        ax.set(title=panel + (f"\nno result: {', '.join(missing)}" if missing else ""), xlabel=xlabel, ylabel=ylabel)
        if x.size and x.min() > 0 and x.max() >= LOG_SPAN * x.min():  # abscissae over decades: a log axis
            ax.set_xscale("log")
        ax.grid(True, alpha=0.3)
        handles = ax.get_legend_handles_labels()[0] + [
            Line2D(
                [],
                [],
                ls="none",
                marker=m,
                ms=7 if m == "D" else 8,
                mfc="0.75",
                mec="black",
                label="thesis" if m == "D" else "thesis: peak frequency",
            )
            for m in sorted(marks[panel])
        ]
        ax.legend(
            handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2
        )  # below: never on the data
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
def drawing() -> Iterator[None]:
    """Draw the figures of :func:`figure` in one separate process while the block runs (the sections'
    integrations leave the second core idle; the 31 figures of a reproduction cost about 10 s to draw),
    every figure written when the block ends; a figure that could not be drawn raises there."""
    with processes(1) as pool:
        _DRAWING.append((pool, []))
        try:
            yield
        finally:
            _, pending = _DRAWING.pop()
        for pending_figure in pending:
            pending_figure.result()


def both(fn: Callable[[str], object]) -> dict:
    """``fn(model)`` of each model of :data:`hpmodel.model.MODELS`, by model name."""
    return {m: fn(m) for m in MODELS}


@dataclass
class Results:
    """What the sections of one reproduction gather: checks by group with the notes that explain their
    misses, the figures written, and what later sections and the report use (the identifications,
    chapter 4's runs and curves, its readings, the ride comparison, the physical limits, the circuits), with each
    section's time [s] and the groups and figures it added (``parts``: section -> {"groups", "figures"})."""

    checks: dict = field(default_factory=dict)
    notes: dict = field(default_factory=dict)
    figures: list = field(default_factory=list)
    identified: dict = field(default_factory=dict)
    runs: dict = field(default_factory=dict)
    curves: dict = field(default_factory=dict)
    readings: dict = field(default_factory=dict)
    ride: list = field(default_factory=list)
    #: the spectral answer against the time domain over classes and speeds (``--full``, :func:`hpmodel.spectral.check`)
    spectral: list = field(default_factory=list)
    design: list = field(default_factory=list)
    limits: list = field(default_factory=list)
    circuits: list = field(default_factory=list)
    #: the thermal gas's rates beside the thesis' (:mod:`hpmodel.thesis.reproduce.gas`)
    gas: list = field(default_factory=list)
    #: the four-wheel presets compared (:mod:`hpmodel.thesis.reproduce.full_vehicle`), and their closed forms
    full_vehicle: list = field(default_factory=list)
    full_vehicle_checks: list = field(default_factory=list)
    full_vehicle_study: list = field(default_factory=list)
    seconds: dict = field(default_factory=dict)
    parts: dict = field(default_factory=dict)
    #: run the heavier studies too (``hpmodel reproduce --full``: every ride-roll front)
    full: bool = False
