"""A copyable example: test your own behavior network the way hexnet tests its own.

Copy this file next to your spec, point the marker at it, and run ``pytest``. The hexnet pytest
plugin (installed with hexnet) provides the fixtures ``hexnet_spec``, ``hexnet_graph``,
``hexnet_world`` and ``hexnet_assert``, and the marker ``@pytest.mark.hexnet_spec(path)``.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hexnet.run import simulate
from hexnet.testing.campaign import run_scenario
from hexnet.testing.scenario import Fault, Scenario, TerrainSpec
from hexnet.testing.strategies import scenarios

SPEC = "../spec/hexapod.yaml"  # your spec, relative to this file

pytestmark = pytest.mark.hexnet_spec(SPEC)


def test_the_network_declares_its_safety_invariants(hexnet_graph):
    """The spec compiles and declares the invariants the runtime monitor checks."""
    names = {inv.name for inv in hexnet_graph.spec.invariants}
    assert {"adjacent-never-both-free", "cog-in-support"} <= names


def test_a_walk_keeps_every_invariant(hexnet_graph, hexnet_world, hexnet_assert):
    """Half a minute on flat ground: the monitor records nothing and the robot stays up."""
    result = simulate(hexnet_graph, hexnet_world, minutes=0.5, seed=1)
    hexnet_assert(result)
    assert result.metrics["distance_m"] > 0.1


@pytest.mark.hexnet_spec(SPEC, terrain="rough", seed=7)
def test_the_marker_chooses_the_world(hexnet_world, hexnet_graph, hexnet_assert):
    """A marker on the test overrides the module's: here rough terrain with seed 7."""
    hexnet_assert(simulate(hexnet_graph, hexnet_world, minutes=0.25, seed=7))


# The graph is immutable, so sharing the function-scoped fixture across examples is safe.
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_random_walks_with_faults_keep_every_invariant(hexnet_graph, hexnet_assert, data):
    """Random terrain, message delays and losses, crumbling footholds, slips, stuck servos, late planners."""
    scenario = data.draw(scenarios(hexnet_graph, seconds=(5.0, 12.0), gaits=("wave", "tetrapod", "free"),
                                   faults=("slip", "crumble", "stuck", "late_planner")))
    hexnet_assert(run_scenario(hexnet_graph, scenario, record_phases=True))


@pytest.mark.hexnet_spec("../tests/specs/mutants/no_support.yaml")
def test_a_seeded_bug_fails_with_a_readable_trace(hexnet_graph, hexnet_assert):
    """Without support, a deep crumble under leg 4 lets leg 1 lift beside it: the helper draws the basogram."""
    scenario = Scenario(seconds=3.2, terrain=TerrainSpec("rough-slope", 3587),
                        faults=(Fault("crumble", 2.5, leg=4, depth=0.15),))
    with pytest.raises(AssertionError) as info:
        hexnet_assert(run_scenario(hexnet_graph, scenario, record_phases=True))
    text = str(info.value)
    assert "adjacent-never-both-free: free(1) and free(4)" in text
    assert "leg 4 " in text and "#: off the ground" in text
