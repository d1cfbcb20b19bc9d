"""A sweep killed with SIGKILL mid-run loses nothing it had finished, and --resume completes
it with exactly one row per task and the values of an uninterrupted run."""

from __future__ import annotations

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

from rescon.experiments.config import load_config
from rescon.experiments.sweep import run_sweep

CONFIG = textwrap.dedent("""\
    seed: 5
    seeds: 25
    graphs:
      - family: erdos_renyi
        n: 8
        avg_degree: [3, 5]
    colors: [1, 2]
    strategies: [random]
    F: [1, 2]
    attacks: ["constant:value=50"]
    algorithms: [wmsr, rcpc]
    simulation: {steps: 300}
    """)


def _count(path: Path) -> int:
    if not path.exists():
        return 0
    try:
        con = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True, timeout=1)
        try:
            return con.execute("SELECT COUNT(*) FROM tasks").fetchone()[0]
        finally:
            con.close()
    except sqlite3.Error:
        return 0  # the file is being renamed into place


def _sweep_cmd(cfg: Path, db: Path, *extra: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "rescon",
        "sweep",
        str(cfg),
        "--db",
        str(db),
        "--workers",
        "1",
        "--no-progress",
        *extra,
    ]


def test_sigkill_then_resume_equals_uninterrupted_run(tmp_path, task_rows):
    """SIGKILL the sweep process once rows exist; its worker processes leave with it, the
    rows written survive, --resume runs only the rest, and the final table equals an
    uninterrupted (in-process) run."""
    import psutil

    cfg = tmp_path / "kill.yaml"
    cfg.write_text(CONFIG)
    total = len(load_config(cfg).tasks())
    db = tmp_path / "kill.sqlite"
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    proc = subprocess.Popen(
        _sweep_cmd(cfg, db),
        env=env,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        while proc.poll() is None and _count(db) < 8:
            time.sleep(0.01)
        children = psutil.Process(proc.pid).children(recursive=True)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        # the workers watch their parent (once a second): a generous wait, not a benchmark
        _, alive = psutil.wait_procs(children, timeout=60)
        assert not alive, f"orphaned after SIGKILL: {[c.pid for c in alive]}"
    finally:
        # the worker process of the killed sweep is in its session; end it as well
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == -signal.SIGKILL
    survived = _count(db)
    assert 8 <= survived < total

    resumed = subprocess.run(
        _sweep_cmd(cfg, db, "--resume", "--json"), env=env, capture_output=True, text=True
    )
    assert resumed.returncode == 0, resumed.stderr
    assert f'"already_done": {survived}' in resumed.stdout
    assert f'"ran": {total - survived}' in resumed.stdout

    con = sqlite3.connect(db)
    n, distinct = con.execute("SELECT COUNT(*), COUNT(DISTINCT task_key) FROM tasks").fetchone()
    con.close()
    assert n == distinct == total

    reference = tmp_path / "reference.sqlite"
    run_sweep(cfg, reference, workers=0, progress=False)
    assert task_rows(db) == task_rows(reference)


def test_stopping_the_workers_ends_a_long_task():
    """Ctrl-C reaching only the sweep process left shutdown(wait=True) waiting for a
    worker busy in a long task: the sweep hung after "interrupted". _stop_workers
    terminates the worker, so the task ends unfinished (it is run again on --resume)."""
    import concurrent.futures as cf
    import multiprocessing as mp

    import pytest

    from rescon.experiments.sweep import _stop_workers

    ex = cf.ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn"))
    fut = ex.submit(time.sleep, 600)
    while not fut.running():
        time.sleep(0.05)
    time.sleep(0.5)  # the worker process is in the task
    _stop_workers(ex)
    ex.shutdown(wait=True, cancel_futures=True)
    with pytest.raises(cf.process.BrokenProcessPool):
        fut.result()
