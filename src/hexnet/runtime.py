"""The executor: runs a compiled network against a world at a fixed control rate.

Every discrete decision (activations, messages, behavior memories, leg phases)
is taken by :class:`hexnet.semantics.Semantics`, the same transition function
the checker explores. The executor only (1) turns world sensors into the
percepts the semantics defines, (2) draws message delays from a seeded RNG and
delivers due messages, (3) chooses among the semantics' nondeterministic
choices (the free gait's next leg: the most extended one), and (4) adds each
active behavior's continuous action: servo-reference increments.

Behavior parameters come from the spec and can be changed while running
(:meth:`Executor.set_param`): the seam planners and the operator use.
"""

from __future__ import annotations

import math
import random
from bisect import insort
from collections import deque
from itertools import compress
from operator import is_, is_not
from dataclasses import dataclass, field
from typing import Callable

from hexnet.environment import foothold_may_give_way
from hexnet.errors import UsageError
from hexnet.graph import NetGraph
from hexnet.invariants import Invariants, Violation
from hexnet.semantics import Event, EventKind, Mode, NetState, Percept, RaiseMemory, Semantics
from hexnet.spec.model import GeometryKind
from hexnet.vocabulary import FREE_GAIT, Phase
from hexnet.world import Command, LegSensors, Sensors, World

__all__ = ["Executor", "MonitorRecord", "ACTIONS", "DEFAULTS"]

DEFAULTS: dict[str, float] = {
    "lift_height": 0.10, "bump_force": 40.0, "contact_force": 20.0, "seek_speed": 0.05, "stroke_speed": 0.05,
    "desired_roll": 0.0, "desired_pitch": 0.0, "desired_clearance": 0.20, "body_speed": 0.02, "swing_speed": 0.10,
}
"""Parameter values used when a behavior does not declare a parameter its action reads."""

CLEAR_HEIGHT = 0.01  # m above the terrain at which a lifting foot counts as clear
RAISE_SPEED = 0.15  # m/s: how fast free_leg raises a bumped foot (the reflex)
STALL_TICKS = 3  # ticks without body motion, while commanded, after which a stroke counts as blocked
POSTURE_GAIN = 1.5  # 1/s: proportional gain of roll, pitch and clearance
POSTURE_MAX_STEP = 0.003  # m per tick: the most a roll or pitch increment moves a foot's reference
SEEK_STALL = 0.25  # a seeking foot that descends less than this share of its step has met the ground
SEEK_STALL_TICKS = 2  # ticks in a row a seeking foot must not descend to count as stopped
_STOPPED = math.inf  # the seek memory of a foot the ground has stopped
ENVELOPE_SLACK = 0.005  # m: a stroke stops this far inside the stride envelope (the messages' latency)
STEP_MEMO = 50_000  # transitions remembered (then forgotten all at once)


_SENSED: dict[Percept, Callable[[LegSensors], bool]] = {
    # In this order: the first possible percept the leg's sensors confirm is applied.
    Percept.LIFT: lambda L: not L.contact,
    Percept.CLEAR: lambda L: L.clearance >= CLEAR_HEIGHT,
    Percept.DESCEND: lambda L: True,  # the network's own decision: contact_leg drives the foot down
    Percept.TOUCHDOWN: lambda L: L.contact,
    Percept.SLIP: lambda L: not L.contact,
    Percept.BUMP: lambda L: L.bump,
    Percept.UNBUMP: lambda L: not L.contact and not L.bump and L.clearance >= CLEAR_HEIGHT,
}
"""How a world's sensors confirm each leg percept (crumbling footholds are sensed as slips)."""


@dataclass(frozen=True, slots=True)
class MonitorRecord:
    """A runtime invariant violation: when, which instance, and the stability margin then."""

    t: float
    name: str
    text: str
    legs: tuple[int, ...]
    margin: float


@dataclass(slots=True)
class _Ctx:
    """What continuous actions read and write during one tick."""

    ex: Executor
    sensors: Sensors
    dt: float
    feet: list[list[float]]
    body_speed: float = 0.0
    foot_speed: list[float] = field(default_factory=list)
    planted: list[int] | None = None  # supporting legs in contact, computed once per tick


Action = Callable[[_Ctx, int], None]
ACTIONS: dict[str, Action] = {}
"""Continuous action of each behavior kind: ``action(ctx, node_index)``; kinds without one are absent."""


def action(kind: str):
    def register(fn: Action) -> Action:
        ACTIONS[kind] = fn
        return fn
    return register


class Executor:
    """Runs ``graph`` on ``world``: one :meth:`tick` per control period.

    ``mode`` SYNC delivers every message within the tick; ASYNC delays each
    message by a uniform draw from ``delay`` seconds (seeded), keeping per-link order.

    The spec's ``messages.max_delay`` is honoured, as the checker assumes it: a percept (a
    world event) is taken only when no message in flight has already been overtaken by that
    many percepts; with ``max_delay: 0`` the sensors are read only when no message is in
    flight (the network settles before it looks at the world again). ``None`` (unbounded)
    reads them every tick.
    """

    def __init__(self, graph: NetGraph, world: World, *, mode: Mode = Mode.ASYNC, control_hz: float = 20.0,
                 seed: int = 0, delay: tuple[float, float] = (0.0, 0.05), gait: str | None = None):
        if control_hz <= 0:
            raise UsageError("control rate must be positive")
        if world.legs != graph.legs:
            raise UsageError(f"the world has {world.legs} legs, the network {graph.legs}")
        self.graph, self.world, self.mode = graph, world, mode
        self.sem = Semantics(graph, mode)
        self.invariants = Invariants(self.sem)
        self.dt = 1.0 / control_hz
        self.rng = random.Random(seed)
        self.delay = delay
        try:
            self.state: NetState = self.sem.initial(gait, quiescent=True)
        except Exception as exc:
            raise UsageError(str(exc)) from None
        self.time = 0.0
        self.params: list[dict[str, object]] = [dict(n.params) for n in graph.nodes]
        self.geometry = graph.spec.robot.geometry
        self.due: list[deque[float]] = [deque() for _ in range(self.sem.n_edges)]
        self.max_delay: int | None = graph.spec.messages.max_delay
        self.world_events = 0  # percepts applied so far: a message's age is how many came after it
        self._born: list[deque[int]] = [deque() for _ in range(self.sem.n_edges)]
        self.deferred = 0  # times the sensors were not read because messages were in flight (max_delay)
        # A supporting foot seen out of contact while the sensors were not read. contact_leg's
        # reflex (continuous) may find the ground again before the network reads them: such a
        # loss is never a slip percept, only counted.
        self._lost = [False] * graph.legs
        self.recovered_unsensed = 0
        self._seek_z: list[float | None] = [None] * graph.legs  # a seeking foot's height a tick ago
        self._seek_stalls = [0] * graph.legs  # ticks in a row it did not descend
        self._pending: list[int] = []
        self._note_sends(None)
        sensors = world.sense()
        self.sensors = sensors
        self.feet = [list(leg.foot) for leg in sensors.legs]
        self.lift_base = [leg.foot[2] for leg in sensors.legs]
        self._was_up: tuple[bool, ...] = (False,) * graph.legs
        self.resume_gait: str | None = None
        self.free_steps = 0  # spontaneous free-gait steps taken to unweave legs at their limits
        self._monitored: NetState | None = None
        self._stalled = 0
        self.body_speed = 0.0
        self.move_start_x = sensors.body.position[0]
        self.events: list[Event] = []
        self.bumps_now: list[int] = []
        self.records: list[MonitorRecord] = []
        self._seen_violation: set[tuple[str, str]] = set()
        self.acts = self.sem.activations(self.state)
        self._kinds = self.sem.kinds
        self._legs_of = tuple(n.leg for n in graph.nodes)
        self.stroke_legs = max((len(g.groups) for g in graph.gaits), default=6)
        # Caches of pure functions of the (immutable) state and activations, keyed by identity:
        # a tick in which no event happened reuses them instead of asking the semantics again.
        self._cand_state: NetState | None = None
        self._cand: list[tuple[tuple[Percept, Callable[[LegSensors], bool]], ...] | None] = [None] * graph.legs
        self._cands_by_id: dict[int, tuple[NetState, list]] = {}  # the above per state seen (see _candidates)
        self._swinging_for: tuple = (None, ())
        self._idle_raisers: NetState | None = None  # a state in which no raiser can advance
        self._plan_acts: tuple[bool, ...] | None = None
        self._ups: tuple[bool, ...] = ()  # per leg: a free_leg behavior drives it
        self._plan: tuple[tuple[Action, int], ...] = ()  # the continuous actions of the active behaviors
        self._idle: tuple[int, ...] = ()  # legs neither contact_leg nor free_leg drives
        self._plans: dict[tuple[bool, ...], tuple] = {}  # the above per activations seen
        self._moving = False
        self._pcache: list[dict[str, object]] = [{} for _ in graph.nodes]
        self._bump_forces = self._leg_bump_forces()
        self._homes = tuple(self.geometry.foot(leg) for leg in range(graph.legs))
        self._fronts = tuple(h[0] + self.geometry.stride / 2 for h in self._homes)
        # A frame walker's free frame is carried by the frames' translation, which move_body drives.
        self._frame_walker = self.geometry.kind is GeometryKind.FRAME_WALKER
        self._fronts_for: tuple = (None, self._fronts)  # (pitch, roll, support height) -> levelled swing targets
        self._slopes_for: tuple = ((), (0.0, 0.0))  # (supporting feet's world positions, their plane's slopes)
        # Lever arms of roll and pitch increments: the farthest foot's reach from the body's centre.
        self._reach_x = max(abs(h[0]) for h in self._homes) + self.geometry.stride / 2 or 1.0
        self._reach_y = max(abs(h[1]) for h in self._homes) or 1.0
        self._backs = tuple(h[0] - self.geometry.stride / 2 + ENVELOPE_SLACK for h in self._homes)
        self._plan_for(self.acts)
        # Events are immutable values: the ones the executor applies again and again are made once.
        self._deliveries = tuple(Event.deliver(e) for e in range(self.sem.n_edges))
        self._senses: dict[tuple[Percept, int], Event] = {}
        self._strokes = {k: Event.sense(Percept.STROKE_DONE, node=self.sem.node_ids[k]) for k in self.sem.movers}
        self._made: dict[tuple, Event] = {}  # advance and set_gait events, made once per (kind, node, argument)
        self._steps: dict[tuple[NetState, Event], NetState] = {}  # memo of the semantics' step
        self._by_id: dict[int, tuple[NetState, dict]] = {}  # the same memo by identity (see _successor)
        self._blocked_for: tuple = (None, None, ([], [], []))  # (sensors, phases, _limits) last computed
        self._verdicts: dict[NetState, list[Violation]] = {}  # memo of the invariants' violations
        self._verdicts_by_id: dict[int, tuple[NetState, list[Violation]]] = {}

    # -- parameters (the planners' seam) ---------------------------------------------------------
    def param(self, k: int, name: str) -> float:
        """Behavior ``k``'s parameter ``name`` (its spec value, or :data:`DEFAULTS`); numbers as floats.

        Cached: change parameters through :meth:`set_param`.
        """
        cache = self._pcache[k]
        try:
            return cache[name]  # type: ignore[return-value]
        except KeyError:
            pass
        value = self.params[k].get(name, DEFAULTS.get(name))
        value = float(value) if isinstance(value, (int, float)) else value
        cache[name] = value
        return value  # type: ignore[return-value]

    def _leg_bump_forces(self) -> list[float]:
        """Each leg's free_leg ``bump_force`` (N), handed to the world with every command.

        A new list when one changes, so a world can keep its thresholds while the list is the
        same object; empty (the world's default) for a network without free_leg.
        """
        by_leg = {self._legs_of[k]: self.param(k, "bump_force") for k, kind in enumerate(self._kinds)
                  if kind == "free_leg"}
        if not by_leg:
            return []
        return [by_leg.get(leg, DEFAULTS["bump_force"]) for leg in range(self.graph.legs)]

    def set_param(self, target: str, name: str, value) -> None:
        """Set ``name`` on a behavior instance (``free_leg[2]``) or on every instance of a behavior (``free_leg``)."""
        nodes = [k for k, n in enumerate(self.graph.nodes) if n.id == target or n.name == target]
        if not nodes:
            raise UsageError(f"no behavior {target!r} in the network")
        for k in nodes:
            self.params[k][name] = value
            self._pcache[k].pop(name, None)
        if name == "bump_force":
            self._bump_forces = self._leg_bump_forces()
        if name == "gait":
            for k in nodes:
                if k in self.sem.raisers:
                    self.apply(self._event(Event.set_gait, self.sem.node_ids[k], str(value)))

    # -- discrete part: all through the semantics -------------------------------------------------
    def apply(self, event: Event) -> None:
        state = self.state
        before = state.chans
        self.state = nxt = self._successor(state, event)
        self.events.append(event)
        if event.kind is EventKind.PERCEPT:
            self.world_events += 1
        if event.kind is EventKind.DELIVER:
            self.due[event.edge].popleft()
            self._born[event.edge].popleft()
            if not self.due[event.edge]:
                self._pending.remove(event.edge)
        self._note_sends(before)
        self.acts = acts = self.sem.activations(self.state)
        if acts is not self._plan_acts:
            self._plan_for(acts)

    def _successor(self, state: NetState, event: Event) -> NetState:
        """``sem.step(state, event)``, remembered: the transition function is pure and a walk revisits
        its states.

        Looked up by identity first (the memo hands back the very successor objects, so a walk
        mostly meets states it has seen as the same objects, and hashing a whole state is the
        costly part), then by value.
        """
        known = self._by_id.get(id(state))
        if known is not None and known[0] is state:
            hit = known[1].get(id(event))
            if hit is not None and hit[0] is event:
                return hit[1]
        else:
            known = None
        key = (state, event)
        nxt = self._steps.get(key)
        if nxt is None:
            nxt = self.sem.step(state, event)
            if len(self._steps) >= STEP_MEMO:
                self._steps.clear()
            self._steps[key] = nxt
        if known is None:
            if len(self._by_id) >= STEP_MEMO:
                self._by_id.clear()
            known = self._by_id[id(state)] = (state, {})  # holds state, so its id is not reused meanwhile
        known[1][id(event)] = (event, nxt)
        return nxt

    def _plan_for(self, acts: tuple[bool, ...]) -> None:
        """What follows from the activations alone: legs driven up, moving, the actions to run."""
        self._plan_acts = acts
        known = self._plans.get(acts)
        if known is None:
            sem = self.sem
            ups = tuple(any(acts[k] for k in sem.up[leg]) for leg in range(sem.legs))
            # Legs neither behavior drives (raise_legs inhibits contact_leg, support free_leg): held.
            idle = tuple(leg for leg in range(sem.legs) if not ups[leg] and not any(acts[k] for k in sem.down[leg]))
            plan: list = []
            for k, kind in enumerate(self._kinds):
                if acts[k]:
                    fn = ACTIONS.get(kind)
                    if fn is not None:
                        plan.append((fn, k))
            # Runs of one per-leg action (each node drives its own leg) are made one call, in order.
            merged: list = []
            for fn, k in plan:
                many = _BATCHED.get(fn)
                if many is not None and merged and merged[-1][0] is many:
                    merged[-1] = (many, merged[-1][1] + (k,))
                else:
                    merged.append((many, (k,)) if many is not None else (fn, k))
            plan = merged
            known = (ups, any(acts[k] for k in sem.movers), tuple(plan), idle)
            if len(self._plans) > 10_000:
                self._plans.clear()
            self._plans[acts] = known
        self._ups, self._moving, self._plan, self._idle = known

    def _note_sends(self, before) -> None:
        """Give each newly sent message a delivery time (seeded), keeping per-link order."""
        chans = self.state.chans
        if chans is before:
            return
        now = self.time
        lo, hi = self.delay
        old = before if before is not None else ((),) * len(chans)
        pending = self._pending  # kept sorted: the links with messages in flight
        # The semantics rebuilds only the channels it changes: visit those (found at C speed).
        for e in compress(range(len(chans)), map(is_not, chans, old)):
            q = chans[e]
            due = self.due[e]
            n = len(q)
            if len(due) == n:
                continue
            had = bool(due)
            born = self._born[e]
            while len(due) < n:
                t = now if self.mode is Mode.SYNC else now + self.rng.uniform(lo, hi)
                due.append(max(t, due[-1]) if due else t)
                born.append(self.world_events)
            while len(due) > n:  # a coalesced send cancelled the newest undelivered message
                due.pop()
                born.pop()
            if had != bool(due):  # the link started or stopped carrying messages
                if due:
                    insort(pending, e)
                else:
                    pending.remove(e)

    def _deliver_due(self) -> bool:
        """Deliver every message due by now, oldest first (ties by link index)."""
        if self.mode is Mode.SYNC:
            return False
        progressed = False
        due_all, now = self.due, self.time
        while True:
            best, when = -1, math.inf
            for e in self._pending:
                head = due_all[e][0]
                if head <= now and (head < when or (head == when and e < best)):
                    best, when = e, head
            if best < 0:
                return progressed
            self.apply(self._deliveries[best])
            progressed = True

    def world_may_move(self) -> bool:
        """Whether a percept may be taken now under the spec's ``messages.max_delay`` (class docstring)."""
        bound = self.max_delay
        if bound is None or not self._pending:
            return True
        if bound == 0:
            return False
        # Per-link FIFOs: a link's oldest message is its most overtaken one.
        now = self.world_events
        return all(now - self._born[e][0] < bound for e in self._pending)

    def foothold_may_give_way(self, leg: int) -> bool:
        """The environment's guard (:func:`hexnet.environment.foothold_may_give_way`) for fault injection.

        Taken on the network's state once the network has sensed all its sensors show: a foothold
        lost earlier and not yet sensed is a leg off the ground that the state does not show yet.
        """
        return not self.unread_percepts() and foothold_may_give_way(self.sem, self.state, self.acts, leg)

    def _event(self, make: Callable[[str, object], Event], node: str, arg) -> Event:
        """``make(node, arg)``, made once: the same event object lets the step memo answer by identity."""
        key = (make, node, arg)
        e = self._made.get(key)
        if e is None:
            e = self._made[key] = make(node, arg)
        return e

    def _sense_event(self, p: Percept, leg: int) -> Event:
        e = self._senses.get((p, leg))
        if e is None:
            e = self._senses[(p, leg)] = Event.sense(p, leg)
        return e

    def _candidates(self, leg: int) -> tuple[tuple[Percept, Callable[[LegSensors], bool]], ...]:
        """The percepts the semantics makes possible on ``leg`` now, in :data:`_SENSED` order, with their tests."""
        state = self.state
        if state is not self._cand_state:
            # A walk revisits its states, mostly as the step memo's own objects: their candidates are
            # kept by identity (the entry holds the state, so its id is not reused meanwhile).
            self._cand_state = state
            known = self._cands_by_id.get(id(state))
            if known is None or known[0] is not state:
                if len(self._cands_by_id) >= STEP_MEMO:
                    self._cands_by_id.clear()
                known = self._cands_by_id[id(state)] = (state, [None] * self.sem.legs)
            self._cand = known[1]
        c = self._cand[leg]
        if c is None:
            possible = self.sem.leg_percepts(state, self.acts, leg)
            c = self._cand[leg] = tuple((q, test) for q, test in _SENSED.items() if q in possible)
        return c

    def _percepts(self, s: Sensors) -> bool:
        """Apply every percept the sensors show and the semantics enables; True if any applied."""
        sem = self.sem
        applied = False
        legs = s.legs
        if not self.world_may_move():
            self.deferred += 1
            return not self.unread_percepts(s) and self._advance_raisers(s)
        for leg in range(sem.legs):
            # The semantics says which percepts are possible; the sensors say which one happened.
            cands = self._cand[leg] if self.state is self._cand_state else None
            if cands is None:
                cands = self._candidates(leg)
            L = legs[leg]
            if self._lost[leg]:
                self._lost[leg] = False
                if L.contact and self.state.phase[leg] is Phase.SUPPORT:
                    self.recovered_unsensed += 1
            if not cands:
                continue
            for p, test in cands:
                if test(L):
                    if p is Percept.BUMP:
                        self.bumps_now.append(leg)
                    self.apply(self._sense_event(p, leg))
                    applied = True
                    break
            if applied and not self.world_may_move():
                # The percept sent messages: they go first, and the legs not yet read wait for them.
                return (not self.unread_percepts(s) and self._advance_raisers(s)) or applied
        state, acts = self.state, self.acts
        for k in sem.movers:
            if acts[k] and not state.mem[k].moved and self.world_may_move() and self._stroke_done(k, s):  # type: ignore[union-attr]
                self.apply(self._strokes[k])
                applied = True
        return self._advance_raisers(s) or applied

    def unread_percepts(self, s: Sensors | None = None) -> bool:
        """Whether the sensors (default: the latest) show a percept the network has not taken yet.

        Percepts wait for messages in flight (``max_delay``). Meanwhile a raiser does not pick
        the next group on a stale picture of the legs: a foothold that gave way beside that group
        must be sensed first, as the checker's environment assumes.
        """
        if s is None:
            s = self.sensors
        for leg, L in enumerate(s.legs):
            for p, test in self._candidates(leg):
                if p is not Percept.DESCEND and test(L):
                    return True
        return False

    def _advance_raisers(self, s: Sensors) -> bool:
        """Let each raiser take the group step the semantics offers (the network's own decision, not a percept)."""
        sem = self.sem
        if self.state is self._idle_raisers:
            return False  # the state in which no raiser could advance, unchanged since
        advanced = False
        for k in sem.raisers:
            groups = sem._advance_candidates(self.state, self.acts, k)
            events = [self._event(Event.advance, sem.node_ids[k], g) for g in groups]
            if events:
                self.apply(self._choose(events, s))
                advanced = True
        if not advanced:
            self._idle_raisers = self.state
        return advanced

    def _stroke_length(self) -> float:
        """Body advance per step: a leg's stroke (the stride) spread over the groups that support it."""
        groups = 6
        for k in self.sem.raisers:
            m = self.state.mem[k]
            assert isinstance(m, RaiseMemory)
            groups = len(self.sem.gait_groups.get(m.gait, ())) or self.sem.legs
        # A stance lasts groups - 1 steps; a step of slack keeps the feet inside the stride envelope
        # (a full stride per tripod step leaves no stability margin on rough ground).
        return self.geometry.stride / max(1, groups)

    def _limits(self, s: Sensors) -> tuple[list[int], list[int], list[int]]:
        """Supporting legs at their reach, those at the back of the stride, and both together.

        The stride envelope (each supporting foot within half a stride of its nominal place,
        horizontally) is what the checker proves the CoG margin over; a stroke ends at its back
        edge, so the runtime stays inside what was proved whatever the gait history.
        """
        phase = self.state.phase
        if self._blocked_for[0] is s and self._blocked_for[1] is phase:
            return self._blocked_for[2]
        bx, backs = s.body.position[0], self._backs
        reach, behind, either = [], [], []
        for leg, L in enumerate(s.legs):
            if phase[leg] is not Phase.SUPPORT:
                continue
            at_reach, at_back = L.at_limit, L.foot_world[0] - bx <= backs[leg]
            if at_reach:
                reach.append(leg)
            if at_back:
                behind.append(leg)
            if at_reach or at_back:
                either.append(leg)
        limits = (reach, behind, either)
        self._blocked_for = (s, phase, limits)
        return limits

    def _blocked(self, s: Sensors) -> list[int]:
        """Supporting legs at the end of their reach or of the stride: the body must not advance on them."""
        return self._limits(s)[2]

    def _stroke_done(self, k: int, s: Sensors) -> bool:
        moved = s.body.position[0] - self.move_start_x
        # The stroke ends at its length, or early when the body cannot go on: a supporting leg at
        # its limit, or the world refusing to move it (the CoG would leave the support polygon).
        stalled = self._stalled >= STALL_TICKS and not any(self.state.bump)
        if moved < self._stroke_length() - 1e-6 and not self._blocked(s) and not stalled:
            return False
        phase, fronts = self.state.phase, self._levelled_fronts(s)
        return all(abs(self.feet[leg][0] - fronts[leg]) < 0.01 or phase[leg] is Phase.SUPPORT
                   for leg in range(self.sem.legs))

    def _slopes(self, points: list) -> tuple[float, float]:
        """:func:`_plane_slopes` of the supporting feet, remembered while they stay where they are.

        A planted foot does not move in the world, and the world hands back the very same position
        tuple for it tick after tick: the same tuples are the same plane.
        """
        last, slopes = self._slopes_for
        if len(points) == len(last) and all(map(is_, points, last)):
            return slopes
        slopes = _plane_slopes(points)
        self._slopes_for = (points, slopes)  # holds the tuples, so their ids are not reused meanwhile
        return slopes

    def _levelled_fronts(self, s: Sensors) -> tuple[float, ...]:
        """Body-frame x of each foot's swing target: the front of its stride, horizontally.

        The stride envelope is horizontal (gravity-levelled); with the body pitched, a body-frame
        front would land the foot ``height * sin(pitch)`` off it. Feet land at about the
        supporting feet's mean body-frame height. Remembered on all three inputs (pitch, roll
        and that height): a new stance under the same attitude gets new targets.
        """
        body = s.body
        pitch, roll = body.pitch, body.roll
        if abs(pitch) < 1e-9:
            return self._fronts
        phase = self.state.phase
        zs = [L.foot[2] for leg, L in enumerate(s.legs) if phase[leg] is Phase.SUPPORT]
        z = sum(zs) / len(zs) if zs else -self.geometry.stride
        key = (pitch, roll, z)
        known = self._fronts_for
        if known[0] == key:
            return known[1]
        cp, sp, cr, sr = math.cos(pitch), math.sin(pitch), math.cos(roll), math.sin(roll)
        fronts = tuple((f - sp * sr * h[1] - sp * cr * z) / cp for f, h in zip(self._fronts, self._homes))
        self._fronts_for = (key, fronts)
        return fronts

    def _swinging(self) -> tuple[int, ...]:
        """The free legs not bumped (the ones move_legs swings), per state."""
        state = self.state
        known = self._swinging_for
        if known[0] is not state:
            phase, bump = state.phase, state.bump
            known = self._swinging_for = (state, tuple(
                [leg for leg in range(self.sem.legs) if phase[leg] is Phase.FREE and not bump[leg]]))
        return known[1]

    def _unweave(self, s: Sensors) -> None:
        """A supporting leg at its limit: take one free-gait step (it moves the most limiting leg), then resume.

        Only the reach counts here (paper, section 3.2): a foot at the back of its stride ends
        strokes early until its gait steps it, which it does within one cycle.
        """
        if self._frame_walker:
            return  # its legs step by whole frames: the body moves only on one whole frame, never a lone leg
        blocked = self._limits(s)[0]
        for k in self.sem.raisers:
            m = self.state.mem[k]
            assert isinstance(m, RaiseMemory)
            if blocked and self.resume_gait is None and (m.pending_gait or m.gait) != FREE_GAIT:
                self.resume_gait = m.pending_gait or m.gait
                self.free_steps += 1
                self.apply(self._event(Event.set_gait, self.sem.node_ids[k], FREE_GAIT))
            elif self.resume_gait is not None and m.gait == FREE_GAIT and m.pending_gait is None \
                    and m.group and not blocked:
                self.apply(self._event(Event.set_gait, self.sem.node_ids[k], self.resume_gait))
                self.resume_gait = None

    def _choose(self, events: list[Event], s: Sensors) -> Event:
        """The free gait moves the most limiting leg: one that blocks the body (at its reach or at the
        back of its stride) first, then the one whose foot is furthest behind its hip."""
        if len(events) == 1:
            return events[0]
        blocked = self._blocked(s)

        def rank(e: Event) -> tuple:
            behind = min(s.legs[leg].foot[0] - self._homes[leg][0] for leg in e.group)
            return (not any(leg in blocked for leg in e.group), behind, e.group)
        return min(events, key=rank)

    # -- one control period -----------------------------------------------------------------------
    def tick(self) -> Sensors:
        """Advance the network and the world by one control period."""
        s = self.sensors
        self.events = []
        self.bumps_now = []
        was_moving = self._moving
        if self._pending and self.max_delay is not None:
            phase, lost = self.state.phase, self._lost
            for leg, L in enumerate(s.legs):
                if not L.contact and phase[leg] is Phase.SUPPORT:
                    lost[leg] = True
        for _ in range(64):  # discrete events settle within the tick
            if not (self._deliver_due() | self._percepts(s)):
                break
        self._unweave(s)
        ups, was_up, legs = self._ups, self._was_up, s.legs
        if ups != was_up:
            for leg, up in enumerate(ups):
                if up and not was_up[leg]:
                    self.lift_base[leg] = legs[leg].foot[2]  # lift from where the foot stands now
            self._was_up = ups
        if self._moving and not was_moving and not any(self.state.mem[k].moved for k in self.sem.movers):  # type: ignore[union-attr]
            self.move_start_x = s.body.position[0]
        # A planted foot nothing drives (contact_leg inhibited, free_leg not yet exhibited: a message in
        # flight) is held where it is, and then moved by posture with the others. Held after posture
        # instead, it would pin the plane the world fits the pose to, and a corner foot could be left
        # more than the lift threshold below its reference and let go (the tripod tipped so on rocks).
        for leg in self._idle:
            L = legs[leg]
            if L.contact:
                self.feet[leg][2] = L.foot[2]
        ctx = _Ctx(self, s, self.dt, self.feet, 0.0, [], None)
        for fn, k in self._plan:
            fn(ctx, k)
        self.body_speed = ctx.body_speed
        self.world.command(Command(list(map(tuple, self.feet)), ctx.body_speed, ctx.foot_speed, self._bump_forces))
        x0 = s.body.position[0]
        self.sensors = s = self.world.step(self.dt)
        self.time += self.dt
        commanded = ctx.body_speed > 0
        self._stalled = self._stalled + 1 if commanded and abs(s.body.position[0] - x0) < 1e-9 else 0
        self._monitor(s)
        return s

    def _monitor(self, s: Sensors) -> None:
        if self.state is self._monitored:
            return  # no event this tick: the invariants' verdicts cannot have changed
        self._monitored = state = self.state
        # The invariants are a pure function of the state: remembered by identity (the states a walk
        # revisits are mostly the memo's own objects), then by value, as in _successor.
        seen = self._verdicts_by_id.get(id(state))
        if seen is not None and seen[0] is state:
            now = seen[1]
        else:
            now = self._verdicts.get(state)
            if now is None:
                now = self.invariants.violations(state)
                if len(self._verdicts) >= STEP_MEMO:
                    self._verdicts.clear()
                self._verdicts[state] = now
            if len(self._verdicts_by_id) >= STEP_MEMO:
                self._verdicts_by_id.clear()
            self._verdicts_by_id[id(state)] = (state, now)
        if not now and not self._seen_violation:
            return
        for v in now:
            key = (v.name, v.text)
            if key in self._seen_violation:
                continue  # record each violation once per episode
            legs = tuple(int(val) for _name, val in v.bindings if isinstance(val, int))
            self.records.append(MonitorRecord(round(self.time, 3), v.name, v.text, legs, s.body.margin))
        self._seen_violation = {(v.name, v.text) for v in now}

    def violations(self) -> list[Violation]:
        return self.invariants.violations(self.state)


# -- continuous actions of the behavior kinds -----------------------------------------------------

@action("contact_leg")
def _contact(ctx: _Ctx, k: int) -> None:
    _contact_legs(ctx, (k,))


def _contact_legs(ctx: _Ctx, ks: tuple[int, ...]) -> None:
    """contact_leg's action for each of the nodes ``ks`` (each drives its own leg), in one call."""
    ex = ctx.ex
    legs, feet, ups, seek_z, stalls = ctx.sensors.legs, ctx.feet, ex._ups, ex._seek_z, ex._seek_stalls
    phase = ex.state.phase
    for k in ks:
        leg = ex._legs_of[k]
        if ups[leg]:
            seek_z[leg] = None
            stalls[leg] = 0
            continue  # free_leg drives this leg; contact_leg yields (they are exclusive, paper Fig. 3)
        L = legs[leg]
        if not L.contact:
            # Move down until contact is restored. A foot that did not descend over the last
            # SEEK_STALL_TICKS ticks (its height from the joint encoders and the body's pose) has been
            # stopped by the ground: it is held where it is rather than driven on into the ground,
            # which with a failed contact sensor would lift the body off its other feet. (One tick
            # is not enough: a physical leg may lag its reference by a tick.)
            step = ex.param(k, "seek_speed") * 4 * ctx.dt
            z = L.foot_world[2]
            last = seek_z[leg]
            foot = feet[leg]
            if last is _STOPPED:
                foot[2] = L.foot[2]  # until the contact sensor agrees, or the leg lifts
                continue
            stalled = last is not None and z > last - SEEK_STALL * step and not L.at_limit
            stalls[leg] = stalls[leg] + 1 if stalled else 0
            if stalls[leg] >= SEEK_STALL_TICKS:
                foot[2] = L.foot[2]
                seek_z[leg] = _STOPPED
            else:
                # From where the foot is: a reference left out of reach above it would not move it.
                foot[2] = min(foot[2], L.foot[2]) - step
                seek_z[leg] = z
            continue
        seek_z[leg] = None
        stalls[leg] = 0
        # Track where the planted foot really is, so posture increments act on a consistent stance
        # (a reference left below the surface would let the others' fit leave this foot hanging).
        foot = feet[leg]
        foot[2] = L.foot[2]
        if phase[leg] is Phase.SUPPORT:
            foot[0], foot[1] = L.foot[0], L.foot[1]


@action("free_leg")
def _free(ctx: _Ctx, k: int) -> None:
    ex = ctx.ex
    leg = ex._legs_of[k]
    if ex.state.bump[leg]:
        # The reflex: raise the leg until it is free, from where the foot is (it may have ridden
        # up a rock's side above its reference).
        L = ctx.sensors.legs[leg]
        ctx.feet[leg][2] = max(ctx.feet[leg][2], L.foot[2]) + RAISE_SPEED * ctx.dt
        if L.at_limit:  # out of reach upwards: draw the foot in towards the hip as it rises
            hip_x = ex._homes[leg][0]
            ctx.feet[leg][0] = L.foot[0] - math.copysign(RAISE_SPEED * ctx.dt, L.foot[0] - hip_x)
        ex.lift_base[leg] = ctx.feet[leg][2] - ex.param(k, "lift_height")
        return
    target = ex.lift_base[leg] + ex.param(k, "lift_height")
    ctx.feet[leg][2] = max(ctx.feet[leg][2], min(target, ctx.feet[leg][2] + RAISE_SPEED * 2 * ctx.dt))


@action("step_leg")
def _step(ctx: _Ctx, k: int) -> None:
    _step_legs(ctx, (k,))


def _step_legs(ctx: _Ctx, ks: tuple[int, ...]) -> None:
    """step_leg's action for each of the nodes ``ks``, in one call."""
    ex = ctx.ex
    phase, feet = ex.state.phase, ctx.feet
    for k in ks:
        leg = ex._legs_of[k]
        if phase[leg] is Phase.SUPPORT:
            feet[leg][0] -= ex.body_speed * ctx.dt  # stroke: the planted foot moves back as the body advances


@action("move_body")
def _move_body(ctx: _Ctx, k: int) -> None:
    ex = ctx.ex
    # A supporting foot at the back of the stride envelope must not be pushed further: the body
    # waits for the step that frees it. (At its reach the world itself refuses to move the body.)
    ctx.body_speed = 0.0 if ex._limits(ctx.sensors)[1] else ex.param(k, "body_speed")
    if ex._frame_walker:
        _translate_free_frame(ctx, ex.param(k, "body_speed"))


def _translate_free_frame(ctx: _Ctx, speed: float) -> None:
    """Dante II: the translation actuator moves the free frame forward relative to the body.

    The body (between the frames) advances on the supporting frame at ``speed`` while the free
    frame advances as fast again relative to the body, so the frames' relative translation grows
    at twice the body's pace and the free frame reaches the front of its stride as the
    supporting one reaches the back. A frame walker has no move_legs: nothing else moves it.
    """
    ex = ctx.ex
    swinging = ex._swinging()
    if not swinging:
        return
    fronts = ex._levelled_fronts(ctx.sensors)
    step = speed * ctx.dt
    for leg in swinging:
        foot = ctx.feet[leg]
        foot[0] = min(fronts[leg], foot[0] + step)


@action("move_legs")
def _move_legs(ctx: _Ctx, k: int) -> None:
    ex = ctx.ex
    swinging = ex._swinging()
    if not swinging:
        return
    fronts = ex._levelled_fronts(ctx.sensors)
    for leg in swinging:
        front = fronts[leg]
        step = ex.param(k, "swing_speed") * 3 * ctx.dt
        foot = ctx.feet[leg]
        x = foot[0]
        foot[0] = min(front, x + step) if x < front else max(front, x - step)
        y, home = foot[1], ex._homes[leg][1]  # back to the tread line
        foot[1] = min(home, y + step) if y < home else max(home, y - step)


def _planted(ctx: _Ctx) -> list[int]:
    """Supporting legs in contact, shared by roll, pitch and clearance within the tick."""
    planted = ctx.planted
    if planted is None:
        phase = ctx.ex.state.phase
        planted = ctx.planted = [leg for leg, L in enumerate(ctx.sensors.legs) if L.contact and phase[leg] is Phase.SUPPORT]
    return planted


@action("clearance")
def _clearance(ctx: _Ctx, k: int) -> None:
    planted = _planted(ctx)
    if len(planted) < 3:
        return
    legs = ctx.sensors.legs
    ext = sum([-legs[leg].foot[2] for leg in planted]) / len(planted)
    err = ctx.ex.param(k, "desired_clearance") - ext
    step = POSTURE_GAIN * ctx.dt * err
    for f in ctx.feet:  # every leg, supporting or not (paper, section 2.2)
        f[2] -= step


@action("pitch")
def _pitch(ctx: _Ctx, k: int) -> None:
    planted = _planted(ctx)
    if len(planted) < 3:
        return
    ex, s = ctx.ex, ctx.sensors
    # Terrain-relative pitch: fit a plane to the supporting feet (paper, section 2.2).
    legs = s.legs
    slope_x, _slope_y = ex._slopes([legs[leg].foot_world for leg in planted])
    err = s.body.pitch - (-math.atan(slope_x) + ex.param(k, "desired_pitch"))
    step = _rate_limited(POSTURE_GAIN * ctx.dt * err, ex._reach_x)
    for f in ctx.feet:
        f[2] -= step * f[0]


@action("roll")
def _roll(ctx: _Ctx, k: int) -> None:
    planted = _planted(ctx)
    if len(planted) < 3:
        return
    ex = ctx.ex
    err = ctx.sensors.body.roll - ex.param(k, "desired_roll")  # roll is levelled against gravity
    step = _rate_limited(POSTURE_GAIN * ctx.dt * err, ex._reach_y)
    for f in ctx.feet:
        f[2] += step * f[1]


def _rate_limited(step: float, arm: float) -> float:
    """A tilt increment (rad) limited so no foot ``arm`` metres out moves more than POSTURE_MAX_STEP.

    A larger rise of a planted foot's reference within one tick is a lift to the world (and to a
    real leg), not a posture change.
    """
    bound = POSTURE_MAX_STEP / arm
    return bound if step > bound else -bound if step < -bound else step


def _plane_slopes(points) -> tuple[float, float]:
    """Least-squares slopes (dz/dx, dz/dy) of the plane through ``points``."""
    n = len(points)
    mx = my = mz = 0.0
    for x, y, z in points:
        mx += x
        my += y
        mz += z
    mx, my, mz = mx / n, my / n, mz / n
    sxx = syy = sxy = sxz = syz = 0.0
    for x, y, z in points:
        dx, dy, dz = x - mx, y - my, z - mz
        sxx += dx * dx
        syy += dy * dy
        sxy += dx * dy
        sxz += dx * dz
        syz += dy * dz
    det = sxx * syy - sxy * sxy
    if abs(det) < 1e-12:
        return (sxz / sxx if sxx > 1e-12 else 0.0), 0.0
    return (sxz * syy - syz * sxy) / det, (syz * sxx - sxz * sxy) / det


_BATCHED: dict[Action, Callable[[_Ctx, tuple[int, ...]], None]] = {_contact: _contact_legs, _step: _step_legs}
"""Per-leg actions with a form that runs several nodes in one call (the executor's plan uses it)."""
