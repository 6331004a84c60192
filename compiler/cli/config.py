"""Project configuration: ``[tool.auvc]`` in ``pyproject.toml`` or ``auvc.toml``.

The configuration is found by walking up from the current directory; in one directory
``auvc.toml`` (top-level keys) wins over ``pyproject.toml`` (the ``[tool.auvc]`` table),
and a ``pyproject.toml`` without that table is passed over, as ruff does. ``--config``
names a file explicitly and ``--isolated`` ignores all of them.

Keys: ``select``, ``extend-select``, ``ignore`` (codes, prefixes such as ``AUV2``, rule
names or ``ALL``), ``include`` and ``exclude`` (gitignore-style patterns, relative to the
configuration's directory), ``per-file-ignores`` (pattern → codes), ``output-format``,
``target`` (the default vehicle profile: a shipped name, or a path relative to the
configuration's directory) and ``bounds`` (a table of resource bounds, see
``compiler.bounds``). Unknown keys and unknown rule selectors are errors with "did you
mean".

Rule selection is layered like ruff's: the configuration's ``select``/``ignore`` first,
then the command line's; a ``--select`` on the command line starts afresh, while
``--ignore`` and ``--extend-select`` add to what the configuration chose.

Configuration files are input like missions: only regular files of at most 1 MiB are
read, nesting is bounded (``compiler.toml_input``), a message never quotes the file, and
a ``target`` path is checked by the profile loader like ``--target`` (a regular file
named ``*.toml``, AUV448).

This module must not print or exit: it raises ``ConfigError`` with a message for the CLI.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

CONFIG_FILES = ("auvc.toml", "pyproject.toml")
KEYS = (
    "select",
    "extend-select",
    "ignore",
    "include",
    "exclude",
    "per-file-ignores",
    "output-format",
    "target",
    "bounds",
)


class ConfigError(Exception):
    """A configuration or rule-selection problem; the message is for the user."""


@dataclass(frozen=True)
class Config:
    """The settings of one configuration file (or the defaults, with ``path`` None)."""

    path: Path | None = None
    root: Path = Path()  # patterns are relative to this directory
    select: tuple[str, ...] | None = None  # None: not set, every rule
    extend_select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()
    include: tuple[str, ...] = ()
    exclude: tuple[str, ...] = ()
    per_file_ignores: tuple[tuple[str, tuple[str, ...]], ...] = ()
    output_format: str | None = None
    target: str | None = None  # a profile name, or a path already made absolute
    # [tool.auvc.bounds]: resource bounds (compiler.bounds), checked when read.
    bounds: Mapping[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class Selection:
    """What the pipeline receives: ``select`` empty means every rule."""

    select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()


def find_config(start: Path) -> Path | None:
    """The nearest ``auvc.toml``, or ``pyproject.toml`` with ``[tool.auvc]``, from ``start`` up."""
    for directory in (start, *start.parents):
        auvc = directory / "auvc.toml"
        if auvc.is_file():
            return auvc
        pyproject = directory / "pyproject.toml"
        if pyproject.is_file() and _has_tool_table(pyproject):
            return pyproject
    return None


def _has_tool_table(pyproject: Path) -> bool:
    # A cheap textual test first: most pyproject files have no [tool.auvc] and should not
    # cost a TOML parse on every start.
    try:
        text = _read_text(pyproject)
    except (OSError, UnicodeDecodeError):
        return False
    if not re.search(r"^\s*\[\s*tool\s*\.\s*auvc\s*[\].]", text, re.MULTILINE):
        return False
    return "auvc" in _parse(pyproject, text).get("tool", {})


def _read_text(path: Path) -> str:
    """A configuration file's text: a regular file of at most ``toml_input.MAX_BYTES``."""
    from compiler import toml_input
    from compiler.fileio import read_regular

    return read_regular(path, limit=toml_input.MAX_BYTES).decode("utf-8")


def _parse(path: Path, text: str) -> dict[str, Any]:
    from compiler import toml_input

    try:
        return toml_input.parse(text)
    except (toml_input.TooDeep, toml_input.HugeNumber) as error:
        raise ConfigError(f"{path}: {error}; a configuration holds lists of strings") from None
    except toml_input.TOMLDecodeError as error:
        # tomllib's message names the line and column and quotes nothing of the file.
        raise ConfigError(f"{path}: invalid TOML: {error}") from None


def load_config(path: Path) -> Config:
    """Read one configuration file; ``pyproject.toml`` files are read from ``[tool.auvc]``."""
    try:
        text = _read_text(path)
    except FileNotFoundError:
        raise ConfigError(f"configuration file {path} does not exist") from None
    except OSError as error:
        raise ConfigError(
            f"cannot read configuration file {path}: {error.strerror or error}"
        ) from None
    except UnicodeDecodeError as error:
        raise ConfigError(f"cannot read configuration file {path}: {error}") from None
    data = _parse(path, text)
    where = str(path)
    if path.name == "pyproject.toml":
        data = data.get("tool", {}).get("auvc", {})
        where = f"{path} [tool.auvc]"
    return from_mapping(data, path=path, where=where)


def from_mapping(data: Mapping[str, Any], *, path: Path | None, where: str) -> Config:
    """Validate the keys and values of a configuration table."""
    for key in data:
        if key not in KEYS:
            import difflib

            close = difflib.get_close_matches(key.replace("_", "-"), KEYS, n=1, cutoff=0.6)
            hint = f" Did you mean `{close[0]}`?" if close else f" Known keys: {', '.join(KEYS)}."
            raise ConfigError(f"{where}: unknown key `{key}`.{hint}")
    root = path.parent.resolve() if path is not None else Path.cwd()

    def strings(key: str) -> tuple[str, ...] | None:
        if key not in data:
            return None
        value = data[key]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ConfigError(
                f'{where}: `{key}` must be a list of strings, e.g. {key} = ["AUV2"]'
                if key in ("select", "extend-select", "ignore")
                else f'{where}: `{key}` must be a list of strings, e.g. {key} = ["*.geojson"]'
            )
        return tuple(value)

    select = strings("select")
    extend_select = strings("extend-select") or ()
    ignore = strings("ignore") or ()
    for key, selectors in (("select", select or ()), ("extend-select", extend_select)):
        check_selectors(selectors, f"{where} `{key}`")
    check_selectors(ignore, f"{where} `ignore`")

    per_file: list[tuple[str, tuple[str, ...]]] = []
    raw = data.get("per-file-ignores", {})
    if not isinstance(raw, dict):
        raise ConfigError(
            f'{where}: `per-file-ignores` must be a table, e.g. "tests/**" = ["AUV230"]'
        )
    for pattern, codes in raw.items():
        if not isinstance(codes, list) or not all(isinstance(c, str) for c in codes):
            raise ConfigError(
                f"{where}: `per-file-ignores` entry {pattern!r} must be a list of codes"
            )
        check_selectors(codes, f"{where} `per-file-ignores` {pattern!r}")
        per_file.append((pattern, tuple(codes)))

    output_format = data.get("output-format")
    if output_format is not None:
        from compiler.cli.render import FORMATS

        if output_format not in FORMATS:
            raise ConfigError(
                f"{where}: unknown `output-format` {output_format!r}."
                + did_you_mean(str(output_format), FORMATS)
            )

    target = data.get("target")
    if target is not None:
        if not isinstance(target, str) or not target.strip():
            raise ConfigError(
                f'{where}: `target` must be a profile name or a path, e.g. target = "lauv"'
            )
        if (target.endswith(".toml") or "/" in target or "\\" in target) and not Path(
            target
        ).is_absolute():
            target = str(root / target)

    bounds = data.get("bounds", {})
    if not isinstance(bounds, dict):
        raise ConfigError(
            f"{where}: `bounds` must be a table, e.g. bounds = {{positions = 2000000}}"
        )
    from compiler.bounds import BoundError, Bounds

    try:
        Bounds().with_values(bounds, f"{where} bounds")
    except BoundError as error:
        raise ConfigError(str(error)) from None

    return Config(
        path=path,
        root=root,
        select=select,
        extend_select=extend_select,
        ignore=ignore,
        include=strings("include") or (),
        exclude=strings("exclude") or (),
        per_file_ignores=tuple(per_file),
        output_format=output_format,
        target=target,
        bounds=dict(bounds),
    )


def discover_config(cwd: Path, *, explicit: Path | None = None, isolated: bool = False) -> Config:
    """The configuration in force for a run started in ``cwd``."""
    if isolated:
        return Config(root=cwd.resolve())
    if explicit is not None:
        return load_config(explicit)
    found = find_config(cwd.resolve())
    return load_config(found) if found is not None else Config(root=cwd.resolve())


def did_you_mean(word: str, choices: Sequence[str] | Mapping[str, Any]) -> str:
    import difflib

    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" Did you mean {close[0]!r}?" if close else ""


def selector_problem(selector: str) -> str | None:
    """Why ``selector`` selects no rule (with a suggestion), or None when it is fine."""
    from compiler.rules import all_rules, lookup

    wanted = selector.strip()
    upper = wanted.upper()
    if upper == "ALL" or lookup(wanted) is not None:
        return None
    if re.fullmatch(r"AUV\d{0,3}", upper) and any(code.startswith(upper) for code in all_rules()):
        return None
    return f"unknown rule code or name {selector!r}.{rule_hint(wanted)}"


def rule_hint(word: str) -> str:
    """ " Did you mean 'AUV201'?" for a near miss of a rule code or name."""
    from compiler.rules import lookup, suggest

    upper = word.strip().upper()
    guess: str | None = None
    if upper.startswith("AUV"):
        # Letters typed for look-alike digits (AUV2O1) are the commonest code typo, and
        # plain string similarity cannot tell AUV201 from AUV231 for them.
        digits = upper[3:].translate(str.maketrans("OQDILS", "001115"))
        rule = lookup("AUV" + digits)
        guess = rule.code if rule is not None else suggest(upper)
    else:
        guess = suggest(word.strip())
    return f" Did you mean {guess!r}?" if guess else " Run `auvc rules` to list the rules."


def check_selectors(selectors: Sequence[str], where: str) -> None:
    for selector in selectors:
        problem = selector_problem(selector)
        if problem is not None:
            raise ConfigError(f"{where}: {problem}")


def split_selectors(values: Sequence[str] | None) -> tuple[str, ...] | None:
    """``["AUV1,AUV201", "AUV3"]`` (repeated or comma-separated flags) → a flat tuple."""
    if values is None:
        return None
    return tuple(part.strip() for value in values for part in value.split(",") if part.strip())


def resolve_selection(
    config: Config,
    *,
    select: tuple[str, ...] | None = None,
    extend_select: tuple[str, ...] = (),
    ignore: tuple[str, ...] = (),
) -> Selection:
    """Layer command-line selectors over the configuration's (see the module doc)."""
    for name, given in (("--select", select or ()), ("--extend-select", extend_select)):
        check_selectors(given, name)
    check_selectors(ignore, "--ignore")
    if select is not None:
        chosen, ignored = select, ignore
    else:
        chosen = config.select or ()
        ignored = config.ignore + ignore
    extended = config.extend_select + extend_select
    if chosen and extended:
        chosen = chosen + extended
    return Selection(select=tuple(chosen), ignore=tuple(ignored))


@dataclass(frozen=True)
class PerFileIgnores:
    """``per-file-ignores`` compiled: which extra codes to ignore for a given file."""

    root: Path
    entries: tuple[tuple[Any, tuple[str, ...]], ...]  # (compiled pathspec, codes)

    @classmethod
    def from_config(cls, config: Config) -> PerFileIgnores:
        if not config.per_file_ignores:
            return cls(config.root, ())
        from pathspec import GitIgnoreSpec

        return cls(
            config.root,
            tuple(
                (GitIgnoreSpec.from_lines([pattern]), codes)
                for pattern, codes in config.per_file_ignores
            ),
        )

    def codes_for(self, display: str, path: Path | None) -> tuple[str, ...]:
        if not self.entries:
            return ()
        candidate = _relative_to_root(path if path is not None else Path(display), self.root)
        return tuple(
            code for spec, codes in self.entries if spec.match_file(candidate) for code in codes
        )


def _relative_to_root(path: Path, root: Path) -> str:
    absolute = Path(os.path.abspath(path))
    try:
        return absolute.relative_to(root).as_posix()
    except ValueError:
        return path.as_posix()
