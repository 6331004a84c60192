"""The ``auvc render`` verb (registered in ``main.VERBS``): a map preview of the plan.

``auvc render MISSION --target P[,Q] -o FILE.html|FILE.png [--format html|png] [--dpi N]``
compiles the mission for each target with ``--emit geojson`` and writes one self-contained
HTML page (Leaflet inlined, a layer per target) or a PNG for a report (matplotlib, A4
landscape at 200 dpi by default). The format comes from the extension unless ``--format``
says. A mission with errors is still rendered, as far as it plans, with its findings on
the map; the findings also go to standard error, and the exit code is lint's: 0 no errors
(warnings allowed), 1 errors found (the file is written all the same), 2 usage or I/O
errors (nothing written). The file is written atomically: a failed render leaves no
partial file and never touches the input.

This module holds argument declarations and glue; it imports only the standard library and
the exit codes of ``compiler.cli.main`` at the top (start-up cost) and must not contain
drawing of its own (``compiler.preview``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from compiler.cli.main import EXIT_FINDINGS, EXIT_OK, EXIT_USAGE

if TYPE_CHECKING:
    from compiler.compile import CompileResult
    from compiler.preview.data import TargetRequest

FORMATS = ("html", "png")
DEFAULT_DPI = 200


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from compiler.cli import main as cli

    parser.add_argument("path", metavar="MISSION", help="the mission file, or - for standard input")
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        metavar="FILE",
        required=True,
        help="the file to write: FILE.html (a map page that works offline) or FILE.png",
    )
    parser.add_argument(
        "--format",
        dest="render_format",
        choices=FORMATS,
        default=None,
        help="html or png (default: from the extension of -o)",
    )
    parser.add_argument(
        "--dpi",
        type=_positive_int,
        default=DEFAULT_DPI,
        metavar="N",
        help=f"PNG resolution; the page is A4 landscape (default: {DEFAULT_DPI})",
    )
    parser.add_argument(
        "--findings",
        dest="format",
        choices=cli._format_names(),
        default=None,
        help="how to print findings on standard error (default: full, or output-format "
        "from the configuration)",
    )
    parser.add_argument(
        "-q", "--quiet", action="store_true", help="print findings only, without the summary"
    )
    cli.add_config_arguments(parser)
    from compiler.cli.targets import add_target_arguments

    add_target_arguments(parser)
    cli._add_common(parser)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 10 <= value <= 1200:
        raise argparse.ArgumentTypeError(f"{value} is outside 10–1200")
    return value


def output_format(output: Path, forced: str | None) -> str:
    """``--format`` if given, else the extension of ``-o``; a UsageError if neither says."""
    from compiler.cli import main as cli

    if forced is not None:
        return forced
    suffix = output.suffix.lower().lstrip(".")
    if suffix in ("html", "htm"):
        return "html"
    if suffix == "png":
        return "png"
    raise cli.UsageError(
        f"cannot tell the format from {output.name!r}: name it .html or .png, or give --format"
    )


def run(args: argparse.Namespace) -> int:
    from compiler.cli import main as cli
    from compiler.cli.config import ConfigError, discover_config, resolve_selection

    fmt = output_format(args.output, args.render_format)
    try:
        config = discover_config(Path.cwd(), explicit=args.config, isolated=args.isolated)
        selection = resolve_selection(config)
    except ConfigError as error:
        raise cli.UsageError(str(error)) from None
    requests = _requests(args, config.target, selection.select, selection.ignore)
    from_stdin = args.path == "-"
    display = (args.stdin_filename or "-") if from_stdin else args.path
    try:
        data = cli._read_stdin() if from_stdin else Path(args.path).read_bytes()
    except FileNotFoundError:
        cli._error(f"{args.path}: no such file or directory")
        return EXIT_USAGE
    except OSError as error:
        cli._error(f"cannot read {display}: {error.strerror or error}")
        return EXIT_USAGE
    if not from_stdin and _same_file(Path(args.path), args.output):
        cli._error(f"{args.output} would overwrite the input; choose another output file")
        return EXIT_USAGE
    if fmt == "png":
        from compiler.preview.png import PNG_EXTRA, png_available

        if not png_available():
            cli._error(f"PNG output needs matplotlib: pip install '{PNG_EXTRA}'")
            return EXIT_USAGE

    from compiler.preview.data import preview_data

    try:
        preview = preview_data(display, data, requests)
        if fmt == "html":
            from compiler.preview.html import render_html

            content = render_html(preview.data)
        else:
            from compiler.preview.png import render_png

            content = render_png(preview.data, dpi=args.dpi)
    except Exception as error:  # a bug in rendering: report it, never a traceback
        cli._internal_error(f"while rendering {display}", error, args.verbose)
        return EXIT_USAGE
    _report(preview.results, args.format or config.output_format or "full", args)
    try:
        write_atomically(args.output, content)
    except OSError as error:
        cli._error(f"cannot write {args.output}: {error.strerror or error}")
        return EXIT_USAGE
    if not args.quiet:
        sys.stderr.write(f"wrote {args.output} ({len(content):,} bytes, {fmt})\n")
    return EXIT_OK if preview.ok else EXIT_FINDINGS


def _requests(
    args: argparse.Namespace, default: str | None, select: tuple[str, ...], ignore: tuple[str, ...]
) -> list[TargetRequest]:
    """One request per name in ``--target a,b`` (or the configured / default target)."""
    from compiler.cli import main as cli
    from compiler.preview.data import TargetRequest
    from compiler.profiles import default_profile

    names = [n.strip() for n in (args.target or "").split(",") if n.strip()] or [None]
    requests: list[TargetRequest] = []
    for name in names:
        one = argparse.Namespace(**{**vars(args), "target": name})
        vehicle = cli._target(one, default)
        lint = vehicle.lint_options(select, ignore, estimates=True)
        requests.append(TargetRequest(vehicle.profile or default_profile(), lint))
    return requests


def _same_file(a: Path, b: Path) -> bool:
    import os

    return os.path.realpath(a) == os.path.realpath(b)


def write_atomically(target: Path, content: bytes) -> None:
    """Write beside the target, flush, then rename over it: never a half-written file."""
    import os
    import tempfile

    directory = target.parent if str(target.parent) else Path(".")
    handle, name = tempfile.mkstemp(dir=directory, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(content)
            stream.flush()
            os.fsync(stream.fileno())
        try:
            mode = target.stat().st_mode & 0o7777
        except OSError:
            mode = 0o644
        os.chmod(name, mode)
        os.replace(name, target)
    finally:
        if os.path.exists(name):
            os.unlink(name)


def _report(results: Sequence[CompileResult], fmt: str, args: argparse.Namespace) -> None:
    """Findings on standard error, as ``auvc lint`` prints them (one block per target)."""
    from compiler.cli import main as cli
    from compiler.cli import render

    shown = [r for r in results if r.diagnostics]
    if not shown:
        return
    spec = render.get_format(fmt)
    color = not spec.machine and cli._use_color(args.color, sys.stderr)
    lines: list[Any] = []
    for result in shown:
        if len(results) > 1 and not spec.machine:
            lines += [((f"target {result.profile.name}:", "label"),)]
        lines += render.load(fmt)([result])  # type: ignore[list-item]
    if not spec.machine and not args.quiet:
        lines += [(), render.summary(shown)]  # type: ignore[list-item]
    render.write(lines, sys.stderr, color=color)


__all__ = ["FORMATS", "add_arguments", "output_format", "run", "write_atomically"]
