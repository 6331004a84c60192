"""Hooks: a wall pass's end bent into the track on the next line, flown as one.

A wall pass (``compiler.coverage.walls``) beside a hole ends where the holed lines do, in
the middle of the next line's track: joined on its own it costs two loops to reach. Bent
into that track instead — a quarter turn — the pass and one part of the track are flown in
one go, and the track keeps the other part. ``options(lay)`` lists the bends that fit (for
each pass end, the part on either side of the bend); ``apply(lay, hooks)`` returns the
layout with them; ``improve(lay, cost)`` keeps, one pass end at a time, the bend that
lowers ``cost`` (the ordered length of the whole pattern).

This module must not lay tracks, order pieces or know the IR.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from compiler.coverage.meander import Layout, Track
from compiler.coverage.turns import Point, dubins_paths

STEEP = 0.9  # a pass end is bent only where it meets the lines at least this steeply (sin)


@dataclass(frozen=True, slots=True)
class Hook:
    """End ``end`` (0: first point, 1: last) of pass ``index`` bent into track ``pos`` of
    cell ``cell``, taking the part of it on ``side`` (-1: towards -x, +1: towards +x) of
    the point ``corner`` where the pass's line meets the track's."""

    index: int
    end: int
    cell: int
    pos: int
    side: int
    corner: Point


def options(lay: Layout) -> list[Hook]:
    """Every bend of a pass end into the next line's track that is flyable and clear."""
    r = lay.area.radius
    if r <= 0 or not lay.passes:
        return []
    out: list[Hook] = []
    for index, pts in enumerate(lay.passes):
        for end in (0, 1):
            tip, prev = (pts[0], pts[1]) if end == 0 else (pts[-1], pts[-2])
            h = math.atan2(tip[1] - prev[1], tip[0] - prev[0])
            if abs(math.sin(h)) < STEEP:
                continue
            up = 1 if math.sin(h) > 0 else -1
            for c, cell in enumerate(lay.cells):
                for pos, t in enumerate(cell):
                    gap = (t.y - tip[1]) * up
                    if t.sliver or not r - 1e-6 <= gap <= r + lay.area.spacing:
                        continue
                    x = tip[0] + (t.y - tip[1]) * math.cos(h) / math.sin(h)
                    if not t.a + 2 * r <= x <= t.b - 2 * r:
                        continue
                    for side in (-1, +1):
                        hook = Hook(index, end, c, pos, side, (x, t.y))
                        if _bent(lay, pts, [hook]) is not None:
                            out.append(hook)
    return out


def apply(lay: Layout, chosen: Sequence[Hook]) -> Layout | None:
    """``lay`` with ``chosen`` bends: each hooked track keeps the part beyond the bend
    (overlapping the turn), each pass carries its bends. None when they conflict."""
    if not chosen:
        return lay
    r = lay.area.radius
    cells = [list(cell) for cell in lay.cells]
    spans: dict[tuple[int, int], tuple[float, float]] = {}
    for hook in chosen:
        t = cells[hook.cell][hook.pos]
        lo, hi = spans.get((hook.cell, hook.pos), (t.a, t.b))
        if hook.side < 0:
            if lo != t.a:
                return None  # that part is already another pass's
            lo = hook.corner[0] - r
        else:
            if hi != t.b:
                return None
            hi = hook.corner[0] + r
        if hi - lo < r:
            return None
        spans[(hook.cell, hook.pos)] = (lo, hi)
    for (c, pos), (lo, hi) in spans.items():
        t = cells[c][pos]
        cells[c][pos] = _kept(t, lo, hi)
    passes = []
    for index, pts in enumerate(lay.passes):
        mine = [h for h in chosen if h.index == index]
        if len({h.end for h in mine}) < len(mine):
            return None
        path = _bent(lay, pts, mine) if mine else pts
        if path is None:
            return None
        passes.append(path)
    return replace(lay, cells=tuple(tuple(c) for c in cells), passes=tuple(passes))


def improve(lay: Layout, cost: Callable[[Layout], float | None]) -> Layout:
    """The layout with the bends that lower ``cost``, chosen one pass end at a time."""
    found = options(lay)
    best, best_cost = lay, cost(lay)
    chosen: list[Hook] = []
    for key in sorted({(h.index, h.end) for h in found}):
        others = [h for h in chosen if (h.index, h.end) != key]
        for hook in (h for h in found if (h.index, h.end) == key):
            candidate = apply(lay, [*others, hook])
            if candidate is None:
                continue
            c = cost(candidate)
            if c is not None and (best_cost is None or c < best_cost - 1e-6):
                best, best_cost, chosen = candidate, c, [*others, hook]
    return best


def _kept(t: Track, lo: float, hi: float) -> Track:
    at_a, at_b = lo == t.a, hi == t.b
    return replace(
        t,
        a=lo,
        b=hi,
        hole_a=t.hole_a and at_a,
        hole_b=t.hole_b and at_b,
        split_a=not at_a,
        split_b=not at_b,
        gap_a=t.gap_a if at_a else 0.0,
        gap_b=t.gap_b if at_b else 0.0,
    )


def _bent(lay: Layout, pts: Sequence[Point], hooks: Sequence[Hook]) -> tuple[Point, ...] | None:
    """Pass ``pts`` with its ends carried into the hooked tracks, or None if a bend is not
    clear of the zones."""
    line = list(pts)
    for hook in sorted(hooks, key=lambda h: h.end):
        t = lay.cells[hook.cell][hook.pos]
        if hook.end == 0:
            line = _bend(lay, line[::-1], hook, t)
            line = None if line is None else line[::-1]
        else:
            line = _bend(lay, line, hook, t)
        if line is None:
            return None
    return tuple(line)


def _bend(lay: Layout, line: list[Point], hook: Hook, t: Track) -> list[Point] | None:
    """``line`` (ending at the hooked end) carried on: the shortest clear Dubins path from
    its end into the track's line, a turn radius past the corner, then along the track to
    its end on the hook's side."""
    r = lay.area.radius
    (xa, ya), (xb, yb) = line[-2], line[-1]
    start = (xb, yb, math.atan2(yb - ya, xb - xa))
    heading = 0.0 if hook.side > 0 else math.pi
    target = (hook.corner[0] + hook.side * r, t.y, heading)
    far = (t.b if hook.side > 0 else t.a, t.y)
    for path in dubins_paths(start, target, r):
        pts = path.sample()
        if lay.router.zones.clear(pts):
            return [*line, *pts[1:], far]
    return None


__all__ = ["Hook", "apply", "improve", "options"]
