"""Tests written to kill mutants of the transition function (hexnet.semantics) that the rest of the
focused selection let survive (docs/mutation.md). Each asserts behaviour of the semantics."""

from __future__ import annotations

from pathlib import Path

import pytest

import hexnet
from hexnet.errors import SemanticsError
from hexnet.semantics import Event, EventKind, Percept, Semantics
from hexnet.vocabulary import Phase

ROOT = Path(__file__).resolve().parents[2]
HEXAPOD = ROOT / "tests" / "specs" / "hexapod_paper_literal.yaml"


@pytest.fixture(scope="module")
def graph():
    return hexnet.compile(hexnet.load(HEXAPOD))


@pytest.fixture
def sem(graph):
    # Built per test, not per module: mutmut maps a test to Semantics.__init__ only if the test builds one.
    return Semantics(graph)


def _deliver_all(sem, s):
    for _ in range(10_000):
        pending = [e for e in range(sem.n_edges) if s.chans[e]]
        if not pending:
            return s
        s = sem.step(s, Event.deliver(pending[0]))
    raise AssertionError("does not quiesce")


def test_raised_and_lowered_follow_the_selected_group(sem):
    s = sem.initial(quiescent=True)
    rl = sem.view(s, "raise_legs")
    group = s.mem[sem.index["raise_legs"]].group
    assert group and not rl.raised()
    low = sem.view(s, "lower_legs")
    assert not low.lowered() and not low.lowering(group[0])  # lower_legs inactive: nothing captured
    for leg in group:
        s = _deliver_all(sem, sem.step(s, Event.sense(Percept.LIFT, leg)))
    assert not sem.view(s, "raise_legs").raised()  # lifting, not yet free
    for leg in group[:-1]:
        s = _deliver_all(sem, sem.step(s, Event.sense(Percept.CLEAR, leg)))
    assert not sem.view(s, "raise_legs").raised()  # one leg of the group is still lifting
    s = _deliver_all(sem, sem.step(s, Event.sense(Percept.CLEAR, group[-1])))
    assert all(s.phase[i] is Phase.FREE for i in group)
    assert sem.view(s, "raise_legs").raised()


def test_lowered_holds_once_every_captured_leg_supports(sem):
    """Walk the wave cycle until lower_legs captures the legs it places; lowered() follows their phases."""
    s = sem.initial(quiescent=True)
    low_k = sem.index["lower_legs"]
    seen_lowering = seen_lowered = False
    for _ in range(400):
        low = s.mem[low_k].lowering
        v = sem.view(s, "lower_legs")
        if low is not None:
            assert v.lowered() == all(s.phase[i] is Phase.SUPPORT for i in low)
            assert all(v.lowering(i) == (i in low) for i in range(sem.legs))
            seen_lowering |= bool(low) and not v.lowered()
            seen_lowered |= bool(low) and v.lowered()
        else:
            assert not v.lowered() and not any(v.lowering(i) for i in range(sem.legs))
        if seen_lowering and seen_lowered:
            break
        events = sem.enabled(s, environment=False)
        percepts = [ev for ev in events if ev.kind is EventKind.PERCEPT]  # the robot first, then messages
        s = sem.step(s, (percepts or events)[0])
    assert seen_lowering and seen_lowered


@pytest.mark.parametrize("event,text", [
    (Event.sense(Percept.LIFT, 0), "percept lift leg 0"),
    (Event.sense(Percept.CLEAR, 1), "percept clear leg 1"),
    (Event.sense(Percept.STROKE_DONE, node="move_body"), "percept stroke_done move_body"),
    (Event.sense(Percept.SLIP), "percept slip"),
    (Event.operator("support", True), "operator enables support"),
    (Event.operator("support", False), "operator disables support"),
    (Event.advance("raise_legs", (2, 5)), "raise_legs advances to legs [2, 5]"),
    (Event.set_gait("raise_legs", "wave"), "raise_legs gait set to wave"),
    (Event.deliver(3), "deliver link #3"),
])
def test_describe_is_exact(event, text):
    assert event.describe() == text


def test_advancing_a_node_that_is_not_raise_legs_names_it(sem):
    s = sem.initial(quiescent=True)
    with pytest.raises(SemanticsError, match=r"^'move_body' is not a raise_legs behavior$"):
        sem.step(s, Event.advance("move_body", (0,)))
    with pytest.raises(SemanticsError, match=r"^None is not a raise_legs behavior$"):
        sem.step(s, Event(EventKind.SET_GAIT, node=None, gait="wave"))


def test_a_redundant_operator_toggle_says_what_the_operator_already_does(sem):
    s = sem.initial(quiescent=True)
    with pytest.raises(SemanticsError, match=r"^the operator already enables support$"):
        sem.step(s, Event.operator("support", True))
    off = sem.step(s, Event.operator("support", False))
    with pytest.raises(SemanticsError, match=r"^the operator already disables support$"):
        sem.step(off, Event.operator("support", False))


def test_free_gait_never_lifts_the_leg_it_just_recovered(sem):
    """raise_legs remembers the group it recovered: no advance candidate repeats one of its legs."""
    s = sem.initial(gait="free", quiescent=True)
    k = sem.index["raise_legs"]
    advances = 0
    for _ in range(600):
        events = sem.enabled(s, environment=False)
        adv = [ev for ev in events if ev.kind is EventKind.ADVANCE]
        if adv:
            last = set(s.mem[k].group)
            assert last and all(not set(ev.group) & last for ev in adv)
            assert len(adv) > 1  # the free gait has a choice
            advances += 1
            if advances == 3:
                return
        percepts = [ev for ev in events if ev.kind is EventKind.PERCEPT]
        s = sem.step(s, (adv or percepts or events)[-1])
    raise AssertionError("raise_legs never advanced")


def test_a_capacity_below_one_is_refused_with_its_reason(sem):
    from hexnet.errors import UsageError

    with pytest.raises(UsageError, match=r"^message capacity must be at least 1$"):
        Semantics(sem.graph, capacity=0)


def test_a_send_into_a_full_fifo_cancels_exactly_the_undelivered_last_message():
    """The 2-leg corpus network with two-message FIFOs and unbounded delay: whenever a step (a delivery's
    settle or a percept's) changes what a sender wants while its FIFO is full, the last, undelivered message
    is cancelled, one only, and the state records that it coalesced, for good."""
    from verify.model import Model

    text = (ROOT / "tests/corpus/check/holds-2legs-000/spec.yaml").read_text(encoding="utf-8")
    assert "capacity: 4" in text
    model = Model(hexnet.compile(hexnet.loads(text.replace("capacity: 4", "capacity: 2"), "<2 legs, 2>")),
                  max_delay=None)
    sem = model.sem
    level, seen, by_kind, sticky = [model.initial()], set(), set(), 0
    for _ in range(11):
        nxt = []
        for s in level:
            raw = model.encode(s)
            if raw in seen:
                continue
            seen.add(raw)
            for ev in model.events(s):
                t = sem.step(s.net, ev)
                for e in range(sem.n_edges):
                    popped = ev.kind is EventKind.DELIVER and ev.edge == e
                    kept = len(s.net.chans[e]) - popped
                    if len(t.chans[e]) < kept:  # a cancellation
                        assert kept == sem.capacity and len(t.chans[e]) == kept - 1
                        assert t.chans[e] == s.net.chans[e][popped:-1] and t.out[e] != s.net.out[e]
                        assert t.coalesced
                        by_kind.add(ev.kind)
                if t.coalesced:
                    for later in sem.enabled(t, environment=False):
                        assert sem.step(t, later).coalesced  # once coalesced, always
                        sticky += 1
                nxt.append(model.step(s, ev)[0])
        level = nxt
    assert by_kind == {EventKind.DELIVER, EventKind.PERCEPT} and sticky


def test_refused_events_say_why(sem):
    s = sem.initial(quiescent=True)
    with pytest.raises(SemanticsError, match=r"^nothing to deliver on link #3$"):
        sem.step(s, Event.deliver(3))
    with pytest.raises(SemanticsError, match=r"^raise_legs cannot advance to \[0, 1\] now$"):
        sem.step(s, Event.advance("raise_legs", (0, 1)))
    with pytest.raises(SemanticsError, match=r"^unknown gait 'zigzag'$"):
        sem.step(s, Event.set_gait("raise_legs", "zigzag"))
    with pytest.raises(SemanticsError, match=r"^percept clear is not possible on leg 0 now$"):
        sem.step(s, Event.sense(Percept.CLEAR, 0))
    with pytest.raises(SemanticsError, match=r"^the operator does not exhibit 'move_body'$"):
        sem.step(s, Event.operator("move_body", True))
    with pytest.raises(SemanticsError, match=r"^unknown gait 'zigzag'$"):
        sem.initial("zigzag")


def test_a_gait_switch_waits_for_a_slipped_leg_of_the_new_gaits_group(sem):
    """raise_legs placing wave's group (5,) with tripod pending: the switch goes to tripod's first group that
    repeats no leg, (0, 2, 4) here, but not while leg 0, slipped, is still being placed."""
    from dataclasses import replace

    from hexnet.semantics import RaiseMemory, Stage

    s = sem.initial(quiescent=True)
    k = sem.index["raise_legs"]
    first = next(g for g in sem.gait_groups["tripod"] if 5 not in g)
    placing = RaiseMemory("wave", (5,), Stage.LOWER, False, (), "tripod")
    mem = list(s.mem)
    mem[k] = placing
    ready = replace(s, mem=tuple(mem))
    assert sem.active(ready, "raise_legs")
    advances = [ev for ev in sem.enabled(ready, environment=False) if ev.kind is EventKind.ADVANCE]
    assert [ev.group for ev in advances] == [first]
    phase = list(ready.phase)
    phase[first[0]] = Phase.LOWERING
    slipped = replace(ready, phase=tuple(phase))
    assert not [ev for ev in sem.enabled(slipped, environment=False) if ev.kind is EventKind.ADVANCE]


def test_a_gait_switch_keeps_the_coalesced_mark(sem):
    """A state that once coalesced stays marked through a change of raise_legs' memory (a gait switch)."""
    from dataclasses import replace

    s = sem.initial(quiescent=True)
    switch = Event.set_gait("raise_legs", "tripod")
    assert sem.step(replace(s, coalesced=True), switch).coalesced
    assert not sem.step(s, switch).coalesced


def test_without_remember_last_the_free_gait_may_lift_the_leg_it_just_recovered():
    """remember_last: false on raise_legs: the next free-gait choice may repeat the group just recovered."""
    sem = Semantics(hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "mutants" / "no_last_leg_memory.yaml")))
    s = sem.initial(quiescent=True)
    k = sem.index["raise_legs"]
    for _ in range(600):
        events = sem.enabled(s, environment=False)
        adv = [ev for ev in events if ev.kind is EventKind.ADVANCE]
        if adv and s.mem[k].group:
            assert s.mem[k].group in [ev.group for ev in adv]
            return
        percepts = [ev for ev in events if ev.kind is EventKind.PERCEPT]
        s = sem.step(s, (adv or percepts or events)[-1])
    raise AssertionError("raise_legs never advanced twice")


def test_raise_legs_without_a_gait_parameter_starts_in_the_free_gait():
    """mini's raise_legs declares no gait: it starts in the free gait (not in a gait named after nothing),
    with a single supporting leg as its first group."""
    sem = Semantics(hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "mini.yaml")))
    m = sem.initial(quiescent=True).mem[sem.index["raise_legs"]]
    assert (m.gait, m.group) == ("free", (0,))


def test_a_network_that_oscillates_within_a_synchronous_step_is_refused_with_its_reason():
    """arbitration_exhibit: contact_leg exhibits free_leg, which inhibits it back; delivered synchronously the
    messages never come to rest."""
    from hexnet.semantics import Mode

    g = hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "mutants" / "arbitration_exhibit.yaml"))
    with pytest.raises(SemanticsError, match=r"^the network does not settle: its messages oscillate within one step$"):
        Semantics(g, Mode.SYNC).initial()
