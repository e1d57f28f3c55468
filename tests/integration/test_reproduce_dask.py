"""`hexnet reproduce --scheduler`: the sweep on a Dask cluster gives the local path's results, byte for byte.

The sweep is the ``--quick`` job list with every walk cut to :data:`MINUTES` (a few seconds of CPU each),
on two seeds, so that the three runs below (here, on a cluster at an address, on ``--scheduler local``)
stay well under a minute of CPU. The clusters are one single-threaded worker *process*
(``LocalCluster(n_workers=1, threads_per_worker=1)``), as a real cluster's worker would be: the walk,
its spec and its figures cross a process boundary by pickling, which ``processes=False`` would not test.
"""

from __future__ import annotations

import dataclasses
import json
import socket
import sys
import time
from pathlib import Path

import pytest

import hexnet.reproduce as rp
from hexnet.cli import main

ROOT = Path(__file__).resolve().parents[2]
MINUTES = 0.4
SEEDS = [1, 2]


def _tiny_jobs(seeds, *, quick, spec, dante, _jobs_for=rp.jobs_for):
    return [dataclasses.replace(j, minutes=min(j.minutes, MINUTES)) for j in _jobs_for(seeds, quick=True, spec=spec,
                                                                                      dante=dante)]


def _without_timing(out: Path) -> tuple[str, dict]:
    """results.json with its ``timing`` member cut out (the text, byte for byte), and the timing."""
    res = json.loads((out / "results.json").read_text(encoding="utf-8"))
    timing = res.pop("timing")
    return json.dumps(res, indent=2, sort_keys=True), timing


def _files(out: Path) -> dict[str, bytes]:
    """Every file the sweep wrote but results.json (compared without its timing): report and figures."""
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.name != "results.json"}


@pytest.fixture
def tiny(monkeypatch):
    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(rp, "jobs_for", _tiny_jobs)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The sweep walked here, in this process (the path without --scheduler), once for the module."""
    out = tmp_path_factory.mktemp("here")
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(ROOT)
        mp.setattr(rp, "jobs_for", _tiny_jobs)
        rp.reproduce(out, seeds=SEEDS, quick=True, workers=1, command="hexnet reproduce --quick --seeds 2")
    return out


@pytest.mark.slow
def test_cluster_at_an_address_gives_the_local_results(reference, tiny, tmp_path):
    """On a cluster of one worker process: results.json (outside timing), the report and every figure's
    bytes equal the local path's, and the progress bar goes from 0 to 1 once per walk."""
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "dask"
    seen: list[float] = []
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                                  scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}) as cluster:
        rp.reproduce(out, seeds=SEEDS, quick=True, scheduler=cluster.scheduler_address, progress=seen.append,
                     command="hexnet reproduce --quick --seeds 2")
    here, here_timing = _without_timing(reference)
    there, timing = _without_timing(out)
    assert there == here
    assert timing["scheduler"] == cluster.scheduler_address and timing["workers"] == 1
    assert set(timing["walk_wall_s"]) == set(here_timing["walk_wall_s"])
    figures = [f for r in json.loads(there)["runs"] for f in r.get("figures", ())]
    assert figures and all((out / f).is_file() for f in figures)  # drawn on the worker, written here
    assert _files(out) == _files(reference)
    n = len(rp.jobs_for(SEEDS, quick=True, spec="spec/hexapod.yaml", dante="spec/dante2.yaml"))
    assert seen == [0.0] + [k / n for k in range(1, n + 1)]


@pytest.mark.slow
def test_scheduler_local_cli_gives_the_local_results(reference, tiny, tmp_path):
    """`--scheduler local --workers 1` starts its own cluster and writes the same results.json."""
    pytest.importorskip("distributed")
    out = tmp_path / "local"
    code = main(["reproduce", "--quick", "--seeds", "2", "--scheduler", "local", "--workers", "1", "--out", str(out)])
    assert code in (0, 1)  # 1: a target missed, as --quick always does (seed count)
    assert _without_timing(out)[0] == _without_timing(reference)[0]
    assert _without_timing(out)[1]["scheduler"] == "local"
    assert _files(out) == _files(reference)


def test_without_dask_scheduler_says_how_to_install(tiny, tmp_path, monkeypatch, capsys):
    """Dask missing: exit 2 and one line naming the extra to install, no traceback."""
    monkeypatch.setitem(sys.modules, "distributed", None)  # `from distributed import ...` raises ImportError
    code = main(["reproduce", "--quick", "--scheduler", "local", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip().splitlines() == ["hexnet reproduce: --scheduler needs Dask: pip install 'hexnet[dask]'"]
    assert not (tmp_path / "results.json").exists()


def _closed_port() -> int:
    """A loopback port nothing listens on (bound, then released)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("address, says", [
    (None, "cannot connect to the Dask scheduler at tcp://127.0.0.1:"),  # refused until the connect timeout
    ("nonsense", "not a Dask scheduler address"),
    ("ftp://127.0.0.1:8786", "not a Dask scheduler address"),
])
def test_bad_scheduler_address_is_exit_2_quickly(tiny, tmp_path, monkeypatch, capsys, address, says):
    """A scheduler that does not answer, or no address at all: exit 2 with one line, within the connect timeout."""
    pytest.importorskip("distributed")
    monkeypatch.setattr(rp, "CONNECT_TIMEOUT_S", 1.0)
    address = address or f"tcp://127.0.0.1:{_closed_port()}"
    t0 = time.monotonic()
    code = main(["reproduce", "--quick", "--scheduler", address, "--out", str(tmp_path)])
    took = time.monotonic() - t0
    err = capsys.readouterr().err
    assert code == 2 and took < 10.0, (code, took)
    assert len(err.strip().splitlines()) == 1 and says in err and "Traceback" not in err, err
    assert not (tmp_path / "results.json").exists()


def test_workers_with_a_cluster_address_is_a_usage_error(capsys):
    """--workers sizes a local pool or --scheduler local, not a cluster that has its own workers."""
    assert main(["reproduce", "--scheduler", "tcp://127.0.0.1:8786", "--workers", "4"]) == 2
    assert "has its own workers" in capsys.readouterr().err


class _Versions:
    """A stand-in for a Client's get_versions: this client's packages and one worker's."""

    def __init__(self, worker: dict):
        self.worker = worker

    def get_versions(self, packages=()):
        ours = {"python": "3.11.7.final.0", "hexnet": "0.1.0", "numpy": "2.0.0", "matplotlib": "3.9.0"}
        return {"client": {"packages": ours}, "workers": {"tcp://w:1": {"packages": {**ours, **self.worker}}}}


@pytest.mark.parametrize("worker, says", [
    ({}, None),
    ({"hexnet": None}, "tcp://w:1 cannot import hexnet"),
    ({"numpy": "1.26.4"}, "tcp://w:1 has numpy 1.26.4, this client 2.0.0"),
])
def test_workers_must_have_the_client_s_versions(worker, says):
    """A worker without hexnet, or with another numpy (say), is refused before any walk: its results could differ."""
    from hexnet.errors import UsageError

    if says is None:
        rp._same_versions(_Versions(worker))
        return
    with pytest.raises(UsageError, match=says):
        rp._same_versions(_Versions(worker))
