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
from dataclasses import dataclass
from hashlib import blake2b
from typing import Iterable, Sequence

import numpy

from hexnet.environment import foothold_may_give_way
from hexnet.graph import NetGraph
from hexnet.invariants import Invariants, _refs
from hexnet.semantics import Event, EventKind, Mode, NetState, Percept, Semantics, Stage
from hexnet.spec.model import LinkKind
from hexnet.vocabulary import Phase

__all__ = ["Environment", "ModelState", "Model", "DISCRETE_KINDS", "digest"]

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

    def name(self) -> str:
        """A short name of this environment, as ``--environment`` spells it."""
        words = [w for w, on in (("bump", self.bumps), ("slip", self.slips)) if on]
        if self.slips and not self.guarded_slips:
            words.append("unguarded")
        return ",".join(words) or "none"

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
    at any time (exploring gait switching). ``allowance`` (:class:`verify.search.Allowance`): the check's
    time and memory, which the symmetry detection spends too (it raises ``BudgetSpent`` when they run out).
    """

    def __init__(self, graph: NetGraph, mode: Mode = Mode.ASYNC, *, environment: Environment | None = None,
                 max_delay: int | None | str = "spec", gaits: Sequence[str] = (), gait: str | None = None,
                 reduce: bool = True, symmetry: bool = True, allowance=None):
        self.graph = graph
        self.reduce = reduce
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
        self.relevant_nodes = self._relevant_nodes() if reduce else frozenset(range(len(sem.kinds)))
        operator_exhibited = {sem.dst[e] for e in range(sem.n_edges) if sem.operator_edge[e]}
        relevant = []
        for e in range(sem.n_edges):
            d = sem.dst[e]
            if d not in self.relevant_nodes:
                continue
            if (reduce and not sem.operator_edge[e] and graph.edge(e).kind is LinkKind.EXHIBIT
                    and d in operator_exhibited and sem.kinds[d] not in _READS_SIGNALS):
                continue
            relevant.append(e)
        self.relevant_edges: tuple[int, ...] = tuple(relevant)
        self._relevant_set = frozenset(relevant)
        self.sliced_edges = tuple(e for e in range(sem.n_edges) if e not in self._relevant_set)
        self._tracked = tuple(e for e in relevant if not sem.operator_edge[e])
        self._groups = self._all_groups()
        self._group_spelling = {frozenset(g): g for g in reversed(list(self._groups))}
        # With max_delay 0 no world event may overtake any message: ages are always 0, not kept.
        self._aging = self.max_delay is not None and self.max_delay > 0
        self._pick = _picker(self.relevant_edges)
        self._pick_sliced = _picker(self.sliced_edges)
        self._pick_tracked = _picker(self._tracked)
        self._memo: dict[object, int] = {}
        self._mems: list[tuple] = []
        self._verdicts: dict[tuple, list] = {}
        self._mem_by_id: dict[int, tuple[tuple, int]] = {}
        self._chan_code, self._chans = _chan_codes(sem.capacity)
        self._chan_byte = self._chan_code.__getitem__ if self._chan_code is not None else None
        self._delivery: dict[int, tuple] | None = None  # per relevant link, for deliver (built on first use)
        self._least_heads: dict[bytes, tuple] = {}  # a state's head -> which of its images can be least (orbit)
        self._supports: dict[bytes, tuple[int, ...]] = {}  # encoded phases -> the supporting legs
        n_rel = len(relevant)
        # where an encoding's parts end: phases and bumps; memories; registers; sent values (FIFOs follow)
        at = 2 * sem.legs + 4
        self._layout = (2 * sem.legs, at, at + n_rel, at + 2 * n_rel)
        n_edges = sem.n_edges
        where = {e: n_edges + idx for idx, e in enumerate(relevant)}
        # (all links' base values + the relevant ones decoded) -> every link's value, in one C call
        self._scatter = _picker(tuple(where.get(e, e) for e in range(n_edges)))
        self.sem.acts_cache_limit = 4096  # stored states, not cached activations, should own the memory
        self._base = self.initial().net  # sliced registers keep their initial values throughout
        self.symmetry = None
        self._gathers = None
        if reduce and symmetry:
            from verify.symmetry import automorphisms

            if allowance is not None:
                allowance.check("building the model")
            self.symmetry = automorphisms(self, allowance)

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
        # Percepts that would overtake a message in flight are not explored: they are not even asked for.
        for ev in sem.enabled(net, environment=env.bumps or env.slips, gaits=self.gaits, percepts=not aged_out):
            if ev.kind is EventKind.DELIVER:
                if ev.edge in self._relevant_set:
                    out.append(ev)
                continue
            if ev.kind is EventKind.SET_GAIT:
                # Only the next advance reads a pending gait, and no condition or invariant sees it:
                # choosing it when that advance could next be taken (the placed group stands, the
                # raiser is active) reaches every behaviour of choosing it at any earlier moment.
                k = sem.index[ev.node]  # type: ignore[index]
                m = net.mem[k]
                if not self.reduce:
                    if ev.gait == (m.pending_gait or m.gait):  # type: ignore[union-attr]
                        continue  # a no-op
                    out.append(ev)
                    continue
                if m.stage is not Stage.LOWER or m.pending_gait is not None or ev.gait == m.gait:
                    continue
                if acts is None:
                    acts = sem.activations(net)
                if not acts[k] or any(net.phase[i] is not Phase.SUPPORT for i in m.group):  # type: ignore[union-attr]
                    continue
            if ev.kind is EventKind.PERCEPT:
                p = ev.percept
                if p is Percept.CRUMBLE and self.reduce:
                    continue
                if aged_out:
                    continue  # a message must arrive before another world event overtakes it
                if p is Percept.SLIP or p is Percept.CRUMBLE:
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

    def violations(self, net: NetState, raw: bytes | None = None) -> list:
        """``Invariants.violations`` of ``net`` (encoded ``raw``, if given), remembered: invariants read only
        activations, phases, bumps and memories, which many states share (and an encoding's head spells)."""
        if raw is not None:
            key = (self.sem.activations(net), raw[:self._layout[1]])
        else:
            key = (self.sem.activations(net), net.phase, net.bump, self._mem_index(net.mem))
        found = self._verdicts.get(key)
        if found is None:
            if len(self._verdicts) > 100_000:
                self._verdicts.clear()
            found = self._verdicts[key] = self.inv.violations(net)
        return found

    def support(self, net: NetState, raw: bytes) -> tuple[int, ...]:
        """The legs supporting in ``net`` (encoded ``raw``), remembered by the encoded phases."""
        legs = raw[:self.sem.legs]
        found = self._supports.get(legs)
        if found is None:
            found = self._supports[legs] = tuple(k for k, p in enumerate(net.phase) if p is Phase.SUPPORT)
        return found

    def _slip_allowed(self, net: NetState, acts: tuple[bool, ...], leg: int) -> bool:
        return foothold_may_give_way(self.sem, net, acts, leg)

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
            new = NetState(new.regs, new.out, new.chans, new.phase, new.bump, new.mem, False)
        ages = self._age(state, new, event) if self._aging else ()
        return self._project(ModelState(new, ages)), overflow

    @property
    def plain(self) -> bool:
        """States are their networks (no ages) and FIFOs fit a byte: :meth:`successor` and :meth:`encode_after`
        apply."""
        return not self._aging and self._chan_code is not None

    def successor(self, net: NetState, event: Event) -> tuple[NetState, list[int]]:
        """:meth:`step` for a :attr:`plain` model, on networks: the successor without slicing's projection.

        Messages sent on sliced links stay in its FIFOs (never delivered: at most ``capacity`` of them, a send
        to a full one coalesces, and that flag is cleared here as in :meth:`step`), and their sent values stay
        as sent; nothing the search reads sees either (the encoding, events, activations, invariants, the
        relevant FIFOs and every relevant sender's wants leave them out). Cheaper: no projected copy and no
        :class:`ModelState`.
        """
        new = self.sem.step(net, event)
        if not new.coalesced:
            return new, []
        overflow = []
        popped = event.edge if event.kind is EventKind.DELIVER else -1
        for e in self._tracked:
            if len(net.chans[e]) - (e == popped) >= self.sem.capacity and new.out[e] != net.out[e]:
                overflow.append(e)
        return NetState(new.regs, new.out, new.chans, new.phase, new.bump, new.mem, False), overflow

    def encode_after(self, net: NetState, raw: bytes, new: NetState) -> bytes:
        """:meth:`encode` of ``new``, a successor of ``net`` (encoded ``raw``) in a :attr:`plain` model: the
        parts it shares with ``net`` (by identity: the semantics keeps what a step leaves alone) are copied
        from ``raw``."""
        legs2, at, n2, n3 = self._layout
        pick = self._pick
        if new.phase is net.phase and new.bump is net.bump:
            if new.mem is net.mem:
                head = raw[:at]
            else:
                head = raw[:legs2] + self._mem_index(new.mem).to_bytes(4, "little")
        else:
            head = (bytes(map(_PHASE_CODE.__getitem__, new.phase)) + bytes(new.bump)
                    + self._mem_index(new.mem).to_bytes(4, "little"))
        return b"".join((head, raw[at:n2] if new.regs is net.regs else bytes(pick(new.regs)),
                         raw[n2:n3] if new.out is net.out else bytes(pick(new.out)),
                         bytes(map(self._chan_byte, pick(new.chans)))))

    def deliver(self, net: NetState, raw: bytes, e: int) -> tuple[bytes, list[int]]:
        """The encoding of ``net`` (encoded ``raw``) after delivering relevant link ``e``'s head, and the
        relevant links whose FIFO overflowed: :meth:`successor` and :meth:`encode_after` for a :attr:`plain`
        model, without building the network.

        What a delivery decides (``Semantics.delivery_wants``: the memories after and what its senders want)
        is a function of the bytes it reads (the head, the phases, bumps and memories, and the registers of
        ``Semantics.delivery_reads``); most deliveries of a search meet bytes seen before, so the decision is
        remembered by them. Its sends are then applied to the encoding's bytes with ``Semantics.push``'s FIFO
        rule, tabulated over the one-byte FIFO codes.
        """
        tables = self._delivery
        if tables is None:
            tables = self._delivery = self._delivery_tables()
        pick, reg_at, chan_at, by_head = tables[e]
        code = raw[chan_at]
        head = self._chans[code][0]
        remembered = by_head[head]
        key = bytes(pick(raw))
        decision = remembered.get(key)
        if decision is None:
            regs = net.regs
            if regs[e] != head:
                regs = regs[:e] + (head,) + regs[e + 1:]
            mem, wants = self.sem.delivery_wants(net, regs, e)
            where = self._where
            decision = (None if mem is net.mem else self._mem_index(mem).to_bytes(4, "little"),
                        tuple((x, *where[x], want) for x, want in wants if x in where))
            decision = remembered[key] = self._decisions.setdefault(decision, decision)  # many keys, few decisions
        mem_bytes, sends = decision
        b = bytearray(raw)
        b[reg_at] = head
        b[chan_at] = self._pop_code[code]
        if mem_bytes is not None:
            b[self._layout[0]:self._layout[1]] = mem_bytes
        overflow = []
        push = self._push_code
        for x, out_at, q_at, want in sends:
            if b[out_at] != want:
                b[out_at] = want
                b[q_at], full = push[b[q_at]][want]
                if full:
                    overflow.append(x)
        if len(overflow) > 1:
            overflow.sort()  # as step lists them: in link order
        return bytes(b), overflow

    def _delivery_tables(self) -> dict[int, tuple]:
        """Per relevant link: the picker of the bytes a delivery on it reads (see :meth:`deliver`), its register's
        and FIFO's byte positions, and per head value the decisions remembered. Also the FIFO codes' tables."""
        sem = self.sem
        legs2, at, n2, n3 = self._layout
        position = {e: idx for idx, e in enumerate(self.relevant_edges)}
        self._where = {e: (n2 + idx, n3 + idx) for e, idx in position.items()}  # sent value's and FIFO's bytes
        self._decisions: dict[tuple, tuple] = {}
        code, chans = self._chan_code, self._chans
        self._pop_code = [code[q[1:]] if q else 0 for q in chans]
        self._push_code = [tuple((code[r], full) for r, full in (sem.push(q, False), sem.push(q, True)))
                           for q in chans]
        tables = {}
        for e, idx in position.items():
            reads = sorted(at + position[x] for x in sem.delivery_reads(e) if x in position and x != e)
            tables[e] = (_picker(tuple(range(at)) + tuple(reads)), at + idx, n3 + idx, ({}, {}))
        return tables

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
        return ModelState(NetState(net.regs, net.out, tuple(chans), net.phase, net.bump, net.mem, net.coalesced),
                          state.ages)

    def successors(self, state: ModelState) -> Iterable[tuple[Event, ModelState, list[int]]]:
        for ev in self.events(state):
            nxt, overflow = self.step(state, ev)
            yield ev, nxt, overflow

    # -- compact encoding --------------------------------------------------------------------
    def encode(self, state: ModelState) -> bytes:
        """The relevant part of ``state``, exactly, in a few bytes per link (see :meth:`decode`).

        One byte per relevant register, sent value and FIFO, one per leg for phase and bump,
        four for the memories (an index into a table of the memory tuples seen), and the ages.
        Sliced links are left out: their registers never change and what is sent on them is
        never observed.
        """
        net = state.net
        mem = self._mem_index(net.mem)
        head = bytes(map(_PHASE_CODE.__getitem__, net.phase)) + bytes(net.bump) + mem.to_bytes(4, "little")
        if self._chan_code is None:  # FIFOs too long for one byte each
            return head + marshal.dumps((self._pick(net.regs), self._pick(net.out), self._pick(net.chans),
                                         state.ages), 2)
        pick = self._pick
        raw = (head + bytes(pick(net.regs)) + bytes(pick(net.out))
               + bytes(map(self._chan_code.__getitem__, pick(net.chans))))
        if state.ages:  # each FIFO's ages, as many as it holds messages (at most max_delay <= 64)
            raw += bytes(a for ages in state.ages for a in ages)
        return raw

    def drop_caches(self) -> None:
        """Forget what activations and invariant verdicts remembered (all recomputable): after a search, so
        its report has the memory back. The table of memories stays: encodings index it."""
        self._mem_by_id.clear()
        self._verdicts.clear()
        self._delivery = None
        self._least_heads.clear()
        self._supports.clear()
        self.sem._acts_cache.clear()
        self.sem._acts_by_id.clear()

    def _mem_index(self, mem: tuple) -> int:
        """The number of a memory tuple in the table; by identity first (hashing memories is slow)."""
        hit = self._mem_by_id.get(id(mem))
        if hit is not None and hit[0] is mem:
            return hit[1]
        k = self._memo.get(mem)
        if k is None:
            k = self._memo[mem] = len(self._mems)
            self._mems.append(mem)
        if len(self._mem_by_id) > 50_000:
            self._mem_by_id.clear()
        self._mem_by_id[id(mem)] = (mem, k)
        return k

    def decode(self, raw: bytes) -> ModelState:
        """The state :meth:`encode` wrote ``raw`` for."""
        if self._chan_code is None or self._aging:
            return self._decode(raw)
        legs = self.sem.legs
        at = 2 * legs + 4
        n = len(self.relevant_edges)
        base, scatter, chan_of = self._base, self._scatter, self._chans.__getitem__
        # every link's value at once: the base values, the relevant ones replaced by the decoded bytes
        return ModelState(NetState(scatter(base.regs + tuple(map(_ONE, raw[at:at + n]))),
                                   scatter(base.out + tuple(map(_ONE, raw[at + n:at + 2 * n]))),
                                   scatter(base.chans + tuple(map(chan_of, raw[at + 2 * n:at + 3 * n]))),
                                   tuple(map(_PHASES.__getitem__, raw[:legs])), tuple(map(_ONE, raw[legs:2 * legs])),
                                   self._mems[int.from_bytes(raw[2 * legs:at], "little")]))

    def _decode(self, raw: bytes) -> ModelState:
        legs = self.sem.legs
        phase = tuple(_PHASES[c] for c in raw[:legs])
        bump = tuple(c == 1 for c in raw[legs:2 * legs])
        mem = self._mems[int.from_bytes(raw[2 * legs:2 * legs + 4], "little")]
        at = 2 * legs + 4
        regs, out, chans = list(self._base.regs), list(self._base.out), list(self._base.chans)
        if self._chan_code is None:
            r, o, c, ages = marshal.loads(raw[at:])
            for idx, e in enumerate(self.relevant_edges):
                regs[e], out[e], chans[e] = r[idx], o[idx], c[idx]
        else:
            n = len(self.relevant_edges)
            chan_of = self._chans
            for idx, e in enumerate(self.relevant_edges):
                regs[e] = raw[at + idx] == 1
                out[e] = raw[at + n + idx] == 1
                chans[e] = chan_of[raw[at + 2 * n + idx]]
            ages = ()
            if self._aging:
                at += 3 * n
                out_ages = []
                for e in self._tracked:
                    k = len(chans[e])
                    out_ages.append(tuple(raw[at:at + k]))
                    at += k
                ages = tuple(out_ages)
        return ModelState(NetState(tuple(regs), tuple(out), tuple(chans), phase, bump, mem), ages)

    def orbit(self, state: ModelState, raw: bytes) -> bytes:
        """The least encoding among ``state``'s images under the verified automorphisms (``raw``: its own)."""
        if self.symmetry is None or not self.symmetry.group:
            return raw
        if not self.image_gathers():  # ages or long FIFOs: map the state itself
            from verify.symmetry import apply

            return min(raw, *(self.encode(apply(self, a, state)) for a in self.symmetry.group))
        # Images are compared head first (phases, bumps, memories: the most significant bytes), and the head of
        # an image depends on the state's head alone: which images can be least is remembered per head.
        at = self._layout[1]
        head = raw[:at]
        least = self._least_heads.get(head)
        if least is None:
            if len(self._least_heads) > 200_000:
                self._least_heads.clear()
            least = self._least_heads[head] = self._least_images(head)
        own, image_head, take = least
        if take is None:
            return raw
        # The rest of every image with the least head, gathered in one call, side by side.
        rests = numpy.frombuffer(raw, numpy.uint8).take(take).tobytes()
        size = len(raw) - at
        best = raw[at:] if own else rests[:size]
        for j in range(0 if own else size, len(rests), size):
            rest = rests[j:j + size]
            if rest < best:
                best = rest
        return image_head + best

    def _least_images(self, head: bytes) -> tuple[bool, bytes, numpy.ndarray | None]:
        """For a state's head: whether its own is least among its images' heads, the least, and the positions
        of the bytes after the head of every other image whose head is the least (``None``: there is none)."""
        mem_id = head[2 * self.sem.legs:]
        least, rests = head, []
        for auto, gather_head, rest, mems in self._gathers:  # type: ignore[union-attr]
            image_mem = mems.get(mem_id)
            if image_mem is None:
                image_mem = mems[mem_id] = self._image_mem_id(auto, int.from_bytes(mem_id, "little")).to_bytes(
                    4, "little")
            image_head = bytes(gather_head(head)) + image_mem
            if image_head < least:
                least, rests = image_head, []
            if image_head == least:
                rests.append(rest)
        take = numpy.array([p for r in rests for p in r], dtype=numpy.intp) if rests else None
        return head == least, least, take

    def image_gathers(self) -> list:
        """Per automorphism, the byte permutation of its images (``[]``: images need the state), built once."""
        if self._gathers is None:
            self._gathers = self._image_gathers()
        return self._gathers

    def _image_gathers(self):
        """Per automorphism, the byte permutation that encodes a state's image around its memories' (``[]``: not a
        permutation): (automorphism, the gather of phases and bumps, the positions of the links' bytes, memory
        number -> image's 4 bytes)."""
        if self._aging or self._chan_code is None:
            return []
        legs, n = self.sem.legs, len(self.relevant_edges)
        position = {e: idx for idx, e in enumerate(self.relevant_edges)}
        out = []
        for auto in self.symmetry.group:  # type: ignore[union-attr]
            pre_leg = {t: i for i, t in enumerate(auto.legs)}
            pre_edge = {t: e for e, t in enumerate(auto.edges)}
            if any(pre_edge[f] not in position for f in self.relevant_edges):
                return []
            src = [pre_leg[t] for t in range(legs)] + [legs + pre_leg[t] for t in range(legs)]
            head = 2 * legs + 4
            blocks = [[head + block * n + position[pre_edge[f]] for f in self.relevant_edges] for block in range(3)]
            # phases and bumps (the memories' image is looked up); where the rest's bytes come from
            out.append((auto, _picker(tuple(src)), tuple(blocks[0] + blocks[1] + blocks[2]), {}))
        return out

    def _image_mem_id(self, auto, mem_id: int) -> int:
        from verify.symmetry import image_memories

        return self._mem_index(image_memories(self, auto, self._mems[mem_id]))

    def key(self, state: ModelState) -> bytes:
        """The state as a 16-byte BLAKE2b digest of :meth:`encode` (hash compaction).

        Two different states share a digest with probability about 2**-128 per pair: for
        10**9 states, below 10**-20.
        """
        return digest(self.encode(state))


def digest(raw: bytes) -> bytes:
    """The 16-byte BLAKE2b digest the search stores for an encoded state."""
    return blake2b(raw, digest_size=16).digest()


_PHASES = tuple(Phase)
_ONE = (1).__eq__  # a byte: 1 is True, 0 False
_PHASE_CODE = {p: k for k, p in enumerate(_PHASES)}


def _chan_codes(capacity: int) -> tuple[dict[tuple[bool, ...], int] | None, list[tuple[bool, ...]]]:
    """Every FIFO content of at most ``capacity`` messages, numbered: one byte while capacity <= 7."""
    if capacity > 7:
        return None, []
    chans: list[tuple[bool, ...]] = [()]
    for n in range(1, capacity + 1):
        chans += [tuple(bool(b >> (n - 1 - k) & 1) for k in range(n)) for b in range(1 << n)]
    return {c: k for k, c in enumerate(chans)}, chans


def _picker(items: tuple[int, ...]):
    if not items:
        return lambda seq: ()
    if len(items) == 1:
        only = items[0]
        return lambda seq: (seq[only],)
    return operator.itemgetter(*items)
