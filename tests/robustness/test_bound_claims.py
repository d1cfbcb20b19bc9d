"""Claims made without a full proof must still be sound: F_local bounds derived from r
bounds, the heuristic's mono-chromatic answer, and HiGHS stopped by its time limit."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from graph_strategies import two_halves

from rescon.network import as_network
from rescon.robustness import _ip_common as ipc
from rescon.robustness import api, exact, heuristic, milp
from rescon.robustness.notions import Notion
from rescon.robustness.results import Figure


@pytest.mark.parametrize("half", [ipc._half, api._f_local_of_r])
@pytest.mark.parametrize(
    "lower, upper, want_lower, want_upper",
    [(0, 3, -1, 1), (1, 4, 0, 1), (2, 5, 0, 2), (3, None, 1, None), (4, 9, 1, 4)],
)
def test_f_local_of_r_bounds(half, lower, upper, want_lower, want_upper):
    """F_local = floor((r - 1) / 2) maps bounds of r too (SPEC §2: max F with
    (2F+1)-robustness): r >= 2 gives F >= 0, never F >= 1; r >= 0 gives F >= -1."""
    got = half(Figure.bounds(lower, upper))
    assert (got.lower, got.upper, got.proven) == (want_lower, want_upper, False)
    assert 2 * got.lower + 1 <= lower  # F = got.lower needs 2F + 1 <= r's lower bound


@pytest.mark.parametrize("half", [ipc._half, api._f_local_of_r])
def test_f_local_of_exact_r(half):
    assert [half(Figure.exact(r)).value for r in range(6)] == [-1, 0, 0, 1, 1, 2]
    assert half(Figure.exact(None)).unbounded


@pytest.mark.parametrize("n", [5, 6, 7])
def test_heuristic_report_does_not_deny_mono_robustness_with_five_or_more_colors(n):
    """K_n with n distinct colors is mono-chromatic robust (K5, 5 colors: Theorem 4 is
    sharp); a heuristic report may leave the question open (None) but never say False:
    "at most four colors" is the only reason it may give."""
    G = nx.complete_graph(n)
    nx.set_node_attributes(G, {v: v for v in G}, "color")
    net = as_network(G)
    assert exact.report(net).monochromatic_robust is True
    assert heuristic.report(net).monochromatic_robust in (True, None)


def test_heuristic_report_rules_out_mono_robustness_with_four_colors():
    G = nx.complete_graph(6)
    nx.set_node_attributes(G, {v: v % 4 for v in G}, "color")
    assert heuristic.report(as_network(G)).monochromatic_robust is False


def test_milp_time_limit_without_a_point_is_unknown(monkeypatch):
    """HiGHS stopped by its time limit with nothing found (scipy status 1, no x) is
    undecided, never "holds": only a proven infeasibility (status 2) is."""
    G = nx.cycle_graph(6)
    gd = ipc.GraphData.of(as_network(G))
    monkeypatch.setattr(milp, "_solve", lambda m, tl, extra_obj=None: milp._out_of_time())
    assert milp.decide(gd, Notion.CLASSIC_R, 2, 1, time_limit=1.0) == (ipc.UNKNOWN, None)


def _two_halves():
    """:func:`two_halves` with 3 colors: each half is a set whose nodes see one node
    outside, so (2, 1) with coloring is violated."""
    G = two_halves()
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    return G


def test_milp_decide_on_a_violated_question_never_claims_holds_at_any_time_limit():
    """Really time-limited HiGHS runs on a violated question: unknown or a violating pair."""
    gd = ipc.GraphData.of(as_network(_two_halves()))
    half = (np.arange(60) < 30, np.arange(60) >= 30)
    assert ipc.pair_violates_idx(gd, half, Notion.COLORED_RS, 2, 1)  # the truth: violated
    for tl in (0.001, 0.01, 0.05, None):
        status, pair = milp.decide(gd, Notion.COLORED_RS, 2, 1, time_limit=tl)
        assert status in (ipc.UNKNOWN, ipc.VIOLATED), tl
        if status == ipc.VIOLATED:
            assert ipc.pair_violates_idx(gd, pair, Notion.COLORED_RS, 2, 1)
