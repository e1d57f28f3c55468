"""Counterexamples replay in a world: the runtime monitor flags what the checker found."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import hexnet
from hexnet import cli
from hexnet.run import make_world
from hexnet.terrain import make_terrain
from verify.check import Options, check
from verify.model import Model
from verify.world_replay import replay_in_world

MUTANTS = Path("tests/specs/mutants")
EXPECTED = dict(line.split() for line in (MUTANTS / "EXPECTED").read_text().splitlines() if line.strip())
INVARIANT_MUTANTS = sorted(name for name, prop in EXPECTED.items()
                           if prop in ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support"))


def _counterexample(path: str, prop: str):
    graph = hexnet.compile(hexnet.load(path))
    verdict = check(graph, Options(properties=(prop,), first_violation=True))
    cex = next(p.counterexample for p in verdict.properties if p.name == prop)
    return graph, [st.event for st in cex.steps], cex.gait  # the gait whose search found it


def _world(kind: str, graph):
    return make_world(kind, graph, make_terrain("flat", seed=0, size=(6.0, 3.0)))


@pytest.mark.parametrize("name", INVARIANT_MUTANTS)
def test_every_invariant_counterexample_reproduces_in_the_kinematic_world(name):
    prop = EXPECTED[name]
    graph, events, gait = _counterexample(str(MUTANTS / f"{name}.yaml"), prop)
    played = replay_in_world(Model(graph, gait=gait), events, _world("kinematic", graph))
    assert played.stuck is None
    assert [n for n, _, _ in played.confirmed] == list(range(1, len(events) + 1))  # every event, in order
    assert prop in played.violated
    times = [t for _, t, _ in played.confirmed]
    assert times == sorted(times) and played.result.trace.ticks


def test_the_no_support_counterexample_reproduces_in_sim2d():
    graph, events, gait = _counterexample(str(MUTANTS / "no_support.yaml"), "adjacent-never-both-free")
    played = replay_in_world(Model(graph, gait=gait), events, _world("sim2d", graph))
    assert played.stuck is None and "adjacent-never-both-free" in played.violated
    assert played.confirmed[0][2] == "foothold crumbled in the world"  # the slip happened in the physics


def test_a_world_that_cannot_follow_the_trace_is_reported_not_hidden():
    graph, events, gait = _counterexample(str(MUTANTS / "no_support.yaml"), "adjacent-never-both-free")
    played = replay_in_world(Model(graph, gait=gait), events, _world("kinematic", graph), max_wait_s=0.2)
    assert played.stuck is not None and played.stuck[0] == len(played.confirmed) + 1
    assert "stroke_done" in played.stuck[1]


def test_hexnet_replay_world_end_to_end(capsys, tmp_path):
    trace = tmp_path / "cex.json"
    assert cli.main(["check", str(MUTANTS / "no_support.yaml"), "--property", "adjacent-never-both-free",
                     "--trace-out", str(trace)]) == 1
    capsys.readouterr()
    out_dir = tmp_path / "world"
    rc = cli.main(["replay", str(trace), "--world", "kinematic", "--out", str(out_dir)])
    out, err = capsys.readouterr()
    assert rc == 1 and "Traceback" not in err
    assert "in the kinematic world (flat terrain)" in out
    assert "the world reproduces the violation of adjacent-never-both-free" in out
    metrics = json.loads((out_dir / "metrics.json").read_text())
    assert metrics["events_replayed"] == metrics["events"] and metrics["violations"]
    assert (out_dir / "basogram.png").stat().st_size > 1000 and (out_dir / "trace.jsonl").exists()
    assert cli.main(["replay", str(trace), "--world", "kinematic", "--terrain", "moon"]) == 2
    assert "unknown terrain 'moon'" in capsys.readouterr().err
