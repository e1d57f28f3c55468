"""The malformed-spec corpus (tests/corpus/lint): every case lints to exactly its recorded exit code
and diagnostics (code, line, column), in-process and without a traceback. Adding a case is adding a
folder; tests/corpus/lint/generate.py regenerates the generated ones."""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
from pathlib import Path

import pytest
import yaml

from hexnet import cli
from hexnet.diagnostics import CODES

HERE = Path(__file__).resolve().parent / "lint"
CASES = sorted(p.parent for p in HERE.glob("*/expect.yaml"))

_spec = importlib.util.spec_from_file_location("lint_corpus_generate", HERE / "generate.py")
generate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(generate)


def _lint(path: Path, args: list[str]) -> tuple[int, list[dict], str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = cli.main(["lint", "--format", "json", *args, str(path)])
    diags = [json.loads(line) for line in out.getvalue().splitlines() if line.strip()]
    return rc, diags, out.getvalue() + err.getvalue()


def _params():
    for case in CASES:
        expect = yaml.safe_load((case / "expect.yaml").read_text(encoding="utf-8"))
        marks = [pytest.mark.xfail(strict=True, reason=expect["xfail"])] if expect.get("xfail") else []
        yield pytest.param(case, expect, id=case.name, marks=marks)


def test_corpus_is_large_and_covers_every_code():
    """At least 300 cases, and at least 3 meant for (and producing) each diagnostic code."""
    assert len(CASES) >= 300
    intents: dict[str, int] = {}
    for case in CASES:
        expect = yaml.safe_load((case / "expect.yaml").read_text(encoding="utf-8"))
        assert expect["intent"] in {d["code"] for d in expect["diagnostics"]}, case.name
        intents[expect["intent"]] = intents.get(expect["intent"], 0) + 1
    assert {c for c, n in intents.items() if n >= 3} == set(CODES), intents


@pytest.mark.parametrize(("case", "expect"), list(_params()))
def test_lint_corpus_case(case, expect, tmp_path):
    """The case lints to exactly its recorded exit code and located diagnostics, with no traceback."""
    path = generate.build(expect.get("build") or {"kind": "file"}, case, tmp_path)
    rc, diags, text = _lint(path, [str(a) for a in expect.get("args") or []])
    assert "Traceback" not in text and "internal error" not in text
    got = [{"code": d["code"], "line": d["line"], "col": d["col"]} for d in diags]
    assert (rc, got) == (expect["exit"], expect["diagnostics"]), [d["message"] for d in diags]
    assert all(d["path"] == str(path) for d in diags)


# -- known bugs whose exact diagnostics are not settled yet: the outcome lint should have ------

MINI_WHEN = 'when: "selected(i)"'


@pytest.mark.parametrize("expr", ["not " * 5000 + "selected(i)", "1+" * 20000 + "1 > 0", "not " * 150 + "selected(i)"],
                         ids=["not-5000", "sum-20000", "not-150"])
def test_deeply_nested_expression_is_e107(expr, tmp_path):
    """Found by the corpus: this was an internal error (RecursionError, exit 4)."""
    path = tmp_path / "spec.yaml"
    path.write_text(generate.MINI.replace(MINI_WHEN, f'when: "{expr}"'), encoding="utf-8")
    rc, diags, text = _lint(path, [])
    assert "internal error" not in text
    assert rc == 1 and "E107" in {d["code"] for d in diags}


def test_template_unpacking_mismatch_is_reported(tmp_path):
    """Found by the corpus: '(i, j, k) in adjacency' linted clean and made 'hexnet check' an internal error."""
    path = tmp_path / "spec.yaml"
    path.write_text(generate.MINI.replace('for: "(i, j) in adjacency"', 'for: "(i, j, k) in adjacency"'),
                    encoding="utf-8")
    rc, diags, text = _lint(path, [])
    assert rc == 1 and diags


def test_a_template_of_millions_of_instances_is_refused_quickly(tmp_path):
    """Found by the corpus: 'i in range(10**8)' reported one E201 per value and effectively hung."""
    path = tmp_path / "spec.yaml"
    path.write_text(generate.MINI.replace('for: "(i, j) in adjacency"', 'for: "i in range(100000000)"'),
                    encoding="utf-8")
    rc, diags, text = _lint(path, [])
    assert rc == 1 and [d["code"] for d in diags] == ["E107"] and "100,000 instances" in text
