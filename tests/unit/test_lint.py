"""hexnet lint: every diagnostic code is reachable, located, filtered and turned into the right exit code."""

from __future__ import annotations

from pathlib import Path

import pytest

import hexnet
from hexnet.diagnostics import CODES, LOAD_CODES, Diagnostic, Severity, Span
from hexnet.lint import LintResult, exit_code, lint_path, lint_spec, select
from hexnet.spec import Limits

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = [ROOT / "spec" / "hexapod.yaml", ROOT / "spec" / "dante2.yaml"]

# A small, clean six-legged spec. Line numbers matter: the expected locations below refer to them.
BASE = (ROOT / "tests" / "specs" / "mini.yaml").read_text(encoding="utf-8")

CONTACT_LINK = '  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in legs"}\n'
TWO_GENERIC = ("  raise_legs: {exhibited_by: operator}\n",
               "  raise_legs: {exhibited_by: operator}\n"
               "  alpha: {kind: generic, exhibited_by: operator}\n"
               "  beta: {kind: generic, exhibited_by: operator}\n")
ADD_SUPPORT = ("  raise_legs: {exhibited_by: operator}\n",
               "  raise_legs: {exhibited_by: operator}\n  support: {exhibited_by: operator}\n")
ADD_PAIRS = ("  tripod: [[0, 2, 4], [1, 3, 5]]\n",
             "  tripod: [[0, 2, 4], [1, 3, 5]]\n  pairs: [[0, 1], [2, 3], [4, 5]]\n")


def patch(*pairs: tuple[str, str], base: str = BASE) -> str:
    """``base`` with each ``old`` (which must occur exactly once) replaced by ``new``."""
    text = base
    for old, new in pairs:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text


# code -> (file contents, or None for a missing file; limits; expected (line, col) of that code, or None)
CASES: dict[str, tuple[bytes | None, Limits, tuple[int, int] | None]] = {
    "E001": (None, Limits(), (0, 0)),
    "E002": (BASE.encode(), Limits(max_size=100), (0, 0)),
    "E003": (patch(("name: mini", "name: min\udcff")).encode("utf-8", "surrogateescape"), Limits(), (2, 10)),
    "E004": (patch(("[1, 3, 5]]", "[1, 3, 5]")).encode(), Limits(), (25, 1)),
    "E005": ((BASE + "---\nname: other\n").encode(), Limits(), (27, 1)),
    "E006": (patch(("  legs: 6", "\tlegs: 6")).encode(), Limits(), (4, 1)),
    "E007": (b"", Limits(), (1, 1)),
    "E101": (patch(("legs: 6", "legs: six")).encode(), Limits(), (4, 9)),
    "E102": (patch((', kind: inhibit, for: "i in legs"}', ', for: "i in legs"}')).encode(), Limits(), (21, 5)),
    "E103": (patch(("name: mini", "nmae: mini")).encode(), Limits(), (2, 1)),
    "E104": (patch(('{from: "free_leg[i]"', '{from: "fre_leg[i]"')).encode(), Limits(), (21, 13)),
    "E105": (patch(("version: 1\n", "name: x\n")).encode(), Limits(), (2, 1)),
    "W106": (patch(("name: mini", "name: yes")).encode(), Limits(), (2, 7)),
    "E107": (patch(('when: "selected(i)"', 'when: "selected(i) and lambda: 1"')).encode(), Limits(), (22, 83 + 16)),
    "E108": (patch(('when: "selected(i)"', 'when: "chosen(i)"')).encode(), Limits(), (22, 83)),
    "E109": (patch(("[1, 3, 5]]", "[1, 3, 7]]")).encode(), Limits(), (24, 30)),
    "E110": (patch(("default: 0.1 m", "default: 0.5 m")).encode(), Limits(), (18, 30)),
    "E111": (patch(("default: 0.1 m", "default: 5 s")).encode(), Limits(), (18, 30)),
    "E112": (patch(("kind: inhibit", "kind: inhibits")).encode(), Limits(), (21, 55)),
    "E113": ((BASE + "  - {name: adjacent-never-both-free, always: stable}\n").encode(), Limits(), (27, 12)),
    "E201": (patch(('to: "contact_leg[i]"', 'to: "contact_leg[i + 1]"')).encode(), Limits(), (21, 32)),
    "E202": (patch(("contact_leg: {exhibited_by: operator}", "contact_leg: {}")).encode(), Limits(), (15, 3)),
    "W203": (patch(TWO_GENERIC, ("gaits:\n", "  - {from: alpha, to: beta, kind: inhibit}\n"
                                             "  - {from: beta, to: alpha, kind: inhibit}\ngaits:\n"))
             .encode(), Limits(), (25, 5)),
    "W204": (patch(ADD_SUPPORT).encode(), Limits(), (20, 3)),
    "E205": (patch(("[[0, 1], [1, 2]", "[[0, 0], [1, 2]")).encode(), Limits(), (5, 15)),
    "W206": (patch((CONTACT_LINK, "")).encode(), Limits(), (16, 3)),
    "W207": (patch(('kind: inhibit, for: "i in legs"}', 'kind: inhibit, for: "i in range(5)"}')).encode(), Limits(),
             (21, 70)),
    "E301": (patch(ADD_PAIRS).encode(), Limits(), (25, 11)),
    "E302": (patch(("stride: 0.24 m", "stride: 1.0 m")).encode(), Limits(), (24, 12)),
    "E303": (patch(("[1, 3, 5]]", "[1, 3]]")).encode(), Limits(), (24, 3)),
    "W304": (patch(("tripod: [[0, 2, 4], [1, 3, 5]]", "wave: [[2], [2], [1], [0], [5], [4], [3]]")).encode(),
             Limits(), (24, 15)),
    "E305": (patch(("stride: 0.24 m", "stride: 2.0 m")).encode(), Limits(), (9, 13)),
    "E401": (patch(('never: "free(i) and free(j)"', 'never: "free(i) and free(j)", always: stable')).encode(),
             Limits(), (26, 5)),
}


def write(tmp_path: Path, text: str | bytes, name: str = "spec.yaml") -> Path:
    p = tmp_path / name
    p.write_bytes(text.encode() if isinstance(text, str) else text)
    return p


def lint_text(tmp_path: Path, text: str | bytes, name: str = "spec.yaml", limits: Limits = Limits()) -> LintResult:
    return lint_path(write(tmp_path, text, name), limits)


def of(result: LintResult, code: str) -> list[Diagnostic]:
    return [d for d in result.diagnostics if d.code == code]


def test_cases_cover_every_code():
    """The table below has one case for every code in the registry, and no stale ones."""
    assert set(CASES) == set(CODES)


def test_base_spec_is_clean(tmp_path):
    """The base spec the cases patch lints clean, so every finding below comes from its patch."""
    result = lint_text(tmp_path, BASE)
    assert result.loaded and result.diagnostics == ()


@pytest.mark.parametrize("code", sorted(CODES))
def test_every_code_is_produced_and_located(tmp_path, code):
    """Each code is produced by a small spec, at the exact line and column of the culprit."""
    content, limits, where = CASES[code]
    path = tmp_path / "spec.yaml"
    if content is not None:
        path.write_bytes(content)
    result = lint_path(path, limits)
    found = of(result, code)
    assert found, [d.format() for d in result.diagnostics]
    assert all(d.path == str(path) for d in result.diagnostics)
    assert found[0].severity is CODES[code].severity
    if where is not None:
        assert (found[0].line, found[0].col) == where, found[0].format()
    assert result.loaded == (code not in LOAD_CODES)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_specs_lint_clean(path):
    """The shipped specs have zero diagnostics of any severity."""
    result = lint_path(path)
    assert result.loaded
    assert result.diagnostics == ()


# -- the network checks ------------------------------------------------------------------------

def test_w203_two_behavior_inhibit_cycle(tmp_path):
    """Two behaviors inhibiting each other are one W203 naming the cycle, at its first link."""
    content, _limits, _where = CASES["W203"]
    result = lint_text(tmp_path, content)
    assert [d.code for d in result.diagnostics] == ["W203"]
    d = result.diagnostics[0]
    assert d.severity is Severity.WARNING
    assert "alpha -| beta -| alpha" in d.message
    assert (d.line, d.col) == (25, 5)


def test_w203_three_behavior_cycle_and_not_a_chain(tmp_path):
    """A three-behavior inhibit ring is one W203; the same links without the closing one are clean."""
    behaviors = ("  raise_legs: {exhibited_by: operator}\n",
                 "  raise_legs: {exhibited_by: operator}\n"
                 + "".join(f"  {n}: {{kind: generic, exhibited_by: operator}}\n" for n in ("a", "b", "c")))
    chain = "  - {from: a, to: b, kind: inhibit}\n  - {from: b, to: c, kind: inhibit}\n"
    ring = patch(behaviors, ("gaits:\n", chain + "  - {from: c, to: a, kind: inhibit}\ngaits:\n"))
    result = lint_text(tmp_path, ring)
    assert [(d.code, d.message) for d in result.diagnostics] == [("W203", "inhibit cycle a -| b -| c -| a")]
    # the chain alone (c given an exhibit link so that it is not W204): clean
    open_chain = patch(behaviors, ("gaits:\n", chain + "  - {from: c, to: raise_legs, kind: exhibit}\ngaits:\n"))
    assert lint_text(tmp_path, open_chain, "chain.yaml").diagnostics == ()


def test_e202_names_the_dead_instances(tmp_path):
    """E202 on a per-leg behavior lists its instances and hints at exhibited_by: operator."""
    result = lint_text(tmp_path, CASES["E202"][0])
    [d] = of(result, "E202")
    assert "contact_leg[0]" in d.message and "contact_leg[5]" in d.message
    assert d.hint and "exhibited_by: operator" in d.hint


def test_e201_names_the_missing_instance_and_binding(tmp_path):
    """E201 says which instance does not exist and for which loop value."""
    [d] = of(lint_text(tmp_path, CASES["E201"][0]), "E201")
    assert d.message == "'contact_leg[6]' does not exist (for i=5)"


def test_e104_suggests_the_closest_name(tmp_path):
    """An unknown behavior in a link is E104 with a did-you-mean hint."""
    [d] = of(lint_text(tmp_path, CASES["E104"][0]), "E104")
    assert d.hint == "did you mean 'free_leg'?"


# -- the gait and geometry checks --------------------------------------------------------------

LEG = "    leg: {coxa: 0.06 m, femur: 0.22 m, tibia: 0.28 m}"


def test_leg_max_torque_is_a_torque(tmp_path):
    """geometry.leg.max_torque: N*m (converted), a bare number is N m; a length or a bad unit is E111
    and a non-positive one E110, each at the value's line and column."""
    ok = lint_text(tmp_path, patch((LEG, LEG[:-1] + ", max_torque: 60 N*m}")))
    assert ok.loaded and ok.diagnostics == ()
    col = len(LEG[:-1] + ", max_torque: ") + 1
    for value, code in (("60 m", "E111"), ("60 Nm", "E111"), ("0 N*m", "E110"), ("-3", "E110")):
        [d] = lint_text(tmp_path, patch((LEG, LEG[:-1] + f", max_torque: {value}}}"))).diagnostics
        assert (d.code, d.line, d.col) == (code, 13, col), d.format()
        assert "geometry.leg.max_torque" in d.message
    spec = hexnet.loads(patch((LEG, LEG[:-1] + ", max_torque: 60}")))
    assert spec.robot.geometry.leg.max_torque == 60.0
    assert hexnet.loads(spec.dump()).robot.geometry.leg.max_torque == 60.0  # hexnet fmt keeps it
    assert hexnet.load(SHIPPED[0]).robot.geometry.leg.max_torque is None  # the shipped spec gives none

def test_e302_huge_stride(tmp_path):
    """A stride of 1 m on a 0.6 m body leaves the CoG outside the tripod: E302 at both groups."""
    result = lint_text(tmp_path, CASES["E302"][0])
    found = of(result, "E302")
    assert [d.message.split(":")[0] for d in found] == ["gait 'tripod' group 0 [0, 2, 4]",
                                                        "gait 'tripod' group 1 [1, 3, 5]"]
    assert all("< min_margin 0.025 m" in d.message for d in found)
    assert [(d.line, d.col) for d in found] == [(24, 12), (24, 23)]  # at each group
    assert [d.code for d in result.diagnostics] == ["E302", "E302"]  # reachable stride: no E305


def test_stride_within_margin_is_clean_and_just_past_is_e302(tmp_path):
    """The shipped stride is stable; doubling it breaks the tripod."""
    assert of(lint_text(tmp_path, BASE), "E302") == []
    assert of(lint_text(tmp_path, patch(("stride: 0.24 m", "stride: 0.5 m")), "s.yaml"), "E302")


def test_w304_consecutive_groups_share_a_leg(tmp_path):
    """A gait whose consecutive groups share a leg is W304 (a warning) naming the leg and the groups."""
    result = lint_text(tmp_path, CASES["W304"][0])
    [d] = of(result, "W304")
    assert d.severity is Severity.WARNING
    assert d.message == "gait 'wave' recovers leg(s) [2] twice in a row (groups 0 and 1)"
    assert (d.line, d.col) == (24, 15)  # the second of the two groups


def test_w304_is_cyclic(tmp_path):
    """The last group and the first count as consecutive."""
    text = patch(("tripod: [[0, 2, 4], [1, 3, 5]]", "wave: [[2], [1], [0], [5], [4], [3], [2]]"))
    [d] = of(lint_text(tmp_path, text), "W304")
    assert "(groups 6 and 0)" in d.message


def test_e303_gait_missing_a_leg(tmp_path):
    """A gait that never lifts leg 5 is E303 naming the leg, at the gait's name."""
    result = lint_text(tmp_path, CASES["E303"][0])
    assert [(d.code, d.line, d.col, d.message) for d in result.diagnostics] == [
        ("E303", 24, 3, "gait 'tripod' never lifts [5] per cycle")]


def test_e303_empty_group(tmp_path):
    """An empty group is E303 at the group itself."""
    result = lint_text(tmp_path, patch(("[1, 3, 5]]", "[1, 3, 5], []]")))
    assert [(d.code, d.line, d.col) for d in of(result, "E303")] == [("E303", 24, 34)]


def test_e301_adjacent_legs_in_a_group(tmp_path):
    """A group lifting adjacent legs is E301, once per offending group, naming the pairs."""
    result = lint_text(tmp_path, CASES["E301"][0])
    assert [(d.line, d.col, d.message) for d in of(result, "E301")] == [
        (25, 11, "gait 'pairs' group 0 [0, 1] lifts adjacent legs 0&1"),
        (25, 27, "gait 'pairs' group 2 [4, 5] lifts adjacent legs 4&5")]


def test_e301_uses_the_declared_adjacency(tmp_path):
    """Adjacency is the spec's, not a built-in one: without the 0-1 pair, group [0, 1] is not E301."""
    text = patch(("[[0, 1], [1, 2]", "[[1, 2]"), ("  tripod: [[0, 2, 4], [1, 3, 5]]\n",
                                                 "  tripod: [[0, 2, 4], [1, 3, 5]]\n  odd: [[0, 1], [2, 3, 4, 5]]\n"))
    messages = [d.message for d in of(lint_text(tmp_path, text), "E301")]
    assert messages == ["gait 'odd' group 1 [2, 3, 4, 5] lifts adjacent legs 2&5, 3&4, 4&5"]


def test_loader_error_does_not_hide_gait_findings(tmp_path):
    """One run reports every problem: an empty group in one gait and a missing leg in another are both E303."""
    text = patch(("  tripod: [[0, 2, 4], [1, 3, 5]]\n",
                  "  tripod: [[0, 2, 4], [1, 3, 5], []]\n  short: [[0, 2, 4], [1, 3]]\n"))
    messages = [d.message for d in of(lint_text(tmp_path, text), "E303")]
    assert "gait 'tripod' has an empty group" in messages
    assert "gait 'short' never lifts [5] per cycle" in messages


def test_bad_leg_count_does_not_cascade(tmp_path):
    """`legs: six` is one E101: no follow-on E205/E109/E303 about a robot with legs 0..-1."""
    result = lint_text(tmp_path, CASES["E101"][0])
    assert [d.code for d in result.diagnostics] == ["E101"]


# -- filtering, ordering, exit codes -----------------------------------------------------------

def _mixed(tmp_path) -> LintResult:
    """A spec with W106 (loader), E302 twice and W206 (lint): three code families, two severities."""
    text = patch(("name: mini", "name: yes"), ("stride: 0.24 m", "stride: 1.0 m"), (CONTACT_LINK, ""))
    result = lint_text(tmp_path, text, "mixed.yaml")
    assert [d.code for d in result.diagnostics] == ["W106", "W206", "E302", "E302"]
    return result


@pytest.mark.parametrize("selected, ignored, expected", [
    ((), (), {"W106", "W206", "E302"}),
    (("E",), (), {"E302"}),
    (("E3",), (), {"E302"}),
    (("W",), (), {"W106", "W206"}),
    (("W2",), (), {"W206"}),
    (("W206", "E302"), (), {"E302", "W206"}),
    ((), ("W",), {"E302"}),
    ((), ("W1", "E"), {"W206"}),
    (("W",), ("W206",), {"W106"}),
    (("E1",), (), set()),
])
def test_select_and_ignore_by_prefix(tmp_path, selected, ignored, expected):
    """--select keeps codes starting with a prefix (all if none), --ignore then drops by prefix."""
    result = _mixed(tmp_path)
    assert {d.code for d in select(result.diagnostics, selected, ignored)} == expected


def test_select_keeps_order(tmp_path):
    """Filtering never reorders."""
    result = _mixed(tmp_path)
    assert select(result.diagnostics, ("E", "W")) == list(result.diagnostics)
    assert select(result.diagnostics, ("E3", "W1")) == [d for d in result.diagnostics if d.code != "W206"]


def test_errors_skip_network_checks(tmp_path):
    """With a loader error, the network checks (which would report its consequences) are not run."""
    result = lint_text(tmp_path, CASES["E104"][0])
    assert [d.code for d in result.diagnostics] == ["E104"]  # no W206 for the link the typo dropped


def test_load_failures_are_never_filtered(tmp_path):
    """E0xx load failures survive --select and --ignore: nothing else could be checked."""
    result = lint_text(tmp_path, b"", "empty.yaml")
    assert [d.code for d in select(result.diagnostics, ("W2",), ("E",))] == ["E007"]
    assert exit_code([result], select(result.diagnostics, (), ("E0",))) == 2


def test_output_is_sorted_and_deterministic(tmp_path):
    """Diagnostics come sorted by (path, line, col, code, message), identical on every run, no duplicates."""
    text = patch(("name: mini", "name: yes"), ("stride: 0.24 m", "stride: 1.0 m"), (CONTACT_LINK, ""),
                 ADD_SUPPORT, ADD_PAIRS)
    p = write(tmp_path, text)
    first = lint_path(p).diagnostics
    assert {d.code for d in first} == {"W106", "W204", "W206", "E301", "E302"}
    assert list(first) == sorted(first, key=Diagnostic.sort_key)
    assert len(set(first)) == len(first)
    for _ in range(3):
        assert lint_path(p).diagnostics == first


def test_lint_spec_on_a_loaded_spec():
    """lint_spec runs the network checks on a Spec object: the shipped one has none."""
    assert lint_spec(hexnet.load(SHIPPED[0])) == []


def test_exit_code_rules(tmp_path):
    """exit_code is 2 if any file is unloadable, else 1 if any finding is shown, else 0."""
    clean = lint_path(SHIPPED[0])
    warning = lint_text(tmp_path, CASES["W106"][0], "warn.yaml")
    error = lint_text(tmp_path, CASES["E104"][0], "error.yaml")
    broken = lint_text(tmp_path, CASES["E004"][0], "broken.yaml")
    missing = lint_path(tmp_path / "missing.yaml")

    def code(*results, shown=None):
        diags = [d for r in results for d in r.diagnostics] if shown is None else shown
        return exit_code(list(results), diags)

    assert code(clean) == 0
    assert code(clean, clean) == 0
    assert code(warning) == 1
    assert code(error) == 1
    assert code(clean, error) == 1
    assert code(broken) == 2
    assert code(missing) == 2
    assert code(error, broken, clean) == 2
    assert code(error, shown=[]) == 0  # every finding filtered away
    assert code(broken, shown=[]) == 2  # an unloadable file stays an input error


def test_lint_result_shape(tmp_path):
    """LintResult carries the path as given, a tuple of diagnostics and the loaded flag."""
    p = write(tmp_path, BASE)
    result = lint_path(p)
    assert (result.path, result.diagnostics, result.loaded) == (str(p), (), True)
    assert lint_path(str(p)).path == str(p)


def test_diagnostic_severity_matches_registry():
    """Every registry entry's code says its severity: E is error, W is warning."""
    for code, info in CODES.items():
        assert info.code == code
        assert info.severity is (Severity.ERROR if code.startswith("E") else Severity.WARNING)
        assert info.title and info.explanation
    assert LOAD_CODES <= set(CODES)
    assert Span("f.yaml").line == 0
