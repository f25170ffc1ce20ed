"""Quasi-static strut pair with cavitating chambers (beyond the thesis; ``derive/cavitation.py``).

The thesis' incompressible oil has no pressure floor: at high rebound velocities its orifice drops
exceed the static pressure and a chamber would need a negative absolute pressure. Here chambers 1
and 3 of each strut cannot fall below the oil's vapour pressure ``p_v``
(``fluid.vapour_pressure``): a chamber that would is held at ``p_v``, the flow into it is set by
``P_up - p_v``, and a cavity takes up the rest of its volume change.

:func:`state` evaluates the explicit (thesis) model first. Where every chamber stays at or above
``p_v`` that is the answer, exactly (no cavity opens). Otherwise the generated residuals of
``cavitating_<layout>`` (continuity with cavity terms, one law per restriction, valves included)
are solved by CasADi's Newton rootfinder: first the smooth law (width ``fluid.cavitation_smoothing``)
from the explicit state, then, for ``law="exact"``, the exact law from there.

Valves enter the restriction laws explicitly in the drops: the damping valve's area follows its
own drop ``P_1 - P_2`` (eq 3.6); the normally-open valve's drop follows its control signal
(the laminar drop of the flow, or the total drop with ``sensing="total"``).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from hpmodel import console, model as hm, valves
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters

LAWS = ("exact", "smooth")
#: chambers whose pressure is reported, in the order of the generated ``P`` output
CHAMBER_LABELS = ("P_1l", "P_2l", "P_3l", "P_4l", "P_1r", "P_2r", "P_3r", "P_4r")
#: the chambers that may cavitate, in the order of the generated unknowns ``w``
CAVITATING = ("P_1l", "P_1r", "P_3l", "P_3r")


class CavitationError(RuntimeError):
    """The cavitating strut pair has no solution from the explicit state."""


@dataclass(frozen=True)
class PairState:
    """The strut pair at one motion: pressures, forces and what cavitates.

    ``components`` holds FDS, FDC, FDL per strut ``[left, right]``; ``pressures`` the absolute
    chamber pressures by label (``P_1l`` ...); ``cavity_rate`` the growth of each cavity
    [m^3/s] (zero where the chamber is full); ``power`` the gas, dissipation and cavity terms.
    """

    force: np.ndarray
    spring: np.ndarray
    components: dict[str, np.ndarray]
    pressures: dict[str, float]
    flows: np.ndarray
    cavity_rate: np.ndarray
    power: dict[str, float]
    cavitating: bool

    @property
    def lowest_cavitating_pressure(self) -> float:
        """Lowest pressure of the chambers that may cavitate (:data:`CAVITATING`) [Pa], absolute."""
        return min(self.pressures[k] for k in CAVITATING)

    @property
    def min_pressure(self) -> tuple[float, str]:
        """Lowest absolute oil pressure of the pair [Pa] and its chamber's label."""
        label = min(self.pressures, key=self.pressures.get)
        return self.pressures[label], label


def explicit_state(config: Circuit, params: Parameters, x, v, valve=None) -> PairState:
    """The thesis' explicit strut pair (no pressure floor) at compressions ``x`` and velocities ``v``."""
    name = f"forces_{config.key}"
    vals = dict(hm.values(config, params, "derived"))
    if valve is not None:
        vals.update(valve.effective(config, params, "derived", list(v)))
    out = hm.evaluate("derived", name, x=list(x), v=list(v), p=hm.vector("derived", name, "p", vals))
    pressures = dict(zip(hm.labels("derived", name, "P", "outputs"), out["P"].tolist()))
    return PairState(out["F"], out["F_spring"], {c: out[c] for c in ("FDS", "FDC", "FDL")}, pressures,
                     out["Q"], np.zeros(4), {"gas_power": float(out["power"][0]),
                                             "dissipation": float(out["power"][1]), "cavity_power": 0.0},
                     False)


def _restriction_laws(config, params, valve, q, out):
    """The law residual of every restriction [Pa], with ``valve`` in the orifices or pipes."""
    laws = out["law"]
    if valve is None:
        return laws
    labels = hm.labels("derived", f"cavitating_{config.key}", "Q")
    drops = out["dp"]
    rows = [laws[i] for i in range(laws.numel())]
    rho, cd = params.fluid.density, params.fluid.discharge_coefficient
    if isinstance(valve, valves.DampingValve):
        p, law = valves._valve_p(valve, config, params), valves.LAWS.index(valve.law)
        area = hm.function("common", "damping_valve")
        for i, label in enumerate(labels):
            if label.startswith("Q_orifice_12"):
                a = area(drops[i], p)[law]
                rows[i] = drops[i] - rho * q[i] * ca.fabs(q[i]) / (2 * cd**2 * a**2)
        return ca.vertcat(*rows)
    f = hm.function("derived", "pipe_valve")
    p = valve.parameters(config, params, "derived")
    for i, label in enumerate(labels):
        if label.startswith("Q_pipe"):
            control = f(0.0, q[i], p)[3] if valve.sensing == "pipe" else drops[i]
            rows[i] = drops[i] - f(control, q[i], p)[0][valve.output]
    return ca.vertcat(*rows)


@lru_cache(maxsize=64)
def _solver(config: Circuit, params: Parameters, valve, smoothing: float):
    """Rootfinder of the cavitating pair in the scaled unknowns ``u`` for parameters ``(x, v)``."""
    name = f"cavitating_{config.key}"
    f = hm.function("derived", name)
    n_q = len(hm.labels("derived", name, "Q"))
    vals = {**hm.values(config, params, "derived"), "eps_c": smoothing}
    p = hm.vector("derived", name, "p", vals)
    pressure_scale, flow_scale = vals["P_40"], vals["A_1"]
    u = ca.SX.sym("u", 4 + n_q)
    xv = ca.SX.sym("xv", 4)
    w, q = pressure_scale * u[:4], flow_scale * u[4:]
    out = f(x=xv[:2], v=xv[2:], w=w, Q=q, p=p)
    laws = _restriction_laws(config, params, valve, q, out)
    residual = ca.vertcat(out["continuity"] / flow_scale, laws / pressure_scale)
    g = ca.Function("cavitation_residual", [u, xv], [residual])
    solve = ca.rootfinder("cavitation", "newton", g, {"abstol": 1e-12, "max_iter": 200, "error_on_fail": True})
    outputs = ca.Function("cavitation_outputs", [u, xv], [out["F"], out["F_spring"], out["FDS"], out["FDC"],
                                                            out["FDL"], out["P"], q, out["cavity"], out["power"]])
    return solve, outputs, pressure_scale, flow_scale


def state(config: Circuit, params: Parameters, x, v, valve=None, law: str = "exact") -> PairState:
    """The strut pair at compressions ``x`` [m] and velocities ``v`` [m/s] (``[left, right]``) with
    chambers 1 and 3 held at or above ``fluid.vapour_pressure`` (module docstring).

    Raises
    ------
    CavitationError
        If the rootfinder finds no state from the explicit one, naming the motion.
    """
    if law not in LAWS:
        raise ValueError(f"unknown cavitation law {law!r}; valid: {', '.join(LAWS)}")
    explicit = explicit_state(config, params, x, v, valve)
    p_v = params.fluid.vapour_pressure
    if explicit.lowest_cavitating_pressure >= p_v:
        return explicit
    forms = [params.fluid.cavitation_smoothing] + ([0.0] if law == "exact" else [])
    solve, _, pressure_scale, flow_scale = _solver(config, params, valve, forms[0])
    w0 = [max(explicit.pressures[k] - p_v, -pressure_scale) for k in CAVITATING]
    u = np.concatenate([np.array(w0) / pressure_scale, explicit.flows / flow_scale])
    xv = list(x) + list(v)
    for smoothing in forms:
        solve, outputs, *_ = _solver(config, params, valve, smoothing)
        try:
            u = np.array(console.solve(solve, u, xv).full()).ravel()
        except RuntimeError as err:
            raise CavitationError(f"{config.name}: no cavitating state found at strut velocities {list(v)} m/s "
                                  f"({'smooth' if smoothing else 'exact'} law): {str(err).splitlines()[-1]}") from None
    F, Fs, fds, fdc, fdl, P, q, s, power = (np.array(m.full()).ravel() for m in outputs(u, xv))
    if not np.all(np.isfinite(np.concatenate([F, P, q, s]))):
        raise CavitationError(f"{config.name}: the cavitating state at strut velocities {list(v)} m/s is not finite")
    return PairState(F, Fs, {"FDS": fds, "FDC": fdc, "FDL": fdl}, dict(zip(CHAMBER_LABELS, P.tolist())), q, s,
                     dict(zip(("gas_power", "dissipation", "cavity_power"), power.tolist())), bool(np.any(s > 0)))
