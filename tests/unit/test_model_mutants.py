"""Tests written to kill mutants of the checker's transition system (verify.model) that the rest of the
focused selection let survive (docs/mutation.md). Each asserts behaviour: the assumptions a report states,
state counts, encodings and the verdicts and orbits of reached states."""

from __future__ import annotations

from pathlib import Path

import pytest

import hexnet
from hexnet.semantics import EventKind
from verify.model import Environment, Model
from verify.search import Budget, Finding, explore

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "tests" / "corpus" / "check" / "holds-2legs-000" / "spec.yaml"
TRIPOD = ROOT / "tests" / "specs" / "hexapod_tripod.yaml"

_BUMPS = "a swinging foot may bump terrain at any time"
_SLIPS = "a supporting foot may slip or its foothold crumble at any time"
_GUARD = ", one at a time, and only while its neighbours stand and none of them is selected or exhibited free"
_NONE = "no environment events: the terrain never bumps or slips a foot"


@pytest.fixture(scope="module")
def small():
    return hexnet.compile(hexnet.load(SMALL))


def _with_capacity(path: Path, capacity: int):
    text = path.read_text(encoding="utf-8")
    assert "capacity: 4" in text
    return hexnet.compile(hexnet.loads(text.replace("capacity: 4", f"capacity: {capacity}"),
                                       f"<{path.stem}, capacity {capacity}>"))


def _reached(model: Model, levels: int):
    """The distinct states of the first ``levels`` breadth-first levels (by encoding)."""
    level, seen, out = [model.initial()], set(), []
    for _ in range(levels):
        nxt = []
        for s in level:
            raw = model.encode(s)
            if raw in seen:
                continue
            seen.add(raw)
            out.append(s)
            nxt += [t for _, t, _ in model.successors(s)]
        level = nxt
    return out


@pytest.mark.parametrize("bumps,slips,guarded,expected", [
    (True, True, True, [_BUMPS, _SLIPS + _GUARD]),
    (True, True, False, [_BUMPS, _SLIPS]),
    (True, False, True, [_BUMPS]),
    (False, True, True, [_SLIPS + _GUARD]),
    (False, True, False, [_SLIPS]),
    (False, False, True, [_NONE]),
    (False, False, False, [_NONE]),
])
def test_the_environment_states_its_assumptions_exactly(bumps, slips, guarded, expected):
    """The assumptions every verdict is stated under (report, Promela, SPIN), word for word."""
    assert Environment(bumps=bumps, slips=slips, guarded_slips=guarded).assumptions() == expected


def test_message_ages_grow_by_one_per_world_event(small):
    """With max_delay 2 a message may be overtaken by two world events: ages 0, 1 and 2 are all reached,
    and the bounded search has exactly this many states."""
    m = Model(small, max_delay=2)
    ages = {a for s in _reached(m, 8) for fifo in s.ages for a in fifo}
    assert ages == {0, 1, 2}
    ex = explore(Model(small, max_delay=2), Budget(max_depth=8))
    assert (ex.states, ex.transitions, ex.frontier) == (65, 94, 25)


def test_a_cancelled_message_takes_its_age_with_it():
    """A full one-message FIFO cancels the undelivered opposite message: the ages kept are those of the
    messages still in flight, one per message, and the bounded search has exactly this many states."""
    tiny = hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "mutants" / "tiny_fifo.yaml"))
    m = Model(tiny, max_delay=1)
    cancelled = 0
    for s in _reached(m, 6):
        for idx, e in enumerate(m._tracked):
            assert len(s.ages[idx]) == len(s.net.chans[e])
        for ev, t, overflow in m.successors(s):
            cancelled += bool(overflow)
            assert [len(a) for a in t.ages] == [len(t.net.chans[e]) for e in m._tracked]
            # the links reported overflowed are exactly those whose FIFO lost a message it did not deliver
            popped = ev.edge if ev.kind is EventKind.DELIVER else -1
            assert overflow == [e for e in m._tracked
                                if len(t.net.chans[e]) < len(s.net.chans[e]) - (e == popped)]
    assert cancelled
    ex = explore(Model(tiny, max_delay=1), Budget(max_depth=6))
    assert (ex.states, ex.transitions, ex.frontier) == (369, 750, 122)
    assert set(ex.findings) == {"bounded-fifo"}


def test_long_fifos_are_encoded_exactly(small):
    """Capacity 8 does not fit a FIFO in one byte (the marshal encoding): every state decodes back to itself
    and the search sees the same 150 states as with capacity 4 (no FIFO of this network holds more)."""
    m = Model(_with_capacity(SMALL, 8))
    states = _reached(m, 40)
    assert len(states) > 50
    for s in states:
        raw = m.encode(s)
        back = m.decode(raw)
        assert m.encode(back) == raw
        assert (back.net.phase, back.net.bump, back.net.mem) == (s.net.phase, s.net.bump, s.net.mem)
        for e in m.relevant_edges:
            assert (back.net.regs[e], back.net.out[e], back.net.chans[e]) == (s.net.regs[e], s.net.out[e],
                                                                              s.net.chans[e])
    ex = explore(Model(_with_capacity(SMALL, 8)))
    assert (ex.states, ex.transitions, ex.depth) == (150, 255, 62)


def test_orbit_without_automorphisms_is_the_state_itself(small):
    """No symmetry asked for, or none verified (the 2-leg corpus network has none): a state's key is its own."""
    for m in (Model(hexnet.compile(hexnet.load(TRIPOD)), symmetry=False), Model(small)):
        assert m.symmetry is None or not m.symmetry.group
        for s in _reached(m, 10):
            raw = m.encode(s)
            assert m.orbit(s, raw) == raw


def test_orbit_with_long_fifos_is_the_least_encoding_of_the_state_and_its_image():
    """Capacity 8 (the marshal encoding, not a byte permutation): orbit() maps the state itself."""
    from verify.symmetry import apply

    m = Model(_with_capacity(TRIPOD, 8))
    (auto,) = m.symmetry.group
    moved = 0
    for s in _reached(m, 20):
        raw = m.encode(s)
        image = m.encode(apply(m, auto, s))
        assert m.orbit(s, raw) == min(raw, image)
        moved += raw != image
    assert moved > 10
    ex = explore(Model(_with_capacity(TRIPOD, 8)), Budget(max_depth=30))
    assert (ex.states, ex.transitions, ex.frontier) == (989, 3612, 9)  # as with capacity 4


def test_remembered_verdicts_are_those_of_the_state():
    """no_last_leg_memory recovers leg 0 twice: states that differ only in raise_legs' memory (which leg was
    recovered last) have different verdicts, so the first violation is found at its shallowest depth."""
    g = hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "mutants" / "no_last_leg_memory.yaml"))
    m = Model(g)
    for s in _reached(m, 20):
        assert m.violations(s.net) == m.inv.violations(s.net)
    ex = explore(Model(g), Budget(max_depth=20))
    assert ex.findings == {"no-leg-recovered-twice": Finding(
        "no-leg-recovered-twice", "recovering(0) and recovered_last(0)", 280, 18)}


def test_a_network_with_few_links_decodes_exactly():
    """mini without its inhibits has 13 relevant links, fewer than the 16 bytes of phases, bumps and memory
    that come first in an encoding: every state still decodes back to itself, and the search sees 4 states."""
    text = (ROOT / "tests" / "specs" / "mini.yaml").read_text(encoding="utf-8")
    inhibit = '  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in legs"}\n'
    assert inhibit in text
    g = hexnet.compile(hexnet.loads(text.replace(inhibit, ""), "<mini without inhibits>"))
    m = Model(g)
    assert len(m.relevant_edges) == 13 < 2 * m.sem.legs + 4
    for s in _reached(m, 5):
        raw = m.encode(s)
        back = m.decode(raw)
        assert m.encode(back) == raw and back.net.regs == s.net.regs and back.net.out == s.net.out
        assert back.net.chans == s.net.chans
    ex = explore(Model(g))
    assert (ex.states, ex.transitions, ex.depth) == (4, 6, 1)


def test_long_fifo_encodings_do_not_depend_on_how_tuples_are_shared(small):
    """A state's key must be a function of its value: equal FIFO contents held as one shared tuple or as
    equal copies encode alike (capacity 8, the marshal encoding)."""
    from hexnet.semantics import NetState
    from verify.model import ModelState

    m = Model(_with_capacity(SMALL, 8))
    compared = 0
    for s in _reached(m, 40):
        net = s.net
        shared: dict = {}
        one = tuple(shared.setdefault(c, c) for c in net.chans)  # equal contents: the same object
        copies = tuple(tuple(list(c)) for c in net.chans)  # equal contents: distinct objects
        held = [c for c in net.chans if c]
        if len(set(held)) == len(held):
            continue  # no two links hold the same messages
        for chans in (one, copies):
            twin = ModelState(NetState(net.regs, net.out, chans, net.phase, net.bump, net.mem, net.coalesced),
                              s.ages)
            assert m.encode(twin) == m.encode(s)
        compared += 1
    assert compared > 10


def test_gait_switching_is_explored_exactly(small):
    """With gaits to switch to, the reduced model offers a switch only where the next advance could read it
    (raise_legs placing, active, its group standing, the gait new); the unreduced one whenever it is not a
    no-op. Either way the search sees exactly this many states."""
    reduced = explore(Model(small, gaits=("wave", "free"), symmetry=False))
    assert (reduced.states, reduced.transitions, reduced.depth) == (278, 479, 65)
    plain = explore(Model(small, gaits=("wave", "free"), reduce=False, symmetry=False), Budget(max_depth=20))
    assert (plain.states, plain.transitions, plain.frontier) == (1939, 8823, 370)
    assert explore(Model(small)).states == 150  # no switching asked for
    hexapod = hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))  # four gaits: three switches each time
    plain = explore(Model(hexapod, gaits=("wave", "tetrapod", "tripod", "free"), reduce=False, symmetry=False),
                    Budget(max_depth=6))
    assert (plain.states, plain.transitions, plain.frontier) == (526, 2542, 100)


@pytest.mark.parametrize("env,expected", [
    (Environment(), (150, 255, 62)),
    (Environment(bumps=True, slips=False), (147, 249, 61)),
    (Environment(bumps=False, slips=True), (141, 243, 62)),
    (Environment(bumps=False, slips=False), (138, 237, 61)),
    (Environment(guarded_slips=False), (457, 779, 67)),
])
def test_each_environment_event_is_explored_when_assumed(small, env, expected):
    ex = explore(Model(small, environment=env))
    assert (ex.states, ex.transitions, ex.depth) == expected


def test_an_invariant_over_a_sliceable_behavior_keeps_it_in_the_model():
    """step_leg has no discrete effect, so its links are sliced away, unless an invariant observes it: then
    its links stay and the invariant is decided on its real activation (here it fails at depth 11)."""
    text = SMALL.read_text(encoding="utf-8").replace("invariants:\n", (
        'invariants:\n  - name: "step-leg-only-in-contact"\n    never: "active(step_leg[i]) and not contact(i)"\n'
        '    for: "i in legs"\n'), 1)
    m = Model(hexnet.compile(hexnet.loads(text, "<an invariant on step_leg>")))
    assert len(m.relevant_edges) == len(Model(hexnet.compile(hexnet.load(SMALL))).relevant_edges) + 4
    ex = explore(m)
    assert (ex.states, ex.transitions, ex.depth) == (556, 1584, 79)
    assert ex.findings["step-leg-only-in-contact"] == Finding(
        "step-leg-only-in-contact", "active('step_leg[1]') and (not contact(1))", 23, 11)


def test_a_model_keeps_its_mode_for_the_world_replay(small):
    """verify.world_replay replays asynchronous counterexamples only: it reads the mode off the model."""
    from hexnet.errors import UsageError
    from hexnet.run import make_world
    from hexnet.semantics import Mode
    from hexnet.terrain import make_terrain
    from verify.world_replay import replay_in_world

    world = make_world("kinematic", small, make_terrain("flat", seed=0, size=(6.0, 3.0)))
    assert Model(small).mode is Mode.ASYNC and Model(small, Mode.SYNC).mode is Mode.SYNC
    played = replay_in_world(Model(small), [], world, settle_s=0.1)  # nothing to replay: it only settles
    assert played.stuck is None and played.confirmed == []
    with pytest.raises(UsageError, match="only asynchronous"):
        replay_in_world(Model(small, Mode.SYNC), [], world)


def test_a_one_leg_network_with_a_single_tracked_link_is_checked():
    """mini cut down to one leg and without its inhibit: three links, one of them tracked (raise_legs ->
    free_leg[0]). Stuck at once, free and contact foot both active: exactly these findings, no crash."""
    text = (ROOT / "tests" / "specs" / "mini.yaml").read_text(encoding="utf-8")
    legs = "  legs: 6\n  adjacency: [[0, 1], [1, 2], [3, 4], [4, 5], [0, 3], [1, 4], [2, 5]]\n"
    inhibit = '  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in legs"}\n'
    assert legs in text and inhibit in text
    text = text.replace(legs, "  legs: 1\n  adjacency: []\n").replace(inhibit, "")
    text = text.replace("tripod: [[0, 2, 4], [1, 3, 5]]", "tripod: [[0]]")
    m = Model(hexnet.compile(hexnet.loads(text, "<mini, one leg, no inhibit>")), max_delay=0)
    assert (len(m.relevant_edges), len(m._tracked), len(m.sliced_edges)) == (3, 1, 0)
    for s in _reached(m, 3):
        assert m.decode(m.encode(s)).net == s.net
    ex = explore(m)
    assert (ex.states, ex.transitions) == (1, 0)
    assert sorted(ex.findings) == ["cog-in-support", "free-contact-exclusive", "no-deadlock"]


@pytest.mark.parametrize("capacity,depth,expected", [(7, 9, (141, 309, 52)), (8, 10, (224, 521, 83))])
def test_full_fifos_of_the_largest_capacities_encode_exactly(small, capacity, depth, expected):
    """With unbounded delay the 2-leg network fills a FIFO to capacity within a few steps: 7 messages still
    take one byte (255 contents at most), 8 do not (the marshal encoding); either way every state decodes
    back to itself."""
    m = Model(_with_capacity(SMALL, capacity), max_delay=None)
    full = 0
    for s in _reached(m, depth + 1):
        raw = m.encode(s)
        assert m.encode(m.decode(raw)) == raw
        assert [m.decode(raw).net.chans[e] for e in m.relevant_edges] == [s.net.chans[e] for e in m.relevant_edges]
        full += any(len(c) == capacity and any(c) for c in s.net.chans)
    assert full
    ex = explore(Model(_with_capacity(SMALL, capacity), max_delay=None), Budget(max_depth=depth))
    assert (ex.states, ex.transitions, ex.frontier) == expected


def test_relevance_reaches_back_along_a_chain_of_relays():
    """The bump reflex relayed through two generic behaviors (free_leg -> relay_a -> relay_b -> move_body,
    the first link listed first): both relays are relevant, found over two passes, and the reflex stops
    move_body within three deliveries."""
    direct = ('  - from: "free_leg[i]"\n    to: "move_body"\n    kind: "inhibit"\n    for: "i in legs"\n'
              '    when: "bump(i)"\n')
    relays = ('  - {from: "free_leg[i]", to: relay_a, kind: exhibit, for: "i in legs", when: "bump(i)"}\n'
              '  - {from: relay_a, to: relay_b, kind: exhibit}\n'
              '  - {from: relay_b, to: move_body, kind: inhibit}\n')
    text = SMALL.read_text(encoding="utf-8")
    assert direct in text
    text = text.replace(direct, relays).replace(
        "  lower_legs: {}\n", "  lower_legs: {}\n  relay_a: {kind: generic}\n  relay_b: {kind: generic}\n")
    text = text.replace("response_bound: 1", "response_bound: 3")
    m = Model(hexnet.compile(hexnet.loads(text, "<a reflex through two relays>")))
    assert {m.sem.index["relay_a"], m.sem.index["relay_b"]} <= m.relevant_nodes
    ex = explore(m, response_movers=m.sem.movers)
    assert "bump-response" not in ex.findings and ex.bump_response == 3
