"""The same inputs give byte-identical outputs across processes (DESIGN section 8)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(args: list[str], cwd: Path) -> bytes:
    proc = subprocess.run([sys.executable, "-m", "hexnet", *args], cwd=cwd, capture_output=True, check=False)
    return proc.stdout + b"\0" + proc.stderr + b"\0" + str(proc.returncode).encode()


@pytest.fixture(scope="module")
def broken(tmp_path_factory) -> Path:
    text = (ROOT / "spec" / "hexapod.yaml").read_text()
    text = text.replace('from: "free_leg[i]", to: "contact_leg', 'from: "fre_leg[i]", to: "contact_leg')
    text = text.replace("[[0, 4], [1, 5], [2, 3]]", "[[0, 1], [4, 5], [2, 3]]")
    path = tmp_path_factory.mktemp("det") / "broken.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("fmt", ["text", "json", "sarif"])
def test_lint_output_is_identical_across_processes(broken, fmt):
    """Three processes linting the same broken spec print the same bytes and exit the same."""
    outs = {_run(["lint", "--format", fmt, str(broken), "spec/dante2.yaml"], ROOT) for _ in range(3)}
    assert len(outs) == 1


@pytest.mark.parametrize("suffix", [".dot", ".mmd"])
def test_graph_text_output_is_identical_across_processes(tmp_path, suffix):
    """Three processes drawing the hexapod as text write the same bytes."""
    outputs = set()
    for k in range(3):
        out = tmp_path / f"g{k}{suffix}"
        _run(["graph", "spec/hexapod.yaml", "-o", str(out)], ROOT)
        outputs.add(out.read_bytes())
    assert len(outputs) == 1


def test_fmt_output_is_identical_across_processes():
    """Three processes formatting the hexapod print the same canonical YAML."""
    assert len({_run(["fmt", "spec/hexapod.yaml"], ROOT) for _ in range(3)}) == 1


# -- check, run and export (issue 8, item 6): three processes, byte for byte outside `timing` ----

TIMING = re.compile(rb'\n\s*"timing": \{[^{}]*\},?')


def _without_timing(out: bytes) -> bytes:
    """``out`` with its one ``"timing": {...}`` member cut out (it is the only wall-clock figure)."""
    cut, n = TIMING.subn(b"", out)
    assert n == 1, out[:400]
    return cut


def test_check_json_is_identical_across_processes():
    """Three processes checking a seeded bug print the same JSON (counterexample included) but for timing."""
    args = ["check", "tests/specs/mutants/no_support.yaml", "--property", "adjacent-never-both-free",
            "--property", "no-deadlock", "--format", "json"]
    outs = {_without_timing(_run(args, ROOT)) for _ in range(3)}
    assert len(outs) == 1
    assert b'"verdict": "violated"' in outs.pop()


def test_run_outputs_are_identical_across_processes(tmp_path):
    """Three processes walking the hexapod for half a minute write the same trace, metrics and summary."""
    seen = set()
    for k in range(3):
        cwd = tmp_path / f"p{k}"
        cwd.mkdir()
        out = _run(["run", str(ROOT / "spec" / "hexapod.yaml"), "--minutes", "0.5", "--seed", "7",
                    "--terrain", "rough", "--no-plots", "--out", "walk"], cwd)
        trace = (cwd / "walk" / "trace.jsonl").read_bytes()
        metrics = _without_timing((cwd / "walk" / "metrics.json").read_bytes())
        seen.add((out, trace, metrics))
    assert len(seen) == 1


def test_promela_export_is_identical_across_processes():
    """Three processes exporting the hexapod to Promela print the same model."""
    outs = {_run(["export", "promela", "spec/hexapod.yaml"], ROOT) for _ in range(3)}
    assert len(outs) == 1
