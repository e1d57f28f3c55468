"""Figures of a run's :class:`~hexnet.trace.Trace`, drawn like the paper's (Wettergreen & Thorpe).

* :func:`plot_leg_heights` -- Figures 4, 8 and 12: the height of every leg over time, one lane per
  leg, bumps marked in red, planner events as vertical annotations.
* :func:`plot_basogram` -- Figure 7: a modified basogram (a bar per leg while it is out of support,
  gaits shaded, switches marked) above the rate of progress (m/min, mean per gait segment).
* :func:`plot_footfalls` -- Figure 9: terrain elevation above the foot placements of the left legs
  and of the right legs.
* :func:`plot_all` -- the three as PNG files in one directory.

Each plot function takes a trace and an output path, writes ``.png``, ``.svg`` or ``.pdf`` by the
path's suffix and returns the path. Output is deterministic: the same trace gives byte-identical
files (no dates or software versions in PNG/SVG metadata, a fixed SVG hash salt). Time axes are
in minutes when the run is longer than two minutes, else in seconds. A leg has the same colour
(:data:`LEG_COLORS`) and marker (:data:`LEG_MARKERS`) in every figure; red is kept for bumps.

The helpers the figures are built on are public: :func:`touchdowns` (foot placements),
:func:`progress` (smoothed forward speed), :func:`step_period`, :func:`gait_segments` and
:func:`time_axis`.

>>> from hexnet.plots import plot_all                      # doctest: +SKIP
>>> plot_all(trace, "out/run", terrain=terrain)            # doctest: +SKIP
[PosixPath('out/run/leg_heights.png'), PosixPath('out/run/basogram.png'), PosixPath('out/run/footfalls.png')]

matplotlib is used through :class:`matplotlib.figure.Figure` and the Agg canvas only (no pyplot,
no global state); rcParams are changed only inside :func:`matplotlib.rc_context`.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Iterable, Protocol, Sequence

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.transforms import blended_transform_factory

from hexnet.errors import UsageError
from hexnet.trace import Trace

__all__ = ["GroundHeight", "LEG_COLORS", "LEG_MARKERS", "BUMP_COLOR", "FORMATS", "MINUTES_AFTER", "touchdowns",
           "progress", "step_period", "gait_segments", "time_axis", "leg_color", "plot_leg_heights", "plot_basogram",
           "plot_footfalls", "plot_all"]

LEG_COLORS: list[str] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#17becf", "#bcbd22", "#e377c2"]
"""Colour of leg ``i`` is ``LEG_COLORS[i % len(LEG_COLORS)]`` in every figure (no red: red marks bumps)."""
LEG_MARKERS: list[str] = ["o", "s", "^", "D", "v", "P", "X", "*"]
"""Footfall marker of leg ``i``: ``LEG_MARKERS[i % len(LEG_MARKERS)]``."""
BUMP_COLOR = "#d62728"
PLANNER_COLOR = "#37474f"
SWITCH_COLOR = "#455a64"
FORMATS = (".png", ".svg", ".pdf")
"""Suffixes the plot functions write."""
MINUTES_AFTER = 120.0
"""Runs longer than this many seconds get time axes in minutes."""

_GAIT_FILLS = ("#e3ecf7", "#fbe9d6", "#e2f1e2", "#efe3f4", "#fbf5d0", "#dcf0f2", "#f6e0e0", "#e8e8e8")
_FIGSIZE = (10.0, 6.0)
_DPI = 120
_RC: dict[str, Any] = {
    "svg.hashsalt": "hexnet", "svg.fonttype": "none", "font.family": "DejaVu Sans", "font.size": 9.0,
    "axes.titlesize": 10.5, "axes.labelsize": 9.5, "legend.fontsize": 8.0, "xtick.labelsize": 8.5,
    "ytick.labelsize": 8.5, "axes.spines.top": False, "axes.spines.right": False, "path.simplify": True,
    "figure.constrained_layout.h_pad": 0.06, "figure.constrained_layout.w_pad": 0.06,
}


class GroundHeight(Protocol):
    """What :func:`plot_leg_heights` needs of a terrain: the ground height under a point.

    A ``heights(xs, ys)`` method over arrays, as :class:`hexnet.terrain.Terrain` has, is used when present.
    """

    def height(self, x: float, y: float) -> float: ...


def leg_color(leg: int) -> str:
    """The colour of ``leg`` in every figure."""
    return LEG_COLORS[leg % len(LEG_COLORS)]


def _leg_marker(leg: int) -> str:
    return LEG_MARKERS[leg % len(LEG_MARKERS)]


# -- helpers on traces ---------------------------------------------------------------------------

def _require_ticks(trace: Trace) -> None:
    if not trace.ticks:
        raise UsageError("the trace has no ticks to plot")


def time_axis(trace: Trace) -> tuple[float, str]:
    """``(factor, unit)`` of the time axis: ``(1/60, "min")`` for runs longer than 2 minutes, else ``(1, "s")``.

    Plotted time is ``t * factor``.
    """
    if trace.ticks and trace.ticks[-1].t - trace.ticks[0].t > MINUTES_AFTER:
        return 1.0 / 60.0, "min"
    return 1.0, "s"


def touchdowns(trace: Trace) -> dict[int, list[tuple[float, float, float]]]:
    """Foot placements per leg: ``{leg: [(t, x, y), ...]}`` (world frame), every leg a key.

    A leg touches down at the tick its contact goes from False to True while it is lowering or in
    support, or its phase goes from lowering (3) to support (0) -- once per time off the ground:
    after a touchdown the leg must lift (phase lifting or free, or contact lost) before the next
    one counts. A swinging foot that bumps a rock (contact while lifting or free) is no touchdown.
    """
    out: dict[int, list[tuple[float, float, float]]] = {leg: [] for leg in range(trace.legs)}
    if not trace.ticks:
        return out
    first = trace.ticks[0]
    airborne = [not first.contact[i] or first.phase[i] != 0 for i in range(trace.legs)]
    for prev, cur in zip(trace.ticks, trace.ticks[1:]):
        for i in range(trace.legs):
            if cur.phase[i] in (1, 2) or (prev.contact[i] and not cur.contact[i]):
                airborne[i] = True
            elif airborne[i] and ((cur.contact[i] and not prev.contact[i])
                                  or (prev.phase[i] == 3 and cur.phase[i] == 0)):
                x, y, _ = cur.feet[i]
                out[i].append((cur.t, x, y))
                airborne[i] = False
    return out


def step_period(trace: Trace) -> float | None:
    """Median time between successive touchdowns of one leg (s): one step of every leg; None if no leg stepped twice."""
    gaps: list[float] = []
    for placements in touchdowns(trace).values():
        ts = [p[0] for p in placements]
        gaps += [b - a for a, b in zip(ts, ts[1:]) if b > a]
    return float(np.median(gaps)) if gaps else None


def _default_window(trace: Trace) -> float:
    period = step_period(trace)
    if period is not None:
        return period
    duration = trace.ticks[-1].t - trace.ticks[0].t if trace.ticks else 0.0
    return max(duration / 10.0, trace.dt, 1e-9)


def progress(trace: Trace, window_s: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Forward (world x) speed of the body, smoothed: ``(times in s, speed in m/min)``, one value per tick.

    The speed at ``t`` is the body's x displacement over the window ``[t - w/2, t + w/2]`` (cut to
    the run) divided by the window's duration, so a constant speed comes back exactly. ``window_s``
    defaults to :func:`step_period` (about one step of each leg), else a tenth of the run.
    """
    if window_s is None:
        window_s = _default_window(trace)
    if not window_s > 0:
        raise UsageError(f"the progress window must be positive, got {window_s!r} s")
    t = np.array([k.t for k in trace.ticks], dtype=float)
    x = np.array([k.body[0] for k in trace.ticks], dtype=float)
    if t.size < 2:
        return t, np.zeros_like(t)
    lo = np.searchsorted(t, t - window_s / 2.0, side="left")
    hi = np.searchsorted(t, t + window_s / 2.0, side="right") - 1
    span = t[hi] - t[lo]
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(span > 0, (x[hi] - x[lo]) / np.where(span > 0, span, 1.0), 0.0)
    return t, speed * 60.0


def gait_segments(trace: Trace) -> list[tuple[str, int, int]]:
    """Runs of ticks with one gait name: ``[(gait, first tick index, index after the last), ...]``."""
    segments: list[tuple[str, int, int]] = []
    start = 0
    for k in range(1, len(trace.ticks) + 1):
        if k == len(trace.ticks) or trace.ticks[k].gait != trace.ticks[start].gait:
            segments.append((trace.ticks[start].gait, start, k))
            start = k
    return segments


def _ground_level(trace: Trace) -> float:
    """The ground under the robot at the start: the mean height of the feet in contact in the first tick."""
    first = trace.ticks[0]
    zs = [f[2] for f, c in zip(first.feet, first.contact) if c]
    return float(np.mean(zs)) if zs else min(f[2] for f in first.feet)


def _heights(trace: Trace, terrain: GroundHeight | None) -> np.ndarray:
    """Leg heights, shape (ticks, legs): foot z above the terrain under the foot, or above the start ground."""
    z = np.array([[f[2] for f in k.feet] for k in trace.ticks], dtype=float)
    if terrain is None:
        return z - _ground_level(trace)
    many = getattr(terrain, "heights", None)
    if callable(many):  # hexnet.terrain.Terrain: the same values as height(), over arrays
        xy = np.array([[f[:2] for f in k.feet] for k in trace.ticks], dtype=float)
        ground = np.asarray(many(xy[..., 0], xy[..., 1]), dtype=float)
        if ground.shape == z.shape:
            return z - ground
    ground = np.array([[terrain.height(f[0], f[1]) for f in k.feet] for k in trace.ticks], dtype=float)
    return z - ground


def _nice_length(limit: float) -> float:
    """The largest 1, 2 or 5 times a power of ten that is at most ``limit``."""
    if not limit > 0:
        return 0.0
    exp = math.floor(math.log10(limit))
    for mult in (5.0, 2.0, 1.0):
        if mult * 10.0 ** exp <= limit * (1 + 1e-9):
            return mult * 10.0 ** exp
    return 10.0 ** (exp - 1) * 5.0


# -- figure plumbing -----------------------------------------------------------------------------

def _format(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise UsageError(f"cannot write {path.name!r}: plots are written as {', '.join(FORMATS)}")
    return suffix[1:]


def _new_figure(figsize: tuple[float, float] = _FIGSIZE) -> Figure:
    fig = Figure(figsize=figsize, dpi=_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: Path, fmt: str) -> Path:
    if fmt == "svg":
        metadata: dict[str, Any] = {"Date": None}
    elif fmt == "png":
        metadata = {"Software": None}
    else:
        metadata = {"CreationDate": None}
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format=fmt, dpi=_DPI, metadata=metadata)
    return path


def _mark_switches(ax: Any, trace: Trace, scale: float) -> None:
    for _, start, _ in gait_segments(trace)[1:]:
        ax.axvline(trace.ticks[start].t * scale, color=SWITCH_COLOR, linestyle=(0, (4, 2)), linewidth=0.9,
                   zorder=1)


_EVENT_BAND = 0.1  # fraction of the leg-height axes kept free at the top for planner event labels
_EVENT_ROW = 0.033  # axes fraction between rows of event labels
_CHAR_FRAC = 4.3 / 640.0  # rough width of a 7.5 pt character as a fraction of the axes width


def _draw_planner_events(ax: Any, events: Iterable[tuple[float, str]], scale: float,
                         xlim: tuple[float, float]) -> bool:
    """Planner events inside ``xlim`` as dotted vertical lines, labels in up to three rows in the top band."""
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    x0, x1 = xlim
    rows = int(_EVENT_BAND / _EVENT_ROW)
    row_end = [-math.inf] * rows
    drawn = False
    for t, text in sorted(((float(t) * scale, str(text)) for t, text in events), key=lambda e: e[0]):
        if not x0 <= t <= x1:
            continue
        ax.axvline(t, color=PLANNER_COLOR, linestyle=(0, (1.5, 1.5)), linewidth=1.0, zorder=4)
        frac = (t - x0) / (x1 - x0)
        width = (len(text) + 2) * _CHAR_FRAC
        right = frac + width > 1.0
        start, end = (frac - width, frac) if right else (frac, frac + width)
        free = [r for r in range(rows) if row_end[r] < start]
        row = free[0] if free else min(range(rows), key=lambda r: row_end[r])
        row_end[row] = end
        ax.text(t, 0.995 - row * _EVENT_ROW, f" {text} ", transform=trans, ha="right" if right else "left",
                va="top", fontsize=7.5, color=PLANNER_COLOR, zorder=6,
                bbox=dict(boxstyle="square,pad=0.05", facecolor="white", edgecolor="none", alpha=0.85))
        drawn = True
    return drawn


# -- the figures ---------------------------------------------------------------------------------

def plot_leg_heights(trace: Trace, path: str | os.PathLike[str], *, terrain: GroundHeight | None = None,
                     planner_events: Sequence[tuple[float, str]] | None = None) -> Path:
    """Figure 8 (Fig. 4 for Dante II, Fig. 12 with a planner): leg height over time, one lane per leg.

    Leg 0 is the top lane. The height is the foot's z above the terrain under it (``terrain.height(x,
    y)``) or, without a terrain, above the ground level at the start (the mean height of the feet in
    contact in the first tick). Ticks whose bump percept fired for a leg are red dots on its line; a
    slow rise after them is the leg stepping over a rock. ``planner_events``, ``(t in s, text)`` pairs,
    are drawn as labelled vertical lines (those outside the run are left out); gait switches are
    dashed lines. A scale bar right of the top lane gives the height in metres.
    """
    p = Path(path)
    fmt = _format(p)
    _require_ticks(trace)
    scale, unit = time_axis(trace)
    t = np.array(trace.times(), dtype=float) * scale
    h = _heights(trace, terrain)
    lo, hi = min(0.0, float(h.min())), max(float(h.max()), 0.0)
    spacing = max(1.2 * (hi - lo), 0.02)
    n = trace.legs
    offsets = [(n - 1 - leg) * spacing for leg in range(n)]
    bump_t: dict[int, list[int]] = {leg: [] for leg in range(n)}
    for k, tick in enumerate(trace.ticks):
        for leg in tick.bumps:
            if 0 <= leg < n:
                bump_t[leg].append(k)
    with matplotlib.rc_context(_RC):
        fig = _new_figure()
        ax = fig.add_subplot()
        for leg in range(n):
            ax.axhline(offsets[leg], color="#b0b0b0", linewidth=0.6, zorder=1)
            ax.plot(t, offsets[leg] + h[:, leg], color=leg_color(leg), linewidth=1.1, zorder=3)
            ks = bump_t[leg]
            if ks:
                ax.plot(t[ks], offsets[leg] + h[ks, leg], linestyle="none", marker="o", markersize=3.6,
                        markerfacecolor=BUMP_COLOR, markeredgecolor="#7f0000", markeredgewidth=0.4, zorder=5)
        _mark_switches(ax, trace, scale)
        xlim = (float(t[0]), float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0)
        has_events = _draw_planner_events(ax, planner_events or (), scale, xlim)
        ax.set_yticks(offsets, [f"leg {leg}" for leg in range(n)])
        ax.tick_params(axis="y", length=0)
        for label, leg in zip(ax.get_yticklabels(), range(n)):
            label.set_color(leg_color(leg))
            label.set_fontweight("bold")
        y0, y1 = lo - 0.15 * spacing, offsets[0] + hi + 0.25 * spacing
        if has_events:
            y1 = y0 + (y1 - y0) / (1.0 - _EVENT_BAND)
        ax.set_ylim(y0, y1)
        ax.set_xlim(xlim)
        ax.set_xlabel(f"time ({unit})")
        ground = "the terrain under the foot" if terrain is not None else "the starting ground level"
        ax.set_ylabel(f"foot height above {ground} (m, see scale bar)")
        ax.spines["left"].set_visible(False)
        # Scale bar, just right of the plot at the top lane.
        bar = _nice_length(0.8 * (hi - lo)) or spacing / 2
        trans = blended_transform_factory(ax.transAxes, ax.transData)
        base = offsets[0]
        ax.plot([1.012, 1.012], [base, base + bar], transform=trans, color="black", linewidth=2.0, clip_on=False,
                solid_capstyle="butt")
        ax.text(1.02, base + bar / 2, f"{bar:g} m", transform=trans, ha="left", va="center", fontsize=8)
        nbumps = sum(len(v) for v in bump_t.values())
        bump_label = f"bump ({nbumps} tick{'' if nbumps == 1 else 's'})"
        handles = [Line2D([], [], color="#555555", linewidth=1.1, label="foot height (one lane per leg)"),
                   Line2D([], [], linestyle="none", marker="o", markersize=4, markerfacecolor=BUMP_COLOR,
                          markeredgecolor="#7f0000", markeredgewidth=0.4, label=bump_label)]
        if len(gait_segments(trace)) > 1:
            handles.append(Line2D([], [], color=SWITCH_COLOR, linestyle=(0, (4, 2)), linewidth=0.9,
                                  label="gait switch"))
        if has_events:
            handles.append(Line2D([], [], color=PLANNER_COLOR, linestyle=(0, (1.5, 1.5)), linewidth=1.0,
                                  label="planner event"))
        ax.legend(handles=handles, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=len(handles),
                  frameon=False, borderaxespad=0.2, handlelength=1.8)
        ax.set_title("Leg height over time", loc="left")
        return _save(fig, p, fmt)


def _swing_intervals(edges: np.ndarray, swinging: np.ndarray) -> list[tuple[float, float]]:
    """``(start, width)`` of each run of True in ``swinging``; tick k spans ``edges[k]..edges[k+1]``."""
    padded = np.concatenate(([False], swinging, [False])).astype(np.int8)
    change = np.diff(padded)
    starts, ends = np.flatnonzero(change == 1), np.flatnonzero(change == -1)
    return [(float(edges[a]), float(edges[b] - edges[a])) for a, b in zip(starts, ends)]


def plot_basogram(trace: Trace, path: str | os.PathLike[str]) -> Path:
    """Figure 7: a modified basogram (top) and the rate of progress (bottom), sharing the time axis.

    Top: a lane per leg (leg 0 at the top) with a bar while the leg is out of support (lifting, free
    or lowering); the background is shaded by gait, with dashed lines at gait switches. Bottom: the
    body's forward speed in m/min smoothed over about one step (:func:`progress`), with each gait
    segment's mean speed drawn as a level and written out.
    """
    p = Path(path)
    fmt = _format(p)
    _require_ticks(trace)
    scale, unit = time_axis(trace)
    times = np.array(trace.times(), dtype=float)
    edges = np.append(times, times[-1] + trace.dt) * scale
    phases = np.array([k.phase for k in trace.ticks], dtype=int)
    segments = gait_segments(trace)
    names: list[str] = []
    for name, _, _ in segments:
        if name not in names:
            names.append(name)
    fills = {name: _GAIT_FILLS[i % len(_GAIT_FILLS)] for i, name in enumerate(names)}
    window = _default_window(trace)
    pt, speed = progress(trace, window)
    x = np.array([k.body[0] for k in trace.ticks], dtype=float)
    n = trace.legs
    with matplotlib.rc_context(_RC):
        fig = _new_figure()
        top, bottom = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [max(n, 3), 3.2]})
        # Gait shading over both axes.
        for name, a, b in segments:
            for ax in (top, bottom):
                ax.axvspan(edges[a], edges[b], facecolor=fills[name], edgecolor="none", zorder=0)
        for leg in range(n):
            y = n - 1 - leg
            bars = _swing_intervals(edges, phases[:, leg] != 0)
            top.broken_barh(bars, (y - 0.32, 0.64), facecolors=leg_color(leg), edgecolor="none", zorder=3)
        _mark_switches(top, trace, scale)
        _mark_switches(bottom, trace, scale)
        top.set_yticks(range(n), [f"leg {n - 1 - i}" for i in range(n)])
        top.tick_params(axis="y", length=0)
        for label, i in zip(top.get_yticklabels(), range(n)):
            label.set_color(leg_color(n - 1 - i))
            label.set_fontweight("bold")
        top.set_ylim(-0.6, n - 0.4)
        top.spines["left"].set_visible(False)
        top.set_ylabel("leg out of support")
        top.set_title("Modified basogram (bars: swing phases)", loc="left")
        gait_handles = [Patch(facecolor=fills[name], edgecolor="#9e9e9e", linewidth=0.5, label=name)
                        for name in names]
        if len(segments) > 1:
            gait_handles.append(Line2D([], [], color=SWITCH_COLOR, linestyle=(0, (4, 2)), linewidth=0.9,
                                       label="gait switch"))
        top.legend(handles=gait_handles, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=len(gait_handles),
                   frameon=False, borderaxespad=0.2, title=None)
        # Rate of progress.
        bottom.plot(pt * scale, speed, color="#263238", linewidth=1.3, zorder=3,
                    label=f"forward speed, smoothed over {window:.3g} s")
        span = edges[-1] - edges[0]
        peak = float(np.max(speed)) if speed.size else 0.0
        for i, (name, a, b) in enumerate(segments):
            last = min(b, len(times) - 1)
            if times[last] <= times[a]:
                continue
            mean = (x[last] - x[a]) / (times[last] - times[a]) * 60.0
            bottom.hlines(mean, edges[a], edges[b], colors="#c62828", linestyles=(0, (3, 1.5)), linewidth=1.1,
                          zorder=4, label="mean per gait segment" if i == 0 else None)
            if (edges[b] - edges[a]) >= 0.06 * span:
                bottom.annotate(f"{name}: {mean:.2f} m/min", ((edges[a] + edges[b]) / 2, mean), xytext=(0, 4),
                                textcoords="offset points", ha="center", va="bottom", fontsize=8, color="#b71c1c",
                                zorder=6, bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="none",
                                                    alpha=0.7))
        total = (x[-1] - x[0]) / (times[-1] - times[0]) * 60.0 if times[-1] > times[0] else 0.0
        bottom.set_ylim(min(0.0, float(np.min(speed))) if speed.size else 0.0, max(peak * 1.35, 1e-3))
        bottom.set_xlim(edges[0], edges[-1])
        bottom.set_ylabel("rate of progress (m/min)")
        bottom.set_xlabel(f"time ({unit})")
        bottom.set_title(f"Rate of progress (mean {total:.2f} m/min)", loc="left")
        bottom.legend(loc="lower right", frameon=True, framealpha=0.85, edgecolor="none")
        return _save(fig, p, fmt)


def _terrain_window(terrain: Any, xlim: tuple[float, float], ylim: tuple[float, float]
                    ) -> tuple[np.ndarray, tuple[float, float, float, float]] | None:
    """The elevation cells covering ``xlim`` x ``ylim`` and their image extent, or None if none do."""
    elevation = np.asarray(terrain.elevation, dtype=float)
    cell = float(terrain.cell)
    x0, y0 = (float(v) for v in terrain.origin)
    ny, nx = elevation.shape
    ix0 = max(int(math.floor((xlim[0] - x0) / cell)), 0)
    ix1 = min(int(math.ceil((xlim[1] - x0) / cell)) + 1, nx)
    iy0 = max(int(math.floor((ylim[0] - y0) / cell)), 0)
    iy1 = min(int(math.ceil((ylim[1] - y0) / cell)) + 1, ny)
    if ix1 <= ix0 or iy1 <= iy0:
        return None
    extent = (x0 + (ix0 - 0.5) * cell, x0 + (ix1 - 0.5) * cell, y0 + (iy0 - 0.5) * cell, y0 + (iy1 - 0.5) * cell)
    return elevation[iy0:iy1, ix0:ix1], extent


def plot_footfalls(trace: Trace, path: str | os.PathLike[str], terrain: Any = None) -> Path:
    """Figure 9: terrain elevation (top), foot placements of the left legs (middle) and of the right legs (bottom).

    ``terrain`` has ``elevation`` (2-D array indexed ``[iy, ix]``), ``cell`` (grid spacing, m) and
    ``origin`` (x, y of the centre of cell ``[0, 0]``); the image shows the walked strip. Without a
    terrain the image panel is left out. Placements are :func:`touchdowns`, plan view (x along the
    walk, y across), a marker and colour per leg; the terrain image shows them and the body's path
    in white.
    """
    p = Path(path)
    fmt = _format(p)
    _require_ticks(trace)
    placements = touchdowns(trace)
    feet = np.array([[f[:2] for f in k.feet] for k in trace.ticks], dtype=float)  # (ticks, legs, 2)
    body = np.array([k.body[:2] for k in trace.ticks], dtype=float)
    pts = np.concatenate((feet.reshape(-1, 2), body))
    xmin, xmax = float(pts[:, 0].min()), float(pts[:, 0].max())
    ymin, ymax = float(pts[:, 1].min()), float(pts[:, 1].max())
    xpad = max(0.03 * (xmax - xmin), 0.05)
    ypad = max(0.12 * (ymax - ymin), 0.05)
    xlim, ylim = (xmin - xpad, xmax + xpad), (ymin - ypad, ymax + ypad)
    window = _terrain_window(terrain, xlim, ylim) if terrain is not None else None
    sides = [("left", trace.left), ("right", trace.right)]
    with matplotlib.rc_context(_RC):
        fig = _new_figure()
        rows = len(sides) + (1 if window is not None else 0)
        axes = list(np.atleast_1d(fig.subplots(rows, 1, sharex=True)))
        if window is not None:
            ax = axes.pop(0)
            elev, extent = window
            im = ax.imshow(elev, origin="lower", extent=extent, cmap="cividis", aspect="auto",
                           interpolation="nearest", zorder=0)
            ax.plot(body[:, 0], body[:, 1], color="white", linewidth=0.9, linestyle=(0, (4, 2)), zorder=2)
            for leg in range(trace.legs):
                if placements[leg]:
                    xy = np.array([q[1:] for q in placements[leg]])
                    ax.plot(xy[:, 0], xy[:, 1], linestyle="none", marker=".", markersize=2.5, color="white",
                            alpha=0.8, zorder=3)
            cax = ax.inset_axes((1.012, 0.0, 0.016, 1.0))
            cbar = fig.colorbar(im, cax=cax)
            cbar.set_label("elevation (m)")
            ax.set_ylim(ylim)
            ax.set_ylabel("y (m)")
            ax.set_title("Terrain elevation along the walk (white: body path and foot placements)", loc="left")
        for ax, (side, legs) in zip(axes, sides):
            count = 0
            for leg in legs:
                pl = placements.get(leg, [])
                count += len(pl)
                xy = np.array([q[1:] for q in pl]).reshape(-1, 2)
                ax.plot(xy[:, 0], xy[:, 1], linestyle="none", marker=_leg_marker(leg), markersize=5.0,
                        markerfacecolor=leg_color(leg), markeredgecolor="black", markeredgewidth=0.4, alpha=0.9,
                        zorder=3, label=f"leg {leg} ({len(pl)})")
            sy = np.concatenate([feet[:, leg, 1] for leg in legs]) if legs else body[:, 1]
            lo, hi = float(sy.min()), float(sy.max())
            pad = max(0.15 * (hi - lo), (0.3 * (ylim[1] - ylim[0]) - (hi - lo)) / 2, 0.02)
            ax.set_ylim(lo - pad, hi + pad)
            ax.set_ylabel("y (m)")
            ax.set_title(f"Foot placements of the {side} legs ({count} touchdowns)", loc="left")
            ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False, borderaxespad=0.0,
                      handletextpad=0.4)
            ax.grid(True, color="#e6e6e6", linewidth=0.6, zorder=0)
        fig.axes[0].set_xlim(xlim)
        axes[-1].set_xlabel("x along the walk (m)")
        return _save(fig, p, fmt)


def plot_all(trace: Trace, out_dir: str | os.PathLike[str], terrain: Any = None) -> list[Path]:
    """Write ``leg_heights.png``, ``basogram.png`` and ``footfalls.png`` into ``out_dir`` (created if missing).

    ``terrain`` is used for both the leg heights (its ``height``) and the footfalls image (its
    ``elevation`` grid), where it has them. Planner decisions recorded in the trace's meta
    (``planner_events``, see :func:`hexnet.run.simulate`) are drawn on the leg heights.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    height_terrain = terrain if terrain is not None and callable(getattr(terrain, "height", None)) else None
    grid_terrain = terrain if terrain is not None and hasattr(terrain, "elevation") else None
    events = [(float(t), str(text)) for t, text in trace.meta.get("planner_events", ())]
    return [plot_leg_heights(trace, out / "leg_heights.png", terrain=height_terrain, planner_events=events),
            plot_basogram(trace, out / "basogram.png"),
            plot_footfalls(trace, out / "footfalls.png", grid_terrain)]
