"""Soundness of the design answers that a mutation audit found unguarded: "proven
infeasible", "proven optimal" and the reported bounds on over-constrained, time-limited
and heuristic paths; each test fails on a one-line change that would mislead users.
"""

from __future__ import annotations

import networkx as nx
import pytest

import rescon.design.augment as augment_mod
import rescon.design.coloring as coloring_mod
from rescon.design import design_coloring, min_colors, min_edge_augmentation
from rescon.design.coloring import ColoringResult
from rescon.design.targets import parse_target
from rescon.robustness.notions import Notion


# ------------------------------------------------------------------ coloring
def test_fixed_color_is_not_broken_as_a_symmetric_color():
    """a color a fixed node uses is not interchangeable with the free ones; K5 with
    node 4 fixed to 'red' still has a mono-chromatic robust 5-coloring (all distinct)."""
    res = design_coloring(nx.complete_graph(5), 5, "mono", fixed={4: "red"})
    assert res.feasible is True
    assert res.coloring[4] == "red"
    assert len(set(res.coloring.values())) == 5


@pytest.mark.parametrize("seed", range(6))
def test_max_f_total_tries_the_last_level_n_minus_one(seed):
    """K3 with 3 distinct colors is colored-robust for every F (unbounded); a search
    must not stop at F = n - 2 and call that proven maximal."""
    res = design_coloring(nx.complete_graph(3), 3, "max:F_total", fixed={0: "a"}, seed=seed)
    assert res.figures["colored.F_total"] is None
    assert res.figures["colored.F_total_proven"] is True
    assert res.proven_optimal is True
    assert len(set(res.coloring.values())) == 3


def test_min_colors_is_not_proven_when_a_smaller_k_was_undecided(monkeypatch):
    """proven_optimal needs every smaller k proven infeasible; an undecided k = 1
    (time limit) leaves k = 2 unproven."""
    G = nx.path_graph(3)

    def fake(net, k, tgt, **kw):
        feasible = None if k == 1 else True
        return ColoringResult(
            None if feasible is None else {v: 0 for v in G},
            None,
            {},
            feasible,
            feasible is True,
            None,
            "exact",
            0.0,
            1,
            str(tgt),
            k,
        )

    monkeypatch.setattr(coloring_mod, "design_coloring", fake)
    res = min_colors(G, "r=1", max_k=3)
    assert res.k == 2 and res.feasible is True
    assert res.proven_optimal is False
    assert res.bound is None


# ------------------------------------------------------------------ augmentation
def test_heuristic_augmentation_is_not_claimed_minimal():
    """the greedy adds 3 edges to P5 for r=2 where 2 suffice (exact); it must not
    report proven_optimal."""
    exact = min_edge_augmentation(nx.path_graph(5), "r=2", method="exact")
    heur = min_edge_augmentation(nx.path_graph(5), "r=2", method="heuristic")
    assert exact.k == 2 and exact.proven_optimal
    assert heur.feasible is True
    if heur.k > exact.k:
        assert heur.proven_optimal is False
    assert not heur.proven_optimal or heur.k == exact.k


def test_time_limited_fallback_is_not_claimed_minimal_above_the_bound():
    """time_limit=0 stops the exact search at once; the greedy answer (3 edges on P5,
    minimum 2) is proven only when it meets the lower bound."""
    res = min_edge_augmentation(nx.path_graph(5), "r=2", time_limit=0)
    assert res.feasible is True
    assert res.bound is not None and res.bound <= 2
    if res.k > res.bound:
        assert res.proven_optimal is False
    assert not res.proven_optimal or res.k == 2


def test_unknown_solver_status_gives_no_bound_above_the_solver_bound(monkeypatch):
    """when CP-SAT stops without a solution, the lower bound it proved (here 0) is all
    that may be recorded; K4 already is 2-robust, so a bound of 1 would be false."""
    real = augment_mod.solve_cpsat

    def no_time(solver, model):
        solver.parameters.max_deterministic_time = 0.0
        return real(solver, model)

    monkeypatch.setattr(augment_mod, "solve_cpsat", no_time)
    res = min_edge_augmentation(nx.complete_graph(4), "r=2")
    assert res.k == 0
    assert res.bound is not None and res.bound <= res.k


def test_augmentation_may_add_the_edge_between_the_first_and_last_node():
    """K5 minus the edge 0-4 needs exactly that edge for classic (3, 2)-robustness."""
    G = nx.complete_graph(5)
    G.remove_edge(0, 4)
    res = min_edge_augmentation(G, "rs=3,2", method="exact")
    assert res.feasible is True
    assert res.k == 1 and res.proven_optimal
    assert [tuple(sorted(e)) for e in res.added_edges] == [(0, 4)]


# ------------------------------------------------------------------ targets
@pytest.mark.parametrize("classic", [False, True])
def test_target_at_F_is_F_plus_one_both_ways(classic):
    """Target.at_F(F) is the yes/no target F_total=F: (F+1, F+1)."""
    t = parse_target("max:F_total", classic=classic).at_F(2)
    assert t.params == (Notion.CLASSIC_RS if classic else Notion.COLORED_RS, 3, 3)
    assert t == parse_target("F_total=2", classic=classic)


# ------------------------------------------------------------------ CEGAR pair constraint
def test_pair_fine_by_size_with_exactly_s_candidates():
    """ "|X| >= s" must be offered when exactly s nodes of the pair can be valid;
    K_{2,3} has a (4, 1)-robust-with-coloring 3-coloring (found and verified), which a
    model without that option wrongly proves impossible."""
    G = nx.Graph([(0, 2), (0, 3), (0, 4), (1, 2), (1, 3), (1, 4)])
    res = design_coloring(G, 3, "rs=4,1")
    assert res.feasible is True and res.proven_optimal is True
    holds, _ = parse_target("rs=4,1").is_met(res.network)
    assert holds is True


def test_extended_pairs_learned_by_the_cegar_are_necessary():
    """the extra pairs learned per counterexample must be real pairs (disjoint sets,
    each set against the rest); on this 5-node graph a 3-coloring meeting (3, 4)-robustness
    with coloring exists, and a model with a wrong (overlapping) learned pair proves
    'infeasible' instead."""
    G = nx.Graph([(0, 1), (0, 2), (0, 3), (0, 4), (1, 3), (1, 4), (2, 4)])
    res = design_coloring(G, 3, "rs=3,4")
    assert res.feasible is True
    holds, _ = parse_target("rs=3,4").is_met(res.network)
    assert holds is True


def test_largest_class_figure_is_the_largest_color_class():
    """figures['largest_class'] is the size of the largest color class (SPEC §2)."""
    from collections import Counter

    res = design_coloring(nx.complete_graph(7), 5, "mono")
    assert res.feasible is True
    sizes = Counter(res.coloring.values())
    assert res.figures["largest_class"] == max(sizes.values())
    assert res.figures["largest_class"] >= 2  # 7 nodes, 5 colors
