"""Run a call in a forked child process: beside other work, or so its failure cannot take the caller down."""

from __future__ import annotations

import multiprocessing
import os
import pickle
import signal
import sys
from typing import Callable

__all__ = ["ChildDied", "can_fork", "start_in_child", "alongside"]

_IN_CHILD = False
"""True in a process :func:`start_in_child` forked: its own children share its process group."""


class ChildDied(Exception):
    """The child process ended without reporting: killed (the out-of-memory killer, say) or exited."""


def can_fork() -> bool:
    """Forking is the platform's safe default (Linux; not macOS or Windows)."""
    return sys.platform.startswith("linux")


def alongside(fn: Callable, *args) -> Callable[[], object]:
    """:func:`start_in_child` when a second core is free to run it beside the caller, else inline."""
    if can_fork() and len(os.sched_getaffinity(0)) > 1:
        return start_in_child(fn, *args)
    return _done(fn(*args))


def _done(result) -> Callable[[], object]:
    """A call returning ``result`` (work run inline), with the ``cancel`` of a child's."""
    def wait():
        return result
    wait.cancel = lambda: None  # type: ignore[attr-defined]
    return wait


def start_in_child(fn: Callable, *args) -> Callable[[], object]:
    """Start ``fn(*args)`` in a forked (non-daemonic, so it may fork again) process.

    Returns a call that waits for it and returns its result, raises its exception, or raises
    :class:`ChildDied`. Inline (run now, the call returns the result) where forking is not safe.
    """
    if not can_fork():
        return _done(fn(*args))
    ctx = multiprocessing.get_context("fork")
    reader, writer = ctx.Pipe(duplex=False)

    leader = not _IN_CHILD  # the first child leads a process group: its children (alongside) join it

    def run() -> None:
        global _IN_CHILD
        _IN_CHILD = True
        if leader:
            _own_group()
        # The parent decides what an interrupt means; the child dies of it (the parent stops the group).
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        try:
            outcome = (True, fn(*args))
        except BaseException as exc:  # noqa: BLE001 - handed to the parent, which raises it
            outcome = (False, exc)
        try:
            writer.send_bytes(pickle.dumps(outcome))
        except MemoryError:
            os._exit(1)

    child = ctx.Process(target=run, daemon=False)
    child.start()
    if leader:
        _own_group(child.pid)  # from both sides: a signal right after the fork finds the group made
    writer.close()

    def wait():
        try:
            data = reader.recv_bytes()
        except EOFError:
            data = None
        except BaseException:  # KeyboardInterrupt, or the caller's SIGTERM handler: stop the child and its own
            _stop(child, leader)
            raise
        child.join()
        if data is None:
            code = child.exitcode
            how = f"was killed by signal {-code}" if code and code < 0 else f"ended with status {code} before reporting"
            if code == -9:
                how += " (most likely out of memory)"
            raise ChildDied(how)
        ok, value = pickle.loads(data)
        if ok:
            return value
        raise value
    wait.cancel = lambda: _stop(child, leader)  # type: ignore[attr-defined]  # a result no longer wanted
    return wait


def _own_group(pid: int = 0) -> None:
    try:
        os.setpgid(pid, pid or os.getpid())
    except OSError:  # already done by the other side, or the child has ended
        pass


def _stop(child, leader: bool, grace: float = 2.0) -> None:
    """End ``child`` and, when it leads a process group, every process in it; reap the child."""
    def send(sig: int) -> None:
        try:
            if leader:
                os.killpg(child.pid, sig)
            else:
                os.kill(child.pid, sig)
        except OSError:  # gone already
            pass

    send(signal.SIGTERM)
    child.join(grace)
    if child.exitcode is None:
        send(signal.SIGKILL)
        child.join()
    elif leader:
        send(signal.SIGKILL)  # the child has gone; what it started, if anything is left of it, goes too
