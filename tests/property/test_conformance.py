"""Runtime conformance: every trace the executor runs is a trace of the checker's model (issue 7, item 2)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, settings
from hypothesis.stateful import run_state_machine_as_test

import hexnet
from hexnet.runtime import Executor
from hexnet.semantics import EventKind
from hexnet.spec.model import LinkKind
from verify.conformance import ConformanceError, ConformanceMonitor, conformance_machine
from verify.model import Model

ROOT = Path(__file__).resolve().parents[2]
GRAPH = hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))
RUNS = settings(max_examples=50, stateful_step_count=40, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))


class SkipsSupportInhibit(Executor):
    """A broken executor: when support's inhibit of a free_leg arrives, it drops it (the register stays off)."""

    def apply(self, event):
        super().apply(event)
        if event.kind is EventKind.DELIVER:
            e = self.graph.edge(event.edge)
            if e.kind is LinkKind.INHIBIT and e.src == "support" and self.state.regs[event.edge]:
                regs = list(self.state.regs)
                regs[event.edge] = False
                self.state = replace(self.state, regs=tuple(regs))
                self.acts = self.sem.activations(self.state)


def test_runtime_traces_are_model_traces():
    """Random delays, early deliveries, guarded crumbles and gait switches: every runtime step is a model step."""
    run_state_machine_as_test(conformance_machine(GRAPH), settings=RUNS)


def test_runtime_traces_are_traces_of_the_sliced_model():
    """The same on the checker's reduced model: sliced links stutter, the rest matches step by step."""
    run_state_machine_as_test(conformance_machine(GRAPH, reduce=True), settings=settings(RUNS, max_examples=15))


def test_an_executor_that_skips_an_inhibit_is_caught():
    """The machine finds the broken executor, and says which register differs from the model's successor."""
    machine = conformance_machine(GRAPH, executor_factory=SkipsSupportInhibit)
    with pytest.raises(ConformanceError) as info:
        # Generation only: the first failing run is the evidence; shrinking a stateful run costs a minute.
        run_state_machine_as_test(machine, settings=settings(RUNS, max_examples=60, phases=[Phase.generate]))
    text = str(info.value)
    assert "differs from the model's successor" in text
    assert "register of support -> free_leg[" in text and "the model has True" in text
    assert "the steps before it:" in text


class IgnoresMaxDelay(Executor):
    """A broken executor: it reads the sensors every tick, whatever messages are in flight."""

    def world_may_move(self) -> bool:
        return True


def test_an_executor_that_lets_percepts_overtake_messages_is_caught():
    """The spec says max_delay 0; an executor that takes a percept with a message in flight breaks it."""
    machine = conformance_machine(GRAPH, executor_factory=IgnoresMaxDelay)
    with pytest.raises(ConformanceError) as info:
        run_state_machine_as_test(machine, settings=settings(RUNS, max_examples=60, phases=[Phase.generate]))
    assert "the model does not offer this event here" in str(info.value)


def test_unbounded_model_contains_the_bounded_runtime():
    """Compared with unbounded delivery (which contains every bound) the runtime conforms too."""
    run_state_machine_as_test(conformance_machine(GRAPH, max_delay_bound=None), settings=settings(RUNS, max_examples=10))


def test_monitor_counts_stutters_and_matches_on_a_plain_walk():
    """On a short walk the monitor matches every relevant event and counts sliced deliveries as stutters."""
    from hexnet.run import make_world
    from hexnet.terrain import make_terrain

    world = make_world("kinematic", GRAPH, make_terrain("flat", size=(4.0, 2.0)))
    ex = Executor(GRAPH, world, seed=3)
    gaits = sorted({g.name for g in GRAPH.gaits} | {"free"})  # the executor unweaves with free-gait steps
    monitor = ConformanceMonitor(Model(GRAPH, gaits=gaits), ex)  # the spec's bound: max_delay 0
    for _ in range(200):
        ex.tick()
    assert monitor.steps > 100 and monitor.stutters > 0
    assert monitor.overtaken == 0 and ex.deferred > 0  # percepts waited for the messages in flight
    assert monitor.steps - monitor.stutters > 20  # matched model steps
    assert monitor.model.encode(monitor._project(ex.state)) == monitor.model.encode(monitor.state)
