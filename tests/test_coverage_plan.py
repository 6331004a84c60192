"""The patterns on the benchmark fields (BENCHMARKS.md): figures as flown, holes kept out."""

from __future__ import annotations

import math

import pytest
import shapely
from shapely import affinity
from shapely.geometry import LineString, Polygon, box

from compiler.coverage.geometry import TRACK, TURN, Area
from compiler.coverage.plan import measure, plan_area
from compiler.coverage.turns import u_turn_length

RECTANGLE = affinity.rotate(box(-500, -300, 500, 300), 30, origin=(0, 0))
L_SHAPE = Polygon([(0, 0), (1000, 0), (1000, 400), (400, 400), (400, 1000), (0, 1000)])
L_HOLE = box(100, 100, 250, 250)


def test_rectangle_is_flown_at_the_optimum() -> None:
    area = Area(RECTANGLE, (), 50, 20, 50)
    plan = plan_area(area, "Meander")
    stats = measure(area, plan.best)
    assert stats["track_count"] == 12 and stats["turn_count"] == 11
    assert stats["on_track_m"] == pytest.approx(12_000, abs=0.01)
    assert stats["total_m"] == pytest.approx(12_801.2, abs=1.0)
    assert stats["covered_fraction"] > 0.9999
    # Rotating calipers: the tracks run along the long side.
    assert math.degrees(plan.direction) % 180 == pytest.approx(30, abs=1e-6)


def test_l_with_hole_stays_out_and_is_covered_by_tracks() -> None:
    area = Area(L_SHAPE, (L_HOLE,), 50, 20, 50)
    stats = measure(area, plan_area(area, "Meander").best)
    assert stats["inside_holes_m"] == 0.0
    # The strip on one side of the hole is flown at right angles (two tracks that do not
    # run into it); on the other the tracks stop short and a wall pass covers the gap,
    # its ends bent into the neighbouring lines: 2 + 2 + 3 + 1 + 15 tracks.
    assert stats["track_count"] == 23
    # All but a sliver of ~15 m² where a hooked track was shortened for the next turn.
    assert stats["track_covered_fraction"] > 0.9999
    assert stats["covered_fraction"] > 0.9999
    # Fields2Cover: 14 143.5 m, 310 m of it through the hole, and 15 784.5 m staying out
    # (BENCHMARKS.md).
    assert stats["total_m"] <= 14_143.5


def test_l_with_hole_without_turn_radius_is_fully_covered() -> None:
    area = Area(L_SHAPE, (L_HOLE,), 50, 0, 50)
    stats = measure(area, plan_area(area, "Meander").best)
    assert stats["inside_holes_m"] == 0.0
    assert stats["covered_fraction"] > 0.9999
    assert stats["on_track_m"] == pytest.approx(12_350, abs=0.5)


def test_fixed_direction_is_kept() -> None:
    area = Area(RECTANGLE, (), 50, 0, 50)
    plan = plan_area(area, "Meander", math.radians(120))
    for leg in plan.best.legs:
        if leg.kind == TRACK and leg.length > 1:
            (x0, y0), (x1, y1) = leg.points[0], leg.points[-1]
            assert math.degrees(math.atan2(y1 - y0, x1 - x0)) % 180 == pytest.approx(120, abs=1e-6)
    assert measure(area, plan.best)["track_count"] == 20


def test_skip_row_turns_beat_bulb_turns_when_tracks_are_tight() -> None:
    area = Area(box(0, 0, 1000, 600), (), 10, 20, 10)
    plan = plan_area(area, "Meander")
    adjacent = 60 * 1000 + 59 * u_turn_length(10, 20)
    stats = measure(area, plan.best)
    assert plan.skip >= 2
    assert stats["total_m"] < adjacent
    assert stats["covered_fraction"] > 0.9999
    # Every turn between tracks of the cell spans at least the turning circle.
    for leg in plan.best.legs:
        if leg.kind == TURN:
            assert leg.length >= u_turn_length(40, 20) - 1e-6 or leg.length > 100


def test_reversed_variant_has_the_same_length() -> None:
    area = Area(L_SHAPE, (L_HOLE,), 50, 20, 50)
    variants = plan_area(area, "Meander").variants
    assert len(variants) >= 2
    reverse = variants[0].reversed()
    assert reverse.length == pytest.approx(variants[0].length)
    assert reverse.start[:2] == pytest.approx(variants[0].end[:2])


@pytest.mark.parametrize("pattern", ["ConvergingSpiral", "DivergingSpiral"])
def test_spirals_ring_the_area(pattern: str) -> None:
    area = Area(box(0, 0, 1000, 600), (), 50, 0, 50)
    stats = measure(area, plan_area(area, pattern).best)
    assert stats["track_count"] == 6  # rings at 25, 75, …, 275 m inside the edge
    # Each ring's corners leave (w/2)²(1 − π/4) unseen: about 0.4 % here.
    assert stats["covered_fraction"] > 0.99
    holed = Area(L_SHAPE, (L_HOLE,), 50, 20, 50)
    assert measure(holed, plan_area(holed, pattern).best)["inside_holes_m"] == 0.0


def test_spiral_directions_mirror_each_other() -> None:
    area = Area(box(0, 0, 1000, 600), (), 50, 0, 50)
    outer = plan_area(area, "ConvergingSpiral").best
    inner = plan_area(area, "DivergingSpiral").best
    first_out = next(leg for leg in outer.legs if leg.kind == TRACK)
    first_in = next(leg for leg in inner.legs if leg.kind == TRACK)
    assert LineString(first_out.points).length > LineString(first_in.points).length


def test_zigzag_advances_one_spacing_per_leg() -> None:
    area = Area(box(0, 0, 1000, 600), (), 50, 0, 50)
    plan = plan_area(area, "Zigzag")
    tracks = [leg for leg in plan.best.legs if leg.kind == TRACK]
    assert len(tracks) == 12
    for leg in tracks:
        (_, y0), (_, y1) = leg.points[0], leg.points[-1]
        assert abs(y1 - y0) == pytest.approx(50, abs=1e-6)
    # Diagonal legs leave triangles between them: a zigzag is not a full coverage.
    assert 0.6 < measure(area, plan.best)["covered_fraction"] < 0.9


def test_multi_cell_area_is_joined_inside_the_area() -> None:
    # A U: two prongs joined at the bottom; joins must not cut across the notch.
    u_shape = Polygon(
        [(0, 0), (900, 0), (900, 900), (600, 900), (600, 300), (300, 300), (300, 900), (0, 900)]
    )
    area = Area(u_shape, (), 50, 10, 50)
    plan = plan_area(area, "Meander", math.pi / 2)
    stats = measure(area, plan.best)
    assert stats["covered_fraction"] > 0.9999
    notch = box(300 + area.margin, 300 + area.margin, 600 - area.margin, 900)
    for leg in plan.best.legs:
        if len(set(leg.points)) > 1:
            assert not LineString(leg.points).intersects(notch)


def test_measure_sees_a_leg_inside_a_hole() -> None:
    area = Area(L_SHAPE, (L_HOLE,), 50, 0, 50)
    variant = plan_area(area, "Meander").best
    from compiler.coverage.geometry import Path, Variant

    bad = Variant(
        (*variant.legs, Path(TRACK, ((50.0, 175.0), (300.0, 175.0)), 250.0)),
        variant.start,
        variant.end,
    )
    assert measure(area, bad)["inside_holes_m"] == pytest.approx(150.0, abs=0.01)
    assert shapely.area(area.free) == pytest.approx(617_500)
