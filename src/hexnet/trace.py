"""A run's trace: what happened each control tick, in a form plots and metrics read.

Written as JSON lines (one header line, then one line per tick) so a run can
be compared byte for byte (floats are rounded to 0.1 mm / 1 mrad / 1 ms).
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
        """``json.dumps(self.to_json(), sort_keys=True)``, byte for byte, without building the dict.

        Written out by hand because a long run writes tens of thousands of ticks; a test holds
        it to the ``json`` module's output. Floats are spelled as :func:`_spell4` does, inline;
        a value outside its fast path (an int, inf, nan, a huge value) sends the whole line to
        ``json`` itself. ``cache`` (a dict shared by the lines of one trace) remembers how each
        foot position tuple and each contact, phase, bump, event and gait pattern was spelled.
        """
        if cache is None:
            cache = {}
        nums = []
        add = nums.append
        x, y, z = self.body
        for v in (x, y, z, self.margin, self.pitch, self.roll):
            if type(v) is float and -1e11 < v < 1e11:
                text = ("%.4f" % v).rstrip("0")
                add(text + "0" if text[-1] == "." else text)
            else:
                return json.dumps(self.to_json(), sort_keys=True)
        t = self.t
        if type(t) is float and -1e11 < t < 1e11:
            text = ("%.3f" % t).rstrip("0")
            t_text = text + "0" if text[-1] == "." else text
        else:
            return json.dumps(self.to_json(), sort_keys=True)
        feet = []
        for f in self.feet:
            # A foot that has not moved is often the very tuple of the tick before: spelled once.
            seen = cache.get(id(f))
            if seen is not None and seen[0] is f:
                feet.append(seen[1])
                continue
            spelled = []
            for v in f:
                if type(v) is float and -1e11 < v < 1e11:
                    text = ("%.4f" % v).rstrip("0")
                    spelled.append(text + "0" if text[-1] == "." else text)
                else:
                    return json.dumps(self.to_json(), sort_keys=True)
            text = "[" + ", ".join(spelled) + "]"
            cache[id(f)] = (f, text)  # keeps f alive, so its id is not reused meanwhile
            feet.append(text)
        # The other fields' patterns recur from tick to tick: spelled once per trace (keyed by value,
        # under a tag so they cannot meet a foot's id).
        key = ("rest", self.bumps, self.contact, self.events, self.gait, self.phase)
        rest = cache.get(key)
        if rest is None:
            rest = cache[key] = (
                ", ".join([str(int(b)) for b in self.bumps]), ", ".join(["1" if c else "0" for c in self.contact]),
                ", ".join(map(_quote, self.events)), _quote(self.gait), ", ".join([str(int(p)) for p in self.phase]))
        return ('{"body": [%s, %s, %s], "bumps": [%s], "contact": [%s], "events": [%s], "feet": [%s], "gait": %s, '
                '"margin": %s, "phase": [%s], "pitch": %s, "roll": %s, "t": %s}'
                % (nums[0], nums[1], nums[2], rest[0], rest[1], rest[2], ", ".join(feet), rest[3], nums[3], rest[4],
                   nums[4], nums[5], t_text))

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


def _spell4(v) -> str:
    """``repr(round(v, 4))``, about twice as fast for the floats a trace holds.

    Both ``round`` and ``%.4f`` round the exact binary value to 4 decimals the same way (David
    Gay's correctly rounded conversion); ``repr`` then spells the nearest float by its shortest
    round trip, which is those digits without trailing zeros as long as a float's spacing is
    finer than 1e-4 (magnitudes below about 4.5e11). Anything else (ints, huge values, inf,
    nan) takes the literal expression.
    """
    if type(v) is float and -1e11 < v < 1e11:
        text = "%.4f" % v
        text = text.rstrip("0")
        return text + "0" if text[-1] == "." else text
    return repr(round(v, 4))


def _spell3(v) -> str:
    """``repr(round(v, 3))``, as :func:`_spell4` (the tick's time)."""
    if type(v) is float and -1e11 < v < 1e11:
        text = "%.3f" % v
        text = text.rstrip("0")
        return text + "0" if text[-1] == "." else text
    return repr(round(v, 3))


def read_trace(lines: Iterable[str]) -> Trace:
    it = iter(lines)
    header = json.loads(next(it))["header"]
    trace = Trace(header["legs"], tuple(header["left"]), tuple(header["right"]), header["dt"], meta=header["meta"])
    for line in it:
        if line.strip():
            trace.append(Tick.from_json(json.loads(line)))
    return trace
