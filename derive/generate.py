"""What is generated, and where: the catalogue behind ``python -m derive``.

``generated/derived.py`` and ``generated/published.py`` hold, for their model,

* ``forces_<layout>(x, v, p)``: strut forces and their parts, per strut;
* ``design(p)``: static operating point and charge state of the nominal design;
* ``operating_point(p)``: static state under another load with the gas mass of
  the nominal charge (no ride-height valve);
* ``statics_<layout>(p, x, theta)``: static properties and rate curves;
* ``compressible_rate_type_<t>(p, x, P_4)``: compressible vertical rate and the
  residual whose root is the gas pressure (eqs 2.70, 2.73, 2.79);
* derived only: ``compressible_<layout>(x, v, s, p)``: the compressible strut pair for the time
  domain, chamber pressures and floating pistons as states (``derive/compressible.py``), with
  aerated oil (``derive/fluid.py``);
* derived only: ``cavitating_<layout>(x, v, w, Q, p)``: residuals of the incompressible pair whose
  chambers cannot fall below the vapour pressure (``derive/cavitation.py``).

``generated/common.py`` holds what both models share: the damping valve (eq 3.6), the
roll-plane vehicle (``suspension_motion``, ``vehicle_dynamics``, eqs 2.1-2.5 as derived), its
``tyres`` (linear, or with lift-off), the ``end_stops`` and the aerated oil's ``fluid_properties``;
``generated/errata.py`` holds the errata report as data; ``docs/errata.md``
renders it.
"""
from __future__ import annotations

import pprint
from pathlib import Path

import sympy as sp

from derive import cavitation, closed_form, compressible as comp, errata, fluid, laws, published, struts, vehicle
from derive.cache import ShownStore
from derive.emit import SymbolicFunction, emit_module, input_port, output_port, stamp
from derive.symbols import (
    A_1, A_3, A_12, A_13, A_FP, A_e, C_d, D, D_v, E, G_v, J, L_p, L_s, N_u, P_4, P_40, P_C, P_a, P_ch, P_cl,
    Q, V_2, V_40, V_C, W, K_v, L_1, L_2, d_v, dp, eps_v, g, mu, n, omega, rho, theta, v_l, v_r, x, x_0,
    x_l, x_r, C_t, I_s, I_u, K_e, K_t, L_t, a_y, h_2, m_s, m_u, F_c, m_f, p_eps, v_f, x_10, x_30,
    alpha_0, n_a, p_v, eps_c, k_c, x_b, x_rb, k_b, l_b, c_b, W_t, w_t, P_oil, rho_a, k_f, l_f, c_f, f_f,
)

FORCE_PARAMETERS = (A_1, A_3, A_FP, A_12, A_13, P_40, V_40, P_a, n, rho, C_d, mu, L_p, D, J)
STATIC_PARAMETERS = (A_1, A_3, A_FP, L_s, n, P_a, g, P_40, V_40, V_C)
DESIGN_PARAMETERS = (W, x_0, A_1, A_3, A_FP, n, P_a)
LOAD_PARAMETERS = (W, P_C, V_C, A_1, A_3, A_FP, n, P_a)
COMPRESSIBLE_PARAMETERS = (A_1, A_3, A_FP, n, P_40, V_40, V_2, E)
VEHICLE_PARAMETERS = (m_s, I_s, m_u, I_u, K_t, C_t, L_s, L_t, h_2, K_e, g)
CHAMBER_PARAMETERS = (A_1, A_3, A_FP, A_12, A_13, P_40, V_40, n, rho, C_d, mu, L_p, D, J, E, V_2, x_10, x_30,
                      m_f, F_c, v_f, p_eps, alpha_0, n_a, p_v, P_a, k_f, l_f, c_f, f_f)
CAVITATION_PARAMETERS = FORCE_PARAMETERS + (p_v, eps_c, k_c)
STOP_PARAMETERS = (x_b, x_rb, k_b, l_b, c_b)
TYRE_PARAMETERS = (K_t, C_t, L_t, W_t, w_t)
MODELS = ("derived", "published")
STRUT_TYPES = {"i": A_1 - A_3, "ii": A_1}


def _lr(d: dict, prefix: str) -> dict:
    return {f"{prefix}_{s}": d[s] for s in struts.SIDES}


def _motion_ports():
    return (input_port("x", (x_l, x_r), "strut compressions"),
            input_port("v", (v_l, v_r), "strut compression velocities"))


def _ports_xv():
    return _motion_ports() + (input_port("p", FORCE_PARAMETERS, "parameters"),)


def _clean(expr):
    return sp.sympify(expr).subs(A_e, A_1 - A_3)


def forces(layout: str, model: str) -> SymbolicFunction:
    """Strut forces of ``layout`` in ``model`` as a function of (x, v, p)."""
    if model == "derived":
        m = struts.derive(layout)
        parts = {c: {s: m.components[(c, s)] for s in struts.SIDES} for c in ("FDS", "FDC", "FDL")}
        force, spring = m.force, m.spring
    else:
        f = published.forces(layout)
        parts = {c: f[c] for c in ("FDS", "FDC", "FDL")}
        force, spring = f["force"], f["spring"]
    outputs = [
        output_port("F", {k: _clean(e) for k, e in _lr(force, "F").items()}, "N", "strut force minus static load"),
        output_port("F_spring", {k: _clean(e) for k, e in _lr(spring, "F_s").items()}, "N", "gas-spring part"),
    ] + [output_port(c, {k: _clean(e) for k, e in _lr(parts[c], c).items()}, "N", f"{c} damping component")
         for c in ("FDS", "FDC", "FDL")]
    continuity = struts.derive(layout)
    outputs.append(output_port("V_4", {f"V_4{s}": V_40 - continuity.gas_volume_change[s] for s in struts.SIDES},
                               "m^3", "gas volume of each strut (continuity)"))
    if model == "derived":
        outputs += [
            output_port("P", {f"P_{c}{s}": m.pressures[(c, s)] if c != "4" else m.gas_pressure[s]
                              for s in struts.SIDES for c in "1234"}, "Pa", "chamber pressures"),
            output_port("Q", {f"Q_{r.name}": m.flows[r.name] for r in m.restrictions}, "m^3/s",
                        "restriction flows, upstream to downstream"),
            output_port("dp", {f"dp_{r.name}": m.pressure_drops[r.name] for r in m.restrictions}, "Pa",
                        "restriction pressure drops, upstream minus downstream"),
            output_port("power", {"gas_power": m.gas_power, "dissipation": m.dissipation}, "W",
                        "power stored in the gas springs and dissipated in the restrictions"),
            output_port("energy", {"gas_energy": sum(laws.polytropic_energy(P_40, V_40, m.gas_volume_change[s], n)
                                                     for s in struts.SIDES)}, "J",
                        "energy stored in the gas springs of the pair, zero at static equilibrium"),
        ]
    doc = f"{model.capitalize()} strut forces of the {layout} layout, per strut (incompressible)."
    return SymbolicFunction(f"forces_{layout}", doc, _ports_xv(), tuple(outputs))


def roll_damping(layout: str, model: str) -> SymbolicFunction:
    """Roll damping moment per strut pair against roll velocity (Figs 3.14-3.15)."""
    moment = _clean(closed_form.roll_damping_moment(layout, model))
    return SymbolicFunction(
        f"roll_damping_{layout}", f"Roll damping moment of the {layout} layout ({model} model), per strut pair.",
        (input_port("omega", (omega,), "roll velocity"),
         input_port("p", FORCE_PARAMETERS + (L_s, N_u), "parameters")),
        (output_port("M", {"M_d": moment}, "N m", "roll damping moment"),))


def _vehicle_ports():
    return (input_port("q", vehicle.COORDINATES, "bounce and roll of sprung and unsprung masses"),
            input_port("qd", vehicle.VELOCITIES, "their rates"))


def suspension_motion() -> SymbolicFunction:
    """Strut compressions and velocities of the roll-plane vehicle (section 2.3)."""
    sides = struts.SIDES
    return SymbolicFunction(
        "suspension_motion", "Compression and compression velocity of the struts of each side.",
        _vehicle_ports() + (input_port("p", (L_s,), "strut half track"),),
        (output_port("x", {f"x_{s}": vehicle.strut_compression(s) for s in sides}, "m", "strut compressions"),
         output_port("v", {f"v_{s}": vehicle._rate(vehicle.strut_compression(s)) for s in sides}, "m/s",
                     "strut compression velocities")))


def vehicle_dynamics(roll_axis: str = "cg") -> SymbolicFunction:
    """Accelerations of the 4-DOF roll-plane vehicle (derived eqs 2.1-2.5, :mod:`derive.vehicle`) on
    ``roll_axis`` under given side and tyre forces (the tyre law is chosen by the runtime: :func:`tyres`)."""
    acc = vehicle.equations(tyre_inputs=True, roll_axis=roll_axis)
    name, what = (("vehicle_dynamics", "eqs 2.1-2.5 as derived") if roll_axis == "cg" else
                  (f"vehicle_dynamics_{roll_axis}", "eqs 2.1-2.5 derived with roll about the roll centre"))
    return SymbolicFunction(
        name, f"Accelerations of the roll-plane vehicle ({what}), energies.",
        _vehicle_ports() + (
            input_port("road", vehicle.ROAD, "road inputs under the tyres and their rates"),
            input_port("F", vehicle.SIDE_FORCES, "suspension force of each side"),
            input_port("F_t", vehicle.TYRE_FORCES, "tyre forces, up on the unsprung mass, minus static load"),
            input_port("a_y", (a_y,), "lateral acceleration"),
            input_port("p", VEHICLE_PARAMETERS + vehicle.ROLL_AXES[roll_axis], "vehicle parameters")),
        (output_port("qdd", {f"{q.name}_dd": acc[q] for q in vehicle.COORDINATES}, "SI", "accelerations"),
         output_port("energy", vehicle.energies(roll_axis), "J", "kinetic, tyre, bar and gravity-term energies")))


def tyres() -> SymbolicFunction:
    """Tyre forces of the roll-plane vehicle: the thesis' linear tyres and tyres that cannot pull."""
    sides = struts.SIDES
    return SymbolicFunction(
        "tyres", "Tyre forces (up on the unsprung mass, minus static load): linear (thesis) and with lift-off.",
        _vehicle_ports() + (input_port("road", vehicle.ROAD, "road inputs under the tyres and their rates"),
                            input_port("p", TYRE_PARAMETERS, "tyre parameters and static load")),
        (output_port("linear", {f"F_t{s}": vehicle.tyre_force(s) for s in sides}, "N", "linear point-contact tyres"),
         output_port("contact", {f"F_t{s}": vehicle.tyre_contact_force(s) for s in sides}, "N",
                     "tyres that cannot pull the road (smooth lift-off)")))


def end_stops() -> SymbolicFunction:
    """Bump and rebound stops of one strut per side: force and stored energy (:mod:`derive.laws`)."""
    force, energy = {}, sp.S.Zero
    for s, xs, vs in (("l", x_l, v_l), ("r", x_r, v_r)):
        force[f"F_stop_{s}"] = (laws.end_stop_force(xs, vs, x_b, k_b, l_b, c_b)
                                - laws.end_stop_force(-xs, -vs, x_rb, k_b, l_b, c_b))
        energy += laws.end_stop_energy(xs, x_b, k_b, l_b) + laws.end_stop_energy(-xs, x_rb, k_b, l_b)
    return SymbolicFunction(
        "end_stops", "Bump and rebound stops of one strut per side (progressive elastomer law).",
        _motion_ports() + (input_port("p", STOP_PARAMETERS, "clearances, stiffness, engagement length, damping"),),
        (output_port("F", force, "N", "stop force on the sprung mass (up), per strut"),
         output_port("energy", {"stop_energy": energy}, "J", "elastic energy of the stops of one strut per side")))


def fluid_properties() -> SymbolicFunction:
    """Density and effective bulk modulus of the aerated oil (:mod:`derive.fluid`)."""
    return SymbolicFunction(
        "fluid_properties", "Aerated oil: mixture density and effective bulk modulus against absolute pressure.",
        (input_port("P", (P_oil,), "absolute oil pressure"),
         input_port("p", (rho, rho_a, E, alpha_0, n_a, p_v, P_a), "liquid, air and vapour properties")),
        (output_port("density", {"rho_mix": fluid.density()}, "kg/m^3", "mixture density"),
         output_port("bulk_modulus", {"beta": fluid.bulk_modulus()}, "Pa", "effective bulk modulus")))


def cavitating_pair(layout: str) -> SymbolicFunction:
    """Residuals of the incompressible strut pair with cavitating chambers (:mod:`derive.cavitation`)."""
    m = cavitation.derive(layout)
    names = [r.name for r in struts.LAYOUTS[layout]]
    chambers = cavitation.CHAMBERS
    return SymbolicFunction(
        f"cavitating_{layout}",
        f"Incompressible strut pair of the {layout} layout whose chambers 1 and 3 cannot fall below p_v.",
        _motion_ports() + (
            input_port("w", cavitation.UNKNOWNS, "chamber unknowns: pressure above p_v, or cavity growth"),
            input_port("Q", m.flows, "restriction flows, upstream to downstream"),
            input_port("p", CAVITATION_PARAMETERS, "parameters")),
        (output_port("continuity", {f"c_{c}{s}": m.continuity[(c, s)] for c, s in chambers}, "m^3/s",
                     "liquid continuity of chambers 1 and 3"),
         output_port("law", {f"law_{k}": _clean(m.law[k]) for k in names}, "Pa",
                     "restriction laws: P_up - P_down - dp(Q)"),
         output_port("dp", {f"dp_{k}": m.drops[k] for k in names}, "Pa", "restriction drops P_up - P_down"),
         output_port("P", {f"P_{c}{s}": m.pressures[(c, s)] for s in struts.SIDES for c in "1234"}, "Pa",
                     "absolute chamber pressures"),
         output_port("cavity", {f"s_{c}{s}": m.cavity_rate[(c, s)] for c, s in chambers}, "m^3/s",
                     "cavity growth rates"),
         output_port("F", {k: _clean(e) for k, e in _lr(m.force, "F").items()}, "N", "strut force minus static load"),
         output_port("F_spring", {k: _clean(e) for k, e in _lr(m.spring, "F_s").items()}, "N", "gas-spring part"))
        + tuple(output_port(c, {f"{c}_{s}": _clean(m.components[(c, s)]) for s in struts.SIDES}, "N",
                            f"{c} damping component") for c in ("FDS", "FDC", "FDL"))
        + (output_port("power", {"gas_power": m.gas_power, "dissipation": m.dissipation,
                                 "cavity_power": m.cavity_power}, "W",
                       "gas-spring power, restriction dissipation, work of opening the cavities"),))


def damping_valve() -> SymbolicFunction:
    """Shim-stack damping valve: total flow area against pressure drop, exact and smooth (eq 3.6)."""
    args = (dp, A_12, G_v, P_cl, P_ch)
    return SymbolicFunction(
        "damping_valve", "Total flow area of orifices and damping valve (eq 3.6), exact and smooth.",
        (input_port("dp", (dp,), "pressure drop across the main piston"),
         input_port("p", (A_12, G_v, P_cl, P_ch, eps_v), "orifice area, area ratio, thresholds, smoothing")),
        (output_port("area", {"exact": laws.damping_valve_area(*args),
                              "smooth": laws.damping_valve_area(*args, eps=eps_v)}, "m^2", "total flow area"),))


def compressible_roll(layout: str, model: str) -> SymbolicFunction:
    """Compressible roll stiffness: residuals in (P_4l, P_4r, x) and the stiffness there."""
    c = closed_form.compressible_roll(layout, model)
    return SymbolicFunction(
        f"compressible_roll_{layout}",
        f"Compressible roll stiffness of the {layout} layout ({model} model), per strut pair.",
        (input_port("p", (A_1, A_3, L_s, n, P_40, V_40, V_2, E), "geometry, static state, oil"),
         input_port("theta", (theta,), "suspension roll angle"),
         input_port("z", (struts.GAS["l"], struts.GAS["r"], x), "gas pressures and heave")),
        (output_port("residual", {f"r_{i}": _clean(r) for i, r in enumerate(c["residual"])}, "SI",
                     "zero at the state of roll angle theta"),
         output_port("roll_stiffness", {"K_theta": _clean(c["roll_stiffness"])}, "N m/rad", "roll stiffness")))


VALVE_VARIANTS = (("linear", None), ("cosine", None), ("linear", eps_v), ("cosine", eps_v))
VALVE_LABELS = ("linear", "cosine", "linear_smooth", "cosine_smooth")


def pipe_valve(model: str) -> SymbolicFunction:
    """Interconnecting pipe with a normally-open valve (eqs 2.113-2.114, 3.8-3.11).

    The opening follows the control drop ``dp`` (eq 2.113 linear, eq 2.114 cosine, each exact
    and smooth); ``drop`` is the total drop across valve and pipe at flow ``Q``: derived, the
    valve in series with a pipe of length ``L``; published, eq 3.11 as printed (two pipe
    sections of length ``L``, ``Q^2`` read as ``Q|Q|``). ``sensed`` is the laminar drop of the
    open pipe, one control signal the runtime offers (:mod:`hpmodel.valves`).
    """
    drop, opening, coefficient = {}, {}, {}
    for label, (law, eps) in zip(VALVE_LABELS, VALVE_VARIANTS):
        dv = laws.valve_opening(dp, D, d_v, P_cl, P_ch, law, K_v, eps)
        cd = laws.valve_discharge_coefficient(Q, dv, D, rho, mu, L_1, L_2)
        if model == "derived":
            drop[label] = laws.orifice_meter_drop(Q, dv, D, cd, rho) + laws.pipe_pressure_drop(Q, D, L_p, mu)
        else:
            drop[label] = published.EQUATIONS["3.11"].rhs.subs(Q**2, Q * sp.Abs(Q)).subs({D_v: dv, C_d: cd})
        opening[label], coefficient[label] = dv, cd
    return SymbolicFunction(
        "pipe_valve", f"Pipe with a normally-open valve ({model} model): drop, opening, discharge coefficient.",
        (input_port("dp", (dp,), "pressure drop that drives the valve"),
         input_port("Q", (Q,), "flow through the pipe"),
         input_port("p", (D, d_v, P_cl, P_ch, K_v, eps_v, rho, mu, L_p, L_1, L_2), "valve and pipe")),
        (output_port("drop", drop, "Pa", "total drop across valve and pipe, per valve law"),
         output_port("opening", opening, "m", "valve opening diameter, per valve law"),
         output_port("C_d", coefficient, "1", "Stolz discharge coefficient (eq 3.9), per valve law"),
         output_port("sensed", {"sensed": laws.pipe_pressure_drop(Q, D, L_p, mu)}, "Pa",
                     "laminar drop of the open pipe (eq 2.18)")))


def compressible_pair(layout: str) -> SymbolicFunction:
    """State equations of the compressible strut pair of ``layout`` (:mod:`derive.compressible`)."""
    m = comp.derive(layout)
    return SymbolicFunction(
        f"compressible_{layout}",
        f"Compressible strut pair of the {layout} layout: chamber pressures and floating pistons as states.",
        _motion_ports() + (input_port("s", comp.STATES, "chamber pressures, floating-piston travel and velocity"),
                           input_port("p", CHAMBER_PARAMETERS, "parameters")),
        (output_port("rate", {f"d{k.name}": _clean(m.rates[k]) for k in comp.STATES}, "SI", "state derivatives"),
         output_port("F", {k: _clean(e) for k, e in _lr(m.force, "F").items()}, "N", "strut force minus static load"),
         output_port("V_4", _lr(m.gas_volume, "V_4"), "m^3", "gas volumes"),
         output_port("V_oil", {f"V_{c}{s}": m.oil_volume[(c, s)] for c in "123" for s in struts.SIDES}, "m^3",
                     "oil volumes of the chambers (with half of each pipe they join)"),
         output_port("Q", {f"Q_{k}": e for k, e in m.flows.items()}, "m^3/s", "restriction flows"),
         output_port("power", {"dissipation": m.dissipation}, "W", "power dissipated in the restrictions"),
         output_port("F_seat", _lr(m.seat, "F_seat"), "N", "force of each floating piston's stop")))


def design(model: str) -> SymbolicFunction:
    """Static operating point and charge state of the nominal design."""
    s = closed_form.statics("cross_13", model)
    p40 = sp.solve(sp.Eq(s["load"], W), P_40)[0]
    v40 = closed_form.DESIGN_GAS_VOLUME
    vc = s["charge_volume"].subs(V_40, v40)
    pc = s["charge_pressure"].subs(V_C, s["charge_volume"]).subs({P_40: p40, V_40: v40})
    out = {"P_40": p40, "V_40": v40, "V_C": vc, "P_C": pc}
    return SymbolicFunction("design", f"Nominal static design ({model} model).",
                            (input_port("p", DESIGN_PARAMETERS, "design parameters"),),
                            (output_port("state", {k: _clean(e) for k, e in out.items()}, "SI",
                                         "P_40 [Pa], V_40 [m^3], V_C [m^3], P_C [Pa]"),))


def operating_point(model: str) -> SymbolicFunction:
    """Static state under load ``W`` with the gas of charge (P_C, V_C) and no ride-height valve."""
    s = closed_form.statics("cross_13", model)
    p40 = sp.solve(sp.Eq(s["load"], W), P_40)[0]
    if model == "derived":
        v = sp.Symbol("V", positive=True)
        v40 = sp.solve(sp.Eq(laws.polytropic_pressure(P_C, V_C, v, n), P_40), v)[0]
    else:
        v40 = published.EQUATIONS["3.1"].rhs
    out = {"P_40": p40, "V_40": v40.subs(P_40, p40)}
    return SymbolicFunction("operating_point", f"Static state without ride-height valve ({model} model).",
                            (input_port("p", LOAD_PARAMETERS, "load and charge"),),
                            (output_port("state", {k: _clean(e) for k, e in out.items()}, "SI",
                                         "P_40 [Pa], V_40 [m^3]"),))


def statics(layout: str, model: str) -> SymbolicFunction:
    """Static properties; vertical rate at stroke ``x``; roll stiffness and heave force at
    roll ``theta`` about heave ``x`` (the free-heave state is the root of the heave force)."""
    s = closed_form.statics(layout, model)
    units = {"load": "N", "static_deflection": "m", "vertical_rate": "N/m",
             "roll_stiffness": "N m/rad", "heave_force": "N", "natural_frequency": "rad/s"}
    outputs = tuple(output_port(k, {k: _clean(s[k])}, u, k.replace("_", " ")) for k, u in units.items())
    outputs += (output_port("gas_volume", {k: s[k] for k in ("gas_volume_vertical", "gas_volume_roll_l",
                                                               "gas_volume_roll_r")},
                            "m^3", "gas volume at stroke x, and of each strut at roll angle theta"),)
    return SymbolicFunction(
        f"statics_{layout}", f"Static properties of the {layout} layout ({model} model), per strut pair.",
        (input_port("p", STATIC_PARAMETERS, "geometry and static state"),
         input_port("x", (x,), "common strut compression"),
         input_port("theta", (theta,), "suspension roll angle")),
        outputs)


def compressible_rate(model: str, strut_type: str) -> SymbolicFunction:
    """Residual of the compressible gas pressure (eq 2.70) and the vertical rate there."""
    if model == "derived":
        rate = closed_form.compressible_vertical_rate()
    else:
        rate = published.EQUATIONS["2.73" if strut_type == "i" else "2.79"].rhs
    rate = _clean(rate).subs(A_FP, STRUT_TYPES[strut_type])
    return SymbolicFunction(
        f"compressible_rate_type_{strut_type}",
        f"Compressible vertical rate of a type-{strut_type.upper()} strut ({model} model).",
        (input_port("p", COMPRESSIBLE_PARAMETERS, "geometry, static state, oil"),
         input_port("x", (x,), "strut compression"),
         input_port("P_4", (P_4,), "gas pressure")),
        (output_port("residual", {"phi": closed_form.compressible_gas_pressure_residual()}, "Pa m^3n",
                     "zero at the gas pressure of stroke x"),
         output_port("vertical_rate", {"K_x": rate}, "N/m", "vertical rate")))


def model_module(model: str) -> str:
    """Source of ``generated/<model>.py``."""
    functions = [forces(lay, model) for lay in struts.LAYOUTS]
    functions += [roll_damping(lay, model) for lay in struts.LAYOUTS]
    functions += [pipe_valve(model), design(model), operating_point(model)]
    functions += [statics(lay, model) for lay in struts.LAYOUTS]
    functions += [compressible_rate(model, t) for t in STRUT_TYPES]
    functions += [compressible_roll(lay, model) for lay in struts.LAYOUTS]
    if model == "derived":
        functions += [compressible_pair(lay) for lay in struts.LAYOUTS]
        functions += [cavitating_pair(lay) for lay in struts.LAYOUTS]
    doc = (f"CasADi builders of the {model} model of hpmodel.\n\n"
           "Each function returns a ``casadi.Function``; ``SIGNATURES`` lists the order and\n"
           "units of every input and output.\n")
    return emit_module(doc, functions)


def errata_module(report: dict) -> str:
    """Source of ``generated/errata.py``: the report as a Python literal."""
    body = ('"""Errata report: derived model against printed equations (data)."""\n\n'
            "REPORT = " + pprint.pformat(report, width=110, sort_dicts=False) + "\n")
    return stamp(body) + body


def files(store: ShownStore | None = None) -> dict[str, str]:
    """Every generated file, by path relative to the repository root; the errata's displayed
    differences through ``store`` (:mod:`derive.cache`)."""
    report = errata.report(store)
    md = errata.markdown(report)
    return {
        "generated/__init__.py": stamp(_INIT) + _INIT,
        **{f"generated/{m}.py": model_module(m) for m in MODELS},
        "generated/common.py": emit_module(
            "CasADi builders of what both models share: the damping valve law and the vehicle.\n",
            [damping_valve(), suspension_motion(), *(vehicle_dynamics(axis) for axis in vehicle.ROLL_AXES), tyres(),
             end_stops(), fluid_properties()]),
        "generated/errata.py": errata_module(report),
        "docs/errata.md": stamp(md, "<!--", " -->") + md,
    }


_INIT = '"""Generated CasADi builders; written only by `python -m derive`."""\n'


def write(root: Path, store: ShownStore | None = None) -> list[Path]:
    """Write every generated file below ``root``; return the paths written."""
    written = []
    for rel, text in files(store).items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        written.append(path)
    return written
