"""Color design: results verified by the engine and brute force, optimality claims checked
by exhaustive search over all colorings (n <= 7, k <= 3)."""

from __future__ import annotations

import itertools

import networkx as nx
import numpy as np
import pytest
from design_brute import brute_holds
from design_helpers import any_coloring_meets, best_f_total_exhaustive, colored_f_total

from rescon.design import design_coloring, min_colors
from rescon.design.families import erdos_renyi
from rescon.errors import GraphInputError
from rescon.network import as_network
from rescon.robustness.api import is_robust
from rescon.robustness.notions import Notion

SMALL = [
    erdos_renyi(n, avg_degree=d, seed=seed)
    for n, d, seed in [(6, 3, 0), (6, 3.5, 1), (7, 3, 2), (7, 4, 3), (6, 2.5, 4), (7, 3.5, 5)]
] + [
    as_network(g)
    for g in (nx.wheel_graph(7), nx.circulant_graph(7, [1, 2]), nx.complete_bipartite_graph(3, 4))
]


@pytest.mark.parametrize("k", [2, 3])
@pytest.mark.parametrize("idx", range(len(SMALL)))
def test_max_f_total_proven_optimal_matches_exhaustive(idx, k):
    """max:F_total with k colors: the returned coloring reaches the reported F, and its
    proven optimality holds: no k-coloring does better (all k^(n-1) checked). The wheel
    W7 reaches F = 2 with 2 colors and is unbounded with 3."""
    net = SMALL[idx]
    res = design_coloring(net, k, "max:F_total", seed=idx)
    assert res.feasible is True and res.proven_optimal
    F = res.figures["colored.F_total"]
    assert colored_f_total(res.network) == F
    assert best_f_total_exhaustive(net, k) == F
    if F is not None:
        assert res.bound == F


@pytest.mark.parametrize("idx", range(len(SMALL)))
@pytest.mark.parametrize(
    ("target", "notion", "r", "s"),
    [
        ("rs=3,3", Notion.COLORED_RS, 3, 3),
        ("F_total=1", Notion.COLORED_RS, 2, 2),
        ("r=3", Notion.COLORED_R, 3, 1),
    ],
)
def test_target_feasibility_matches_exhaustive(idx, target, notion, r, s):
    """A found coloring meets the target by the brute force; a proof of infeasibility agrees
    with exhaustive search over all 2- and 3-colorings."""
    net = SMALL[idx]
    for k in (2, 3):
        res = design_coloring(net, k, target)
        assert res.proven_optimal
        if res.feasible:
            assert brute_holds(res.network, notion, r, s)
            assert res.figures["target_met"] is True
        else:
            assert res.feasible is False and res.reason
            assert not any_coloring_meets(net, k, notion, r, s)


def test_mono_needs_five_colors_and_k5():
    """Theorem 4: k < 5 is infeasible by theorem; K5 with 5 colors is mono-chromatic robust."""
    res = design_coloring(nx.complete_graph(6), 4, "mono")
    assert res.feasible is False and "Theorem 4" in res.reason and res.method == "theorem"
    res = design_coloring(nx.complete_graph(5), 5, "mono")
    assert res.feasible and brute_holds(res.network, Notion.MONO)


def test_one_node_is_mono_chromatic_robust_with_any_number_of_colors():
    """A single node has no pair of sets, so it meets every target, mono included (Theorem
    4 is about graphs with a pair); the least number of colors is 1."""
    one = nx.Graph()
    one.add_node("a")
    res = design_coloring(one, 5, "mono")
    assert res.feasible is True and res.proven_optimal
    for max_k in (None, 3):
        least = min_colors(one, "mono", max_k=max_k)
        assert least.feasible is True and least.k == 1 and least.bound == 1
    two = nx.complete_graph(2)
    assert design_coloring(two, 5, "mono").feasible is False


def test_cheap_infeasibility_certificate():
    """Two leaves can never be valid for r >= 2: proof-backed infeasible with the pair."""
    res = design_coloring(nx.path_graph(5), 3, "rs=2,2")
    assert res.feasible is False and res.certificate is not None
    from rescon.robustness.api import verify_certificate

    for cols in itertools.product(range(3), repeat=5):
        g = as_network(nx.path_graph(5)).with_coloring(np.array(cols))
        assert verify_certificate(g, res.certificate, "colored_rs", 2, 2)


def test_fixed_capacity_cost_respected_and_cost_optimal():
    """Fixed nodes keep their colors, capacities hold, and the min-cost claim matches an
    exhaustive search over all colorings."""
    net = SMALL[3]
    fixed = {0: "a"}
    cap = {"a": 4, "b": 4, "c": 3}
    cost = {"a": 1.0, "b": 2.0, "c": 3.5}
    res = design_coloring(net, 3, "F_total=1", fixed=fixed, capacity=cap, cost=cost)
    pal = ["a", "b", "c"]
    best = None
    for cols in itertools.product(range(3), repeat=net.n):
        if pal[cols[0]] != "a":
            continue
        counts = np.bincount(cols, minlength=3)
        if any(counts[i] > cap[pal[i]] for i in range(3)):
            continue
        g = net.with_coloring(np.array(cols))
        if brute_holds(g, Notion.COLORED_RS, 2, 2):
            c = sum(cost[pal[x]] for x in cols)
            best = c if best is None else min(best, c)
    if best is None:
        assert res.feasible is False
        return
    assert res.feasible and res.proven_optimal
    assert res.coloring[0] == "a"
    counts = {c: list(res.coloring.values()).count(c) for c in pal}
    assert all(counts[c] <= cap[c] for c in pal)
    assert res.figures["cost"] == pytest.approx(best)


def _cheapest_at_max_f_total(net, k, cost):
    """(max colored F_total, least cost reaching it) over all k-colorings, exhaustively."""
    best = None
    for cols in itertools.product(range(k), repeat=net.n):
        F = colored_f_total(net.with_coloring(np.array(cols)))
        key = (float("inf") if F is None else F, -sum(cost[c] for c in cols))
        best = key if best is None else max(best, key)
    return (None if best[0] == float("inf") else best[0]), -best[1]


@pytest.mark.parametrize(
    ("graph", "k", "cost"),
    [
        # unbounded F_total: the cheapest unbounded coloring, not the first one found
        (
            nx.Graph(
                [
                    (0, 1),
                    (0, 2),
                    (0, 3),
                    (0, 5),
                    (1, 2),
                    (1, 3),
                    (1, 4),
                    (1, 5),
                    (2, 3),
                    (2, 4),
                    (4, 5),
                ]
            ),
            4,
            [0, 2, 3.5, 2],
        ),
        # F_total = -1 under every coloring: simply the cheapest coloring
        (nx.Graph([(0, 1), (2, 3)]), 2, [5, 0]),
        (nx.wheel_graph(6), 3, [1, 0.5, 4]),
        (nx.circulant_graph(6, [1, 2]), 3, [3, 1, 2]),
        (nx.path_graph(5), 2, [2, 1]),
    ],
)
def test_max_f_total_with_costs_is_the_cheapest_at_the_maximum(graph, k, cost):
    """max:F_total with costs: the maximal F_total (bounded, unbounded or -1) at the least
    cost, both proven, as an exhaustive search over every coloring says."""
    net = as_network(graph)
    res = design_coloring(net, k, "max:F_total", cost=cost, seed=3)
    F, least = _cheapest_at_max_f_total(net, k, cost)
    assert res.proven_optimal
    assert res.figures["colored.F_total"] == F
    assert res.figures["cost"] == pytest.approx(least)


@pytest.mark.parametrize(
    ("cost", "least"),
    [
        ([1.0000002, 1.0000001], 4.0000004),
        ([1e-9, 1e-7, 0.3], 4e-9),
        ([0.1, 0.2], 0.4),
        ([1.0, 0.1 + 0.2], 4 * (0.1 + 0.2)),
        ([1.0, 1 / 3, 1 / 3 + 1e-16], 4 / 3),
    ],
)
def test_costs_are_compared_exactly_as_decimals(cost, least):
    """Costs that differ only in the 7th decimal, span 1e-9..0.3, or are computed floats
    with 17 digits (0.1 + 0.2, 1/3) are still told apart and proven: K4 is (2,2)-robust
    with one color, so the cheapest color everywhere is optimal. The bound is that cost."""
    res = design_coloring(nx.complete_graph(4), len(cost), "rs=2,2", cost=cost)
    assert res.feasible and res.proven_optimal and not res.notes
    assert res.figures["cost"] == pytest.approx(least, rel=1e-12)
    assert res.bound == res.figures["cost"]


def test_more_costed_colors_than_nodes():
    """k above n with a cost or capacity per color: the colors differ, so all k are kept
    and the cheapest ones used."""
    res = design_coloring(nx.complete_graph(4), 6, "rs=2,2", cost=[3, 2, 1, 4, 5, 6])
    assert res.feasible and res.proven_optimal and set(res.coloring.values()) == {2}
    res = design_coloring(nx.path_graph(3), 4, "rs=1,1", capacity=[0, 1, 1, 1])
    assert res.feasible and 0 not in set(res.coloring.values())


def test_list_costs_and_capacities_name_colors_by_position_with_fixed_colors_too():
    """Entry i of a list is color i, also when ``fixed`` gives colors: the palette used to
    begin with the fixed colors, so fixing a node to color 1 made entry 0 (cost 0) apply
    to color 1, and capacity [3, 1] let color 1 take three nodes and a new color 2
    appear. Fixed colors outside 0..k-1 cannot be named by a list and are refused."""
    p4 = nx.path_graph(4)
    res = design_coloring(p4, 2, "r=1", fixed={0: 1}, cost=[0, 10], seed=1)
    assert res.proven_optimal and res.figures["cost"] == 10.0
    assert res.coloring == {0: 1, 1: 0, 2: 0, 3: 0}
    res = design_coloring(p4, 2, "r=1", fixed={0: 1}, capacity=[3, 1], seed=1)
    assert set(res.coloring.values()) <= {0, 1} and list(res.coloring.values()).count(1) <= 1
    # colors read from files are text: the palette is then "0".."k-1"
    res = design_coloring(p4, 2, "r=1", fixed={0: "1"}, cost=[0, 10], seed=1)
    assert res.coloring == {0: "1", 1: "0", 2: "0", 3: "0"}
    with pytest.raises(GraphInputError, match=r"a list `cost` names the colors 0\.\.1 by position"):
        design_coloring(p4, 2, "r=1", fixed={0: "red"}, cost=[0, 10])
    # a dict names them itself
    res = design_coloring(p4, 2, "r=1", fixed={0: "red"}, cost={"red": 10, "blue": 0}, seed=1)
    assert res.coloring == {0: "red", 1: "blue", 2: "blue", 3: "blue"}


def test_mono_on_fewer_than_five_nodes_says_why():
    """k is capped at n: the reason names the node count, not a k the user never gave."""
    res = design_coloring(nx.complete_graph(4), 6, "mono")
    assert res.feasible is False
    assert "the graph has only 4 nodes, so a coloring has at most 4 colors" in res.reason


def test_costs_too_far_apart_are_rounded_and_not_claimed_optimal():
    """Costs spanning 300 orders of magnitude cannot be CP-SAT integers exactly: the answer
    is still a valid coloring, but its cost is not claimed minimal, and a note says why."""
    res = design_coloring(nx.complete_graph(4), 3, "rs=2,2", cost=[1e300, 1, 1])
    assert res.feasible and res.figures["target_met"]
    assert not res.proven_optimal and res.bound is None
    assert any("rounded" in note for note in res.notes)


def test_costs_whose_total_overflows_are_refused():
    """Costs of 1e308 on three nodes: every coloring's total was inf, reported as "cost:
    inf", with exit 0; now a one-line error before the search."""
    with pytest.raises(GraphInputError, match="would overflow; scale the costs down"):
        design_coloring(nx.complete_graph(3), 3, "rs=2,2", cost=[1e308, 1e308, 1e308])


def test_max_f_total_with_rounded_costs_is_not_claimed_optimal():
    """max:F_total whose last CEGAR level gave the coloring at the maximal F: with costs
    that had to be rounded, that level's cost is not proven minimal, as for the plain
    target F_total=2 (the search used to say proven_optimal=True next to the note)."""
    g = nx.Graph([(0, 1), (0, 2), (0, 3), (0, 4), (0, 5), (1, 2), (1, 5), (2, 3), (2, 4)])
    g.add_edges_from([(3, 4), (3, 5)])
    cost = [1e-9, 1e19]
    res = design_coloring(g, 2, "max:F_total", cost=cost, method="exact", seed=0)
    assert res.figures["colored.F_total"] == 2 and res.bound == 2
    assert any("rounded" in note for note in res.notes)
    assert not res.proven_optimal
    plain = design_coloring(g, 2, "F_total=2", cost=cost, method="exact", seed=0)
    assert plain.feasible and not plain.proven_optimal


def test_bad_inputs_are_one_line_errors():
    """k < 1, capacity not covering the nodes, unknown fixed nodes, fixed colors beyond k,
    bad method: GraphInputError."""
    g = nx.cycle_graph(6)
    with pytest.raises(GraphInputError, match="`k` must be >= 1"):
        design_coloring(g, 0, "rs=2,2")
    with pytest.raises(GraphInputError, match="covers only 4 of the 6"):
        design_coloring(g, 2, "rs=2,2", capacity=[2, 2])
    with pytest.raises(GraphInputError, match="unknown node 'zz'"):
        design_coloring(g, 2, "rs=2,2", fixed={"zz": 0})
    with pytest.raises(GraphInputError, match="uses 3 colors"):
        design_coloring(g, 2, "rs=2,2", fixed={0: "x", 1: "y", 2: "z"})
    with pytest.raises(GraphInputError, match="valid methods"):
        design_coloring(g, 2, "rs=2,2", method="magic")


def test_min_colors_matches_exhaustive():
    """min_colors returns the smallest k (checked against exhaustive search for smaller k)."""
    net = SMALL[1]
    res = min_colors(net, "rs=3,3", max_k=3)
    if res.feasible:
        assert res.proven_optimal
        for k in range(1, res.k):
            assert not any_coloring_meets(net, k, Notion.COLORED_RS, 3, 3)
        assert brute_holds(res.network, Notion.COLORED_RS, 3, 3)
    assert min_colors(nx.complete_graph(6), "mono").k == 5


def test_heuristic_results_verified():
    """The local search's colorings meet the target (engine-verified), never claimed
    optimal."""
    net = erdos_renyi(14, avg_degree=6, seed=3)
    res = design_coloring(net, 3, "F_total=1", method="heuristic", seed=1, time_limit=30)
    if res.network is not None:
        assert res.figures["target_met"] is True
    assert not res.proven_optimal
    res2 = design_coloring(net, 3, "max:F_total", method="heuristic", seed=1, time_limit=20)
    assert not res2.proven_optimal or res2.figures["colored.F_total"] is None


def test_heuristic_stops_when_no_new_coloring_is_left():
    """With one color there is one coloring: the local search checks it once and gives up
    (it used to re-check the same coloring until its round or time limit)."""
    res = design_coloring(nx.cycle_graph(8), 1, "F_total=1", method="heuristic", seed=0)
    assert res.feasible is None and res.iterations == 1
    assert "not a proof" in res.reason


def test_f_total_past_the_exact_engine_stops_at_its_deadline(monkeypatch):
    """The design engine's F_total gives each check the time left before its deadline (none
    left: 0); an undecided check ends it with the value proven so far, marked unproven."""
    import time

    from rescon.design import _engine

    seen = []

    def undecided(net, notion, r, s, *, time_limit=None):
        seen.append(time_limit)
        return None, None, False

    monkeypatch.setattr(_engine, "check", undecided)
    net = as_network(nx.random_regular_graph(6, 40, seed=1))
    F, proven = _engine.f_total(net, colored=False, start=1, deadline=time.perf_counter() - 1)
    assert (F, proven, seen) == (1, False, [0.0])
    assert _engine.f_total(net, colored=False) == (-1, False) and seen[-1] is None


def test_results_cannot_be_edited_and_do_not_share_writable_arrays():
    """A returned coloring result is read-only through and through: its mappings refuse
    assignment and its network's arrays (shared with the input) are read-only."""
    net = as_network(nx.circulant_graph(8, [1, 2]))
    res = design_coloring(net, 3, "F_total=2")
    with pytest.raises(TypeError):
        res.coloring[0] = 99
    with pytest.raises(TypeError):
        res.figures["target_met"] = False
    with pytest.raises(ValueError, match="read-only"):
        res.network.indices[:] = 0
    assert res.to_dict()["figures"]["target_met"] is True


def test_design_ignores_partial_colors_of_its_input():
    """The input's colors play no part, so a graph with some colored nodes is fine."""
    g = nx.cycle_graph(6)
    g.nodes[0]["color"] = "a"
    res = design_coloring(g, 2, "r=1")
    assert res.feasible is True


def test_min_colors_ignores_partial_colors_of_its_input():
    """min_colors tries colorings of its own, as design_coloring does: a node colored by
    the input, others not, used to be refused ('node 1 has no color')."""
    g = nx.wheel_graph(7)
    g.nodes[0]["color"] = "a"
    res = min_colors(g, "F_total=2")
    assert res.feasible is True and res.proven_optimal and res.k == 2


def test_min_colors_refuses_a_non_integer_max_k():
    """max_k="two" or 2.9 is a one-line error, not a ValueError or a silent 2."""
    for bad in ("two", 2.9):
        with pytest.raises(GraphInputError, match="`max_k` must be an integer"):
            min_colors(nx.cycle_graph(5), "r=1", max_k=bad)


def test_fixed_must_be_a_mapping_and_min_colors_without_time_is_undecided():
    """`fixed` as a string or a list of pairs is a one-line error; min_colors with no time
    left answers undecided, as design_coloring does."""
    k4 = nx.complete_graph(4)
    for bad in ("abc", [(0, "a")]):
        with pytest.raises(GraphInputError, match="`fixed` must be a mapping"):
            design_coloring(k4, 2, "rs=2,2", fixed=bad)
    res = min_colors(k4, "rs=2,2", time_limit=0)
    assert res.feasible is None and not res.proven_optimal and "time limit" in res.reason


def test_f_total_of_one_node_is_unbounded_both_ways():
    """One node has no pair: classic and colored F_total are unbounded (the classic loop
    used to run forever there)."""
    from rescon.design import _engine

    one = nx.Graph()
    one.add_node(0)
    net = as_network(one)
    assert _engine.f_total(net, colored=False) == (None, True)
    assert _engine.f_total(net, colored=True) == (None, True)


def test_heuristic_never_claims_a_cost_optimal():
    """The local search does not minimise costs: with costs its max:F_total answer is not
    proven optimal, even where F_total itself is (unbounded on K5 with three colors)."""
    res = design_coloring(
        nx.complete_graph(5), 3, "max:F_total", cost=[3, 1, 2], method="heuristic", time_limit=2
    )
    assert res.figures["colored.F_total"] is None and not res.proven_optimal


def test_heuristic_keeps_a_candidate_whose_check_did_not_finish(monkeypatch):
    """When the engine cannot decide a candidate within the time left, the local search
    returns it unverified (feasible None, a reason saying so) instead of dropping it."""
    from rescon.design import _engine

    monkeypatch.setattr(_engine, "check", lambda *a, **k: (None, None, False))
    res = design_coloring(nx.cycle_graph(8), 3, "F_total=1", method="heuristic", time_limit=5)
    assert res.feasible is None and not res.proven_optimal
    assert res.coloring is not None and "did not finish" in res.reason


def test_capacity_past_64_bits_means_no_limit():
    """A capacity larger than any CP-SAT bound (10**30) is no limit at all: it used to
    crash CP-SAT with a TypeError; now it is read as the number of nodes."""
    res = design_coloring(nx.cycle_graph(5), 3, "r=1", capacity=[10**30, 1, 1], seed=0)
    assert res.feasible is True
    assert res.proven_optimal is True


def test_a_time_limited_check_the_exact_engine_cannot_finish_goes_to_cpsat(monkeypatch):
    """An exact check cannot be cut short (about 45 s at n = 30): with a time limit below
    its cost a design check goes to CP-SAT, which keeps to the limit (a 15 s design at
    n = 30 ran 142 s); without a limit, or with time for it, it stays exact."""
    from rescon.design import _engine
    from rescon.robustness import exact
    from rescon.robustness.api import verify_certificate
    from rescon.robustness.results import Certificate

    calls = []
    # routing only: a stand-in for the exact engine, which would take a minute here
    monkeypatch.setattr(exact, "exact_check", lambda *a: calls.append(a) or (True, None))
    g = nx.circulant_graph(30, [1, 2])
    nx.set_node_attributes(g, {v: v % 3 for v in g}, "color")
    net = as_network(g)
    holds, pair, proven = _engine.check(net, Notion.COLORED_RS, 2, 2, time_limit=5.0)
    assert calls == [] and proven and holds is not None
    if not holds:
        cert = Certificate.from_labels(net.label_list(pair[0]), net.label_list(pair[1]))
        assert verify_certificate(net, cert, Notion.COLORED_RS, 2, 2)
    assert _engine.check(net, Notion.COLORED_RS, 2, 2) == (True, None, True)
    small = as_network(nx.circulant_graph(12, [1, 2]))
    _engine.check(small, Notion.COLORED_RS, 2, 2, time_limit=5.0)
    assert len(calls) == 2


def test_the_colored_r_figure_keeps_to_the_deadline(monkeypatch):
    """The colored r of an r-target design came from the exact engine whatever the time
    left (about 45 s at n = 30, past a 15 s limit); with less time than that it goes to
    CP-SAT, and an unproven figure reads (None, False), not unbounded."""
    import time

    from rescon.design import _engine
    from rescon.robustness import exact

    calls = []
    real = exact.r_figure
    monkeypatch.setattr(exact, "r_figure", lambda *a, **k: calls.append(a) or real(*a, **k))
    g = nx.circulant_graph(30, [1, 2])
    nx.set_node_attributes(g, {v: v % 3 for v in g}, "color")
    net = as_network(g)
    r, proven = _engine.colored_r(net, deadline=time.perf_counter() + 5.0)
    assert calls == []
    assert (r, proven) == (None, False) or (proven and r is not None and r >= 1)
    if proven:
        assert is_robust(net, "colored_r", r, method="cpsat").holds
        assert not is_robust(net, "colored_r", r + 1, method="cpsat").holds
    # the route depends on the estimate of the exact engine's seconds, not on the clock:
    # n = 12 fits in 5 s, so the exact engine answers
    small = as_network(nx.circulant_graph(12, [1, 2]))
    got = _engine.colored_r(small, deadline=time.perf_counter() + 5.0)
    assert got == (real(small, colored=True).value, True)
    assert len(calls) == 1


#: (seed, r) of dense G(n, p) draws (n, p as in _dense) that are not classic r-robust, so
#: the color clause decides the answer: at r <= 3 three outside colors already mean r
#: outside neighbours and "r-robust with coloring" is classic r-robustness. Found by a
#: search over seeds; the first three have a 3-coloring reaching r, the others none.
COLOR_DECIDES = [(29, 4), (39, 4), (50, 4), (1, 4), (13, 5), (18, 5)]


def _dense(seed: int) -> nx.Graph:
    rng = np.random.default_rng(seed)
    n, p = int(rng.integers(5, 8)), float(rng.uniform(0.55, 0.95))
    return nx.gnp_random_graph(n, p, seed=seed)


@pytest.mark.parametrize(("seed", "r"), COLOR_DECIDES)
def test_r_targets_where_the_colors_decide_agree_with_exhaustive(seed, r):
    """r = 4, 5 targets, where colors change the answer: a found coloring meets the target
    by the brute force, and "infeasible" means no 3-coloring does (exhaustive)."""
    net = as_network(_dense(seed))
    assert not brute_holds(net, Notion.CLASSIC_R, r)  # else the colors play no part
    res = design_coloring(net, 3, f"r={r}", seed=0)
    assert res.proven_optimal
    assert bool(res.feasible) == any_coloring_meets(net, 3, Notion.COLORED_R, r, 1)
    if res.feasible:
        assert brute_holds(res.network, Notion.COLORED_R, r)
        assert res.figures["colored.r"] >= r


def test_fig3c_reaches_colored_r5_with_three_colors():
    """Fig. 3(c) is 5-robust with its own 3-coloring (paper); the design finds one too."""
    from rescon.experiments.paper_graphs import load_paper_graph

    g = load_paper_graph("fig3c", colored=False)
    assert not brute_holds(g, Notion.CLASSIC_R, 5)
    res = design_coloring(g, 3, "r=5", seed=0)
    assert res.feasible is True and res.proven_optimal
    assert brute_holds(res.network, Notion.COLORED_R, 5)


@pytest.mark.parametrize("k", [1, 5])
def test_the_figures_keep_what_the_search_proved_and_a_stop_it_did_not_need(monkeypatch, k):
    """max:F_total: a search stopped by its time limit whose coloring the result's figures
    (with their share of the time) prove unbounded is optimal, unbounded being the maximum,
    not "stopped at F" (k = 5: K5 with five fixed distinct colors); where they prove a
    value at or above the stop, the note says so (k = 1: K5, F_total 2). The search's
    F_total computations are made to give up at F = 0 and CEGAR to stop undecided."""
    import rescon.design.coloring as C
    from rescon.design import _engine

    G = nx.complete_graph(5)
    real = _engine.f_total
    searching = [True]

    def f_total(net, *, colored, start=-1, deadline=None):
        if searching[0]:
            return 0, False
        return real(net, colored=colored, start=start, deadline=deadline)

    def undecided(*a, **kw):
        searching[0] = False
        return "unknown", None, False, None, 1, None

    monkeypatch.setattr(_engine, "f_total", f_total)
    monkeypatch.setattr(C, "_cegar", undecided)
    fixed = {v: v for v in G} if k == 5 else None
    res = design_coloring(G, k, "max:F_total", fixed=fixed, method="exact", time_limit=60, seed=0)
    if k == 5:
        assert res.figures["colored.F_total"] is None and res.figures["colored.F_total_proven"]
        assert res.proven_optimal and res.bound is None
        assert not any("stopped at" in x for x in res.notes)
    else:
        assert res.figures["colored.F_total"] == 2 and res.figures["colored.F_total_proven"]
        assert not res.proven_optimal
        assert any("stopped at F=1" in x and "reaches colored F_total 2" in x for x in res.notes)


def test_the_figures_reuse_a_proven_f_total_of_the_search(monkeypatch):
    """A colored F_total the search proved is kept, not computed again with less time."""
    import rescon.design.coloring as C
    from rescon.design import _engine

    def no_call(*a, **k):
        raise AssertionError("F_total computed again")

    monkeypatch.setattr(_engine, "f_total", no_call)
    prob = C._problem(nx.complete_graph(6), 6, None, None, None)
    kept = C._figures(prob, np.arange(6), None, True, None, (None, True))
    assert kept["colored.F_total"] is None and kept["colored.F_total_proven"]
