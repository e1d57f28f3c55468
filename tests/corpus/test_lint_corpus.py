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
