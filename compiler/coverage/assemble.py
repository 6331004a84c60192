"""Join the pieces of a pattern (cells, spirals, chains) in the best order.

A pattern hands over *items* — each a list of ``Variant`` s, the ways to fly one piece —
and a ``Router`` for its area. ``join`` orders them (``compiler.coverage.order``; costs from
``Router.cost_matrix``) and links consecutive pieces (join legs inside one area, transit
legs between the parts of a MultiPolygon); ``whole_variants`` offers the mission-level
ordering a few ways to fly the whole pattern — best overall, best from each corner of the
area when the exact solver is cheap, each also reversed where that is the same pattern —
so the start corner and direction stay free until the neighbours are known.

This module must not build patterns or know the IR.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from compiler.coverage import order
from compiler.coverage.geometry import JOIN, Path, Variant
from compiler.coverage.routing import Router
from compiler.coverage.turns import Pose, u_turn_length

MAX_WHOLE_VARIANTS = 8
# Extra exact runs from the area's corners only for this many items or fewer.
CORNER_MAX_ITEMS = 8
# Sliding track ends are priced only for connections at most this many (spacing + turn
# diameter) long: it is a local manoeuvre next to a zone, and far pairs gain little.
SLIDING_REACH = 2.0
# A clear connection this many U-turns long is also priced with its ends moved.
LONG_JOIN = 1.5
STRETCH_REACH = 1.5  # × (spacing + turn diameter)


def problem_for(
    items: Sequence[Sequence[Variant]],
    router: Router,
    *,
    start: Pose | None = None,
    end: Pose | None = None,
) -> tuple[order.Problem, list[Variant]]:
    """The ordering problem over ``items`` and the flat list of nodes (variants)."""
    nodes = [v for item in items for v in item]
    counts = [len(item) for item in items]
    transit = router.cost_matrix([v.end for v in nodes], [v.start for v in nodes])
    _refine_sliding(transit, nodes, router)
    first = None if start is None else router.cost_matrix([start], [v.start for v in nodes])[0]
    last = None if end is None else router.cost_matrix([v.end for v in nodes], [end])[:, 0]
    problem = order.Problem.build(counts, [v.length for v in nodes], transit, first, last)
    return problem, nodes


def _refine_sliding(transit: np.ndarray, nodes: Sequence[Variant], router: Router) -> None:
    """Where a node ends (or the next starts) at a forbidden zone and the straight way is
    blocked, price the connection with the track ends allowed to slide back."""
    if router.radius <= 0:
        return
    ends = [i for i, v in enumerate(nodes) if v.slack[1] > 0 or v.stretch[1] > 0]
    starts = [j for j, v in enumerate(nodes) if v.slack[0] > 0 or v.stretch[0] > 0]
    if not ends and not starts:
        return
    a = np.array([(v.end[0], v.end[1]) for v in nodes])
    b = np.array([(v.start[0], v.start[1]) for v in nodes])
    pairs = {(i, j) for i in ends for j in range(len(nodes))} | {
        (i, j) for j in starts for i in range(len(nodes))
    }
    pairs = sorted((i, j) for i, j in pairs if i != j)
    if not pairs:
        return
    ii = np.array([p[0] for p in pairs])
    jj = np.array([p[1] for p in pairs])
    reach = SLIDING_REACH * (router.spacing + 2 * router.radius)
    near = np.hypot(*(a[ii] - b[jj]).T) <= reach
    blocked = near & ~router.zones.clear_segments(a[ii], b[jj])
    # A clear but roundabout connection may also shrink to a plain turn with the ends moved.
    turn = u_turn_length(router.spacing, router.radius) if router.spacing > 0 else math.inf
    # Moving ends by a stretch or a slack only turns a join into a plain turn between
    # neighbouring tracks: look at pairs that close only.
    close = np.hypot(*(a[ii] - b[jj]).T) <= STRETCH_REACH * (router.spacing + 2 * router.radius)
    long = close & (transit[ii, jj] > LONG_JOIN * turn)
    for (i, j), hit, slow in zip(pairs, blocked, long, strict=True):
        u, v = nodes[i], nodes[j]
        if hit or (slow and (u.stretch[1] > 0 or v.stretch[0] > 0)):
            cost = router.sliding_cost(
                u.end, u.slack[1], v.start, v.slack[0], u.stretch[1], v.stretch[0]
            )
            transit[i, j] = min(transit[i, j], cost) if slow and not hit else cost


def link(
    variants: Sequence[Variant],
    router: Router,
    kind: str = JOIN,
    items: Sequence[int] = (),
) -> Variant:
    """Variants flown one after another, ``kind`` legs between them (each tagged with the
    part of the variant it leads to); where a variant ends (or the next starts) at a
    forbidden zone, its track is shortened if a flyable connection needs the room.
    ``items`` records which items the variants fly."""
    pieces = list(variants)
    links: list[list[Path]] = []
    for i in range(1, len(pieces)):
        u, v = pieces[i - 1], pieces[i]
        if router.radius > 0 and (
            u.slack[1] > 0 or v.slack[0] > 0 or u.stretch[1] > 0 or v.stretch[0] > 0
        ):
            du, dv, c = router.connect_sliding(
                u.end, u.slack[1], v.start, v.slack[0], u.stretch[1], v.stretch[0]
            )
            if du or dv:
                pieces[i - 1] = u.trimmed(0.0, du)
                pieces[i] = v.trimmed(dv, 0.0)
                links.append([Path(kind, c.points, c.length, _part(v))])
                continue
        links.append(transit(pieces[i - 1].end, pieces[i].start, router, kind, _part(v)))
    legs: list[Path] = list(pieces[0].legs)
    for joint, v in zip(links, pieces[1:], strict=True):
        legs.extend(joint)
        legs.extend(v.legs)
    slack = (pieces[0].slack[0], pieces[-1].slack[1])
    return Variant(tuple(legs), pieces[0].start, pieces[-1].end, slack, tuple(items))


def _part(v: Variant) -> int:
    return v.legs[0].part if v.legs else 0


def transit(a: Pose, b: Pose, router: Router, kind: str = JOIN, part: int = 0) -> list[Path]:
    """The leg from pose ``a`` to pose ``b`` (none when they coincide)."""
    if math.hypot(b[0] - a[0], b[1] - a[1]) < 1e-6 and _same_heading(a[2], b[2]):
        return []
    c = router.connect(a, b)
    return [Path(kind, c.points, c.length, part)]


def join(
    items: Sequence[Sequence[Variant]],
    router: Router,
    *,
    start: Pose | None = None,
    end: Pose | None = None,
    method: str = "auto",
) -> Variant:
    """The items in the best order found, each flown its best way, joined by transits."""
    if len(items) == 1 and start is None and end is None:
        return min(items[0], key=lambda v: v.length)
    problem, nodes = problem_for(items, router, start=start, end=end)
    solution = order.solve(problem, method=method)
    return link([nodes[k] for k in solution.nodes], router)


def whole_variants(
    items: Sequence[Sequence[Variant]],
    router: Router,
    kind: str = JOIN,
    *,
    reversible: bool = True,
) -> list[Variant]:
    """Ways to fly the whole pattern for the mission-level ordering (shortest first);
    each records in ``items`` the order it flies the items in. ``reversible``: flying a
    whole tour backwards is the same pattern (a meander; not a spiral, which would turn
    from converging to diverging)."""
    if not items or any(not item for item in items):
        return []
    if len(items) == 1:
        found = [replace(v, items=(0,)) for v in items[0]]
    else:
        problem, nodes = problem_for(items, router)
        found = []
        starts = [order.solve(problem)]
        if problem.items <= CORNER_MAX_ITEMS:
            xy = np.array([(v.start[0], v.start[1]) for v in nodes])
            lo, hi = xy.min(axis=0), xy.max(axis=0)
            for cx, cy in ((lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])):
                first = np.hypot(xy[:, 0] - cx, xy[:, 1] - cy)
                cornered = order.Problem(
                    problem.item_of, problem.internal, problem.transit, first, problem.last
                )
                starts.append(order.exact(cornered))
        for solution in starts:
            chosen = [nodes[k] for k in solution.nodes]
            found.append(link(chosen, router, kind, solution.order(problem)))
        if reversible:
            found += [v.reversed() for v in found]
    return _distinct(found)[:MAX_WHOLE_VARIANTS]


def written_and_best(items: Sequence[Sequence[Variant]], router: Router) -> tuple[float, float]:
    """Length of flying the items in the order given (best options) and in the best order
    found: what ordering saves."""
    if len(items) < 2:
        return 0.0, 0.0
    problem, _ = problem_for(items, router)
    as_written = list(range(problem.items))
    written = order.sequence(problem, as_written).cost
    return written, order.solve(problem, written=as_written).cost


def _distinct(variants: list[Variant]) -> list[Variant]:
    out: list[Variant] = []
    for v in sorted(variants, key=lambda v: v.length):
        if not any(_close(v.start, o.start) and _close(v.end, o.end) for o in out):
            out.append(v)
    return out


def _close(a: Pose, b: Pose) -> bool:
    return math.hypot(a[0] - b[0], a[1] - b[1]) < 1.0 and _same_heading(a[2], b[2])


def _same_heading(a: float, b: float) -> bool:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi) < 1e-3


__all__ = [
    "MAX_WHOLE_VARIANTS",
    "join",
    "link",
    "problem_for",
    "transit",
    "whole_variants",
    "written_and_best",
]
