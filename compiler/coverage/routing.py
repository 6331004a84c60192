"""Connections between poses that keep out of forbidden zones (the holes of survey areas).

``Zones`` holds the forbidden zones and, inside a survey area, the region a connection may
use (the area grown by a turning margin: turns at the ends of tracks happen just outside
the area, as surveys are flown, but a join must not wander off across a bay). A path is
*clear* when it enters no zone's interior (touching the edge is allowed, within ``TOL``) and
stays in the region.

``Router.connect(a, b)`` returns the shortest Dubins path from pose ``a`` to pose ``b`` that
is clear; when none is, the shortest polyline around the zones, found on a visibility graph
(the zones' corners pushed out by a small clearance, and the region's concave corners pulled
in) with networkx, its length estimated Dubins-style at both ends so that the figure is
what a vehicle with that turn radius flies. ``Router.cost_matrix`` gives the same lengths
for many pairs at once, testing straight lines in one vectorised shapely call, for the
ordering solvers.

This module must not know patterns, the IR or WGS84; it works in metres.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

from compiler.coverage.turns import Point, Pose, dubins_paths, heading_of, polyline_length

# Geometric tolerance in metres: a path may touch a zone's edge by this much.
TOL = 1e-3


@dataclass
class Zones:
    """Forbidden zones and an optional allowed region, prepared for fast tests."""

    holes: Sequence[Polygon]
    region: Polygon | None = None  # None: anywhere outside the zones
    margin: float = 0.0  # how far outside ``region`` a path may go (turning space)
    _blocked: Any = field(init=False, default=None)
    _allowed: Any = field(init=False, default=None)

    def __post_init__(self) -> None:
        shrunk = [h.buffer(-TOL) for h in self.holes if h.area > 0]
        shrunk = [s for s in shrunk if not s.is_empty]
        self._blocked = shapely.union_all(shrunk) if shrunk else None
        if self._blocked is not None:
            shapely.prepare(self._blocked)
        if self.region is not None:
            self._allowed = self.region.buffer(self.margin + TOL)
            shapely.prepare(self._allowed)

    @property
    def blocked(self) -> Any:
        """The union of the zones' interiors (shrunk by ``TOL``), or None."""
        return self._blocked

    @property
    def allowed(self) -> Any:
        return self._allowed

    def clear(self, points: Sequence[Point]) -> bool:
        """Whether the polyline through ``points`` is clear."""
        if len(points) < 2:
            geom: Any = shapely.points(points[0]) if points else None
            if geom is None:
                return True
        else:
            geom = shapely.linestrings(np.asarray(points, dtype=float))
        if self._blocked is not None and self._blocked.intersects(geom):
            return False
        return self._allowed is None or self._allowed.covers(geom)

    def clear_segments(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Vectorised ``clear`` for the straight segments a[i] → b[i] (arrays of shape (n, 2))."""
        n = len(a)
        if n == 0:
            return np.zeros(0, dtype=bool)
        coords = np.stack([a, b], axis=1).astype(float)
        # A zero-length segment is a point; shapely wants two distinct points for a line.
        same = np.all(np.abs(coords[:, 0] - coords[:, 1]) < 1e-12, axis=1)
        coords[same, 1, 0] += 1e-9
        lines = shapely.linestrings(coords)
        ok = np.ones(n, dtype=bool)
        if self._blocked is not None:
            ok &= ~shapely.intersects(self._blocked, lines)
        if self._allowed is not None:
            ok &= shapely.covers(self._allowed, lines)
        return ok

    def length_inside(self, points: Sequence[Point]) -> float:
        """Metres of the polyline inside the zones (0 for a clear path)."""
        if self._blocked is None or len(points) < 2:
            return 0.0
        return float(LineString(points).intersection(self._blocked).length)


@dataclass(frozen=True, slots=True)
class Connection:
    """A flown connection: ``points`` as emitted, ``length`` as flown (turn radius
    included), ``routed`` when it bends around a zone, ``sharp`` when the points are the
    bare route around the zones (the turn radius only estimated in ``length``), ``clear``
    False only when no clear way exists (the caller reports it)."""

    points: tuple[Point, ...]
    length: float
    routed: bool = False
    clear: bool = True
    sharp: bool = False


class Router:
    """Clear connections inside one set of ``Zones`` for a vehicle of turn ``radius``."""

    def __init__(self, zones: Zones, radius: float, clearance: float, spacing: float = 0.0) -> None:
        self.zones = zones
        self.radius = max(0.0, radius)
        self.clearance = max(clearance, 10 * TOL)
        self.spacing = spacing  # of the pattern it serves (sizes local manoeuvres)
        self._graph: Any = None
        self._nodes: np.ndarray | None = None
        # Sliding connections priced so far: the ordering of every layout tried for one
        # area (compiler.coverage.hooks) asks for the same pairs again.
        self._sliding: dict[tuple[float, ...], tuple[float, float, Connection]] = {}
        self._costs: dict[tuple[float, ...], float] = {}
        self._route_cache: dict[tuple[float, ...], tuple[Point, ...] | None] = {}

    # --- single connections ---------------------------------------------------------------

    def connect(self, a: Pose, b: Pose) -> Connection:
        paths = dubins_paths(a, b, self.radius)
        points = paths[0].sample()
        if self.zones.clear(points):
            return Connection(tuple(points), paths[0].length)
        route = self.route((a[0], a[1]), (b[0], b[1]))
        flown = self._fly(a, b, route) if route is not None and len(route) > 2 else None
        # A longer Dubins word can still beat flying round the zones (a turn the other way).
        bound = flown.length if flown is not None else math.inf
        for path in paths[1:]:
            if path.length >= bound:
                break
            points = path.sample()
            if self.zones.clear(points):
                return Connection(tuple(points), path.length)
        if flown is not None:
            return flown
        if route is None:
            straight = ((a[0], a[1]), (b[0], b[1]))
            length = self.estimate_route(a, b, list(straight))
            return Connection(straight, length, clear=False, sharp=True)
        length = self.estimate_route(a, b, route)
        return Connection(tuple(route), length, routed=len(route) > 2, sharp=self.radius > 0)

    def _fly(self, a: Pose, b: Pose, route: Sequence[Point]) -> Connection | None:
        """The route flown with the turn radius — a Dubins path onto its first leg, its
        straight legs, a Dubins path off its last — when that is clear."""
        first = (route[1][0], route[1][1], heading_of(route[1], route[2]))
        last = (route[-2][0], route[-2][1], heading_of(route[-3], route[-2]))
        head = dubins_paths(a, first, self.radius)[0]
        tail = dubins_paths(last, b, self.radius)[0]
        points = [*head.sample(), *route[2:-2], *tail.sample()]
        if not self.zones.clear(points):
            return None
        length = head.length + polyline_length(route[1:-1]) + tail.length
        return Connection(tuple(points), length, routed=True)

    def estimate_route(self, a: Pose, b: Pose, route: Sequence[Point]) -> float:
        """What flying ``route`` from pose ``a`` to pose ``b`` costs with the turn radius:
        Dubins from ``a`` onto the first leg and from the last leg into ``b``."""
        if len(route) <= 2:
            return max(dubins_paths(a, b, self.radius)[0].length, polyline_length(route))
        first = (route[1][0], route[1][1], heading_of(route[1], route[2]))
        last_from = (route[-2][0], route[-2][1], heading_of(route[-3], route[-2]))
        middle = polyline_length(route[1:-1])
        head = dubins_paths(a, first, self.radius)[0].length
        tail = dubins_paths(last_from, b, self.radius)[0].length
        return max(head + middle + tail, polyline_length(route))

    def connect_sliding(
        self,
        a: Pose,
        slack_a: float,
        b: Pose,
        slack_b: float,
        stretch_a: float = 0.0,
        stretch_b: float = 0.0,
    ) -> tuple[float, float, Connection]:
        """A connection where pose ``a`` may move back along its heading by up to
        ``slack_a`` (shortening the track it ends) and ``b`` forward by up to ``slack_b``,
        or the other way by up to ``stretch_a`` / ``stretch_b`` (lengthening them; shifts
        then negative): ``(shift_a, shift_b, connection)`` for the shortest connection the
        vehicle can fly as drawn — the track given up is not counted as saved, since the
        ground under it is seen only where the connection passes, and track added is
        counted — and no shift when nothing flies or nothing is shorter. The route round
        the zones is found once; shifted ends only change how it is joined. Shifts are
        tried smallest first, up to two turn radii beyond the first that flies."""
        key = (*a, slack_a, *b, slack_b, stretch_a, stretch_b)
        if key not in self._sliding:
            self._sliding[key] = self._connect_sliding(a, slack_a, b, slack_b, stretch_a, stretch_b)
        return self._sliding[key]

    def _connect_sliding(
        self,
        a: Pose,
        slack_a: float,
        b: Pose,
        slack_b: float,
        stretch_a: float,
        stretch_b: float,
    ) -> tuple[float, float, Connection]:
        plain = self.connect(a, b)
        stretching = stretch_a > 0 or stretch_b > 0
        if plain.clear and not plain.sharp and not stretching:
            return 0.0, 0.0, plain
        route = self.route((a[0], a[1]), (b[0], b[1]))
        best: tuple[float, float, float, Connection] | None = None
        if plain.clear and not plain.sharp:
            best = (plain.length, 0.0, 0.0, plain)
        combos = self._combos(slack_a, slack_b, stretch_a, stretch_b)[1:]
        first: float | None = None
        for da, db in combos:
            size = abs(da) + abs(db)
            if first is not None and size > first + 2 * self.radius + 1e-9:
                break
            a2, b2 = _slide(a, -da), _slide(b, db)
            added = max(0.0, -da) + max(0.0, -db)
            if best is not None and math.dist(a2[:2], b2[:2]) + added >= best[0]:
                continue  # not even the straight line would beat what is in hand
            found = None
            direct = dubins_paths(a2, b2, self.radius)[0]
            if best is not None and direct.length + added >= best[0]:
                continue  # no flyable connection is shorter than the Dubins path
            points = direct.sample()
            if self.zones.clear(points):
                found = Connection(tuple(points), direct.length)
            elif route is not None and len(route) > 2:
                found = self._fly(a2, b2, [(a2[0], a2[1]), *route[1:-1], (b2[0], b2[1])])
            if found is None:
                continue
            first = size if first is None else first
            score = found.length + added
            if best is None or score < best[0] - 1e-9:
                best = (score, da, db, found)
        if best is None:
            return 0.0, 0.0, plain
        return best[1], best[2], best[3]

    def sliding_cost(
        self,
        a: Pose,
        slack_a: float,
        b: Pose,
        slack_b: float,
        stretch_a: float = 0.0,
        stretch_b: float = 0.0,
    ) -> float:
        """What ``connect_sliding``'s connection adds to the path (its length less the
        track it cuts, plus the track it adds)."""
        da, db, c = self.connect_sliding(a, slack_a, b, slack_b, stretch_a, stretch_b)
        return c.length - da - db

    def _combos(
        self, slack_a: float, slack_b: float, stretch_a: float = 0.0, stretch_b: float = 0.0
    ) -> list[tuple[float, float]]:
        """Shift pairs to try, least shift first: one end, the other, or both (alike, or
        one shortened as much as the other grows)."""
        sa = self._shifts(slack_a) + [-s for s in self._shifts(stretch_a)[1:]]
        sb = self._shifts(slack_b) + [-s for s in self._shifts(stretch_b)[1:]]
        combos = {(0.0, 0.0)}
        combos.update((s, 0.0) for s in sa)
        combos.update((0.0, t) for t in sb)
        combos.update((s, t) for s in sa for t in sb if abs(abs(s) - abs(t)) < 1e-9)
        return sorted(combos, key=lambda c: (abs(c[0]) + abs(c[1]), c))

    def _shifts(self, slack: float) -> list[float]:
        if slack <= 0 or self.radius <= 0:
            return [0.0]
        steps = (0.5, 1.0, 2.0, 3.0)
        out = [0.0, *(f * self.radius for f in steps if f * self.radius <= slack + 1e-9)]
        if slack > 1e-9 and all(abs(slack - s) > 1e-6 for s in out):
            out.append(slack)  # all of it: a stretch back to where the turn just fits
        return sorted(out)

    def route(self, a: Point, b: Point) -> list[Point] | None:
        """Shortest clear polyline from ``a`` to ``b`` (straight when that is clear)."""
        key = (a[0], a[1], b[0], b[1])
        if key not in self._route_cache:
            found = self._route(a, b)
            self._route_cache[key] = None if found is None else tuple(found)
        cached = self._route_cache[key]
        return None if cached is None else list(cached)

    def _route(self, a: Point, b: Point) -> list[Point] | None:
        ends = np.array([a]), np.array([b])
        if self.zones.clear_segments(*ends)[0]:
            return [a, b]
        graph, nodes = self._visibility()
        if len(nodes) == 0:
            return None
        import networkx as nx

        ia = self._visible_from(a, nodes)
        ib = self._visible_from(b, nodes)
        if not ia.any() or not ib.any():
            return None
        graph.add_node("a")
        graph.add_node("b")
        try:
            for i in np.flatnonzero(ia):
                graph.add_edge("a", int(i), weight=float(np.hypot(*(nodes[i] - a))))
            for i in np.flatnonzero(ib):
                graph.add_edge("b", int(i), weight=float(np.hypot(*(nodes[i] - b))))
            try:
                path = nx.shortest_path(graph, "a", "b", weight="weight")
            except nx.NetworkXNoPath:
                return None
        finally:
            graph.remove_node("a")
            graph.remove_node("b")
        return [a, *[(float(nodes[i][0]), float(nodes[i][1])) for i in path[1:-1]], b]

    # --- many connections at once -----------------------------------------------------------

    def cost_matrix(self, ends: Sequence[Pose], starts: Sequence[Pose]) -> np.ndarray:
        """``m[i, j]``: the flown length from pose ``ends[i]`` to pose ``starts[j]``.

        Where the straight line is clear the Dubins length stands (a Dubins path that
        bulges into a zone is rare and handled when the connection is built); elsewhere
        the route around the zones, estimated as ``connect`` does."""
        e = np.array([(p[0], p[1]) for p in ends], dtype=float).reshape(-1, 2)
        s = np.array([(p[0], p[1]) for p in starts], dtype=float).reshape(-1, 2)
        n, m = len(e), len(s)
        out = np.zeros((n, m))
        if n == 0 or m == 0:
            return out
        # Pairs priced before (another layout of the same area shares most poses).
        todo = []
        for i in range(n):
            for j in range(m):
                known = self._costs.get((*ends[i], *starts[j]))
                if known is None:
                    todo.append((i, j))
                else:
                    out[i, j] = known
        if not todo:
            return out
        ii = np.array([p[0] for p in todo])
        jj = np.array([p[1] for p in todo])
        ok = self.zones.clear_segments(e[ii], s[jj])
        radius = self.radius
        blocked = np.array([p for p, clear in zip(todo, ok, strict=True) if not clear])
        routes = self._routes(e, s, blocked) if len(blocked) else {}
        for (i, j), clear in zip(todo, ok, strict=True):
            if clear:
                cost = dubins_paths(ends[i], starts[j], radius)[0].length
            else:
                route = routes.get((i, j))
                if route is None:
                    cost = 1e3 * (1.0 + float(np.hypot(*(e[i] - s[j]))))
                else:
                    cost = self.estimate_route(ends[i], starts[j], route)
            out[i, j] = cost
            self._costs[(*ends[i], *starts[j])] = cost
        return out

    def _routes(
        self, sources: np.ndarray, targets: np.ndarray, pairs: np.ndarray
    ) -> dict[tuple[int, int], list[Point]]:
        """Shortest routes for many (source, target) index pairs: the query points join a
        copy of the visibility graph once, then one Dijkstra per source."""
        import networkx as nx

        graph, nodes = self._visibility()
        if len(nodes) == 0:
            return {}
        g = graph.copy()
        need_s = sorted({int(i) for i, _ in pairs})
        need_t = sorted({int(j) for _, j in pairs})
        for tag, points, idx in (("s", sources, need_s), ("t", targets, need_t)):
            for k in idx:
                p = (float(points[k][0]), float(points[k][1]))
                seen = self._visible_from(p, nodes)
                for v in np.flatnonzero(seen):
                    g.add_edge((tag, k), int(v), weight=float(np.hypot(*(nodes[v] - p))))
        out: dict[tuple[int, int], list[Point]] = {}
        wanted: dict[int, list[int]] = {}
        for i, j in pairs:
            wanted.setdefault(int(i), []).append(int(j))
        for i, js in wanted.items():
            if ("s", i) not in g:
                continue
            _, paths = nx.single_source_dijkstra(g, ("s", i), weight="weight")
            for j in js:
                path = paths.get(("t", j))
                if path is None:
                    continue
                a = (float(sources[i][0]), float(sources[i][1]))
                b = (float(targets[j][0]), float(targets[j][1]))
                inner = [
                    (float(nodes[v][0]), float(nodes[v][1]))
                    if isinstance(v, int)
                    else _point(v, sources, targets)
                    for v in path[1:-1]
                ]
                out[(i, j)] = [a, *inner, b]
        return out

    # --- the visibility graph ---------------------------------------------------------------

    def _visibility(self) -> tuple[Any, np.ndarray]:
        if self._graph is not None and self._nodes is not None:
            return self._graph, self._nodes
        import networkx as nx

        c = self.clearance
        candidates: list[Point] = []
        for hole in self.zones.holes:
            grown = hole.buffer(c, join_style="mitre", mitre_limit=3.0)
            for poly in getattr(grown, "geoms", [grown]):
                candidates.extend(tuple(p) for p in poly.exterior.coords[:-1])
        region = self.zones.region
        if region is not None:
            shrunk = region.buffer(-c, join_style="mitre", mitre_limit=3.0)
            for poly in getattr(shrunk, "geoms", [shrunk]):
                if poly.is_empty:
                    continue
                for ring in (poly.exterior, *poly.interiors):
                    candidates.extend(_reflex_vertices(list(ring.coords)[:-1], ring.is_ccw))
        pts = np.array(candidates, dtype=float).reshape(-1, 2)
        if len(pts):
            inside = np.ones(len(pts), dtype=bool)
            if self.zones.blocked is not None:
                inside &= ~shapely.intersects_xy(self.zones.blocked, pts[:, 0], pts[:, 1])
            if self.zones.allowed is not None:
                inside &= shapely.intersects_xy(self.zones.allowed, pts[:, 0], pts[:, 1])
            pts = pts[inside]
        graph = nx.Graph()
        graph.add_nodes_from(range(len(pts)))
        if len(pts) > 1:
            i, j = np.triu_indices(len(pts), k=1)
            ok = self.zones.clear_segments(pts[i], pts[j])
            lengths = np.hypot(*(pts[i] - pts[j]).T)
            graph.add_weighted_edges_from(
                (int(a), int(b), float(w))
                for a, b, w in zip(i[ok], j[ok], lengths[ok], strict=True)
            )
        self._graph, self._nodes = graph, pts
        return graph, pts

    def _visible_from(self, p: Point, nodes: np.ndarray) -> np.ndarray:
        a = np.repeat(np.array([p], dtype=float), len(nodes), axis=0)
        return self.zones.clear_segments(a, nodes)


def _reflex_vertices(ring: list[tuple[float, ...]], ccw: bool) -> list[Point]:
    """Vertices where the ring turns away from its interior (for an exterior ring that is
    counter-clockwise, the right turns): the only corners a shortest path bends around."""
    out: list[Point] = []
    n = len(ring)
    for k in range(n):
        p, q, r = ring[k - 1], ring[k], ring[(k + 1) % n]
        cross = (q[0] - p[0]) * (r[1] - q[1]) - (q[1] - p[1]) * (r[0] - q[0])
        if (cross < 0) if ccw else (cross > 0):
            out.append((float(q[0]), float(q[1])))
    return out


def _point(tag: tuple[str, int], sources: np.ndarray, targets: np.ndarray) -> Point:
    points = sources if tag[0] == "s" else targets
    return (float(points[tag[1]][0]), float(points[tag[1]][1]))


def _slide(pose: Pose, distance: float) -> Pose:
    return (
        pose[0] + math.cos(pose[2]) * distance,
        pose[1] + math.sin(pose[2]) * distance,
        pose[2],
    )


def straight_length(a: Point, b: Point) -> float:
    return math.hypot(b[0] - a[0], b[1] - a[1])


__all__ = ["TOL", "Connection", "Router", "Zones", "straight_length"]
