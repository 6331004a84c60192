"""The porting verbs: ``auvc check``, ``auvc port``, ``auvc convert``, and ``lint --fix/--diff``.

``check PATH... --target a,b,c``: every finding of each mission on each vehicle, with
spans — exactly what ``auvc lint --target`` and ``auvc compile --target`` report for
that vehicle (an AUV400 that ``auvc port`` resolves carries the substitution as related
information), then a mission × vehicle table; exit 1 if any is an error. In
``--format json`` each finding carries ``target``.

``port PATH --to NAME [--from NAME] [-o FILE] [--clamp] [--force] [--diff]``: a table of
what porting does to each setting. Like ruff, nothing is written unless asked: without
``-o`` it is a dry run (``--diff`` prints the unified diff instead of the table), ``-o
FILE`` writes the ported mission, ``-o -`` prints it on stdout (the table then goes to
stderr). Exit 1 while any mismatch needs a decision; then nothing is written unless
``--force``, which writes ``auvc:port`` members on the undecided elements.

``convert PATH --to features|geometry [-o FILE]``: the other dialect, on stdout unless
``-o``. ``lint --fix`` writes safe fixes back to the files it lints (stdin: the fixed
text on stdout, findings on stderr); ``lint --diff`` prints them as a diff, writes
nothing and exits 1 when there is something to fix.

Every write is atomic (``compiler.fileio``: a temporary file beside the target, then
``os.replace``; a symbolic link is written through to its target), ``Fixed N`` is
printed only for files whose write succeeded, and no
verb writes to its input unless ``-o`` names it (``lint --fix`` is in-place by design).
This module does I/O and rendering only; what to change is decided in ``compiler.port``,
``compiler.fixes`` and ``compiler.convert``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from compiler.cli.main import EXIT_FINDINGS, EXIT_OK, EXIT_USAGE
from compiler.fileio import read_regular

if TYPE_CHECKING:
    from compiler.cli.discovery import Target
    from compiler.cli.targets import TargetOptions
    from compiler.pipeline import LintResult
    from compiler.port import PortResult
    from compiler.profiles import VehicleProfile

STDOUT = "-"


def _main() -> Any:
    from compiler.cli import main

    return main


# --- files ---------------------------------------------------------------------------------


def write_atomic(path: Path, data: bytes) -> None:
    """Replace ``path`` by ``data`` all at once (``compiler.fileio.write_atomic``: a reader
    sees the old file or the new one; a symbolic link is written through to its target;
    an existing file keeps its permissions). ``OSError`` / ``OutputError`` on failure."""
    from compiler.cli.render import terminal_safe
    from compiler.fileio import write_atomic as write

    for note in write(path, data).notes:
        sys.stderr.write(f"note: {terminal_safe(note)}\n")


def _read(path: str, stdin_name: str | None) -> tuple[str, bytes] | None:
    """(display name, bytes) of a path or ``-``; None after reporting why it failed."""
    main = _main()
    display = (stdin_name or "-") if path == "-" else path
    try:
        data = main._read_stdin() if path == "-" else read_regular(path)
    except FileNotFoundError:
        main._error(f"{path}: no such file or directory")
        return None
    except IsADirectoryError:
        main._error(f"{path}: is a directory; give a mission file")
        return None
    except OSError as error:
        main._error(f"cannot read {display}: {error.strerror or error}")
        return None
    return display, data


def _write_output(output: str, data: bytes) -> bool:
    """Write to ``-o``: stdout for ``-``, else atomically; False after reporting a failure."""
    if output == STDOUT:
        buffer = getattr(sys.stdout, "buffer", None)
        if buffer is not None:
            sys.stdout.flush()
            buffer.write(data)
            buffer.flush()
        else:
            sys.stdout.write(data.decode("utf-8"))
        return True
    from compiler.fileio import OutputError

    try:
        write_atomic(Path(output), data)
    except OutputError as error:
        _main()._error(str(error))
        return False
    except OSError as error:
        _main()._error(f"cannot write {output}: {error.strerror or error}")
        return False
    return True


def _profile(name: str, args: argparse.Namespace) -> VehicleProfile:
    from compiler.cli.targets import TargetError, load_target_profile

    main = _main()
    try:
        profile, warnings = load_target_profile(name)
    except TargetError as error:
        main._profile_problem(error, args)
        raise main._Reported() from None
    if warnings:
        main._write_profile_findings(warnings, args)
    return profile


def _positions(args: argparse.Namespace) -> tuple[Any, dict[str, Any]]:
    from compiler.cli.targets import TargetError, parse_lon_lat, parse_objects

    try:
        origin = parse_lon_lat(args.origin, "--origin") if args.origin else None
        return origin, parse_objects(args.objects)
    except TargetError as error:
        raise _main().UsageError(error.message) from None


def _add_positions(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("positions")
    group.add_argument(
        "--origin", metavar="LON,LAT", help="the origin of the Local frame (wins over `origin`)"
    )
    group.add_argument(
        "--object",
        dest="objects",
        action="append",
        metavar="NAME=LON,LAT",
        help="the position of an object a crs names; repeat for several",
    )


def _config(args: argparse.Namespace) -> Any:
    from compiler.cli.config import ConfigError, discover_config

    try:
        return discover_config(
            Path.cwd(), explicit=getattr(args, "config", None), isolated=args.isolated
        )
    except ConfigError as error:
        raise _main().UsageError(str(error)) from None


def _lines_to(stream: TextIO, lines: Sequence[Any], args: argparse.Namespace) -> None:
    from compiler.cli import render

    render.write(lines, stream, color=_main()._use_color(args.color, stream))


# --- lint --fix / --diff -----------------------------------------------------------------


def run_lint_fixes(
    targets: Sequence[Target],
    ignore_for: Callable[[Target], tuple[str, ...]],
    select: tuple[str, ...],
    vehicle: TargetOptions | None,
    fmt: str,
    args: argparse.Namespace,
) -> int:
    """``auvc lint --fix`` / ``--diff`` over the discovered files."""
    from compiler.diagnostics import has_errors
    from compiler.edits import unified_diff
    from compiler.fixes import fix_bytes
    from compiler.pipeline import LintOptions

    main = _main()
    results: list[LintResult] = []
    failed = False
    fixed = files_fixed = unsafe_fixed = 0
    diffs: list[str] = []
    report_stream = sys.stdout
    for target in targets:
        try:
            data = main._read_stdin() if target.path is None else read_regular(target.path)
        except OSError as error:
            main._error(f"cannot read {target.display}: {error.strerror or error}")
            failed = True
            continue
        options = (
            vehicle.lint_options(select, ignore_for(target))
            if vehicle is not None
            else LintOptions(select=select, ignore=ignore_for(target), complete=True)
        )
        try:
            # --diff only shows, so it shows the unsafe fixes too; --fix needs --unsafe-fixes.
            unsafe = bool(args.diff or getattr(args, "unsafe_fixes", False))
            outcome = fix_bytes(target.display, data, options, unsafe=unsafe)
        except Exception as error:  # a bug must not hide the other files' findings
            main._internal_error(f"while fixing {target.display}", error, args.verbose)
            failed = True
            continue
        if outcome.result is not None:
            results.append(outcome.result)
        if not outcome.changed and target.path is not None:
            continue
        if args.diff:
            if outcome.changed:
                diffs.append(unified_diff(target.display, outcome.original, outcome.text))
        elif target.path is None:
            report_stream = sys.stderr  # the fixed text owns stdout
            _write_output(STDOUT, outcome.encode())
        elif not _write_output(str(target.path), outcome.encode()):
            # Nothing was fixed in this file: its findings are those of the text still
            # on disk, and "Fixed N" must not count them.
            failed = True
            if outcome.result is not None:
                from compiler.pipeline import lint_bytes

                results[-1] = lint_bytes(target.display, data, options)
            continue
        if outcome.changed:
            fixed += len(outcome.fixed)
            unsafe_fixed += sum(f.unsafe for f in outcome.fixed)
            files_fixed += 1
    if args.diff:
        sys.stdout.write("".join(diffs))
        if fixed:
            sys.stderr.write(
                f"Would fix {_count(fixed, 'finding')} in {_count(files_fixed, 'file')}.\n"
            )
        if unsafe_fixed:
            sys.stderr.write(
                f"{unsafe_fixed} of these {'fixes is' if unsafe_fixed == 1 else 'fixes are'} "
                "unsafe: applied only with `--fix --unsafe-fixes`.\n"
            )
        return EXIT_USAGE if failed else (EXIT_FINDINGS if fixed else EXIT_OK)
    main._report(results, fmt, args, failed=failed, stream=report_stream)
    from compiler.cli import render

    if not render.get_format(fmt).machine and not args.quiet and fixed:
        report_stream.write(f"Fixed {_count(fixed, 'finding')} in {_count(files_fixed, 'file')}.\n")
    if failed:
        return EXIT_USAGE
    if not args.exit_zero and any(has_errors(r.diagnostics) for r in results):
        return EXIT_FINDINGS
    return EXIT_OK


def _count(n: int, noun: str) -> str:
    """``1 file``, ``2 files``: no "file(s)"."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


# --- check ----------------------------------------------------------------------------------


def add_check(parser: argparse.ArgumentParser) -> None:
    main = _main()
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="mission files, directories (searched for *.geojson) or -; default: .",
    )
    parser.add_argument(
        "--target",
        metavar="PROFILES",
        help="comma-separated vehicle profiles (names or .toml paths), e.g. lauv,remus100 "
        "(default: `target` from the configuration, else generic)",
    )
    formats = main._format_names()
    parser.add_argument(
        "--format",
        "--output-format",
        dest="format",
        type=main._choice(formats, "format"),
        metavar="{" + ",".join(formats) + "}",
        help="how to print findings (default: full); json adds a `target` key to each",
    )
    parser.add_argument("--select", action="append", metavar="CODES", help="codes to check")
    parser.add_argument("--ignore", action="append", metavar="CODES", help="codes to skip")
    main.add_config_arguments(parser)
    parser.add_argument(
        "--exit-zero", action="store_true", help="exit 0 even when errors are found"
    )
    parser.add_argument(
        "-q", "--quiet", action="store_true", help="print findings only, without the table"
    )
    _add_positions(parser)
    main._add_common(parser)


def run_check(args: argparse.Namespace) -> int:
    from compiler.cli.config import (
        ConfigError,
        PerFileIgnores,
        resolve_selection,
        split_selectors,
    )
    from compiler.cli.discovery import discover
    from compiler.cli.targets import object_names
    from compiler.diagnostics import has_errors
    from compiler.passes.context import PlanCache
    from compiler.pipeline import lint_bytes
    from compiler.port import check_findings

    main = _main()
    config = _config(args)
    try:
        selection = resolve_selection(
            config,
            select=split_selectors(args.select),
            ignore=split_selectors(args.ignore) or (),
        )
    except ConfigError as error:
        raise main.UsageError(str(error)) from None
    names = [n.strip() for n in (args.target or config.target or "generic").split(",")]
    names = [n for n in names if n]
    if not names:
        raise main.UsageError("--target needs at least one profile, e.g. --target lauv,remus100")
    profiles = [_profile(name, args) for name in dict.fromkeys(names)]
    origin, objects = _positions(args)
    fmt = args.format or config.output_format or "full"
    from compiler.bounds import Bounds  # [tool.auvc.bounds], validated when it was read

    bounds = Bounds().with_values(config.bounds, "[tool.auvc.bounds]")

    paths = args.paths or (["-"] if args.stdin_filename else ["."])
    found = discover(
        paths, root=config.root, include=config.include, exclude=config.exclude,
        stdin_name=args.stdin_filename or "-",
    )  # fmt: skip
    if found.missing:
        for path in found.missing:
            main._error(f"{path}: no such file or directory")
        return EXIT_USAGE
    if not found.targets:
        main._warning("no files to check")
        return EXIT_OK
    per_file = PerFileIgnores.from_config(config)

    from compiler.pipeline import LintOptions

    by_target: dict[str, list[LintResult]] = {p.name: [] for p in profiles}
    used: set[str] = set()  # objects the missions declare or use, for the --object check
    failed = False
    for target in found.targets:
        try:
            data = main._read_stdin() if target.path is None else read_regular(target.path)
        except OSError as error:
            main._error(f"cannot read {target.display}: {error.strerror or error}")
            failed = True
            continue
        ignore = (*selection.ignore, *per_file.codes_for(target.display, target.path))
        # One cache per file: targets that agree on an area's planning inputs (spacing,
        # turn radius, swath, pattern, …) share its plan instead of planning it again.
        plans = PlanCache()
        for profile in profiles:
            options = LintOptions(
                select=selection.select,
                ignore=ignore,
                profile=profile,
                origin=origin,
                objects=objects,
                complete=True,
                plans=plans,
                bounds=bounds,
            )
            try:
                result = check_findings(lint_bytes(target.display, data, options), profile)
            except Exception as error:
                main._internal_error(f"while checking {target.display}", error, args.verbose)
                failed = True
                continue
            used |= object_names(result.mission)
            result.mission = None  # only the findings are shown; let the IR go
            by_target[profile.name].append(result)
    if objects and any(by_target.values()):
        main._warn_unused_objects(objects, used)
    try:
        _check_report(by_target, [t.display for t in found.targets], fmt, args)
    except BrokenPipeError:
        main._silence_stdout()
    if failed:
        return EXIT_USAGE
    errors = any(has_errors(r.diagnostics) for rs in by_target.values() for r in rs)
    return EXIT_FINDINGS if errors and not args.exit_zero else EXIT_OK


def _check_report(
    by_target: dict[str, list[LintResult]], files: list[str], fmt: str, args: argparse.Namespace
) -> None:
    from compiler.cli import render

    spec = render.get_format(fmt)
    if fmt == "json":
        import json

        from compiler.cli.render.json_format import record

        rows = [
            {**record(r.path, d), "target": name}
            for name, results in by_target.items()
            for r in results
            for d in r.diagnostics
        ]
        sys.stdout.write(json.dumps(rows, indent=2, ensure_ascii=False) + "\n")
        return
    lines: list[Any] = []
    if spec.machine or fmt == "concise":
        prefixed = [_prefixed(r, name) for name, results in by_target.items() for r in results]
        lines = render.load(fmt)(prefixed)
    else:
        for name, results in by_target.items():
            if not any(r.diagnostics for r in results):
                continue
            if lines:
                lines.append(())
            lines.append(((f"── {name} ──", "label"),))
            lines.append(())
            lines += render.load(fmt)(results)
    if not spec.machine and not args.quiet:
        if lines:
            lines.append(())
        _lines_to(sys.stdout, lines, args)
        _write_matrix(by_target, files, args)
        return
    _lines_to(sys.stdout, lines, args)


def _prefixed(result: LintResult, target: str) -> LintResult:
    from dataclasses import replace

    return replace(
        result,
        diagnostics=[replace(d, message=f"[{target}] {d.message}") for d in result.diagnostics],
    )


def _cell(result: LintResult | None) -> tuple[str, str]:
    from compiler.diagnostics import Severity

    if result is None:
        return "not checked", "dim"
    errors = sum(d.severity is Severity.ERROR for d in result.diagnostics)
    warnings = sum(d.severity is Severity.WARNING for d in result.diagnostics)
    parts = []
    if errors:
        parts.append(f"{errors} error" + ("s" if errors != 1 else ""))
    if warnings:
        parts.append(f"{warnings} warning" + ("s" if warnings != 1 else ""))
    if not parts:
        return "ok", "success"
    return ", ".join(parts), "error" if errors else "warning"


def _write_matrix(
    by_target: dict[str, list[LintResult]], files: list[str], args: argparse.Namespace
) -> None:
    """The mission × vehicle table: rich on a terminal, aligned text otherwise."""
    names = list(by_target)
    lookup = {(r.path, name): r for name, rs in by_target.items() for r in rs}
    cells = [[_cell(lookup.get((f, n))) for n in names] for f in files]
    from compiler.cli.render import terminal_safe

    files = [terminal_safe(f) for f in files]  # file names as found: shown, never sent
    if _main()._use_color(args.color, sys.stdout):
        from rich.console import Console
        from rich.markup import escape
        from rich.table import Table

        from compiler.cli.render import STYLES

        table = Table(title="Missions × vehicles", title_justify="left")
        table.add_column("Mission", style="bold")
        for name in names:
            table.add_column(name)
        for f, row in zip(files, cells, strict=True):
            table.add_row(escape(f), *(f"[{STYLES[style]}]{text}[/]" for text, style in row))
        Console(file=sys.stdout, force_terminal=True, highlight=False).print(table)
        return
    widths = [max(len("MISSION"), *(len(f) for f in files))]
    widths += [max(len(n), *(len(row[i][0]) for row in cells)) for i, n in enumerate(names)]
    out = ["  ".join(t.ljust(w) for t, w in zip(["MISSION", *names], widths, strict=True)).rstrip()]
    for f, row in zip(files, cells, strict=True):
        texts = [f, *(text for text, _ in row)]
        out.append("  ".join(t.ljust(w) for t, w in zip(texts, widths, strict=True)).rstrip())
    sys.stdout.write("\n".join(out) + "\n")


# --- port ---------------------------------------------------------------------------------


def add_port(parser: argparse.ArgumentParser) -> None:
    main = _main()
    parser.add_argument("path", metavar="PATH", help="the mission file, or - for standard input")
    parser.add_argument(
        "--to", required=True, metavar="PROFILE", help="the new vehicle (profile name or .toml)"
    )
    parser.add_argument(
        "--from",
        dest="source",
        metavar="PROFILE",
        help="the vehicle the mission was written for (default: `target` from the "
        "configuration, else generic)",
    )
    parser.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        help="write the ported mission here (- for stdout); without it nothing is written",
    )
    parser.add_argument(
        "--clamp",
        action="store_true",
        help="move velocities and altitudes outside the new vehicle's envelope to its limits",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="write even when decisions are open, flagging those elements with auvc:port",
    )
    parser.add_argument(
        "--diff",
        action="store_true",
        help="print the changes as a unified diff (the table goes to stderr)",
    )
    parser.add_argument(
        "--format",
        choices=("full", "json"),
        default="full",
        help="full: a table of every setting's action (default); json: the same as data",
    )
    main.add_config_arguments(parser)
    _add_positions(parser)
    main._add_common(parser)


def run_port(args: argparse.Namespace) -> int:
    from compiler.port import port_bytes

    main = _main()
    config = _config(args)
    target = _profile(args.to, args)
    source_name = args.source or config.target
    source = _profile(source_name, args) if source_name else None
    origin, objects = _positions(args)
    read = _read(args.path, args.stdin_filename)
    if read is None:
        return EXIT_USAGE
    display, data = read
    try:
        result = port_bytes(
            display, data, target, source=source, clamp=args.clamp, origin=origin, objects=objects
        )
    except Exception as error:
        main._internal_error(f"while porting {display}", error, args.verbose)
        return EXIT_USAGE

    # stdout carries one thing: the mission (-o -), the diff (--diff), or the report.
    report = sys.stderr if args.output == STDOUT or args.diff else sys.stdout
    if result.blocked:
        _write_blocked(result, args)
        return EXIT_FINDINGS
    write = result.output(force=args.force)
    may_write = not result.needs_decision or args.force
    written: str | None = None
    status = EXIT_FINDINGS if result.needs_decision else EXIT_OK
    if args.output is not None and may_write:
        if not _write_output(args.output, result.encode(write)):
            return EXIT_USAGE
        written = args.output
    if args.diff:
        from compiler.edits import unified_diff

        sys.stdout.write(unified_diff(display, result.original, write))
    if args.format == "json":
        _port_json(result, written, report, args)
    else:
        _port_table(result, written, report, args)
    return status


def _write_blocked(result: PortResult, args: argparse.Namespace) -> None:
    from compiler.cli import render

    assert result.lint is not None
    lines = render.load("full")([result.lint]) if result.lint.source is not None else []
    _lines_to(sys.stderr, lines, args)
    _main()._error(
        f"cannot port {result.path}: fix the errors above first (auvc lint {result.path})"
    )


def _port_json(
    result: PortResult, written: str | None, stream: TextIO, args: argparse.Namespace
) -> None:
    import json

    from compiler.cli.render.json_format import record

    data = {
        "file": result.path,
        "from": result.source_profile,
        "to": result.target_profile,
        "needs_decision": result.needs_decision,
        "changed": result.output(force=args.force) != result.original,
        "written": written,
        "rows": [row.to_dict() for row in result.rows],
        "findings": [record(result.path, d) for d in result.remaining],
        "existing": [record(result.path, d) for d in result.existing],
    }
    stream.write(json.dumps(data, indent=2, ensure_ascii=False, default=str) + "\n")


def _show(value: Any) -> str:
    from compiler.ir import show_value

    if value is None:
        return "—"
    return value if isinstance(value, str) else show_value(value)


def _element(row: Any, width: int = 38) -> str:
    if row.title:
        title = row.title if len(row.title) <= width else row.title[: width - 1] + "…"
        return f"{row.kind} '{title}'"
    return row.kind


_ACTION_STYLE = {
    "kept": "dim",
    "substituted": "success",
    "clamped": "warning",
    "needs a decision": "error",
}


def _port_table(
    result: PortResult, written: str | None, stream: TextIO, args: argparse.Namespace
) -> None:
    main = _main()
    head = f"Porting {result.path}: {result.source_profile} → {result.target_profile}"
    header = ("LINE", "ELEMENT", "SETTING", "OLD", "NEW", "ACTION", "WHY")
    rows = [
        (
            str(r.line),
            _element(r),
            r.setting,
            _show(r.old),
            _show(r.new),
            r.action.value,
            r.reason + (f" [{r.code}]" if r.code else ""),
        )
        for r in result.rows
    ]
    from compiler.cli.render import terminal_safe

    # Titles, paths and values come from the mission: shown, never sent to the terminal.
    head = terminal_safe(head)
    rows = [tuple(terminal_safe(v) for v in row) for row in rows]
    if main._use_color(args.color, stream):
        from rich.console import Console
        from rich.markup import escape
        from rich.table import Table

        from compiler.cli.render import STYLES

        table = Table(title=escape(head), title_justify="left")
        for name in header:
            table.add_column(name.title(), overflow="fold", no_wrap=name != "WHY")
        for values, row in zip(rows, result.rows, strict=True):
            style = STYLES.get(_ACTION_STYLE[row.action.value], "")
            cells = [escape(v) for v in values]
            table.add_row(*cells[:5], f"[{style}]{cells[5]}[/]", cells[6])
        Console(file=stream, force_terminal=True, highlight=False).print(table)
    else:
        widths = [
            max(len(h), *(len(v[i]) for v in rows)) if rows else len(h)
            for i, h in enumerate(header)
        ]
        out = [head, ""]
        for values in (header, *rows):
            cells = [
                v.rjust(widths[0]) if i == 0 else v.ljust(widths[i]) for i, v in enumerate(values)
            ]
            out.append("  ".join(cells).rstrip())
        stream.write("\n".join(out) + "\n")
    stream.write("\n" + _port_status(result, written, args) + "\n")


def _port_status(result: PortResult, written: str | None, args: argparse.Namespace) -> str:
    from collections import Counter

    counts = Counter(r.action.value for r in result.rows if r.written or r.code)
    decided = [
        f"{counts[a]} setting{'s' if counts[a] != 1 else ''} {a}"
        for a in ("substituted", "clamped")
        if counts[a]
    ]
    open_ = sum(1 for r in result.rows if r.action.value == "needs a decision")
    parts = []
    if decided:
        parts.append(", ".join(decided))
    if open_:
        parts.append(f"{open_} need{'s' if open_ == 1 else ''} a decision")
    summary = "; ".join(parts) if parts else f"nothing to change for {result.target_profile}"
    if result.existing:
        n = len(result.existing)
        summary += (
            f" ({n} error{'s' if n != 1 else ''} the mission already has on "
            f"{result.source_profile} {'is' if n == 1 else 'are'} not porting changes: "
            f"auvc check --target {result.target_profile})"
        )
    if written:
        where = "stdout" if written == STDOUT else written
        tail = f"Wrote {where}" + (" with auvc:port markers." if open_ else ".")
    elif args.output is not None:
        tail = "Nothing written: decide first, or use --force to write with auvc:port markers."
    elif args.diff:
        tail = "Dry run: the diff is on stdout; use -o FILE to write."
    else:
        tail = "Dry run: use -o FILE to write the ported mission, --diff to see the changes."
    return f"{summary[0].upper()}{summary[1:]}. {tail}"


# --- convert -----------------------------------------------------------------------------


def add_convert(parser: argparse.ArgumentParser) -> None:
    main = _main()
    parser.add_argument("path", metavar="PATH", help="the mission file, or - for standard input")
    parser.add_argument(
        "--to",
        required=True,
        choices=("features", "geometry"),
        help="features: Feature/FeatureCollection with properties (geojson.io); "
        "geometry: bare geometries with foreign members (the paper's form)",
    )
    parser.add_argument(
        "-o", "--output", metavar="FILE", help="write the result here (default: stdout)"
    )
    parser.add_argument(
        "--stdin-filename", metavar="NAME", help="the name to show for standard input (-)"
    )
    main._add_common(parser)


def run_convert(args: argparse.Namespace) -> int:
    from compiler.cli import render
    from compiler.convert import convert_text
    from compiler.ir import Dialect
    from compiler.pipeline import LintOptions, lint_bytes, resolve_span

    main = _main()
    read = _read(args.path, args.stdin_filename)
    if read is None:
        return EXIT_USAGE
    display, data = read
    # AUV200: a coordinate no double holds (found with AUV031, right after parse).
    result = lint_bytes(display, data, LintOptions(select=("AUV0", "AUV1", "AUV200")))
    errors = [d for d in result.diagnostics if d.severity.value == "error"]
    if errors or result.source is None:
        result.diagnostics = errors
        _lines_to(sys.stderr, render.load("full")([result]), args)
        main._error(f"cannot convert {display}: fix the errors above first")
        return EXIT_FINDINGS
    source = result.source
    dialect = Dialect.FEATURE if args.to == "features" else Dialect.GEOMETRY
    converted = convert_text(source.text, dialect)
    if converted.text is None:
        found = [resolve_span(source, d) for d in converted.problems]
        result.diagnostics = sorted(found, key=lambda d: d.sort_key)
        _lines_to(sys.stderr, render.load("full")([result]), args)
        main._error(f"cannot convert {display} to the {dialect} dialect without loss")
        return EXIT_FINDINGS
    if not converted.changed:
        main._warning(f"{display} is already in the {dialect} dialect; output unchanged")
    body = (b"\xef\xbb\xbf" if source.had_bom else b"") + converted.text.encode("utf-8")
    return EXIT_OK if _write_output(args.output or STDOUT, body) else EXIT_USAGE


__all__ = [
    "add_check",
    "add_convert",
    "add_port",
    "run_check",
    "run_convert",
    "run_lint_fixes",
    "run_port",
    "write_atomic",
]
