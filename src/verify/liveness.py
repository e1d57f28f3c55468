"""Liveness: is there a fair cycle on which a leg is never recovered?

Works on the full state graph a search kept (``explore(keep_graph=True)``). For
leg ``i``, drop every transition that recovers it (raise_legs advancing to a group
with ``i``) and look for a strongly connected component that a fair run could stay
in forever:

* weak fairness: every event class enabled in all of the component's states is
  taken inside it (an advance that would recover ``i`` and stays enabled makes
  the component unfair);
* strong fairness of raise_legs' choice: a leg it may lift infinitely often is
  lifted infinitely often. This is the runtime's progress rule in the model: the
  free gait lifts the most limiting leg, and a leg passed over falls further behind
  its hip with every step the body takes, until it is the most limiting. So a fair
  run that never recovers ``i`` must leave, for good, every state in which an
  advance lifting ``i`` is possible;
* strong fairness of the world's movements: a lift, touchdown or stroke the
  robot is asked for infinitely often happens (with ``max_delay`` 0 a percept
  waits while messages fly, so it is enabled only now and then);
* the environment (bump, slip) acts only finitely often: liveness is about what
  follows the last disturbance, so a fair cycle takes no bump or slip (the path to
  it may). An environment that slipped a foot just before every step could starve
  that leg whatever the network did.
"""

from __future__ import annotations

import networkx as nx

from verify.search import Exploration

__all__ = ["fair_lasso"]

_ENVIRONMENT = {"bump", "slip", "crumble"}
_PROGRESS = {"lift", "clear", "descend", "touchdown", "unbump", "stroke_done"}


def _is_env(cls: tuple) -> bool:
    return cls[0] == "percept" and cls[2] in _ENVIRONMENT


def _recovers(cls: tuple, leg: int) -> bool:
    return cls[0] == "advance" and leg in cls[5]


def _strong(cls: tuple) -> bool:
    """Classes under strong fairness: raise_legs' choices, and the world carrying out a movement (a lift, a
    touchdown, a stroke): a movement the robot is asked for infinitely often happens. With ``max_delay`` 0
    a percept waits while messages are in flight, so it is only intermittently enabled, and weak fairness
    alone would let a network that keeps talking hold a lowering foot in the air forever."""
    return cls[0] == "advance" or (cls[0] == "percept" and cls[2] in _PROGRESS)


def fair_lasso(ex: Exploration, leg: int) -> tuple[int, list[int]] | None:
    """A fair cycle that never recovers ``leg``: (a state on it, the states of one loop back to it)."""
    assert ex.edges is not None and ex.enabled_classes is not None
    for u, classes in enumerate(ex.enabled_classes):
        if all(_is_env(c) for c in classes):
            return u, []  # stuck: only the environment can move, the leg is never recovered again
    for with_env in (False,):  # the environment acts finitely often: a fair cycle has no bump or slip
        g = nx.DiGraph()
        labels: dict[tuple[int, int], set] = {}
        for u, v, cls in ex.edges:
            if _recovers(cls, leg) or (_is_env(cls) and not with_env):
                continue
            g.add_edge(u, v)
            labels.setdefault((u, v), set()).add(cls)
        # Emerson-Lei refinement for strong fairness: a component in which a strongly fair class is enabled
        # somewhere but never taken cannot be stayed in while visiting those states; drop them and look again.
        work = [set(c) for c in nx.strongly_connected_components(g)]
        while work:
            comp = work.pop()
            if len(comp) == 1:
                (u,) = comp
                if not g.has_edge(u, u):
                    continue
            taken = set()
            for u in comp:
                for v in g.successors(u):
                    if v in comp:
                        taken |= labels[(u, v)]
            unfair = {u for u in comp if any(_strong(c) and c not in taken for c in ex.enabled_classes[u])}
            if unfair:
                work.extend(set(c) for c in nx.strongly_connected_components(g.subgraph(comp - unfair)))
                continue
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
