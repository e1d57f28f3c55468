"""verify: the model (slicing, keys, environment), the search and its budgets, properties, counterexamples."""

from __future__ import annotations

import pytest

import hexnet
from hexnet.semantics import EventKind, Mode, Percept
from verify.check import Options, check, largest_stable_stride, property_names
from verify.counterexample import replay
from verify.model import Environment, Model
from verify.search import Budget, explore


@pytest.fixture(scope="module")
def hexapod():
    return hexnet.compile(hexnet.load("spec/hexapod.yaml"))


@pytest.fixture(scope="module")
def no_support():
    return hexnet.compile(hexnet.load("tests/specs/mutants/no_support.yaml"))


def test_slicing_drops_links_without_discrete_effect(hexapod):
    m = Model(hexapod)
    sliced = {(hexapod.edge(e).src, hexapod.edge(e).dst) for e in m.sliced_edges}
    assert ("free_leg[0]", "step_leg[0]") in sliced  # step_leg has no discrete effect
    assert ("support", "contact_leg[1]") in sliced  # the operator's exhibit dominates it
    kept = {(hexapod.edge(e).src, hexapod.edge(e).dst) for e in m.relevant_edges}
    assert ("support", "free_leg[1]") in kept and ("lower_legs", "raise_legs") in kept


def test_key_is_compact_and_distinguishes_states(hexapod):
    m = Model(hexapod)
    s0 = m.initial()
    succ = [t for _, t, _ in m.successors(s0)]
    assert len(m.key(s0)) == 16
    assert all(m.key(t) != m.key(s0) for t in succ)
    assert m.key(s0) == Model(hexapod).key(Model(hexapod).initial())


def test_max_delay_zero_holds_world_events_while_messages_fly(hexapod):
    m = Model(hexapod, max_delay=0)
    s = m.initial()
    for _ in range(200):
        events = m.events(s)
        in_flight = any(s.net.chans[e] for e in m.relevant_edges)
        if in_flight:
            assert all(ev.kind is not EventKind.PERCEPT for ev in events)
        s, _ = m.step(s, events[0])


def test_unbounded_delay_lets_world_events_overtake_messages(hexapod):
    m = Model(hexapod, max_delay=None, environment=Environment(bumps=False, slips=False))
    s = m.initial()
    for _ in range(40):
        events = m.events(s)
        if any(s.net.chans[e] for e in m.relevant_edges) and any(ev.kind is EventKind.PERCEPT for ev in events):
            return
        s, _ = m.step(s, events[-1])
    pytest.fail("no state with a percept possible while a message is in flight")


def test_guarded_slips_never_beside_a_lifted_leg(hexapod):
    m = Model(hexapod)
    ex = explore(m, keep_graph=False)
    assert ex.complete and "adjacent-never-both-free" not in ex.findings


def test_unguarded_slips_break_adjacency_whatever_the_network_does(hexapod):
    v = check(hexapod, Options(properties=("adjacent-never-both-free",),
                               environment=Environment(guarded_slips=False), first_violation=True))
    assert v.verdict == "violated"
    events = [st.event for st in v.properties[0].counterexample.steps]
    assert [e.percept for e in events if e.kind is EventKind.PERCEPT] == [Percept.SLIP, Percept.SLIP]
    assert all(e.kind in (EventKind.PERCEPT, EventKind.DELIVER) for e in events)


def test_shipped_hexapod_holds_every_safety_property(hexapod):
    props = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
             "no-deadlock", "bounded-fifo", "bump-response", "every-leg-recovers", "gait-cycles")
    v = check(hexapod, Options(properties=props))
    assert v.verdict == "holds", [(p.name, p.holds) for p in v.properties]
    assert v.exit_code == 0 and v.states > 1000 and v.coverage["complete"]
    assert v.stability["min_margin_m"] >= hexapod.robot.geometry.min_margin
    assert v.extra["gaits"]["tripod"]["cycle"] and v.extra["gaits"]["wave"]["groups"][0] == [2]


def test_sync_mode_is_smaller_and_holds(hexapod):
    a = check(hexapod, Options(mode=Mode.SYNC, properties=("adjacent-never-both-free", "no-deadlock")))
    b = check(hexapod, Options(properties=("adjacent-never-both-free", "no-deadlock")))
    assert a.verdict == b.verdict == "holds" and a.states < b.states and a.max_delay is None


def test_violation_has_a_shortest_located_replayable_counterexample(no_support):
    v = check(no_support, Options(properties=("adjacent-never-both-free",)))
    assert v.verdict == "violated" and v.exit_code == 1
    cex = v.properties[0].counterexample
    assert cex is not None and cex.steps[-1].event.percept is Percept.LIFT
    assert all(":" in loc and loc.startswith("tests/specs/mutants/no_support.yaml:") for loc in cex.locations)
    text = cex.format()
    assert "counterexample for adjacent-never-both-free" in text and " 1. " in text
    # breadth-first: no shorter path reaches a violation of it
    short = check(no_support, Options(properties=("adjacent-never-both-free",),
                                      budget=Budget(max_depth=len(cex.steps) - 1)))
    assert short.properties[0].holds is None
    again, violated = replay(Model(no_support), cex.to_json())
    assert "adjacent-never-both-free" in violated and len(again.steps) == len(cex.steps)


def test_budgets_end_inconclusive_with_an_honest_report(hexapod):
    v = check(hexapod, Options(properties=("adjacent-never-both-free",), budget=Budget(max_states=500)))
    assert v.verdict == "inconclusive" and v.exit_code == 3
    assert v.coverage["stopped_by"] == "max-states" and 500 <= v.states <= 550 and v.coverage["frontier"] > 0
    t = check(hexapod, Options(properties=("adjacent-never-both-free",), budget=Budget(timeout=0.05)))
    assert t.verdict == "inconclusive" and t.coverage["stopped_by"] == "timeout"
    d = check(hexapod, Options(properties=("adjacent-never-both-free",), budget=Budget(max_depth=5)))
    assert d.coverage["stopped_by"] == "depth" and d.depth == 5


def test_memory_budget_is_reported(hexapod):
    v = check(hexapod, Options(properties=("no-deadlock",), budget=Budget(max_memory=200_000)))
    assert v.verdict == "inconclusive" and v.coverage["stopped_by"] == "max-memory"
    full = check(hexapod, Options(properties=("no-deadlock",), budget=Budget(max_memory=10**10)))
    assert full.verdict == "holds" and full.coverage["bytes_per_state"] is not None


def test_property_names_cover_invariants_and_builtins(hexapod):
    names = property_names(hexapod)
    for n in ("adjacent-never-both-free", "cog-in-support", "no-deadlock", "every-leg-recovers", "gait-switching"):
        assert n in names and names[n]
    with pytest.raises(hexnet.errors.UsageError, match="unknown property"):
        check(hexapod, Options(properties=("nope",)))


def test_largest_stable_stride_is_where_the_margin_runs_out(hexapod):
    m = Model(hexapod)
    s = largest_stable_stride(m)
    assert s is not None and 0.2 < s < 0.3
    import dataclasses

    from hexnet.geometry import envelope_margin

    geo = hexapod.robot.geometry
    worst = min(envelope_margin(dataclasses.replace(geo, stride=s + 0.01), sup)[0]
                for sup in [(1, 2, 3, 4, 5), (0, 2, 4), (1, 3, 5), (0, 1, 2, 3, 4), (0, 1, 3, 4, 5)])
    assert worst < geo.min_margin


def test_json_verdict_is_deterministic_outside_timing(hexapod):
    a = check(hexapod, Options(properties=("no-deadlock", "bump-response"))).to_json()
    b = check(hexapod, Options(properties=("no-deadlock", "bump-response"))).to_json()
    a.pop("timing"), b.pop("timing")
    assert a == b
    assert {"verdict", "properties", "states", "transitions", "depth", "mode", "backend", "assumptions"} <= set(a)
