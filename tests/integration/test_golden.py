"""Golden files: the DOT, Mermaid and Promela renderings of spec/hexapod.yaml (tests/golden/).

Regenerate after an intended change of a renderer, and review the diff:

    HEXNET_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/integration/test_golden.py

The Promela export (src/verify/promela.py) is still being worked on: when it changes on purpose,
regenerate hexapod.pml with the command above rather than editing it by hand.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from hexnet import cli

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"
UPDATE = os.environ.get("HEXNET_UPDATE_GOLDEN") == "1"
REGEN = "HEXNET_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/integration/test_golden.py"

# golden file -> the hexnet command (with {out} for the output path) that writes it
OUTPUTS = {
    "hexapod.dot": ["graph", "spec/hexapod.yaml", "-o", "{out}"],
    "hexapod.mmd": ["graph", "spec/hexapod.yaml", "-o", "{out}"],
    "hexapod.pml": ["export", "promela", "spec/hexapod.yaml", "-o", "{out}"],
}


@pytest.mark.parametrize("name", sorted(OUTPUTS))
def test_output_matches_golden_file(name, tmp_path, monkeypatch, capsys):
    """``hexnet graph`` / ``hexnet export promela`` write exactly the golden bytes."""
    monkeypatch.chdir(ROOT)  # the outputs name the spec by the path given
    out = tmp_path / name
    rc = cli.main([a.format(out=out) for a in OUTPUTS[name]])
    capsys.readouterr()
    assert rc == 0
    got = out.read_bytes()
    golden = GOLDEN / name
    if UPDATE:
        golden.write_bytes(got)
    assert golden.exists(), f"no golden file {golden}; create it with: {REGEN}"
    assert got == golden.read_bytes(), f"{name} differs from its golden file; if intended: {REGEN}"
