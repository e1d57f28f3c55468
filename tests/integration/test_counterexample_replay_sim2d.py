"""Every invariant counterexample of the seeded bugs reproduces in sim2d too (issue 7, item 3).

The kinematic world's replay of every invariant mutant is tests/integration/test_world_replay.py;
this is the same claim in the physics world, which replays all of them.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import hexnet
from hexnet.run import make_world
from hexnet.terrain import make_terrain
from verify.check import Options, check
from verify.model import Model
from verify.world_replay import replay_in_world

MUTANTS = Path(__file__).resolve().parents[1] / "specs" / "mutants"
EXPECTED = dict(line.split() for line in (MUTANTS / "EXPECTED").read_text().splitlines() if line.strip())
INVARIANT_MUTANTS = sorted(name for name, prop in EXPECTED.items()
                           if prop in ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support"))


def test_the_invariant_mutants_include_the_async_race():
    """late_support (support's inhibit sent only once the neighbour is free) is among the replayed mutants."""
    assert "late_support" in INVARIANT_MUTANTS and "no_support" in INVARIANT_MUTANTS


@pytest.mark.parametrize("name", INVARIANT_MUTANTS)
def test_every_invariant_counterexample_reproduces_in_sim2d(name):
    """The checker's shortest counterexample, played in order on the pymunk robot, breaks the same invariant."""
    prop = EXPECTED[name]
    graph = hexnet.compile(hexnet.load(MUTANTS / f"{name}.yaml"))
    verdict = check(graph, Options(properties=(prop,), first_violation=True))
    cex = verdict.properties[0].counterexample
    events = [step.event for step in cex.steps]
    played = replay_in_world(Model(graph, gait=cex.gait), events, make_world("sim2d", graph, make_terrain("flat", size=(6.0, 3.0))))
    assert played.stuck is None
    assert [n for n, _t, _how in played.confirmed] == list(range(1, len(events) + 1))
    assert prop in played.violated
