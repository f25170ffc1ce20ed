"""Design by the spectral metrics (issue 24): one CasADi function of the design variables with exact first and
second derivatives (hpmodel.spectral.Linearisation), Ipopt with the exact Hessian, the time domain as the judge."""

import json

import casadi as ca
import numpy as np
import pytest

from hpmodel import configs, design, spectral, vehicle
from hpmodel.params import Parameters

P = Parameters()
ROAD = ("C", 25.0, 2.0, 1)  # the spectral method reads its class and speed; the judge's run is 2 s
NAMES = ("strut.orifice_area", "pipe.diameter")


@pytest.fixture(scope="module")
def linear():
    return spectral.Linearisation(vehicle.VehicleSystem(configs.get("IC-I"), P, free=NAMES), "C", 25.0)


def test_the_function_at_the_nominal_design_is_the_ride_answer(linear):
    # the design function and hpmodel.spectral.ride are one computation: equal at the nominal design, to the
    # fixed point's Newton tolerance (1e-10 m/s on a root of 0.13 m/s)
    answer = spectral.ride(vehicle.VehicleSystem(configs.get("IC-I"), P), "C", 25.0)
    rms = np.array(linear.function(linear.system.free_values)[0].full()).ravel()
    assert linear.metrics(rms) == pytest.approx(answer.metrics, rel=1e-8)


def test_exact_gradient_and_hessian_equal_central_differences(linear):
    # reference: central differences of the function's value (an independent estimate of its derivatives)
    x = ca.MX.sym("x", 2)
    wk = linear.function(x)[0][0]
    gradient = ca.Function("g", [x], [ca.gradient(wk, x)])
    hessian = ca.Function("h", [x], [ca.hessian(wk, x)[0]])
    point = np.array([8e-5, 0.02])
    value = ca.Function("f", [x], [wk])
    steps = point * 1e-4
    fd_gradient, fd_hessian = np.zeros(2), np.zeros((2, 2))
    for i in range(2):
        e = np.zeros(2)
        e[i] = steps[i]
        fd_gradient[i] = (float(value(point + e)) - float(value(point - e))) / (2 * steps[i])
        fd_hessian[:, i] = (
            np.array(gradient(point + e).full()).ravel() - np.array(gradient(point - e).full()).ravel()
        ) / (2 * steps[i])
    assert np.array(gradient(point).full()).ravel() == pytest.approx(fd_gradient, rel=1e-5)
    assert np.array(hessian(point).full()) == pytest.approx(fd_hessian, rel=1e-4, abs=1e-6 * np.abs(fd_hessian).max())


@pytest.fixture(scope="module")
def spectral_optimum():
    # a 6 s judge: its stationary part (after the 1 s fade-in) long enough to measure (spectral.MEASURED)
    return design.optimise("UC", {"strut.orifice_area": (2e-5, 3e-4)}, P, road=("C", 25.0, 6.0, 1), method="spectral")


def test_the_spectral_optimum_is_stationary_and_judged_in_the_time_domain(spectral_optimum):
    r = spectral_optimum
    assert r.success and r.status == "Solve_Succeeded" and r.method == "spectral"
    area = r.variables["strut.orifice_area"]
    assert 2e-5 < area < 3e-4  # inside the bounds: the objective's own minimum

    # KKT at an interior optimum: the slope vanishes; reference: central differences of the spectral answer
    def wk(a):
        system = vehicle.VehicleSystem(configs.get("UC"), P.replace({"strut.orifice_area": a}))
        return spectral.ride(system, "C", 25.0).metrics["weighted_rms_vertical_m_per_s2"]

    h = 1e-3 * area
    slope = (wk(area + h) - wk(area - h)) / (2 * h)
    assert abs(slope * area) < 1e-4 * r.weighted_rms_after  # |d f / d ln a| within Ipopt's tolerance
    assert r.weighted_rms_after < r.weighted_rms_before
    # the judge: the re-simulated road's stationary part (what the spectral answer is of), its difference reported
    judged = r.resimulated["stationary_weighted_rms_vertical_m_per_s2"]
    assert r.resimulated["weighted_rms_vertical_difference"] == pytest.approx(judged / r.weighted_rms_after - 1)
    assert r.hessian == "exact"  # no roll limit: nothing but explicit functions


@pytest.mark.slow  # 35 s
def test_the_benchmark_s_three_variable_design_converges_under_its_roll_limit():
    # issue 24's target case (benchmarks --only spectral-design): IC-I's orifice area, pipe diameter and length on
    # class C at 25 m/s under a peak roll of 0.05 rad ends with Solve_Succeeded, well within Ipopt's 50 iterations
    # (20 in the benchmark's record); the judge's road shortened to 2 s here
    names = ("strut.orifice_area", "pipe.diameter", "pipe.length")
    r = design.optimise("IC-I", {n: design.VARIABLES[n] for n in names}, P, 0.05, ROAD, method="spectral")
    assert r.status == "Solve_Succeeded" and r.iterations <= 30
    assert r.peak_roll_after_rad <= 0.05 * (1 + 1e-6) and r.weighted_rms_after < r.weighted_rms_before


def test_the_hessian_is_exact_unless_the_roll_step_is_a_dae():
    # IDAS gives no second-order sensitivities of the step run with valves (Invalid_Number_Detected otherwise)
    plain = design.Problem("UC", P, ("strut.orifice_area",), *design._road(ROAD, P), spectrum=("C", 25.0))
    valved = design.Problem(
        "UC", P, ("strut.orifice_area",), *design._road(ROAD, P), valve=design._valve("damping"), spectrum=("C", 25.0)
    )
    assert (plain.hessian(0.05), valved.hessian(0.05), valved.hessian(None)) == ("exact", "limited-memory", "exact")
    time_method = design.Problem("UC", P, ("strut.orifice_area",), *design._road(ROAD, P))
    assert time_method.hessian(0.05) == "limited-memory"


@pytest.mark.slow  # 40 s: the spectral stage, then the time domain's from its optimum
def test_spectral_then_time_starts_the_time_domain_at_the_spectral_optimum():
    r = design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, P, 0.05, ROAD, method="spectral+time")
    first = r.spectral_start
    assert r.method == "spectral+time" and first["success"] and r.success
    assert r.start == pytest.approx(first["variables"], rel=1e-12)
    # the roll limit binds both ways: the same area to Ipopt's tolerance (it sets the step's roll, not the road)
    assert r.variables["strut.orifice_area"] == pytest.approx(first["variables"]["strut.orifice_area"], rel=1e-4)
    assert r.peak_roll_after_rad <= 0.05 * (1 + 1e-6)
    assert r.resimulated["weighted_rms_vertical_difference"] == pytest.approx(0.0, abs=1e-5)  # its own road


def test_the_spectral_method_refuses_what_it_cannot_answer():
    with pytest.raises(design.DesignError, match="min_pressure limit has no spectral value"):
        design.optimise(
            "UC", {"strut.orifice_area": (2e-5, 3e-4)}, P, road=ROAD, method="spectral", limits={"min_pressure": 1e5}
        )
    with pytest.raises(design.DesignError, match="unknown method 'fast'"):
        design.optimise("UC", {"strut.orifice_area": (2e-5, 3e-4)}, P, road=ROAD, method="fast")


@pytest.mark.slow  # 15 s
def test_optimise_cli_with_the_spectral_method(capsys):
    from hpmodel.cli import main

    code = main(
        [
            "optimise",
            "--config",
            "UC",
            "--vary",
            "strut.orifice_area=2e-5:3e-4",
            "--method",
            "spectral",
            "--duration",
            "6",
            "--json",
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["method"] == "spectral" and out["status"] == "Solve_Succeeded"
    assert out["resimulated"]["weighted_rms_vertical_difference"] is not None


@pytest.fixture(scope="module")
def swept():
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, free=("strut.orifice_area",))
    return spectral.sweep(
        system, {"strut.orifice_area": [3e-5, 1e-4, 2.5e-4]}, "C", 25.0, best=1, seeds=1, duration=5.0
    )


def test_a_sweep_ranks_every_design_and_checks_the_best_in_the_time_domain(swept):
    rows = swept["rows"]
    assert swept["designs"] == 3 and len(rows) == 3 and all("message" not in r for r in rows)
    key = "spectral.weighted_rms_vertical_m_per_s2"
    assert [r[key] for r in rows] == sorted(r[key] for r in rows)
    # each row is the spectral answer of the system built with that design (hpmodel.spectral.ride: its own
    # fixed point, not the mapped screening), to Newton's tolerance
    for r in rows:
        system = vehicle.VehicleSystem(configs.get("IC-I"), P.replace({"strut.orifice_area": r["strut.orifice_area"]}))
        answer = spectral.ride(system, "C", 25.0).metrics
        assert {k: r[f"spectral.{k}"] for k in answer} == pytest.approx(answer, rel=1e-8)
    (best,) = swept["best"]
    assert best["strut.orifice_area"] == rows[0]["strut.orifice_area"]
    k = "weighted_rms_vertical_m_per_s2"
    assert best[f"difference.{k}"] == pytest.approx(best[f"spectral.{k}"] / best[f"time.{k}"] - 1, rel=1e-12)


def test_a_design_whose_screening_raises_reads_as_no_answer(linear):
    # a function that raises for its input (a rootfinder without a real root: z^2 + 1 = 0), as an algebraic
    # variable not found at a node would: NaN outputs, which the sweep's row then says has no fixed point
    z, p = ca.SX.sym("z"), ca.SX.sym("p")
    never = ca.rootfinder("never", "newton", ca.Function("g", [z, p], [z**2 + p]), {"error_on_fail": True})
    x = ca.MX.sym("x")
    screening = ca.Function("s", [x], [ca.repmat(never(0.5, x), 8, 1), ca.MX.zeros(4, 1), never(0.5, x)])
    rms, A, residual = spectral._screened_alone(screening, np.array([1.0]))
    assert rms.shape == (8,) and np.isnan(rms).all() and np.isnan(residual).all()
    assert spectral._screened({}, rms, A, residual, linear)["message"].startswith("no fixed point")


def test_a_design_without_an_answer_keeps_its_row_saying_why(linear):
    # the screening's outputs of a design whose Newton iterations failed (a residual left) and of an unstable one
    n = linear.system.expressions["X"].numel()
    failed = spectral._screened({"x": 1.0}, np.ones(8), np.zeros(n * n), np.array([0.3]), linear)
    assert failed["message"].startswith("no fixed point") and "spectral.dynamic_tyre_load_ratio" not in failed
    A = -np.eye(n)
    A[0, 0] = 1.0
    unstable = spectral._screened({"x": 1.0}, np.ones(8), A.ravel(), np.array([0.0]), linear)
    assert "unstable (a pole at 1" in unstable["message"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--sweep", "strut.orifice_area=2e-5:3e-4"], "use NAME=LOWER:UPPER:N"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:2.5"], "N must be a whole number of values, got '2.5'"),
        (["--sweep", "strut.colour=1:2:3"], "cannot vary 'strut.colour'; valid: strut.orifice_area"),
        (["--sweep", "strut.orifice_area=1e-6:3e-4:3"], "is out of range: valid range is [1e-05, 0.0005]"),
        (["--best", "2"], "--best 2 goes with --sweep"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:3", "--spectral"], "does not go with"),
        (["--sweep", "strut.orifice_area=3e-4:2e-5:3"], "LOWER 0.0003 is above UPPER 2e-05"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:1"], "give LOWER < UPPER with N > 1 values"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:3", "--set", "strut.orifice_area=1e-4"], "which --set also sets"),
        (["--sweep", "valve.area_ratio=1:2:3"], "valve.area_ratio needs the damping valve"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:100000"], "would take about 4.2 h to screen"),
    ],
)
def test_bad_sweeps_are_refused(argv, message, capsys):
    from hpmodel.cli import main

    assert main(["ride", "--config", "IC-I", *argv]) == 2
    assert message in capsys.readouterr().err


def test_a_sweep_of_a_variable_the_configuration_lacks_is_refused(capsys):
    from hpmodel.cli import main

    assert main(["ride", "--config", "UC", "--sweep", "pipe.diameter=0.01:0.05:3"]) == 2
    assert "pipe.diameter cannot change UC: it has no interconnecting pipes" in capsys.readouterr().err


def test_a_sweep_s_rows_say_where_the_linear_answer_is_outside_its_assumptions(linear):
    # RMS (the linearisation's outputs' order) with the tyre force at 0.6 of the static load: 3 sigma lifts the
    # tyres off
    load = vehicle.static_tyre_load(P)
    assert linear.outputs == ("xdd_s", "thetadd_s", "x_l", "x_r", "F_tl", "F_tr", "v_l", "v_r")
    rms = np.array([1.0, 0.1, 0.005, 0.005, 0.6 * load, 0.6 * load, 0.2, 0.2])
    n = linear.system.expressions["X"].numel()
    row = spectral._screened({}, rms, -np.eye(n).ravel(), np.array([0.0]), linear)
    assert any("the tyres leave the road" in w for w in row["warnings"])


@pytest.mark.slow  # 25 s: the screening's compilation
def test_a_compiled_sweep_equals_the_uncompiled_one(swept):
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, free=("strut.orifice_area",))
    compiled = spectral.sweep(system, {"strut.orifice_area": [3e-5, 1e-4, 2.5e-4]}, "C", 25.0, best=0, jit=True)
    assert compiled["jit"] == "compiled"
    for a, b in zip(compiled["rows"], swept["rows"]):  # the same C of the same expressions: to rounding
        assert a.pop("warnings") == b["warnings"]
        assert a == pytest.approx({k: v for k, v in b.items() if k != "warnings"}, rel=1e-12)


def test_a_sweep_without_a_compiler_runs_uncompiled_and_says_why(monkeypatch):
    from hpmodel.simulation import integration

    monkeypatch.setattr(integration, "JIT_COMPILER", "no-such-compiler")
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, free=("strut.orifice_area",))
    out = spectral.sweep(system, {"strut.orifice_area": [1e-4]}, "C", 25.0, best=0, jit=True)
    assert out["jit"].startswith("not compiled") and "spectral.weighted_rms_vertical_m_per_s2" in out["rows"][0]
