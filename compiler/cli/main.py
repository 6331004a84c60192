"""The ``auvc`` command: argument parsing and one function per verb.

Verbs are listed in ``VERBS``; adding one (``compile``, ``explain``, …) means writing an
``_add_<verb>`` function that declares its arguments and a ``_run_<verb>`` function that
returns the exit code, and adding one ``Verb`` row.

Exit codes, as ruff: 0 no errors (warnings allowed), 1 errors found, 2 usage, I/O or
internal errors. Machine formats write nothing but their data to stdout; messages go to
stderr. No traceback reaches the user unless ``--verbose`` asks for it.

Start-up cost matters (``auvc lint`` runs in editors and pre-commit hooks): this module
imports only the standard library at the top; the pipeline, rich and pathspec are
imported by the verbs that need them. It must not contain lint logic or rendering.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, TextIO

import compiler

if TYPE_CHECKING:
    from compiler.cli.discovery import Target
    from compiler.cli.targets import TargetError, TargetOptions
    from compiler.pipeline import LintResult
    from compiler.profiles import ProfileFileResult

EXIT_OK = 0
EXIT_FINDINGS = 1
EXIT_USAGE = 2
PROGRESS_THRESHOLD = 8  # files; fewer finish before a bar would be worth drawing


class Verb(NamedTuple):
    """One verb of the command line. A named tuple rather than a frozen dataclass: ``auvc
    --help`` then never imports ``dataclasses`` (and ``inspect``, which it pulls in)."""

    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


class UsageError(Exception):
    """A mistake on the command line or in the configuration: exit 2 with the message."""


# --- small helpers ------------------------------------------------------------------


def _error(message: str) -> None:
    from compiler.cli.render import terminal_safe  # messages quote paths and names

    sys.stderr.write(f"error: {terminal_safe(message, newlines=True)}\n")


def _read_file(path: Path) -> bytes:
    """A mission file's bytes; only regular files are read (a FIFO or /dev/zero named on
    the command line is refused, not read forever)."""
    from compiler.fileio import read_regular

    return read_regular(path)


def _warning(message: str) -> None:
    from compiler.cli.render import terminal_safe

    sys.stderr.write(f"warning: {terminal_safe(message, newlines=True)}\n")


def _choice(choices: Sequence[str], what: str) -> Callable[[str], str]:
    """An argparse type that rejects unknown names with "did you mean"."""

    def check(value: str) -> str:
        if value in choices:
            return value
        from compiler.cli.config import did_you_mean

        raise argparse.ArgumentTypeError(
            f"unknown {what} {value!r} (choose from {', '.join(choices)})."
            + did_you_mean(value, choices)
        )

    return check


def _format_names() -> tuple[str, ...]:
    from compiler.cli.render import FORMATS

    return tuple(FORMATS)


def _use_color(mode: str, stream: TextIO) -> bool:
    """``--color auto``: colour on a terminal unless NO_COLOR is set or TERM is dumb."""
    if mode == "always":
        return True
    if mode == "never":
        return False
    if os.environ.get("NO_COLOR"):
        return False
    if os.environ.get("FORCE_COLOR"):
        return True
    return os.environ.get("TERM") != "dumb" and _isatty(stream)


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


# --- lint ---------------------------------------------------------------------------


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    """--config, --isolated and --stdin-filename: every verb that reads missions has them."""
    parser.add_argument("--config", type=Path, metavar="FILE", help="use this configuration file")
    parser.add_argument("--isolated", action="store_true", help="ignore every configuration file")
    parser.add_argument(
        "--stdin-filename", metavar="NAME", help="the name to show for standard input (-)"
    )


def _add_lint(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="files, directories (searched for *.geojson) or - for standard input; default: .",
    )
    formats = _format_names()
    parser.add_argument(
        "--format",
        "--output-format",
        dest="format",
        type=_choice(formats, "format"),
        metavar="{" + ",".join(formats) + "}",
        help="how to print findings (default: full, or output-format from the configuration)",
    )
    parser.add_argument(
        "--select",
        action="append",
        metavar="CODES",
        help="comma-separated codes, prefixes (AUV2) or rule names to check "
        "(replaces the configuration's select)",
    )
    parser.add_argument(
        "--extend-select",
        action="append",
        metavar="CODES",
        help="codes to check in addition to those selected",
    )
    parser.add_argument(
        "--ignore", action="append", metavar="CODES", help="codes, prefixes or names to skip"
    )
    add_config_arguments(parser)
    parser.add_argument(
        "--force-exclude",
        action="store_true",
        help="apply the configuration's exclude to files named on the command line too",
    )
    parser.add_argument(
        "--no-respect-gitignore",
        dest="respect_gitignore",
        action="store_false",
        help="lint files that .gitignore ignores",
    )
    parser.add_argument(
        "--statistics", action="store_true", help="count findings per rule instead of listing them"
    )
    parser.add_argument(
        "--exit-zero", action="store_true", help="exit 0 even when errors are found"
    )
    parser.add_argument(
        "-q", "--quiet", action="store_true", help="print findings only, without the summary"
    )
    parser.add_argument(
        "--fix",
        action="store_true",
        help="apply the safe fixes (AUV100, AUV111, AUV201, AUV204) to the files, then report "
        "what remains",
    )
    parser.add_argument(
        "--diff",
        action="store_true",
        help="print the safe fixes as a unified diff instead of writing them "
        "(exit 1 when there is something to fix); unsafe fixes are shown too",
    )
    parser.add_argument(
        "--unsafe-fixes",
        action="store_true",
        help="with --fix, also apply the unsafe fixes (AUV215, AUV216: they guess the "
        "intent from the rest of the mission)",
    )
    _add_target(parser)
    _add_common(parser)


def _add_target(parser: argparse.ArgumentParser) -> None:
    from compiler.cli.targets import add_target_arguments

    add_target_arguments(parser)


def _add_common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--color",
        choices=("auto", "always", "never"),
        default="auto",
        help="colour the output (default: auto, on a terminal without NO_COLOR)",
    )
    parser.add_argument(
        "-v", "--verbose", action="store_true", help="show tracebacks of internal errors"
    )


def _run_lint(args: argparse.Namespace) -> int:
    from compiler.cli.config import (
        ConfigError,
        PerFileIgnores,
        discover_config,
        resolve_selection,
        split_selectors,
    )
    from compiler.cli.discovery import discover

    try:
        config = discover_config(Path.cwd(), explicit=args.config, isolated=args.isolated)
        selection = resolve_selection(
            config,
            select=split_selectors(args.select),
            extend_select=split_selectors(args.extend_select) or (),
            ignore=split_selectors(args.ignore) or (),
        )
    except ConfigError as error:
        raise UsageError(str(error)) from None
    fmt = args.format or config.output_format or "full"
    vehicle = _target(args, config.target, config.bounds)

    paths = args.paths or (["-"] if args.stdin_filename else ["."])
    found = discover(
        paths,
        root=config.root,
        include=config.include,
        exclude=config.exclude,
        respect_gitignore=args.respect_gitignore,
        force_exclude=args.force_exclude,
        stdin_name=args.stdin_filename or "-",
    )
    if found.missing:
        for path in found.missing:
            _error(f"{path}: no such file or directory")
        return EXIT_USAGE
    for directory in found.empty:
        _warning(f"{directory}: no files to lint (looked for *.geojson and `include` patterns)")
    if not found.targets:
        _warning("no files to lint")
        return EXIT_OK

    per_file = PerFileIgnores.from_config(config)
    if args.fix or args.diff:
        from compiler.cli.port_verbs import run_lint_fixes

        return run_lint_fixes(
            found.targets,
            lambda t: (*selection.ignore, *per_file.codes_for(t.display, t.path)),
            selection.select,
            vehicle,
            fmt,
            args,
        )
    results, failed = _lint_all(
        found.targets,
        lambda t: (*selection.ignore, *per_file.codes_for(t.display, t.path)),
        selection.select,
        verbose=args.verbose,
        vehicle=vehicle,
    )
    try:
        _report(results, fmt, args, failed=failed)
    except BrokenPipeError:
        # The reader went away (``auvc lint | head``); the exit code still tells the truth.
        _silence_stdout()

    from compiler.diagnostics import has_errors

    if failed:
        return EXIT_USAGE
    if not args.exit_zero and any(has_errors(r.diagnostics) for r in results):
        return EXIT_FINDINGS
    return EXIT_OK


def _lint_all(
    targets: Sequence[Target],
    ignore_for: Callable[[Target], tuple[str, ...]],
    select: tuple[str, ...],
    *,
    verbose: bool,
    vehicle: TargetOptions | None = None,
) -> tuple[list[LintResult], bool]:
    """Lint every target; return the results (in the targets' order) and whether any file
    could not be linted.

    ``vehicle`` is the ``--target`` profile and positions (None: the pipeline's default).
    More than a few files are linted in worker processes, one per core (planning is CPU
    work in Python and shapely; threads would queue on the GIL); a bar on a terminal
    shows the progress when there are more than ``PROGRESS_THRESHOLD``."""
    from compiler.pipeline import LintOptions

    jobs: list[tuple[str, bytes, LintOptions]] = []
    failed = False
    for target in targets:
        try:
            data = _read_stdin() if target.path is None else _read_file(target.path)
        except OSError as error:
            _error(f"cannot read {target.display}: {error.strerror or error}")
            failed = True
            continue
        options = (
            vehicle.lint_options(select, ignore_for(target))
            if vehicle is not None
            else LintOptions(select=select, ignore=ignore_for(target), complete=True)
        )
        jobs.append((target.display, data, options))

    done: list[tuple[LintResult | None, BaseException | None, str, frozenset[str]]] = [
        (None, None, "", frozenset()) for _ in jobs
    ]
    progress = len(jobs) > PROGRESS_THRESHOLD and _isatty(sys.stderr)
    workers = _workers(len(jobs))
    with contextlib.ExitStack() as stack:
        advance: Callable[[], None] = lambda: None  # noqa: E731
        if progress:
            from rich.console import Console
            from rich.progress import Progress

            bar = stack.enter_context(Progress(console=Console(stderr=True), transient=True))
            task = bar.add_task("Linting", total=len(jobs))
            advance = lambda: bar.advance(task)  # noqa: E731
        if workers > 1:
            from concurrent.futures import ProcessPoolExecutor, as_completed

            # The first file here: it imports what planning needs (shapely, numpy, networkx:
            # a second or so), which forked workers then inherit instead of each importing.
            done[0] = lint_job(*jobs[0])
            advance()
            pool = stack.enter_context(ProcessPoolExecutor(max_workers=workers))
            futures = {pool.submit(lint_job, *job): i for i, job in enumerate(jobs) if i > 0}
            for future in as_completed(futures):
                done[futures[future]] = future.result()
                advance()
        else:
            for i, job in enumerate(jobs):
                done[i] = lint_job(*job, keep_mission=True)
                advance()

    results: list[LintResult] = []
    used: set[str] = set()
    for (display, _, _), (result, error, trace, names) in zip(jobs, done, strict=True):
        used |= names
        if result is not None:
            results.append(result)
            continue
        # A bug in a pass must not hide the other files' findings.
        _internal_error(f"while linting {display}", error or RuntimeError("?"), verbose, trace)
        failed = True
    if vehicle is not None and vehicle.objects and results:
        _warn_unused_objects(vehicle.objects, used)
    return results, failed


def _warn_unused_objects(given: Mapping[str, Any], used: set[str]) -> None:
    from compiler.cli.targets import unused_objects

    for message in unused_objects(given, used):
        _warning(message)


# Below this many files one process is quicker than starting workers.
PARALLEL_THRESHOLD = 4


def _workers(files: int) -> int:
    if files < PARALLEL_THRESHOLD:
        return 1
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(cores, files))


def lint_job(
    display: str, data: bytes, options: Any, keep_mission: bool = False
) -> tuple[LintResult | None, BaseException | None, str, frozenset[str]]:
    """Lint one file's bytes: (result, None, "", object names) or (None, the exception, its
    traceback, no names). The names are the objects the mission declares or uses, for the
    ``--object`` check.

    Runs in a worker process when there are many files, so it returns what pickles
    small: the findings and the source text, not the IR or the span index."""
    from compiler import pipeline
    from compiler.cli.targets import object_names

    try:
        result = pipeline.lint_bytes(display, data, options)
    except Exception as error:
        import traceback

        return None, error, "".join(traceback.format_exception(error)), frozenset()
    names = frozenset(object_names(getattr(result, "mission", None)))
    if not keep_mission:
        result.mission = None
        if result.source is not None:
            result.source._index = None
    return result, None, "", names


def _read_stdin() -> bytes:
    stdin = sys.stdin
    if stdin is None:  # started without standard input (some CI runners, services)
        raise OSError("there is no standard input")
    buffer = getattr(stdin, "buffer", None)
    if buffer is not None:
        return buffer.read()  # type: ignore[no-any-return]
    return stdin.read().encode("utf-8")


def _report(
    results: list[LintResult],
    fmt: str,
    args: argparse.Namespace,
    *,
    failed: bool,
    stream: TextIO | None = None,
) -> None:
    """Print the findings; ``failed`` (a file went unlinted) withholds "All checks passed".
    ``stream`` defaults to stdout (``lint --fix -`` sends the findings to stderr)."""
    from compiler.cli import render

    out = sys.stdout if stream is None else stream
    spec = render.get_format(fmt)
    color = not spec.machine and _use_color(args.color, out)
    if args.statistics:
        rows = render.statistics(results)
        if fmt == "json":
            out.write(render.statistics_json(rows) + "\n")
            return
        lines = render.statistics_lines(rows)
        if not rows and not args.quiet and not failed:
            lines = [render.summary(results)]
        render.write(lines, out, color=color)
        return
    lines = render.load(fmt)(results)
    found_any = any(r.diagnostics for r in results)
    if not spec.machine and not args.quiet and (found_any or not failed):
        if lines:
            lines.append(())
        lines.append(render.summary(results))
        fixable = 0 if getattr(args, "fix", False) else _fixable(results)
        if fixable:
            lines.append(((f"[*] {fixable} fixable with `--fix`.", None),))
    render.write(lines, out, color=color)


def _fixable(results: Sequence[LintResult]) -> int:
    """How many of the findings ``--fix`` would fix (a fixable rule's finding may have no
    safe fix: an unclosed ring missing a corner)."""
    if not any(d.fixable for r in results for d in r.diagnostics):
        return 0  # the usual case: no need to load the fixes
    from compiler.fixes import fixes_for

    return sum(
        len(fixes_for(r.source.text, r.diagnostics))
        for r in results
        if r.source is not None and any(d.fixable for d in r.diagnostics)
    )


def _internal_error(context: str, error: BaseException, verbose: bool, trace: str = "") -> None:
    """``trace``: the traceback as text, for an error raised in a worker process."""
    _error(
        f"internal error {context}: {type(error).__name__}: {error}\n"
        f"  This is a bug in auvc {compiler.__version__}; please report it with the file "
        "that caused it." + ("" if verbose else " Run again with --verbose to see the traceback.")
    )
    if verbose:
        if trace:
            sys.stderr.write(trace)
            return
        import traceback

        traceback.print_exception(error, file=sys.stderr)


# --- --target, --origin, --object ----------------------------------------------------


def _target(
    args: argparse.Namespace, default: str | None, bounds: Mapping[str, object] | None = None
) -> TargetOptions:
    """The vehicle flags as ``TargetOptions``; a bad value or profile ends the run with 2.
    ``bounds``: the configuration's ``[tool.auvc.bounds]``, under ``--bound``."""
    from dataclasses import replace

    from compiler.bounds import BoundError, Bounds, parse_assignments
    from compiler.cli.targets import TargetError, resolve_target

    try:
        limits = Bounds().with_values(bounds or {}, "[tool.auvc.bounds]")
        limits = limits.with_values(parse_assignments(getattr(args, "bounds", None)), "--bound")
    except BoundError as error:
        raise UsageError(str(error)) from None
    try:
        vehicle = resolve_target(args.target, args.origin, args.objects, default=default)
    except TargetError as error:
        _profile_problem(error, args)
        raise _Reported() from None
    vehicle = replace(vehicle, bounds=limits)
    for result in vehicle.warnings:
        _write_profile_findings([result], args)
    return vehicle


class _Reported(Exception):
    """The problem has been shown on stderr already; exit 2 without another message."""


def _profile_problem(error: TargetError, args: argparse.Namespace) -> None:
    if error.files:
        _write_profile_findings(error.files, args)
    else:
        _error(error.message)


def _write_profile_findings(files: Sequence[ProfileFileResult], args: argparse.Namespace) -> None:
    """A profile's findings on stderr: code frames into the profile's own text."""
    from compiler.cli import render

    color = _use_color(getattr(args, "color", "auto"), sys.stderr)
    with_text = [f for f in files if f.source is not None]
    lines = render.load("full")(with_text) if with_text else []
    for result in files:
        if result.source is not None:
            continue
        # No file to frame (an unknown name): the message and its help say everything.
        for d in result.diagnostics:
            if lines:
                lines.append(())
            lines.append(
                ((f"{d.severity.value}[{d.code}]", d.severity.value), (f": {d.message}", "message"))
            )
            if d.help:
                lines.append((("  = ", "gutter"), ("help", "label"), (f": {d.help}", None)))
    render.write(lines, sys.stderr, color=color)


# --- explain --------------------------------------------------------------------------


def _add_explain(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("path", metavar="PATH", help="the mission file, or - for standard input")
    parser.add_argument(
        "--format",
        choices=("full", "json"),
        default="full",
        help="full: a tree of what the vehicle will do (default); json: the same as data",
    )
    add_config_arguments(parser)
    _add_target(parser)
    _add_common(parser)


def _run_explain(args: argparse.Namespace) -> int:
    from compiler.cli.config import ConfigError, discover_config, resolve_selection

    try:
        config = discover_config(Path.cwd(), explicit=args.config, isolated=args.isolated)
        selection = resolve_selection(config)
    except ConfigError as error:
        raise UsageError(str(error)) from None
    vehicle = _target(args, config.target, config.bounds)
    display = (args.stdin_filename or "-") if args.path == "-" else args.path
    try:
        data = _read_stdin() if args.path == "-" else _read_file(Path(args.path))
    except FileNotFoundError:
        _error(f"{args.path}: no such file or directory")
        return EXIT_USAGE
    except OSError as error:
        _error(f"cannot read {display}: {error.strerror or error}")
        return EXIT_USAGE

    from compiler.diagnostics import has_errors
    from compiler.explain import explain_data
    from compiler.pipeline import lint_bytes

    options = vehicle.lint_options(selection.select, selection.ignore, estimates=True)
    try:
        result = lint_bytes(display, data, options)
        view = explain_data(result, vehicle.profile, origin=vehicle.origin, objects=vehicle.objects)
    except Exception as error:
        _internal_error(f"while explaining {display}", error, args.verbose)
        return EXIT_USAGE
    if vehicle.objects and result.mission is not None:
        from compiler.cli.targets import object_names

        _warn_unused_objects(vehicle.objects, object_names(result.mission))

    from compiler.cli import explain_view

    if args.format == "json":
        sys.stdout.write(explain_view.to_json(view) + "\n")
    elif result.mission is None:
        # Nothing to explain: the file did not get as far as a mission; show why, as lint.
        from compiler.cli import render

        lines = render.load("full")([result])
        lines += [(), render.summary([result])]
        render.write(lines, sys.stdout, color=_use_color(args.color, sys.stdout))
    elif _use_color(args.color, sys.stdout):
        explain_view.write_rich(view, sys.stdout)
    else:
        explain_view.write_plain(view, sys.stdout)
    return EXIT_FINDINGS if has_errors(result.diagnostics) else EXIT_OK


# --- profiles and profile show --------------------------------------------------------


def _add_profiles(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format")
    _add_common(parser)


def _run_profiles(args: argparse.Namespace) -> int:
    from compiler.profiles import available_profiles, describe_supports, load_profile_report

    rows: list[dict[str, str | None]] = []
    broken = False
    for name in available_profiles():
        report = load_profile_report(name)
        if report.profile is None:
            broken = True
            _write_profile_findings([f for f in report.files if f.diagnostics], args)
            continue
        profile = report.profile
        rows.append(
            {
                "name": profile.name,
                "backend": profile.backend,
                "description": profile.description,
                "supports": describe_supports(profile),
                "extends": profile.extends,
                "path": str(profile.path),
            }
        )
    if args.format == "json":
        import json

        sys.stdout.write(json.dumps(rows, indent=2, ensure_ascii=False) + "\n")
    elif _use_color(args.color, sys.stdout):
        from rich.console import Console
        from rich.table import Table

        table = Table(title="Vehicle profiles (auvc lint --target NAME)", title_justify="left")
        for column in ("Name", "Backend", "Description", "Supports"):
            table.add_column(column, style="bold" if column == "Name" else None)
        for row in rows:
            table.add_row(row["name"], row["backend"], row["description"], row["supports"])
        Console(file=sys.stdout, force_terminal=True, highlight=False).print(table)
    elif rows:
        name_w = max(4, *(len(r["name"] or "") for r in rows))
        backend_w = max(7, *(len(r["backend"] or "") for r in rows))
        indent = " " * (name_w + backend_w + 4)
        out = [f"{'NAME':<{name_w}}  {'BACKEND':<{backend_w}}  DESCRIPTION"]
        for r in rows:
            out.append(f"{r['name']:<{name_w}}  {r['backend']:<{backend_w}}  {r['description']}")
            out.append(f"{indent}{r['supports']}")
        sys.stdout.write("\n".join(out) + "\n")
    return EXIT_USAGE if broken else EXIT_OK


def _add_profile(parser: argparse.ArgumentParser) -> None:
    actions = parser.add_subparsers(dest="action", metavar="ACTION", parser_class=_Parser)
    show = actions.add_parser(
        "show",
        help="print one profile, resolved (extends merged)",
        description="print one profile, resolved (extends merged)",
    )
    show.add_argument("name", metavar="NAME", help="a shipped profile name or a path to a .toml")
    show.add_argument(
        "--format", choices=("toml", "json"), default="toml", help="output format (default: toml)"
    )
    _add_common(show)


def _run_profile(args: argparse.Namespace) -> int:
    if args.action is None:
        raise UsageError("say what to do with the profile: auvc profile show NAME")
    from compiler.cli.targets import TargetError, load_target_profile
    from compiler.profiles import profile_to_dict

    try:
        profile, warnings = load_target_profile(args.name)
    except TargetError as error:
        _profile_problem(error, args)
        return EXIT_USAGE
    if warnings:
        _write_profile_findings(warnings, args)
    data = profile_to_dict(profile)
    if args.format == "json":
        import json

        sys.stdout.write(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    else:
        from compiler.cli.render import terminal_safe
        from compiler.cli.toml_text import to_toml

        header = terminal_safe(f"# {profile.name}, resolved from {profile.path}")
        sys.stdout.write(header + "\n\n" + to_toml(data))
    return EXIT_OK


# --- rules and rule -----------------------------------------------------------------


def _add_rules(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format")


def _run_rules(args: argparse.Namespace) -> int:
    from compiler.rules import all_rules

    return _print_rules(list(all_rules().values()), args.format)


def _rule_group(word: str) -> list[Any]:
    """The rules whose code starts with ``word`` when it is a code prefix (``AUV2``,
    ``auv50``): one or two digits after AUV; empty otherwise."""
    import re

    from compiler.rules import all_rules

    prefix = word.strip().upper()
    if not re.fullmatch(r"AUV\d{1,2}", prefix):
        return []
    return [r for code, r in all_rules().items() if code.startswith(prefix)]


def _print_rules(rules: list[Any], fmt: str) -> int:
    if fmt == "json":
        import json

        rows = [
            {
                "code": r.code,
                "name": r.name,
                "severity": r.severity.value,
                "summary": r.summary,
                "fixable": r.fixable,
            }
            for r in rules
        ]
        sys.stdout.write(json.dumps(rows, indent=2, ensure_ascii=False) + "\n")
        return EXIT_OK
    if not rules:
        return EXIT_OK
    name_w = max(len(r.name) for r in rules)
    sev_w = max(len(r.severity.value) for r in rules)
    for r in rules:
        sys.stdout.write(
            f"{r.code}  {r.name:<{name_w}}  {r.severity.value:<{sev_w}}  {r.summary}\n"
        )
    return EXIT_OK


def _add_rule(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rule", metavar="CODE_OR_NAME", help="a rule code (AUV201) or name")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format")
    _add_common(parser)


def _run_rule(args: argparse.Namespace) -> int:
    from compiler.cli.config import rule_hint
    from compiler.rules import lookup

    rule = lookup(args.rule)
    if rule is None:
        group = _rule_group(args.rule)
        if group:
            # A prefix (AUV2, AUV50) names a range: list it, as `auvc rules` would.
            return _print_rules(group, args.format)
        raise UsageError(f"unknown rule {args.rule!r}.{rule_hint(args.rule)}")
    if args.format == "json":
        import json

        data = {
            "code": rule.code,
            "name": rule.name,
            "severity": rule.severity.value,
            "summary": rule.summary,
            "fixable": rule.fixable,
            "doc": rule.doc,
        }
        sys.stdout.write(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    elif _use_color(args.color, sys.stdout):
        from rich.console import Console
        from rich.markdown import Markdown

        Console(force_terminal=True, no_color=False).print(Markdown(rule.doc))
    else:
        sys.stdout.write(rule.doc)
    return EXIT_OK


# --- lsp ------------------------------------------------------------------------------


def _add_lsp(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--stdio",
        action="store_true",
        help="talk over standard input and output (the only transport; accepted for "
        "clients that pass it)",
    )
    parser.add_argument(
        "--rules-url",
        metavar="URL",
        help="where diagnostics link their rule's documentation (default: this "
        "installation's docs/rules.md when it has one); anchors are appended",
    )


def _run_lsp(args: argparse.Namespace) -> int:
    try:
        from compiler.lsp.server import serve
    except ImportError as error:
        raise UsageError(
            f"auvc lsp needs pygls ({error.name or error}): pip install 'auvc[lsp]'"
        ) from None
    serve(args.rules_url)
    return EXIT_OK


# --- verbs that live in their own module (imported when used) --------------------------


def _lazy(module: str, name: str) -> Callable[[Any], Any]:
    """``compiler.cli.<module>.<name>``, imported only when the verb runs or is parsed:
    check, port and convert (port_verbs), compile, render and import each pull in what
    only they need."""

    def call(arg: Any) -> Any:
        import importlib

        return getattr(importlib.import_module(f"compiler.cli.{module}"), name)(arg)

    return call


# --- the command --------------------------------------------------------------------


VERBS: tuple[Verb, ...] = (
    Verb("lint", "check mission files and report problems", _add_lint, _run_lint),
    Verb(
        "compile",
        "compile a mission into the target vehicle's files (auvc targets lists them)",
        _lazy("compile_verb", "add_compile_arguments"),
        _lazy("compile_verb", "run_compile"),
    ),
    Verb(
        "targets",
        "list the targets: profiles, backends, the files each writes, what the format carries",
        _lazy("compile_verb", "add_targets_arguments"),
        _lazy("compile_verb", "run_targets"),
    ),
    Verb("rules", "list every rule: code, name, severity, summary", _add_rules, _run_rules),
    Verb("rule", "explain one rule", _add_rule, _run_rule),
    Verb(
        "explain",
        "show what the vehicle will do: settings with provenance, lengths, times, findings",
        _add_explain,
        _run_explain,
    ),
    Verb("profiles", "list the shipped vehicle profiles", _add_profiles, _run_profiles),
    Verb(
        "profile", "show one vehicle profile (auvc profile show NAME)", _add_profile, _run_profile
    ),
    Verb(
        "check",
        "can these missions run on these vehicles? every mismatch, and a mission × vehicle table",
        _lazy("port_verbs", "add_check"),
        _lazy("port_verbs", "run_check"),
    ),
    Verb(
        "port",
        "carry a mission to another vehicle: substitute, clamp, or flag what needs a decision",
        _lazy("port_verbs", "add_port"),
        _lazy("port_verbs", "run_port"),
    ),
    Verb(
        "convert",
        "convert a mission between the geometry and the feature dialect, without loss",
        _lazy("port_verbs", "add_convert"),
        _lazy("port_verbs", "run_convert"),
    ),
    Verb(
        "render",
        "draw the compiled plan on a map: a self-contained HTML page or a PNG for reports",
        _lazy("render_verb", "add_arguments"),
        _lazy("render_verb", "run"),
    ),
    Verb(
        "import",
        "read a .waypoints, .plan, .bhv or IMC plan into an AUVGeoJSON mission",
        _lazy("import_verb", "add_import"),
        _lazy("import_verb", "run_import"),
    ),
    Verb("lsp", "run the language server for editors (LSP over stdio)", _add_lsp, _run_lsp),
)


def _terminal_columns() -> int:
    """``shutil.get_terminal_size().columns``, the same answer: argparse asks shutil for
    it on every ``add_argument``, and shutil imports zlib, bz2 and lzma (~5 ms of every
    start) for its archive functions."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns > 0:
        return columns
    try:
        return os.get_terminal_size(sys.__stdout__.fileno()).columns or 80  # type: ignore[union-attr]
    except (AttributeError, ValueError, OSError):
        return 80  # stdout is None, closed, detached or not a terminal


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, its width taken from ``_terminal_columns`` (not shutil)."""

    def __init__(
        self,
        prog: str,
        indent_increment: int = 2,
        max_help_position: int = 24,
        width: int | None = None,
    ) -> None:
        width = _terminal_columns() - 2 if width is None else width
        super().__init__(prog, indent_increment, max_help_position, width)


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of exiting, so ``main`` owns every exit code."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{message}\n\n{self.format_usage().rstrip()}")


def build_parser(only: str | None = None, *, alone: bool = False) -> argparse.ArgumentParser:
    """The whole command line; with ``only``, just that verb gets its arguments.

    Building every verb's arguments imports what their choices come from (the backends,
    the port engine): a run needs only its own verb's, so ``main`` passes it. With
    ``alone`` the other verbs are left out altogether (each is a parser of its own to
    build): for a command line whose first word is the verb, nothing else is parsed or
    printed by the top-level parser, so the result is the same."""
    parser = _Parser(
        prog="auvc",
        description="Compiler and linter for AUVGeoJSON missions.",
    )
    parser.add_argument("--version", action="version", version=f"auvc {compiler.__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="COMMAND", parser_class=_Parser)
    for verb in VERBS:
        if alone and verb.name != only:
            continue
        verb_parser = sub.add_parser(verb.name, help=verb.help, description=verb.help)
        if only is None or verb.name == only:
            verb.add_arguments(verb_parser)
        verb_parser.set_defaults(run=verb.run)
    return parser


def _requested_verb(argv: list[str]) -> str | None:
    """The verb a command line names (its first word that is not an option), if known."""
    first = next((word for word in argv if not word.startswith("-")), None)
    return first if any(verb.name == first for verb in VERBS) else None


# The variables OpenBLAS reads for its thread count (OpenBLAS driver/others/openblas_env.c).
_BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")


def _one_blas_thread() -> None:
    """Ask numpy's OpenBLAS for one thread, unless the user chose a number or numpy is
    loaded already. OpenBLAS starts a worker per core when numpy is imported and the
    workers spin waiting for work that auvc never gives them (its arrays are far below
    the size OpenBLAS splits across threads): about 0.1 s of CPU per process on two cores,
    a sixth of a compile. Results do not change: small operations run on one thread
    anyway. Forked lint workers inherit the setting."""
    if "numpy" not in sys.modules and not any(v in os.environ for v in _BLAS_THREAD_VARIABLES):
        os.environ["OPENBLAS_NUM_THREADS"] = "1"


def main(argv: list[str] | None = None) -> int:
    """Run ``auvc`` with ``argv`` (default: ``sys.argv[1:]``) and return the exit code."""
    _one_blas_thread()
    for stream in (sys.stdout, sys.stderr):
        # Source lines can hold any character; a narrow terminal encoding must not crash us.
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            with contextlib.suppress(ValueError, OSError):
                reconfigure(errors="backslashreplace")
    # No library warning reaches the terminal: findings are diagnostics, or nothing. The
    # library itself silences the known ones that say nothing about the mission
    # (compiler.library_warnings, for library users too); this catches any other. Forked
    # lint workers inherit the filter.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _main(argv)


def _main(argv: list[str] | None) -> int:
    given = sys.argv[1:] if argv is None else argv
    verb = _requested_verb(given)
    if verb is None:
        return _run_parser(given, None)
    # Every verb defines auvc's dataclasses and loads a profile: their generated methods,
    # the profile's parse and its schema verdict come from the cache of earlier runs
    # instead of being redone (compiler/runcache.py).
    from compiler import runcache

    runcache.install()
    try:
        return _run_parser(given, verb)
    finally:
        runcache.save()
        runcache.uninstall()  # a caller of main() in-process (tests) gets Python back


def _run_parser(given: list[str], verb: str | None) -> int:
    # No verb (``auvc --help``, ``auvc --version``, a typo): the verb list is all argparse
    # needs, so no verb's arguments are built and nothing they import is loaded.
    parser = build_parser(
        only=verb if verb is not None else "", alone=verb is not None and given[0] == verb
    )
    verbose = "-v" in given or "--verbose" in given
    try:
        if verb is not None:  # --origin belongs to a verb; --help must not load its module
            from compiler.cli.targets import join_negative_values

            given = join_negative_values(given)
        args = parser.parse_args(given)
        if args.verb is None:
            parser.print_help(sys.stderr)
            return EXIT_USAGE
        code: int = args.run(args)
        try:
            sys.stdout.flush()
        except BrokenPipeError:
            _silence_stdout()
        return code
    except SystemExit as exit_:  # --help and --version
        return exit_.code if isinstance(exit_.code, int) else EXIT_OK
    except UsageError as error:
        _error(str(error))
        return EXIT_USAGE
    except _Reported:
        return EXIT_USAGE
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        return 130
    except BrokenPipeError:
        # The reader went away (``auvc lint | head``): nothing left to say to anyone.
        _silence_stdout()
        return EXIT_FINDINGS
    except Exception as error:
        _internal_error("in auvc", error, verbose)
        return EXIT_USAGE


def _silence_stdout() -> None:
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


if __name__ == "__main__":
    # ``python -m compiler.cli.main`` runs this file as ``__main__``, a second copy of the
    # module beside the ``compiler.cli.main`` the verbs import: their exceptions
    # (``_Reported``, ``UsageError``) would then be another class than the one caught here.
    from compiler.cli.main import main as _installed_main

    raise SystemExit(_installed_main())
