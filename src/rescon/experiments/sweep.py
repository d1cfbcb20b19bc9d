"""Run a sweep: plan the tasks of a config, run the missing ones, store each as it finishes.

Work goes through a :class:`concurrent.futures.Executor`:

* ``workers=N`` (default: the number of CPUs): a local :class:`ProcessPoolExecutor` with
  ``N`` spawned worker processes, each limited to one numba thread;
* ``workers=0``: everything in this process (for debugging and small sweeps);
* ``scheduler="tcp://HOST:PORT"``: a Dask distributed cluster through
  ``dask.distributed.Client(address).get_executor()``; Dask is imported only then.

Every task's seeds derive from the root seed and the task's parameters
(:func:`rescon.experiments.tasks.derive_seed`), so the rows are the same whichever executor
runs them and in whatever order. One executor job = the tasks of one colored graph
(:func:`plan_jobs`: they share the graph, the coloring and its robustness figures, which
are computed once); the job's rows are written in one transaction when it finishes, so a
sweep killed at any point loses at most the tasks of the colored graphs being worked on
(``--resume`` computes them again).

Complexity: the sweep itself is linear in the number of tasks; the work per task is that of
the robustness report (exponential in ``n`` for the exact engine, see
:mod:`rescon.robustness`) plus ``steps`` rounds of the simulator.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import os
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rescon.errors import ResconError
from rescon.experiments.config import SweepConfig, Task, load_config
from rescon.experiments.db import ResultsDB

__all__ = [
    "SchedulerError",
    "SweepSummary",
    "default_db_path",
    "plan_jobs",
    "run_sweep",
]

#: Seconds to wait for a Dask scheduler before giving up.
SCHEDULER_TIMEOUT = 5.0


class SchedulerError(ResconError, ConnectionError):
    """The Dask scheduler cannot be reached (or the address is malformed)."""


@dataclass(frozen=True)
class SweepSummary:
    """What a call to :func:`run_sweep` did."""

    db: Path
    total: int
    already_done: int
    ran: int
    errors: int
    seconds: float
    created: bool
    replaced: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON form (``rescon sweep --json``)."""
        return {
            "db": str(self.db),
            "total": self.total,
            "already_done": self.already_done,
            "ran": self.ran,
            "errors": self.errors,
            "seconds": round(self.seconds, 3),
            "created": self.created,
            "replaced": self.replaced,
        }


def default_db_path(config_path: str | Path) -> Path:
    """``<config stem>.sqlite`` next to the config file."""
    p = Path(config_path)
    return p.with_name(p.stem + ".sqlite")


def plan_jobs(config: SweepConfig, tasks: list[Task]) -> list[dict[str, Any]]:
    """Group ``tasks`` by colored graph into executor jobs (plain dicts, cheap to pickle)."""
    jobs: dict[str, dict[str, Any]] = {}
    for t in tasks:
        ck = t.coloring_key
        job = jobs.get(ck)
        if job is None:
            job = jobs[ck] = {
                "root_seed": config.seed,
                "graph": t.graph_part(),
                "graph_key": t.graph_key,
                "tasks": [],
                "robustness": dict(config.robustness),
                "simulation": dict(config.simulation),
                "design": dict(config.design),
            }
        job["tasks"].append(
            {
                "task_key": t.key,
                "coloring_key": ck,
                "simulation_key": t.simulation_key,
                "colors": t.colors,
                "strategy": t.strategy,
                "F": t.F,
                "attack": t.attack,
                "algorithm": t.algorithm,
            }
        )
    return list(jobs.values())


# ------------------------------------------------------------------------------ executors
class _InlineExecutor(cf.Executor):
    """Runs each job in the calling process at submit time."""

    def submit(self, fn, /, *args, **kwargs):
        fut: cf.Future = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            fut.set_exception(exc)
        return fut


def _init_worker(parent: int) -> None:
    os.environ["NUMBA_NUM_THREADS"] = "1"
    # A worker busy in a long task never reads its (closed) queue, so it would outlive a
    # sweep killed with SIGKILL: watch the parent and leave with it.
    import threading

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="rescon-parent-watch", daemon=True).start()


def _local_executor(workers: int) -> tuple[cf.Executor, int]:
    if workers == 0:
        return _InlineExecutor(), 1
    import multiprocessing as mp

    # spawn, not fork: fresh interpreters (numba reads NUMBA_NUM_THREADS at import), and no
    # inherited sqlite connection or tqdm thread
    ctx = mp.get_context("spawn")
    return cf.ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=_init_worker, initargs=(os.getpid(),)
    ), workers


def connect_scheduler(address: str, *, timeout: float = SCHEDULER_TIMEOUT):
    """A ``dask.distributed.Client`` on ``address``, or :class:`SchedulerError` quickly."""
    if "://" not in address or not address.split("://", 1)[1]:
        raise SchedulerError(f"--scheduler {address!r}: expected an address like tcp://HOST:PORT")
    if not 0 < timeout < float("inf"):
        raise ResconError(
            f"scheduler_timeout must be a finite number of seconds > 0, got {timeout}"
        )
    scheme, _, rest = address.partition("://")
    if scheme in ("tcp", "tls", "ws", "wss"):  # Dask's transports over TCP
        _probe_tcp(address, rest, timeout, handshake=scheme == "tcp")
    from rescon.errors import require

    distributed = require("distributed", "sweep")
    try:
        return distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        failure = SchedulerError(
            f"--scheduler {address}: cannot reach the Dask scheduler within {timeout:g} s "
            f"({type(exc).__name__}: {exc}); is `dask scheduler` running there?"
        )
    except Exception as exc:  # something answered, but not a Dask scheduler
        failure = SchedulerError(
            f"--scheduler {address}: no Dask scheduler answered there "
            f"({type(exc).__name__}: {str(exc)[:200]})"
        )
    # the half-built Client lives on in the dropped traceback's frames; its __del__ fails
    # to close a connection that never opened and would print a traceback under the
    # one-line error, so collect it now with that noise silenced
    _collect_quietly()
    raise failure from None


def _collect_quietly() -> None:
    import gc

    hook = sys.unraisablehook
    sys.unraisablehook = lambda _unraisable: None
    try:
        gc.collect()
    finally:
        sys.unraisablehook = hook


#: a Dask handshake is a small message; a first 8-byte length above this is some other
#: protocol's text read as a number ("HTTP/1.0" is 3.5e18 bytes)
_HANDSHAKE_MAX_BYTES = 1 << 20


def _probe_tcp(address: str, hostport: str, timeout: float, *, handshake: bool) -> None:
    """Fail in milliseconds on a refused connection (Dask would retry until its timeout).

    With ``handshake`` (plain tcp://), also wait up to ``timeout`` for the first bytes a
    Dask scheduler sends as soon as it accepts (its handshake, an 8-byte length first): a
    service that stays silent (a web server, the scheduler's own dashboard port) kept
    ``distributed.Client`` waiting for ever, whatever its timeout."""
    import socket
    import struct

    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit():
        raise SchedulerError(f"--scheduler {address!r}: expected an address like tcp://HOST:PORT")
    host = host.strip("[]") or "127.0.0.1"
    try:
        with socket.create_connection((host, int(port)), timeout=timeout) as sock:
            if not handshake:
                return
            head = b""
            try:
                while len(head) < 8:
                    more = sock.recv(8 - len(head))
                    if not more:
                        break
                    head += more
            except TimeoutError:
                pass
    except OSError as exc:
        reason = "timed out" if isinstance(exc, TimeoutError) else (exc.strerror or str(exc))
        raise SchedulerError(
            f"--scheduler {address}: cannot reach the Dask scheduler ({reason}); "
            "is `dask scheduler` running there?"
        ) from None
    if len(head) < 8 or not 0 < struct.unpack("<Q", head)[0] <= _HANDSHAKE_MAX_BYTES:
        said = "nothing" if not head else repr(head)
        raise SchedulerError(
            f"--scheduler {address}: no Dask scheduler answered there (the service sent "
            f"{said} within {timeout:g} s, where a scheduler greets at once; the dashboard "
            "port, or another service?)"
        )


# ------------------------------------------------------------------------------ the run
def run_sweep(
    config: SweepConfig | str | Path,
    db: str | Path | None = None,
    *,
    resume: bool = False,
    force_new: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    executor: cf.Executor | None = None,
    scheduler_timeout: float = SCHEDULER_TIMEOUT,
    retry_errors: bool = False,
    progress: bool = True,
    log: Callable[[str], None] | None = None,
) -> SweepSummary:
    """Run the tasks of ``config`` that ``db`` does not hold yet.

    Parameters
    ----------
    config : SweepConfig or path
        The sweep (a path is read with :func:`~rescon.experiments.config.load_config`).
    db : path, optional
        The results database; default ``<config stem>.sqlite`` next to the config.
    resume : bool
        Continue a database of the same config (run only the missing tasks).
    force_new : bool
        Replace an existing rescon database (same or other config). Files that are not
        rescon databases are never replaced.
    workers : int, optional
        Local worker processes (default ``os.cpu_count()``; 0 = in this process).
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a Dask scheduler; fails within :data:`SCHEDULER_TIMEOUT`
        seconds (``scheduler_timeout``) if unreachable.
    executor : concurrent.futures.Executor, optional
        Use this executor instead (not shut down here).
    retry_errors : bool
        With ``resume``, run again the tasks whose row holds an error.
    progress : bool
        Show a tqdm progress bar (counts and ETA) on stderr.
    log : callable, optional
        Receives one-line notices (default: print to stderr).

    Returns
    -------
    SweepSummary

    Raises
    ------
    DatabaseError, GraphInputError, SchedulerError
    """
    if log is None:

        def log(msg: str) -> None:
            print(msg, file=sys.stderr)

    t0 = time.perf_counter()
    if not isinstance(config, SweepConfig):
        src = Path(config)
        config = load_config(src)
        db_path = Path(db) if db is not None else default_db_path(src)
    else:
        if db is None:
            if config.source.startswith("<"):
                raise ResconError("run_sweep: give db= when the config has no file")
            db_path = default_db_path(config.source)
        else:
            db_path = Path(db)
    if workers is not None and workers < 0:
        raise ResconError(f"--workers must be >= 0, got {workers}")
    tasks = config.tasks()

    from rescon import __version__

    # connect before touching the database, so a bad address changes nothing
    client = (
        connect_scheduler(scheduler, timeout=scheduler_timeout)
        # "" is no address (it ran locally, as if no --scheduler had been given)
        if scheduler is not None and executor is None
        else None
    )
    try:
        meta = {
            "config": _json(config.to_dict()),
            "config_source": str(config.source),
            "rescon_version": __version__,
            "n_tasks": str(len(tasks)),
            "name": config.name or "",
        }
        with ResultsDB.open_for_sweep(
            db_path, config_hash=config.hash, meta=meta, resume=resume, force_new=force_new
        ) as rdb:
            if rdb.replaced:
                log(f"rescon sweep: --force-new: replaced the existing database {db_path}")
            if not rdb.created and rdb.meta.get("rescon_version") != __version__:
                log(
                    f"rescon sweep: note: {db_path} was started by rescon "
                    f"{rdb.meta.get('rescon_version')}, resuming with {__version__}"
                )
            if retry_errors:
                n_err = rdb.delete_errors()
                if n_err:
                    log(f"rescon sweep: retrying {n_err} failed task(s)")
            done = rdb.done_keys()
            missing = [t for t in tasks if t.key not in done]
            already = len(tasks) - len(missing)
            jobs = plan_jobs(config, missing)
            ran = errors = 0
            if jobs:
                own = executor is None
                if client is not None:
                    ex = client.get_executor()
                    window = max(2, 2 * sum(client.nthreads().values()))
                elif executor is not None:
                    ex, window = executor, 2 * (workers or os.cpu_count() or 1)
                else:
                    n_workers = (os.cpu_count() or 1) if workers is None else workers
                    n_workers = min(n_workers, len(jobs)) if n_workers else 0
                    ex, window = _local_executor(n_workers)
                    window *= 2
                finished = False
                try:
                    bar = _progress(len(tasks), already, enabled=progress)
                    try:
                        for rows in _run_jobs(ex, jobs, window):
                            rdb.write_rows(rows)
                            ran += len(rows)
                            errors += sum(1 for r in rows if r.get("error"))
                            bar.update(len(rows))
                            if errors:
                                bar.set_postfix(errors=errors)
                    finally:
                        bar.close()
                    finished = True
                finally:
                    if own and client is None:
                        if not finished:
                            # Ctrl-C (or a failure) in this process only: a worker busy in
                            # a long task would hold shutdown(wait=True) until it ends, so
                            # the sweep hung after "interrupted"; its row is lost either
                            # way (--resume runs it again)
                            _stop_workers(ex)
                        ex.shutdown(wait=finished, cancel_futures=True)
            total_errors = rdb.con.execute(
                "SELECT COUNT(*) FROM tasks WHERE error IS NOT NULL"
            ).fetchone()[0]
            return SweepSummary(
                db=db_path,
                total=len(tasks),
                already_done=already,
                ran=ran,
                errors=int(total_errors),
                seconds=time.perf_counter() - t0,
                created=rdb.created,
                replaced=rdb.replaced,
            )
    finally:
        if client is not None:
            client.close()


def _stop_workers(ex: cf.Executor) -> None:
    """Terminate the processes of a ProcessPoolExecutor (Python 3.14 has
    ``terminate_workers``; before it, only the private process table names them)."""
    if not isinstance(ex, cf.ProcessPoolExecutor):
        return
    stop = getattr(ex, "terminate_workers", None)
    if stop is not None:
        stop()
        return
    for proc in list((getattr(ex, "_processes", None) or {}).values()):
        with contextlib.suppress(Exception):
            proc.terminate()


def _run_jobs(
    ex: cf.Executor, jobs: list[dict[str, Any]], window: int
) -> Iterator[list[dict[str, Any]]]:
    """Yield each job's rows as it finishes, keeping at most ``window`` jobs in flight."""
    from rescon.experiments.tasks import run_job

    queue = iter(jobs)
    pending: set[cf.Future] = set()

    def fill() -> None:
        while len(pending) < window:
            job = next(queue, None)
            if job is None:
                return
            pending.add(ex.submit(run_job, job))

    fill()
    try:
        while pending:
            finished, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
            for fut in finished:
                pending.discard(fut)
                try:
                    rows = fut.result()
                except Exception as exc:
                    raise ResconError(
                        f"a worker failed ({type(exc).__name__}: {exc}); every finished task "
                        "is saved, rerun with --resume to continue"
                    ) from exc
                yield rows
            fill()
    finally:
        for fut in pending:
            fut.cancel()


def _progress(total: int, initial: int, *, enabled: bool):
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm ships with the sweep extra
        enabled = False
    if not enabled:
        return _NoBar()
    return tqdm(
        total=total,
        initial=initial,
        unit="task",
        file=sys.stderr,
        dynamic_ncols=True,
        smoothing=0.1,
        desc="sweep",
    )


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def set_postfix(self, **kw: Any) -> None:
        pass

    def close(self) -> None:
        pass


def _json(obj: Mapping[str, Any]) -> str:
    import json

    return json.dumps(obj, sort_keys=True)
