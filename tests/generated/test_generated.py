"""Generated code: provably current, byte-identical on regeneration, equal to sympy."""

import os
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from derive import emit, generate, struts
from derive.symbols import v_l, v_r, x_l, x_r
from hpmodel import model as hm
from tests.conftest import CODEGEN_REL

ROOT = Path(__file__).resolve().parents[2]
GENERATED = sorted((ROOT / "generated").glob("*.py")) + [ROOT / "docs" / "errata.md"]


@pytest.mark.parametrize("path", GENERATED, ids=lambda p: p.name)
def test_generated_file_is_current_and_unedited(path):
    assert emit.check_stamp(path.read_text()) == []


def test_hand_edit_is_detected():
    text = (ROOT / "generated" / "derived.py").read_text()
    assert "edited by hand (content hash does not match)" in emit.check_stamp(
        text.replace("ca.vertcat", "ca.horzcat", 1)
    )


def test_changed_derivation_sources_are_detected(monkeypatch):
    text = (ROOT / "generated" / "derived.py").read_text()
    monkeypatch.setattr(emit, "source_hash", lambda: "0" * 64)
    assert any("derivation sources changed" in p for p in emit.check_stamp(text))


def test_runtime_refuses_an_edited_module(tmp_path, monkeypatch):
    from hpmodel import stamp

    text = (ROOT / "generated" / "published.py").read_text()
    assert stamp.content_problems(text) == []
    assert stamp.content_problems(text + "\n# tweak\n") == ["edited by hand (content hash does not match)"]
    assert stamp.content_problems("x = 1\n") == ["no generated-file stamp"]


@pytest.mark.reproduction
def test_regeneration_gives_identical_bytes(tmp_path):
    # a separate process with another hash seed: python -m derive pins its own seed
    env = dict(os.environ, PYTHONHASHSEED="12345")
    # --no-cache: every displayed errata difference computed afresh, so the committed store is checked too
    subprocess.run(
        [sys.executable, "-m", "derive", "--out", str(tmp_path), "--no-cache"],
        cwd=ROOT,
        env=env,
        check=True,
        capture_output=True,
    )
    for path in GENERATED:
        fresh = tmp_path / path.relative_to(ROOT)
        assert fresh.read_bytes() == path.read_bytes(), path.name


def test_printer_is_strict():
    printer = emit.CasadiPrinter({"strict": True})
    with pytest.raises(NotImplementedError):
        printer.doprint(sp.besselj(0, sp.Symbol("z")))
    z = sp.Symbol("z", real=True)
    code = printer.doprint(sp.Piecewise((z, z > 0), (-2 * z, True)))
    f = ca.Function("f", [zs := ca.SX.sym("z")], [eval(code, {"ca": ca, "z": zs})])
    assert float(f(3.0)) == 3.0 and float(f(-1.0)) == 2.0


def _numeric_point(rng, symbols):
    """Seeded random values near the thesis operating point for each symbol."""
    base = {
        "A_1": 0.01434,
        "A_3": 0.0024,
        "A_FP": 0.013,
        "A_12": 6e-5,
        "A_13": 7e-5,
        "P_40": 3.7e6,
        "V_40": 2e-3,
        "P_a": 1e5,
        "n": 1.38,
        "rho": 912,
        "C_d": 0.7,
        "mu": 0.082,
        "L_p": 1.5,
        "D": 0.02,
        "J": 2.0,
        "x_l": 0.02,
        "x_r": -0.03,
        "v_l": 0.3,
        "v_r": -0.4,
    }
    return {s: base[s.name] * rng.uniform(0.7, 1.3) for s in symbols}


@pytest.mark.parametrize("model", generate.MODELS)
@pytest.mark.parametrize("layout", list(struts.LAYOUTS))
def test_forces_match_sympy_values_and_jacobians(model, layout, rng):
    spec = generate.forces(struts.circuit(layout), model)
    f = hm.function(model, f"forces_{layout}")
    inputs = [s for port in spec.inputs for s in port.items]
    motion = (x_l, x_r, v_l, v_r)
    for _ in range(3):
        point = _numeric_point(rng, inputs)
        args = [np.array([point[s] for s in port.items]) for port in spec.inputs]
        out = f(*args)
        for port, value in zip(spec.outputs, out):
            expected = np.array([float(sp.N(e.subs(point))) for e in port.items])
            np.testing.assert_allclose(np.array(value.full()).ravel(), expected, rtol=CODEGEN_REL, atol=1e-9)
        # Jacobian of the forces with respect to (x, v): casadi AD against sympy differentiation
        xs, vs = ca.SX.sym("x", 2), ca.SX.sym("v", 2)
        jac = ca.Function("J", [xs, vs], [ca.jacobian(f(xs, vs, args[2])[0], ca.vertcat(xs, vs))])  # (x, v, p)
        got = np.array(jac(args[0], args[1]).full())
        want = np.array([[float(sp.N(sp.diff(e, m).subs(point))) for m in motion] for e in spec.outputs[0].items])
        np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-6)


@pytest.mark.parametrize("model", generate.MODELS)
def test_statics_match_sympy(model, rng):
    spec = generate.statics("cross_13", model)
    f = hm.function(model, "statics_cross_13")
    point = {
        s: v
        for s, v in zip(
            spec.inputs[0].items, [0.01434, 0.0024, 0.01194, 0.8, 1.38, 101325, 9.81, 3.7e6, 1.8e-3, 3.1e-3]
        )
    }
    point.update({spec.inputs[1].items[0]: 0.01, spec.inputs[2].items[0]: 0.02})
    out = f(*[np.array([point[s] for s in port.items]) for port in spec.inputs])
    for port, value in zip(spec.outputs, out):
        expected = np.array([float(sp.N(e.subs(point))) for e in port.items])
        np.testing.assert_allclose(np.array(value.full()).ravel(), expected, rtol=CODEGEN_REL)


def test_shared_valve_law_matches_sympy():
    from derive import laws

    f = hm.function("common", "damping_valve")
    spec = generate.damping_valve()
    p = [6e-5, 2.5, 5e5, 1.5e6, 0.05]
    for drop in (-2e6, 1e5, 5e5, 9e5, 1.5e6, 3e6):
        point = dict(zip(spec.inputs[1].items, p)) | {spec.inputs[0].items[0]: drop}
        expected = [float(sp.N(e.subs(point))) for e in spec.outputs[0].items]
        np.testing.assert_allclose(np.array(f(drop, p).full()).ravel(), expected, rtol=CODEGEN_REL)
    assert laws.damping_valve_area(sp.Symbol("d"), 1, 3, 1, 2).has(sp.Piecewise)  # exact law is piecewise


#: the units a generated entry may carry: SI units and their products, never a placeholder ("SI", "")
UNIT = r"(1|rad|Pa|N|m|s|kg|J|W|K)([ /*^()0-9n.-]*(1|rad|Pa|N|m|s|kg|J|W|K|n|\)|[0-9]))*"


@pytest.mark.parametrize("model", ("common", "derived", "published"))
def test_every_generated_entry_names_its_unit(model):
    import re

    bad = [
        (name, port, label, unit)
        for name, sig in hm.module(model).SIGNATURES.items()
        for kind in ("inputs", "outputs")
        for port, entries in sig[kind].items()
        for label, unit in entries
        if not re.fullmatch(UNIT, unit)
    ]
    assert bad == []
