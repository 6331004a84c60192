"""``auvc explain``: the data (``compiler.explain``) and its views, on the real pipeline."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from compiler.cli.explain_view import TreeNode, tree_lines, view_lines
from compiler.cli.main import main
from compiler.cli.render import plain
from compiler.explain import (
    explain_data,
    format_duration,
    format_length,
    format_setting,
)
from compiler.pipeline import LintOptions, lint_bytes
from compiler.profiles import load_profile

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples"
POPOV = EXAMPLES / "popov_island.geojson"

PHOTO = """{
  "type": "GeometryCollection",
  "title": "Photo line",
  "geometries": [
    {"type": "LineString", "title": "Out", "velocity": 1.0, "up": -2,
     "coordinates": [[131.74, 42.97], [131.75, 42.975]]},
    {"type": "LineString", "title": "Photos", "mode": "Photo",
     "coordinates": [[131.75, 42.975], [131.755, 42.976]]}
  ]
}
"""


@pytest.fixture(autouse=True)
def _isolated(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.delenv("FORCE_COLOR", raising=False)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def explain(path: Path | str, target: str = "generic", text: str | None = None) -> dict:
    profile, _ = load_profile(target)
    data = Path(path).read_bytes() if text is None else text.encode()
    result = lint_bytes(str(path), data, LintOptions(profile=profile, estimates=True))
    return explain_data(result, profile)


# --- the command ------------------------------------------------------------------------


def test_popov_on_lauv_shows_provenance_and_totals(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "explain", str(POPOV), "--target", "lauv")
    assert code == 0 and err == ""
    assert out.startswith('mission "Popov Island: side-scan survey off the west and east shores"')
    assert "target lauv (imc)" in out.splitlines()[0]
    assert '├── Polygon "West-shore area"  line 26' in out
    assert "velocity 1.5 m/s ← own value" in out
    assert "up 15 m altitude ← own value" in out
    assert "polygon_distance 50 m spacing ← own value" in out
    assert "up -3 m (3 m depth) ← inherited from 'Popov Island" in out
    # The survey is planned (tracks and turns), so its length is the planned path's.
    assert "plan Meander at 50 m spacing" in out and "16 tracks" in out
    assert "length 10.01 km" in out
    assert "Totals on lauv" in out
    assert "distance  45.27 km (incl. 4.61 km transit)" in out
    assert "of 14 h usable" in out  # 1400 Wh / 80 W less the 20 % reserve
    assert "Wh of 1,120 Wh usable" in out
    # lauv plans Meander on board only for rectangles: auvc says it generates the tracks.
    assert out.endswith("Found 2 info messages.\n")
    assert "\x1b[" not in out  # piped: plain text


def test_profile_default_provenance(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    mission = tmp_path / "photo.geojson"
    mission.write_text(PHOTO)
    code, out, _ = run(capsys, "explain", str(mission), "--target", "lauv")
    assert code == 0
    assert "velocity 0.8 m/s ← lauv default for Photo" in out
    assert "up 3 m altitude ← lauv default for Photo" in out
    assert "mode Auto ← not set anywhere → Auto" in out
    code, out, _ = run(capsys, "explain", str(mission))  # the default target
    assert "velocity 0.5 m/s ← generic default for Photo" in out
    assert "(generic has no endurance limit)" in out


def test_json_has_the_same_data_and_the_totals(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "explain", str(POPOV), "--target", "lauv", "--format", "json")
    data = json.loads(out)
    assert code == 0
    assert data["target"] == {
        "name": "lauv",
        "backend": "imc",
        "description": data["target"]["description"],
    }
    elements = [n for n in data["nodes"] if n["node"] == "element"]
    assert [n["kind"] for n in elements] == [
        "Point",
        "LineString",
        "Polygon",
        "MultiPoint",
        "Polygon",
        "LineString",
    ]
    totals = data["totals"]
    assert totals["elements"] == 6 and totals["exact"] is True and totals["stalled"] == 0
    assert totals["distance_m"] == pytest.approx(sum(n["estimate"]["distance_m"] for n in elements))
    assert totals["distance_m"] == pytest.approx(totals["length_m"] + totals["transit_m"])
    assert totals["duration_s"] == pytest.approx(sum(n["estimate"]["duration_s"] for n in elements))
    endurance = totals["endurance"]
    assert endurance["usable_wh"] == pytest.approx(1120.0)
    assert endurance["usable_hours"] == pytest.approx(14.0)
    assert endurance["energy_fraction"] == pytest.approx(totals["energy_wh"] / 1120.0)
    assert endurance["within"] is True
    root = data["nodes"][0]
    assert root["parent"] is None and root["estimate"]["distance_m"] == pytest.approx(
        totals["distance_m"]
    )
    velocity = elements[1]["settings"]["velocity"]
    assert velocity == {
        "value": 1.5,
        "unit": "m/s",
        "text": "1.5 m/s",
        "provenance": "inherited from 'Popov Island: side-scan survey off the west and east shores'",
        "provenance_kind": "inherited",
        "source_pointer": "/velocity",
    }
    assert data["summary"] == {"errors": 0, "warnings": 0, "infos": 2}


def test_findings_inline_and_exit_code(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "explain", str(POPOV), "--target", "bluerov2")
    assert code == 1
    lines = out.splitlines()
    polygon = lines.index('├── Polygon "West-shore area"  line 26')
    finding = next(i for i, line in enumerate(lines) if "error[AUV400]" in line)
    assert polygon < finding < polygon + 10
    assert "uses mode SideScanSonar, which bluerov2 does not have" in lines[finding]
    assert "line 29:15" in lines[finding]
    assert "help: 'ForwardSonar' is the equivalent mode on bluerov2" in lines[finding + 1]
    assert "Found " in lines[-1] and "error" in lines[-1]
    # The endurance finding is about the whole mission: it comes last, before the totals.
    last_element = next(i for i, line in enumerate(lines) if '"Return to the pier"' in line)
    endurance = next(i for i, line in enumerate(lines) if "error[AUV413]" in line)
    assert last_element < endurance < lines.index("Totals on bluerov2")
    assert lines[endurance].startswith("└── ")  # a child of the mission itself


def test_a_stall_is_shown_as_never_ending(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "explain", str(EXAMPLES / "bad" / "forgot_speed.geojson"))
    assert code == 1
    assert "velocity 0 m/s ← Auto → 0 (safety rule)" in out
    assert "never (stalls)" in out and "error[AUV300]" in out
    assert "then it never ends: 1 element stalls (velocity 0)" in out
    code, out, _ = run(
        capsys, "explain", str(EXAMPLES / "bad" / "forgot_speed.geojson"), "--format", "json"
    )
    data = json.loads(out)  # no Infinity in the JSON
    assert data["totals"]["duration_s"] is None and data["totals"]["stalled"] == 1
    assert data["totals"]["moving_s"] > 0


def test_a_broken_file_shows_its_diagnostics_like_lint(capsys: pytest.CaptureFixture[str]) -> None:
    path = str(EXAMPLES / "bad" / "trailing_comma.geojson")
    code, out, _ = run(capsys, "explain", path)
    assert code == 1
    assert out.startswith("error[AUV001]: trailing comma before ']'\n  --> ")
    assert out.endswith("Found 1 error in 1 file.\n")
    code, out, _ = run(capsys, "explain", path, "--format", "json")
    data = json.loads(out)
    assert code == 1 and data["mission"] is None and data["nodes"] == []
    assert [d["code"] for d in data["diagnostics"]] == ["AUV001"]


def test_missing_file_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "explain", "nowhere.geojson")
    assert code == 2 and out == "" and "nowhere.geojson: no such file" in err


def test_colour_on_request(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "explain", str(POPOV), "--target", "lauv", "--color", "always")
    assert code == 0 and "\x1b[" in out and "West-shore area" in out and "Totals on lauv" in out


def test_no_color_environment_gives_plain_text(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("NO_COLOR", "1")
    code, out, _ = run(capsys, "explain", str(POPOV))
    assert code == 0 and "\x1b[" not in out


# --- the data ---------------------------------------------------------------------------


def test_diagnostics_go_to_the_deepest_node_that_contains_them() -> None:
    data = explain(POPOV, "bluerov2")
    by_title = {n["title"]: n for n in data["nodes"]}
    west = by_title["West-shore area"]
    assert [d["code"] for d in west["diagnostics"]] == ["AUV400"]
    assert west["diagnostics"][0]["pointer"] == "/geometries/2/mode"
    root = data["nodes"][0]
    assert "AUV413" in [d["code"] for d in root["diagnostics"]]  # endurance, at ""
    # Each finding is listed once.
    listed = [d for n in data["nodes"] for d in n["diagnostics"]] + data["diagnostics"]
    assert len(listed) == sum(data["summary"].values())


def test_feature_dialect_elements_own_their_properties() -> None:
    data = explain(EXAMPLES / "popov_island_features.geojson", "bluerov2")
    west = next(n for n in data["nodes"] if n["title"] == "West-shore area")
    assert west["pointer"].endswith("/geometry")
    assert [d["pointer"] for d in west["diagnostics"]] == [
        west["pointer"].removesuffix("/geometry") + "/properties/mode"
    ]
    # The line is the Feature's, above its properties, so the finding's line follows it.
    assert west["line"] < west["diagnostics"][0]["line"]


def test_sub_missions_sum_their_elements() -> None:
    text = """{
      "type": "GeometryCollection", "velocity": 1.0, "up": -2,
      "geometries": [
        {"type": "GeometryCollection", "title": "Leg A", "geometries": [
          {"type": "LineString", "coordinates": [[131.70, 42.90], [131.71, 42.90]]},
          {"type": "LineString", "coordinates": [[131.71, 42.90], [131.72, 42.90]]}
        ]},
        {"type": "Point", "coordinates": [131.72, 42.91]}
      ]
    }"""
    data = explain("nested.geojson", "lauv", text)
    leg = next(n for n in data["nodes"] if n["title"] == "Leg A")
    children = [n for n in data["nodes"] if n["parent"] == leg["index"]]
    assert leg["depth"] == 1 and leg["children"] == 2 and len(children) == 2
    assert leg["estimate"]["distance_m"] == pytest.approx(
        sum(c["estimate"]["distance_m"] for c in children)
    )
    text_view = plain(view_lines(data))
    assert "subtotal" in text_view and "Leg A" in text_view


def test_run_time_object_is_listed() -> None:
    text = """{"type": "GeometryCollection", "velocity": 1, "objects": {"Buoy": null},
      "geometries": [{"type": "Point", "crs": "Buoy", "coordinates": [1, 2]}]}"""
    data = explain("buoy.geojson", "generic", text)
    assert data["mission"]["objects"] == [
        {"name": "Buoy", "position": None, "from": "mission", "pointer": "/objects/Buoy"}
    ]
    assert "object Buoy found at run time" in plain(view_lines(data))


def test_deep_nesting_serialises() -> None:
    depth = 200
    text = (
        '{"type": "GeometryCollection", "velocity": 1, "geometries": [' * depth
        + '{"type": "Point", "coordinates": [131.7, 42.9]}'
        + "]}" * depth
    )
    data = explain("deep.geojson", "generic", text)
    assert len(data["nodes"]) == depth + 1 and data["nodes"][-1]["depth"] == depth
    json.dumps(data)
    assert len(plain(view_lines(data)).splitlines()) > depth


def test_tree_lines_draw_guides() -> None:
    root = TreeNode((("root", None),), [TreeNode((("a", None),), [TreeNode((("b", None),))])])
    root.children.append(TreeNode((("c", None),)))
    assert plain(tree_lines(root)) == "root\n├── a\n│   └── b\n└── c\n"


@pytest.mark.parametrize(
    ("key", "value", "text"),
    [
        ("velocity", 0.5, "0.5 m/s"),
        ("up", 15.0, "15 m altitude"),
        ("up", -3.0, "-3 m (3 m depth)"),
        ("up", 0.0, "0 m (surface)"),
        ("polygon_distance", 50.0, "50 m spacing"),
        ("polygon_distance", None, "Auto"),
        ("polygon_angle", 30.0, "30°"),
        ("mode", "Photo", "Photo"),
    ],
)
def test_format_setting(key: str, value: object, text: str) -> None:
    assert format_setting(key, value) == text


def test_format_length_and_duration() -> None:
    assert format_length(350.4) == "350 m"
    assert format_length(3686.2) == "3.69 km"
    assert format_length(123_456.0) == "123 km"
    assert format_duration(42) == "42 s"
    assert format_duration(2457) == "41 min"
    assert format_duration(6477) == "1 h 48 min"
    assert format_duration(7200) == "2 h"
    assert format_duration(math.inf) == format_duration(None) == "never (stalls)"
