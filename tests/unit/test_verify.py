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
    # every declared gait and the free gait, each searched with the full environment
    assert set(v.coverage["gaits"]) == {"wave", "tetrapod", "tripod", "free"}
    assert all(g["verdict"] == "holds" and g["complete"] for g in v.coverage["gaits"].values())
    cycles = next(p for p in v.properties if p.name == "gait-cycles")
    assert cycles.gaits == {"wave": True, "tetrapod": True, "tripod": True}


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
    again, violated = replay(Model(no_support, gait=cex.gait), cex.to_json())
    assert "adjacent-never-both-free" in violated and len(again.steps) == len(cex.steps)


def test_budgets_end_inconclusive_with_an_honest_report(hexapod):
    v = check(hexapod, Options(properties=("adjacent-never-both-free",), budget=Budget(max_states=500),
                               gaits=("wave",)))  # one search: --max-states bounds each gait's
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


def _reachable(model: Model, limit: int = 3000):
    """(state, encoding) of the first ``limit`` states reachable breadth-first (exact encodings, no symmetry)."""
    from collections import deque

    s0 = model.initial()
    raw0 = model.encode(s0)
    seen, level, out = {raw0}, deque([(s0, raw0)]), []
    while level and len(out) < limit:
        s, raw = level.popleft()
        out.append((s, raw))
        for _, t, _ in model.successors(s):
            traw = model.encode(t)
            if traw not in seen:
                seen.add(traw)
                level.append((t, traw))
    return out


@pytest.mark.parametrize("path", ["spec/hexapod.yaml", "spec/dante2.yaml", "tests/specs/mutants/tiny_fifo.yaml"])
def test_the_search_fast_path_steps_and_encodes_as_the_model_does(path):
    """Model.successor and Model.encode_after (what the search uses where states carry no ages) give, on every
    transition, the encoding and the overflows of Model.step and Model.encode, from the parent's own encoding."""
    m = Model(hexnet.compile(hexnet.load(path)), symmetry=False)
    assert m.plain
    overflows = 0
    for s, raw in _reachable(m):
        for ev in m.events(s):
            t, overflow = m.step(s, ev)
            tnet, fast_overflow = m.successor(s.net, ev)
            assert fast_overflow == overflow and not tnet.coalesced
            assert m.encode_after(s.net, raw, tnet) == m.encode(t)
            overflows += bool(overflow)
    assert overflows or "tiny_fifo" not in path  # the one-message FIFOs overflow: that path is taken too


def test_least_image_is_the_least_encoding_of_the_mapped_states():
    """Model.orbit, comparing images part by part on the encoding, is the least encoding among the images that
    verify.symmetry.apply builds from the state itself (Dante II's three automorphisms)."""
    from verify.symmetry import apply

    m = Model(hexnet.compile(hexnet.load("spec/dante2.yaml")))
    assert len(m.symmetry.group) == 3 and m.image_gathers()
    states = _reachable(m, 2000)
    fixed = 0
    for s, raw in states:
        images = [m.encode(apply(m, a, s)) for a in m.symmetry.group]
        assert m.orbit(s, raw) == min(raw, *images)
        fixed += raw in images
    assert 0 < fixed < len(states)  # states the group fixes and states it moves were both met


def test_candidate_permutations_are_the_adjacency_preserving_ones():
    """symmetry._candidates, built leg by leg, yields what filtering every permutation would, in its order."""
    import itertools
    import random

    from verify.symmetry import _candidates

    rng = random.Random(7)
    for legs in range(1, 7):
        for _ in range(15):
            adjacency = {frozenset((i, j)) for i in range(legs) for j in range(i + 1, legs) if rng.random() < 0.5}
            every = [p for p in itertools.permutations(range(legs)) if p != tuple(range(legs))
                     and all(frozenset(p[i] for i in pair) in adjacency for pair in adjacency)]
            assert list(_candidates(legs, adjacency)) == every


def test_fast_state_construction_is_a_frozen_equal_net_state(hexapod):
    """semantics._net_state builds what NetState(...) builds: equal, hashing alike, frozen, picklable."""
    import dataclasses
    import pickle

    from hexnet.semantics import NetState, _net_state

    s = Model(hexapod).initial().net
    fields = (s.regs, s.out, s.chans, s.phase, s.bump, s.mem, s.coalesced)
    fast = _net_state(*fields)
    assert type(fast) is NetState and fast == NetState(*fields) == s and hash(fast) == hash(s)
    assert pickle.loads(pickle.dumps(fast)) == s and dataclasses.replace(fast, coalesced=True).coalesced
    with pytest.raises(dataclasses.FrozenInstanceError):
        fast.regs = ()  # type: ignore[misc]


def test_promela_for_pan_i_asserts_every_violation(no_support):
    """translate(report_once=False), the model of SPIN's shortening run, has no once-only report flags."""
    from verify.promela import translate

    once = translate(no_support, Options(properties=("adjacent-never-both-free",))).text
    every = translate(no_support, Options(properties=("adjacent-never-both-free",)), report_once=False).text
    assert "!reported[0] && " in once and "reported[0] = 1;" in once
    assert "!reported[" not in every and "reported[0] = 1;" not in every
    assert every.count("assert(hx[") == once.count("assert(hx[") > 0


def test_a_memory_error_while_stepping_is_a_partial_report():
    """A MemoryError raised by the 41st call of Model.successor (the step where states carry no ages; a
    delivery the model remembers is made on the encoding without it) ends the search with the level
    being expanded reported as frontier, as a budget would."""
    import itertools

    m = Model(hexnet.compile(hexnet.load("tests/corpus/check/holds-2legs-000/spec.yaml")))
    assert m.plain
    calls = itertools.count()
    successor = m.successor

    def failing(net, event):
        if next(calls) == 40:
            raise MemoryError
        return successor(net, event)

    m.successor = failing  # type: ignore[method-assign]
    ex = explore(m)
    assert (ex.complete, ex.stopped_by) == (False, "memory")
    assert (ex.states, ex.transitions, ex.depth, ex.frontier) == (41, 67, 16, 2)
