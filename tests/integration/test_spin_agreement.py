"""Both backends agree on every verdict: the shipped specs, every mutant, and random small networks.

SPIN decides the safety properties (every invariant, ``bounded-fifo`` and ``no-deadlock`` in the native
sense: some event other than a bump or a slip is possible) on the exported Promela model; the native
checker decides them on ``hexnet.semantics``. Both search the same gaits, each from its start (every declared
gait and the free gait by default, ``Options.gaits`` otherwise): SPIN one model per gait, each compiled once
and searched for all of them. Verdicts, state counts and counterexamples are compared per gait.
Beyond verdicts, SPIN's stored states must be exactly the native checker's without symmetry reduction
(SPIN has none) plus SPIN's own start state, and every SPIN trail must replay in the native model to a
state that violates its property and be a shortest one: as long as the native counterexample, which
breadth-first search makes shortest (SPIN's come from ``pan -i`` on a ``-DREACH`` build, see
:mod:`verify.spin`).

``bump-response`` is in the export too (a probe after each bump, the native definition: see
:mod:`verify.promela`), so no_bump_reflex and late_bump_reflex are caught by both. ``every-leg-recovers``
and the gait properties are outside it: SPIN reports them "not checked" (test_spin_verdicts.py); for
never_release_contact (every-leg-recovers) agreement is on the rest, which it also violates (no-deadlock).

Where ``spin`` or ``gcc`` is missing, every test here is skipped with that reason.
"""

from __future__ import annotations

import os
import pathlib
import shutil

import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

import hexnet
from hexnet.testing.strategies import small_spec_documents, to_yaml
from verify.check import Options, check, selected_gaits
from verify.counterexample import replay
from verify.model import Environment, Model
from verify.promela import COVERED_BUILTINS
from verify.search import Budget, explore

pytestmark = pytest.mark.skipif(shutil.which("spin") is None or shutil.which("gcc") is None,
                                reason="spin or gcc not installed (apt-get install spin gcc): "
                                       "backend agreement not checked")

SAFETY = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
          "no-deadlock", "bounded-fifo", "bump-response")
"""What SPIN decides: the safety properties and bump-response (a probe of the delivery schedules after each bump)."""
MUTANTS = pathlib.Path("tests/specs/mutants")
EXPECTED = dict(line.split() for line in (MUTANTS / "EXPECTED").read_text().splitlines() if line.strip())
SOAK = bool(os.environ.get("HEXNET_SOAK"))
OPT = "-O0"  # these models have at most a few 10**4 states: compiling pan dominates, -O0 halves it


def _spin(graph, options):
    from verify.spin import check_spin

    return check_spin(graph, options, optimize=OPT)


def _unsymmetric_states(graph, options: Options, gait) -> int:
    """The native state count of ``gait``'s search without symmetry reduction, which is what SPIN explores."""
    model = Model(graph, options.mode, environment=options.environment, max_delay=options.max_delay,
                  gait=gait, reduce=options.reduce, symmetry=False)
    return explore(model, options.budget).states


def assert_agree(graph, props: tuple[str, ...], **options_) -> tuple:
    """Both backends search the same gaits (every declared gait and the free gait unless ``gaits`` is given),
    one model per gait, and agree per property and per gait: the verdicts, each gait's state count (SPIN's is
    the native one without symmetry, plus its start state), and the counterexample's gait and length."""
    options = Options(properties=props, **options_)
    native = check(graph, options)
    spin = _spin(graph, options)
    assert spin.backend == "spin"
    assert "disagreements" not in spin.extra["spin"], spin.extra["spin"]["disagreements"]
    assert {p.name: p.holds for p in spin.properties} == {p.name: p.holds for p in native.properties}
    assert {p.name: p.gaits for p in spin.properties} == {p.name: p.gaits for p in native.properties}
    assert spin.verdict == native.verdict and spin.exit_code == native.exit_code
    assert spin.extra["gaits_searched"] == native.extra["gaits_searched"]
    assert list(spin.coverage["gaits"]) == list(native.coverage["gaits"])  # the same gaits, in the same order
    symmetric = (native.coverage.get("symmetry") or {}).get("used", False)
    for gait, cov in native.coverage["gaits"].items():
        g = None if gait == "None" else gait
        expected = _unsymmetric_states(graph, options, g) if symmetric else cov["states"]
        assert spin.coverage["gaits"][gait]["states"] == expected + 1, gait  # SPIN also stores init's first state
        assert spin.coverage["gaits"][gait]["properties"] == cov["properties"], gait
        assert spin.coverage["gaits"][gait]["verdict"] == cov["verdict"], gait
    assert spin.states == sum(c["states"] for c in spin.coverage["gaits"].values())
    lengths = {p.name: (p.gait, len(p.counterexample.steps)) for p in native.properties
               if p.counterexample is not None}
    for p in spin.properties:
        if p.holds is False:
            model = Model(graph, environment=options.environment, max_delay=options.max_delay,
                          reduce=options.reduce, symmetry=False, gait=p.gait)
            assert_replays(model, p)
            assert (p.gait, len(p.counterexample.steps)) == lengths[p.name], p.name  # both shortest, same gait
            assert p.counterexample.gait == p.gait
    return native, spin


def assert_replays(model: Model, prop) -> None:
    """SPIN's trail, rebuilt as native events, is possible step by step and ends violating ``prop``
    (bump-response: ends with a bump after which the native response check finds no schedule)."""
    assert prop.counterexample is not None, prop.name
    if prop.name == "bump-response":
        from hexnet.semantics import EventKind, Percept
        from verify.counterexample import event_from_json
        from verify.search import Exploration, _bump_response

        events = [event_from_json(d) for d in prop.counterexample.to_json()["events"]]
        s = model.initial()
        for ev in events:
            assert ev in model.events(s), ev
            s, _ = model.step(s, ev)
        last = events[-1]
        assert last.kind is EventKind.PERCEPT and last.percept is Percept.BUMP
        out = Exploration()
        _bump_response(model, out, model.sem.movers, 0, 0, 0, last, s)
        assert "bump-response" in out.findings
        return
    _, violated = replay(model, prop.counterexample.to_json())  # raises if an event is not possible
    assert prop.name in violated


@pytest.mark.parametrize("path", ["spec/hexapod.yaml", "spec/dante2.yaml"])
def test_backends_agree_on_the_shipped_specs(path):
    native, spin = assert_agree(hexnet.compile(hexnet.load(path)), SAFETY)
    assert native.verdict == "holds"


LARGE = {"arbitration_exhibit"}
"""Mutants compared in their start gait alone in make test (every gait under HEXNET_SOAK)."""


def start_gait(graph) -> str:
    """The gait raise_legs starts in by default (its ``gait`` parameter)."""
    from hexnet.vocabulary import FREE_GAIT

    return next(str(n.param("gait", FREE_GAIT)) for n in graph.nodes if n.kind == "raise_legs")


@pytest.mark.parametrize("name", sorted(p.stem for p in MUTANTS.glob("*.yaml")))  # every mutant file
def test_backends_agree_on_every_mutant(name):
    """Per gait: in make test the mutant's start gait and the free gait (a declared gait's model and the free
    gait's; arbitration_exhibit, which never rests, its start gait only: 24,576 states and 11 s natively per
    gait here); under HEXNET_SOAK every gait (arbitration_exhibit's tripod gait alone is 884,736 states,
    about 3 min natively)."""
    graph = hexnet.compile(hexnet.load(MUTANTS / f"{name}.yaml"))
    gaits = () if SOAK else (start_gait(graph),) if name in LARGE else tuple(dict.fromkeys((start_gait(graph), "free")))
    native, spin = assert_agree(graph, SAFETY, gaits=gaits)
    expected = EXPECTED.get(name)  # test_check_mutants.py checks every mutant has one
    if expected in SAFETY:  # the seeded bug is caught by both, with the same property
        assert {p.name: p.holds for p in spin.properties}[expected] is False
    else:  # every-leg-recovers: not in the export
        assert expected not in COVERED_BUILTINS and expected == "every-leg-recovers"


QUIET = Environment(bumps=False, slips=False)
CONFIGS = {"max_delay 0": (0, Environment(), True), "max_delay 0, no bumps or slips": (0, QUIET, True),
           "max_delay 0, no slips": (0, Environment(slips=False), True),
           "max_delay 0, unguarded slips": (0, Environment(guarded_slips=False), True),
           "max_delay 0, unreduced (no slicing)": (0, Environment(), False),
           "max_delay 1": (1, Environment(), True), "max_delay 2": (2, Environment(), True),
           "unbounded delay, no bumps or slips": (None, QUIET, True)}
"""(max_delay, environment, reduce): unbounded delay only without bumps and slips, whose interleavings
with messages in flight make even 2-leg networks exceed 10**5 states. At max_delay 1 and 2 the states carry
each message's age (Promela's ``qa``), and SPIN's count is still the native one plus its start state."""
LIMIT = 5_000  # states: larger random networks are drawn again


@pytest.mark.parametrize("config", sorted(CONFIGS))
@settings(max_examples=(300 if SOAK else 20) // len(CONFIGS) + 1, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_backends_agree_on_random_small_networks(config, data):
    """Random networks of 2 to 8 legs, bounded past 3 (``small_spec_documents``; every pair of legs adjacent
    where footholds give way): delivery bounded (max_delay 0, 1, 2) or not, four environments, sliced or not;
    8 configurations x 3 networks (x 38 under HEXNET_SOAK), each compared complete. Each network is compared in
    one gait drawn among its gaits (wave, grouped, free: one pan compile per gait), under HEXNET_SOAK in every
    gait at once (the default search)."""
    delay, environment, reduce = CONFIGS[config]
    doc = data.draw(small_spec_documents(2, 8, slips=environment.slips), label="spec")
    graph = hexnet.compile(hexnet.loads(to_yaml(doc), "<random>"))
    names = {i.name for i in Model(graph).inv.declared}
    props = tuple(p for p in SAFETY if p in names or p in COVERED_BUILTINS)
    every = selected_gaits(graph)
    gaits = () if SOAK or every == (None,) else (data.draw(st.sampled_from(every), label="gait"),)
    small = check(graph, Options(properties=props, max_delay=delay, environment=environment, reduce=reduce,
                                 gaits=gaits, budget=Budget(max_states=LIMIT)))
    assume(small.coverage["complete"])  # hypothesis draws another: 30 networks are compared, each complete
    native, spin = assert_agree(graph, props, max_delay=delay, environment=environment, reduce=reduce, gaits=gaits)
    event(config)
    event(f"gaits {', '.join(native.extra['gaits_searched']) or 'none'}")
    event(f"{graph.legs} legs")
    event(f"verdict {native.verdict}, {'<100' if native.states < 100 else '<1000' if native.states < 1000 else '>=1000'} "
          "states")
    for p in native.properties:
        event(f"{p.name} {'holds' if p.holds else 'violated'}")


def test_a_budget_spent_while_shortening_keeps_the_verdicts(monkeypatch):
    """If the time runs out in the shortening run (pan -i), the search's verdicts stand and the trail is the
    depth-first one, still valid, and named as not shortest."""
    import verify.spin as spin_backend

    def out_of_time(*args, **kwargs):
        raise spin_backend._Timeout

    monkeypatch.setattr(spin_backend, "_shortest", out_of_time)
    graph = hexnet.compile(hexnet.load(MUTANTS / "no_support.yaml"))
    options = Options(properties=SAFETY)
    v = _spin(graph, options)
    native = check(graph, options)
    violated = [g for g, c in native.coverage["gaits"].items() if c["verdict"] == "violated"]
    assert violated == ["wave", "tetrapod"]  # the gaits searched after a spent shortening are still searched
    assert v.coverage["complete"] and v.extra["spin"]["not_shortest"] == [
        f"{p} ({g} gait)" for g in violated for p in ("adjacent-never-both-free", "cog-in-support")]
    assert {p.name: (p.holds, p.gaits) for p in v.properties} == {p.name: (p.holds, p.gaits) for p in native.properties}
    for p in v.properties:
        if p.holds is False:
            assert_replays(Model(graph, symmetry=False, gait=p.gait), p)


@pytest.mark.parametrize("path", ["spec/hexapod.yaml", "tests/specs/mutants/no_bump_reflex.yaml",
                                  "tests/specs/mutants/late_bump_reflex.yaml"])
@pytest.mark.parametrize("bound", [2, 3])
def test_backends_agree_on_bump_response_at_larger_response_bounds(path, bound):
    """probe() nests one level of saved state per step of messages.response_bound."""
    text = pathlib.Path(path).read_text(encoding="utf-8").replace("response_bound: 1", f"response_bound: {bound}")
    assert f"response_bound: {bound}" in text
    graph = hexnet.compile(hexnet.loads(text, path))
    # probe() does not depend on the gait: its start gait (every gait under HEXNET_SOAK)
    native, spin = assert_agree(graph, ("bump-response",), gaits=() if SOAK else (start_gait(graph),))
    assert native.properties[0].holds is path.startswith("spec/")
