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
from hexnet.semantics import Event, EventKind, Mode, Percept, Semantics
from hexnet.spec.model import LinkKind
from hexnet.vocabulary import FREE_GAIT, Phase
from verify.counterexample import Counterexample, build
from verify.liveness import fair_lasso
from verify.model import Environment, Model
from verify.search import Allowance, Budget, BudgetSpent, Exploration, explore

__all__ = ["Options", "PropertyResult", "Verdict", "check", "overall", "plan", "property_names", "selected_gaits",
           "start_gait",
           "BUILTIN_PROPERTIES"]

BUILTIN_PROPERTIES = {
    "no-deadlock": "some step of the network or the robot (not only a bump or slip) is always possible",
    "bounded-fifo": "no send ever finds its link's FIFO full (messages.capacity suffices)",
    "bump-response": "after a bump, move_body is inhibited within messages.response_bound network steps",
    "every-leg-recovers": "every leg is recovered infinitely often (liveness, under the stated fairness)",
    "gait-cycles": "started in a declared gait, raise_legs lifts its groups in the gait's cyclic order, whatever the "
                   "environment and the message timing (they may delay a group, never reorder it), and every group "
                   "comes round",
    "gait-switching": "switching among the searched gaits at any step where raise_legs may switch keeps every "
                      "safety property, with the full environment",
}

FAIRNESS = ("weak fairness: a delivery, percept or step the network or the world keeps enabled is eventually taken",
            "strong fairness of raise_legs' choice: a leg it may lift infinitely often is lifted infinitely often "
            "(the runtime's progress rule: the free gait lifts the most limiting leg, and a leg passed over falls "
            "further behind with every step)",
            "strong fairness of the world's movements: a lift, touchdown or stroke the robot is asked for "
            "infinitely often happens",
            "the environment bumps or slips feet only finitely often: liveness is about what follows the last "
            "disturbance")


@dataclass(frozen=True)
class Options:
    mode: Mode = Mode.ASYNC
    properties: tuple[str, ...] = ()  # empty: all
    budget: Budget = Budget()
    environment: Environment = Environment()
    max_delay: int | None | str = "spec"
    first_violation: bool = False  # stop the search at the first violation found (still a shortest one)
    reduce: bool = True  # slicing, merged slip/crumble, late gait choice and symmetry; False: compare without
    gaits: tuple[str, ...] = ()  # the gaits searched, each from its start; empty: every declared gait and free


@dataclass(frozen=True)
class PropertyResult:
    name: str
    holds: bool | None  # None: not decided (budget)
    doc: str
    counterexample: Counterexample | None = None
    gaits: dict[str, bool | None] = field(default_factory=dict)  # the verdict in each gait's search
    gait: str | None = None  # the gait whose search found the counterexample

    def to_json(self) -> dict:
        return {"name": self.name, "holds": self.holds, "doc": self.doc, "gaits": dict(self.gaits),
                "counterexample_gait": self.gait,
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


_AFTER_SEARCH = ("every-leg-recovers", "gait-cycles", "gait-switching")


def selected_gaits(graph: NetGraph, requested: Sequence[str] = ()) -> tuple[str | None, ...]:
    """The gaits a check searches, each from its start: ``requested`` (checked against the spec), or every
    declared gait and the free gait; ``(None,)`` for a network without raise_legs, where no gait applies."""
    known = [g.name for g in graph.gaits] + [FREE_GAIT]
    if not any(n.kind == "raise_legs" for n in graph.nodes):
        if requested:
            raise UsageError("--gait: this network has no raise_legs behavior, so there is no gait to choose")
        return (None,)
    if not requested:
        return tuple(known)
    for name in requested:
        if name not in known:
            hint = did_you_mean(name, known)
            raise UsageError(f"unknown gait {name!r}" + (f" ({hint})" if hint else "")
                             + f"; this spec has: {', '.join(known)}")
    return tuple(dict.fromkeys(requested))


def start_gait(graph: NetGraph) -> tuple[str, ...]:
    """The spec's start gait alone (raise_legs' ``gait`` default, as ``Semantics.initial`` reads it), for a
    search started there only; ``()`` for a network without raise_legs (every gait is then the same search)."""
    raisers = [n for n in graph.nodes if n.kind == "raise_legs"]
    return (str(raisers[0].param("gait", FREE_GAIT)),) if raisers else ()


@dataclass
class _GaitRun:
    """One gait's search: its model, what it explored, and the properties it decided."""

    gait: str | None
    model: Model
    ex: Exploration
    results: dict[str, PropertyResult]


def plan(graph: NetGraph, options: Options) -> tuple[dict[str, str], list[str], tuple[str | None, ...], list[str]]:
    """What a check of ``graph`` under ``options`` covers, for either backend: every property known (name ->
    doc), the properties wanted (the gait properties dropped, with a note, where they cannot apply), the gaits
    searched (:func:`selected_gaits`) and the notes. Raises :class:`UsageError` for an unknown name."""
    known = property_names(graph)
    wanted = list(options.properties) or list(known)
    unknown = [p for p in wanted if p not in known]
    if unknown:
        hint = did_you_mean(unknown[0], known)
        raise UsageError(f"unknown property {unknown[0]!r}" + (f" ({hint})" if hint else "")
                         + f"; known: {', '.join(sorted(known))}")
    gaits = selected_gaits(graph, options.gaits)
    notes: list[str] = []
    if "gait-switching" in wanted and len(gaits) < 2:
        if options.properties and "gait-switching" in options.properties:
            raise UsageError("gait-switching needs at least two gaits to switch among (--gait selects "
                             f"{', '.join(g for g in gaits if g) or 'none'})")
        wanted.remove("gait-switching")
        notes.append("gait-switching not checked: " + ("this network has no raise_legs" if gaits == (None,)
                                                         else f"only the {gaits[0]} gait is searched"))
    declared = {g.name for g in graph.gaits}
    if "gait-cycles" in wanted and not declared & set(g for g in gaits if g):
        if options.properties and "gait-cycles" in options.properties:
            raise UsageError("gait-cycles needs a declared gait among the searched ones")
        wanted.remove("gait-cycles")
        notes.append("gait-cycles not checked: no declared gait is searched")
    return known, wanted, gaits, notes


def gaits_assumption(gaits: Sequence[str | None], switching: bool) -> list[str]:
    """The assumption naming the gaits searched (none for a network without raise_legs)."""
    if tuple(gaits) == (None,):
        return []
    return ["gaits searched, each from its start: " + ", ".join(str(g) for g in gaits) + (
        "; and switching among them at every step where raise_legs may switch (before it chooses its next "
        "group), started in the spec's gait" if switching else "")]


def _check(graph: NetGraph, options: Options) -> Verdict:
    allowance = Allowance(options.budget)
    known, wanted, gaits, notes = plan(graph, options)
    if options.mode is Mode.SYNC:  # a network whose messages never settle within a step has no start state:
        Semantics(graph, options.mode).initial(gaits[0], quiescent=True)  # said before any search starts
    # The gait-switching search is independent of the others: on a second core it runs alongside.
    switching = alongside(_gait_switching, graph, options, gaits) if "gait-switching" in wanted else None
    try:
        return _check_gaits(graph, options, allowance, known, wanted, gaits, notes, switching)
    except BaseException:
        if switching is not None:
            switching.cancel()  # a check that fails (or is interrupted) leaves no search running
        raise


def _check_gaits(graph: NetGraph, options: Options, allowance: Allowance, known: dict[str, str], wanted: list[str],
                 gaits: tuple[str | None, ...], notes: list[str], switching) -> Verdict:
    t0 = allowance.t0
    runs: list[_GaitRun] = []
    for gait in gaits:  # the budget bounds the whole check: each search gets what the ones before it left
        stored = sum(r.ex.states for r in runs)
        if runs and (options.budget.max_states is not None and stored >= options.budget.max_states
                     or runs[-1].ex.stopped_by in ("max-states", "max-memory", "timeout")):
            break
        left = options if options.budget.max_states is None else dataclasses.replace(
            options, budget=dataclasses.replace(options.budget, max_states=options.budget.max_states - stored))
        try:
            runs.append(_search_gait(graph, left, gait, wanted, known, allowance))
        except BudgetSpent as spent:
            if not runs:
                if switching is not None:
                    switching()  # under the same budget: it ends as soon
                return _unbuilt(graph, options, wanted, known, spent, time.perf_counter() - t0)
            notes.append(f"the budget ran out ({spent.reason}) while {spent.phase}, before the {gait} gait's search")
            break
        if options.first_violation and any(r.holds is False for r in runs[-1].results.values()):
            break  # --first-violation: the gaits not searched leave the other properties undecided
    skipped = [g for g in gaits if g not in {r.gait for r in runs}]
    if skipped:
        notes.append(f"the {', '.join(map(str, skipped))} gait(s) were not searched")
    results: list[PropertyResult] = []
    for name in wanted:
        if name == "gait-switching":
            if options.first_violation and any(r.holds is False for run in runs for r in run.results.values()):
                switching.cancel()  # --first-violation: one is found; the switching search is not waited for
                notes.append("--first-violation: the gait-switching search was stopped once a violation was found")
                results.append(PropertyResult(name, None, known[name]))
            else:
                results.append(dataclasses.replace(switching(), doc=known[name]))
            continue
        per = [(run.gait, run.results[name]) for run in runs if name in run.results]
        combined = _combine(name, known[name], per)
        if skipped and combined.holds:
            combined = dataclasses.replace(combined, holds=None)
        results.append(combined)
    verdict = overall(results)
    model = runs[0].model
    assumptions = list(model.environment.assumptions())
    assumptions.append("messages in flight may be overtaken by " + (
        "any number of world events (unbounded delay)" if model.max_delay is None else
        f"at most {model.max_delay} world events" if model.max_delay else
        "no world event: the network settles between world events, its deliveries in every order"))
    if "every-leg-recovers" in wanted:
        assumptions += list(FAIRNESS)
    assumptions += gaits_assumption(gaits, "gait-switching" in wanted)
    assumptions += notes
    flying = max(sum(len(r.model.initial().net.chans[e]) for e in r.model.relevant_edges) for r in runs)
    if flying:
        assumptions.append(f"the network never comes to rest before the robot moves: the search starts with "
                           f"{flying} messages still in flight after 10,000 deliveries")
    liveness = "every-leg-recovers" in wanted
    exs = [r.ex for r in runs]
    complete = all(ex.complete for ex in exs)
    first_open = next((r for r in runs if not r.ex.complete), None)
    per_gait = {str(r.gait): {"states": r.ex.states, "transitions": r.ex.transitions, "depth": r.ex.depth,
                              "complete": r.ex.complete, "verdict": overall(list(r.results.values())),
                              "properties": {k: v.holds for k, v in r.results.items()}} for r in runs}
    coverage = {"complete": complete, "stopped_by": first_open.ex.stopped_by if first_open else None,
                "frontier": sum(ex.frontier for ex in exs),
                "relevant_links": len(model.relevant_edges), "sliced_links": len(model.sliced_edges),
                "bytes_per_state": _bytes_per_state(max(exs, key=lambda ex: ex.states)), "reduced": options.reduce,
                "stored_bytes_per_state": round(sum(ex.stored_bytes for ex in exs) / sum(ex.states for ex in exs))
                if any(ex.states for ex in exs) else None,
                "symmetry": _symmetry_report(model, liveness), "gaits": per_gait}
    extra = {"gaits_searched": [g for g in gaits if g is not None],
             "assumed": {"max_delay": model.max_delay, "environment": model.environment.name(),
                         "fairness": "weak" if liveness else None}}
    stab = min((stability(r.model, r.ex, allowance) for r in runs),
               key=lambda st: math.inf if st["min_margin_m"] is None else st["min_margin_m"])
    return Verdict(verdict, results, sum(ex.states for ex in exs), sum(ex.transitions for ex in exs),
                   max(ex.depth for ex in exs), options.mode.value, model.max_delay, "native", assumptions, stab,
                   coverage, time.perf_counter() - t0, extra, sum(ex.seconds for ex in exs))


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


def _search_gait(graph: NetGraph, options: Options, gait: str | None, wanted: list[str],
                 known: dict[str, str], allowance: Allowance) -> _GaitRun:
    """Search ``graph`` started in ``gait`` (no switch) with the full environment; the properties it decides."""
    model = Model(graph, options.mode, environment=options.environment, max_delay=options.max_delay,
                  gait=gait, reduce=options.reduce, allowance=allowance)
    liveness = "every-leg-recovers" in wanted
    movers = model.sem.movers if "bump-response" in wanted else ()
    groups = model.sem.gait_groups.get(gait) if gait is not None else None
    order = "gait-cycles" in wanted and bool(groups)
    seen: set = set()
    budget = dataclasses.replace(allowance.for_search(), max_states=options.budget.max_states)  # what is left
    ex = explore(model, budget, keep_graph=liveness, response_movers=movers,
                 stop_on_finding=options.first_violation,
                 advance_check=_order_check(model, gait, groups, seen) if order else None)
    run = _GaitRun(gait, model, ex, {})
    # --first-violation stops the search at a finding: what it did not find is then not decided.
    done = ex.complete and not (options.first_violation and ex.findings)
    for name in wanted:
        if name in _AFTER_SEARCH:
            continue
        f = ex.findings.get(name)
        if f is not None:
            cex = build(model, _path(model, ex, f.state, f.event), name, f.text, f.detail)
            run.results[name] = PropertyResult(name, False, known[name], cex)
        else:
            run.results[name] = PropertyResult(name, True if done else None, known[name])
    if liveness:
        run.results["every-leg-recovers"] = _liveness(model, ex, known["every-leg-recovers"], allowance) if done else \
            PropertyResult("every-leg-recovers", None, known["every-leg-recovers"])
    if order:
        run.results["gait-cycles"] = _gait_order(model, ex, gait, groups, seen, known["gait-cycles"], done)
    return run


def _combine(name: str, doc: str, per: list[tuple[str | None, PropertyResult]]) -> PropertyResult:
    """One property over the gaits' searches: violated in any, else not decided in any, else holds. The
    counterexample is the shortest found (the first searched gait's among equals)."""
    holds = overall([r for _g, r in per])
    gaits = {str(g): r.holds for g, r in per} if per and per[0][0] is not None else {}
    bad = [(len(r.counterexample.steps), k, g, r) for k, (g, r) in enumerate(per) if r.counterexample is not None]
    if not bad:
        return PropertyResult(name, {"holds": True, "violated": False, "inconclusive": None}[holds], doc,
                              None, gaits)
    _n, _k, gait, r = min(bad, key=lambda b: b[:2])
    cex = dataclasses.replace(r.counterexample, gait=gait)
    return PropertyResult(name, False, doc, cex, gaits, gait)


def _order_check(model: Model, gait: str, groups, seen: set):
    """The advance rule of a declared gait: after each group comes the next in the gait's cyclic order."""
    sem = model.sem

    def check(net, ev):
        m = net.mem[sem.index[ev.node]]
        seen.add(tuple(ev.group))
        if m.group in groups:
            expected = groups[(groups.index(m.group) + 1) % len(groups)]
            if tuple(ev.group) != tuple(expected):
                return (f"in the {gait} gait group {list(expected)} follows {list(m.group)}",
                        f"{ev.node} lifted {list(ev.group)} instead")
        elif m.pending_gait is None:
            return (f"in the {gait} gait raise_legs lifts only the gait's groups",
                    f"{ev.node} lifted {list(ev.group)} after {list(m.group)}, which is not a group of the gait")
        return None
    return check


def _gait_order(model: Model, ex: Exploration, gait: str, groups, seen: set, doc: str,
                done: bool) -> PropertyResult:
    f = ex.findings.get("gait-cycles")
    if f is not None:
        cex = build(model, _path(model, ex, f.state, f.event), "gait-cycles", f.text, f.detail)
        return PropertyResult("gait-cycles", False, doc, cex)
    if not done:
        return PropertyResult("gait-cycles", None, doc)
    # The first group is lifted from the start, without an advance; the cycle closes with an advance to it.
    missing = [list(g) for g in groups if tuple(g) not in seen]
    if missing:
        detail = f"no reachable state of the {gait} gait advances to {missing[0]}: the cycle never closes"
        return PropertyResult("gait-cycles", False, doc, Counterexample("gait-cycles", detail, ()), {}, None)
    return PropertyResult("gait-cycles", True, doc)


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


def _gait_switching(graph: NetGraph, options: Options, gaits: Sequence[str]) -> PropertyResult:
    """Every safety property with raise_legs switched among ``gaits`` at any step, in the full environment."""
    allowance = Allowance(options.budget)  # started with the main search: its own count from (about) the same time
    try:
        model = Model(graph, options.mode, environment=options.environment, max_delay=options.max_delay,
                      gaits=list(gaits), reduce=options.reduce, allowance=allowance)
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
