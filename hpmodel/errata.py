"""The generated errata report (see ``docs/errata.md``), for the CLI and notebooks."""
from __future__ import annotations

import importlib
from pathlib import Path

from hpmodel import stamp
from hpmodel.model import ModelError


def report() -> dict:
    """The errata report: entries, transcription fixes, summary."""
    mod = importlib.import_module("hpmodel.generated.errata")
    problems = stamp.content_problems(Path(mod.__file__).read_text())
    if problems:
        raise ModelError(f"{mod.__file__}: " + "; ".join(problems) + " (run `python -m derive`)")
    return mod.REPORT


def rows() -> list[dict]:
    """One short row per entry: equation, quantity, configurations, verdict, relative difference."""
    return [{k: e[k] for k in ("equation", "quantity", "configs", "verdict", "relative_difference")}
            | {"dimensions_consistent": e["evidence"]["dimensions"]["consistent"],
               "power_balance_holds": e["evidence"].get("power_balance", {}).get("holds")}
            for e in report()["entries"]]
