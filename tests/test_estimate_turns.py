"""Transits between elements count the turns the vehicle flies (compiler.passes.estimate)."""

from __future__ import annotations

import json
import math

import pytest
from backend_helpers import profile

from compiler.coverage.turns import u_turn_length
from compiler.frames import WorkingFrame
from compiler.ir import ElementKind
from compiler.passes.estimate import _inner_ends, _turning_extra
from compiler.pipeline import LintOptions, lint_bytes

ORIGIN = (131.75, 42.95)


def _wgs84(points: list[tuple[float, float]]) -> list[list[float]]:
    return [[p[0], p[1]] for p in WorkingFrame(ORIGIN).to_wgs84(points)]


def test_reversing_onto_a_parallel_line_costs_a_u_turn() -> None:
    # East along y = 0 to x = 0, then west along y = 50: the turn between parallel lines
    # 50 m apart with a 20 m radius, w + (π − 2)R, instead of the 50 m straight hop.
    before, end, start, after = _wgs84([(-100, 0), (0, 0), (0, 50), (-100, 50)])
    extra = _turning_extra((before, end), (start, after), 20.0)
    assert 50 + extra == pytest.approx(u_turn_length(50, 20), abs=0.05)


def test_a_transit_straight_ahead_costs_nothing_more() -> None:
    before, end, start, after = _wgs84([(-100, 0), (0, 0), (300, 0), (400, 0)])
    assert _turning_extra((before, end), (start, after), 20.0) == pytest.approx(0, abs=1e-3)


def test_a_right_angle_is_flown_left_straight_left() -> None:
    # East at (0, 0), then north from (100, 100): two 45° left arcs of 20 m about
    # (0, 20) and (80, 100), and the 80·√2 m between those centres.
    before, end, start, after = _wgs84([(-100, 0), (0, 0), (100, 100), (100, 200)])
    extra = _turning_extra((before, end), (start, after), 20.0)
    expected = 2 * (math.pi / 4) * 20 + 80 * math.sqrt(2) - 100 * math.sqrt(2)
    assert extra == pytest.approx(expected, abs=0.05)


def test_points_give_no_heading() -> None:
    assert _inner_ends(ElementKind.POINT, [1.0, 2.0]) == (None, None)
    assert _inner_ends(ElementKind.LINE_STRING, [[0, 0], [1, 1], [2, 2]]) == ([1, 1], [1, 1])


def test_a_position_off_the_globe_is_a_finding_not_a_crash() -> None:
    # Two tracks in a row, the first ending beyond ±90°: no plane is centred there.
    doc = {
        "type": "GeometryCollection",
        "velocity": 1.5,
        "up": -3,
        "geometries": [
            {"type": "LineString", "coordinates": [[131.75, 42.95], [131.76, 95.0]]},
            {"type": "LineString", "coordinates": [[131.77, 42.95], [131.78, 42.96]]},
        ],
    }
    for target in ("lauv", "remus100"):
        result = lint_bytes(
            "m.geojson", json.dumps(doc).encode(), LintOptions(profile=profile(target))
        )
        assert "AUV204" in {d.code for d in result.diagnostics}
