"""``method="auto"`` with a time limit on dense graphs within the exact engine's reach.

The exact engine cannot be cut short, so where its estimated seconds
(:func:`rescon.robustness.exact.estimated_seconds`) exceed the limit, "auto" takes an
integer program (HiGHS for classic questions, CP-SAT for colored ones and reports), and a
report lets the exact classic passes finish what CP-SAT leaves open when one fits.
The behavioural tests shrink the auto limit and inflate the estimate (monkeypatch), so that
small graphs take that path; their answers are compared with the exact engine's (which
test_exact_vs_brute.py checks against brute force).
"""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest

from rescon.network import as_network
from rescon.robustness import api, exact

pytest.importorskip("highspy")
pytest.importorskip("ortools")

WORKS = ("classic_r", "classic_rs", "colored_r", "colored_rs", "mono")

# the estimate is a pure function of the graph and the question (nothing is timed here)
estimate = exact.estimated_seconds


def _dense(n: int, colors: int, seed: int) -> nx.Graph:
    G = nx.gnp_random_graph(n, 0.8, seed=seed)
    rng = np.random.default_rng(seed)
    nx.set_node_attributes(G, {v: int(rng.integers(colors)) for v in G}, "color")
    return G


def test_the_estimate_orders_the_work_as_the_passes_do():
    """Classic passes cost a fraction of colored ones, a colored (r, s) pass grows with the
    colors, a report is the dearest, and every estimate halves with each node fewer."""
    net6 = as_network(_dense(28, 6, 1))
    net3 = as_network(_dense(28, 3, 1))
    est = {w: estimate(net6, w) for w in (*WORKS, "report")}
    assert est["classic_r"] < est["colored_r"] == est["mono"] < est["report"]
    assert est["classic_rs"] < est["colored_rs"]
    assert estimate(net3, "colored_rs") < est["colored_rs"]
    assert estimate(net6, "classic_F_total") < estimate(net6, "colored_F_total")
    smaller = as_network(_dense(27, 6, 1))
    assert estimate(smaller, "report") == pytest.approx(est["report"] / 2)
    with pytest.raises(ValueError, match="unknown exact work"):
        estimate(net6, "colored_s")


def _solver(work: str) -> str:
    return "milp" if work.startswith("classic") else "cpsat"


def test_auto_takes_an_integer_program_where_the_exact_engine_would_overrun_the_limit():
    """On a dense graph of AUTO_EXACT_MAX_NODES + 1 nodes "auto" stays exact without a limit
    or with one the estimate fits, and takes HiGHS (classic) or CP-SAT (colored, reports)
    for a shorter one, question by question: a limit between the classic and the colored
    estimates keeps the classic checks exact."""
    net = as_network(_dense(api.AUTO_EXACT_MAX_NODES + 1, 6, 2))
    assert api.is_dense(net)
    for work in (*WORKS, "report"):
        est = estimate(net, work)
        assert api.resolve_method("auto", net, work=work) == "exact"
        assert api.resolve_method("auto", net, time_limit=est, work=work) == "exact"
        assert api.resolve_method("auto", net, time_limit=est / 2, work=work) == _solver(work)
    mid = (estimate(net, "classic_r") + estimate(net, "mono")) / 2
    assert api.resolve_method("auto", net, time_limit=mid, work="classic_r") == "exact"
    assert api.resolve_method("auto", net, time_limit=mid, work="mono") == "cpsat"
    # the default work is the report, the dearest
    assert api.resolve_method("auto", net, time_limit=mid) == "cpsat"
    # only "auto" is steered; a sparse graph keeps CP-SAT, a small one the exact engine
    assert api.resolve_method("exact", net, time_limit=0.0) == "exact"
    assert api.resolve_method("auto", as_network(nx.cycle_graph(net.n)), time_limit=0.0) == "cpsat"
    assert api.resolve_method("auto", as_network(_dense(12, 6, 2)), time_limit=0.0) == "exact"


@pytest.fixture
def small_auto(monkeypatch):
    """Graphs past 10 nodes count as past the auto limit, and exact passes as very slow."""
    monkeypatch.setattr(api, "AUTO_EXACT_MAX_NODES", 10)
    slow = {"key": 1e12, "colored_key": 1e12, "sum": 1e12}
    monkeypatch.setattr(exact, "PASS_SECONDS_AT_30", slow)
    return monkeypatch


@pytest.mark.parametrize("seed", [3, 4])
def test_checks_and_figures_taken_to_a_solver_agree_with_the_exact_engine(small_auto, seed):
    """Steered to an integer program by the time limit, every check and figure says what
    the exact engine says (14 nodes, 5 colors: decided well within 30 s)."""
    G = _dense(14, 5, seed)
    for notion, r, s in [
        ("classic_r", 4, None),
        ("classic_r", 8, None),
        ("classic_rs", 5, 3),
        ("colored_r", 6, None),
        ("colored_rs", 6, 6),
        ("mono", None, None),
    ]:
        res = api.is_robust(G, notion, r, s, time_limit=30)
        ref = api.is_robust(G, notion, r, s, method="exact")
        assert res.method == _solver(notion), notion
        assert res.holds == ref.holds, (notion, r, s)
        if res.certificate is not None:
            assert api.verify_certificate(G, res.certificate, notion, r, s)
    for name in ("classic_r", "colored_r", "classic_F_total", "colored_F_total", "classic_s"):
        fig = api.robustness_figure(G, name, time_limit=30)
        ref = api.robustness_figure(G, name, method="exact")
        assert (fig.value, fig.proven) == (ref.value, ref.proven), name


def test_a_report_taken_to_cpsat_has_the_exact_classic_passes_finish_it(small_auto):
    """With no time for CP-SAT (share 0) and classic passes estimated cheap, colored ones
    dear, the report's classic figures come from the exact engine, equal to its own report,
    while the colored ones stay proven bounds around the exact values ("cpsat+exact")."""
    small_auto.setattr(api, "RESCUE_SHARE", 0.0)
    small_auto.setattr(exact, "PASS_SECONDS_AT_30", {"key": 0.0, "colored_key": 1e12, "sum": 0.0})
    G = _dense(14, 5, 5)
    rep = api.robustness_report(G, time_limit=30)
    ref = api.robustness_report(G, method="exact")
    assert rep.method == "cpsat+exact"
    (note,) = [x for x in rep.notes if "exact engine took over" in x]
    # the note names only what the exact engine proved (a colored figure whose bound a
    # classic one raised stays open, and unnamed)
    named = note.split(": ", 1)[1].split(", ")
    assert named and all(getattr(rep, x.replace(".", "_", 1)).proven for x in named), note
    for name in ("classic_r", "classic_s", "classic_F_total", "classic_F_local"):
        fig, want = getattr(rep, name), getattr(ref, name)
        assert (fig.value, fig.proven) == (want.value, want.proven), name
    for name in ("colored_r", "colored_F_total", "colored_F_local"):
        fig, want = getattr(rep, name), getattr(ref, name)
        if fig.proven:
            assert fig.value == want.value, name
        else:
            assert want.value is None or fig.lower <= want.value, name
            assert fig.upper is None or (want.value is not None and want.value <= fig.upper)


def test_no_hand_over_when_a_classic_pass_does_not_fit(small_auto):
    """When even a classic pass is estimated longer than what CP-SAT leaves, the report is
    CP-SAT's alone (method "cpsat")."""
    rep = api.robustness_report(_dense(14, 5, 6), time_limit=5)
    assert rep.method == "cpsat"
