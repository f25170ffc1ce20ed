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
ROAD = ("C", 25.0, 2.0, 1)                     # a short class-C road keeps the tests quick
NAMES = ("strut.orifice_area", "pipe.diameter", "pipe.length")


@pytest.fixture(scope="module")
def problem():
    # tight integrator tolerances, so that central differences of 0.1 % resolve the weak pipe parameters
    # (at the default 1e-7 their effect on the objective is below the integration error)
    saved = design.RTOL, design.ATOL
    design.RTOL, design.ATOL = 1e-10, 1e-12
    try:
        road = excitation.random_road(*ROAD[:3], ROAD[3], 2 * P.vehicle.tyre_half_track)
        yield design.Problem("IC-I", P, NAMES, road, ROAD[2])
    finally:
        design.RTOL, design.ATOL = saved


@pytest.mark.parametrize("count", [1, 3])
@pytest.mark.parametrize("point", [(58e-6, 0.03, 1.539), (1.2e-4, 0.015, 3.0)])
def test_sensitivities_equal_central_differences(problem, count, point):
    # CasADi's CVODES forward sensitivities, one and three parameters at once (issue reports of wrong
    # Jacobians with three or more parameters are guarded here), against central differences
    x = np.array(point)
    mask = np.zeros(3)
    mask[:count] = 1.0
    z = ca.MX.sym("z", 3)
    design_of = lambda v: ca.vertcat(*[v[i] if mask[i] else x[i] for i in range(3)])   # noqa: E731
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
    assert result.objective_after <= result.objective_before
    assert result.peak_roll_after_rad <= 0.05 + 1e-6
    # simulate, with its own tolerances and summary, confirms the optimiser's numbers
    check = result.resimulated
    assert check["success"]
    assert check["weighted_rms_vertical_m_per_s2"] == pytest.approx(result.objective_after, rel=1e-3)
    assert check["peak_roll_rad"] == pytest.approx(result.peak_roll_after_rad, rel=1e-3)


@pytest.mark.slow
def test_an_infeasible_roll_limit_is_reported_not_optimised():
    # 5 mrad under 3 m/s^2 is below even the static roll (0.013 rad per m/s^2, tests/test_ride.py)
    result = design.optimise("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, P, roll_limit=0.005,
                             road=("C", 25.0, 1.0, 1))
    assert not result.success and "Infeasible" in result.status


@pytest.mark.parametrize("bounds,limit,match", [
    ({}, None, "no design variables"),
    ({"strut.gas_volume": (1e-3, 2e-3)}, None, "cannot design 'strut.gas_volume'"),
    ({"strut.orifice_area": (1e-6, 2e-4)}, None, r"out of range: valid range is \[1e-05, 0.0005\]"),
    ({"strut.orifice_area": (2e-4, 1e-4)}, None, "lower < upper"),
    ({"strut.orifice_area": (2e-5, 2e-4)}, 0.5, "roll limit 0.5 rad is out of range"),
])
def test_bad_design_requests_are_refused(bounds, limit, match):
    with pytest.raises(design.DesignError, match=match):
        design.optimise("IC-I", bounds, P, roll_limit=limit, road=ROAD)


def test_pipes_cannot_be_designed_without_pipes():
    with pytest.raises(design.DesignError, match="UC: it has no interconnecting pipes"):
        design.optimise("UC", {"pipe.diameter": (0.01, 0.05)}, P, road=ROAD)


@pytest.mark.slow
def test_optimise_cli(capsys):
    assert cli.main(["optimise", "--config", "IC-I", "--vary", "strut.orifice_area=2e-5:3e-4", "--duration", "1",
                     "--roll-limit", "0.05", "--json"]) == 0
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
    nominal, front = design.pareto("IC-I", {"strut.orifice_area": (2e-5, 3e-4)}, [0.06, 0.045, 0.05], P,
                                   road=("C", 25.0, 1.0, 1))
    assert nominal["variables"] == {"strut.orifice_area": 58e-6}           # section 3.3: IC-I's 58 mm^2
    assert nominal["peak_roll_rad"] > 0.045
    assert [r.roll_limit_rad for r in front] == [0.045, 0.05, 0.06] and all(r.success for r in front)
    assert all(r.peak_roll_after_rad <= r.roll_limit_rad + 1e-6 for r in front)
    rms = [r.objective_after for r in front]
    assert rms[0] >= rms[1] >= rms[2]
