"""No verdict on an invalid spec (issue 17, item 7): `hexnet check` and `hexnet export promela` refuse
whatever `hexnet lint` reports as an error, printing lint's findings on stderr, exit 2; bad arguments
are exit 2 with a one-line message."""

from __future__ import annotations

import pathlib
import re

import pytest

from hexnet import cli
from hexnet.errors import did_you_mean

HEXAPOD = pathlib.Path("spec/hexapod.yaml").read_text(encoding="utf-8")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return rc, out, err


def _variant(tmp_path, old: str, new: str) -> pathlib.Path:
    assert old in HEXAPOD
    path = tmp_path / "variant.yaml"
    path.write_text(HEXAPOD.replace(old, new, 1), encoding="utf-8")
    return path


# (what, text replaced in spec/hexapod.yaml, its replacement, the code lint reports)
INVALID = [
    ("negative femur", "femur: 0.22 m", "femur: -0.22 m", "E110"),
    ("NaN femur", "femur: 0.22 m", "femur: .nan", "E101"),
    ("NaN femur with a unit", "femur: 0.22 m", "femur: nan m", "E101"),
    ("infinite femur", "femur: 0.22 m", "femur: 1e999", "E110"),
    ("infinite femur, YAML spelling", "femur: 0.22 m", "femur: .inf", "E110"),
    ("max_delay -1", "max_delay: 0", "max_delay: -1", "E110"),
    ("misspelt link endpoint", 'to: "step_leg[i]", kind: inhibit', 'to: "stepleg[i]", kind: inhibit', "E104"),
    ("messages a list", "messages: {capacity: 4, max_delay: 0, response_bound: 1}", "messages: [4, 0, 1]", "E101"),
    ("behaviors a list", "behaviors:\n", "behaviors: [contact_leg]\nold_behaviors:\n", "E101"),
    ("links a mapping", "links:\n", "links: {free_leg: contact_leg}\nold_links:\n", "E101"),
    ("robot a number", "robot:\n", "robot: 6\nold_robot:\n", "E101"),
    ("duplicate key", "name: hexapod\n", "name: hexapod\nname: again\n", "E105"),
    ("duplicate behavior", "  lower_legs: {}\n", "  lower_legs: {}\n  lower_legs: {}\n", "E105"),
    ("gait lifting adjacent legs", "groups: [[0, 2, 4], [1, 3, 5]]", "groups: [[0, 1, 4], [2, 3, 5]]", "E301"),
]


@pytest.mark.parametrize("what,old,new,code", INVALID, ids=[c[0] for c in INVALID])
def test_check_and_export_refuse_what_lint_rejects(capsys, tmp_path, what, old, new, code):
    spec = _variant(tmp_path, old, new)
    rc, lint_out, _ = run(capsys, "lint", spec)
    assert rc in (1, 2) and f" {code} " in lint_out
    errors = [ln for ln in lint_out.splitlines() if re.search(r":\d+:\d+: E\d{3} ", ln)]
    assert errors
    for argv in (["check", spec, "--property", "no-deadlock"], ["export", "promela", spec, "-o", tmp_path / "x.pml"]):
        rc, out, err = run(capsys, *argv)
        assert rc == 2 and out == "", (what, argv[0])
        # lint's own lines, located path:line:col, then one line saying nothing was done
        assert err.splitlines()[:-1] == errors
        assert f"{spec}:" in err and "lint error" in err.splitlines()[-1]
    assert not (tmp_path / "x.pml").exists()


def test_warnings_alone_do_not_stop_a_check(capsys, tmp_path):
    """W106 (a YAML 1.1 boolean kept as text) is a warning: the spec is still checked."""
    spec = _variant(tmp_path, "    doc: alternating tripods", "    doc: yes")
    rc, out, _ = run(capsys, "lint", spec)
    assert rc == 1 and " W106 " in out and not re.search(r": E\d{3} ", out)
    rc, out, _ = run(capsys, "check", spec, "--property", "adjacent-never-both-free", "--max-states", "200")
    assert rc in (0, 1, 3) and out.startswith(f"{spec}: ")


@pytest.mark.parametrize("value", ["-1", "1.5", "two", "\u00b3", "65", ""])
def test_max_delay_must_be_a_whole_number(capsys, value):
    rc, out, err = run(capsys, "check", "spec/hexapod.yaml", "--max-delay", value)
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "--max-delay must be a whole number" in err


def test_unknown_property_says_did_you_mean(capsys):
    rc, out, err = run(capsys, "check", "spec/hexapod.yaml", "--property", "no-dedlock")
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "unknown property 'no-dedlock'; did you mean 'no-deadlock'?" in err
    rc, _, err = run(capsys, "check", "spec/hexapod.yaml", "--property", "adjacent-never-both-free",
                     "--property", "xyzzy")
    assert rc == 2 and "unknown property 'xyzzy'" in err and "did you mean" not in err


@pytest.mark.parametrize("argv,message", [(["--timeout", "nan"], "--timeout"), (["--timeout", "-1"], "--timeout"),
                                          (["--timeout", "inf"], "--timeout"), (["--max-memory", "0"], "--max-memory")])
def test_budgets_must_be_meaningful(capsys, argv, message):
    rc, out, err = run(capsys, "check", "spec/hexapod.yaml", *argv)
    assert rc == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1


def test_did_you_mean():
    assert did_you_mean("tripd", ["wave", "tripod", "tetrapod"]) == "did you mean 'tripod'?"
    assert did_you_mean("xyzzy", ["wave", "tripod"]) == ""
    assert did_you_mean("free", {"free": 1}) == "did you mean 'free'?"
