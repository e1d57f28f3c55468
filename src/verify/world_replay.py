"""Replay a counterexample in a world: the checker's events, in its order, on a simulated robot.

The runtime executor runs the network as usual (continuous actions, sensors, the
runtime monitor), but its discrete choices come from the counterexample:

* a **delivery** of a link the checker tracks happens when the trace says, never
  earlier (messages on links the checker sliced away flow freely: they change
  nothing the properties see);
* a **percept** the robot itself produces (lift, clear, touchdown, stroke done)
  waits until the world's sensors confirm it; ``descend`` is the network's own
  decision and is taken at once;
* an **environment event** is made to happen: a slip or crumble crumbles the
  foothold in the world (when the world can, else it is injected as a sensor
  reading); a bump is injected as a sensor reading (there is no rock on demand);
* raise_legs' **advance** takes the trace's group; a **gait switch** is applied.

After the last event the world runs on for ``settle_s`` seconds with the network
as the trace left it, so the consequence (a leg lifted beside a free one, a
tip-over) shows in the plots and in the monitor's records.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from hexnet.errors import UsageError
from hexnet.graph import NetGraph
from hexnet.run import RunResult
from hexnet.runtime import _SENSED, Executor
from hexnet.semantics import Event, EventKind, Mode, Percept, SemanticsError
from hexnet.trace import Tick, Trace
from verify.model import Model

__all__ = ["WorldReplay", "replay_in_world"]

STALL_S = 2.0  # s of waiting for a stroke to end before a slow body counts as stalled
STALL_SPEED = 0.002  # m/s


@dataclass
class WorldReplay:
    """How the world played the trace: when each event happened and what the monitor saw."""

    result: RunResult
    confirmed: list[tuple[int, float, str]] = field(default_factory=list)  # (event number, time, how)
    stuck: tuple[int, str] | None = None  # (event number, description) the world never confirmed

    @property
    def violated(self) -> list[str]:
        return sorted({r.name for r in self.result.records})


class _ScriptedExecutor(Executor):
    """An executor whose deliveries, percepts and advances follow a script of checker events."""

    def __init__(self, graph: NetGraph, world, script: list[Event], tracked: frozenset[int], **kw):
        super().__init__(graph, world, delay=(0.0, 0.0), **kw)
        self.script = deque(enumerate(script, 1))
        self.tracked = tracked
        self.confirmed: list[tuple[int, float, str]] = []
        self.waiting = 0.0
        self._wait_x = 0.0

    def _take(self, n: int, ev: Event, how: str) -> None:
        try:
            self.apply(ev)
        except SemanticsError as exc:
            raise UsageError(f"event {n} ({ev.describe(self.graph)}) is not possible in the world: {exc}") from None
        self.script.popleft()
        self.confirmed.append((n, round(self.time, 3), how))
        self.waiting = 0.0

    def _deliver_due(self) -> bool:
        progressed = False
        for e in list(self._pending):  # untracked links: delivered as soon as sent
            while e not in self.tracked and self.state.chans[e]:
                self.apply(self._deliveries[e])
                progressed = True
        while self.script and self.script[0][1].kind is EventKind.DELIVER:
            n, ev = self.script[0]
            self._take(n, ev, "delivered")
            progressed = True
        return progressed

    def _percepts(self, s) -> bool:
        applied = False
        while self.script:
            n, ev = self.script[0]
            if ev.kind is EventKind.DELIVER:
                break
            how = self._confirm(ev, s)
            if how is None:
                break
            self._take(n, ev, how)
            applied = True
        return applied

    def _confirm(self, ev: Event, s) -> str | None:
        """How the world makes ``ev`` happen now, or None to wait for it."""
        if ev.kind is EventKind.ADVANCE:
            return "advanced"
        if ev.kind in (EventKind.SET_GAIT, EventKind.OPERATOR):
            return "applied"
        p = ev.percept
        if p is Percept.STROKE_DONE:
            # The body has advanced a stroke, or cannot go on. (The runtime also waits for the
            # swinging feet to reach the front; a trace may end a stroke with a leg still lost.)
            x = s.body.position[0]
            if self.waiting == 0.0:
                self._wait_x = x
            moved = x - self.move_start_x
            if moved >= self._stroke_length() - 1e-6 or self._blocked(s):
                return "sensed"
            # A physics world's body sways rather than standing exactly still: stalled is slower
            # than STALL_SPEED over STALL_S seconds of waiting.
            if self.waiting >= STALL_S and (x - self._wait_x) / self.waiting < STALL_SPEED:
                return f"sensed (the body stalled after {moved:.3f} m)"
            return None
        if p is Percept.DESCEND:
            return "decided"
        if p in (Percept.SLIP, Percept.CRUMBLE):
            crumble = getattr(self.world, "crumble", None)
            if crumble is not None and crumble(ev.leg):
                self.sensors = self.world.sense()
                return "foothold crumbled in the world"
            return "injected (the world cannot crumble it)"
        if p is Percept.BUMP:
            self.bumps_now.append(ev.leg)
            return "injected (no rock there in the world)"
        test = _SENSED.get(p)  # type: ignore[arg-type]
        return "sensed" if test is not None and test(s.legs[ev.leg]) else None

    def _unweave(self, s) -> None:
        return  # the trace decides every gait change


def replay_in_world(model: Model, events: list[Event], world, *, control_hz: float = 20.0,
                    settle_s: float = 2.0, max_wait_s: float = 20.0, meta: dict | None = None) -> WorldReplay:
    """Run ``events`` (a counterexample of ``model``) on ``world`` and record it like ``hexnet run``."""
    if model.mode is not Mode.ASYNC:
        raise UsageError("only asynchronous counterexamples replay in a world")
    graph = model.graph
    ex = _ScriptedExecutor(graph, world, events, frozenset(model.relevant_edges), control_hz=control_hz,
                           gait=model.start_gait)
    robot = graph.spec.robot
    left = tuple(leg for leg in range(robot.legs) if robot.geometry.hips[leg][1] > 0)
    right = tuple(leg for leg in range(robot.legs) if robot.geometry.hips[leg][1] <= 0)
    trace = Trace(robot.legs, left, right, ex.dt, meta=dict(meta or {}))
    start = ex.sensors.body.position[0]
    min_margin = ex.sensors.body.margin
    tipped = False
    stuck = None
    after = 0.0
    while True:
        s = ex.tick()
        min_margin = min(min_margin, s.body.margin)
        trace.append(Tick(ex.time, s.body.position, s.body.pitch, s.body.roll,
                          tuple(leg.foot_world for leg in s.legs), tuple(int(p) for p in ex.state.phase),
                          tuple(leg.contact for leg in s.legs), s.body.margin, _gait(ex),
                          tuple(e.describe(graph) for e in ex.events), tuple(ex.bumps_now)))
        if s.body.tipped:
            tipped = True
            break
        if ex.script:
            ex.waiting += ex.dt
            if ex.waiting > max_wait_s:
                n, ev = ex.script[0]
                stuck = (n, ev.describe(graph))
                break
        else:
            after += ex.dt
            if after >= settle_s:
                break
    metrics = {
        "events": len(events), "events_replayed": len(ex.confirmed),
        "replayed": [{"n": n, "t": t, "how": how} for n, t, how in ex.confirmed],
        "stuck_at": {"n": stuck[0], "event": stuck[1]} if stuck else None,
        "sim_seconds": round(ex.time, 3), "distance_m": round(ex.sensors.body.position[0] - start, 4),
        "min_stability_margin_m": round(min_margin, 4), "tipped_over": tipped,
        "violations": [{"t": r.t, "name": r.name, "instance": r.text, "legs": list(r.legs),
                        "margin_m": round(r.margin, 4)} for r in ex.records],
    }
    return WorldReplay(RunResult(trace, metrics, ex.records), ex.confirmed, stuck)


def _gait(ex: Executor) -> str:
    for k in ex.sem.raisers:
        return ex.state.mem[k].gait  # type: ignore[union-attr]
    return ""
