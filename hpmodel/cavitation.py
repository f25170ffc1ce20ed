"""Quasi-static strut pair with cavitating chambers (beyond the thesis; ``derive/cavitation.py``).

The thesis' incompressible oil has no pressure floor: at high rebound velocities its orifice drops
exceed the static pressure and a chamber would need a negative absolute pressure. Here the nodes
without gas (chambers 1 and 3 of each strut, a circuit's junctions) cannot fall below the oil's vapour
pressure ``p_v`` (``fluid.vapour_pressure``): a chamber that would is held at ``p_v``, the flow into it is
set by ``P_up - p_v``, and a cavity takes up the rest of its volume change. A circuit whose oil can go
more than one way is taken at rest (its links' volumes at 0), its links' flows solved with the rest.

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

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from hpmodel import console, valves
from hpmodel import model as hm
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters
from hpmodel.suspension import FLOW_SCALE, algebraic_scale

__all__ = ["CavitationError", "explicit_state", "floored", "LAWS", "PairState", "state"]

LAWS = ("exact", "smooth")


class CavitationError(RuntimeError):
    """The cavitating strut pair has no solution from the explicit state."""


@dataclass(frozen=True)
class PairState:
    """The strut pair at one motion: pressures, forces and what cavitates.

    ``components`` holds FDS, FDC, FDL per strut ``[left, right]``; ``pressures`` the absolute
    chamber pressures by label (``P_1l`` ...); ``cavity_rate`` the growth of each cavity
    [m^3/s] (zero where the chamber is full); ``power`` the gas, dissipation and cavity terms;
    ``floored`` the labels of the pressures that may cavitate.
    """

    force: np.ndarray
    spring: np.ndarray
    components: dict[str, np.ndarray]
    pressures: dict[str, float]
    flows: np.ndarray
    cavity_rate: np.ndarray
    power: dict[str, float]
    cavitating: bool
    floored: tuple[str, ...]

    @property
    def lowest_cavitating_pressure(self) -> float:
        """Lowest pressure of the chambers that may cavitate (:attr:`floored`) [Pa], absolute."""
        return min(self.pressures[k] for k in self.floored)

    @property
    def min_pressure(self) -> tuple[float, str]:
        """Lowest absolute oil pressure of the pair [Pa] and its chamber's label."""
        label = min(self.pressures, key=self.pressures.get)
        return self.pressures[label], label


def floored(config: Circuit) -> tuple[str, ...]:
    """The pressures that may cavitate (the nodes without gas), in the order of the generated unknowns ``w``."""
    return tuple("P_" + w.removeprefix("w_") for w in hm.labels("derived", f"cavitating_{config.key}", "w"))


@lru_cache(maxsize=64)
def _links(config: Circuit, params: Parameters):
    """For a circuit with unknowns of a steady motion (its links' flows and its valves' drops, the algebraic unknowns
    of :attr:`Suspension.links`; its inertant links' flows, states ``Q_<branch>`` whose rates vanish): a rootfinder
    of them, scaled (:func:`hpmodel.suspension.algebraic_scale`), at rest (the links' volumes at 0) for ``(x, v)``;
    the number of states, the indices of the flows among them, the number of algebraic unknowns and the scales."""
    name = f"forces_{config.key}"
    f = hm.function("derived", name)
    taken = hm.signature("derived", name)["inputs"]
    states = hm.labels("derived", name, "s") if "s" in taken else []
    flows = [i for i, label in enumerate(states) if label.startswith("Q_")]
    algebraic = np.array(algebraic_scale(tuple(hm.labels("derived", name, "z")) if "z" in taken else ())).ravel()
    scale = np.concatenate([algebraic, np.full(len(flows), FLOW_SCALE)])
    p = hm.vector("derived", name, "p", hm.values(config, params, "derived"))
    u, xv = ca.SX.sym("u", len(scale)), ca.SX.sym("xv", 4)
    s = ca.SX.zeros(len(states))
    for k, i in enumerate(flows):
        s[i] = u[algebraic.size + k] * FLOW_SCALE
    args = {"x": xv[:2], "v": xv[2:], "p": p}
    args.update({"s": s} if states else {})
    args.update({"z": u[: algebraic.size] * algebraic} if algebraic.size else {})
    out = f(**args)
    equations = ([out["residual"] / algebraic] if algebraic.size else []) + (
        [out["rate"][flows] / FLOW_SCALE] if flows else []
    )
    return (
        ca.rootfinder(
            "links",
            "newton",
            ca.Function("link_residual", [u, xv], [ca.vertcat(*equations)]),
            {"abstol": 1e-12, "max_iter": 100, "error_on_fail": True},
        ),
        len(states),
        flows,
        algebraic.size,
        scale,
    )


def explicit_state(
    config: Circuit, params: Parameters, x: Sequence[float], v: Sequence[float], valve: valves.Valve | None = None
) -> PairState:
    """The thesis' explicit strut pair (no pressure floor) at compressions ``x`` and velocities ``v``; a circuit
    with links at rest, its links' flows solved (:func:`_links`)."""
    name = f"forces_{config.key}"
    vals = dict(hm.values(config, params, "derived"))
    if valve is not None:
        vals.update(valve.effective(config, params, "derived", list(v)))
    links = {}
    if {"s", "z"} & set(hm.signature("derived", name)["inputs"]):
        solve, n_s, flows, n_z, scale = _links(config, params)
        try:
            z = np.array(console.solve(solve, np.zeros(solve.size1_in(0)), list(x) + list(v)).full()).ravel()
        except RuntimeError as err:
            raise CavitationError(
                f"{config.name}: its links' flows and valves' drops not found at strut velocities {list(v)} m/s: "
                f"{str(err).splitlines()[-1]}"
            ) from None
        u = z * scale
        states = np.zeros(n_s)
        states[flows] = u[n_z:]
        links = {**({"s": states} if n_s else {}), **({"z": u[:n_z]} if n_z else {})}
    out = hm.evaluate("derived", name, x=list(x), v=list(v), p=hm.vector("derived", name, "p", vals), **links)
    pressures = dict(zip(hm.labels("derived", name, "P", "outputs"), out["P"].tolist()))
    chambers = floored(config)
    return PairState(
        out["F"],
        out["F_spring"],
        {c: out[c] for c in ("FDS", "FDC", "FDL")},
        pressures,
        out["Q"],
        np.zeros(len(chambers)),
        {"gas_power": float(out["power"][0]), "dissipation": float(out["power"][1]), "cavity_power": 0.0},
        False,
        chambers,
    )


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
        p, law = valves.damping_valve_parameters(valve, config, params), valves.LAWS.index(valve.law)
        area = hm.function("common", "damping_valve")
        for i, label in enumerate(labels):
            if label.startswith("Q_orifice_12"):
                a = area(drops[i], p)[law]
                rows[i] = drops[i] - rho * q[i] * ca.fabs(q[i]) / (2 * cd**2 * a**2)
        return ca.vertcat(*rows)
    f = hm.function("derived", "interconnection_valve")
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
    n_q, n_w = (len(hm.labels("derived", name, port)) for port in ("Q", "w"))
    vals = {**hm.values(config, params, "derived"), "eps_c": smoothing}
    p = hm.vector("derived", name, "p", vals)
    pressure_scale = min(v for k, v in vals.items() if k == "P_40" or k.startswith("P_0_"))
    flow_scale = vals["A_1"]
    u = ca.SX.sym("u", n_w + n_q)
    xv = ca.SX.sym("xv", 4)
    w, q = pressure_scale * u[:n_w], flow_scale * u[n_w:]
    states = (
        {"s": ca.DM.zeros(len(hm.labels("derived", name, "s")))}
        if "s" in hm.signature("derived", name)["inputs"]
        else {}
    )
    out = f(x=xv[:2], v=xv[2:], w=w, Q=q, p=p, **states)
    laws = _restriction_laws(config, params, valve, q, out)
    residual = ca.vertcat(out["continuity"] / flow_scale, laws / pressure_scale)
    g = ca.Function("cavitation_residual", [u, xv], [residual])
    solve = ca.rootfinder("cavitation", "newton", g, {"abstol": 1e-12, "max_iter": 200, "error_on_fail": True})
    outputs = ca.Function(
        "cavitation_outputs",
        [u, xv],
        [out["F"], out["F_spring"], out["FDS"], out["FDC"], out["FDL"], out["P"], q, out["cavity"], out["power"]],
    )
    return solve, outputs, pressure_scale, flow_scale


def state(
    config: Circuit,
    params: Parameters,
    x: Sequence[float],
    v: Sequence[float],
    valve: valves.Valve | None = None,
    law: str = "exact",
) -> PairState:
    """The strut pair at compressions ``x`` [m] and velocities ``v`` [m/s] (``[left, right]``) with
    the nodes without gas held at or above ``fluid.vapour_pressure`` (module docstring).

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
    w0 = [max(explicit.pressures[k] - p_v, -pressure_scale) for k in explicit.floored]
    u = np.concatenate([np.array(w0) / pressure_scale, explicit.flows / flow_scale])
    xv = list(x) + list(v)
    for smoothing in forms:
        solve, outputs, *_ = _solver(config, params, valve, smoothing)
        try:
            u = np.array(console.solve(solve, u, xv).full()).ravel()
        except RuntimeError as err:
            raise CavitationError(
                f"{config.name}: no cavitating state found at strut velocities {list(v)} m/s "
                f"({'smooth' if smoothing else 'exact'} law): {str(err).splitlines()[-1]}"
            ) from None
    F, Fs, fds, fdc, fdl, P, q, s, power = (np.array(m.full()).ravel() for m in outputs(u, xv))
    if not np.all(np.isfinite(np.concatenate([F, P, q, s]))):
        raise CavitationError(f"{config.name}: the cavitating state at strut velocities {list(v)} m/s is not finite")
    labels = hm.labels("derived", f"cavitating_{config.key}", "P", "outputs")
    return PairState(
        F,
        Fs,
        {"FDS": fds, "FDC": fdc, "FDL": fdl},
        dict(zip(labels, P.tolist())),
        q,
        s,
        dict(zip(("gas_power", "dissipation", "cavity_power"), power.tolist())),
        bool(np.any(s > 0)),
        explicit.floored,
    )
