"""Whole-process start-up of ``auvc``, as a ratio to a bare ``python -c "import json"``.

    python bench/startup.py                          # this checkout
    python bench/startup.py --compare /work/main     # this checkout and another, side by side
    python bench/startup.py --runs 21                # more runs on a noisy machine

Four commands, each started as a fresh process the way a pre-commit hook or an editor
without the language server starts it:

- ``auvc --help``                                                goal ≤ 3× bare Python
- ``auvc lint`` on a small mission without areas (sidescan_lines) goal ≤ 5× bare Python
- ``auvc lint`` on examples/popov_island.geojson (2 KB, two survey areas planned)
- ``auvc compile examples/popov_island.geojson --target lauv -o DIR``  goal ≤ 0.6 s

Each figure is the median wall time, and the median CPU time (user + system of the
child), of several runs after one warm-up run (the page cache and the bytecode caches are
then warm, as after ``pip install``; so is auvc's run cache, ``compiler/runcache.py``, as
after any earlier run). One more row measures lint with that run cache deleted before each
run: what the first run after an install or an upgrade costs. The runs of bare Python
and of each checkout take turns, so a machine shared with other work slows all of them
alike and the ratios stay comparable; CPU time is the steadier of the two figures there.
The commands run ``python -m compiler.cli.main`` in the checkout, with ``PYTHONPATH`` set
to it.
``python -X importtime -m compiler.cli.main lint FILE`` shows where the time goes.

Not a test: nothing here asserts a threshold.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "sidescan_lines.geojson"
POPOV = ROOT / "examples" / "popov_island.geojson"
BARE = "python -c 'import json'"


def _run(argv: list[str], env: dict[str, str], *, cold: bool = False) -> tuple[float, float]:
    """Wall and CPU seconds of one run of ``argv``, in the checkout ``env`` names (``-m``
    puts the working directory before ``PYTHONPATH`` on the path); ``cold``: with the run
    cache deleted first."""
    if cold:
        for stale in Path(env["PYTHONPYCACHEPREFIX"]).rglob("auvc-runcache.*"):
            stale.unlink()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(argv, env=env, cwd=env["PYTHONPATH"], capture_output=True, check=False)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime


def _environment(tree: Path, cache: str) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(tree)
    # An installed auvc runs from bytecode compiled at install time: measure that, not the
    # compiler (this sandbox sets PYTHONDONTWRITEBYTECODE). The caches go to a directory of
    # their own, so no checkout gets a __pycache__.
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = cache
    return env


def _commands(out: str) -> list[tuple[str, list[str], str, bool]]:
    """(label, argv, goal, cold) for each row."""
    auvc = ["-m", "compiler.cli.main"]
    small = [*auvc, "lint", "--isolated", str(SMALL)]
    return [
        ("auvc --help", [*auvc, "--help"], "<= 3x", False),
        (f"auvc lint {SMALL.name} ({SMALL.stat().st_size} B)", small, "<= 5x", False),
        ("  the same, first run (no run cache)", small, "", True),
        (
            f"auvc lint {POPOV.name} ({POPOV.stat().st_size} B)",
            [*auvc, "lint", "--isolated", str(POPOV)],
            "",
            False,
        ),
        (
            "auvc compile popov_island --target lauv",
            [*auvc, "compile", str(POPOV), "--target", "lauv", "-o", out, "--isolated"],
            "<= 600 ms",
            False,
        ),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=11, help="runs per command (default 11)")
    parser.add_argument(
        "--compare", type=Path, metavar="CHECKOUT", help="another checkout to measure in turn"
    )
    args = parser.parse_args()
    trees = [ROOT] + ([args.compare.resolve()] if args.compare else [])
    with tempfile.TemporaryDirectory(prefix="auvc-startup-") as scratch:
        envs = [_environment(tree, f"{scratch}/pyc") for tree in trees]
        bare_argv = [sys.executable, "-c", "import json"]
        print(f"{'command':<42} {'checkout':<22} {'wall':>9} {'ratio':>6} {'CPU':>9} {'ratio':>6}")
        for label, argv, goal, cold in _commands(f"{scratch}/out"):
            command = [sys.executable, *argv]
            for env in (envs[0], *envs):  # warm-up: bytecode caches and page cache
                _run(command, env)
            bare: list[tuple[float, float]] = []
            timed: list[list[tuple[float, float]]] = [[] for _ in trees]
            for _ in range(args.runs):
                bare.append(_run(bare_argv, envs[0]))
                for i, env in enumerate(envs):
                    timed[i].append(_run(command, env, cold=cold))
            bare_wall = statistics.median(w for w, _ in bare)
            bare_cpu = statistics.median(c for _, c in bare)
            for tree, samples in zip(trees, timed, strict=True):
                wall = statistics.median(w for w, _ in samples)
                cpu = statistics.median(c for _, c in samples)
                print(
                    f"{label:<42} {str(tree)[-22:]:<22} {wall * 1000:6.1f} ms "
                    f"{wall / bare_wall:5.2f}x {cpu * 1000:6.1f} ms {cpu / bare_cpu:5.2f}x  {goal}"
                )
            print(
                f"{'  (' + BARE + ')':<42} {'':<22} {bare_wall * 1000:6.1f} ms {'':6} "
                f"{bare_cpu * 1000:6.1f} ms"
            )


if __name__ == "__main__":
    main()
