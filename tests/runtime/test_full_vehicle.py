"""The two-axle vehicles (issue 23): the derivation, its reductions, the four-wheel presets, modal analysis.

Reference values name their source: Table 3.1 (the vehicle), Table 3.3 (strut rates and roll stiffness), the
closed forms of eqs 2.6 and 3.4 (a strut's rate ``P_40 A_e / x_0``), of springs in series and of the describing
function of a quadratic damper (``8 / (3 pi)``); everything else is an invariant (the roll plane and the pitch
plane as reductions of the full vehicle, mirror and front/rear symmetry, energy) or a limit.
"""

import json
import math

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from derive import full_vehicle as fv
from derive.symbols import L_t as L_T_SYMBOL
from derive.symbols import a_y
from hpmodel import analysis, cli, configs, excitation, metrics, modes, simulation, vehicle
from hpmodel import circuit as hc
from hpmodel.params import ParameterError, Parameters

P = Parameters()
FOUR_WHEEL = [n for n in hc.presets() if hc.preset(n).plane == "full"]
#: Table 3.1: sprung mass, tyre stiffness and half tracks; Table 3.2 areas; section 3.2's static deflection
M_S, K_TYRE, L_S, L_T = 17748.0, 3574800.0, 0.8, 1.03
A_1, A_3, X_0, P_A, G = 0.01434, 0.0024, 0.11, 101325.0, 9.81
A_E = A_1 - A_3
#: Table 3.3, per strut pair: UC-RB's and IC-I's roll stiffness (the roll plane of one axle)
K_ROLL = {"UC-RB": 851.8e3, "IC-I": 1023e3}


def system(name, vehicle_model="full", params=P, **kw):
    return vehicle.VehicleSystem(configs.get(name), params, vehicle=vehicle_model, **kw)


def run(sys_, source, duration=3.0):
    r = simulation.simulate(sys_, source, duration, output_step=0.01)
    assert r.success, r.message
    return r


# --- the derivation ---------------------------------------------------------------------------


def test_the_pitch_plane_is_the_full_vehicle_with_its_rolls_locked():
    full, pitch = fv.equations("full"), fv.equations("pitch")
    locked = {s: 0 for q, qd in zip(fv.COORDINATES, fv.VELOCITIES) if q in fv.LOCKED["pitch"] for s in (q, qd)}
    assert set(pitch) == {fv.x_s, fv.phi_s, fv.x_uf, fv.x_ur}
    assert all(sp.simplify(pitch[q] - full[q].subs(locked)) == 0 for q in pitch)


def test_the_derived_equations_conserve_energy_with_the_forces_doing_work():
    # d/dt (T + V) = -sum F_c x_c' + sum tyre damping work, still road, no accelerations (Lagrange's check)
    acc = fv.equations("full")
    energy = sum(fv.energies("full").values())
    rates = dict(zip(fv.ACCELERATIONS, [acc[q] for q in fv.COORDINATES]))
    d_energy = sum(
        sp.diff(energy, q) * qd + sp.diff(energy, qd) * rates[qdd]
        for q, qd, qdd in zip(fv.COORDINATES, fv.VELOCITIES, fv.ACCELERATIONS)
    )
    still = {s: 0 for s in fv.ROAD + fv.ROAD_RATES + (fv.a_x, a_y)}
    strut_power = -sum(F * fv.time_rate(fv.strut_compression(c)) for c, F in zip(fv.CORNERS, fv.FORCES))
    # with the tyres' elastic part in V, the tyre forces do the work of their damping only
    tyre_power = sum(
        (F_t - fv.K_ta[c[0]] * (fv.ROAD[i] - fv.axle_point(c, fv.SIDE_Y[c[1]] * L_T_SYMBOL)))
        * fv.time_rate(fv.axle_point(c, fv.SIDE_Y[c[1]] * L_T_SYMBOL))
        for i, (c, F_t) in enumerate(zip(fv.CORNERS, fv.TYRE_FORCES))
    )
    assert sp.simplify((d_energy - strut_power - tyre_power).subs(still)) == 0


# --- reductions and symmetry in the time domain ----------------------------------------------------


def test_the_full_vehicle_of_two_equal_axles_rolls_as_the_roll_plane():
    # pitch does not enter a lateral step on a symmetric vehicle: each axle is the roll plane's, half of it
    roll_plane = run(vehicle.VehicleSystem(configs.get("UC-RB"), P), excitation.LateralStep())
    full = run(system("full-UC"), excitation.LateralStep())
    assert np.max(np.abs(full["theta_s"] - roll_plane["theta_s"])) < 1e-6
    assert np.max(np.abs(full["theta_uf"] - roll_plane["theta_u"])) < 1e-6
    assert np.max(np.abs(full["phi_s"])) < 1e-9


def test_about_roll_centres_two_equal_axles_roll_as_the_roll_plane_about_its_roll_centre():
    # the roll-centre axis on both axles alike: the axles roll alike, the body does not yaw, and each axle is half
    # of the roll plane's roll-centre model (derive/vehicle.py against derive/full_vehicle.py)
    axis = vehicle.Assumptions(roll_axis="roll_centre")
    roll_plane = run(vehicle.VehicleSystem(configs.get("UC-RB"), P, assumptions=axis), excitation.LateralStep())
    full = run(system("full-UC", assumptions=axis), excitation.LateralStep())
    assert np.max(np.abs(full["theta_s"] - roll_plane["theta_s"])) < 1e-6
    assert np.max(np.abs(full["theta_uf"] - roll_plane["theta_u"])) < 1e-6
    cg = run(system("full-UC"), excitation.LateralStep())
    assert np.max(np.abs(full["theta_s"] - cg["theta_s"])) > 1e-3  # the axis matters
    with pytest.raises(vehicle.VehicleError, match="rolls are locked"):
        system("full-UC", "pitch-plane", assumptions=axis)


def test_the_roll_centre_axis_conserves_energy_and_steers_the_body_when_the_axles_roll_apart():
    acc = fv.equations("full", "roll_centre")
    energy = sum(fv.energies("full", "roll_centre").values())
    rates = dict(zip(fv.ACCELERATIONS, [acc[q] for q in fv.COORDINATES]))
    d_energy = sum(
        sp.diff(energy, q) * qd + sp.diff(energy, qd) * rates[qdd]
        for q, qd, qdd in zip(fv.COORDINATES, fv.VELOCITIES, fv.ACCELERATIONS)
    )
    still = {s: 0 for s in fv.ROAD + fv.ROAD_RATES + (fv.a_x, a_y) + fv.FORCES + fv.TYRE_FORCES}
    # no forces, no road, no accelerations: T + V conserved; the tyres' elastic energy and the bars' balance them
    tyre = sum(
        fv.K_ta[c[0]]
        * (fv.ROAD[i] - fv.axle_point(c, fv.SIDE_Y[c[1]] * L_T_SYMBOL))
        * fv.time_rate(fv.axle_point(c, fv.SIDE_Y[c[1]] * L_T_SYMBOL))
        for i, c in enumerate(fv.CORNERS)
    )
    assert sp.simplify((d_energy + tyre).subs(still)) == 0
    psi = fv.lateral_motion("roll_centre")["psi"]
    assert psi.subs({fv.theta_uf: 0.01, fv.theta_ur: 0.01, fv.h_ra["f"]: 1.0, fv.h_ra["r"]: 1.0}) == 0
    assert psi.subs({fv.theta_uf: 0.0, fv.theta_ur: 0.01}) != 0


def test_the_pitch_plane_pitches_as_the_full_vehicle_under_braking():
    full = run(system("full-IC-I"), excitation.BrakingStep())
    pitch = run(system("full-IC-I", "pitch-plane"), excitation.BrakingStep())
    assert np.max(np.abs(full["phi_s"] - pitch["phi_s"])) < 1e-6 * np.max(np.abs(full["phi_s"]))
    assert np.max(np.abs(full["theta_s"])) < 1e-9


@pytest.mark.parametrize("name", FOUR_WHEEL)
def test_a_lateral_load_and_its_mirror_roll_the_body_opposite_ways(name):
    # a steady a_y and -a_y: the body rolls opposite ways and each corner strokes as its mirror corner
    held = {a: excitation.TimeSeries((0.0, 10.0), (0.0, 0.0), (0.0, 0.0), (a, a)) for a in (2.0, -2.0)}
    plus, minus = (run(system(name), held[a], 2.0) for a in (2.0, -2.0))
    assert np.max(np.abs(plus["theta_s"])) > 1e-3
    assert np.max(np.abs(plus["theta_s"] + minus["theta_s"])) < 1e-8
    for a, b in (("fl", "fr"), ("rl", "rr")):
        assert np.max(np.abs(plus[f"x_{a}"] - minus[f"x_{b}"])) < 1e-8


def test_braking_and_accelerating_pitch_a_symmetric_vehicle_front_for_rear():
    # cg mid-wheelbase, axles alike: a_x and -a_x are mirror images front for rear
    sys_ = system("full-UC")
    nose_down = analysis.static_state(sys_, longitudinal=-2.0)
    nose_up = analysis.static_state(sys_, longitudinal=2.0)
    i = sys_.states.index("phi_s")
    assert nose_down[i] > 0 and nose_up[i] == pytest.approx(-nose_down[i], rel=1e-9)
    assert nose_down[sys_.states.index("x_uf")] == pytest.approx(nose_up[sys_.states.index("x_ur")], rel=1e-9)
    assert analysis.pitch_gradient(sys_, -2.0) == pytest.approx(nose_down[i] / 2.0)


def test_the_rear_axle_meets_a_bump_wheelbase_over_speed_later():
    r = run(system("full-UC"), excitation.RoadPulse(speed=10.0), 2.0)
    delay = P.axles.wheelbase / 10.0
    t = r.time
    front = np.interp(t - delay, t, r["x_ofl"], left=0.0)
    assert np.max(np.abs(r["x_orl"] - front)) < 2e-3 * 0.05  # the output grid's interpolation


def test_a_twist_ditch_lifts_the_diagonals_and_a_braking_step_decelerates():
    t = np.linspace(0.0, 5.0, 51)
    ditch = excitation.TwistDitch(height=0.04)
    s = ca.SX.sym("t")
    f = ca.Function("c", [s], [ca.vertcat(*ditch.corners(s, 0.3))])
    held = np.array(f(2.0).full()).ravel()
    assert held[:4].tolist() == pytest.approx([0.04, -0.04, -0.04, 0.04])  # fl, rr up; fr, rl down
    brake = excitation.BrakingStep().sample(t)
    assert brake["a_x"][-1] == pytest.approx(-3.0, rel=1e-3) and np.all(brake["a_y"] == 0)


@pytest.mark.parametrize("name", ["full-UC", "full-warp-free"])
def test_energy_only_falls_once_the_road_is_still(name):
    # after a bump the orifices only dissipate: the vehicle's energy (with the gas's) never rises
    r = run(system(name, assumptions=vehicle.Assumptions(tyre_lift_off=False)), excitation.RoadPulse(speed=20.0), 3.0)
    after = r.time > 0.5 + 0.375 + P.axles.wheelbase / 20.0
    energy = r["energy"][after]
    assert np.all(np.diff(energy) <= 1e-6 * np.max(np.abs(energy)))


def test_a_deep_twist_ditch_meets_the_stops_and_lifts_a_tyre_and_says_so():
    # 0.1 m a corner on the coach's beam axles: 0.078 m at the struts, past the 0.06 m rebound clearance (defaults)
    physical = run(system("full-UC"), excitation.TwistDitch(height=0.1), 5.0)
    block = physical.validity
    assert block["stop_contacts"]["count"] >= 1 and block["tyre_lift_off_s"] > 0
    assert any("end stops met" in w for w in block["warnings"]) and any("left the road" in w for w in block["warnings"])
    thesis = run(system("full-UC", assumptions=vehicle.THESIS), excitation.TwistDitch(height=0.1), 5.0)
    # the thesis' struts have no stops: the stroke past the clearances is reported instead
    assert thesis.validity["stroke_exceeded_s"] > 0
    assert any("past its stop clearances" in w for w in thesis.validity["warnings"])


@pytest.mark.parametrize("name", FOUR_WHEEL)
def test_the_four_wheel_circuits_balance_their_power(name, rng):
    # Tellegen, symbolically: the struts' power is the gas springs' plus sum dp Q over every branch; numerically at
    # random motions every restriction dissipates (dp Q >= 0) and the left/right mirror of the motion mirrors the forces
    from derive import network

    c = configs.get(name)
    assert network.power_balance_error(network.derive(c)) < 1e-12
    from hpmodel import model as hm

    fn = f"forces_{c.key}"
    p = hm.vector("derived", fn, "p", hm.values(c, P, "derived"))
    mirror = [1, 0, 3, 2]  # fl <-> fr, rl <-> rr
    for _ in range(10):
        x, v = rng.uniform(-0.05, 0.05, 4), rng.uniform(-1.0, 1.0, 4)
        out = hm.evaluate("derived", fn, x=x, v=v, p=p)
        gas_power, dissipation = out["power"]
        assert float(out["F"] @ v) == pytest.approx(gas_power + dissipation, rel=1e-9, abs=1e-6)
        assert np.all(out["dp"] * out["Q"] >= -1e-9) and dissipation >= 0
        flipped = hm.evaluate("derived", fn, x=x[mirror], v=v[mirror], p=p)
        np.testing.assert_allclose(flipped["F"], out["F"][mirror], rtol=1e-9, atol=1e-6)


# --- modal analysis ------------------------------------------------------------------------------


def test_full_uc_modal_stiffness_is_the_closed_form():
    k = modes.modal_stiffness(system("full-UC"))
    # eqs 2.6 and 3.4: a strut's rate P_40 A_e / x_0 with P_40 = P_a + W / A_e, W of Table 3.1 over 4 struts
    rate = (P_A + M_S * G / 4 / A_E) * A_E / X_0
    assert k.suspension["bounce"] == pytest.approx(4 * rate, rel=1e-9)
    # roll: the front and rear axle, each Table 3.3's UC-RB pair
    assert k.suspension["roll"] == pytest.approx(2 * K_ROLL["UC-RB"], rel=5e-3)
    # pitch: the corners at l_f = l_r = wheelbase / 2
    assert k.suspension["pitch"] == pytest.approx(4 * rate * (P.axles.wheelbase / 2) ** 2, rel=1e-9)
    # bounce in series with the tyres (beam axles: the tyres' rate 4 K_t)
    assert k.with_tyres["bounce"] == pytest.approx(1 / (1 / (4 * rate) + 1 / (4 * K_TYRE)), rel=1e-9)
    # the patterns decouple on a symmetric vehicle
    off = k.coupling - np.diag(np.diag(k.coupling))
    assert np.max(np.abs(off)) < 1e-9 * np.max(np.abs(k.coupling))


def test_full_ic_i_rolls_as_two_ic_i_axles():
    k = modes.modal_stiffness(system("full-IC-I"))
    assert k.suspension["roll"] == pytest.approx(2 * K_ROLL["IC-I"], rel=5e-3)  # Table 3.3, per pair


def test_the_warp_free_circuit_is_warp_soft_and_roll_stiff():
    uc, free = (modes.modal_stiffness(system(n)) for n in ("full-UC", "full-warp-free"))
    assert free.suspension["warp"] <= uc.suspension["warp"] / 10
    assert free.suspension["roll"] >= uc.suspension["roll"]
    assert free.with_tyres["warp"] <= uc.with_tyres["warp"] / 10


def test_the_patterns_are_orthogonal_for_a_mid_wheelbase_cg():
    psi = modes.patterns(system("full-X"))
    gram = psi @ psi.T
    assert np.max(np.abs(gram - np.diag(np.diag(gram)))) < 1e-12


def test_equivalent_damping_of_quadratic_orifices_is_the_describing_function():
    # UC's orifices (eq 2.8, derived UC strut): F_d = rho (A_e^3 + A_3^3) v|v| / (2 C_d^2 a^2) per strut; a
    # harmonic v of amplitude V through c v|v| dissipates as the viscous 8 c V / (3 pi)
    rho, c_d, a, V = 912.0, 0.7, 0.75e-4, 0.1
    c = rho * (A_E**3 + A_3**3) / (2 * c_d**2 * a**2)
    bounce = next(r for r in modes.equivalent_damping(system("full-UC"), V) if r["mode"] == "bounce")
    assert bounce["damping_coefficient"] == pytest.approx(4 * 8 * c * V / (3 * math.pi), rel=1e-6)


def test_the_natural_modes_are_named_by_what_moves():
    rows = modes.natural_modes(system("full-UC"))
    names = [r["mode"] for r in rows]
    assert names[:3] == ["roll", "pitch", "bounce"]
    assert {"wheel hop (front)", "wheel hop (rear)", "warp", "axle roll"} <= set(names)
    bounce = next(r for r in rows if r["mode"] == "bounce")
    k = modes.modal_stiffness(system("full-UC")).with_tyres["bounce"]
    # the body on the struts in series with the tyres (the axles' 2500 kg against 17748: within 10 %)
    assert bounce["frequency_hz"] == pytest.approx(math.sqrt(k / M_S) / (2 * math.pi), rel=0.1)


def test_the_natural_modes_about_a_rolled_state_are_mirror_symmetric():
    # a steady lateral load and its mirror: the same frequencies (mirror symmetry); not those at rest (the gas
    # springs of the rolled body are no longer alike)
    sys_ = system("full-IC-I")
    rest, left, right = ([r["frequency_hz"] for r in modes.natural_modes(sys_, lateral=a)] for a in (0.0, 2.0, -2.0))
    assert left == pytest.approx(right, rel=1e-9)
    assert max(abs(a / b - 1) for a, b in zip(left, rest)) > 1e-3


def test_a_road_run_reports_each_corner():
    r = run(system("full-UC", ride_filters=True), excitation.random_road("C", 20.0, 3.0, 1, 2 * L_T), 3.0)
    m = metrics.of_run(r.dense_time, r.dense_series, P)
    assert set(m["corners"]) == {"fl", "fr", "rl", "rr"}
    assert max(c["dynamic_tyre_load_ratio"] for c in m["corners"].values()) == pytest.approx(
        m["dynamic_tyre_load_ratio"]
    )
    assert m["weighted_rms_pitch_rad_per_s2"] > 0 and m["peak_pitch_rad"] > 0


# --- presets, parameters and bad input ------------------------------------------------------------


def test_the_four_wheel_presets_are_there():
    assert FOUR_WHEEL == ["full-UC", "full-IC-I", "full-IC-IIa", "full-X", "full-anti-pitch", "full-warp-free"]


def test_a_roll_plane_circuit_on_two_axles_and_a_four_wheel_one_on_the_roll_plane_are_refused():
    with pytest.raises(vehicle.VehicleError, match="four-wheel circuit"):
        vehicle.VehicleSystem(configs.get("UC"), P, vehicle="full")
    with pytest.raises(vehicle.VehicleError, match="roll-plane circuit"):
        vehicle.VehicleSystem(configs.get("full-UC"), P, vehicle="roll-plane")
    with pytest.raises(vehicle.VehicleError, match="needs two axles"):
        vehicle.VehicleSystem(configs.get("UC"), P).functions(excitation.BrakingStep())
    with pytest.raises(vehicle.VehicleError, match="unknown vehicle|valid"):
        vehicle.VehicleSystem(configs.get("full-UC"), P, vehicle="bicycle")


def test_axle_parameters_are_checked():
    with pytest.raises(ParameterError, match="axles.front_share"):
        P.replace({"axles.front_share": 1.0})
    with pytest.raises(vehicle.VehicleError, match="must be even"):
        system("full-UC", params=P.replace({"vehicle.struts_per_side": 3}))


def test_a_rear_heavy_vehicle_carries_its_loads_at_rest():
    p = P.replace({"axles.front_share": 0.4})
    sys_ = system("full-IC-I", params=p)
    r = run(sys_, excitation.Excitation(), 1.0)
    assert np.max(np.abs(r["x_s"])) < 1e-9 and np.max(np.abs(r["phi_s"])) < 1e-9
    loads = {c: r[f"tyre_load_{c}"][0] for c in ("fl", "rl")}
    assert loads["rl"] / loads["fl"] == pytest.approx((0.6 * M_S + 1250) / (0.4 * M_S + 1250), rel=1e-9)


# --- CLI ---------------------------------------------------------------------------------------------


def test_the_modes_command(capsys, tmp_path):
    assert cli.main(["modes", "--circuit", "full-UC", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    rows = {r["mode"]: r for r in out["rows"]}
    assert rows["bounce"]["unit"] == "N/m" and rows["roll"]["unit"] == "N m/rad"
    assert set(out["patterns"]) == set(modes.MODES)
    figure = tmp_path / "modes.png"
    assert cli.main(["modes", "--compare", "--plot", str(figure), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert {r["circuit"] for r in rows} == set(FOUR_WHEEL) and figure.stat().st_size > 10_000
    assert cli.main(["modes", "--circuit", "UC"]) == 2
    assert "two-axle vehicles" in capsys.readouterr().err
    assert cli.main(["modes", "--circuit", "full-UC", "--plot", str(figure)]) == 2
    assert "--compare" in capsys.readouterr().err
    for bad in ("nan", "0", "-1", "11"):  # the velocity amplitude's range, (0, 10] m/s
        for where in (["--circuit", "full-UC"], ["--compare"]):
            assert cli.main(["modes", *where, "--velocity", bad]) == 2
            assert "valid range is (0, 10] m/s" in capsys.readouterr().err


def test_simulate_drives_the_full_vehicle(capsys):
    assert (
        cli.main(["simulate", "--config", "full-UC", "--excitation", "braking-step", "--duration", "3", "--json"]) == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["metrics"]["pitch_gradient_rad_per_m_per_s2"] > 0  # nose down under braking
    assert cli.main(["simulate", "--config", "UC", "--excitation", "twist-ditch"]) == 2
    assert "needs two axles" in capsys.readouterr().err


def test_the_passenger_car_set_loads_its_axles_by_its_front_share():
    car = Parameters.from_toml("passenger-car")
    assert car.axles.wheelbase == 2.7 and car.vehicle.sprung_mass == 1300.0  # hpmodel/vehicles/passenger-car.toml
    k = modes.modal_stiffness(system("full-UC", params=car)).suspension["bounce"]
    # eqs 2.6 and 3.4 per axle: each strut's rate (P_a + W_a / A_e) A_e / x_0, W_a its axle's share over 2 struts
    a_e, x_0 = 1.0e-3 - 0.3e-3, 0.12
    rates = [(P_A + share * 1300.0 * G / 2 / a_e) * a_e / x_0 for share in (0.55, 0.45)]
    assert k == pytest.approx(2 * sum(rates), rel=1e-9)
    with pytest.raises(ParameterError, match="no-such-set"):
        Parameters.from_toml("no-such-set")


# --- design --------------------------------------------------------------------------------------------


def test_a_four_wheel_circuit_is_designed_under_a_roll_limit_and_its_resimulation_confirms_it():
    from hpmodel import design

    bounds = {"strut.orifice_area": (2e-5, 3e-4), "pipe.diameter": (0.01, 0.05)}
    result = design.optimise("full-IC-I", bounds, P, roll_limit=0.05, road=("C", 25.0, 2.0, 1))
    assert result.success and result.status == "Solve_Succeeded"
    assert result.weighted_rms_after <= result.weighted_rms_before
    assert result.peak_roll_after_rad <= 0.05 + 1e-6
    check = result.resimulated  # simulate, with its own tolerances, confirms the optimiser's numbers
    assert check["success"]
    assert check["weighted_rms_vertical_m_per_s2"] == pytest.approx(result.weighted_rms_after, rel=1e-3)
    assert check["peak_roll_rad"] == pytest.approx(result.peak_roll_after_rad, rel=1e-3)


@pytest.mark.slow  # about 25 s: the spectral function over 625 nodes, limited-memory updates (one variable)
def test_a_four_wheel_circuit_is_designed_by_the_spectral_method(capsys):
    import json

    from hpmodel import spectral
    from hpmodel.cli import main

    # full-UC's orifices for the least Wk on class C at 25 m/s under a working space of 0.8 (3 RMS strokes over the
    # stop clearance): a smaller orifice damps more and strokes less, so the limit binds at the optimum
    argv = ["optimise", "--config", "full-UC", "--vary", "strut.orifice_area=2e-5:5e-4", "--max-working-space", "0.8"]
    assert main([*argv, "--method", "spectral", "--duration", "5", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["success"] and result["hessian"] == "limited-memory"  # one variable (design.Problem.hessian)
    after = result["weighted_rms_vertical_after_m_per_s2"]
    assert after < result["weighted_rms_vertical_before_m_per_s2"]
    assert result["road_limits"]["working_space"]["after"] == pytest.approx(0.8, rel=1e-5)
    # the optimum's spectral answer is the ride answer of the designed vehicle (one computation, two routes)
    designed = system("full-UC").with_design(result["variables"])
    answer = spectral.ride(designed, "C", 25.0).metrics
    assert answer["weighted_rms_vertical_m_per_s2"] == pytest.approx(after, rel=1e-6)
    assert result["resimulated"]["weighted_rms_vertical_difference"] is not None  # the judge's 5 s road, reported


def test_a_circuit_s_own_value_is_a_parameter_and_its_closed_form_holds():
    # the warp-free circuit's roll stiffness is its two side lines' gas springs, n P A^2 / V (eq 2.10 at rest): a
    # doubled side volume halves it, and the axle lines see no roll
    base = system("full-warp-free")
    doubled = base.with_design({"circuit.acc_side_*.gas_volume": 2 * 2.6e-3})  # the file's 2.6 L, doubled
    assert dict(doubled.settings) == {"circuit.acc_side_*.gas_volume": 5.2e-3}
    k0, k1 = (modes.modal_stiffness(s).suspension["roll"] for s in (base, doubled))
    assert k1 == pytest.approx(k0 / 2, rel=1e-9)
    free = vehicle.VehicleSystem(configs.get("full-warp-free"), P, free=("circuit.acc_side_*.gas_volume",))
    assert free.free_values == [2.6e-3]
    with pytest.raises(vehicle.VehicleError, match="names no value set in the file"):
        vehicle.VehicleSystem(configs.get("full-warp-free"), P, free=("circuit.acc_nowhere.gas_volume",))
    with pytest.raises(vehicle.VehicleError, match="state at rest"):
        vehicle.VehicleSystem(configs.get("full-warp-free"), P, free=("circuit.acc_axle_f.static_pressure",))
    with pytest.raises(vehicle.VehicleError, match="out of range"):
        base.with_design({"circuit.acc_side_*.gas_volume": -1.0})


def test_the_warp_free_circuit_s_accumulators_are_designed_under_a_roll_limit():
    from hpmodel import design

    bounds = {"circuit.acc_side_*.gas_volume": (1e-3, 8e-3)}
    result = design.optimise("full-warp-free", bounds, P, roll_limit=0.05, road=("C", 25.0, 2.0, 1))
    assert result.success, result.status
    assert result.peak_roll_after_rad <= 0.05 + 1e-6
    assert result.resimulated["peak_roll_rad"] == pytest.approx(result.peak_roll_after_rad, rel=1e-3)
    with pytest.raises(design.DesignError, match="out of range"):
        design.optimise("full-warp-free", {"circuit.acc_side_*.gas_volume": (1e-3, 2.0)}, P, road=("C", 25.0, 2.0, 1))
