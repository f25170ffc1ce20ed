"""The thesis' valves as branches of a circuit file (``damping_valve``, ``normally_open_valve``; derive.network): the
presets UC-DV and IC-I-NOV against the thesis' valve path of hpmodel.suspension (solved at run time, an independent
implementation), the laws' limits in closed form, the power balance, and the refusals."""

import dataclasses
import json
import math

import numpy as np
import pytest
import sympy as sp

from derive import network
from hpmodel import circuit as hc
from hpmodel import damping, excitation, simulation, valves, vehicle
from hpmodel import model as hm
from hpmodel.params import Parameters

P = Parameters()
THESIS = {"UC-DV": ("UC", valves.DampingValve()), "IC-I-NOV": ("IC-I", valves.InterconnectionValve())}


@pytest.mark.parametrize("name", sorted(THESIS))
def test_the_valve_presets_are_the_thesis_presets_exported_with_their_valves(name):
    preset, valve = THESIS[name]
    exported = valves.as_branches(valve, hc.preset(preset), P)
    shipped = hc.preset(name)
    assert dataclasses.replace(exported, source=shipped.source, text=shipped.text) == shipped
    kinds = {b.kind for b in shipped.branches} - {b.kind for b in hc.preset(preset).branches}
    assert kinds == {"damping_valve" if preset == "UC" else "normally_open_valve"}


@pytest.mark.parametrize("name", sorted(THESIS))
@pytest.mark.parametrize("mode", ["vertical", "roll"])
def test_valve_branches_give_the_forces_of_the_thesis_valve(name, mode):
    # reference: the thesis' valve path (hpmodel.suspension, hpmodel.valves: eq 3.6's drop found by a rootfinder,
    # the normally-open valve's drop replacing the pipe's), the same laws implemented apart from the circuit's
    preset, valve = THESIS[name]
    velocities = [0.02, 0.1, 0.3, 0.6] if mode == "vertical" else [0.02, 0.1, 0.3]
    rows = damping.characteristics(hc.preset(name), P, "derived", velocities, mode, cavitation=False)
    ref = damping.characteristics(hc.preset(preset), P, "derived", velocities, mode, valve, cavitation=False)
    for got, want in zip(rows, ref):
        for key in ("fds_n", "fdc_n", "fdl_n", "fdt_n"):
            assert got[key] == pytest.approx(want[key], rel=1e-8, abs=1e-6), (got["velocity_m_per_s"], key)
    # the valves act: the forces are not the bare circuit's
    bare = damping.characteristics(hc.preset(preset), P, "derived", velocities[-1:], mode, cavitation=False)
    assert abs(rows[-1]["fdt_n"] - bare[0]["fdt_n"]) > 1e-3 * abs(bare[0]["fdt_n"])


@pytest.mark.parametrize(
    "name, compressible", [("UC-DV", False), ("UC-DV", True), ("IC-I-NOV", False)], ids=["UC-DV", "UC-DV-c", "IC-I-NOV"]
)
def test_valve_branches_give_the_time_response_of_the_thesis_valve(name, compressible):
    # reference: the thesis' valve path in the same vehicle; equal to the integrators' tolerance. With compressible
    # struts this comparison found the thesis path giving the right strut the left strut's valve opening (fixed)
    preset, valve = THESIS[name]
    bump = excitation.RoadPulse("out", height=0.03, start=0.1)
    runs = [
        simulation.simulate(vehicle.VehicleSystem(c, P, "derived", v, compressible=compressible), bump, 1.5)
        for c, v in ((hc.preset(name), None), (hc.preset(preset), valve))
    ]
    assert all(r.success for r in runs)
    for key in ("theta_s", "x_s", "theta_u", "x_u"):
        a, b = runs[0].series[key], runs[1].series[key]
        assert np.max(np.abs(a - b)) <= 1e-4 * np.max(np.abs(b)) + 1e-9, key


# --- the laws' limits, in closed form -----------------------------------------------------------------------------

Q = sp.Symbol("Q", real=True)
# Table 3.2 oil and section 3.3's orifice of the UC struts
RHO, CD, AREA, MU = 912.0, 0.7, 7.5e-5, 0.082
LAW_CIRCUIT = None  # the circuit of the last _element


def _element(kind: str, settings: str, options: str = "") -> network.Element:
    text = (
        'schema = 1\nname = "law"\nplane = "roll"\norifice_area = 7.5e-5\n[struts.left]\ntype = "I"\n'
        '[struts.right]\ntype = "I"\n'
        + "".join(f'[[branches]]\nkind = "orifice"\nfrom = "{s}.1"\nto = "{s}.3"\n' for s in ("left", "right"))
        + f'[[branches]]\nkind = "orifice"\nfrom = "right.1"\nto = "right.2"\n'
        f'[[branches]]\nkind = "{kind}"\nfrom = "left.1"\nto = "left.2"\n{options}{settings}'
    )
    global LAW_CIRCUIT
    LAW_CIRCUIT = hc.parse(text, "law")
    return next(e for e in network.elements(LAW_CIRCUIT) if e.kind == kind)


def _subs(e: network.Element, expr, given: dict, keep=frozenset()):
    """``expr`` at the values of its circuit's file (:meth:`hpmodel.circuit.Circuit.parameter_values`), the thesis'
    oil and ``given``; nothing left symbolic."""
    values = {**LAW_CIRCUIT.parameter_values(P), "rho": RHO, "mu": MU, **given}
    out = expr.subs({s: values[s.name] for s in expr.free_symbols if s.name in values})
    assert out.free_symbols <= keep, out.free_symbols
    return out


def _drop_of_flow(e: network.Element, flow: float, given: dict) -> float:
    """The root of the damping valve's law at ``flow``: the drop [Pa] (bisection on the law, monotone in it)."""
    dp = sp.Symbol("dp", real=True)
    law = sp.lambdify(dp, _subs(e, e.law(sp.Float(flow), dp), given, {dp}))
    lo, hi = 0.0, 1e9
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if law(mid) < 0 else (lo, mid)
    return (lo + hi) / 2


DV = "area_ratio = 2.5\nopening_pressure = 5e5\nfull_open_pressure = 1.5e6\n"


@pytest.mark.parametrize("law", ["exact", "smooth"])
def test_a_damping_valve_below_its_opening_is_the_orifice_and_fully_open_its_full_area(law):
    e = _element("damping_valve", DV, f'law = "{law}"\n')
    given = {}
    for flow in (1e-3, 1.5e-3):  # eq 2.8's inverse at the orifice area: 1.65 and 3.72 bar, below P_cl = 5 bar
        orifice = RHO * flow**2 / (2 * CD**2 * AREA**2)
        assert orifice < 5e5
        assert _drop_of_flow(e, flow, given) == pytest.approx(orifice, rel=1e-9 if law == "exact" else 2e-3)
    for flow in (8e-3, 1.2e-2):  # eq 2.8's inverse at the full area G a: 16.9 and 38.1 bar, above P_ch = 15 bar
        full = RHO * flow**2 / (2 * CD**2 * (2.5 * AREA) ** 2)
        assert full > 1.5e6
        assert _drop_of_flow(e, flow, given) == pytest.approx(full, rel=1e-9 if law == "exact" else 2e-3)


def test_a_damping_valve_of_area_ratio_one_is_its_orifice():
    # "a fully open valve equals no valve": G = 1 adds no area at any drop (eq 3.6)
    e = _element("damping_valve", DV.replace("area_ratio = 2.5", "area_ratio = 1"))
    given = {}
    for flow in (1e-4, 1e-3, 3e-3):
        assert _drop_of_flow(e, flow, given) == pytest.approx(RHO * flow**2 / (2 * CD**2 * AREA**2), rel=1e-9)


NOV = "minimum_diameter = 0.003\nclosing_pressure = 1200\nclosed_pressure = 6400\n"


def test_a_normally_open_valve_that_never_closes_is_its_pipe():
    # open to the bore, eq 3.10's factor 1 - beta^4 is zero: the drop is the laminar pipe's, eq 2.18
    e = _element(
        "normally_open_valve",
        NOV.replace("closing_pressure = 1200", "closing_pressure = 1e7").replace(
            "closed_pressure = 6400", "closed_pressure = 2e7"
        ),
        "",
    )
    given = {"L_p": 1.5}  # the thesis' bore D = 0.03 m (Table 3.2)
    for flow in (1e-4, -5e-4, 2e-3):
        laminar = 128 * MU * 1.5 * flow / (math.pi * 0.03**4)
        assert float(_subs(e, e.pressure_drop(sp.Float(flow)), given)) == pytest.approx(laminar, rel=1e-12)


def test_a_closed_normally_open_valve_is_an_orifice_meter_of_its_minimum_diameter_and_the_pipe():
    # far above P_ch the opening is d (eqs 2.113-2.114); eq 3.10 with the Stolz coefficient of eq 3.9 (corner taps,
    # beta = d / D, Re_D = 4 rho Q / (pi mu D)), written out here, plus eq 2.18
    e = _element("normally_open_valve", NOV, "")
    given = {"L_p": 1.5}
    d, D = 0.003, 0.03  # the file's d, the thesis' bore (Table 3.2)
    for flow in (2e-3, 4e-3):
        laminar = 128 * MU * 1.5 * flow / (math.pi * D**4)
        assert laminar > 6400
        beta, re = d / D, 4 * RHO * flow / (math.pi * MU * D) + 1e-9
        cd = 0.5959 + 0.0312 * beta**2.1 - 0.184 * beta**8 + 0.0029 * beta**2.5 * (1e6 / re) ** 0.75
        meter = 8 * RHO * flow**2 * (1 - beta**4) / (cd**2 * math.pi**2 * d**4)
        got = float(_subs(e, e.pressure_drop(sp.Float(flow)), given))
        assert got == pytest.approx(meter + laminar, rel=1e-12)


@pytest.mark.parametrize("name", sorted(THESIS))
def test_the_valve_circuits_balance_their_power(name):
    # Tellegen: the struts' power is the gas springs' plus sum dp Q over every branch, for any drop of the valves
    m = network.derive(hc.preset(name))
    assert network.power_balance_error(m) < 1e-12
    if name == "UC-DV":
        assert [z.name for z in m.algebraic] == ["dp_damping_valve_12_l", "dp_damping_valve_12_r"]
        assert m.residual_units == ("Pa", "Pa")
    else:
        assert not m.algebraic  # flow-sensed: the drop follows from the flow


@pytest.mark.parametrize("name", sorted(THESIS))
def test_the_valves_dissipate_and_mirror(name):
    from hpmodel import cavitation

    c = hc.preset(name)
    for v in ([0.3, 0.3], [0.2, -0.4], [-0.5, 0.1]):
        a = cavitation.explicit_state(c, P, [0.0, 0.0], v)
        b = cavitation.explicit_state(c, P, [0.0, 0.0], v[::-1])
        assert np.allclose(a.force, b.force[::-1], rtol=1e-9)  # left/right mirror
        supplied = float(np.dot(a.force, v))
        assert a.power["dissipation"] > 0
        # at x = 0 the gas stores no power: the struts' power is what the branches dissipate
        assert supplied == pytest.approx(a.power["dissipation"] + a.power["gas_power"], rel=1e-9)


def _circuit(branches: str) -> str:
    return (
        'schema = 1\nname = "parallel"\nplane = "roll"\norifice_area = 7.5e-5\n[struts.left]\ntype = "I"\n'
        '[struts.right]\ntype = "I"\n' + branches
    )


def _branch(kind, up, down, more=""):
    return f'[[branches]]\nkind = "{kind}"\nfrom = "{up}"\nto = "{down}"\n{more}'


def test_a_damping_valve_beside_a_check_valve_keeps_its_drop_and_the_check_valve_is_the_link():
    branches = "".join(
        _branch("damping_valve", f"{s}.1", f"{s}.2", DV)
        + _branch("orifice", f"{s}.1", f"{s}.3")
        + _branch("check_valve", f"{s}.2", f"{s}.1", "area = 1e-4\n")
        for s in ("left", "right")
    )
    m = network.derive(hc.parse(_circuit(branches), "parallel"))
    names = [z.name for z in m.algebraic]
    # the check valves are the links (their laws give flows); the damping valves tree branches with drops of their own
    assert names == ["Q_check_valve_21_l", "Q_check_valve_21_r", "dp_damping_valve_12_l", "dp_damping_valve_12_r"]
    assert m.residual_units == ("m^3/s", "m^3/s", "Pa", "Pa")
    assert network.power_balance_error(m) < 1e-12


def test_a_normally_open_valve_as_a_link_has_its_law_as_a_drop_residual(derive_text):
    from hpmodel import cavitation

    branches = "".join(_branch("orifice", f"{s}.1", f"{s}.2") for s in ("left", "right")) + "".join(
        _branch("pipe", up, down) + _branch("normally_open_valve", up, down, NOV)
        for up, down in (("left.1", "right.3"), ("right.1", "left.3"))
    )
    c = derive_text(_circuit(branches))
    m = network.derive(c)
    assert m.residual_units == ("Pa", "Pa")  # the valves, listed after their pipes, are the links
    assert network.power_balance_error(m) < 1e-12
    # a pipe in parallel with a valve that stays open (slow flow): two equal pipes, each taking half the flow
    slow = cavitation.explicit_state(c, P, [0.0, 0.0], [0.001, -0.001])
    q = dict(zip(hm.labels("derived", f"forces_{c.key}", "Q", "outputs"), slow.flows))
    assert q["Q_normally_open_valve_1l_3r"] == pytest.approx(q["Q_pipe_1l_3r"], rel=1e-6)


# --- refusals ------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kind, settings, message",
    [
        ("damping_valve", "area_ratio = 2\n", r"needs opening_pressure \[Pa\], full_open_pressure \[Pa\]"),
        (
            "damping_valve",
            DV.replace("1.5e6", "4e5"),
            "full_open_pressure = 400000 Pa is out of range: valid range is above opening_pressure = 500000 Pa",
        ),
        ("damping_valve", DV.replace("2.5", "0.5"), r"area_ratio = 0.5 is out of range: valid range is \[1, 20\]"),
        ("damping_valve", DV + 'law = "fast"\n', 'unknown law \'fast\'; valid: "exact", "smooth"'),
        (
            "normally_open_valve",
            NOV + "diameter = 0.002\n",
            "minimum_diameter = 0.003 m is out of range: valid "
            r"range is \(0, 0.002\) m",
        ),
        (
            "normally_open_valve",
            NOV + 'opening_law = "step"\n',
            'unknown opening_law \'step\'; valid: "cosine", "linear"',
        ),
        ("normally_open_valve", NOV + "count = 2\n", "unknown key 'count'"),
        ("pipe", "friction = true\n", 'unknown friction True; valid: "laminar", "turbulent"'),
    ],
)
def test_a_bad_valve_branch_is_refused_naming_it(kind, settings, message):
    up, down = ("left.1", "left.2") if kind == "damping_valve" else ("left.1", "right.3")
    branches = "".join(_branch("orifice", f"{s}.1", f"{s}.{c}") for s in ("left", "right") for c in "23")
    with pytest.raises(hc.CircuitError, match=message):
        hc.parse(_circuit(branches + _branch(kind, up, down, settings)), "bad")


def test_the_valves_refuse_what_they_do_not_model():
    with pytest.raises(vehicle.VehicleError, match="normally-open valves .* are modelled with incompressible oil only"):
        vehicle.VehicleSystem(hc.preset("IC-I-NOV"), P, compressible=True)
    with pytest.raises(valves.ValveError, match="sensing='pipe'"):
        valves.as_branches(valves.InterconnectionValve(sensing="total"), hc.preset("IC-I"), P)
    with pytest.raises(valves.ValveError, match="set for its own circuits"):
        valves.as_branches(valves.DampingValve(), hc.preset("UC-DV"), P)
    with pytest.raises(vehicle.VehicleError, match="a valve of its own is a branch of its file"):
        vehicle.VehicleSystem(hc.preset("UC-DV"), P, valve=valves.DampingValve())


def test_circuit_export_writes_a_thesis_preset_with_its_valve_as_branches(tmp_path, capsys):
    from hpmodel.cli import main

    out = tmp_path / "uc-dv.toml"
    assert main(["circuit", "export", "UC", "--valve", "damping", "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["circuit"] == "UC-DV"
    written = hc.load(out)
    assert dataclasses.replace(written, source="x") == dataclasses.replace(hc.preset("UC-DV"), source="x")
    # the valve's options and the parameter set reach the file: G = 3 and a smaller orifice move its thresholds
    other = tmp_path / "other.toml"
    argv = ["circuit", "export", "UC", "--valve", "damping", "--area-ratio", "3", "--set", "strut.orifice_area=6e-5"]
    assert main([*argv, "--out", str(other)]) == 0
    branch = dict(next(b for b in hc.load(other).branches if b.kind == "damping_valve").settings)
    # section 3.3's rule (hpmodel.valves.thresholds): P_cl = rho / 2 (Q(0.15 m/s) / (C_d a))^2, Q = A_e v (UC)
    q = (1434e-5 - 240e-5) * 0.15
    assert branch["area_ratio"] == 3 and branch["opening_pressure"] == pytest.approx(912 / 2 * (q / (0.7 * 6e-5)) ** 2)
    capsys.readouterr()
    assert main(["circuit", "export", "UC", "--sensing", "total", "--out", str(other)]) == 2
    assert "--sensing total is not used by hpmodel circuit export" in capsys.readouterr().err
    assert main(["circuit", "export", "UC", "--set", "pipe.length=2", "--out", str(other)]) == 2
    assert "--set goes with --valve damping or interconnection" in capsys.readouterr().err
    assert main(["circuit", "export", "UC", "--valve", "interconnection", "--out", str(other)]) == 2
    assert "UC has no interconnecting pipes" in capsys.readouterr().err


def test_the_valve_circuits_refuse_what_does_not_fit_them(capsys):
    from hpmodel.cli import main

    # the thesis' valve options are for the thesis' presets: a circuit with valves of its own is refused, saying so
    assert main(["damping", "--circuit", "UC-DV", "--valve", "damping", "--velocity", "0.1"]) == 2
    assert "the thesis' valves are set for its own circuits" in capsys.readouterr().err
    # a normally-open valve's d below a bore that comes from the parameter set
    with pytest.raises(
        hc.CircuitError, match=r"minimum_diameter = 0.00309 m is out of range: valid range is \(0, 0.003\)"
    ):
        hc.preset("IC-I-NOV").parameter_values(P.replace({"pipe.diameter": 0.003}))
    # the listing names every branch's options and settings, with units
    assert main(["circuit", "check", "UC-DV"]) == 0
    listing = capsys.readouterr().out
    assert "damping_valve_12_l (damping_valve, left.1 -> left.2): law exact, area_ratio 2.5" in listing
    assert "opening_pressure 530686 Pa" in listing
