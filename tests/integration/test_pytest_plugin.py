"""The hexnet pytest plugin: registered by entry point, its fixtures, marker and messages (issue 7, item 4)."""

from __future__ import annotations

import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _pytest(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=600, check=False)


def test_the_plugin_is_registered_by_entry_point():
    """pip install registers hexnet.testing.pytest_plugin under the pytest11 group."""
    plugins = {e.name: e.value for e in entry_points(group="pytest11")}
    assert plugins.get("hexnet") == "hexnet.testing.pytest_plugin"


def test_the_copyable_example_passes():
    """examples/test_my_network.py passes as shipped (make test runs it too)."""
    proc = _pytest("examples/test_my_network.py", cwd=ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "5 passed" in proc.stdout


def test_fixtures_without_a_marker_say_how_to_add_one(tmp_path):
    """A test asking for hexnet_graph without the marker errors with the fix, not a traceback into hexnet."""
    (tmp_path / "test_x.py").write_text("def test_x(hexnet_graph):\n    pass\n")
    proc = _pytest("test_x.py", cwd=tmp_path)
    assert proc.returncode != 0
    assert "add @pytest.mark.hexnet_spec('path/to/spec.yaml')" in proc.stdout + proc.stderr


def test_a_marker_naming_a_missing_file_says_where_it_looked(tmp_path):
    """The marker's path is read relative to the test file, then to the invocation directory."""
    (tmp_path / "test_y.py").write_text("import pytest\n\n@pytest.mark.hexnet_spec('nope.yaml')\n"
                                        "def test_y(hexnet_spec):\n    pass\n")
    proc = _pytest("test_y.py", cwd=tmp_path)
    assert proc.returncode != 0 and "no such spec file" in proc.stdout + proc.stderr


def test_marker_kwargs_choose_the_world_and_the_assertion_draws_a_basogram(tmp_path):
    """terrain= and seed= reach hexnet_world; hexnet_assert fails with the violation and the leg rows."""
    spec = ROOT / "tests" / "specs" / "mutants" / "no_support.yaml"
    (tmp_path / "test_z.py").write_text(f'''
import pytest
from hexnet.testing.campaign import run_scenario
from hexnet.testing.scenario import Fault, Scenario, TerrainSpec

@pytest.mark.hexnet_spec({str(spec)!r}, terrain="rough", seed=3)
def test_world(hexnet_world):
    assert hexnet_world.terrain.name == "rough" and hexnet_world.terrain.seed == 3

@pytest.mark.hexnet_spec({str(spec)!r})
def test_fails(hexnet_graph, hexnet_assert):
    s = Scenario(seconds=3.2, terrain=TerrainSpec("rough-slope", 3587), faults=(Fault("crumble", 2.5, leg=4, depth=0.15),))
    hexnet_assert(run_scenario(hexnet_graph, s, record_phases=True))
''')
    proc = _pytest("test_z.py", cwd=tmp_path)
    out = proc.stdout
    assert "1 failed, 1 passed" in out, out + proc.stderr
    assert "adjacent-never-both-free: free(1) and free(4)" in out and "#: off the ground" in out
