"""hexnet.testing.sampling: walk distributions drawn from a seed (issue 16, item 1)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

import hexnet
from hexnet.testing.sampling import (SeededChoices, draw_delays, draw_scenario, draw_switches, draw_terrain,
                                     example_choices, seeded_search)
from hexnet.testing.scenario import Scenario
from hexnet.testing.strategies import from_choices

ROOT = Path(__file__).resolve().parents[2]
GRAPH = hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))


@given(st.integers(0, 2**32), st.integers(0, 1000))
def test_an_example_is_a_function_of_seed_and_index(seed, index):
    """Drawing example (seed, index) twice gives the same scenario, and it survives a file."""
    a = draw_scenario(example_choices(seed, index), GRAPH)
    b = draw_scenario(example_choices(seed, index), GRAPH)
    assert a == b and Scenario.from_json(a.to_json()) == a


def test_examples_differ_between_seeds_and_indices():
    """Each (seed, index) has its own stream: 40 draws give 40 different scenarios."""
    drawn = {draw_scenario(example_choices(s, i), GRAPH).to_json() for s in range(4) for i in range(10)}
    assert len(drawn) == 40


def test_draws_do_not_depend_on_the_process_or_its_hash_seed():
    """The same example drawn in fresh processes with different PYTHONHASHSEED is the same scenario."""
    code = ("import hexnet; from hexnet.testing.sampling import draw_scenario, example_choices; "
            f"g = hexnet.compile(hexnet.load({str(ROOT / 'spec' / 'hexapod.yaml')!r})); "
            "print(draw_scenario(example_choices(7, 3), g).to_json())")
    outs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                           env={"PYTHONHASHSEED": h, "PATH": "/usr/bin:/bin"}).stdout for h in ("0", "1", "987")}
    assert outs == {draw_scenario(example_choices(7, 3), GRAPH).to_json() + "\n"}


@settings(max_examples=50)
@given(st.integers(0, 10**6))
def test_seeded_draws_stay_in_their_declared_bounds(seed):
    """Terrain, delay windows and switches drawn from a seed respect their bounds and orders."""
    c = SeededChoices(seed)
    terrain = draw_terrain(c, ("flat", "rough-step"))
    assert terrain.preset in ("flat", "rough-step") and 0 <= terrain.seed <= 10_000
    delays = draw_delays(c, 12.0, max_delay=0.1, max_loss=0.3)
    assert delays[0].start == 0.0 and [w.start for w in delays] == sorted({w.start for w in delays})
    assert all(0 <= w.max_delay <= 0.1 and 0 <= w.loss <= 0.3 and w.start <= 12.0 for w in delays)
    switches = draw_switches(c, ("wave", "tripod"), 12.0)
    assert [s.t for s in switches] == sorted({s.t for s in switches}) and all(0.5 <= s.t <= 12.0 for s in switches)


def test_seeded_search_returns_the_first_match_and_the_count_tried():
    """The search walks examples in order and says how many it tried; None when the budget runs out."""
    def draw(c):
        return c.integer(0, 9)
    case, tried = seeded_search(draw, lambda v: v == 7, seed=1, budget=500)
    assert case == 7 and tried == next(i + 1 for i in range(500) if draw(example_choices(1, i, name="hexnet.search")) == 7)
    assert seeded_search(draw, lambda v: v > 9, seed=1, budget=20) == (None, 20)


def test_from_choices_gives_a_shrinking_strategy():
    """The same distribution as a hypothesis strategy shrinks to its simplest value: flat ground, seed 0."""
    from hypothesis import find

    assert find(from_choices(draw_terrain), lambda t: True).preset == "flat"
    assert find(from_choices(draw_terrain), lambda t: t.preset == "step").seed == 0


def test_seeded_choices_refuse_empty_ranges():
    import pytest

    with pytest.raises(ValueError):
        SeededChoices(0).integer(3, 2)
    with pytest.raises(ValueError):
        SeededChoices(0).sample(())
