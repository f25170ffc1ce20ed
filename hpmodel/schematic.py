"""The schematic of a hydro-pneumatic circuit: what ``hpmodel circuit draw FILE --out circuit.png`` shows.

:func:`figure` draws any :class:`~hpmodel.circuit.Circuit` as a section of its plane, not to scale, by
fixed rules, so that one circuit always gives one image and a mirrored circuit the mirror image
(lengths in drawing units, :data:`SCALE` inches each):

* **Struts** stand at their corners, the left ones (:data:`SIDES`) with their axes at x =
  -:attr:`Layout.strut_x`, the right ones at +: in the roll plane ``left`` and ``right`` side by side; in
  the full plane the front axle (``front_left``, ``front_right``) in a **band** above the rear axle
  (``rear_left``, ``rear_right``; :data:`BANDS`), as if seen from above with the front at the top, a
  clear :data:`BAND_GAP` between the names of the rear struts and the wheel eyes (and bars) of the front
  ones. Each is a cylinder hung from the body (eye at the top), its main piston and
  rod down to the wheel (eye at the bottom), chamber 1 above the main piston and the annulus 3 around
  the rod. A strut with gas has its floating piston with chamber 2 on its oil side and the gas 4
  behind it: in the hollow rod where the floating piston rides on the rod area (type I, ``A_FP = A_e``;
  a strut of its own areas with ``A_FP <= A_1 - A_3``), else in the head of the cylinder above
  chamber 1, behind a fixed plate (types II, IIa: ``A_FP = A_1``; section 2.2, Fig 2.1); a strut without
  gas (type ``ram``, or its own areas without a floating piston) a solid rod, chambers 1 and 3 only. Every
  chamber carries its node name (``left.1``), the strut its name, type and corner.
* **Ports**: each chamber has one on each side wall at the height of its label (chamber 2 in the rod:
  on the rod's wall, below the cylinder), inboard (towards x = 0) and outboard.
* **Branches between two chambers of one strut** (the orifices of its pistons and plate) run outboard
  as brackets, as a hydraulic schematic draws internal passages; the widest bracket outermost.
* **Every other branch** runs between the struts on orthogonal lines. Every junction, accumulator and
  branch from a strut on one side to one on the other (in the full plane: along an axle or across a
  diagonal) holds a **row** (a height of its own), ordered top down by the
  mean height of the ports it joins (a junction's or accumulator's neighbours: their mean, in turn),
  each row as near that height as the order and the pitch (more above an accumulator) allow (least
  squares; an upper band's anti-roll bars are rows pinned where they hang). A junction or accumulator
  sits on its row at the mean sideways position of its
  neighbours (a strut counting as the edge of the space between the struts); one joined only to a
  junction or accumulator with other branches hangs on a row above it (beside an accumulator). In the
  full plane two rows that want one height share it where each holds a node whose lines come from one
  side only (the left's and the right's) and they keep a pitch apart across. A
  line leaves a port inboard to a vertical **lane** of its own beside the strut and runs along its
  row; a branch between the front and the rear strut of one side runs down a lane alone, from port to
  port, never across the centre (a diagonal always crosses it). The lanes of each side are ordered to
  cross least (all orders up to :data:`EXHAUSTIVE_LANES` lanes); in the full plane two lanes of a side
  more than :data:`BAND_GAP` apart in height share an x (each band's lanes as the roll plane's). A
  branch between two junctions or accumulators runs down a
  vertical of its own from one of them (else nearest their middle) that passes no other node. Two
  branches share a line only next to a node they share (a manifold: drawn thin, a dot where they
  part); crossing lines do not join.
* **Symbols** by kind: an orifice is two arcs (crossed by a slanted arrow: a damping valve), a check valve a
  triangle against its seat pointing in its open direction (from -> to), a pipe a thick line (dashed: turbulent
  friction; with two hollow triangles tip to tip: a normally-open valve). Every branch
  has an open arrowhead in its direction of positive flow (``from`` -> ``to``) at the middle of the
  longest stretch of its line that no other line shares or crosses and no node covers, its symbol
  there and its name beside it, where it overlaps least what is drawn (first beside the mark: above a
  row, towards the centre from a lane, away from it from a bracket or a vertical in the centre).
* **Colours**: lines and oil by region (the hydraulically connected parts, one pressure at rest,
  :attr:`~hpmodel.circuit.Circuit.regions`), gas grey and dotted.
* **Accumulators**: a gas volume over oil on a massless piston, the oil port below, their name and
  gas volume (as the file gives it) above; **junctions** dots, their name below (else above, beside).
* **Links**: an anti-roll bar is a bar between the wheel eyes of its corners, below everything; in the
  full plane a bar of the front axle below the front wheel eyes, in the gap between the bands (no mark
  on it), and the arm of a front corner joined to a rear one down outboard of everything.
* **Legends** list the kinds of branch and link drawn, and the regions; the title holds the circuit's
  name and description.

Texts are placed by their estimated size (:func:`text_size`). Ties of every ordering are broken by the
order of the file.
"""

from __future__ import annotations

import itertools
import math
import textwrap
from dataclasses import dataclass, field

from matplotlib import lines, patches
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerBase

from hpmodel.circuit import STRUT_TYPES, Branch, Circuit, Strut

__all__ = [
    "ACCUMULATOR",
    "BAND_GAP",
    "BANDS",
    "CENTRE_WIDTH",
    "CYLINDER",
    "DPI",
    "EXHAUSTIVE_LANES",
    "figure",
    "FONT",
    "GAS",
    "gas_place",
    "HANG",
    "Label",
    "LANE_GAP",
    "LANE_PITCH",
    "Layout",
    "layout",
    "LEGEND",
    "LINE",
    "Mark",
    "METAL",
    "NECK",
    "REGION_COLOURS",
    "ROD",
    "Route",
    "ROW_PITCH",
    "SCALE",
    "Shape",
    "SHAPES",
    "SIDES",
    "text_size",
]

#: inches per drawing unit; the figure's resolution [dpi] (110 like hpmodel's other plots)
SCALE = 0.8
DPI = 110
#: the side of each corner (-1: left of the centre line)
SIDES = {"left": -1, "right": 1, "front_left": -1, "front_right": 1, "rear_left": -1, "rear_right": 1}
#: the band of each corner, bottom up: the roll plane's one; the full plane's rear axle, its front axle above it
BANDS = {"left": 0, "right": 0, "front_left": 1, "front_right": 1, "rear_left": 0, "rear_right": 0}
#: the least clear height between two bands (the wheel eyes and bars of the upper, the struts' names of the lower);
#: two lanes of one column farther apart than this share an x
BAND_GAP = 1.0
#: half widths of the cylinder and the rod; the lane nearest a strut and the spacing of lanes and brackets
CYLINDER = 0.95
ROD = 0.3
LANE_GAP = 0.35
LANE_PITCH = 0.45
#: the least width of the space between the struts' lanes; the spacing of rows, the rise of a hanging node
CENTRE_WIDTH = 3.4
ROW_PITCH = 0.6
HANG = 1.2
#: an accumulator's body (width, height) and the neck below it
ACCUMULATOR = (0.6, 0.8)
NECK = 0.12
#: lane orders tried exhaustively up to this many lanes at one strut (720 orders); beyond, the file's order
EXHAUSTIVE_LANES = 6
#: colours of the regions, in region order (cycled)
REGION_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf")
GAS = "#dfe3e8"
METAL = "#5f6670"
FONT = 7

_T_PISTON = 0.14  # thickness of the main piston, the floating piston and the plate
_ANNULUS = (CYLINDER + ROD) / 2
_EPS = 1e-9


# ---- the strut drawings ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Shape:
    """One strut drawing in its own frame: ``u`` outboard from the axis, ``y`` up from the cylinder's bottom.

    ``gas`` says where the floating piston lies: ``"rod"`` (in the hollow rod), ``"head"`` (above chamber
    1, behind the plate at ``plate``) or None (no gas). ``chambers`` maps each chamber to the (u, y) of
    its label; its ports are on the walls at that height (``port_u``)."""

    gas: str | None
    top: float
    piston: float
    rod_end: float
    chambers: dict
    floating: float | None = None
    plate: float | None = None
    gas_label: tuple | None = None

    def port_u(self, chamber: str) -> float:
        """Half width of the wall that holds ``chamber``'s ports (the rod's for chamber 2 in the rod)."""
        return ROD if self.gas == "rod" and chamber == "2" else CYLINDER


SHAPES = {
    "rod": Shape(
        "rod",
        top=3.0,
        piston=2.0,
        rod_end=-2.0,
        floating=-0.9,
        chambers={"1": (0.0, 2.53), "2": (0.0, -0.45), "3": (-_ANNULUS, 1.0)},
        gas_label=(0.0, -1.45),
    ),
    "head": Shape(
        "head",
        top=4.0,
        piston=1.2,
        rod_end=-1.0,
        floating=3.05,
        plate=2.25,
        chambers={"1": (0.0, 1.73), "2": (0.0, 2.65), "3": (-_ANNULUS, 0.56)},
        gas_label=(0.0, 3.55),
    ),
    None: Shape(None, top=3.0, piston=1.5, rod_end=-1.0, chambers={"1": (0.0, 2.28), "3": (-_ANNULUS, 0.72)}),
}


def gas_place(strut: Strut) -> str | None:
    """Where ``strut``'s floating piston lies: ``"rod"`` if it rides on the rod area (type I, or its own
    ``A_FP <= A_1 - A_3``), ``"head"`` if on the main piston area (types II, IIa, or larger), None without gas."""
    if not strut.has_gas:
        return None
    if strut.type is not None:
        return "rod" if STRUT_TYPES[strut.type] == "effective" else "head"
    s = dict(strut.settings)
    return "rod" if s["floating_piston_area"] <= s["main_piston_area"] - s["annular_area"] else "head"


# ---- the layout -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Route:
    """A branch's line: its points from its ``from`` node to its ``to`` node."""

    branch: Branch
    points: tuple[tuple[float, float], ...]

    @property
    def segments(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """The line's straight pieces, each a pair of points (pieces of no length dropped)."""
        return [(a, b) for a, b in zip(self.points, self.points[1:]) if _length(a, b) > _EPS]


@dataclass(frozen=True)
class Label:
    """A text the layout places: its anchor (x, y), rotation and alignment, as matplotlib takes them."""

    text: str
    x: float
    y: float
    rotation: float = 0.0
    ha: str = "center"
    va: str = "center"
    size: float = FONT

    @property
    def box(self) -> tuple[float, float, float, float]:
        """The (x0, x1, y0, y1) it covers, from :func:`text_size`."""
        width, height = text_size(self.text, self.size)
        if self.rotation:
            width, height = height, width
        x0 = {"left": self.x, "center": self.x - width / 2, "right": self.x - width}[self.ha]
        y0 = {"bottom": self.y, "center": self.y - height / 2, "top": self.y - height}[self.va]
        return x0, x0 + width, y0, y0 + height


@dataclass(frozen=True)
class Mark:
    """Where a branch's symbol and arrowhead go (a point of its line, the direction of flow there), and its name."""

    at: tuple[float, float]
    direction: tuple[float, float]
    label: Label | None = None


@dataclass(frozen=True)
class Layout:
    """Where everything of a circuit's schematic lies, in drawing units (module docstring)."""

    circuit: Circuit
    strut_x: float
    #: each chamber's ports: node name -> {"in": (x, y), "out": (x, y)}
    ports: dict
    #: each junction's and accumulator's point (an accumulator's oil port): node name -> (x, y)
    points: dict
    routes: tuple[Route, ...]
    #: each branch's mark, by branch name
    marks: dict
    #: each junction's name label, by junction name
    labels: dict
    #: where the lines of one node part (manifolds): (x, y, node name)
    tees: tuple
    #: each link's bar height
    bars: dict
    #: each corner's band's height over the bottom band's (0 in the roll plane), by corner
    lifts: dict = field(default_factory=dict)

    def side(self, strut: Strut) -> int:
        """The side of ``strut``'s corner: -1 left of the centre line, +1 right (:data:`SIDES`)."""
        return SIDES[strut.corner]

    def lift(self, strut: Strut) -> float:
        """The height of ``strut``'s frame over the bottom band's (its band, :data:`BANDS`)."""
        return self.lifts.get(strut.corner, 0.0)

    def shape(self, strut: Strut) -> Shape:
        """The drawing of ``strut`` in its own frame, by where its floating piston lies (:func:`gas_place`)."""
        return SHAPES[gas_place(strut)]

    def world(self, strut: Strut, u: float, y: float) -> tuple[float, float]:
        """The drawing's point of ``strut``'s local point (``u`` outboard from its axis, ``y`` up in its band)."""
        return self.side(strut) * (self.strut_x + u), y + self.lift(strut)

    def stretches(self, route: Route) -> list[tuple[list, bool]]:
        """``route``'s line in stretches (points, whether another branch's line lies on it: a manifold)."""
        out = []
        for seg in route.segments:
            spans = _shared_spans(seg, route, self.routes)
            cuts = sorted({0.0, _length(*seg), *(c for span in spans for c in span)})
            for lo, hi in zip(cuts, cuts[1:]):
                shared = any(a - _EPS <= (lo + hi) / 2 <= b + _EPS for a, b in spans)
                p, q = _at(seg, lo), _at(seg, hi)
                if out and out[-1][1] == shared and _length(out[-1][0][-1], p) < _EPS:
                    out[-1][0].append(q)
                else:
                    out.append(([p, q], shared))
        return out


@dataclass(frozen=True)
class _Row:
    """A height of the space between the struts: the line of a junction or accumulator (``owner``
    ``("node", name)``, standing on it: ``held``; hanging above it: ``hung``), of a branch from strut to
    strut (``("branch", name)``) or an upper band's anti-roll bar (``("link", name)``, pinned), and the height
    it wants."""

    owner: tuple[str, str]
    held: tuple[str, ...]
    hung: tuple[str, ...]
    wanted: float


def text_size(text: str, size: float = FONT) -> tuple[float, float]:
    """The estimated (width, height) of ``text`` at ``size`` points, in drawing units: 0.6 em a character
    (DejaVu Sans averages 0.45-0.56), 1.3 em a line."""
    em = size / 72 / SCALE
    return max(len(line) for line in text.split("\n")) * 0.6 * em, (text.count("\n") + 1) * 1.3 * em


def layout(circuit: Circuit) -> Layout:
    """Lay ``circuit`` out by the rules of the module docstring.

    Parameters
    ----------
    circuit : Circuit
        Any circuit, of the roll plane or the full plane.

    Returns
    -------
    Layout
        The positions of the struts, ports, junctions and accumulators, every branch's line and marks.
    """
    unknown = [c for c in circuit.corners if c not in SIDES]
    if unknown:
        raise ValueError(
            f"{circuit.source}: the schematic draws the corners {', '.join(SIDES)}; "
            f"this circuit's plane {circuit.plane} has {', '.join(unknown)}"
        )
    nodes = {n.name: n for n in circuit.nodes}
    struts = {s.name: s for s in circuit.struts}
    lifts = _lifts(circuit)
    banded = len({BANDS[c] for c in circuit.corners}) > 1

    def port_y(name):
        n = nodes[name]
        return SHAPES[gas_place(struts[n.strut])].chambers[n.chamber][1] + lifts[struts[n.strut].corner]

    def side(name):
        return SIDES[struts[nodes[name].strut].corner]

    def other(b, name):
        return b.downstream if b.upstream == name else b.upstream

    def column(b):
        """Whether ``b`` joins chambers of two struts on one side (front and rear): a lane of its own, no row."""
        up, down = nodes[b.upstream], nodes[b.downstream]
        return None not in (up.strut, down.strut) and up.strut != down.strut and side(up.name) == side(down.name)

    inner = [
        b
        for b in circuit.branches
        if nodes[b.upstream].strut is not None and nodes[b.upstream].strut == nodes[b.downstream].strut
    ]
    centre = [b for b in circuit.branches if b not in inner]
    free = [n.name for n in circuit.nodes if n.strut is None]
    reaches = {f: [b for b in centre if f in (b.upstream, b.downstream)] for f in free}
    hanging = {
        f: other(reaches[f][0], f)
        for f in free
        if len(reaches[f]) == 1 and len(reaches.get(other(reaches[f][0], f), ())) > 1
    }
    standing = [f for f in free if f not in hanging]
    hung = {f: tuple(h for h in free if hanging.get(h) == f) for f in standing}

    # the mean height and sideways position (-1 left strut, 1 right strut) of each standing node's neighbours
    chambers = [port_y(n.name) for n in circuit.nodes if n.strut is not None]
    height = {f: sum(chambers) / len(chambers) for f in standing}
    across = {f: 0.0 for f in standing}
    for _ in range(200):
        for f in standing:
            ends = [other(b, f) for b in reaches[f] if other(b, f) not in hanging]
            if ends:
                height[f] = sum(height[e] if e in height else port_y(e) for e in ends) / len(ends)
                across[f] = sum(across[e] if e in across else side(e) for e in ends) / len(ends)

    # rows, top down, at the heights nearest their wanted ones that keep order and pitch
    crossing = [b for b in centre if b.upstream not in reaches and b.downstream not in reaches and not column(b)]
    rows = [_Row(("node", f), (f,), hung[f], height[f]) for f in standing] + [
        _Row(("branch", b.name), (), (), (port_y(b.upstream) + port_y(b.downstream)) / 2) for b in crossing
    ]
    rows.sort(key=lambda row: -round(row.wanted, 9))  # stable: ties in the file's order
    size = {f: _node_box(circuit, nodes[f], (0.0, 0.0)) for f in free}  # (-w/2, w/2, bottom, top)
    spacing = {f: max((size[h][1] * 2 for h in hung[f]), default=0.0) + 0.3 for f in standing}
    reach = (CENTRE_WIDTH if rows else 0.5) / 2 + max(
        [(len(hung[f]) - 1) * spacing[f] / 2 for f in standing if hung[f]], default=0.0
    )

    def rise(names):  # how far the tallest of these nodes reaches above its point
        return max((size[f][3] for f in names), default=0.0)

    hang_rise = {f: HANG + rise((f,)) for f in standing}

    def place(f, y):
        """The points of the standing node ``f`` on its row at height ``y`` and of the nodes hung on it."""
        x = across[f] * max(0.0, reach - size[f][1] - 0.6)
        out = {f: (x, y)}
        for k, h in enumerate(hung[f]):
            # centred over a junction; beside an accumulator (towards the centre), clear of its body
            slot = k - (len(hung[f]) - 1) / 2 if nodes[f].kind == "junction" else -_outwards(x) * (k + 1)
            out[h] = (x + slot * spacing[f], y + hang_rise[f])
        return out

    def one_side(row):
        """The side whose chambers alone a node row's lines reach (besides the nodes hung on it), else None."""
        if row.owner[0] != "node":
            return None
        f = row.owner[1]
        ends = {side(e) if nodes[e].strut is not None else e for b in reaches[f] for e in [other(b, f)]}
        ends -= set(hung[f])
        return ends.pop() if len(ends) == 1 and ends <= set(SIDES.values()) else None

    def spread(row):
        """The x from and to which a node row's nodes reach."""
        xs = [x + size[n][k] for n, (x, _) in place(row.owner[1], 0.0).items() for k in (0, 1)]
        return min(xs), max(xs)

    # in a column of bands, the rows of two nodes each on its side's lines alone that want one height share it
    groups = []
    for row in rows:
        last = groups[-1] if groups else None
        if (
            banded
            and last is not None
            and len(last) == 1
            and round(last[0].wanted, 9) == round(row.wanted, 9)
            and {one_side(last[0]), one_side(row)} == set(SIDES.values())
        ):
            left, right = sorted((last[0], row), key=one_side)
            if spread(left)[1] + ROW_PITCH < spread(right)[0]:
                last.append(row)
                continue
        groups.append([row])
    # an upper band's bars, pinned below its wheel eyes, as rows that the others keep their pitch from (and names)
    pinned = _upper_bars(circuit, lifts)
    groups = sorted(
        groups + [[_Row(("link", k), (), (), y)] for k, y in pinned.items()], key=lambda g: -round(g[0].wanted, 9)
    )
    gaps = [
        max(ROW_PITCH + (rise(row.hung) + hang_rise[row.held[0]] if row.hung else rise(row.held)) for row in group)
        + (0.12 + text_size("x")[1] if k and groups[k - 1][0].owner[0] == "link" else 0.0)
        for k, group in enumerate(groups)
    ]
    weights = [1e6 if group[0].owner[0] == "link" else 1 for group in groups]
    heights = _stack([group[0].wanted for group in groups], gaps, weights)
    level = {row.owner: y for group, y in zip(groups, heights) for row in group}

    def row_of(b, end):
        """The height of the row that the branch ``b`` runs along from its chamber ``end``, and the row's owner."""
        far = other(b, end)
        owner = ("node", far) if far in reaches else ("branch", b.name)
        return level[owner], owner

    # lanes at each side's struts, ordered to cross least; in a column of bands, lanes far apart share an x
    lanes = {s: [] for s in SIDES.values()}
    for i, b in enumerate(centre):
        if column(b):
            legs = tuple((port_y(end), "wall", end) for end in (b.upstream, b.downstream))
            lanes[side(b.upstream)].append((i, b.upstream, legs))
            continue
        for end in (b.upstream, b.downstream):
            if nodes[end].strut is not None:
                level_y, owner = row_of(b, end)
                lanes[side(end)].append((i, end, ((port_y(end), "wall", end), (level_y, "row", owner))))
    lane_index = {}
    for mine in lanes.values():
        order = _lane_order(mine)
        for lane, k in zip(order, _lane_slots(order) if banded else range(len(order))):
            lane_index[(lane[0], lane[1])] = k
    count = max((k + 1 for k in lane_index.values()), default=0)
    strut_x = CYLINDER + LANE_GAP + max(count - 1, 0) * LANE_PITCH + 0.5 + reach
    inner_lane = strut_x - CYLINDER - LANE_GAP - max(count - 1, 0) * LANE_PITCH

    ports = {}
    for n in circuit.nodes:
        if n.strut is not None:
            shape, s = SHAPES[gas_place(struts[n.strut])], SIDES[struts[n.strut].corner]
            w, y = shape.port_u(n.chamber), port_y(n.name)
            ports[n.name] = {"in": (s * (strut_x - w), y), "out": (s * (strut_x + w), y)}
    placed = {f: place(f, level[("node", f)]) for f in standing}
    points = {f: placed[f][f] for f in standing}  # the standing nodes first, then those hung on them
    points.update({h: p for f in standing for h, p in placed[f].items() if h != f})
    boxes = {f: _node_box(circuit, nodes[f], points[f]) for f in free}

    routes = [
        _bracket(b, [x for x in inner if nodes[x.upstream].strut == nodes[b.upstream].strut], port_y, ports, strut_x)
        for b in inner
    ]
    verticals = []  # the centre's verticals between junctions and accumulators: (x, low, high)
    for i, b in enumerate(centre):
        ends = (b.upstream, b.downstream)
        if all(e in reaches for e in ends):
            a, z = points[b.upstream], points[b.downstream]
            if b.upstream in hanging:
                path = [a, (a[0], z[1]), z]
            elif b.downstream in hanging:
                path = [a, (z[0], a[1]), z]
            else:
                # clear of every other node, and of its own ends' accumulator bodies
                keep_out = [
                    box if f not in ends else (box[0], box[1], box[2] + NECK, box[3])
                    for f, box in boxes.items()
                    if f not in ends or nodes[f].kind == "accumulator"
                ]
                x = _free_vertical((a[0], z[0], (a[0] + z[0]) / 2), a[1], z[1], verticals, keep_out)
                path = [a, (x, a[1]), (x, z[1]), z]
            x = path[1][0] if b.upstream in hanging else path[-2][0]
            verticals.append((x, min(a[1], z[1]), max(a[1], z[1])))
        elif column(b):
            a, z = ports[b.upstream]["in"], ports[b.downstream]["in"]
            x = side(b.upstream) * (strut_x - CYLINDER - LANE_GAP - lane_index[(i, b.upstream)] * LANE_PITCH)
            path = [a, (x, a[1]), (x, z[1]), z]
        else:
            legs = []
            for end in ends:
                if end in reaches:
                    legs.append([points[end]])
                else:
                    x = side(end) * (strut_x - CYLINDER - LANE_GAP - lane_index[(i, end)] * LANE_PITCH)
                    legs.append([ports[end]["in"], (x, port_y(end)), (x, row_of(b, end)[0])])
            path = legs[0] + legs[1][::-1]
        routes.append(Route(b, tuple(path)))
    routes.sort(key=lambda r: circuit.branches.index(r.branch))
    node_points = list(points.values()) + [p for pp in ports.values() for p in pp.values()]
    # an upper band's bars (from wheel eye to wheel eye) and their names: no mark on them, no name over them
    pinned_boxes = [_thin(((-strut_x, y), (strut_x, y))) for y in pinned.values()]
    pinned_boxes += [Label(name, 0.0, y - 0.12, va="top").box for name, y in pinned.items()]
    marks = {r.branch.name: _mark(r, routes, [*boxes.values(), *pinned_boxes]) for r in routes}

    # names where they overlap least: the junctions' first, then the branches' in file order
    taken = [_strut_box(strut_x, s, lifts[s.corner]) for s in circuit.struts] + list(boxes.values()) + pinned_boxes
    taken += [_thin(seg) for r in routes for seg in r.segments]
    taken += [_symbol_box(marks[r.branch.name], r.branch.kind) for r in routes]
    labels = {}
    for f in free:
        if nodes[f].kind == "junction":
            (x, y), out = points[f], _outwards(points[f][0])
            labels[f] = _place(
                taken,
                [
                    Label(f, x, y - 0.12, va="top"),
                    Label(f, x, y + 0.12, va="bottom"),
                    Label(f, x + 0.12 * out, y, ha=_towards(out)),
                    Label(f, x - 0.12 * out, y, ha=_towards(-out)),
                ],
            )
    for r in routes:
        m = marks[r.branch.name]
        marks[r.branch.name] = Mark(m.at, m.direction, _place(taken, _label_spots(r.branch, m, strut_x, inner_lane)))
    # bars below everything; an upper band's own bars (of two corners of it) below its wheel eyes
    bottom = min(
        [SHAPES[gas_place(s)].rod_end - 0.36 + lifts[s.corner] for s in circuit.struts]
        + [b[2] for b in boxes.values()]
        + [p[1] for r in routes for p in r.points]
    )
    lowest = [lk.name for lk in circuit.links if lk.name not in pinned]
    bars = {
        lk.name: pinned[lk.name] if lk.name in pinned else bottom - 0.5 - 0.5 * lowest.index(lk.name)
        for lk in circuit.links
    }
    return Layout(
        circuit,
        strut_x,
        ports,
        points,
        tuple(routes),
        marks,
        labels,
        tuple(_tees(routes, node_points)),
        bars,
        lifts,
    )


def _band_extent(circuit: Circuit, band: int) -> tuple[float, float]:
    """The bottom and top, in their own frames, of the struts of ``band`` and their names (:func:`_strut_box`)."""
    boxes = [_strut_box(0.0, s) for s in circuit.struts if BANDS[s.corner] == band]
    return min(b[2] for b in boxes), max(b[3] for b in boxes)


def _upper_bars(circuit: Circuit, lifts: dict) -> dict[str, float]:
    """The heights of the bars of the bands above the bottom one (:func:`_link_band`), by link name: each band's
    half a unit apart below its struts' wheel eyes, in the file's order."""
    out, count = {}, {}
    for lk in circuit.links:
        band = _link_band(circuit, lk)
        if band is not None:
            count[band] = count.get(band, -1) + 1
            out[lk.name] = _band_extent(circuit, band)[0] + lifts[lk.corners[0]] - 0.5 - 0.5 * count[band]
    return out


def _link_band(circuit: Circuit, link) -> int | None:
    """The band above the bottom one whose wheel eyes ``link``'s bar hangs below (both its corners in it), else None
    (below everything)."""
    bands = {BANDS[c] for c in link.corners}
    return bands.pop() if len(bands) == 1 and min(BANDS[c] for c in circuit.corners) not in bands else None


def _lifts(circuit: Circuit) -> dict[str, float]:
    """Each corner's band's height over the bottom band's: each band above the one below by :data:`BAND_GAP`
    between the names of the struts below and the wheel eyes and bars (with their names) of the struts above."""
    bands = sorted({BANDS[c] for c in circuit.corners})
    lift = {bands[0]: 0.0}
    for lower, upper in zip(bands, bands[1:]):
        own = [lk for lk in circuit.links if _link_band(circuit, lk) == upper]
        drop = 0.5 * len(own) + 0.12 + max(text_size(lk.name)[1] for lk in own) if own else 0.0
        lift[upper] = lift[lower] + _band_extent(circuit, lower)[1] - _band_extent(circuit, upper)[0] + drop + BAND_GAP
    return {c: lift[BANDS[c]] for c in circuit.corners}


def _outwards(x: float) -> float:
    """The sideways direction away from the centre line at ``x`` (right on it)."""
    return math.copysign(1.0, x) if abs(x) > _EPS else 1.0


def _towards(sign: float) -> str:
    """The horizontal alignment of a text that stands to the ``sign`` side of its anchor."""
    return "left" if sign > 0 else "right"


def _label_spots(branch: Branch, mark: Mark, strut_x: float, inner_lane: float) -> list[Label]:
    """Where ``branch``'s name may go, best first: beside its mark (above a row; towards the centre from a
    lane, |x| from ``inner_lane`` to the strut's axis ``strut_x``; away from the centre line from a bracket
    or a vertical in the centre; then the other side), slid along its line by up to two steps (towards
    the centre first); beside a vertical written along it, then across it."""
    (x, y), dy = mark.at, mark.direction[1]
    gap = 0.15 if branch.kind == "pipe" else 0.24
    if abs(dy) < _EPS:
        slide = -_outwards(x)
        return [
            Label(branch.name, x + k * slide * 0.4, y + side * gap, va="bottom" if side > 0 else "top")
            for side in (1, -1)
            for k in (0, 1, -1, 2, -2)
        ]
    prefer = -_outwards(x) if inner_lane - _EPS < abs(x) < strut_x else _outwards(x)
    return [
        Label(branch.name, x + side * gap, y + k * 0.4, rotation, ha=_towards(side))
        for rotation in (90.0, 0.0)
        for side in (prefer, -prefer)
        for k in (0, 1, -1, 2, -2)
    ]


def _place(taken: list, spots: list[Label]) -> Label:
    """The first of ``spots`` that overlaps none of the boxes ``taken`` (else the one that overlaps least),
    added to ``taken``."""

    def overlap(label):
        x0, x1, y0, y1 = label.box
        area = sum(max(0.0, min(x1, b[1]) - max(x0, b[0])) * max(0.0, min(y1, b[3]) - max(y0, b[2])) for b in taken)
        return area if area > _EPS else 0.0

    best = spots[min(range(len(spots)), key=lambda i: (overlap(spots[i]), i))]
    taken.append(best.box)
    return best


def _strut_box(strut_x: float, strut: Strut, lift: float = 0.0) -> tuple[float, float, float, float]:
    """The box a strut's drawing and its name cover, its frame ``lift`` up."""
    shape, x = SHAPES[gas_place(strut)], SIDES[strut.corner] * strut_x
    top = shape.top + 0.5 + 2 * text_size("x", FONT + 1)[1]
    return x - CYLINDER, x + CYLINDER, shape.rod_end - 0.36 + lift, top + lift


def _thin(seg) -> tuple[float, float, float, float]:
    """The box of a line segment, 0.08 thick."""
    (ax, ay), (bx, by) = seg
    return min(ax, bx) - 0.04, max(ax, bx) + 0.04, min(ay, by) - 0.04, max(ay, by) + 0.04


def _symbol_box(mark: Mark, kind: str) -> tuple[float, float, float, float]:
    """The box of a branch's symbol and arrowhead at ``mark``."""
    (x, y), (dx, dy) = mark.at, mark.direction
    along, across = (0.12, 0.1) if kind == "pipe" else (0.45, 0.2)
    cx, cy = (x + dx * 0.15, y + dy * 0.15) if kind != "pipe" else (x, y)
    hx, hy = abs(dx) * along + abs(dy) * across, abs(dy) * along + abs(dx) * across
    return cx - hx, cx + hx, cy - hy, cy + hy


def _node_box(circuit: Circuit, node, at) -> tuple[float, float, float, float]:
    """The box (x0, x1, y0, y1) that a junction's dot or an accumulator (neck, body, name and gas above) at
    ``at`` covers."""
    x, y = at
    if node.kind == "junction":
        return x - 0.1, x + 0.1, y - 0.1, y + 0.1
    label = f"{node.name}\n{_accumulator_text(circuit, node.name)}"
    w, h = text_size(label)
    w = max(ACCUMULATOR[0], w) / 2
    return x - w - 0.05, x + w + 0.05, y, y + NECK + ACCUMULATOR[1] + 0.06 + h


def _stack(wanted: list[float], gaps: list[float], weights: list[float] | None = None) -> list[float]:
    """Heights ``y`` nearest ``wanted`` in least squares (each of ``weights``, default 1) with ``y[i] <= y[i-1] -
    gaps[i]`` (the rows top down): with ``z = y + cumsum(gaps)`` the pool-adjacent-violators fit of a
    non-increasing sequence."""
    offsets = list(itertools.accumulate(gaps))
    blocks = []  # [weighted sum of targets, sum of weights, count]
    for w, g, weight in zip(wanted, offsets, weights or [1] * len(wanted)):
        blocks.append([weight * (w + g), weight, 1])
        while len(blocks) > 1 and blocks[-1][0] / blocks[-1][1] > blocks[-2][0] / blocks[-2][1]:
            total, mass, n = blocks.pop()
            blocks[-1][0] += total
            blocks[-1][1] += mass
            blocks[-1][2] += n
    z = [t / m for t, m, n in blocks for _ in range(n)]
    return [zi - g for zi, g in zip(z, offsets)]


def _bracket(b: Branch, mine: list, port_y, ports, strut_x: float) -> Route:
    """The outboard bracket of ``b``, one of the branches ``mine`` between the chambers of one strut: the
    brackets nested by span, the widest outermost."""
    k = sorted(mine, key=lambda x: (round(abs(port_y(x.upstream) - port_y(x.downstream)), 9), mine.index(x))).index(b)
    a, z = ports[b.upstream]["out"], ports[b.downstream]["out"]
    x = math.copysign(strut_x + CYLINDER + LANE_GAP + k * LANE_PITCH, a[0])
    return Route(b, (a, (x, a[1]), (x, z[1]), z))


def _lane_order(lanes: list) -> list:
    """``lanes`` (branch index, port node, legs) from the wall outwards, in the order that crosses least. Each leg
    (height, ``"wall"`` or ``"row"``, its node or row owner) is a line from the lane to a port on the wall (a
    lane between two struts of one side has two) or out to a row: a line to the wall crosses the lanes nearer
    the wall whose span holds its height, a row crosses the lanes farther out whose span holds it; a line lying
    on another node's line counts 100 crossings. Ties: the first order in the file's order."""

    def cost(order):
        total = 0
        for i, near in enumerate(order):
            lo_n, hi_n = _span(near)
            nodes_n = {who for _, kind, who in near[2] if kind == "wall"}
            for far in order[i + 1 :]:
                lo_f, hi_f = _span(far)
                for y, kind, who in far[2]:
                    if kind == "wall" and who not in nodes_n:
                        total += lo_n + _EPS < y < hi_n - _EPS
                        total += 100 * sum(abs(y - yn) < _EPS for yn, kind_n, who_n in near[2] if who_n != who)
                owners_f = {who for _, kind, who in far[2] if kind == "row"}
                for y, kind, who in near[2]:
                    if kind == "row" and who not in owners_f:
                        total += lo_f + _EPS < y < hi_f - _EPS
        return total

    lanes = sorted(lanes, key=lambda lane: lane[:2])
    if len(lanes) > EXHAUSTIVE_LANES:
        return lanes
    return list(min(itertools.permutations(lanes), key=cost))


def _span(lane) -> tuple[float, float]:
    """The lowest and highest of a lane's legs (:func:`_lane_order`)."""
    ys = [y for y, _, _ in lane[2]]
    return min(ys), max(ys)


def _lane_slots(order: list) -> list[int]:
    """The slot of each of the lanes ``order`` (from the wall outwards, :func:`_lane_order`) in a column of bands:
    the next beyond each lane before it whose span comes within :data:`BAND_GAP` of its own, so that lanes beside
    different struts share an x and every pair that may cross keeps its order."""
    slots = []
    for k, lane in enumerate(order):
        lo, hi = _span(lane)
        near = [
            slots[j] for j, o in enumerate(order[:k]) if _span(o)[0] < hi + BAND_GAP and _span(o)[1] > lo - BAND_GAP
        ]
        slots.append(max(near, default=-1) + 1)
    return slots


def _free_vertical(candidates, y0, y1, verticals, keep_out) -> float:
    """The x of a vertical between two standing junctions or accumulators: the first of ``candidates``
    (their x, then the middle), then the middle a lane's pitch to either side step by step, that neither
    lies within half a pitch of another vertical nor passes a box of ``keep_out``."""
    low, high = min(y0, y1), max(y0, y1)
    steps = itertools.chain(candidates, (candidates[-1] + k * s * LANE_PITCH for k in range(1, 40) for s in (1, -1)))
    for c in steps:
        lies = any(
            abs(c - vx) < LANE_PITCH / 2 and vlo < high - _EPS and vhi > low + _EPS for vx, vlo, vhi in verticals
        )
        passes = any(x0 < c < x1 and b0 < high and b1 > low for x0, x1, b0, b1 in keep_out)
        if not (lies or passes):
            return c
    return candidates[-1]


def _length(a, b) -> float:
    return math.hypot(b[0] - a[0], b[1] - a[1])


def _along(seg, p) -> float:
    """The position of ``p`` along the axis-parallel segment ``seg``, measured from its first point."""
    a = seg[0]
    return abs(p[0] - a[0]) + abs(p[1] - a[1])


def _horizontal(seg) -> bool:
    return abs(seg[0][1] - seg[1][1]) < _EPS


def _shared(seg, other) -> tuple[float, float] | None:
    """The stretch of ``seg`` (positions along it) that the axis-parallel segment ``other`` lies on."""
    if _horizontal(seg) != _horizontal(other):
        return None
    axis = 0 if _horizontal(seg) else 1
    if abs(seg[0][1 - axis] - other[0][1 - axis]) > _EPS:
        return None
    lo = max(min(seg[0][axis], seg[1][axis]), min(other[0][axis], other[1][axis]))
    hi = min(max(seg[0][axis], seg[1][axis]), max(other[0][axis], other[1][axis]))
    if hi - lo < _EPS:
        return None
    ends = sorted((abs(lo - seg[0][axis]), abs(hi - seg[0][axis])))
    return ends[0], ends[1]


def _crossing(seg, other) -> float | None:
    """Where the perpendicular ``other`` meets ``seg`` (position along ``seg``), None if it does not."""
    if _horizontal(seg) == _horizontal(other):
        return None
    h, v = (seg, other) if _horizontal(seg) else (other, seg)
    x, y = v[0][0], h[0][1]
    if (
        min(h[0][0], h[1][0]) - _EPS <= x <= max(h[0][0], h[1][0]) + _EPS
        and min(v[0][1], v[1][1]) - _EPS <= y <= max(v[0][1], v[1][1]) + _EPS
    ):
        return _along(seg, (x, y))
    return None


def _mark(route: Route, routes, boxes) -> Mark:
    """The middle of the longest stretch of ``route`` that no other line shares or crosses and that
    passes no junction's or accumulator's box."""
    best = None
    for seg in route.segments:
        length = _length(*seg)
        blocked = _shared_spans(seg, route, routes) + [s for box in boxes if (s := _inside(seg, box))]
        cuts = (
            [0.0, length]
            + [
                c
                for other in routes
                if other is not route
                for o in other.segments
                if (c := _crossing(seg, o)) is not None
            ]
            + [c for s in blocked for c in s]
        )
        cuts = sorted(c for c in cuts if -_EPS <= c <= length + _EPS)
        for lo, hi in zip(cuts, cuts[1:]):
            mid = (lo + hi) / 2
            if hi - lo > _EPS and not any(a - _EPS <= mid <= b + _EPS for a, b in blocked):
                if best is None or hi - lo > best[0] + _EPS:
                    best = (hi - lo, seg, mid)
    if best is None:  # every stretch shared: the middle of the longest segment
        seg = max(route.segments, key=lambda s: _length(*s))
        best = (_length(*seg), seg, _length(*seg) / 2)
    _, seg, mid = best
    return Mark(_at(seg, mid), _unit(seg))


def _unit(seg) -> tuple[float, float]:
    """The direction of ``seg``, from its first point to its second."""
    (a, b), length = seg, _length(*seg)
    return (b[0] - a[0]) / length, (b[1] - a[1]) / length


def _at(seg, t: float) -> tuple[float, float]:
    """The point ``t`` along ``seg`` from its first point."""
    (x, y), (dx, dy) = seg[0], _unit(seg)
    return x + dx * t, y + dy * t


def _shared_spans(seg, route: Route, routes) -> list[tuple[float, float]]:
    """The stretches of ``seg``, a segment of ``route``, that another branch's line lies on."""
    return [s for other in routes if other is not route for o in other.segments if (s := _shared(seg, o))]


def _inside(seg, box) -> tuple[float, float] | None:
    """The stretch of ``seg`` (positions along it) inside ``box`` (x0, x1, y0, y1)."""
    (ax, ay), (bx, by) = seg
    x0, x1, y0, y1 = box
    lo_x, hi_x = max(min(ax, bx), x0), min(max(ax, bx), x1)
    lo_y, hi_y = max(min(ay, by), y0), min(max(ay, by), y1)
    if lo_x > hi_x + _EPS or lo_y > hi_y + _EPS:
        return None
    ends = sorted(_along(seg, p) for p in ((lo_x, lo_y), (hi_x, hi_y)))
    return (ends[0], ends[1]) if ends[1] - ends[0] > _EPS else None


def _tees(routes, node_points) -> list:
    """Where the lines of two branches that lie on each other part, away from a node's own point:
    (x, y, the node whose line it is)."""
    out = []
    for r, q in itertools.combinations(routes, 2):
        for seg in r.segments:
            for o in q.segments:
                for t in _shared(seg, o) or ():
                    p = (*(round(v, 9) for v in _at(seg, t)), r.branch.upstream)
                    if not any(_length(p[:2], n) < 1e-6 for n in node_points) and p not in out:
                        out.append(p)
    return out


# ---- drawing --------------------------------------------------------------------------------------
def _frame(at, direction, scale):
    """A map from symbol coordinates (along ``direction``, across it) to the drawing's, around ``at``."""
    (cx, cy), (dx, dy) = at, direction

    def to(a, b):
        return cx + scale * (a * dx - b * dy), cy + scale * (a * dy + b * dx)

    return to


def _symbol(kind: str, at, direction, scale, transform, colour) -> list:
    """The artists of a branch kind's symbol at ``at`` pointing along ``direction`` (unit), in ``transform``:
    an orifice two arcs pinching the line, a damping valve the same crossed by the slanted arrow of a variable
    restriction, a check valve a triangle against its seat (open along ``direction``), a normally-open valve two
    hollow triangles tip to tip (a valve drawn open); a pipe none."""
    to = _frame(at, direction, scale)
    if kind in ("orifice", "damping_valve"):
        arc = [(0.16 * t / 4, 0.17 - 0.08 * (1 - (t / 4) ** 2)) for t in range(-4, 5)]
        out = [
            lines.Line2D(
                *zip(*[to(a, s * b) for a, b in arc]), color=colour, lw=1.3, transform=transform, solid_capstyle="round"
            )
            for s in (1, -1)
        ]
        if kind == "damping_valve":
            out += [
                lines.Line2D(*zip(to(-0.16, -0.2), to(0.16, 0.2)), color=colour, lw=1.1, transform=transform),
                lines.Line2D(
                    *zip(to(0.07, 0.2), to(0.16, 0.2), to(0.16, 0.09)), color=colour, lw=1.1, transform=transform
                ),
            ]
        return out
    if kind == "normally_open_valve":
        return [
            patches.Polygon(
                [to(0.0, 0.0), to(side * 0.17, 0.12), to(side * 0.17, -0.12)],
                closed=True,
                fc="white",
                ec=colour,
                lw=1.2,
                transform=transform,
            )
            for side in (1, -1)
        ]
    if kind == "check_valve":
        return [
            patches.Polygon(
                [to(-0.14, 0.13), to(-0.14, -0.13), to(0.11, 0.0)],
                closed=True,
                fc=colour,
                ec=colour,
                lw=0.8,
                transform=transform,
            ),
            lines.Line2D(*zip(to(0.13, 0.15), to(0.13, -0.15)), color=colour, lw=1.6, transform=transform),
        ]
    return []


def _arrowhead(at, direction, scale, transform, colour) -> lines.Line2D:
    """An open arrowhead (the direction of positive flow) at ``at`` along ``direction``."""
    to = _frame(at, direction, scale)
    return lines.Line2D(
        *zip(to(-0.07, 0.08), to(0.03, 0.0), to(-0.07, -0.08)),
        color=colour,
        lw=1.2,
        transform=transform,
        solid_joinstyle="miter",
    )


#: how each kind of branch is drawn: line width and dash pattern, and its legend entry
LINE = {
    "orifice": (1.2, "-"),
    "check_valve": (1.2, "-"),
    ("pipe", "laminar"): (2.8, "-"),
    ("pipe", "turbulent"): (2.8, (0, (3, 1.5))),
    "damping_valve": (1.2, "-"),
    "normally_open_valve": (2.8, "-"),
}
LEGEND = {
    "orifice": "orifice",
    "check_valve": "check valve (open from -> to)",
    ("pipe", "laminar"): "pipe, laminar",
    ("pipe", "turbulent"): "pipe, turbulent friction",
    "damping_valve": "damping valve (eq 3.6)",
    "normally_open_valve": "pipe with a normally-open valve",
    "anti_roll_bar": "anti-roll bar",
}


def _style(branch: Branch):
    """The key of ``branch``'s drawing in :data:`LINE` and :data:`LEGEND`."""
    return ("pipe", branch.friction) if branch.kind == "pipe" else branch.kind


@dataclass(frozen=True)
class _Entry:
    """A legend entry: a kind of branch or link (a key of :data:`LEGEND`)."""

    style: object


class _EntryHandler(HandlerBase):
    """Draws a :class:`_Entry` in the legend as in the schematic: its line, symbol and arrowhead."""

    def create_artists(self, legend, handle, xdescent, ydescent, width, height, fontsize, trans):
        y = height / 2 - ydescent
        if handle.style == "anti_roll_bar":
            return [lines.Line2D([-xdescent, width - xdescent], [y, y], color=METAL, lw=3.0, transform=trans)]
        kind = handle.style[0] if isinstance(handle.style, tuple) else handle.style
        lw, dash = LINE[handle.style]
        scale, symbol = height * 3.5, kind != "pipe"  # the symbol at 2/5, its arrowhead at 4/5
        return (
            [lines.Line2D([-xdescent, width - xdescent], [y, y], color="k", lw=lw, ls=dash, transform=trans)]
            + _symbol(kind, (0.4 * width - xdescent, y), (1.0, 0.0), scale, trans, "k")
            + [_arrowhead(((0.8 if symbol else 0.5) * width - xdescent, y), (1.0, 0.0), scale, trans, "k")]
        )


class _Sheet:
    """The axes being drawn on, and the extent of what is on them (texts by :func:`text_size`)."""

    def __init__(self, ax):
        self.ax = ax
        self.xs, self.ys = [], []

    def cover(self, *pts):
        for x, y in pts:
            self.xs.append(x)
            self.ys.append(y)

    def line(self, xs, ys, **kw):
        self.cover(*zip(xs, ys))
        return self.ax.add_line(lines.Line2D(xs, ys, **kw))

    def patch(self, patch, corners):
        self.cover(*corners)
        return self.ax.add_patch(patch)

    def rect(self, x0, x1, y0, y1, **kw):
        lo, hi = min(x0, x1), max(x0, x1)
        return self.patch(patches.Rectangle((lo, y0), hi - lo, y1 - y0, **kw), [(lo, y0), (hi, y1)])

    def dot(self, at, radius, colour, **kw):
        x, y = at
        return self.patch(
            patches.Circle(at, radius, fc=colour, ec=kw.pop("ec", colour), zorder=5, **kw),
            [(x - radius, y - radius), (x + radius, y + radius)],
        )

    def label(self, label: Label, **kw):
        """``label``, with matplotlib's text properties ``kw``."""
        x0, x1, y0, y1 = label.box
        self.cover((x0, y0), (x1, y1))
        return self.ax.text(
            label.x,
            label.y,
            label.text,
            fontsize=label.size,
            rotation=label.rotation,
            ha=label.ha,
            va=label.va,
            zorder=6,
            **kw,
        )

    def text(self, x, y, s, size=FONT, va="center", **kw):
        """``s`` at (x, y), centred across."""
        return self.label(Label(s, x, y, va=va, size=size), **kw)


def _tint(colour: str, alpha: float = 0.2) -> tuple:
    """``colour`` blended with white (the oil of its region)."""
    r, g, b = (int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5))
    return tuple(1 - alpha * (1 - c) for c in (r, g, b))


def _gas(sheet: _Sheet, x0, x1, y0, y1) -> None:
    sheet.rect(x0, x1, y0, y1, fc=GAS, ec="#9aa3ad", hatch="..", lw=0, zorder=1)


def _draw_strut(sheet: _Sheet, lay: Layout, strut: Strut, colours: dict) -> None:
    """``strut`` at its corner (module docstring): chambers filled with their region's oil, the gas dotted."""
    s, t = lay.shape(strut), _T_PISTON / 2

    def rect(u0, u1, y0, y1, **kw):
        (x0, b0), (x1, b1) = lay.world(strut, u0, y0), lay.world(strut, u1, y1)
        return sheet.rect(x0, x1, b0, b1, **kw)

    def oil(chamber, u0, u1, y0, y1):
        rect(u0, u1, y0, y1, fc=_tint(colours[f"{strut.name}.{chamber}"]), ec="none", zorder=1)

    def gas(u0, u1, y0, y1):
        (x0, b0), (x1, b1) = lay.world(strut, u0, y0), lay.world(strut, u1, y1)
        _gas(sheet, x0, x1, b0, b1)

    def solid(u0, u1, y0, y1):
        rect(u0, u1, y0, y1, fc=METAL, ec="k", lw=0.6, zorder=2)

    for u0, u1 in ((-CYLINDER, -ROD), (ROD, CYLINDER)):
        oil("3", u0, u1, 0.0, s.piston - t)
    if s.gas == "head":
        oil("1", -CYLINDER, CYLINDER, s.piston + t, s.plate - t)
        oil("2", -CYLINDER, CYLINDER, s.plate + t, s.floating - t)
        gas(-CYLINDER, CYLINDER, s.floating + t, s.top)
        rect(-CYLINDER, CYLINDER, s.plate - t, s.plate + t, fc="#c8ccd2", ec="k", hatch="////", lw=0.6, zorder=2)
        solid(-CYLINDER, CYLINDER, s.floating - t, s.floating + t)
    else:
        oil("1", -CYLINDER, CYLINDER, s.piston + t, s.top)
    if s.gas == "rod":
        oil("2", -ROD, ROD, s.floating + t, s.piston - t)
        gas(-ROD, ROD, s.rod_end, s.floating - t)
        rect(-ROD, ROD, s.rod_end, s.piston, fc="none", ec="k", lw=1.3, zorder=2)
        solid(-ROD, ROD, s.floating - t, s.floating + t)
    else:
        solid(-ROD, ROD, s.rod_end, s.piston)
    solid(-CYLINDER, CYLINDER, s.piston - t, s.piston + t)
    rect(-CYLINDER, CYLINDER, 0.0, s.top, fc="none", ec="k", lw=1.6, zorder=2)
    x, lift = lay.world(strut, 0.0, 0.0)
    for y, sign in ((s.top + lift, 1), (s.rod_end + lift, -1)):  # the eyes: body above, wheel below
        sheet.line([x, x], [y, y + sign * 0.2], color="k", lw=1.3, zorder=2)
        sheet.patch(
            patches.Circle((x, y + sign * 0.28), 0.08, fc="w", ec="k", lw=1.3, zorder=2),
            [(x - 0.08, y + sign * 0.36), (x + 0.08, y + sign * 0.2)],
        )
    for chamber, (u, y) in s.chambers.items():
        sheet.text(*lay.world(strut, u, y), f"{strut.name}.{chamber}")
    if s.gas_label:
        sheet.text(*lay.world(strut, *s.gas_label), "gas", color="#4a525c", style="italic")
    what = f"type {strut.type}" if strut.type else "own areas"
    sheet.text(
        *lay.world(strut, 0.0, s.top + 0.5),
        f"{strut.name}\n{what}, {strut.corner} corner",
        size=FONT + 1,
        va="bottom",
        weight="bold",
    )


def _number(value: float) -> str:
    """``value`` in three significant digits, ``1.5e-3`` rather than ``0.0015``."""
    mantissa, exponent = f"{value:.2e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    return mantissa if int(exponent) == 0 else f"{mantissa}e{int(exponent)}"


def _accumulator_text(circuit: Circuit, name: str) -> str:
    """An accumulator's gas volume as its file sets it: static, or at its charge pressure."""
    s = dict(next(a for a in circuit.accumulators if a.name == name).settings)
    if "gas_volume" in s:
        return f"gas {_number(s['gas_volume'])} m³"
    return f"gas {_number(s['charge_volume'])} m³\nat {_number(s['charge_pressure'] / 1e6)} MPa"


def _draw_node(sheet: _Sheet, lay: Layout, name: str, colour: str) -> None:
    """A junction (a dot, its name below) or an accumulator (gas over oil on a piston, name and gas above)."""
    x, y = lay.points[name]
    if lay.circuit.node(name).kind == "junction":
        sheet.dot((x, y), 0.07, colour)
        sheet.label(lay.labels[name])
        return
    (w, h), base = ACCUMULATOR, y + NECK
    sheet.line([x, x], [y, base], color=colour, lw=1.2, zorder=3)
    sheet.rect(x - w / 2, x + w / 2, base, base + h / 2, fc=_tint(colour), ec="none", zorder=1)
    _gas(sheet, x - w / 2, x + w / 2, base + h / 2, base + h)
    sheet.patch(
        patches.FancyBboxPatch(
            (x - w / 2, base), w, h, boxstyle="round,pad=0,rounding_size=0.12", fc="none", ec="k", lw=1.4, zorder=2
        ),
        [],
    )
    sheet.line([x - w / 2, x + w / 2], [base + h / 2] * 2, color=METAL, lw=2.5, zorder=2)
    gas = _accumulator_text(lay.circuit, name)
    sheet.text(x, base + h + 0.04, gas, va="bottom")
    sheet.text(x, base + h + 0.06 + text_size(gas)[1], name, va="bottom", weight="bold")


def _draw_route(sheet: _Sheet, lay: Layout, route: Route, colour: str) -> None:
    """A branch's line by kind, with its symbol, arrowhead of positive flow and name at its mark."""
    b, mark = route.branch, lay.marks[route.branch.name]
    lw, dash = LINE[_style(b)]
    for points, shared in lay.stretches(route):  # a manifold thin, the branch's own line by kind
        sheet.line(
            *zip(*points),
            color=colour,
            lw=LINE["orifice"][0] if shared else lw,
            ls="-" if shared else dash,
            zorder=3,
            solid_joinstyle="miter",
            dash_joinstyle="miter",
        )
    for art in _symbol(b.kind, mark.at, mark.direction, 1.0, sheet.ax.transData, colour):
        art.set_zorder(4)
        sheet.ax.add_artist(art)
    (x, y), (dx, dy) = mark.at, mark.direction
    ahead = 0.0 if b.kind == "pipe" else 0.33  # beyond the symbol
    sheet.ax.add_artist(_arrowhead((x + ahead * dx, y + ahead * dy), mark.direction, 1.0, sheet.ax.transData, colour))
    sheet.label(mark.label, color=colour)


def _draw_link(sheet: _Sheet, lay: Layout, link) -> None:
    """An anti-roll bar: arms down from its corners' wheel eyes to a bar between them, its name below; the arm of
    a corner in a band above the other's runs down outboard of everything (past the struts below)."""
    y = lay.bars[link.name]
    struts = [lay.circuit.strut(c) for c in link.corners]
    low = min(lay.lift(s) for s in struts)
    wide = max([abs(x) for r in lay.routes for x, _ in r.points] + [lay.strut_x + CYLINDER]) + LANE_PITCH
    xs = []
    for s in struts:
        x, eye = lay.world(s, 0.0, lay.shape(s).rod_end - 0.36)
        path = [(x, eye), (x, y)]
        if lay.lift(s) > low + _EPS:
            out = math.copysign(wide, x)
            path = [(x, eye), (x, eye - 0.25), (out, eye - 0.25), (out, y)]
        sheet.line(*zip(*path), color=METAL, lw=1.5, zorder=2)
        xs.append(path[-1][0])
    sheet.line(xs, [y, y], color=METAL, lw=3.0, zorder=2, solid_capstyle="round")
    sheet.text(sum(xs) / 2, y - 0.12, link.name, va="top", color=METAL)


def figure(circuit: Circuit) -> Figure:
    """The schematic of ``circuit`` (the layout rules: module docstring), for a user to see what the file says.

    Parameters
    ----------
    circuit : Circuit
        Any circuit, of the roll or the full plane (:func:`hpmodel.circuit.load`).

    Returns
    -------
    matplotlib.figure.Figure
        A figure on its own Agg canvas, unknown to pyplot (nothing to close), sized to what it shows
        (:data:`SCALE` inches a drawing unit); ``fig.savefig(path, dpi=DPI)`` writes it.
    """
    lay = layout(circuit)
    regions = circuit.regions
    palette = [REGION_COLOURS[i % len(REGION_COLOURS)] for i in range(len(regions))]
    colours = {name: palette[i] for i, r in enumerate(regions) for name in r.nodes}
    fig = Figure(dpi=DPI)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    sheet = _Sheet(ax)
    for s in circuit.ordered_struts:
        _draw_strut(sheet, lay, s, colours)
    for r in lay.routes:
        _draw_route(sheet, lay, r, colours[r.branch.upstream])
    ends = {p for r in lay.routes for p in (r.points[0], r.points[-1])}
    for name, pp in lay.ports.items():
        for p in pp.values():
            if p in ends:
                sheet.dot(p, 0.05, colours[name], ec="k", lw=0.5)
    for x, y, name in lay.tees:
        sheet.dot((x, y), 0.06, colours[name])
    for name in lay.points:
        _draw_node(sheet, lay, name, colours[name])
    for link in circuit.links:
        _draw_link(sheet, lay, link)

    # the figure sized to what is drawn; the title above, the legends below
    pad = 0.25
    x0, x1, y0, y1 = min(sheet.xs) - pad, max(sheet.xs) + pad, min(sheet.ys) - pad, max(sheet.ys) + pad
    width, height = (x1 - x0) * SCALE, (y1 - y0) * SCALE
    title = "\n".join(
        textwrap.wrap(
            f"{circuit.name}: {circuit.description}" if circuit.description else circuit.name, width=int(width * 11)
        )
    )
    styles = sorted({_style(b) for b in circuit.branches} | {lk.kind for lk in circuit.links}, key=list(LEGEND).index)
    region_labels = ["\n".join(textwrap.wrap(f"{r.name}: {', '.join(r.nodes)}", 48)) for r in regions]
    rows = max(len(styles), sum(label.count("\n") + 1 for label in region_labels))
    top, bottom = 0.3 + 0.2 * (title.count("\n") + 1), 0.45 + 0.2 * rows
    total = height + top + bottom
    fig.set_size_inches(width, total)
    ax.set_position((0, bottom / total, 1, height / total))
    ax.set(xlim=(x0, x1), ylim=(y0, y1), aspect="equal")
    fig.suptitle(title, fontsize=FONT + 3, y=1 - 0.12 / total, va="top")
    legend = dict(fontsize=FONT + 1, title_fontsize=FONT + 1, frameon=False, alignment="left")
    fig.legend(
        [_Entry(k) for k in styles],
        [LEGEND[k] for k in styles],
        handler_map={_Entry: _EntryHandler()},
        loc="lower left",
        bbox_to_anchor=(0.02, 0.02),
        handlelength=4.5,
        title="drawn (arrowhead: positive flow, from -> to)",
        **legend,
    )
    fig.legend(
        [patches.Patch(fc=_tint(c, 0.45), ec=c) for c in palette],
        region_labels,
        loc="lower right",
        bbox_to_anchor=(0.98, 0.02),
        title="regions (one pressure at rest)",
        **legend,
    )
    return fig
