"""Walks as text: a basogram (one row per leg, ``#`` while off the ground) for failure messages.

>>> print(basogram_text([(0, 0), (1, 0), (2, 0), (0, 3)], 0.05, marks=[(0.15, "adjacent-never-both-free")]))
t/s    0.05
leg 0  .##.
leg 1  ...#
       --^  0.15 s adjacent-never-both-free
       (#: off the ground; one column per 0.05 s)
"""

from __future__ import annotations

from typing import Sequence

__all__ = ["basogram_text"]


def basogram_text(phases: Sequence[Sequence[int]], dt: float, *, marks: Sequence[tuple[float, str]] = (),
                  width: int = 100, legs: Sequence[int] | None = None) -> str:
    """A text basogram of per-tick leg ``phases`` (``0`` = supporting), ``dt`` seconds per tick.

    At most ``width`` columns: a longer walk shows its last ``width`` ticks (where a violation
    is). ``marks`` are (time, label) pairs drawn under the rows with ``^``.
    """
    if not phases:
        return "(no ticks)"
    n_legs = len(phases[0])
    first = max(0, len(phases) - width)
    cols = phases[first:]
    rows = [f"t/s    {(first + 1) * dt:.2f}"]  # the time at the end of the first column's tick
    for leg in legs if legs is not None else range(n_legs):
        rows.append(f"leg {leg:<2} " + "".join("." if p[leg] == 0 else "#" for p in cols))
    for t, label in marks:
        col = int(round(t / dt)) - 1 - first
        if 0 <= col < len(cols):
            rows.append("       " + "-" * col + "^" + f"  {t:.2f} s {label}")
    rows.append(f"       (#: off the ground; one column per {dt:g} s)")
    return "\n".join(rows)
