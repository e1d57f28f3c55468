"""`hexnet check`, `hexnet replay` and `hexnet export` end to end, as a user runs them."""

from __future__ import annotations

import json

from hexnet import cli

NO_SUPPORT = "tests/specs/mutants/no_support.yaml"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err
    return rc, out, err


def test_check_holds_exit_0_with_the_verdict_table(capsys):
    rc, out, _ = run(capsys, "check", "spec/hexapod.yaml", "--property", "adjacent-never-both-free",
                     "--property", "no-deadlock")
    assert rc == 0
    assert out.startswith("spec/hexapod.yaml: holds") and "adjacent-never-both-free  holds" in out
    assert "assumptions:" in out and "stability:" in out


def test_check_violation_exit_1_saves_plots_and_replays(capsys, tmp_path):
    trace, plot = tmp_path / "cex.json", tmp_path / "cex.png"
    rc, out, err = run(capsys, "check", NO_SUPPORT, "--property", "adjacent-never-both-free",
                       "--trace-out", trace, "--trace-plot", plot)
    assert rc == 1 and "VIOLATED" in out and "counterexample for adjacent-never-both-free" in out
    assert f"{NO_SUPPORT}:" in out and plot.stat().st_size > 1000
    data = json.loads(trace.read_text())
    assert data["property"] == "adjacent-never-both-free" and data["events"][-1]["percept"] == "lift"
    rc, out, _ = run(capsys, "replay", trace)
    assert rc == 1 and "violates adjacent-never-both-free" in out


def test_check_json_has_the_documented_keys(capsys):
    rc, out, _ = run(capsys, "check", NO_SUPPORT, "--property", "adjacent-never-both-free", "--format", "json")
    d = json.loads(out)
    assert rc == 1 and d["verdict"] == "violated" and d["backend"] == "native" and d["mode"] == "async"
    assert {"states", "transitions", "depth", "assumptions", "timing"} <= set(d)
    (p,) = d["properties"]
    assert p["name"] == "adjacent-never-both-free" and p["holds"] is False and p["counterexample"]["events"]


def test_budget_exit_3_says_what_was_covered(capsys):
    rc, out, _ = run(capsys, "check", "spec/hexapod.yaml", "--property", "no-deadlock", "--max-states", "300")
    assert rc == 3 and "inconclusive: stopped by max-states" in out and "not decided" in out


def test_usage_and_input_errors_exit_2(capsys, tmp_path):
    rc, _, err = run(capsys, "check", "spec/hexapod.yaml", "--property", "nope")
    assert rc == 2 and "unknown property 'nope'" in err
    rc, _, err = run(capsys, "check", "spec/hexapod.yaml", "--max-delay", "soon")
    assert rc == 2 and "--max-delay" in err
    rc, _, err = run(capsys, "check", "spec/hexapod.yaml", "--environment", "earthquake")
    assert rc == 2 and "earthquake" in err
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: [unclosed\n")
    rc, _, err = run(capsys, "check", bad)
    assert rc == 2 and f"{bad}:" in err
    junk = tmp_path / "junk.json"
    junk.write_text("{not json")
    rc, _, err = run(capsys, "replay", junk)
    assert rc == 2 and "not a counterexample" in err


def test_a_spec_with_lint_errors_is_not_checked(capsys):
    """No verdict on an invalid spec: lint's errors (here E301, E302) are printed and nothing is searched.
    The API (verify.check.check) still checks such a mutant, to show what the error leads to."""
    spec = "tests/specs/mutants/gait_adjacent_no_support.yaml"
    rc, out, err = run(capsys, "check", spec, "--property", "adjacent-never-both-free")
    assert rc == 2 and out == ""
    assert f"{spec}:132:14: E301 gait 'wave' group 0 [0, 1] lifts adjacent legs 0&1" in err
    assert "nothing was checked" in err


def test_list_properties(capsys):
    rc, out, _ = run(capsys, "check", "spec/hexapod.yaml", "--list-properties")
    assert rc == 0 and "every-leg-recovers" in out and "cog-in-support" in out


def test_export_promela_is_deterministic(capsys, tmp_path):
    a, b = tmp_path / "a.pml", tmp_path / "b.pml"
    assert run(capsys, "export", "promela", "spec/hexapod.yaml", "-o", a)[0] == 0
    assert run(capsys, "export", "promela", "spec/hexapod.yaml", "-o", b)[0] == 0
    assert a.read_bytes() == b.read_bytes() and b"init" in a.read_bytes()


def test_a_search_process_that_dies_leaves_the_cli_standing(capsys, monkeypatch):
    """The search runs in a child process: killed (as the out-of-memory killer would), it is exit 3."""
    import os
    import signal

    import verify.check

    monkeypatch.setattr(verify.check, "check", lambda graph, options: os.kill(os.getpid(), signal.SIGKILL))
    rc, out, err = run(capsys, "check", "spec/hexapod.yaml", "--property", "no-deadlock")
    assert rc == 3 and out == ""
    assert "killed by signal 9 (most likely out of memory)" in err and "--max-memory" in err


def test_errors_raised_in_the_search_process_reach_the_user(capsys, monkeypatch):
    import verify.check
    from hexnet.errors import UsageError

    def refuse(graph, options):
        raise UsageError("no such thing")
    monkeypatch.setattr(verify.check, "check", refuse)
    rc, _, err = run(capsys, "check", "spec/hexapod.yaml")
    assert rc == 2 and "hexnet check: no such thing" in err


def test_a_network_that_does_not_settle_in_sync_mode_is_exit_2_with_the_reason(capsys):
    """arbitration_exhibit's messages oscillate within one step under synchronous delivery: it has no start
    state there. That is said (exit 2, the mode cannot be used on this network), not an internal error;
    in async mode the same spec is checked and its violation found."""
    spec = "tests/specs/mutants/arbitration_exhibit.yaml"
    rc, out, err = run(capsys, "check", spec, "--mode", "sync")
    assert rc == 2 and out == ""
    assert f"{spec}: in sync mode the network does not settle" in err and "--mode async" in err
    rc, out, _ = run(capsys, "check", spec, "--property", "free-contact-exclusive", "--first-violation")
    assert rc == 1 and "free-contact-exclusive" in out
