"""The numba kernels of the heuristic backend against slow pure-Python twins.

``peel`` must return the largest all-invalid subset of each side (the union-closed family
of SPEC §2's r-type notions), ``budget_peel`` a pair that really violates the (r, s) notion
when it says so, and the tabu searches a state whose excess they report correctly.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from graph_strategies import colored_graphs
from hypothesis import given, settings
from hypothesis import strategies as st

from rescon.network import as_network
from rescon.robustness import _heuristic_kernels as K
from rescon.robustness._ip_common import GraphData, pair_violates_idx
from rescon.robustness.notions import Notion

CODE_NOTION = {0: Notion.CLASSIC_R, 1: Notion.COLORED_R, 2: Notion.MONO}


def _invalid(code, d, k, r):
    return [d <= r - 1, d <= r - 1 and k <= 2, k <= 2, d <= r - 1 and k <= 1][code]


def peel_twin(gd: GraphData, side, code: int, r: int):
    """Slow twin: drop any valid node until none is left (one node at a time)."""
    side = list(side)
    changed = True
    while changed:
        changed = False
        for v in range(gd.n):
            if side[v] == 0:
                continue
            out = [u for u in gd.nbrs[v] if side[u] != side[v]]
            if not _invalid(code, len(out), len({int(gd.colors[u]) for u in out}), r):
                side[v] = 0
                changed = True
    return np.array(side)


def excess(gd: GraphData, side, t: int) -> int:
    """Slow twin of the tabu objective: sum of max(0, d - t) over S1 ∪ S2."""
    tot = 0
    for v in range(gd.n):
        if side[v]:
            d = sum(1 for u in gd.nbrs[v] if side[u] != side[v])
            tot += max(0, d - t)
    return tot


def _gd(G):
    return GraphData.of(as_network(G))


@settings(max_examples=60, deadline=None)
@given(
    colored_graphs(min_nodes=2, max_nodes=12),
    st.integers(0, 3),
    st.integers(1, 6),
    st.integers(0, 2**31 - 1),
)
def test_peel_matches_twin(G, code, r, seed):
    """peel equals the one-node-at-a-time twin (the result is order independent)."""
    gd = _gd(G)
    side = np.random.default_rng(seed).integers(0, 3, gd.n).astype(np.int64)
    got = K.peel(
        gd.indptr, gd.indices, gd.optr, gd.oidx, gd.colors, max(1, gd.n_colors), side, code, r
    )
    assert got.tolist() == peel_twin(gd, side, code, r).tolist()
    A, B = got == 1, got == 2
    if code in CODE_NOTION and A.any() and B.any():
        assert pair_violates_idx(gd, (A, B), CODE_NOTION[code], r, 1)


@settings(max_examples=60, deadline=None)
@given(
    colored_graphs(min_nodes=2, max_nodes=12),
    st.booleans(),
    st.integers(1, 5),
    st.integers(1, 5),
    st.integers(0, 2**31 - 1),
)
def test_budget_peel_pairs_violate(G, colored, r, s, seed):
    """When budget_peel reports success its pair violates the (r, s) notion."""
    gd = _gd(G)
    side = np.random.default_rng(seed).integers(1, 3, gd.n).astype(np.int64)
    for c in range(max(1, gd.n_colors)):
        ok, out = K.budget_peel(
            gd.indptr,
            gd.indices,
            gd.optr,
            gd.oidx,
            gd.colors,
            max(1, gd.n_colors),
            side,
            colored,
            r,
            s,
            c,
        )
        if ok:
            notion = Notion.COLORED_RS if colored else Notion.CLASSIC_RS
            assert pair_violates_idx(gd, (out == 1, out == 2), notion, r, s)


def test_tabu_costs_match_twin():
    """Both tabu searches report the true excess of the state they return."""
    G = nx.random_regular_graph(6, 40, seed=2)
    gd = _gd(G)
    start = np.where(np.arange(40) < 20, 1, 2).astype(np.int64)
    for t in (1, 2, 3):
        c, side = K.tabu_partition(gd.indptr, gd.indices, gd.optr, gd.oidx, start, t, 300, 1, 4)
        assert c == excess(gd, side, t) and set(side.tolist()) <= {1, 2}
        c3, side3 = K.tabu_three(gd.indptr, gd.indices, gd.optr, gd.oidx, start, t, 300, 1, 4)
        assert c3 == excess(gd, side3, t) and (side3 == 1).any() and (side3 == 2).any()
        assert c3 <= excess(gd, start, t)


@settings(max_examples=60, deadline=None)
@given(
    colored_graphs(min_nodes=2, max_nodes=12),
    st.integers(0, 4),
    st.integers(0, 2**31 - 1),
)
def test_anneal_reports_true_excess(G, t, seed):
    """The annealer's best state has the excess it reports, keeps both sides non-empty,
    and an excess of 0 is a pair breaking classic r = t + 1."""
    gd = _gd(G)
    start = np.random.default_rng(seed).integers(0, 3, gd.n).astype(np.int64)
    start[0], start[-1] = 1, 2
    c, side = K.anneal_three(
        gd.indptr, gd.indices, gd.optr, gd.oidx, start, t, 2000, seed % 1000, 0.6, 0.2, seed % 3
    )
    A, B = side == 1, side == 2
    assert c == excess(gd, side, t) and A.any() and B.any()
    assert c <= excess(gd, start, t)
    if c == 0:
        assert pair_violates_idx(gd, (A, B), Notion.CLASSIC_R, t + 1, 1)


def test_anneal_finds_planted_pair():
    """Two 6-regular halves joined by a perfect matching: every node has one neighbour
    across, so the halves break r = 2; from random labels the annealer finds such a pair."""
    H1 = nx.random_regular_graph(6, 30, seed=3)
    H2 = nx.relabel_nodes(nx.random_regular_graph(6, 30, seed=4), lambda v: v + 30)
    G = nx.union(H1, H2)
    G.add_edges_from((v, v + 30) for v in range(30))
    gd = _gd(G)
    start = np.random.default_rng(5).integers(1, 3, gd.n).astype(np.int64)
    c, side = K.anneal_three(
        gd.indptr, gd.indices, gd.optr, gd.oidx, start, 1, 400_000, 7, 0.6, 0.2, 15
    )
    assert c == 0
    assert pair_violates_idx(gd, (side == 1, side == 2), Notion.CLASSIC_R, 2, 1)


def test_fiedler_vector_of_a_large_graph_splits_its_two_halves():
    """Past the dense size the Fiedler vector comes from LOBPCG (shift-invert factorisation
    fills in on expanders): on two expanders joined by one edge its sign splits them."""
    import networkx as nx

    from rescon.network import as_network
    from rescon.robustness._ip_common import GraphData
    from rescon.robustness.heuristic import _fiedler

    half = 900
    G = nx.disjoint_union(
        nx.random_regular_graph(6, half, seed=1), nx.random_regular_graph(6, half, seed=2)
    )
    G.add_edge(0, half)
    f = _fiedler(GraphData.of(as_network(G)))
    side = f > 0
    assert len(set(side[:half].tolist())) == 1 and len(set(side[half:].tolist())) == 1
    assert side[0] != side[half]
