"""Circuits as data (hpmodel.circuit, derive.network): the thesis presets through the circuit path, the
derivation of other circuits, their closed forms and the refusals of a circuit that cannot be a suspension."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derive import network, struts
from derive.symbols import P_40, V_40
from hpmodel import circuit as hc
from hpmodel import model as hm

DATA = json.loads((Path(__file__).resolve().parents[1] / "data" / "thesis_functions.json").read_text())
#: labels the circuit path renamed (one name per concept: the gas volumes are V_4l, V_4r everywhere)
RENAMED = {"V_4_l": "V_4l", "V_4_r": "V_4r"}


@pytest.mark.parametrize("key", sorted(DATA["functions"]))
def test_presets_through_the_circuit_path_equal_the_per_layout_functions(key):
    # reference: the per-layout derivation of commit 82386af (before circuits), tests/data/thesis_functions.json
    model, name = key.split(".")
    f = hm.function(model, name)
    signature = hm.module(model).SIGNATURES[name]
    for point in DATA["functions"][key]:
        args = {port: [point["inputs"][label] for label, _ in entries] for port, entries in signature["inputs"].items()}
        out = {k: np.array(v.full()).ravel() for k, v in f.call(args).items()}
        for port, expected in point["outputs"].items():
            labels = [label for label, _ in signature["outputs"][port]]
            for label, value in expected.items():
                got = out[port][labels.index(RENAMED.get(label, label))]
                assert got == pytest.approx(value, rel=1e-12, abs=1e-300, nan_ok=True), (key, port, label)


@pytest.mark.parametrize("name", hc.PRESET_ORDER)
def test_every_preset_reads_and_derives_with_its_thesis_symbols(name):
    c = hc.preset(name)
    m = network.derive(c)
    assert not m.algebraic and not m.states  # k = 0: every flow from the velocities
    assert m.static_pressure == {r.name: P_40 for r in c.regions}  # eq 2.6: one static pressure
    assert set(m.static_volume.values()) == {V_40}
    assert sp.simplify(network.power_balance_residual(m)) == 0


def test_the_presets_share_the_functions_of_their_layout():
    assert {hc.preset(n).key for n in hc.PRESET_ORDER} == set(struts.LAYOUTS)
    assert hc.preset("UC-RB").anti_roll_bar and not hc.preset("UC").anti_roll_bar
    assert hc.preset("IC-I").interconnected and not hc.preset("UC").interconnected


# --- circuits of one's own ------------------------------------------------------------------------------------


def _circuit(body: str, name: str = "test") -> str:
    return f'schema = 1\nname = "{name}"\nplane = "roll"\n' + body


#: IC-I with an accumulator (1 L) behind an orifice on each cross line (the notebook's circuit)
IC_ACC = _circuit(
    """orifice_area = 58e-6
[struts.left]
type = "I"
[struts.right]
type = "I"
[accumulators.acc_l]
gas_volume = 1e-3
[accumulators.acc_r]
gas_volume = 1e-3
[junctions.j_l]
[junctions.j_r]
[[branches]]
kind = "orifice"
from = "left.1"
to = "left.2"
[[branches]]
kind = "orifice"
from = "right.1"
to = "right.2"
[[branches]]
kind = "pipe"
from = "left.1"
to = "j_l"
[[branches]]
kind = "pipe"
from = "j_l"
to = "right.3"
[[branches]]
kind = "pipe"
from = "right.1"
to = "j_r"
[[branches]]
kind = "pipe"
from = "j_r"
to = "left.3"
[[branches]]
kind = "orifice"
from = "j_l"
to = "acc_l"
area = 1e-4
[[branches]]
kind = "orifice"
from = "j_r"
to = "acc_r"
area = 1e-4
""",
    "IC-I with accumulators",
)


def _gasless(lines: str, name: str) -> str:
    """Struts of their own areas (Table 3.2's) without gas: chambers 1 and 3 joined through the piston."""
    struts = "".join(f"[struts.{s}]\nmain_piston_area = 0.01434\nannular_area = 0.0024\n" for s in ("left", "right"))
    inner = "".join(
        f'[[branches]]\nkind = "orifice"\nfrom = "{s}.1"\nto = "{s}.3"\narea = 1e-4\n' for s in ("left", "right")
    )
    return _circuit(struts + lines + inner, name)


#: each strut's gas in an accumulator of 2 L joined by a pipe of 0.5 m bore (no pipe effect)
SEPARATE = _gasless(
    "".join(f"[accumulators.acc_{s[0]}]\ngas_volume = 2e-3\n" for s in ("left", "right"))
    + "".join(
        f'[[branches]]\nkind = "pipe"\nfrom = "{s}.1"\nto = "acc_{s[0]}"\ndiameter = 0.5\n' for s in ("left", "right")
    ),
    "separate gas",
)
#: each strut's chamber 1 on a line (junction) with two accumulators of 1.2 and 0.8 L, each behind a wide pipe
TWO_ON_A_LINE = _gasless(
    "".join(
        f"[accumulators.a_{s[0]}]\ngas_volume = 1.2e-3\n[accumulators.b_{s[0]}]\ngas_volume = 0.8e-3\n"
        f"[junctions.j_{s[0]}]\n"
        for s in ("left", "right")
    )
    + "".join(
        f'[[branches]]\nkind = "pipe"\nfrom = "{s}.1"\nto = "j_{s[0]}"\ndiameter = 0.5\n'
        f'[[branches]]\nkind = "pipe"\nfrom = "j_{s[0]}"\nto = "a_{s[0]}"\ndiameter = 0.5\n'
        f'[[branches]]\nkind = "pipe"\nfrom = "j_{s[0]}"\nto = "b_{s[0]}"\ndiameter = 0.5\n'
        for s in ("left", "right")
    ),
    "two accumulators on a line",
)


# Table 3.1 and 3.2 values and the thesis' design (eq 2.6, eq 3.4): the closed forms' numbers
N, P_A, W_STRUT, A1, A3, X0 = 1.38, 101325.0, 17748.0 * 9.81 / 4, 0.01434, 0.0024, 0.11
AE = A1 - A3
P40 = P_A + W_STRUT / AE  # eq 2.6 solved for P_40: 3.7468 MPa
V40 = N * AE * X0  # eq 3.4 solved for V_40 (type I)


def test_a_strut_whose_gas_is_in_an_accumulator_behind_a_wide_pipe_has_the_rate_n_p_a2_v(derive_text):
    from hpmodel import statics
    from hpmodel.params import Parameters

    c = derive_text(SEPARATE)
    k = statics.stiffness(c, Parameters())
    # closed form: the region's one gas spring on the displaced area A_e: K = n P A_e^2 / V (2 L)
    assert k["vertical_rate"]["K_x_l"] == pytest.approx(N * P40 * AE**2 / 2e-3, rel=1e-9)
    # the dynamic model (the generated forces): the same rate at rest, and no pipe effect at 0.5 m bore
    f, p = (
        hm.function("derived", f"forces_{c.key}"),
        hm.vector("derived", f"forces_{c.key}", "p", hm.values(c, Parameters(), "derived")),
    )
    dx = 1e-6
    rate = (
        float(f(x=[dx, dx], v=[0, 0], p=p)["F_spring"][0]) - float(f(x=[-dx, -dx], v=[0, 0], p=p)["F_spring"][0])
    ) / (2 * dx)
    assert rate == pytest.approx(N * P40 * AE**2 / 2e-3, rel=1e-6)
    out = f(x=[0, 0], v=[0.5, 0.5], p=p)
    assert abs(float(out["FDL"][0])) < 1e-4 * abs(float(out["FDS"][0]))


def test_two_accumulators_on_a_line_act_as_their_summed_volume(derive_text):
    from hpmodel import analysis, statics, vehicle
    from hpmodel.params import Parameters

    c = derive_text(TWO_ON_A_LINE)
    # closed form: the region's gases in parallel, V = 1.2 + 0.8 L
    summed = N * P40 * AE**2 / 2e-3
    assert statics.stiffness(c, Parameters())["vertical_rate"]["K_x_l"] == pytest.approx(summed, rel=1e-9)
    # the dynamic model at zero frequency: the static roll under 0.1 m/s^2 (the links' volumes solved so that no link
    # carries a drop) against the two-mass closed form of tests/runtime/test_ride.py with K_theta = 2 L_s^2 K per pair
    s = vehicle.VehicleSystem(c, Parameters(), "derived", assumptions=vehicle.THESIS)
    k = 1 / (1 / (2 * 2 * 0.8**2 * summed) + 1 / (2 * 2 * 3574800.0 * 1.03**2))
    assert analysis.roll_gradient(s, 0.1) == pytest.approx(17748.0 * 1.179 / (k - 17748.0 * 9.81 * 1.179), rel=5e-3)


def test_accumulators_on_the_cross_lines_soften_ic_i_as_their_volume_says(derive_text):
    from hpmodel import analysis, statics, vehicle
    from hpmodel.params import Parameters

    c = derive_text(IC_ACC)
    # closed form (eqs 2.85-2.87 with continuity): each cross region's gas V_40 + 1 L on the roll's displaced area
    # (A_1 + A_3) L_s per radian: K_theta = 2 n P_40 (A_1 + A_3)^2 L_s^2 / (V_40 + 1 L) per strut pair
    closed = 2 * N * P40 * (A1 + A3) ** 2 * 0.8**2 / (V40 + 1e-3)
    k = statics.stiffness(c, Parameters())
    assert k["roll_stiffness"] == pytest.approx(closed, rel=1e-9)
    s = vehicle.VehicleSystem(c, Parameters(), "derived", assumptions=vehicle.THESIS)
    total = 1 / (1 / (2 * closed) + 1 / (2 * 2 * 3574800.0 * 1.03**2))
    assert analysis.roll_gradient(s, 0.1) == pytest.approx(17748.0 * 1.179 / (total - 17748.0 * 9.81 * 1.179), rel=5e-3)
    assert network.power_balance_error(network.derive(c)) < 1e-12


@pytest.mark.parametrize("name", ("IC-I", "IC-IIa", "UC"))
def test_the_stiffness_of_a_preset_is_its_closed_form(name):
    from hpmodel import statics
    from hpmodel.params import Parameters

    k = statics.stiffness(hc.preset(name), Parameters())
    row = statics.static_properties(hc.preset(name), Parameters(), "derived")
    # the thesis' closed forms (statics_<layout>, Table 3.3's derived rates) at rest
    assert k["vertical_rate"]["K_x_l"] == pytest.approx(row["vertical_rate_n_per_m"], rel=1e-9)
    assert k["roll_stiffness"] == pytest.approx(row["roll_stiffness_nm_per_rad"], rel=1e-9)


def test_a_pipe_of_huge_bore_is_a_direct_connection(derive_text):
    from hpmodel import cavitation
    from hpmodel.params import Parameters

    # the accumulators on chamber 1 itself, against the same behind a pipe of 1 m bore to a junction there
    direct = IC_ACC.replace('name = "IC-I with accumulators"', 'name = "direct"').replace(
        "[junctions.j_l]\n[junctions.j_r]\n", ""
    )
    direct = direct.replace(
        'from = "left.1"\nto = "j_l"\n[[branches]]\nkind = "pipe"\nfrom = "j_l"\nto = "right.3"',
        'from = "left.1"\nto = "right.3"',
    )
    direct = direct.replace(
        'from = "right.1"\nto = "j_r"\n[[branches]]\nkind = "pipe"\nfrom = "j_r"\nto = "left.3"',
        'from = "right.1"\nto = "left.3"',
    )
    direct = direct.replace('from = "j_l"\nto = "acc_l"', 'from = "left.1"\nto = "acc_l"').replace(
        'from = "j_r"\nto = "acc_r"', 'from = "right.1"\nto = "acc_r"'
    )
    wide = IC_ACC.replace('name = "IC-I with accumulators"', 'name = "wide"')
    for s in ("l", "r"):
        wide = wide.replace(
            f'from = "{"left" if s == "l" else "right"}.1"\nto = "j_{s}"\n',
            f'from = "{"left" if s == "l" else "right"}.1"\nto = "j_{s}"\ndiameter = 1.0\nlength = 0.01\n',
        )
        wide = wide.replace(
            f'from = "j_{s}"\nto = "{"right" if s == "l" else "left"}.3"\n',
            f'from = "j_{s}"\nto = "{"right" if s == "l" else "left"}.3"\nlength = 1.539\n',
        )
    direct, wide = (derive_text(t) for t in (direct, wide))
    # the links differ (an orifice of the direct circuit, the pipe of the wide one): the orifice law's
    # regularisation width made negligible, p_eps^2 / (4 dp^2) < 1e-12 at these drops (params, eq 2.8)
    params = Parameters().replace({"fluid.flow_regularisation_pressure": 1.0})
    for v in ([0.3, 0.3], [-0.3, 0.3]):
        a = cavitation.explicit_state(direct, params, [0.0, 0.0], v)
        b = cavitation.explicit_state(wide, params, [0.0, 0.0], v)
        # closed form of the difference: the 1 cm of 1 m bore's laminar drop, 128 mu L Q / (pi D^4) ~ 1e-5 Pa
        assert np.allclose(a.force, b.force, rtol=1e-9)


def test_a_check_valve_passes_no_reverse_flow(derive_text):
    from hpmodel import cavitation
    from hpmodel.params import Parameters

    text = _circuit(
        """orifice_area = 58e-6
[struts.left]
type = "I"
[struts.right]
type = "I"
"""
        + "".join(
            f'''[[branches]]
kind = "orifice"
from = "{s}.1"
to = "{s}.2"
[[branches]]
kind = "orifice"
from = "{s}.1"
to = "{s}.3"
area = 1e-5
[[branches]]
kind = "check_valve"
from = "{s}.1"
to = "{s}.3"
area = 1e-4
'''
            for s in ("left", "right")
        ),
        "check valves",
    )
    c = derive_text(text)
    net = network.derive(c)
    cv = next(e for e in net.elements if e.kind == "check_valve")
    drop = sp.Symbol("d", real=True)
    # the exact law: no flow below the cracking pressure, the orifice law above it
    assert cv.flow(drop, regularised=False).subs(drop, -1e5) == 0
    labels = hm.labels("derived", f"forces_{c.key}", "Q", "outputs")
    for v in (0.3, -0.3):
        pair = cavitation.explicit_state(c, Parameters(), [0.0, 0.0], [v, v])
        q = dict(zip(labels, pair.flows))
        through = abs(q["Q_check_valve_13_l"]), abs(q["Q_orifice_13_l"])
        if v > 0:  # compression: chamber 1's oil leaves to chamber 3 through both (the valve open)
            assert q["Q_check_valve_13_l"] > 0 and through[0] > through[1]
        else:  # rebound: the valve closed, its regularised leak a small part of the bleed's flow
            assert through[0] < 0.05 * through[1]


def _reordered(text: str, rename: dict) -> str:
    """The circuit ``text`` with its branches in reverse order and its accumulators and junctions renamed."""
    head, *branches = text.split("[[branches]]\n")
    out = head + "".join("[[branches]]\n" + b for b in reversed(branches))
    for old, new in rename.items():
        out = out.replace(f'"{old}"', f'"{new}"').replace(f".{old}]", f".{new}]")
    return out


def test_a_circuit_gives_the_same_results_in_another_order_and_with_other_names(derive_text):
    from hpmodel import cavitation, excitation, simulation, statics, vehicle
    from hpmodel.params import Parameters

    a = derive_text(IC_ACC)
    b = derive_text(
        _reordered(
            IC_ACC.replace('name = "IC-I with accumulators"', 'name = "renamed"'),
            {"acc_l": "tank_a", "acc_r": "tank_b", "j_l": "tee_a", "j_r": "tee_b"},
        )
    )
    assert [br.name for br in b.branches][0].startswith("orifice_tee_b")  # reordered and renamed indeed
    p = Parameters()
    assert statics.stiffness(a, p)["K"] == pytest.approx(statics.stiffness(b, p)["K"], rel=1e-12)
    for v in ([0.3, 0.3], [-0.2, 0.4]):
        fa, fb = (cavitation.explicit_state(c, p, [0.0, 0.0], v).force for c in (a, b))
        # equal to the orifice law's regularisation: another order makes another branch the link, whose law is the
        # regularised one (derive.network), relative error p_eps^2 / (4 dp^2) = 2.5e-7 at dp ~ 1 MPa (derive.laws)
        assert np.allclose(fa, fb, rtol=2e-6)
    runs = [simulation.simulate(vehicle.VehicleSystem(c, p), excitation.LateralStep(), 1.5, 0.01) for c in (a, b)]
    assert all(r.success for r in runs)
    assert np.max(np.abs(runs[0]["theta_s"] - runs[1]["theta_s"])) < 1e-6 * np.max(np.abs(runs[0]["theta_s"]))


def test_a_mirrored_circuit_gives_mirrored_forces(derive_text):
    from hpmodel import cavitation, statics
    from hpmodel.params import Parameters

    one_sided = (
        IC_ACC.replace('name = "IC-I with accumulators"', 'name = "one-sided"')
        .replace("[accumulators.acc_r]\ngas_volume = 1e-3\n", "")
        .replace('[[branches]]\nkind = "orifice"\nfrom = "j_r"\nto = "acc_r"\narea = 1e-4\n', "")
    )
    mirror = {"left": "right", "right": "left", "j_l": "j_r", "j_r": "j_l", "acc_l": "acc_r"}
    mirrored = one_sided.replace('name = "one-sided"', 'name = "mirrored"')
    mirrored = __import__("re").sub(
        r'"(left|right)(\.\d)"|\[struts\.(left|right)\]|"(j_l|j_r|acc_l)"|\.(acc_l)\]',
        lambda m: m.group(0).replace(
            next(g for g in m.groups() if g and g in mirror), mirror[next(g for g in m.groups() if g and g in mirror)]
        ),
        mirrored,
    )
    a, b = (derive_text(t) for t in (one_sided, mirrored))
    p = Parameters()
    ka, kb = statics.stiffness(a, p)["K"], statics.stiffness(b, p)["K"]
    assert ka["K_ll"] == pytest.approx(kb["K_rr"], rel=1e-12) and ka["K_lr"] == pytest.approx(kb["K_rl"], rel=1e-12)
    assert ka["K_ll"] != pytest.approx(ka["K_rr"], rel=1e-3)  # not symmetric itself
    fa = cavitation.explicit_state(a, p, [0.0, 0.0], [0.1, 0.3]).force
    fb = cavitation.explicit_state(b, p, [0.0, 0.0], [0.3, 0.1]).force
    assert np.allclose(fa, fb[::-1], rtol=1e-10)


STRUTS = '[struts.left]\ntype = "I"\n[struts.right]\ntype = "I"\n'


@pytest.mark.parametrize(
    "text, message",
    [
        (_circuit("strutz = 1\n" + STRUTS), "unknown key 'strutz'"),
        (_circuit(STRUTS).replace('plane = "roll"', 'plane = "pitch"'), "unknown plane 'pitch'"),
        (_circuit(STRUTS.replace('type = "I"', 'type = "III"', 1)), "unknown type 'III'"),
        (_circuit(STRUTS + '[struts.both]\ntype = "I"\ncorner = "left"\n'), "stand on one corner, left"),
        (_circuit('[struts.left]\ntype = "I"\n'), "no strut at corner right"),
        (
            _circuit('[struts.left]\nmain_piston_area = -0.01\nannular_area = 0.002\n[struts.right]\ntype = "I"\n'),
            "main_piston_area = -0.01 m^2 is out of range",
        ),
        (_circuit(STRUTS + "[accumulators.a]\npolytropic_index = 1.4\n"), "give gas_volume"),
        (
            _circuit('[struts.left]\nmain_piston_area = 3e-3\nannular_area = 4e-3\n[struts.right]\ntype = "I"\n'),
            "annular_area = 0.004 m^2 is out of range: valid range is (0, 0.003) m^2, below main_piston_area",
        ),
        (
            _circuit(
                "[struts.left]\nmain_piston_area = 3e-3\nannular_area = 1e-3\nfloating_piston_area = 4e-3\n"
                '[struts.right]\ntype = "I"\n'
            ),
            "floating_piston_area = 0.004 m^2 is out of range: valid range is (0, 0.003] m^2",
        ),
        (
            _circuit(STRUTS + "[accumulators.a]\ngas_volume = 1e-3\npolytropic_index = 2\n"),
            "polytropic_index = 2 is out of range: valid range is [1, 1.67]",
        ),
    ],
)
def test_a_bad_circuit_file_is_refused_naming_the_problem(text, message):
    with pytest.raises(hc.CircuitError, match=__import__("re").escape(message)):
        hc.parse(text, "bad.toml")


def _two_struts(branches: str, extra: str = "", top: str = "") -> str:
    return _circuit(
        top + 'orifice_area = 58e-6\n[struts.left]\ntype = "I"\n[struts.right]\ntype = "I"\n' + extra + branches
    )


def _branch(kind, up, down, more=""):
    return f'[[branches]]\nkind = "{kind}"\nfrom = "{up}"\nto = "{down}"\n{more}'


UC_BRANCHES = "".join(_branch("orifice", f"{s}.1", f"{s}.{c}") for s in ("left", "right") for c in "23")


@pytest.mark.parametrize(
    "text, message",
    [
        (_two_struts(UC_BRANCHES + _branch("valve", "left.1", "right.1")), "unknown kind 'valve'"),
        (_two_struts(UC_BRANCHES + _branch("pipe", "left.1", "left.5")), "unknown node 'left.5'"),
        (_two_struts(UC_BRANCHES + _branch("pipe", "left.1", "left.1")), "joins left.1 to itself"),
        (_two_struts(UC_BRANCHES + _branch("orifice", "left.1", "right.1")), "needs its own area"),
        (
            _two_struts(UC_BRANCHES + _branch("orifice", "left.1", "right.1", "area = 0\n")),
            "area = 0 m^2 is out of range",
        ),
        (
            _two_struts(UC_BRANCHES + _branch("pipe", "left.1", "right.1", "diameter = 0.03\nbore = 1\n")),
            "unknown key 'bore'",
        ),
        (_two_struts(UC_BRANCHES, "[junctions.tee]\n"), "node tee has no branch"),
        (_two_struts(UC_BRANCHES.replace(_branch("orifice", "right.1", "right.3"), "")), "node right.3 has no branch"),
        (_gasless("", "no gas"), "holds no gas: incompressible oil would lock the pistons"),
        (
            _two_struts(UC_BRANCHES, top='published = "cross_13"\n'),
            "published = 'cross_13' says the thesis' printed equations",
        ),
        (
            _circuit('[struts.left]\ntype = "I"\n[struts.right]\ntype = "I"\n').replace("schema = 1", "schema = 2"),
            "this hpmodel reads schema = 1",
        ),
        ("schema = 1\nname = [", "not a TOML file"),
    ],
)
def test_a_circuit_that_cannot_be_a_suspension_is_refused(text, message):
    with pytest.raises(hc.CircuitError, match=__import__("re").escape(message)):
        hc.parse(text, "bad.toml")


def test_a_check_valve_as_the_only_way_for_the_oil_is_refused():
    text = _two_struts(
        "".join(
            _branch("orifice", f"{s}.1", f"{s}.2") + _branch("check_valve", f"{s}.1", f"{s}.3", "area = 1e-4\n")
            for s in ("left", "right")
        )
    )
    with pytest.raises(hc.CircuitError, match="check valve check_valve_13_l is the only way"):
        network.derive(hc.parse(text, "only.toml"))


def test_the_circuit_commands(tmp_path, cache, capsys):
    from hpmodel.cli import main

    assert main(["circuit", "export", "IC-I", "--out", str(tmp_path / "mine.toml")]) == 0
    assert "written to" in capsys.readouterr().out
    assert hc.load(tmp_path / "mine.toml").key == "cross_13"  # an unchanged preset: the thesis' functions
    text = (
        (tmp_path / "mine.toml")
        .read_text()
        .replace('name = "IC-I"', 'name = "mine"')
        .replace('published = "cross_13"\n', "")
    )
    (tmp_path / "mine.toml").write_text(text)
    assert main(["circuit", "check", str(tmp_path / "mine.toml"), "--json"]) == 0
    checked = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in checked["regions"]] == ["left", "right"] and checked["model"].startswith("not derived")
    assert main(["simulate", "--circuit", str(tmp_path / "mine.toml"), "--excitation", "lateral-step"]) == 2
    assert "not derived yet: run `hpmodel circuit derive" in capsys.readouterr().err
    assert main(["circuit", "derive", str(tmp_path / "mine.toml"), "--json"]) == 0
    assert "derived in" in json.loads(capsys.readouterr().out)["output"]
    assert (
        main(["circuit", "derive", str(tmp_path / "mine.toml")]) == 0 and "current, reused" in capsys.readouterr().out
    )
    assert main(["static", "--circuit", str(tmp_path / "mine.toml"), "--json"]) == 0
    # the copy of IC-I derived from its file: Table 3.3's derived IC-I rates (406.7 kN/m, 1023 kN m/rad)
    row = json.loads(capsys.readouterr().out)[0]
    assert row["vertical_rate_n_per_m"] == pytest.approx(406.7e3, rel=1e-3)
    assert row["roll_stiffness_nm_per_rad"] == pytest.approx(1023e3, rel=1e-3)
    assert main(["circuit", "draw", str(tmp_path / "mine.toml"), "--out", str(tmp_path / "mine.png")]) == 0
    assert (tmp_path / "mine.png").stat().st_size > 10_000
    assert main(["circuit", "draw", "UC", "--out", str(tmp_path / "uc.txt")]) == 2
    assert "names no format it writes" in capsys.readouterr().err
    (tmp_path / "bad.toml").write_text(text.replace("[struts.right]", "[struts.right]\ncolour = 1"))
    assert main(["circuit", "check", str(tmp_path / "bad.toml")]) == 2
    assert "unknown key 'colour'" in capsys.readouterr().err


def test_the_example_circuit_in_the_reproduction(tmp_path):
    from hpmodel.thesis import reproduce

    summary = reproduce.reproduce(tmp_path, only="circuits")
    rows = {r["item"]: r for r in summary["circuits"]}
    # closed form (as above, eqs 2.85-2.87 with continuity): IC-I-ACC's regions hold V_40 + 1 L each
    closed = 2 * N * P40 * (A1 + A3) ** 2 * 0.8**2 / (V40 + 1e-3)
    assert rows["IC-I-ACC: roll stiffness"]["circuit"] == pytest.approx(closed, rel=1e-9)
    # Table 3.3's derived IC-I roll stiffness, eqs 2.85-2.87: 2 n P_40 (A_1 + A_3)^2 L_s^2 / V_40
    assert rows["IC-I: roll stiffness"]["circuit"] == pytest.approx(closed * (V40 + 1e-3) / V40, rel=1e-9)
    assert [r["item"] for r in rows.values() if r["closed_form"] is not None and not r["agree"]] == []
    assert {"circuits.csv", "circuit_ic_i_acc.png", "circuits_roll_damping.png"} <= {p.name for p in tmp_path.iterdir()}
    assert "Beyond the thesis: circuits as data" in (tmp_path / "report.md").read_text()


def test_a_turbulent_pipe_drops_by_blasius_where_the_flow_is_fast(derive_text):
    from hpmodel import damping
    from hpmodel.params import Parameters

    text = hc.preset("IC-I").text.replace('published = "cross_13"\n', "").replace('name = "IC-I"', 'name = "turbulent"')
    text = text.replace('to = "right.3"\n', 'to = "right.3"\nfriction = "turbulent"\n').replace(
        'to = "left.3"\n', 'to = "left.3"\nfriction = "turbulent"\n'
    )
    c = derive_text(text)
    p = Parameters()
    rho, mu, d, length = p.fluid.density, p.fluid.viscosity, p.pipe.diameter, p.pipe.length
    for v in (0.02, 2.0):
        # closed form: in bounce each cross pipe carries the annulus' flow Q = A_3 v (eq 2.15); its drop is the larger
        # of Hagen-Poiseuille's 128 mu L Q / (pi D^4) (eq 2.18) and Blasius' f L rho u^2 / (2 D), f = 0.3164 Re^-1/4
        # (smooth pipes), u = 4 Q / (pi D^2), Re = rho u D / mu; it acts on the annulus: FDL = A_3 dp
        q = A3 * v
        u = 4 * q / (math.pi * d**2)
        laminar = 128 * mu * length * q / (math.pi * d**4)
        blasius = 0.3164 * (rho * u * d / mu) ** -0.25 * length / d * rho * u**2 / 2
        row = damping.characteristics(c, p, "derived", [v], cavitation=False)[0]
        assert row["fdl_n"] == pytest.approx(A3 * max(laminar, blasius), rel=1e-9)
        # the laminar law rules at the slow point, Blasius' at the fast one (Re above 1188 from about 1 m/s)
        assert (blasius > laminar) == (v > 1.0)
