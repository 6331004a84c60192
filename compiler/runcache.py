"""What the command line keeps between runs, beside auvc's bytecode: results of pure work
that every start would otherwise redo, each keyed by the whole of its input.

Three tables, in one file:

- ``methods``: the source text of a method ``dataclasses`` generates → its code. ``@dataclass``
  writes each class's ``__init__``, ``__repr__``, ``__eq__``, ``__hash__`` and frozen
  ``__setattr__``/``__delattr__`` as text and compiles it while the module is imported;
  Python caches the bytecode of modules, never of this text, so every process compiled
  about 370 functions again: 40 ms of CPU in an ``auvc lint`` of a small file, a quarter of
  its run (``bench/startup.py``; CPython gh-100930 and attrs issue 575 describe the cost).
  ``install`` gives the ``dataclasses`` module a module-level ``exec``, which its calls find
  before the builtin, that takes the code from here.
- ``valid``: a schema file, a validator and a value → that the validator accepted the
  value (``verdict_key``). Only "valid" is kept: a rejection is always explained afresh.
- ``toml``: a TOML text → the table ``tomllib`` parsed from it (``toml_input``).

A hit is what the work returns for that input: code is what ``compile`` gives for the
text, and the file is discarded whole when another interpreter (a different
``sys.version``, whose ``tomllib`` may differ) wrote it; a verdict's key names the
schema's and the validator's files as Python's bytecode cache names a source (path, size,
modification time). The file lies where Python keeps auvc's bytecode (in
``compiler/__pycache__``, or under ``PYTHONPYCACHEPREFIX``), is trusted as that bytecode
is, and is written only when Python writes bytecode (not under ``PYTHONDONTWRITEBYTECODE``
or ``-B``). A missing, unreadable or corrupt file is a miss, never an error; ``save``
writes once, atomically.

Only the command line installs it (``compiler.cli.main``, for a verb); ``lookup`` and
``remember`` do nothing without it, so a library user importing auvc gets Python's own
behaviour. This module must not import ``dataclasses`` at import time, change what any
function returns, or let a failure reach the user.
"""

from __future__ import annotations

import builtins
import contextlib
import json
import marshal
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from types import CodeType
from typing import Any

_PACKAGE = "compiler"
TABLES = ("methods", "valid", "toml")
# A table holding more entries than its bound keeps, when saved, only what the run used:
# methods of classes an upgrade changed, and the texts of files since edited, are not
# carried forever, and the file stays small enough to load in about a millisecond.
_MAX_ENTRIES = {"methods": 2000, "valid": 100, "toml": 100}


class RunCache:
    """The tables of one process: what was loaded, what this run added and used."""

    def __init__(self, path: Path | None, tables: dict[str, dict[str, Any]]) -> None:
        self.path = path
        self.tables = {name: tables.get(name, {}) for name in TABLES}
        self.used: dict[str, set[str]] = {name: set() for name in TABLES}
        self.unsaved = False

    def get(self, table: str, key: str) -> Any | None:
        value = self.tables[table].get(key)
        if value is not None:
            self.used[table].add(key)
        return value

    def put(self, table: str, key: str, value: Any) -> None:
        self.tables[table][key] = value
        self.used[table].add(key)
        self.unsaved = True


class MethodExec:
    """The ``exec`` the ``dataclasses`` module calls while the cache is installed."""

    def __init__(self, cache: RunCache) -> None:
        self.cache = cache
        self.hits = 0
        self.misses = 0

    def __call__(
        self,
        source: Any,
        globals: dict[str, Any] | None = None,
        locals: Mapping[str, Any] | None = None,
    ) -> None:
        if not isinstance(source, str):
            builtins.exec(source, globals, locals)
            return
        # The builtin compiles a text with the __future__ flags of the frame calling it:
        # dataclasses.py has none, this module has some. dont_inherit gives the code the
        # builtin would have given dataclasses, for the texts passed through too.
        if not _ours(globals):
            builtins.exec(_compile(source), globals, locals)
            return
        code = self.cache.get("methods", source)
        if isinstance(code, CodeType):
            self.hits += 1
        else:
            code = _compile(source)
            self.cache.put("methods", source, code)
            self.misses += 1
        builtins.exec(code, globals, locals)


def _compile(source: str) -> CodeType:
    return compile(source, "<string>", "exec", dont_inherit=True)


def _ours(globals: Mapping[str, Any] | None) -> bool:
    name = globals.get("__name__", "") if globals is not None else ""
    return isinstance(name, str) and (name == _PACKAGE or name.startswith(_PACKAGE + "."))


# --- the process's cache ---------------------------------------------------------------


def install() -> RunCache:
    """Use the cache from now on in this process: for every auvc dataclass created, and
    for ``lookup``/``remember``. Idempotent: a second call returns the cache in place."""
    import dataclasses

    current = installed()
    if current is not None:
        return current
    path = cache_path()
    cache = RunCache(path, _load(path))
    dataclasses.exec = MethodExec(cache)  # type: ignore[attr-defined]
    return cache


def installed() -> RunCache | None:
    """The cache ``install`` put in place in this process, if any."""
    hook = _hook()
    return hook.cache if hook is not None else None


def method_exec() -> MethodExec | None:
    """The ``exec`` installed in ``dataclasses`` (its hit and miss counts), if any."""
    return _hook()


def _hook() -> MethodExec | None:
    dataclasses = sys.modules.get("dataclasses")
    hook = dataclasses.__dict__.get("exec") if dataclasses is not None else None
    return hook if isinstance(hook, MethodExec) else None


def uninstall() -> None:
    """Give ``dataclasses`` back the builtin ``exec`` and stop caching (for tests)."""
    if _hook() is not None:
        del sys.modules["dataclasses"].exec


def lookup(table: str, key: str) -> Any | None:
    """The remembered result for ``key``, or None (also when nothing is installed)."""
    cache = installed()
    return cache.get(table, key) if cache is not None else None


def remember(table: str, key: str, value: Any) -> None:
    """Keep ``value`` (something ``marshal`` writes) for ``key``, if a cache is installed."""
    cache = installed()
    if cache is not None:
        cache.put(table, key, value)


def verdict_key(validator: str, schema: Path, value: Any) -> str | None:
    """A ``valid`` key for ``value`` judged against the schema file ``schema`` by the
    installed module ``validator``: both files' identity (as Python's bytecode cache knows
    a source: path, size and modification time) and the value as canonical JSON. None when
    no cache is installed or the value is not JSON (a TOML date, say): it is then not
    remembered."""
    if installed() is None:
        return None
    stamps = (_module_stamp(validator), _file_stamp(schema))
    if None in stamps:
        return None
    try:
        return json.dumps([*stamps, value], sort_keys=True, separators=(",", ":"))
    except (TypeError, ValueError):
        return None


def _file_stamp(path: Path | str) -> str | None:
    try:
        status = os.stat(path)
    except (OSError, ValueError):
        return None
    return f"{path}:{status.st_size}:{status.st_mtime_ns}"


def _module_stamp(name: str) -> str | None:
    """Path, size and modification time of a module's file: a reinstall or an upgrade of
    the validator changes it, and with it every key its verdicts were kept under."""
    from importlib.util import find_spec

    try:
        spec = find_spec(name)
    except (ImportError, ValueError):
        return None
    origin = spec.origin if spec is not None else None
    return _file_stamp(origin) if origin is not None else None


# --- the file ----------------------------------------------------------------------------


def cache_path() -> Path | None:
    """Where this interpreter keeps the cache: beside the bytecode of ``compiler`` itself
    (``compiler/__pycache__`` or under ``PYTHONPYCACHEPREFIX``), named for the interpreter
    and the optimization level; None where Python keeps no bytecode cache."""
    tag = sys.implementation.cache_tag
    if tag is None:
        return None
    from importlib.util import cache_from_source

    import compiler

    try:
        pyc = Path(cache_from_source(compiler.__file__))
    except (NotImplementedError, ValueError, TypeError):
        return None
    level = f".opt-{sys.flags.optimize}" if sys.flags.optimize else ""
    return pyc.with_name(f"auvc-runcache.{tag}{level}.marshal")


def _header() -> tuple[bytes, str]:
    from importlib.util import MAGIC_NUMBER

    return MAGIC_NUMBER, sys.version


def _load(path: Path | None) -> dict[str, dict[str, Any]]:
    if path is None:
        return {}
    try:
        magic, version, tables = marshal.loads(path.read_bytes())
    except (OSError, ValueError, EOFError, TypeError):
        return {}
    if (magic, version) != _header() or not isinstance(tables, dict):
        return {}
    return {
        name: {k: v for k, v in table.items() if isinstance(k, str)}
        for name, table in tables.items()
        if name in TABLES and isinstance(table, dict)
    }


def save() -> None:
    """Write the cache if this run added to it and Python writes bytecode; any failure (a
    read-only install, a full disk) leaves the next run to redo the work."""
    cache = installed()
    if cache is None or not cache.unsaved or cache.path is None or sys.dont_write_bytecode:
        return
    tables = {
        name: (
            {k: v for k, v in table.items() if k in cache.used[name]}
            if len(table) > _MAX_ENTRIES[name]
            else table
        )
        for name, table in cache.tables.items()
    }
    temporary = cache.path.with_name(f"{cache.path.name}.{os.getpid()}.tmp")
    try:
        cache.path.parent.mkdir(parents=True, exist_ok=True)
        temporary.write_bytes(marshal.dumps((*_header(), tables)))
        os.replace(temporary, cache.path)
    except (OSError, ValueError):
        with contextlib.suppress(OSError):
            temporary.unlink(missing_ok=True)
        return
    cache.unsaved = False
