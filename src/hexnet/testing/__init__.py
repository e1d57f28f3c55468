"""Testing support for behavior networks: test your own network the way hexnet tests its own.

* :mod:`hexnet.testing.strategies` -- hypothesis strategies: specs (any leg count, declared
  adjacency), spec mutations, terrains, message delay and loss schedules, fault plans (slip,
  crumbling foothold, sensor dropout, stuck servo, late planner), gait-switch schedules, and
  whole :class:`~hexnet.testing.scenario.Scenario` values.
* :mod:`hexnet.testing.sampling` -- the walk distributions those strategies wrap, written over
  three primitive choices, and :class:`~hexnet.testing.sampling.SeededChoices`: ``hexnet fuzz``
  draws them from its seed, so a campaign is a function of the seed in any process.
* :mod:`hexnet.testing.scenario` -- the scenario values (saved and read back as JSON).
* :mod:`hexnet.testing.campaign` -- :func:`run_scenario` walks one; :func:`fuzz` runs a
  campaign and shrinks the first violation (``hexnet fuzz`` on the command line).
* :mod:`hexnet.testing.assertions` -- :func:`assert_invariants_hold`, failing with a text basogram.
* :mod:`hexnet.testing.pytest_plugin` -- the ``hexnet`` pytest plugin: fixtures ``hexnet_spec``,
  ``hexnet_graph``, ``hexnet_world``, ``hexnet_assert`` and the marker ``hexnet_spec``.
* ``conformance_machine`` and ``ConformanceMonitor`` -- the runtime checked against the model
  checker's transition system; they live in :mod:`verify.conformance` (``hexnet`` does not import
  ``verify`` at load time) and are imported from there on first use of these names.

Nothing heavy is imported with this package: each name loads its module when first used.
"""

from __future__ import annotations

import importlib

__all__ = ["run_scenario", "fuzz", "Scenario", "Fault", "DelayWindow", "GaitSwitch", "TerrainSpec", "FAULT_KINDS",
           "assert_invariants_hold", "conformance_machine", "ConformanceMonitor"]

_WHERE = {"run_scenario": "hexnet.testing.campaign", "fuzz": "hexnet.testing.campaign",
          "Scenario": "hexnet.testing.scenario", "Fault": "hexnet.testing.scenario",
          "DelayWindow": "hexnet.testing.scenario", "GaitSwitch": "hexnet.testing.scenario",
          "TerrainSpec": "hexnet.testing.scenario", "FAULT_KINDS": "hexnet.testing.scenario",
          "assert_invariants_hold": "hexnet.testing.assertions",
          "conformance_machine": "verify.conformance", "ConformanceMonitor": "verify.conformance"}


def __getattr__(name: str):
    where = _WHERE.get(name)
    if where is None:
        raise AttributeError(f"module 'hexnet.testing' has no attribute {name!r}")
    return getattr(importlib.import_module(where), name)
