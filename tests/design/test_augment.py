"""Minimum edge augmentation for classic targets, cross-checked by exhaustive search."""

from __future__ import annotations

import itertools

import networkx as nx
import pytest
from design_brute import brute_holds
from design_helpers import exhaustive_min

from rescon.design import min_edge_augmentation
from rescon.errors import GraphInputError
from rescon.network import as_network
from rescon.robustness.notions import Notion

CASES = [
    nx.path_graph(5),
    nx.cycle_graph(6),
    nx.star_graph(4),
    nx.gnm_random_graph(6, 7, seed=3),
    nx.gnm_random_graph(6, 9, seed=5),
]


@pytest.mark.parametrize("idx", range(len(CASES)))
@pytest.mark.parametrize(
    ("target", "notion", "r", "s"),
    [
        ("rs=2,2", Notion.CLASSIC_RS, 2, 2),
        ("r=3", Notion.CLASSIC_R, 3, 1),
        ("F_total=1", Notion.CLASSIC_RS, 2, 2),
    ],
)
def test_exact_minimum_matches_exhaustive(idx, target, notion, r, s):
    """The exact augmentation is a proven minimum equal to the exhaustive one, and the
    augmented graph meets the target by brute force."""
    g = CASES[idx]
    res = min_edge_augmentation(g, target)
    want = exhaustive_min(g, notion, r, s)
    if want is None:
        assert res.feasible is False
        return
    assert res.proven_optimal and res.k == want == len(res.added_edges)
    assert brute_holds(res.network, notion, r, s)
    for u, v in res.added_edges:
        assert not g.has_edge(u, v)


def test_impossible_target():
    """K_n is only ceil(n/2)-robust: r = 4 on 6 nodes is impossible, with a certificate."""
    res = min_edge_augmentation(nx.path_graph(6), "r=4")
    assert res.feasible is False and res.certificate is not None and res.k is None


def test_heuristic_meets_target():
    """Greedy augmentation reaches the target (engine-verified) with at least the minimum."""
    g = nx.gnm_random_graph(9, 14, seed=2)
    res = min_edge_augmentation(g, "rs=3,3", method="heuristic")
    assert brute_holds(res.network, Notion.CLASSIC_RS, 3, 3)
    exact = min_edge_augmentation(g, "rs=3,3", method="exact")
    assert exact.proven_optimal and exact.k <= res.k


def test_directed_augmentation_adds_arcs():
    """On a digraph an added arc u -> v only adds u to N(v); the minimum for a directed
    3-cycle to be 2-robust is 3 arcs (the reverse cycle)."""
    g = nx.DiGraph([(0, 1), (1, 2), (2, 0)])
    res = min_edge_augmentation(g, "r=2")
    assert res.k == exhaustive_min_directed(g, 2)


def exhaustive_min_directed(g: nx.DiGraph, r: int) -> int:
    non = [(u, v) for u in g for v in g if u != v and not g.has_edge(u, v)]
    for k in range(len(non) + 1):
        for extra in itertools.combinations(non, k):
            h = g.copy()
            h.add_edges_from(extra)
            if brute_holds(as_network(h), Notion.CLASSIC_R, r):
                return k
    raise AssertionError


FIG4_LIKE = [
    [
        (0, 1),
        (0, 3),
        (0, 7),
        (1, 3),
        (1, 4),
        (1, 7),
        (2, 3),
        (2, 5),
        (2, 6),
        (3, 5),
        (4, 5),
        (4, 6),
        (4, 7),
        (5, 6),
        (5, 7),
        (6, 7),
    ],
    [
        (0, 2),
        (0, 4),
        (0, 5),
        (0, 6),
        (0, 8),
        (1, 2),
        (1, 5),
        (1, 6),
        (1, 9),
        (2, 5),
        (2, 8),
        (3, 4),
        (3, 5),
        (3, 6),
        (3, 7),
        (3, 8),
        (3, 9),
        (4, 8),
        (5, 6),
        (5, 7),
        (5, 9),
        (6, 8),
        (6, 9),
        (7, 8),
    ],
]


@pytest.mark.parametrize(("edges", "check_min"), [(FIG4_LIKE[0], True), (FIG4_LIKE[1], False)])
def test_edges_versus_colors_fig4_style(edges, check_min):
    """The paper's Figure 4 comparison on (2,2)-robust graphs of 8 and 10 nodes: classic
    (4,4) needs k added edges (on the 8-node graph minimality is checked by the engine over
    every set of k-1 non-edges: by monotonicity a smaller working set would extend to one
    of them), while three colors reach (4,4)-robustness with coloring without new edges."""
    from rescon.design import _engine, design_coloring

    g = nx.Graph(edges)
    net = as_network(g)
    assert _engine.check(net, Notion.CLASSIC_RS, 2, 2)[0]
    res = min_edge_augmentation(g, "rs=4,4")
    assert res.proven_optimal and res.k is not None and res.k > 0
    assert _engine.check(res.network, Notion.CLASSIC_RS, 4, 4)[0]
    non = [e for e in itertools.combinations(sorted(g.nodes), 2) if not g.has_edge(*e)]
    for extra in itertools.combinations(non, res.k - 1) if check_min else ():
        h = g.copy()
        h.add_edges_from(extra)
        assert not _engine.check(as_network(h), Notion.CLASSIC_RS, 4, 4)[0]
    col = design_coloring(g, 3, "rs=4,4")
    assert col.feasible and col.network.n_edges == g.number_of_edges()
    assert brute_holds(col.network, Notion.COLORED_RS, 4, 4)


def test_exact_past_the_exact_engine_names_the_alternative():
    """method='exact' past the exact engine is refused up front (it ran unbounded solver
    calls, one per round), naming the method to use instead."""
    with pytest.raises(GraphInputError, match="method 'exact' needs n <= 30.*method='heuristic'"):
        min_edge_augmentation(nx.cycle_graph(31), "r=2", method="exact")


def test_undecided_greedy_is_never_a_proven_minimum(monkeypatch, tmp_path, capsys):
    """When the checks are left undecided the greedy answer is unverified: feasible None,
    not a proven minimum (zero edges used to read as 'proven minimum: True'), CLI exit 1."""
    from rescon.cli.main import main
    from rescon.design import _engine
    from rescon.io import write_graph

    monkeypatch.setattr(_engine, "check", lambda *a, **k: (None, None, False))
    G = nx.random_regular_graph(4, 32, seed=1)  # past the exact engine: greedy, solver checks
    res = min_edge_augmentation(G, "r=2", time_limit=5)
    assert (res.feasible, res.proven_optimal, res.k) == (None, False, 0)
    assert res.reason.startswith("undecided: the checks ran out of time")  # for --json
    path = tmp_path / "g.graphml"
    write_graph(G, path)
    assert main(["augment", str(path), "--target", "r=2", "--time-limit", "5"]) == 1
    assert capsys.readouterr().out.startswith("undecided: the checks ran out of time")


def test_added_edges_of_a_directed_graph_print_as_arrows(tmp_path, capsys):
    from rescon.cli.main import main
    from rescon.io import write_graph

    path = tmp_path / "p.graphml"
    write_graph(nx.DiGraph([("a", "b"), ("b", "c")]), path)
    assert main(["augment", str(path), "--target", "r=2"]) == 0
    out = capsys.readouterr().out
    assert " -> " in out and " -- " not in out


def test_augmented_network_keeps_the_callers_colors_and_edges_are_frozen():
    """Colors play no part in a classic target, but the augmented network keeps them
    (partial colors are accepted), and added_edges is a tuple that cannot drift from k."""
    g = nx.path_graph(4)
    nx.set_node_attributes(g, {0: "a", 1: "b", 2: "a", 3: "b"}, "color")
    res = min_edge_augmentation(g, "r=2")
    assert res.network.coloring() == {0: "a", 1: "b", 2: "a", 3: "b"}
    assert isinstance(res.added_edges, tuple) and len(res.added_edges) == res.k
    h = nx.path_graph(4)
    h.nodes[0]["color"] = "a"
    assert min_edge_augmentation(h, "r=2").k == res.k


def test_augmented_network_keeps_colors_from_color_attr():
    """min_edge_augmentation reads colors from ``color_attr`` (as every entry point does)
    and the augmented network keeps them."""
    G = nx.path_graph(4)
    nx.set_node_attributes(G, {0: "a", 1: "b", 2: "a", 3: "c"}, "type")
    res = min_edge_augmentation(G, "r=2", color_attr="type")
    assert res.network.coloring() == {0: "a", 1: "b", 2: "a", 3: "c"}


def test_exact_time_limit_bounds_the_greedy_fallback(monkeypatch):
    """An exact search stopped by its time limit falls back to the greedy, which gets the
    rest of the same limit (it ran with no deadline at all, so the call could last far
    past ``time_limit``); the exact search keeps only part of the limit for itself."""
    from rescon.design import augment

    seen = {}

    def fake_solve_min(self, time_limit, hint=None):
        seen["exact"] = time_limit
        return "unknown", None

    real_greedy = augment._greedy

    def spy_greedy(net, notion, r, s, deadline):
        seen["greedy"] = deadline
        return real_greedy(net, notion, r, s, deadline)

    monkeypatch.setattr(augment._EdgeCegar, "solve_min", fake_solve_min)
    monkeypatch.setattr(augment, "_greedy", spy_greedy)
    res = min_edge_augmentation(nx.path_graph(6), "r=2", method="exact", time_limit=30)
    assert seen["greedy"] is not None
    assert seen["exact"] is not None and seen["exact"] < 30
    assert res.method == "heuristic" and "greedy answer given" in " ".join(res.notes)
    assert brute_holds(res.network, Notion.CLASSIC_R, 2, 1)
