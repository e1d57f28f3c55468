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
        it to the ``json`` module's output. ``cache`` (a dict shared by the lines of one trace)
        remembers how each foot position tuple, contact and phase pattern was spelled.
        """
        body, feet = self.body, self.feet
        spell = _spell4
        nums = [spell(v) for v in (*body, self.margin, self.pitch, self.roll)]
        nums.append(_spell3(self.t))
        for f in feet:
            # A foot that has not moved is often the very tuple of the tick before: spelled once.
            seen = cache.get(id(f)) if cache is not None else None
            if seen is not None and seen[0] is f:
                nums.extend(seen[1])
                continue
            text = [spell(v) for v in f]
            if cache is not None:
                cache[id(f)] = (f, text)  # keeps f alive, so its id is not reused meanwhile
            nums.extend(text)
        if "n" in "".join(nums):  # inf or nan: json spells them differently
            return json.dumps(self.to_json(), sort_keys=True)
        template = _TEMPLATES.get(len(feet))
        if template is None:
            legs = ", ".join(["[%s, %s, %s]"] * len(feet))
            template = _TEMPLATES[len(feet)] = (
                '{"body": [%s, %s, %s], "bumps": [%s], "contact": [%s], "events": [%s], "feet": [' + legs
                + '], "gait": %s, "margin": %s, "phase": [%s], "pitch": %s, "roll": %s, "t": %s}')
        # Contact and phase patterns recur from tick to tick: spelled once per trace (keyed by value,
        # under a tag so they cannot meet a foot's id).
        contact, phase = self.contact, self.phase
        contact_text = cache.get(("contact", contact)) if cache is not None else None
        if contact_text is None:
            contact_text = ", ".join(["1" if c else "0" for c in contact])
            if cache is not None:
                cache[("contact", contact)] = contact_text
        phase_text = cache.get(("phase", phase)) if cache is not None else None
        if phase_text is None:
            phase_text = ", ".join([str(int(p)) for p in phase])
            if cache is not None:
                cache[("phase", phase)] = phase_text
        return template % (nums[0], nums[1], nums[2],
                           ", ".join([str(int(b)) for b in self.bumps]) if self.bumps else "", contact_text,
                           ", ".join(map(_quote, self.events)) if self.events else "", *nums[7:], _quote(self.gait),
                           nums[3], phase_text, nums[4], nums[5], nums[6])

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


_TEMPLATES: dict[int, str] = {}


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
