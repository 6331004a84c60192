"""A bytecode cache for the methods ``dataclasses`` writes for auvc's own classes.

``@dataclass`` writes the source of each class's ``__init__``, ``__repr__``, ``__eq__``,
``__hash__`` and frozen ``__setattr__``/``__delattr__`` and compiles it with ``exec`` while
the module is imported. Python caches the bytecode of modules in ``__pycache__``, never of
this text, so every process compiles it again: about 370 functions and 40 ms of CPU in an
``auvc lint`` of a small file, a quarter of its run (``bench/startup.py``). The same cost
is CPython's issue gh-100930 and attrs' issue 575; neither caches it.

``install()`` gives the ``dataclasses`` module a module-level ``exec`` (which its calls find
before the builtin) that looks the source text up in a cache kept beside auvc's own
bytecode: where Python keeps it (``PYTHONPYCACHEPREFIX``), and written only when Python
writes bytecode (not under ``PYTHONDONTWRITEBYTECODE`` or ``-B``). The text is the key,
and a hit is what ``compile`` returns for that text under the same interpreter, so a class
behaves exactly as without the cache. Texts of classes outside the ``compiler`` package,
and anything that is not such a text, go to the builtin ``exec`` untouched. A missing,
unreadable or corrupt cache file is a cache miss, never an error. ``save()`` writes what
was compiled, once, atomically.

Only the command line installs it (``compiler.cli.main``, for a verb): a library user
importing auvc gets Python's own behaviour. This module must not import ``dataclasses`` at
import time, change what a generated method does, or let a failure reach the user.
"""

from __future__ import annotations

import builtins
import contextlib
import marshal
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from types import CodeType
from typing import Any

_PACKAGE = "compiler"
# More stored texts than this, beyond the ones a run uses, and the file keeps only those
# (classes that changed in an upgrade stop being carried forever).
_MAX_ENTRIES = 2000


class MethodCache:
    """The ``exec`` the ``dataclasses`` module calls while ``install``\\ ed."""

    def __init__(self, path: Path | None, codes: dict[str, CodeType]) -> None:
        self.path = path
        self.codes = codes
        self.used: set[str] = set()
        self.hits = 0
        self.misses = 0
        self.unsaved = False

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
        code = self.codes.get(source)
        if code is None:
            code = _compile(source)
            self.codes[source] = code
            self.misses += 1
            self.unsaved = True
        else:
            self.hits += 1
        self.used.add(source)
        builtins.exec(code, globals, locals)


def _compile(source: str) -> CodeType:
    return compile(source, "<string>", "exec", dont_inherit=True)


def _ours(globals: Mapping[str, Any] | None) -> bool:
    name = globals.get("__name__", "") if globals is not None else ""
    return isinstance(name, str) and (name == _PACKAGE or name.startswith(_PACKAGE + "."))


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
    return pyc.with_name(f"dataclass-methods.{tag}{level}.marshal")


def _magic() -> bytes:
    from importlib.util import MAGIC_NUMBER

    return MAGIC_NUMBER


def _load(path: Path | None) -> dict[str, CodeType]:
    if path is None:
        return {}
    try:
        magic, codes = marshal.loads(path.read_bytes())
    except (OSError, ValueError, EOFError, TypeError):
        return {}
    if magic != _magic() or not isinstance(codes, dict):
        return {}
    return {k: v for k, v in codes.items() if isinstance(k, str) and isinstance(v, CodeType)}


def install() -> MethodCache:
    """Cache the methods of every auvc dataclass created from now on in this process.

    Idempotent: a second call returns the cache already installed."""
    import dataclasses

    current = installed()
    if current is not None:
        return current
    path = cache_path()
    cache = MethodCache(path, _load(path))
    dataclasses.exec = cache  # type: ignore[attr-defined]
    return cache


def installed() -> MethodCache | None:
    """The cache ``install`` put in place in this process, if any."""
    dataclasses = sys.modules.get("dataclasses")
    cache = dataclasses.__dict__.get("exec") if dataclasses is not None else None
    return cache if isinstance(cache, MethodCache) else None


def uninstall() -> None:
    """Give ``dataclasses`` back the builtin ``exec`` (for tests)."""
    if installed() is not None:
        del sys.modules["dataclasses"].exec


def save() -> None:
    """Write the cache if this run compiled something and Python writes bytecode; any
    failure (a read-only install, a full disk) leaves the next run to compile again."""
    cache = installed()
    if cache is None or not cache.unsaved or cache.path is None or sys.dont_write_bytecode:
        return
    codes = cache.codes
    if len(codes) > _MAX_ENTRIES:
        codes = {k: v for k, v in codes.items() if k in cache.used}
    temporary = cache.path.with_name(f"{cache.path.name}.{os.getpid()}.tmp")
    try:
        cache.path.parent.mkdir(parents=True, exist_ok=True)
        temporary.write_bytes(marshal.dumps((_magic(), codes)))
        os.replace(temporary, cache.path)
    except (OSError, ValueError):
        with contextlib.suppress(OSError):
            temporary.unlink(missing_ok=True)
        return
    cache.unsaved = False
