"""Bugs nobody planted by hand: every single-link deletion of a network's expanded templates.

A link template (``for: "i in legs, j in adjacent(i)"``) expands into one link per instance. Deleting one
expanded link is the smallest wiring bug a person makes (a template over too few legs, one pair left
out of a hand-written list). :func:`single_link_deletions` yields each such network, so a checker or
a campaign can be tested against every one of them, not only against the mutants someone thought of.

>>> import hexnet
>>> g = hexnet.compile(hexnet.load("spec/hexapod.yaml"))              # doctest: +SKIP
>>> next(single_link_deletions(g, ("support",)))[0]                    # doctest: +SKIP
'support -> free_leg[1] (inhibit, when free(0)) deleted'
"""

from __future__ import annotations

import dataclasses
from typing import Iterator, Sequence

from hexnet.graph import LinkEdge, NetGraph, Network

__all__ = ["single_link_deletions", "without_edge"]


def without_edge(graph: NetGraph, index: int) -> NetGraph:
    """``graph`` with its expanded link ``index`` removed (the others renumbered, their spans kept)."""
    kept = [e for e in graph.edges if e.index != index]
    edges = tuple(dataclasses.replace(e, index=k) for k, e in enumerate(kept))
    return NetGraph(graph.spec, Network(tuple(graph.nodes), edges))


def single_link_deletions(graph: NetGraph, senders: Sequence[str] | None = None
                          ) -> Iterator[tuple[str, LinkEdge, NetGraph]]:
    """``(description, link, network)`` for each expanded link whose sender's behavior is named in
    ``senders`` (default: every behavior; operator exhibits are never deleted): the network without it."""
    for e in graph.edges:
        if e.is_operator:
            continue
        if senders is not None and graph.node(e.src).name not in senders:
            continue
        when = f", when {_bound(e)}" if e.when else ""
        yield f"{e.src} -> {e.dst} ({e.kind.value}{when}) deleted", e, without_edge(graph, e.index)


def _bound(e) -> str:
    """The link's condition with its template's variables bound (``free(i)`` with i = 2: ``free(2)``)."""
    import re

    text = e.when
    for name, value in e.bindings:
        text = re.sub(rf"\b{re.escape(name)}\b", str(value), text)
    return text
