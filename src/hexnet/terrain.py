"""Terrain: elevation grids of flat ground, slopes, steps and Moore's Martian rock fields.

A :class:`Terrain` is a regular elevation grid in metres. ``elevation[j, i]`` is the height of
the grid node at ``x = x0 + i * cell``, ``y = y0 + j * cell`` (``origin = (x0, y0)`` is the centre
of cell ``[0, 0]``; rows run along y, columns along x, and x is the walking direction).
:meth:`Terrain.height` interpolates bilinearly between the nodes and, outside the grid, holds the
value of the nearest edge.

Rocks (DESIGN section 7; paper section 4.1)
-------------------------------------------
Moore's model, read as a cumulative law: the number of rocks per square metre whose radius is at
least ``r`` metres is ``beta * r**alpha`` with ``alpha = -2.66`` and ``beta = 0.013`` (fitted to
Viking lander photographs). The law diverges for small rocks, so it is **truncated** to a radius
range ``[r_min, r_max]`` (default 0.02 m to 0.5 m: the smallest rock the default 0.02 m grid
resolves, and a boulder about the size of the hexapod's body). For an area ``A`` the number of
rocks is drawn from a Poisson distribution of mean ::

    density * A * beta * (r_min**alpha - r_max**alpha)

and each radius by inverse-CDF sampling of the truncated power law: with ``u`` uniform in [0, 1),
``r = (r_max**alpha + u * (r_min**alpha - r_max**alpha)) ** (1 / alpha)``. Centres are uniform
over the grid's area. ``density`` (default 1, the raw law) multiplies the whole law, every size
alike: rough presets use it to make more rocks than the Martian law gives (see
:data:`ROUGH_DENSITY`).

Shape: each rock is the upper half of a spheroid resting with its equator on the ground (half
buried), footprint radius ``r`` and height ``h = height_ratio * r`` (default 0.5: rocks twice as
wide as they stand tall; 1.0 would be a half-buried sphere). Its height at horizontal distance
``d`` from its centre is ``h * sqrt(1 - (d / r)**2)``. Rocks are evaluated at the grid nodes and
combined by maximum (overlapping rocks do not stack), then added to the base surface (flat,
slope or step). Truncation at the edges: only rocks centred inside the area are drawn, and a rock
near an edge is clipped by it; the field is not periodic. Every rock covers at least one node
when ``r_min >= cell / sqrt(2)``, as with the defaults.

Read literally, the law with these defaults is a dense gravel: about 430 rocks per square metre,
almost all of them pebbles 1 to 2.5 cm high, and about 0.12 per square metre taller than the
hexapod's 0.18 m step height (radius at least 0.36 m).

Determinism: every random draw comes from one ``numpy.random.default_rng(seed)`` (or a Generator
passed in), in a fixed order, so the same seed gives byte-identical arrays and the same rocks.

User grids (:func:`load_terrain`)
---------------------------------
* ``name.npy``: a 2-D float array ``elevation[j, i]`` in metres (rows along y), finite, at least
  2 x 2, plus an optional sidecar ``name.json`` beside it::

      {"cell": 0.02, "origin": [0.0, -1.0]}

  (defaults: ``cell`` 0.02 m, ``origin`` [0, 0]; optional ``"name"`` and ``"seed"``, as
  :func:`write_terrain` writes them).
* ``name.npz``: arrays ``elevation`` (2-D), and optionally ``cell`` (a scalar) and ``origin``
  (two numbers), with the same defaults.

Files are read with ``allow_pickle=False``; anything wrong is a :class:`~hexnet.errors.UsageError`
that names the file and says what to fix.

numpy is imported at module level (this module is not on ``hexnet lint``'s import path);
matplotlib only inside :func:`write_terrain`.
"""

from __future__ import annotations

import gc
import json
import math
import os
import re
import zipfile
from dataclasses import InitVar, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hexnet.errors import UsageError

__all__ = [
    "ALPHA", "BETA", "R_MIN", "R_MAX", "HEIGHT_RATIO", "ROUGH_DENSITY", "STEP_HEIGHT", "CELL", "SIZE", "PRESETS",
    "Rock", "RockModel", "Terrain", "sample_rocks", "make_terrain", "load_terrain", "write_terrain",
    "parse_size",
]

ALPHA = -2.66
"""Exponent of Moore's cumulative rock law."""
BETA = 0.013
"""Rocks per square metre with radius at least 1 m, in Moore's law."""
R_MIN = 0.02
"""Smallest rock radius drawn by default (m): one grid cell."""
R_MAX = 0.5
"""Largest rock radius drawn by default (m): about the hexapod's body size."""
HEIGHT_RATIO = 0.5
"""Default rock height over rock radius (a half-buried spheroid twice as wide as it is tall)."""
ROUGH_DENSITY = 5.0
"""Default ``density`` of the rough presets: five times Moore's law.

Chosen for the shipped hexapod (body 0.6 m long, tread 0.6 m, step height 0.18 m) so that it
meets about one rock taller than its step height per metre walked. Such a rock has
``r >= 0.18 / HEIGHT_RATIO = 0.36 m`` and is in a foot's way when its centre is within ``r`` of
one of the two foot tracks, so the expected number met per metre is
``4 * density * |alpha| * beta * (0.36**(alpha+1) - 0.5**(alpha+1)) / -(alpha+1)``: 0.19 at the
raw law (one every 5 m), 0.95 at density 5, about half of them crossed where they stand above
the step height. That is a few such rocks on every 6 m run, the regime of the paper's blind
walker that "bumps into every rock above its nominal step height". The price: at density 5 the
smaller rocks cover the ground several times over, a boulder-and-gravel field with no bare
ground; pass ``density=1`` for the raw Martian law.
"""
STEP_HEIGHT = 0.18
"""The shipped hexapod's step height (m); the picture counts the rocks at least this tall."""
CELL = 0.02
"""Default grid spacing (m)."""
SIZE = (6.0, 2.0)
"""Default preset size (m): 6 m along x (the walk) by 2 m across, over three treads wide."""

PRESETS = ("flat", "slope", "step", "rough", "rough-slope", "rough-step")
"""Names :func:`make_terrain` accepts; ``rough-*`` scatter rocks over the other surfaces."""

MAX_CELLS = 25_000_000
"""Largest grid :func:`make_terrain` builds (200 MB of float64)."""
MAX_ROCKS = 2_000_000
"""Largest expected rock count :func:`make_terrain` draws."""

_SNAP = 1e-9  # a query this close to a node (in cells) reads the node's value exactly
_SIDECAR_KEYS = ("cell", "origin", "name", "seed")
_NPZ_KEYS = ("elevation", "cell", "origin")


@dataclass(frozen=True, slots=True)
class Rock:
    """One rock: centre (x, y) on the ground (m), footprint radius (m) and height above the ground (m)."""

    x: float
    y: float
    radius: float
    height: float


def _real(name: str, value: Any, *, positive: bool = False, nonneg: bool = False) -> float:
    """``value`` as a finite float, or a UsageError naming the parameter."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise UsageError(f"{name} must be a number, not {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise UsageError(f"{name} must be finite, not {v!r}")
    if positive and v <= 0:
        raise UsageError(f"{name} must be positive, not {v!r}")
    if nonneg and v < 0:
        raise UsageError(f"{name} must not be negative, not {v!r}")
    return v


@dataclass(frozen=True, slots=True)
class RockModel:
    """Moore's truncated cumulative rock law and the rock shape (module docstring).

    >>> m = RockModel()
    >>> round(m.expected_count(1.0))  # rocks per square metre, radius 0.02 m to 0.5 m
    430
    >>> round(m.expected_count(100.0, r=0.36), 1)  # taller than 0.18 m, in 100 square metres
    11.5
    """

    alpha: float = ALPHA
    beta: float = BETA
    r_min: float = R_MIN
    r_max: float = R_MAX
    density: float = 1.0
    height_ratio: float = HEIGHT_RATIO

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "r_min", "r_max", "density", "height_ratio"):
            object.__setattr__(self, name, _real(name, getattr(self, name)))
        if self.alpha >= 0:
            raise UsageError(f"alpha must be negative (fewer large rocks than small), not {self.alpha!r}")
        if self.beta <= 0:
            raise UsageError(f"beta must be positive, not {self.beta!r}")
        if self.r_min <= 0 or self.r_max <= self.r_min:
            raise UsageError(f"the radius range needs 0 < r_min < r_max, not r_min={self.r_min!r}, "
                             f"r_max={self.r_max!r}")
        if self.density < 0:
            raise UsageError(f"density must not be negative, not {self.density!r}")
        if self.height_ratio <= 0:
            raise UsageError(f"height_ratio must be positive, not {self.height_ratio!r}")

    def cumulative(self, r: float) -> float:
        """Rocks per square metre with radius at least ``r`` (untruncated law, times ``density``)."""
        return self.density * self.beta * r ** self.alpha

    def expected_count(self, area: float, r: float | None = None) -> float:
        """Expected number of drawn rocks in ``area`` square metres with radius at least ``r``.

        ``area * density * beta * (max(r, r_min)**alpha - r_max**alpha)``; ``r`` defaults to
        ``r_min`` (all drawn rocks); zero for ``r`` above ``r_max``.
        """
        lo = self.r_min if r is None else max(float(r), self.r_min)
        if lo >= self.r_max:
            return 0.0
        return area * self.density * self.beta * (lo ** self.alpha - self.r_max ** self.alpha)

    def radii(self, u: np.ndarray) -> np.ndarray:
        """Radii for uniform draws ``u`` in [0, 1) by the inverse CDF of the truncated law."""
        a = self.alpha
        lo, hi = self.r_max ** a, self.r_min ** a
        r = (lo + np.asarray(u, dtype=np.float64) * (hi - lo)) ** (1.0 / a)
        return np.clip(r, self.r_min, self.r_max)


def _rng(seed: int | np.random.Generator) -> tuple[np.random.Generator, int | None]:
    if isinstance(seed, np.random.Generator):
        return seed, None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise UsageError(f"seed must be a non-negative integer or a numpy Generator, not {seed!r}")
    return np.random.default_rng(int(seed)), int(seed)


def sample_rocks(size: tuple[float, float], seed: int | np.random.Generator = 0, *,
                 model: RockModel = RockModel(), origin: tuple[float, float] = (0.0, 0.0),
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Draw rocks over the rectangle ``origin + [0, width] x [0, length]``: arrays (x, y, radius).

    The count is Poisson with mean ``model.expected_count(width * length)``; then radii, x and
    y, each one array of uniform draws, in that order. Arrays, not :class:`Rock` objects, so
    that large areas (millions of rocks) stay cheap.
    """
    rng, _ = _rng(seed)
    w, length = (_real("width", size[0], nonneg=True), _real("length", size[1], nonneg=True))
    n = int(rng.poisson(model.expected_count(w * length)))
    radius = model.radii(rng.random(n))
    x = origin[0] + rng.random(n) * w
    y = origin[1] + rng.random(n) * length
    return x, y, radius


_BOX_PAD = 1e-7  # cells: a rock's square of nodes reaches this far past its radius (rounding of u - R)


def _stamp(layer: np.ndarray, origin: tuple[float, float], cell: float, x: np.ndarray, y: np.ndarray,
           radius: np.ndarray, height: np.ndarray) -> None:
    """Max-combine half-spheroid rocks into ``layer`` (in place), evaluated at the grid nodes.

    A rock of radius ``R`` cells at ``(u, v)`` (cells) is evaluated on the square of
    ``floor(2R) + 2`` nodes a side from ``(floor(u - R), floor(v - R))``: every node within ``R`` of
    its centre. The squared offsets are computed per column and per row of that square (the
    distance is separable) and only summed per node, and a node's height ``h * sqrt(1 - d2 / r2)``
    only where ``d2 < r2``: the same floats, from the same operations, as evaluating it at every
    node of a larger square and keeping the positive ones (``q > 0`` implies ``d2 < r2``, rounding
    being monotone). Rocks are grouped by the size of their square; only the squares that cross
    the grid's edge are tested against it node by node.
    """
    ny, nx = layer.shape
    flat = layer.reshape(-1)
    u = (x - origin[0]) / cell
    v = (y - origin[1]) / cell
    rc = radius / cell
    w = (np.floor(2 * rc + 2 * _BOX_PAD) + 2).astype(np.int64)
    i0 = np.floor(u - rc - _BOX_PAD).astype(np.int64)
    j0 = np.floor(v - rc - _BOX_PAD).astype(np.int64)
    inside = (i0 >= 0) & (i0 + w <= nx) & (j0 >= 0) & (j0 + w <= ny)
    crossing = ~inside & (i0 + w > 0) & (i0 < nx) & (j0 + w > 0) & (j0 < ny)  # the rest miss the grid
    base = j0 * nx + i0
    for edge, which in ((False, inside), (True, crossing)):
        for wv in np.unique(w[which]).tolist():
            sel = np.flatnonzero(which & (w == wv))
            off = np.arange(wv, dtype=np.int64)
            box = (off * nx)[:, None] + off[None, :]  # node offsets of the square: rows along y
            step = max(1, (1 << 16) // (wv * wv))  # temporaries of 64k entries: they stay in the cache
            for s in range(0, sel.size, step):
                idx = sel[s:s + step]
                ii = i0[idx][:, None] + off
                jj = j0[idx][:, None] + off
                dx, dy = (ii - u[idx][:, None]) * cell, (jj - v[idx][:, None]) * cell
                r = radius[idx]
                r2 = (r * r)[:, None, None]
                d2 = (dy * dy)[:, :, None] + (dx * dx)[:, None, :]  # (rocks, rows, columns)
                if not edge:
                    # Every node of these squares is on the grid: evaluated all, without selecting
                    # (cheaper than the selections), a node outside the rock (q <= 0) adding 0, which
                    # leaves the layer (0 or more) as it is.
                    q = 1.0 - d2 / r2
                    np.maximum(q, 0.0, out=q)
                    np.sqrt(q, out=q)
                    q *= height[idx][:, None, None]
                    np.maximum.at(flat, (base[idx][:, None, None] + box).reshape(-1), q.reshape(-1))
                    continue
                near = d2 < r2
                near &= ((jj >= 0) & (jj < ny))[:, :, None]
                near &= ((ii >= 0) & (ii < nx))[:, None, :]
                q = 1.0 - d2[near] / np.broadcast_to(r2, near.shape)[near]
                node = (base[idx][:, None, None] + box)[near]
                z = np.broadcast_to(height[idx][:, None, None], near.shape)[near]
                keep = q > 0
                np.maximum.at(flat, node[keep], z[keep] * np.sqrt(q[keep]))


def _axis(u: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Lower node index and fraction along one axis, clamped to the grid (vector form of height)."""
    i = np.clip(np.floor(u), 0, n - 2)
    t = np.clip(u - i, 0.0, 1.0)
    t = np.where(t < _SNAP, 0.0, np.where(t > 1.0 - _SNAP, 1.0, t))  # as in Terrain.height
    return i.astype(np.int64), t


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Terrain:
    """An elevation grid in metres, with the rocks that made it and where it came from.

    ``elevation[j, i]`` is the height at ``(x0 + i * cell, y0 + j * cell)``; the grid covers
    ``x0 .. x0 + (nx - 1) * cell`` along x (the walking direction) and likewise along y. The array
    is copied and made read-only.

    >>> t = Terrain(np.array([[0.0, 1.0], [2.0, 3.0]]), cell=1.0)
    >>> t.height(0.5, 0.5), t.height(1.0, 0.0), t.height(9.0, -9.0)
    (1.5, 1.0, 1.0)
    >>> t.size
    (1.0, 1.0)
    """

    elevation: np.ndarray
    cell: float = CELL
    origin: tuple[float, float] = (0.0, 0.0)
    rocks: InitVar[Any] = ()
    """The rocks, a tuple of :class:`Rock` (read back as one; see :attr:`Terrain.rocks`)."""
    name: str = "custom"
    seed: int | None = None
    rock_model: RockModel | None = None
    """The rock law the rocks were drawn from; None when there are no drawn rocks."""
    params: tuple[tuple[str, float], ...] = ()
    """The preset's surface parameters (sorted name, value pairs), for the record."""
    _geo: tuple[float, float, float, int, int, memoryview] = field(init=False, repr=False)
    """(x0, y0, cell, nx, ny, flat float view of the elevation) for the scalar path."""
    _rocks: tuple[Rock, ...] | _RockArrays = field(init=False, repr=False)
    """The rocks, or the arrays they are built from on first use (:func:`make_terrain`)."""

    def __post_init__(self, rocks: Any) -> None:
        try:
            e = np.array(self.elevation, dtype=np.float64, order="C", copy=True)
        except (TypeError, ValueError) as exc:
            raise UsageError(f"elevation must be a 2-D array of numbers: {exc}") from exc
        _check_grid(e, "elevation")
        e.setflags(write=False)
        cell = _real("cell", self.cell, positive=True)
        try:
            ox, oy = self.origin
        except (TypeError, ValueError):
            raise UsageError(f"origin must be two numbers (x0, y0), not {self.origin!r}") from None
        set_ = object.__setattr__
        set_(self, "elevation", e)
        set_(self, "cell", cell)
        set_(self, "origin", (_real("origin x0", ox), _real("origin y0", oy)))
        set_(self, "_rocks", rocks if type(rocks) is _RockArrays else tuple(rocks))
        set_(self, "params", tuple(self.params))
        set_(self, "_geo", (self.origin[0], self.origin[1], cell, int(e.shape[1]), int(e.shape[0]),
                            memoryview(e).cast("B").cast("d")))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Terrain):
            return NotImplemented
        return (self.cell == other.cell and self.origin == other.origin and self.name == other.name
                and self.seed == other.seed and self.rocks == other.rocks and self.rock_model == other.rock_model
                and self.params == other.params and self.elevation.shape == other.elevation.shape
                and self.elevation.tobytes() == other.elevation.tobytes())

    __hash__ = None  # type: ignore[assignment]  # holds an array, like ndarray itself

    def __repr__(self) -> str:  # a summary: the grid and the rock list can be large
        return (f"Terrain(name={self.name!r}, seed={self.seed!r}, shape={self.shape}, cell={self.cell!r}, "
                f"origin={self.origin!r}, rocks={self._rock_count()})")

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        return (Terrain, (self.elevation, self.cell, self.origin, self._rocks, self.name, self.seed,
                          self.rock_model, self.params))

    def _rock_count(self) -> int:
        rocks = self._rocks
        return rocks.x.size if type(rocks) is _RockArrays else len(rocks)

    @property
    def shape(self) -> tuple[int, int]:
        """Grid shape (ny, nx)."""
        return self._geo[4], self._geo[3]

    @property
    def size(self) -> tuple[float, float]:
        """(width along x, length along y) in metres, node to node."""
        ny, nx = self.elevation.shape
        return (nx - 1) * self.cell, (ny - 1) * self.cell

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the grid nodes, metres."""
        w, length = self.size
        return self.origin[0], self.origin[0] + w, self.origin[1], self.origin[1] + length

    def height(self, x: float, y: float) -> float:
        """Bilinear height at (x, y) in metres; outside the grid, the nearest edge's value.

        Plain Python on the array's buffer (no numpy call): the worlds ask this per foot per tick.
        At a node (to within 1e-9 cell) it returns the node's value exactly.
        """
        x0, y0, cell, nx, ny, z = self._geo
        u = (x - x0) / cell
        if u <= 0.0:
            i, t = 0, 0.0
        elif u >= nx - 1:
            i, t = nx - 2, 1.0
        else:
            i = int(u)
            t = u - i
            if t < 1e-9:  # _SNAP, inlined
                t = 0.0
            elif t > 0.999999999:
                t = 1.0
        v = (y - y0) / cell
        if v <= 0.0:
            j, s = 0, 0.0
        elif v >= ny - 1:
            j, s = ny - 2, 1.0
        else:
            j = int(v)
            s = v - j
            if s < 1e-9:
                s = 0.0
            elif s > 0.999999999:
                s = 1.0
        k = j * nx + i
        t1 = 1.0 - t
        return (1.0 - s) * (t1 * z[k] + t * z[k + 1]) + s * (t1 * z[k + nx] + t * z[k + nx + 1])

    def heights(self, xs: Any, ys: Any) -> np.ndarray:
        """:meth:`height` over arrays (broadcast together); the same values, bit for bit."""
        x, y = np.broadcast_arrays(np.asarray(xs, dtype=np.float64), np.asarray(ys, dtype=np.float64))
        ny, nx = self.elevation.shape
        i, t = _axis((x - self.origin[0]) / self.cell, nx)
        j, s = _axis((y - self.origin[1]) / self.cell, ny)
        e = self.elevation
        t1 = 1.0 - t
        return (1.0 - s) * (t1 * e[j, i] + t * e[j, i + 1]) + s * (t1 * e[j + 1, i] + t * e[j + 1, i + 1])

    def slope_at(self, x: float, y: float) -> tuple[float, float]:
        """Gradient (dz/dx, dz/dy) at (x, y): central differences of :meth:`height` one cell apart.

        On a ramp of grade ``theta`` rising along x this is ``(tan(theta), 0)``.
        """
        h = self.cell
        return ((self.height(x + h, y) - self.height(x - h, y)) / (2 * h),
                (self.height(x, y + h) - self.height(x, y - h)) / (2 * h))


@dataclass(frozen=True, slots=True, eq=False)
class _RockArrays:
    """Rocks as the arrays :func:`make_terrain` drew (x, y, radius, height): the :class:`Rock` records
    of a long strip (hundreds of thousands) cost a third of a second to make, and a walk never
    reads them, so :attr:`Terrain.rocks` makes them on first use."""

    x: np.ndarray
    y: np.ndarray
    radius: np.ndarray
    height: np.ndarray

    def build(self) -> tuple[Rock, ...]:
        return _rocks(self.x.tolist(), self.y.tolist(), self.radius.tolist(), self.height.tolist())


def _terrain_rocks(self: Terrain) -> tuple[Rock, ...]:
    rocks = self._rocks
    if type(rocks) is _RockArrays:
        rocks = rocks.build()
        object.__setattr__(self, "_rocks", rocks)
    return rocks


# Set after the class is made: a property in its body would be taken as the ``rocks`` argument's default.
Terrain.rocks = property(_terrain_rocks, doc="The rocks that made the terrain (tuple of :class:`Rock`), "
                                             "made on first use from the drawn arrays.")  # type: ignore[assignment]


def _check_grid(e: np.ndarray, what: str) -> None:
    if e.ndim != 2:
        raise UsageError(f"{what} must be a 2-D array (rows along y, columns along x), "
                         f"not {e.ndim}-D with shape {e.shape}")
    if e.shape[0] < 2 or e.shape[1] < 2:
        raise UsageError(f"{what} must be at least 2 x 2 nodes, not shape {e.shape}")
    bad = ~np.isfinite(e)
    if bad.any():
        j, i = (int(a) for a in np.argwhere(bad)[0])
        raise UsageError(f"{what} has {int(bad.sum())} non-finite value(s) (NaN or inf), the first at "
                         f"row {j}, column {i}: fill them in (e.g. with the neighbours' mean)")


# -- presets ---------------------------------------------------------------------------------------

_SURFACE_PARAMS: dict[str, dict[str, float]] = {
    "slope": {"slope_deg": 10.0, "slope_start": 2.0},
    "step": {"step_height": 0.08, "step_at": 3.0},
}
_ROCK_PARAMS = {"density": ROUGH_DENSITY, "r_min": R_MIN, "r_max": R_MAX, "height_ratio": HEIGHT_RATIO,
                "alpha": ALPHA, "beta": BETA}


def make_terrain(preset: str, *, seed: int | np.random.Generator = 0, size: tuple[float, float] = SIZE,
                 cell: float = CELL, origin: tuple[float, float] | None = None, **kw: float) -> Terrain:
    """A preset terrain of ``size = (width along x, length along y)`` metres.

    The grid runs from x = 0 to ``width`` and, unless ``origin`` is given, from y = ``-length/2``
    to ``length/2``, so a robot walking along the x axis from the origin stays mid-strip.
    The node count is ``round(size / cell) + 1`` along each axis.

    Presets (:data:`PRESETS`) and their keyword parameters (metres and degrees):

    * ``flat``: zero everywhere.
    * ``slope``: flat, then a constant grade rising along +x: ``slope_deg=10.0`` from
      ``slope_start=2.0`` (negative degrees descend).
    * ``step``: flat, then ``step_height=0.08`` from ``step_at=3.0`` on (nodes at
      ``x >= step_at``; the interpolated edge is one cell wide).
    * ``rough``: Moore rocks on flat ground, ``density=ROUGH_DENSITY`` (5: about one rock taller
      than the hexapod's 0.18 m step height per metre walked, see :data:`ROUGH_DENSITY`),
      ``r_min=0.02``, ``r_max=0.5``, ``height_ratio=0.5``, ``alpha=-2.66``, ``beta=0.013``.
    * ``rough-slope``, ``rough-step``: the same rocks (for the same seed) on the slope or step.

    ``seed`` is an int (recorded in the terrain) or a numpy Generator (recorded as None).
    Surfaces without rocks draw nothing. Unknown presets or parameters raise UsageError.

    >>> t = make_terrain("step", size=(4.0, 1.0))
    >>> t.height(2.9, 0.0), t.height(3.5, 0.0), t.size
    (0.0, 0.08, (4.0, 1.0))
    """
    if not isinstance(preset, str) or preset not in PRESETS:
        raise UsageError(f"unknown terrain preset {preset!r}; choose one of: {', '.join(PRESETS)}")
    parts = preset.split("-")
    rough = "rough" in parts
    surfaces = [p for p in parts if p in _SURFACE_PARAMS]
    allowed: dict[str, float] = {}
    for p in surfaces:
        allowed.update(_SURFACE_PARAMS[p])
    if rough:
        allowed.update(_ROCK_PARAMS)
    unknown = sorted(set(kw) - set(allowed))
    if unknown:
        known = ", ".join(sorted(allowed)) or "none"
        raise UsageError(f"terrain preset {preset!r} takes no parameter {', '.join(map(repr, unknown))}; "
                         f"its parameters: {known}")
    values = {k: _real(k, kw.get(k, d)) for k, d in allowed.items()}

    cell = _real("cell", cell, positive=True)
    if not isinstance(size, (tuple, list)) or len(size) != 2:
        raise UsageError(f"size must be (width, length) in metres, not {size!r}")
    w, length = (_real("width", size[0], positive=True), _real("length", size[1], positive=True))
    nx, ny = round(w / cell) + 1, round(length / cell) + 1
    if nx < 2 or ny < 2:
        raise UsageError(f"size {w:g} x {length:g} m is less than one {cell:g} m cell; "
                         "make it larger or the cell smaller")
    if nx * ny > MAX_CELLS:
        raise UsageError(f"a {w:g} x {length:g} m terrain at {cell:g} m cells has {nx * ny} nodes, more than "
                         f"{MAX_CELLS}; use a larger cell or a smaller size")
    w, length = (nx - 1) * cell, (ny - 1) * cell
    if origin is None:
        origin = (0.0, -length / 2)
    ox, oy = (_real("origin x0", origin[0]), _real("origin y0", origin[1]))
    rng, seed_value = _rng(seed)

    xs = ox + np.arange(nx, dtype=np.float64) * cell
    base = np.zeros((ny, nx), dtype=np.float64)
    if "slope" in surfaces:
        deg, start = values["slope_deg"], values["slope_start"]
        if not -90.0 < deg < 90.0:
            raise UsageError(f"slope_deg must be between -90 and 90 degrees, not {deg!r}")
        base += (math.tan(math.radians(deg)) * np.maximum(xs - start, 0.0))[None, :]
    if "step" in surfaces:
        base += np.where(xs >= values["step_at"] - _SNAP * cell, values["step_height"], 0.0)[None, :]

    rocks: tuple[Rock, ...] | _RockArrays = ()
    model = None
    if rough:
        model = RockModel(**{k: values[k] for k in _ROCK_PARAMS})
        mean = model.expected_count(w * length)
        if mean > MAX_ROCKS:
            raise UsageError(f"{mean:.0f} rocks expected on {w:g} x {length:g} m at density {model.density:g}, "
                             f"more than {MAX_ROCKS}; raise r_min, lower the density or shrink the terrain")
        x, y, r = sample_rocks((w, length), rng, model=model, origin=(ox, oy))
        h = r * model.height_ratio
        layer = np.zeros_like(base)
        _stamp(layer, (ox, oy), cell, x, y, r, h)
        base = base + layer
        rocks = _RockArrays(x, y, r, h)
    params = tuple(sorted((k, v) for k, v in values.items() if k not in _ROCK_PARAMS))
    return Terrain(base, cell=cell, origin=(ox, oy), rocks=rocks, name=preset, seed=seed_value,
                   rock_model=model, params=params)


def _rocks(x: list[float], y: list[float], r: list[float], h: list[float]) -> tuple[Rock, ...]:
    """The :class:`Rock` records, built with the cyclic garbage collector paused: a long strip holds
    hundreds of thousands of them (none in a cycle), and the collector's full passes over them
    while they are made cost more than making them."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        return tuple(map(Rock, x, y, r, h))
    finally:
        if enabled:
            gc.enable()


def parse_size(text: str) -> tuple[float, float]:
    """``"WxL"`` (metres, ``x`` or ``X``, plain decimals) as (width, length), for ``--size``.

    >>> parse_size("4x2"), parse_size("4.5X2")
    ((4.0, 2.0), (4.5, 2.0))
    """
    num = r"(\d+(?:\.\d*)?|\.\d+)"
    m = re.fullmatch(rf"\s*{num}\s*[xX]\s*{num}\s*", text) if isinstance(text, str) else None
    if m is None:
        raise UsageError(f"size {text!r} is not WIDTHxLENGTH in metres, e.g. 6x2 or 4.5x2")
    w, length = float(m.group(1)), float(m.group(2))
    if w <= 0 or length <= 0:
        raise UsageError(f"size {text!r} must have a positive width and length")
    return w, length


# -- files -----------------------------------------------------------------------------------------

def load_terrain(path: str | os.PathLike[str]) -> Terrain:
    """Read a user elevation grid: ``.npy`` (+ optional ``.json`` sidecar) or ``.npz`` (module docstring)."""
    p = Path(path)
    if not p.is_file():
        raise UsageError(f"{p}: terrain file not found" if not p.exists() else f"{p}: not a file")
    suffix = p.suffix.lower()
    if suffix not in (".npy", ".npz"):
        raise UsageError(f"{p}: terrain files are .npy (with an optional .json sidecar) or .npz, not "
                         f"{suffix or 'a file without suffix'!r}")
    meta: dict[str, Any] = {}
    try:
        if suffix == ".npy":
            with open(p, "rb") as fh:
                elevation = np.load(fh, allow_pickle=False)
                if not isinstance(elevation, np.ndarray):
                    raise UsageError(f"{p}: this is an .npz archive, not an .npy array; rename it to .npz")
            side = p.with_suffix(".json")
            if side.is_file():
                meta = _read_sidecar(side)
        else:
            # Our own file handle: np.load(path) leaks its handle when the zip is broken.
            with open(p, "rb") as fh:
                z = np.load(fh, allow_pickle=False)
                if not isinstance(z, np.lib.npyio.NpzFile):
                    raise UsageError(f"{p}: this is an .npy array, not an .npz archive; rename it to .npy")
                names = list(z.files)
                extra = sorted(set(names) - set(_NPZ_KEYS))
                if extra:
                    raise UsageError(f"{p}: unknown array(s) {', '.join(extra)}; a terrain .npz holds "
                                     f"{', '.join(_NPZ_KEYS)}")
                if "elevation" not in names:
                    raise UsageError(f"{p}: no 'elevation' array (found: {', '.join(names) or 'none'})")
                elevation = z["elevation"]
                if "cell" in names:
                    c = z["cell"]
                    if c.shape not in ((), (1,)):
                        raise UsageError(f"{p}: 'cell' must be one number, not an array of shape {c.shape}")
                    meta["cell"] = c.reshape(-1)[0].item()
                if "origin" in names:
                    o = z["origin"]
                    if o.shape != (2,):
                        raise UsageError(f"{p}: 'origin' must be two numbers [x0, y0], not shape {o.shape}")
                    meta["origin"] = o.tolist()
    except UsageError:
        raise
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
        raise UsageError(f"{p}: cannot read as {suffix}: {exc}") from exc
    if not isinstance(elevation, np.ndarray) or elevation.dtype.kind not in "biuf":
        kind = getattr(elevation, "dtype", type(elevation))
        raise UsageError(f"{p}: elevation must be an array of real numbers, not {kind}")
    try:
        _check_grid(elevation, "elevation")
        return Terrain(elevation.astype(np.float64), cell=meta.get("cell", CELL), origin=meta.get("origin", (0.0, 0.0)),
                       name=meta.get("name", p.stem), seed=meta.get("seed"))
    except UsageError as exc:
        raise UsageError(f"{p}: {exc}") from None


def _read_sidecar(side: Path) -> dict[str, Any]:
    try:
        data = json.loads(side.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"{side}: cannot read the sidecar: {exc}") from exc
    except json.JSONDecodeError as exc:
        raise UsageError(f"{side}:{exc.lineno}:{exc.colno}: invalid JSON: {exc.msg}") from exc
    if not isinstance(data, dict):
        raise UsageError(f"{side}: the sidecar must be a JSON object like {{\"cell\": 0.02, \"origin\": [0, 0]}}")
    extra = sorted(set(data) - set(_SIDECAR_KEYS))
    if extra:
        raise UsageError(f"{side}: unknown key(s) {', '.join(map(repr, extra))}; allowed: {', '.join(_SIDECAR_KEYS)}")
    try:
        if "cell" in data:
            data["cell"] = _real("cell", data["cell"], positive=True)
        if "origin" in data:
            o = data["origin"]
            if not isinstance(o, list) or len(o) != 2:
                raise UsageError(f"origin must be [x0, y0], not {o!r}")
            data["origin"] = (_real("origin x0", o[0]), _real("origin y0", o[1]))
        if "name" in data and not isinstance(data["name"], str):
            raise UsageError(f"name must be a string, not {data['name']!r}")
        if "seed" in data and data["seed"] is not None and (isinstance(data["seed"], bool)
                                                             or not isinstance(data["seed"], int)):
            raise UsageError(f"seed must be an integer or null, not {data['seed']!r}")
    except UsageError as exc:
        raise UsageError(f"{side}: {exc}") from None
    return data


def _r4(v: float) -> float:
    return round(float(v), 4) + 0.0  # + 0.0 turns -0.0 into 0.0


def _rocks_json(t: Terrain) -> str:
    m = t.rock_model
    head: dict[str, Any] = {
        "units": "m",
        "preset": t.name,
        "seed": t.seed,
        "alpha": m.alpha if m else None,
        "beta": m.beta if m else None,
        "radius_range": [m.r_min, m.r_max] if m else None,
        "density": m.density if m else None,
        "height_ratio": m.height_ratio if m else None,
        "params": dict(t.params),
        "cell": t.cell,
        "origin": list(t.origin),
        "size": [_r4(s) for s in t.size],
        "shape": list(t.shape),
        "rock_count": len(t.rocks),
    }
    lines = [f" {json.dumps(k)}: {json.dumps(head[k], sort_keys=True)}" for k in sorted(head)]
    rocks = ",\n".join("  " + json.dumps({"x": _r4(r.x), "y": _r4(r.y), "radius": _r4(r.radius),
                                          "height": _r4(r.height)}, sort_keys=True) for r in t.rocks)
    lines.append(' "rocks": [' + ("\n" + rocks + "\n ]" if rocks else "]"))
    lines.sort(key=lambda s: s.split('"')[1])
    return "{\n" + ",\n".join(lines) + "\n}\n"


def write_terrain(terrain: Terrain, out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write ``rocks.json``, ``elevation.npy``, ``elevation.json`` and ``terrain.png`` into ``out_dir``.

    ``rocks.json`` records the preset, seed, rock law and every rock (keys sorted, values rounded
    to 1e-4, one rock per line); ``elevation.npy`` with its sidecar ``elevation.json`` reads back
    with :func:`load_terrain`; ``terrain.png`` is a shaded elevation map. Same terrain, same
    bytes. Creates ``out_dir``; returns the paths written, in that order.
    """
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{out}: cannot create the output directory: {exc}") from exc
    paths = [out / "rocks.json", out / "elevation.npy", out / "elevation.json", out / "terrain.png"]
    try:
        paths[0].write_text(_rocks_json(terrain), encoding="utf-8")
        np.save(paths[1], terrain.elevation, allow_pickle=False)
        side = {"cell": terrain.cell, "origin": list(terrain.origin), "name": terrain.name, "seed": terrain.seed}
        paths[2].write_text(json.dumps(side, sort_keys=True, indent=1) + "\n", encoding="utf-8")
        _plot(terrain, paths[3])
    except OSError as exc:
        raise UsageError(f"{out}: cannot write the terrain files: {exc}") from exc
    return paths


def _plot(t: Terrain, path: Path) -> None:
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import LightSource, Normalize
    from matplotlib.figure import Figure

    e = t.elevation
    w, length = t.size
    lo, hi = float(e.min()), float(e.max())
    if hi - lo < 1e-3:  # level ground: centre it in the colour scale rather than paint it black
        lo, hi = lo - 0.05, hi + 0.05
    norm = Normalize(vmin=lo, vmax=hi)
    cmap = matplotlib.colormaps["gist_earth"]
    # Hillshade lit from the upper left of the picture; LightSource takes row 0 as the top row,
    # and the image is drawn with row 0 (y min) at the bottom, hence the flips.
    ls = LightSource(azdeg=315, altdeg=40)
    rgb = ls.shade(e[::-1], cmap=cmap, norm=norm, blend_mode="soft", vert_exag=3.0, dx=t.cell, dy=t.cell)[::-1]
    half = t.cell / 2
    x0, x1, y0, y1 = t.bounds
    extent = (x0 - half, x1 + half, y0 - half, y1 + half)
    plot_w = 10.0
    plot_h = min(max(plot_w * length / max(w, 1e-9), 1.6), 10.0)
    rc = {"font.family": "DejaVu Sans", "font.size": 10}
    with matplotlib.rc_context(rc):
        fig = Figure(figsize=(plot_w + 1.8, plot_h + 1.4), dpi=100, layout="constrained")
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        ax.imshow(rgb, origin="lower", extent=extent, interpolation="nearest", aspect="equal")
        ax.set_xlabel("x (m), walking direction \u2192")
        ax.set_ylabel("y (m)")
        tall = [r for r in t.rocks if r.height >= STEP_HEIGHT]
        if tall:
            from matplotlib.collections import EllipseCollection
            ax.add_collection(EllipseCollection(
                [2 * r.radius for r in tall], [2 * r.radius for r in tall], 0.0, units="xy",
                offsets=[(r.x, r.y) for r in tall], offset_transform=ax.transData, facecolors="none",
                edgecolors="#d62728", linewidths=1.2, linestyles="--"))
        bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.9, pad=0.02, aspect=25)
        bar.set_label("elevation (m)")
        seed = "none" if t.seed is None else str(t.seed)
        ax.set_title(f"terrain '{t.name}', seed {seed}", loc="left", fontsize=12)
        detail = (f"{w:g} \u00d7 {length:g} m, {t.cell * 100:g} cm cells, "
                  f"elevation {float(e.min()):.3f} to {float(e.max()):.3f} m")
        if t.rocks:
            law = f" (density {t.rock_model.density:g} \u00d7 Moore)" if t.rock_model else ""
            detail += f"\n{len(t.rocks)} rocks{law}, {len(tall)} at least {STEP_HEIGHT:g} m tall (dashed red)"
        ax.set_title(detail, loc="right", fontsize=9, color="#444444")
        fig.savefig(path, format="png", metadata={"Software": None})

