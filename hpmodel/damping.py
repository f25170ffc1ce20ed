"""Force-velocity characteristics and roll damping moments (thesis sections 2.5.3-2.5.5, 3.3-3.5).

Vertical mode: both struts at velocity ``v`` (``v_l = v_r = v``). Roll mode: the struts move
out of phase, ``v_l = -v``, ``v_r = v``, and the rows describe the right strut. Each row gives
the total damping force ``FDT = FDS + FDC + FDL`` (eq 2.81) and its components: FDS from the
orifices of the same strut, FDC from the orifices of the connected strut, FDL from the pipes
(eqs 2.28-2.32, 2.55-2.57). The roll damping moment per strut pair is evaluated at roll
velocity ``omega`` (eqs 2.105-2.111).

All forces are evaluated at static equilibrium (``x_l = x_r = 0``) with incompressible oil.
"""
from __future__ import annotations

import numpy as np

from hpmodel import model as hm, valves
from hpmodel.configs import Configuration
from hpmodel.params import Parameters

MODES = ("vertical", "roll")
COMPONENTS = ("FDS", "FDC", "FDL")


class DampingInputError(ValueError):
    """A velocity list or mode that cannot be evaluated."""


def _check_velocities(velocities, name="velocity") -> np.ndarray:
    v = np.atleast_1d(np.asarray(velocities, dtype=float))
    if v.size == 0:
        raise DampingInputError(f"{name}: give at least one value")
    if not np.all(np.isfinite(v)):
        raise DampingInputError(f"{name}: every value must be finite, got {v.tolist()}")
    return v


def strut_velocities(mode: str, v: float) -> list[float]:
    """``[v_l, v_r]`` of ``mode`` at velocity ``v``."""
    if mode not in MODES:
        raise DampingInputError(f"unknown mode {mode!r}; valid: {', '.join(MODES)}")
    return [v, v] if mode == "vertical" else [-v, v]


def _parameters(base: dict, config: Configuration, params: Parameters, model: str, name: str, velocities,
                valve: valves.Valve | None) -> np.ndarray:
    """The ``p`` input of generated function ``name`` from the symbol values ``base``, with
    ``valve`` at its opening for strut velocities ``velocities``."""
    vals = dict(base)
    if valve is not None:
        vals.update(valve.effective(config, params, model, velocities))
    return hm.vector(model, name, "p", vals)


def characteristics(config: Configuration, params: Parameters, model: str, velocities,
                    mode: str = "vertical", valve: valves.Valve | None = None) -> list[dict]:
    """Damping force components of one strut at each velocity [m/s].

    With ``valve``, a damping valve in the main piston (eq 3.6) or a normally-open valve in
    the interconnecting pipes (eqs 2.113-2.114, 3.8-3.11).
    Returns rows with ``velocity_m_per_s``, ``fds_n``, ``fdc_n``, ``fdl_n``, ``fdt_n``.
    """
    name = f"forces_{config.layout}"
    side = 0 if mode == "vertical" else 1
    base = hm.values(config, params, model)
    rows = []
    for v in _check_velocities(velocities):
        state = strut_velocities(mode, v)
        p = _parameters(base, config, params, model, name, state, valve)
        out = hm.evaluate(model, name, x=[0.0, 0.0], v=state, p=p)
        parts = {c: float(out[c][side]) for c in COMPONENTS}
        rows.append({"velocity_m_per_s": float(v), "fds_n": parts["FDS"], "fdc_n": parts["FDC"],
                     "fdl_n": parts["FDL"], "fdt_n": sum(parts.values())})
    return rows


def roll_moment(config: Configuration, params: Parameters, model: str, roll_velocities,
                valve: valves.Valve | None = None) -> list[dict]:
    """Roll damping moment per strut pair [N m] at each roll velocity [rad/s] (Figs 3.14-3.15).

    An anti-roll bar adds no damping (section 3.5), so UC-RB equals UC.
    """
    name = f"roll_damping_{config.layout}"
    half_track = params.vehicle.strut_half_track
    base = hm.values(config, params, model)
    rows = []
    for w in _check_velocities(roll_velocities, "roll velocity"):
        p = _parameters(base, config, params, model, name, strut_velocities("roll", half_track * w), valve)
        rows.append({"roll_velocity_rad_per_s": float(w),
                     "moment_nm": float(hm.evaluate(model, name, omega=w, p=p)["M"][0])})
    return rows


def parse_velocities(text: str, name: str = "velocity") -> np.ndarray:
    """Values (velocities, or what ``name`` says) from ``"v1,v2,..."`` or ``"START:STOP:N"``
    (START < STOP, N >= 2)."""
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            start, stop, count = float(start), float(stop), int(count)
            if not start < stop:
                raise DampingInputError(f"{name} range {text!r}: START must be below STOP")
            if count < 2:
                raise DampingInputError(f"{name} range {text!r}: N must be at least 2")
            return np.linspace(start, stop, count)
        return _check_velocities([float(v) for v in text.split(",")], name)
    except ValueError as err:
        if isinstance(err, DampingInputError):
            raise
        raise DampingInputError(f"{name} values {text!r}: use V1,V2,... or START:STOP:N") from None
