"""Static stability: support polygons and the centre-of-gravity margin, in plain Python.

Plain Python on purpose: a handful of feet per call, and ``hexnet lint`` must
not pay numpy's import. Positions are (x, y) in the body frame, x forward.
"""

from __future__ import annotations

import itertools
import math
from typing import Iterable, Sequence

from hexnet.spec.model import Geometry, GeometryKind

__all__ = ["convex_hull", "margin", "hull_margin", "hull_edges", "edges_margin", "support_margin", "envelope_margin"]

Point = tuple[float, float]


def convex_hull(points: Iterable[Point]) -> list[Point]:
    """The convex hull, counter-clockwise, without collinear points (Andrew's monotone chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o: Point, a: Point, b: Point) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-12:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-12:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _segment_distance(p: Point, a: Point, b: Point) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def margin(point: Point, feet: Sequence[Point]) -> float:
    """Signed distance from ``point`` to the edge of the support polygon: positive inside.

    Fewer than three non-collinear feet give no area, so the margin is the
    negated distance to the hull (zero on it): static stability needs area.

    >>> margin((0.0, 0.0), [(1, 1), (-1, 1), (-1, -1), (1, -1)])
    1.0
    >>> margin((2.0, 0.0), [(1, 1), (-1, 1), (-1, -1), (1, -1)])
    -1.0
    """
    return hull_margin(point, convex_hull(feet))


def hull_margin(point: Point, hull: Sequence[Point]) -> float:
    """:func:`margin` of ``point`` over a hull :func:`convex_hull` returned (a world whose feet stay put
    while the body moves computes the hull once)."""
    if not hull:
        return -math.inf
    if len(hull) == 1:
        return -math.hypot(point[0] - hull[0][0], point[1] - hull[0][1])
    if len(hull) == 2:
        return -_segment_distance(point, hull[0], hull[1])
    inside = True
    best = math.inf
    px, py = point
    hypot = math.hypot
    a = hull[-1]
    for b in hull:  # every edge, the closing one first: the minimum and the sign do not depend on order
        ax, ay = a
        dx, dy = b[0] - ax, b[1] - ay
        if dx * (py - ay) - dy * (px - ax) < 0:
            inside = False
        length2 = dx * dx + dy * dy
        t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / length2))
        d = hypot(px - ax - t * dx, py - ay - t * dy)
        if d < best:
            best = d
        a = b
    return best if inside else -best


def hull_edges(hull: Sequence[Point]) -> tuple[tuple[float, float, float, float, float], ...] | None:
    """The edges of a hull of three or more points as ``(ax, ay, dx, dy, length2)``, in the order
    :func:`hull_margin` visits them (the closing one first); None for a smaller hull. For a world that
    asks the margin of a moving point over the same hull tick after tick (:func:`edges_margin`)."""
    if len(hull) < 3:
        return None
    out = []
    a = hull[-1]
    for b in hull:
        ax, ay = a
        dx, dy = b[0] - ax, b[1] - ay
        out.append((ax, ay, dx, dy, dx * dx + dy * dy))
        a = b
    return tuple(out)


def edges_margin(point: Point, edges: Sequence[tuple[float, float, float, float, float]]) -> float:
    """:func:`hull_margin` over the :func:`hull_edges` of its hull: the same floats, from the same operations."""
    inside = True
    best = math.inf
    px, py = point
    hypot = math.hypot
    for ax, ay, dx, dy, length2 in edges:
        ux, uy = px - ax, py - ay
        if dx * uy - dy * ux < 0:
            inside = False
        t = 0.0 if length2 == 0 else max(0.0, min(1.0, (ux * dx + uy * dy) / length2))
        d = hypot(ux - t * dx, uy - t * dy)
        if d < best:
            best = d
    return best if inside else -best


def support_margin(geometry: Geometry, supporting: Iterable[int], shifts: dict[int, float] | None = None) -> float:
    """The CoG margin with ``supporting`` legs on the ground at their nominal feet (plus x ``shifts``)."""
    shifts = shifts or {}
    feet = [geometry.foot(leg, shifts.get(leg, 0.0)) for leg in supporting]
    return margin(geometry.cog, feet)


def envelope_margin(geometry: Geometry, supporting: Sequence[int]) -> tuple[float, dict[int, float]]:
    """The worst CoG margin over the stride envelope, and the foot shifts that reach it.

    Each supporting foot may stand anywhere within half a stride of its nominal
    position. For articulated legs the feet move independently and every corner
    of the box of shifts is checked (the extreme placements of a stride); a frame
    walker's supporting frame moves rigidly, so one common shift is checked.
    """
    half = geometry.stride / 2
    legs = list(supporting)
    if geometry.kind is GeometryKind.FRAME_WALKER:
        options = [{leg: d for leg in legs} for d in (-half, 0.0, half)]
    elif len(legs) > 10:  # 2**n corners: bound the work, check common and alternating shifts
        options = [{leg: d for leg in legs} for d in (-half, half)]
        options += [{leg: (half if k % 2 else -half) * s for k, leg in enumerate(legs)} for s in (-1, 1)]
    else:
        options = [dict(zip(legs, combo)) for combo in itertools.product((-half, half), repeat=len(legs))]
    worst, where = math.inf, {}
    for shifts in options or [{}]:
        m = support_margin(geometry, legs, shifts)
        if m < worst:
            worst, where = m, shifts
    return worst, where
