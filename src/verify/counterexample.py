"""Counterexamples: the events from the initial state to a violation, located in the YAML.

A :class:`Counterexample` is built by replaying the parent chain of a search
(so it is exactly what the model does), prints as numbered events naming the
behaviors, legs and ``path:line:col`` of every link involved, saves to JSON and
loads back for :func:`replay`.

Beside the links that carried messages it lists **suspects** (:func:`suspects`): what is
*missing* from the path, which no message can show. A link whose ``when`` was false at the
decisive step, into a behavior the violation involves, and a per-leg link template that
never covers a leg the violation involves (lint W207).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field, replace
from typing import Sequence

from hexnet.compiler import leg_gaps
from hexnet.diagnostics import Span
from hexnet.errors import SemanticsError, UsageError
from hexnet.semantics import Event, EventKind, NetState, Percept
from hexnet.vocabulary import Phase
from verify.model import Model, ModelState

__all__ = ["Step", "Suspect", "Counterexample", "build", "suspects", "replay", "event_to_json", "event_from_json",
           "MAX_WHEN_SUSPECTS"]

_PHASE = {Phase.SUPPORT: "support", Phase.LIFTING: "lifting", Phase.FREE: "free", Phase.LOWERING: "lowering"}


@dataclass(frozen=True, slots=True)
class Step:
    """One event of a counterexample and what the network sent in answer."""

    number: int
    event: Event
    text: str
    at: str | None  # the YAML location of the delivered link, if a delivery
    sent: tuple[tuple[str, str], ...]  # (link, location) of each message the step sent
    phases: tuple[str, ...]
    active: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Suspect:
    """A link (or link template) that may be what is wrong, though it carried no message on the path.

    ``why`` is ``"when-false"`` (an expanded link whose ``when`` was false at the decisive step; ``src``
    and ``dst`` are its expanded ends) or ``"template-leaves-out-leg"`` (a per-leg template that never
    binds its variable to ``legs``; ``src`` and ``dst`` are the ends as written, ``free_leg[j]``).
    """

    why: str
    at: str  # the link's (template's) path:line:col
    src: str
    dst: str
    kind: str  # "inhibit" | "exhibit"
    reason: str
    expr: str  # the `when` or `for` text
    expr_at: str | None  # where that expression is written
    legs: tuple[int, ...]  # the legs of the violation it concerns
    would_prevent: bool | None = None  # when-false: enabling it at the decisive step would have prevented the
    # violation (the semantics' own step on that counterfactual state); None for a template (not evaluated)

    @property
    def link(self) -> str:
        return f"{self.src} -> {self.dst}"

    def format(self) -> str:
        return f"{self.kind} {self.src} -> {self.dst}  [{self.at}]: {self.reason}"

    def to_json(self) -> dict:
        return {"why": self.why, "at": self.at, "link": self.link, "src": self.src, "dst": self.dst,
                "kind": self.kind, "reason": self.reason, ("when" if self.why == "when-false" else "for"): self.expr,
                "expr_at": self.expr_at, "legs": list(self.legs), "would_prevent": self.would_prevent}


@dataclass(frozen=True)
class Counterexample:
    """A shortest path to a violation (a lasso, with ``loop_start``, for liveness)."""

    prop: str
    text: str
    steps: tuple[Step, ...]
    detail: str = ""
    loop_start: int | None = None
    locations: tuple[str, ...] = field(default=())
    gait: str | None = None  # the gait the search started in (None: the spec's, or no gait applies)
    suspects: tuple[Suspect, ...] = field(default=())

    def format(self) -> str:
        lines = [f"counterexample for {self.prop}: {self.text}" + (f" ({self.detail})" if self.detail else "")
                 + (f"; started in the {self.gait} gait" if self.gait else "")]
        if not self.steps:
            lines.append("  the initial state already violates it")
        for st in self.steps:
            if self.loop_start is not None and st.number == self.loop_start:
                lines.append("  -- the run repeats from here --")
            where = f"  [{st.at}]" if st.at else ""
            lines.append(f"  {st.number:3d}. {st.text}{where}")
            for link, loc in st.sent:
                lines.append(f"       sends {link}  [{loc}]")
        if self.locations:
            lines.append("  links involved:")
            lines += [f"    {loc}" for loc in self.locations]
        if self.suspects:
            lines.append("  suspects (what carried no message but may be what is wrong):")
            lines += [f"    {sp.format()}" for sp in self.suspects]
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {
            "property": self.prop, "text": self.text, "detail": self.detail, "loop_start": self.loop_start,
            "locations": list(self.locations), "gait": self.gait,
            "suspects": [sp.to_json() for sp in self.suspects],
            "events": [{"n": st.number, **event_to_json(st.event), "text": st.text, "at": st.at,
                        "sent": [{"link": link, "at": loc} for link, loc in st.sent],
                        "phases": list(st.phases), "active": list(st.active)} for st in self.steps],
        }


def _loc(span: Span) -> str:
    return str(span)


def event_to_json(ev: Event) -> dict:
    d: dict = {"kind": ev.kind.value}
    if ev.kind is EventKind.DELIVER:
        d["edge"] = ev.edge
    if ev.percept is not None:
        d["percept"] = ev.percept.value
    if ev.leg >= 0:
        d["leg"] = ev.leg
    if ev.node:
        d["node"] = ev.node
    if ev.kind is EventKind.ADVANCE:
        d["group"] = list(ev.group)
    if ev.gait:
        d["gait"] = ev.gait
    if ev.kind is EventKind.OPERATOR:
        d["value"] = ev.value
    return d


def event_from_json(d: dict) -> Event:
    try:
        kind = EventKind(d["kind"])
        return Event(kind, edge=int(d.get("edge", -1)),
                     percept=Percept(d["percept"]) if "percept" in d else None, leg=int(d.get("leg", -1)),
                     node=d.get("node"), group=tuple(int(x) for x in d.get("group", ())), gait=d.get("gait"),
                     value=bool(d.get("value", True)))
    except (KeyError, ValueError, TypeError) as exc:
        raise UsageError(f"not a counterexample event: {d!r} ({exc})") from None


def build(model: Model, path: Sequence[Event], prop: str, text: str, detail: str = "",
          loop_start: int | None = None) -> Counterexample:
    """Replay ``path`` from the initial state and describe every step."""
    graph = model.graph
    s = model.initial()
    steps = []
    locations: list[str] = []

    def note(loc: str) -> None:
        if loc not in locations:
            locations.append(loc)

    for n, ev in enumerate(path, 1):
        t, _ = model.step(s, ev)
        at = None
        if ev.kind is EventKind.DELIVER:
            at = _loc(graph.edge(ev.edge).span)
            note(at)
        sent = []
        for e in model.relevant_edges:
            if t.net.out[e] != s.net.out[e] and not model.sem.operator_edge[e]:
                link = graph.edge(e)
                word = "enable" if t.net.out[e] else "disable"
                sent.append((f"{word} {link.kind.value} {link.src} -> {link.dst}", _loc(link.span)))
                note(_loc(link.span))
        acts = model.sem.activations(t.net)
        active = tuple(nid for k, nid in enumerate(model.sem.node_ids) if acts[k] and k in model.relevant_nodes)
        steps.append(Step(n, ev, ev.describe(graph), at, tuple(sent), tuple(_PHASE[p] for p in t.net.phase),
                          active))
        before = s.net
        s = t
    last = path[-1] if path else None
    found = suspects(model, prop, text, before if path else s.net, last, s.net, len(path))
    return Counterexample(prop, text, tuple(steps), detail, loop_start, tuple(locations), suspects=found)


MAX_WHEN_SUSPECTS = 5
"""The most links whose ``when`` was false a counterexample lists (the most relevant first)."""


def _involved(model: Model, prop: str, text: str, final: NetState, last: Event | None) -> tuple[set[int], set[int]]:
    """The legs and the behaviors (node indices) a violation names.

    An invariant instance: the legs its loop variables are bound to and the behaviors it names
    (``active(free_leg[2])``), or for ``cog-in-support`` the legs off the ground; ``every-leg-recovers``
    and ``bump-response``: the leg in their text (and move_body); ``bounded-fifo``: the two ends of the
    link; ``gait-cycles``: raise_legs and the group it lifted; ``no-deadlock``: the legs off the ground
    and the behaviors of the step cycle (raise_legs, move_body, lower_legs). For ``gait-switching``:
    those of the safety property it reports.
    """
    sem = model.sem
    if prop == "gait-switching" and ": " in text:
        prop, text = text.split(": ", 1)
    legs: set[int] = set()
    nodes: set[int] = set()
    off = {i for i, p in enumerate(final.phase) if p is not Phase.SUPPORT}
    matched = [v for v in model.inv.violations(final) if v.name == prop]
    if matched:
        v = next((v for v in matched if v.text == text), matched[0])
        legs |= {x for _k, x in v.bindings if isinstance(x, int) and not isinstance(x, bool) and 0 <= x < sem.legs}
        nodes |= {sem.index[r] for r in re.findall(r"active\('([^']+)'\)", v.text) if r in sem.index}
        if not v.bindings and not nodes:
            legs |= off  # an invariant over the whole robot (cog-in-support): the legs off the ground
    elif prop in ("every-leg-recovers", "bump-response"):
        legs |= {int(x) for x in re.findall(r"\bleg (\d+)", text) if int(x) < sem.legs}
        if prop == "bump-response":
            nodes |= set(sem.movers)
    elif prop == "bounded-fifo":
        m = re.match(r"(\S+) -> (\S+) ", text)
        if m:
            nodes |= {sem.index[x] for x in m.groups() if x in sem.index}
    elif prop == "gait-cycles":
        nodes |= set(sem.raisers)
        if last is not None and last.kind is EventKind.ADVANCE:
            legs |= set(last.group)
    elif prop == "no-deadlock":
        legs |= off
        nodes |= set(sem.raisers) | set(sem.movers) | set(sem.lowerers)  # the step cycle
    for k in list(nodes):
        leg = model.graph.nodes[k].leg
        if leg is not None:
            legs.add(leg)
    for leg in legs:
        nodes |= {sem.index[n.id] for n in model.graph.behaviors_of_leg(leg)}
    return legs, nodes


def _prevents(model: Model, prop: str, text: str, e: int, decisive: NetState, last: Event | None,
              after: str | bool) -> bool:
    """Whether link ``e`` enabled at the decisive step (its sender's wish delivered: register and output
    true, the network settled on that) would have prevented the violation: the last event would not
    have been possible, or, after it, the violated invariant instance holds; for ``bump-response``
    (``after``: the decisive state follows the bump) move_body would have been inhibited at once; for
    ``no-deadlock`` (``after == "stuck"``: the decisive state is the stuck one) some step of the network
    or the robot other than a delivery would have become possible."""
    sem = model.sem
    regs, out = list(decisive.regs), list(decisive.out)
    regs[e] = out[e] = True
    try:
        h = sem._settle(replace(decisive, regs=tuple(regs), out=tuple(out)))
    except SemanticsError:
        return False
    if after == "stuck":
        # Some step of the network's own or the robot's, not a message and not the environment.
        return any(ev.kind is not EventKind.DELIVER and not (ev.kind is EventKind.PERCEPT and ev.percept in
                   (Percept.SLIP, Percept.CRUMBLE, Percept.BUMP)) for ev in sem.enabled(h, environment=False))
    if after:
        acts = sem.activations(h)
        return bool(sem.movers) and not any(acts[k] for k in sem.movers)
    if last is None:
        return False
    if last not in sem.enabled(h, environment=True, operator=True, gaits=model.gaits):
        return True
    if prop == "gait-switching" and ": " in text:
        prop, text = text.split(": ", 1)
    try:
        t = sem.step(h, last)
    except SemanticsError:
        return True
    if any(c.name == prop for c in model.inv.compiled):
        return not any(v.name == prop and v.text == text for v in model.inv.violations(t))
    return False


def _legs_text(legs) -> str:
    legs = sorted(legs)
    return ("leg " if len(legs) == 1 else "legs ") + ", ".join(str(i) for i in legs)


def suspects(model: Model, prop: str, text: str, decisive: NetState, last: Event | None, final: NetState,
             n_events: int) -> tuple[Suspect, ...]:
    """What a counterexample's path does not show but may be what is wrong (see :class:`Suspect`).

    **The decisive step** is the last event of the path (event ``n_events``), the one after which
    the property is violated; the *decisive state* is the state just before it (``decisive``; the
    initial state if the path is empty). For ``bump-response`` the last event is the bump and the
    violation is that nothing answers it, so the decisive state is the one just after the bump
    (``final``); for ``no-deadlock`` the violation is the state the last event leads to, where nothing
    but the environment can happen, so the decisive state is that stuck state (``final``). For a
    liveness lasso the last event is the one closing the loop.

    1. Links whose ``when`` was false at the decisive step: the expanded links (of the model, not
       the operator's) into the behaviors the violation involves (:func:`_involved`: the legs and
       behaviors the violated invariant instance names, every behavior of those legs), whose sender
       was active in the decisive state and whose condition, as the semantics evaluates it
       (:meth:`~hexnet.semantics.Semantics.desired`, through the same ``_View`` as every step), was
       false there. For a violated invariant, ``no-deadlock`` and ``bump-response`` only those that
       would have prevented it had they been enabled are kept (:func:`_prevents`, the semantics' own
       step on that counterfactual state); for the others (liveness, ``gait-cycles``, ``bounded-fifo``)
       the counterfactual decides only the rank. Ranked: those that would have
       prevented it first, then by how many of the involved legs the link's bindings and receiver
       name, then in spec order; at most :data:`MAX_WHEN_SUSPECTS`.
    2. Per-leg link templates that leave out a leg the violation involves (:func:`hexnet.compiler.leg_gaps`,
       lint W207): the links they make for other legs do not exist for that one.
    """
    graph, sem = model.graph, model.sem
    legs, nodes = _involved(model, prop, text, final, last)
    out: list[Suspect] = []
    for gap in leg_gaps(graph.spec):
        hit = sorted(set(gap.missing) & legs)
        if not hit:
            continue
        link = graph.spec.links[gap.link]
        assert link.for_ is not None
        out.append(Suspect("template-leaves-out-leg", _loc(link.span), str(link.src), str(link.dst), link.kind.value,
                           f"for: \"{link.for_.text}\" never binds {gap.variable} to {_legs_text(hit)}, which the "
                           f"violation involves: the links this template makes for the other legs are missing "
                           f"for {'it' if len(hit) == 1 else 'them'}",
                           link.for_.text, _loc(link.for_.span), tuple(hit), None))
    inner = text.split(": ", 1)[0] if prop == "gait-switching" and ": " in text else prop
    after: str | bool = prop == "bump-response" and last is not None and last.percept is Percept.BUMP
    if inner == "no-deadlock":
        after = "stuck"
    state = final if after else decisive
    acts = sem.activations(state)
    want = sem.desired(state, acts)
    cands = []
    for e in model.relevant_edges:
        if sem.operator_edge[e] or sem.conditions[e] is None or sem.dst[e] not in nodes:
            continue
        if not acts[sem.src[e]] or want[e]:
            continue  # an inactive sender sends nothing whatever its condition; a true one is not the cause
        edge = graph.edge(e)
        named = {x for _k, x in edge.bindings if isinstance(x, int) and not isinstance(x, bool)}
        leg = graph.nodes[sem.dst[e]].leg
        if leg is not None:
            named.add(leg)
        prevents = _prevents(model, prop, text, e, state, last, after)
        cands.append((not prevents, -len(named & legs), e, prevents, sorted(named & legs)))
    cands.sort()
    if after or any(c.name == inner for c in model.inv.compiled):
        # Where the counterfactual is decided (a safety violation at the decisive step), a false `when`
        # that would not have prevented it is not a suspect: only those that would are listed.
        cands = [c for c in cands if c[3]]
    where = ((f"in the stuck state after event {n_events}" if n_events else "in the stuck initial state")
             if after == "stuck" else
             f"just after the bump (event {n_events})" if after else
             f"in the state before event {n_events} (the decisive step)" if n_events else "in the initial state")
    for _p, _n, e, prevents, hit in cands[:MAX_WHEN_SUSPECTS]:
        edge = graph.edge(e)
        effect = ""
        if prevents:
            effect = ("; had it held, the network or the robot could have moved on" if after == "stuck" else
                      "; had it held, move_body would have stopped at once" if after else
                      f"; had it held, event {n_events} would not have led to the violation")
        out.append(Suspect("when-false", _loc(edge.span), edge.src, edge.dst, edge.kind.value,
                           f"when \"{edge.when}\" was false {where}" + (f", on {_legs_text(hit)}" if hit else "")
                           + effect, str(edge.when), _loc(edge.when_span) if edge.when_span else None, tuple(hit),
                           prevents))
    return tuple(out)


def replay(model: Model, data: dict) -> tuple[Counterexample, list[str]]:
    """Replay a saved counterexample; returns it rebuilt and the invariants violated at its end.

    Raises :class:`UsageError` if an event is not possible where the trace puts it.
    """
    events = [event_from_json(d) for d in data.get("events", [])]
    s: ModelState = model.initial()
    overflow: list[int] = []
    for n, ev in enumerate(events, 1):
        if ev not in model.events(s):
            raise UsageError(f"event {n} ({ev.describe(model.graph)}) is not possible at that point of the trace")
        s, overflow = model.step(s, ev)
    cex = build(model, events, str(data.get("property", "?")), str(data.get("text", "")),
                str(data.get("detail", "")), data.get("loop_start"))
    found = {v.name for v in model.inv.violations(s.net)}
    from verify.search import _environmental

    if all(_environmental(ev) for ev in model.events(s)):
        found.add("no-deadlock")
    if overflow:
        found.add("bounded-fifo")
    return cex, sorted(found)


def dumps(cex: Counterexample, meta: dict) -> str:
    return json.dumps({**meta, **cex.to_json()}, indent=2, sort_keys=True) + "\n"
