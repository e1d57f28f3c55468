"""hexnet._kinematics (the C kernel) gives the very floats of the Python definitions it repeats.

The kinematic world calls ``ArticulatedLeg.solve`` (``ik``'s C twin) and the C posture fit when the
kernel is built; a walk's trace must not depend on that. Random legs, limits, feet and poses,
the boundary cases (feet at the hip, on the yaw axis, out of reach, at the limits) included.
"""

from __future__ import annotations

import math
import os
import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import hexnet.kinematics as K
from hexnet.kinematics import ArticulatedLeg, JointLimits, KinematicWorld
from hexnet.spec.model import LegGeometry

native = pytest.mark.skipif(K._native is None, reason="hexnet._kinematics is not built (no C compiler at install, "
                            "or HEXNET_PURE_PYTHON=1): the world runs the Python definitions")


def bits(v) -> object:
    """A value's exact bits (floats by their IEEE bytes, so -0.0 and nan are told apart), recursively."""
    if isinstance(v, float):
        return struct.pack("<d", v)
    if isinstance(v, (tuple, list)):
        return tuple(bits(x) for x in v)
    return v


coord = st.one_of(st.floats(-1.5, 1.5), st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 0.3, 0.15, -0.15]))
angle_pair = st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)).map(sorted)


@st.composite
def legs(draw):
    hip = (draw(st.floats(-0.6, 0.6)), draw(st.sampled_from([0.15, -0.15, 0.3, -0.3, 1e-3])))
    geo = LegGeometry(draw(st.floats(0.0, 0.2)), draw(st.floats(0.05, 0.5)), draw(st.floats(0.05, 0.5)))
    yaw = draw(st.tuples(st.floats(-1.5, 0.0), st.floats(0.0, 1.5)))
    knee = tuple(sorted(draw(st.tuples(st.floats(0.0, math.pi), st.floats(0.0, math.pi)))))
    return ArticulatedLeg(hip, geo, JointLimits(yaw=yaw, hip=tuple(draw(angle_pair)), knee=knee))


@native
@settings(max_examples=400, deadline=None)
@given(leg=legs(), foot=st.tuples(coord, coord, coord))
def test_c_ik_is_the_python_ik(leg, foot):
    assert bits(leg.solve(foot)) == bits(leg.ik(foot))


@native
def test_c_ik_on_the_shipped_legs_and_their_limits():
    """Every hexapod leg, on a grid through and beyond its workspace (limits met on every joint)."""
    geo = LegGeometry(0.06, 0.22, 0.28)
    n = 0
    for hip in ((0.3, 0.15), (0.0, 0.15), (-0.3, -0.15)):
        leg = ArticulatedLeg(hip, geo)
        for i in range(-12, 13):
            for j in range(-12, 13):
                for k in range(-8, 5):
                    foot = (hip[0] + 0.05 * i, hip[1] + 0.05 * j, 0.05 * k)
                    assert bits(leg.solve(foot)) == bits(leg.ik(foot)), foot
                    n += 1
    assert n == 3 * 25 * 25 * 13


@native
def test_c_ik_takes_any_sequence_and_refuses_garbage():
    leg = ArticulatedLeg((0.3, 0.15), LegGeometry(0.06, 0.22, 0.28))
    assert bits(leg.solve([0.3, 0.45, -0.2])) == bits(leg.ik((0.3, 0.45, -0.2)))
    assert bits(leg.solve((0, 1, 0))) == bits(leg.ik((0, 1, 0)))
    with pytest.raises(ValueError):
        leg.solve((0.1, 0.2))
    with pytest.raises(TypeError):
        leg.solve((0.1, "x", 0.2))


class _Flat:
    def height(self, x, y):
        return 0.0


@native
@settings(max_examples=300, deadline=None)
@given(n=st.integers(1, 8), data=st.data())
def test_c_fit_is_the_python_fit(n, data):
    """The posture fit (without the gaps, which stay in Python) on random planted feet, targets and poses."""
    from hexnet.spec.model import Geometry, GeometryKind

    hips = tuple((0.3 * math.cos(2 * math.pi * i / n), 0.2 * math.sin(2 * math.pi * i / n)) for i in range(n))
    geo = Geometry(GeometryKind.ARTICULATED, 3 * n, 0.6, 0.3, 0.6, 0.24, 0.18, 30.0, (0.0, 0.0), 0.025, hips,
                   LegGeometry(0.06, 0.22, 0.28))
    world = KinematicWorld(geo, _Flat())
    num = st.floats(-2.0, 2.0)
    world._fx = [data.draw(num) for _ in range(n)]
    world._fy = [data.draw(num) for _ in range(n)]
    world._fz = [data.draw(st.floats(-0.5, 0.5)) for _ in range(n)]
    world._targets = [(0.0, 0.0, data.draw(st.floats(-0.6, 0.2))) for _ in range(n)]
    world._x, world._y, world._z = data.draw(num), data.draw(num), data.draw(st.floats(0.0, 0.6))
    world._roll, world._pitch = data.draw(st.floats(-0.4, 0.4)), data.draw(st.floats(-0.4, 0.4))
    world._set_rotation()
    support = sorted(data.draw(st.sets(st.integers(0, n - 1), min_size=1)))
    assert bits(world._fit(support, gaps=False)) == bits(world._fit_py(support, False))


@native
def test_pure_python_switch(tmp_path):
    """HEXNET_PURE_PYTHON=1 runs the Python definitions, and the walk is the same bytes."""
    import subprocess
    import sys

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    digests = []
    for pure in ("1", "0"):
        out = tmp_path / pure
        env = {**os.environ, "HEXNET_PURE_PYTHON": pure}
        check = subprocess.run([sys.executable, "-c", "import hexnet.kinematics as K; print(K._native is None)"],
                               env=env, capture_output=True, text=True, check=True)
        assert check.stdout.strip() == ("True" if pure == "1" else "False")
        subprocess.run([sys.executable, "-m", "hexnet", "run", "spec/hexapod.yaml", "--terrain", "rough", "--seed", "3",
                        "--minutes", "1.5", "--no-plots", "--out", str(out)], cwd=root, env=env, check=True,
                       capture_output=True)
        digests.append((out / "trace.jsonl").read_bytes())
    assert digests[0] == digests[1]


def test_the_kernel_is_built_where_a_compiler_is():
    """`make` and CI build it (setup.py): a silently failed build would slow every walk, and nothing else would tell."""
    import shutil

    if os.environ.get("HEXNET_PURE_PYTHON") == "1":
        pytest.skip("HEXNET_PURE_PYTHON=1 asks for the Python definitions")
    if not (shutil.which("cc") or shutil.which("gcc")):
        pytest.skip("no C compiler here: hexnet installs without its kernel")
    assert K._native is not None, "hexnet._kinematics did not build: reinstall (make) and read the compiler's output"
    leg = K.ArticulatedLeg((0.3, 0.15), LegGeometry(0.06, 0.22, 0.28))
    assert type(leg.solve.__self__).__module__ == "hexnet._kinematics"


@native
@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_c_feet_are_the_python_feet(data):
    """The planted feet's body-frame positions, joints and reach in a random pose, through the joint cache
    (hit and missed), as _update_joints and _move_body's trial compute them in Python."""
    from hexnet.spec.model import Geometry, GeometryKind

    hips = ((0.3, 0.15), (0.0, 0.15), (-0.3, 0.15), (0.3, -0.15), (0.0, -0.15), (-0.3, -0.15))
    geo = Geometry(GeometryKind.ARTICULATED, 18, 0.6, 0.3, 0.6, 0.24, 0.18, 30.0, (0.0, 0.0), 0.025, hips,
                   LegGeometry(0.06, 0.22, 0.28))
    worlds = [KinematicWorld(geo, _Flat()) for _ in range(2)]
    num = st.floats(-1.0, 1.0)
    fx, fy, fz = ([data.draw(num) for _ in range(6)] for _ in range(3))
    x, y, z = data.draw(num), data.draw(num), data.draw(st.floats(0.0, 0.6))
    roll, pitch = data.draw(st.floats(-0.5, 0.5)), data.draw(st.floats(-0.5, 0.5))
    legs = data.draw(st.lists(st.integers(0, 5), max_size=8))
    for w in worlds:
        w._fx, w._fy, w._fz = list(fx), list(fy), list(fz)
        w._x, w._y, w._z, w._roll, w._pitch = x, y, z, roll, pitch
        w._set_rotation()
    c, p = worlds
    for _ in range(2):  # the second pass meets the cache the first filled
        assert bits(c._trial(legs)) == bits(p._trial_py(legs))
        assert bits(c._jcache) == bits(p._jcache)
        c._update_joints(legs)
        p._update_joints_py(legs)
        assert bits((c._foot_b, c._joints, c._reach, c._jcache)) == bits((p._foot_b, p._joints, p._reach, p._jcache))


@native
@settings(max_examples=300, deadline=None)
@given(points=st.lists(st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)), min_size=1, max_size=8),
       cog=st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)))
def test_c_statics_are_the_python_statics(points, cog):
    """The support polygon's margin (geometry.edges_margin) and the weight shares (_share) on random feet,
    degenerate polygons (repeated, collinear feet) included."""
    from hexnet.geometry import convex_hull, edges_margin, hull_edges

    edges = hull_edges(convex_hull(points))
    if edges is not None:
        assert bits(K._native.edges_margin(cog[0], cog[1], edges)) == bits(edges_margin(cog, edges))
    world = KinematicWorld(K._bench_geometry(), _Flat())
    world._statics_key = (cog, tuple(points))
    assert bits(world._share(tuple(points))) == bits(world._share_py(tuple(points)))
