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
    assert r.hessian == "limited-memory"  # one variable: its reduced Hessian a scalar (design.Problem.hessian)


@pytest.mark.slow  # 35 s
def test_the_benchmark_s_three_variable_design_converges_under_its_roll_limit():
    # issue 24's target case (benchmarks --only spectral-design): IC-I's orifice area, pipe diameter and length on
    # class C at 25 m/s under a peak roll of 0.05 rad ends with Solve_Succeeded, well within Ipopt's 50 iterations
    # (20 in the benchmark's record); the judge's road shortened to 2 s here
    names = ("strut.orifice_area", "pipe.diameter", "pipe.length")
    r = design.optimise("IC-I", {n: design.VARIABLES[n] for n in names}, P, 0.05, ROAD, method="spectral")
    assert r.status == "Solve_Succeeded" and r.iterations <= 30
    assert r.peak_roll_after_rad <= 0.05 * (1 + 1e-6) and r.weighted_rms_after < r.weighted_rms_before


def test_the_hessian_is_exact_for_two_variables_or_more_unless_the_roll_step_is_a_dae():
    # IDAS gives no second-order sensitivities of the step run with valves (Invalid_Number_Detected otherwise); one
    # variable's reduced Hessian is a scalar the limited-memory updates capture
    two = ("strut.orifice_area", "strut.static_deflection")
    road = design._road(ROAD, P)
    plain = design.Problem("UC", P, two, *road, spectrum=("C", 25.0))
    valved = design.Problem("UC", P, two, *road, valve=design._valve("damping"), spectrum=("C", 25.0))
    assert (plain.hessian(0.05), valved.hessian(0.05), valved.hessian(None)) == ("exact", "limited-memory", "exact")
    one = design.Problem("UC", P, two[:1], *road, spectrum=("C", 25.0))
    assert (one.hessian(0.05), one.hessian(None)) == ("limited-memory", "limited-memory")
    time_method = design.Problem("UC", P, two, *road)
    assert time_method.hessian(0.05) == "limited-memory"


@pytest.fixture(scope="module")
def spectral_front():
    # IC-I's orifice area under 0.05, 0.06 and 0.065 rad: the two looser limits above the unconstrained
    # optimum's peak roll (0.0558 rad, docs/ride-roll.md), inactive there
    return design.pareto("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, [0.05, 0.06, 0.065], P, ROAD, method="spectral")[
        1
    ]


def test_a_front_s_limit_that_the_previous_optimum_meets_inactive_takes_no_iteration(spectral_front):
    # KKT: an optimum whose roll limit is inactive is the optimum under any looser limit too, so Ipopt's warm start
    # from it (its multipliers, design.WARM_START) stops at once; the limit that binds converges from a cold start
    binding, loose, looser = spectral_front
    assert all(r.success for r in spectral_front)
    assert binding.peak_roll_after_rad == pytest.approx(0.05, rel=1e-6) and binding.iterations > 0
    assert loose.peak_roll_after_rad < 0.06 and looser.iterations == 0
    assert looser.variables == loose.variables
    # the same optimum judged once (design.Problem.judged): the same re-simulation
    assert looser.resimulated == loose.resimulated


def test_a_front_s_points_equal_single_designs_under_their_limits(spectral_front):
    # the front's NLP, built once and warm-started, against a design solved alone from the nominal start
    for r in spectral_front[:2]:
        alone = design.optimise(
            "IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, P, r.roll_limit_rad, ROAD, method="spectral"
        )
        assert alone.success and alone.variables["strut.orifice_area"] == pytest.approx(
            r.variables["strut.orifice_area"], rel=1e-5
        )  # Ipopt's tolerance 1e-6 on a flat objective


def test_an_nlp_is_built_once_per_problem_and_sets_the_roll_limit_at_each_solve():
    problem = design.Problem("IC-I", P, ("strut.orifice_area",), *design._road(ROAD, P), spectrum=("C", 25.0))
    b = {"strut.orifice_area": (2e-5, 3e-4)}
    nlp = problem.nlp(b, True, {}, "weighted_rms", 50, False)
    assert problem.nlp(b, True, {}, "weighted_rms", 50, False) is nlp
    assert problem.nlp(b, True, {}, "weighted_rms", 50, True) is not nlp  # the warm start's own options
    bounds = nlp.bounds(0.04)
    rolls = problem.peak_roll.numel_out(0)
    assert nlp.rolls == rolls and np.all(bounds["ubg"][:rolls] == 0.04) and np.all(bounds["lbg"][:rolls] == -0.04)
    assert np.all(bounds["ubg"][rolls:] == 0.0)  # the fixed point's residual: an equality
    assert nlp.scale.tolist() == [58e-6]  # section 3.3: IC-I's 58 mm^2, the nominal design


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
    # fixed point by Newton's method, not the sweep's Broyden iterations), to the sweep's tolerance (RESIDUAL: 1e-7
    # of the root)
    for r in rows:
        system = vehicle.VehicleSystem(configs.get("IC-I"), P.replace({"strut.orifice_area": r["strut.orifice_area"]}))
        answer = spectral.ride(system, "C", 25.0).metrics
        assert {k: r[f"spectral.{k}"] for k in answer} == pytest.approx(answer, rel=1e-6)
    (best,) = swept["best"]
    assert best["strut.orifice_area"] == rows[0]["strut.orifice_area"]
    k = "weighted_rms_vertical_m_per_s2"
    assert best[f"difference.{k}"] == pytest.approx(best[f"spectral.{k}"] / best[f"time.{k}"] - 1, rel=1e-12)


def test_a_design_whose_screening_raises_reads_as_no_answer(linear):
    # a function that raises for its input (a rootfinder without a real root: z^2 + 1 = 0), as an algebraic
    # variable not found at a node would: NaN outputs, which the sweep's row then says has no fixed point
    z, p = ca.SX.sym("z"), ca.SX.sym("p")
    never = ca.rootfinder("never", "newton", ca.Function("g", [z, p], [z**2 + p]), {"error_on_fail": True})
    R, x = ca.MX.sym("R", 3), ca.MX.sym("x")
    screening = ca.Function("s", [R, x], [ca.repmat(never(0.5, x), 3, 1), ca.repmat(never(0.5, x), 8, 1), ca.MX(4, 1)])
    residual, rms, A = spectral._screened_at(screening, np.ones((2, 3)), np.array([[1.0], [1.0]]))
    assert rms.shape == (2, 8) and np.isnan(rms).all() and np.isnan(residual).all()
    residual = spectral._largest(residual)
    smallest, poles = spectral._verdicts(linear, np.ones((2, 3)), A)
    assert spectral._screened({}, rms[0], residual[0], smallest[0], poles[0], linear)["message"].startswith(
        "no fixed point"
    )


def test_a_design_without_an_answer_keeps_its_row_saying_why(linear):
    # a design whose fixed point was not found (a residual left), one whose root is not positive definite and an
    # unstable one: their verdicts from the roots and the state matrices (by columns)
    n = linear.system.expressions["X"].numel()
    failed = spectral._screened({"x": 1.0}, np.ones(8), 0.3, 0.1, np.nan, linear)
    assert failed["message"].startswith("no fixed point") and "spectral.dynamic_tyre_load_ratio" not in failed
    A = -np.eye(n)
    A[0, 0] = 1.0  # a pole at +1 1/s
    roots = np.array([[0.1, 0.0, 0.1], [0.1, 0.2, 0.1]])  # the second's eigenvalues -0.1 and 0.3 (closed form)
    smallest, poles = spectral._verdicts(linear, roots, np.stack([A.ravel(order="F"), -np.eye(n).ravel()]))
    assert smallest == pytest.approx([0.1, -0.1]) and poles[0] == 1.0 and np.isnan(poles[1])
    unstable = spectral._screened({"x": 1.0}, np.ones(8), 0.0, smallest[0], poles[0], linear)
    assert "unstable (a pole at 1" in unstable["message"]
    indefinite = spectral._screened({"x": 1.0}, np.ones(8), 0.0, smallest[1], poles[1], linear)
    assert "not positive definite" in indefinite["message"]


def test_the_continuation_over_a_grid_solves_each_design_once_after_its_neighbours():
    # the 3 x 5 grid from its design (1, 3): every design exactly once, each after its parent and grandparent, its
    # neighbours one and two values back along one axis (none two back next to the centre)
    steps = spectral._paths((3, 5), (1, 3))
    assert steps[0][0].tolist() == [np.ravel_multi_index((1, 3), (3, 5))]
    seen = set(steps[0][0].tolist())
    for members, parents, grandparents in steps[1:]:
        for m, p, g in zip(members, parents, grandparents):
            m, p = np.unravel_index(m, (3, 5)), np.unravel_index(p, (3, 5))
            assert np.abs(np.subtract(m, p)).sum() == 1 and np.ravel_multi_index(p, (3, 5)) in seen
            if g >= 0:
                g = np.unravel_index(g, (3, 5))
                assert np.array_equal(np.subtract(m, p), np.subtract(p, g)) and np.ravel_multi_index(g, (3, 5)) in seen
        assert not seen & set(members.tolist())
        seen |= set(members.tolist())
    assert seen == set(range(15)) and sum(len(step[0]) for step in steps) == 15


def test_broyden_s_fixed_points_equal_newton_s(linear, monkeypatch):
    # one Broyden iteration at most: every design falls back to Newton's method (the rootfinder of
    # hpmodel.spectral.Linearisation.solver); the same fixed points as Broyden's own to their tolerances
    values = [np.array([3e-5, 1e-4]), np.array([0.015, 0.03])]
    designs = np.array([[3e-5, 0.015], [3e-5, 0.03], [1e-4, 0.015], [1e-4, 0.03]])
    screening = linear.screening()
    broyden = spectral._broyden(linear, screening, values, designs, 1)
    monkeypatch.setattr(spectral, "BROYDEN_ITERATIONS", 1)
    newton = spectral._broyden(linear, screening, values, designs, 1)
    # the relative residuals: Broyden's to RESIDUAL (1e-7), Newton's to its absolute 1e-10 m/s on roots of 0.1 m/s
    assert np.all(broyden[1] <= spectral.RESIDUAL) and np.all(newton[1] <= 1e-8)
    assert broyden[0] == pytest.approx(newton[0], rel=1e-6)
    assert broyden[2] == pytest.approx(newton[2], rel=1e-6)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--sweep", "strut.orifice_area=2e-5:3e-4"], "use NAME=LOWER:UPPER:N"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:2.5"], "N: '2.5' is not a whole number (digits only)"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:\u0663"], "is not a whole number (digits only)"),  # Arabic-Indic 3
        (["--sweep", "strut.colour=1:2:3"], "cannot vary 'strut.colour'; valid: strut.orifice_area"),
        (["--sweep", "strut.orifice_area=1e-6:3e-4:3"], "is out of range: valid range is [1e-05, 0.0005]"),
        (["--best", "2"], "--best 2 goes with --sweep"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:3", "--spectral"], "does not go with"),
        (["--sweep", "strut.orifice_area=3e-4:2e-5:3"], "LOWER 0.0003 is above UPPER 2e-05"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:1"], "give LOWER < UPPER with N > 1 values"),
        (["--sweep", "strut.orifice_area=2e-5:3e-4:3", "--set", "strut.orifice_area=1e-4"], "which --set also sets"),
        (["--sweep", "valve.area_ratio=1:2:3"], "valve.area_ratio needs the damping valve"),
    ],
)
def test_bad_sweeps_are_refused(argv, message, capsys):
    from hpmodel.cli import main

    assert main(["ride", "--config", "IC-I", *argv]) == 2
    assert message in capsys.readouterr().err


def test_a_sweep_estimated_above_its_limit_is_refused_before_any_work(capsys):
    from hpmodel.cli import main

    # 10^5 designs of a four-wheel circuit at 0.2 s each (spectral.SECONDS_PER_DESIGN, uncompiled): 5.6 h, above 4 h
    assert main(["ride", "--config", "full-UC", "--sweep", "strut.orifice_area=2e-5:3e-4:100000"]) == 2
    assert "100,000 designs would take about 5.6 h to screen" in capsys.readouterr().err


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
    row = spectral._screened({}, rms, 0.0, 0.1, np.nan, linear)
    assert any("the tyres leave the road" in w for w in row["warnings"])


def test_a_compiled_sweep_equals_the_uncompiled_one(swept):
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, free=("strut.orifice_area",))
    compiled = spectral.sweep(system, {"strut.orifice_area": [3e-5, 1e-4, 2.5e-4]}, "C", 25.0, best=0, jit=True)
    assert compiled["jit"] == "compiled"
    for a, b in zip(compiled["rows"], swept["rows"]):  # the same C of the same expressions: to the sweep's tolerance
        assert a.pop("warnings") == b["warnings"]  # (RESIDUAL 1e-7 of the root, one iteration apart)
        assert a == pytest.approx({k: v for k, v in b.items() if k != "warnings"}, rel=1e-6)


def test_a_sweep_without_a_compiler_runs_uncompiled_and_says_why(monkeypatch):
    from hpmodel.simulation import integration

    monkeypatch.setattr(integration, "JIT_COMPILER", "no-such-compiler")
    system = vehicle.VehicleSystem(configs.get("IC-I"), P, free=("strut.orifice_area",))
    out = spectral.sweep(system, {"strut.orifice_area": [1e-4]}, "C", 25.0, best=0, jit=True)
    assert out["jit"].startswith("not compiled") and "spectral.weighted_rms_vertical_m_per_s2" in out["rows"][0]


@pytest.mark.slow  # about 15 s: two designs and a valved problem
def test_the_exact_hessian_is_there_by_name_and_refused_where_it_cannot_be(capsys):
    from hpmodel.cli import main

    # one variable: "auto" takes the limited-memory updates; "exact" the second-order derivatives, the same optimum
    # to Ipopt's tolerance (1e-6 on a flat objective)
    b = {"strut.orifice_area": (2e-5, 3e-4)}
    auto = design.optimise("IC-I", b, P, 0.05, ROAD, method="spectral")
    exact = design.optimise("IC-I", b, P, 0.05, ROAD, method="spectral", hessian="exact")
    assert (auto.hessian, exact.hessian) == ("limited-memory", "exact") and auto.success and exact.success
    assert exact.variables["strut.orifice_area"] == pytest.approx(auto.variables["strut.orifice_area"], rel=1e-5)
    with pytest.raises(design.DesignError, match="goes with the spectral method"):
        design.optimise("IC-I", b, P, 0.05, ROAD, hessian="exact")
    with pytest.raises(design.DesignError, match="no exact Hessian under a roll limit with valves or links"):
        design.optimise("UC", b, P, 0.05, ROAD, valve="damping", method="spectral", hessian="exact")
    with pytest.raises(design.DesignError, match="hessian"):
        design.optimise("IC-I", b, P, 0.05, ROAD, method="spectral", hessian="newton")
    argv = ["optimise", "--config", "IC-I", "--vary", "strut.orifice_area=2e-5:3e-4", "--roll-limit", "0.05"]
    assert main([*argv, "--hessian", "exact"]) == 2
    assert "goes with the spectral method" in capsys.readouterr().err


def test_a_singular_jacobian_estimate_leaves_its_design_and_not_the_others():
    # two designs' Broyden steps -B^-1 r: the second's B singular (closed form: no step), the first's the identity's
    steps = spectral._broyden_steps(np.stack([np.eye(3), np.zeros((3, 3))]), np.ones((2, 3)))
    assert steps[0].tolist() == [-1.0, -1.0, -1.0] and np.isnan(steps[1]).all()


def test_the_sweep_s_tolerance_is_relative_to_the_root_at_any_road():
    # a four-wheel circuit on a smooth slow road (class A at 2 m/s: RMS strut velocities of a few mm/s, where an
    # absolute 1e-8 m^2/s^2 on R R - Sigma was 3e-4 of Sigma): the row equals the single design's answer
    # (hpmodel.spectral.ride, Newton's method) to 1e-6
    system = vehicle.VehicleSystem(configs.get("full-UC"), P, free=("strut.orifice_area",))
    (row,) = spectral.sweep(system, {"strut.orifice_area": [1e-5]}, "A", 2.0, best=0)["rows"]
    alone = vehicle.VehicleSystem(configs.get("full-UC"), P.replace({"strut.orifice_area": 1e-5}))
    answer = spectral.ride(alone, "A", 2.0).metrics
    assert {k: row[f"spectral.{k}"] for k in answer} == pytest.approx(answer, rel=1e-6)


def test_an_empty_list_of_roll_limits_is_refused(capsys):
    from hpmodel.cli import main

    argv = ["optimise", "--config", "IC-I", "--vary", "strut.orifice_area=2e-5:3e-4", "--pareto", ""]
    assert main(argv) == 2
    assert "roll limits" in capsys.readouterr().err
