"""Ctrl-C during long solves (rescon._interrupt): the first one stops the running solver and
returns what is proven, the second aborts; without ``graceful`` Ctrl-C raises at once.

SIGINT is sent to this process from helper threads (Python runs the handler in the main
thread, as for a real Ctrl-C); each test installs the default handler first, so it also
works where the test runner was started with SIGINT ignored. The generous time limits are
only a safety net against a regression hanging the suite: the assertions are on what the
results say (an "interrupted" note, unproven bounds), never on elapsed time.
"""

from __future__ import annotations

import os
import signal
import threading
import time

import networkx as nx
import pytest

from rescon import _interrupt
from rescon.network import as_network
from rescon.robustness import cpsat
from rescon.robustness.api import verify_certificate

pytest.importorskip("ortools")


@pytest.fixture(autouse=True)
def default_sigint():
    """Python's own SIGINT handler for the test, whatever the runner inherited."""
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


def ctrl_c() -> None:
    os.kill(os.getpid(), signal.SIGINT)


def ctrl_c_once_active(delay: float = 0.5) -> threading.Thread:
    """Send SIGINT ``delay`` s after :func:`graceful` became active (in a daemon thread)."""

    def fire() -> None:
        while not _interrupt._active:
            time.sleep(0.01)
        time.sleep(delay)
        ctrl_c()

    th = threading.Thread(target=fire, daemon=True)
    th.start()
    return th


def hard_model():
    """Maximum independent set of a random 10-regular graph on 200 nodes: solutions come
    at once, a proof of optimality does not."""
    from ortools.sat.python import cp_model

    g = nx.random_regular_graph(10, 200, seed=3)
    m = cp_model.CpModel()
    x = [m.new_bool_var(f"x{i}") for i in g]
    for u, v in g.edges:
        m.add_bool_or([x[u].Not(), x[v].Not()])
    m.maximize(sum(x))
    return cp_model, m


def ctrl_c_on_first_solution(cp_model):
    """A solution callback (run in the solver's thread) pressing Ctrl-C once."""

    class Callback(cp_model.CpSolverSolutionCallback):
        def __init__(self) -> None:
            super().__init__()
            self.sent = False

        def on_solution_callback(self) -> None:
            if not self.sent:
                self.sent = True
                ctrl_c()

    return Callback()


def counting_solver(cp_model, time_limit: float):
    """A CpSolver whose stop_search calls are counted (and passed on)."""
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = time_limit
    solver.parameters.num_workers = 1
    real = solver.stop_search
    solver.stops = 0

    def stop() -> None:
        solver.stops += 1
        real()

    solver.stop_search = stop
    return solver


def solve_with_ctrl_c_on_first_solution(solver, model, cp_model):
    return _interrupt.solve_cpsat(solver, model, ctrl_c_on_first_solution(cp_model))


def test_run_returns_the_value_and_reraises_errors():
    assert _interrupt.run(lambda: 41 + 1) == 42

    def boom():
        raise ValueError("from the worker")

    with pytest.raises(ValueError, match="from the worker"):
        _interrupt.run(boom)
    out = []
    th = threading.Thread(target=lambda: out.append(_interrupt.run(lambda: "inline")))
    th.start()
    th.join()
    assert out == ["inline"]


def test_graceful_ctrl_c_stops_the_running_cpsat_search():
    cp_model, model = hard_model()
    solver = counting_solver(cp_model, 120.0)
    with _interrupt.graceful(message=False) as seen:
        status = solve_with_ctrl_c_on_first_solution(solver, model, cp_model)
        assert _interrupt.requested()
    assert seen.interrupted and solver.stops >= 1
    assert status == cp_model.FEASIBLE  # stopped with a solution, optimality not proven
    assert not _interrupt.requested()  # cleared on the way out
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_plain_ctrl_c_stops_cpsat_and_raises():
    cp_model, model = hard_model()
    solver = counting_solver(cp_model, 120.0)
    with pytest.raises(KeyboardInterrupt):
        solve_with_ctrl_c_on_first_solution(solver, model, cp_model)
    assert solver.stops >= 1


def test_plain_ctrl_c_returns_only_once_the_stopped_call_has_ended():
    """A KeyboardInterrupt inside Thread.join() makes CPython mark the running thread as
    stopped, so the join after stop() returned at once: the caller went on (and the
    interpreter exited) under a CP-SAT search still running, which ended the process
    with SIGABRT. run() now waits for the call itself to end."""
    release, finished = threading.Event(), threading.Event()

    def fn() -> int:
        release.wait()
        time.sleep(0.3)  # a stopped search takes a moment to unwind
        finished.set()
        return 1

    threading.Timer(0.3, ctrl_c).start()
    with pytest.raises(KeyboardInterrupt):
        _interrupt.run(fn, release.set)
    assert finished.is_set()


def test_second_ctrl_c_aborts():
    with pytest.raises(KeyboardInterrupt), _interrupt.graceful(message=False) as seen:
        ctrl_c()
        time.sleep(0.05)  # the handler runs between bytecodes
        assert seen.interrupted and _interrupt.requested()
        ctrl_c()
        time.sleep(5)  # pragma: no cover - the second Ctrl-C raises first
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_unstoppable_call_is_abandoned_with_its_out_of_time_answer():
    release = threading.Event()
    try:
        with _interrupt.graceful(message=False):
            ctrl_c_once_active(0.2)
            got = _interrupt.run(lambda: release.wait(120) and "late", abandon=lambda: "gave up")
    finally:
        release.set()
    assert got == "gave up"


def test_a_solve_started_after_ctrl_c_returns_unfinished():
    """A solve started after Ctrl-C (no time limit of its own, on a model whose optimum is
    out of reach) returns at once, unproven, instead of running unbounded."""
    cp_model, model = hard_model()
    solver = cp_model.CpSolver()
    with _interrupt.graceful(message=False) as seen:
        ctrl_c()
        time.sleep(0.05)  # the handler runs between bytecodes
        status = _interrupt.solve_cpsat(solver, model)
    assert seen.interrupted
    assert status in (cp_model.FEASIBLE, cp_model.UNKNOWN)


def test_ctrl_c_during_a_report_returns_proven_bounds():
    G = nx.random_regular_graph(10, 200, seed=1)
    net = as_network(G)
    with _interrupt.graceful(message=False) as seen:
        ctrl_c_once_active(1.0)
        rep = cpsat.report(net, time_limit=300)
    assert seen.interrupted
    figs = rep.figures()
    assert not all(f.proven for f in figs.values())
    assert any(_interrupt.INTERRUPTED in note for note in rep.notes)
    assert not any("time limit" in note for note in rep.notes)
    r = rep.classic_r
    assert 0 <= r.lower <= (r.upper if r.upper is not None else r.lower)
    if r.upper is not None and r.certificate is not None:
        assert verify_certificate(G, r.certificate, "classic_r", r.upper + 1, 1)


def test_cli_ctrl_c_prints_the_bounds_and_says_why(tmp_path, capsys):
    from rescon.cli.main import main
    from rescon.io import write_graph

    path = tmp_path / "g200.graphml"
    write_graph(nx.random_regular_graph(10, 200, seed=1), path)
    ctrl_c_once_active(1.0)
    code = main(["robustness", str(path), "--time-limit", "300"])
    out, err = capsys.readouterr()
    assert code == 0
    assert "not proven" in out and "interrupted (Ctrl-C)" in out
    assert "Ctrl-C: stopping" in err
    ctrl_c_once_active(1.0)
    code = main(
        ["robustness", str(path), "--check", "r", "--r", "5", "--classic", "--time-limit", "300"]
    )
    out, _ = capsys.readouterr()
    assert code == 3
    assert out.startswith("undecided: Ctrl-C stopped the search")


def test_cli_tells_a_terminal_user_how_to_stop_an_unlimited_solve(tmp_path, capsys, monkeypatch):
    import sys

    from rescon.cli.main import main
    from rescon.io import write_graph

    path = tmp_path / "g40.graphml"
    write_graph(nx.random_regular_graph(6, 40, seed=3), path)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["robustness", str(path)]) == 0
    assert "no --time-limit: Ctrl-C stops" in capsys.readouterr().err
    assert main(["robustness", str(path), "--time-limit", "60"]) == 0
    assert "no --time-limit" not in capsys.readouterr().err
