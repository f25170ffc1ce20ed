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

from derive import cavitation, closed_form, errata, fluid, full_vehicle, gas, laws, network, published, struts, vehicle
from derive import compressible as comp
from derive.cache import ShownStore
from derive.emit import Port, SymbolicFunction, emit_module, input_port, output_port, stamp
from derive.symbols import (
    A_1,
    A_3,
    A_12,
    A_13,
    A_FP,
    L_1,
    L_2,
    P_4,
    P_40,
    P_C,
    V_2,
    V_40,
    V_C,
    A_e,
    C_d,
    C_t,
    D,
    D_v,
    E,
    F_c,
    G_v,
    I_s,
    I_u,
    J,
    K_e,
    K_t,
    K_v,
    L_p,
    L_s,
    L_t,
    N_u,
    P_a,
    P_ch,
    P_cl,
    P_oil,
    Q,
    W,
    W_t,
    a_y,
    alpha_0,
    c_b,
    c_f,
    d_v,
    dp,
    eps_c,
    eps_v,
    f_f,
    g,
    h_2,
    k_b,
    k_c,
    k_f,
    l_b,
    l_f,
    m_f,
    m_s,
    m_u,
    mu,
    n,
    n_a,
    omega,
    p_eps,
    p_v,
    rho,
    rho_a,
    theta,
    v_f,
    v_l,
    v_r,
    w_t,
    x,
    x_0,
    x_10,
    x_30,
    x_b,
    x_l,
    x_r,
    x_rb,
)
from hpmodel import circuit as hc

STATIC_PARAMETERS = (A_1, A_3, A_FP, L_s, n, P_a, g, P_40, V_40, V_C)
DESIGN_PARAMETERS = (W, x_0, A_1, A_3, A_FP, n, P_a)
LOAD_PARAMETERS = (W, P_C, V_C, A_1, A_3, A_FP, n, P_a)
COMPRESSIBLE_PARAMETERS = (A_1, A_3, A_FP, n, P_40, V_40, V_2, E)
VEHICLE_PARAMETERS = (m_s, I_s, m_u, I_u, K_t, C_t, L_s, L_t, h_2, K_e, g)
STOP_PARAMETERS = (x_b, x_rb, k_b, l_b, c_b)
TYRE_PARAMETERS = (K_t, C_t, L_t, W_t, w_t)
MODELS = ("derived", "published")
#: units of the static gas state and charge of the design functions
STATE_UNITS = {"P_40": "Pa", "V_40": "m^3", "V_C": "m^3", "P_C": "Pa"}
#: units of the compressible roll residuals: derived, the polytropic invariants of the two gases ``P V^n`` and the
#: vertical force; published, eq 2.90's volume, eq 2.91's pressure sum and the heave
COMPRESSIBLE_ROLL_RESIDUAL_UNITS = {"derived": ("Pa m^(3n)", "Pa m^(3n)", "N"), "published": ("m^3", "Pa", "m")}
STRUT_TYPES = {"i": A_1 - A_3, "ii": A_1}


def _lr(d: dict, prefix: str) -> dict:
    return {f"{prefix}_{s}": d[s] for s in struts.SIDES}


def _motion_ports(suffixes=struts.SIDES):
    return (
        input_port("x", tuple(network.position(s) for s in suffixes), "strut compressions"),
        input_port("v", tuple(network.velocity(s) for s in suffixes), "strut compression velocities"),
    )


def _clean(expr):
    return sp.sympify(expr).subs(A_e, A_1 - A_3)


#: the order in which the thesis' symbols stand in a parameter port; a circuit's own symbols follow by name
ORDER = (
    A_1,
    A_3,
    A_FP,
    A_12,
    A_13,
    P_40,
    V_40,
    P_a,
    n,
    rho,
    C_d,
    mu,
    L_p,
    D,
    J,
    E,
    V_2,
    x_10,
    x_30,
    m_f,
    F_c,
    v_f,
    p_eps,
    alpha_0,
    n_a,
    p_v,
    k_f,
    l_f,
    c_f,
    f_f,
    eps_c,
    k_c,
    L_s,
    N_u,
    W,
    x_0,
)


def parameter_port(outputs, taken=()) -> Port:
    """The parameter port ``p`` of a function with ``outputs``: every symbol they use but those of the other
    ports (``taken``), the thesis' in :data:`ORDER`, then the circuit's own by name."""
    used = set().union(*(sp.sympify(e).free_symbols for port in outputs for e in port.items)) - set(taken)
    extra = sorted((s for s in used if s not in ORDER), key=lambda s: s.name)
    return input_port("p", tuple(s for s in ORDER if s in used) + tuple(extra), "parameters")


def _labels(circuit: hc.Circuit) -> list[tuple[str, str]]:
    """(pressure label, node or gas label) in output order: each strut's chambers and gas, then the others."""
    out = []
    for s in circuit.ordered_struts:
        out += [(f"P_{c}{s.suffix}", f"{c}{s.suffix}") for c in (*s.chambers, *(("4",) if s.has_gas else ()))]
    return out + [(f"P_{nd.label}", nd.label) for nd in circuit.nodes if nd.kind != "chamber"]


def _volumes(m: network.Network) -> dict:
    return {f"V_{label}": m.gas_volume[label] for label in m.gas_volume}


#: units of a circuit state's rate, by the start of its name: a link's volume, an inertant flow, a gas temperature
_RATE_UNITS = {"V_": "m^3/s", "Q_": "m^3/s^2", "T_": "K/s"}


def _kinetic(expr: sp.Expr, what: str) -> dict:
    """``{"oil_kinetic_<what>": expr}`` where the oil's inertia enters (``expr`` not zero), else nothing."""
    return {} if expr == 0 else {f"oil_kinetic_{what}": expr}


def forces(circuit: hc.Circuit, model: str, gas: str = "polytropic") -> SymbolicFunction:
    """Strut forces of ``circuit`` in ``model`` as a function of (x, v[, s, z], p): derived, the circuit's
    network (:mod:`derive.network`) with the gas law ``gas`` (``forces_<key>_thermal``: the gases' temperatures among
    the states ``s``); published, the printed equations of its thesis layout."""
    m = network.derive(circuit, gas)
    sides = m.suffixes
    inertant = any(s.name.startswith("Q_") for s in m.states)  # the inertant links' flows, states
    if model == "derived":
        parts = {c: {s: m.components[(c, s)] for s in sides} for c in network.COMPONENTS}
        force, spring = m.force, m.spring
    else:
        f = published.forces(circuit.published)
        parts = {c: f[c] for c in network.COMPONENTS}
        force, spring = f["force"], f["spring"]
    lr = lambda d, prefix: {f"{prefix}_{s}": d[s] for s in sides}  # noqa: E731
    outputs = [
        output_port("F", {k: _clean(e) for k, e in lr(force, "F").items()}, "N", "strut force minus static load"),
        output_port("F_spring", {k: _clean(e) for k, e in lr(spring, "F_s").items()}, "N", "gas-spring part"),
    ] + [
        output_port(c, {k: _clean(e) for k, e in lr(parts[c], c).items()}, "N", f"{c} damping component")
        for c in network.COMPONENTS
    ]
    outputs.append(output_port("V_4", _volumes(m), "m^3", "gas volumes (continuity)"))
    if model == "derived":
        outputs += [
            output_port("P", {name: m.pressures[label] for name, label in _labels(circuit)}, "Pa", "chamber pressures"),
            output_port(
                "Q",
                {f"Q_{r.name}": m.flows[r.name] for r in m.elements},
                "m^3/s",
                "restriction flows, upstream to downstream",
            ),
            output_port(
                "dp",
                {f"dp_{r.name}": m.pressure_drops[r.name] for r in m.elements},
                "Pa",
                "restriction pressure drops, upstream minus downstream",
            ),
            output_port(
                "power",
                {
                    "gas_power": m.gas_power,
                    "dissipation": m.dissipation,
                    **_kinetic(m.kinetic_power, "power"),
                    **({"heat_flow": m.heat_flow} if gas == "thermal" else {}),
                },
                "W",
                "power stored in the gas springs and dissipated in the restrictions"
                + (", the oil's kinetic power" if m.kinetic_power != 0 else "")
                + (", the heat from the gases to their walls" if gas == "thermal" else ""),
            ),
            output_port(
                "energy",
                {"gas_energy": m.energy, **_kinetic(m.kinetic_energy, "energy")},
                "J",
                "energy stored in the gas springs, zero at static equilibrium"
                + (", the oil's kinetic energy" if m.kinetic_energy != 0 else ""),
            ),
        ]
        if m.states:
            outputs.append(
                output_port(
                    "rate",
                    {f"d{s.name}": m.rates[s] for s in m.states},
                    {f"d{s.name}": _RATE_UNITS[s.name[:2]] for s in m.states},
                    "rates of the volumes the links pass"
                    + (", of the inertant links' flows" if inertant else "")
                    + (", of the gases' temperatures" if gas == "thermal" else ""),
                )
            )
        if m.algebraic:
            outputs += [
                output_port(
                    "residual",
                    {f"r_{z.name}": r for z, r in zip(m.algebraic, m.residuals)},
                    {f"r_{z.name}": u for z, u in zip(m.algebraic, m.residual_units)},
                    "laws of the links (z - Q(P_up - P_down)) and of the valves whose drops are unknowns "
                    "(zero on the solution)",
                ),
            ]
    ports = _motion_ports(sides)
    if model == "derived" and m.accelerations:
        ports += (input_port("a", m.accelerations, "strut compression accelerations (the oil's inertia)"),)
    if model == "derived" and m.states:
        what = (
            "volumes the links have passed"
            + (", the inertant links' flows" if inertant else "")
            + (", the gases' temperatures" if gas == "thermal" else "")
        )
        ports += (input_port("s", m.states, what),)
    if model == "derived" and m.algebraic:
        ports += (input_port("z", m.algebraic, "flows of the links, drops of the damping valves in the tree"),)
    taken = [s for port in ports for s in port.items]
    name = circuit.published if model == "published" else circuit.key
    doc = f"{model.capitalize()} strut forces of the {name} circuit, per strut (incompressible)."
    if gas != "polytropic":
        name, doc = f"{name}_{gas}", doc[:-1] + f", {gas} gas (derive/gas.py)."
    return SymbolicFunction(f"forces_{name}", doc, ports + (parameter_port(outputs, taken),), tuple(outputs))


def roll_damping(circuit: hc.Circuit, model: str) -> SymbolicFunction:
    """Roll damping moment per strut pair against roll velocity (Figs 3.14-3.15)."""
    name = circuit.published if model == "published" else circuit.key
    moment = _clean(closed_form.roll_damping_moment(circuit, model))
    outputs = (output_port("M", {"M_d": moment}, "N m", "roll damping moment"),)
    omega_port = input_port("omega", (omega,), "roll velocity")
    return SymbolicFunction(
        f"roll_damping_{name}",
        f"Roll damping moment of the {name} circuit ({model} model), per strut pair.",
        (omega_port, parameter_port(outputs, omega_port.items)),
        outputs,
    )


def _vehicle_ports():
    return (
        input_port("q", vehicle.COORDINATES, "bounce and roll of sprung and unsprung masses"),
        input_port("qd", vehicle.VELOCITIES, "their rates"),
    )


def suspension_motion() -> SymbolicFunction:
    """Strut compressions and velocities of the roll-plane vehicle (section 2.3)."""
    sides = struts.SIDES
    return SymbolicFunction(
        "suspension_motion",
        "Compression and compression velocity of the struts of each side.",
        _vehicle_ports() + (input_port("p", (L_s,), "strut half track"),),
        (
            output_port("x", {f"x_{s}": vehicle.strut_compression(s) for s in sides}, "m", "strut compressions"),
            output_port(
                "v",
                {f"v_{s}": vehicle.time_rate(vehicle.strut_compression(s)) for s in sides},
                "m/s",
                "strut compression velocities",
            ),
        ),
    )


def vehicle_dynamics(roll_axis: str = "cg") -> SymbolicFunction:
    """Accelerations of the 4-DOF roll-plane vehicle (derived eqs 2.1-2.5, :mod:`derive.vehicle`) on
    ``roll_axis`` under given side and tyre forces (the tyre law is chosen by the runtime: :func:`tyres`)."""
    acc = vehicle.equations(tyre_inputs=True, roll_axis=roll_axis)
    name, what = (
        ("vehicle_dynamics", "eqs 2.1-2.5 as derived")
        if roll_axis == "cg"
        else (f"vehicle_dynamics_{roll_axis}", "eqs 2.1-2.5 derived with roll about the roll centre")
    )
    return SymbolicFunction(
        name,
        f"Accelerations of the roll-plane vehicle ({what}), energies.",
        _vehicle_ports()
        + (
            input_port("road", vehicle.ROAD, "road inputs under the tyres and their rates"),
            input_port("F", vehicle.SIDE_FORCES, "suspension force of each side"),
            input_port("F_t", vehicle.TYRE_FORCES, "tyre forces, up on the unsprung mass, minus static load"),
            input_port("a_y", (a_y,), "lateral acceleration"),
            input_port("p", VEHICLE_PARAMETERS + vehicle.ROLL_AXES[roll_axis], "vehicle parameters"),
        ),
        (
            output_port(
                "qdd",
                {f"{q.name}_dd": acc[q] for q in vehicle.COORDINATES},
                {f"{q.name}_dd": "rad/s^2" if q.name.startswith("theta") else "m/s^2" for q in vehicle.COORDINATES},
                "accelerations",
            ),
            output_port("energy", vehicle.energies(roll_axis), "J", "kinetic, tyre, bar and gravity-term energies"),
        ),
    )


def tyres() -> SymbolicFunction:
    """Tyre forces of the roll-plane vehicle: the thesis' linear tyres and tyres that cannot pull."""
    sides = struts.SIDES
    return SymbolicFunction(
        "tyres",
        "Tyre forces (up on the unsprung mass, minus static load): linear (thesis) and with lift-off.",
        _vehicle_ports()
        + (
            input_port("road", vehicle.ROAD, "road inputs under the tyres and their rates"),
            input_port("p", TYRE_PARAMETERS, "tyre parameters and static load"),
        ),
        (
            output_port("linear", {f"F_t{s}": vehicle.tyre_force(s) for s in sides}, "N", "linear point-contact tyres"),
            output_port(
                "contact",
                {f"F_t{s}": vehicle.tyre_contact_force(s) for s in sides},
                "N",
                "tyres that cannot pull the road (smooth lift-off)",
            ),
        ),
    )


def _full_ports(model: str):
    qs = full_vehicle.coordinates(model)
    rates = tuple(full_vehicle.VELOCITIES[full_vehicle.COORDINATES.index(q)] for q in qs)
    return (
        input_port("q", qs, "bounce, roll and pitch of the body; bounce and roll of each axle"),
        input_port("qd", rates, "their rates"),
    )


def _full_road():
    return input_port("road", full_vehicle.ROAD + full_vehicle.ROAD_RATES, "road inputs under the tyres, their rates")


def full_motion() -> SymbolicFunction:
    """Strut compressions and velocities of the full vehicle at its corners (:mod:`derive.full_vehicle`)."""
    corners = full_vehicle.CORNERS
    x = {f"x_{c}": full_vehicle.strut_compression(c) for c in corners}
    return SymbolicFunction(
        "full_motion",
        "Compression and compression velocity of the struts of each corner of the full vehicle.",
        _full_ports("full") + (input_port("p", (L_s, *full_vehicle.l_a.values()), "strut half track, axles"),),
        (
            output_port("x", x, "m", "strut compressions"),
            output_port(
                "v", {f"v_{c}": full_vehicle.time_rate(e) for c, e in zip(corners, x.values())}, "m/s", "velocities"
            ),
        ),
    )


def full_tyres() -> SymbolicFunction:
    """Tyre forces at the corners of the full vehicle: linear, and tyres that cannot pull."""
    corners = full_vehicle.CORNERS
    return SymbolicFunction(
        "full_tyres",
        "Tyre forces of the full vehicle (up on the axle, minus static load): linear and with lift-off.",
        _full_ports("full") + (_full_road(), input_port("p", full_vehicle.TYRE_PARAMETERS, "tyres, static loads")),
        (
            output_port("linear", {f"F_t{c}": full_vehicle.tyre_force(c) for c in corners}, "N", "linear tyres"),
            output_port(
                "contact",
                {f"F_t{c}": full_vehicle.tyre_contact_force(c) for c in corners},
                "N",
                "tyres that cannot pull the road (smooth lift-off)",
            ),
        ),
    )


def full_dynamics(model: str, roll_axis: str = "cg") -> SymbolicFunction:
    """Accelerations of the full vehicle (``model = "full"``) or its pitch plane (``"pitch"``) on ``roll_axis`` under
    given corner and tyre forces (:func:`derive.full_vehicle.equations`)."""
    acc = full_vehicle.equations(model, roll_axis)
    qs = full_vehicle.coordinates(model)
    angle = lambda q: q.name.startswith(("theta", "phi"))
    suffix = "" if roll_axis == "cg" else f"_{roll_axis}"
    return SymbolicFunction(
        f"vehicle_dynamics_{model}{suffix}",
        f"Accelerations of the {'7-DOF full vehicle' if model == 'full' else 'pitch-plane vehicle'}, energies.",
        _full_ports(model)
        + (
            _full_road(),
            input_port("F", full_vehicle.FORCES, "suspension force of each corner"),
            input_port("F_t", full_vehicle.TYRE_FORCES, "tyre forces, up on the axle, minus static load"),
            input_port("a", (a_y, full_vehicle.a_x), "lateral and longitudinal acceleration"),
            input_port("p", full_vehicle.PARAMETERS + full_vehicle.ROLL_AXES[roll_axis], "vehicle parameters"),
        ),
        (
            output_port(
                "qdd",
                {f"{q.name}_dd": acc[q] for q in qs},
                {f"{q.name}_dd": "rad/s^2" if angle(q) else "m/s^2" for q in qs},
                "accelerations",
            ),
            output_port(
                "energy", full_vehicle.energies(model, roll_axis), "J", "kinetic, tyre, bar and gravity-term energies"
            ),
        ),
    )


def end_stops() -> SymbolicFunction:
    """Bump and rebound stops of one strut per side: force and stored energy (:mod:`derive.laws`)."""
    force, energy = {}, sp.S.Zero
    for s, xs, vs in (("l", x_l, v_l), ("r", x_r, v_r)):
        force[f"F_stop_{s}"] = laws.end_stop_force(xs, vs, x_b, k_b, l_b, c_b) - laws.end_stop_force(
            -xs, -vs, x_rb, k_b, l_b, c_b
        )
        energy += laws.end_stop_energy(xs, x_b, k_b, l_b) + laws.end_stop_energy(-xs, x_rb, k_b, l_b)
    return SymbolicFunction(
        "end_stops",
        "Bump and rebound stops of one strut per side (progressive elastomer law).",
        _motion_ports() + (input_port("p", STOP_PARAMETERS, "clearances, stiffness, engagement length, damping"),),
        (
            output_port("F", force, "N", "stop force on the sprung mass (up), per strut"),
            output_port("energy", {"stop_energy": energy}, "J", "elastic energy of the stops of one strut per side"),
        ),
    )


def fluid_properties() -> SymbolicFunction:
    """Density and effective bulk modulus of the aerated oil (:mod:`derive.fluid`)."""
    return SymbolicFunction(
        "fluid_properties",
        "Aerated oil: mixture density and effective bulk modulus against absolute pressure.",
        (
            input_port("P", (P_oil,), "absolute oil pressure"),
            input_port("p", (rho, rho_a, E, alpha_0, n_a, p_v, P_a), "liquid, air and vapour properties"),
        ),
        (
            output_port("density", {"rho_mix": fluid.density()}, "kg/m^3", "mixture density"),
            output_port("bulk_modulus", {"beta": fluid.bulk_modulus()}, "Pa", "effective bulk modulus"),
        ),
    )


def gas_properties() -> SymbolicFunction:
    """Nitrogen's properties of the Benedict-Webb-Rubin equation of state (:mod:`derive.gas`; the ideal gas with
    the departure constants zero)."""
    props = gas.properties()
    props["P"] = props.pop("p")
    units = {
        "P": "Pa",
        "Z": "1",
        "dp_dT": "Pa/K",
        "dp_drho": "Pa m^3/kg",
        "c_v": "J/(kg K)",
        "c_p": "J/(kg K)",
        "kappa": "1",
    }
    return SymbolicFunction(
        "gas_properties",
        "Gas properties against density and temperature (Benedict-Webb-Rubin; ideal with zero departures).",
        (
            input_port("rho", (gas.rho_g,), "gas density"),
            input_port("T", (gas.T_g,), "gas temperature"),
            input_port("p", gas.CONSTANTS, "constants of the equation of state"),
        ),
        tuple(output_port(k, {k: props[k]}, units[k], k) for k in units)
        + (output_port("u", {"u": gas.internal_energy()}, "J/kg", "internal energy per unit mass"),),
    )


def cavitating(circuit: hc.Circuit) -> SymbolicFunction:
    """Residuals of the incompressible circuit with cavitating chambers (:mod:`derive.cavitation`)."""
    m = cavitation.derive(circuit)
    net = network.derive(circuit)
    names = [r.name for r in net.elements]
    nodes = cavitation.chambers(circuit)
    sides = net.suffixes
    lr = lambda d, prefix: {f"{prefix}_{s}": d[s] for s in sides}  # noqa: E731
    outputs = (
        (
            output_port(
                "continuity",
                {f"c_{nd.label}": m.continuity[nd.label] for nd in nodes},
                "m^3/s",
                "liquid continuity of the nodes without gas",
            ),
            output_port(
                "law",
                {f"law_{k}": _clean(m.law[k]) for k in names},
                {f"law_{k}": e.law_unit for k, e in zip(names, net.elements)},
                "restriction laws: P_up - P_down - dp(Q) (a check valve's: Q - Q(P_up - P_down))",
            ),
            output_port("dp", {f"dp_{k}": m.drops[k] for k in names}, "Pa", "restriction drops P_up - P_down"),
            output_port(
                "P", {name: m.pressures[label] for name, label in _labels(circuit)}, "Pa", "absolute chamber pressures"
            ),
            output_port(
                "cavity", {f"s_{nd.label}": m.cavity_rate[nd.label] for nd in nodes}, "m^3/s", "cavity growth rates"
            ),
            output_port("F", {k: _clean(e) for k, e in lr(m.force, "F").items()}, "N", "strut force minus static load"),
            output_port("F_spring", {k: _clean(e) for k, e in lr(m.spring, "F_s").items()}, "N", "gas-spring part"),
        )
        + tuple(
            output_port(c, {f"{c}_{s}": _clean(m.components[(c, s)]) for s in sides}, "N", f"{c} damping component")
            for c in network.COMPONENTS
        )
        + (
            output_port(
                "power",
                {"gas_power": m.gas_power, "dissipation": m.dissipation, "cavity_power": m.cavity_power},
                "W",
                "gas-spring power, restriction dissipation, work of opening the cavities",
            ),
        )
    )
    ports = _motion_ports(sides) + (
        input_port("w", cavitation.unknowns(circuit), "chamber unknowns: pressure above p_v, or cavity growth"),
        input_port("Q", m.flows, "restriction flows, upstream to downstream"),
    )
    if net.states:
        ports += (input_port("s", net.states, "volumes the links have passed"),)
    return SymbolicFunction(
        f"cavitating_{circuit.key}",
        f"Incompressible {circuit.key} circuit whose nodes without gas cannot fall below p_v.",
        ports + (parameter_port(outputs, [s for port in ports for s in port.items]),),
        outputs,
    )


def damping_valve() -> SymbolicFunction:
    """Shim-stack damping valve: total flow area against pressure drop, exact and smooth (eq 3.6)."""
    args = (dp, A_12, G_v, P_cl, P_ch)
    return SymbolicFunction(
        "damping_valve",
        "Total flow area of orifices and damping valve (eq 3.6), exact and smooth.",
        (
            input_port("dp", (dp,), "pressure drop across the main piston"),
            input_port("p", (A_12, G_v, P_cl, P_ch, eps_v), "orifice area, area ratio, thresholds, smoothing"),
        ),
        (
            output_port(
                "area",
                {"exact": laws.damping_valve_area(*args), "smooth": laws.damping_valve_area(*args, eps=eps_v)},
                "m^2",
                "total flow area",
            ),
        ),
    )


def compressible_roll(layout: str, model: str) -> SymbolicFunction:
    """Compressible roll stiffness: residuals in (P_4l, P_4r, x) and the stiffness there."""
    c = closed_form.compressible_roll(layout, model)
    return SymbolicFunction(
        f"compressible_roll_{layout}",
        f"Compressible roll stiffness of the {layout} layout ({model} model), per strut pair.",
        (
            input_port("p", (A_1, A_3, L_s, n, P_40, V_40, V_2, E), "geometry, static state, oil"),
            input_port("theta", (theta,), "suspension roll angle"),
            input_port("z", (struts.GAS["l"], struts.GAS["r"], x), "gas pressures and heave"),
        ),
        (
            output_port(
                "residual",
                {f"r_{i}": _clean(r) for i, r in enumerate(c["residual"])},
                dict(zip(("r_0", "r_1", "r_2"), COMPRESSIBLE_ROLL_RESIDUAL_UNITS[model])),
                "zero at the state of roll angle theta",
            ),
            output_port("roll_stiffness", {"K_theta": _clean(c["roll_stiffness"])}, "N m/rad", "roll stiffness"),
        ),
    )


VALVE_VARIANTS = (("linear", None), ("cosine", None), ("linear", eps_v), ("cosine", eps_v))
VALVE_LABELS = ("linear", "cosine", "linear_smooth", "cosine_smooth")


def interconnection_valve(model: str) -> SymbolicFunction:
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
        "interconnection_valve",
        f"Pipe with a normally-open valve ({model} model): drop, opening, discharge coefficient.",
        (
            input_port("dp", (dp,), "pressure drop that drives the valve"),
            input_port("Q", (Q,), "flow through the pipe"),
            input_port("p", (D, d_v, P_cl, P_ch, K_v, eps_v, rho, mu, L_p, L_1, L_2), "valve and pipe"),
        ),
        (
            output_port("drop", drop, "Pa", "total drop across valve and pipe, per valve law"),
            output_port("opening", opening, "m", "valve opening diameter, per valve law"),
            output_port("C_d", coefficient, "1", "Stolz discharge coefficient (eq 3.9), per valve law"),
            output_port(
                "sensed",
                {"sensed": laws.pipe_pressure_drop(Q, D, L_p, mu)},
                "Pa",
                "laminar drop of the open pipe (eq 2.18)",
            ),
        ),
    )


def compressible(circuit: hc.Circuit, gas: str = "polytropic") -> SymbolicFunction:
    """State equations of the compressible circuit (:mod:`derive.compressible`) with the gas law ``gas``
    (``compressible_<key>_thermal``: the struts' gases' temperatures among the states)."""
    m = comp.derive(circuit, gas)
    sides = tuple(s.suffix for s in circuit.ordered_struts)
    lr = lambda d, prefix: {f"{prefix}_{s}": d[s] for s in d}  # noqa: E731
    unit = {"P_": "Pa/s", "yd_": "m/s^2", "y_": "m/s", **_RATE_UNITS}
    inertant = any(k.name.startswith("Q_") for k in m.states)
    rate_unit = {f"d{k.name}": next(u for p, u in unit.items() if k.name.startswith(p)) for k in m.states}
    outputs = (
        output_port("rate", {f"d{k.name}": _clean(m.rates[k]) for k in m.states}, rate_unit, "state derivatives"),
        output_port("F", {k: _clean(e) for k, e in lr(m.force, "F").items()}, "N", "strut force minus static load"),
        output_port("V_4", {f"V_{k}": e for k, e in m.gas_volume.items()}, "m^3", "gas volumes"),
        output_port(
            "V_oil",
            {f"V_{k.name[2:]}": m.oil_volume[k.name[2:]] for k in comp.pressure_states(circuit)},
            "m^3",
            "oil volumes of the nodes (with half of each pipe they join)",
        ),
        output_port("Q", {f"Q_{k}": e for k, e in m.flows.items()}, "m^3/s", "restriction flows"),
        output_port("power", {"dissipation": m.dissipation}, "W", "power dissipated in the restrictions"),
        output_port("F_seat", lr(m.seat, "F_seat"), "N", "force of each floating piston's stop"),
    )
    ports = _motion_ports(sides) + (
        input_port(
            "s",
            m.states,
            "node pressures, floating-piston travel and velocity"
            + (", inertant branches' flows" if inertant else "")
            + (", the gases' temperatures" if gas == "thermal" else ""),
        ),
    )
    suffix, what = ("", "") if gas == "polytropic" else (f"_{gas}", f", {gas} gas (derive/gas.py)")
    return SymbolicFunction(
        f"compressible_{circuit.key}{suffix}",
        f"Compressible {circuit.key} circuit: node pressures and floating pistons as states{what}.",
        ports + (parameter_port(outputs, [s for port in ports for s in port.items]),),
        outputs,
    )


def circuit_design(circuit: hc.Circuit) -> SymbolicFunction:
    """Static state of a circuit under the strut load ``W``: each region's pressure from the struts' force
    balance (:func:`derive.network.static_pressures`), each strut's gas volume by the thesis' design rule
    ``V_40 = n A_FP x_0`` (eq 3.4) unless the circuit sets it, each accumulator's from its charge."""
    net = network.derive(circuit)
    strut_syms = {s.name: network.strut_symbols(circuit, s) for s in circuit.struts}
    regions = network.region_of(circuit)
    out = {}
    solved = network.static_solution(circuit, strut_syms)
    for region, symbol_ in net.static_pressure.items():
        out[symbol_.name] = solved[region]
    for s in circuit.ordered_struts:
        if s.has_gas:
            label, settings = f"4{s.suffix}", dict(s.settings)
            name = net.static_volume[label].name
            value = (
                network.symbol(f"V_s_{s.name}", "m^3", f"static gas volume of strut {s.name} (set)")
                if "static_gas_volume" in settings
                else n * strut_syms[s.name]["floating_piston_area"] * x_0
            )
            out[name] = value
    for acc in circuit.accumulators:
        settings = dict(acc.settings)
        if "gas_volume" not in settings:
            index = network.polytropic_index(circuit, acc.name)
            charge_p = network.symbol(circuit.accumulator_symbol(acc, "charge_pressure"), "Pa", "charge pressure")
            charge_v = network.symbol(circuit.accumulator_symbol(acc, "charge_volume"), "m^3", "charge volume")
            out[net.static_volume[acc.name].name] = charge_v * (charge_p / solved[regions[acc.name].name]) ** (
                1 / index
            )
    units = {k: "Pa" if k.startswith("P_") else "m^3" for k in out}
    outputs = (
        output_port(
            "state",
            {k: _clean(e) for k, e in out.items()},
            units,
            "static pressures of the regions, static gas volumes",
        ),
    )
    return SymbolicFunction(
        f"design_{circuit.key}",
        f"Static state of the {circuit.key} circuit (derived model).",
        (parameter_port(outputs),),
        outputs,
    )


def design(model: str) -> SymbolicFunction:
    """Static operating point and charge state of the nominal design."""
    s = closed_form.statics("cross_13", model)
    p40 = sp.solve(sp.Eq(s["load"], W), P_40)[0]
    v40 = closed_form.DESIGN_GAS_VOLUME
    vc = s["charge_volume"].subs(V_40, v40)
    pc = s["charge_pressure"].subs(V_C, s["charge_volume"]).subs({P_40: p40, V_40: v40})
    out = {"P_40": p40, "V_40": v40, "V_C": vc, "P_C": pc}
    return SymbolicFunction(
        "design",
        f"Nominal static design ({model} model).",
        (input_port("p", DESIGN_PARAMETERS, "design parameters"),),
        (output_port("state", {k: _clean(e) for k, e in out.items()}, STATE_UNITS, "static gas state and charge"),),
    )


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
    return SymbolicFunction(
        "operating_point",
        f"Static state without ride-height valve ({model} model).",
        (input_port("p", LOAD_PARAMETERS, "load and charge"),),
        (output_port("state", {k: _clean(e) for k, e in out.items()}, STATE_UNITS, "static gas state"),),
    )


def statics(layout: str, model: str) -> SymbolicFunction:
    """Static properties; vertical rate at stroke ``x``; roll stiffness and heave force at
    roll ``theta`` about heave ``x`` (the free-heave state is the root of the heave force)."""
    s = closed_form.statics(layout, model)
    units = {
        "load": "N",
        "static_deflection": "m",
        "vertical_rate": "N/m",
        "roll_stiffness": "N m/rad",
        "heave_force": "N",
        "natural_frequency": "rad/s",
    }
    outputs = tuple(output_port(k, {k: _clean(s[k])}, u, k.replace("_", " ")) for k, u in units.items())
    outputs += (
        output_port(
            "gas_volume",
            {k: s[k] for k in ("gas_volume_vertical", "gas_volume_roll_l", "gas_volume_roll_r")},
            "m^3",
            "gas volume at stroke x, and of each strut at roll angle theta",
        ),
    )
    return SymbolicFunction(
        f"statics_{layout}",
        f"Static properties of the {layout} layout ({model} model), per strut pair.",
        (
            input_port("p", STATIC_PARAMETERS, "geometry and static state"),
            input_port("x", (x,), "common strut compression"),
            input_port("theta", (theta,), "suspension roll angle"),
        ),
        outputs,
    )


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
        (
            input_port("p", COMPRESSIBLE_PARAMETERS, "geometry, static state, oil"),
            input_port("x", (x,), "strut compression"),
            input_port("P_4", (P_4,), "gas pressure"),
        ),
        (
            output_port(
                "residual",
                {"phi": closed_form.compressible_gas_pressure_residual()},
                "Pa m^3n",
                "zero at the gas pressure of stroke x",
            ),
            output_port("vertical_rate", {"K_x": rate}, "N/m", "vertical rate"),
        ),
    )


def circuit_stiffness(circuit: hc.Circuit) -> SymbolicFunction:
    """Quasi-static stiffness of a circuit at rest (:func:`derive.network.stiffness`): the matrix at the corners,
    each corner's vertical rate (all corners compressed alike) and, in the roll plane, the roll stiffness per
    strut pair with the body free to heave (``x = h e + theta r``, ``r = L_s (-1, 1)``, the total force held:
    ``K_theta = r^T K r - (r^T K e)^2 / e^T K e``)."""
    K = network.stiffness(circuit)
    sides = [s.suffix for s in circuit.ordered_struts]
    e = sp.ones(len(sides), 1)
    outputs = [
        output_port(
            "K",
            {f"K_{a}{b}": _clean(K[i, j]) for i, a in enumerate(sides) for j, b in enumerate(sides)},
            "N/m",
            "stiffness matrix at the corners, per strut",
        ),
        output_port(
            "vertical_rate",
            {f"K_x_{a}": _clean(sp.simplify((K * e)[i])) for i, a in enumerate(sides)},
            "N/m",
            "vertical rate of each strut with every corner compressed alike",
        ),
    ]
    if circuit.plane == "roll":
        r = sp.Matrix([-L_s, L_s])
        roll = (r.T * K * r)[0] - (r.T * K * e)[0] ** 2 / (e.T * K * e)[0]
        outputs.append(
            output_port(
                "roll_stiffness",
                {"K_theta": _clean(sp.simplify(roll))},
                "N m/rad",
                "roll stiffness per strut pair, the body free to heave",
            )
        )
    return SymbolicFunction(
        f"stiffness_{circuit.key}",
        f"Quasi-static stiffness of the {circuit.key} circuit at rest.",
        (parameter_port(outputs),),
        tuple(outputs),
    )


def circuit_functions(circuit: hc.Circuit, thermal: bool = True) -> list[SymbolicFunction]:
    """What every circuit gets in the derived model: forces, the cavitating circuit, the static design and the
    stiffness, the compressible circuit (where every branch's flow follows from its drop) and the roll damping
    moment (where no oil goes more than one way and no valve's drop is an unknown); with ``thermal``, the forces
    and the compressible circuit with the thermal gas too (where its pipes have no inertance; the compressible one
    without accumulators)."""
    out = [forces(circuit, "derived")]
    net = network.derive(circuit)
    thermal = thermal and not net.accelerations and not any(s.name.startswith("Q_") for s in net.states)
    if thermal:
        out.append(forces(circuit, "derived", "thermal"))
    if circuit.plane == "roll" and not (net.algebraic or net.states or net.accelerations):
        out.append(roll_damping(circuit, "derived"))
    if comp.derivable(circuit):
        out.append(compressible(circuit))
        if thermal and not circuit.accumulators:
            out.append(compressible(circuit, "thermal"))
    return out + [cavitating(circuit), circuit_design(circuit), circuit_stiffness(circuit)]


def model_module(model: str) -> str:
    """Source of ``generated/<model>.py``: the thesis' circuits (one per layout), what only the thesis has and,
    in the derived model, the shipped example circuits (the presets without a thesis layout)."""
    thesis = [struts.circuit(lay) for lay in struts.LAYOUTS]
    functions = [forces(c, model) for c in thesis]
    functions += [roll_damping(c, model) for c in thesis]
    functions += [interconnection_valve(model), design(model), operating_point(model)]
    functions += [statics(lay, model) for lay in struts.LAYOUTS]
    functions += [compressible_rate(model, t) for t in STRUT_TYPES]
    functions += [compressible_roll(lay, model) for lay in struts.LAYOUTS]
    if model == "derived":
        functions += [forces(c, model, "thermal") for c in thesis]
        functions += [compressible(c) for c in thesis]
        functions += [compressible(c, "thermal") for c in thesis]
        functions += [cavitating(c) for c in thesis]
        functions += [f(c) for f in (circuit_design, circuit_stiffness) for c in thesis]
        examples = [c for c in map(hc.preset, hc.presets()) if not c.published and c.plane == "roll"]
        functions += [f for c in examples for f in circuit_functions(c)]
    doc = (
        f"CasADi builders of the {model} model of hpmodel.\n\n"
        "Each function returns a ``casadi.Function``; ``SIGNATURES`` lists the order and\n"
        "units of every input and output.\n"
    )
    return emit_module(doc, functions)


def full_module() -> str:
    """Source of ``generated/full.py``: the full vehicle and its pitch plane (:mod:`derive.full_vehicle`) and the
    four-wheel presets' circuits (derived model; their thermal gas on request, as a user's circuit's)."""
    four_wheel = [c for c in map(hc.preset, hc.presets()) if c.plane == "full"]
    functions = [full_motion(), full_tyres(), *(full_dynamics(m) for m in full_vehicle.LOCKED)]
    functions.append(full_dynamics("full", "roll_centre"))
    functions += [f for c in four_wheel for f in circuit_functions(c, thermal=False)]
    doc = (
        "CasADi builders of the full vehicle and the four-wheel circuits (derived model).\n\n"
        "Each function returns a ``casadi.Function``; ``SIGNATURES`` lists the order and\n"
        "units of every input and output.\n"
    )
    return emit_module(doc, functions)


def circuit_module(circuit: hc.Circuit, thermal: bool = False) -> str:
    """Source of the module of a user's circuit (:func:`circuit_functions`, the thermal gas's with ``thermal``),
    stamped."""
    doc = (
        f"CasADi builders of the circuit {circuit.name} ({circuit.source}), derived model.\n\n"
        "Each function returns a ``casadi.Function``; ``SIGNATURES`` lists the order and\n"
        "units of every input and output.\n"
    )
    return emit_module(doc, circuit_functions(circuit, thermal))


def errata_module(report: dict) -> str:
    """Source of ``generated/errata.py``: the report as a Python literal."""
    body = (
        '"""Errata report: derived model against printed equations (data)."""\n\n'
        "REPORT = " + pprint.pformat(report, width=110, sort_dicts=False) + "\n"
    )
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
            [
                damping_valve(),
                suspension_motion(),
                *(vehicle_dynamics(axis) for axis in vehicle.ROLL_AXES),
                tyres(),
                end_stops(),
                fluid_properties(),
                gas_properties(),
            ],
        ),
        "generated/full.py": full_module(),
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
