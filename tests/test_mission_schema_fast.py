"""The mission schema generated as Python (compiler/frontend/_mission_schema.py) says what
jsonschema_rs says.

The structure check takes that code's "valid" for a small document without asking
jsonschema_rs (compiler/frontend/structure.py), so a "valid" where the schema says
"invalid" would let a broken mission through. Checked here: the module was generated from
the schema as it is now; the generator refuses keywords draft-07 code reads differently;
and the two verdicts agree on every example, fixture, golden plan, conformance and corpus
file, on thousands of seeded mutants of the examples, and on hypothesis's documents built
from the mission vocabulary. The fuzz oracle checks the same on every input it runs.
"""

from __future__ import annotations

import json
import random
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.frontend import _mission_schema, schema_codegen
from compiler.frontend.structure import load_schema
from tests.fuzz.campaign import seeds
from tests.fuzz.mutate import mutant
from tests.fuzz.oracle import finite, schema_disagreement

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"


def _documents(paths: list[Path]) -> list[tuple[str, Any]]:
    """The JSON files among ``paths`` with no inf or NaN inside: the numbers check stops
    such a file before the schema is asked (AUV031/AUV200), and the two readers differ on
    it (Python's float is a number, jsonschema_rs's JSON has no infinity)."""
    found = []
    for path in paths:
        try:
            value = json.loads(path.read_bytes())
        except (ValueError, UnicodeDecodeError, RecursionError):
            continue
        if finite(value):
            found.append((str(path), value))
    return found


def test_the_module_was_generated_from_the_schema_as_it_is() -> None:
    text = (ROOT / "grammars" / schema_codegen.SCHEMA_FILE).read_text(encoding="utf-8")
    assert schema_codegen.schema_digest(text) == _mission_schema.SCHEMA_SHA256, (
        f"the schema changed: run {schema_codegen.COMMAND}"
    )
    assert schema_codegen.generated_from() == _mission_schema.SCHEMA_SHA256
    assert schema_codegen.unsupported(json.loads(text)) == []


def test_regenerating_gives_the_committed_module() -> None:
    fastjsonschema = pytest.importorskip("fastjsonschema")
    committed = schema_codegen.TARGET.read_text(encoding="utf-8")
    if f"fastjsonschema {fastjsonschema.VERSION};" not in committed:
        pytest.skip("another fastjsonschema release words the code differently")
    assert schema_codegen.generate() == committed


@pytest.mark.parametrize(
    ("schema", "complaint"),
    [
        ({"prefixItems": [{"type": "number"}]}, "prefixItems"),
        ({"properties": {"name": {"type": "string", "pattern": "^a$"}}}, "pattern"),
        ({"type": "string", "format": "email"}, "format"),
        ({"properties": {"runtime": {"const": True}}}, "compares"),
        ({"enum": ["a", 1]}, "compares"),
        ({"$defs": {"a": {"type": "number"}}, "$ref": "#/$defs/a", "minimum": 0}, "$ref beside"),
        ({"allOf": [{"unevaluatedProperties": False}]}, "unevaluatedProperties"),
    ],
)
def test_the_generator_refuses_what_draft7_code_reads_differently(
    schema: dict[str, Any], complaint: str
) -> None:
    problems = schema_codegen.unsupported(schema)
    assert problems and any(complaint in p for p in problems), problems


def test_a_boolean_const_under_a_boolean_type_is_accepted() -> None:
    assert schema_codegen.unsupported({"type": "boolean", "const": True}) == []


def test_the_verdicts_agree_on_every_file_of_the_repository() -> None:
    paths = sorted((ROOT / "examples").rglob("*.geojson"))
    paths += sorted((ROOT / "tests" / "fixtures").rglob("*.geojson"))
    paths += sorted((ROOT / "tests" / "fixtures").rglob("*.json"))
    paths += sorted((ROOT / "tests" / "golden").rglob("*.geojson"))
    documents = _documents(paths)
    assert len(documents) > 100
    valid = sum(_mission_schema.is_valid(v) for _, v in documents)
    assert 0 < valid < len(documents)  # both verdicts occur
    wrong = [(name, d) for name, v in documents if (d := schema_disagreement(v)) is not None]
    assert wrong == []


@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared (conformance, corpus) is absent")
def test_the_verdicts_agree_on_the_conformance_suites_and_the_corpus() -> None:
    paths = [p for p in sorted(SHARED.rglob("*")) if p.suffix in (".json", ".geojson")]
    documents = _documents([p for p in paths if p.is_file() and p.stat().st_size < 1_000_000])
    assert len(documents) > 100
    wrong = [(name, d) for name, v in documents if (d := schema_disagreement(v)) is not None]
    assert wrong == []


def test_the_verdicts_agree_on_seeded_mutants_of_the_examples() -> None:
    corpus = seeds()
    compared = 0
    wrong = []
    for i in range(3000):
        data = mutant(corpus, random.Random(f"schema:{i}"))
        try:
            value = json.loads(data)
        except (ValueError, UnicodeDecodeError, RecursionError):
            continue
        if not finite(value):
            continue
        compared += 1
        if (problem := schema_disagreement(value)) is not None:
            wrong.append((i, problem))
    assert compared > 1000
    assert wrong == []


# Documents from the mission vocabulary, read from the schema itself: the right names and
# words, with values of every JSON kind.
def _vocabulary() -> tuple[list[str], list[str]]:
    schema = load_schema()
    defs = schema["$defs"]
    names = {"type", "coordinates", "geometries", "features", "geometry", "properties"}
    names |= {"crs", "name", "title", "bbox", "id", "auvc:ignore", "runtime", "expected"}
    names |= set(defs["Settings"]["properties"])
    words = set(schema["properties"]["type"]["enum"]) | set(defs["GeometryType"]["enum"])
    words |= set(defs["Mode"]["enum"]) | set(defs["PolygonMode"]["enum"])
    words |= {"Feature", "FeatureCollection", "Local", "EPSG:4326", "", "any"}
    return sorted(names), sorted(words)


_NAMES = st.sampled_from(_vocabulary()[0])
_WORDS = st.sampled_from(_vocabulary()[1])
_SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-3, 3),
    st.floats(-200, 200, allow_nan=False),
    _WORDS,
)
_VALUES = st.recursive(
    _SCALARS,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5), st.dictionaries(_NAMES, inner, max_size=5)
    ),
    max_leaves=40,
)


@st.composite
def _missions(draw: st.DrawFn) -> dict[str, Any]:
    document = draw(st.dictionaries(_NAMES, _VALUES, max_size=6))
    document["type"] = draw(_WORDS)
    if draw(st.booleans()):
        document["coordinates"] = draw(
            st.lists(st.lists(st.floats(-100, 100, allow_nan=False), max_size=3), max_size=4)
        )
    return document


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_missions())
def test_the_verdicts_agree_on_documents_from_the_vocabulary(document: dict[str, Any]) -> None:
    assert schema_disagreement(document) is None
