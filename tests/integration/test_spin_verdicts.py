"""``check --backend spin`` reports every property the native checker reports, and never says "holds" for one
SPIN did not decide; ``export promela`` works at every delay bound. Agreement on verdicts:
test_spin_agreement.py."""

from __future__ import annotations

import json
import pathlib
import shutil

import pytest

import hexnet
from hexnet import cli
from verify.check import Options, check
from verify.search import Budget

needs_spin = pytest.mark.skipif(shutil.which("spin") is None or shutil.which("gcc") is None,
                                reason="spin or gcc not installed")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err
    return rc, out, err


@needs_spin
def test_spin_reports_every_native_property_and_the_unchecked_ones_are_inconclusive(capsys):
    from verify.spin import NOT_CHECKED, check_spin

    g = hexnet.compile(hexnet.load("spec/hexapod.yaml"))
    native = check(g, Options(budget=Budget(timeout=600)))
    spin = check_spin(g, Options(), optimize="-O0")
    assert [p.name for p in spin.properties] == [p.name for p in native.properties]  # same names, same order
    unchecked = [p for p in spin.properties if p.name in NOT_CHECKED]
    assert unchecked and all(p.holds is None and p.reason for p in unchecked)
    for p in spin.properties:
        if p.name not in NOT_CHECKED:
            assert p.holds == {q.name: q.holds for q in native.properties}[p.name], p.name
    assert spin.verdict == "inconclusive" and spin.exit_code == 3  # never "holds" with a property unchecked
    assert set(spin.extra["spin"]["not_checked"]) == {p.name for p in unchecked}


@needs_spin
def test_cli_spin_text_headline_names_what_spin_did_not_check(capsys):
    from verify.spin import NOT_CHECKED

    rc, out, _ = run(capsys, "check", "spec/hexapod.yaml", "--backend", "spin")
    assert rc == 3
    head = out.splitlines()[0]
    assert head.startswith("spec/hexapod.yaml: inconclusive; SPIN did not check ")
    for name in NOT_CHECKED:
        assert name in head
        assert any(line.split()[:3] == [name, "not", "checked:"] for line in out.splitlines())
    assert "holds  (" not in head
    assert "spin; gaits wave, tetrapod, tripod, free; " in head  # the gaits searched, as natively
    gaits = "gaits searched, each from its start: wave, tetrapod, tripod, free"
    assert any(line.strip().startswith(f"- {gaits} (one SPIN model per gait") for line in out.splitlines())


@needs_spin
def test_cli_spin_json_has_every_property_with_null_and_a_reason(capsys):
    from verify.spin import NOT_CHECKED

    rc, out, _ = run(capsys, "check", "spec/hexapod.yaml", "--backend", "spin", "--format", "json")
    assert rc == 3
    data = json.loads(out)
    assert data["verdict"] == "inconclusive" and data["backend"] == "spin"
    g = hexnet.compile(hexnet.load("spec/hexapod.yaml"))
    from verify.check import property_names

    names = list(property_names(g))
    late = ["every-leg-recovers", "gait-cycles", "gait-switching"]
    assert [p["name"] for p in data["properties"]] == [n for n in names if n not in late] + late
    every = ["wave", "tetrapod", "tripod", "free"]
    for p in data["properties"]:
        if p["name"] in NOT_CHECKED:
            assert p["holds"] is None and p["not_checked"] is True and p["reason"]
        else:
            assert p["holds"] is True and "not_checked" not in p
            assert p["gaits"] == {g: True for g in every}, p["name"]  # per gait, as natively
    by = {p["name"]: p for p in data["properties"]}
    assert by["every-leg-recovers"]["gaits"] == {g: None for g in every}
    assert by["gait-cycles"]["gaits"] == {g: None for g in every if g != "free"} and by["gait-switching"]["gaits"] == {}
    assert data["gaits_searched"] == every and set(data["coverage"]["gaits"]) == set(every)  # (JSON keys sorted)
    for g, cov in data["coverage"]["gaits"].items():
        assert cov["states"] > 0 and cov["complete"] and cov["verdict"] == "inconclusive", g
    assert data["states"] == sum(c["states"] for c in data["coverage"]["gaits"].values())


@needs_spin
def test_cli_spin_only_unchecked_properties_asked_runs_no_search_and_is_inconclusive(capsys):
    rc, out, _ = run(capsys, "check", "spec/hexapod.yaml", "--backend", "spin", "--property", "gait-cycles")
    assert rc == 3 and "SPIN did not check gait-cycles" in out.splitlines()[0]


@needs_spin
def test_cli_spin_violation_still_wins_over_unchecked(capsys):
    rc, out, _ = run(capsys, "check", "tests/specs/mutants/no_support.yaml", "--backend", "spin",
                     "--property", "adjacent-never-both-free", "--property", "gait-switching")
    assert rc == 1 and out.startswith("tests/specs/mutants/no_support.yaml: violated; SPIN did not check gait-switching")


@pytest.mark.parametrize("delay", ["0", "1", "2", "unbounded"])
def test_cli_export_promela_at_every_delay_bound(capsys, tmp_path, delay):
    out = tmp_path / "m.pml"
    rc, _, err = run(capsys, "export", "promela", "spec/hexapod.yaml", "--max-delay", delay, "-o", out)
    assert rc == 0, err
    text = out.read_text()
    assert "init {" in text and f"max_delay {delay}" in text


def test_cli_export_promela_max_delay_from_the_spec_and_bad_values(capsys, tmp_path):
    spec = tmp_path / "hex1.yaml"
    spec.write_text(pathlib.Path("spec/hexapod.yaml").read_text(encoding="utf-8").replace("max_delay: 0", "max_delay: 1"))
    rc, out, err = run(capsys, "export", "promela", spec)
    assert rc == 0 and "max_delay 1:" in out, err
    rc, _, err = run(capsys, "export", "promela", "spec/hexapod.yaml", "--max-delay", "-1")
    assert rc == 2 and "--max-delay" in err


@needs_spin
def test_cli_spin_gait_restricts_the_search_as_natively(capsys):
    """--gait with --backend spin: only that gait's model; gait-switching needs two and is then not reported."""
    rc, out, _ = run(capsys, "check", "tests/specs/mutants/no_support.yaml", "--backend", "spin", "--format", "json",
                     "--gait", "tetrapod", "--property", "adjacent-never-both-free")
    data = json.loads(out)
    assert rc == 1 and data["gaits_searched"] == ["tetrapod"] and list(data["coverage"]["gaits"]) == ["tetrapod"]
    p = data["properties"][0]
    assert p["holds"] is False and p["gaits"] == {"tetrapod": False} and p["counterexample_gait"] == "tetrapod"
    assert p["counterexample"]["gait"] == "tetrapod"
    rc, _, err = run(capsys, "check", "spec/hexapod.yaml", "--backend", "spin", "--gait", "trypod")
    assert rc == 2 and "unknown gait 'trypod'" in err


def test_cli_export_promela_gait(capsys, tmp_path):
    rc, out, err = run(capsys, "export", "promela", "spec/hexapod.yaml", "--gait", "tripod")
    assert rc == 0 and "raise_legs gait: tripod, from its start" in out, err
    rc, out, _ = run(capsys, "export", "promela", "spec/hexapod.yaml")
    assert rc == 0 and "raise_legs gait: wave, from its start" in out  # the spec's, as before
    rc, _, err = run(capsys, "export", "promela", "spec/hexapod.yaml", "--gait", "trypod")
    assert rc == 2 and "unknown gait 'trypod'" in err
