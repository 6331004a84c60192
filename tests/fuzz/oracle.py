"""Run one input through every verb in-process (lint, explain, convert, check, port and
compile) and check the property every input must satisfy: exit status 0, 1 or 2; no "internal error"; no traceback; under 10 s and 1 GB;
no file written outside ``-o``; the input's bytes unchanged; and, for an input that is
JSON, the mission schema's generated Python code and jsonschema_rs give one verdict (the
structure check trusts the first one's "valid", compiler/frontend/structure.py).

Each verb runs as ``compiler.cli.main.main(argv)`` with its output captured, in a fresh
working directory holding only the input, so a stray write is seen as a file that should
not be there. This module must not make inputs (``mutate`` does) or keep state between
inputs.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import resource
import signal
import tempfile
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from compiler.cli.main import main

TIME_LIMIT_S = 10.0
MEMORY_LIMIT_BYTES = 1 << 30
TARGETS: tuple[str, ...] = ("generic", "lauv", "remus100", "bluerov2")


class Hang(BaseException):
    """Raised by the alarm: a BaseException, so no ``except Exception`` in auvc eats it."""


@dataclass(frozen=True)
class Failure:
    argv: tuple[str, ...]
    problem: str
    detail: str = ""

    def __str__(self) -> str:
        return f"auvc {' '.join(self.argv)}: {self.problem}" + (
            f"\n{self.detail[-2000:]}" if self.detail else ""
        )


@dataclass(frozen=True)
class Run:
    argv: tuple[str, ...]
    code: int | None
    out: str
    err: str
    seconds: float


def _on_alarm(signum: int, frame: object) -> None:
    raise Hang


@contextlib.contextmanager
def _deadline(seconds: float) -> Iterator[None]:
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _peak_rss_bytes() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux: KiB


def run_verb(argv: Sequence[str]) -> Run:
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    code: int | None
    try:
        with (
            _deadline(TIME_LIMIT_S),
            contextlib.redirect_stdout(out),
            contextlib.redirect_stderr(err),
        ):
            code = main(list(argv))
    except Hang:
        code = None
    return Run(tuple(argv), code, out.getvalue(), err.getvalue(), time.perf_counter() - start)


def verbs(
    input_name: str, targets: Sequence[str], pick: int, extra: Sequence[str] = ()
) -> list[tuple[str, ...]]:
    """The argv of every run for one input: lint, explain, convert, port on one target
    (chosen by ``pick``, so a slice visits each in turn), check on all of ``targets`` at
    once, compile on each.
    ``extra``: flags for the verbs that take them (``--bound``), not convert."""
    target = targets[pick % len(targets)]
    lint_format = ("full", "json", "sarif", "concise")[pick % 4]
    explain_format = ("json", "full")[pick % 2]
    to = ("features", "geometry")[pick % 2]
    runs: list[tuple[str, ...]] = [
        ("lint", input_name, "--isolated", "--target", target, "--format", lint_format, *extra),
        (
            "explain",
            input_name,
            "--isolated",
            "--target",
            target,
            "--format",
            explain_format,
            *extra,
        ),
        ("convert", input_name, "--to", to, "-o", "out/converted.geojson"),
        ("check", input_name, "--isolated", "--target", ",".join(targets)),
        ("port", input_name, "--isolated", "--to", target, "-o", "out/ported.geojson"),
    ]
    runs += [
        ("compile", input_name, "--isolated", "--target", t, "-o", f"out/{t}", *extra)
        for t in targets
    ]
    return runs


def check(
    data: bytes, targets: Sequence[str] = TARGETS, pick: int = 0, extra: Sequence[str] = ()
) -> list[Failure]:
    """Every violation of the property for ``data`` (empty: the input passed)."""
    failures: list[Failure] = []
    here = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="auvc-fuzz-") as work:
        root = Path(work)
        (root / "in").mkdir()
        (root / "out").mkdir()
        source = root / "in" / "mission.geojson"
        source.write_bytes(data)
        os.chdir(root)
        try:
            for argv in verbs("in/mission.geojson", targets, pick, extra):
                failures += _judge(run_verb(argv))
                if source.read_bytes() != data:
                    failures.append(Failure(argv, "the input's bytes changed"))
                    source.write_bytes(data)
        finally:
            os.chdir(here)
        stray = sorted(
            str(p.relative_to(root))
            for p in root.rglob("*")
            if p.is_file() and p != source and (root / "out") not in p.parents
        )
        if stray:
            failures.append(Failure(("*",), "files written outside -o", "\n".join(stray)))
    failures += _schema_verdicts(data)
    if _peak_rss_bytes() > MEMORY_LIMIT_BYTES:
        failures.append(Failure(("*",), f"peak memory {_peak_rss_bytes() >> 20} MiB > 1 GiB"))
    return failures


def _schema_verdicts(data: bytes) -> list[Failure]:
    try:
        value = json.loads(data)
    except (ValueError, UnicodeDecodeError, RecursionError):
        return []  # not JSON: the syntax check stops the file first
    if not finite(value):
        return []  # the numbers check stops the file first (AUV031, AUV200)
    problem = schema_disagreement(value)
    return [] if problem is None else [Failure(("schema",), problem)]


def schema_disagreement(value: object) -> str | None:
    """How the generated schema code and jsonschema_rs differ on ``value``, or None."""
    from compiler.frontend import _mission_schema
    from compiler.frontend.structure import _without_lone_surrogates, schema_validator

    try:
        fast = _mission_schema.is_valid(value)
    except RecursionError:  # too deep for the fast path: jsonschema_rs alone judges
        return None
    try:
        judge = schema_validator().is_valid(value)
    except UnicodeEncodeError:  # a lone surrogate: structure.py asks again with U+FFFD
        judge = schema_validator().is_valid(_without_lone_surrogates(value))
    if fast == judge:
        return None
    return f"generated schema code says {fast}, jsonschema_rs says {judge}"


def finite(value: object) -> bool:
    """No inf or NaN anywhere inside a JSON value (one loop: any depth)."""
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, float) and not math.isfinite(item):
            return False
        if isinstance(item, list):
            stack.extend(item)
        elif isinstance(item, dict):
            stack.extend(item.values())
    return True


def _judge(run: Run) -> list[Failure]:
    found: list[Failure] = []
    both = run.out + run.err
    if run.code is None:
        return [Failure(run.argv, f"no answer within {TIME_LIMIT_S:.0f} s")]
    if run.code not in (0, 1, 2):
        found.append(Failure(run.argv, f"exit status {run.code}", run.err))
    if "internal error" in both:
        found.append(Failure(run.argv, "internal error", run.err))
    if "Traceback (most recent call last)" in both:
        found.append(Failure(run.argv, "traceback", both))
    return found
