"""A run's trace: what happened each control tick, in a form plots and metrics read.

Written as JSON lines (one header line, then one line per tick) so a run can
be compared byte for byte (floats are rounded to 0.1 mm / 1 mrad / 1 ms and written in fixed
point: ``0.5000``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from json.encoder import encode_basestring_ascii as _quote
from typing import IO, Iterable

__all__ = ["Tick", "Trace", "read_trace"]


@dataclass(frozen=True, slots=True)
class Tick:
    """One control tick."""

    t: float
    body: tuple[float, float, float]
    """Body centre (x, y, z), world frame."""
    pitch: float
    roll: float
    feet: tuple[tuple[float, float, float], ...]
    """Foot positions, world frame, per leg."""
    phase: tuple[int, ...]
    """Discrete leg phase per leg (hexnet.vocabulary.Phase values: 0 support, 1 lifting, 2 free, 3 lowering)."""
    contact: tuple[bool, ...]
    margin: float
    gait: str
    events: tuple[str, ...] = ()
    """Discrete events applied in this tick (``Event.describe`` texts)."""
    bumps: tuple[int, ...] = ()
    """Legs whose BUMP percept fired in this tick."""

    def to_json(self) -> dict:
        r = lambda v: round(v, 4)  # noqa: E731
        return {"t": round(self.t, 3), "body": [r(v) for v in self.body], "pitch": r(self.pitch), "roll": r(self.roll),
                "feet": [[r(v) for v in f] for f in self.feet], "phase": list(self.phase),
                "contact": [int(c) for c in self.contact], "margin": r(self.margin), "gait": self.gait,
                "events": list(self.events), "bumps": list(self.bumps)}

    def to_line(self, cache: dict | None = None) -> str:
        """This tick as one JSON line: the values of ``json.dumps(self.to_json(), sort_keys=True)``.

        Floats are written in fixed point at the trace's precision (``%.4f``, the time ``%.3f``),
        so ``0.5`` reads ``0.5000``: the same number as ``round(v, 4)`` once parsed (both round the
        exact binary value to 4 decimals), spelled without ``repr``'s shortest-round-trip search,
        which made writing a long run's trace cost most of a second. A value outside the fast path
        (an int, inf, nan, a huge value) sends the whole line to ``json`` itself. ``cache`` (a dict
        shared by the lines of one trace) remembers how each foot position tuple and each contact,
        phase, bump, event and gait pattern was spelled. A test holds the lines to ``json``'s values.
        """
        if cache is None:
            cache = {}
        x, y, z = self.body
        m, p, r, t = self.margin, self.pitch, self.roll, self.t
        if not (type(x) is float and type(y) is float and type(z) is float and type(m) is float
                and type(p) is float and type(r) is float and type(t) is float and -1e11 < x < 1e11
                and -1e11 < y < 1e11 and -1e11 < z < 1e11 and -1e11 < m < 1e11 and -1e11 < p < 1e11
                and -1e11 < r < 1e11 and -1e11 < t < 1e11):
            return json.dumps(self.to_json(), sort_keys=True)
        feet = []
        for f in self.feet:
            # A foot that has not moved is often the very tuple of the tick before: spelled once.
            seen = cache.get(id(f))
            if seen is not None and seen[0] is f:
                feet.append(seen[1])
                continue
            if len(f) != 3 or not all([type(v) is float and -1e11 < v < 1e11 for v in f]):
                return json.dumps(self.to_json(), sort_keys=True)
            text = "[%.4f, %.4f, %.4f]" % f
            cache[id(f)] = (f, text)  # keeps f alive, so its id is not reused meanwhile
            feet.append(text)
        # The other fields' patterns recur from tick to tick: spelled once per trace (keyed by value,
        # under a tag so they cannot meet a foot's id).
        key = ("rest", self.bumps, self.contact, self.events, self.gait, self.phase)
        rest = cache.get(key)
        if rest is None:
            rest = cache[key] = (
                ", ".join([str(int(b)) for b in self.bumps]), ", ".join(["1" if c else "0" for c in self.contact]),
                ", ".join(map(_quote, self.events)), _quote(self.gait), ", ".join([str(int(q)) for q in self.phase]))
        return ('{"body": [%.4f, %.4f, %.4f], "bumps": [%s], "contact": [%s], "events": [%s], "feet": [%s], '
                '"gait": %s, "margin": %.4f, "phase": [%s], "pitch": %.4f, "roll": %.4f, "t": %.3f}'
                % (x, y, z, rest[0], rest[1], rest[2], ", ".join(feet), rest[3], m, rest[4], p, r, t))

    @staticmethod
    def from_json(d: dict) -> Tick:
        return Tick(d["t"], tuple(d["body"]), d["pitch"], d["roll"], tuple(tuple(f) for f in d["feet"]),
                    tuple(d["phase"]), tuple(bool(c) for c in d["contact"]), d["margin"], d["gait"],
                    tuple(d.get("events", ())), tuple(d.get("bumps", ())))


@dataclass(slots=True)
class Trace:
    """The ticks of a run plus what is needed to draw them (leg sides, terrain file)."""

    legs: int
    left: tuple[int, ...]
    right: tuple[int, ...]
    dt: float
    ticks: list[Tick] = field(default_factory=list)
    meta: dict = field(default_factory=dict)
    """Free-form run description: spec name, seed, terrain preset, world, gait schedule."""

    def append(self, tick: Tick) -> None:
        self.ticks.append(tick)

    def write(self, fh: IO[str]) -> None:
        header = {"legs": self.legs, "left": list(self.left), "right": list(self.right), "dt": self.dt,
                  "meta": self.meta}
        fh.write(json.dumps({"header": header}, sort_keys=True) + "\n")
        cache: dict = {}
        lines = [tick.to_line(cache) for tick in self.ticks]
        if lines:
            fh.write("\n".join(lines) + "\n")

    def times(self) -> list[float]:
        return [k.t for k in self.ticks]


def read_trace(lines: Iterable[str]) -> Trace:
    it = iter(lines)
    header = json.loads(next(it))["header"]
    trace = Trace(header["legs"], tuple(header["left"]), tuple(header["right"]), header["dt"], meta=header["meta"])
    for line in it:
        if line.strip():
            trace.append(Tick.from_json(json.loads(line)))
    return trace
