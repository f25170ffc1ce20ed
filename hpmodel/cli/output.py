"""What a command prints and writes: its table, its plots and files (atomically; a failure kept and said after
the result), its warnings on stderr."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import IO, TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from hpmodel import files, simulation, valves
from hpmodel.circuit import Circuit
from hpmodel.cli.options import UsageError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["description", "partial_path", "plot", "print_result", "save", "save_figure", "save_table", "table", "warn"]


def save(args: argparse.Namespace, path: str, write: Callable[[IO], object], binary: bool = False) -> None:
    """Write ``path`` atomically; a failure is kept (``args.file_errors``) and reported after the result
    is printed, so that what was computed is not lost."""
    try:
        files.atomic_write(path, write, binary)
    except OSError as err:
        args.file_errors.append(f"cannot write {path}: {err.strerror or err}")


def save_table(args: argparse.Namespace, path: str, write: Callable[[], object]) -> None:
    """``write()`` of a table at ``path`` (:func:`hpmodel.files.write_table`): a format that needs a
    missing library is bad input; a failed write is kept and reported after the result, as :func:`save`."""
    try:
        write()
    except (files.FileFormatError, simulation.SimulationError) as err:
        raise UsageError(str(err)) from None
    except OSError as err:
        args.file_errors.append(f"cannot write {path}: {err.strerror or err}")


def table(rows: list[dict]) -> str:
    """``rows`` as a plain-text table, a column per key in order of first appearance (floats to 6 significant
    digits, ``-`` for None)."""
    if not rows:
        return "(no rows)"
    keys = list(dict.fromkeys(k for r in rows for k in r))  # every column, in order of appearance

    def fmt(v):
        if isinstance(v, list):  # a row's limits: told in full on stderr
            return f"{len(v)} limit(s)" if v else "-"
        return f"{v:.6g}" if isinstance(v, float) else "-" if v is None else str(v)

    cells = [[fmt(r[k]) if k in r else "" for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    line = lambda vals: "  ".join(v.rjust(w) for v, w in zip(vals, widths))  # noqa: E731
    return "\n".join([line(keys)] + [line(c) for c in cells])


def save_figure(args: argparse.Namespace, fig: Figure, path: str | None = None) -> None:
    """Write ``fig`` to ``path`` (default ``args.plot``) in the format its extension names (:data:`PLOT_FORMATS`),
    atomically."""
    path = args.plot if path is None else path
    save(args, path, lambda fh: fig.savefig(fh, format=Path(path).suffix[1:].lower(), dpi=110), binary=True)


def plot(
    args: argparse.Namespace,
    title: str,
    x: ArrayLike,
    panels: dict[str, dict],
    xlabel: str,
    points: tuple[ArrayLike, ArrayLike] | None = None,
) -> None:
    """A plot at ``args.plot`` (:func:`save_figure`): one panel per y axis label (one unit each), ``title``
    naming what is shown, legends beside the axes (never over the data)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 3.2 * len(panels)), squeeze=False, sharex=True)
    for ax, (ylabel, series) in zip(axes[:, 0], panels.items()):
        for label, y in series.items():
            ax.plot(x, [np.nan if v is None else v for v in y], label=label)
        if points is not None:
            ax.plot(*points, "k.", label="data")
        ax.set(ylabel=ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0)
    axes[-1, 0].set(xlabel=xlabel)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(args, fig)
    plt.close(fig)


def description(config: Circuit, model: str, valve: valves.Valve | None) -> str:
    """``"IC-I, derived model, no valve"``: what a plot shows."""
    kind = valves.name(valve)
    return f"{config.name}, {model} model, {'no' if kind == 'none' else kind} valve"


def warn(command: str, block: dict) -> None:
    """Print each warning of a validity block on stderr (never in the JSON on stdout)."""
    for line in block.get("warnings", []):
        print(f"hpmodel {command}: warning: {line}", file=sys.stderr)


def partial_path(path: str) -> str:
    """``run.csv`` -> ``run.partial.csv``: where a failed run's series go, so that ``--out`` never holds
    a truncated result under its own name."""
    stem, dot, suffix = path.rpartition(".")
    return f"{stem}.partial.{suffix}" if dot and stem else f"{path}.partial"


def print_result(args: argparse.Namespace, result: dict | list[dict]) -> None:
    """Print a command's result: as JSON with ``--json``, else a list of rows as a :func:`table`, else its
    ``output`` text."""
    if args.json:
        print(json.dumps(result, indent=1))
    elif isinstance(result, list):
        print(table(result))
    else:
        print(result.get("output", result))
