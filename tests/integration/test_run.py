"""End-to-end runs of the shipped hexapod in the kinematic world."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

import hexnet
from hexnet.cli import main
from hexnet.kinematics import KinematicWorld
from hexnet.run import simulate, write_outputs
from hexnet.semantics import Mode
from hexnet.terrain import make_terrain

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def hexapod():
    return hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))


def _walk(graph, gait, minutes=2.0, preset="flat", seed=0, mode=Mode.ASYNC):
    terrain = make_terrain(preset, seed=seed, size=(max(8.0, 2.0 + 1.5 * minutes), 3.0))
    world = KinematicWorld(graph.spec.robot.geometry, terrain)
    return simulate(graph, world, minutes=minutes, gait=gait, seed=seed, mode=mode), terrain


@pytest.mark.parametrize("gait", ["wave", "tetrapod", "tripod", "free"])
def test_gait_walks_on_flat_ground_with_support_kept(hexapod, gait):
    """Each gait walks forward on flat ground, never lifts adjacent legs, never tips over."""
    result, _ = _walk(hexapod, gait)
    m = result.metrics
    assert m["distance_m"] > 1.0
    assert not m["tipped_over"]
    assert m["min_stability_margin_m"] > 0
    names = {v["name"] for v in m["violations"]}
    assert "adjacent-never-both-free" not in names and "cog-in-support" not in names


def test_flat_ground_speed_orders_the_gaits(hexapod):
    """On flat ground tripod is faster than tetrapod, and tetrapod faster than wave."""
    speed = {g: _walk(hexapod, g, minutes=4.0)[0].metrics["speed_m_per_min"] for g in ("wave", "tetrapod", "tripod")}
    assert speed["tripod"] > speed["tetrapod"] > speed["wave"]


def test_gait_switching_keeps_support(hexapod):
    """Switching wave -> tetrapod -> tripod -> free -> wave mid-walk keeps support and never tips over."""
    terrain = make_terrain("flat", size=(10.0, 3.0))
    world = KinematicWorld(hexapod.spec.robot.geometry, terrain)
    result = simulate(hexapod, world, minutes=6.0, gait="wave",
                      switches=[(1.0, "tetrapod"), (2.5, "tripod"), (3.5, "free"), (4.5, "wave")])
    m = result.metrics
    assert not m["tipped_over"] and m["distance_m"] > 2.0
    assert {v["name"] for v in m["violations"]} <= {"free-contact-exclusive"}
    gaits = {t.gait for t in result.trace.ticks}
    assert {"wave", "tetrapod", "tripod", "free"} <= gaits


def test_wave_in_sync_mode_has_no_violation(hexapod):
    """With synchronous delivery the wave gait keeps every invariant, free/contact exclusion included."""
    result, _ = _walk(hexapod, "wave", mode=Mode.SYNC)
    assert result.metrics["violations"] == []
    assert result.metrics["distance_m"] > 1.0


def test_async_free_contact_race_is_what_the_monitor_reports(hexapod):
    """In async mode the only violations are the one-delivery free/contact race (DESIGN section 3)."""
    result, _ = _walk(hexapod, "wave")
    assert {v["name"] for v in result.metrics["violations"]} <= {"free-contact-exclusive"}


def test_same_seed_same_trace(hexapod, tmp_path):
    """The same spec, seed and terrain give a byte-identical trace; the metrics differ only in timing."""
    digests, metrics = set(), []
    for k in range(2):
        result, terrain = _walk(hexapod, "wave", minutes=1.0, preset="rough", seed=3)
        write_outputs(result, tmp_path / str(k), terrain=terrain, plots=False)
        digests.add(hashlib.sha256((tmp_path / str(k) / "trace.jsonl").read_bytes()).hexdigest())
        m = json.loads((tmp_path / str(k) / "metrics.json").read_text())
        m.pop("timing")
        metrics.append(m)
    assert len(digests) == 1 and metrics[0] == metrics[1]


def test_rough_terrain_walk_senses_terrain(hexapod):
    """A wave walk over rough ground completes without tipping over and keeps support."""
    result, _ = _walk(hexapod, "wave", minutes=3.0, preset="rough", seed=1)
    m = result.metrics
    assert not m["tipped_over"]
    assert m["distance_m"] > 0.5
    assert "adjacent-never-both-free" not in {v["name"] for v in m["violations"]}


def test_cli_run_writes_trace_metrics_and_plots(tmp_path, capsys):
    """hexnet run writes trace.jsonl, metrics.json with the documented keys, and three PNG plots."""
    out = tmp_path / "run"
    code = main(["run", str(ROOT / "spec" / "hexapod.yaml"), "--terrain", "flat", "--gait", "wave",
                 "--minutes", "1", "--out", str(out), "--mode", "sync"])
    assert code == 0
    m = json.loads((out / "metrics.json").read_text())
    for key in ("distance_m", "sim_minutes", "speed_m_per_min", "bumps", "bumps_per_m", "min_stability_margin_m",
                "max_bump_reaction_s", "violations", "tipped_over", "timing"):
        assert key in m
    assert set(m["timing"]) >= {"wall_s", "real_time_factor", "executor_share", "world_share"}
    for name in ("leg_heights.png", "basogram.png", "footfalls.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"
    assert "walked" in capsys.readouterr().out


@pytest.mark.parametrize("args", [["--gait", "gallop"], ["--terrain", "lava"], ["--minutes", "0"],
                                  ["--switch-at", "x:wave"], ["--world", "mars"]])
def test_cli_run_bad_input_exits_2(tmp_path, args, capsys):
    """Unknown gaits, terrains, worlds and malformed options exit 2 with a message, no traceback."""
    code = main(["run", str(ROOT / "spec" / "hexapod.yaml"), "--out", str(tmp_path), *args])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err and err


def test_cli_terrain_writes_files(tmp_path, capsys):
    """hexnet terrain writes rocks.json, elevation.npy and a picture."""
    assert main(["terrain", "--seed", "4", "--size", "3x2", "--out", str(tmp_path)]) == 0
    for name in ("rocks.json", "elevation.npy", "terrain.png"):
        assert (tmp_path / name).exists()
    assert main(["terrain", "--size", "3by2", "--out", str(tmp_path)]) == 2


@pytest.mark.parametrize("seed", [55, 61])
def test_tripod_walks_rough_terrain(hexapod, seed):
    """The tripod on rough ground (seeds on which it used to tip within two minutes) keeps its margin."""
    result, _ = _walk(hexapod, "tripod", minutes=2.0, preset="rough", seed=seed)
    m = result.metrics
    assert not m["tipped_over"] and m["violations"] == [] and m["min_stability_margin_m"] > 0.01
    assert m["distance_m"] > 1.5


def test_twenty_minute_rough_wave_walk(hexapod):
    """A 20-minute blind wave walk over rough ground senses bumps, reacts within 0.5 s and never tips over."""
    result, _ = _walk(hexapod, "wave", minutes=20.0, preset="rough", seed=0)
    m = result.metrics
    assert not m["tipped_over"] and m["violations"] == []
    assert m["bumps"] > 0 and m["max_bump_reaction_s"] is not None and m["max_bump_reaction_s"] < 0.5
    assert m["distance_m"] > 5.0
    heights = {leg: max(t.feet[leg][2] for t in result.trace.ticks) for leg in range(6)}
    assert all(h > 0.1 for h in heights.values())  # every leg stepped up onto or over rocks


def test_crumbling_footholds_are_survived(hexapod):
    """With footholds crumbling under supporting legs (a fair environment), contact_leg restores support: no violation."""
    terrain = make_terrain("flat", size=(8.0, 3.0))
    world = KinematicWorld(hexapod.spec.robot.geometry, terrain)
    result = simulate(hexapod, world, minutes=4.0, gait="wave", seed=2, crumble_rate=4.0)
    m = result.metrics
    assert m["faults"]["crumbled_footholds"] > 10
    assert m["violations"] == [] and not m["tipped_over"]
    slips = sum("percept slip" in e for t in result.trace.ticks for e in t.events)
    # A lost foothold is sensed as a slip; or contact_leg's reflex found the ground again while the
    # network waited for messages in flight (max_delay 0) and had not read the sensors yet; or the
    # leg was selected and its loss of contact was taken as its lift (the guard allows that).
    recovered = m["faults"]["recovered_before_sensed"]
    assert slips + recovered >= 0.9 * m["faults"]["crumbled_footholds"]


def test_crumble_needs_a_world_that_can(hexapod):
    """Asking a world without fault injection for crumbling footholds is a usage error."""
    class Plain:
        def __init__(self, w):
            self.w = w
            self.legs = w.legs

        def sense(self):
            return self.w.sense()

        def command(self, c):
            self.w.command(c)

        def step(self, dt):
            return self.w.step(dt)

    from hexnet.errors import UsageError
    world = Plain(KinematicWorld(hexapod.spec.robot.geometry, make_terrain("flat", size=(8.0, 3.0))))
    with pytest.raises(UsageError):
        simulate(hexapod, world, minutes=0.1, crumble_rate=1.0)
