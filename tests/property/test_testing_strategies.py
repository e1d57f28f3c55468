"""The public strategies of hexnet.testing: valid values, and small readable minimal examples (issue 7, item 1)."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, find, given, settings
from hypothesis import strategies as st

import hexnet
from hexnet.testing.campaign import FaultyWorld, _LinkLayer, run_scenario
from hexnet.testing.scenario import FAULT_KINDS, DelayWindow, Fault, Scenario, TerrainSpec
from hexnet.testing.strategies import (delay_schedules, fault_plans, gait_schedules, network_mutations, scenarios,
                                       spec_documents, terrains, to_yaml)

ROOT = Path(__file__).resolve().parents[2]
GRAPH = hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))
QUICK = settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def test_scenarios_shrink_to_a_short_quiet_walk_on_flat_ground():
    """The minimal scenario: 5 s, flat terrain with seed 0, no delay or loss, no fault, no switch."""
    assert find(scenarios(GRAPH), lambda s: True) == Scenario(
        seconds=5.0, seed=0, gait=None, terrain=TerrainSpec("flat", 0, (4.0, 2.0)),
        delays=(DelayWindow(0.0, 0.0, 0.0, 0.05),), faults=(), switches=())


def test_fault_plans_shrink_to_one_readable_fault_per_kind():
    """Asking for a fault of each kind shrinks to the earliest, first-leg, mildest one."""
    for kind in FAULT_KINDS:
        plan = find(fault_plans(GRAPH, 10.0, kinds=(kind,)), lambda p: len(p) >= 1)
        assert len(plan) == 1 and plan[0].kind == kind and plan[0].t == 0.5
        if kind != "late_planner":
            assert plan[0].leg == 0
    assert find(fault_plans(GRAPH, kinds=("crumble",)), lambda p: len(p) >= 1)[0].describe() == \
        "0.5 s: crumbling foothold under leg 0 (0.05 m deep)"


@QUICK
@given(scenarios(GRAPH, seconds=(5.0, 20.0)))
def test_scenarios_are_valid_and_survive_a_file(scenario):
    """Every drawn scenario round-trips through JSON, its times lie in the walk, its legs and gaits exist."""
    assert Scenario.from_json(scenario.to_json()) == scenario
    assert 5.0 <= scenario.seconds <= 20.0 and scenario.delays[0].start == 0.0
    gaits = {g.name for g in GRAPH.gaits} | {"free"}
    assert all(0 <= f.t <= scenario.seconds for f in scenario.faults)
    assert all(0 <= f.leg < 6 for f in scenario.faults if f.kind != "late_planner")
    assert all(s.gait in gaits for s in scenario.switches)
    assert [s.t for s in scenario.switches] == sorted(s.t for s in scenario.switches)


@settings(max_examples=6, deadline=None)
@given(scenarios(GRAPH, seconds=(5.0, 10.0), gaits=("wave", "tripod"), clear_gaits=("tripod",)))
def test_clear_gaits_are_drawn_only_on_terrain_without_rocks(scenario):
    """--clear-gaits tripod: on rough terrain neither the start gait nor a switch nor a late planner's gait is the tripod."""
    if "rough" in scenario.terrain.preset:
        gaits = [scenario.gait] + [s.gait for s in scenario.switches] + [f.value for f in scenario.faults]
        assert "tripod" not in gaits


def test_clear_gaits_on_the_command_line_are_checked(capsys):
    from hexnet import cli

    assert cli.main(["fuzz", str(ROOT / "spec" / "hexapod.yaml"), "--clear-gaits", "tripd", "--examples", "1"]) == 2
    assert "unknown gait 'tripd' in --clear-gaits" in capsys.readouterr().err


@given(terrains())
def test_terrains_build(spec):
    """Every drawn terrain builds, with the preset and seed it names."""
    t = spec.build()
    assert t.name == spec.preset and t.seed == spec.seed


@QUICK
@given(delay_schedules(30.0, max_delay=0.1, max_loss=0.3), gait_schedules(["wave", "tripod"], 30.0))
def test_delay_and_gait_schedules_are_ordered_and_bounded(delays, switches):
    """Delay windows start at 0 and stay within their bounds; gait switches are in time order."""
    assert delays[0].start == 0.0 and [w.start for w in delays] == sorted(w.start for w in delays)
    assert all(0 <= w.max_delay <= 0.1 and 0 <= w.loss <= 0.3 for w in delays)
    assert all(s.gait in ("wave", "tripod") for s in switches)


@QUICK
@given(network_mutations())
def test_network_mutations_leave_loadable_specs(mutation):
    """A network mutation changes one link and the spec still loads and compiles."""
    description, doc = mutation
    assert description.split()[0] in ("drop_link", "swap_kind", "drop_condition")
    hexnet.compile(hexnet.loads(to_yaml(doc)))


@QUICK
@given(spec_documents(min_legs=3, max_legs=8))
def test_specs_with_any_leg_count_declare_their_adjacency(doc):
    """Generated specs of 3 to 8 legs load with the adjacency they declare."""
    spec = hexnet.loads(to_yaml(doc))
    assert spec.robot.legs == doc["robot"]["legs"]
    assert {tuple(sorted(p)) for p in spec.robot.adjacency} == {tuple(sorted(p)) for p in doc["robot"]["adjacency"]}


def test_lost_transmissions_are_resent_later():
    """With loss 1, every draw gets the maximum resends; with loss 0 it is the executor's plain draw."""
    link = _LinkLayer(1)
    link.window = DelayWindow(0.0, 0.05, 1.0, 0.05)
    assert 0.4 <= link.uniform(0.0, 0.05) <= 0.45 and link.losses == 8
    plain = _LinkLayer(1)
    assert plain.uniform(0.0, 0.05) == __import__("random").Random(1).uniform(0.0, 0.05)


def test_a_loss_schedule_slows_the_walk_down():
    """Lossy links delay the network's messages: the same walk covers less ground."""
    base = Scenario(seconds=20.0)
    lossy = Scenario(seconds=20.0, delays=(DelayWindow(0.0, 0.05, 0.8, 0.1),))
    assert run_scenario(GRAPH, lossy).distance_m < run_scenario(GRAPH, base).distance_m


class _Stub:
    """A one-leg world whose foot reading changes every step."""

    legs = 1

    def __init__(self):
        from hexnet.world import BodySensors, LegSensors, Sensors

        self.n = 0
        self.commands = []
        self._make = lambda n: Sensors(n, (LegSensors((0.0,), (float(n), 0.0, 0.0), (0.0, 0.0, 0.0), 1.0,
                                                      n % 2 == 0, False, False, 0.01 * n),),
                                       BodySensors((0.0, 0.0, 0.0), 0.0, 0.0, 0.1, False))

    def sense(self):
        return self._make(self.n)

    def command(self, c):
        self.commands.append(list(c.feet))

    def step(self, dt):
        self.n += 1
        return self._make(self.n)


def test_dropouts_freeze_foot_sensors_and_stuck_servos_hold_references():
    """A dropout repeats contact and clearance but not the foot position; a stuck servo ignores new references."""
    from hexnet.world import Command

    w = FaultyWorld(_Stub())
    w.sense()
    w.dropout(0, until=0.1)
    s = w.step(0.05)
    assert s.legs[0].contact is True and s.legs[0].clearance == 0.0 and s.legs[0].foot[0] == 1.0
    w.step(0.05)
    assert w.step(0.05).legs[0].contact is False  # the dropout is over (t = 0.15 s)
    w.command(Command([(1.0, 2.0, 3.0)]))
    w.stick(0, until=w.time + 0.1)
    w.command(Command([(9.0, 9.0, 9.0)]))
    assert w.world.commands[-1] == [(1.0, 2.0, 3.0)]


def test_faults_in_a_walk_are_counted_injected_or_not():
    """Planned faults show up as injected or not injected (guard, or due after the walk), never lost."""
    scenario = Scenario(seconds=8.0, faults=(Fault("crumble", 1.0, leg=0, depth=0.1), Fault("dropout", 2.0, leg=3,
                                                                                            duration=0.5),
                                             Fault("slip", 7.9, leg=1, depth=0.01)))
    out = run_scenario(GRAPH, scenario)
    for kind, n in scenario.fault_counts().items():
        assert out.injected[kind] + out.skipped[kind] == n
    assert out.injected["dropout"] == 1 and not out.violated


def test_the_testing_package_exports_what_it_documents():
    """Every name in hexnet.testing.__all__ resolves (the conformance names from verify, lazily)."""
    import hexnet.testing as testing
    from verify.conformance import conformance_machine

    assert all(getattr(testing, name) is not None for name in testing.__all__)
    assert testing.conformance_machine is conformance_machine


def test_a_walk_shorter_than_a_tick_is_refused():
    """run_scenario names the problem instead of walking nothing."""
    import pytest

    from hexnet.errors import UsageError

    with pytest.raises(UsageError, match="shorter than one control period"):
        run_scenario(GRAPH, Scenario(seconds=0.01))
    assert run_scenario(GRAPH, Scenario(seconds=1.0)).ticks == 20
