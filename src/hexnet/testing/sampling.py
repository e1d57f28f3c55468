"""Walk scenarios as distributions over a source of choices: one definition, two sources.

Each ``draw_*`` function here defines what a campaign may walk (a terrain, message timing, a
fault plan, gait switches, a whole :class:`~hexnet.testing.scenario.Scenario`) in terms of
three primitive choices (:class:`Choices`). Two sources make them:

* :class:`SeededChoices` draws from :class:`random.Random` seeded with a string. ``hexnet fuzz``
  and :func:`hexnet.testing.campaign.fuzz` use it: example ``i`` of a campaign with seed ``S``
  is drawn from :func:`example_choices` ``(S, i)``, so a campaign is a function of its seed (and
  hexnet's version) in any process, whatever was imported before, in any working directory.
  No example database, no constant collection, nothing written to disk.
* :mod:`hexnet.testing.strategies` wraps the same functions as hypothesis strategies, for
  users' own properties: hypothesis drives the choices and shrinks them (towards the first
  value of each :meth:`Choices.sample` and the low end of each :meth:`Choices.integer`).

Nothing here imports hypothesis.

>>> from hexnet.testing.sampling import SeededChoices, draw_terrain
>>> draw_terrain(SeededChoices("doc"), ("flat", "rough")) == draw_terrain(SeededChoices("doc"), ("flat", "rough"))
True
"""

from __future__ import annotations

import random
from typing import Any, Callable, Protocol, Sequence, TypeVar

__all__ = ["Choices", "SeededChoices", "example_choices", "seeded_search", "draw_terrain", "draw_delays",
           "draw_faults", "draw_switches", "draw_scenario", "planner_calls", "PRESETS"]

T = TypeVar("T")

PRESETS = ("flat", "rough", "slope", "step", "rough-slope", "rough-step")
"""The terrain presets a scenario draws from by default."""


class Choices(Protocol):
    """The primitive choices a distribution is written in."""

    def integer(self, lo: int, hi: int) -> int:
        """An integer in ``[lo, hi]`` (shrinks towards ``lo``)."""

    def boolean(self) -> bool:
        """True or False (shrinks towards False)."""

    def sample(self, values: Sequence[T]) -> T:
        """One of ``values`` (shrinks towards the first)."""


class SeededChoices:
    """Choices from :class:`random.Random` seeded with ``seed``.

    A ``str`` seed is hashed with SHA-512 by :mod:`random` (not with ``hash()``), so the draws do
    not depend on ``PYTHONHASHSEED``, the process or anything imported before.
    """

    __slots__ = ("rng",)

    def __init__(self, seed: int | str):
        self.rng = random.Random(seed)

    def integer(self, lo: int, hi: int) -> int:
        if hi < lo:
            raise ValueError(f"empty integer range [{lo}, {hi}]")
        return self.rng.randint(lo, hi)

    def boolean(self) -> bool:
        return self.rng.random() < 0.5

    def sample(self, values: Sequence[T]) -> T:
        if not values:
            raise ValueError("cannot sample from an empty sequence")
        return values[self.rng.randrange(len(values))]


def example_choices(seed: int, index: int, *, name: str = "hexnet.fuzz") -> SeededChoices:
    """The choices of example ``index`` of the campaign ``name`` with ``seed``.

    Each example has its own stream: example 7 of seed 3 is the same scenario whatever the
    campaign's budget, and can be drawn again alone.
    """
    return SeededChoices(f"{name}/{seed}/{index}")


def seeded_search(draw: Callable[[Choices], T], predicate: Callable[[T], bool], *, seed: int, budget: int,
                  name: str = "hexnet.search") -> tuple[T | None, int]:
    """The first of up to ``budget`` cases drawn with ``seed`` that satisfies ``predicate``, and how many were tried.

    The search tests use it to find a bug they expect (a case is a function of ``seed`` and its
    index, as in a campaign); ``None`` when none of the ``budget`` cases satisfies it.
    """
    for i in range(budget):
        case = draw(example_choices(seed, i, name=name))
        if predicate(case):
            return case, i + 1
    return None, budget


def _tenths(c: Choices, lo: float, hi: float) -> float:
    """A readable time: a multiple of 0.1 s from ``lo`` to ``hi``."""
    a = int(round(lo * 10))
    return c.integer(a, max(a, int(round(hi * 10)))) / 10


def _unique(c: Choices, max_size: int, item: Callable[[], T], key: Callable[[T], Any] = lambda v: v) -> list[T]:
    """Up to ``max_size`` items with distinct keys (a repeated key is dropped, so fewer may come back)."""
    out: dict[Any, T] = {}
    for _ in range(c.integer(0, max_size)):
        value = item()
        out.setdefault(key(value), value)
    return list(out.values())


def draw_terrain(c: Choices, presets: Sequence[str] | None = None, size: tuple[float, float] = (4.0, 2.0)):
    """A :class:`~hexnet.testing.scenario.TerrainSpec`: a preset, a seed and its parameters.

    Rough presets draw Moore's law parameters (``alpha`` in [-3.0, -2.3], ``beta`` about the
    fitted 0.013, ``density`` 1 to 5); slopes a grade of -10 to 10 degrees; steps a height of
    up to 8 cm. The simplest: flat terrain with seed 0.
    """
    from hexnet.testing.scenario import TerrainSpec

    preset = c.sample(tuple(presets or PRESETS))
    seed = c.integer(0, 10_000)
    params: dict[str, float] = {}
    if "rough" in preset and c.boolean():
        params["alpha"] = c.sample((-2.66, -2.3, -3.0))
        params["beta"] = c.sample((0.013, 0.008, 0.02))
        params["density"] = c.sample((5.0, 1.0, 2.0))
    if "slope" in preset:
        params["slope_deg"] = float(c.integer(-10, 10))
        params["slope_start"] = 1.5
    if "step" in preset:
        params["step_height"] = c.sample((0.04, 0.02, 0.06, 0.08))
        params["step_at"] = 1.5
    return TerrainSpec(preset, seed, tuple(size), tuple(sorted(params.items())))


def draw_delays(c: Choices, seconds: float = 30.0, max_delay: float = 0.05, max_loss: float = 0.2,
                max_windows: int = 3):
    """Message timing over a walk: a tuple of :class:`~hexnet.testing.scenario.DelayWindow`, the first
    starting at 0 s. Each window has a delay bound up to ``max_delay`` seconds and a loss probability up
    to ``max_loss`` (a lost transmission is resent a control period later). The simplest: one window
    of no delay and no loss.
    """
    from hexnet.testing.scenario import DelayWindow

    bounds = tuple(sorted({0.0, max_delay, max_delay / 2, max_delay / 5}))
    losses = tuple(sorted({0.0, max_loss, max_loss / 2}))
    starts = sorted(_unique(c, max_windows - 1, lambda: _tenths(c, 0.1, seconds)))
    return tuple(DelayWindow(t, c.sample(bounds), c.sample(losses), 0.05) for t in [0.0] + starts)


def planner_calls(graph, gaits: Sequence[str] | None = None) -> list[tuple[str, str, list]]:
    """The set_param calls a planner may make on ``graph``: gaits, lift heights, body speeds in range."""
    calls = []
    gaits = sorted(gaits) if gaits is not None else sorted({g.name for g in graph.gaits} | {"free"})
    for b in graph.spec.behaviors:
        for p in b.params:
            if b.kind == "raise_legs" and p.name == "gait":
                calls.append((b.name, "gait", gaits))
            elif p.name in ("lift_height", "body_speed") and p.range is not None:
                lo, hi = p.range
                d = float(p.default)
                values = sorted({round(v, 3) for v in (d, d * 0.5, d * 1.5) if lo <= v <= hi and v > 0})
                if values:
                    calls.append((b.name, p.name, values))
    return calls


def draw_faults(c: Choices, graph, seconds: float = 30.0, kinds: Sequence[str] | None = None, max_faults: int = 8,
                gaits: Sequence[str] | None = None):
    """A time-ordered tuple of :class:`~hexnet.testing.scenario.Fault` for ``graph`` over a walk.

    Slips leave the foot 1 cm up; crumbling footholds 5 to 20 cm (a broken rock); dropouts and
    stuck servos last 0.1 to 2 s; a late planner's ``set_param`` (a gait, a lift height or a body
    speed within its spec range; a gait among ``gaits``, default every gait) lands 0.1 to 3 s late.
    The simplest: no fault.
    """
    from hexnet.testing.scenario import FAULT_KINDS, Fault

    kinds = tuple(kinds) if kinds is not None else FAULT_KINDS
    calls = planner_calls(graph, gaits)
    if not calls:
        kinds = tuple(k for k in kinds if k != "late_planner")
    if not kinds:
        return ()
    legs = graph.legs
    faults = []
    for _ in range(c.integer(0, max_faults)):
        kind = c.sample(kinds)
        t = _tenths(c, 0.5, seconds)
        if kind == "slip":
            faults.append(Fault(kind, t, leg=c.integer(0, legs - 1), depth=0.01))
        elif kind == "crumble":
            faults.append(Fault(kind, t, leg=c.integer(0, legs - 1), depth=c.sample((0.05, 0.1, 0.15, 0.2))))
        elif kind in ("dropout", "stuck"):
            faults.append(Fault(kind, t, leg=c.integer(0, legs - 1), duration=_tenths(c, 0.1, 2.0)))
        else:
            target, name, values = c.sample(calls)
            faults.append(Fault(kind, t, duration=_tenths(c, 0.1, 3.0), target=target, name=name,
                                value=c.sample(values)))
    return tuple(sorted(faults, key=lambda f: (f.t, f.kind, f.leg)))


def draw_switches(c: Choices, gaits: Sequence[str], seconds: float = 30.0, max_switches: int = 3):
    """Operator gait switches over a walk: a time-ordered tuple of
    :class:`~hexnet.testing.scenario.GaitSwitch` among ``gaits``. The simplest: no switch."""
    from hexnet.testing.scenario import GaitSwitch

    if not gaits:
        return ()
    names = tuple(sorted(gaits))
    switches = _unique(c, max_switches, lambda: (_tenths(c, 0.5, seconds), c.sample(names)), key=lambda s: s[0])
    return tuple(GaitSwitch(t, g) for t, g in sorted(switches))


def draw_scenario(c: Choices, graph, *, faults: Sequence[str] | None = None,
                  seconds: tuple[float, float] = (5.0, 30.0), presets: Sequence[str] | None = None,
                  gaits: Sequence[str] | None = None, max_delay: float = 0.05, max_loss: float = 0.2,
                  clear_gaits: Sequence[str] = (), max_faults: int = 8):
    """A whole :class:`~hexnet.testing.scenario.Scenario` for ``graph``: a walk of ``seconds`` (a range),
    a terrain, delay windows, a fault plan of up to ``max_faults`` faults of the ``faults`` kinds and gait
    switches.

    ``gaits`` (default: every gait of the spec and ``free``) are the starting and switched-to gaits;
    those in ``clear_gaits`` only on terrain without rocks (as the paper uses the tripod, and as the
    gait planner chooses it). The simplest: a walk of the shortest length on flat ground with no
    delay, no fault and no switch, in the spec's start gait.
    """
    from hexnet.testing.scenario import Scenario

    length = _tenths(c, *seconds)
    gaits = tuple(gaits) if gaits is not None else tuple(sorted({g.name for g in graph.gaits} | {"free"}))
    size = (max(4.0, 1.5 + 0.12 * length), 2.0)
    if clear_gaits:  # the terrain first: it decides which gaits may be drawn
        terrain = draw_terrain(c, presets, size=size)
        if "rough" in terrain.preset:
            gaits = tuple(g for g in gaits if g not in clear_gaits) or gaits
        start = c.sample((None, *gaits))
    else:
        start = c.sample((None, *gaits))
        terrain = draw_terrain(c, presets, size=size)
    return Scenario(seconds=length, seed=c.integer(0, 2**16), gait=start, terrain=terrain,
                    delays=draw_delays(c, length, max_delay, max_loss),
                    faults=draw_faults(c, graph, length, faults, max_faults, gaits=gaits),
                    switches=draw_switches(c, gaits, length))
