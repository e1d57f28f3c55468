"""Property: random terrains, seeds, message delays and gait switches never break support."""

from __future__ import annotations

from pathlib import Path

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hexnet
from hexnet.kinematics import KinematicWorld
from hexnet.run import simulate
from hexnet.terrain import make_terrain
from hexnet.testing.sampling import seeded_search
from hexnet.testing.strategies import from_choices

ROOT = Path(__file__).resolve().parents[2]
GRAPH = hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))
SAFE = {"wave", "tetrapod", "free"}  # the gaits the mutant's search below walks
GAITS = sorted(SAFE | {"tripod"})


@st.composite
def _gait_plans(draw):
    """A terrain and the gaits walked on it: every gait on every terrain, the tripod among rocks too."""
    preset = draw(st.sampled_from(["flat", "rough", "slope", "step", "rough-slope", "rough-step"]))
    gaits = GAITS
    start = draw(st.sampled_from(gaits))
    switches = draw(st.lists(st.tuples(st.floats(0.1, 1.4), st.sampled_from(gaits)), max_size=3))
    return preset, start, switches


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(plan=_gait_plans(), seed=st.integers(0, 10_000), max_delay=st.sampled_from([0.0, 0.02, 0.05, 0.15]))
def test_random_walks_keep_support_and_stability(plan, seed, max_delay):
    """Whatever the terrain, seed, delays and gait switches (the tripod among rocks too), adjacent legs
    are never both free and the robot never tips."""
    preset, start, switches = plan
    terrain = make_terrain(preset, seed=seed, size=(5.0, 3.0))
    world = KinematicWorld(GRAPH.spec.robot.geometry, terrain)
    result = simulate(GRAPH, world, minutes=1.5, gait=start, switches=sorted(switches), seed=seed,
                      delay=(0.0, max_delay))
    m = result.metrics
    assert not m["tipped_over"]
    names = {v["name"] for v in m["violations"]}
    assert "adjacent-never-both-free" not in names
    assert "cog-in-support" not in names
    assert "no-leg-recovered-twice" not in names


# -- the mutant without support, at runtime ----------------------------------------------------------

MUTANT = hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "hexapod_no_support.yaml"))


class _DeepCrumbles(KinematicWorld):
    """Footholds that give way deeply: the foot was standing on a rock that broke, and hangs ``drop``
    above the ground it must find again (the default world's 1 cm is regained within one tick)."""

    drop = 0.15

    def crumble(self, leg: int, drop: float | None = None) -> bool:
        return super().crumble(leg, self.drop)


def _case(c) -> dict:
    """A deep-crumble walk: terrain, seed, delay bound, start gait, switches, crumble rate and depth."""
    return {"preset": c.sample(("flat", "rough", "slope", "step")), "seed": c.integer(0, 10_000),
            "max_delay": c.sample((0.0, 0.02, 0.05)), "start": c.sample(sorted(SAFE)),
            "switches": [(c.integer(1, 14) / 10, c.sample(sorted(SAFE))) for _ in range(c.integer(0, 3))],
            "rate": c.sample((20.0, 40.0, 60.0)), "drop": c.sample((0.15, 0.2))}


_CASES = from_choices(_case)


def _crumbling_walk(graph, case):
    terrain = make_terrain(case["preset"], seed=case["seed"], size=(5.0, 3.0))
    world = _DeepCrumbles(graph.spec.robot.geometry, terrain)
    world.drop = case["drop"]
    m = simulate(graph, world, minutes=1.5, gait=case["start"], switches=sorted(case["switches"]), seed=case["seed"],
                 delay=(0.0, case["max_delay"]), crumble_rate=case["rate"]).metrics
    return {v["name"] for v in m["violations"]}, m["tipped_over"]


# The searches below draw their cases from a seed (hexnet.testing.sampling), not from hypothesis, whose
# draws depend on what the process has imported (its constant collection). Measured over the seeds 0 to
# 19, the case is found by the 11th draw at most for "differs" (seed 19) and the 33rd for "falls"
# (seed 7); the budgets leave room, and test_search_budgets_hold_for_twenty_seeds (make soak) holds them.
SEARCH_SEED = 0
SEARCH_BUDGET = {"differs": 20, "falls": 50}


def _differs(case) -> bool:
    mutant, _ = _crumbling_walk(MUTANT, case)
    if "adjacent-never-both-free" not in mutant:
        return False
    shipped, _ = _crumbling_walk(GRAPH, case)
    return "adjacent-never-both-free" not in shipped


def _falls(case) -> bool:
    mutant, tipped = _crumbling_walk(MUTANT, case)
    if not (tipped and "adjacent-never-both-free" in mutant):
        return False
    shipped, shipped_tipped = _crumbling_walk(GRAPH, case)
    return not shipped_tipped and "adjacent-never-both-free" not in shipped


_PREDICATES = {"differs": _differs, "falls": _falls}


def test_no_support_mutant_breaks_adjacency_where_the_shipped_spec_does_not():
    """A generated case on which the monitor flags the mutant without support, and not the shipped spec.

    The honest account: the mutant differs at runtime only through crumbling footholds, and only
    deep ones. The sequencer places a group before it lifts the next, and the free gait picks legs
    whose neighbours support, so without a lost foothold the mutant walks like the shipped spec.
    Footholds are lost as the checker assumes (one at a time, never beside a leg selected or free),
    and a foot that crumbles 1 cm is back on the ground within one control tick, before any
    neighbour can leave it. A foot left 15-20 cm above the ground (a rock that broke) is still
    seeking it when raise_legs, its group placed, lifts the next group: without support that group
    may hold the seeking leg's neighbour, and two adjacent legs are off the ground; the shipped
    spec's support inhibits that neighbour's free_leg. Message delays only slow the lift down.
    """
    case, _tried = seeded_search(_case, _differs, seed=SEARCH_SEED, budget=SEARCH_BUDGET["differs"])
    assert case is not None, f"no case of seed {SEARCH_SEED} within {SEARCH_BUDGET['differs']}"
    assert "adjacent-never-both-free" not in _crumbling_walk(GRAPH, case)[0]


def test_no_support_mutant_tips_over_where_its_geometry_allows():
    """On some generated case the mutant lifts a neighbour of a seeking leg and falls over; the shipped spec walks on."""
    case, _tried = seeded_search(_case, _falls, seed=SEARCH_SEED, budget=SEARCH_BUDGET["falls"])
    assert case is not None, f"no case of seed {SEARCH_SEED} within {SEARCH_BUDGET['falls']}"
    assert _crumbling_walk(MUTANT, case)[1] and not _crumbling_walk(GRAPH, case)[1]


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=_CASES)
def test_shipped_spec_keeps_adjacency_through_deep_crumbles(case):
    """Under the same deep, guarded crumbles the shipped spec never has two adjacent legs off the ground."""
    names, _tipped = _crumbling_walk(GRAPH, case)
    assert "adjacent-never-both-free" not in names


@pytest.mark.skipif(not os.environ.get("HEXNET_SOAK"), reason="20 searches of up to 50 walk pairs: runs in make soak")
@pytest.mark.parametrize("name", sorted(_PREDICATES))
def test_search_budgets_hold_for_twenty_seeds(name):
    """The budget each search above is given finds its case for every seed from 0 to 19, not by one seed's luck."""
    tried = {seed: seeded_search(_case, _PREDICATES[name], seed=seed, budget=SEARCH_BUDGET[name])
             for seed in range(20)}
    missed = [seed for seed, (case, _n) in tried.items() if case is None]
    assert not missed, f"{name}: no case within {SEARCH_BUDGET[name]} for seeds {missed}"
