"""Seeded bugs are caught: every mutant spec is rejected with the property its header names."""

from __future__ import annotations

import os
import pathlib

import pytest

import hexnet
from verify.check import Options, check
from verify.counterexample import replay
from verify.model import Model

MUTANTS = pathlib.Path("tests/specs/mutants")
EXPECTED = dict(line.split() for line in (MUTANTS / "EXPECTED").read_text().splitlines() if line.strip())


def test_there_are_at_least_twelve_mutants():
    assert len(EXPECTED) >= 12
    assert sorted(EXPECTED) == sorted(p.stem for p in MUTANTS.glob("*.yaml"))


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_mutant_is_rejected_with_the_right_property(name):
    prop = EXPECTED[name]
    graph = hexnet.compile(hexnet.load(MUTANTS / f"{name}.yaml"))
    # Stop at the first violation (arbitration_exhibit's tripod alone is 885k states), but for the properties
    # decided after the search, which need it whole.
    v = check(graph, Options(properties=(prop,), first_violation=prop not in ("every-leg-recovers", "gait-cycles")))
    result = v.properties[0]
    assert v.verdict == "violated" and result.name == prop and result.holds is False
    cex = result.counterexample
    assert cex is not None
    if prop in ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
                "no-deadlock", "bounded-fifo"):
        _, violated = replay(Model(graph, gait=cex.gait), cex.to_json())  # in the gait whose search found it
        assert prop in violated


@pytest.mark.parametrize("path", ["spec/hexapod.yaml", "spec/dante2.yaml"])
def test_shipped_networks_hold_the_safety_properties(path):
    graph = hexnet.compile(hexnet.load(path))
    props = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
             "no-deadlock", "bounded-fifo", "bump-response")
    v = check(graph, Options(properties=props))
    assert v.verdict == "holds", [(p.name, p.holds) for p in v.properties]


def test_paper_literal_network_races_under_async_but_not_sync():
    from hexnet.semantics import Mode

    graph = hexnet.compile(hexnet.load("tests/specs/hexapod_paper_literal.yaml"))
    a = check(graph, Options(properties=("free-contact-exclusive",)))
    s = check(graph, Options(mode=Mode.SYNC, properties=("free-contact-exclusive",)))
    assert a.verdict == "violated" and s.verdict == "holds"


@pytest.mark.skipif(not os.environ.get("HEXNET_SOAK"), reason="a 150k-state search: runs in make soak")
def test_unbounded_delay_shows_the_residual_race_of_the_shipped_spec():
    """With unbounded delay, free_leg's inhibit of contact_leg can still be in flight when the step ends."""
    graph = hexnet.compile(hexnet.load("spec/hexapod.yaml"))
    from verify.model import Environment

    v = check(graph, Options(properties=("free-contact-exclusive",), max_delay=None, first_violation=True,
                             environment=Environment(bumps=False, slips=False)))
    assert v.verdict == "violated"
    cex = v.properties[0].counterexample
    texts = [st.text for st in cex.steps]
    assert any("lift" in t for t in texts) and texts[-1].startswith("deliver inhibit raise_legs -> contact_leg")


_GAIT_PARAM = "      gait: {default: wave, choices: [wave, tetrapod, tripod, free], doc: gait pattern (section 5)}\n"


def _hexapod_with(*lines: str, gait: str = "wave") -> str:
    text = pathlib.Path("spec/hexapod.yaml").read_text()
    assert _GAIT_PARAM in text
    return text.replace(_GAIT_PARAM, _GAIT_PARAM.replace("default: wave", f"default: {gait}") + "".join(lines), 1)


def test_remember_last_defaults_to_today_s_memory():
    """``remember_last: true`` written out is the default: the same states, transitions and verdicts."""
    props = ("no-leg-recovered-twice", "adjacent-never-both-free", "no-deadlock")
    for gait in ("wave", "free"):
        implicit = check(hexnet.compile(hexnet.loads(_hexapod_with(gait=gait))), Options(properties=props))
        explicit = check(hexnet.compile(hexnet.loads(_hexapod_with("      remember_last: true\n", gait=gait))),
                         Options(properties=props))
        assert implicit.verdict == explicit.verdict == "holds"
        assert (implicit.states, implicit.transitions, implicit.depth) == (
            explicit.states, explicit.transitions, explicit.depth)


def test_without_the_memory_the_free_gait_may_recover_the_same_leg():
    """The shortest counterexample of no_last_leg_memory: leg 0 recovered, then chosen again."""
    from hexnet.semantics import Semantics

    graph = hexnet.compile(hexnet.load(MUTANTS / "no_last_leg_memory.yaml"))
    k = Semantics(graph).raisers[0]
    assert Semantics(graph).remembers_last[k] is False
    assert Semantics(hexnet.compile(hexnet.loads(_hexapod_with(gait="free")))).remembers_last[k] is True
    cex = check(graph, Options(properties=("no-leg-recovered-twice",))).properties[0].counterexample
    advances = [st.text for st in cex.steps if "advances" in st.text]
    assert advances == ["raise_legs advances to legs [0]"], advances
    assert cex.steps[-1].text == advances[-1]


@pytest.mark.parametrize("value, shown", [("3", "the number 3"), ('"no"', "the text 'no'"), ("[true]", "a list")])
def test_remember_last_must_be_a_boolean(value, shown):
    from hexnet.errors import SpecError

    text = _hexapod_with(f"      remember_last: {value}\n")
    line = text.splitlines().index(f"      remember_last: {value}") + 1
    with pytest.raises(SpecError) as info:
        hexnet.loads(text, "hexapod.yaml")
    diags = [d for d in info.value.diagnostics if "remember_last" in d.message]
    assert len(diags) == 1 and diags[0].code == "E101", diags
    d = diags[0]
    assert (d.span.line, d.span.col) == (line, 22) and shown in d.message
