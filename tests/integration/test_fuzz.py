"""hexnet fuzz: campaigns that pass on the shipped spec and find the seeded bugs (issue 7, items 5 and 6)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import hexnet
from hexnet import cli

ROOT = Path(__file__).resolve().parents[2]
SPEC = str(ROOT / "spec" / "hexapod.yaml")
MUTANTS = ROOT / "tests" / "specs" / "mutants"
CRUMBLES = ["--faults", "crumble", "--seconds", "5:15", "--gaits", "wave,tetrapod,free", "--shrink-budget", "30"]


def test_help_names_every_option_and_fault(capsys):
    """--help documents the options, the fault kinds and the exit codes."""
    assert cli.main(["fuzz", "--help"]) == 0
    out = capsys.readouterr().out
    for word in ("--examples", "--seed", "--faults", "--world", "--replay", "slip", "crumble", "dropout", "stuck",
                 "late_planner", "Exit 0", "1 on a violation", "2 on bad"):
        assert word in out


@pytest.mark.parametrize("argv, message", [
    (["nowhere.yaml"], "nowhere.yaml"),
    ([SPEC, "--faults", "earthquake"], "unknown fault kind 'earthquake'"),
    ([SPEC, "--examples", "0"], "--examples must be at least 1"),
    ([SPEC, "--gaits", "gallop"], "unknown gait 'gallop'"),
    ([SPEC, "--terrains", "moon"], "unknown terrain preset 'moon'"),
    ([SPEC, "--seconds", "9:3"], "expected MIN:MAX"),
    ([SPEC, "--replay", SPEC], "not a reproducer"),
])
def test_bad_input_exits_2_with_a_message(capsys, argv, message):
    """Unloadable specs, unknown faults, gaits or presets and bad numbers exit 2 and say what is wrong."""
    assert cli.main(["fuzz", *argv]) == 2
    captured = capsys.readouterr()
    assert message in captured.err and "Traceback" not in captured.err


def test_a_short_campaign_on_the_shipped_spec_finds_nothing(capsys, tmp_path):
    """Twenty walks with every fault kind: exit 0, a summary with the figures, no reproducer written."""
    rc = cli.main(["fuzz", SPEC, "--examples", "20", "--seed", "4", "--gaits", "wave,tetrapod,free",
                   "--out", str(tmp_path), "--format", "json"])
    summary = json.loads(capsys.readouterr().out)
    assert rc == 0 and summary["examples"] == 20 and summary["violations"] == 0
    assert summary["faults_survived"] == sum(summary["faults_injected"].values()) > 0
    assert list(tmp_path.iterdir()) == []


# Examples the seeded-bug campaign below needs to find each mutant's bug for every seed from 0 to 19,
# measured by bench/fuzz_budget.py (first failing example per seed, the largest over the 20 seeds:
# no_support 121, late_support 193 at seed 5), and held by test_the_bug_budget_holds_for_twenty_seeds (make soak).
BUG_BUDGET = 200
BUG_SEEDS = range(20)
FOUND = ("adjacent-never-both-free", "cog-in-support", "tipped-over")  # what the missing support leads to


@pytest.mark.parametrize("mutant", ["no_support", "late_support"])
def test_the_campaign_finds_the_seeded_bug_and_saves_a_replayable_reproducer(capsys, tmp_path, mutant):
    """Without support, or with support's inhibit sent only once the neighbour is free, crumbling footholds
    let two adjacent legs off the ground (and the robot may tip); the shrunk reproducer replays to the
    same violation, and the shipped spec walks it safely.

    The campaign is a function of its seed (hexnet.testing.sampling), so seed 0 finds the bug in this
    process as in any other; the budget of BUG_BUDGET examples finds it for each of the seeds 0 to 19."""
    path = str(MUTANTS / f"{mutant}.yaml")
    rc = cli.main(["fuzz", path, "--examples", str(BUG_BUDGET), *CRUMBLES, "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 1
    assert "violations: 1 — " in out and "#: off the ground" in out
    saved = tmp_path / f"{mutant}-seed0.json"
    doc = json.loads(saved.read_text())
    assert doc["violations"][0]["name"] in FOUND
    assert [f["kind"] for f in doc["scenario"]["faults"]] == ["crumble"] * len(doc["scenario"]["faults"])
    assert cli.main(["fuzz", path, "--replay", str(saved)]) == 1
    assert doc["violations"][0]["name"] in capsys.readouterr().out
    # The shipped spec walks the same reproducer without a violation.
    assert cli.main(["fuzz", SPEC, "--replay", str(saved)]) == 0


@pytest.mark.skipif(not os.environ.get("HEXNET_SOAK"), reason="up to 20 x 200 walks per mutant: runs in make soak")
@pytest.mark.parametrize("mutant", ["no_support", "late_support"])
def test_the_bug_budget_holds_for_twenty_seeds(mutant):
    """BUG_BUDGET examples find each mutant's bug for every one of the seeds 0 to 19 (not one seed's luck)."""
    from hexnet.testing.campaign import fuzz
    from hexnet.testing.sampling import draw_scenario

    graph = hexnet.compile(hexnet.load(MUTANTS / f"{mutant}.yaml"))

    def sampler(c):
        return draw_scenario(c, graph, faults=("crumble",), seconds=(5.0, 15.0), gaits=("wave", "tetrapod", "free"))
    missed = [seed for seed in BUG_SEEDS
              if fuzz(graph, examples=BUG_BUDGET, seed=seed, sampler=sampler, shrink_budget=0).failure is None]
    assert not missed, f"{mutant}: no violation within {BUG_BUDGET} examples for seeds {missed}"


_PREPARED = """
import sys, numpy, matplotlib, networkx, hypothesis
import hexnet.testing.strategies, hexnet.kinematics, hexnet.render, verify.model, sim2d
from hypothesis import given, strategies as st
given(st.integers(0, 10**9))(lambda n: None)()  # hypothesis has run, and collected its constants
from hexnet.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _campaign_in_a_process(cwd: Path, argv: list[str], prepared: bool, hashseed: str) -> tuple[int, dict]:
    env = {**os.environ, "PYTHONHASHSEED": hashseed}
    if prepared:  # the preparing hypothesis run keeps its own folder out of the directory watched
        env["HYPOTHESIS_STORAGE_DIRECTORY"] = str(cwd.parent / "hypothesis-of-the-preparation")
    cmd = [sys.executable, "-c", _PREPARED, *argv] if prepared else [sys.executable, "-m", "hexnet", *argv]
    done = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode in (0, 1), done.stderr
    summary = json.loads(done.stdout)
    summary.pop("timing")
    return done.returncode, summary


@pytest.mark.parametrize("spec, examples", [(SPEC, 12), (str(MUTANTS / "no_support.yaml"), 3)])
def test_a_campaign_is_a_function_of_its_seed_in_any_process_and_directory(tmp_path, spec, examples):
    """The same campaign from the shell and from a process that imported numpy, matplotlib, networkx,
    hypothesis (and ran a hypothesis test) and much of hexnet first, in two working directories with
    different hash seeds: the same JSON outside ``timing``, the same reproducer, and nothing written
    outside ``--out`` (no ``.hypothesis/`` folder)."""
    argv = ["fuzz", spec, "--examples", str(examples), "--seed", "5", "--seconds", "5:15", "--format", "json",
            "--shrink-budget", "5"]
    results = []
    for name, prepared, hashseed in (("plain", False, "0"), ("prepared", True, "12345")):
        cwd = tmp_path / name
        cwd.mkdir()
        out = tmp_path / f"out-{name}"
        rc, summary = _campaign_in_a_process(cwd, [*argv, "--out", str(out)], prepared, hashseed)
        assert list(cwd.iterdir()) == []
        reproducer = summary.pop("reproducer", None)
        saved = json.loads(Path(reproducer).read_text()) if reproducer else None
        if saved:
            saved.pop("replay")
        results.append((rc, summary, saved))
    assert results[0] == results[1]
    assert results[0][1]["examples"] == examples or results[0][0] == 1


def test_the_saved_tip_over_reproducer_walks_safely(capsys):
    """The reproducer hexnet fuzz found on the shipped spec (seed 1, example 58 of 1000) walks safely.

    It tipped when a stroke carried supporting feet 3 cm behind the stride envelope the checker
    proves the margin over; a stroke now ends at the envelope's back edge."""
    saved = ROOT / "tests" / "specs" / "fuzz" / "hexapod_tips_after_deep_crumble.json"
    rc = cli.main(["fuzz", SPEC, "--replay", str(saved)])
    assert "tipped-over" not in capsys.readouterr().out
    assert rc == 0


def test_the_saved_dropout_reproducer_walks_safely(capsys):
    """The reproducer of the campaign without crumbles (seed 0, example 279 of 1000) walks safely.

    A frozen contact sensor kept contact_leg pushing a landed foot down, lifting the body off a
    neighbour's foot; a seeking foot the ground has stopped (joint encoders) is now held."""
    saved = ROOT / "tests" / "specs" / "fuzz" / "hexapod_dropout_free_gait.json"
    rc = cli.main(["fuzz", SPEC, "--replay", str(saved)])
    assert "adjacent-never-both-free" not in capsys.readouterr().out
    assert rc == 0


def test_the_saved_posture_step_reproducer_walks_safely(capsys):
    """The reproducer of the campaign with seed 2 (example 586 of 1000) walks safely.

    After a 10 cm crumble under leg 3 the pitch behavior, correcting 0.21 rad, raised the front
    feet's references 7 mm in one tick: the world took it as lifting leg 0 beside the lost foothold,
    and the body tipped. Roll and pitch increments now move no foot more than 3 mm a tick."""
    saved = ROOT / "tests" / "specs" / "fuzz" / "hexapod_tips_posture_step.json"
    rc = cli.main(["fuzz", SPEC, "--replay", str(saved)])
    assert "tipped-over" not in capsys.readouterr().out
    assert rc == 0


def test_tripod_among_rocks_with_a_lost_message_walks_safely(capsys):
    """The reproducer of a campaign walking every gait everywhere (example 165 of seed 0): the tripod on
    a rough step at twice Moore's density, 20 % of messages lost and resent.

    A planted leg no behavior drove for a moment (its contact_leg inhibited, its free_leg's exhibit
    not yet delivered) was held where it stood after posture had moved the other feet; the pose the
    world fitted to them left a corner foot more than the lift threshold below its reference, it let
    go, and the body tipped. Such a leg is now held before posture and moves with the rest."""
    saved = ROOT / "tests" / "specs" / "fuzz" / "hexapod_tripod_idle_leg.json"
    rc = cli.main(["fuzz", SPEC, "--replay", str(saved)])
    assert "tipped-over" not in capsys.readouterr().out
    assert rc == 0
