"""``hpmodel reproduce``: every thesis table and figure reproduced so far.

Writes, below the output folder, one CSV per table and one CSV and PNG per
figure (the thesis' values drawn on ours), and ``report.html`` (one page, the
figures in it), ``report.md`` and ``summary.json`` setting each thesis value
beside the published model (which should reproduce it) and the derived model
(which may differ; ``docs/errata.md`` says why), each miss with its explanation.

Reproduced: Tables 3.3, 3.4, 3.5, 3.6; Figs 3.2-3.7 (incompressible and compressible); Figs 3.8
(damping valve), 3.9, 3.10(b), 3.11, 3.12, 3.13, 3.14, 3.15; Figs 4.3-4.9 (a), (b) and (c) with the
peaks and frequencies of section 4.3, and the readings of chapter 4 (N_u, gravity term) beside them;
Figs 4.10-4.15 and Tables 4.1-4.4 (transmissibility). Beyond the thesis: ride and roll, ride-roll design,
circuits as data (the presets through their circuit files against the closed forms, and the example
circuit IC-I-ACC beside IC-I), gas thermodynamics (the thermal gas's rates beside the thesis'), the full vehicle
(the four-wheel circuits compared), physical limits.

One module per chapter or study (:mod:`~hpmodel.thesis.reproduce.chapter3`, section 4.3's time responses in
:mod:`~hpmodel.thesis.reproduce.section_4_3`, section 4.5's transmissibility in
:mod:`~hpmodel.thesis.reproduce.section_4_5`, :mod:`~hpmodel.thesis.reproduce.limits`, the ride comparison of
:mod:`hpmodel.ride`, the ride-roll design of :mod:`~hpmodel.thesis.reproduce.ride_roll`, the circuits of
:mod:`~hpmodel.thesis.reproduce.circuits`, the gas of :mod:`~hpmodel.thesis.reproduce.gas` and the full vehicle of
:mod:`~hpmodel.thesis.reproduce.full_vehicle`), each adding its
checks, the notes that explain their misses and its figures to one
:class:`~hpmodel.thesis.reproduce.common.Results`; :mod:`~hpmodel.thesis.reproduce.report` writes the report.
Sections run alone (``hpmodel reproduce --only``).
"""

from __future__ import annotations

import time
from pathlib import Path

from hpmodel import console, inputs, ride, spectral
from hpmodel.params import Parameters
from hpmodel.thesis.reproduce import (
    chapter3,
    circuits,
    full_vehicle,
    gas,
    limits,
    report,
    ride_roll,
    section_4_3,
    section_4_5,
)
from hpmodel.thesis.reproduce.common import Check, Note, Results, drawing
from hpmodel.thesis.reproduce.section_4_3 import READINGS, readings

__all__ = ["READINGS", "SECTIONS", "Check", "Note", "Results", "readings", "reproduce"]


def _ride(out: Path, p: Parameters, results: Results) -> None:
    results.ride.extend(ride.compare(p))
    if results.full:  # the spectral answer against the time domain over classes and speeds (minutes)
        results.spectral.extend(spectral.check(p))


#: sections of the reproduction that run alone (``hpmodel reproduce --only``), in order: the limits
#: judge what the sections before them computed
SECTIONS = {
    "chapter3": chapter3.run,
    "chapter4": section_4_3.run,
    "transmissibility": section_4_5.run,
    "ride": _ride,
    "design": ride_roll.run,
    "circuits": circuits.run,
    "gas": gas.run,
    "vehicle": full_vehicle.run,
    "limits": limits.run,
}


def reproduce(out: Path, params: Parameters | None = None, only: str | None = None, full: bool = False) -> dict:
    """Write every reproduced table and figure below ``out`` (or the section ``only`` of
    :data:`SECTIONS`; "limits" alone judges the quasi-static values); return the summary, with each
    section's time in ``section_seconds`` and its counts in ``section_counts``. ``full`` adds the
    heavier studies (every ride-roll front of :mod:`~hpmodel.thesis.reproduce.ride_roll`, several minutes)."""
    if only is not None and only not in SECTIONS:
        raise ValueError(f"unknown section {only!r}; valid: {', '.join(SECTIONS)}")
    p = inputs.parameters(params)
    out.mkdir(parents=True, exist_ok=True)
    wanted = tuple(SECTIONS) if only is None else (only,)
    results = Results(full=full)
    with drawing():  # the figures drawn beside the sections' computations
        for name in console.progress(wanted, description="reproduce"):
            start, groups, figures = time.perf_counter(), set(results.checks), len(results.figures)
            SECTIONS[name](out, p, results)
            results.seconds[name] = time.perf_counter() - start
            results.parts[name] = {
                "groups": [g for g in results.checks if g not in groups],
                "figures": results.figures[figures:],
            }
    return report.write(out, results, wanted)
