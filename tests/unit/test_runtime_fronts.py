"""The executor's levelled swing targets follow every input they are made from."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

import hexnet
from hexnet.kinematics import KinematicWorld
from hexnet.runtime import Executor
from hexnet.terrain import make_terrain

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def hexapod():
    return hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))


def _pitched(s, pitch, dz=0.0):
    """``s`` with the body pitched and every foot ``dz`` lower in the body frame."""
    legs = tuple(dataclasses.replace(L, foot=(L.foot[0], L.foot[1], L.foot[2] - dz)) for L in s.legs)
    return dataclasses.replace(s, legs=legs, body=dataclasses.replace(s.body, pitch=pitch))


def test_same_attitude_new_stance_height_gets_new_targets(hexapod):
    """Under the same pitch and roll, supporting feet 5 cm lower in the body frame move the targets (the
    cache was keyed on pitch and roll alone and handed back the first stance's), and the first stance's
    targets come back when it does."""
    ex = Executor(hexapod, KinematicWorld(hexapod.spec.robot.geometry, make_terrain("flat")))
    s = ex.sensors
    high, low = _pitched(s, 0.1), _pitched(s, 0.1, dz=0.05)
    a = ex._levelled_fronts(high)
    b = ex._levelled_fronts(low)
    assert a != b
    assert b == ex._levelled_fronts(low) and a == ex._levelled_fronts(high)
    # sin(pitch) times the 5 cm drop, over cos(pitch): how far a target moves forward
    assert b[0] - a[0] == pytest.approx(0.05 * 0.0998334 / 0.9950042, rel=1e-5)


def test_level_body_targets_are_the_stride_fronts(hexapod):
    ex = Executor(hexapod, KinematicWorld(hexapod.spec.robot.geometry, make_terrain("flat")))
    assert ex._levelled_fronts(ex.sensors) == ex._fronts
