"""Breadth-first exploration of a :class:`~verify.model.Model`, within budgets.

Breadth-first, so the first violation found of each property has a shortest
path from the initial state. Each stored state costs a 16-byte key, one
parent index and one event index; the frontier is the only level kept as full
states (networks, or encodings where states carry message ages). Counterexamples
are rebuilt by replaying the parent chain's events.
"""

from __future__ import annotations

import gc
import sys
import time
import tracemalloc
from array import array
from dataclasses import dataclass, field
from typing import Callable

from hexnet.semantics import Event, EventKind, NetState, Percept
from verify.model import Model, ModelState, digest

__all__ = ["Budget", "Allowance", "BudgetSpent", "Finding", "Exploration", "explore"]


@dataclass(frozen=True, slots=True)
class Budget:
    """Limits of one search; ``None`` is unlimited."""

    max_states: int | None = None
    max_memory: int | None = None  # bytes of Python heap traced during the search
    timeout: float | None = None  # seconds
    max_depth: int | None = None


class BudgetSpent(Exception):
    """A budget ran out outside the search (building the model, say): ``reason`` and ``phase`` say which, where."""

    def __init__(self, reason: str, phase: str):
        super().__init__(f"{reason} while {phase}")
        self.reason, self.phase = reason, phase


class Allowance:
    """A :class:`Budget`'s time and memory over a whole check, from its start: what model building and the
    reports around the search spend, the search does not get (``for_search``). Memory is the Python heap
    traced since the check began (only when ``max_memory`` is set)."""

    def __init__(self, budget: Budget):
        self.budget = budget
        self.t0 = time.perf_counter()

    def spent(self) -> str | None:
        b = self.budget
        if b.timeout is not None and time.perf_counter() - self.t0 >= b.timeout:
            return "timeout"
        if b.max_memory is not None and tracemalloc.is_tracing() and tracemalloc.get_traced_memory()[0] >= b.max_memory:
            return "max-memory"
        return None

    def check(self, phase: str) -> None:
        """Raise :class:`BudgetSpent` if the time or the memory is spent."""
        reason = self.spent()
        if reason:
            raise BudgetSpent(reason, phase)

    def for_search(self) -> Budget:
        """The budget left for a search starting now."""
        b = self.budget
        if b.timeout is None:
            return b
        left = max(b.timeout - (time.perf_counter() - self.t0), 1e-6)
        return Budget(b.max_states, b.max_memory, left, b.max_depth)


@dataclass(frozen=True, slots=True)
class Finding:
    """The first state (shortest path) at which one property instance failed."""

    prop: str
    text: str
    state: int  # index of the violating state (or of the state whose transition violated)
    depth: int
    detail: str = ""
    event: int = -1  # for a violating transition: the index of its event in the state's event list


@dataclass
class Exploration:
    """What a search saw: counts, the first finding per property, and how it ended."""

    states: int = 0
    transitions: int = 0
    depth: int = 0
    frontier: int = 0
    complete: bool = True
    stopped_by: str | None = None
    findings: dict[str, Finding] = field(default_factory=dict)
    parent: array = field(default_factory=lambda: array("i"))
    via: array = field(default_factory=lambda: array("h"))
    edges: list[tuple[int, int, tuple]] | None = None  # (src, dst, event class) when kept
    enabled_classes: list[frozenset] | None = None
    min_margin: tuple[float, int] | None = None
    supports: dict[tuple[int, ...], int] = field(default_factory=dict)
    index: dict[bytes, int] | None = None  # state key -> index, when the graph is kept
    bump_response: int = 0
    peak_bytes: int = 0
    stored_bytes: int = 0
    seconds: float = 0.0


def _index_of(self: Exploration, key: bytes) -> int:
    assert self.index is not None
    return self.index[key]


Exploration.index_of = _index_of  # type: ignore[attr-defined]


def event_class(ev: Event) -> tuple:
    """A hashable identity of an event, the unit of fairness."""
    return (ev.kind.value, ev.edge, ev.percept.value if ev.percept else "", ev.leg, ev.node or "", ev.group,
            ev.gait or "")


def explore(model: Model, budget: Budget = Budget(), *, keep_graph: bool = False,
            response_movers: tuple[int, ...] = (), stop_on_finding: bool = False,
            advance_check: Callable[[NetState, Event], tuple[str, str] | None] | None = None) -> Exploration:
    """Explore every reachable state, checking safety, deadlock and FIFO bounds on the way.

    ``advance_check(net, event)``, if given, judges every raise_legs advance: a ``(text, detail)``
    is recorded as a finding of ``gait-cycles`` (the transition violating it, shortest first).
    """
    # The cyclic garbage collector is paused while searching: states, encodings and the frontier make
    # no cycles, but a full collection over them stalls the search for tens of ms, past a --timeout.
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _explore(model, budget, keep_graph, response_movers, stop_on_finding, advance_check)
    finally:
        if collecting:
            gc.enable()


def _explore(model: Model, budget: Budget, keep_graph: bool, response_movers: tuple[int, ...],
             stop_on_finding: bool, advance_check=None) -> Exploration:
    out = Exploration()
    inv = model.inv
    t0 = time.perf_counter()
    tracing = budget.max_memory is not None and not tracemalloc.is_tracing()  # a whole check may trace already
    if tracing:
        tracemalloc.start()
    elif budget.max_memory is not None:
        tracemalloc.reset_peak()  # peak_bytes: the search's peak (the model it started with included)
    s0 = model.initial()
    raw0 = model.encode(s0)
    # Liveness follows one leg, which a leg permutation moves: it needs the unreduced graph.
    symmetric = model.symmetry is not None and bool(model.symmetry.group) and not keep_graph
    orbit = model.orbit if symmetric else (lambda state, raw: raw)
    # With symmetry, a state's key (its least image) costs more than the state: an encoding met again (the
    # same state by another interleaving, at this depth or the next) is known not to be new without it.
    # Only encodings of the last two depths are kept, so this costs memory of the order of the frontier.
    met: set[bytes] | None = set() if symmetric else None
    met_before: set[bytes] = set()
    # A set of digests when only reachability matters; a digest -> index map when the graph is kept.
    index: dict[bytes, int] | None = {digest(raw0): 0} if keep_graph else None
    seen: set[bytes] | dict[bytes, int] = index if index is not None else {digest(orbit(s0, raw0))}
    out.parent.append(-1)
    out.via.append(-1)
    if keep_graph:
        out.edges, out.enabled_classes = [], []
    # No ages and one byte per FIFO (max_delay 0 or unbounded): a delivery's successor is its encoding, made
    # from the parent's (Model.deliver), and its network is built only if it is new; other successors are
    # stepped and encoded as networks, sharing the parent's encoded parts (Model.successor, Model.encode_after).
    # A frontier state keeps its network and activations, not decoded again. Otherwise a frontier state is its
    # encoding.
    plain = model.plain and (not symmetric or bool(model.image_gathers()))
    successor, encode_after, deliver = model.successor, model.encode_after, model.deliver
    DELIVER, ADVANCE = EventKind.DELIVER, EventKind.ADVANCE
    sem = model.sem
    frontier: list[tuple] = [(0, raw0, s0.net, sem.activations(s0.net)) if plain else (0, raw0, None, None)]
    _observe(model, out, 0, s0.net, 0, raw0)
    depth = 0
    # Time and memory are looked at every 16 expansions or transitions, not every 256 expansions: a
    # state of a wide network (40 legs: 40 successors, each new) can cost milliseconds and kilobytes.
    check_every = 16
    cap = budget.max_states
    counter = 0
    pos = 0
    nxt: list[tuple] = []  # where a stop (budget or MemoryError) finds the level being expanded
    try:
        while frontier:
            if budget.max_depth is not None and depth >= budget.max_depth:
                out.complete, out.stopped_by = False, "depth"
                out.frontier = len(frontier)  # the states at the depth limit, not expanded
                break
            nxt, pos = [], 0
            if met is not None:
                met_before, met = met, set()
            for pos, (i, raw, net, acts) in enumerate(frontier):
                if net is None:
                    s = model.decode(raw)
                else:
                    s = ModelState(net, ())
                    sem.remember_activations(net, acts)  # what every event and step below asks first
                counter += 1
                if counter >= check_every:
                    counter = 0
                    _stop_if_over(budget, out, t0, len(seen), len(frontier) - pos + len(nxt))
                events = model.events(s)
                if keep_graph:
                    out.enabled_classes.append(frozenset(event_class(ev) for ev in events))  # type: ignore[union-attr]
                if "no-deadlock" not in out.findings and not any(not _environmental(ev) for ev in events):
                    out.findings["no-deadlock"] = Finding(
                        "no-deadlock", "some step of the network or the robot is always possible", i, depth,
                        "nothing can happen but a bump or a slip: the network and the robot are stuck")
                net = s.net
                for n, ev in enumerate(events):
                    counter += 1
                    if counter >= check_every:
                        counter = 0
                        _stop_if_over(budget, out, t0, len(seen), len(frontier) - pos + len(nxt))
                    if plain and ev.kind is DELIVER:  # the encoding alone; the network only if it is new
                        traw, overflow = deliver(net, raw, ev.edge)
                        tnet = t = None
                    elif plain:  # the network alone, its encoding from the parent's where they share parts
                        tnet, overflow = successor(net, ev)
                        traw = encode_after(net, raw, tnet)
                        t = None
                    else:
                        t, overflow = model.step(s, ev)
                        tnet = t.net
                        traw = model.encode(t)
                    out.transitions += 1
                    if overflow and "bounded-fifo" not in out.findings:
                        e = overflow[0]
                        link = model.graph.edge(e)
                        out.findings["bounded-fifo"] = Finding(
                            "bounded-fifo", f"{link.src} -> {link.dst} never holds more than "
                            f"{model.sem.capacity} messages", i, depth, "a send found the link's FIFO full", n)
                    if advance_check is not None and ev.kind is ADVANCE and "gait-cycles" not in out.findings:
                        wrong = advance_check(net, ev)
                        if wrong is not None:
                            out.findings["gait-cycles"] = Finding("gait-cycles", wrong[0], i, depth, wrong[1], n)
                    if response_movers and ev.kind is EventKind.PERCEPT and ev.percept is Percept.BUMP:
                        _bump_response(model, out, response_movers, i, depth, n, ev,
                                       ModelState(tnet, ()) if plain else t)
                    if met is not None:
                        if traw in met or traw in met_before:
                            continue  # met before: its key is stored already
                        met.add(traw)
                    k = digest(orbit(t, traw))  # t is None only where orbit reads the encoding alone
                    if index is not None:
                        j = index.get(k, -1)
                        new = j < 0
                    else:
                        new = k not in seen
                    if new:
                        j = len(seen)
                        if index is not None:
                            index[k] = j
                        else:
                            seen.add(k)  # type: ignore[union-attr]
                        out.parent.append(i)
                        out.via.append(n)
                        if tnet is None:
                            tnet = successor(net, ev)[0]
                        nxt.append((j, traw, tnet, sem.activations(tnet)) if plain else (j, traw, None, None))
                        _observe(model, out, j, tnet, depth + 1, traw)
                        if cap is not None and j + 1 >= cap:
                            out.complete, out.stopped_by = False, "max-states"
                            out.frontier = len(frontier) - pos + len(nxt)
                            raise _Stop
                    if keep_graph:
                        out.edges.append((i, j, event_class(ev)))  # type: ignore[union-attr]
                if stop_on_finding and out.findings:
                    raise _Stop
            frontier = nxt
            if frontier:
                depth += 1
        out.frontier = 0 if out.complete else out.frontier
    except _Stop:
        pass
    except MemoryError:
        out.complete, out.stopped_by = False, "memory"
        out.frontier = len(frontier) - pos + len(nxt)  # as for a budget: the states left unexpanded
    # The search ends here: freeing its caches (tens of ms for large dicts) is not part of it.
    out.seconds = time.perf_counter() - t0
    met = met_before = None  # type: ignore[assignment]
    model.drop_caches()  # the report (stability, counterexamples) gets their memory back
    out.states = len(seen)
    out.index = index
    if seen:  # what the visited states cost: the table, one digest each, and the parent/event arrays
        one = next(iter(seen))
        out.stored_bytes = (sys.getsizeof(seen) + len(seen) * sys.getsizeof(one)
                            + len(out.parent) * out.parent.itemsize + len(out.via) * out.via.itemsize)
    out.depth = depth
    if budget.max_memory is not None:
        out.peak_bytes = tracemalloc.get_traced_memory()[1]
    if tracing:
        tracemalloc.stop()
    return out


def _environmental(ev: Event) -> bool:
    """Not a step of the network or the robot: a bump, a slip or an operator's gait switch."""
    if ev.kind is EventKind.SET_GAIT:
        return True
    return ev.kind is EventKind.PERCEPT and ev.percept in (Percept.BUMP, Percept.SLIP, Percept.CRUMBLE)


class _Stop(Exception):
    pass


def _stop_if_over(budget: Budget, out: Exploration, t0: float, states: int, frontier: int) -> None:
    """Raise :class:`_Stop` with the partial coverage recorded if a budget is spent (``frontier``: the
    states not yet fully expanded, the one being expanded included, and those found at the next depth)."""
    reason = _over_budget(budget, out, t0, states)
    if reason:
        out.complete, out.stopped_by, out.frontier = False, reason, frontier
        raise _Stop


def _over_budget(budget: Budget, out: Exploration, t0: float, states: int) -> str | None:
    if budget.max_states is not None and states >= budget.max_states:
        return "max-states"
    if budget.timeout is not None and time.perf_counter() - t0 >= budget.timeout:
        return "timeout"
    if budget.max_memory is not None and tracemalloc.get_traced_memory()[0] >= budget.max_memory:
        return "max-memory"
    return None


def _observe(model: Model, out: Exploration, i: int, net: NetState, depth: int, raw: bytes) -> None:
    for v in model.violations(net, raw):
        key = v.name
        if key not in out.findings:
            out.findings[key] = Finding(v.name, v.text, i, depth)
    support = model.support(net, raw)
    if support not in out.supports:
        out.supports[support] = i
        m = model.inv.margin(support)
        if out.min_margin is None or m < out.min_margin[0]:
            out.min_margin = (m, i)


def _bump_response(model: Model, out: Exploration, movers: tuple[int, ...], i: int, depth: int, n: int,
                   ev: Event, t: ModelState) -> None:
    """After a bump while the body moves, some schedule of at most k deliveries must stop move_body.

    k is the spec's ``messages.response_bound``; the deliveries are the network's own steps on
    the causal path from the bump (whatever else may interleave is not needed for it).
    """
    sem = model.sem
    if not any(sem.activations(t.net)[k] for k in movers):
        return
    bound = model.response_bound
    level = [t]
    for steps in range(1, bound + 1):
        nxt = []
        for s in level:
            for e in model.relevant_edges:
                if s.net.chans[e]:
                    u, _ = model.step(s, Event.deliver(e))
                    if not any(sem.activations(u.net)[k] for k in movers):
                        out.bump_response = max(out.bump_response, steps)
                        return
                    nxt.append(u)
        level = nxt
    if "bump-response" not in out.findings:
        out.findings["bump-response"] = Finding(
            "bump-response", f"after a bump on leg {ev.leg}, move_body is inhibited within {bound} network steps",
            i, depth, f"no schedule of {bound} deliveries stops move_body", n)
