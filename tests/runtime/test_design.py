"""Design optimisation through the integrator (issue 10): sensitivities, the optimum, its re-simulation,
bad and infeasible requests.

References: central finite differences of the same objective (the sensitivities), the re-simulation by
``simulation.simulate`` (the optimum's numbers), the start design (no worse after), the constraint itself.
"""

import json

import casadi as ca
import numpy as np
import pytest

from hpmodel import cli, design, excitation
from hpmodel.params import Parameters

P = Parameters()
ROAD = ("C", 25.0, 2.0, 1)  # a short class-C road keeps the tests quick
NAMES = ("strut.orifice_area", "pipe.diameter", "pipe.length")


@pytest.fixture(scope="module")
def problem():
    # tight integrator tolerances, so that central differences of 0.1 % resolve the weak pipe parameters
    # (at the default 1e-7 their effect on the objective is below the integration error)
    # (the integrators take them when the problem is built: restored at once, not at the module's end,
    # so that the optimisations below run at the design's own tolerances)
    saved = design.RTOL, design.ATOL
    design.RTOL, design.ATOL = 1e-10, 1e-12
    try:
        road = excitation.random_road(*ROAD[:3], ROAD[3], 2 * P.vehicle.tyre_half_track)
        problem = design.Problem("IC-I", P, NAMES, road, ROAD[2])
    finally:
        design.RTOL, design.ATOL = saved
    return problem


@pytest.mark.slow  # 8-16 s each (--durations)
@pytest.mark.parametrize("count", [1, 3])
@pytest.mark.parametrize("point", [(58e-6, 0.03, 1.539), (1.2e-4, 0.015, 3.0)])
def test_sensitivities_equal_central_differences(problem, count, point):
    # CasADi's CVODES forward sensitivities, one and three parameters at once (issue reports of wrong
    # Jacobians with three or more parameters are guarded here), against central differences
    x = np.array(point)
    mask = np.zeros(3)
    mask[:count] = 1.0
    z = ca.MX.sym("z", 3)
    design_of = lambda v: ca.vertcat(*[v[i] if mask[i] else x[i] for i in range(3)])  # noqa: E731
    grad = ca.Function("g", [z], [ca.gradient(problem.objective(design_of(z)), z)])(x).full().ravel()
    jac = ca.Function("j", [z], [ca.jacobian(problem.peak_roll(design_of(z)), z)])(x).full()
    for i in range(count):
        h = 1e-3 * x[i]
        up, down = x.copy(), x.copy()
        up[i] += h
        down[i] -= h
        fd = (float(problem.objective(up)) - float(problem.objective(down))) / (2 * h)
        assert grad[i] == pytest.approx(fd, rel=2e-3)
        fd_roll = (problem.peak_roll(up).full().ravel() - problem.peak_roll(down).full().ravel()) / (2 * h)
        scale = np.max(np.abs(fd_roll)) + 1e-12
        assert np.max(np.abs(jac[:, i] - fd_roll)) < 2e-3 * scale


@pytest.mark.slow
def test_the_optimum_meets_the_limit_and_its_resimulation_confirms_it():
    result = design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, P, roll_limit=0.05, road=ROAD)
    assert result.success and result.status == "Solve_Succeeded"
    assert result.primal_infeasibility < 1e-6 and result.dual_infeasibility < 1e-5
    assert result.weighted_rms_after <= result.weighted_rms_before
    assert result.peak_roll_after_rad <= 0.05 + 1e-6
    # simulate, with its own tolerances and summary, confirms the optimiser's numbers
    check = result.resimulated
    assert check["success"]
    assert check["weighted_rms_vertical_m_per_s2"] == pytest.approx(result.weighted_rms_after, rel=1e-3)
    assert check["peak_roll_rad"] == pytest.approx(result.peak_roll_after_rad, rel=1e-3)


@pytest.mark.slow
def test_an_infeasible_roll_limit_is_reported_not_optimised():
    # 5 mrad under 3 m/s^2 is below even the static roll (0.013 rad per m/s^2, tests/runtime/test_ride.py)
    result = design.optimise(
        "IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, P, roll_limit=0.005, road=("C", 25.0, 1.0, 1)
    )
    assert not result.success and "Infeasible" in result.status


@pytest.mark.parametrize(
    "bounds,limit,match",
    [
        ({}, None, "no design variables"),
        ({"strut.gas_volume": (1e-3, 2e-3)}, None, "cannot design 'strut.gas_volume'"),
        ({"strut.orifice_area": (1e-6, 2e-4)}, None, r"out of range: valid range is \[1e-05, 0.0005\]"),
        ({"strut.orifice_area": (2e-4, 1e-4)}, None, "lower < upper"),
        ({"strut.orifice_area": (2e-5, 2e-4)}, 0.5, "roll limit = 0.5 rad is out of range"),
    ],
)
def test_bad_design_requests_are_refused(bounds, limit, match):
    with pytest.raises(design.DesignError, match=match):
        design.optimise("IC-I", bounds, P, roll_limit=limit, road=ROAD)


def test_pipes_cannot_be_designed_without_pipes():
    with pytest.raises(design.DesignError, match="UC: it has no interconnecting pipes"):
        design.optimise("UC", {"pipe.diameter": (0.01, 0.05)}, P, road=ROAD)


@pytest.mark.slow
def test_optimise_cli(capsys):
    assert (
        cli.main(
            [
                "optimise",
                "--config",
                "IC-I",
                "--vary",
                "strut.orifice_area=2e-5:3e-4",
                "--duration",
                "1",
                "--roll-limit",
                "0.05",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    # a wider orifice rides better until the roll limit stops it
    assert out["success"] and out["variables"]["strut.orifice_area"] > out["start"]["strut.orifice_area"]
    assert out["peak_roll_after_rad"] == pytest.approx(0.05, rel=1e-4)
    assert cli.main(["optimise", "--config", "IC-I", "--vary", "strut.orifice_area"]) == 2
    assert "NAME=LOWER:UPPER" in capsys.readouterr().err


@pytest.mark.slow
def test_pareto_front_by_epsilon_constraint():
    # IC-I's peak roll under the step falls from 0.046 rad (nominal area) to 0.044 (the lower bound): a
    # limit of 0.045 is met only by smaller areas, reached from the lower corner when the nominal start
    # stalls; a looser limit never rides worse
    nominal, front = design.pareto(
        "IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, [0.06, 0.045, 0.05], P, road=("C", 25.0, 1.0, 1)
    )
    assert nominal["variables"] == {"strut.orifice_area": 58e-6}  # section 3.3: IC-I's 58 mm^2
    assert nominal["peak_roll_rad"] > 0.045
    assert [r.roll_limit_rad for r in front] == [0.045, 0.05, 0.06] and all(r.success for r in front)
    assert all(r.peak_roll_after_rad <= r.roll_limit_rad + 1e-6 for r in front)
    rms = [r.weighted_rms_after for r in front]
    assert rms[0] >= rms[1] >= rms[2]


@pytest.mark.parametrize(
    "config,valve,name,value,source",
    [
        ("UC-RB", None, "vehicle.roll_bar_stiffness", 2.0e5, excitation.LateralStep()),
        ("IC-I", None, "strut.static_deflection", 0.15, excitation.RoadPulse("out")),
        ("IC-I", "damping", "valve.area_ratio", 2.0, excitation.RoadPulse("out")),
        ("UC", "damping", "strut.orifice_area", 1.0e-4, excitation.RoadPulse("in")),
        ("IC-II", "damping", "valve.transition_velocity", 0.1, excitation.RoadPulse("out")),
        ("UC", "damping", "valve.full_open_velocity", 0.9, excitation.RoadPulse("in")),
        ("IC-I", "interconnection", "valve.minimum_diameter", 0.005, excitation.RoadPulse("out")),
        ("IC-II", "interconnection", "valve.closed_velocity", 0.5, excitation.RoadPulse("out")),
    ],
)
def test_free_design_variables_equal_a_system_built_with_them(config, valve, name, value, source):
    # each design variable left symbolic (VehicleSystem(free=...)) at a value against the system built
    # with that value in its parameters (or valve): the same run (reference: simulate of the rebuilt system)
    from hpmodel import configs, simulation, vehicle
    from hpmodel.thesis import chapter4

    v = chapter4.VALVES[valve] if valve else None
    free = vehicle.VehicleSystem(configs.get(config), P, "derived", v, free=(name,))
    swept = simulation.sweep(free, source, 2.0, {name: [value]})
    if name.startswith("valve."):
        rebuilt = vehicle.VehicleSystem(
            configs.get(config), P, "derived", type(v)(**{name.removeprefix("valve."): value})
        )
    else:
        rebuilt = vehicle.VehicleSystem(configs.get(config), P.replace({name: value}), "derived", v)
    run = simulation.simulate(rebuilt, source, 2.0)
    assert swept.success[0] and run.success
    key = "theta_s" if isinstance(source, excitation.LateralStep) or source.phase == "out" else "x_s"
    assert swept.peak(key)[0] == pytest.approx(np.max(np.abs(run.dense_series[key])), rel=1e-4)


@pytest.mark.parametrize(
    "config,bounds,kwargs,match",
    [
        ("IC-I", {"valve.area_ratio": (1.0, 3.0)}, {}, "needs the damping valve"),
        ("IC-I", {"vehicle.roll_bar_stiffness": (1e4, 1e6)}, {}, "IC-I: it has no anti-roll bar"),
        ("IC-I", {"strut.orifice_area": (2e-5, 2e-4)}, {"limits": {"stroke": 1.0}}, "unknown road limit 'stroke'"),
        ("IC-I", {"strut.orifice_area": (2e-5, 2e-4)}, {"limits": {"tyre_load": -0.1}}, "tyre_load limit = -0.1"),
        ("IC-I", {"valve.minimum_diameter": (0.002, 0.01)}, {"valve": "damping"}, "needs the interconnection valve"),
        (
            "IC-I",
            {"pipe.diameter": (0.01, 0.05)},
            {"valve": "interconnection"},
            "cannot change with the interconnection",
        ),
        ("UC", {"strut.orifice_area": (2e-5, 2e-4)}, {"valve": "interconnection"}, "UC has none"),
        ("IC-I", {"strut.orifice_area": (2e-5, 2e-4)}, {"valve": "shim"}, "unknown valve 'shim'"),
        ("UC", {"valve.area_ratio": (1.0, 5.0)}, {"valve": "damping"}, r"valid range is \[1.0, 3.5\]"),
    ],
)
def test_bad_design_variables_and_limits_are_refused(config, bounds, kwargs, match):
    with pytest.raises(design.DesignError, match=match):
        design.optimise(config, bounds, P, road=ROAD, **kwargs)


@pytest.mark.slow
def test_a_road_limit_binds_and_its_resimulation_confirms_it():
    # without a roll limit the widest orifice rides best (test_optimise_cli); on this road 3 RMS strokes
    # reach 0.26 of the 0.06 m clearance at 200 mm^2 and 0.29 at the 300 mm^2 bound, so a limit of 0.25
    # stops it first: met at the optimum, and simulate's own metric (hpmodel.metrics.of_run) confirms
    # the optimiser's number
    result = design.optimise(
        "IC-I",
        {"strut.orifice_area": (2e-5, 3e-4)},
        P,
        road=("C", 25.0, 1.0, 1),
        limits={"working_space": 0.25, "min_pressure": 1e5},
    )
    assert result.success and result.weighted_rms_after <= result.weighted_rms_before
    space = result.constraints["working_space"]
    assert space["met"] and space["after"] == pytest.approx(0.25, rel=1e-4)  # it binds
    assert 5.8e-5 < result.variables["strut.orifice_area"] < 2e-4
    assert result.constraints["min_pressure"]["met"]
    check = result.resimulated
    assert check["working_space_3sigma_over_clearance"] == pytest.approx(space["after"], rel=1e-3)
    assert check["min_pressure_pa"] >= 1e5


@pytest.mark.slow
def test_ride_roll_fronts_of_configurations_with_valves(tmp_path):
    # design.fronts: the thesis design and the optimum under 1.1 times its peak roll; the optimum meets the
    # limit and rides no worse than the design it started from (which meets it)
    rows = design.fronts(("IC-I",), ("damping",), (1.1,), ("C", 25.0, 0.5, 1), P)
    thesis, optimum = rows
    assert thesis["kind"] == "thesis design" and thesis["strut.orifice_area"] == 58e-6  # section 3.3
    assert thesis["valve.area_ratio"] == 2.5  # Fig 3.8's middle valve
    assert optimum["kind"] == "optimum" and optimum["success"]
    assert optimum["roll_limit_rad"] == pytest.approx(1.1 * thesis["peak_roll_rad"])
    assert optimum["peak_roll_rad"] <= optimum["roll_limit_rad"] * (1 + 1e-6)
    assert optimum["weighted_rms_vertical_m_per_s2"] <= thesis["weighted_rms_vertical_m_per_s2"]
    design.front_figure(rows, "test").savefig(tmp_path / "front.png")
    assert (tmp_path / "front.png").stat().st_size > 0


def test_thesis_designs_on_the_ride_roll_plane():
    # without factors: the thesis designs alone; the damping valve (G = 2.5) rides better at the same orifice
    rows = design.fronts(("IC-I",), factors=(), road=("C", 25.0, 0.5, 1), params=P)
    assert [(r["valve"], r["kind"]) for r in rows] == [("none", "thesis design"), ("damping", "thesis design")]
    assert rows[1]["weighted_rms_vertical_m_per_s2"] < rows[0]["weighted_rms_vertical_m_per_s2"]
    # the normally-open valve goes with the interconnected layouts only: UC has no row for it
    rows = design.fronts(("UC", "IC-I"), ("interconnection",), (), ("C", 25.0, 0.5, 1), P)
    assert [(r["config"], r["valve"]) for r in rows] == [("IC-I", "interconnection")]
    assert rows[0]["valve.minimum_diameter"] == pytest.approx(0.00309)  # d identified from Table 3.6 (docs/defaults.md)
    with pytest.raises(design.DesignError, match="unknown valve 'shim'"):
        design.fronts(("IC-I",), ("shim",), (), ("C", 25.0, 0.5, 1), P)


@pytest.mark.slow  # 8-9 s
def test_five_sensitivities_at_once_with_the_damping_valve():
    # five parameters differentiated together through IDAS (the damping valve's drops are algebraic), the
    # case CasADi issue reports name as fragile for CVODES, against central differences of the same problem
    names = ("strut.orifice_area", "pipe.diameter", "pipe.length", "strut.static_deflection", "valve.area_ratio")
    saved = design.RTOL, design.ATOL
    design.RTOL, design.ATOL = 1e-9, 1e-11
    try:
        road = excitation.random_road("C", 25.0, 0.5, 1, 2 * P.vehicle.tyre_half_track)
        problem = design.Problem("IC-I", P, names, road, 0.5, valve=design._valve("damping"))
    finally:
        design.RTOL, design.ATOL = saved
    x = np.array([7e-5, 0.025, 2.0, 0.12, 2.2])
    z = ca.MX.sym("z", 5)
    grad = ca.Function("g", [z], [ca.gradient(problem.objective(z), z)])(x).full().ravel()
    for i in range(5):
        h = 1e-3 * x[i]
        up, down = x.copy(), x.copy()
        up[i] += h
        down[i] -= h
        fd = (float(problem.objective(up)) - float(problem.objective(down))) / (2 * h)
        assert grad[i] == pytest.approx(fd, rel=5e-3, abs=1e-6 * abs(float(problem.objective(x))) / x[i])


@pytest.mark.slow
def test_another_objective_is_minimised_and_reported():
    # the dynamic tyre load instead of the weighted RMS: no worse than the start on it, both reported, and
    # the re-simulation's own metric (the larger side, hpmodel.metrics.of_run) within the two-side RMS' reach
    result = design.optimise(
        "IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, P, road=("C", 25.0, 1.0, 1), objective="tyre_load"
    )
    out = result.as_dict()
    assert result.success and out["objective_name"] == "tyre_load"
    assert out["objective_after"] <= out["objective_before"]
    assert out["weighted_rms_vertical_after_m_per_s2"] == pytest.approx(
        result.resimulated["weighted_rms_vertical_m_per_s2"], rel=1e-3
    )
    assert result.resimulated["dynamic_tyre_load_ratio"] >= out["objective_after"] * (1 - 1e-3)
    with pytest.raises(design.DesignError, match="unknown objective 'comfort'"):
        design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, P, road=ROAD, objective="comfort")
