"""Ground beside forbidden zones: wall passes, cells at right angles, hooks, stretch."""

from __future__ import annotations

import math

import pytest
import shapely
from shapely import wkt
from shapely.geometry import LineString, box

from compiler.coverage import hooks, meander
from compiler.coverage.geometry import TRACK, Area, union
from compiler.coverage.plan import measure, plan_area, swept

# A 1000 × 500 m box with a 200 × 100 m zone in the middle; tracks along x, 50 m apart.
SHELL = box(-500, -250, 500, 250)
ZONE = box(-100, -50, 100, 50)


def _area(radius: float) -> Area:
    return Area(SHELL, (ZONE,), 50.0, radius, 50.0)


def test_tracks_stopping_short_of_a_zone_get_a_pass_along_it() -> None:
    lay = meander.layout(_area(20.0), 0.0)
    assert lay.passes, "no wall pass beside the zone"
    for pts in lay.passes:
        line = LineString(pts)
        # Half a swath out from the zone's side, never inside it.
        assert line.distance(ZONE) == pytest.approx(25.0, abs=0.6)
        assert not line.intersects(ZONE.buffer(-1e-3))
    # The tracks next to the zone end at the far side of the band the pass covers.
    ends = [t for cell in lay.cells for t in cell if t.hole_a or t.hole_b]
    assert ends
    for t in ends:
        gap = t.gap_b if t.hole_b else t.gap_a
        assert gap == pytest.approx(meander.WALL_SHARE * 50.0, abs=1e-6)


def test_the_tracks_alone_cover_the_area_and_keep_out_of_the_zone() -> None:
    for radius in (0.0, 10.0, 20.0):
        stats = measure(_area(radius), plan_area(_area(radius), "Meander").best)
        assert stats["inside_holes_m"] == 0.0
        assert stats["track_covered_fraction"] > 0.9999, radius


def test_without_a_turn_radius_no_pass_is_needed() -> None:
    assert meander.layout(_area(0.0), 0.0).passes == ()


def test_a_narrow_strip_beside_a_zone_is_flown_at_right_angles() -> None:
    # The zone leaves a 100 m strip to its left: two tracks along y need no pass there.
    zone = box(-400, -100, -250, 50)
    area = Area(SHELL, (zone,), 50.0, 20.0, 50.0)
    lay = meander.layout(area, 0.0)
    assert lay.across
    sub = lay.across[0]
    assert sum(len(c) for c in sub.cells) == 2


def test_hooks_that_take_the_same_part_of_a_track_conflict() -> None:
    lay = meander.layout(_area(20.0), 0.0)
    options = hooks.options(lay)
    assert options
    same = [h for h in options if h.side == options[0].side and h.cell == options[0].cell]
    same = [h for h in same if h.pos == options[0].pos and h.index != options[0].index]
    if same:
        assert hooks.apply(lay, [options[0], same[0]]) is None
    # One hook alone always applies, and the bent pass still keeps out of the zone.
    bent = hooks.apply(lay, [options[0]])
    assert bent is not None
    for pts in bent.passes:
        assert not LineString(pts).intersects(ZONE.buffer(-1e-3))


def test_union_of_edge_adjacent_swaths_keeps_every_piece() -> None:
    # GEOS 3.14's floating-point cascaded union dropped 8 % of these swaths.
    shell = wkt.loads(
        "POLYGON ((286 0, 115.89484460871599 180.4955262412938, 67.63664673378513 "
        "203.55720085177325, 20.230839676963033 285.2835661687596, -119.01799525248273 "
        "260.05906407214496, -229.12707404642305 171.16303321373158, -283.13785402772737 "
        "40.360322305122025, -284.32108735903626 -30.943808475610993, -186.94207556699303 "
        "-216.44551365806745, -60.28759863720299 -279.5736136522178, 81.1273850424827 "
        "-274.25234255365757, 286 0))"
    )
    area = Area(shell, (), 17.16, 0.0, 17.16)
    legs = [leg for leg in plan_area(area, "Meander").best.legs if leg.kind == TRACK]
    pieces = shapely.buffer(
        [LineString(dict.fromkeys(leg.points)) for leg in legs], 17.16 / 2, cap_style="flat"
    )
    assert union(pieces).area == pytest.approx(sum(p.area for p in pieces), rel=1e-6)
    seen = swept(legs, 17.16 / 2)
    assert shapely.intersection(seen, area.free).area / area.free.area > 0.9999
    assert math.isclose(measure(area, plan_area(area, "Meander").best)["track_count"], len(legs))


def test_a_long_sliver_is_never_swept_across() -> None:
    # A corner's longitude mistyped (90 for 131.77) drew this 3 400 km sliver; across it a
    # meander needs 38 000 lines, over the one bound (MAX_TRACKS) that AUV500 checks along
    # the minimum width, and planning them never finished. It is swept along instead.
    from shapely.geometry import Polygon

    from compiler.coverage.bounds import MAX_TRACKS

    ring = [(318703.2, 7076.1), (319349.1, 7345.9), (319175.7, 7761.4), (-2982274.4, 697121.6)]
    area = Area(Polygon(ring), (), 50.0, 5.0, 60.0)
    directions = meander.sweep_directions(area)
    assert directions
    assert all(meander._lines_across(ring, d, 50.0) <= MAX_TRACKS for d in directions)
