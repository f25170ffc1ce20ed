"""Force-velocity characteristics and roll damping moments (thesis sections 2.5.3-2.5.5, 3.3-3.5).

Vertical mode: both struts at velocity ``v`` (``v_l = v_r = v``). Roll mode: the struts move
out of phase, ``v_l = -v``, ``v_r = v``, and the rows describe the right strut. Each row gives
the total damping force ``FDT = FDS + FDC + FDL`` (eq 2.81) and its components: FDS from the
orifices of the same strut, FDC from the orifices of the connected strut, FDL from the pipes
(eqs 2.28-2.32, 2.55-2.57). The roll damping moment per strut pair is evaluated at roll
velocity ``omega`` (eqs 2.105-2.111).

All forces are evaluated at static equilibrium (``x_l = x_r = 0``) with incompressible oil.

Every row also says how physical it is: ``min_pressure_pa`` (the lowest absolute oil pressure of
the pair), ``min_pressure_chamber`` and ``cavitating`` (a chamber at or below the vapour pressure).
In the derived model the chambers cannot fall below it (``cavitation=True``, the default; beyond
the thesis, :mod:`hpmodel.cavitation`); ``cavitation=False`` gives the thesis' assumption set, whose
pressures may go below it (or below zero). The published model stays as printed; its rows carry the
chamber pressures of the derived model at the same motion (the printed model gives none).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from hpmodel import cavitation as hc
from hpmodel import inputs, valves
from hpmodel import model as hm
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters

__all__ = [
    "cavitation_onset",
    "characteristics",
    "COMPONENTS",
    "DampingInputError",
    "MAX_POINTS",
    "MODES",
    "ONSET_SEARCH",
    "pair_state",
    "parse_velocities",
    "roll_moment",
    "strut_velocities",
]

MODES = ("vertical", "roll")
COMPONENTS = ("FDS", "FDC", "FDL")


class DampingInputError(ValueError):
    """A velocity list or mode that cannot be evaluated."""


def _check_velocities(velocities, name="velocity") -> np.ndarray:
    return inputs.numbers(velocities, name, DampingInputError, scalar=True)


def _arguments(config, params, model, valve, mode, cavitation, cavitation_law) -> tuple:
    """The arguments of :func:`characteristics` and :func:`roll_moment`, checked (:mod:`hpmodel.inputs`)."""
    config, params, model, valve = inputs.model_arguments(config, params, model, valve, DampingInputError)
    inputs.choice(mode, "mode", MODES, DampingInputError)
    inputs.flag(cavitation, "cavitation", DampingInputError)
    inputs.choice(cavitation_law, "cavitation law", hc.LAWS, DampingInputError)
    return config, params, model, valve


def strut_velocities(mode: str, v: float) -> list[float]:
    """``[v_l, v_r]`` of ``mode`` at velocity ``v``."""
    if mode not in MODES:
        raise DampingInputError(f"unknown mode {mode!r}; valid: {', '.join(MODES)}")
    return [v, v] if mode == "vertical" else [-v, v]


def _parameters(
    base: dict, config: Circuit, params: Parameters, model: str, name: str, velocities, valve: valves.Valve | None
) -> np.ndarray:
    """The ``p`` input of generated function ``name`` from the symbol values ``base``, with
    ``valve`` at its opening for strut velocities ``velocities``."""
    vals = dict(base)
    if valve is not None:
        vals.update(valve.effective(config, params, model, velocities))
    return hm.vector(model, name, "p", vals)


def pair_state(
    config: Circuit,
    params: Parameters,
    model: str,
    state: Sequence[float],
    valve: valves.Valve | None = None,
    cavitation: bool = True,
    cavitation_law: str = "exact",
) -> hc.PairState:
    """The derived strut pair at static equilibrium and strut velocities ``state``: with the pressure
    floor where ``model`` is derived and ``cavitation`` holds, the explicit (thesis) pair otherwise."""
    if model == "derived" and cavitation:
        return hc.state(config, params, [0.0, 0.0], state, valve, cavitation_law)
    return hc.explicit_state(config, params, [0.0, 0.0], state, valve)


def _flags(pair: hc.PairState, params: Parameters) -> dict:
    low, chamber = pair.min_pressure
    return {
        "min_pressure_pa": low,
        "min_pressure_chamber": chamber,
        "cavitating": bool(pair.cavitating or low < params.fluid.vapour_pressure),
    }


def characteristics(
    config: Circuit,
    params: Parameters,
    model: str,
    velocities: ArrayLike,
    mode: str = "vertical",
    valve: valves.Valve | None = None,
    cavitation: bool = True,
    cavitation_law: str = "exact",
) -> list[dict]:
    """Damping force components of one strut at each velocity [m/s].

    With ``valve``, a damping valve in the main piston (eq 3.6) or a normally-open valve in
    the interconnecting pipes (eqs 2.113-2.114, 3.8-3.11). ``cavitation`` (derived model): chambers
    held at or above the vapour pressure (module docstring), by the ``cavitation_law`` "exact" or
    "smooth".
    Returns rows with ``velocity_m_per_s``, ``fds_n``, ``fdc_n``, ``fdl_n``, ``fdt_n``,
    ``min_pressure_pa``, ``min_pressure_chamber`` and ``cavitating``.
    """
    config, params, model, valve = _arguments(config, params, model, valve, mode, cavitation, cavitation_law)
    name = f"forces_{config.key}"
    side = 0 if mode == "vertical" else 1
    base = hm.values(config, params, model)
    rows = []
    for v in _check_velocities(velocities):
        state = strut_velocities(mode, v)
        pair = pair_state(config, params, model, state, valve, cavitation, cavitation_law)
        if model == "derived":
            parts = {c: float(pair.components[c][side]) for c in COMPONENTS}
        else:
            p = _parameters(base, config, params, model, name, state, valve)
            out = hm.evaluate(model, name, x=[0.0, 0.0], v=state, p=p)
            parts = {c: float(out[c][side]) for c in COMPONENTS}
        rows.append(
            {
                "velocity_m_per_s": float(v),
                "fds_n": parts["FDS"],
                "fdc_n": parts["FDC"],
                "fdl_n": parts["FDL"],
                "fdt_n": sum(parts.values()),
                **_flags(pair, params),
            }
        )
    return rows


def roll_moment(
    config: Circuit,
    params: Parameters,
    model: str,
    roll_velocities: ArrayLike,
    valve: valves.Valve | None = None,
    cavitation: bool = True,
    cavitation_law: str = "exact",
) -> list[dict]:
    """Roll damping moment per strut pair [N m] at each roll velocity [rad/s] (Figs 3.14-3.15).

    An anti-roll bar adds no damping (section 3.5), so UC-RB equals UC. Where the derived pair
    cavitates, or a circuit has no closed form (its oil can go more than one way, its links at rest; a valve's drop
    is an unknown; its pipes have inertance), the moment is
    ``L_s (FDT_r - FDT_l)`` of the pair (the generated closed form eqs 2.105-2.111 elsewhere). Rows carry
    the flags of :func:`characteristics`.
    """
    config, params, model, valve = _arguments(config, params, model, valve, "roll", cavitation, cavitation_law)
    name = f"roll_damping_{config.key}"
    half_track = params.vehicle.strut_half_track
    base = hm.values(config, params, model)
    rows = []
    for w in _check_velocities(roll_velocities, "roll velocity"):
        state = strut_velocities("roll", half_track * w)
        pair = pair_state(config, params, model, state, valve, cavitation, cavitation_law)
        if model == "derived" and (pair.cavitating or not hm.has("derived", name)):
            damping = pair.force - pair.spring
            moment = half_track * float(damping[1] - damping[0])
        else:
            p = _parameters(base, config, params, model, name, state, valve)
            moment = float(hm.evaluate(model, name, omega=w, p=p)["M"][0])
        rows.append({"roll_velocity_rad_per_s": float(w), "moment_nm": moment, **_flags(pair, params)})
    return rows


#: most values a START:STOP:N range may ask for (each is at least one model evaluation)
MAX_POINTS = 10000


def parse_velocities(text: str, name: str = "velocity") -> np.ndarray:
    """Values (velocities, or what ``name`` says) from ``"v1,v2,..."`` or ``"START:STOP:N"``
    (START < STOP, 2 <= N <= :data:`MAX_POINTS`), each number read strictly (:func:`hpmodel.inputs.parse_number`)."""
    parts = text.split(":")
    if len(parts) not in (1, 3):
        raise DampingInputError(f"{name} values {text!r}: use V1,V2,... or START:STOP:N")
    if len(parts) == 3:
        start, stop = (inputs.parse_number(v.strip(), f"{name} range {text!r}", DampingInputError) for v in parts[:2])
        count = inputs.parse_integer(parts[2].strip(), f"{name} range {text!r}: N", DampingInputError)
        _check_velocities([start, stop], name)
        if not start < stop:
            raise DampingInputError(f"{name} range {text!r}: START must be below STOP")
        if not 2 <= count <= MAX_POINTS:
            raise DampingInputError(
                f"{name} range {text!r}: N = {count} is out of range: valid range is [2, {MAX_POINTS}]"
            )
        return np.linspace(start, stop, count)
    return _check_velocities(
        [inputs.parse_number(v.strip(), f"{name} values {text!r}", DampingInputError) for v in text.split(",")], name
    )


#: largest strut velocity [m/s] searched for the onset of cavitation
ONSET_SEARCH = 3.0


def cavitation_onset(
    config: Circuit, params: Parameters, mode: str = "vertical", valve: valves.Valve | None = None
) -> dict[str, float | None]:
    """Strut velocities [m/s] at which the thesis' (explicit, derived) pair first brings a chamber down
    to the vapour pressure, in compression (``v > 0``) and in extension (``v < 0``), searched up to
    :data:`ONSET_SEARCH` and refined by bisection to 0.1 mm/s; None where no chamber reaches it.
    In roll mode ``v`` is the right strut's velocity. Below the onset the cavitating model equals
    the thesis' exactly.
    """
    floor = params.fluid.vapour_pressure

    def margin(v):
        pair = hc.explicit_state(config, params, [0.0, 0.0], strut_velocities(mode, v), valve)
        return pair.lowest_cavitating_pressure - floor

    onset = {}
    for direction, sign in (("compression", 1.0), ("extension", -1.0)):
        grid = np.linspace(0.005, ONSET_SEARCH, 120)
        below = [v for v in grid if margin(sign * v) < 0]
        if not below:
            onset[direction] = None
            continue
        hi = below[0]
        lo = max(grid[grid < hi], default=0.0)
        while hi - lo > 1e-4:
            mid = (lo + hi) / 2
            lo, hi = (lo, mid) if margin(sign * mid) < 0 else (mid, hi)
        onset[direction] = float(sign * hi)
    return onset
