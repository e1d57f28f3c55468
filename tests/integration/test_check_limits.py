"""Budgets stop the search close to where they were set, with exit 3 and an honest partial report.

The space: the shipped hexapod with one world event allowed to overtake a message (``--max-delay 1``),
where the first violation of adjacency lies 25 events and about 120k states deep: beyond every budget below.
"""

from __future__ import annotations

import json

import pytest

from hexnet import cli

BASE = ["check", "spec/hexapod.yaml", "--max-delay", "1", "--property", "adjacent-never-both-free",
        "--format", "json"]


def _check(capsys, *budget: str) -> dict:
    rc = cli.main(BASE + list(budget))
    out, err = capsys.readouterr()
    assert rc == 3 and "Traceback" not in err
    data = json.loads(out)
    assert data["verdict"] == "inconclusive" and data["properties"][0]["holds"] is None
    assert data["coverage"]["complete"] is False and data["coverage"]["frontier"] > 0
    return data


@pytest.mark.parametrize("limit", [2_000, 7_000])
def test_max_states_stops_within_ten_percent(capsys, limit):
    data = _check(capsys, "--max-states", str(limit))
    assert data["coverage"]["stopped_by"] == "max-states"
    assert limit <= data["states"] <= 1.1 * limit


def test_max_depth_stops_at_the_depth(capsys):
    data = _check(capsys, "--max-depth", "15")
    assert data["coverage"]["stopped_by"] == "depth" and data["depth"] == 15


def test_max_memory_stops_within_ten_percent(capsys):
    budget = 16 * 2**20
    data = _check(capsys, "--max-memory", "16MiB")
    assert data["coverage"]["stopped_by"] == "max-memory"
    peak = data["coverage"]["bytes_per_state"] * data["states"]
    assert peak <= 1.1 * budget
