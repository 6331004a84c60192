"""Wall passes: tracks along a forbidden zone where the meander's tracks must stop short.

A vehicle with a turn radius cannot fly a track right up to a hole and turn there, so a
meander pulls a track end at a hole back by the turn radius plus a clearance
(``compiler.coverage.meander``). The ground between that end and the hole — a band one
turn radius deep along every side of the hole that tracks run into — would be seen only
by the turns, which survey practice does not count. A *wall pass* covers it: a track
that follows the hole's outline half a swath out (``hole.buffer(w / 2)``), over the part
of the outline that has such gaps beside it, with its corners rounded to the turn radius
where that stays clear of every zone. The ordering treats each pass as one more piece to
fly (either way round), so the passes are joined where they cost least.

``wall_passes(area, gaps, router)`` returns the passes as polylines in the frame the gaps
are in; ``pass_variants(points)`` the two ways to fly one. This module must not lay
tracks, order pieces or know the IR.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import shapely
from shapely.geometry import LineString

from compiler.coverage.geometry import TRACK, Area, Path, Variant, lines_of, union
from compiler.coverage.routing import Router
from compiler.coverage.turns import Point, fillet, heading_of, polyline_length

# A gap smaller than this (× spacing²) is left to the turns.
MIN_GAP = 0.002
# Stretches of outline shorter than this (× spacing) get no pass.
MIN_WALL = 0.05
TOUCH = 1e-3  # metres: a gap touches the outline within this
EXTRA = 0.5  # metres a pass reaches past the last gap, for rounding


def wall_passes(area: Area, gaps: Sequence[Any], router: Router) -> list[tuple[Point, ...]]:
    """Passes along the holes of ``area`` covering ``gaps`` (polygons beside the holes, in
    the frame where tracks run along +x): the stretch of each hole's outline the gaps
    touch, offset half a swath outwards, each end carried on along its tangent as far as
    a gap's pulled-back corner can reach past it."""
    w = area.spacing
    pieces = [g for g in gaps if g is not None and not g.is_empty and g.area > MIN_GAP * w * w]
    if not pieces or not area.holes:
        return []
    need = union(pieces).buffer(TOUCH)  # the gaps meet edge to edge: a grid union
    pull = area.radius + area.clearance
    keep_in = area.shell.buffer(0.5 * w)
    out: list[tuple[Point, ...]] = []
    for i, hole in enumerate(area.holes):
        touch = shapely.intersection(hole.exterior, need)
        walls = lines_of(shapely.line_merge(shapely.union_all(lines_of(touch) or [LineString()])))
        others = [h.buffer(area.clearance) for j, h in enumerate(area.holes) if j != i]
        for wall in walls:
            if wall.length < MIN_WALL * w:
                continue
            # The gaps' buffer catches a millimetre of the neighbouring sides at a
            # corner; offset with those, the pass would wrap round the corner.
            line = _offset(wall.simplify(10 * TOUCH), hole, 0.5 * w)
            if line is None:
                continue
            line = _extended(line, pull)
            if others:
                line = shapely.difference(line, shapely.union_all(others))
            line = shapely.intersection(line, keep_in)
            for part in lines_of(shapely.line_merge(shapely.union_all(lines_of(line)))):
                pts = _flyable(list(part.coords), area, router)
                if pts is not None:
                    out.append(pts)
    return out


def _offset(wall: Any, hole: Any, distance: float) -> Any:
    """``wall`` (a stretch of ``hole``'s outline) offset ``distance`` away from the hole."""
    best = None
    for d in (distance, -distance):
        line = shapely.offset_curve(wall, d, quad_segs=8, join_style="round")
        for part in lines_of(line):
            clear = part.length > 0 and hole.distance(part) >= 0.5 * distance
            if clear and (best is None or part.length > best.length):
                best = part
    return best


def _extended(line: Any, pull: float) -> Any:
    """``line`` carried on along its end tangents: by ``pull`` times how far the tangent
    leans towards the tracks' direction (+x), the most a pulled-back track end's corner
    reaches past the end of the wall."""
    pts = [(float(c[0]), float(c[1])) for c in line.coords]
    if len(pts) < 2:
        return line
    (x0, y0), (x1, y1) = pts[0], pts[1]
    (xa, ya), (xb, yb) = pts[-2], pts[-1]
    h0 = math.atan2(y0 - y1, x0 - x1)
    h1 = math.atan2(yb - ya, xb - xa)
    d0 = pull * abs(math.cos(h0)) + EXTRA
    d1 = pull * abs(math.cos(h1)) + EXTRA
    head = (x0 + math.cos(h0) * d0, y0 + math.sin(h0) * d0)
    tail = (xb + math.cos(h1) * d1, yb + math.sin(h1) * d1)
    return LineString([head, *pts, tail])


def _flyable(coords: list, area: Area, router: Router) -> tuple[Point, ...] | None:
    pts = [(float(c[0]), float(c[1])) for c in coords]
    if len(pts) < 2 or polyline_length(pts) < 0.25 * area.spacing:
        return None
    if area.radius > 0:
        smooth, _ = fillet(pts, area.radius)
        if router.zones.clear(smooth) and _inside(smooth, area):
            pts = smooth
    return tuple(pts)


def _inside(points: Sequence[Point], area: Area) -> bool:
    near = area.shell.buffer(0.5 * area.spacing + 1e-3)
    return LineString(points).difference(near).length <= 1e-3


def pass_variants(points: Sequence[Point]) -> list[Variant]:
    """The two ways to fly a wall pass (one track leg)."""
    pts = tuple(points)
    length = polyline_length(pts)
    out = []
    for seq in (pts, pts[::-1]):
        h0, h1 = heading_of(seq[0], seq[1]), heading_of(seq[-2], seq[-1])
        leg = Path(TRACK, seq, length)
        out.append(Variant((leg,), (seq[0][0], seq[0][1], h0), (seq[-1][0], seq[-1][1], h1)))
    return out


def end_gap(y: float, end: float, far: float, spacing: float) -> Any:
    """The strip of a track on line ``y`` from its pulled-back ``end`` to ``far``."""
    lo, hi = sorted((end, far))
    if hi - lo <= 1e-9:
        return None
    return shapely.box(lo, y - spacing / 2, hi, y + spacing / 2)


__all__ = ["end_gap", "pass_variants", "wall_passes"]
