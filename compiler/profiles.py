"""Vehicle profiles: load ``vehicle_profiles/*.toml`` into frozen ``VehicleProfile`` values.

A profile says what one vehicle can do — modes with their defaults, limits, endurance,
frames, coverage patterns (planned by auvc or on board), substitutions for porting — and
which backend writes its missions. ``load_profile(name_or_path)`` resolves a shipped name
or a path, follows ``extends`` (tables deep-merge, the extending file wins, arrays are
replaced, a table entry set to ``false`` removes the inherited table), validates the merged
data against ``grammars/profile.schema.json`` and checks what a schema cannot (defaults
inside the vehicle's own limits, substitutions to supported modes, ...). A broken profile
is a user error: it yields AUV440–449 diagnostics whose pointer is the key path (RFC 6901)
and whose span is already set in the profile file, with the file named in the message.
``load_profile_report`` gives the same findings grouped per file, each with its ``Source``,
so the CLI can render code frames of the profile text.

Validation runs the compiled ``jsonschema_rs`` validator first and imports the reference
``jsonschema`` validator only to explain a failure, so loading a good profile stays cheap.
This module must not print, exit, read ``sys.argv``, know any vehicle by name, or import
anything heavy at import time.
"""

from __future__ import annotations

import copy
import difflib
import functools
import json
import os
import re
import stat
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from compiler import pointer as jp
from compiler import runcache
from compiler.diagnostics import Diagnostic, Severity, Span
from compiler.resources import data_dir, grammar_file
from compiler.rules import Rule
from compiler.rules import vehicle as rules
from compiler.source import Source

K = TypeVar("K")
V = TypeVar("V")

SCHEMA_FILE = "profile.schema.json"
DEFAULT_PROFILE = "generic"
# Top-level tables that hold one backend's options (see VehicleProfile.format_options).
FORMAT_TABLES = ("mavlink", "imc", "moos")

# Language facts (docs/language.md §1, §2), used only to print sets in a stable order.
MODE_ORDER = (
    "Auto",
    "Photo",
    "SideScanSonar",
    "ForwardSonar",
    "BottomProfiler",
    "MBESounder",
    "SideScanSonar_BottomProfiler",
)
PATTERN_ORDER = ("Meander", "DivergingSpiral", "ConvergingSpiral", "Zigzag")
KIND_ORDER = ("Point", "LineString", "MultiPoint", "Polygon", "MultiLineString", "MultiPolygon")


class FrozenMap(Mapping[K, V]):
    """A read-only, hashable mapping, so profiles stay hashable frozen dataclasses."""

    __slots__ = ("_data", "_hash")

    def __init__(self, items: Mapping[K, V] | None = None) -> None:
        self._data: dict[K, V] = dict(items or {})
        self._hash: int | None = None

    def __getitem__(self, key: K) -> V:
        return self._data[key]

    def __iter__(self) -> Iterator[K]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash(frozenset(self._data.items()))
        return self._hash

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Mapping) and dict(self._data) == dict(other)

    def __repr__(self) -> str:
        return f"FrozenMap({self._data!r})"


@dataclass(frozen=True)
class ModeSpec:
    """What a vehicle does in one mode: its default speed, z and spacing, its sensor."""

    name: str  # a docs/language.md §2 mode, e.g. "SideScanSonar"
    velocity: float | None = None  # default forward speed, m/s
    up: float | None = None  # default altitude (>0) / depth (<0), m
    polygon_distance: float | None = None  # default track spacing, m
    swath: float | None = None  # sensor swath width, m (polygon_distance Auto falls back to it)
    altitude_range: tuple[float, float] | None = None  # sensor's working altitude (min, max), m


@dataclass(frozen=True)
class Limits:
    """The vehicle's limits, each optional: depth, speeds, turning, altitudes, range, clearance."""

    max_depth: float | None = None  # m, positive number (depth rating)
    min_speed: float | None = None  # m/s
    max_speed: float | None = None  # m/s
    cruise_speed: float | None = None  # m/s
    turn_radius: float | None = None  # m
    max_altitude: float | None = None  # m (e.g. DVL bottom-lock range)
    min_altitude: float | None = None  # m, lowest altitude the vehicle may fly
    max_range: float | None = None  # m from the launch point (tether length of a tethered ROV)
    # m every generated and routed leg keeps from a forbidden zone when the mission sets
    # no ``clearance`` (docs/language.md §5); None: 0
    clearance: float | None = None


@dataclass(frozen=True)
class Motion:
    """How the vehicle moves between the positions it is sent to, for the time estimate
    (compiler/passes/motion.py). Every figure is optional: an absent one adds no time."""

    descent_rate: float | None = None  # fastest descent, m/s
    ascent_rate: float | None = None  # fastest ascent, m/s
    # Speed at which the full descent/ascent rate is reached; below it the rate scales with
    # sqrt(speed / depth_rate_speed) (a vehicle that dives with fins, as uSimMarine models).
    depth_rate_speed: float | None = None
    vertical_mode: str = "in_place"  # "in_place" (hovers) | "while_moving" (dives underway)
    acceleration: float | None = None  # from rest to speed, m/s²
    deceleration: float | None = None  # from speed to rest, m/s² (absent: = acceleration)
    jerk: float | None = None  # limit on the change of acceleration, m/s³
    stop_at_waypoints: bool = False  # comes to rest at every waypoint
    capture_radius: float | None = None  # a waypoint counts as reached this close, m
    # An on-board row pattern runs this far past each row end, turns square and comes back
    # (DUNE Rows ``coff``, src/DUNE/Maneuvers/RowsStages.cpp); the imc backend writes it.
    row_overrun: float | None = None


@dataclass(frozen=True)
class Endurance:
    """The energy budget. ``hours_at_cruise`` alone includes the usual payload; with
    ``battery_wh`` and a power split, hours follow from the powers instead."""

    hours_at_cruise: float | None = None  # endurance at cruise speed
    battery_wh: float | None = None
    hotel_power_w: float | None = None  # power draw when not propelling
    propulsion_power_w: float | None = None  # at cruise speed
    mode_power_w: Mapping[str, float] = field(default_factory=FrozenMap)  # extra per mode
    reserve: float = 0.2  # fraction of endurance to keep in reserve

    def power_w(self, mode: str | None = None) -> float | None:
        """Total draw at cruise speed in ``mode`` (payload extra included), W; None if unknown."""
        extra = self.mode_power_w.get(mode, 0.0) if mode else 0.0
        if self.hotel_power_w is not None or self.propulsion_power_w is not None:
            return (self.hotel_power_w or 0.0) + (self.propulsion_power_w or 0.0) + extra
        if self.battery_wh is not None and self.hours_at_cruise:
            return self.battery_wh / self.hours_at_cruise + extra
        return None

    def hours(self, mode: str | None = None) -> float | None:
        """Hours from full to empty at cruise speed in ``mode`` (before the reserve)."""
        power = self.power_w(mode)
        if self.battery_wh is not None and power:
            return self.battery_wh / power
        return self.hours_at_cruise

    def usable_hours(self, mode: str | None = None) -> float | None:
        hours = self.hours(mode)
        return None if hours is None else hours * (1.0 - self.reserve)

    @property
    def usable_wh(self) -> float | None:
        return None if self.battery_wh is None else self.battery_wh * (1.0 - self.reserve)


@dataclass(frozen=True)
class Frames:
    """The coordinate frames a target accepts."""

    local: bool = True  # "Local" frame (converted to WGS84 on the station)
    objects: bool = True  # object frames whose position is known at compile time
    runtime_objects: bool = False  # object frames resolved on board at run time (null position)
    projected: bool = True  # any PROJ CRS (converted on the station)


@dataclass(frozen=True)
class Detection:
    """``[detection]``: how the vehicle learns, at run time, where an object it was sent to
    find is (docs/language.md §4, run-time objects)."""

    modes: tuple[str, ...] = ()  # sensor modes whose on-board detector proposes contacts
    operator: bool = False  # the operator can give the position (on the surface, by modem)
    event: str = "object-found"  # what the generic script calls the announcement


@dataclass(frozen=True)
class Rangefinder:
    """The downward rangefinder (echosounder, altimeter or DVL) an altitude leg relies on.
    Whether the vehicle has one is ``[flags] rangefinder``; this table says what it sees."""

    min_range: float | None = None  # m, closest bottom it measures
    max_range: float | None = None  # m, farthest bottom it measures (e.g. RNGFND1_MAX)


@dataclass(frozen=True)
class VehicleProfile:
    """A vehicle profile, loaded, merged along ``extends`` and checked."""

    name: str
    description: str
    backend: str  # output format name: "generic", "mavlink", "imc", "moos"
    path: Path  # the .toml it was loaded from
    modes: Mapping[str, ModeSpec]  # supported modes; "Auto" always present
    limits: Limits
    endurance: Endurance | None  # None: no endurance limit
    frames: Frames
    element_kinds: frozenset[str]  # geometry types it can run (Point, LineString, ...)
    patterns: frozenset[str]  # polygon_mode values auvc can plan for it (Meander, ...)
    onboard_patterns: frozenset[str]  # patterns the vehicle plans on board (Polygon passed through)
    preferred_pattern: str | None  # what polygon_mode Auto means on this vehicle
    substitutions: Mapping[str, str]  # mode → equivalent mode for porting
    known_members: frozenset[str]  # extra members this vehicle's backend understands
    flags: Mapping[str, bool]  # backend flags, e.g. {"rangefinder": True, "altitude_hold": True}
    extends: str | None = None
    # Additions beyond the shared contract:
    onboard_area: Mapping[str, str] = field(
        default_factory=FrozenMap
    )  # pattern → "rectangle"|"polygon"
    references: tuple[str, ...] = ()  # published sources for the numbers
    sources: tuple[Path, ...] = ()  # the files merged, this profile's first, then what it extends
    # Per output format, the backend's options: `[mavlink]`, `[imc]`, `[moos]` tables, frozen
    # (nested FrozenMap / tuple). Read through `options(name)`.
    format_options: Mapping[str, Any] = field(default_factory=FrozenMap)
    # `[rangefinder]`: the range of the downward rangefinder; None when the profile is silent.
    rangefinder: Rangefinder | None = None
    motion: Motion = field(default_factory=Motion)  # [motion]: what the estimate adds per move
    detection: Detection | None = None  # [detection]; None: the profile does not say

    def mode(self, name: str) -> ModeSpec | None:
        """The mode's spec; None when the vehicle lacks the mode."""
        return self.modes.get(name)

    def supports_mode(self, name: str) -> bool:
        return name in self.modes

    def supports_pattern(self, name: str) -> bool:
        """Whether auvc can plan, or the vehicle can fly on board, this polygon_mode."""
        return name in self.patterns or name in self.onboard_patterns

    def supports_kind(self, kind: str) -> bool:
        return kind in self.element_kinds

    def onboard_shape(self, pattern: str) -> str | None:
        """The area shape the vehicle accepts for an on-board pattern: "rectangle" or
        "polygon"; None when it does not plan ``pattern`` on board."""
        if pattern not in self.onboard_patterns:
            return None
        return self.onboard_area.get(pattern, "polygon")

    def substitute(self, mode: str) -> str | None:
        """The supported mode to use instead of ``mode`` when porting, if the profile names one."""
        return self.substitutions.get(mode)

    def flag(self, name: str) -> bool:
        return bool(self.flags.get(name, False))

    def options(self, table: str) -> Mapping[str, Any]:
        """The options table of one output format (``"mavlink"``, ``"imc"``, ``"moos"``);
        empty when the profile has none."""
        found = self.format_options.get(table)
        return found if isinstance(found, Mapping) else FrozenMap()


@dataclass
class ProfileFileResult:
    """Findings in one profile file; same attribute names as ``pipeline.LintResult`` so the
    CLI can render both alike."""

    path: str
    source: Source | None
    diagnostics: list[Diagnostic] = field(default_factory=list)


@dataclass(frozen=True)
class ProfileLoad:
    """A profile load: the profile (None on any error) and each file's findings."""

    profile: VehicleProfile | None  # None when any error was found
    files: tuple[ProfileFileResult, ...]

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return [d for f in self.files for d in f.diagnostics]


# --- public API ----------------------------------------------------------------------------


def profiles_dir() -> Path:
    return data_dir("vehicle_profiles")


def available_profiles() -> list[str]:
    """Names of the shipped profiles, sorted."""
    return sorted(p.stem for p in profiles_dir().glob("*.toml"))


def load_profile(name_or_path: str) -> tuple[VehicleProfile | None, list[Diagnostic]]:
    """A shipped profile by name, or a profile file by path (``*.toml`` or a path with a
    directory). The profile is None when any diagnostic is an error."""
    report = load_profile_report(name_or_path)
    return report.profile, report.diagnostics


@functools.lru_cache(maxsize=1)
def default_profile() -> VehicleProfile:
    """The shipped ``generic`` profile; a broken one is an installation bug, so it raises.

    Cached: profiles are frozen values, and a lint over many files needs it once."""
    profile, diagnostics = load_profile(DEFAULT_PROFILE)
    if profile is None:
        details = "; ".join(d.message for d in diagnostics)
        raise RuntimeError(f"the shipped {DEFAULT_PROFILE!r} profile does not load: {details}")
    return profile


def load_profile_report(name_or_path: str) -> ProfileLoad:
    """Like ``load_profile``, with the findings grouped per file and each file's ``Source``."""
    return _Loader().load(name_or_path)


def profile_to_dict(profile: VehicleProfile) -> dict[str, Any]:
    """The resolved profile as plain data (JSON- and TOML-friendly: no None values)."""
    out: dict[str, Any] = {
        "name": profile.name,
        "description": profile.description,
        "backend": profile.backend,
    }
    if profile.extends is not None:
        out["extends"] = profile.extends
    out["path"] = str(profile.path)
    if profile.sources:
        out["sources"] = [str(p) for p in profile.sources]
    if profile.references:
        out["references"] = list(profile.references)
    out["element_kinds"] = _ordered(profile.element_kinds, KIND_ORDER)
    out["patterns"] = _ordered(profile.patterns, PATTERN_ORDER)
    out["onboard_patterns"] = _ordered(profile.onboard_patterns, PATTERN_ORDER)
    if profile.onboard_patterns:
        out["onboard_area"] = {p: profile.onboard_shape(p) for p in out["onboard_patterns"]}
    if profile.preferred_pattern is not None:
        out["preferred_pattern"] = profile.preferred_pattern
    out["known_members"] = sorted(profile.known_members)
    out["flags"] = dict(sorted(profile.flags.items()))
    out["substitutions"] = dict(profile.substitutions)
    out["frames"] = _fields(profile.frames)
    if profile.detection is not None:
        out["detection"] = {**_fields(profile.detection), "modes": list(profile.detection.modes)}
    out["limits"] = _fields(profile.limits)
    if profile.rangefinder is not None:
        out["rangefinder"] = _fields(profile.rangefinder)
    if profile.endurance is not None:
        endurance = _fields(profile.endurance)
        endurance["mode_power_w"] = dict(profile.endurance.mode_power_w)
        if not endurance["mode_power_w"]:
            del endurance["mode_power_w"]
        out["endurance"] = endurance
    motion = _fields(profile.motion)
    if profile.motion != Motion():
        out["motion"] = motion
    for table in FORMAT_TABLES:
        if table in profile.format_options:
            out[table] = _thaw(profile.format_options[table])
    modes: dict[str, Any] = {}
    for name in _ordered(profile.modes, MODE_ORDER):
        spec = _fields(profile.modes[name])
        spec.pop("name")
        if "altitude_range" in spec:
            spec["altitude_range"] = list(spec["altitude_range"])
        modes[name] = spec
    out["modes"] = modes
    return out


def describe_supports(profile: VehicleProfile) -> str:
    """One line: what the vehicle runs (modes, patterns, frames)."""
    modes = ", ".join(_ordered(profile.modes, MODE_ORDER))
    patterns = ", ".join(_ordered(profile.patterns, PATTERN_ORDER)) or "none"
    onboard = [
        p if profile.onboard_shape(p) == "polygon" else f"{p} ({profile.onboard_shape(p)}s)"
        for p in _ordered(profile.onboard_patterns, PATTERN_ORDER)
    ]
    frames = ["WGS84"]
    frames += ["projected CRS"] if profile.frames.projected else []
    frames += ["Local"] if profile.frames.local else []
    frames += ["objects"] if profile.frames.objects else []
    frames += ["run-time objects"] if profile.frames.runtime_objects else []
    line = f"modes {modes}; patterns {patterns}"
    if onboard:
        line += f" (on board: {', '.join(onboard)})"
    return line + f"; frames {', '.join(frames)}"


# --- loading ---------------------------------------------------------------------------------


@dataclass(repr=False)
class _File:
    """One file of the ``extends`` chain: its path, findings and parsed data."""

    path: Path
    result: ProfileFileResult
    data: dict[str, Any] | None = None

    @property
    def source(self) -> Source | None:
        return self.result.source


class _Loader:
    """One load: the chain of files, their findings, and the provenance of merged values."""

    def __init__(self) -> None:
        self.files: list[_File] = []

    def load(self, name_or_path: str) -> ProfileLoad:
        target = self._resolve_target(name_or_path)
        if target is None:
            return self._finish(None)
        self._read_chain(target)
        if self._has_errors():
            return self._finish(None)
        merged, provenance = self._merge()
        self._validate(merged, provenance)
        if self._has_errors():
            return self._finish(None)
        profile = _build(merged, self.files)
        for tokens, message, help_text in _consistency(merged):
            self._report(
                rules.INCONSISTENT_PROFILE,
                self._owner(provenance, tokens),
                tokens,
                message,
                help_text=help_text,
                merged=True,
            )
        self._check_names()
        return self._finish(None if self._has_errors() else profile)

    # -- resolution

    def _resolve_target(self, name_or_path: str) -> Path | None:
        if _looks_like_path(name_or_path):
            path = Path(name_or_path)
            problem = _path_problem(path)
            if problem is not None:
                self._orphan(
                    name_or_path,
                    rules.PROFILE_PATH_NOT_ALLOWED.at(
                        None,
                        f"the profile path {name_or_path} {problem}",
                        help=_PATH_HELP,
                    ),
                )
                return None
            if path.is_file():
                return path
            self._orphan(
                name_or_path,
                rules.UNKNOWN_PROFILE.at(
                    None,
                    f"no vehicle profile file at {name_or_path}",
                    help="give the path to an existing .toml profile, or a shipped profile "
                    f"name ({', '.join(available_profiles())})",
                ),
            )
            return None
        path = profiles_dir() / f"{name_or_path}.toml"
        if path.is_file():
            return path
        self._orphan(
            name_or_path,
            rules.UNKNOWN_PROFILE.at(
                None, f"unknown vehicle profile {name_or_path!r}", help=_names_help(name_or_path)
            ),
        )
        return None

    def _read_chain(self, target: Path) -> None:
        seen: set[Path] = set()
        path: Path | None = target
        while path is not None:
            key = path.resolve()
            if key in seen:
                chain = " → ".join(str(f.path) for f in self.files) + f" → {path}"
                self._report(
                    rules.PROFILE_EXTENDS_CYCLE,
                    self.files[-1],
                    ["extends"],
                    f"makes a loop: {chain}",
                    help_text="let one profile in the loop stand on its own",
                )
                return
            seen.add(key)
            file = self._read(path)
            if file.data is None:
                return
            # A name of the wrong type is reported by the schema on the merged data; a
            # missing one would silently be inherited, so it is checked per file.
            if "name" not in file.data:
                self._report(
                    rules.INVALID_PROFILE,
                    file,
                    [],
                    "the profile is missing the required key `name`",
                    help_text=f'add `name = "{path.stem}"` at the top of the file',
                )
            extends = file.data.get("extends")
            if extends is None:
                return
            if not isinstance(extends, str) or not extends:
                self._report(
                    rules.INVALID_PROFILE,
                    file,
                    ["extends"],
                    f"must be a profile name or a path to a .toml file, not {_describe(extends)}",
                    help_text='for example `extends = "generic"`',
                )
                return
            path = self._resolve_extends(file, extends)

    def _resolve_extends(self, file: _File, extends: str) -> Path | None:
        if _looks_like_path(extends):
            candidate = Path(extends)
            if not candidate.is_absolute():
                candidate = file.path.parent / candidate
            problem = _path_problem(candidate)
            if problem is not None:
                self._report(
                    rules.PROFILE_PATH_NOT_ALLOWED,
                    file,
                    ["extends"],
                    f"the path {extends!r} {problem}",
                    help_text=_PATH_HELP,
                )
                return None
            if candidate.is_file():
                return candidate
            self._report(
                rules.UNKNOWN_PROFILE,
                file,
                ["extends"],
                f"names {extends!r}, but there is no file {candidate}",
                help_text="paths in `extends` are relative to the extending profile's folder",
            )
            return None
        candidate = profiles_dir() / f"{extends}.toml"
        if candidate.is_file():
            return candidate
        self._report(
            rules.UNKNOWN_PROFILE,
            file,
            ["extends"],
            f"names the unknown vehicle profile {extends!r}",
            help_text=_names_help(extends),
        )
        return None

    def _read(self, path: Path) -> _File:
        from compiler import toml_input
        from compiler.fileio import read_regular

        file = _File(path, ProfileFileResult(str(path), None))
        self.files.append(file)
        try:
            text = read_regular(path, limit=toml_input.MAX_BYTES).decode("utf-8-sig")
        except (OSError, UnicodeDecodeError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            file.result.diagnostics.append(
                rules.INVALID_PROFILE.at(
                    None,
                    f"profile {path}: cannot be read: {reason}",
                    help="profiles are UTF-8 TOML files",
                ).with_span(Span.whole_file())
            )
            return file
        file.result.source = Source(str(path), text)
        try:
            file.data = toml_input.parse(text)
        except toml_input.TooDeep as exc:
            file.result.diagnostics.append(
                rules.PROFILE_TOO_DEEP.at(
                    None,
                    f"profile {path}: {exc}",
                    offset=exc.offset,
                    help="profile values are numbers, strings, booleans and short arrays",
                ).with_span(file.result.source.span(exc.offset, min(exc.offset + 1, len(text))))
            )
            return file
        except toml_input.HugeNumber as exc:
            file.result.diagnostics.append(
                rules.PROFILE_NUMBER_OUT_OF_RANGE.at(
                    None,
                    f"profile {path}: {exc}: a profile number must be finite and fit in 64 bits",
                    offset=exc.offset,
                    help="give the vehicle's real figure",
                ).with_span(file.result.source.span(exc.offset, min(exc.offset + 1, len(text))))
            )
            return file
        except toml_input.TOMLDecodeError as exc:
            message, offset = _toml_error(str(exc), file.result.source)
            file.result.diagnostics.append(
                rules.INVALID_PROFILE.at(
                    None,
                    f"profile {path}: invalid TOML: {message}",
                    offset=offset,
                    help="see https://toml.io for the syntax",
                ).with_span(file.result.source.span(offset, min(offset + 1, len(text))))
            )
            return file
        for tokens, what in toml_input.bad_numbers(file.data):
            self._report(
                rules.PROFILE_NUMBER_OUT_OF_RANGE,
                file,
                tokens,
                f"is {what}: a profile number must be finite and fit in 64 bits",
                help_text="give the vehicle's real figure, or leave the key out for no limit",
            )
        return file

    # -- merging and validation

    def _merge(self) -> tuple[dict[str, Any], dict[str, int]]:
        """Merge base first; ``provenance`` maps every JSON pointer to the file that set it."""
        merged: dict[str, Any] = {}
        provenance: dict[str, int] = {}
        for index in range(len(self.files) - 1, -1, -1):
            data = dict(self.files[index].data or {})
            data.pop("extends", None)
            _merge_into(merged, data, index, "", provenance)
        return merged, provenance

    def _validate(self, merged: dict[str, Any], provenance: dict[str, int]) -> None:
        problems = _schema_problems(merged)
        # Keys that resemble no known key are one warning per file and are dropped; a
        # near miss (`velocty`) stays an error: the key meant would silently be missing.
        strays = [p for p in problems if p.unknown and p.near is None]
        by_file: dict[int, list[_Problem]] = {}
        for problem in strays:
            owner = self._owner(provenance, problem.tokens)
            by_file.setdefault(self.files.index(owner), []).append(problem)
        for index, group in sorted(by_file.items()):
            names = [_short(_toml_key(p.tokens)) for p in group]
            shown = ", ".join(f"`{n}`" for n in names[:_LISTED])
            more = f" and {len(names) - _LISTED} more" if len(names) > _LISTED else ""
            self._report(
                rules.UNKNOWN_PROFILE_KEYS,
                self.files[index],
                group[0].tokens,
                f"{_count(len(names), 'unknown key')} ignored: {shown}{more}",
                help_text=group[0].help,
                key=True,
            )
        for problem in strays:
            _drop(merged, problem.tokens)
        for problem in problems:
            if problem in strays:
                continue
            self._report(
                rules.INVALID_PROFILE,
                self._owner(provenance, problem.tokens),
                problem.tokens,
                problem.message,
                help_text=problem.help,
                key=problem.key,
                merged=True,
            )

    def _check_names(self) -> None:
        for file in self.files:
            name = (file.data or {}).get("name")
            if isinstance(name, str) and name != file.path.stem:
                self._report(
                    rules.PROFILE_NAME_MISMATCH,
                    file,
                    ["name"],
                    f"the profile is named {name!r} but its file is {file.path.name}",
                    help_text=f"`--target {file.path.stem}` finds this file; rename the file "
                    "or the profile so that they match",
                )

    # -- reporting

    def _owner(self, provenance: dict[str, int], tokens: list[str | int]) -> _File:
        """The file that set the value at ``tokens`` (or its nearest set ancestor)."""
        for cut in range(len(tokens), -1, -1):
            index = provenance.get(jp.from_path(tokens[:cut]))
            if index is not None:
                return self.files[index]
        return self.files[0]

    def _report(
        self,
        rule: Rule,
        file: _File,
        tokens: list[str | int],
        message: str,
        *,
        help_text: str | None = None,
        key: bool = False,
        merged: bool = False,
    ) -> None:
        """Report at ``tokens`` in ``file``; ``merged``: found in the merged data, so a value
        from a base profile is shown as inherited by the profile being loaded."""
        where = f" `{_toml_key(tokens)}`" if tokens else ""
        top = self.files[0]
        inherited = merged and file is not top
        notes = (f"inherited by {top.path} through `extends`",) if inherited else ()
        diagnostic = rule.at(
            jp.from_path(tokens),
            f"profile {file.path}{where}: {message}",
            key=key,
            help=help_text,
            notes=notes,
        )
        if file.source is not None:
            start, end = _locate(file.source.text, tokens, key=key)
            diagnostic = diagnostic.with_span(file.source.span(start, end))
        file.result.diagnostics.append(diagnostic)

    def _orphan(self, label: str, diagnostic: Diagnostic) -> None:
        self.files.append(
            _File(
                Path(label),
                ProfileFileResult(label, None, [diagnostic.with_span(Span.whole_file())]),
            )
        )

    def _has_errors(self) -> bool:
        return any(d.severity is Severity.ERROR for f in self.files for d in f.result.diagnostics)

    def _finish(self, profile: VehicleProfile | None) -> ProfileLoad:
        return ProfileLoad(profile, tuple(f.result for f in self.files))


def _merge_into(
    target: dict[str, Any], src: Mapping[str, Any], index: int, prefix: str, prov: dict[str, int]
) -> None:
    for key, value in src.items():
        ptr = jp.join(prefix, key)
        current = target.get(key)
        if value is False and isinstance(current, dict):
            # `Table = false` removes an inherited table (e.g. a mode the variant lacks).
            del target[key]
            _forget(prov, ptr)
        elif isinstance(value, dict) and isinstance(current, dict):
            prov[ptr] = index
            _merge_into(current, value, index, ptr, prov)
        else:
            _forget(prov, ptr)
            target[key] = copy.deepcopy(value)
            _mark(value, ptr, index, prov)


def _mark(value: Any, ptr: str, index: int, prov: dict[str, int]) -> None:
    prov[ptr] = index
    if isinstance(value, dict):
        for key, item in value.items():
            _mark(item, jp.join(ptr, key), index, prov)
    elif isinstance(value, list):
        for i, item in enumerate(value):
            _mark(item, jp.join(ptr, i), index, prov)


def _forget(prov: dict[str, int], ptr: str) -> None:
    for known in [p for p in prov if p == ptr or p.startswith(ptr + "/")]:
        del prov[known]


# --- schema ----------------------------------------------------------------------------------


@dataclass(frozen=True, repr=False)
class _Problem:
    """A schema finding in a profile, before it is given a position."""

    tokens: list[str | int]
    message: str
    help: str | None = None
    key: bool = False
    unknown: bool = False  # a key the schema does not have
    near: str | None = None  # the known key it is a near miss of


def _schema_problems(data: dict[str, Any]) -> list[_Problem]:
    path = grammar_file(SCHEMA_FILE)
    # The command line remembers which profile values the validator accepted, so loading
    # an unchanged profile does not import jsonschema_rs (compiler.runcache).
    key = runcache.verdict_key("jsonschema_rs", path, data)
    if key is not None and runcache.lookup("valid", key) is True:
        return []
    schema = json.loads(path.read_text(encoding="utf-8"))
    try:
        import jsonschema_rs

        if jsonschema_rs.validator_for(schema).is_valid(data):
            if key is not None:
                runcache.remember("valid", key, True)
            return []
    except Exception:
        pass  # e.g. a TOML date it cannot convert: the reference validator explains
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    problems: list[_Problem] = []
    for error in sorted(validator.iter_errors(data), key=lambda e: [str(t) for t in e.path]):
        # jsonschema reports `required` once per missing key, each listing them all.
        problems.extend(p for p in _explain(error) if p not in problems)
    return problems


_X_MESSAGE_VALIDATORS = {"not", "maxProperties", "minItems", "maxItems", "pattern"}


def _explain(error: Any) -> list[_Problem]:
    """Turn one jsonschema error into human messages (with "did you mean")."""
    tokens: list[str | int] = list(error.absolute_path)
    kind = error.validator
    schema = error.schema if isinstance(error.schema, dict) else {}
    instance = error.instance
    if kind == "additionalProperties" and isinstance(instance, dict):
        known = list(schema.get("properties", {}))
        where = f"[{_toml_key(tokens)}]" if tokens else "the profile"
        out = []
        for extra in (k for k in instance if k not in known):
            close = difflib.get_close_matches(extra, known, n=1, cutoff=0.6)
            hint = f"did you mean `{close[0]}`? " if close else ""
            out.append(
                _Problem(
                    [*tokens, extra],
                    f"unknown key in {where}",
                    f"{hint}known keys here: {', '.join(known)}",
                    key=True,
                    # A table keyed by mode or pattern names takes only the language's:
                    # any other name is an error (AUV440), never an ignorable extra.
                    unknown=not set(known) <= _VOCABULARY,
                    near=close[0] if close else None,
                )
            )
        return out
    if kind == "required" and isinstance(instance, dict):
        where = f"[{_toml_key(tokens)}]" if tokens else "the profile"
        return [
            _Problem(
                tokens,
                f"{where} is missing the required key `{name}`",
                f"add `{name} = ...`" + (" (or `extends` another profile)" if not tokens else ""),
            )
            for name in error.validator_value
            if name not in instance
        ]
    if kind == "type":
        return [
            _Problem(
                tokens, f"must be {_type_words(error.validator_value)}, not {_describe(instance)}"
            )
        ]
    if kind == "enum":
        options = [str(v) for v in error.validator_value]
        close = (
            difflib.get_close_matches(instance, options, n=1, cutoff=0.5)
            if isinstance(instance, str)
            else []
        )
        hint = f"did you mean {close[0]!r}? " if close else ""
        return [
            _Problem(
                tokens,
                f"{_describe(instance)} is not allowed here",
                f"{hint}allowed: {', '.join(options)}",
            )
        ]
    if kind in {"minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"}:
        words = {
            "minimum": "at least",
            "exclusiveMinimum": "greater than",
            "maximum": "at most",
            "exclusiveMaximum": "less than",
        }[kind]
        return [_Problem(tokens, f"must be {words} {error.validator_value}, not {instance}")]
    if kind == "uniqueItems":
        return [_Problem(tokens, "lists the same value twice", "remove the repeated entry")]
    if kind == "minLength":
        return [_Problem(tokens, "must not be empty")]
    if kind in _X_MESSAGE_VALIDATORS and "x-message" in schema:
        return [_Problem(tokens, str(schema["x-message"]))]
    return [_Problem(tokens, error.message)]


def _type_words(expected: Any) -> str:
    names = {
        "number": "a number",
        "integer": "a whole number",
        "string": "a string",
        "boolean": "true or false",
        "object": "a table",
        "array": "an array",
    }
    if isinstance(expected, list):
        return " or ".join(names.get(e, e) for e in expected)
    return names.get(expected, str(expected))


def _describe(value: Any) -> str:
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, int | float):
        return f"the number {value}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "an array"
    return f"a {type(value).__name__} ({value})"


# --- what the schema cannot say ----------------------------------------------------------------


def _consistency(data: dict[str, Any]) -> Iterator[tuple[list[str | int], str, str | None]]:
    """Cross-field checks on schema-valid merged data: (key path, message, help)."""
    limits = data.get("limits", {})
    modes = data.get("modes", {})
    supported = set(modes) | {"Auto"}
    lo, hi, cruise = limits.get("min_speed"), limits.get("max_speed"), limits.get("cruise_speed")
    if lo is not None and hi is not None and lo > hi:
        yield ["limits", "min_speed"], f"min_speed {lo} m/s is above max_speed {hi} m/s", None
    if cruise is not None and (
        (lo is not None and cruise < lo) or (hi is not None and cruise > hi)
    ):
        yield (
            ["limits", "cruise_speed"],
            f"cruise_speed {cruise} m/s is outside the speed envelope {_envelope(lo, hi)}",
            None,
        )
    min_alt, max_alt = limits.get("min_altitude"), limits.get("max_altitude")
    if min_alt is not None and max_alt is not None and min_alt >= max_alt:
        yield (
            ["limits", "min_altitude"],
            f"min_altitude {min_alt} m is not below max_altitude {max_alt} m",
            None,
        )
    ranges = data.get("rangefinder", {})
    near, far = ranges.get("min_range"), ranges.get("max_range")
    if near is not None and far is not None and near >= far:
        yield (
            ["rangefinder", "min_range"],
            f"min_range {near} m is not below max_range {far} m",
            None,
        )
    max_depth = limits.get("max_depth")
    for name, spec in modes.items():
        base = ["modes", name]
        velocity = spec.get("velocity")
        if velocity is not None and (
            (lo is not None and velocity < lo) or (hi is not None and velocity > hi)
        ):
            yield (
                [*base, "velocity"],
                f"the default velocity {velocity} m/s is outside the speed envelope "
                f"{_envelope(lo, hi)}",
                "choose a default within [limits] min_speed..max_speed",
            )
        window = spec.get("altitude_range")
        if window is not None and window[0] >= window[1]:
            yield (
                [*base, "altitude_range"],
                f"altitude_range {window} must be [min, max] with min < max",
                None,
            )
            window = None
        up = spec.get("up")
        if up is not None and up > 0 and window is not None and not window[0] <= up <= window[1]:
            yield (
                [*base, "up"],
                f"the default altitude {up} m is outside the mode's altitude_range "
                f"{window[0]}–{window[1]} m",
                None,
            )
        if up is not None and up < 0 and max_depth is not None and -up > max_depth:
            yield (
                [*base, "up"],
                f"the default depth {-up} m is beyond the depth rating {max_depth} m",
                None,
            )
        spacing, swath = spec.get("polygon_distance"), spec.get("swath")
        if spacing is not None and swath is not None and spacing > swath:
            yield (
                [*base, "polygon_distance"],
                f"the default track spacing {spacing} m is wider than the swath {swath} m: "
                "the survey would leave gaps",
                "make polygon_distance at most the swath (less, for overlap)",
            )
    patterns = set(data.get("patterns", [])) | set(data.get("onboard_patterns", []))
    preferred = data.get("preferred_pattern")
    if preferred is not None and preferred not in patterns:
        yield (
            ["preferred_pattern"],
            f"{preferred!r} is neither in `patterns` nor in `onboard_patterns`",
            None,
        )
    onboard = set(data.get("onboard_patterns", []))
    for pattern in data.get("onboard_area", {}):
        if pattern not in onboard:
            yield (
                ["onboard_area", pattern],
                f"{pattern!r} has an on-board area shape but is not in `onboard_patterns`",
                None,
            )
    for source_mode, target_mode in data.get("substitutions", {}).items():
        if source_mode in supported:
            yield (
                ["substitutions", source_mode],
                f"the vehicle supports {source_mode}, so a substitution for it never applies",
                "remove the entry",
            )
        elif target_mode not in supported:
            yield (
                ["substitutions", source_mode],
                f"substitutes {target_mode}, which this vehicle does not support either",
                f"supported modes: {', '.join(_ordered(supported, MODE_ORDER))}",
            )
    endurance = data.get("endurance")
    if endurance is not None:
        has_hours = "hours_at_cruise" in endurance
        has_power = "hotel_power_w" in endurance or "propulsion_power_w" in endurance
        if not has_hours and not ("battery_wh" in endurance and has_power):
            yield (
                ["endurance"],
                "cannot tell how long the vehicle lasts",
                "give hours_at_cruise, or battery_wh with hotel_power_w and propulsion_power_w",
            )
    frames = data.get("frames", {})
    if frames.get("runtime_objects", False) and not frames.get("objects", True):
        yield (
            ["frames", "runtime_objects"],
            "run-time object frames need object frames (`objects = true`)",
            None,
        )


def _envelope(lo: float | None, hi: float | None) -> str:
    return f"{lo if lo is not None else 0}–{hi if hi is not None else '∞'} m/s"


# --- building the dataclasses ------------------------------------------------------------------


def _build(data: dict[str, Any], files: list[_File]) -> VehicleProfile:
    modes = {"Auto": ModeSpec("Auto")}
    for name, spec in data.get("modes", {}).items():
        if name == "Auto":
            continue
        window = spec.get("altitude_range")
        modes[name] = ModeSpec(
            name=name,
            velocity=_num(spec.get("velocity")),
            up=_num(spec.get("up")),
            polygon_distance=_num(spec.get("polygon_distance")),
            swath=_num(spec.get("swath")),
            altitude_range=None if window is None else (float(window[0]), float(window[1])),
        )
    limits = Limits(**{k: _num(v) for k, v in data.get("limits", {}).items()})
    endurance: Endurance | None = None
    if "endurance" in data:
        raw = dict(data["endurance"])
        powers = FrozenMap({k: float(v) for k, v in raw.pop("mode_power_w", {}).items()})
        endurance = Endurance(mode_power_w=powers, **{k: float(v) for k, v in raw.items()})
    raw_motion = dict(data.get("motion", {}))
    motion = Motion(
        **{k: (v if isinstance(v, bool | str) else float(v)) for k, v in raw_motion.items()}
    )
    top = files[0]
    extends = (top.data or {}).get("extends")
    return VehicleProfile(
        name=data["name"],
        description=data["description"],
        backend=data["backend"],
        path=top.path,
        modes=FrozenMap(modes),
        limits=limits,
        endurance=endurance,
        frames=Frames(**data.get("frames", {})),
        element_kinds=frozenset(data.get("element_kinds", KIND_ORDER)),
        patterns=frozenset(data.get("patterns", ())),
        onboard_patterns=frozenset(data.get("onboard_patterns", ())),
        preferred_pattern=data.get("preferred_pattern"),
        substitutions=FrozenMap(data.get("substitutions", {})),
        known_members=frozenset(data.get("known_members", ())),
        flags=FrozenMap(data.get("flags", {})),
        extends=extends if isinstance(extends, str) else None,
        onboard_area=FrozenMap(data.get("onboard_area", {})),
        references=tuple(data.get("references", ())),
        sources=tuple(f.path for f in files),
        format_options=FrozenMap({k: _freeze(data[k]) for k in FORMAT_TABLES if k in data}),
        rangefinder=(
            Rangefinder(**{k: float(v) for k, v in data["rangefinder"].items()})
            if "rangefinder" in data
            else None
        ),
        motion=motion,
        detection=(
            Detection(**{k: tuple(v) if k == "modes" else v for k, v in data["detection"].items()})
            if "detection" in data
            else None
        ),
    )


def _freeze(value: Any) -> Any:
    """Tables → FrozenMap, arrays → tuples, so the profile stays a hashable value."""
    if isinstance(value, Mapping):
        return FrozenMap({k: _freeze(v) for k, v in value.items()})
    if isinstance(value, list | tuple):
        return tuple(_freeze(v) for v in value)
    return value


def _thaw(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _thaw(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return [_thaw(v) for v in value]
    return value


def _num(value: Any) -> float | None:
    return None if value is None else float(value)


def _fields(obj: Any) -> dict[str, Any]:
    return {
        k: v
        for k, v in vars(obj).items()
        if v is not None and not isinstance(v, Mapping) and not k.startswith("_")
    }


def _ordered(items: Any, order: tuple[str, ...]) -> list[str]:
    rank = {name: i for i, name in enumerate(order)}
    return sorted(items, key=lambda n: (rank.get(n, len(order)), n))


# --- names, paths, messages ------------------------------------------------------------------


_VOCABULARY = frozenset((*MODE_ORDER, *PATTERN_ORDER))
_PATH_HELP = "a profile path must name a regular file ending in .toml; or give a shipped name"
_LISTED = 10  # unknown keys named in the AUV445 message
_SHORT = 40  # code points of one key shown there


def _path_problem(path: Path) -> str | None:
    """Why ``path`` may not be read as a profile (symbolic links followed), or None; a
    missing file is None too: the caller reports an unknown profile."""
    from compiler import toml_input
    from compiler.fileio import kind_of

    try:
        info = path.stat()
    except (OSError, ValueError):
        return None
    if not stat.S_ISREG(info.st_mode):
        return f"is {kind_of(info.st_mode)}, not a profile file"
    real = Path(os.path.realpath(path))
    if real.suffix.lower() != ".toml":
        link = "" if real.name == path.name else f" (a link to {real})"
        return f"names a file{link} whose name does not end in .toml"
    if info.st_size > toml_input.MAX_BYTES:
        return f"is larger than {toml_input.MAX_BYTES // 1024} KiB; profiles are a few KiB"
    return None


def _drop(data: dict[str, Any], tokens: list[str | int]) -> None:
    parent: Any = data
    for token in tokens[:-1]:
        parent = parent[token]
    parent.pop(tokens[-1], None)


def _short(text: str) -> str:
    return text if len(text) <= _SHORT else text[: _SHORT - 1] + "…"


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _looks_like_path(value: str) -> bool:
    return value.endswith(".toml") or "/" in value or "\\" in value


def _names_help(name: str) -> str:
    names = available_profiles()
    # Case-insensitively: REMUS100 is remus100 to a person, not a distant string.
    by_lower = {n.lower(): n for n in names}
    close = difflib.get_close_matches(name.lower(), list(by_lower), n=1, cutoff=0.6)
    hint = f"did you mean {by_lower[close[0]]!r}? " if close else ""
    return f"{hint}available profiles: {', '.join(names)}; or give a path to a .toml file"


# The patterns of this module are strings: re compiles each on first use (and caches it),
# and only a profile with a problem to point at uses them; loading one does not.
_BARE_KEY = r"^[A-Za-z0-9_-]+$"


def _toml_key(tokens: list[str | int]) -> str:
    """``["modes", "Photo", "altitude_range", 1]`` → ``modes.Photo.altitude_range[1]``."""
    out = ""
    for token in tokens:
        if isinstance(token, int):
            out += f"[{token}]"
            continue
        part = token if re.match(_BARE_KEY, token) else json.dumps(token, ensure_ascii=False)
        out += f".{part}" if out else part
    return out


_TOML_POSITION = r"\s*\(at line (\d+), column (\d+)\)\s*$"
_TOML_AT_END = r"\s*\(at end of document\)\s*$"


def _toml_error(message: str, source: Source) -> tuple[str, int]:
    """tomllib's message without its position suffix, and the code-point offset it names."""
    found = re.search(_TOML_POSITION, message)
    if found:
        line, column = int(found.group(1)), int(found.group(2))
        starts = source.line_starts
        line_start = starts[min(line, len(starts)) - 1]
        return message[: found.start()], min(line_start + column - 1, len(source.text))
    found = re.search(_TOML_AT_END, message)
    if found:
        return message[: found.start()] + " at the end of the file", len(source.text)
    return message, 0


# --- locating a key path in TOML text --------------------------------------------------------

_KEY_PART = r"""(?:[A-Za-z0-9_-]+|"(?:[^"\\]|\\.)*"|'[^']*')"""
_DOTTED = rf"{_KEY_PART}(?:[ \t]*\.[ \t]*{_KEY_PART})*"
_HEADER = rf"[ \t]*\[\[?[ \t]*({_DOTTED})[ \t]*\]\]?"
_KEYVAL = rf"[ \t]*({_DOTTED})[ \t]*=[ \t]*"


@dataclass(frozen=True, eq=False, repr=False)
class _Entry:
    """A key or table header of the TOML text, with the offsets of its key and value."""

    path: tuple[str, ...]
    key: tuple[int, int]
    value: tuple[int, int]
    header: bool


def _locate(text: str, tokens: list[str | int], *, key: bool) -> tuple[int, int]:
    """Offsets of the key (``key``) or value at ``tokens`` in TOML text; the nearest
    enclosing key or table header when the exact key is absent (e.g. a missing key)."""
    entries = _toml_entries(text)
    wanted = tuple(str(t) for t in tokens if isinstance(t, str))
    if not wanted:
        named = [e for e in entries if e.path == ("name",)]
        return named[0].key if named else (0, 0)
    for cut in range(len(wanted), 0, -1):
        prefix = wanted[:cut]
        exact = [e for e in entries if e.path == prefix]
        if exact:
            entry = next((e for e in exact if not e.header), exact[0])
            if cut == len(wanted) and not key and not entry.header:
                return entry.value
            return entry.key
        implied = [e for e in entries if e.path[:cut] == prefix]
        if implied:
            return implied[0].key
    return (0, 0)


def _toml_entries(text: str) -> list[_Entry]:
    """Every table header and key/value line, with the full key path it defines.

    A line scanner, not a parser: the text has already parsed, and this only needs to skip
    multi-line strings and arrays so that their contents are not taken for keys."""
    entries: list[_Entry] = []
    table: tuple[str, ...] = ()
    open_string: str | None = None
    depth = 0
    offset = 0
    for line in text.splitlines(keepends=True):
        start, offset = offset, offset + len(line)
        body = line.rstrip("\r\n")
        if open_string is not None:
            if open_string in body:
                open_string, _, _ = _scan(body[body.index(open_string) + 3 :], 0)
            continue
        if depth > 0:
            open_string, delta, _ = _scan(body, depth)
            depth = max(0, depth + delta)
            continue
        stripped = body.strip()
        if not stripped or stripped.startswith("#"):
            continue
        header = re.match(_HEADER, body)
        if header and stripped.startswith("["):
            table = _parts(header.group(1))
            span = (start + header.start(1), start + header.end(1))
            entries.append(_Entry(table, span, span, True))
            continue
        keyval = re.match(_KEYVAL, body)
        if not keyval:
            continue
        path = table + _parts(keyval.group(1))
        value_start = keyval.end()
        open_string, delta, value_end = _scan(body[value_start:], 0)
        depth = max(0, delta)
        entries.append(
            _Entry(
                path,
                (start + keyval.start(1), start + keyval.end(1)),
                (start + value_start, start + value_start + value_end),
                False,
            )
        )
    return entries


def _parts(dotted: str) -> tuple[str, ...]:
    out = []
    for match in re.finditer(_KEY_PART, dotted):
        part = match.group(0)
        if part.startswith('"'):
            part = json.loads(part)
        elif part.startswith("'"):
            part = part[1:-1]
        out.append(part)
    return tuple(out)


def _scan(value: str, depth: int) -> tuple[str | None, int, int]:
    """Scan a value fragment: (unclosed triple quote or None, bracket depth change, end of the
    value before any comment and trailing blanks)."""
    i, delta, end = 0, 0, 0
    while i < len(value):
        ch = value[i]
        if value.startswith(('"""', "'''"), i):
            quote = value[i : i + 3]
            close = value.find(quote, i + 3)
            if close == -1:
                return quote, delta, len(value.rstrip())
            i = close + 3
            end = i
            continue
        if ch in "\"'":
            j = i + 1
            while j < len(value) and value[j] != ch:
                j += 2 if ch == '"' and value[j] == "\\" else 1
            i = j + 1
            end = min(i, len(value))
            continue
        if ch == "#":
            break
        if ch in "[{":
            delta += 1
        elif ch in "]}":
            delta -= 1
        i += 1
        if not ch.isspace():
            end = i
    return None, delta, end


__all__ = [
    "DEFAULT_PROFILE",
    "FORMAT_TABLES",
    "Endurance",
    "Frames",
    "FrozenMap",
    "Limits",
    "ModeSpec",
    "Motion",
    "ProfileFileResult",
    "ProfileLoad",
    "VehicleProfile",
    "available_profiles",
    "default_profile",
    "describe_supports",
    "load_profile",
    "load_profile_report",
    "profile_to_dict",
    "profiles_dir",
]
