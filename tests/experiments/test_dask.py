"""Sweeps on a Dask distributed cluster: same rows as a local run; a dead address fails fast."""

from __future__ import annotations

import socket
import sqlite3
import sys
import textwrap

import pytest

from rescon.errors import ResconError
from rescon.experiments.config import parse_config
from rescon.experiments.sweep import SchedulerError, run_sweep

CONFIG = textwrap.dedent("""\
    seed: 3
    seeds: 2
    graphs:
      - family: random_geometric
        n: 9
        avg_degree: [3, 5]
      - family: knn_ring
        n: 8
        k: 4
    colors: [1, 3]
    strategies: [random, proper]
    F: [2]
    attacks: [worst_case, "split:high=5,low=-5"]
    algorithms: [wmsr, rcpc]
    simulation: {steps: 150}
    """)


TINY = """\
graphs:
  - {family: k_circulant, n: 6, k: 2}
attacks: ["constant:value=9"]
simulation: {steps: 20}
"""


def test_dask_local_cluster_equals_local_run(tmp_path, task_rows):
    """The same sweep on a dask.distributed LocalCluster (two worker processes started
    here) stores exactly the rows of an in-process run, computed by both workers."""
    from dask.distributed import LocalCluster

    cfg = parse_config(CONFIG, source="dask.yaml")
    local = tmp_path / "local.sqlite"
    run_sweep(cfg, local, workers=0, progress=False)
    remote = tmp_path / "dask.sqlite"
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        summary = run_sweep(cfg, remote, scheduler=cluster.scheduler_address, progress=False)
    assert summary.ran == summary.total == len(cfg.tasks())
    assert task_rows(remote) == task_rows(local)
    con = sqlite3.connect(remote)
    workers = {w for (w,) in con.execute("SELECT DISTINCT worker FROM tasks")}
    con.close()
    assert len(workers) == 2  # really ran in the two worker processes
    assert all(not w.endswith(f":{__import__('os').getpid()}") for w in workers)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("scheme", ["tcp", "tls", "ws"])
def test_unreachable_scheduler_fails_fast_and_touches_nothing(tmp_path, scheme):
    """A scheduler address nobody listens on fails with a message naming it, before any
    database is created: refused by rescon's own TCP probe at once (for every transport
    over TCP), not after Dask's connection retries."""
    cfg = parse_config(CONFIG, source="dask.yaml")
    db = tmp_path / "never.sqlite"
    address = f"{scheme}://127.0.0.1:{_free_port()}"
    with pytest.raises(
        SchedulerError, match=f"{address}: cannot reach the Dask scheduler \\(Connection refused"
    ):
        run_sweep(cfg, db, scheduler=address, progress=False)
    assert not db.exists()


@pytest.mark.parametrize("timeout", [0.0, -1.0, float("nan"), float("inf")])
def test_scheduler_timeout_must_be_finite_and_positive(timeout):
    """A timeout that sockets cannot take is refused before any connection."""
    cfg = parse_config(CONFIG, source="dask.yaml")
    with pytest.raises(ResconError, match="scheduler_timeout must be a finite number"):
        run_sweep(
            cfg,
            "unused.sqlite",
            scheduler="tcp://127.0.0.1:1",
            scheduler_timeout=timeout,
            progress=False,
        )


def test_malformed_scheduler_address_is_refused():
    """An address without a protocol is refused at once with the expected form."""
    cfg = parse_config(CONFIG, source="dask.yaml")
    with pytest.raises(SchedulerError, match="tcp://HOST:PORT"):
        run_sweep(cfg, "unused.sqlite", scheduler="localhost:8786", progress=False)


def test_core_does_not_import_dask():
    """Planning and running a local sweep never imports dask (only --scheduler does)."""
    import subprocess

    code = (
        "import sys, tempfile, pathlib\n"
        "from rescon.experiments.config import parse_config\n"
        "from rescon.experiments.sweep import run_sweep\n"
        f"cfg = parse_config({TINY!r})\n"
        "d = pathlib.Path(tempfile.mkdtemp()) / 'x.sqlite'\n"
        "run_sweep(cfg, d, workers=0, progress=False)\n"
        "assert not [m for m in sys.modules if m.split('.')[0] in ('dask', 'distributed')]\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


@pytest.mark.parametrize("reply", [b"HTTP/1.0 200 OK\r\n\r\nhello", b""], ids=["web", "silent"])
def test_a_service_that_is_not_dask_is_one_line(tmp_path, reply):
    """A --scheduler address where some other TCP service answers (one that replies like
    a web server, or one that stays silent until spoken to, on which the client hung past
    --scheduler-timeout) fails with the one-line "no Dask scheduler answered" error, without
    the traceback that the half-started client's cleanup printed under it ("Exception
    ignored in ... Client.__del__"), and without creating the database."""
    import os
    import subprocess
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    port = server.getsockname()[1]

    def answer() -> None:
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            with conn:
                if reply:
                    conn.sendall(reply)
                else:
                    # silent until the client speaks, as a web server (or the scheduler's
                    # dashboard) is: distributed.Client waited for ever, whatever its
                    # timeout
                    conn.recv(1)

    threading.Thread(target=answer, daemon=True).start()
    (tmp_path / "c.yaml").write_text(TINY)
    db = tmp_path / "never.sqlite"
    argv = ["sweep", str(tmp_path / "c.yaml"), "--db", str(db)]
    argv += ["--scheduler", f"tcp://127.0.0.1:{port}", "--scheduler-timeout", "1"]
    try:
        out = subprocess.run(
            [sys.executable, "-m", "rescon", *argv],
            capture_output=True,
            text=True,
            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
            timeout=300,
        )
    finally:
        server.close()
    assert out.returncode == 2
    assert "no Dask scheduler answered" in out.stderr
    assert "Traceback" not in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert not db.exists()


def test_an_empty_scheduler_address_is_refused(tmp_path):
    """--scheduler "" ran locally with exit 0, as if no scheduler had been given."""
    cfg = parse_config(CONFIG, source="dask.yaml")
    db = tmp_path / "never.sqlite"
    with pytest.raises(SchedulerError, match="tcp://HOST:PORT"):
        run_sweep(cfg, db, scheduler="", progress=False)
    assert not db.exists()
