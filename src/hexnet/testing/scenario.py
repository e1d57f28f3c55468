"""Scenarios for property campaigns: a terrain, message timing, faults and gait switches, as plain values.

A :class:`Scenario` is everything a seeded walk depends on, so a failing one can be
saved (:meth:`Scenario.to_json`), read back (:meth:`Scenario.from_json`) and run
again with the same result. :mod:`hexnet.testing.strategies` draws them;
:func:`hexnet.testing.campaign.run_scenario` walks them.

>>> s = Scenario(seconds=6.0, faults=(Fault("crumble", 2.0, leg=1, depth=0.15),))
>>> Scenario.from_json(s.to_json()) == s
True
>>> print(s.describe())
6 s on flat terrain (seed 0), start gait from the spec
  messages from 0 s: delay up to 0.05 s, no loss
  2 s: crumbling foothold under leg 1 (0.15 m deep)
"""

from __future__ import annotations

import enum
import json
from dataclasses import asdict, dataclass, field
from typing import Any

from hexnet.errors import UsageError

__all__ = ["FaultKind", "FAULT_KINDS", "TerrainSpec", "DelayWindow", "Fault", "GaitSwitch", "Scenario",
           "parse_fault_kinds"]


class FaultKind(str, enum.Enum):
    """The faults a campaign injects (DESIGN section 1: a test author's fault plans)."""

    SLIP = "slip"
    """A supporting foot slips off its hold and finds ground again almost at once (a 1 cm drop)."""
    CRUMBLE = "crumble"
    """The foothold under a supporting foot gives way deeply (a rock breaks): the foot must seek ground."""
    DROPOUT = "dropout"
    """A leg's foot sensors (contact, force, bump, clearance) repeat their last reading for a while
    (a dropped foot-sensor bus); its joint encoders keep working."""
    STUCK = "stuck"
    """A leg's servos ignore new references for a while and hold the last one (a stuck servo)."""
    LATE_PLANNER = "late_planner"
    """A planner's parameter change lands late. Planners are not part of hexnet yet; their seam is
    :meth:`hexnet.runtime.Executor.set_param`, so a late planner is a ``set_param`` call (a gait,
    a lift height, a body speed) applied ``duration`` seconds after the planner decided it."""


FAULT_KINDS: tuple[str, ...] = tuple(k.value for k in FaultKind)
"""Every fault kind's name, in :class:`FaultKind` order."""


def parse_fault_kinds(text: str) -> tuple[str, ...]:
    """``"slip,crumble"`` -> ``("slip", "crumble")``; ``"all"`` -> every kind; ``"none"`` -> ``()``.

    >>> parse_fault_kinds("crumble, slip")
    ('slip', 'crumble')
    """
    names = [t.strip().replace("-", "_") for t in text.split(",") if t.strip()]
    if names == ["all"]:
        return FAULT_KINDS
    if names == ["none"]:
        return ()
    unknown = [n for n in names if n not in FAULT_KINDS]
    if unknown or not names:
        raise UsageError(f"unknown fault kind {', '.join(map(repr, unknown)) or repr(text)}; "
                         f"choose from {', '.join(FAULT_KINDS)}, or 'all' or 'none'")
    return tuple(k for k in FAULT_KINDS if k in names)


@dataclass(frozen=True, slots=True)
class TerrainSpec:
    """A terrain preset (:data:`hexnet.terrain.PRESETS`) with its seed, size and parameters.

    ``params`` are the preset's keyword parameters, for example Moore's ``alpha``, ``beta``
    and ``density`` for the rough presets or ``slope_deg`` for a slope.
    """

    preset: str = "flat"
    seed: int = 0
    size: tuple[float, float] = (4.0, 2.0)
    params: tuple[tuple[str, float], ...] = ()

    def build(self):
        """The :class:`hexnet.terrain.Terrain` (numpy is imported here, not at module load)."""
        from hexnet.terrain import make_terrain

        return make_terrain(self.preset, seed=self.seed, size=tuple(self.size), **dict(self.params))

    def describe(self) -> str:
        extra = ", ".join(f"{k} {v:g}" for k, v in self.params)
        return f"{self.preset} terrain (seed {self.seed}{', ' + extra if extra else ''})"


@dataclass(frozen=True, slots=True)
class DelayWindow:
    """From ``start`` seconds on, each message takes a uniform delay in ``[0, max_delay]`` seconds;
    with probability ``loss`` a transmission is lost and sent again ``retransmit`` seconds later
    (links stay reliable FIFOs, as the semantics assumes: a loss is seen as a longer delay)."""

    start: float = 0.0
    max_delay: float = 0.05
    loss: float = 0.0
    retransmit: float = 0.05

    def describe(self) -> str:
        lost = f"{self.loss:.0%} lost, resent after {self.retransmit:g} s" if self.loss else "no loss"
        return f"messages from {self.start:g} s: delay up to {self.max_delay:g} s, {lost}"


@dataclass(frozen=True, slots=True)
class Fault:
    """One fault of a :class:`FaultKind` at ``t`` seconds.

    ``leg``: the leg it hits (slip, crumble, dropout, stuck). ``duration``: how long a dropout or
    a stuck servo lasts, or how late a late planner's call lands. ``depth``: how far a slipped
    or crumbled foot is left above the ground. ``target``, ``name``, ``value``: the late
    planner's :meth:`~hexnet.runtime.Executor.set_param` call.
    """

    kind: str
    t: float
    leg: int = -1
    duration: float = 0.0
    depth: float = 0.0
    target: str = ""
    name: str = ""
    value: Any = None

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            raise UsageError(f"unknown fault kind {self.kind!r}; choose from {', '.join(FAULT_KINDS)}")

    def describe(self) -> str:
        k = self.kind
        if k == "slip":
            return f"{self.t:g} s: slip of leg {self.leg} ({self.depth:g} m)"
        if k == "crumble":
            return f"{self.t:g} s: crumbling foothold under leg {self.leg} ({self.depth:g} m deep)"
        if k == "dropout":
            return f"{self.t:g} s: sensor dropout on leg {self.leg} for {self.duration:g} s"
        if k == "stuck":
            return f"{self.t:g} s: stuck servo on leg {self.leg} for {self.duration:g} s"
        return f"{self.t:g} s: planner sets {self.target}.{self.name} = {self.value!r}, {self.duration:g} s late"


@dataclass(frozen=True, slots=True)
class GaitSwitch:
    """The operator switches raise_legs' gait at ``t`` seconds (``Executor.set_param(..., "gait", gait)``)."""

    t: float
    gait: str


@dataclass(frozen=True, slots=True)
class Scenario:
    """A seeded walk: ``seconds`` of simulated time on ``terrain`` with these delays, faults and switches.

    ``seed`` seeds the executor's message delays and link losses; ``gait`` is the starting
    gait (``None``: raise_legs' parameter in the spec).
    """

    seconds: float = 10.0
    seed: int = 0
    gait: str | None = None
    terrain: TerrainSpec = field(default_factory=TerrainSpec)
    delays: tuple[DelayWindow, ...] = (DelayWindow(),)
    faults: tuple[Fault, ...] = ()
    switches: tuple[GaitSwitch, ...] = ()

    def fault_counts(self) -> dict[str, int]:
        """How many faults of each kind the plan holds (every kind, zeros included)."""
        out = {k: 0 for k in FAULT_KINDS}
        for f in self.faults:
            out[f.kind] += 1
        return out

    def describe(self) -> str:
        """A few readable lines: what the walk is and what happens in it, in time order."""
        head = (f"{self.seconds:g} s on {self.terrain.describe()}, start gait "
                f"{self.gait if self.gait else 'from the spec'}")
        lines = [head] + [f"  {w.describe()}" for w in self.delays]
        events = [(f.t, f.describe()) for f in self.faults] + [(s.t, f"{s.t:g} s: gait switched to {s.gait}")
                                                               for s in self.switches]
        lines += [f"  {text}" for _t, text in sorted(events, key=lambda e: e[0])]
        return "\n".join(lines)

    # -- files --------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Scenario:
        """The scenario :meth:`to_dict` wrote; a :class:`~hexnet.errors.UsageError` names what is wrong."""
        try:
            t = d.get("terrain", {})
            terrain = TerrainSpec(t.get("preset", "flat"), int(t.get("seed", 0)), tuple(t.get("size", (4.0, 2.0))),
                                  tuple((str(k), float(v)) for k, v in t.get("params", ())))
            return cls(seconds=float(d["seconds"]), seed=int(d.get("seed", 0)), gait=d.get("gait"), terrain=terrain,
                       delays=tuple(DelayWindow(**w) for w in d.get("delays", ())),
                       faults=tuple(Fault(**f) for f in d.get("faults", ())),
                       switches=tuple(GaitSwitch(**s) for s in d.get("switches", ())))
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise UsageError(f"not a hexnet fuzz scenario: {exc}") from None

    @classmethod
    def from_json(cls, text: str) -> Scenario:
        try:
            return cls.from_dict(json.loads(text))
        except json.JSONDecodeError as exc:
            raise UsageError(f"not a hexnet fuzz scenario (invalid JSON: {exc})") from None
