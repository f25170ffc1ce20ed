"""The pipes' fluid inertance (``inertance = true``; derive.network, derive.compressible, hpmodel.vehicle): the added
mass of a pipe whose flow is the pistons', the momentum state of a pipe that closes a loop, the energy they carry,
the compressible model's limit, the power balance and the refusals."""

import math

import numpy as np
import pytest

from derive import network
from hpmodel import circuit as hc
from hpmodel import damping, excitation, simulation, vehicle
from hpmodel import model as hm
from hpmodel.params import Parameters

P = Parameters()
# Tables 3.1-3.2 and section 3.4: A_3, the oil's density, the pipe's bore and IC-I's identified length
A3, RHO, D, L = 0.0024, 912.0, 0.03, 1.539
STRUTS = 'schema = 1\nplane = "roll"\norifice_area = 58e-6\n[struts.left]\ntype = "I"\n[struts.right]\ntype = "I"\n'


def _branch(kind, up, down, more=""):
    return f'[[branches]]\nkind = "{kind}"\nfrom = "{up}"\nto = "{down}"\n{more}'


ORIFICES = "".join(_branch("orifice", f"{s}.1", f"{s}.2") for s in ("left", "right"))
#: IC-I with inertance in its pipes: each pipe's flow is A_3 v of the strut it feeds (an added mass)
IC_I = (
    'name = "IC-I with inertance"\n'
    + STRUTS
    + ORIFICES
    + _branch("pipe", "left.1", "right.3", "inertance = true\n")
    + _branch("pipe", "right.1", "left.3", "inertance = true\n")
)
#: IC-I-ACC with inertance in its lines: one half of each line closes the accumulator's loop (a momentum state)
ACC = (
    'name = "IC-I-ACC with inertance"\n'
    + STRUTS
    + "[accumulators.acc_l]\ngas_volume = 1e-3\n[accumulators.acc_r]\ngas_volume = 1e-3\n"
    + "[junctions.j_l]\n[junctions.j_r]\n"
    + ORIFICES
    + "".join(
        _branch("pipe", a, b, f'name = "{n}"\nlength = 0.7695\ninertance = true\n')
        for n, a, b in (
            ("line_l_a", "left.1", "j_l"),
            ("line_l_b", "j_l", "right.3"),
            ("line_r_a", "right.1", "j_r"),
            ("line_r_b", "j_r", "left.3"),
        )
    )
    + _branch("orifice", "j_l", "acc_l", 'name = "acc_orifice_l"\narea = 1e-4\n')
    + _branch("orifice", "j_r", "acc_r", 'name = "acc_orifice_r"\narea = 1e-4\n')
)


def test_a_pipe_whose_flow_is_the_pistons_is_an_added_mass(derive_text):
    c = derive_text(IC_I)
    net = network.derive(c)
    assert [a.name for a in net.accelerations] == ["a_l", "a_r"] and not net.states and not net.algebraic
    p = hm.vector("derived", f"forces_{c.key}", "p", hm.values(c, P, "derived"))
    at = {
        a: hm.evaluate("derived", f"forces_{c.key}", x=[0, 0], v=[0, 0], a=list(a), p=p)["F"] for a in ((1, 0), (0, 1))
    }
    # closed form: the pipe into chamber 3 of a strut carries A_3 v; its oil's momentum, rho L / (pi D^2 / 4) dQ/dt,
    # pushes on the annulus: M_a = rho L A_3^2 / (pi D^2 / 4) = 11.4 kg per strut, no coupling
    added = RHO * L * A3**2 / (math.pi * D**2 / 4)
    assert at[(1, 0)][0] == pytest.approx(added, rel=1e-12) and at[(0, 1)][1] == pytest.approx(added, rel=1e-12)
    assert at[(1, 0)][1] == 0 and at[(0, 1)][0] == 0
    assert network.power_balance_error(net) < 1e-12  # with the oil's kinetic power


def test_a_pipe_that_closes_a_loop_carries_its_flow_as_a_state(derive_text):
    c = derive_text(ACC)
    net = network.derive(c)
    assert [s.name for s in net.states] == ["V_line_l_a", "V_line_r_a", "Q_line_l_a", "Q_line_r_a"]
    assert not net.algebraic  # the inertant halves are the links; the others' flows are the pistons'
    assert network.power_balance_error(net) < 1e-12
    # in a steady motion the oil's momentum does not change: the forces are IC-I-ACC's (the same circuit without)
    for mode in ("vertical", "roll"):
        ours = damping.characteristics(c, P, "derived", [0.1, 0.3], mode, cavitation=False)
        ref = damping.characteristics(hc.preset("IC-I-ACC"), P, "derived", [0.1, 0.3], mode, cavitation=False)
        for a, b in zip(ours, ref):
            assert a["fdt_n"] == pytest.approx(b["fdt_n"], rel=1e-9)


@pytest.mark.parametrize("which", ["IC_I", "ACC"])
def test_the_oil_s_kinetic_energy_closes_the_energy_balance(derive_text, which):
    # next to no dissipation: orifices of 1 m^2 (they dissipate ~5e-5 J in the run), a pipe oil of no viscosity, no
    # tyre damping; the road still after the bump. Vehicle, gas and the oil's kinetic energy together are conserved
    text = {"IC_I": IC_I, "ACC": ACC}[which].replace("area = 1e-4", "area = 1.0")
    c = derive_text(text.replace("orifice_area = 58e-6", "orifice_area = 1.0"))
    p = P.replace({"fluid.viscosity": 1e-12, "vehicle.tyre_damping": 0.0})
    bump = excitation.RoadPulse("out", height=0.02, start=0.1)
    system = vehicle.VehicleSystem(c, p, assumptions=vehicle.Assumptions(end_stops=False, tyre_lift_off=False))
    r = simulation.simulate(system, bump, 2.0, rtol=1e-10, atol=1e-12)
    assert r.success, r.message
    after = r.time > bump.start + bump.duration + 0.01
    energy = r["energy"][after]
    # the oil's kinetic energy (its largest value, 1/2 M_a v^2 per strut pair of the tree pipes, at least) is in the
    # balance: what the balance leaves is under a thousandth of it, and the energy never grows
    kinetic = 0.5 * RHO * {"IC_I": L, "ACC": L / 2}[which] * A3**2 / (math.pi * D**2 / 4)
    oil = kinetic * np.max(r["v_l"] ** 2 + r["v_r"] ** 2)
    assert np.ptp(energy) < 1e-3 * oil
    assert np.all(np.diff(energy) <= 1e-9 * np.max(np.abs(energy)))


def test_compressible_oil_with_inertance_recovers_the_incompressible_model_as_e_grows(derive_text):
    c = derive_text(ACC)
    bump = excitation.RoadPulse("out")
    plain = simulation.simulate(
        vehicle.VehicleSystem(c, P, assumptions=vehicle.Assumptions(end_stops=False)), bump, 2.0
    )
    errors = []
    for modulus in (7e8, 7e10):
        p = P.replace({"fluid.bulk_modulus": modulus, "strut.seal_friction": 0.0, "fluid.entrained_air": 0.0})
        system = vehicle.VehicleSystem(c, p, compressible=True, assumptions=vehicle.Assumptions(end_stops=False))
        r = simulation.simulate(system, bump, 2.0)
        assert r.success, r.message
        errors.append(np.max(np.abs(r["theta_s"] - plain["theta_s"])) / np.max(np.abs(plain["theta_s"])))
    assert errors[1] < 2e-3 and errors[1] < 0.2 * errors[0]


def test_a_normally_open_valve_with_inertance_stands_in_the_compressible_model(derive_text):
    text = (
        'name = "IC-I-NOV with inertance"\n'
        + STRUTS
        + ORIFICES
        + "".join(
            _branch(
                "normally_open_valve",
                a,
                b,
                "minimum_diameter = 0.003\nclosing_pressure = 1200\nclosed_pressure = 6400\ninertance = true\n",
            )
            for a, b in (("left.1", "right.3"), ("right.1", "left.3"))
        )
    )
    c = derive_text(text)
    assert hm.has("derived", f"compressible_{c.key}")
    r = simulation.simulate(vehicle.VehicleSystem(c, P, compressible=True), excitation.RoadPulse("out"), 1.0)
    assert r.success, r.message


#: two inertant pipes in series (through a T-piece) beside the orifice of the left strut: a loop the second pipe
#: closes (its flow a state), the first carrying the same flow (it adds its inertance to the loop's)
SERIES = (
    'name = "two inertant pipes in series"\n'
    + STRUTS
    + "[junctions.j]\n"
    + ORIFICES
    + _branch("pipe", "left.1", "j", 'name = "p1"\ninertance = true\n')
    + _branch("pipe", "j", "left.2", 'name = "p2"\ninertance = true\n')
    + _branch("pipe", "left.1", "right.3")
    + _branch("pipe", "right.1", "left.3")
)


def test_inertant_pipes_in_series_add_their_inertances():
    import sympy as sp

    net = network.derive(hc.parse(SERIES, "series"))
    (state,) = net.states
    assert state.name == "Q_p2" and net.flows["p1"] == state
    # the loop's momentum, closed form: (I_1 + I_2) dQ/dt = P_1l - P_2l - (R_1 + R_2) Q with I = rho L / (J pi D^2 / 4)
    # and R = 128 mu L / (pi D^4 J) of each pipe (eq 2.18, J pipes in parallel)
    e = {x.name: x for x in network.elements(net.circuit)}
    inertance = e["p1"].inertance + e["p2"].inertance
    resistance = sum(
        128 * network.mu * e[n].symbols["length"] / (sp.pi * e[n].symbols["diameter"] ** 4 * e[n].symbols["count"])
        for n in ("p1", "p2")
    )
    closed = (net.pressures["1l"] - net.pressures["2l"] - resistance * state) / inertance
    symbols = sorted(closed.free_symbols | net.rates[state].free_symbols, key=str)
    both = sp.lambdify(symbols, (net.rates[state], closed))
    rng = np.random.default_rng(0)
    for point in rng.uniform(0.5, 2.0, (5, len(symbols))):  # numbers: sympy's simplify leaves Abs terms unmerged
        ours, want = both(*point)
        assert ours == pytest.approx(want, rel=1e-12)
    assert network.power_balance_error(net) < 1e-12


def test_a_bad_inertance_option_is_refused():
    with pytest.raises(hc.CircuitError, match="unknown inertance 'yes'; valid: false, true"):
        hc.parse(IC_I.replace("inertance = true", 'inertance = "yes"'), "bad")
