"""The shipped network walking the sim2d world: CLI, reflexes, tip-over, faults, and the cross-world comparison."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

import hexnet
from hexnet.cli import main
from hexnet.kinematics import KinematicWorld
from hexnet.run import simulate
from hexnet.terrain import Terrain, make_terrain
from sim2d.world import TIP_PITCH, Sim2dWorld

ROOT = Path(__file__).resolve().parents[2]
SOAK = bool(os.environ.get("HEXNET_SOAK"))

SPEED_TOLERANCE = 0.25
"""Cross-world: sim2d's speed within 25 % of the kinematic world's on the same spec, gait and profile."""


@pytest.fixture(scope="module")
def hexapod():
    return hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))


def _walk(graph, terrain, minutes, gait="wave", seed=0, world="sim2d", world_kw=None, **kw):
    geo = graph.spec.robot.geometry
    w = Sim2dWorld(geo, terrain, **(world_kw or {})) if world == "sim2d" else KinematicWorld(geo, terrain)
    return simulate(graph, w, minutes=minutes, gait=gait, seed=seed, **kw)


def _block(x0, x1, height, side="left"):
    xs = np.arange(0, 6.0001, 0.02)
    ys = np.arange(-1.0, 1.0001, 0.02)
    e = np.zeros((len(ys), len(xs)))
    rows = ys > 0 if side == "left" else ys < 0
    e[np.ix_(rows, (xs >= x0) & (xs <= x1))] = height
    return Terrain(e, cell=0.02, origin=(0.0, -1.0), name="block")


def _lifts(result, n, until_free_step=False):
    """The first ``n`` legs lifted, in order, from the trace's events (up to the first spontaneous
    free-gait step if ``until_free_step``: a world's unweaving step reorders the legs that follow)."""
    out = []
    for t in result.trace.ticks:
        if until_free_step and any(e.endswith("gait set to free") for e in t.events):
            break
        out += [int(e.rsplit(" ", 1)[1]) for e in t.events if e.startswith("percept lift leg")]
    return out[:n]


def _group_order(graph, gait, legs):
    """Lifted legs as the indices of their gait groups, runs of one group collapsed: the gait order."""
    groups = next(g.groups for g in graph.gaits if g.name == gait)
    seq = [next(k for k, grp in enumerate(groups) if leg in grp) for leg in legs]
    return [k for j, k in enumerate(seq) if j == 0 or seq[j - 1] != k]


def _slip_times(result):
    return [t.t for t in result.trace.ticks if any(e.startswith("percept slip") for e in t.events)]


def test_cli_run_sim2d_writes_metrics_and_plots(tmp_path, capsys):
    """hexnet run --world sim2d writes the same files as the kinematic world, and a .gif with --video."""
    out = tmp_path / "run"
    code = main(["run", str(ROOT / "spec" / "hexapod.yaml"), "--world", "sim2d", "--terrain", "flat", "--gait", "wave",
                 "--minutes", "0.5", "--out", str(out), "--video", str(out / "walk.gif")])
    assert code == 0
    m = json.loads((out / "metrics.json").read_text())
    assert m["distance_m"] > 0.3 and not m["tipped_over"] and m["violations"] == []
    assert set(m["timing"]) >= {"wall_s", "real_time_factor", "world_share", "executor_share"}
    for name in ("trace.jsonl", "leg_heights.png", "basogram.png", "footfalls.png"):
        assert (out / name).stat().st_size > 0
    assert (out / "walk.gif").read_bytes()[:3] == b"GIF"
    assert "walked" in capsys.readouterr().out


def test_cli_view_and_video_fail_clearly(tmp_path, capsys, monkeypatch):
    """Without a display --view exits 2 with a message; so do a video suffix nothing writes and the wrong world."""
    spec = str(ROOT / "spec" / "hexapod.yaml")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    for extra in (["--world", "sim2d", "--view"], ["--world", "sim2d", "--video", str(tmp_path / "a.avi")],
                  ["--video", str(tmp_path / "a.gif")]):
        assert main(["run", spec, "--minutes", "0.05", "--out", str(tmp_path), *extra]) == 2
        err = capsys.readouterr().err
        assert err.startswith("hexnet run: ") and "Traceback" not in err


def test_wave_walks_flat_ground_without_violation(hexapod):
    """The wave gait walks forward on flat ground in sim2d with no violation and no tip-over."""
    m = _walk(hexapod, make_terrain("flat", size=(6.0, 3.0)), 1.0, "wave").metrics
    assert m["distance_m"] > 0.6 and not m["tipped_over"] and m["violations"] == []


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("gait", ["tetrapod", "tripod"])
def test_faster_gaits_walk_flat_ground_without_slips(hexapod, gait, seed):
    """Tetrapod and tripod walk flat ground without tipping, without a supporting foot losing contact
    as the body sways on four or three legs, and so without a violation."""
    result = _walk(hexapod, make_terrain("flat", size=(6.0, 3.0)), 1.0, gait, seed=seed)
    m = result.metrics
    assert m["distance_m"] > 0.6 and not m["tipped_over"]
    assert _slip_times(result) == [] and m["violations"] == []


@pytest.mark.xfail(strict=True, reason="open: example 2 of seed 0 (tests/specs/fuzz/hexapod_sim2d_bounce_beside_lift"
                   ".json), a planted foot bouncing off a rough slope for one tick beside a leg already lifting")
def test_fuzz_campaign_in_sim2d_finds_nothing(tmp_path, capsys):
    """hexnet fuzz --world sim2d --examples 30 --faults none --gaits wave,tetrapod: random terrains
    (presets, Moore parameters, slopes, steps), message delays and losses, gait switches, and no
    violation (the tetrapod on flat ground used to break adjacency at 4.4 s: feet that lost contact
    for a tick as the body swayed).

    Open since campaigns are drawn from their seed (issue 16): the second example, the tetrapod on a
    rough slope, has leg 0 touch down, bounce off for one tick as leg 1 lifts beside it. That is a
    foothold lost beside a leg already lifting, which no network can prevent (issue 17, item 3); the
    guarantee to test there is the response one (support restored within a bound), not yet built."""
    code = main(["fuzz", str(ROOT / "spec" / "hexapod.yaml"), "--world", "sim2d", "--examples", "30",
                 "--faults", "none", "--gaits", "wave,tetrapod", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "violations: 0" in out


def test_bump_reflex_stops_the_body_and_lifts_the_leg_within_half_a_second(hexapod):
    """A swinging front foot meets a 15 cm box: the body stops and the leg rises within 0.5 s (simulated)."""
    m = _walk(hexapod, _block(0.95, 1.3, 0.15), 0.4).metrics
    assert m["bumps"] >= 1
    assert m["max_bump_reaction_s"] is not None and m["max_bump_reaction_s"] < 0.5
    assert not m["tipped_over"] and m["violations"] == []


def test_lifting_both_front_legs_pitches_the_body_forward(hexapod):
    """A spec that lifts legs 0 and 3 together: with the CoG over the middle feet the body pitches
    nose down about them, lifting the rear feet off the ground (or tips over past the limit)."""
    graph = hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "front_pair_lift.yaml"))
    result = _walk(graph, make_terrain("flat", size=(6.0, 3.0)), 0.5, "front_pair")
    ticks = result.trace.ticks
    pitches = [t.pitch for t in ticks]
    assert max(pitches) > 0.1 and min(pitches) > -0.05  # forward (nose down), not backward
    assert _lifts(result, 2) == [0, 3]
    rear_off = any(not t.contact[2] and not t.contact[5] for t in ticks)
    assert result.metrics["tipped_over"] or rear_off
    if result.metrics["tipped_over"]:
        assert max(pitches) > TIP_PITCH


def test_no_support_mutant_is_flagged_by_the_monitor(hexapod):
    """With footholds crumbling 10 cm deep (the foot takes half a second to find the ground), the
    no-support mutant lifts a neighbour of a slipped leg: the monitor flags it."""
    graph = hexnet.compile(hexnet.load(ROOT / "tests" / "specs" / "mutants" / "no_support.yaml"))
    m = _walk(graph, make_terrain("flat", size=(6.0, 3.0)), 1.5, seed=2, crumble_rate=4.0,
              world_kw={"crumble_depth": 0.10}).metrics
    assert m["faults"]["crumbled_footholds"] > 5
    assert "adjacent-never-both-free" in {v["name"] for v in m["violations"]}


def test_crumbling_footholds_are_recovered(hexapod):
    """Footholds sink under supporting feet; the slips are sensed and contact_leg puts the foot down again.

    Each crumble is sensed as a slip, or contact_leg finds the ground before the network reads the
    sensors (``recovered_before_sensed``, while a message is in flight), or the foot follows its
    sinking foothold down without losing contact (no slip): most are sensed."""
    result = _walk(hexapod, make_terrain("flat", size=(6.0, 3.0)), 1.5, seed=2, crumble_rate=4.0)
    m = result.metrics
    crumbles = m["faults"]["crumbled_footholds"]
    assert crumbles > 5 and not m["tipped_over"] and m["distance_m"] > 0.6
    events = [e for t in result.trace.ticks for e in t.events]
    slips = sum(e.startswith("percept slip") for e in events)
    assert slips + m["faults"]["recovered_before_sensed"] <= crumbles
    assert slips >= 0.8 * crumbles
    last = result.trace.ticks[-1]
    assert sum(last.contact) >= 5  # support restored


@pytest.mark.parametrize("seed", range(6 if SOAK else 3))
def test_shipped_spec_never_tips_over_on_rough_ground(hexapod, seed):
    """Seeded terrains of the rough preset (five times Moore's density): the shipped wave walk never
    tips over and the monitor records no violation; in the first minute it walks at least 0.5 m
    (under HEXNET_SOAK, six walks of 10 minutes: README, sim2d)."""
    minutes = 10.0 if SOAK else 1.0
    terrain = make_terrain("rough", seed=seed, size=(4.0 + 1.5 * minutes, 3.0))
    result = _walk(hexapod, terrain, minutes, seed=seed)
    m = result.metrics
    assert not m["tipped_over"] and m["violations"] == []
    first = next(t for t in result.trace.ticks if t.t >= 60.0 - 1e-6)
    assert first.body[0] - result.trace.ticks[0].body[0] > 0.5


@pytest.mark.parametrize("preset, gait", [("flat", "wave"), ("flat", "tripod"), ("rough", "wave")])
def test_cross_world_same_gait_order_and_speed(hexapod, preset, gait):
    """Same spec, gait and terrain profile on both worlds: the same order of leg lifts, speeds within 25 %."""
    terrain = make_terrain(preset, seed=1, size=(6.0, 3.0), **({"density": 1.0} if preset == "rough" else {}))
    kin = _walk(hexapod, terrain, 1.0, gait, seed=1, world="kinematic")
    sim = _walk(hexapod, terrain, 1.0, gait, seed=1)
    kin_order = _group_order(hexapod, gait, _lifts(kin, 24, until_free_step=True))
    sim_order = _group_order(hexapod, gait, _lifts(sim, 24, until_free_step=True))
    n = min(len(kin_order), len(sim_order))
    assert n >= 4 and kin_order[:n] == sim_order[:n]
    vk, vs = kin.metrics["speed_m_per_min"], sim.metrics["speed_m_per_min"]
    assert abs(vs - vk) <= SPEED_TOLERANCE * vk
