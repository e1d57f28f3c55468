"""The ground: profiles of a terrain's elevation grid as static pymunk segments, one plane per foot track.

A legged robot walking along x sees the terrain along the lines its feet travel. Every distinct
lateral foot offset ``y`` (the hexapod's left feet at ``+tread/2``, right feet at ``-tread/2``)
gets its own **plane**: the profile ``z = terrain.height(x, y)`` sampled every grid cell, laid
down as static segments that collide only with the feet of that plane (collision filtering:
each plane has its own category bit). The two planes overlap in the picture and never interact.

Low-friction patches (:class:`Patch`) split the profile at their ends and give the segments
inside them their own friction. :meth:`Ground.sink` lowers a short piece of one plane (a foothold
that gave way): the profile is edited and the plane's segments rebuilt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, Sequence

import pymunk

from hexnet.errors import UsageError

__all__ = ["HeightField", "Patch", "Ground", "FEET_CATEGORY", "plane_filter"]

FEET_CATEGORY = 1 << 30
"""Collision category of every foot; a ground plane's category is ``1 << plane``."""
MAX_PLANES = 30
_SEGMENT_RADIUS = 0.004  # m: segments are slightly thick so a fast foot cannot tunnel; surfaces are offset down


class HeightField(Protocol):
    def height(self, x: float, y: float) -> float: ...


@dataclass(frozen=True, slots=True)
class Patch:
    """Ground of friction ``friction`` from ``x0`` to ``x1`` (m, world x) in every plane, or in ``planes`` only."""

    x0: float
    x1: float
    friction: float
    planes: tuple[int, ...] | None = None

    def __post_init__(self) -> None:
        if not self.x0 < self.x1:
            raise UsageError(f"a friction patch must have x0 < x1, not {self.x0} .. {self.x1}")
        if self.friction < 0:
            raise UsageError(f"a friction patch needs a non-negative friction, not {self.friction}")


def plane_filter(plane: int) -> pymunk.ShapeFilter:
    """The filter of the feet of ``plane``: they collide with that plane's ground only."""
    return pymunk.ShapeFilter(categories=FEET_CATEGORY, mask=1 << plane)


class Ground:
    """Static ground segments of ``terrain`` along each lateral offset in ``lines`` (one plane each).

    The profile runs from ``x_range[0]`` to ``x_range[1]`` with one point per ``cell`` metres
    (collinear runs merged, so flat ground is one segment) and the terrain's own height beyond
    its grid (``Terrain.height`` holds the edge value).
    """

    def __init__(self, space: pymunk.Space, terrain: HeightField, lines: Sequence[float], x_range: tuple[float, float],
                 *, cell: float = 0.02, friction: float = 0.9, patches: Sequence[Patch] = ()):
        if len(lines) > MAX_PLANES:
            raise UsageError(f"at most {MAX_PLANES} foot tracks, not {len(lines)}")
        if cell <= 0:
            raise UsageError(f"the profile cell must be positive, not {cell}")
        self.space, self.terrain = space, terrain
        self.lines = tuple(float(y) for y in lines)
        self.friction = float(friction)
        self.patches = tuple(patches)
        x0, x1 = x_range
        n = max(1, math.ceil((x1 - x0) / cell - 1e-9))
        xs = [x0 + (x1 - x0) * k / n for k in range(n + 1)]
        cuts = sorted({p.x0 for p in self.patches} | {p.x1 for p in self.patches})
        xs = sorted(set(xs) | {c for c in cuts if x0 < c < x1})
        self.profiles: list[list[tuple[float, float]]] = [
            [(x, float(terrain.height(x, y))) for x in xs] for y in self.lines]
        self._shapes: list[list[pymunk.Segment]] = [[] for _ in self.lines]
        for plane in range(len(self.lines)):
            self._build(plane)

    def _friction_at(self, plane: int, x: float) -> float:
        for p in self.patches:
            if p.x0 <= x < p.x1 and (p.planes is None or plane in p.planes):
                return p.friction
        return self.friction

    def _build(self, plane: int) -> None:
        """(Re)lay the static segments of ``plane`` from its profile."""
        if self._shapes[plane]:
            self.space.remove(*self._shapes[plane])
        points = _merge_collinear(self.profiles[plane], [c for p in self.patches for c in (p.x0, p.x1)])
        body = self.space.static_body
        filt = pymunk.ShapeFilter(categories=1 << plane)
        shapes = []
        r = _SEGMENT_RADIUS
        for (xa, za), (xb, zb) in zip(points, points[1:]):
            seg = pymunk.Segment(body, (xa, za - r), (xb, zb - r), r)
            seg.friction = self._friction_at(plane, (xa + xb) / 2)
            seg.elasticity = 0.0
            seg.filter = filt
            shapes.append(seg)
        self.space.add(*shapes)
        self._shapes[plane] = shapes

    def height(self, plane: int, x: float) -> float:
        """The ground height of ``plane`` at world ``x`` (linear between profile points)."""
        prof = self.profiles[plane]
        lo, hi = 0, len(prof) - 1
        if x <= prof[0][0]:
            return prof[0][1]
        if x >= prof[-1][0]:
            return prof[-1][1]
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if prof[mid][0] <= x:
                lo = mid
            else:
                hi = mid
        (xa, za), (xb, zb) = prof[lo], prof[hi]
        return za + (zb - za) * (x - xa) / (xb - xa)

    def sink(self, plane: int, x: float, half_width: float, depth: float) -> None:
        """Lower ``plane``'s ground by ``depth`` within ``half_width`` of ``x``: a pit with upright walls."""
        if depth <= 0 or half_width <= 0:
            raise UsageError("a sunk foothold needs a positive depth and width")
        a, b = x - half_width, x + half_width
        prof = self.profiles[plane]
        ha, hb = self.height(plane, a), self.height(plane, b)
        eps = 1e-4  # the walls: the old surface at the edge, the sunk one just inside it
        inside = [(px, pz - depth) for px, pz in prof if a + eps < px < b - eps]
        left = [p for p in prof if p[0] < a]
        right = [p for p in prof if p[0] > b]
        self.profiles[plane] = (left + [(a, ha), (a + eps, ha - depth)] + inside
                                + [(b - eps, hb - depth), (b, hb)] + right)
        self._build(plane)


def _merge_collinear(points: list[tuple[float, float]], keep: Sequence[float]) -> list[tuple[float, float]]:
    """Drop interior points on a straight line through their neighbours (except x in ``keep``)."""
    if len(points) <= 2:
        return list(points)
    keep_set = set(keep)
    out = [points[0]]
    for p, q in zip(points[1:], points[2:]):
        o = out[-1]
        cross = (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
        if abs(cross) > 1e-12 or p[0] in keep_set:
            out.append(p)
    out.append(points[-1])
    return out
