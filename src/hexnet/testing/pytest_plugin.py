"""The hexnet pytest plugin (registered as the ``hexnet`` ``pytest11`` entry point).

Fixtures:
    ``hexnet_spec``  -- the :class:`~hexnet.spec.Spec` the test's ``hexnet_spec`` marker names;
    ``hexnet_graph`` -- that spec compiled (:class:`~hexnet.graph.NetGraph`);
    ``hexnet_world`` -- a fresh world for it (the kinematic world on flat ground unless the marker
    says otherwise).
Marker:
    ``@pytest.mark.hexnet_spec("path/to/spec.yaml", world="kinematic", terrain="flat", seed=0)``;
    the path is read relative to the test file first, then to the directory pytest runs in.
    Put it on a test, a class, or a module (``pytestmark = pytest.mark.hexnet_spec(...)``).
Assertion:
    :func:`hexnet.testing.assertions.assert_invariants_hold`, also available as the fixture
    ``hexnet_assert``.

Importing this module loads nothing heavy: hexnet is imported when a fixture is used.
See ``examples/test_my_network.py``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

MARKER = "hexnet_spec"


def pytest_configure(config) -> None:
    config.addinivalue_line("markers", f"{MARKER}(path, world='kinematic', terrain='flat', seed=0): the behavior-"
                            "network spec (and world) the hexnet_spec, hexnet_graph and hexnet_world fixtures use")


def _marker(request):
    mark = request.node.get_closest_marker(MARKER)
    if mark is None or not mark.args:
        raise pytest.UsageError(f"{request.node.nodeid}: the hexnet fixtures need a spec: add "
                                f"@pytest.mark.{MARKER}('path/to/spec.yaml') to the test, its class or its module")
    return mark


def _resolve(request, path: str) -> Path:
    candidates = [Path(path)]
    if not Path(path).is_absolute():
        candidates = [Path(request.node.path).parent / path, Path(request.config.invocation_params.dir) / path]
    for c in candidates:
        if c.is_file():
            return c
    raise pytest.UsageError(f"{request.node.nodeid}: @pytest.mark.{MARKER}({path!r}): no such spec file "
                            f"(looked in {', '.join(str(c.parent) for c in candidates)})")


@pytest.fixture
def hexnet_spec(request):
    """The loaded spec named by the test's ``hexnet_spec`` marker."""
    import hexnet

    return hexnet.load(_resolve(request, _marker(request).args[0]))


@pytest.fixture
def hexnet_graph(hexnet_spec):
    """The marker's spec, compiled."""
    import hexnet

    return hexnet.compile(hexnet_spec)


@pytest.fixture
def hexnet_world(request, hexnet_graph):
    """A fresh world for the marker's spec: ``world`` (kinematic or sim2d) on ``terrain`` with ``seed``."""
    from hexnet.run import make_world
    from hexnet.terrain import make_terrain

    kw = _marker(request).kwargs
    terrain = make_terrain(kw.get("terrain", "flat"), seed=int(kw.get("seed", 0)), size=(6.0, 2.0))
    return make_world(kw.get("world", "kinematic"), hexnet_graph, terrain)


@pytest.fixture
def hexnet_assert():
    """:func:`hexnet.testing.assertions.assert_invariants_hold`."""
    from hexnet.testing.assertions import assert_invariants_hold

    return assert_invariants_hold
