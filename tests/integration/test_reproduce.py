"""`hexnet reproduce --quick`: every effect of the paper points the right way, and the results are reproducible."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hexnet.cli import main
from hexnet.reproduce import jobs_for, run_job

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def quick(tmp_path_factory, monkeypatch_module=None):
    out = tmp_path_factory.mktemp("reproduce")
    import os

    cwd = os.getcwd()
    elsewhere = tmp_path_factory.mktemp("cwd")
    os.chdir(elsewhere)  # not the checkout: the shipped specs are found from anywhere
    try:
        code = main(["reproduce", "--quick", "--out", str(out), "--workers", "2"])
    finally:
        os.chdir(cwd)
    assert list(elsewhere.iterdir()) == []  # nothing written outside --out
    return code, out, json.loads((out / "results.json").read_text())


def test_quick_reproduce_writes_report_and_results(quick):
    """The report (md and html), its figures and results.json with the issue's keys are written."""
    code, out, res = quick
    assert code in (0, 1)  # 1: a target missed, which --quick (3 seeds) always does for the seed count
    for key in ("speed_without_planning_m_per_min", "speed_with_planning_m_per_min", "speed_ratio",
                "bumps_per_m_without", "bumps_per_m_with", "violations", "tip_overs", "seeds"):
        assert key in res
    assert res["seeds"] == [1, 2, 3]
    md = (out / "report.md").read_text()
    assert "Paper versus ours" in md and "NO, missed" in md  # the seed-count target is missed, and said so
    for run in res["runs"]:
        for fig in run.get("figures", ()):
            assert (out / fig).exists() and fig in md
    assert "<table>" in (out / "report.html").read_text()


def test_quick_reproduce_effects_point_the_paper_s_way(quick):
    """Planning is faster with fewer bumps; tripod is chosen on clear ground only; steps are higher among rocks."""
    _code, _out, res = quick
    assert res["speed_with_planning_m_per_min"] > res["speed_without_planning_m_per_min"]
    assert res["bumps_per_m_with"] < res["bumps_per_m_without"]
    assert res["violations"] == 0 and res["tip_overs"] == 0
    seeds = res["per_seed"]
    assert max(s["tripod_share_clear"] for s in seeds) > 0.1
    assert all(s["tripod_share_rough"] <= s["tripod_share_clear"] for s in seeds)
    for s in seeds:
        assert s["lift"]["mean_high_m"] > s["lift"]["mean_low_m"]
    d = res["dante"]  # Dante II walks by frames down the slope near the paper's 0.51 m/min (it stalled once)
    assert 0.3 < d["speed_m_per_min"] <= 0.67 and not d["tipped_over"] and d["violations"] == 0


def test_same_seed_same_results(quick):
    """A walk of (c) run again in this process gives exactly the numbers the pool's worker wrote."""
    _code, _out, res = quick
    import os

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        job = next(j for j in jobs_for([1, 2, 3], quick=True, spec="spec/hexapod.yaml", dante="spec/dante2.yaml")
                   if j.run == "c-planned" and j.seed == 2)
        again = run_job(job)
    finally:
        os.chdir(cwd)
    again.pop("wall_s")
    stored = next(r for r in res["runs"] if r["run"] == "c-planned" and r["seed"] == 2)
    assert json.loads(json.dumps(again, sort_keys=True)) == {k: v for k, v in stored.items() if k != "figures"}


def test_the_same_run_in_another_process_and_directory_gives_the_same_results(quick, tmp_path):
    """``hexnet reproduce --quick`` from a fresh process (another working directory, another hash seed, one
    worker instead of two) writes the same results.json outside ``timing``, and nothing outside --out."""
    import os
    import subprocess
    import sys

    _code, _out, res = quick
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    done = subprocess.run([sys.executable, "-m", "hexnet", "reproduce", "--quick", "--workers", "1",
                           "--out", str(tmp_path / "out")], cwd=cwd, capture_output=True, text=True, timeout=900,
                          env={**os.environ, "PYTHONHASHSEED": "4242"})
    assert done.returncode in (0, 1), done.stderr
    again = json.loads((tmp_path / "out" / "results.json").read_text())
    assert list(cwd.iterdir()) == []
    assert {k: v for k, v in again.items() if k != "timing"} == {k: v for k, v in res.items() if k != "timing"}
