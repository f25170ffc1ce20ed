"""Force-velocity characteristics, roll damping, pipes, identification and fitting."""

import json
import math
import re

import numpy as np
import pytest

from hpmodel import configs, damping, fitting
from hpmodel.cli import main
from hpmodel.thesis import identification
from tests.conftest import MODELS

RHO, CD, MU = 912.0, 0.7, 0.082  # Table 3.1
A1, A3 = 0.01434, 0.0024  # Table 3.2
AE = A1 - A3
L_S = 0.8  # Table 3.1


def pipe_r(d, length, j=1):
    return 128 * MU * length / (math.pi * d**4 * j)  # eq 2.18, J pipes in parallel


def test_vertical_components_published_ic1(params):
    # eqs 2.28, 2.30 in vertical mode: Q_12 = A_e v through A = 58e-6 m^2 (section 3.3)
    v, area = 0.1, 58e-6
    dp = RHO / 2 * (AE * v / (CD * area)) ** 2
    row = damping.characteristics(configs.get("IC-I"), params, "published", [v])[0]
    assert row["fds_n"] == pytest.approx(dp * A1, rel=1e-12)
    assert row["fdc_n"] == pytest.approx(-dp * A3, rel=1e-12)
    assert row["fdl_n"] == pytest.approx(-(A3**2) * v * pipe_r(0.03, params.pipe.length), rel=1e-12)  # eq 2.32
    assert row["fdt_n"] == pytest.approx(row["fds_n"] + row["fdc_n"] + row["fdl_n"])  # eq 2.81


@pytest.mark.parametrize("config", ["IC-I", "IC-II", "IC-IIa"])
def test_derived_fdl_is_dissipative_and_parallel_pipes_share_the_flow(config, params):
    v = 0.2
    one = damping.characteristics(configs.get(config), params.replace({"pipe.diameter": 0.012}), "derived", [v])[0]
    four = damping.characteristics(
        configs.get(config), params.replace({"pipe.diameter": 0.012, "pipe.count": 4}), "derived", [v]
    )[0]
    assert one["fdl_n"] == pytest.approx(A3**2 * v * pipe_r(0.012, params.pipe.length), rel=1e-12)
    assert four["fdl_n"] == pytest.approx(one["fdl_n"] / 4, rel=1e-12)  # Hagen-Poiseuille in parallel
    pub1 = damping.characteristics(configs.get(config), params.replace({"pipe.diameter": 0.012}), "published", [v])[0]
    pub4 = damping.characteristics(
        configs.get(config), params.replace({"pipe.diameter": 0.012, "pipe.count": 4}), "published", [v]
    )[0]
    assert pub4["fdl_n"] == pytest.approx(4 * pub1["fdl_n"], rel=1e-12)  # eq 2.112 as printed


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("config", ["UC", "IC-I", "IC-IIa"])
def test_damping_is_odd_in_velocity(config, model, params):
    rows = damping.characteristics(configs.get(config), params, model, [-0.3, 0.3])
    assert rows[0]["fdt_n"] == pytest.approx(-rows[1]["fdt_n"], rel=1e-12)


@pytest.mark.parametrize("config", ["UC", "IC-I", "IC-II", "IC-IIa"])
def test_derived_roll_moment_is_the_power_of_the_strut_forces(config, params):
    # kinematics of eq 2.105: M omega = F_l v_l + F_r v_r with v_r = -v_l = L_s omega, so M = 2 L_s F_r
    # where the pair is mirror-antisymmetric: the thesis' oil, no cavitation
    omega = 0.4
    moment = damping.roll_moment(configs.get(config), params, "derived", [omega], cavitation=False)[0]["moment_nm"]
    right = damping.characteristics(configs.get(config), params, "derived", [L_S * omega], "roll", cavitation=False)[0]
    assert moment == pytest.approx(2 * L_S * right["fdt_n"], rel=1e-12)
    assert moment > 0
    # with cavitation (IC-I, IC-II cavitate at this roll velocity) still M omega = F_l v_l + F_r v_r
    pair = damping.pair_state(configs.get(config), params, "derived", [-L_S * omega, L_S * omega])
    moment = damping.roll_moment(configs.get(config), params, "derived", [omega])[0]["moment_nm"]
    damping_force = pair.force - pair.spring
    assert moment * omega == pytest.approx(damping_force @ [-L_S * omega, L_S * omega], rel=1e-12)


@pytest.mark.parametrize("model", MODELS)
def test_roll_moment_ratio_iia_to_ic1(model, params):
    # section 3.5: IC-IIa's roll damping moment is nearly 43 % of IC-I's at 0.6 rad/s (the thesis' oil)
    iia = damping.roll_moment(configs.get("IC-IIa"), params, model, [0.6], cavitation=False)[0]["moment_nm"]
    ic1 = damping.roll_moment(configs.get("IC-I"), params, model, [0.6], cavitation=False)[0]["moment_nm"]
    assert iia / ic1 == pytest.approx(0.43, abs=0.005)


def test_uc_rb_bar_adds_no_roll_damping(params):
    # section 3.5: an anti-roll bar does not contribute to roll damping
    a = damping.roll_moment(configs.get("UC"), params, "derived", [0.3])
    b = damping.roll_moment(configs.get("UC-RB"), params, "derived", [0.3])
    assert a == b


@pytest.mark.parametrize("model", MODELS)
def test_huge_pipe_removes_fdl_from_characteristics(model, params):
    row = damping.characteristics(configs.get("IC-I"), params.replace({"pipe.diameter": 5.0}), model, [0.3])[0]
    assert abs(row["fdl_n"]) < 1e-8 * abs(row["fds_n"])


def test_pipe_length_identified_from_table_3_5(params):
    result = identification.identify_pipe_length(params)
    # closed form from the IC-IIa cell D = 9 mm, v = 0.01 m/s: FDS/FDT = 5.16 (eqs 2.55, 2.57, 2.83)
    v, area, d = 0.01, 70e-6, 0.009
    fds = RHO / 2 * (A1 * v / (CD * area)) ** 2 * A1
    fdl = fds / 5.16 - fds
    length = -fdl * math.pi * d**4 / (128 * MU * A3**2 * v)
    assert result.success
    assert result.estimates["pipe.length"] == pytest.approx(length, abs=0.02)
    assert result.standard_errors["pipe.length"] < 0.01
    for cell in result.extra["cells"]:  # Table 3.5 within 0.03 absolute
        assert np.allclose(cell["published"], cell["thesis"], atol=0.03), cell


def _synthetic(params, rng, path, truth, config="IC-I", noise=0.005):
    v = np.linspace(0.005, 0.3, 25)
    rows = damping.characteristics(configs.get(config), params.replace(truth), "derived", v)
    force = np.array([r["fdt_n"] for r in rows]) * (1 + noise * rng.standard_normal(len(v)))
    # relative noise: weight each point by 1 / force^2
    path.write_text("velocity,force,weight\n" + "".join(f"{a},{b},{1 / b**2}\n" for a, b in zip(v, force)))
    return fitting.ForceData.from_csv(path)


def test_fit_recovers_known_parameters_from_noisy_synthetic_data(params, rng, tmp_path):
    truth = {"pipe.length": 3.0, "strut.orifice_area": 5.0e-5}  # chosen, not computed
    narrow = params.replace({"pipe.diameter": 0.009})  # a capillary pipe makes FDL informative
    data = _synthetic(narrow, rng, tmp_path / "d.csv", truth)
    result = fitting.fit(configs.get("IC-I"), narrow, "derived", data, ["pipe.length", "strut.orifice_area"])
    assert result.success and result.rank == 2
    for name, value in truth.items():
        assert abs(result.estimates[name] - value) < 4 * result.standard_errors[name] + 1e-3 * value, name
        assert result.estimates[name] == pytest.approx(value, rel=0.05)


def test_fit_errors(params, rng, tmp_path):
    data = _synthetic(params, rng, tmp_path / "d.csv", {}, config="UC")
    with pytest.raises(fitting.FitError, match="no effect on these residuals"):
        fitting.fit(configs.get("UC"), params, "derived", data, ["pipe.length"])
    ic = _synthetic(params, rng, tmp_path / "e.csv", {})
    with pytest.raises(fitting.FitError, match="'pipe.length' and 'fluid.viscosity' are not separately identifiable"):
        fitting.fit(configs.get("IC-I"), params, "derived", ic, ["pipe.length", "fluid.viscosity"])
    with pytest.raises(fitting.FitError, match="cannot estimate \\['strut.colour'\\]"):
        fitting.fit(configs.get("IC-I"), params, "derived", ic, ["strut.colour"])
    with pytest.raises(fitting.FitError, match="bounds of 'pipe.length' must be finite with lower < upper"):
        fitting.fit(configs.get("IC-I"), params, "derived", ic, ["pipe.length"], {"pipe.length": (3.0, 1.0)})
    empty = tmp_path / "empty.csv"
    empty.write_text("velocity,force\n")
    with pytest.raises(fitting.FitError, match="no data rows"):
        fitting.ForceData.from_csv(empty)
    empty.write_text("speed,force\n0.1,3\n")
    with pytest.raises(fitting.FitError, match="missing column\\(s\\) velocity"):
        fitting.ForceData.from_csv(empty)
    empty.write_text("velocity,force,mode\n0.1,3,sideways\n")
    with pytest.raises(fitting.FitError, match="empty.csv, line 2: mode 'sideways' is not one of vertical, roll"):
        fitting.ForceData.from_csv(empty)


def test_velocity_parsing_errors():
    with pytest.raises(damping.DampingInputError, match="START must be below STOP"):
        damping.parse_velocities("0.6:0.1:5")
    with pytest.raises(damping.DampingInputError, match="velocity values 'fast': 'fast' is not a number"):
        damping.parse_velocities("fast")
    with pytest.raises(damping.DampingInputError, match="finite"):
        damping.parse_velocities("nan")
    assert damping.parse_velocities("0:0.5:6")[-1] == 0.5


def test_cli_damping_and_fit(capsys, tmp_path, params, rng):
    assert (
        main(
            [
                "damping",
                "--config",
                "IC-I",
                "--velocity",
                "0.01,0.05",
                "--model",
                "published",
                "--pipe-diameter",
                "0.012",
                "--json",
                "--plot",
                str(tmp_path / "fv.png"),
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert (out["config"], out["model"], out["valve"], out["mode"]) == ("IC-I", "published", "none", "vertical")
    rows = out["rows"]
    assert set(rows[0]) == {
        "velocity_m_per_s",
        "fds_n",
        "fdc_n",
        "fdl_n",
        "fdt_n",
        "min_pressure_pa",
        "min_pressure_chamber",
        "cavitating",
    }
    assert rows[0]["fds_n"] / rows[0]["fdt_n"] == pytest.approx(1.70, abs=0.03)  # Table 3.5
    assert (tmp_path / "fv.png").stat().st_size > 0
    assert main(["damping", "--config", "IC-II", "--mode", "roll", "--velocity", "0:0.6:3", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert set(rows[0]) == {
        "roll_velocity_rad_per_s",
        "moment_nm",
        "min_pressure_pa",
        "min_pressure_chamber",
        "cavitating",
    }
    assert main(["damping", "--config", "IC-I", "--velocity", "0.1", "--pipe-diameter", "0"]) == 2
    assert "pipe.diameter = 0.0 m is out of range" in capsys.readouterr().err
    _synthetic(params, rng, tmp_path / "d.csv", {"pipe.length": 2.5}, noise=0.0)
    assert (
        main(
            [
                "fit",
                "--config",
                "IC-I",
                "--data",
                str(tmp_path / "d.csv"),
                "--estimate",
                "pipe.length",
                "--set",
                "pipe.diameter=0.03",
                "--json",
                "--plot",
                str(tmp_path / "fit.png"),
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert {"estimates", "standard_errors", "residual_norm_n", "residuals_n", "at_bounds"} <= set(out)
    assert out["config"] == "IC-I" and out["correlations"]["pipe.length"]["pipe.length"] == pytest.approx(1.0)
    assert out["estimates"]["pipe.length"] == pytest.approx(2.5, rel=1e-3)
    assert main(["fit", "--config", "IC-I", "--data", str(tmp_path / "d.csv"), "--estimate", "pipe.colour"]) == 2
    assert main(["identify"]) == 0
    # closed-form estimate from the IC-IIa cell of Table 3.5 is 1.54 m (test_pipe_length_identified_...)
    assert re.search(r"L = 1\.5[0-9]{3} m", capsys.readouterr().out)
