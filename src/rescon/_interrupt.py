"""Ctrl-C during a long solve: stop, and keep what is proven.

Solver calls go through :func:`solve_cpsat` / :func:`run`, which run them in a worker
thread so that the main thread stays free to take SIGINT (CP-SAT and HiGHS release the
GIL). CP-SAT's own SIGINT handler is switched off: it swallowed Ctrl-C, ended only the
current call and let the search go on with the next one.

* Plain library use: Ctrl-C stops the running CP-SAT search and raises
  ``KeyboardInterrupt`` as usual.
* Under :func:`graceful` (the CLI uses it): the first Ctrl-C stops the running search and
  makes :func:`requested` true, which every time budget treats as "no time left", so the
  call returns its proven bounds and best certificate as on a time limit; a second Ctrl-C
  raises ``KeyboardInterrupt``.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

__all__ = ["INTERRUPTED", "Graceful", "graceful", "requested", "run", "solve_cpsat"]

T = TypeVar("T")

#: the reason recorded where a time limit would be
INTERRUPTED = "interrupted (Ctrl-C)"

#: the CP-SAT time limit (s) of a solve that starts after a stop was requested
STOPPED_LIMIT = 0.001

_requested = threading.Event()
_stoppers: list[Callable[[], Any]] = []
_active = False


def requested() -> bool:
    """True once Ctrl-C came under :func:`graceful`: budgets count as spent."""
    return _requested.is_set()


def _stop_all() -> None:
    for stop in list(_stoppers):
        stop()


def run(
    fn: Callable[[], T],
    stop: Callable[[], Any] | None = None,
    abandon: Callable[[], T] | None = None,
) -> T:
    """``fn()``, in a worker thread when called from the main thread.

    ``stop()`` (thread-safe, idempotent) ends ``fn`` early; it is called on Ctrl-C and, while
    a stop is requested, again every 0.1 s (a stop sent before the solver has started is
    lost). A call that cannot be stopped (HiGHS through scipy) gives ``abandon`` instead:
    once a stop is requested, ``run`` returns ``abandon()`` (an "out of time" answer) and
    leaves the worker to finish unseen.
    """
    if threading.current_thread() is not threading.main_thread():
        return fn()
    box: dict[str, Any] = {}
    # the end of fn is waited for on an Event, not with Thread.join: a KeyboardInterrupt
    # inside join() makes CPython mark a running thread as stopped (threading's
    # _wait_for_tstate_lock releases the lock the live thread holds), so the join after
    # stop() returned at once, and the interpreter exited under a running CP-SAT search
    # ("terminate called without an active exception", SIGABRT)
    done = threading.Event()

    def target() -> None:
        try:
            box["value"] = fn()
        except BaseException as exc:  # re-raised in the caller's thread
            box["error"] = exc
        finally:
            done.set()

    worker = threading.Thread(target=target, name="rescon-solver", daemon=True)
    if stop is not None:
        _stoppers.append(stop)
    try:
        worker.start()
        while not done.wait(0.1):
            if _requested.is_set():
                if stop is not None:
                    stop()
                elif abandon is not None:
                    return abandon()
    except KeyboardInterrupt:
        if stop is not None:
            stop()
            done.wait()
        raise
    finally:
        if stop is not None:
            _stoppers.remove(stop)
    if "error" in box:
        raise box["error"]
    return box["value"]


def solve_cpsat(solver: Any, model: Any, callback: Any = None) -> Any:
    """``solver.solve(model, callback)`` that Ctrl-C can stop (see the module docstring)."""
    solver.parameters.catch_sigint_signal = False
    if _requested.is_set():
        # already stopping: give the search no time rather than an unbounded run
        solver.parameters.max_time_in_seconds = STOPPED_LIMIT
    return run(lambda: solver.solve(model, callback), solver.stop_search)


class Graceful:
    """What :func:`graceful` saw: ``interrupted`` once the first Ctrl-C came."""

    interrupted: bool = False


@contextlib.contextmanager
def graceful(*, message: bool = True) -> Iterator[Graceful]:
    """First Ctrl-C = "stop now and return what is proven"; the second one aborts.

    A no-op (besides the yielded record) outside the main thread, when SIGINT is ignored
    (a background job) or when already active.
    """
    global _active
    seen = Graceful()
    if _active or threading.current_thread() is not threading.main_thread():
        yield seen
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous is signal.SIG_IGN:
        yield seen
        return

    def on_sigint(signum: int, frame: Any) -> None:
        if _requested.is_set():
            signal.signal(signal.SIGINT, previous)
            raise KeyboardInterrupt
        _requested.set()
        seen.interrupted = True
        _stop_all()
        if message:
            print(
                "\n[rescon] Ctrl-C: stopping with what is proven so far "
                "(press Ctrl-C again to abort)",
                file=sys.stderr,
                flush=True,
            )

    _requested.clear()
    signal.signal(signal.SIGINT, on_sigint)
    _active = True
    try:
        yield seen
    finally:
        _active = False
        signal.signal(signal.SIGINT, previous)
        _requested.clear()
