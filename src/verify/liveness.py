"""Liveness: is there a fair cycle on which a leg is never recovered?

Works on the full state graph a search kept (``explore(keep_graph=True)``). For
leg ``i``, drop every transition that recovers it (raise_legs advancing to a group
with ``i``) and look for a strongly connected component that a fair run could stay
in forever:

* weak fairness: every event class enabled in all of the component's states is
  taken inside it (an advance that would recover ``i`` and stays enabled makes
  the component unfair);
* the environment (bump, slip) is not bound by fairness, but bumps and slips
  only finitely often between two steps: a component with no step of the gait
  (no advance at all) may not use them.
"""

from __future__ import annotations

import networkx as nx

from verify.search import Exploration

__all__ = ["fair_lasso"]

_ENVIRONMENT = {"bump", "slip", "crumble"}


def _is_env(cls: tuple) -> bool:
    return cls[0] == "percept" and cls[2] in _ENVIRONMENT


def _recovers(cls: tuple, leg: int) -> bool:
    return cls[0] == "advance" and leg in cls[5]


def fair_lasso(ex: Exploration, leg: int) -> tuple[int, list[int]] | None:
    """A fair cycle that never recovers ``leg``: (a state on it, the states of one loop back to it)."""
    assert ex.edges is not None and ex.enabled_classes is not None
    for u, classes in enumerate(ex.enabled_classes):
        if all(_is_env(c) for c in classes):
            return u, []  # stuck: only the environment can move, the leg is never recovered again
    for with_env in (False, True):
        g = nx.DiGraph()
        labels: dict[tuple[int, int], set] = {}
        for u, v, cls in ex.edges:
            if _recovers(cls, leg) or (_is_env(cls) and not with_env):
                continue
            g.add_edge(u, v)
            labels.setdefault((u, v), set()).add(cls)
        for comp in nx.strongly_connected_components(g):
            if len(comp) == 1:
                (u,) = comp
                if not g.has_edge(u, u):
                    continue
            taken = set()
            for u in comp:
                for v in g.successors(u):
                    if v in comp:
                        taken |= labels[(u, v)]
            if with_env and not any(c[0] == "advance" for c in taken):
                continue  # bumps or slips forever with no step between: excluded by assumption
            always = frozenset.intersection(*(ex.enabled_classes[u] for u in comp))
            if any(c not in taken and not _is_env(c) for c in always):
                continue  # something always enabled is never taken: not a fair run
            start = min(comp)
            return start, _loop(g, comp, start)
    return None


def _loop(g: nx.DiGraph, comp: set, start: int) -> list[int]:
    """States of a shortest cycle through ``start`` inside ``comp`` (ending at ``start``)."""
    sub = g.subgraph(comp)
    best = None
    for v in sub.successors(start):
        if v == start:
            return [start]
        try:
            p = nx.shortest_path(sub, v, start)
        except nx.NetworkXNoPath:
            continue
        if best is None or len(p) < len(best):
            best = p
    return best or [start]
