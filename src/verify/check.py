"""``check``: every property of one network, with verdicts, counterexamples and coverage."""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Sequence

from hexnet.errors import UsageError, did_you_mean
from hexnet.geometry import envelope_margin
from hexnet.graph import NetGraph
from hexnet.processes import alongside
from hexnet.semantics import Event, EventKind, Mode, Percept
from hexnet.spec.model import LinkKind
from hexnet.vocabulary import FREE_GAIT, Phase
from verify.counterexample import Counterexample, build
from verify.liveness import fair_lasso
from verify.model import Environment, Model
from verify.search import Allowance, Budget, BudgetSpent, Exploration, explore

__all__ = ["Options", "PropertyResult", "Verdict", "check", "overall", "property_names", "BUILTIN_PROPERTIES"]

BUILTIN_PROPERTIES = {
    "no-deadlock": "some step of the network or the robot (not only a bump or slip) is always possible",
    "bounded-fifo": "no send ever finds its link's FIFO full (messages.capacity suffices)",
    "bump-response": "after a bump, move_body is inhibited within messages.response_bound network steps",
    "every-leg-recovers": "every leg is recovered infinitely often (liveness, under the stated fairness)",
    "gait-cycles": "each declared gait is a reachable cycle of the network, every group in turn",
    "gait-switching": "switching from any gait to any other at any time keeps every safety property",
}

FAIRNESS = ("weak fairness: a delivery, percept or step the network or the world keeps enabled is eventually taken",
            "the environment bumps or slips a foot only finitely often between two steps of the gait")


@dataclass(frozen=True)
class Options:
    mode: Mode = Mode.ASYNC
    properties: tuple[str, ...] = ()  # empty: all
    budget: Budget = Budget()
    environment: Environment = Environment()
    max_delay: int | None | str = "spec"
    first_violation: bool = False  # stop the search at the first violation found (still a shortest one)
    reduce: bool = True  # slicing, merged slip/crumble, late gait choice and symmetry; False: compare without


@dataclass(frozen=True)
class PropertyResult:
    name: str
    holds: bool | None  # None: not decided (budget)
    doc: str
    counterexample: Counterexample | None = None

    def to_json(self) -> dict:
        return {"name": self.name, "holds": self.holds, "doc": self.doc,
                "counterexample": self.counterexample.to_json() if self.counterexample else None}


@dataclass
class Verdict:
    verdict: str  # "holds" | "violated" | "inconclusive"
    properties: list[PropertyResult]
    states: int
    transitions: int
    depth: int
    mode: str
    max_delay: int | None
    backend: str
    assumptions: list[str]
    stability: dict
    coverage: dict
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)
    search_seconds: float | None = None  # the main search alone (what --timeout bounds)

    @property
    def exit_code(self) -> int:
        return {"holds": 0, "violated": 1, "inconclusive": 3}[self.verdict]

    def to_json(self) -> dict:
        return {"verdict": self.verdict, "properties": [p.to_json() for p in self.properties],
                "states": self.states, "transitions": self.transitions, "depth": self.depth, "mode": self.mode,
                "max_delay": self.max_delay, "backend": self.backend, "assumptions": self.assumptions,
                "stability": self.stability, "coverage": self.coverage, **self.extra,
                "timing": {"seconds": round(self.seconds, 3),
                           **({} if self.search_seconds is None else {"search_s": round(self.search_seconds, 3)})}}


def property_names(graph: NetGraph) -> dict[str, str]:
    """Every property ``check`` knows for ``graph``: the invariants (spec's and built-in) and the built-ins."""
    from hexnet.invariants import Invariants
    from hexnet.semantics import Semantics

    model_invs = Invariants(Semantics(graph)).declared  # what a Model's would be, without building one
    out = {i.name: (i.doc or "") for i in model_invs}
    out.update(BUILTIN_PROPERTIES)
    return out


def _path(model: Model, ex: Exploration, state: int, extra: int = -1) -> list[Event]:
    chain = []
    i = state
    while ex.parent[i] >= 0:
        chain.append((ex.parent[i], ex.via[i]))
        i = ex.parent[i]
    chain.reverse()
    events: list[Event] = []
    s = model.initial()
    for _, n in chain:
        ev = model.events(s)[n]
        events.append(ev)
        s, _ = model.step(s, ev)
    if extra >= 0:
        events.append(model.events(s)[extra])
    return events


def check(graph: NetGraph, options: Options = Options()) -> Verdict:
    """Check ``graph``'s properties; safety and deadlock in one breadth-first search.

    The budget's time and memory cover the whole check: building the model (symmetry detection) and
    the reports after the search (liveness, gait cycles, stability) as well as the search itself.
    """
    import tracemalloc

    tracing = options.budget.max_memory is not None and not tracemalloc.is_tracing()
    if tracing:
        tracemalloc.start()
    try:
        return _check(graph, options)
    except MemoryError:
        pass  # leaving this block frees the frames the error held (the model, the search), so a
    finally:
        if tracing:
            tracemalloc.stop()
    raise MemoryError("the checker ran out of memory")  # fresh error can still be reported


def _check(graph: NetGraph, options: Options) -> Verdict:
    allowance = Allowance(options.budget)
    known = property_names(graph)
    wanted = list(options.properties) or list(known)
    unknown = [p for p in wanted if p not in known]
    if unknown:
        hint = did_you_mean(unknown[0], known)
        raise UsageError(f"unknown property {unknown[0]!r}" + (f" ({hint})" if hint else "")
                         + f"; known: {', '.join(sorted(known))}")
    t0 = allowance.t0
    # The gait-switching search is independent of the main one: on a second core it runs alongside.
    switching = alongside(_gait_switching, graph, options) if "gait-switching" in wanted else None
    try:
        model = Model(graph, options.mode, environment=options.environment, max_delay=options.max_delay,
                      reduce=options.reduce, allowance=allowance)
    except BudgetSpent as spent:
        if switching is not None:
            switching()  # under the same budget: it ends as soon
        return _unbuilt(graph, options, wanted, known, spent, time.perf_counter() - t0)
    liveness = "every-leg-recovers" in wanted
    movers = model.sem.movers if "bump-response" in wanted else ()
    ex = explore(model, allowance.for_search(), keep_graph=liveness, response_movers=movers,
                 stop_on_finding=options.first_violation)
    results: list[PropertyResult] = []
    decided_by_search = [p for p in wanted if p not in ("every-leg-recovers", "gait-cycles", "gait-switching")]
    for name in decided_by_search:
        f = ex.findings.get(name)
        if f is not None:
            cex = build(model, _path(model, ex, f.state, f.event), name, f.text, f.detail)
            results.append(PropertyResult(name, False, known[name], cex))
        else:
            results.append(PropertyResult(name, True if ex.complete else None, known[name]))
    extra: dict = {}
    if liveness:
        results.append(_liveness(model, ex, known["every-leg-recovers"], allowance))
    if "gait-cycles" in wanted:
        res, extra["gaits"] = _gait_cycles(graph, options, allowance)
        results.append(dataclasses.replace(res, doc=known["gait-cycles"]))
    if switching is not None:
        results.append(dataclasses.replace(switching(), doc=known["gait-switching"]))
    verdict = overall(results)
    assumptions = list(model.environment.assumptions())
    assumptions.append("messages in flight may be overtaken by " + (
        "any number of world events (unbounded delay)" if model.max_delay is None else
        f"at most {model.max_delay} world events" if model.max_delay else
        "no world event: the network settles between world events, its deliveries in every order"))
    if liveness:
        assumptions += list(FAIRNESS)
    start = model.initial().net
    flying = sum(len(start.chans[e]) for e in model.relevant_edges)
    if flying:
        assumptions.append(f"the network never comes to rest before the robot moves: the search starts with "
                           f"{flying} messages still in flight after 10,000 deliveries")
    coverage = {"complete": ex.complete, "stopped_by": ex.stopped_by, "frontier": ex.frontier,
                "relevant_links": len(model.relevant_edges), "sliced_links": len(model.sliced_edges),
                "bytes_per_state": _bytes_per_state(ex), "reduced": options.reduce,
                "stored_bytes_per_state": round(ex.stored_bytes / ex.states) if ex.states else None,
                "symmetry": _symmetry_report(model, liveness)}
    return Verdict(verdict, results, ex.states, ex.transitions, ex.depth, options.mode.value, model.max_delay,
                   "native", assumptions, stability(model, ex, allowance), coverage, time.perf_counter() - t0, extra,
                   ex.seconds)


def _unbuilt(graph: NetGraph, options: Options, wanted: list[str], known: dict[str, str], spent: BudgetSpent,
             seconds: float) -> Verdict:
    """The report of a check whose budget ran out before the search began: nothing decided, and where it stopped."""
    delay = graph.spec.messages.max_delay if options.max_delay == "spec" else options.max_delay
    results = [PropertyResult(name, None, known[name]) for name in wanted]
    coverage = {"complete": False, "stopped_by": spent.reason, "stopped_while": spent.phase, "frontier": 0,
                "reduced": options.reduce}
    return Verdict("inconclusive", results, 0, 0, 0, options.mode.value,
                   None if options.mode is Mode.SYNC else delay,  # type: ignore[arg-type]
                   "native", [], {}, coverage, seconds)


def overall(results: Sequence[PropertyResult]) -> str:
    """The verdict of a set of property results: violated beats not decided beats holds."""
    if any(r.holds is False for r in results):
        return "violated"
    if any(r.holds is None for r in results):
        return "inconclusive"
    return "holds"


def _symmetry_report(model: Model, liveness: bool) -> dict | None:
    """The verified automorphisms, and whether the search could use them (liveness cannot)."""
    if model.symmetry is None:
        return None
    return {**model.symmetry.to_json(), "used": bool(model.symmetry.group) and not liveness}


def _bytes_per_state(ex: Exploration) -> int | None:
    if not ex.peak_bytes or not ex.states:
        return None
    return int(ex.peak_bytes / ex.states)


def _liveness(model: Model, ex: Exploration, doc: str, allowance: Allowance | None = None) -> PropertyResult:
    if not ex.complete:
        return PropertyResult("every-leg-recovers", None, doc)
    for leg in range(model.sem.legs):
        if allowance is not None and allowance.spent():
            return PropertyResult("every-leg-recovers", None, doc)  # the budget ran out between two legs
        lasso = fair_lasso(ex, leg)
        if lasso is not None:
            stem, loop = lasso
            events = _path(model, ex, stem)
            if not loop:
                cex = build(model, events, "every-leg-recovers", f"leg {leg} is recovered infinitely often",
                            "the network is stuck here: nothing but a bump or a slip can happen")
                return PropertyResult("every-leg-recovers", False, doc, cex)
            loop_events = _events_along(model, ex, stem, loop)
            cex = build(model, events + loop_events, "every-leg-recovers",
                        f"leg {leg} is recovered infinitely often", f"a fair cycle never recovers leg {leg}",
                        loop_start=len(events) + 1)
            return PropertyResult("every-leg-recovers", False, doc, cex)
    return PropertyResult("every-leg-recovers", True, doc)


def _events_along(model: Model, ex: Exploration, start: int, loop: list[int]) -> list[Event]:
    """Events taking ``start`` through the states of ``loop`` (each a successor of the last)."""
    s = model.initial()
    for ev in _path(model, ex, start):
        s, _ = model.step(s, ev)
    events = []
    for target in loop:
        for ev in model.events(s):
            t, _ = model.step(s, ev)
            if _index_of(model, ex, t) == target:
                events.append(ev)
                s = t
                break
    return events


def _index_of(model: Model, ex: Exploration, state) -> int:
    return ex.index_of(model.key(state))  # type: ignore[attr-defined]


def _gait_cycles(graph: NetGraph, options: Options, allowance: Allowance | None = None) -> tuple[PropertyResult, dict]:
    """Start in each declared gait: every group must be advanced to, in the gait's order, forever."""
    report = {}
    for gait in graph.gaits:
        try:
            model = Model(graph, options.mode, environment=Environment(bumps=False, slips=False),
                          max_delay=options.max_delay, gait=gait.name, reduce=options.reduce, allowance=allowance)
        except BudgetSpent:
            report[gait.name] = {"cycle": None, "groups": []}
            return PropertyResult("gait-cycles", None, ""), report
        s = model.initial()
        order: list[tuple[int, ...]] = [s.net.mem[model.sem.raisers[0]].group] if model.sem.raisers else []
        # Follow one run, choosing the first possible event each time: a gait is a cycle if the
        # groups come round in order, each time.
        seen_cycle = False
        for n in range(20_000):
            if allowance is not None and n % 256 == 255 and allowance.spent():
                report[gait.name] = {"cycle": None, "groups": [list(g) for g in order[:len(gait.groups) + 1]]}
                return PropertyResult("gait-cycles", None, ""), report
            events = model.events(s)
            if not events:
                break
            adv = [e for e in events if e.kind is EventKind.ADVANCE]
            ev = adv[0] if adv else events[0]
            s, _ = model.step(s, ev)
            if ev.kind is EventKind.ADVANCE:
                order.append(ev.group)
                if len(order) > 2 * len(gait.groups):
                    seen_cycle = True
                    break
        expected = [gait.groups[k % len(gait.groups)] for k in range(len(order))]
        ok = seen_cycle and order == expected
        report[gait.name] = {"cycle": ok, "groups": [list(g) for g in order[:len(gait.groups) + 1]]}
        if not ok:
            return PropertyResult("gait-cycles", False, ""), report
    return PropertyResult("gait-cycles", True, ""), report


def _gait_switching(graph: NetGraph, options: Options) -> PropertyResult:
    allowance = Allowance(options.budget)  # started with the main search: its own count from (about) the same time
    names = [g.name for g in graph.gaits] + [FREE_GAIT]
    try:
        model = Model(graph, options.mode, environment=Environment(bumps=False, slips=False),
                      max_delay=options.max_delay, gaits=names, reduce=options.reduce, allowance=allowance)
    except BudgetSpent:
        return PropertyResult("gait-switching", None, "")
    ex = explore(model, allowance.for_search(), stop_on_finding=True)
    bad = [f for f in ex.findings.values() if f.prop != "bump-response"]
    if bad:
        f = bad[0]
        cex = build(model, _path(model, ex, f.state, f.event), "gait-switching", f"{f.prop}: {f.text}", f.detail)
        return PropertyResult("gait-switching", False, "", cex)
    return PropertyResult("gait-switching", True if ex.complete else None, "")


def stability(model: Model, ex: Exploration, allowance: Allowance | None = None) -> dict:
    """Minimum CoG margin over reachable support sets, and the largest stride adjacency alone keeps stable."""
    geo = model.inv.geometry
    out: dict = {"min_margin_m": None, "min_margin_support": None, "required_margin_m": geo.min_margin}
    if ex.min_margin is not None:
        m, state = ex.min_margin
        support = next(s for s, i in ex.supports.items() if i == state)
        out["min_margin_m"] = round(m, 6) if math.isfinite(m) else None
        out["min_margin_support"] = list(support)
        out["supports_reached"] = len(ex.supports)
    try:
        out["largest_stable_stride_m"] = largest_stable_stride(model, allowance=allowance)
    except _TooMany as why:
        out["largest_stable_stride_m"] = None
        out["largest_stable_stride_not_computed"] = str(why)
    out["stride_m"] = geo.stride
    return out


MAX_SUPPORT_SETS = 1 << 16
"""The most support sets :func:`largest_stable_stride` enumerates (a 64-leg ladder has ~10**12)."""


class _TooMany(Exception):
    pass


def _adjacency_supports(model: Model, limit: int | None = None, allowance: Allowance | None = None
                        ) -> list[tuple[int, ...]]:
    """Every support set the adjacency rule alone allows: the free legs pairwise non-adjacent.

    The free sets are the independent sets of the adjacency graph, built leg by leg: as many
    as there are (n + 1 for n mutually adjacent legs), not one try per subset of 2**n. More than
    ``limit`` of them, or the ``allowance`` spent, raise :class:`_TooMany` (with the reason).
    """
    legs = model.sem.legs
    adj = [frozenset(model.sem._adjacent[i]) for i in range(legs)]
    out = []

    def extend(start: int, free: frozenset[int]) -> None:
        out.append(tuple(i for i in range(legs) if i not in free))
        if limit is not None and len(out) > limit:
            raise _TooMany(f"the adjacency rule allows more than {limit:,} support sets")
        if allowance is not None and len(out) % 1024 == 0 and allowance.spent():
            raise _TooMany(f"stopped by {allowance.spent()} after {len(out):,} support sets")
        for i in range(start, legs):
            if not adj[i] & free:
                extend(i + 1, free | {i})

    extend(0, frozenset())
    return out


def largest_stable_stride(model: Model, resolution: float = 0.001, *, allowance: Allowance | None = None
                          ) -> float | None:
    """The largest stride for which every support set the adjacency rule allows keeps min_margin.

    Raises :class:`_TooMany` past :data:`MAX_SUPPORT_SETS` support sets or when ``allowance`` is spent.
    """
    geo = model.inv.geometry
    supports = _adjacency_supports(model, MAX_SUPPORT_SETS, allowance)

    def ok(stride: float) -> bool:
        if allowance is not None:
            reason = allowance.spent()
            if reason:
                raise _TooMany(f"stopped by {reason}")
        g = dataclasses.replace(geo, stride=stride)
        return all(envelope_margin(g, s)[0] >= geo.min_margin for s in supports)

    if not ok(0.0):
        return None
    lo, hi = 0.0, max(geo.stride * 4, geo.body_length * 2, 0.01)
    if ok(hi):
        return round(hi, 3)
    while hi - lo > resolution:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return round(lo, 3)
