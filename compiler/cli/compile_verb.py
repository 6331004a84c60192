"""The ``auvc compile`` and ``auvc targets`` verbs (registered in ``main.VERBS``).

``auvc compile PATH [--target PROFILE] [-o DIR] [--emit geojson]`` lints the mission for
the target, and only when no error is found writes the target's files: with ``-o DIR``
(created if missing) every file, as ``<mission-stem><suffix>``, atomically as a set
(``compiler.fileio.write_set``; never over the input, also one given on standard input
with ``--stdin-filename``, nor through a link at an output name); without it
the primary file goes to standard output and a note on standard error names the
companion files ``-o`` would add. Findings always go to standard error (standard output
may be the mission file), in any ``--format`` lint knows. Exit codes as lint: 0 written
(warnings allowed), 1 errors in the mission (nothing written), 2 usage or I/O errors.

``auvc targets`` lists the shipped profiles, their backends, the files each writes and
what the format can carry.

This module holds argument declarations and the glue between the compile driver and the
terminal; it imports only the standard library and the exit codes of ``compiler.cli.main``
at the top (start-up cost) and must not contain compile logic or rendering of its own.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from compiler.cli.main import EXIT_FINDINGS, EXIT_OK, EXIT_USAGE

if TYPE_CHECKING:
    from compiler.compile import CompileResult


def add_compile_arguments(parser: argparse.ArgumentParser) -> None:
    from compiler.backends.registry import TARGET, emit_names
    from compiler.cli import main as cli
    from compiler.cli.targets import add_target_arguments

    parser.add_argument("path", metavar="PATH", help="the mission file, or - for standard input")
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        metavar="DIR",
        help="write every file of the target into DIR (created if missing); without it the "
        "primary file goes to standard output",
    )
    parser.add_argument(
        "--emit",
        choices=emit_names(),
        default=TARGET,
        help="what to write: the target's own files (default), or geojson: the compiled "
        "plan as a FeatureCollection for geojson.io",
    )
    formats = cli._format_names()
    parser.add_argument(
        "--format",
        dest="format",
        choices=formats,
        default=None,
        help="how to print findings on standard error (default: full, or output-format "
        "from the configuration)",
    )
    parser.add_argument(
        "-q", "--quiet", action="store_true", help="print findings only, without the summary"
    )
    cli.add_config_arguments(parser)
    add_target_arguments(parser)
    cli._add_common(parser)


def run_compile(args: argparse.Namespace) -> int:
    from compiler.cli import main as cli
    from compiler.cli.config import ConfigError, discover_config, resolve_selection

    try:
        config = discover_config(Path.cwd(), explicit=args.config, isolated=args.isolated)
        selection = resolve_selection(config)
    except ConfigError as error:
        raise cli.UsageError(str(error)) from None
    vehicle = cli._target(args, config.target, config.bounds)
    from_stdin = args.path == "-"
    display = (args.stdin_filename or "-") if from_stdin else args.path
    from compiler.fileio import read_regular

    try:
        data = cli._read_stdin() if from_stdin else read_regular(args.path)
    except FileNotFoundError:
        cli._error(f"{args.path}: no such file or directory")
        return EXIT_USAGE
    except OSError as error:
        cli._error(f"cannot read {display}: {error.strerror or error}")
        return EXIT_USAGE

    from compiler.compile import CompileOptions, compile_bytes

    options = CompileOptions(
        lint=vehicle.lint_options(selection.select, selection.ignore), emit=args.emit
    )
    from compiler.backends import BackendUnavailable

    try:
        result = compile_bytes(display, data, options)
    except BackendUnavailable as error:
        cli._error(str(error))
        return EXIT_USAGE
    except Exception as error:  # a bug in a backend: report it, never a traceback
        cli._internal_error(f"while compiling {display}", error, args.verbose)
        return EXIT_USAGE
    if vehicle.objects and result.mission is not None:
        from compiler.cli.targets import object_names

        cli._warn_unused_objects(vehicle.objects, object_names(result.mission))
    _report(result, args.format or config.output_format or "full", args)
    if not result.ok:
        if not args.quiet:
            cli._error(
                f"{display}: nothing written for {result.profile.name}; fix the errors above"
            )
        return EXIT_FINDINGS
    if args.output is not None:
        from compiler.fileio import OutputError, write_set

        # The input is never overwritten, also when it came on standard input under a name.
        named = args.stdin_filename if from_stdin else args.path
        protect = [Path(named)] if named else []
        try:
            report = write_set(
                [(o.name, o.data) for o in result.outputs], args.output, protect=protect
            )
        except OutputError as error:
            cli._error(str(error))
            return EXIT_USAGE
        from compiler.cli.render import terminal_safe

        for note in report.notes:
            sys.stderr.write(f"note: {terminal_safe(note)}\n")
        if not args.quiet:
            for path, output in zip(report.paths, result.outputs, strict=True):
                sys.stderr.write(f"wrote {terminal_safe(str(path))} ({output.description})\n")
        return EXIT_OK
    primary, *companions = result.outputs
    if primary.binary and cli._isatty(sys.stdout):
        cli._error(f"{primary.name} is binary; write it with -o DIR or redirect standard output")
        return EXIT_USAGE
    buffer = getattr(sys.stdout, "buffer", None)
    if buffer is not None:
        sys.stdout.flush()
        buffer.write(primary.data)
        buffer.flush()
    else:
        sys.stdout.write(primary.data.decode("utf-8", errors="replace"))
    if companions and not args.quiet:
        names = ", ".join(f"{c.name} ({c.description})" for c in companions)
        sys.stderr.write(f"note: -o DIR would also write {names}\n")
    return EXIT_OK


def _report(result: CompileResult, fmt: str, args: argparse.Namespace) -> None:
    """Findings on standard error, as ``auvc lint`` would print them."""
    if not result.diagnostics:
        return
    from compiler.cli import main as cli
    from compiler.cli import render

    spec = render.get_format(fmt)
    color = not spec.machine and cli._use_color(args.color, sys.stderr)
    lines = render.load(fmt)([result])  # type: ignore[list-item]
    if not spec.machine and not getattr(args, "quiet", False):
        lines += [(), render.summary([result])]  # type: ignore[list-item]
    render.write(lines, sys.stderr, color=color)


# --- targets ---------------------------------------------------------------------------


def add_targets_arguments(parser: argparse.ArgumentParser) -> None:
    from compiler.cli import main as cli

    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format")
    cli._add_common(parser)


# Backends whose files need an optional package (pyproject.toml's extras): the package to
# import and the extra that installs it. None today: the imc backend writes its packet
# itself (compiler/backends/imc_packet.py); the "auvc[imc]" extra still installs imcpy,
# for reading the .imc back or sending it to a vehicle (docs/imc.md), not for compiling.
OPTIONAL_PACKAGES: dict[str, tuple[str, str]] = {}


def _requires(backend: str) -> dict[str, Any] | None:
    """What the backend needs installed, and whether it is (None: nothing optional)."""
    needed = OPTIONAL_PACKAGES.get(backend)
    if needed is None:
        return None
    import importlib.util

    package, extra = needed
    try:
        installed = importlib.util.find_spec(package) is not None
    except (ImportError, ValueError):
        installed = False
    return {"package": package, "extra": extra, "installed": installed}


def run_targets(args: argparse.Namespace) -> int:
    from compiler.backends.registry import EMITTERS, backend_for, emitter_class
    from compiler.cli import main as cli
    from compiler.profiles import available_profiles, describe_supports, load_profile_report

    rows: list[dict[str, Any]] = []
    broken = False
    for name in available_profiles():
        report = load_profile_report(name)
        if report.profile is None:
            broken = True
            cli._write_profile_findings([f for f in report.files if f.diagnostics], args)
            continue
        profile = report.profile
        backend = backend_for(profile)
        rows.append(
            {
                "name": profile.name,
                "backend": profile.backend,
                "description": backend.DESCRIPTION,
                "files": [spec.suffix for spec in backend.FILES],
                "capabilities": backend.capabilities(),
                "supports": describe_supports(profile),
                "requires": _requires(profile.backend),
            }
        )
    emitters = [
        {"emit": name, "description": emitter_class(name).DESCRIPTION} for name in sorted(EMITTERS)
    ]
    if args.format == "json":
        import json

        sys.stdout.write(
            json.dumps({"targets": rows, "emitters": emitters}, indent=2, ensure_ascii=False) + "\n"
        )
        return EXIT_USAGE if broken else EXIT_OK
    out: list[str] = []
    for row in rows:
        caps = row["capabilities"]
        out.append(f"{row['name']}  (backend {row['backend']}: {row['description']})")
        out.append(f"    files      {', '.join(row['files'])}")
        out.append(
            f"    format     altitude {caps['altitude']}; on-board areas {caps['onboard_areas']}; "
            f"sensors switched {caps['sensors']}; run-time objects {caps['runtime_objects']}"
        )
        out.append(f"    vehicle    {row['supports']}")
        needs = row["requires"]
        if needs is not None and not needs["installed"]:
            out.append(
                f"    needs      {needs['package']}, which is not installed: "
                f"pip install '{needs['extra']}' (lint and check work without it)"
            )
    for emitter in emitters:
        out.append(f"--emit {emitter['emit']}  (any target: {emitter['description']})")
    sys.stdout.write("\n".join(out) + "\n")
    return EXIT_USAGE if broken else EXIT_OK


__all__ = ["add_compile_arguments", "add_targets_arguments", "run_compile", "run_targets"]
