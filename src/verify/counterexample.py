"""Counterexamples: the events from the initial state to a violation, located in the YAML.

A :class:`Counterexample` is built by replaying the parent chain of a search
(so it is exactly what the model does), prints as numbered events naming the
behaviors, legs and ``path:line:col`` of every link involved, saves to JSON and
loads back for :func:`replay`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Sequence

from hexnet.diagnostics import Span
from hexnet.errors import UsageError
from hexnet.semantics import Event, EventKind, Percept
from hexnet.vocabulary import Phase
from verify.model import Model, ModelState

__all__ = ["Step", "Counterexample", "build", "replay", "event_to_json", "event_from_json"]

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
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {
            "property": self.prop, "text": self.text, "detail": self.detail, "loop_start": self.loop_start,
            "locations": list(self.locations), "gait": self.gait,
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
        s = t
    return Counterexample(prop, text, tuple(steps), detail, loop_start, tuple(locations))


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
