"""The generated errata report (see ``docs/errata.md``), for the CLI and notebooks."""

from __future__ import annotations

from hpmodel import model as hm

__all__ = ["report", "rows"]


def report() -> dict:
    """The errata report: entries, transcription fixes, summary."""
    return hm.generated("errata").REPORT


def rows() -> list[dict]:
    """One short row per entry: equation, quantity, configurations, verdict, relative difference."""
    return [
        {k: e[k] for k in ("equation", "quantity", "configs", "verdict", "relative_difference")}
        | {
            "dimensions_consistent": e["evidence"]["dimensions"]["consistent"],
            "power_balance_holds": e["evidence"].get("power_balance", {}).get("holds"),
        }
        for e in report()["entries"]
    ]
