"""hexnet fuzz: campaigns that pass on the shipped spec and find the seeded bugs (issue 7, items 5 and 6)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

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


@pytest.mark.parametrize("mutant", ["no_support", "late_support"])
def test_the_campaign_finds_the_seeded_bug_and_saves_a_replayable_reproducer(capsys, tmp_path, mutant):
    """Without support, or with support's inhibit sent only once the neighbour is free, crumbling footholds
    let two adjacent legs off the ground; the shrunk reproducer replays to the same violation."""
    path = str(MUTANTS / f"{mutant}.yaml")
    rc = cli.main(["fuzz", path, "--examples", "80", *CRUMBLES, "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 1
    assert "violations: 1 — adjacent-never-both-free" in out and "#: off the ground" in out
    saved = tmp_path / f"{mutant}-seed0.json"
    doc = json.loads(saved.read_text())
    assert doc["violations"][0]["name"] == "adjacent-never-both-free"
    assert [f["kind"] for f in doc["scenario"]["faults"]] == ["crumble"] * len(doc["scenario"]["faults"])
    assert cli.main(["fuzz", path, "--replay", str(saved)]) == 1
    assert "adjacent-never-both-free" in capsys.readouterr().out
    # The shipped spec walks the same reproducer without a violation.
    assert cli.main(["fuzz", SPEC, "--replay", str(saved)]) == 0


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
