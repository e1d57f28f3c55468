"""Runtime conformance: the executor's traces are traces of the checker's model.

:class:`ConformanceMonitor` follows a running :class:`~hexnet.runtime.Executor` event by
event and keeps the :class:`~verify.model.Model` state that corresponds to it. Every event
the runtime applies must be one the model offers in that state (deliveries, percepts,
advances, gait switches, under the model's environment assumptions), and the runtime's
state after it must be the model's successor, compared on the part of the state the model
keeps (:meth:`Model.encode` of the projection, as the search stores it). A delivery on a
link the model slices away must leave that part unchanged (a stutter step). The monitor
re-implements neither the message rule nor the invariants: the model asks
:mod:`hexnet.semantics` for both sides of every comparison.

:func:`conformance_machine` builds a hypothesis ``RuleBasedStateMachine`` that drives an
executor with random message timing (early deliveries, changing delay bounds),
environment events (crumbling footholds, under the checker's guard) and operator gait
switches, and checks conformance after every step.

Delivery bound: the executor honours the spec's ``messages.max_delay`` (a percept waits
until no message in flight has been overtaken by that many world events), so the machine
compares it with the model under the same bound the checker proves things for. A model
built with ``max_delay=None`` (unbounded) contains every bounded one; how often the runtime
takes a percept with a tracked message in flight is counted (:attr:`ConformanceMonitor.overtaken`).
"""

from __future__ import annotations

from dataclasses import dataclass

from hexnet.graph import NetGraph
from hexnet.semantics import Event, EventKind, NetState, Percept
from verify.model import Environment, Model, ModelState

__all__ = ["ConformanceError", "ConformanceMonitor", "conformance_machine"]


class ConformanceError(AssertionError):
    """A runtime transition that is not a transition of the model."""


@dataclass(frozen=True, slots=True)
class _Step:
    n: int
    event: str
    how: str


class ConformanceMonitor:
    """Checks, event by event, that ``executor`` runs a trace of ``model`` (see the module docstring).

    Attach it before the executor applies anything but its initial state; it wraps the
    executor's ``apply``. ``history`` keeps the last few checked steps for error messages.
    """

    def __init__(self, model: Model, executor):
        self.model = model
        self.ex = executor
        self.sem = model.sem
        self.state: ModelState = model.initial()
        self.steps = 0
        self.stutters = 0
        self.overtaken = 0  # percepts applied while a tracked message was in flight
        self.history: list[_Step] = []
        runtime0 = self._project(executor.state)
        if model.encode(runtime0) != model.encode(self.state):
            raise ConformanceError("the runtime's initial state is not the model's initial state")
        inner = executor.apply

        def apply(event: Event) -> None:
            before = executor.state
            inner(event)
            self.check(before, event, executor.state)
        executor.apply = apply  # the executor calls self.apply for every event it takes

    def _project(self, net: NetState) -> ModelState:
        return self.model._project(ModelState(net, ()))

    def _describe(self, event: Event) -> str:
        return event.describe(self.model.graph)

    def check(self, before: NetState, event: Event, after: NetState) -> None:
        """Check one runtime transition ``before --event--> after`` against the model."""
        model = self.model
        self.steps += 1
        here = model.encode(self.state)
        if model.encode(self._project(before)) != here:
            self._fail(event, "the runtime's state before the event is not the model state it had reached "
                       "(the runtime changed its state outside the semantics)")
        target = self._project(after)
        if event.kind is EventKind.DELIVER and event.edge not in model._relevant_set:
            if model.encode(target) != here:
                self._fail(event, "a delivery on a link the model slices away changed the state the model keeps")
            self.stutters += 1
            self._note(event, "stutter (sliced link)")
            return
        ev = event
        if model.reduce and event.kind is EventKind.PERCEPT and event.percept is Percept.CRUMBLE:
            ev = Event.sense(Percept.SLIP, event.leg)  # the model explores slip and crumble as one event
        if event.kind is EventKind.PERCEPT and any(self.state.net.chans[e] for e in model._tracked):
            self.overtaken += 1
        offered = model.events(self.state)
        if ev not in offered and model.reduce and ev.kind is EventKind.SET_GAIT:
            # The sliced model chooses a gait late, when the next advance could be taken: a search
            # reduction (choosing then reaches every behaviour of choosing earlier), not an assumption
            # on the operator. An earlier switch is accepted if the semantics allows it and it is not a no-op.
            m = self.state.net.mem[self.sem.index[ev.node]]
            if ev.gait != (m.pending_gait or m.gait) and ev.gait in model.gaits:  # type: ignore[union-attr]
                nxt = model._project(ModelState(self.sem.step(self.state.net, ev), ()))
                if model.encode(nxt) != model.encode(target):
                    self._fail(event, "the runtime's state after the gait switch differs from the semantics' "
                               + _difference(model, nxt, target))
                self.state = nxt
                self._note(event, "matched (an early gait choice)")
                return
        if ev not in offered:
            listing = ", ".join(self._describe(e) for e in offered[:12]) + (" ..." if len(offered) > 12 else "")
            self._fail(event, f"the model does not offer this event here; it offers: {listing or 'nothing'}")
        nxt, _overflow = model.step(self.state, ev)
        if model.encode(nxt) != model.encode(target):
            self._fail(event, "the runtime's state after the event differs from the model's successor: "
                       + _difference(model, nxt, target))
        self.state = nxt
        self._note(event, "matched")

    def _note(self, event: Event, how: str) -> None:
        self.history.append(_Step(self.steps, self._describe(event), how))
        del self.history[:-12]

    def _fail(self, event: Event, why: str) -> None:
        lines = [f"runtime step {self.steps} at t={self.ex.time:.2f} s, {self._describe(event)}: {why}",
                 "the steps before it:"]
        lines += [f"  {s.n:>5}  {s.event}  ({s.how})" for s in self.history[-8:]]
        raise ConformanceError("\n".join(lines))


def _difference(model: Model, want: ModelState, got: ModelState) -> str:
    a, b = want.net, got.net
    sem = model.sem
    out = []
    for e in model.relevant_edges:
        if a.regs[e] != b.regs[e]:
            out.append(f"register of {model.graph.edge(e).src} -> {model.graph.edge(e).dst} is {b.regs[e]}, "
                       f"the model has {a.regs[e]}")
        if a.chans[e] != b.chans[e]:
            out.append(f"messages on {model.graph.edge(e).src} -> {model.graph.edge(e).dst}: {b.chans[e]} "
                       f"vs the model's {a.chans[e]}")
    if a.phase != b.phase:
        out.append(f"phases {[int(p) for p in b.phase]} vs {[int(p) for p in a.phase]}")
    if a.mem != b.mem:
        out.append("behavior memories differ: " + ", ".join(
            f"{sem.node_ids[k]}" for k in range(len(a.mem)) if a.mem[k] != b.mem[k]))
    return "; ".join(out[:4]) or "the bump flags differ"


def conformance_machine(graph: NetGraph, *, executor_factory=None, world: str = "kinematic",
                        environment: Environment | None = None, reduce: bool = False,
                        max_depth: float = 0.01, max_delay_bound: int | None | str = "spec"):
    """A hypothesis ``RuleBasedStateMachine`` class checking the runtime of ``graph`` against its model.

    Run it with ``hypothesis.stateful.run_state_machine_as_test(cls, settings=...)`` or expose
    ``cls.TestCase`` to pytest. ``executor_factory(graph, world, **kw)`` builds the executor under
    test (default :class:`hexnet.runtime.Executor`). ``reduce`` compares on the sliced model (the
    checker's default) rather than the whole state. ``max_depth`` bounds crumbling footholds (m).
    ``max_delay_bound`` is the model's delivery bound (default: the spec's ``messages.max_delay``,
    which the executor honours; ``None`` compares with unbounded delivery).
    """
    from hypothesis import strategies as st
    from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, precondition, rule

    from hexnet.run import make_world
    from hexnet.runtime import Executor
    from hexnet.testing.strategies import terrains

    make = executor_factory or Executor
    gaits = sorted({g.name for g in graph.gaits} | {"free"})
    legs = graph.legs

    class RuntimeConformance(RuleBasedStateMachine):
        """Random message timing, crumbles and gait switches; after every step the runtime is in the model."""

        def __init__(self):
            super().__init__()
            self.ex = None
            self.monitor = None
            self.world = None

        @initialize(terrain=terrains(presets=("flat", "rough", "slope", "step"), size=(5.0, 2.0)),
                    seed=st.integers(0, 2**16), gait=st.sampled_from(gaits),
                    max_delay=st.sampled_from([0.05, 0.0, 0.02, 0.15]))
        def start(self, terrain, seed, gait, max_delay):
            self.world = make_world(world, graph, terrain.build())
            self.ex = make(graph, self.world, seed=seed, delay=(0.0, max_delay), gait=gait)
            model = Model(graph, environment=environment, max_delay=max_delay_bound, gait=gait, reduce=reduce,
                          gaits=gaits)
            self.monitor = ConformanceMonitor(model, self.ex)

        @rule(n=st.integers(1, 20))
        def tick(self, n):
            """The world and the network run for ``n`` control periods."""
            for _ in range(n):
                tipped = self.ex.tick().body.tipped
                if tipped:
                    break

        @rule(data=st.data())
        def deliver_early(self, data):
            """A message in flight arrives now, ahead of its drawn delay (random message timing)."""
            pending = [e for e in range(self.ex.sem.n_edges) if self.ex.state.chans[e]]
            if pending:
                self.ex.apply(Event.deliver(data.draw(st.sampled_from(pending))))

        @rule(max_delay=st.sampled_from([0.0, 0.05, 0.15, 0.4]))
        def change_delays(self, max_delay):
            """From now on messages take up to ``max_delay`` seconds."""
            self.ex.delay = (0.0, max_delay)

        @rule(leg=st.integers(0, legs - 1), depth=st.sampled_from([0.01, max_depth]))
        def crumble(self, leg, depth):
            """A foothold gives way, when the checker's environment guard allows it (one at a time:
            not before the network has sensed the last one)."""
            from hexnet.vocabulary import Phase

            ex = self.ex
            if ex.state.phase[leg] is Phase.SUPPORT \
                    and ex.foothold_may_give_way(leg) and self.world.crumble(leg, depth):
                ex.sensors = self.world.sense()

        @rule(gait=st.sampled_from(gaits))
        def switch_gait(self, gait):
            """The operator switches raise_legs' gait (through Executor.set_param, the planners' seam)."""
            ex = self.ex
            for k in ex.sem.raisers:
                m = ex.state.mem[k]
                if gait == (m.pending_gait or m.gait):
                    continue  # a no-op the model does not list
                ex.set_param(ex.sem.node_ids[k], "gait", gait)

        @precondition(lambda self: self.monitor is not None)
        @invariant()
        def runtime_state_is_the_models(self):
            m = self.monitor
            if m.model.encode(m._project(self.ex.state)) != m.model.encode(m.state):
                raise ConformanceError("the runtime's state is not the model state its trace reached")

    RuntimeConformance.__name__ = RuntimeConformance.__qualname__ = f"RuntimeConformance_{graph.spec.name}"
    return RuntimeConformance
