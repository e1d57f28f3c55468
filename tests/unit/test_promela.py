"""The Promela export and the SPIN backend: an independent translation that must agree with the native checker.

Agreement on the shipped specs, every mutant and random networks: tests/integration/test_spin_agreement.py.
"""

from __future__ import annotations

import shutil

import pytest

import hexnet
from hexnet.errors import UsageError
from hexnet.semantics import Mode
from verify.check import Options
from verify.counterexample import replay
from verify.model import Model
from verify.search import explore
from verify.promela import export_promela, translate

needs_spin = pytest.mark.skipif(shutil.which("spin") is None or shutil.which("gcc") is None,
                                reason="spin or gcc not installed")

SAFETY = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
          "bounded-fifo", "no-deadlock")

_graphs: dict[str, object] = {}


def graph(path: str):
    if path not in _graphs:
        _graphs[path] = hexnet.compile(hexnet.load(path))
    return _graphs[path]


def test_export_is_deterministic_and_names_every_relevant_link():
    g = graph("spec/hexapod.yaml")
    text = export_promela(g)
    assert text == export_promela(hexnet.compile(hexnet.load("spec/hexapod.yaml")))
    model = Model(g)
    for e in model.relevant_edges:
        link = g.edge(e)
        if not link.is_operator:
            assert f"(#{e}): {link.kind.value} {link.src} -> {link.dst}" in text
    assert "spec/hexapod.yaml" in text and "max_delay 0" in text
    for name in SAFETY:
        assert name in text


def test_export_refuses_what_it_does_not_cover():
    g = graph("spec/hexapod.yaml")
    with pytest.raises(UsageError, match="async mode"):
        export_promela(g, Options(mode=Mode.SYNC))
    with pytest.raises(UsageError, match="gait-cycles"):
        export_promela(g, Options(properties=("gait-cycles",)))


@pytest.mark.parametrize("delay", [0, 1, 2, None])
def test_export_covers_every_delay_bound(delay):
    """max_delay k > 0: each message in flight carries its age (qa), a world event waits while one has aged k."""
    text = export_promela(graph("spec/hexapod.yaml"), Options(max_delay=delay))
    if delay is None:
        assert "max_delay unbounded" in text and "qa[" not in text and "QUIET &&" not in text
    elif delay == 0:
        assert "max_delay 0:" in text and "QUIET && " in text and "qa[" not in text
    else:
        assert f"max_delay {delay}:" in text and f"#define MAXD {delay}" in text
        assert "!AGED && " in text and "age()" in text and "byte qa[" in text


def test_properties_select_the_assertions():
    pm = translate(graph("spec/hexapod.yaml"), Options(properties=("cog-in-support",)))
    assert pm.properties == ["cog-in-support"]
    assert [a[0] for a in pm.asserts] == ["cog-in-support"]


def assert_replays(model: Model, prop) -> None:
    """SPIN's trail, rebuilt as native events, is possible step by step and ends violating ``prop``."""
    assert prop.counterexample is not None, prop.name
    _, violated = replay(model, prop.counterexample.to_json())  # raises if an event is not possible
    assert prop.name in violated


@needs_spin
def test_spin_unbounded_delay_violation_replays_natively():
    from verify.spin import check_spin

    g = graph("tests/specs/hexapod_paper_literal.yaml")
    # The whole unbounded-delay state space is large: stop at the first violation, as the native soak test does.
    options = Options(properties=("free-contact-exclusive",), max_delay=None, first_violation=True)
    spin = check_spin(g, options)
    assert spin.verdict == "violated" and spin.max_delay is None
    # left as found: not searched below; the first gait searched (the spec's) stops the search
    assert spin.extra["spin"]["not_shortest"] == ["free-contact-exclusive (wave gait)"]
    assert spin.properties[0].gait == "wave" and list(spin.coverage["gaits"]) == ["wave"]
    assert "the tetrapod, tripod, free gait(s) were not searched" in spin.assumptions
    assert_replays(Model(g, max_delay=None, gait="wave"), spin.properties[0])


@needs_spin
def test_spin_timeout_is_inconclusive():
    from verify.search import Budget
    from verify.spin import check_spin

    v = check_spin(graph("spec/dante2.yaml"), Options(properties=SAFETY, budget=Budget(timeout=0.05)))
    assert v.verdict == "inconclusive" and v.exit_code == 3
    assert all(p.holds is None for p in v.properties)


def test_no_deadlock_is_the_native_definition_not_promela_end_states():
    """NETEV, asserted after every event, is the disjunction of the non-environment options' guards."""
    g = graph("tests/specs/mutants/gait_adjacent.yaml")
    text = export_promela(g, Options(properties=("no-deadlock",)))
    netev = next(line for line in text.splitlines() if line.startswith("#define NETEV"))
    loop = [line for line in text.splitlines() if line.lstrip().startswith(":: d_step {")]
    env = [line for line in loop if line.endswith("(environment) */")]
    assert env and all(("percept slip" in line or "percept bump" in line) for line in env)
    for line in loop:
        guard = line.split("d_step { ", 1)[1].split(" -> ", 1)[0]
        assert (f"({guard})" in netev) is (line not in env), line
    assert "assert(hx[0] || REPLAY_ON || NETEV)" in text


def test_the_start_state_is_the_native_one_even_when_the_network_never_rests():
    """contact_leg exhibiting free_leg, which inhibits it back, oscillates: the start has messages in flight."""
    g = graph("tests/specs/mutants/arbitration_exhibit.yaml")
    start = Model(g, symmetry=False).initial().net
    pm = translate(g)
    assert any(start.chans[e] for e in pm.tracked)
    for t, e in enumerate(pm.tracked):
        assert (f"qn[{t}] = {len(start.chans[e])};" in pm.text) is bool(start.chans[e])
    assert "settle();\n    /* start at rest" not in pm.text


@needs_spin
def test_one_property_explores_the_same_states():
    """SPIN would hide raise_legs' previous group, read only by no-leg-recovered-twice: spin -o2 keeps it."""
    from verify.spin import check_spin

    g = graph("spec/hexapod.yaml")
    gaits = ("wave", "free")
    states = {gait: explore(Model(g, symmetry=False, gait=gait)).states for gait in gaits}
    for prop in ("cog-in-support", "no-deadlock"):
        v = check_spin(g, Options(properties=(prop,), gaits=gaits), optimize="-O0")
        assert v.verdict == "holds", prop
        assert {gait: c["states"] for gait, c in v.coverage["gaits"].items()} == {
            gait: n + 1 for gait, n in states.items()}, prop


@needs_spin
def test_spin_reports_export_compile_and_search_time():
    from verify.spin import check_spin

    v = check_spin(graph("tests/specs/mutants/no_support.yaml"), Options(properties=("adjacent-never-both-free",)),
                   optimize="-O0")
    timing = v.to_json()["timing"]
    assert {"seconds", "export_s", "compile_s", "search_s", "replay_s"} <= set(timing)
    assert timing["compile_s"] > 0 and timing["search_s"] > 0 and timing["replay_s"] > 0
    assert v.extra["spin"]["spin_flags"] == ["-a", "-o2"] and "-O0" in v.extra["spin"]["gcc_flags"]
    assert_replays(Model(graph("tests/specs/mutants/no_support.yaml"), symmetry=False, gait=v.properties[0].gait),
                   v.properties[0])


@needs_spin
def test_spin_compiles_and_searches_the_max_delay_1_export(tmp_path):
    """spin -a accepts the max_delay 1 model of the hexapod, gcc compiles pan, and pan runs a short search."""
    import subprocess

    (tmp_path / "model.pml").write_text(export_promela(graph("spec/hexapod.yaml"), Options(max_delay=1)))
    for cmd in (["spin", "-a", "-o2", "model.pml"], ["gcc", "-O0", "-w", "-DSAFETY", "-DNOREDUCE", "-o", "pan", "pan.c"]):
        r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, check=False)
        assert r.returncode == 0, r.stdout + r.stderr
    r = subprocess.run(["./pan", "-m40", "-E", "-n", "-c1"], cwd=tmp_path, capture_output=True, text=True, check=False)
    assert "states, stored" in r.stdout, r.stdout + r.stderr
    assert "syntax error" not in r.stdout + r.stderr


def test_export_starts_in_the_gait_asked_for():
    """One model per start gait: raise_legs' initial memory is Model(graph, gait=g).initial()'s, and the
    default is the spec's gait (raise_legs' gait parameter)."""
    from verify.promela import _mask

    g = graph("spec/hexapod.yaml")
    assert export_promela(g) == export_promela(g, gait="wave")
    for gait in ("wave", "tetrapod", "tripod", "free"):
        text = export_promela(g, gait=gait)
        assert f"raise_legs gait: {gait}, from its start" in text
        mem = Model(g, gait=gait).initial().net.mem[Model(g).sem.raisers[0]]
        assert f"rl_grp[0] = {_mask(mem.group)};" in text
    assert export_promela(g, gait="tripod") != export_promela(g, gait="wave")
    with pytest.raises(UsageError, match="unknown gait 'trypod'"):
        export_promela(g, gait="trypod")
