"""The one definition of how a behavior network runs: a pure transition function.

The message rule (DESIGN section 3): a behavior is *active* when at least one
incoming exhibit link is enabled and no incoming inhibit link is. Each sender
enables a link while it is active and the link's ``when`` holds; a change is
sent as a message that travels the link's FIFO and updates the receiver's
register on delivery. Each behavior kind adds a small discrete logic (the
memories of ``raise_legs``, ``move_body`` and ``lower_legs``), and each leg has
a discrete phase driven by percepts from the world.

:class:`Semantics` is built once from a :class:`~hexnet.graph.NetGraph`; its
:meth:`~Semantics.enabled` lists the events possible in a state and
:meth:`~Semantics.step` returns the state after one. The model checker
enumerates the events; the runtime draws them from its world and a seeded RNG.
Nothing else in hexnet defines these rules.

>>> import hexnet
>>> from hexnet.semantics import Semantics
>>> sem = Semantics(hexnet.compile(hexnet.load("spec/hexapod.yaml")))   # doctest: +SKIP
>>> s = sem.initial()                                                      # doctest: +SKIP
>>> sem.active(s, "contact_leg[0]"), sem.active(s, "free_leg[2]")         # doctest: +SKIP
(True, False)
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, replace
from itertools import compress
from typing import Callable, Iterable, Sequence

from hexnet.errors import SemanticsError, SettleError, UsageError
from hexnet.expr import compile_condition
from hexnet.graph import OPERATOR, NetGraph
from hexnet.spec.model import REMEMBER_LAST, LinkKind
from hexnet.vocabulary import FREE_GAIT, KINDS, Phase

__all__ = ["Mode", "Percept", "EventKind", "Event", "Stage", "RaiseMemory", "MoveBodyMemory", "LowerMemory",
           "NetState", "Semantics", "is_active", "Phase"]


class Mode(enum.Enum):
    """How messages are delivered."""

    ASYNC = "async"
    """A send and its delivery are separate events; deliveries on different links interleave freely."""
    SYNC = "sync"
    """Every message sent is delivered within the same step, until the network is quiescent."""


class Percept(enum.Enum):
    """Discrete events the world reports about a leg or the body."""

    LIFT = "lift"
    """The foot leaves the ground (free_leg drives it, contact_leg does not): SUPPORT or LOWERING -> LIFTING."""
    CLEAR = "clear"
    """The lifting foot is clear of the terrain: LIFTING -> FREE."""
    DESCEND = "descend"
    """contact_leg drives the foot down (free_leg does not): FREE or LIFTING -> LOWERING."""
    TOUCHDOWN = "touchdown"
    """The lowering foot reaches ground and takes load: LOWERING -> SUPPORT."""
    SLIP = "slip"
    """A supporting foot slips and loses contact: SUPPORT -> LOWERING (contact_leg seeks ground again)."""
    CRUMBLE = "crumble"
    """A supporting foothold crumbles away: SUPPORT -> LOWERING."""
    BUMP = "bump"
    """A swinging foot meets terrain, vertically or horizontally."""
    UNBUMP = "unbump"
    """The bumped foot has risen clear of the obstacle."""
    STROKE_DONE = "stroke_done"
    """The body has completed its stroke (move_body's goal)."""


ENVIRONMENT = frozenset({Percept.SLIP, Percept.CRUMBLE, Percept.BUMP})
"""Percepts caused by the terrain rather than by the network's own commands."""


class EventKind(enum.Enum):
    DELIVER = "deliver"
    """The oldest message in flight on one link arrives."""
    PERCEPT = "percept"
    """The world reports a :class:`Percept`."""
    ADVANCE = "advance"
    """raise_legs, its placed group supporting again, chooses the next group to lift."""
    SET_GAIT = "set_gait"
    """The operator or a planner sets raise_legs' gait; it applies from the next group on."""
    OPERATOR = "operator"
    """The operator enables or disables its exhibit of a behavior."""


class Stage(enum.Enum):
    """raise_legs' step cycle: raise -> move -> lower -> (advance) raise."""

    RAISE = "raise"
    """The selected group is being lifted."""
    MOVE = "move"
    """The selected group is free; the body moves and the legs recover."""
    LOWER = "lower"
    """Signalled by lower_legs: raise_legs releases the group, which contact_leg places."""


@dataclass(frozen=True, slots=True)
class Event:
    """One input to the transition function."""

    kind: EventKind
    edge: int = -1
    percept: Percept | None = None
    leg: int = -1
    node: str | None = None
    group: tuple[int, ...] = ()
    gait: str | None = None
    value: bool = True

    @staticmethod
    def deliver(edge: int) -> Event:
        return Event(EventKind.DELIVER, edge=edge)

    @staticmethod
    def sense(percept: Percept, leg: int = -1, node: str | None = None) -> Event:
        return Event(EventKind.PERCEPT, percept=percept, leg=leg, node=node)

    @staticmethod
    def advance(node: str, group: Sequence[int]) -> Event:
        return Event(EventKind.ADVANCE, node=node, group=tuple(group))

    @staticmethod
    def set_gait(node: str, gait: str) -> Event:
        return Event(EventKind.SET_GAIT, node=node, gait=gait)

    @staticmethod
    def operator(node: str, value: bool) -> Event:
        return Event(EventKind.OPERATOR, node=node, value=value)

    def describe(self, graph: NetGraph | None = None) -> str:
        """A one-line, human-readable account of the event."""
        if self.kind is EventKind.DELIVER:
            if graph is None:
                return f"deliver link #{self.edge}"
            e = graph.edge(self.edge)
            return f"deliver {e.kind.value} {e.src} -> {e.dst}"
        if self.kind is EventKind.PERCEPT:
            where = f" leg {self.leg}" if self.leg >= 0 else (f" {self.node}" if self.node else "")
            return f"percept {self.percept.value}{where}"  # type: ignore[union-attr]
        if self.kind is EventKind.ADVANCE:
            return f"{self.node} advances to legs {list(self.group)}"
        if self.kind is EventKind.SET_GAIT:
            return f"{self.node} gait set to {self.gait}"
        return f"operator {'enables' if self.value else 'disables'} {self.node}"


@dataclass(frozen=True, slots=True)
class RaiseMemory:
    """raise_legs' state: the gait pattern, the group being recovered, and the group before it."""

    gait: str
    group: tuple[int, ...]
    stage: Stage = Stage.RAISE
    armed: bool = False  # lower_legs' signal has been seen disabled in the current MOVE stage
    previous: tuple[int, ...] = ()
    pending_gait: str | None = None


@dataclass(frozen=True, slots=True)
class MoveBodyMemory:
    moved: bool = False


@dataclass(frozen=True, slots=True)
class LowerMemory:
    lowering: tuple[int, ...] | None = None  # captured when lower_legs becomes active


Memory = RaiseMemory | MoveBodyMemory | LowerMemory | None


@dataclass(frozen=True, slots=True)
class NetState:
    """An immutable, hashable network state.

    ``regs[e]`` is the receiver's register of link ``e`` (its last delivered value);
    ``out[e]`` what the sender last sent; ``chans[e]`` the messages in flight, oldest first;
    ``phase`` and ``bump`` per leg; ``mem`` per node (``None`` for kinds without memory);
    ``coalesced`` whether any send ever found its FIFO full and cancelled an undelivered pulse.
    """

    regs: tuple[bool, ...]
    out: tuple[bool, ...]
    chans: tuple[tuple[bool, ...], ...]
    phase: tuple[Phase, ...]
    bump: tuple[bool, ...]
    mem: tuple[Memory, ...]
    coalesced: bool = False


class _Filling:
    """A :class:`NetState` being filled in: the same slots, without the frozen guard (see :func:`_net_state`)."""

    __slots__ = NetState.__slots__


def _net_state(regs: tuple[bool, ...], out: tuple[bool, ...], chans: tuple[tuple[bool, ...], ...],
               phase: tuple[Phase, ...], bump: tuple[bool, ...], mem: tuple, coalesced: bool = False) -> NetState:
    """``NetState(regs, out, chans, phase, bump, mem, coalesced)`` at a quarter of the cost, for the hot paths.

    The frozen dataclass's ``__init__`` stores each field through ``object.__setattr__``; here the fields are
    stored into an object of the same slot layout, which then becomes a NetState: the same value, equal and
    hashing alike, frozen from then on.
    """
    s = _Filling()
    s.regs, s.out, s.chans, s.phase, s.bump, s.mem, s.coalesced = regs, out, chans, phase, bump, mem, coalesced
    s.__class__ = NetState  # type: ignore[assignment]
    return s  # type: ignore[return-value]


def is_active(exhibits: Iterable[bool], inhibits: Iterable[bool]) -> bool:
    """The message rule: active iff at least one exhibit is enabled and no inhibit is.

    >>> is_active([True, False], [False]), is_active([True], [True]), is_active([], [])
    (True, False, False)
    """
    return any(exhibits) and not any(inhibits)


class _View:
    """What a sender's ``when`` conditions (and invariants) may observe."""

    __slots__ = ("sem", "s", "node", "acts")

    def __init__(self, sem: Semantics, state: NetState, node: int, acts: tuple[bool, ...] | None = None):
        self.sem, self.s, self.node, self.acts = sem, state, node, acts

    # global terms
    def free(self, i: int) -> bool:
        return self.s.phase[i] is not Phase.SUPPORT

    def contact(self, i: int) -> bool:
        return self.s.phase[i] is Phase.SUPPORT

    def bump(self, i: int) -> bool:
        return self.s.bump[i]

    # raise_legs
    def selected(self, i: int) -> bool:
        return i in self.s.mem[self.node].group  # type: ignore[union-attr]

    def raised(self) -> bool:
        group = self.s.mem[self.node].group  # type: ignore[union-attr]
        return bool(group) and all(self.s.phase[i] is Phase.FREE for i in group)

    def moving(self) -> bool:
        return self.s.mem[self.node].stage is Stage.MOVE  # type: ignore[union-attr]

    def placing(self) -> bool:
        return self.s.mem[self.node].stage is Stage.LOWER  # type: ignore[union-attr]

    # move_body
    def moved(self) -> bool:
        return self.s.mem[self.node].moved  # type: ignore[union-attr]

    # lower_legs
    def lowering(self, i: int) -> bool:
        low = self.s.mem[self.node].lowering  # type: ignore[union-attr]
        return low is not None and i in low

    def lowered(self) -> bool:
        low = self.s.mem[self.node].lowering  # type: ignore[union-attr]
        return low is not None and all(self.s.phase[i] is Phase.SUPPORT for i in low)


class _Seen:
    """The parts of a state a :class:`_View` reads (phases, bumps, memories), for a state not built yet."""

    __slots__ = ("phase", "bump", "mem")

    def __init__(self, phase: tuple[Phase, ...], bump: tuple[bool, ...], mem: tuple):
        self.phase, self.bump, self.mem = phase, bump, mem


_NULLARY = frozenset(t.name for k in KINDS.values() for t in k.terms if t.arity == 0)


class Semantics:
    """The transition system of one compiled network, in one delivery :class:`Mode`."""

    def __init__(self, graph: NetGraph, mode: Mode = Mode.ASYNC, capacity: int | None = None):
        self.graph = graph
        self.mode = mode
        self.capacity = capacity if capacity is not None else graph.spec.messages.capacity
        if self.capacity < 1:
            raise UsageError("message capacity must be at least 1")
        self.node_ids: tuple[str, ...] = tuple(n.id for n in graph.nodes)
        self.index = {nid: k for k, nid in enumerate(self.node_ids)}
        self.kinds = tuple(n.kind for n in graph.nodes)
        self.legs = graph.legs
        edges = graph.edges
        self.n_edges = len(edges)
        self.src = tuple(self.index[e.src] for e in edges)
        self.dst = tuple(self.index[e.dst] for e in edges)
        self.operator_edge = tuple(e.is_operator for e in edges)
        self.operator_edges = {e.dst: e.index for e in edges if e.is_operator}
        self.exhibits_in = tuple(tuple(e.index for e in graph.exhibitors(nid)) for nid in self.node_ids)
        self.inhibits_in = tuple(tuple(e.index for e in graph.inhibitors(nid)) for nid in self.node_ids)
        self._rule = tuple(zip(self.exhibits_in, self.inhibits_in))
        self.out_edges = tuple(tuple(e.index for e in graph.outgoing(nid) if not e.is_operator)
                               for nid in self.node_ids)
        self.signals_in = tuple(tuple(e.index for e in graph.exhibitors(nid) if not e.is_operator)
                                for nid in self.node_ids)
        self.conditions: tuple[Callable | None, ...] = tuple(
            compile_condition(e.when, _NULLARY) if e.when is not None else None for e in edges)
        self.up = tuple(tuple(self.index[n.id] for n in graph.behaviors_of_leg(leg) if n.kind == "free_leg")
                        for leg in range(self.legs))
        self.down = tuple(tuple(self.index[n.id] for n in graph.behaviors_of_leg(leg) if n.kind == "contact_leg")
                          for leg in range(self.legs))
        self.raisers = tuple(k for k, kind in enumerate(self.kinds) if kind == "raise_legs")
        self.movers = tuple(k for k, kind in enumerate(self.kinds) if kind == "move_body")
        self.lowerers = tuple(k for k, kind in enumerate(self.kinds) if kind == "lower_legs")
        self.gait_groups = {g.name: g.groups for g in graph.gaits}
        self.remembers_last = tuple(kind == "raise_legs" and graph.nodes[k].param(REMEMBER_LAST, True) is not False
                                    for k, kind in enumerate(self.kinds))
        """Per node: a raise_legs that keeps its memory of the group it just recovered (parameter
        ``remember_last``, default true) and so never chooses a leg of it next."""
        self._adjacent = tuple(graph.neighbours(leg) for leg in range(self.legs))
        self._acts_cache: dict[tuple[bool, ...], tuple[bool, ...]] = {}  # pure function of the registers
        self._acts_by_id: dict[int, tuple[tuple[bool, ...], tuple[bool, ...]]] = {}  # the same, by identity
        self.acts_cache_limit = 200_000
        """Entries kept in the activation cache before it is cleared (a search trades speed for memory)."""
        # Events are values: the ones enabled() offers are built once and shared.
        self._deliveries = tuple(Event.deliver(e) for e in range(self.n_edges))
        self._senses = tuple({p: Event.sense(p, leg) for p in Percept} for leg in range(self.legs))
        self._strokes = {k: Event.sense(Percept.STROKE_DONE, node=self.node_ids[k]) for k in self.movers}
        self._advances: dict[tuple[int, tuple[int, ...]], Event] = {}
        self._leg_percepts: dict[tuple, tuple[Percept, ...]] = {}  # (up, down, phase, bump) -> percepts

    # -- states ------------------------------------------------------------------------------
    def initial(self, gait: str | None = None, quiescent: bool = False) -> NetState:
        """All legs supporting, operator exhibits enabled, nothing else sent yet, then settled.

        ``gait`` overrides raise_legs' ``gait`` parameter for the first step. ``quiescent``
        starts from a network at rest instead: every message the initial configuration sends
        has been delivered (the robot has been standing a while), as a real start would be.
        """
        state = self._initial(gait)
        if quiescent and self.mode is Mode.ASYNC:
            for _ in range(10_000):
                pending = [e for e in range(self.n_edges) if state.chans[e]]
                if not pending:
                    break
                state = self.step(state, Event.deliver(pending[0]))
        return state

    def _initial(self, gait: str | None) -> NetState:
        if gait is not None and gait != FREE_GAIT and gait not in self.gait_groups:
            raise SemanticsError(f"unknown gait {gait!r}")
        mem: list[Memory] = []
        for node in self.graph.nodes:
            if node.kind == "raise_legs":
                gait_name = gait if gait is not None else str(node.param("gait", FREE_GAIT))
                mem.append(RaiseMemory(gait_name, ()))
            elif node.kind == "move_body":
                mem.append(MoveBodyMemory())
            elif node.kind == "lower_legs":
                mem.append(LowerMemory())
            else:
                mem.append(None)
        phase = tuple(Phase.SUPPORT for _ in range(self.legs))
        mem = [self._first_group(m, phase) if isinstance(m, RaiseMemory) else m for m in mem]
        state = NetState(regs=self.operator_edge, out=self.operator_edge, chans=((),) * self.n_edges,
                         phase=phase, bump=(False,) * self.legs, mem=tuple(mem))
        return self._settle(state)

    def _first_group(self, m: RaiseMemory, phase: tuple[Phase, ...]) -> RaiseMemory:
        groups = self.gait_groups.get(m.gait)
        if groups:
            return replace(m, group=groups[0])
        cands = self._free_candidates((), phase)
        return replace(m, group=cands[0] if cands else ())

    def activations(self, state: NetState) -> tuple[bool, ...]:
        """Whether each node (in ``graph.nodes`` order) is active in ``state``: the message rule, per node."""
        regs = state.regs
        hit = self._acts_by_id.get(id(regs))  # successors share their parent's registers: identity first
        if hit is not None and hit[0] is regs:
            return hit[1]
        cached = self._acts_cache.get(regs)
        if cached is not None:
            self._remember_acts(regs, cached)
            return cached
        if len(self._acts_cache) > self.acts_cache_limit:
            self._acts_cache.clear()
        out = []
        for ex, inh in self._rule:
            active = False
            for e in ex:
                if regs[e]:
                    active = True
                    break
            if active:
                for e in inh:
                    if regs[e]:
                        active = False
                        break
            out.append(active)
        acts = self._acts_cache[regs] = tuple(out)
        self._remember_acts(regs, acts)
        return acts

    def remember_activations(self, state: NetState, acts: tuple[bool, ...]) -> None:
        """Tell :meth:`activations` that ``state``'s are ``acts`` (as it computed them before: a caller that keeps
        states apart from the semantics' caches, like the checker's frontier, saves the recomputation)."""
        self._remember_acts(state.regs, acts)

    def _remember_acts(self, regs: tuple[bool, ...], acts: tuple[bool, ...]) -> None:
        if len(self._acts_by_id) > 1024:
            self._acts_by_id.clear()
        self._acts_by_id[id(regs)] = (regs, acts)  # keeps regs alive, so its id is not reused meanwhile

    def active(self, state: NetState, node_id: str) -> bool:
        k = self.index[node_id]
        return is_active((state.regs[e] for e in self.exhibits_in[k]), (state.regs[e] for e in self.inhibits_in[k]))

    def view(self, state: NetState, node_id: str | None = None) -> _View:
        """The observation a node's conditions see (global terms only when ``node_id`` is None)."""
        return _View(self, state, self.index[node_id] if node_id is not None else -1)

    def desired(self, state: NetState, acts: tuple[bool, ...] | None = None) -> tuple[bool, ...]:
        """What every sender wants each of its links to be: active and its condition holds."""
        acts = acts if acts is not None else self.activations(state)
        out = []
        views: dict[int, _View] = {}
        for e in range(self.n_edges):
            if self.operator_edge[e]:
                out.append(state.out[e])
                continue
            s = self.src[e]
            if not acts[s]:
                out.append(False)
                continue
            cond = self.conditions[e]
            if cond is None:
                out.append(True)
                continue
            v = views.get(s)
            if v is None:
                v = views[s] = _View(self, state, s, acts)
            out.append(bool(cond(v)))
        return tuple(out)

    # -- events ------------------------------------------------------------------------------
    def enabled(self, state: NetState, *, environment: bool = True, operator: bool = False,
                gaits: Sequence[str] = (), percepts: bool = True) -> tuple[Event, ...]:
        """Every event possible in ``state``, in a fixed order.

        ``environment`` includes slips, crumbling footholds and bumps; ``operator``
        includes operator toggles; ``gaits`` lists gaits the operator may switch to;
        ``percepts=False`` leaves every percept out (for a caller that would discard them).
        """
        if self.mode is Mode.ASYNC:
            events = list(compress(self._deliveries, state.chans))  # the links whose FIFO is not empty
        else:
            events = []
        acts = self.activations(state)
        if percepts:
            senses = self._senses
            for leg in range(self.legs):
                by_percept = senses[leg]
                for p in self.leg_percepts(state, acts, leg):
                    if environment or p not in ENVIRONMENT:
                        events.append(by_percept[p])
            for k in self.movers:
                if acts[k] and not state.mem[k].moved:  # type: ignore[union-attr]
                    events.append(self._strokes[k])
        for k in self.raisers:
            for group in self._advance_candidates(state, acts, k):
                ev = self._advances.get((k, group))
                if ev is None:
                    ev = self._advances[(k, group)] = Event.advance(self.node_ids[k], group)
                events.append(ev)
            for gait in gaits:
                events.append(Event.set_gait(self.node_ids[k], gait))
        if operator:
            for nid, e in sorted(self.operator_edges.items()):
                events.append(Event.operator(nid, not state.out[e]))
        return tuple(events)

    def leg_percepts(self, state: NetState, acts: tuple[bool, ...], leg: int) -> list[Percept]:
        """The percepts possible on ``leg`` in ``state`` (``acts``: its activations)."""
        up = False
        for k in self.up[leg]:
            if acts[k]:
                up = True
                break
        down = False
        for k in self.down[leg]:
            if acts[k]:
                down = True
                break
        key = (up, down, state.phase[leg], state.bump[leg])
        found = self._leg_percepts.get(key)
        if found is None:
            found = self._leg_percepts[key] = tuple(self._percepts_of(*key))
        return list(found)

    @staticmethod
    def _percepts_of(up: bool, down: bool, phase: Phase, bumped: bool) -> list[Percept]:
        """The percepts possible on a leg in ``phase`` that free_leg drives (``up``) and contact_leg does (``down``)."""
        out: list[Percept] = []
        if up and not down and phase in (Phase.SUPPORT, Phase.LOWERING):
            out.append(Percept.LIFT)
        if up and not down and phase is Phase.LIFTING:
            out.append(Percept.CLEAR)
        if down and not up and phase in (Phase.LIFTING, Phase.FREE):
            out.append(Percept.DESCEND)
        if down and not up and phase is Phase.LOWERING:
            out.append(Percept.TOUCHDOWN)
        if phase is Phase.SUPPORT and not up:
            out += [Percept.SLIP, Percept.CRUMBLE]
        if up and phase is Phase.FREE and not bumped:
            out.append(Percept.BUMP)
        if up and bumped:
            out.append(Percept.UNBUMP)
        return out

    def _advance_candidates(self, state: NetState, acts: tuple[bool, ...], k: int) -> list[tuple[int, ...]]:
        m = state.mem[k]
        assert isinstance(m, RaiseMemory)
        if not (acts[k] and m.stage is Stage.LOWER and all(state.phase[i] is Phase.SUPPORT for i in m.group)):
            return []
        gait = m.pending_gait or m.gait
        groups = self.gait_groups.get(gait)
        # The memory of the last legs moved (remember_last): no choice repeats a leg of the group just
        # recovered. Without it, raise_legs chooses as if it had recovered nothing.
        last = m.group if self.remembers_last[k] else ()
        if not groups:
            return self._free_candidates(last, state.phase)
        phase = state.phase
        if gait == m.gait and m.group in groups:
            nxt = groups[(groups.index(m.group) + 1) % len(groups)]
            if not set(nxt) & set(last):
                # A leg of the next group that slipped is still being placed: wait for it.
                return [nxt] if all(phase[i] is Phase.SUPPORT for i in nxt) else []
        for g in groups:  # a gait switch: the first group that does not repeat a leg
            if not set(g) & set(last):
                return [g] if all(phase[i] is Phase.SUPPORT for i in g) else []
        return self._free_candidates(last, phase)  # spontaneous free gait

    def _free_candidates(self, last: tuple[int, ...], phase: Sequence[Phase]) -> list[tuple[int, ...]]:
        """Free-gait choices: any single supporting leg not just recovered whose neighbours all support."""
        out = []
        for leg in range(self.legs):
            if leg in last or phase[leg] is not Phase.SUPPORT:
                continue
            if all(phase[j] is Phase.SUPPORT for j in self._adjacent[leg]):
                out.append((leg,))
        return out

    def step(self, state: NetState, event: Event) -> NetState:
        """The state after ``event``; raises :class:`SemanticsError` if it is not enabled."""
        kind = event.kind
        if kind is EventKind.DELIVER:
            e = event.edge
            if self.mode is not Mode.ASYNC or not (0 <= e < self.n_edges) or not state.chans[e]:
                raise SemanticsError(f"nothing to deliver on link #{e}")
            chans = list(state.chans)
            q = chans[e]
            head, chans[e] = q[0], q[1:]
            regs = state.regs
            if regs[e] != head:
                regs = list(regs)
                regs[e] = head
                regs = tuple(regs)
            return self._settle_delivery(state, regs, chans, e)
        if kind is EventKind.PERCEPT:
            return self._settle(self._percept(state, event))
        if kind is EventKind.ADVANCE:
            k = self._node(event.node)
            acts = self.activations(state)
            if event.group not in self._advance_candidates(state, acts, k):
                raise SemanticsError(f"{event.node} cannot advance to {list(event.group)} now")
            m = state.mem[k]
            assert isinstance(m, RaiseMemory)
            new = RaiseMemory(m.pending_gait or m.gait, event.group, Stage.RAISE, False, m.group, None)
            return self._settle(self._set_mem(state, k, new))
        if kind is EventKind.SET_GAIT:
            k = self._node(event.node)
            if event.gait != FREE_GAIT and event.gait not in self.gait_groups:
                raise SemanticsError(f"unknown gait {event.gait!r}")
            m = state.mem[k]
            assert isinstance(m, RaiseMemory)
            return self._settle(self._set_mem(state, k, replace(m, pending_gait=event.gait)))
        if kind is EventKind.OPERATOR:
            e = self.operator_edges.get(event.node or "")
            if e is None:
                raise SemanticsError(f"the operator does not exhibit {event.node!r}")
            if state.out[e] == event.value:
                raise SemanticsError(f"the operator already {'enables' if event.value else 'disables'} {event.node}")
            regs, out = list(state.regs), list(state.out)
            regs[e] = out[e] = event.value
            return self._settle(replace(state, regs=tuple(regs), out=tuple(out)))
        raise SemanticsError(f"unknown event {event!r}")  # pragma: no cover

    def _node(self, node_id: str | None) -> int:
        k = self.index.get(node_id or "")
        if k is None or self.kinds[k] != "raise_legs":
            raise SemanticsError(f"{node_id!r} is not a raise_legs behavior")
        return k

    def _set_mem(self, state: NetState, k: int, m: Memory) -> NetState:
        mem = list(state.mem)
        mem[k] = m
        return NetState(state.regs, state.out, state.chans, state.phase, state.bump, tuple(mem), state.coalesced)

    def _percept(self, state: NetState, event: Event) -> NetState:
        p = event.percept
        acts = self.activations(state)
        if p is Percept.STROKE_DONE:
            k = self.index.get(event.node or "")
            if k is None or k not in self.movers or not acts[k] or state.mem[k].moved:  # type: ignore[union-attr]
                raise SemanticsError(f"{event.node!r} is not moving the body")
            return self._set_mem(state, k, MoveBodyMemory(True))
        leg = event.leg
        if not (0 <= leg < self.legs) or p not in self.leg_percepts(state, acts, leg):
            raise SemanticsError(f"percept {p.value if p else p} is not possible on leg {leg} now")
        phase, bump = list(state.phase), list(state.bump)
        if p is Percept.LIFT:
            phase[leg] = Phase.LIFTING
        elif p is Percept.CLEAR:
            phase[leg] = Phase.FREE
        elif p is Percept.DESCEND or p in (Percept.SLIP, Percept.CRUMBLE):
            phase[leg] = Phase.LOWERING
        elif p is Percept.TOUCHDOWN:
            phase[leg] = Phase.SUPPORT
            bump[leg] = False
        elif p is Percept.BUMP:
            bump[leg] = True
        elif p is Percept.UNBUMP:
            bump[leg] = False
        return NetState(state.regs, state.out, state.chans, tuple(phase), tuple(bump), state.mem, state.coalesced)

    # -- settling: memories follow activations, senders send what changed --------------------
    def _normalize(self, state: NetState, acts: tuple[bool, ...]) -> NetState:
        return self._normalized(state, acts)[0]

    def _normalized(self, state: NetState, acts: tuple[bool, ...]) -> tuple[NetState, list[int]]:
        """``state`` with every memory following the activations, and the nodes whose memory changed."""
        mem, touched = self._normal_mem(state.mem, state.phase, state.regs, acts)
        if mem is state.mem:
            return state, touched
        return NetState(state.regs, state.out, state.chans, state.phase, state.bump, mem, state.coalesced), touched

    def _normal_mem(self, mem: tuple, phase: tuple[Phase, ...], regs: tuple[bool, ...],
                    acts: tuple[bool, ...]) -> tuple[tuple, list[int]]:
        """The memories following the activations (``mem`` itself if none moves), and the nodes whose memory
        changed: :meth:`_normalized` on the parts of a state it reads."""
        touched: list[int] = []
        new_mem: list | None = None
        for k in self.raisers:
            if not acts[k]:
                continue
            m = new = mem[k]
            assert isinstance(m, RaiseMemory)
            if new.stage is Stage.RAISE and new.group and all(phase[i] is Phase.FREE for i in new.group):
                new = replace(new, stage=Stage.MOVE)
            if new.stage is Stage.MOVE:
                # Only a signal raised while the body moves counts: one seen disabled in stage MOVE
                # and enabled again. A stale signal (a pulse still in flight from the previous
                # cycle, say a late bump inhibit restarting move_body) must not end this step.
                signalled = False
                for e in self.signals_in[k]:
                    if regs[e]:
                        signalled = True
                        break
                if not new.armed and not signalled:
                    new = replace(new, armed=True)
                if new.armed and signalled:
                    new = replace(new, stage=Stage.LOWER, armed=False)
            if new is not m:  # each rule above changes a field: a new memory differs from the old one
                if new_mem is None:
                    new_mem = list(mem)
                new_mem[k] = new
                touched.append(k)
        for k in self.movers:
            if not acts[k] and mem[k].moved:  # type: ignore[union-attr]
                if new_mem is None:
                    new_mem = list(mem)
                new_mem[k] = MoveBodyMemory(False)
                touched.append(k)
        for k in self.lowerers:
            low = mem[k].lowering  # type: ignore[union-attr]
            if acts[k] and low is None:
                if new_mem is None:
                    new_mem = list(mem)
                new_mem[k] = LowerMemory(tuple(i for i in range(self.legs) if phase[i] is not Phase.SUPPORT))
                touched.append(k)
            elif not acts[k] and low is not None:
                if new_mem is None:
                    new_mem = list(mem)
                new_mem[k] = LowerMemory(None)
                touched.append(k)
        return (mem if new_mem is None else tuple(new_mem)), touched

    def push(self, q: tuple[bool, ...], value: bool) -> tuple[tuple[bool, ...], bool]:
        """A link's FIFO ``q`` after sending ``value`` on it, and whether it was full.

        A full FIFO cancels its undelivered last message (the opposite of ``value``) instead of growing
        without bound: the receiver's eventual value is right; it misses one pulse, which is flagged.
        """
        if len(q) >= self.capacity:
            return q[:-1], True
        return q + (value,), False

    def _send(self, state: NetState, acts: tuple[bool, ...]) -> NetState:
        want = self.desired(state, acts)
        if want == state.out:
            return state
        chans = list(state.chans)
        coalesced = state.coalesced
        for e in range(self.n_edges):
            if want[e] != state.out[e]:
                chans[e], full = self.push(chans[e], want[e])
                coalesced = coalesced or full
        return NetState(state.regs, want, tuple(chans), state.phase, state.bump, state.mem, coalesced)

    def delivery_reads(self, e: int) -> frozenset[int]:
        """The links whose registers :meth:`delivery_wants` reads for a delivery on link ``e`` (besides the
        phases, bumps and memories): the inputs of ``e``'s receiver and of every behavior with a memory.

        A delivery changes only its receiver's activation; the memory rules read the activations of their
        own behaviors (and raise_legs its incoming signals); the senders that may want new values are the
        receiver and the behaviors whose memory changed, and their conditions read phases, bumps and
        memories only.
        """
        nodes = {self.dst[e], *self.raisers, *self.movers, *self.lowerers}
        return frozenset(x for k in nodes for x in self.exhibits_in[k] + self.inhibits_in[k])

    def delivery_wants(self, before: NetState, regs: tuple[bool, ...], e: int) -> tuple[tuple, list[tuple[int, bool]]]:
        """What delivering link ``e``'s head to ``before`` decides (``regs``: the registers after it): the memories
        after, and the value each sender that may want a change wants on each of its links, as (link, value).

        It reads ``regs`` only at :meth:`delivery_reads` (e) (the activations of ``e``'s receiver and of the
        behaviors with memories), and ``before``'s phases, bumps and memories: a function of those alone, which
        the checker may remember. The sends are then made by :meth:`_settle_delivery`.
        """
        old_regs = before.regs
        hit = self._acts_by_id.get(id(old_regs))  # activations(before), its common case inline
        acts = hit[1] if hit is not None and hit[0] is old_regs else self.activations(before)
        d = self.dst[e]
        changed = False
        if regs is not old_regs:
            ex, inh = self._rule[d]  # the message rule for d (_active_in), inline
            now = False
            for x in ex:
                if regs[x]:
                    now = True
                    break
            if now:
                for x in inh:
                    if regs[x]:
                        now = False
                        break
            if now != acts[d]:  # the one activation a delivery can change
                acts = acts[:d] + (now,) + acts[d + 1:]
                changed = True
            self._remember_acts(regs, acts)
        mem, senders = self._normal_mem(before.mem, before.phase, regs, acts)
        if changed and d not in senders:
            senders.append(d)
        wants: list[tuple[int, bool]] = []
        if not senders:
            return mem, wants
        conditions = self.conditions
        seen = None  # what conditions observe: phases and bumps as before the delivery, the new memories
        for k in senders:
            if not acts[k]:
                for x in self.out_edges[k]:
                    wants.append((x, False))
                continue
            v = None
            for x in self.out_edges[k]:
                cond = conditions[x]
                if cond is None:
                    want = True
                else:
                    if v is None:
                        if seen is None:
                            seen = before if mem is before.mem else _Seen(before.phase, before.bump, mem)
                        v = _View(self, seen, k, acts)  # type: ignore[arg-type]
                    want = bool(cond(v))
                wants.append((x, want))
        return mem, wants

    def _settle_delivery(self, before: NetState, regs: tuple[bool, ...], chans: list, e: int) -> NetState:
        """``_settle`` of ``before`` with link ``e``'s head delivered (async; ``regs`` and ``chans``, a list,
        after the delivery): :meth:`delivery_wants`, then each changed value sent. One state is built, the
        result."""
        mem, wants = self.delivery_wants(before, regs, e)
        out = before.out
        coalesced = before.coalesced
        new_out = None
        for x, want in wants:
            if want != out[x]:
                if new_out is None:
                    new_out = list(out)
                new_out[x] = want
                chans[x], full = self.push(chans[x], want)
                coalesced = coalesced or full
        if new_out is not None:
            out = tuple(new_out)
        return _net_state(regs, out, tuple(chans), before.phase, before.bump, mem, coalesced)

    def _settle(self, state: NetState) -> NetState:
        if self.mode is Mode.ASYNC:
            # Registers do not change without a delivery, so activations are fixed; no memory rule
            # reads another memory, so one normalisation and one round of sends reach the fixpoint.
            # (A delivery settles through _settle_delivery, which re-sends only what it can change.)
            acts = self.activations(state)
            return self._send(self._normalize(state, acts), acts)
        for _ in range(1000):
            acts = self.activations(state)
            before = state
            state = self._normalize(state, acts)
            state = self._send(state, acts)
            if self.mode is Mode.SYNC and any(state.chans):
                regs = list(state.regs)
                for e, q in enumerate(state.chans):
                    if q:
                        regs[e] = q[-1]
                state = replace(state, regs=tuple(regs), chans=((),) * self.n_edges)
            if state == before:
                return state
        raise SettleError("the network does not settle: its messages oscillate within one step")
