"""The checker golden corpus (tests/corpus/check): each small network is re-checked for the
properties its expect.json lists and must give exactly the recorded verdicts, state and
transition counts, depth and shortest-counterexample lengths; every counterexample, the saved one
and the fresh one, is replayed and must reproduce. The figures are regression values (what the
checker computed when tests/corpus/check/generate.py wrote them), see tests/corpus/README.md."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import hexnet
from verify.check import Options, check, start_gait
from verify.counterexample import replay
from verify.model import Model

HERE = Path(__file__).resolve().parent / "check"
CASES = sorted(p.parent for p in HERE.glob("*/expect.json"))
# replay() reports these at the end of the trace; the others (response, recovery memory) are
# judged along the path, so for them the replay must merely be possible event by event.
AT_END = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-deadlock", "bounded-fifo")


def test_corpus_size_and_balance():
    """At least 60 networks, at least half of them violating a property."""
    verdicts = [json.loads((c / "expect.json").read_text())["verdict"] for c in CASES]
    assert len(CASES) >= 60
    assert verdicts.count("violated") >= len(CASES) // 2 and verdicts.count("holds") >= 25


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_check_corpus_case(case):
    """Exact verdicts, counts, depth and counterexample lengths; counterexamples replay."""
    expect = json.loads((case / "expect.json").read_text())
    graph = hexnet.compile(hexnet.load(case / "spec.yaml"))
    # The figures are those of the search started in the spec's gait: they predate the check of every gait.
    v = check(graph, Options(properties=tuple(expect["properties"]), gaits=start_gait(graph)))
    got = {
        "verdict": v.verdict, "states": v.states, "transitions": v.transitions, "depth": v.depth,
        "mode": v.mode, "max_delay": v.max_delay,
        "properties": {p.name: {"holds": p.holds, **({"counterexample_length": len(p.counterexample.steps)}
                                                     if p.counterexample is not None else {})}
                       for p in v.properties},
    }
    assert got == {k: val for k, val in expect.items() if k != "source"}
    model = Model(graph)
    saved = sorted(case.glob("cex-*.json"))
    assert [f.name for f in saved] == sorted(f"cex-{p.name}.json" for p in v.properties if p.counterexample)
    for p in v.properties:
        if p.counterexample is None:
            continue
        for data in (p.counterexample.to_json(), json.loads((case / f"cex-{p.name}.json").read_text())):
            rebuilt, violated = replay(model, data)
            assert len(rebuilt.steps) == expect["properties"][p.name]["counterexample_length"]
            if p.name in AT_END:
                assert p.name in violated, (p.name, violated)
