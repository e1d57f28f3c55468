"""A default check covers every gait, the free gait and switching among them, each with the full
environment, and reports per gait (issue 17, items 1 and 4)."""

from __future__ import annotations

import json
from pathlib import Path

from hexnet import cli

ROOT = Path(__file__).resolve().parents[2]
HEXAPOD = str(ROOT / "spec" / "hexapod.yaml")
DANTE = str(ROOT / "spec" / "dante2.yaml")


def _json(capsys, *argv: str) -> tuple[int, dict]:
    rc = cli.main(["check", *argv, "--format", "json"])
    return rc, json.loads(capsys.readouterr().out)


def test_gait_restricts_the_search_and_says_what_was_left_out(capsys):
    """--gait wave: one search, per-gait figures for it alone, and gait-switching said to be not checked."""
    rc, data = _json(capsys, HEXAPOD, "--gait", "wave")
    assert rc == 0 and data["verdict"] == "holds"
    assert set(data["coverage"]["gaits"]) == {"wave"} and data["gaits_searched"] == ["wave"]
    assert "gait-switching" not in {p["name"] for p in data["properties"]}
    assert any("gait-switching not checked: only the wave gait is searched" in a for a in data["assumptions"])
    assert all(p["gaits"] == {"wave": True} for p in data["properties"])


def test_an_unknown_gait_is_a_usage_error_with_a_suggestion(capsys):
    assert cli.main(["check", HEXAPOD, "--gait", "tripd"]) == 2
    err = capsys.readouterr().err
    assert "unknown gait 'tripd'" in err and "did you mean 'tripod'" in err and "Traceback" not in err


def test_the_free_gait_is_live_under_the_stated_progress_rule(capsys):
    """Started in the free gait every leg recovers, and the verdict says under which fairness."""
    rc, data = _json(capsys, HEXAPOD, "--gait", "free", "--property", "every-leg-recovers")
    assert rc == 0 and data["properties"][0]["gaits"] == {"free": True}
    assert data["assumed"]["fairness"] == "weak" and data["assumed"]["max_delay"] == 0
    assert any(a.startswith("strong fairness of raise_legs' choice") for a in data["assumptions"])
    assert any("finitely often" in a for a in data["assumptions"])


def test_gait_cycles_is_decided_on_every_declared_gait(capsys):
    rc, data = _json(capsys, HEXAPOD, "--gait", "wave", "--gait", "tripod", "--property", "gait-cycles")
    assert rc == 0 and data["properties"][0]["gaits"] == {"wave": True, "tripod": True}


def test_dante_ii_breaks_support_when_switching_back_from_the_free_gait(capsys):
    """Found by searching switches with the environment: a slip on the standing frame during a free-gait
    step, then the switch back to frame walking lifts the other frame beside the foot still regaining
    its hold. The counterexample shows both gait switches."""
    rc = cli.main(["check", DANTE, "--property", "gait-switching"])
    out = capsys.readouterr().out
    assert rc == 1 and any(line.split() == ["gait-switching", "VIOLATED"] for line in out.splitlines())
    assert "raise_legs gait set to free" in out and "raise_legs gait set to frame" in out and "percept slip" in out
