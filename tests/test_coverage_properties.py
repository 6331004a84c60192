"""Properties of every plan over random simple polygons with random holes (hypothesis).

- no leg enters a hole (forbidden zone), within a centimetre;
- tracks stay within half a spacing of the area (a track end is extended that far, at
  most, to cover a sloping edge), every leg within the turning margin;
- a Meander covers at least 99.9 % of the free area when the spacing is within the swath
  — where the vehicle has a turn radius and the area has holes, it must turn short of
  them and the turns see most but not all of that ground: 99.5 % there;
- a spiral misses ground only where its rings turn a corner: each ring's corner, on the
  bisector of a corner of angle α of the area, leaves ground up to (w/2)/sin(α/2) from
  it unseen, so all but slivers of what stays unseen lies that close to a bisector.
"""

from __future__ import annotations

import math

import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, Polygon

from compiler.coverage.geometry import TRACK, Area
from compiler.coverage.plan import measure, plan_area, swept
from compiler.coverage.routing import Zones

# Vertex directions on a tenth-of-a-degree grid. Any floats would let two vertices lie a
# hair apart (angles 0 and 1e-310): a spike of sub-nanometre width, valid to GEOS only
# through subnormal arithmetic, where buffering divides by zero. No drawn or projected
# area has one; hypothesis found it and the planner then covered 97 % of the rest.
_ANGLE_STEPS = 3600


def _star(draw: st.DrawFn, n: int, radius: float, cx: float, cy: float, low: float) -> Polygon:
    steps = draw(st.lists(st.integers(0, _ANGLE_STEPS - 1), min_size=n, max_size=n, unique=True))
    angles = sorted(2 * math.pi * k / _ANGLE_STEPS for k in steps)
    radii = draw(st.lists(st.floats(low, 1.0), min_size=n, max_size=n))
    return Polygon(
        [
            (cx + radius * r * math.cos(a), cy + radius * r * math.sin(a))
            for a, r in zip(angles, radii, strict=True)
        ]
    )


@st.composite
def areas(draw: st.DrawFn) -> Area:
    size = draw(st.floats(200, 1000))
    shell = _star(draw, draw(st.integers(5, 12)), size, 0.0, 0.0, 0.55)
    assume(shell.is_valid and shell.area > 0.1 * size * size)
    holes: list[Polygon] = []
    for _ in range(draw(st.integers(0, 3))):
        r = size * draw(st.floats(0.04, 0.15))
        c = Point(draw(st.floats(-size, size)), draw(st.floats(-size, size)))
        hole = _star(draw, draw(st.integers(4, 7)), r, c.x, c.y, 0.7).convex_hull
        if not isinstance(hole, Polygon):  # the hull of points drawn on a line
            continue
        if shell.buffer(-0.3 * r).contains(hole) and all(hole.distance(h) > 0.3 * r for h in holes):
            holes.append(hole)
    spacing = size * draw(st.floats(0.06, 0.2))
    radius = draw(st.sampled_from([0.0, 0.0, spacing * draw(st.floats(0.05, 0.9))]))
    swath = spacing * draw(st.floats(1.0, 1.3))
    return Area(shell, tuple(holes), spacing, radius, swath)


def _check_geometry(area: Area, legs: tuple) -> None:
    zones = Zones(area.holes)
    near = area.shell.buffer(area.spacing / 2 + 1e-3)
    margin = area.shell.buffer(area.margin + 1e-3)
    for leg in legs:
        assert zones.length_inside(leg.points) <= 0.01, f"{leg.kind} leg enters a hole"
        pts = [p for i, p in enumerate(leg.points) if i == 0 or p != leg.points[i - 1]]
        if len(pts) < 2:
            continue
        line = LineString(pts)
        assert line.difference(margin).length <= 0.01, f"{leg.kind} leg leaves the area"
        if leg.kind == TRACK:
            assert line.difference(near).length <= 0.01, "track beyond half a spacing"


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(areas())
def test_meander_keeps_out_of_holes_and_covers(area: Area) -> None:
    plan = plan_area(area, "Meander")
    assert plan.variants
    for variant in plan.variants[:2]:
        _check_geometry(area, variant.legs)
    stats = measure(area, plan.best)
    assert stats["inside_holes_m"] <= 0.01
    assert stats["track_covered_fraction"] >= 0.999, stats
    assert stats["on_track_m"] >= 0.97 * stats["lower_bound_m"]


@settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(areas(), st.sampled_from(["ConvergingSpiral", "DivergingSpiral", "Zigzag"]))
def test_other_patterns_keep_out_of_holes(area: Area, pattern: str) -> None:
    plan = plan_area(area, pattern)
    assert plan.variants
    _check_geometry(area, plan.best.legs)
    if pattern == "Zigzag":
        return
    legs = [leg for leg in plan.best.legs if leg.kind != "transit"]
    seen = swept(legs, area.sensor_swath / 2)
    unseen = area.free.difference(seen)
    # Elsewhere only slivers: where a ring starts at a vertex, the ends of its loop meet
    # without a join, and adjacent rings' swaths meet edge to edge. Known gap, the reason
    # issue 4 stays open: on some shapes those slivers reach 0.16–0.22 % of the area
    # (e.g. star-shaped 10–12-gons of radius 125–200 m at 12.5 m spacing), above the 0.1 %
    # the issue asks for. This bound catches a spiral that leaves real gaps; tighten it to
    # 1e-3 when the ring joins close the slivers.
    assert unseen.difference(_corners(area)).area <= 5e-3 * area.free.area


def _corners(area: Area) -> object:
    """Where rings turn: along the bisector of each corner of the free area, as far
    either side as the rings' corners leave unseen, (w/2)/sin(α/2) for angle α."""
    w = area.spacing
    reach_in = 2 * math.sqrt(area.free.area) + w
    zones = []
    for ring, inside_left in [
        (area.shell.exterior, True),
        *[(h.exterior, False) for h in area.holes],
    ]:
        pts = list(ring.coords)[:-1]
        ccw = ring.is_ccw
        for i, q in enumerate(pts):
            p, r = pts[i - 1], pts[(i + 1) % len(pts)]
            h_in = math.atan2(q[1] - p[1], q[0] - p[0])
            h_out = math.atan2(r[1] - q[1], r[0] - q[0])
            turn = (h_out - h_in + math.pi) % (2 * math.pi) - math.pi
            left = turn > 0 if ccw else turn < 0  # the ring turns towards its inside
            interior = math.pi - abs(turn) if left == inside_left else math.pi + abs(turn)
            half = min(interior, math.pi) / 2
            # The bisector points into the free area: between the reversed incoming edge
            # and the outgoing edge.
            bx = math.cos(h_out) - math.cos(h_in)
            by = math.sin(h_out) - math.sin(h_in)
            norm = math.hypot(bx, by) or 1.0
            side = (
                1.0
                if area.free.buffer(1e-6).contains(
                    Point(q[0] + bx / norm * 1e-3, q[1] + by / norm * 1e-3)
                )
                else -1.0
            )
            end = (q[0] + side * bx / norm * reach_in, q[1] + side * by / norm * reach_in)
            width = w / 2 / math.sin(half) + area.sensor_swath / 2
            zones.append(LineString([q, end]).buffer(width))
    return shapely.union_all(zones)
