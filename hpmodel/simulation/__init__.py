"""Time responses of the roll-plane vehicle (chapter 4): one run, many designs, and their results.

``integration``  one run: the integrator (CasADi CVODES, or IDAS for DAEs) in bounded calls, how a run ends
``sweeps``       many designs over one grid, in process or on Dask workers
``results``      :class:`Result` and :class:`Sweep`: the series, validity blocks, summaries
``vectorised``   a function at many points at once (buffered CasADi calls of its map)

The names most callers need are here: :func:`simulate`, :func:`sweep`, :func:`sweep_summaries`,
:class:`Result`, :class:`Sweep`, :class:`SimulationError`.
"""

from hpmodel.simulation.errors import SimulationError
from hpmodel.simulation.integration import (
    CALL_SPAN,
    MAX_BYTES,
    MAX_ROLL,
    MAX_STEPS,
    STEP_FRACTION,
    TIME_LIMIT,
    check_size,
    jit_options,
    problem,
    simulate,
)
from hpmodel.simulation.results import RESPONSES, Result, Sweep, summary_row, write_summaries
from hpmodel.simulation.sweeps import sweep, sweep_summaries
from hpmodel.simulation.vectorised import mapped_call

__all__ = [
    "CALL_SPAN",
    "MAX_BYTES",
    "MAX_ROLL",
    "MAX_STEPS",
    "RESPONSES",
    "STEP_FRACTION",
    "TIME_LIMIT",
    "Result",
    "SimulationError",
    "Sweep",
    "check_size",
    "jit_options",
    "mapped_call",
    "problem",
    "simulate",
    "summary_row",
    "sweep",
    "sweep_summaries",
    "write_summaries",
]
