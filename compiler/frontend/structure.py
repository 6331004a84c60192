"""Structure checks (AUV100–189): is the parsed value an AUVGeoJSON mission?

``grammars/auvgeojson.schema.json`` (JSON Schema 2020-12) is the definition of the
structure. A validator compiled from it once per process (``jsonschema_rs``, in Rust)
answers ``is_valid`` far faster than ``json.loads``, so a clean file pays almost nothing.
A small document is first put to the same schema generated as Python code
(``_mission_schema``, written by ``schema_codegen``): a clean small file then never loads
``jsonschema_rs``, whose import is the larger cost of a short ``auvc lint``. Only that
code's "valid" is taken; ``jsonschema_rs`` judges and explains everything else.
Only an invalid file is explained: the invalid subtrees are found with validators for
the schema's own ``$defs`` (containers hollowed out, coordinates bisected), their errors
are attributed to the GeoJSON object they concern (a geometry, a Feature, a Feature's
properties) and the member they are about, and one explanation per (object, member) is
written from the value itself — "a Polygon's coordinates are a list of rings ...", "did
you mean 'SideScanSonar'?" — never a raw schema dump. The schema stays the judge: a valid
value draws no structure error, and every schema error leads to an error diagnostic,
with two deliberate hand-overs: the shape of the root ``auvc:ignore`` is reported by the
suppression pass, and a coordinate that overflows to infinity (``1e999``, which the fast
validator rejects) by the geometry checks (AUV200).

Two findings the schema cannot express are made here too: duplicate member names (from
the text, only when the parser saw some) and, in the feature dialect, a setting that a
Feature's geometry and its properties both carry (docs/language.md §8).

This module must not check geometry (ring closure, position counts, coordinate ranges:
``compiler.passes.geometry_checks``), resolve settings or frames (the semantic passes),
or build text spans except for duplicate members, whose pointer alone is ambiguous.
"""

from __future__ import annotations

import difflib
import enum
import json
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import TYPE_CHECKING, Any

from compiler import pointer as jp
from compiler.diagnostics import Diagnostic, Related, Severity
from compiler.resources import grammar_file
from compiler.rules import structure as rules
from compiler.source import Source

if TYPE_CHECKING:
    import jsonschema_rs

SCHEMA_FILE = "auvgeojson.schema.json"
# Up to this size the Python validator answers faster than jsonschema_rs loads (17 ms):
# 0.3 ms for 2 KB, 16 ms for 220 KB of positions (bench/startup.py, schema_codegen.py).
FAST_PATH_CHARACTERS = 64 * 1024


@dataclass(frozen=True, eq=False, repr=False)
class StructureResult:
    """The structure findings, and the subtrees the later stages must leave out."""

    diagnostics: list[Diagnostic] = field(default_factory=list)
    # Pointers of GeoJSON objects whose type, coordinates, bbox or members holding
    # children are malformed: the geometry checks skip them instead of guessing.
    invalid_pointers: frozenset[str] = frozenset()
    # Pointers of the GeoJSON objects (element, Feature, sub-mission) that hold a structure
    # error: lowering leaves out these subtrees and lowers and checks the rest ("" is the
    # root: nothing is lowered).
    broken: frozenset[str] = frozenset()


# --- the schema ---------------------------------------------------------------------


@lru_cache(maxsize=1)
def load_schema() -> dict[str, Any]:
    """The AUVGeoJSON schema as a JSON value (shared: do not mutate)."""
    return json.loads(grammar_file(SCHEMA_FILE).read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def schema_validator() -> jsonschema_rs.Validator:
    """The schema compiled once per process (imported lazily: it costs ~50 ms)."""
    import jsonschema_rs

    return jsonschema_rs.Draft202012Validator(load_schema())


@lru_cache(maxsize=16)
def _def_validator(name: str) -> jsonschema_rs.Validator:
    """A validator for one ``$defs`` entry of the schema, for explaining a subtree."""
    import jsonschema_rs

    schema = load_schema()
    return jsonschema_rs.Draft202012Validator(
        {
            "$schema": schema["$schema"],
            "$id": schema["$id"],
            "$ref": f"#/$defs/{name}",
            "$defs": schema["$defs"],
        }
    )


@dataclass(frozen=True, eq=False, repr=False)
class _Vocabulary:
    """Names the explanations need, read from the schema so the two cannot drift apart."""

    root_types: tuple[str, ...]
    geometry_types: tuple[str, ...]
    modes: tuple[str, ...]
    polygon_modes: tuple[str, ...]
    settings: frozenset[str]


@lru_cache(maxsize=1)
def _vocabulary() -> _Vocabulary:
    schema = load_schema()
    defs = schema["$defs"]
    return _Vocabulary(
        root_types=tuple(schema["properties"]["type"]["enum"]),
        geometry_types=tuple(defs["GeometryType"]["enum"]),
        modes=tuple(defs["Mode"]["enum"]),
        polygon_modes=tuple(defs["PolygonMode"]["enum"]),
        settings=frozenset(defs["Settings"]["properties"]),
    )


# --- entry point ----------------------------------------------------------------------


def check_structure(source: Source, value: Any, *, duplicates: bool) -> StructureResult:
    """Structure diagnostics for one parsed document.

    ``duplicates`` says the parser saw repeated member names; only then is the text
    scanned for them.
    """
    diagnostics: list[Diagnostic] = []
    invalid: set[str] = set()
    if duplicates:
        diagnostics += _duplicate_members(source)
    try:
        explained, invalid = _validate(value, len(source.text))
    except UnicodeEncodeError:
        # A lone surrogate ("\\udfaa") is a legal JSON escape but not Unicode, and the
        # Rust validator cannot take it. No keyword of the schema depends on the code point
        # itself, so the verdict is that of the same value with U+FFFD in its place.
        explained, invalid = _validate(_without_lone_surrogates(value), len(source.text))
    diagnostics += explained
    diagnostics += _shadowed_settings(value)
    if "depth_m" in source.text or "altitude_m" in source.text:  # plans, mostly
        diagnostics += _plan_heights(value)
    owners = [
        owner_of(value, d.pointer or "") if d.severity is Severity.ERROR else None
        for d in diagnostics
    ]
    broken = frozenset(o for o in owners if o is not None)
    return StructureResult(_note_skipped(diagnostics, owners, value), frozenset(invalid), broken)


def _note_skipped(
    diagnostics: list[Diagnostic], owners: list[str | None], document: Any
) -> list[Diagnostic]:
    """The first error of each broken subtree says which checks skip it (the pipeline
    lowers and checks everything else, docs/language.md: every finding in one run)."""
    seen: set[str] = set()
    out = []
    for diagnostic, owner in zip(diagnostics, owners, strict=True):
        if owner is not None and owner not in seen:
            seen.add(owner)
            diagnostic = replace(diagnostic, notes=(*diagnostic.notes, _skip_note(document, owner)))
        out.append(diagnostic)
    return out


_SKIPPED = "settings, frames, safety, vehicle, planning and limit checks"


def _skip_note(document: Any, owner: str) -> str:
    if owner == "":
        return f"because of this error the {_SKIPPED} did not run on any part of the mission"
    found, node = jp.resolve(document, owner)
    kind = node.get("type") if found and isinstance(node, dict) else None
    if kind == "Feature" and isinstance(node.get("geometry"), dict):
        kind = node["geometry"].get("type")
    if kind in ("GeometryCollection", "FeatureCollection"):
        what = "this sub-mission and everything in it"
    else:
        what = "this element"
    return (
        f"the {_SKIPPED} skipped {what} (and mission totals such as range and endurance "
        "leave it out); the rest of the mission was checked"
    )


def owner_of(document: Any, pointer: str) -> str:
    """The innermost GeoJSON object (element, Feature, sub-mission) ``pointer`` lies in.

    A Feature's ``properties`` belong to the Feature; its ``geometry`` is an object of its
    own (a nested sub-mission's children are objects below it). Tokens that lead nowhere
    end the descent at the last object reached, so any pointer has an owner.
    """
    tokens = jp.split(pointer) if pointer.startswith("/") else []
    owner, value, i = "", document, 0
    while i < len(tokens) and isinstance(value, dict):
        kind, token = value.get("type"), tokens[i]
        if token in ("geometries", "features") and i + 1 < len(tokens):
            expected = "GeometryCollection" if token == "geometries" else "FeatureCollection"
            items = value.get(token)
            index = tokens[i + 1]
            if kind != expected or not isinstance(items, list) or not index.isdigit():
                break
            if int(index) >= len(items):
                break
            value, i = items[int(index)], i + 2
        elif token == "geometry" and kind == "Feature" and isinstance(value.get("geometry"), dict):
            value, i = value["geometry"], i + 1
        else:
            break
        owner = jp.join("", *tokens[:i])
    return owner


def _validate(value: Any, size: int) -> tuple[list[Diagnostic], set[str]]:
    # A small document is first put to the schema compiled as Python (schema_codegen.py):
    # a valid one then never loads jsonschema_rs. Its "no" is not taken: jsonschema_rs
    # judges that document, and explains it.
    if size <= FAST_PATH_CHARACTERS:
        from compiler.frontend import _mission_schema

        try:
            if _mission_schema.is_valid(value):
                return [], set()
        except RecursionError:  # a few frames per level: deep nesting is the judge's
            pass
    if schema_validator().is_valid(value):
        return [], set()
    return _explain(value)


def _without_lone_surrogates(value: Any) -> Any:
    """A copy of ``value`` with every lone surrogate replaced by U+FFFD (no comprehensions:
    one frame per nesting level keeps 512 levels inside the recursion limit)."""
    if isinstance(value, str):
        return _printable(value)
    if isinstance(value, list):
        items = []
        for item in value:
            items.append(_without_lone_surrogates(item))
        return items
    if isinstance(value, dict):
        members = {}
        for key, item in value.items():
            members[_printable(key)] = _without_lone_surrogates(item)
        return members
    return value


def _printable(text: str) -> str:
    """``text`` with lone surrogates (legal in JSON escapes, not in UTF-8) as U+FFFD."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return text.encode("utf-16", "surrogatepass").decode("utf-16", "replace")
    return text


# --- duplicates and shadowed settings ---------------------------------------------------


def _duplicate_members(source: Source) -> list[Diagnostic]:
    out = []
    for obj_pointer, name, first, repeat in source.index.duplicate_members():
        shown = _printable(name)
        first_span = source.span(first.key_start, first.key_end)
        member = jp.join(obj_pointer, name)
        diagnostic = rules.DUPLICATE_MEMBER.at(
            member,
            f"duplicate member '{shown}'; first defined at line {first_span.line}",
            key=True,
            help=f"keep one '{shown}' and delete the other",
            notes=("JSON readers keep one of the two silently; auvc, like json.loads, the last",),
            related=(Related(f"'{shown}' first defined here", member, True, first_span),),
        )
        out.append(diagnostic.with_span(source.span(repeat.key_start, repeat.key_end)))
    return out


_DESCRIPTIVE = frozenset({"title", "description", "author", "date", "auvc:port", "auvc:source"})


def _shadowed_settings(document: Any) -> list[Diagnostic]:
    """Feature dialect: a setting both in a Feature's properties and on its geometry."""
    if not isinstance(document, dict):
        return []
    kind = document.get("type")
    if kind == "Feature":
        features: Iterable[tuple[str, Any]] = [("", document)]
    elif kind == "FeatureCollection" and isinstance(document.get("features"), list):
        features = ((jp.join("", "features", i), f) for i, f in enumerate(document["features"]))
    else:
        return []
    behavioural = _vocabulary().settings - _DESCRIPTIVE
    out = []
    for pointer, feature in features:
        if not isinstance(feature, dict):
            continue
        props, geometry = feature.get("properties"), feature.get("geometry")
        if not (isinstance(props, dict) and isinstance(geometry, dict)):
            continue
        for key in sorted(behavioural & props.keys() & geometry.keys()):
            wins, loses = geometry[key], props[key]
            same = wins == loses
            out.append(
                rules.SETTING_SHADOWED.at(
                    jp.join(pointer, "geometry", key),
                    f"'{key}' is set both on the geometry and in the Feature's properties; "
                    f"the geometry's {_compact(wins)} wins"
                    + ("" if same else f" over {_compact(loses)}"),
                    key=True,
                    help=f"keep '{key}' in one place, preferably the properties "
                    "(editors such as geojson.io show only those)",
                    related=(Related("also set here", jp.join(pointer, "properties", key), True),),
                )
            )
    return out


def _plan_heights(document: Any) -> list[Diagnostic]:
    """AUV119: ``depth_m`` / ``altitude_m`` (informative plan members) that disagree with
    the ``up`` set on the same object, or stand on an object that sets no ``up``."""
    out: list[Diagnostic] = []
    stack: list[tuple[str, Any]] = [("", document)]
    while stack:
        pointer, node = stack.pop()
        if not isinstance(node, dict):
            continue
        layers: list[tuple[str, dict[str, Any]]] = [(pointer, node)]
        container = (pointer, node)
        if node.get("type") == "Feature":
            props, geometry = node.get("properties"), node.get("geometry")
            layers = [(jp.join(pointer, "properties"), props)] if isinstance(props, dict) else []
            if isinstance(geometry, dict):
                container = (jp.join(pointer, "geometry"), geometry)
                layers.append(container)
        base, holder = container
        for name, kind in (("geometries", "GeometryCollection"), ("features", "FeatureCollection")):
            children = holder.get(name)
            if holder.get("type") == kind and isinstance(children, list):
                stack += [(jp.join(base, name, i), c) for i, c in enumerate(children)]
        out += _plan_heights_of(layers)
    return out


def _plan_heights_of(layers: list[tuple[str, dict[str, Any]]]) -> list[Diagnostic]:
    up = None
    for _, members in layers:  # the geometry's own `up` wins, as in lowering
        if _is_finite_number(members.get("up")):
            up = float(members["up"])
    out = []
    for base, members in layers:
        for name in ("depth_m", "altitude_m"):
            value = members.get(name)
            if not _is_finite_number(value) or value < 0 or (name == "altitude_m" and value == 0):
                continue  # absent, or the schema's to report
            said = -value if name == "depth_m" else value
            said = int(said) if float(said).is_integer() else float(said)
            if up is not None and abs(said - up) <= 1e-6 * max(1.0, abs(up)):
                continue
            if up is None:
                message = f"{name} {_compact(value)} is informative, and this object sets no 'up'"
            else:
                message = (
                    f"{name} {_compact(value)} disagrees with up {_compact(members.get('up', up))}"
                )
            out.append(
                rules.PLAN_HEIGHT_MISMATCH.at(
                    jp.join(base, name),
                    message + ": the vehicle flies 'up' (< 0 depth, > 0 altitude), not " + name,
                    key=True,
                    help=f"set \"up\": {_compact(said)} or remove '{name}'",
                )
            )
    return out


# --- attributing schema errors ----------------------------------------------------------


class _Place(enum.Enum):
    """Where a GeoJSON object stands, which decides what it may be."""

    ROOT = "root"
    GEOMETRY = "geometries"  # an entry of a GeometryCollection's geometries
    FEATURE = "features"  # an entry of a FeatureCollection's features
    FEATURE_GEOMETRY = "geometry"  # a Feature's geometry
    PROPERTIES = "properties"  # a Feature's properties: a settings container


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Node:
    """A GeoJSON object of the document: its pointer, what kind of place it is, its value."""

    pointer: str
    place: _Place
    value: Any


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Error:
    """One schema error, as the explanations read it."""

    kind: str  # the jsonschema_rs error kind: Type, Required, Enum, FalseSchema, ...
    rest: tuple[str | int, ...]  # instance path below the member
    message: str
    missing: str | None  # the property of a Required error


@dataclass(eq=False, repr=False)  # mutable: errors are collected into it while grouping
class _Group:
    """All errors about one member of one object (member None: about the object itself)."""

    node: _Node
    member: str | None
    errors: list[_Error] = field(default_factory=list)


def _site(document: Any, path: Sequence[str | int]) -> tuple[_Node, str | None, tuple]:
    """The innermost GeoJSON object an instance path runs through, and the member after it.

    The descent mirrors the schema's: ``geometries`` of a GeometryCollection,
    ``features`` of a FeatureCollection, ``geometry`` and ``properties`` of a Feature.
    """
    node = _Node("", _Place.ROOT, document)
    i, n = 0, len(path)
    while i < n:
        obj = node.value
        if not isinstance(obj, dict):
            break
        token = path[i]
        kind = obj.get("type") if node.place is not _Place.PROPERTIES else None
        place: _Place | None = None
        steps = 1
        if kind == "GeometryCollection" and token == "geometries" and i + 1 < n:
            place, steps = _Place.GEOMETRY, 2
        elif kind == "FeatureCollection" and token == "features" and i + 1 < n:
            place, steps = _Place.FEATURE, 2
        elif kind == "Feature" and token == "geometry":
            place = _Place.FEATURE_GEOMETRY
        elif kind == "Feature" and token == "properties":
            place = _Place.PROPERTIES
        if place is None:
            return node, str(token), tuple(path[i + 1 :])
        child = obj[token]
        if steps == 2:
            child = child[path[i + 1]]
        node = _Node(jp.join(node.pointer, *path[i : i + steps]), place, child)
        i += steps
    return node, None, ()


# Members whose errors mean the geometry checks cannot read the object safely.
_STRUCTURAL = frozenset({"type", "coordinates", "bbox", "geometries", "features"})


def _scoped_errors(document: Any) -> tuple[list[tuple[tuple, Any]], list[tuple[tuple, str]]]:
    """The schema's errors, found without asking for the errors of the whole document.

    ``iter_errors`` builds every error eagerly (about 30 µs each in Python), so a large
    mission with many bad positions would cost seconds. Instead each container is checked
    hollowed out — its children replaced by an empty list, a geometry's coordinates by a
    placeholder — and each child on its own with the ``$defs`` entry the schema applies to
    it; only invalid parts are descended into. The schema constrains every child
    independently of its siblings, so the errors are the same ones, each with its full
    instance path. Coordinates that fail are returned as (path, type) for the explainer,
    which finds the first bad part itself.
    """
    errors: list[tuple[tuple, Any]] = []
    coordinates: list[tuple[tuple, str]] = []
    stack: list[tuple[tuple, Any, str | None]] = [((), document, None)]
    known_invalid = True  # the caller has just seen the whole document fail
    while stack:
        path, value, name = stack.pop()
        validator = schema_validator() if name is None else _def_validator(name)
        if not known_invalid and validator.is_valid(value):
            continue
        known_invalid = False
        hollow, children = _hollow(value, name)
        for child_path, child, child_name in reversed(children):
            if child_name in _COORDINATE_DEFS:
                if not _def_validator(child_name).is_valid(child):
                    coordinates.append(((*path, *child_path), value["type"]))
            else:
                stack.append(((*path, *child_path), child, child_name))
        try:
            found = list(validator.iter_errors(hollow))
        except ValueError:  # "Recursion limit reached" turning a deep instance into Python
            found = list(validator.iter_errors(_truncated(hollow, _KEEP_DEPTH)))
        errors += [((*path, *error.instance_path), error) for error in found]
    return errors, coordinates


# What a hollowed object's schema inspects lies a few levels deep (settings, bbox, crs,
# objects); containers below this depth only matter as "a list" or "an object".
_KEEP_DEPTH = 16


def _truncated(value: Any, depth: int) -> Any:
    """A copy of ``value`` whose containers deeper than ``depth`` are emptied."""
    if isinstance(value, list):
        return [_truncated(item, depth - 1) for item in value] if depth > 0 else []
    if isinstance(value, dict):
        return {k: _truncated(v, depth - 1) for k, v in value.items()} if depth > 0 else {}
    return value


_COORDINATE_DEFS = frozenset({"Position", "Positions", "PositionLists", "PolygonList"})


def _dispatches_to(name: str, kind: str) -> bool:
    """Whether the definition ``name`` applies its per-type rules to an object of ``kind``."""
    if name == "NestedFeature":
        return kind == "Feature"
    return kind in _vocabulary().geometry_types  # NestedGeometry, FeatureGeometry


def _hollow(value: Any, name: str | None) -> tuple[Any, list[tuple[tuple, Any, str]]]:
    """``value`` without its children, and the children with the definitions they meet.

    ``name`` is the definition ``value`` is checked against (None: the whole schema). A
    type that definition does not dispatch to keeps its children: the schema ignores them.
    """
    if not isinstance(value, dict):
        return value, []
    kind = value.get("type")
    if not isinstance(kind, str) or (name is not None and not _dispatches_to(name, kind)):
        return value, []
    if kind == "GeometryCollection" and isinstance(value.get("geometries"), list):
        items = value["geometries"]
        children = [(("geometries", i), item, "NestedGeometry") for i, item in enumerate(items)]
        return {**value, "geometries": []}, children
    if kind == "FeatureCollection" and isinstance(value.get("features"), list):
        items = value["features"]
        children = [(("features", i), item, "NestedFeature") for i, item in enumerate(items)]
        return {**value, "features": []}, children
    if kind == "Feature" and "geometry" in value:
        return {**value, "geometry": None}, [(("geometry",), value["geometry"], "FeatureGeometry")]
    if kind in _DEPTH and "coordinates" in value:
        name = _coordinate_def(kind)
        placeholder = [0, 0] if kind == "Point" else []
        return {**value, "coordinates": placeholder}, [
            (("coordinates",), value["coordinates"], name)
        ]
    return value, []


def _explain(document: Any) -> tuple[list[Diagnostic], set[str]]:
    errors, bad_coordinates = _scoped_errors(document)
    groups: dict[tuple[str, str | None], _Group] = {}
    for path, error in errors:
        node, member, rest = _site(document, path)
        kind = type(error.kind).__name__
        group = groups.get((node.pointer, member))
        if group is None:
            group = groups[(node.pointer, member)] = _Group(node, member)
        group.errors.append(
            _Error(
                kind,
                rest,
                error.message,
                getattr(error.kind, "property", None) if kind == "Required" else None,
            )
        )

    out: list[Diagnostic] = []
    invalid: set[str] = set()
    # An object that is not an object, or whose type is missing or wrong, gets one
    # finding; whatever else the schema says about it follows from that.
    broken: set[str] = set()
    for (pointer, member), group in groups.items():
        node_level = member is None and any(
            e.kind == "Type" or e.missing == "type" for e in group.errors
        )
        if node_level or member == "type":
            broken.add(pointer)
            invalid.add(pointer)
            out.append(_explain_broken(group))
    for (pointer, member), group in groups.items():
        if _within(pointer, broken):
            continue
        if member is None or member in _STRUCTURAL:
            invalid.add(pointer)
        if member is None:
            out += _explain_required(group)
        else:
            out += _explain_member(group)
    for path, kind in bad_coordinates:
        coordinates = _get(document, path)
        pointer = jp.from_path(path)
        found = _coordinates(kind, pointer, coordinates)
        if found is None and _has_non_finite(coordinates):
            continue  # not malformed: the geometry checks report the overflow (AUV200)
        if found is None:  # the explainer and the schema disagree: let the schema speak
            found = rules.COORDINATE_NESTING.at(
                pointer,
                "these coordinates do not match the AUVGeoJSON schema: "
                + _first_message(_coordinate_def(kind), coordinates),
                help=f"a {kind}'s coordinates are {_TYPE_SHAPE[kind]}",
            )
        invalid.add(jp.from_path(path[:-1]))
        out.append(found)
    return out, invalid


def _within(pointer: str, roots: set[str]) -> bool:
    """Whether ``pointer`` is one of ``roots`` or below one (checked up the ancestors)."""
    while True:
        if pointer in roots:
            return True
        if not pointer:
            return False
        pointer = jp.parent(pointer)


def _first_message(name: str, value: Any) -> str:
    try:
        return next(iter(_def_validator(name).iter_errors(value))).message
    except (StopIteration, ValueError):
        return f"it is not valid as {name}"


def _has_non_finite(value: Any) -> bool:
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, list):
            stack.extend(item)
        elif isinstance(item, float) and not math.isfinite(item):
            return True
    return False


def _coordinate_def(kind: str) -> str:
    """The definition of a ``kind``'s coordinates, from the schema ("Positions", ...)."""
    return load_schema()["$defs"][kind]["properties"]["coordinates"]["$ref"].rsplit("/", 1)[1]


# --- objects: not an object, bad type, missing members ---------------------------------

_CONTAINER = {
    _Place.ROOT: "a mission is one GeoJSON object",
    _Place.GEOMETRY: "a GeometryCollection's geometries are geometry objects",
    _Place.FEATURE: "a FeatureCollection's features are Feature objects",
    _Place.FEATURE_GEOMETRY: "a Feature's geometry is a geometry object or null",
    _Place.PROPERTIES: "a Feature's properties are an object (or null)",
}


def _explain_broken(group: _Group) -> Diagnostic:
    node = group.node
    if not isinstance(node.value, dict):
        return _not_an_object(node)
    if "type" not in node.value:
        return _missing_type(node)
    return _bad_type(node)


def _not_an_object(node: _Node) -> Diagnostic:
    value = node.value
    message = f"{_CONTAINER[node.place]}; found {_describe(value)}"
    if node.place is _Place.ROOT:
        if isinstance(value, list):
            help = 'wrap the list: {"type": "GeometryCollection", "geometries": [...]}'
        else:
            help = 'start from {"type": "GeometryCollection", "geometries": [...]}'
    elif node.place is _Place.PROPERTIES:
        help = 'use "properties": {} (or null) and put the settings inside it as members'
    elif node.place is _Place.FEATURE_GEOMETRY:
        help = 'write a geometry such as {"type": "Point", "coordinates": [x, y]}, or null'
    elif node.place is _Place.FEATURE:
        help = 'remove it, or write a Feature: {"type": "Feature", "properties": {}, ...}'
    elif isinstance(value, list):
        help = 'nest a sub-mission as {"type": "GeometryCollection", "geometries": [...]}'
    else:
        help = "remove it from the list"
    return rules.EXPECTED_OBJECT.at(node.pointer, message, help=help)


def _allowed_types(place: _Place) -> tuple[str, ...]:
    vocab = _vocabulary()
    if place is _Place.ROOT:
        return vocab.root_types
    if place is _Place.FEATURE:
        return ("Feature",)
    return vocab.geometry_types


def _missing_type(node: _Node) -> Diagnostic:
    guess = _guess_type(node.value, _allowed_types(node.place))
    what = "the root object" if node.place is _Place.ROOT else "this object"
    help = (
        f'add "type": "{guess}"'
        if guess
        else 'add "type" naming one of: ' + ", ".join(_allowed_types(node.place))
    )
    return rules.INVALID_TYPE.at(node.pointer, f"{what} has no 'type' member", help=help)


def _bad_type(node: _Node) -> Diagnostic:
    obj = node.value
    kind = obj["type"]
    pointer = jp.join(node.pointer, "type")
    allowed = _allowed_types(node.place)
    vocab = _vocabulary()
    if not isinstance(kind, str):
        guess = _guess_type(obj, allowed)
        help = f'write "type": "{guess}"' if guess else "use one of: " + ", ".join(allowed)
        message = f"'type' is {_describe(kind)}; it must be the name of a GeoJSON type"
        return rules.INVALID_TYPE.at(pointer, message, help=help)
    if kind in vocab.root_types:  # a real type, in the wrong place
        message, help = _misplaced_type(node.place, kind)
        return rules.INVALID_TYPE.at(pointer, message, help=help)
    geometric = allowed == vocab.geometry_types or "coordinates" in obj or "geometries" in obj
    message = f"unknown {'geometry type' if geometric else 'type'} '{kind}'"
    if node.place is _Place.FEATURE:
        message += "; a FeatureCollection's features are Features"
    close = _closest(kind, allowed)
    if close and close.lower() == kind.lower():
        help = f"did you mean '{close}'? GeoJSON type names are case-sensitive"
    elif close:
        help = f"did you mean '{close}'?"
    else:
        guess = _guess_type(obj, allowed)
        help = (
            f"from its members this looks like a {guess}"
            if guess
            else "use one of: " + ", ".join(allowed)
        )
    return rules.INVALID_TYPE.at(pointer, message, help=help)


def _misplaced_type(place: _Place, kind: str) -> tuple[str, str]:
    if place is _Place.FEATURE:
        if kind == "FeatureCollection":
            return (
                "FeatureCollections do not nest: a FeatureCollection's features are Features",
                "list its Features directly, or write the mission as GeometryCollections "
                "(sub-missions nest)",
            )
        return (
            f"a FeatureCollection's features are Features; found a bare {kind}",
            'wrap it: {"type": "Feature", "properties": {}, "geometry": {...}}',
        )
    if place is _Place.FEATURE_GEOMETRY:
        return (
            f"a Feature's geometry is a geometry object, not a {kind}",
            "Features do not nest: put a geometry here (a GeometryCollection for several)",
        )
    return (
        f"a GeometryCollection's geometries are geometry objects, not {kind}s",
        "put the Feature's geometry here (its settings become members of the geometry), "
        "or write the mission as a FeatureCollection",
    )


_DEPTH = {
    "Point": 1,
    "MultiPoint": 2,
    "LineString": 2,
    "MultiLineString": 3,
    "Polygon": 3,
    "MultiPolygon": 4,
}
_TYPE_OF_DEPTH = {1: "Point", 2: "LineString", 3: "Polygon", 4: "MultiPolygon"}


def _guess_type(obj: dict[str, Any], allowed: Sequence[str]) -> str | None:
    """The type an object's members suggest, if it is allowed where the object stands."""
    guess = None
    if "features" in obj:
        guess = "FeatureCollection"
    elif "geometries" in obj:
        guess = "GeometryCollection"
    elif "geometry" in obj or "properties" in obj:
        guess = "Feature"
    elif "coordinates" in obj:
        depth, _ = _depth(obj["coordinates"])
        guess = _TYPE_OF_DEPTH.get(depth)
    return guess if guess in allowed else None


_EXAMPLE = {
    "Point": "[x, y]",
    "MultiPoint": "[[x, y], [x, y]]",
    "LineString": "[[x, y], [x, y]]",
    "MultiLineString": "[[[x, y], [x, y]], [[x, y], [x, y]]]",
    "Polygon": "[[[x, y], [x, y], [x, y], [x, y]]]",
    "MultiPolygon": "[[[[x, y], [x, y], [x, y], [x, y]]]]",
}
_MISSING_HELP = {
    "geometries": 'add "geometries": [...] with the steps of the sub-mission (it may be empty)',
    "features": 'add "features": [...] with the Features of the mission (it may be empty)',
    "properties": 'add "properties": {} (the settings go there; null is allowed too)',
    "geometry": 'add "geometry": {...}, or "geometry": null for a Feature without an action',
}


def _explain_required(group: _Group) -> list[Diagnostic]:
    obj = group.node.value
    kind = obj.get("type")
    out = []
    for error in group.errors:
        missing = error.missing
        if error.kind != "Required" or missing is None:
            out.append(_fallback(group.node.pointer, None, error))
            continue
        if missing == "coordinates":
            help = f'add "coordinates": {_EXAMPLE.get(kind, "[...]")}'
        else:
            help = _MISSING_HELP.get(missing, f"add a '{missing}' member")
        known = set(members_at(kind if isinstance(kind, str) else None, root=True))
        similar = [k for k in obj if isinstance(k, str) and k not in known]
        close = difflib.get_close_matches(missing, similar, n=1, cutoff=0.6)
        if close:
            help = f"'{close[0]}' looks like a misspelling: rename it to '{missing}'"
        out.append(
            rules.MISSING_MEMBER.at(
                group.node.pointer, f"{kind} has no '{missing}' member", help=help
            )
        )
    return out


# --- members --------------------------------------------------------------------------

_BELONGS = {
    "properties": "Features",
    "geometry": "Features",
    "features": "FeatureCollections",
    "coordinates": "geometries",
    "geometries": "GeometryCollections",
}


def _explain_member(group: _Group) -> list[Diagnostic]:
    member = group.member
    assert member is not None
    node = group.node
    pointer = jp.join(node.pointer, member)
    obj = node.value
    value = obj.get(member)
    if member == "auvc:ignore":
        return _explain_ignore(group, pointer)
    if any(e.kind == "FalseSchema" and not e.rest for e in group.errors):
        if member in ("origin", "objects"):
            return [
                rules.ROOT_ONLY_MEMBER.at(
                    pointer,
                    f"'{member}' is only read at the root of the mission; here it is ignored",
                    key=True,
                    help="move it to the root object of the file",
                )
            ]
        return [_forbidden(node, member, pointer, value)]
    explain = _MEMBER_EXPLAINERS.get(member)
    if explain is not None:
        found = explain(node, member, pointer, value, group.errors)
        if found:
            return found
    return [_fallback(node.pointer, member, group.errors[0])]


def _forbidden(node: _Node, member: str, pointer: str, value: Any) -> Diagnostic:
    kind = node.value.get("type") if node.place is not _Place.PROPERTIES else None
    valid = members_at(kind if isinstance(kind, str) else None, root=node.pointer == "")
    close = [n for n in suggest_member(member, valid) if n not in node.value]
    if close:  # `geometry` on a GeometryCollection: a typo, not a Feature's member
        return rules.FORBIDDEN_MEMBER.at(
            pointer,
            f"a {kind or 'Feature properties object'} must not have a '{member}' member "
            f"(RFC 7946 §7.1): '{member}' belongs to {_BELONGS.get(member, 'another type')}",
            key=True,
            help=did_you_mean(close),
        )
    message = (
        f"a {kind} must not have a '{member}' member (RFC 7946 §7.1): "
        f"'{member}' belongs to {_BELONGS.get(member, 'another type')}"
    )
    if kind == "FeatureCollection" and member == "properties":
        message = (
            "a FeatureCollection must not have a 'properties' member (RFC 7946 §7.1): "
            "its settings are its own members"
        )
        help = "move the members of 'properties' up into the FeatureCollection"
    elif kind == "FeatureCollection":
        help = "put it in a Feature in 'features'"
    elif member == "properties":
        help = (
            "a geometry's settings are its own members: move them up "
            '(e.g. "mode": "Photo"), or wrap the geometry in a Feature'
        )
    elif member == "coordinates":
        help = 'move it into the Feature\'s "geometry": {"type": ..., "coordinates": ...}'
    elif member == "geometries":
        help = 'put a GeometryCollection in the Feature\'s "geometry" instead'
    else:
        help = f"remove '{member}': it is only meaningful on {_BELONGS.get(member)}"
    return rules.FORBIDDEN_MEMBER.at(pointer, message, key=True, help=help)


def _explain_ignore(group: _Group, pointer: str) -> list[Diagnostic]:
    # The shape of the root member is the suppression pass's to report (it reads it);
    # only a misplaced one would otherwise go unnoticed.
    if not any(e.kind == "FalseSchema" and not e.rest for e in group.errors):
        return []
    return [
        rules.INVALID_SUPPRESSION.at(
            pointer,
            "'auvc:ignore' only works on the root object; here it suppresses nothing",
            key=True,
            help='move the codes to an "auvc:ignore" member of the file\'s root object',
        )
    ]


_Explainer = Callable[[_Node, str, str, Any, list[_Error]], list[Diagnostic]]


_DEF_OF_DEPTH = {1: "Position", 2: "Positions", 3: "PositionLists", 4: "PolygonList"}


def _coordinates(kind: str, pointer: str, value: Any) -> Diagnostic | None:
    """The first thing wrong with a ``kind``'s coordinates, or None if nothing is.

    Large coordinate lists are searched by bisection with the schema's own definitions
    (each probe is a Rust ``is_valid`` over a slice), not by a Python walk. A number too
    large for a double (``1e999``) fails the fast validator but is no structure error:
    the geometry checks report it (AUV200), so such positions are passed over.
    """
    expected = _DEPTH[kind]
    if not isinstance(value, list):
        return _nesting(kind, pointer, (), expected, value)
    # A uniform mistake (the whole list one level off) is reported on the whole member.
    depth, open_end = _depth(value)
    if (
        not open_end
        and depth != expected
        and (depth > _MAX_SHAPE or _shape_validator(depth).is_valid(value))
    ):
        return _nesting(kind, pointer, (), expected, value, found=depth)
    if expected == 1:
        return _position_fault(kind, pointer, (), value)
    # Depth first, in text order; each frame resumes its list after the last bad item.
    stack: list[tuple[list[Any], int, tuple[int, ...], int]] = [(value, expected, (), 0)]
    while stack:
        items, level, path, start = stack.pop()
        index = _first_invalid(items, _DEF_OF_DEPTH[level], start)
        if index is None:
            continue
        stack.append((items, level, path, index + 1))
        part, at = items[index], (*path, index)
        if level - 1 == 1:
            found = _position_fault(kind, jp.join(pointer, *at), at, part)
            if found is not None:
                return found
            continue
        if not isinstance(part, list):
            return _nesting(kind, jp.join(pointer, *at), at, level - 1, part)
        depth, open_end = _depth(part)
        if not open_end and depth != level - 1:
            return _nesting(kind, jp.join(pointer, *at), at, level - 1, part)
        stack.append((part, level - 1, at, 0))
    return None


def _position_fault(kind: str, pointer: str, path: tuple[int, ...], part: Any) -> Diagnostic | None:
    """What is wrong with one position; None if only a non-finite number is."""
    if not isinstance(part, list):
        return _nesting(kind, pointer, path, 1, part)
    for i, member in enumerate(part):
        if isinstance(member, list):
            return _nesting(kind, pointer, path, 1, part)
        if not _is_number(member):
            return _position_member(kind, jp.join(pointer, i), (*path, i), member)
    if len(part) < 2:
        return _short_position(kind, pointer, path, part)
    return None


_MAX_SHAPE = 8


@lru_cache(maxsize=_MAX_SHAPE)
def _shape_validator(depth: int) -> jsonschema_rs.Validator:
    """Lists nested exactly ``depth`` deep, whatever the leaves: to word a finding only.

    The verdict is the schema's; this only tells a list one level off throughout (say so
    once, on the whole member) from one with a single bad part (point at that part).
    """
    import jsonschema_rs

    shape: dict[str, Any] = {"type": "array", "items": {"not": {"type": "array"}}}
    for _ in range(depth - 1):
        shape = {"type": "array", "items": shape}
    return jsonschema_rs.Draft202012Validator(shape)


def _first_invalid(items: list[Any], list_def: str, start: int = 0) -> int | None:
    """Index of the first item from ``start`` that fails ``list_def`` (a list definition)."""
    validator = _def_validator(list_def)
    if validator.is_valid(items[start:] if start else items):
        return None
    low, high = start, len(items)  # items[low:high] holds the first invalid item
    while high - low > 1:
        middle = (low + high) // 2
        if validator.is_valid(items[low:middle]):
            low = middle
        else:
            high = middle
    return low


def _get(value: Any, path: Sequence[str | int]) -> Any:
    for token in path:
        value = value[token]
    return value


def _depth(value: Any) -> tuple[int, bool]:
    """List levels above the first non-list, following the first non-empty item.

    The flag says the descent ended in an empty list, so the true depth is unknown.
    """
    depth = 0
    while isinstance(value, list):
        depth += 1
        if not value:
            return depth, True
        value = next((item for item in value if item != []), value[0])
    return depth, False


_LEVEL_SHAPE = {
    1: "a position [x, y]",
    2: "a list of positions",
    3: "a list of lists of positions",
    4: "a list of lists of lists of positions",
}
_TYPE_SHAPE = {
    "Point": "one position [x, y]",
    "MultiPoint": "a list of positions",
    "LineString": "a list of positions",
    "MultiLineString": "a list of lines, each a list of positions",
    "Polygon": "a list of rings, each a list of positions",
    "MultiPolygon": "a list of polygons, each a list of rings of positions",
}


def _part_shape(kind: str, level: int) -> str:
    """What a part ``level`` list levels above the numbers is, in a ``kind``."""
    if level == 1:
        return "a position [x, y]"
    if level == 2:
        return f"a {_part_name(kind, 2)}: a list of positions"
    return "a polygon: a list of rings, each a list of positions"


def _part_name(kind: str, level: int) -> str:
    if level == 0:
        return "coordinate"
    if level == 1:
        return "position"
    if level == 2:
        return "ring" if kind in ("Polygon", "MultiPolygon") else "line"
    return "polygon"


def _where(kind: str, path: Sequence[str | int]) -> str:
    """'position 4 of ring 1' for a path inside the coordinates of a ``kind``."""
    expected = _DEPTH[kind]
    parts = [
        f"{_part_name(kind, expected - 1 - k)} {int(index) + 1}" for k, index in enumerate(path)
    ]
    return " of ".join(reversed(parts))


def _found_shape(value: Any, depth: int) -> str:
    if depth == 0:
        return _describe(value)
    if depth == 1:
        return "a single position" if len(value) >= 2 else "a list of numbers"
    return _LEVEL_SHAPE.get(depth, f"{depth} levels of nested lists")


def _nesting(
    kind: str,
    pointer: str,
    path: Sequence[str | int],
    expected: int,
    value: Any,
    *,
    found: int | None = None,
) -> Diagnostic:
    """Coordinates (or a part of them at ``path``) nested ``found`` deep, ``expected`` wanted."""
    depth = _depth(value)[0] if found is None else found
    shape = _found_shape(value, depth)
    if not path:
        message = f"a {kind}'s coordinates are {_TYPE_SHAPE[kind]}; found {shape}"
    else:
        message = (
            f"{_where(kind, path)} of this {kind} should be {_part_shape(kind, expected)}; "
            f"found {shape}"
        )
    if depth == 0:
        help = f"write the {kind}'s coordinates as {_EXAMPLE[kind]}"
    elif depth < expected:
        more = expected - depth
        pairs = "one more pair" if more == 1 else f"{more} more pairs"
        help = f"wrap it in {pairs} of brackets (a {kind}: {_EXAMPLE[kind]})"
    else:
        fewer = depth - expected
        levels = "one level" if fewer == 1 else f"{fewer} levels"
        help = f"remove {levels} of brackets (a {kind}: {_EXAMPLE[kind]})"
    if not path and depth != expected and 1 <= depth <= 4 and _TYPE_OF_DEPTH[depth] != kind:
        other = _TYPE_OF_DEPTH[depth]
        help += f'; or, if this is a {other}, change "type" to "{other}"'
    return rules.COORDINATE_NESTING.at(pointer, message, help=help)


def _position_member(kind: str, pointer: str, path: Sequence[str | int], value: Any) -> Diagnostic:
    where = _where(kind, path[:-1]) if len(path) > 1 else "the position"
    message = f"{where} of this {kind} has {_describe(value)} where a number belongs"
    return rules.INVALID_POSITION.at(
        pointer, message, help=_number_help(value, "write coordinates as JSON numbers")
    )


def _short_position(
    kind: str, pointer: str, path: Sequence[str | int], value: list[Any]
) -> Diagnostic:
    where = _where(kind, path) if path else "the position"
    count = "no numbers" if not value else f"only {len(value)} number"
    message = f"{where} of this {kind} has {count}; a position is at least [x, y]"
    help = "remove the empty position" if not value else "add the missing coordinate"
    return rules.INVALID_POSITION.at(pointer, message, help=help)


def _bbox(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    shape_help = "write [west, south, east, north], or 6 numbers with z; or delete it"
    if not isinstance(value, list):
        return [
            rules.INVALID_BBOX.at(
                pointer,
                f"bbox is {_describe(value)}; it is an array of 4 or 6 numbers",
                help=shape_help,
            )
        ]
    out = [
        rules.INVALID_BBOX.at(
            jp.join(pointer, i),
            f"bbox member {i + 1} is {_describe(item)}; bbox members are finite numbers",
            help=_number_help(item, "write it as a number"),
        )
        for i, item in enumerate(value)
        if not _is_finite_number(item)
    ]
    if len(value) not in (4, 6):
        out.append(
            rules.INVALID_BBOX.at(
                pointer,
                f"bbox has {len(value)} members; it needs 4 [west, south, east, north] "
                "or 6 [west, south, min z, east, north, max z]",
                help="fix or delete the bbox (auvc does not need it)",
            )
        )
    return out


def _mode(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    modes = _vocabulary().modes
    combined = [m for m in modes if "_" in m]
    if isinstance(value, list):
        strings = [v for v in value if isinstance(v, str)]
        match = _combined(strings, combined)
        if match:
            help = f'use the combined mode: "mode": "{match}"'
        elif len(value) == 1 and value[0] in modes:
            help = f'write "mode": "{value[0]}"'
        else:
            help = (
                "choose one mode: "
                + ", ".join(modes)
                + "; to run incompatible payloads, split the element"
            )
        return [
            rules.MODE_ARRAY.at(
                pointer,
                "a mode is one string; combinations are combined modes",
                help=help,
                notes=("free combinations of payloads were found unsafe; see docs/language.md §2",),
            )
        ]
    if isinstance(value, str):
        match = _combined(_split_words(value), combined)
        close = match or _closest(value, modes)
        help = f"did you mean '{close}'?" if close else "the modes are: " + ", ".join(modes)
        return [rules.UNKNOWN_MODE.at(pointer, f"mode '{value}' is not a mode", help=help)]
    return [
        rules.UNKNOWN_MODE.at(
            pointer,
            f"mode is {_describe(value)}; a mode is one of the strings " + ", ".join(modes),
            help='write the mode as a string, e.g. "mode": "Photo"',
        )
    ]


def _polygon_mode(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    patterns = _vocabulary().polygon_modes
    listing = "the patterns are: " + ", ".join(patterns)
    if isinstance(value, str):
        close = _closest(value, patterns)
        return [
            rules.UNKNOWN_POLYGON_MODE.at(
                pointer,
                f"polygon_mode '{value}' is not a coverage pattern",
                help=f"did you mean '{close}'?" if close else listing,
            )
        ]
    what = "an array" if isinstance(value, list) else _describe(value)
    return [
        rules.UNKNOWN_POLYGON_MODE.at(
            pointer, f"polygon_mode is {what}; it is one pattern name", help=listing
        )
    ]


_UNITS = {
    "velocity": ("m/s", "the forward speed in m/s, e.g. 1.5"),
    "polygon_distance": ("m", "the spacing between survey tracks in metres, e.g. 10"),
    "up": ("metres", "> 0 altitude above the bottom, < 0 depth, 0 on the surface"),
    "polygon_angle": ("degrees", "degrees clockwise from north"),
    "clearance": ("m", "the stand-off from forbidden zones in metres, e.g. 10 (0: none)"),
}


def _number_setting(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    unit, meaning = _UNITS[member]
    if isinstance(value, float) and not math.isfinite(value):
        return [
            rules.INVALID_SETTING.at(
                pointer,
                f"{member} is too large to be a number of {unit}",
                help=f"give {meaning}",
            )
        ]
    if _is_number(value) and member == "clearance":  # a number failing the schema: < 0
        return [
            rules.NON_POSITIVE_SETTING.at(
                pointer,
                f"clearance must be at least 0 m; found {_compact(value)}",
                help=f"give {meaning}, or omit it to inherit the stand-off",
            )
        ]
    if _is_number(value):  # a number failing the schema: it is not > 0
        inherit = (
            "omit it to inherit the speed"
            if member == "velocity"
            else "omit it to take the spacing from the sensor swath"
        )
        return [
            rules.NON_POSITIVE_SETTING.at(
                pointer,
                f"{member} must be greater than 0 {unit}; found {_compact(value)}",
                help=f"give {meaning}, or {inherit}",
            )
        ]
    if isinstance(value, str) and value.strip().lower() == "auto":
        help = f"omit '{member}' to leave it Auto"
    else:
        help = _number_help(value, f"give {meaning}")
    return [
        rules.INVALID_SETTING.at(
            pointer, f"{member} is {_describe(value)}; it is a number of {unit}", help=help
        )
    ]


def _order(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    return [
        rules.INVALID_SETTING.at(
            pointer,
            f'order {_compact(value)} is not an order; the only value is "any"',
            help='write "order": "any" to let the planner reorder the children, '
            "or omit it to run them in sequence",
        )
    ]


_WHEN_UNKNOWN = ("skip", "surface", "abort")


def _when_unknown(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    if member == "when_unknown_timeout":
        return [
            rules.INVALID_SETTING.at(
                pointer,
                f"when_unknown_timeout is {_describe(value)}; it is the seconds to wait "
                "for the object's position, a number >= 0",
                help='write e.g. "when_unknown_timeout": 600, or omit it to decide at once',
            )
        ]
    close = _closest(value, _WHEN_UNKNOWN) if isinstance(value, str) else None
    hint = f"did you mean '{close}'? " if close else ""
    return [
        rules.INVALID_SETTING.at(
            pointer,
            f"when_unknown is {_describe(value)}; it is one of "
            + ", ".join(f'"{w}"' for w in _WHEN_UNKNOWN),
            help=hint + 'write "when_unknown": "skip" (the default), "surface" or "abort"',
        )
    ]


def _descriptive(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    return [
        rules.INVALID_SETTING.at(
            pointer,
            f"{member} is {_describe(value)}; descriptive members are strings",
            help=f'write it as a string: "{member}": {json.dumps(_compact(value))}',
        )
    ]


def _crs(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    forms = 'a name such as "EPSG:32652", "Local" or an object name'
    example = 'or {"type": "name", "properties": {"name": "EPSG:32652"}}'
    if isinstance(value, str):
        message = "crs is an empty string"
    elif isinstance(value, dict):
        kind = value.get("type")
        props = value.get("properties")
        if kind != "name":
            message = f"crs objects of type {_compact(kind)} are not supported; only named ones are"
        elif not isinstance(props, dict) or "name" not in props:
            message = "crs object has no properties.name"
        else:
            message = f"crs name is {_describe(props['name'])}; it must be a non-empty string"
    else:
        message = f"crs is {_describe(value)}; it is {forms}"
    return [rules.INVALID_CRS_MEMBER.at(pointer, message, help=f"write {forms}, {example}")]


def _origin(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    if isinstance(value, list) and all(_is_finite_number(v) for v in value):
        found = f"{len(value)} numbers"
    elif isinstance(value, list) and all(_is_number(v) for v in value):
        found = "a number too large for a coordinate"
    else:
        found = _describe(value)
    return [
        rules.INVALID_ORIGIN.at(
            pointer,
            f"origin must be [lon, lat], two numbers; found {found}",
            help='write "origin": [131.74, 42.97] (WGS84 longitude, latitude)',
        )
    ]


def _objects(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    if not isinstance(value, dict):
        return [
            rules.INVALID_OBJECTS.at(
                pointer,
                f"objects is {_describe(value)}; it maps object names to [lon, lat], null "
                'or {"runtime": true, "expected": [lon, lat]}',
                help='write "objects": {"Wreck": [131.83, 42.95]}',
            )
        ]
    names = sorted({e.rest[0] for e in errors if e.rest}, key=str)
    return [
        rules.INVALID_OBJECTS.at(
            jp.join(pointer, name),
            f"object '{name}' must be at [lon, lat] (two numbers), null, or "
            f'{{"runtime": true, "expected": [lon, lat]}}; found {_describe(value.get(str(name)))}',
            help="give its WGS84 position, or null if the vehicle finds it at run time "
            '(with a guess for explain: {"runtime": true, "expected": [lon, lat]})',
        )
        for name in names
    ]


def _id(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    return [
        rules.WRONG_MEMBER_TYPE.at(
            pointer,
            f"a Feature's id is a string or a number; found {_describe(value)}",
            help='use a string such as "survey-1" or a number, or remove it',
        )
    ]


def _children(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    if isinstance(value, list):
        return []
    what = "geometry objects" if member == "geometries" else "Features"
    owner = "GeometryCollection" if member == "geometries" else "FeatureCollection"
    help = f'write "{member}": [...]'
    if isinstance(value, dict):
        help = "wrap it in brackets: [{...}]" if value else f'write "{member}": []'
    return [
        rules.WRONG_MEMBER_TYPE.at(
            pointer,
            f"a {owner}'s {member} are a list of {what}; found {_describe(value)}",
            help=help,
        )
    ]


_PLAN_MEANING = {
    "transit": "true or false: whether the leg is a transit",
    "depth_m": "the leg's depth in metres, >= 0 (-up)",
    "altitude_m": "the leg's altitude above the bottom in metres, > 0 (= up)",
    "auvc:leg": "an object saying where the leg comes from",
}


def _plan_member(
    node: _Node, member: str, pointer: str, value: Any, errors: list[_Error]
) -> list[Diagnostic]:
    return [
        rules.WRONG_MEMBER_TYPE.at(
            pointer,
            f"{member} is {_describe(value)}; in a compiled plan it is {_PLAN_MEANING[member]}",
            help=f"fix or remove '{member}' (auvc never reads it: the leg flies 'up')",
        )
    ]


_MEMBER_EXPLAINERS: dict[str, _Explainer] = {
    "bbox": _bbox,
    "mode": _mode,
    "polygon_mode": _polygon_mode,
    "velocity": _number_setting,
    "polygon_distance": _number_setting,
    "up": _number_setting,
    "polygon_angle": _number_setting,
    "clearance": _number_setting,
    "order": _order,
    "when_unknown": _when_unknown,
    "when_unknown_timeout": _when_unknown,
    "title": _descriptive,
    "description": _descriptive,
    "author": _descriptive,
    "date": _descriptive,
    "crs": _crs,
    "origin": _origin,
    "objects": _objects,
    "id": _id,
    "geometries": _children,
    "features": _children,
    "transit": _plan_member,
    "depth_m": _plan_member,
    "altitude_m": _plan_member,
    "auvc:leg": _plan_member,
}


def _fallback(node_pointer: str, member: str | None, error: _Error) -> Diagnostic:
    """A schema error no explanation above covers: quote the schema, plainly."""
    pointer = node_pointer if member is None else jp.join(node_pointer, member, *error.rest)
    what = f"'{member}'" if member is not None else "this object"
    return rules.WRONG_MEMBER_TYPE.at(
        pointer,
        f"{what} does not match the AUVGeoJSON schema: {error.message}",
        help="see the schema's description of this member (editors show it on hover)",
    )


# --- did you mean: members valid at a place ---------------------------------------------

# The GeoJSON members of each kind of object (RFC 7946), besides the settings.
_GEOJSON_OWN = {
    "Feature": ("type", "id", "bbox", "geometry", "properties"),
    "FeatureCollection": ("type", "bbox", "features"),
    "GeometryCollection": ("type", "bbox", "geometries"),
}
_ELEMENT_OWN = ("type", "bbox", "coordinates")
_ROOT_ONLY = ("origin", "objects", "auvc:ignore", "auvc:plan")


@lru_cache(maxsize=32)
def members_at(owner: str | None, *, root: bool = False) -> tuple[str, ...]:
    """The member names valid on an object of GeoJSON type ``owner`` (None: a Feature's
    ``properties``), read from the schema: what a misspelt member is compared with."""
    defs = load_schema()["$defs"]
    settings = (
        *defs["Settings"]["properties"],
        *defs["Styling"]["properties"],
        *defs["PlanMembers"]["properties"],
    )
    if owner is None:
        own: tuple[str, ...] = settings
    elif owner == "Feature":
        own = _GEOJSON_OWN["Feature"]  # a Feature's settings live in its properties
    else:
        own = (*_GEOJSON_OWN.get(owner, _ELEMENT_OWN), *settings)
    return (*own, *_ROOT_ONLY) if root else own


@lru_cache(maxsize=1024)  # a QGIS export repeats the same attribute names on every Feature
def suggest_member(name: str, valid: tuple[str, ...]) -> tuple[str, ...]:
    """The valid names ``name`` is a likely misspelling of: one when the case alone
    differs, else difflib's close matches (best first; more than one is ambiguous)."""
    # Plan members are informative: renaming `depth` to `depth_m` would fly nothing.
    plan = load_schema()["$defs"]["PlanMembers"]["properties"]
    choices = sorted(set(valid) - {name} - set(plan))
    same_case = [c for c in choices if c.lower() == name.lower()]
    if same_case:
        return tuple(same_case[:1])
    scored = []
    for choice in choices:
        ratio = difflib.SequenceMatcher(None, name, choice).ratio()
        if ratio >= _MEMBER_CUTOFF:
            scored.append((-ratio, choice))
    scored.sort()
    # A clearly closer name is the answer; names about as close are all shown.
    return tuple(c for r, c in scored[:3] if -r >= -scored[0][0] - _MEMBER_TIE)


_MEMBER_CUTOFF = 0.75  # 'geometry' → 'geometries' is 0.78
_MEMBER_TIE = 0.05


def did_you_mean(names: Sequence[str]) -> str | None:
    """The help text for ``suggest_member``'s answer; ``fixes`` reads a single name back."""
    if not names:
        return None
    if len(names) == 1:
        return f"did you mean '{names[0]}'?"
    return "did you mean " + " or ".join(f"'{n}'" for n in names) + "?"


def value_fits(name: str, value: Any, owner: str | None) -> bool:
    """Whether ``value`` is valid for the member ``name`` on an ``owner`` object (as in
    ``members_at``): the condition for renaming a misspelt member safely."""
    if name in ("geometries", "features", "coordinates"):
        return isinstance(value, list)
    if name in ("geometry", "properties"):
        return value is None or isinstance(value, dict)
    if name == "id":
        return isinstance(value, str) or _is_number(value)
    if name == "type":
        return isinstance(value, str) and value in _vocabulary().root_types
    definition = {
        "bbox": "BBox",
        "origin": "Origin",
        "objects": "Objects",
        "auvc:ignore": "Ignore",
    }.get(name)
    if definition is not None:
        return _def_validator(definition).is_valid(value)
    if name == "auvc:plan":
        return isinstance(value, dict)
    try:
        return _def_validator("Settings").is_valid({name: value})
    except (ValueError, UnicodeEncodeError):
        return False


# --- small words ----------------------------------------------------------------------


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _is_finite_number(value: Any) -> bool:
    return _is_number(value) and math.isfinite(value)


def _compact(value: Any) -> Any:
    """A short rendering of a value for a message."""
    text = _printable(json.dumps(value, ensure_ascii=False))
    return text if len(text) <= 40 else text[:37] + "..."


def _describe(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return f"the number {_compact(value)}"
    if isinstance(value, str):
        return f"the string {_compact(value)}"
    if isinstance(value, list):
        return "an empty array" if not value else "an array"
    return "an empty object" if not value else "an object"


def _number_help(value: Any, otherwise: str) -> str:
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return otherwise
        return f"remove the quotes: {value.strip()}"
    return otherwise


@lru_cache(maxsize=256)  # the same typo, repeated on many elements, is looked up once
def _closest(word: str, choices: tuple[str, ...]) -> str | None:
    """The choice ``word`` most likely meant: a case-insensitive match, else difflib's."""
    for choice in choices:
        if choice.lower() == word.lower():
            return choice
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    if close:
        return close[0]
    lowered = {c.lower(): c for c in choices}
    close = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=0.6)
    if close:
        return lowered[close[0]]
    # An abbreviation ("MBES") is too short for difflib but names one choice.
    starting = [c for c in choices if len(word) >= 3 and c.lower().startswith(word.lower())]
    return starting[0] if len(starting) == 1 else None


def _split_words(text: str) -> list[str]:
    for sep in "+,&|/ ":
        text = text.replace(sep, "_")
    return [w for w in text.split("_") if w]


def _combined(parts: Sequence[str], combined: Sequence[str]) -> str | None:
    """The combined mode made of exactly these component modes, in any order."""
    wanted = {p.lower() for p in parts}
    if len(wanted) < 2:
        return None
    for mode in combined:
        if {c.lower() for c in mode.split("_")} == wanted:
            return mode
    return None


__all__ = [
    "SCHEMA_FILE",
    "StructureResult",
    "check_structure",
    "did_you_mean",
    "load_schema",
    "members_at",
    "owner_of",
    "schema_validator",
    "suggest_member",
    "value_fits",
]
