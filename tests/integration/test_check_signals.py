"""SIGINT or SIGTERM to `hexnet check` stops its search processes and exits 130 or 143, with no traceback,
also when a second Ctrl-C follows the first (issue 17, item 7). The search: Dante II at --max-delay 1,
far from done after a few seconds; the check's processes are found through /proc."""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="check forks its search on Linux only")

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _stat(pid: int) -> tuple[str, int] | None:
    """(state, parent pid) of a process, or None when it is gone."""
    try:
        text = pathlib.Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rindex(")") + 2:].split()
    return fields[0], int(fields[1])


def _descendants(root: int) -> set[int]:
    parents = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            st = _stat(int(entry))
            if st is not None:
                parents[int(entry)] = st[1]
    out, frontier = set(), {root}
    while frontier:
        frontier = {p for p, pp in parents.items() if pp in frontier} - out
        out |= frontier
    return out


def _alive(pid: int) -> bool:
    st = _stat(pid)
    return st is not None and st[0] not in ("Z", "X")  # a zombie has ended: only its entry is left


def _start() -> tuple[subprocess.Popen, set[int]]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    proc = subprocess.Popen([sys.executable, "-m", "hexnet", "check", "spec/dante2.yaml", "--max-delay", "1"],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)  # its own session: a stray signal never reaches pytest
    deadline = time.monotonic() + 30
    kids: set[int] = set()
    while time.monotonic() < deadline:  # the search's processes: the check child and its gait-switching one
        kids |= _descendants(proc.pid)
        if len(kids) >= (2 if len(os.sched_getaffinity(0)) > 1 else 1):
            break
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.1)
    time.sleep(1.5)  # well into the search
    kids |= _descendants(proc.pid)
    assert kids and proc.poll() is None
    return proc, kids


def _finish(proc: subprocess.Popen, kids: set[int], code: int) -> str:
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        raise
    deadline = time.monotonic() + 5
    while any(_alive(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.05)
    survivors = [k for k in kids if _alive(k)]
    for k in survivors:
        os.kill(k, signal.SIGKILL)
    assert not survivors, f"search processes {survivors} outlived hexnet check"
    assert proc.returncode == code, err
    assert "Traceback" not in err and "internal error" not in err, err
    return err


@pytest.mark.parametrize("sig,code,word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_a_signal_stops_the_search_processes(sig, code, word):
    proc, kids = _start()
    os.kill(proc.pid, sig)
    err = _finish(proc, kids, code)
    assert err.strip().splitlines()[-1] == f"hexnet: {word}"


def test_a_second_ctrl_c_prints_no_traceback():
    proc, kids = _start()
    os.kill(proc.pid, signal.SIGINT)
    time.sleep(0.02)
    os.kill(proc.pid, signal.SIGINT)
    _finish(proc, kids, 130)


def test_ctrl_c_at_the_terminal_reaches_the_whole_group():
    """A terminal's Ctrl-C signals the foreground process group, the CLI's and not its search group."""
    proc, kids = _start()
    os.killpg(proc.pid, signal.SIGINT)
    os.killpg(proc.pid, signal.SIGINT)
    _finish(proc, kids, 130)
