"""Watching the sim2d world: a live matplotlib window, or a video written with ffmpeg or pillow.

Both are observers of :class:`sim2d.world.Sim2dWorld` (called after every control step) that draw
the ground of each plane, the body and the legs (left legs solid, right legs dashed). matplotlib
is imported only here. Without a display, ``--view`` is a usage error that says so; a video needs
ffmpeg on the PATH for ``.mp4`` and pillow for ``.gif``.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from hexnet.errors import UsageError

__all__ = ["LiveView", "VideoRecorder", "check_video", "check_display"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red")


def check_display() -> None:
    """Raise UsageError when no window can be opened (no DISPLAY / WAYLAND_DISPLAY on Linux)."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise UsageError("--view needs a display (DISPLAY is not set); use --video out.gif to record instead")


def check_video(path: str | os.PathLike) -> str:
    """The matplotlib writer for ``path`` ('ffmpeg' for .mp4, 'pillow' for .gif), or UsageError."""
    suffix = Path(path).suffix.lower()
    if suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise UsageError("--video .mp4 needs ffmpeg on the PATH (not found); install it or write a .gif")
        return "ffmpeg"
    if suffix == ".gif":
        try:
            import PIL  # noqa: F401
        except ImportError:
            raise UsageError("--video .gif needs pillow (pip install pillow)") from None
        return "pillow"
    raise UsageError(f"--video writes .mp4 or .gif, not {suffix or 'a file without a suffix'!r}")


class _Drawing:
    """The figure: ground profiles, body outline and legs, redrawn from the world's bodies."""

    def __init__(self, world, *, span: float = 2.0, live: bool = False):
        self.world, self.span = world, span
        if live:
            import matplotlib.pyplot as plt

            self.fig, self.ax = plt.subplots(figsize=(8, 3.2), dpi=80)
        else:  # off screen: no pyplot, no backend switch (as hexnet.plots does)
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            self.fig = Figure(figsize=(8, 3.2), dpi=80)
            FigureCanvasAgg(self.fig)
            self.ax = self.fig.add_subplot()
        ax = self.ax
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        self.grounds = [ax.plot([], [], color="0.35", lw=1.5 if p == 0 else 1.0, ls="-" if p == 0 else "--")[0]
                        for p in range(len(world.ground.lines))]
        self.body_line = ax.plot([], [], color="k", lw=3)[0]
        self.legs = [ax.plot([], [], color=_COLOURS[world.plane_of[i] % len(_COLOURS)], lw=2,
                             ls="-" if world.plane_of[i] == 0 else "--", marker="o", ms=3)[0]
                     for i in range(world.legs)]
        self.title = ax.set_title("")

    def update(self) -> None:
        w = self.world
        b = w.body
        x = b.position.x
        half = w.geometry.body_length / 2
        a, c = b.local_to_world((-half, 0.0)), b.local_to_world((half, 0.0))
        self.body_line.set_data([a.x, c.x], [a.y, c.y])
        for i, lb in enumerate(w.legs_bodies):
            hip = b.local_to_world((lb.leg.hx, 0.0))
            knee = lb.femur.local_to_world((lb.leg.femur, 0.0))
            pad = lb.pad.position
            self.legs[i].set_data([hip.x, knee.x, pad.x], [hip.y, knee.y, pad.y])
        lo, hi = x - self.span / 2, x + self.span / 2
        for p, line in enumerate(self.grounds):
            pts = [(px, pz) for px, pz in w.ground.profiles[p] if lo - 0.1 <= px <= hi + 0.1]
            line.set_data([q[0] for q in pts], [q[1] for q in pts])
        self.ax.set_xlim(lo, hi)
        self.ax.set_ylim(b.position.y - 0.6, b.position.y + 0.4)
        self.title.set_text(f"t = {w.time:6.2f} s   x = {x:5.2f} m   pitch = {w.pitch():+.3f} rad")


class LiveView:
    """Redraws a window every ``every`` control steps (matplotlib interactive mode)."""

    def __init__(self, world, *, every: int = 2):
        check_display()
        import matplotlib.pyplot as plt

        plt.ion()
        self.drawing, self.every, self.n = _Drawing(world, live=True), max(1, every), 0
        world.observers.append(self)

    def __call__(self, _world) -> None:
        self.n += 1
        if self.n % self.every:
            return
        import matplotlib.pyplot as plt

        self.drawing.update()
        plt.pause(0.001)


class VideoRecorder:
    """Grabs a frame every ``every`` control steps into ``path`` (.mp4 via ffmpeg, .gif via pillow).

    Call :meth:`close` at the end to finish the file. ``max_frames`` bounds memory and time.
    """

    def __init__(self, world, path: str | os.PathLike, *, every: int = 2, fps: int = 10, max_frames: int = 3000):
        writer_name = check_video(path)
        from matplotlib import animation

        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.drawing = _Drawing(world)
        cls = animation.FFMpegWriter if writer_name == "ffmpeg" else animation.PillowWriter
        self.writer = cls(fps=fps)
        self.writer.setup(self.drawing.fig, str(self.path), dpi=80)
        self.every, self.n, self.frames, self.max_frames = max(1, every), 0, 0, max_frames
        world.observers.append(self)

    def __call__(self, _world) -> None:
        self.n += 1
        if self.n % self.every or self.frames >= self.max_frames:
            return
        self.drawing.update()
        self.writer.grab_frame()
        self.frames += 1

    def close(self) -> Path:
        self.writer.finish()
        return self.path
