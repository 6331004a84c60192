"""``auvc import FILE [-o OUT] [--dialect geometry|features] [--origin LON,LAT] [--target P]``.

Reads a mission another tool wrote (``compiler.importers``), prints the findings in the
foreign file, lints the imported mission for the target (default: the profile of the
format's own backend) and writes it: to ``-o`` atomically (a temporary file beside it,
then ``os.replace``), else to standard output. Nothing is written when the import has an
error, and ``-o`` never names the input. A ``.bhv`` takes its origin from ``--origin``,
else the ``.moos`` beside it (same stem, else the only one in the folder). Exit 0 once the
mission is written — the lint of the result is shown, as ``auvc lint`` would show it, but
findings true of the source do not fail the import; 1 when the file cannot be imported.

This module does I/O and rendering only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from compiler.cli.main import EXIT_FINDINGS, EXIT_OK, EXIT_USAGE


def add_import(parser: argparse.ArgumentParser) -> None:
    from compiler.cli import main as cli

    parser.add_argument(
        "path",
        metavar="FILE",
        help="a .waypoints / .txt (QGC WPL 110), .plan (QGroundControl), .bhv (MOOS-IvP) or "
        ".imc / .imc.json (IMC PlanSpecification) file",
    )
    parser.add_argument(
        "-o", "--output", metavar="OUT.geojson", help="write the mission here (default: stdout)"
    )
    parser.add_argument(
        "--dialect",
        choices=("geometry", "features"),
        default="geometry",
        help="geometry: bare geometries with members (the paper's form, default); "
        "features: Feature / FeatureCollection with properties (geojson.io)",
    )
    parser.add_argument(
        "--format",
        choices=cli._format_names(),
        default="full",
        help="how to print findings on standard error (default: full)",
    )
    parser.add_argument(
        "-q", "--quiet", action="store_true", help="print findings only, without the summary"
    )
    group = parser.add_argument_group("vehicle and positions")
    group.add_argument(
        "--target",
        metavar="PROFILE",
        help="the vehicle whose profile reads the file's sensor commands, gives the speed "
        "where the file sets none and lints the result (default: bluerov2 for .waypoints "
        "and .plan, remus100 for .bhv, lauv for IMC: the profile of the format's backend)",
    )
    group.add_argument(
        "--origin",
        metavar="LON,LAT",
        help="LatOrigin / LongOrigin of a .bhv's local grid, e.g. --origin -70.3304,43.8253 "
        "(wins over the .moos beside it)",
    )
    cli._add_common(parser)


def run_import(args: argparse.Namespace) -> int:
    from compiler.cli import main as cli
    from compiler.cli.port_verbs import _lines_to, _write_output
    from compiler.cli.render import load
    from compiler.importers import DEFAULT_PROFILE, ImportOptions, detect, import_bytes
    from compiler.pipeline import LintOptions, lint_bytes

    source = Path(args.path)
    try:
        data = source.read_bytes()
    except FileNotFoundError:
        cli._error(f"{args.path}: no such file or directory")
        return EXIT_USAGE
    except OSError as error:
        cli._error(f"cannot read {args.path}: {error.strerror or error}")
        return EXIT_USAGE
    if args.output not in (None, "-") and Path(args.output).resolve() == source.resolve():
        cli._error(f"{args.output} is the input file; write the mission elsewhere")
        return EXIT_USAGE
    args.objects = None  # no --object: a foreign file names no AUVGeoJSON object
    vehicle = cli._target(args, None)
    moos_text, moos_name = _moos_beside(source)
    options = ImportOptions(
        dialect=args.dialect,
        origin=vehicle.origin,
        profile=vehicle.profile if args.target else None,
        moos_text=moos_text,
        moos_name=moos_name,
    )
    result = import_bytes(args.path, data, options)
    render = load(args.format)
    if result.text is None:
        _lines_to(sys.stderr, render([result]), args)
        cli._error(f"cannot import {args.path}: fix the errors above; nothing written")
        return EXIT_FINDINGS
    target_name = args.target or DEFAULT_PROFILE[detect(args.path, data) or "waypoints"]
    from compiler.profiles import load_profile

    profile = vehicle.profile if args.target else load_profile(target_name)[0]
    shown = args.output if args.output not in (None, "-") else "<imported>"
    linted = lint_bytes(
        shown, result.text.encode("utf-8"), LintOptions(profile=profile, complete=True)
    )
    # One rendering of both files' findings: a machine format stays one document.
    shown_results = [r for r in (result, linted) if r.diagnostics]
    if shown_results:
        _lines_to(sys.stderr, render(shown_results), args)
    if not _write_output(args.output or "-", result.text.encode("utf-8")):
        return EXIT_USAGE
    if not args.quiet:
        kept = sum(1 for d in result.diagnostics if d.code in ("AUV610", "AUV611"))
        errors = sum(1 for d in linted.diagnostics if d.severity.value == "error")
        count = len(result.imported.elements) if result.imported else 0
        where = f"wrote {args.output}" if args.output not in (None, "-") else "imported"
        found = len(linted.diagnostics)
        verdict = f"{found} finding(s), {errors} error(s)" if found else "clean"
        sys.stderr.write(
            f"{where}: {count} element(s) from {result.format}; {kept} command(s) kept or "
            f"approximated; lint on {profile.name if profile else target_name}: {verdict}\n"
        )
    return EXIT_OK


def _moos_beside(path: Path) -> tuple[str | None, str | None]:
    """The .moos beside a .bhv: same stem, else the only one in its folder."""
    if path.suffix.lower() != ".bhv":
        return None, None
    candidate = path.with_suffix(".moos")
    if not candidate.exists():
        others = sorted(path.parent.glob("*.moos"))
        candidate = others[0] if len(others) == 1 else candidate
    try:
        return candidate.read_text(encoding="utf-8", errors="replace"), str(candidate)
    except OSError:
        return None, None


__all__ = ["add_import", "run_import"]
