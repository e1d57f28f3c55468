"""The Promela export and the SPIN backend: an independent translation that must agree with the native checker."""

from __future__ import annotations

import shutil

import pytest

import hexnet
from hexnet.errors import UsageError
from hexnet.semantics import Mode
from verify.check import Options, check
from verify.model import Model
from verify.promela import export_promela, translate

needs_spin = pytest.mark.skipif(shutil.which("spin") is None or shutil.which("gcc") is None,
                                reason="spin or gcc not installed")

SPECS = ["spec/hexapod.yaml", "spec/dante2.yaml", "tests/specs/hexapod_no_support.yaml",
         "tests/specs/hexapod_paper_literal.yaml"]
SAFETY = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
          "bounded-fifo", "no-deadlock")

_graphs: dict[str, object] = {}


def graph(path: str):
    if path not in _graphs:
        _graphs[path] = hexnet.compile(hexnet.load(path))
    return _graphs[path]


def test_export_is_deterministic_and_names_every_relevant_link():
    g = graph("spec/hexapod.yaml")
    text = export_promela(g)
    assert text == export_promela(hexnet.compile(hexnet.load("spec/hexapod.yaml")))
    model = Model(g)
    for e in model.relevant_edges:
        link = g.edge(e)
        if not link.is_operator:
            assert f"(#{e}): {link.kind.value} {link.src} -> {link.dst}" in text
    assert "spec/hexapod.yaml" in text and "max_delay 0" in text
    for name in SAFETY:
        assert name in text


def test_export_refuses_what_it_does_not_cover():
    g = graph("spec/hexapod.yaml")
    with pytest.raises(UsageError, match="async mode"):
        export_promela(g, Options(mode=Mode.SYNC))
    with pytest.raises(UsageError, match="max_delay 0 or unbounded"):
        export_promela(g, Options(max_delay=1))
    with pytest.raises(UsageError, match="bump-response"):
        export_promela(g, Options(properties=("bump-response",)))
    assert "unbounded" in export_promela(g, Options(max_delay=None))


def test_properties_select_the_assertions():
    pm = translate(graph("spec/hexapod.yaml"), Options(properties=("cog-in-support",)))
    assert pm.properties == ["cog-in-support"]
    assert [a[0] for a in pm.asserts] == ["cog-in-support"]


@needs_spin
@pytest.mark.parametrize("path", SPECS)
def test_spin_agrees_with_native(path):
    from verify.spin import check_spin

    g = graph(path)
    options = Options(properties=SAFETY)
    native = check(g, options)
    spin = check_spin(g, options)
    assert spin.backend == "spin"
    assert {p.name: p.holds for p in spin.properties} == {p.name: p.holds for p in native.properties}
    assert spin.exit_code == native.exit_code
    assert spin.states == native.states + 1  # SPIN also stores the state before init's first step
    assert "disagreements" not in spin.extra["spin"]
    model = Model(g)
    for p in spin.properties:
        if p.holds is False:
            _assert_replays(model, p)


def _assert_replays(model: Model, prop) -> None:
    cex = prop.counterexample
    assert cex is not None
    s = model.initial()
    overflow: list[int] = []
    for step in cex.steps:
        assert step.event in model.events(s), step.text
        s, overflow = model.step(s, step.event)
    if prop.name == "no-deadlock":
        assert not model.events(s)
    elif prop.name == "bounded-fifo":
        assert overflow
    else:
        assert prop.name in {v.name for v in model.inv.violations(s.net)}


@needs_spin
def test_spin_unbounded_delay_violation_replays_natively():
    from verify.spin import check_spin

    g = graph("tests/specs/hexapod_paper_literal.yaml")
    options = Options(properties=("free-contact-exclusive",), max_delay=None)
    spin = check_spin(g, options)
    assert spin.verdict == "violated" and spin.max_delay is None
    _assert_replays(Model(g, max_delay=None), spin.properties[0])


@needs_spin
def test_spin_timeout_is_inconclusive():
    from verify.search import Budget
    from verify.spin import check_spin

    v = check_spin(graph("spec/dante2.yaml"), Options(properties=SAFETY, budget=Budget(timeout=0.05)))
    assert v.verdict == "inconclusive" and v.exit_code == 3
    assert all(p.holds is None for p in v.properties)
