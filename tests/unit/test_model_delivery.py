"""The checker's shortcuts around the semantics: deliveries made on encodings from remembered decisions
(Model.deliver), the decision's footprint (Semantics.delivery_reads), and the least image by head (Model.orbit).
Each is compared with the plain route through the semantics on every state reached."""

from __future__ import annotations

import itertools
import random
from pathlib import Path

import pytest

import hexnet
from hexnet.semantics import EventKind, NetState
from verify.model import Model, ModelState
from verify.search import explore
from verify.symmetry import apply

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "tests" / "corpus" / "check" / "holds-2legs-000" / "spec.yaml"


def _graph(path: str | Path):
    return hexnet.compile(hexnet.load(ROOT / path))


def _reachable(m: Model, limit: int):
    """(network, encoding) of the states reached breadth-first, unreduced by symmetry, at most ``limit``."""
    s0 = m.initial()
    raw0 = m.encode(s0)
    seen, level, out = {raw0}, [(s0.net, raw0)], []
    while level and len(out) < limit:
        nxt = []
        for net, raw in level:
            out.append((net, raw))
            for ev in m.events(ModelState(net, ())):
                t, _ = m.successor(net, ev)
                traw = m.encode_after(net, raw, t)
                if traw not in seen:
                    seen.add(traw)
                    nxt.append((t, traw))
        level = nxt
    return out[:limit]


@pytest.mark.parametrize("path", ["spec/hexapod.yaml", "tests/specs/mutants/tiny_fifo.yaml",
                                  "tests/specs/mutants/paper_literal.yaml", "spec/dante2.yaml"])
def test_deliver_is_the_semantics_step_encoded(path):
    """Model.deliver gives the encoding and the overflowed links of Semantics.step's successor, remembered
    decisions and all, on every delivery of the states reached."""
    m = Model(_graph(path))
    assert m.plain
    overflowed = deliveries = 0
    for net, raw in _reachable(m, 6000):
        for ev in m.events(ModelState(net, ())):
            if ev.kind is not EventKind.DELIVER:
                continue
            t, overflow = m.successor(net, ev)
            assert m.deliver(net, raw, ev.edge) == (m.encode_after(net, raw, t), overflow)
            assert m.decode(m.deliver(net, raw, ev.edge)[0]).net.chans[ev.edge] == t.chans[ev.edge]
            deliveries += 1
            overflowed += bool(overflow)
    assert deliveries > 1000
    if "tiny_fifo" in path:
        assert overflowed  # the FIFO rule's full case is exercised


@pytest.mark.parametrize("path", ["spec/hexapod.yaml", "spec/dante2.yaml"])
def test_a_delivery_decides_by_its_footprint_alone(path):
    """Semantics.delivery_wants reads registers only at delivery_reads: flipping any others (activations of
    other behaviors change with them) leaves the memories and the wants as they were."""
    m = Model(_graph(path), symmetry=False)
    sem = m.sem
    rng = random.Random(5)
    states = _reachable(m, 3000)
    checked = 0
    for net, _ in rng.sample(states, 400):
        for e in range(sem.n_edges):
            if not net.chans[e]:
                continue
            head = net.chans[e][0]
            regs = net.regs[:e] + (head,) + net.regs[e + 1:]
            want = sem.delivery_wants(net, regs, e)
            others = [x for x in range(sem.n_edges) if x not in sem.delivery_reads(e)]
            flip = set(rng.sample(others, max(1, len(others) // 2))) if others else set()
            before = NetState(tuple(r ^ (x in flip) for x, r in enumerate(net.regs)), net.out, net.chans,
                              net.phase, net.bump, net.mem)
            after = tuple(r ^ (x in flip) for x, r in enumerate(regs))
            assert sem.delivery_wants(before, after, e) == want
            checked += 1
    assert checked > 400


def test_orbit_is_the_least_image_encoded():
    """Model.orbit (images compared head first, by remembered heads) is the least encoding of the state's images
    under every verified automorphism, mapped one by one."""
    m = Model(_graph("spec/dante2.yaml"))
    assert len(m.symmetry.group) == 3 and m.image_gathers()
    fixed = 0
    for net, raw in _reachable(m, 8000):
        state = ModelState(net, ())
        least = min(raw, *(m.encode(apply(m, a, state)) for a in m.symmetry.group))
        assert m.orbit(state, raw) == least
        fixed += least == raw
    assert 0 < fixed < 8000


def test_the_search_counts_do_not_depend_on_the_shortcuts():
    """The search with symmetry and without visits the numbers of states and transitions it always did."""
    g = _graph("spec/dante2.yaml")
    reduced, plain = explore(Model(g)), explore(Model(g, symmetry=False))
    assert (reduced.states, reduced.transitions, reduced.depth) == (9630, 48151, 151)
    assert plain.states == 36207


def test_a_memory_error_while_delivering_is_an_honest_partial_report():
    """A MemoryError raised by a transition of the search (here the 41st call of Model.deliver or Model.successor,
    which also builds the network of a new state a delivery reached) stops it with what it covered: the states
    stored, the transitions made, and the unexpanded frontier."""
    m = Model(_graph(SMALL))
    calls = itertools.count()
    deliver, successor = m.deliver, m.successor

    def failing(real):
        def call(*args):
            if next(calls) == 40:
                raise MemoryError
            return real(*args)
        return call

    m.deliver, m.successor = failing(deliver), failing(successor)
    ex = explore(m)
    assert (ex.complete, ex.stopped_by) == (False, "memory")
    assert ex.states == len(ex.parent) == len(ex.via)
    assert (ex.states, ex.transitions, ex.depth, ex.frontier) == (21, 25, 9, 6)
