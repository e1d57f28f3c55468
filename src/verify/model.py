"""The finite transition system the checker explores, built on :mod:`hexnet.semantics`.

A model state is a :class:`~hexnet.semantics.NetState` plus, when delivery is
bounded (``max_delay``), the age of every message in flight. The model never
applies the message rule itself: it asks ``Semantics.enabled`` for the events
possible in a state, filters them by the environment's assumptions, and calls
``Semantics.step``. What it adds is bookkeeping that makes the search finite and
small, each piece sound for every property the checker evaluates:

* **Slicing.** Links into behaviors with no discrete effect (``step_leg``,
  ``move_legs``, posture) and exhibits into behaviors the operator already
  exhibits (the operator's exhibit dominates them while it is never withdrawn)
  can change nothing the properties observe: their registers and FIFOs are left
  out of the state.
* **One event for slip and crumble.** Both take a supporting foot off the ground
  (``SUPPORT -> LOWERING``); the model explores them as one event, ``slip``.
* **A compact key.** States are stored as a 16-byte digest (:meth:`Model.key`).
"""

from __future__ import annotations

import marshal
import operator
from dataclasses import dataclass, replace
from hashlib import blake2b
from typing import Iterable, Sequence

from hexnet.graph import NetGraph
from hexnet.invariants import Invariants, _refs
from hexnet.semantics import Event, EventKind, Mode, NetState, Percept, Semantics, Stage
from hexnet.spec.model import LinkKind
from hexnet.vocabulary import Phase

__all__ = ["Environment", "ModelState", "Model", "DISCRETE_KINDS"]

DISCRETE_KINDS = frozenset({"free_leg", "contact_leg", "raise_legs", "move_body", "lower_legs"})
"""Kinds whose activation has a discrete effect: they drive leg phases or keep a memory."""

_READS_SIGNALS = frozenset({"raise_legs"})
"""Kinds whose logic reads their incoming exhibit registers, not only their activation."""


@dataclass(frozen=True, slots=True)
class Environment:
    """Which environment events the checker explores, and the assumptions that bound them."""

    bumps: bool = True
    """A swinging foot may meet terrain at any time (vertical or horizontal bump)."""
    slips: bool = True
    """A supporting foot may slip or its foothold crumble."""
    guarded_slips: bool = True
    """Footholds are lost one at a time, and only under a leg whose neighbours all stand, none
    of them selected for lifting or exhibited free. Without it, a slip beside a leg already on its way up breaks
    adjacency whatever the network does."""

    def assumptions(self) -> list[str]:
        out = []
        if self.bumps:
            out.append("a swinging foot may bump terrain at any time")
        if self.slips:
            out.append("a supporting foot may slip or its foothold crumble at any time"
                       + (", one at a time, and only while its neighbours stand and none of them is selected or exhibited free"
                          if self.guarded_slips else ""))
        if not (self.bumps or self.slips):
            out.append("no environment events: the terrain never bumps or slips a foot")
        return out


@dataclass(frozen=True, slots=True)
class ModelState:
    """A network state and the ages of its relevant messages in flight (``()`` when delivery is unbounded)."""

    net: NetState
    ages: tuple[tuple[int, ...], ...] = ()


class Model:
    """The transition system of one compiled network for the checker.

    ``max_delay`` (world events a message may be overtaken by; ``None`` unbounded) defaults
    to the spec's ``messages.max_delay``. ``gaits`` lists gaits raise_legs may be switched to
    at any time (exploring gait switching).
    """

    def __init__(self, graph: NetGraph, mode: Mode = Mode.ASYNC, *, environment: Environment | None = None,
                 max_delay: int | None | str = "spec", gaits: Sequence[str] = (), gait: str | None = None):
        self.graph = graph
        self.mode = mode
        self.sem = Semantics(graph, mode)
        self.inv = Invariants(self.sem)
        self.environment = environment if environment is not None else Environment()
        self.max_delay: int | None = graph.spec.messages.max_delay if max_delay == "spec" else max_delay  # type: ignore[assignment]
        if mode is Mode.SYNC:
            self.max_delay = None
        self.gaits = tuple(gaits)
        self.start_gait = gait
        self.response_bound = graph.spec.messages.response_bound
        sem = self.sem
        self.relevant_nodes = self._relevant_nodes()
        operator_exhibited = {sem.dst[e] for e in range(sem.n_edges) if sem.operator_edge[e]}
        relevant = []
        for e in range(sem.n_edges):
            d = sem.dst[e]
            if d not in self.relevant_nodes:
                continue
            if (not sem.operator_edge[e] and graph.edge(e).kind is LinkKind.EXHIBIT and d in operator_exhibited
                    and sem.kinds[d] not in _READS_SIGNALS):
                continue
            relevant.append(e)
        self.relevant_edges: tuple[int, ...] = tuple(relevant)
        self._relevant_set = frozenset(relevant)
        self.sliced_edges = tuple(e for e in range(sem.n_edges) if e not in self._relevant_set)
        self._tracked = tuple(e for e in relevant if not sem.operator_edge[e])
        self._free_leg = tuple(tuple(k for k in sem.up[leg]) for leg in range(sem.legs))
        self._groups = self._all_groups()
        # With max_delay 0 no world event may overtake any message: ages are always 0, not kept.
        self._aging = self.max_delay is not None and self.max_delay > 0
        self._pick = _picker(self.relevant_edges)
        self._pick_sliced = _picker(self.sliced_edges)
        self._pick_tracked = _picker(self._tracked)
        self._memo: dict[object, int] = {}

    # -- structure ---------------------------------------------------------------------------
    def _relevant_nodes(self) -> frozenset[int]:
        sem = self.sem
        rel = {k for k, kind in enumerate(sem.kinds) if kind in DISCRETE_KINDS}
        for c in self.inv.compiled:  # behaviors an invariant observes
            for nid in _refs(c.text):
                if nid in sem.index:
                    rel.add(sem.index[nid])
        changed = True
        while changed:  # senders of relevant receivers are relevant
            changed = False
            for e in range(sem.n_edges):
                if not sem.operator_edge[e] and sem.dst[e] in rel and sem.src[e] not in rel:
                    rel.add(sem.src[e])
                    changed = True
        return frozenset(rel)

    def _all_groups(self) -> dict[tuple[int, ...], int]:
        groups: dict[tuple[int, ...], int] = {(): 0}
        for gs in self.sem.gait_groups.values():
            for g in gs:
                groups.setdefault(tuple(g), len(groups))
        for leg in range(self.sem.legs):
            groups.setdefault((leg,), len(groups))
        return groups

    # -- states and events -------------------------------------------------------------------
    def initial(self) -> ModelState:
        net = self.sem.initial(self.start_gait, quiescent=True)
        return self._project(ModelState(net, self._fresh_ages(net) if self._aging else ()))

    def _fresh_ages(self, net: NetState) -> tuple[tuple[int, ...], ...]:
        return tuple((0,) * len(net.chans[e]) for e in self._tracked)

    def events(self, state: ModelState) -> list[Event]:
        """The events the checker explores in ``state``, in a fixed order."""
        sem, env = self.sem, self.environment
        net = state.net
        out = []
        if self.max_delay == 0:
            aged_out = any(self._pick_tracked(net.chans))
        else:
            aged_out = self._aging and any(a and a[0] >= self.max_delay for a in state.ages)
        acts = None
        for ev in sem.enabled(net, environment=env.bumps or env.slips, gaits=self.gaits):
            if ev.kind is EventKind.DELIVER:
                if ev.edge in self._relevant_set:
                    out.append(ev)
                continue
            if ev.kind is EventKind.SET_GAIT:
                # A new gait only matters at the next advance, so choosing it once, while the
                # group is being placed, reaches every behaviour of choosing it at any time.
                m = net.mem[sem.index[ev.node]]  # type: ignore[index]
                if m.stage is not Stage.LOWER or m.pending_gait is not None or ev.gait == m.gait:
                    continue
            if ev.kind is EventKind.PERCEPT:
                p = ev.percept
                if p is Percept.CRUMBLE:
                    continue
                if aged_out:
                    continue  # a message must arrive before another world event overtakes it
                if p is Percept.SLIP:
                    if not env.slips:
                        continue
                    if env.guarded_slips:
                        if acts is None:
                            acts = sem.activations(net)
                        if not self._slip_allowed(net, acts, ev.leg):
                            continue
                if p is Percept.BUMP and not env.bumps:
                    continue
            out.append(ev)
        return out

    def _slip_allowed(self, net: NetState, acts: tuple[bool, ...], leg: int) -> bool:
        sem = self.sem
        selected = {i for k in sem.raisers for i in net.mem[k].group}  # type: ignore[union-attr]
        if any(p is not Phase.SUPPORT and i not in selected for i, p in enumerate(net.phase)):
            return False  # one lost foothold at a time: the last one is still being placed
        for j in sem._adjacent[leg]:
            if net.phase[j] is not Phase.SUPPORT:
                return False
            if any(acts[k] for k in self._free_leg[j]):
                return False
            for k in sem.raisers:
                if j in net.mem[k].group:  # type: ignore[union-attr]
                    return False
        return True

    def step(self, state: ModelState, event: Event) -> tuple[ModelState, list[int]]:
        """The successor of ``state`` by ``event`` and the relevant links whose FIFO overflowed."""
        net = state.net
        new = self.sem.step(net, event)
        overflow = []
        if new.coalesced:
            popped = event.edge if event.kind is EventKind.DELIVER else -1
            for e in self._tracked:
                if len(net.chans[e]) - (e == popped) >= self.sem.capacity and new.out[e] != net.out[e]:
                    overflow.append(e)
            new = replace(new, coalesced=False)
        ages = self._age(state, new, event) if self._aging else ()
        return self._project(ModelState(new, ages)), overflow

    def _age(self, state: ModelState, new: NetState, event: Event) -> tuple[tuple[int, ...], ...]:
        bump = 1 if event.kind is EventKind.PERCEPT else 0
        out = []
        for idx, e in enumerate(self._tracked):
            a = state.ages[idx]
            if event.kind is EventKind.DELIVER and event.edge == e:
                a = a[1:]
            n = len(new.chans[e])
            if bump:
                a = tuple(x + 1 for x in a)
            if n > len(a):
                a = a + (0,) * (n - len(a))
            elif n < len(a):
                a = a[:n]
            out.append(a)
        return tuple(out)

    def _project(self, state: ModelState) -> ModelState:
        net = state.net
        if not any(self._pick_sliced(net.chans)):
            return state
        chans = list(net.chans)
        for e in self.sliced_edges:
            chans[e] = ()
        return ModelState(replace(net, chans=tuple(chans)), state.ages)

    def successors(self, state: ModelState) -> Iterable[tuple[Event, ModelState, list[int]]]:
        for ev in self.events(state):
            nxt, overflow = self.step(state, ev)
            yield ev, nxt, overflow

    # -- compact key -------------------------------------------------------------------------
    def key(self, state: ModelState) -> bytes:
        """The state as a 16-byte BLAKE2b digest of its relevant part (hash compaction).

        Relevant registers, sends and FIFOs, phases, bumps, memories and ages; sliced links
        are left out. Two different states share a digest with probability about 2**-128
        per pair: for 10**9 states, below 10**-20.
        """
        net = state.net
        pick = self._pick
        memo = self._memo
        mem = memo.get(net.mem)
        if mem is None:
            mem = memo[net.mem] = len(memo)
        ph = memo.get(net.phase)
        if ph is None:
            ph = memo[net.phase] = len(memo)
        raw = marshal.dumps((pick(net.regs), pick(net.out), pick(net.chans), ph, net.bump, mem, state.ages))
        return blake2b(raw, digest_size=16).digest()


def _picker(items: tuple[int, ...]):
    if not items:
        return lambda seq: ()
    if len(items) == 1:
        only = items[0]
        return lambda seq: (seq[only],)
    return operator.itemgetter(*items)
