"""Circuits as data (hpmodel.circuit, derive.network): the thesis presets through the circuit path, the
derivation of other circuits, their closed forms and the refusals of a circuit that cannot be a suspension."""
import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derive import network, struts
from derive.symbols import P_40, V_40
from hpmodel import circuit as hc, model as hm

DATA = json.loads((Path(__file__).parent / "data" / "thesis_functions.json").read_text())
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
    assert not m.algebraic and not m.states                        # k = 0: every flow from the velocities
    assert m.static_pressure == {r.name: P_40 for r in c.regions}  # eq 2.6: one static pressure
    assert set(m.static_volume.values()) == {V_40}
    assert sp.simplify(network.power_balance_residual(m)) == 0


def test_the_presets_share_the_functions_of_their_layout():
    assert {hc.preset(n).key for n in hc.PRESET_ORDER} == set(struts.LAYOUTS)
    assert hc.preset("UC-RB").anti_roll_bar and not hc.preset("UC").anti_roll_bar
    assert hc.preset("IC-I").interconnected and not hc.preset("UC").interconnected
