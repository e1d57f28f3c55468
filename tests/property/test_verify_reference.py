"""The native checker agrees with a tiny brute-force reference explorer on random small networks.

The reference explores raw :class:`~hexnet.semantics.NetState` values in a plain
set: no slicing, no hash compaction, no merged slip/crumble, every link's FIFO
kept. Only the environment's assumptions and the bounded delay are shared, and
they are restated here in a few lines. Agreement shows the reductions are sound.
"""

from __future__ import annotations

import os
from collections import deque

from hypothesis import HealthCheck, event, given, settings

import hexnet
from hexnet.invariants import Invariants
from hexnet.semantics import EventKind, Percept, Phase, Semantics
from hexnet.testing.strategies import spec_documents, to_yaml
from verify.check import Options, check

SAFETY = ("adjacent-never-both-free", "cog-in-support", "no-deadlock")
ENV = {Percept.BUMP, Percept.SLIP, Percept.CRUMBLE}


def reference(graph, limit: int = 6_000) -> dict[str, bool] | None:
    """Plain BFS over every event ``Semantics.enabled`` offers, with the same assumptions; None past ``limit``."""
    sem = Semantics(graph)
    inv = Invariants(sem)
    s0 = sem.initial(quiescent=True)
    seen = {s0}
    queue = deque([s0])
    bad: set[str] = set()
    while queue:
        s = queue.popleft()
        bad |= {v.name for v in inv.violations(s)}
        acts = sem.activations(s)
        flying = any(s.chans)
        steps = []
        for ev in sem.enabled(s, environment=True):
            if ev.kind is EventKind.PERCEPT and flying:
                continue  # max_delay 0: no world event while any message is in flight
            if ev.percept in (Percept.SLIP, Percept.CRUMBLE):
                neighbours = graph.neighbours(ev.leg)
                selected = {i for k in sem.raisers for i in s.mem[k].group}
                others_down = any(p is not Phase.SUPPORT and i not in selected for i, p in enumerate(s.phase))
                if others_down or any(s.phase[j] is not Phase.SUPPORT or j in selected
                                      or any(acts[k] for k in sem.up[j]) for j in neighbours):
                    continue
            steps.append(ev)
        if all(ev.kind is EventKind.PERCEPT and ev.percept in ENV for ev in steps):
            bad.add("no-deadlock")
        for ev in steps:
            t = sem.step(s, ev)
            if t not in seen:
                seen.add(t)
                queue.append(t)
                if len(seen) > limit:
                    return None
    return {name: name not in bad for name in SAFETY}


@settings(max_examples=500 if os.environ.get("HEXNET_SOAK") else 20, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(doc=spec_documents(min_legs=2, max_legs=3))
def test_native_verdicts_equal_the_reference(doc):
    doc["messages"] = {"max_delay": 0}
    spec = hexnet.loads(to_yaml(doc), "<random>")
    graph = hexnet.compile(spec)
    ref = reference(graph)
    if ref is None:
        event("too large for the reference")
        return  # too large for the brute force: nothing to compare
    event("compared")
    props = tuple(p for p in SAFETY if p != "adjacent-never-both-free" or graph.robot.adjacency)
    v = check(graph, Options(properties=props))
    native = {p.name: p.holds for p in v.properties}
    assert native == {p: ref[p] for p in props}
