"""The schematic of a circuit (hpmodel.schematic): every preset and user circuits draw, every node and branch
is named in the drawing, a mirrored circuit draws mirrored, no line hides another's, the legend lists what
is drawn and nothing is left to pyplot; the full plane's four corners front above rear, each axle as the roll
plane draws it, diagonals across the centre and front-rear pipes beside their side's struts, rams without gas."""

import io

import matplotlib.pyplot as plt
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba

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

#: a four-wheel user circuit with what the four-wheel presets lack: four kinds of strut (a ram among them), a
#: check valve across a diagonal, a pipe from front to rear, a pipe along the front axle, a junction with an
#: accumulator in the centre, an accumulator on a chamber, bars on both axles and one from front to rear
FULL_USER = """
schema = 1
name = "full-user"
description = "mixed struts with a ram, a diagonal check valve, front-rear and axle pipes, bars"
plane = "full"
orifice_area = 58e-6
[struts.fl]
type = "I"
corner = "front_left"
[struts.fr]
type = "IIa"
corner = "front_right"
[struts.rl]
type = "ram"
corner = "rear_left"
[struts.rr]
main_piston_area = 3e-3
annular_area = 1e-3
floating_piston_area = 2.5e-3
corner = "rear_right"
[accumulators.acc_rl]
gas_volume = 1e-3
[accumulators.acc_c]
charge_pressure = 2e6
charge_volume = 1.5e-3
[junctions.j1]
[[branches]]
kind = "orifice"
from = "fl.1"
to = "fl.2"
[[branches]]
kind = "orifice"
from = "fr.1"
to = "fr.2"
[[branches]]
kind = "orifice"
from = "rr.1"
to = "rr.2"
[[branches]]
kind = "pipe"
from = "fl.1"
to = "fr.3"
[[branches]]
kind = "pipe"
from = "fl.3"
to = "rr.1"
[[branches]]
kind = "check_valve"
from = "fr.1"
to = "rl.3"
area = 1e-5
[[branches]]
kind = "pipe"
from = "rl.1"
to = "acc_rl"
friction = "turbulent"
[[branches]]
kind = "pipe"
from = "fl.2"
to = "rl.1"
[[branches]]
kind = "pipe"
from = "rr.3"
to = "j1"
[[branches]]
kind = "pipe"
from = "fr.2"
to = "j1"
[[branches]]
kind = "orifice"
from = "j1"
to = "acc_c"
area = 1e-4
[[branches]]
kind = "pipe"
from = "fr.3"
to = "rr.2"
[[links]]
kind = "anti_roll_bar"
corners = ["front_left", "front_right"]
[[links]]
kind = "anti_roll_bar"
corners = ["front_left", "rear_right"]
[[links]]
kind = "anti_roll_bar"
corners = ["rear_left", "rear_right"]
"""

#: the four-wheel presets (plane "full"), as the package lists them
FULL = [name for name in hc.presets() if hc.preset(name).plane == "full"]

CIRCUITS = {
    **{name: (lambda name=name: hc.preset(name)) for name in hc.PRESET_ORDER},
    "user": lambda: hc.parse(USER, "user"),
    "cross": lambda: hc.preset("IC-I-ACC"),  # IC-I with an accumulator on a junction of each cross line
    "own": lambda: hc.parse(OWN, "own"),
    "UC-DV": lambda: hc.preset("UC-DV"),
    "IC-I-NOV": lambda: hc.preset("IC-I-NOV"),
    **{name: (lambda name=name: hc.preset(name)) for name in FULL},
    "full-user": lambda: hc.parse(FULL_USER, "full-user"),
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
    "full-UC": {"orifice", "anti-roll bar"},
    "full-IC-I": {"orifice", "pipe, laminar"},
    "full-IC-IIa": {"orifice", "pipe, laminar"},
    "full-X": {"orifice", "pipe, laminar"},
    "full-anti-pitch": {"orifice", "pipe, laminar"},
    "full-warp-free": {"orifice", "pipe, laminar"},
    "full-user": {
        "orifice",
        "check valve (open from -> to)",
        "pipe, laminar",
        "pipe, turbulent friction",
        "anti-roll bar",
    },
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


def segments(route):
    return [(a, b) for a, b in zip(route.points, route.points[1:]) if a != b]


def overlap(s, t):
    """Whether two axis-parallel segments lie on each other: written out here apart from the module's own."""
    for axis in (0, 1):
        if all(abs(p[axis] - s[0][axis]) < 1e-9 for p in (*s, *t)):  # both on one line x = k or y = k
            lo = max(min(s[0][1 - axis], s[1][1 - axis]), min(t[0][1 - axis], t[1][1 - axis]))
            hi = min(max(s[0][1 - axis], s[1][1 - axis]), max(t[0][1 - axis], t[1][1 - axis]))
            return hi - lo > 1e-9
    return False


@pytest.mark.parametrize("key", CIRCUITS)
def test_no_line_lies_on_another_branch_s_line_unless_they_share_a_node(key):
    c = CIRCUITS[key]()
    routes = schematic.layout(c).routes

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


# ---- the full plane -------------------------------------------------------------------------------------------
FULL_KEYS = [*FULL, "full-user"]


def strut_label(s) -> str:
    return f"{s.name}\n{f'type {s.type}' if s.type else 'own areas'}, {s.corner} corner"


def strut_boxes(lay, fig) -> list:
    """(strut name, box) of each strut's cylinder, rod and name (the text drawn, by its estimated size)."""
    at = {t.get_text(): t.get_position() for t in fig.axes[0].texts}
    out = []
    for s in lay.circuit.struts:
        shape, (x, y) = lay.shape(s), lay.world(s, 0.0, 0.0)
        out.append((s.name, (x - schematic.CYLINDER, x + schematic.CYLINDER, y, y + shape.top)))
        out.append((s.name, (x - schematic.ROD, x + schematic.ROD, y + shape.rod_end, y)))
        label = schematic.Label(strut_label(s), *at[strut_label(s)], va="bottom", size=schematic.FONT + 1)
        out.append((s.name, label.box))
    return out


def passes(seg, box) -> bool:
    """Whether the axis-parallel segment ``seg`` runs through the inside of ``box`` (not just along its edge)."""
    (ax, ay), (bx, by) = seg
    x0, x1, y0, y1 = box
    return max(min(ax, bx), x0) < min(max(ax, bx), x1) - 1e-9 and max(min(ay, by), y0) < min(max(ay, by), y1) - 1e-9


def test_every_four_wheel_preset_is_drawn():
    assert set(hc.FOUR_WHEEL_ORDER) <= set(FULL)
    assert set(FULL) <= set(CIRCUITS)  # every test of every circuit above runs for each


@pytest.mark.parametrize("key", FULL_KEYS)
def test_the_four_corners_stand_front_above_rear_and_left_on_the_left(drawn, key):
    c, fig = drawn[key]
    lay = schematic.layout(c)
    at = {t.get_text(): t.get_position() for t in fig.axes[0].texts}
    labels = {s.corner: at[strut_label(s)] for s in c.struts}  # each strut named with its corner
    assert set(labels) == set(hc.PLANES["full"])
    boxes = {name: box for name, box in strut_boxes(lay, fig)}  # the last of each strut's: its name
    for side in ("left", "right"):
        front, rear = c.strut(f"front_{side}"), c.strut(f"rear_{side}")
        assert labels[front.corner][0] == pytest.approx(labels[rear.corner][0])  # one column a side
        eye = lay.world(front, 0.0, lay.shape(front).rod_end)[1]
        assert eye - 0.36 > boxes[rear.name][3] + schematic.BAND_GAP - 1e-9  # the front strut above the rear's name
    assert labels["front_left"][0] < 0 < labels["front_right"][0]


@pytest.mark.parametrize("key", CIRCUITS)
def test_no_line_runs_through_a_strut_or_its_name(drawn, key):
    c, fig = drawn[key]
    lay = schematic.layout(c)
    for r in lay.routes:
        for seg in segments(r):
            hit = [name for name, box in strut_boxes(lay, fig) if passes(seg, box)]
            assert not hit, (r.branch.name, seg, hit)


@pytest.mark.parametrize(("full", "roll"), [("full-IC-I", "IC-I"), ("full-IC-IIa", "IC-IIa"), ("full-UC", "UC-RB")])
def test_each_axle_of_a_four_wheel_circuit_draws_as_the_roll_plane_draws_it(full, roll):
    # the four-wheel presets of one axle circuit twice: each band the roll drawing, the front one lifted
    four, two = schematic.layout(hc.preset(full)), schematic.layout(hc.preset(roll))
    assert four.strut_x == pytest.approx(two.strut_x)
    lift = four.lifts["front_left"]
    assert lift > 0 and four.lifts["front_right"] == lift and four.lifts["rear_left"] == four.lifts["rear_right"] == 0

    def lines(routes, dy):
        return sorted(tuple((round(x, 9) + 0.0, round(y - dy, 9) + 0.0) for x, y in r.points) for r in routes)

    def axle(prefix):
        return [r for r in four.routes if four.circuit.node(r.branch.upstream).strut.startswith(prefix)]

    assert lines(axle("f"), lift) == lines(two.routes, 0.0)
    assert lines(axle("r"), 0.0) == lines(two.routes, 0.0)
    assert len(four.bars) == 2 * len(two.bars)
    for lk in four.circuit.links:  # each axle's bar as UC-RB's, below its own wheel eyes
        dy = lift if lk.corners[0].startswith("front") else 0.0
        assert four.bars[lk.name] - dy == pytest.approx(*two.bars.values())


def test_diagonal_pipes_cross_the_centre_and_front_rear_pipes_keep_to_their_side():
    def pipes(name):
        lay = schematic.layout(hc.preset(name))
        return lay, [r for r in lay.routes if r.branch.kind == "pipe"]

    lay, diagonals = pipes("full-X")
    assert len(diagonals) == 4
    for r in diagonals:
        xs = [x for x, _ in r.points]
        assert min(xs) < 0 < max(xs)
        across = [(a, b) for a, b in segments(r) if (a[0] < 0 < b[0] or b[0] < 0 < a[0])]
        assert len(across) == 1 and across[0][0][1] == across[0][1][1]  # once, on a row
    lay, along = pipes("full-anti-pitch")
    assert len(along) == 4
    for r in along:
        up, down = (
            lay.circuit.strut_by_name(lay.circuit.node(n).strut) for n in (r.branch.upstream, r.branch.downstream)
        )
        sign = lay.side(up)
        assert lay.side(down) == sign and {up.corner.split("_")[0], down.corner.split("_")[0]} == {"front", "rear"}
        assert all(x * sign > 0 for x, _ in r.points)  # on its side of the centre line, never across it
        assert [a[0] for a, b in segments(r) if a[0] == b[0]] == [r.points[1][0]]  # one lane, port to port


@pytest.mark.parametrize("key", ["full-IC-I", "full-IC-IIa", "full-X", "full-anti-pitch"])
def test_the_pipes_between_four_wheel_struts_lie_on_nothing(key):
    routes = schematic.layout(hc.preset(key)).routes
    for r in routes:
        if r.branch.kind == "pipe":
            others = [q for q in routes if q is not r]
            assert not any(overlap(s, t) for q in others for s in segments(r) for t in segments(q)), r.branch.name


@pytest.mark.parametrize("key", ["full-warp-free", "full-user"])
def test_a_ram_strut_is_drawn_without_gas(drawn, key):
    c, fig = drawn[key]
    lay = schematic.layout(c)
    rams = [s for s in c.struts if s.type == "ram"]
    assert rams and all(schematic.gas_place(s) is None for s in rams)
    shown = texts(fig)
    for s in rams:
        assert {f"{s.name}.1", f"{s.name}.3"} <= set(shown) and f"{s.name}.2" not in shown
    gas = [p.get_bbox() for p in fig.axes[0].patches if p.get_facecolor() == to_rgba(schematic.GAS)]
    # one gas volume drawn for every gas volume of the circuit (each accumulator's, each gas strut's) ...
    assert len(gas) == len(c.gases)
    assert shown.count("gas") == sum(s.has_gas for s in c.struts)  # the gas struts' own label
    # ... and none within a ram
    for s in rams:
        (x, y), shape = lay.world(s, 0.0, 0.0), lay.shape(s)
        for box in gas:
            assert not (
                x - schematic.CYLINDER < (box.x0 + box.x1) / 2 < x + schematic.CYLINDER
                and y + shape.rod_end < (box.y0 + box.y1) / 2 < y + shape.top
            ), s.name


@pytest.mark.parametrize("key", ["full-UC", "full-user"])
def test_a_front_bar_hangs_in_the_gap_between_the_axles_and_no_row_lies_near_it(drawn, key):
    c, fig = drawn[key]
    lay = schematic.layout(c)
    boxes = {name: box for name, box in strut_boxes(lay, fig)}
    front = [lk for lk in c.links if all(k.startswith("front") for k in lk.corners)]
    assert front
    for lk in front:
        y = lay.bars[lk.name]
        eyes = min(lay.world(s, 0.0, lay.shape(s).rod_end)[1] - 0.36 for s in map(c.strut, lk.corners))
        names = max(boxes[s.name][3] for s in c.struts if s.corner.startswith("rear"))
        assert names < y < eyes
        for r in lay.routes:
            for a, b in segments(r):
                if a[1] == b[1]:  # a row, or a line from a port
                    assert abs(a[1] - y) > schematic.ROW_PITCH / 2 - 1e-6, (r.branch.name, lk.name)
    rest = [y for name, y in lay.bars.items() if name not in {lk.name for lk in front}]
    lowest = min(min(y for _, y in r.points) for r in lay.routes)
    assert all(y < lowest for y in rest)  # the others below everything
    # the arm of a front corner joined to a rear one runs outboard of every line
    wide = max(abs(x) for r in lay.routes for x, _ in r.points)
    arms = [ln for ln in fig.axes[0].lines if ln.get_color() == schematic.METAL and len(ln.get_xdata()) == 4]
    assert len(arms) == sum(len({k.split("_")[0] for k in lk.corners}) == 2 for lk in c.links)
    assert all(max(abs(x) for x in ln.get_xdata()) > wide for ln in arms)


@pytest.mark.parametrize("key", ["full-X", "full-anti-pitch", "full-user"])
def test_a_mirrored_four_wheel_circuit_draws_mirrored(drawn, key):
    c, fig = drawn[key]
    text = swap(swap(c.text, '"front_left"', '"front_right"'), '"rear_left"', '"rear_right"')
    mirror = hc.parse(text, "mirrored")
    other = schematic.figure(mirror)
    assert other.get_size_inches() == pytest.approx(fig.get_size_inches())
    words = {m.name: b.name for m, b in zip((*mirror.branches, *mirror.links), (*c.branches, *c.links))}

    def corners(t):
        return swap(swap(t, "front_left corner", "front_right corner"), "rear_left corner", "rear_right corner")

    def texts_at(f, sign):
        return sorted(
            (
                words.get(t.get_text(), corners(t.get_text())) if sign < 0 else t.get_text(),
                round(sign * t.get_position()[0], 9) + 0.0,
                round(t.get_position()[1], 9),
            )
            for t in f.axes[0].texts
        )

    def strokes(f, sign):
        out = []
        for line in f.axes[0].lines:
            points = [(round(sign * x, 9) + 0.0, round(y, 9)) for x, y in zip(line.get_xdata(), line.get_ydata())]
            out.append(min(points, points[::-1]))
        return sorted(out)

    assert texts_at(other, -1) == texts_at(fig, 1)
    assert strokes(other, -1) == strokes(fig, 1)
