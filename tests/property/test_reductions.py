"""Reduced and unreduced search agree: slicing, the late gait choice, the compact encoding and symmetry.

``Options(reduce=False)`` (``hexnet check --no-reduce``) keeps every link, explores
crumbling apart from slipping, lets a gait be chosen at any moment and uses no
symmetry. Every verdict must be the same with and without; symmetry must in
addition be a true automorphism of the model, transition by transition.
"""

from __future__ import annotations

import os
import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings

import hexnet
from hexnet.testing.strategies import spec_documents, to_yaml
from verify.check import Options, check
from verify.model import Model
from verify.search import Budget, explore
from verify.symmetry import apply

SAFETY = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
          "no-deadlock", "bounded-fifo")
TRIPOD = "tests/specs/hexapod_tripod.yaml"


def _verdicts(graph, reduce: bool, props: tuple[str, ...]) -> dict[str, bool | None]:
    v = check(graph, Options(properties=props, budget=Budget(max_states=6_000), reduce=reduce))
    return {p.name: p.holds for p in v.properties}


@settings(max_examples=200 if os.environ.get("HEXNET_SOAK") else 15, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(doc=spec_documents(min_legs=2, max_legs=3))
def test_reduced_and_unreduced_verdicts_agree(doc):
    doc["messages"] = {"max_delay": 0}
    graph = hexnet.compile(hexnet.loads(to_yaml(doc), "<random>"))
    props = SAFETY + (("gait-switching",) if graph.gaits else ())
    reduced, unreduced = _verdicts(graph, True, props), _verdicts(graph, False, props)
    # A violation is decided within any budget; a property that holds only once the search is complete.
    decided = [p for p in props if reduced[p] is not None and unreduced[p] is not None]
    event(f"{len(decided)} of {len(props)} properties decided by both")
    assert {p: reduced[p] for p in decided} == {p: unreduced[p] for p in decided}
    assert all(reduced[p] is not None for p in props if unreduced[p] is not None)  # reduced never knows less


@pytest.fixture(scope="module")
def tripod():
    return hexnet.compile(hexnet.load(TRIPOD))


def test_symmetry_is_verified_not_assumed(tripod):
    shipped = Model(hexnet.compile(hexnet.load("spec/hexapod.yaml")))
    assert shipped.symmetry.group == ()  # the tetrapod pairs and the wave order break every candidate
    reasons = [r for _, r in shipped.symmetry.rejected]
    assert any("tetrapod" in r for r in reasons) and any("wave" in r for r in reasons)
    legs = [a.legs for a in Model(tripod).symmetry.group]
    assert legs == [(2, 1, 0, 5, 4, 3)]  # front/back; the mirror is refused (raise_legs' first pick)


@pytest.mark.parametrize("path", [TRIPOD, "spec/dante2.yaml"])
def test_every_automorphism_maps_transitions_onto_transitions(path):
    model = Model(hexnet.compile(hexnet.load(path)))
    assert model.symmetry.group
    rnd = random.Random(5)
    s = model.initial()
    for _ in range(400):
        succ = [t for _, t, _ in model.successors(s)]
        for auto in model.symmetry.group:
            image = apply(model, auto, s)
            assert {model.encode(apply(model, auto, t)) for t in succ} == \
                   {model.encode(t) for _, t, _ in model.successors(image)}
        s = rnd.choice(succ)


def test_symmetric_search_stores_fewer_states_with_the_same_verdicts(tripod):
    with_sym, without = explore(Model(tripod)), explore(Model(tripod, symmetry=False))
    assert with_sym.states < 0.6 * without.states
    assert set(with_sym.findings) == set(without.findings) == set()
    assert with_sym.min_margin[0] == pytest.approx(without.min_margin[0])


def test_symmetric_search_finds_the_same_shortest_violation():
    """A margin the tripod stance cannot keep: both searches fail it first at the same depth."""
    text = Path(TRIPOD).read_text(encoding="utf-8").replace("min_margin: 0.025 m", "min_margin: 0.2 m")
    graph = hexnet.compile(hexnet.loads(text, "<tripod, 0.2 m margin>"))
    assert Model(graph).symmetry.group
    a, b = explore(Model(graph)), explore(Model(graph, symmetry=False))
    assert set(a.findings) == set(b.findings) and "cog-in-support" in a.findings
    assert all(a.findings[p].depth == b.findings[p].depth for p in a.findings)


@pytest.mark.parametrize("path,delay", [("spec/hexapod.yaml", 0), ("spec/hexapod.yaml", 2),
                                        ("spec/dante2.yaml", 0)])
def test_the_compact_encoding_is_exact(path, delay):
    model = Model(hexnet.compile(hexnet.load(path)), max_delay=delay)
    rnd = random.Random(2)
    s = model.initial()
    for _ in range(600):
        raw = model.encode(s)
        d = model.decode(raw)
        assert model.encode(d) == raw
        assert [model.encode(t) for _, t, _ in model.successors(d)] == \
               [model.encode(t) for _, t, _ in model.successors(s)]
        s = rnd.choice([t for _, t, _ in model.successors(s)])
