"""The schematic of a circuit (hpmodel.schematic): every preset and user circuits draw, every node and branch
is named in the drawing, a mirrored circuit draws mirrored, no line hides another's, the legend lists what
is drawn and nothing is left to pyplot."""

import io

import matplotlib.pyplot as plt
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from hpmodel import circuit as hc
from hpmodel import schematic

#: a user circuit with what the presets lack: struts of two types, accumulators (a static gas volume, a charge),
#: junctions in a chain, check valves in a strut and on a line, a turbulent pipe, an accumulator on a chamber
USER = """
schema = 1
name = "user"
description = "mixed struts, check valves, a turbulent pipe, junctions and accumulators"
plane = "roll"
orifice_area = 58e-6
[struts.a]
type = "II"
corner = "left"
[struts.b]
type = "I"
corner = "right"
[accumulators.acc_c]
charge_pressure = 2e6
charge_volume = 1.5e-3
[accumulators.acc_r]
gas_volume = 0.5e-3
[junctions.j1]
[junctions.j2]
[[branches]]
kind = "orifice"
from = "a.1"
to = "a.2"
[[branches]]
kind = "check_valve"
from = "a.1"
to = "a.3"
area = 1e-5
cracking_pressure = 1e5
[[branches]]
kind = "orifice"
from = "b.1"
to = "b.2"
[[branches]]
kind = "pipe"
from = "a.1"
to = "j1"
friction = "turbulent"
[[branches]]
kind = "check_valve"
from = "j1"
to = "j2"
area = 2e-5
[[branches]]
kind = "pipe"
from = "j2"
to = "b.3"
[[branches]]
kind = "orifice"
from = "j2"
to = "acc_c"
area = 1e-4
[[branches]]
kind = "orifice"
from = "b.1"
to = "acc_r"
area = 1e-4
[[links]]
kind = "anti_roll_bar"
corners = ["left", "right"]
"""

#: struts of their own areas: one without gas, one whose floating piston is wider than its rod
OWN = """
schema = 1
name = "own"
[struts.left]
main_piston_area = 3e-3
annular_area = 1e-3
[struts.right]
main_piston_area = 3e-3
annular_area = 1e-3
floating_piston_area = 2.5e-3
[accumulators.acc]
gas_volume = 1e-3
[[branches]]
kind = "pipe"
from = "left.1"
to = "right.2"
[[branches]]
kind = "orifice"
from = "right.1"
to = "right.2"
area = 5e-5
[[branches]]
kind = "pipe"
from = "left.3"
to = "acc"
[[branches]]
kind = "pipe"
from = "right.3"
to = "acc"
"""

CIRCUITS = {
    **{name: (lambda name=name: hc.preset(name)) for name in hc.PRESET_ORDER},
    "user": lambda: hc.parse(USER, "user"),
    "cross": lambda: hc.preset("IC-I-ACC"),  # IC-I with an accumulator on a junction of each cross line
    "own": lambda: hc.parse(OWN, "own"),
    "UC-DV": lambda: hc.preset("UC-DV"),
    "IC-I-NOV": lambda: hc.preset("IC-I-NOV"),
}
#: the legend's entries, by hand from each file's branch kinds and links
LEGENDS = {
    "UC": {"orifice"},
    "UC-RB": {"orifice", "anti-roll bar"},
    "IC-I": {"orifice", "pipe, laminar"},
    "IC-II": {"orifice", "pipe, laminar"},
    "IC-IIa": {"orifice", "pipe, laminar"},
    "user": {"orifice", "check valve (open from -> to)", "pipe, laminar", "pipe, turbulent friction", "anti-roll bar"},
    "cross": {"orifice", "pipe, laminar"},
    "own": {"orifice", "pipe, laminar"},
    "UC-DV": {"orifice", "damping valve (eq 3.6)"},
    "IC-I-NOV": {"orifice", "pipe with a normally-open valve"},
}


@pytest.fixture(scope="module")
def drawn():
    """Each circuit and its figure, drawn once."""
    return {key: (c, schematic.figure(c)) for key, make in CIRCUITS.items() for c in [make()]}


def texts(fig):
    return [t.get_text() for t in fig.axes[0].texts]


@pytest.mark.parametrize("key", CIRCUITS)
def test_every_node_and_branch_is_named_in_the_drawing(drawn, key):
    c, fig = drawn[key]
    shown = set(texts(fig))
    assert {n.name for n in c.nodes} <= shown
    assert {b.name for b in c.branches} <= shown
    assert {lk.name for lk in c.links} <= shown
    assert " ".join(fig.texts[0].get_text().split()) == f"{c.name}: {c.description}" if c.description else c.name
    for s in c.struts:
        label = f"{s.name}\n{f'type {s.type}' if s.type else 'own areas'}, {s.corner} corner"
        assert label in shown


@pytest.mark.parametrize("key", CIRCUITS)
def test_the_legend_lists_exactly_the_kinds_drawn(drawn, key):
    _, fig = drawn[key]
    kinds = fig.legends[0]
    assert {t.get_text() for t in kinds.get_texts()} == LEGENDS[key]
    assert len(kinds.get_texts()) == len(LEGENDS[key])


@pytest.mark.parametrize("key", CIRCUITS)
def test_no_line_lies_on_another_branch_s_line_unless_they_share_a_node(key):
    # an overlap of two axis-parallel segments, written out here apart from the module's own
    c = CIRCUITS[key]()
    routes = schematic.layout(c).routes

    def segments(route):
        return [(a, b) for a, b in zip(route.points, route.points[1:]) if a != b]

    def overlap(s, t):
        for axis in (0, 1):
            if all(abs(p[axis] - s[0][axis]) < 1e-9 for p in (*s, *t)):  # both on one line x = k or y = k
                lo = max(min(s[0][1 - axis], s[1][1 - axis]), min(t[0][1 - axis], t[1][1 - axis]))
                hi = min(max(s[0][1 - axis], s[1][1 - axis]), max(t[0][1 - axis], t[1][1 - axis]))
                return hi - lo > 1e-9
        return False

    for i, r in enumerate(routes):
        for q in routes[i + 1 :]:
            if any(overlap(s, t) for s in segments(r) for t in segments(q)):
                ends = {r.branch.upstream, r.branch.downstream} & {q.branch.upstream, q.branch.downstream}
                assert ends, (r.branch.name, q.branch.name)
    if key.startswith("IC"):  # the pipes across the vehicle lie on nothing at all
        pipes = [r for r in routes if r.branch.kind in ("pipe", "normally_open_valve")]
        assert not any(overlap(s, t) for s in segments(pipes[0]) for t in segments(pipes[1]))


def swap(text: str, a: str, b: str) -> str:
    return text.replace(a, "@").replace(b, a).replace("@", b)


def test_a_mirrored_circuit_draws_mirrored(drawn):
    c, fig = drawn["user"]
    mirror = hc.parse(swap(USER, 'corner = "left"', 'corner = "right"'), "mirrored")
    other = schematic.figure(mirror)
    assert other.get_size_inches() == pytest.approx(fig.get_size_inches())
    # the mirror's words for the original's: the corners swapped, the default branch names (by corner) mapped
    words = {m.name: b.name for m, b in zip(mirror.branches, c.branches)}

    def texts_at(f, sign):
        return sorted(
            (
                words.get(t.get_text(), swap(t.get_text(), "left corner", "right corner"))
                if sign < 0
                else t.get_text(),
                round(sign * t.get_position()[0], 9) + 0.0,
                round(t.get_position()[1], 9),
            )
            for t in f.axes[0].texts
        )

    def strokes(f, sign):  # each line's points, either way along it
        out = []
        for line in f.axes[0].lines:
            points = [(round(sign * x, 9) + 0.0, round(y, 9)) for x, y in zip(line.get_xdata(), line.get_ydata())]
            out.append(min(points, points[::-1]))
        return sorted(out)

    assert texts_at(other, -1) == texts_at(fig, 1)
    assert strokes(other, -1) == strokes(fig, 1)
    x = {t.get_text(): t.get_position()[0] for t in fig.axes[0].texts}
    assert x["a.1"] < 0 < x["b.1"]


def test_a_symmetric_circuit_draws_symmetric_struts(drawn):
    _, fig = drawn["IC-I"]
    x = {t.get_text(): t.get_position() for t in fig.axes[0].texts}
    for chamber in ("1", "2", "3"):
        (xl, yl), (xr, yr) = x[f"left.{chamber}"], x[f"right.{chamber}"]
        assert (xl, yl) == pytest.approx((-xr, yr), abs=1e-12)


def test_the_floating_piston_lies_where_section_2_2_puts_it():
    # thesis section 2.2, Fig 2.1: type I's floating piston in the rod (A_FP = A_e), types II, IIa's above chamber 1
    assert {s.type: schematic.gas_place(s) for n in ("IC-I", "IC-II", "IC-IIa") for s in hc.preset(n).struts} == {
        "I": "rod",
        "II": "head",
        "IIa": "head",
    }
    own = hc.parse(OWN, "own")
    assert [schematic.gas_place(s) for s in own.ordered_struts] == [None, "head"]  # 2.5e-3 > 3e-3 - 1e-3


def test_the_figure_is_its_own_and_pyplot_keeps_nothing():
    before = plt.get_fignums()
    fig = schematic.figure(hc.preset("IC-I"))
    assert plt.get_fignums() == before
    assert isinstance(fig.canvas, FigureCanvasAgg)


def test_one_circuit_one_image(drawn):
    def png(fig):
        out = io.BytesIO()
        fig.savefig(out, format="png", dpi=schematic.DPI)
        return out.getvalue()

    assert png(schematic.figure(hc.parse(USER, "user"))) == png(drawn["user"][1])
