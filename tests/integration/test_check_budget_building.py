"""--timeout and --max-memory bound a whole check, not only its search (issue 17, item 7): building the
model (symmetry detection: up to 8! leg permutations) and the reports after the search (the largest
stable stride enumerates support sets: ~10**12 on a 64-leg ladder) end in exit 3 with what was covered.
The Promela export of a robot it cannot tabulate is a refusal (exit 2), never an internal error."""

from __future__ import annotations

import json
import pathlib
import re

import pytest

from hexnet import cli
from hexnet.testing.strategies import to_yaml
from test_check_limits_family import doubling  # the family's spec documents, defined there



def _cli(capsys, *argv: str) -> tuple[int, str, str]:
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return rc, out, err


def ladder(n: int) -> str:
    """The shipped hexapod's network on ``n`` legs (two sides of n/2, each leg adjacent to its neighbours on
    its side and to the leg opposite), with a one-leg wave gait: lint-clean."""
    half = n // 2
    text = pathlib.Path("spec/hexapod.yaml").read_text(encoding="utf-8")
    adjacency = ([[i, i + 1] for i in range(half - 1)] + [[half + i, half + i + 1] for i in range(half - 1)]
                 + [[i, half + i] for i in range(half)])
    wave = [[i] for i in reversed(range(half))] + [[i] for i in reversed(range(half, n))]
    text = text.replace("  legs: 6\n", f"  legs: {n}\n")
    text = re.sub(r"  adjacency: \[\[0, 1\].*\n", f"  adjacency: {adjacency}\n", text)
    text = re.sub(r"    left: .*\n    right: .*\n", f"    left: {list(range(half))}\n    right: {list(range(half, n))}\n",
                  text)
    text = text.replace("dof: 18", f"dof: {3 * n}").replace("body_length: 0.60 m", f"body_length: {0.1 * half:.2f} m")
    text = re.sub(r"gaits:\n(  .*\n|    .*\n)+", f"gaits:\n  wave:\n    groups: {wave}\n", text)
    return text.replace("choices: [wave, tetrapod, tripod, free]", "choices: [wave, free]")


@pytest.fixture(scope="module")
def specs(tmp_path_factory) -> dict[str, pathlib.Path]:
    root = tmp_path_factory.mktemp("wide")
    out = {"doubling-8": root / "doubling-8.yaml", "ladder-32": root / "ladder-32.yaml",
           "ladder-64": root / "ladder-64.yaml"}
    out["doubling-8"].write_text(to_yaml(doubling(8)), encoding="utf-8")
    out["ladder-32"].write_text(ladder(32), encoding="utf-8")
    out["ladder-64"].write_text(ladder(64), encoding="utf-8")
    return out


def test_the_wide_specs_are_lint_clean(specs, capsys):
    for path in specs.values():
        rc, out, _ = _cli(capsys, "lint", path, "--select", "E")
        assert rc == 0 and out == "", out


@pytest.mark.parametrize("budget,reason,phase", [
    (["--timeout", "1"], "timeout", "looking for symmetries (leg permutation "),
    (["--max-memory", "100KB"], "max-memory", "building the model"),  # the heap the check has built up so far
])
def test_the_budget_covers_model_building(specs, capsys, budget, reason, phase):
    """8 mutually adjacent legs: 40,319 candidate permutations, minutes of work before any search. The budget
    stops it there: exit 3, nothing decided, the report says where it stopped."""
    rc, out, _ = _cli(capsys, "check", specs["doubling-8"], "--environment", "slip,unguarded", "--format", "json",
                      *budget)
    data = json.loads(out)
    assert rc == 3 and data["verdict"] == "inconclusive" and data["states"] == 0
    assert all(p["holds"] is None for p in data["properties"])
    cov = data["coverage"]
    assert cov["complete"] is False and cov["stopped_by"] == reason
    assert cov["stopped_while"].startswith(phase)
    rc, out, _ = _cli(capsys, "check", specs["doubling-8"], "--environment", "slip,unguarded", *budget)
    assert rc == 3 and f"inconclusive: stopped by {reason} while {phase}" in out


def test_the_stability_report_is_bounded_without_a_budget(specs, capsys):
    """A 64-leg ladder allows ~10**12 support sets: the largest stable stride is not computed, and says why."""
    rc, out, _ = _cli(capsys, "check", specs["ladder-64"], "--property", "no-deadlock", "--max-states", "300",
                      "--format", "json")
    data = json.loads(out)
    assert rc == 3 and data["coverage"]["stopped_by"] == "max-states"
    st = data["stability"]
    assert st["largest_stable_stride_m"] is None
    assert st["largest_stable_stride_not_computed"] == "the adjacency rule allows more than 65,536 support sets"


def test_a_64_leg_check_ends_within_its_timeout_with_what_was_covered(specs, capsys):
    """The issue's case: lint-clean, 64 legs, every property, --timeout and --max-memory."""
    rc, out, _ = _cli(capsys, "check", specs["ladder-64"], "--timeout", "3", "--max-memory", "500MB",
                      "--format", "json")
    data = json.loads(out)
    assert rc == 3 and data["verdict"] == "inconclusive"
    cov = data["coverage"]
    # on a loaded machine the model (64 legs, its heap traced) may take the whole budget: said so
    assert cov["stopped_by"] == "timeout" and (data["states"] > 0 or "stopped_while" in cov)
    assert not any(p["holds"] is False for p in data["properties"])


@pytest.mark.parametrize("name", ["ladder-32", "ladder-64"])
def test_export_of_more_legs_than_it_covers_is_a_refusal(specs, capsys, tmp_path, name):
    out_file = tmp_path / "x.pml"
    rc, out, err = _cli(capsys, "export", "promela", specs[name], "-o", out_file)
    assert rc == 2 and out == "" and not out_file.exists()
    assert f"hexnet export: {specs[name]}: the Promela export covers robots with at most 14 legs" in err
    assert len(err.strip().splitlines()) == 1
