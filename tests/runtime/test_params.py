"""Parameters: thesis defaults, TOML and string overrides, validation messages."""

import math

import pytest

from hpmodel import configs
from hpmodel.params import ParameterError, Parameters, names, parse_override


def test_thesis_defaults(params):
    # Table 3.1 and Table 3.2
    assert params.vehicle.sprung_mass == 17748
    assert params.fluid.polytropic_index == 1.38
    assert params.strut.effective_area == pytest.approx(0.01194)  # Table 3.2 rod area


def test_toml_override(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("[strut]\nstatic_deflection = 0.12\n[pipe]\ndiameter = 0.012\n")
    p = Parameters.from_toml(f)
    assert p.strut.static_deflection == 0.12 and p.pipe.diameter == 0.012
    assert p.vehicle == Parameters().vehicle


@pytest.mark.parametrize(
    "override, message",
    [
        ({"strut.annular_area": 0.02}, r"strut.annular_area = 0.02 m\^2 is out of range beside strut.main_piston_area"),
        (
            {"strut.main_piston_area": -1.0},
            r"strut.main_piston_area = -1.0 m\^2 is out of range: valid range is \(0.0, inf\)",
        ),
        (
            {"fluid.polytropic_index": 1.8},
            r"fluid.polytropic_index = 1.8 is out of range: valid range is \[1.0, 1.67\]",
        ),
        ({"pipe.diameter": math.nan}, r"pipe.diameter = nan m is out of range"),
        (
            {"fluid.discharge_coefficient": 0.0},
            r"fluid.discharge_coefficient = 0.0 is out of range: valid range is \(0.0, 1.0\]",
        ),
        ({"vehicle.struts_per_side": 2.5}, r"vehicle.struts_per_side = 2.5 must be a whole number"),
        ({"strut.bogus": 1.0}, r"unknown parameter 'strut.bogus'; valid names: vehicle.sprung_mass"),
        ({"nogroup": 1.0}, r"unknown parameter 'nogroup'"),
    ],
)
def test_bad_values_name_the_parameter_and_range(params, override, message):
    with pytest.raises(ParameterError, match=message):
        params.replace(override)


def test_toml_unknown_key_and_bad_table(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("[strut]\nrod_area = 0.01\n")
    with pytest.raises(ParameterError, match="unknown parameter 'strut.rod_area'"):
        Parameters.from_toml(f)
    f.write_text("density = 900\n")
    with pytest.raises(ParameterError, match=r"top-level key 'density' must be a table \[density\]"):
        Parameters.from_toml(f)


def test_parse_override():
    assert parse_override("pipe.length=2") == ("pipe.length", 2.0)
    with pytest.raises(ParameterError, match="group.field=value"):
        parse_override("pipe.length")
    with pytest.raises(ParameterError, match="is not a number"):
        parse_override("pipe.length=long")


def test_every_parameter_has_a_source():
    from hpmodel.params import Axles, Fluid, Gas, Pipe, Strut, Vehicle

    rows = [r for cls in (Vehicle, Fluid, Strut, Pipe, Gas, Axles) for r in cls.describe()]
    assert [r["name"] for r in rows] == names()
    assert all(r["source"] for r in rows)


def test_presets_built_from_strut_type_and_layout(params):
    # section 2.2: A_FP = A_e for type I, A_1 for types II and IIa; section 3.3 orifice areas
    assert configs.get("IC-I").floating_piston_area(params) == pytest.approx(0.01194)
    assert configs.get("IC-II").floating_piston_area(params) == pytest.approx(0.01434)
    assert configs.get("IC-IIa").key == "cross_23" and configs.get("IC-II").key == "cross_13"
    assert configs.get("UC").effective_orifice_area(params) == 0.75e-4
    assert configs.get("IC-IIa").effective_orifice_area(params) == 70e-6
    assert configs.get("ic-i") is configs.get("IC-I")
    assert configs.get("IC-I").effective_orifice_area(params.replace({"strut.orifice_area": 5e-5})) == 5e-5
