"""Beyond the thesis: ride-roll design (:func:`hpmodel.design.fronts`).

By default the thesis' own designs of every configuration, without and with the damping valve, on the
front road (:data:`hpmodel.design.FRONT_ROAD`): their weighted RMS and peak roll, the points of the
figure. With ``full`` (``hpmodel reproduce --full``, several minutes) the ride-roll front of each beside
them: the optimum of the damping variables under 1, 1.1 and 1.25 times the design's own peak roll. In every
run, IC-I's optimum orifice area under 1.1 times its thesis design's peak roll by the spectral method (exact
Hessian, seconds; :data:`SPECTRAL_FRONT`), re-simulated on the front road.
"""

from __future__ import annotations

from pathlib import Path

from hpmodel import design
from hpmodel.params import Parameters
from hpmodel.thesis.reproduce.common import Results

__all__ = ["FIGURE", "run", "SPECTRAL_FRONT"]

#: the figure's file stem (its data: design_fronts.csv, written by the report)
FIGURE = "design_fronts"
#: the design by the spectral method in every run (seconds): configurations and roll-limit factors
SPECTRAL_FRONT = (("IC-I",), (1.1,))


def run(out: Path, p: Parameters, results: Results) -> None:
    """The thesis' designs (with ``full`` their fronts) and the figure of what was computed."""
    import matplotlib.pyplot as plt

    rows = design.fronts(factors=design.FRONT_FACTORS if results.full else (), params=p)
    rows += design.fronts(SPECTRAL_FRONT[0], ("none",), SPECTRAL_FRONT[1], params=p, method="spectral")
    results.design.extend(rows)
    road_class, speed, duration, seed = design.FRONT_ROAD
    what = "The thesis' designs and their ride-roll fronts" if results.full else "The thesis' designs"
    fig = design.front_figure(
        rows,
        f"{what} on the ride-roll plane: derived model, ISO 8608 class {road_class} "
        f"at {speed:g} m/s for {duration:g} s, the 3 m/s^2 step",
    )
    fig.savefig(out / f"{FIGURE}.png", dpi=110)
    plt.close(fig)
    results.figures.append(FIGURE)
