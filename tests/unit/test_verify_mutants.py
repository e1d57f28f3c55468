"""Tests written to kill mutants of the checker core (verify.model, verify.search) that the rest of the
focused selection let survive (docs/mutation.md). Each asserts behaviour: counts, verdicts, encodings."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

import hexnet
from verify.model import Model
from hexnet.semantics import Event, Percept
from verify.search import Budget, Finding, event_class, explore

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "tests" / "corpus" / "check" / "holds-2legs-000" / "spec.yaml"


@pytest.fixture(scope="module")
def small():
    return hexnet.compile(hexnet.load(SMALL))


def test_bounded_delay_search_counts_are_exact(small):
    """max_delay 1 keeps the ages of messages in flight: the state space is exactly this large."""
    ex = explore(Model(small, max_delay=1))
    assert (ex.states, ex.transitions, ex.depth) == (5739, 17821, 69)
    assert explore(Model(small, max_delay=0)).states == 150


def test_bounded_delay_encoding_round_trips(small):
    """Every state reached with ages decodes back to itself (its relevant part), ages included."""
    m = Model(small, max_delay=1)
    level, seen = [m.initial()], set()
    assert len(m.initial().ages) == len(m._tracked) and not any(map(any, m.initial().ages))
    for _ in range(12):
        nxt = []
        for s in level:
            raw = m.encode(s)
            if raw in seen:
                continue
            seen.add(raw)
            back = m.decode(raw)
            assert m.encode(back) == raw and back.ages == s.ages
            assert (back.net.phase, back.net.bump, back.net.mem) == (s.net.phase, s.net.bump, s.net.mem)
            assert [back.net.chans[e] for e in m.relevant_edges] == [s.net.chans[e] for e in m.relevant_edges]
            nxt += [t for _, t, _ in m.successors(s)]
        level = nxt
    assert any(any(a) for s in level for a in s.ages)  # some message was overtaken by a world event


@pytest.fixture(scope="module")
def tripod():
    return hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "hexapod_tripod.yaml"))


def test_symmetric_search_counts_are_exact(tripod):
    """The front/back automorphism of the tripod network nearly halves the stored states, to exactly this
    (30 levels deep; the whole graph is 7,452 states against 13,779, tests/property/test_reductions.py)."""
    reduced = explore(Model(tripod), Budget(max_depth=30))
    full = explore(Model(tripod, symmetry=False), Budget(max_depth=30))
    assert (reduced.states, reduced.transitions, reduced.depth, reduced.frontier) == (989, 3612, 30, 9)
    assert (full.states, full.transitions, full.depth, full.frontier) == (1744, 6328, 30, 13)
    assert reduced.findings == full.findings == {}


def test_orbit_is_the_least_encoding_of_the_state_and_its_image(tripod):
    """orbit() (a byte permutation of the encoding) equals the least encoding of the mapped states."""
    from verify.symmetry import apply

    m = Model(tripod)
    (auto,) = m.symmetry.group
    level, seen, checked = [m.initial()], set(), 0
    for _ in range(30):
        nxt = []
        for s in level:
            raw = m.encode(s)
            if raw in seen:
                continue
            seen.add(raw)
            image = m.encode(apply(m, auto, s))
            assert m.orbit(s, raw) == min(raw, image)
            assert m.orbit(apply(m, auto, s), image) == m.orbit(s, raw)
            checked += raw != image
            nxt += [t for _, t, _ in m.successors(s)]
        level = nxt
    assert checked > 10  # most states are not their own image


# -- bump response: a reflex that needs two deliveries (free_leg -> reflex -> move_body) ---------------
_DIRECT_INHIBIT = '''  - from: "free_leg[i]"
    to: "move_body"
    kind: "inhibit"
    for: "i in legs"
    when: "bump(i)"
'''
_VIA_RELAY = '''  - {from: "free_leg[i]", to: reflex, kind: exhibit, for: "i in legs", when: "bump(i)"}
  - {from: reflex, to: move_body, kind: inhibit}
'''


def _relayed_reflex(bound: int) -> Model:
    text = SMALL.read_text(encoding="utf-8")
    assert _DIRECT_INHIBIT in text
    text = text.replace(_DIRECT_INHIBIT, _VIA_RELAY)
    text = text.replace("  lower_legs: {}\n", "  lower_legs: {}\n  reflex: {kind: generic}\n")
    text = text.replace("response_bound: 1", f"response_bound: {bound}")
    return Model(hexnet.compile(hexnet.loads(text, f"<relayed reflex, bound {bound}>")))


def test_bump_response_within_the_bound_records_the_steps_it_took(small):
    m = Model(small)
    assert explore(m, response_movers=m.sem.movers).bump_response == 1  # the direct inhibit: one delivery
    for bound in (2, 3):
        m = _relayed_reflex(bound)
        ex = explore(m, response_movers=m.sem.movers)
        assert "bump-response" not in ex.findings and ex.bump_response == 2


def test_bump_response_beyond_the_bound_is_a_located_finding():
    m = _relayed_reflex(1)
    ex = explore(m, response_movers=m.sem.movers)
    assert ex.bump_response == 0
    f = ex.findings["bump-response"]
    assert f == Finding("bump-response", "after a bump on leg 1, move_body is inhibited within 1 network steps",
                        4, 4, "no schedule of 1 deliveries stops move_body", 0)
    assert explore(m).findings.keys() == ex.findings.keys() - {"bump-response"}  # only asked for


def test_event_classes_tell_events_apart():
    """The unit of fairness: two different events never share a class."""
    events = [Event.deliver(0), Event.deliver(1), Event.sense(Percept.LIFT, 0), Event.sense(Percept.LIFT, 1),
              Event.sense(Percept.CLEAR, 0), Event.sense(Percept.STROKE_DONE, node="move_body"),
              Event.sense(Percept.STROKE_DONE, node="move_body_2"), Event.advance("raise_legs", (0,)),
              Event.advance("raise_legs", (1,)), Event.advance("raise_legs_2", (0,)),
              Event.set_gait("raise_legs", "wave"), Event.set_gait("raise_legs", "tripod"),
              Event.set_gait("raise_legs_2", "wave"), Event.operator("support", True),
              Event.operator("roll", True)]  # (a toggle: only one of enable/disable is ever possible)
    classes = [event_class(ev) for ev in events]
    assert len(set(classes)) == len(events)
    assert event_class(Event.sense(Percept.LIFT, 0)) == event_class(Event.sense(Percept.LIFT, 0))


def test_a_kept_graph_is_never_symmetry_reduced(tripod):
    """Liveness follows one leg, which an automorphism moves: with keep_graph every state is its own."""
    kept = explore(Model(tripod), Budget(max_depth=30), keep_graph=True)
    assert (kept.states, kept.transitions) == (1744, 6328)
    assert len(kept.index) == kept.states and len(kept.edges) == kept.transitions


def test_the_memory_limit_is_traced_only_when_asked(small):
    # (not named *memory_budget*: the mutation selection leaves out test_verify's slow memory-budget test)
    ex = explore(Model(small), Budget(max_memory=1))
    assert (ex.complete, ex.stopped_by) == (False, "max-memory") and ex.peak_bytes > 0
    free = explore(Model(small))
    assert free.complete and free.stopped_by is None and free.peak_bytes == 0


def test_the_search_index_is_kept_only_with_the_graph(small):
    assert explore(Model(small)).index is None
    kept = explore(Model(small), keep_graph=True)
    assert kept.index is not None and sorted(kept.index.values()) == list(range(kept.states))


def test_symmetry_with_message_ages_maps_whole_states(tripod):
    """With ages (max_delay 1) orbit() maps the state itself, the initial one included."""
    reduced = explore(Model(tripod, max_delay=1), Budget(max_depth=12))
    full = explore(Model(tripod, max_delay=1, symmetry=False), Budget(max_depth=12))
    assert (reduced.states, reduced.transitions, reduced.frontier) == (677, 1640, 86)
    assert (full.states, full.transitions, full.frontier) == (1312, 3167, 166)


def test_a_violation_of_the_initial_state_is_found_at_depth_zero():
    text = SMALL.read_text(encoding="utf-8").replace('min_margin: "0.025 m"', 'min_margin: "5 m"')
    ex = explore(Model(hexnet.compile(hexnet.loads(text, "<a 5 m margin>"))))
    assert ex.findings["cog-in-support"] == Finding("cog-in-support", "stable", 0, 0)


@pytest.mark.parametrize("timeout,expected", [
    (0.5, (9, 8, 6, 2)), (1.5, (17, 18, 8, 5)), (2.0, (17, 18, 8, 5)), (2.5, (23, 29, 9, 6)), (3.5, (29, 40, 10, 7)),
    (4.5, (33, 51, 11, 6)), (5.5, (37, 61, 12, 3)),
])
def test_budgets_are_looked_at_every_16_expansions_or_transitions(small, monkeypatch, timeout, expected):
    """A clock that ticks once per reading: the n-th look at the budget sees n seconds gone, so the
    search stops at exactly the first look at or after ``timeout``, with exactly this partial coverage."""
    import verify.search as search

    ticks = itertools.count(1000)  # not from 0: the time spent is the reading minus the start's
    monkeypatch.setattr(search.time, "perf_counter", lambda: float(next(ticks)))
    ex = explore(Model(small), Budget(timeout=timeout))
    assert (ex.states, ex.transitions, ex.depth, ex.frontier) == expected
    assert (ex.complete, ex.stopped_by) == (False, "timeout")


@pytest.mark.parametrize("cap,expected", [(10, (10, 9, 6, 3)), (40, (40, 66, 15, 2)), (100, (100, 165, 39, 5))])
def test_max_states_stops_at_exactly_the_cap(small, cap, expected):
    ex = explore(Model(small), Budget(max_states=cap))
    assert (ex.states, ex.transitions, ex.depth, ex.frontier) == expected
    assert (ex.complete, ex.stopped_by) == (False, "max-states")


def test_deadlock_and_fifo_findings_are_the_first_ones_exactly():
    """The first (shallowest) deadlock and FIFO overflow are kept, each with its text and location
    (violated-4legs-819 deadlocks again deeper: at state 20, depth 6)."""
    stuck = explore(Model(hexnet.compile(hexnet.load(ROOT / "tests/corpus/check/violated-2legs-765/spec.yaml"))))
    assert stuck.states == 12
    assert stuck.findings["no-deadlock"] == Finding(
        "no-deadlock", "some step of the network or the robot is always possible", 8, 6,
        "nothing can happen but a bump or a slip: the network and the robot are stuck")
    two = explore(Model(hexnet.compile(hexnet.load(ROOT / "tests/corpus/check/violated-4legs-819/spec.yaml"))))
    assert two.states == 27 and (two.findings["no-deadlock"].state, two.findings["no-deadlock"].depth) == (19, 5)
    tiny = explore(Model(hexnet.compile(hexnet.load(ROOT / "tests/specs/mutants/tiny_fifo.yaml"))))
    assert tiny.states == 3777
    assert tiny.findings == {"bounded-fifo": Finding(
        "bounded-fifo", "free_leg[1] -> contact_leg[1] never holds more than 1 messages", 479, 24,
        "a send found the link's FIFO full", 1)}


def test_a_memory_error_in_the_search_is_an_honest_partial_report(small, monkeypatch):
    m = Model(small)
    calls = itertools.count()
    step = m.sem.step  # every transition the model does not remember comes to it

    def failing_step(state, event):
        if next(calls) == 40:
            raise MemoryError
        return step(state, event)

    monkeypatch.setattr(m.sem, "step", failing_step)
    ex = explore(m)
    assert (ex.complete, ex.stopped_by) == (False, "memory")
    assert (ex.states, ex.transitions, ex.depth, ex.frontier) == (35, 55, 11, 5)  # the 41st network step


def test_explore_leaves_the_garbage_collector_as_it_found_it(small):
    """The search pauses the cyclic GC; afterwards it is on again if it was on, off if it was off."""
    import gc

    assert gc.isenabled()
    explore(Model(small))
    assert gc.isenabled()
    gc.disable()
    try:
        explore(Model(small))
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_stop_on_finding_ends_the_search_after_the_level_that_found_one():
    """arbitration_exhibit breaks free-contact-exclusive one step from the start (and stands unstably at the
    start): asked to stop on a finding, the search expands the initial state only."""
    g = hexnet.compile(hexnet.load(ROOT / "tests/corpus/check/violated-2legs-762/spec.yaml"))
    first = {"cog-in-support": Finding("cog-in-support", "stable", 0, 0),
             "free-contact-exclusive": Finding("free-contact-exclusive",
                                               "active('free_leg[0]') and active('contact_leg[0]')", 1, 1)}
    stopped = explore(Model(g), stop_on_finding=True)
    assert (stopped.states, stopped.transitions, stopped.findings) == (5, 4, first)
    whole = explore(Model(g))
    assert (whole.states, whole.transitions, whole.depth, whole.findings) == (96, 276, 8, first)
    assert (whole.complete, whole.stopped_by, whole.frontier) == (True, None, 0)


def test_a_kept_graph_that_returns_to_the_initial_state_numbers_each_state_once():
    """violated-2legs-762 steps back into its initial state: those transitions end at state 0, and every
    state keeps one number, one parent and one event."""
    g = hexnet.compile(hexnet.load(ROOT / "tests/corpus/check/violated-2legs-762/spec.yaml"))
    ex = explore(Model(g), keep_graph=True)
    assert ex.states == 96 and len(ex.parent) == len(ex.via) == ex.states
    assert sorted(ex.index.values()) == list(range(ex.states))
    assert sum(1 for _, j, _ in ex.edges if j == 0) == 2
    assert all(0 <= ex.parent[j] < j for j in range(1, ex.states))


def test_a_gait_switch_does_not_hide_a_deadlock():
    """Unreduced, with gait switching explored, the operator may switch gaits in every state: a network stuck
    but for that is still deadlocked (violated-2legs-765: lower_legs never signals raise_legs)."""
    g = hexnet.compile(hexnet.load(ROOT / "tests/corpus/check/violated-2legs-765/spec.yaml"))
    ex = explore(Model(g, gaits=("wave", "grouped"), reduce=False, symmetry=False))
    assert (ex.states, ex.transitions) == (99, 249)
    assert ex.findings["no-deadlock"] == Finding(
        "no-deadlock", "some step of the network or the robot is always possible", 55, 11,
        "nothing can happen but a bump or a slip: the network and the robot are stuck")


def test_the_least_margin_is_that_of_the_first_state_standing_on_it(small):
    """Legs 0 and 1 alone stand at the same (worst) margin, first at state 1, then at state 55: the report
    names state 1."""
    m = Model(small)
    ex = explore(m)
    assert ex.supports == {(0, 1): 0, (0,): 1, (1,): 55}
    assert m.inv.margin((0,)) == m.inv.margin((1,)) < m.inv.margin((0, 1))
    assert ex.min_margin == (m.inv.margin((0,)), 1)


def test_the_search_reports_its_time_and_what_it_stores(small):
    """``seconds`` is the search's own wall time; ``stored_bytes`` what its table of digests (here the
    digest -> index map, kept with the graph) and its parent and event arrays hold."""
    import sys
    import time

    t0 = time.perf_counter()
    ex = explore(Model(small), keep_graph=True)
    wall = time.perf_counter() - t0
    assert 0 < ex.seconds <= wall
    assert ex.stored_bytes == (sys.getsizeof(ex.index) + sum(sys.getsizeof(k) for k in ex.index)
                               + len(ex.parent) * ex.parent.itemsize + len(ex.via) * ex.via.itemsize)
    assert len(ex.parent) == len(ex.via) == ex.states == 150


def test_the_memory_budget_is_on_the_heap_held_at_each_look(small, monkeypatch):
    """A heap gauge that grows 1000 bytes per reading (its peak far above): the search stops at the first
    look that sees at least max_memory bytes held, the 3rd, with the partial coverage the 3rd look of the
    timeout test has."""
    import verify.search as search

    readings = itertools.count(1)
    monkeypatch.setattr(search.tracemalloc, "get_traced_memory", lambda: (1000 * next(readings), 10 ** 12))
    ex = explore(Model(small), Budget(max_memory=3000))
    assert (ex.complete, ex.stopped_by) == (False, "max-memory")
    assert (ex.states, ex.transitions, ex.depth, ex.frontier) == (23, 29, 9, 6)


def test_a_free_gait_that_may_repeat_a_leg_is_live_only_under_the_progress_rule():
    """The 2-leg corpus network in the free gait without its last-leg memory: raise_legs may recover leg 1
    again and again. Under the runtime's progress rule (strong fairness of raise_legs' choice: a leg it
    may lift infinitely often is lifted; the free gait lifts the most limiting leg) every leg recovers,
    and the verdict names that assumption; without that fairness (the cycle below) leg 0 would starve."""
    from verify.check import Options, check
    from verify.liveness import fair_lasso
    from verify.model import Model
    from verify.search import explore

    text = SMALL.read_text(encoding="utf-8")
    gait = '      gait:\n        default: "wave"\n        choices:\n          ["wave", "free"]\n'
    assert gait in text
    text = text.replace(gait, gait.replace('"wave"', '"free"', 1) + "      remember_last: {default: false}\n")
    graph = hexnet.compile(hexnet.loads(text, "<free gait, remember_last false>"))
    v = check(graph, Options(properties=("every-leg-recovers",), gaits=("free",)))
    (r,) = v.properties
    assert (v.verdict, r.name, r.holds) == ("holds", "every-leg-recovers", True)
    assert any("strong fairness of raise_legs' choice" in a for a in v.assumptions)
    ex = explore(Model(graph, gait="free"), keep_graph=True)
    assert fair_lasso(ex, 0) is None  # the cycle recovering leg 1 forever passes states offering leg 0