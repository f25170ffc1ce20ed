"""The hpmodel command: every subcommand, JSON output, errors."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hpmodel import configs
from hpmodel.cli import main

FIELDS = {
    "config",
    "model",
    "load_capacity_kg",
    "static_pressure_abs_pa",
    "charge_pressure_abs_pa",
    "gas_volume_m3",
    "static_deflection_m",
    "vertical_rate_n_per_m",
    "roll_stiffness_nm_per_rad",
    "natural_frequency_rad_s",
}


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_static_json_rows(capsys):
    code, out, _ = run(capsys, "static", "--config", "IC-I", "--config", "UC-RB", "--model", "both", "--json")
    rows = json.loads(out)
    assert code == 0 and len(rows) == 4
    assert FIELDS <= set(rows[0])
    ic1 = next(r for r in rows if r["config"] == "IC-I" and r["model"] == "published")
    assert abs(ic1["roll_stiffness_nm_per_rad"] - 1023e3) < 0.005 * 1023e3  # Table 3.3


def test_static_load_range_table_3_4(capsys):
    code, out, _ = run(
        capsys, "static", "--config", "IC-I", "--model", "published", "--load-range", "--ride-height-valve", "--json"
    )
    rows = json.loads(out)
    assert code == 0 and [round(r["static_stiffness_n_per_m"] / 1e3, 1) for r in rows] == [
        604.5,
        505.6,
        406.7,
        307.8,
        208.8,
    ]  # Table 3.4 with RHV (307.7 printed; 0.03 % apart)
    code, out, _ = run(capsys, "static", "--config", "UC", "--load-range", "20:60:5", "--json")
    assert code == 0 and len(json.loads(out)) == 5


def test_static_text_table(capsys):
    code, out, _ = run(capsys, "static", "--config", "UC")
    assert code == 0 and "vertical_rate_n_per_m" in out and "UC" in out


def test_parameter_overrides_from_cli_and_toml(capsys, tmp_path):
    code, out, _ = run(capsys, "static", "--config", "IC-I", "--set", "strut.static_deflection=0.2", "--json")
    assert code == 0 and abs(json.loads(out)[0]["gas_volume_m3"] - 1.38 * 0.01194 * 0.2) < 1e-9  # eq 3.4
    toml = tmp_path / "p.toml"
    toml.write_text("[vehicle]\nsprung_mass = 8874.0\n")
    code, out, _ = run(capsys, "static", "--config", "UC", "--params", str(toml), "--json")
    assert code == 0 and abs(json.loads(out)[0]["load_capacity_kg"] - 2218.5) < 1e-6


@pytest.mark.parametrize(
    "argv, message",
    [
        (["static", "--config", "IC-III"], "unknown configuration 'IC-III'"),
        (
            ["static", "--set", "strut.annular_area=1"],
            "strut.annular_area = 1 m^2 is out of range beside strut.main_piston_area = 0.01434 m^2",
        ),
        (["static", "--set", "strut.nothing=1"], "unknown parameter 'strut.nothing'"),
        (["static", "--load-range", "a:b:c"], "--load-range 'a:b:c': N: 'c' is not a whole number"),
        (["static", "--load-range", "a:b"], "use kN values a,b,c or START:STOP:N"),
        (["static", "--load-range=-5,10"], "load = -5.0 kN is out of range: valid range is (0, inf)"),
        (["static", "--ride-height-valve"], "--ride-height-valve goes with --load-range"),
    ],
)
def test_errors_are_clear(capsys, argv, message):
    code, _, err = run(capsys, *argv)
    assert code == 2 and message in err


def test_errata_json(capsys):
    code, out, _ = run(capsys, "errata", "--json")
    report = json.loads(out)
    assert code == 0 and report["summary"]["compared"] == len(report["entries"])
    by_eq = {(e["equation"], e["configs"]): e for e in report["entries"]}
    assert by_eq[("2.74", "type I")]["verdict"] == "agrees"
    assert by_eq[("2.80", "type II, IIa")]["verdict"] == "differs"
    assert not by_eq[("2.79", "type II, IIa")]["evidence"]["dimensions"]["consistent"]
    code, out, _ = run(capsys, "errata")
    assert code == 0 and "2.32" in out


@pytest.mark.reproduction
def test_reproduce_writes_tables_figures_and_report(capfd, tmp_path, request):
    code = main(["reproduce", "--out", str(tmp_path), "--json"])
    out, err = capfd.readouterr()  # what reaches the terminal, the solvers' C code included
    summary = json.loads(out)
    assert code == 0
    # chapter 4 holds the published IC-IIa runs that fail inside SUNDIALS: no solver text on the terminal, the
    # failed runs counted as gaps and said so
    for text in ("CasADi", "CV_", "CVODE", "mxstep", "WARNING"):
        assert text not in err and text not in out
    assert summary["gaps"] > 0
    assert f"an event never reached): {summary['gaps']}, shown as 'never'" in (tmp_path / "report.md").read_text()
    for name in (
        "table_3_3.csv",
        "table_3_4_type_i.csv",
        "report.md",
        "report.html",
        "summary.json",
        "design_fronts.png",
        *(
            f"fig_3_{i}.{ext}"
            for i in (*range(2, 8), "8a", "8b", 9, "10b", 11, 12, "12_ratios", "12b", "12b_ratios", 14, 15)
            for ext in ("csv", "png")
        ),
        *(f"fig_4_{i}.{ext}" for i in range(3, 16) for ext in ("csv", "png")),
    ):
        assert (tmp_path / name).stat().st_size > 0, name
    # every section's count, adding up to the headline's; every miss explained beside its group
    assert sum(c["reproduced"] for c in summary["section_counts"].values()) == summary["reproduced"]
    assert sum(c["total"] for c in summary["section_counts"].values()) == summary["total"]
    for group, checks in summary["checks"].items():
        explained = {item for note in summary["notes"].get(group, []) for item in note["items"]}
        assert {c["item"] for c in checks if not c["reproduced"]} <= explained, group
    misses = {g: [c["item"] for c in group if not c["reproduced"]] for g, group in summary["checks"].items()}
    # known: Table 3.4's 0.17 m cell (type I and II); the normally-open valve cannot meet Table 3.6
    # and the section 3.4.2/3.5 statements with the laws of eqs 2.113-2.114 (docs/findings.md)
    # chapter 4's values are not met by any reading of its vehicle (docs/findings.md); the published
    # IC-IIa cannot be integrated, so its cells are null
    valve_groups = ("Table 3.6", "Sections 3.4.2 and 3.5 text (valve)")
    time_groups = ("Section 4.3.1 (lateral step)", "Section 4.3.2 (bumps)", "Section 4.5 (transmissibility)")
    assert sum(len(m) for g, m in misses.items() if g not in valve_groups + time_groups) == 2
    peaks = {c["item"]: c for c in summary["checks"]["Section 4.3.1 (lateral step)"]}
    assert peaks["peak sprung roll, IC-IIa"]["published"] is None and peaks["peak sprung roll, IC-IIa"]["derived"] > 0
    # Table 4.1 (section 4.5): UC's sprung resonance near 1.2 Hz is met in both models
    table = {c["item"]: c for c in summary["checks"]["Section 4.5 (transmissibility)"]}
    assert table["vertical sprung peak frequency, UC, no valves"]["reproduced"]
    # Tables 4.2 and 4.4 (the unsprung resonances, 4.2 and 3.1 Hz for IC-I) are met with one tyre under each
    # strut (vehicle.tyres_per_side = 2, docs/findings.md)
    for item, value in (
        ("vertical unsprung peak frequency, IC-I, no valves", 4.2),
        ("roll unsprung peak frequency, IC-I, no valves", 3.1),
    ):
        assert table[item]["thesis"] == value and abs(table[item]["derived"] - value) <= 0.1 * value
    # chapter 4's readings, each counted over the same 25 values of section 4.3 (not in the headline count)
    from hpmodel.thesis import reproduce

    assert list(summary["readings"]) == list(reproduce.READINGS)
    assert all(r["total"] == 25 and 0 <= r["reproduced"] <= 25 for r in summary["readings"].values())
    assert "## Chapter 4 readings" in (tmp_path / "report.md").read_text()
    assert (tmp_path / "chapter_4_readings.csv").stat().st_size > 0
    # beyond the thesis: every configuration without and with damping valves on the road and in the
    # manoeuvre, with its ISO 2631-1 metrics
    assert [(r["config"], r["valve"]) for r in summary["ride"]] == [
        (n, v) for n in configs.PRESETS for v in ("none", "damping")
    ]
    assert all(r["success"] and r["road.weighted_rms_vertical_m_per_s2"] > 0 for r in summary["ride"])
    assert "## Beyond the thesis: ride and roll" in (tmp_path / "report.md").read_text()
    # strict JSON: a value our model never reaches is null, not NaN
    json.loads((tmp_path / "summary.json").read_text(), parse_constant=lambda c: pytest.fail(f"{c} in summary"))
    report = (tmp_path / "report.md").read_text()
    assert report.count("**no**") == summary["total"] - summary["reproduced"]  # every miss is shown
    # physical limits: UC's rebound at 0.6 m/s needs a negative absolute pressure in chamber 1 (the
    # closed form of tests/runtime/test_physical_limits.py puts its onset at 0.40 m/s); every row outside
    # physics is marked in the report
    limits = {r["item"]: r for r in summary["physical_limits"]}
    rebound = limits["FDT at -0.6 m/s (vertical, extension), UC, no valves"]
    assert not rebound["physical_point"] and abs(rebound["physical"]) < abs(rebound["thesis_set"])
    assert limits["FDT at 0.6 m/s (vertical, compression), UC, no valves"]["physical_point"]
    assert report.count("**outside**") == sum(not r["physical_point"] for r in summary["physical_limits"])
    assert (tmp_path / "physical_limits.csv").stat().st_size > 0
    # report.html in Chromium: the headline on the first screen, every figure loaded, nothing fetched
    page = request.getfixturevalue("open_report")(tmp_path / "report.html")
    assert page["headline"] == (f"{summary['reproduced']} of {summary['total']} thesis values reproduced", True)
    assert [alt for _, alt in page["images"]] == summary["figures"] and all(w > 0 for w, _ in page["images"])
    assert page["errors"] == [] and page["requests"] == [] and page["scripts"] == 0


def test_regenerate_check_reports_through_cli(capsys, monkeypatch):
    import hpmodel.cli as cli

    calls = []
    monkeypatch.setattr(
        cli.thesis.subprocess,
        "run",
        lambda cmd, **kw: calls.append(cmd) or subprocess.CompletedProcess(cmd, 1, "", "stale generated files"),
    )
    code, _, err = run(capsys, "regenerate", "--check")
    # a stale checkout is a failed check (exit 1), with derive's own words
    assert code == 1 and "stale generated files" in err and calls[0][-2:] == ["derive", "--check"]


def test_regenerate_finds_the_checkout_from_the_working_directory(tmp_path, monkeypatch, capsys):
    # after `pip install .` the package lives in site-packages: the checkout is found from where the
    # user runs the command, and elsewhere the message says what is missing
    import hpmodel.cli as cli

    root = Path(__file__).resolve().parents[2]
    assert cli.thesis.checkout(root / "hpmodel") == root and cli.thesis.checkout(root / "tests" / "x") == root
    assert cli.thesis.checkout(tmp_path) is None
    monkeypatch.setattr(cli.thesis, "checkout", lambda start=None: None)
    code, _, err = run(capsys, "regenerate", "--check")
    assert code == 2 and "a checkout of hpmodel (a folder with derive/ and generated/)" in err


def test_runtime_does_not_import_sympy():
    code = (
        "import sys; from hpmodel import statics, configs, params; from hpmodel.thesis import errata; "
        "statics.static_properties(configs.get('IC-I'), params.Parameters(), 'published'); errata.report(); "
        "assert 'sympy' not in sys.modules, 'sympy imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=Path(__file__).resolve().parents[2])


def test_installed_console_script(tmp_path):
    script = Path(sys.executable).parent / "hpmodel"  # installed by `pip install .`
    done = subprocess.run(
        [str(script), "static", "--config", "UC", "--json"], capture_output=True, text=True, cwd=tmp_path
    )
    assert done.returncode == 0 and json.loads(done.stdout)[0]["config"] == "UC"


def test_the_installed_package_has_every_subpackage(tmp_path):
    # pytest imports hpmodel from the checkout (pythonpath "."), so a subpackage left out of pyproject's
    # [tool.setuptools] packages would pass here and break `pip install . && hpmodel reproduce`: import
    # each one from outside the checkout, as the installed console script does
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    names = sorted(
        "hpmodel" + "".join("." + part for part in d.relative_to(root / "hpmodel").parts)
        for d in [root / "hpmodel", *(root / "hpmodel").rglob("*")]
        if d.is_dir() and (d / "__init__.py").is_file() and "__pycache__" not in d.parts
    )
    assert {"hpmodel", "hpmodel.thesis", "hpmodel.thesis.reproduce"} <= set(names)
    names += ["hpmodel.generated", "hpmodel.generated.derived", "derive"]  # mapped from generated/, and derive/
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    code = (
        "import importlib, sys; [importlib.import_module(n) for n in sys.argv[1:]]; "
        "import hpmodel; print(hpmodel.__file__)"
    )
    done = subprocess.run([sys.executable, "-c", code, *names], cwd=tmp_path, env=env, capture_output=True, text=True)
    if "No module named 'hpmodel'" in done.stderr:
        pytest.skip("hpmodel is not installed in this environment (the tests run from the checkout)")
    assert done.returncode == 0, done.stderr
