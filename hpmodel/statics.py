"""Static properties of every configuration, in both models (thesis section 3.2).

Load capacity, static and charge pressure, gas volume, static deflection,
vertical rate, static roll stiffness (per strut pair, Table 3.3, and per
vehicle with ``N_u`` struts a side), natural frequency; the same over a load
range with and without the ride-height valve (Table 3.4); vertical rate
against stroke and roll stiffness against roll angle (Figs 3.2-3.7), and the
compressible vertical rate (Fig 3.3).

All values come from the generated CasADi functions; see ``docs/errata.md``
for where the derived and published models differ and why.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from hpmodel import configs, console, inputs
from hpmodel import model as hm
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters

__all__ = [
    "bar",
    "circuit_properties",
    "compressible_roll_stiffness",
    "compressible_vertical_rate",
    "GasVolumeError",
    "limits",
    "load_range",
    "nominal_load",
    "operating_point",
    "roll_bar_stiffness",
    "roll_stiffness",
    "static_properties",
    "StaticsError",
    "stiffness",
    "vertical_rate",
]


class GasVolumeError(ValueError):
    """A stroke or roll angle drives a gas volume to zero or below."""


class StaticsError(ValueError):
    """Arguments a static computation cannot take (:mod:`hpmodel.inputs`)."""


def _arguments(config, params, model, values=None, what: str = "") -> tuple:
    """``(config, params, model)`` checked, and ``values`` (strokes, angles, loads) as numbers."""
    config, params, model, _ = inputs.model_arguments(config, params, model, None, StaticsError)
    return config, params, model, None if values is None else inputs.numbers(values, what, StaticsError, scalar=True)


def operating_point(
    config: Circuit, params: Parameters, model: str, load: float | None = None, ride_height_valve: bool = True
) -> dict[str, float]:
    """Symbol values of ``config`` at static load ``load`` [N] (default: the nominal load).

    With the ride-height valve the gas volume stays at its nominal value and the
    pressure carries the load; without it the gas mass of the nominal charge is
    kept (eq 3.1).
    """
    vals = hm.values(config, params, model)
    if load is None:
        return vals
    point = dict(vals, W=float(load))
    if ride_height_valve:
        point["P_40"] = load / (vals["A_1"] - vals["A_3"]) + vals["P_a"]
    else:
        state = hm.evaluate(model, "operating_point", p=hm.vector(model, "operating_point", "p", point))["state"]
        point.update(zip(hm.labels(model, "operating_point", "state", "outputs"), state))
    return point


def _statics(config: Circuit, vals: dict, model: str, x=0.0, theta=0.0) -> dict:
    if not config.published:
        raise StaticsError(
            f"{config.source}: rate curves, load ranges and compressible rates are the thesis' closed "
            "forms of its own circuits; a circuit of yours has its quasi-static stiffness at rest "
            "(hpmodel static --circuit FILE)"
        )
    name = f"statics_{config.key}"
    p = hm.vector(model, name, "p", vals)
    f = hm.function(model, name)
    gas = np.array(f.call({"p": p, "x": x, "theta": theta})["gas_volume"].full()).ravel()
    if np.any(gas <= 0):
        limit = _limit(f, p, x, theta)
        raise GasVolumeError(
            f"{config.name}: stroke x = {x} m, roll angle theta = {theta} rad drive a gas volume to "
            f"{gas.min():.3g} m^3; valid range keeps it positive: {limit}"
        )
    return hm.evaluate(model, name, p=p, x=x, theta=theta)


def _limit(f: ca.Function, p, x, theta) -> str:
    """The stroke or angle at which the (linear) gas volumes vanish."""
    parts = []
    for arg, value, unit, outputs in (("x", x, "m", [0]), ("theta", theta, "rad", [1, 2])):
        if value == 0:
            continue
        g0 = np.array(f.call({"p": p, "x": 0.0, "theta": 0.0})["gas_volume"].full()).ravel()
        g1 = np.array(
            f.call({"p": p, "x": x if arg == "x" else 0.0, "theta": theta if arg == "theta" else 0.0})[
                "gas_volume"
            ].full()
        ).ravel()
        bounds = [g0[i] * value / (g0[i] - g1[i]) for i in outputs if g1[i] < g0[i]]
        parts.append(f"|{arg}| < {min(abs(b) for b in bounds):.4g} {unit}")
    return ", ".join(parts)


def roll_bar_stiffness(params: Parameters, model: str) -> float:
    """UC-RB anti-roll bar [N m/rad] per strut pair: ``vehicle.roll_bar_stiffness``, or where that is 0
    IC-II's static roll stiffness minus UC's (Table 3.3)."""
    if params.vehicle.roll_bar_stiffness:
        return params.vehicle.roll_bar_stiffness
    ref, uc = configs.get(configs.ROLL_BAR_REFERENCE), configs.get("UC")
    reference = _statics(ref, hm.values(ref, params, model), model)["roll_stiffness"][0]
    unconnected = _statics(uc, hm.values(uc, params, model), model)["roll_stiffness"][0]
    return reference - unconnected


def bar(config: Circuit, params: Parameters, model: str) -> float:
    """The anti-roll bar of ``config`` [N m/rad per strut pair]: its file's, else :func:`roll_bar_stiffness` where it
    has one, else 0."""
    own = config.roll_bar_stiffness()
    return own if own is not None else roll_bar_stiffness(params, model)


def limits(params: Parameters, pressure: float, deflection: float, offset: float = 0.0) -> list[str]:
    """What is outside the strut's geometry or practice in a static state: a static deflection longer
    than the stroke (chambers 1 and 3), a static position ``offset`` [m] from the nominal one past the
    ends of the stroke, a gas pressure above ``strut.max_pressure``. Empty when the state is physical."""
    s = params.strut
    stroke = s.chamber1_length + s.chamber3_length
    out = []
    if abs(deflection) > stroke:
        out.append(f"static deflection {deflection:.4g} m is longer than the stroke ({stroke:.4g} m)")
    if offset > s.chamber1_length:
        out.append(
            f"the strut sits {offset:.4g} m compressed from its nominal position, past the end of its "
            f"stroke ({s.chamber1_length:.4g} m): it bottoms out"
        )
    if -offset > s.chamber3_length:
        out.append(
            f"the strut sits {-offset:.4g} m extended from its nominal position, past the end of its "
            f"stroke ({s.chamber3_length:.4g} m): it tops out"
        )
    if pressure > s.max_pressure:
        out.append(
            f"static gas pressure {pressure / 1e6:.4g} MPa is above {s.max_pressure / 1e6:.4g} MPa (strut.max_pressure)"
        )
    return out


def static_properties(config: Circuit, params: Parameters, model: str = "derived") -> dict:
    """One row of static properties of ``config`` (fields as in ``hpmodel static --json``); ``limits``
    lists what is outside the strut's geometry (:func:`limits`), empty for a physical design."""
    config, params, model, _ = _arguments(config, params, model)
    if not config.published:
        return circuit_properties(config, params)
    vals = hm.values(config, params, model)
    s = _statics(config, vals, model)
    bar_rate = bar(config, params, model)
    roll = float(s["roll_stiffness"][0] + bar_rate)
    row = {
        "config": config.name,
        "model": model,
        "load_capacity_kg": s["load"][0] / params.vehicle.gravity,
        "static_pressure_abs_pa": vals["P_40"],
        "charge_pressure_abs_pa": vals["P_C"],
        "gas_volume_m3": vals["V_40"],
        "static_deflection_m": s["static_deflection"][0],
        "vertical_rate_n_per_m": s["vertical_rate"][0],
        "roll_stiffness_nm_per_rad": roll,
        "roll_stiffness_vehicle_nm_per_rad": roll * params.vehicle.struts_per_side,
        "anti_roll_bar_nm_per_rad": bar_rate,
        "natural_frequency_rad_s": s["natural_frequency"][0],
    }
    row = {k: v if isinstance(v, str) else float(v) for k, v in row.items()}
    row["limits"] = limits(params, vals["P_40"], row["static_deflection_m"])
    return row


def stiffness(config: Circuit, params: Parameters) -> dict:
    """The quasi-static stiffness of a circuit at rest (derived model, generated ``stiffness_<key>``: each
    hydraulically connected region one gas spring on the pistons it reaches): ``K`` the matrix at the corners
    [N/m] by label (``K_ll`` ...), each strut's ``vertical_rate`` [N/m] and the ``roll_stiffness`` per strut pair
    [N m/rad] with the body free to heave (the bar not included)."""
    name = f"stiffness_{config.key}"
    out = hm.evaluate("derived", name, p=hm.vector("derived", name, "p", hm.values(config, params, "derived")))
    labels = {port: hm.labels("derived", name, port, "outputs") for port in out}
    return {
        "K": dict(zip(labels["K"], out["K"].tolist())),
        "vertical_rate": dict(zip(labels["vertical_rate"], out["vertical_rate"].tolist())),
        "roll_stiffness": float(out["roll_stiffness"][0]),
    }


def circuit_properties(config: Circuit, params: Parameters) -> dict:
    """One row of static properties of a circuit of the user's (derived model; :func:`stiffness` and the circuit's
    static design): the load each strut carries, each region's static pressure and each gas volume, the left strut's
    vertical rate, the roll stiffness per strut pair and per vehicle, the natural frequency ``sqrt(K g / W)`` of a
    strut carrying its load, and ``limits`` (:func:`limits`)."""
    vals = hm.values(config, params, "derived")
    k = stiffness(config, params)
    bar_ = bar(config, params, "derived")
    roll = k["roll_stiffness"] + bar_
    rate = k["vertical_rate"][f"K_x_{config.ordered_struts[0].suffix}"]
    pressures = {label: value for label, value in vals.items() if label == "P_40" or label.startswith("P_0_")}
    gases = {label: value for label, value in vals.items() if label == "V_40" or label.startswith(("V_40_", "V_0_"))}
    row = {
        "config": config.name,
        "model": "derived",
        "load_capacity_kg": vals["W"] / params.vehicle.gravity,
        **{
            f"static_pressure_{k_}_abs_pa" if k_ != "P_40" else "static_pressure_abs_pa": v
            for k_, v in pressures.items()
        },
        **{
            f"gas_volume_{k_.removeprefix('V_0_').removeprefix('V_40_')}_m3" if k_ != "V_40" else "gas_volume_m3": v
            for k_, v in gases.items()
        },
        "vertical_rate_n_per_m": rate,
        "roll_stiffness_nm_per_rad": roll,
        "roll_stiffness_vehicle_nm_per_rad": roll * params.vehicle.struts_per_side,
        "anti_roll_bar_nm_per_rad": bar_,
        "natural_frequency_rad_s": (rate * params.vehicle.gravity / vals["W"]) ** 0.5,
    }
    row = {key: v if isinstance(v, str) else float(v) for key, v in row.items()}
    row["limits"] = limits(params, max(pressures.values()), vals["x_0"])
    return row


def vertical_rate(
    config: Circuit,
    params: Parameters,
    model: str,
    strokes: ArrayLike,
    load: float | None = None,
    ride_height_valve: bool = True,
) -> np.ndarray:
    """Incompressible vertical rate [N/m] at each stroke [m] (eqs 2.74, 2.80; Figs 3.2, 3.3, 3.7).

    ``load`` [N] and ``ride_height_valve`` select the operating point (see :func:`operating_point`).
    """
    config, params, model, strokes = _arguments(config, params, model, strokes, "strokes [m]")
    vals = operating_point(config, params, model, load, ride_height_valve)
    return np.array([_statics(config, vals, model, x=float(x))["vertical_rate"][0] for x in strokes])


def roll_stiffness(config: Circuit, params: Parameters, model: str, angles: ArrayLike) -> np.ndarray:
    """Roll stiffness [N m/rad] per strut pair at each roll angle [rad] (Figs 3.4-3.6).

    The sprung mass is free to heave at constant load: at each angle the heave
    ``x`` is the root of the heave force (CasADi Newton rootfinder), as the
    ``dx/dtheta`` term of eqs 2.95-2.96 expresses.
    """
    config, params, model, angles = _arguments(config, params, model, angles, "roll angles [rad]")
    bar_rate = bar(config, params, model)
    vals = hm.values(config, params, model)
    name = f"statics_{config.key}"
    f = hm.function(model, name)
    p = hm.vector(model, name, "p", vals)
    heave, angle = ca.SX.sym("x"), ca.SX.sym("theta")
    g = f.call({"p": p, "x": heave, "theta": angle})["heave_force"] / vals["W"]
    solve = ca.rootfinder(
        "free_heave", "newton", ca.Function("G", [heave, angle], [g]), {"abstol": 1e-12, "max_iter": 50}
    )
    out = []
    for t in angles:
        _statics(config, vals, model, theta=float(t))  # gas volumes positive before the heave search
        try:
            x = float(console.solve(solve, 0.0, float(t)))
        except RuntimeError as err:
            raise hm.ModelError(f"{config.name}: no heave equilibrium at roll angle {t} rad: {err}") from None
        out.append(_statics(config, vals, model, x=x, theta=float(t))["roll_stiffness"][0] + bar_rate)
    return np.array(out)


def compressible_vertical_rate(config: Circuit, params: Parameters, model: str, strokes: ArrayLike) -> np.ndarray:
    """Vertical rate [N/m] with compressible oil (eqs 2.70-2.79; Fig 3.3).

    The gas pressure at each stroke is the root of eq 2.70, found by CasADi's
    Newton rootfinder from the incompressible pressure.
    """
    config, params, model, strokes = _arguments(config, params, model, strokes, "strokes [m]")
    vals = hm.values(config, params, model)
    name = f"compressible_rate_type_{'i' if config.strut_type == 'I' else 'ii'}"
    f = hm.function(model, name)
    p = hm.vector(model, name, "p", vals)
    pressure = ca.SX.sym("P_4")
    stroke = ca.SX.sym("x")
    residual = ca.Function(
        "phi", [pressure, stroke], [f(p, stroke, pressure)[0] / vals["P_40"] / vals["V_40"] ** vals["n"]]
    )
    solve = ca.rootfinder("gas_pressure", "newton", residual, {"abstol": 1e-12, "max_iter": 50})
    rates = []
    for x in strokes:
        v4 = vals["V_40"] - (vals["A_1"] - vals["A_3"]) * x
        if v4 <= 0:
            raise GasVolumeError(
                f"{config.name}: stroke x = {x} m drives the gas volume to {v4:.3g} m^3; "
                f"valid range: x < {vals['V_40'] / (vals['A_1'] - vals['A_3']):.4g} m"
            )
        guess = vals["P_40"] * (vals["V_40"] / v4) ** vals["n"]
        try:
            p4 = float(console.solve(solve, guess, x))
        except RuntimeError as err:
            raise hm.ModelError(f"{config.name}: gas pressure at stroke {x} m not found: {err}") from None
        rates.append(hm.evaluate(model, name, p=p, x=x, P_4=p4)["vertical_rate"][0])
    return np.array(rates)


def compressible_roll_stiffness(config: Circuit, params: Parameters, model: str, angles: ArrayLike) -> np.ndarray:
    """Roll stiffness [N m/rad] per strut pair with compressible oil (eqs 2.85-2.104; Figs 3.4-3.5).

    At each angle the gas pressures and the heave solve the generated residuals (CasADi
    Newton rootfinder), continued from the static state in steps of 0.01 rad, halved down
    to 0.00125 rad where Newton fails; UC-RB adds its bar.
    """
    config, params, model, angles = _arguments(config, params, model, angles, "roll angles [rad]")
    vals = hm.values(config, params, model)
    name = f"compressible_roll_{config.key}"
    f = hm.function(model, name)
    p = hm.vector(model, name, "p", vals)
    z, angle = ca.SX.sym("z", 3), ca.SX.sym("theta")
    scale = ca.DM([vals["P_40"] * vals["V_40"] ** vals["n"]] * 2 + [vals["W"]])
    unit = ca.diag(ca.DM([vals["P_40"], vals["P_40"], 0.01]))  # unknowns of order one
    r = f(p, angle, unit @ z)[0] / scale
    solve = ca.rootfinder(
        "compressible_roll", "newton", ca.Function("R", [z, angle], [r]), {"abstol": 1e-12, "max_iter": 50}
    )
    bar_rate = bar(config, params, model)
    out = []
    for t in angles:
        _statics(config, vals, model, theta=float(t))  # gas volumes positive
        state = np.array((unit @ _continue(solve, float(t), config.name)).full()).ravel()
        out.append(hm.evaluate(model, name, p=p, theta=float(t), z=state)["roll_stiffness"][0] + bar_rate)
    return np.array(out)


def _continue(solve: ca.Function, angle: float, name: str, step: float = 0.01) -> ca.DM:
    """Root of ``solve`` at ``angle``, by continuation from the static state (0 rad)."""
    guess = ca.DM([1.0, 1.0, 0.0])
    try:
        for t in np.linspace(0.0, angle, int(np.ceil(abs(angle) / step)) + 1)[1:]:
            guess = console.solve(solve, guess, t)
        return guess
    except RuntimeError as err:
        if step > 0.002:
            return _continue(solve, angle, name, step / 2)
        raise hm.ModelError(
            f"{name}: compressible roll state at {angle} rad not found (Newton failed with steps of {step} rad): {err}"
        ) from None


def load_range(
    config: Circuit, params: Parameters, model: str, loads: ArrayLike, ride_height_valve: bool
) -> list[dict]:
    """Static properties of one strut under each static load [N] (Table 3.4). Without the ride-height
    valve the strut settles ``(V_40,nominal - V_40) / A_e`` from its nominal position (continuity);
    ``limits`` says where that, or the pressure, leaves the strut's geometry (:func:`limits`)."""
    config, params, model, loads = _arguments(config, params, model, loads, "loads [N]")
    inputs.flag(ride_height_valve, "ride_height_valve", StaticsError)
    nominal = hm.values(config, params, model)["V_40"]
    rows = []
    for load in loads:
        point = operating_point(config, params, model, float(load), ride_height_valve)
        s = _statics(config, point, model)
        rows.append(
            {
                "config": config.name,
                "model": model,
                "ride_height_valve": ride_height_valve,
                "static_load_n": float(load),
                "natural_frequency_rad_s": s["natural_frequency"][0],
                "static_stiffness_n_per_m": s["vertical_rate"][0],
                "static_deflection_m": s["static_deflection"][0],
                "static_pressure_abs_pa": point["P_40"],
                "gas_volume_m3": point["V_40"],
                "offset_from_nominal_m": (nominal - point["V_40"]) / (point["A_1"] - point["A_3"]),
            }
        )
        rows[-1] = {k: v if isinstance(v, (str, bool)) else float(v) for k, v in rows[-1].items()}
        rows[-1]["limits"] = limits(
            params, point["P_40"], rows[-1]["static_deflection_m"], rows[-1]["offset_from_nominal_m"]
        )
    return rows


def nominal_load(params: Parameters) -> float:
    """Static load of one strut [N]: a quarter of the sprung weight with ``N_u = 2`` (Table 3.4: 43.5 kN)."""
    return configs.parameter_values(configs.get("UC"), params)["W"]
