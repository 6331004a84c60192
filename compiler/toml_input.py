"""Untrusted TOML (vehicle profiles, configuration): parsed with bounds, checked for what
``tomllib`` accepts but no profile or configuration may hold.

``parse`` is ``tomllib.loads`` that never crashes on nesting: a document nested deeper
than ``MAX_DEPTH`` arrays/inline tables raises ``TooDeep`` with the offset where the
limit is crossed (``tomllib`` recurses per level, so a million ``[`` would otherwise end
in ``RecursionError``). ``bad_numbers`` lists the key paths of ``nan`` / ``inf``
values and of integers beyond TOML's 64-bit range.
Messages about a file that did not parse quote none of it (the renderer's code frame
shows a window of one line around the error).

This module must not read files, print, or know what a profile or configuration holds.
"""

from __future__ import annotations

import contextlib
import marshal
import math
import re
from collections.abc import Iterator
from typing import Any

from compiler import runcache

MAX_DEPTH = 8  # arrays and tables inside one value; real profiles need 4
INT_MIN, INT_MAX = -(2**63), 2**63 - 1  # TOML integers are 64-bit (toml.io, v1.0.0)
MAX_BYTES = 1 << 20  # a profile or configuration file; real ones are a few kilobytes

# What opens or closes a level, and what hides brackets: strings and comments.
_TOKEN = re.compile(r'"""|\'\'\'|"(?:[^"\\\n]|\\.)*"|\'[^\'\n]*\'|#[^\n]*|[\[\]{}\n=]')


_HUGE = re.compile(r"[0-9_]{4300,}")


class TooDeep(ValueError):
    def __init__(self, offset: int) -> None:
        super().__init__(f"arrays or tables nest more than {MAX_DEPTH} levels deep")
        self.offset = offset


class HugeNumber(ValueError):
    def __init__(self, offset: int) -> None:
        super().__init__("a number has thousands of digits")
        self.offset = offset


def parse(text: str) -> dict[str, Any]:
    """``tomllib.loads(text)``; ``TooDeep`` instead of deep recursion, ``HugeNumber``
    for an integer Python refuses to convert (over 4 300 digits), ``TOMLDecodeError``
    for bad syntax.

    A text parsed by an earlier run of the command line comes from its cache
    (``compiler.runcache``), as a fresh copy, without importing ``tomllib``."""
    cached = runcache.lookup("toml", text)
    if isinstance(cached, bytes):
        data: dict[str, Any] = marshal.loads(cached)
        return data
    deep = _too_deep_at(text)
    if deep is not None:
        raise TooDeep(deep)
    import tomllib

    try:
        data = tomllib.loads(text)
    except RecursionError:  # the scan above missed a nesting form: still a finding
        raise TooDeep(0) from None
    except tomllib.TOMLDecodeError:  # a ValueError too, but not one of the next kind
        raise
    except ValueError:  # int(): "Exceeds the limit (4300 digits) for integer string …"
        digits = _HUGE.search(text)
        raise HugeNumber(digits.start() if digits else 0) from None
    if runcache.installed() is not None:
        with contextlib.suppress(ValueError):  # a date or time: marshal cannot keep it
            runcache.remember("toml", text, marshal.dumps(data))
    return data


def __getattr__(name: str) -> Any:
    # ``except toml_input.TOMLDecodeError`` names tomllib's class only once a parse
    # failed, so a run whose texts all come from the cache never imports tomllib.
    if name == "TOMLDecodeError":
        import tomllib

        return tomllib.TOMLDecodeError
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _too_deep_at(text: str) -> int | None:
    """Where value nesting first exceeds ``MAX_DEPTH`` (table headers do not count), or
    None. A scan of brackets outside strings and comments: cheap, and exact for valid
    TOML; on invalid TOML it may miss, and ``tomllib`` then reports the syntax."""
    depth = 0
    in_value = False  # brackets after `=` nest values; at a line start they are headers
    triple: str | None = None
    for match in _TOKEN.finditer(text):
        token = match.group()
        if triple is not None:
            if token == triple:
                triple = None
            continue
        if token in ('"""', "'''"):
            triple = token
        elif token == "=":
            in_value = True
        elif token == "\n":
            in_value = in_value and depth > 0
        elif token in "[{" and in_value:
            depth += 1
            if depth > MAX_DEPTH:
                return match.start()
        elif token in "]}" and in_value:
            depth = max(0, depth - 1)
    return None


def bad_numbers(data: Any) -> Iterator[tuple[list[str | int], str]]:
    """Key paths (tokens) of every number no profile or configuration can hold, with
    what it is: NaN, an infinity, or an integer beyond TOML's 64-bit range (``tomllib``
    accepts any number of digits; converting one to a float would overflow)."""
    stack: list[tuple[list[str | int], Any]] = [([], data)]
    while stack:
        tokens, value = stack.pop()
        if isinstance(value, bool):
            continue
        if isinstance(value, float) and not math.isfinite(value):
            yield tokens, "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        elif isinstance(value, int) and not INT_MIN <= value <= INT_MAX:
            yield tokens, "an integer beyond the 64-bit range (±2^63)"
        elif isinstance(value, dict):
            stack.extend(([*tokens, k], v) for k, v in reversed(list(value.items())))
        elif isinstance(value, list):
            stack.extend(([*tokens, i], v) for i, v in reversed(list(enumerate(value))))


__all__ = [
    "INT_MAX",
    "INT_MIN",
    "MAX_BYTES",
    "MAX_DEPTH",
    "HugeNumber",
    "TooDeep",
    "bad_numbers",
    "parse",
]
