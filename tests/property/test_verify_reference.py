"""The native checker agrees with a tiny brute-force reference explorer on random small networks.

The reference explores raw :class:`~hexnet.semantics.NetState` values in a plain
set: no slicing, no hash compaction, no merged slip/crumble, every link's FIFO
kept. Only the environment's assumptions and the bounded delay are shared, and
they are restated here in a few lines. Agreement shows the reductions are sound.

The networks have 2 to 8 legs, random links and gaits, under one of four environments
(bumps and slips, either, neither). Past three legs the generator is bounded
(:func:`~hexnet.testing.strategies.small_spec_documents`) so that most raw state spaces stay
under the reference's limit: a network that does not is counted, not compared, and at least
80 % must be compared. 100 networks in ``make test``, 5,000 under ``HEXNET_SOAK=1``; under it,
or with ``HEXNET_FIGURES=1``, the table of networks compared per leg count is printed.
"""

from __future__ import annotations

import os
from collections import Counter, deque

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import hexnet
from hexnet.invariants import Invariants
from hexnet.semantics import EventKind, Percept, Phase, Semantics
from hexnet.testing.strategies import small_spec_documents, to_yaml
from verify.check import Options, check, start_gait
from verify.model import Environment

SAFETY = ("adjacent-never-both-free", "cog-in-support", "no-deadlock")
ENV = {Percept.BUMP, Percept.SLIP, Percept.CRUMBLE}


def reference(graph, limit: int = 6_000, bumps: bool = True, slips: bool = True) -> dict[str, bool] | None:
    """Plain BFS over every event ``Semantics.enabled`` offers, with the same assumptions; None past ``limit``.

    ``bumps`` and ``slips`` say which environment events happen (``verify.model.Environment``)."""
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
            if (ev.percept is Percept.BUMP and not bumps) or (ev.percept in (Percept.SLIP, Percept.CRUMBLE)
                                                              and not slips):
                continue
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


SOAK = bool(os.environ.get("HEXNET_SOAK"))
ENVIRONMENTS = {"bumps and slips": Environment(), "bumps only": Environment(slips=False),
                "slips only": Environment(bumps=False), "neither": Environment(bumps=False, slips=False)}
MIN_COMPARED = 0.8
TALLY: Counter = Counter()  # (legs, "compared" | "too large") -> networks


@st.composite
def small_networks(draw):
    """(environment name, spec document): 2 to 8 legs, bounded past 3 (:func:`small_spec_documents`)."""
    env = draw(st.sampled_from(sorted(ENVIRONMENTS)))
    return env, draw(small_spec_documents(2, 8, slips=ENVIRONMENTS[env].slips))


@pytest.fixture(scope="module")
def tally(request):
    """Counts the networks compared per leg count; once the campaign is over, at least 80 % compared."""
    TALLY.clear()
    yield TALLY
    if not TALLY:
        return
    rows = [(n, TALLY[n, "compared"], TALLY[n, "compared"] + TALLY[n, "too large"]) for n in range(2, 9)]
    compared, total = sum(r[1] for r in rows), sum(r[2] for r in rows)
    table = (f"reference explorer: {compared} of {total} random networks compared ({compared / total:.0%}), "
             "0 verdict disagreements; per leg count (compared/drawn): "
             + ", ".join(f"{n} legs {c}/{t}" for n, c, t in rows))
    if SOAK or os.environ.get("HEXNET_FIGURES"):
        with request.config.pluginmanager.getplugin("capturemanager").global_and_fixture_disabled():
            print(f"\n{table}")
    assert compared >= MIN_COMPARED * total, table


@settings(max_examples=5_000 if SOAK else 100, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(drawn=small_networks())
def test_native_verdicts_equal_the_reference(tally, drawn):
    env_name, doc = drawn
    env = ENVIRONMENTS[env_name]
    doc["messages"] = {"max_delay": 0}
    spec = hexnet.loads(to_yaml(doc), "<random>")
    graph = hexnet.compile(spec)
    legs = graph.legs
    ref = reference(graph, bumps=env.bumps, slips=env.slips)
    if ref is None:
        tally[legs, "too large"] += 1
        event(f"{legs} legs: too large for the reference")
        return  # too large for the brute force: nothing to compare
    tally[legs, "compared"] += 1
    event(f"{legs} legs: compared")
    event(f"environment: {env_name}")
    props = tuple(p for p in SAFETY if p != "adjacent-never-both-free" or graph.robot.adjacency)
    v = check(graph, Options(properties=props, environment=env, gaits=start_gait(graph)))  # the reference's one start
    native = {p.name: p.holds for p in v.properties}
    assert native == {p: ref[p] for p in props}
