"""Counterexamples point at what is missing (issue 17, item 6): beside the links that carried messages,
a violation lists suspects, links whose `when` was false at the decisive step and link templates that
leave out a leg the violation involves; lint warns (W207) on a per-leg template that leaves out a leg."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import hexnet
from hexnet import cli
from hexnet.compiler import leg_gaps
from hexnet.lint import lint_path
from verify.check import Options, check
from verify.counterexample import MAX_WHEN_SUSPECTS, replay
from verify.model import Model

ROOT = Path(__file__).resolve().parents[2]
HEXAPOD = (ROOT / "spec" / "hexapod.yaml").read_text(encoding="utf-8")
LATE_SUPPORT = "tests/specs/mutants/late_support.yaml"
SUPPORT_FOR = 'for: "i in legs, j in adjacent(i)", when: "free(i)"'
SUPPORT_INHIBIT = '  - {from: support, to: "free_leg[j]", kind: inhibit, '


def _range5(tmp_path: Path) -> Path:
    """The shipped hexapod with support's two templates over ``range(5)``: leg 5's neighbours unprotected."""
    assert HEXAPOD.count(SUPPORT_FOR) == 2
    path = tmp_path / "range5.yaml"
    path.write_text(HEXAPOD.replace(SUPPORT_FOR, SUPPORT_FOR.replace("i in legs", "i in range(5)")), encoding="utf-8")
    return path


def _line_of(path: Path, needle: str) -> int:
    lines = path.read_text(encoding="utf-8").splitlines()
    (n,) = [k for k, line in enumerate(lines, 1) if line.startswith(needle)]
    return n


def run(capsys, *argv) -> tuple[int, str]:
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err
    return rc, out


# -- lint W207 ------------------------------------------------------------------------------------

def test_lint_warns_w207_at_the_for_of_a_template_over_too_few_legs(tmp_path):
    path = _range5(tmp_path)
    line = _line_of(path, SUPPORT_INHIBIT)
    found = [d for d in lint_path(path).diagnostics if d.code == "W207"]
    assert [d.line for d in found] == [line, line + 1], [d.format() for d in found]
    text = path.read_text(encoding="utf-8").splitlines()[line - 1]
    assert found[0].col == text.index("i in range(5)") + 1  # the for-expression itself
    assert "leaves out leg 5" in found[0].message and "'i in range(5)'" in found[0].message
    assert found[0].severity.value == "warning"


@pytest.mark.parametrize(("clause", "missing"), [("i in [0, 1, 2, 4, 5]", [3]), ("i in range(4)", [4, 5]),
                                                  ("i in (0, 1, 2, 3, 4, 5)", [])])
def test_w207_names_the_legs_an_explicit_list_or_range_leaves_out(tmp_path, clause, missing):
    path = tmp_path / "spec.yaml"
    path.write_text(HEXAPOD.replace('kind: inhibit, for: "i in legs"}', f'kind: inhibit, for: "{clause}"}}', 1),
                    encoding="utf-8")
    spec = hexnet.load(path)
    assert [list(g.missing) for g in leg_gaps(spec)] == ([missing] if missing else [])
    found = [d for d in lint_path(path).diagnostics if d.code == "W207"]
    assert len(found) == (1 if missing else 0)
    if missing:
        assert ("legs " + ", ".join(map(str, missing)) if len(missing) > 1 else f"leg {missing[0]}") in found[0].message


def test_a_declared_leg_set_and_adjacency_are_not_w207(tmp_path):
    """A template over a named set (robot.sets) or over adjacency pairs chooses its legs on purpose."""
    path = tmp_path / "spec.yaml"
    text = HEXAPOD.replace('{from: "free_leg[i]", to: "step_leg[i]", kind: inhibit, for: "i in legs"}',
                           '{from: "free_leg[i]", to: "step_leg[i]", kind: inhibit, for: "i in left"}')
    path.write_text(text, encoding="utf-8")
    assert [d.code for d in lint_path(path).diagnostics if d.code == "W207"] == []
    assert leg_gaps(hexnet.load(ROOT / "spec" / "hexapod.yaml")) == []
    assert leg_gaps(hexnet.load(ROOT / "spec" / "dante2.yaml")) == []


# -- suspects ---------------------------------------------------------------------------------------

def test_check_names_the_template_that_leaves_out_a_leg(capsys, tmp_path):
    """`hexnet check` of support over range(5): the violation's suspects include both templates, located."""
    path = _range5(tmp_path)
    line = _line_of(path, SUPPORT_INHIBIT)
    rc, out = run(capsys, "check", path, "--gait", "wave", "--property", "adjacent-never-both-free",
                  "--format", "json")
    assert rc == 1
    (p,) = json.loads(out)["properties"]
    cex = p["counterexample"]
    assert "free(5)" in cex["text"]  # the violation involves the leg the templates leave out
    templates = [s for s in cex["suspects"] if s["why"] == "template-leaves-out-leg"]
    assert [(s["at"], s["src"], s["dst"], s["kind"], s["legs"]) for s in templates] == [
        (f"{path}:{line}:5", "support", "free_leg[j]", "inhibit", [5]),
        (f"{path}:{line + 1}:5", "support", "contact_leg[j]", "exhibit", [5])]
    assert templates[0]["for"] == "i in range(5), j in adjacent(i)"
    assert templates[0]["expr_at"].startswith(f"{path}:{line}:")
    assert "never binds i to leg 5" in templates[0]["reason"]
    # and the text report lists them under the counterexample
    rc, out = run(capsys, "check", path, "--gait", "wave", "--property", "adjacent-never-both-free")
    assert rc == 1 and "  suspects (" in out
    assert f"inhibit support -> free_leg[j]  [{path}:{line}:5]: for: \"i in range(5)" in out


@pytest.fixture(scope="module")
def late_support():
    graph = hexnet.compile(hexnet.load(LATE_SUPPORT))
    v = check(graph, Options(properties=("adjacent-never-both-free",), gaits=("wave",)))
    (p,) = v.properties
    assert p.holds is False
    return graph, p.counterexample


def test_a_when_false_at_the_decisive_step_is_a_suspect(late_support):
    """support's inhibit with `when: "free(i) and free(j)"` (late_support): the instance of the leg that
    lifted, beside the leg already off the ground, is the first suspect, and would have prevented it."""
    _graph, cex = late_support
    first = cex.suspects[0]
    last = cex.steps[-1].event
    assert last.percept is not None and last.percept.value == "lift"
    i, j = sorted(int(x) for x in cex.text.replace("free(", " ").replace(")", " ").replace("and", " ").split())
    assert first.why == "when-false" and first.src == "support" and first.kind == "inhibit"
    assert first.dst == f"free_leg[{last.leg}]" and set(first.legs) == {i, j}
    assert first.expr in (f"free({i}) and free({j})", f"free({j}) and free({i})")
    assert first.at == f"{LATE_SUPPORT}:113:5" and first.would_prevent is True
    assert f"before event {len(cex.steps)} (the decisive step)" in first.reason
    assert len([s for s in cex.suspects if s.why == "when-false"]) <= MAX_WHEN_SUSPECTS
    assert not [s for s in cex.suspects if s.why == "template-leaves-out-leg"]  # every template covers the legs
    assert "suspects (" in cex.format() and f"when \"{first.expr}\" was false" in cex.format()


def test_the_suspects_json_shape_and_that_it_still_replays(late_support):
    graph, cex = late_support
    data = cex.to_json()
    assert set(data) == {"property", "text", "detail", "loop_start", "locations", "gait", "events", "suspects"}
    for s in data["suspects"]:
        assert set(s) == {"why", "at", "link", "src", "dst", "kind", "reason", "expr_at", "legs", "would_prevent",
                          "when" if s["why"] == "when-false" else "for"}
        assert s["link"] == f"{s['src']} -> {s['dst']}" and s["kind"] in ("inhibit", "exhibit")
        assert s["at"].startswith(f"{LATE_SUPPORT}:") and isinstance(s["legs"], list)
    json.dumps(data)
    again, violated = replay(Model(graph, gait="wave"), data)
    assert "adjacent-never-both-free" in violated and again.suspects == cex.suspects



def test_a_late_bump_reflex_names_its_when_just_after_the_bump():
    """bump-response: the decisive state is the one just after the bump; free_leg's inhibit of move_body
    whose `when` asks for more than the bump is the suspect."""
    graph = hexnet.compile(hexnet.load("tests/specs/mutants/late_bump_reflex.yaml"))
    v = check(graph, Options(properties=("bump-response",), gaits=("wave",)))
    cex = v.properties[0].counterexample
    leg = cex.steps[-1].event.leg
    (s,) = cex.suspects
    assert (s.src, s.dst, s.kind, s.would_prevent) == (f"free_leg[{leg}]", "move_body", "inhibit", True)
    assert s.expr.startswith(f"bump({leg}) and ") and "just after the bump" in s.reason


def test_a_missing_link_has_no_when_to_blame():
    """no_support.yaml: nothing's `when` would have prevented the violation, so no suspect is invented."""
    graph = hexnet.compile(hexnet.load("tests/specs/mutants/no_support.yaml"))
    v = check(graph, Options(properties=("adjacent-never-both-free",), gaits=("wave",)))
    cex = v.properties[0].counterexample
    assert cex.steps and cex.suspects == () and "suspects" not in cex.format()
    assert cex.to_json()["suspects"] == []
