"""Property campaigns: walk a network through generated scenarios and watch the runtime monitor.

:func:`run_scenario` walks one :class:`~hexnet.testing.scenario.Scenario` in a world
(the executor, its monitor of the spec's invariants, and the faults injected around
it); :func:`fuzz` draws scenarios from its seed (:mod:`hexnet.testing.sampling`), stops at
the first violation and shrinks it to a small reproducer. ``hexnet fuzz`` is the command line of :func:`fuzz`.

A **violation** is what the runtime monitor records (an invariant of the spec broken in
a runtime state, evaluated by :mod:`hexnet.invariants`, the checker's own definition) or
the robot tipping over.

Faults follow the checker's environment assumption where it states one: slips and
crumbling footholds happen one at a time (judged on the world, not on what the network has
sensed) and only under a leg whose neighbours all stand, none selected for lifting or
exhibited free (:func:`hexnet.environment.foothold_may_give_way`, the guard ``verify``
explores slips under), and never under a leg whose foot sensors are out (a dropout: no
network could sense that loss). A planned slip the
guard refuses is retried for :data:`GUARD_WAIT_S` seconds, then counted as not injected.
A stuck servo strikes a leg in the air (a supporting leg whose servos stop while the body
moves is dragged off its foothold: a slip the guard excludes); a planned one waits the same
way for its leg to lift.

Shrinking: the first failing scenario is shrunk greedily (:func:`shrink`), a bounded number
of walks: cut the walk just after the violation, drop faults, switches and delay windows one
at a time, then try flat ground, seed 0, no delays.
"""

from __future__ import annotations

import random
import time
from collections import Counter
from dataclasses import dataclass, field, replace
from typing import Callable, Sequence

from hexnet.errors import UsageError
from hexnet.graph import NetGraph
from hexnet.testing.scenario import FAULT_KINDS, DelayWindow, Fault, Scenario
from hexnet.vocabulary import Phase

__all__ = ["Outcome", "FaultyWorld", "run_scenario", "FuzzReport", "fuzz", "GUARD_WAIT_S", "TIPPED"]

GUARD_WAIT_S = 2.0
"""Seconds a planned slip or crumble waits for the environment guard before it is skipped."""
TIPPED = "tipped-over"
"""The name a campaign gives the robot tipping over, beside the spec's invariant names."""


@dataclass(frozen=True, slots=True)
class Outcome:
    """What one walk did: the violations seen, the faults injected and skipped, how far it went."""

    violations: tuple[tuple[float, str, str], ...]  # (time s, property, instance)
    injected: dict[str, int]
    skipped: dict[str, int]
    distance_m: float
    sim_seconds: float
    ticks: int
    phases: tuple[tuple[int, ...], ...] = field(default=(), repr=False)  # per tick, for basograms
    dt: float = 0.05

    @property
    def violated(self) -> bool:
        return bool(self.violations)

    @property
    def names(self) -> list[str]:
        return sorted({name for _t, name, _text in self.violations})


class FaultyWorld:
    """A world wrapper that injects sensor dropouts and stuck servos, and forwards everything else.

    ``dropout(leg, until)``: until simulated time ``until`` the leg's foot sensors (contact, force,
    bump, clearance) repeat the reading they had when the dropout began; its joint encoders (foot
    position, reach) keep reading. (With the encoders frozen too, contact_leg tracks a stale foot
    position, can lift a planted foot off the ground, and the network senses a slip beside a leg in
    the air: outside the checker's environment assumption. README, "Property campaigns".) ``stick(leg, until)``: until then the leg's servo holds the
    reference it was last commanded, whatever the executor commands.
    """

    def __init__(self, world):
        self.world = world
        self.time = 0.0
        self._stale: dict[int, tuple[float, object]] = {}
        self._stuck: dict[int, tuple[float, tuple[float, float, float] | None]] = {}
        self._last_feet: list | None = None
        self._last: object = None

    @property
    def legs(self) -> int:
        return self.world.legs

    def __getattr__(self, name):  # crumble, still_speed, ... of the wrapped world
        return getattr(self.world, name)

    def dropout(self, leg: int, until: float) -> None:
        reading = self._last.legs[leg] if self._last is not None else self.world.sense().legs[leg]
        self._stale[leg] = (until, reading)

    def blind(self, leg: int, now: float) -> bool:
        """Whether the leg's foot sensors are out now: a foothold lost under it could not be sensed
        by any network (the encoders of a hanging, unloaded foot read as a planted one), so the
        campaign loses none there."""
        return leg in self._stale and now < self._stale[leg][0]

    def stick(self, leg: int, until: float) -> None:
        held = tuple(self._last_feet[leg]) if self._last_feet is not None else None
        self._stuck[leg] = (until, held)

    def _filter(self, s):
        for leg, (until, _r) in list(self._stale.items()):
            if self.time >= until:
                del self._stale[leg]
        if self._stale:
            legs = list(s.legs)
            for leg, (_until, reading) in self._stale.items():
                legs[leg] = replace(legs[leg], contact=reading.contact, force=reading.force, bump=reading.bump,
                                    clearance=reading.clearance)
            s = replace(s, legs=tuple(legs))
        self._last = s
        return s

    def sense(self):
        return self._filter(self.world.sense())

    def command(self, command) -> None:
        for leg, (until, held) in list(self._stuck.items()):
            if self.time >= until:
                del self._stuck[leg]
            elif held is not None:
                command.feet[leg] = held
        self._last_feet = list(command.feet)
        self.world.command(command)

    def step(self, dt: float):
        s = self.world.step(dt)
        self.time += dt
        return self._filter(s)


class _LinkLayer(random.Random):
    """The executor's delay draws, plus losses: a lost transmission is resent ``retransmit`` s later.

    The executor draws each message's delay with ``rng.uniform(lo, hi)``; this seeded RNG adds
    the resends of the current :class:`DelayWindow` to that draw.
    """

    def __init__(self, seed: int):
        super().__init__(seed)
        self.window = DelayWindow()
        self.losses = 0

    def uniform(self, a: float, b: float) -> float:  # noqa: D401 - random.Random's signature
        d = super().uniform(a, b)
        w = self.window
        tries = 0
        while w.loss and tries < 8 and self.random() < w.loss:
            d += w.retransmit
            tries += 1
            self.losses += 1
        return d


def _raisers(ex) -> list[str]:
    return [ex.sem.node_ids[k] for k in ex.sem.raisers]


def _foothold_lost(ex, faulty: FaultyWorld) -> bool:
    """A leg the network counts as supporting is off the ground in truth (a dropout may hide it).

    One foothold at a time is judged on the world, not on what the network has sensed.
    """
    phase = ex.state.phase
    return any(not L.contact and phase[leg] is Phase.SUPPORT for leg, L in enumerate(faulty.world.sense().legs))


def run_scenario(graph: NetGraph, scenario: Scenario, world: str = "kinematic", *, control_hz: float = 20.0,
                 record_phases: bool = False, executor_factory: Callable | None = None) -> Outcome:
    """Walk ``scenario`` with ``graph`` in the named world and return what happened.

    ``executor_factory(graph, world, **kw)`` builds the executor (default
    :class:`hexnet.runtime.Executor`); tests pass a deliberately broken one.
    """
    from hexnet.run import make_world
    from hexnet.runtime import Executor

    names = {g.name for g in graph.gaits} | {"free"}
    for g in [scenario.gait] * (scenario.gait is not None) + [s.gait for s in scenario.switches]:
        if g not in names:
            raise UsageError(f"unknown gait {g!r}; this spec declares: {', '.join(sorted(names))}")
    robot = graph.spec.robot
    for f in scenario.faults:
        if f.kind != "late_planner" and not 0 <= f.leg < robot.legs:
            raise UsageError(f"fault {f.describe()!r}: no leg {f.leg} on a {robot.legs}-legged robot")
    base = make_world(world, graph, scenario.terrain.build())
    faulty = FaultyWorld(base)
    delays = sorted(scenario.delays, key=lambda w: w.start) or [DelayWindow(0.0, 0.0)]
    make = executor_factory or Executor
    ex = make(graph, faulty, control_hz=control_hz, seed=scenario.seed, delay=(0.0, delays[0].max_delay),
              gait=scenario.gait)
    link = _LinkLayer(scenario.seed)
    link.window = delays[0]
    ex.rng = link
    raisers = _raisers(ex)
    pending = sorted(scenario.faults, key=lambda f: (f.t, f.kind, f.leg))
    planner_calls: list[tuple[float, Fault]] = []
    switches = sorted(scenario.switches, key=lambda s: s.t)
    injected: Counter[str] = Counter()
    skipped: Counter[str] = Counter()
    n_ticks = int(round(scenario.seconds * control_hz))
    if n_ticks < 1:
        raise UsageError(f"a walk of {scenario.seconds:g} s is shorter than one control period")
    ticks = 0
    start_x = ex.sensors.body.position[0]
    tipped_at = None
    phases: list[tuple[int, ...]] = []
    window_i = 0
    for _ in range(n_ticks):
        now = ex.time + 1e-9
        while window_i + 1 < len(delays) and delays[window_i + 1].start <= now:
            window_i += 1
            link.window = delays[window_i]
            ex.delay = (0.0, delays[window_i].max_delay)
        while switches and switches[0].t <= now:
            sw = switches.pop(0)
            for r in raisers:
                ex.set_param(r, "gait", sw.gait)
        gone = False
        still: list[Fault] = []
        for f in pending:
            if f.t > now:
                still.append(f)
                continue
            if f.kind in ("slip", "crumble"):
                if gone or ex.state.phase[f.leg] is not Phase.SUPPORT \
                        or not ex.foothold_may_give_way(f.leg) or _foothold_lost(ex, faulty) \
                        or faulty.blind(f.leg, now):
                    if now - f.t < GUARD_WAIT_S:
                        still.append(f)
                    else:
                        skipped[f.kind] += 1
                    continue
                if faulty.world.crumble(f.leg, f.depth):
                    gone = True
                    injected[f.kind] += 1
                    ex.sensors = faulty.sense()
                elif now - f.t < GUARD_WAIT_S:
                    still.append(f)
                else:
                    skipped[f.kind] += 1
            elif f.kind == "dropout":
                faulty.dropout(f.leg, f.t + f.duration)
                injected[f.kind] += 1
            elif f.kind == "stuck":
                # Only a leg in the air: a supporting leg whose servos stop while the body moves is
                # dragged off its foothold, a slip beside whatever leg is lifting (outside the guard).
                if ex.state.phase[f.leg] is Phase.SUPPORT:
                    if now - f.t < GUARD_WAIT_S:
                        still.append(f)
                    else:
                        skipped[f.kind] += 1
                    continue
                faulty.stick(f.leg, now + f.duration)
                injected[f.kind] += 1
            else:
                planner_calls.append((f.t + f.duration, f))
        pending = still
        for due, f in sorted(planner_calls, key=lambda c: c[0]):
            if due <= now:
                ex.set_param(f.target, f.name, f.value)
                injected[f.kind] += 1
        planner_calls = [(d, f) for d, f in planner_calls if d > now]
        s = ex.tick()
        ticks += 1
        faulty.time = ex.time
        if record_phases:
            phases.append(tuple(int(p) for p in ex.state.phase))
        if s.body.tipped:
            tipped_at = round(ex.time, 3)
            break
    for f in pending:
        skipped[f.kind] += 1  # the walk ended before the guard allowed it
    for _d, f in planner_calls:
        skipped[f.kind] += 1
    violations = [(r.t, r.name, r.text) for r in ex.records]
    if tipped_at is not None:
        violations.append((tipped_at, TIPPED, "the robot tipped over"))
    return Outcome(tuple(violations), {k: injected[k] for k in FAULT_KINDS}, {k: skipped[k] for k in FAULT_KINDS},
                   round(ex.sensors.body.position[0] - start_x, 4), round(ex.time, 3), ticks,
                   tuple(phases), ex.dt)


# -- campaigns ------------------------------------------------------------------------------------

@dataclass(slots=True)
class FuzzReport:
    """A campaign's figures: examples run, faults injected and skipped, the violation found (if any)."""

    examples: int = 0
    shrink_runs: int = 0
    injected: Counter = field(default_factory=Counter)
    skipped: Counter = field(default_factory=Counter)
    sim_seconds: float = 0.0
    wall_s: float = 0.0
    failure: Scenario | None = None
    failure_outcome: Outcome | None = None
    first_failure: Scenario | None = None
    first_failure_index: int | None = None

    @property
    def violations(self) -> int:
        return 1 if self.failure is not None else 0

    def summary(self) -> dict:
        return {"examples": self.examples, "shrink_runs": self.shrink_runs,
                "faults_injected": dict(sorted(self.injected.items())),
                "faults_not_injected": dict(sorted(self.skipped.items())),
                "faults_survived": sum(self.injected.values()) if self.failure is None else None,
                "simulated_seconds": round(self.sim_seconds, 1), "violations": self.violations,
                "violated": self.failure_outcome.names if self.failure_outcome else [],
                "failing_example": self.first_failure_index, "timing": {"wall_s": round(self.wall_s, 2)}}


def shrink(graph: NetGraph, scenario: Scenario, fails: Callable[[Scenario], bool], *,
           budget: int = 150) -> tuple[Scenario, int]:
    """A smaller scenario that still ``fails``, and the number of walks tried (at most ``budget``).

    Greedy passes until none helps: drop each fault, switch and delay window (but the first);
    then simpler values: flat terrain, seed 0, no delay or loss, the spec's start gait.
    """
    from hexnet.testing.scenario import TerrainSpec

    runs = 0
    best = scenario

    def attempt(candidate: Scenario) -> bool:
        nonlocal runs, best
        if runs >= budget or candidate == best:
            return False
        runs += 1
        if fails(candidate):
            best = candidate
            return True
        return False

    changed = True
    while changed and runs < budget:
        changed = False
        for i in range(len(best.faults) - 1, -1, -1):
            if i < len(best.faults):
                changed |= attempt(replace(best, faults=best.faults[:i] + best.faults[i + 1:]))
        for i in range(len(best.switches) - 1, -1, -1):
            if i < len(best.switches):
                changed |= attempt(replace(best, switches=best.switches[:i] + best.switches[i + 1:]))
        for i in range(len(best.delays) - 1, 0, -1):
            if i < len(best.delays):
                changed |= attempt(replace(best, delays=best.delays[:i] + best.delays[i + 1:]))
        t = best.terrain
        for terrain in (TerrainSpec("flat", 0, t.size), replace(t, seed=0), replace(t, params=())):
            changed |= attempt(replace(best, terrain=terrain))
        changed |= attempt(replace(best, delays=(DelayWindow(0.0, 0.0, 0.0),)))
        changed |= attempt(replace(best, delays=tuple(replace(w, loss=0.0) for w in best.delays)))
        changed |= attempt(replace(best, seed=0))
        changed |= attempt(replace(best, gait=None))
        faults = tuple(replace(f, t=float(int(f.t))) for f in best.faults)
        changed |= attempt(replace(best, faults=faults))
    return best, runs


def fuzz(graph: NetGraph, *, examples: int = 100, seed: int = 0, faults: Sequence[str] = FAULT_KINDS,
         world: str = "kinematic", seconds: tuple[float, float] = (5.0, 30.0), shrink_budget: int = 150,
         progress: Callable[[int, int], None] | None = None, executor_factory: Callable | None = None,
         sampler: Callable | None = None) -> FuzzReport:
    """Run up to ``examples`` scenarios drawn with ``seed``; stop at the first violation and shrink it.

    Example ``i`` is ``sampler(example_choices(seed, i))`` (:mod:`hexnet.testing.sampling`): the
    campaign is a function of its seed in any process and working directory, and writes nothing.
    ``sampler`` (a function of :class:`~hexnet.testing.sampling.Choices`) defaults to
    :func:`~hexnet.testing.sampling.draw_scenario` over the ``faults`` kinds and ``seconds``.
    ``progress(done, total)`` is called after each example. ``shrink_budget`` bounds the walks
    :func:`shrink` tries (0: report the failure as found). The shrunk scenario violates at least
    one of the properties the first failure violated.
    """
    from hexnet.testing.sampling import draw_scenario, example_choices

    if examples < 1:
        raise UsageError("--examples must be at least 1")
    if sampler is None:
        def sampler(c):
            return draw_scenario(c, graph, faults=tuple(faults), seconds=seconds)
    report = FuzzReport()
    t0 = time.perf_counter()
    for i in range(examples):
        scenario = sampler(example_choices(seed, i))
        out = run_scenario(graph, scenario, world, executor_factory=executor_factory)
        report.examples += 1
        report.injected.update(out.injected)
        report.skipped.update(out.skipped)
        report.sim_seconds += out.sim_seconds
        if progress is not None:
            progress(report.examples, examples)
        if out.violated:
            report.first_failure, report.failure_outcome = scenario, out
            report.first_failure_index = i
            break
    if report.first_failure is not None:
        wanted = set(report.failure_outcome.names)

        def fails(candidate: Scenario) -> bool:
            return bool(wanted & set(run_scenario(graph, candidate, world, executor_factory=executor_factory).names))
        first = report.first_failure
        cut = min(t for t, _n, _x in report.failure_outcome.violations)
        shorter = replace(first, seconds=min(first.seconds, round(cut + 0.5, 1)))
        start = shorter if fails(shorter) else first
        report.failure, report.shrink_runs = shrink(graph, start, fails, budget=shrink_budget)
        report.shrink_runs += 1
        report.failure_outcome = run_scenario(graph, report.failure, world, executor_factory=executor_factory,
                                              record_phases=True)
    report.wall_s = time.perf_counter() - t0
    return report
