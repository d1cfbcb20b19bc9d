"""Constructions of Section 5: every guarantee re-checked by the exact engine over seeds."""

from __future__ import annotations

import networkx as nx
import pytest
from design_brute import brute_holds

from rescon.design import (
    f_elemental_graph,
    grow_classic_rs,
    grow_r_colored,
    grow_rs_colored,
    mono_robust_growth,
    theorem5_coloring,
)
from rescon.design.targets import parse_target
from rescon.errors import GraphInputError
from rescon.network import as_network
from rescon.robustness.notions import Notion


@pytest.mark.parametrize("rule", ["i", "ii", "iii", "mixed"])
@pytest.mark.parametrize(("r", "s"), [(2, 2), (3, 3), (3, 2)])
def test_theorem2_growth_keeps_rs_with_coloring(rule, r, s):
    """Theorem 2: growth by rule (i), (ii), (iii) or mixed keeps (r,s)-robustness with
    coloring; checked by the exact engine for 6 seeds each."""
    for seed in range(6):
        c = grow_rs_colored(r, s, 16, rule=rule, n_colors=3, seed=seed)
        assert c.network.n == 16
        assert str(c.guarantee) == f"rs={r},{s}"
        assert c.verify() is True, (rule, r, s, seed)
        used = {st["rule"] for st in c.details["steps"]}
        assert used <= ({"i", "ii", "iii"} if rule == "mixed" else {rule})


def test_theorem2_growth_matches_brute_force_small():
    """On small grown graphs the guarantee also holds by the independent brute force."""
    for seed in range(5):
        c = grow_rs_colored(2, 2, 9, rule="mixed", seed=seed)
        assert brute_holds(c.network, Notion.COLORED_RS, 2, 2)


def test_growth_from_start_graph_and_bad_start():
    """A given start graph is verified first; one that misses the target is refused with a
    certificate; growth from a valid start keeps its labels."""
    good = nx.complete_graph(["a", "b", "c"])
    nx.set_node_attributes(good, {"a": 0, "b": 1, "c": 2}, "color")
    c = grow_rs_colored(2, 2, 12, rule="iii", seed=1, start=good)
    assert {"a", "b", "c"} <= set(c.network.labels) and c.verify()
    bad = nx.path_graph(4)
    with pytest.raises(GraphInputError, match="start graph is not"):
        grow_rs_colored(2, 2, 10, start=bad)


def test_growth_errors():
    """Rules needing more colors than available, unknown rules, too few nodes: one-line
    errors."""
    with pytest.raises(GraphInputError, match="needs at least 3 colors"):
        grow_rs_colored(2, 2, 10, rule="iii", n_colors=2)
    with pytest.raises(GraphInputError, match="unknown rule"):
        grow_rs_colored(2, 2, 10, rule="iv")
    start = nx.complete_graph(6)
    with pytest.raises(GraphInputError, match="smaller than the start"):
        grow_classic_rs(2, 2, 4, start=start)


@pytest.mark.parametrize("r", [3, 5])
@pytest.mark.parametrize("rule", ["i", "iii", "mixed"])
def test_r_colored_growth(rule, r):
    """r nodes of any color or three distinct colors keep r-robustness with coloring
    (statement after Theorem 2), engine-checked over seeds; at r = 3 rule (iii) is no
    different from three nodes of any colors, at r = 5 it is."""
    for seed in range(6):
        c = grow_r_colored(r, 15, rule=rule, seed=seed)
        assert c.verify() is True


def test_classic_leblanc_growth():
    """LeBlanc et al. 2013: r+s-1 in-neighbours keep classic (r,s)-robustness."""
    for seed in range(6):
        c = grow_classic_rs(3, 2, 15, seed=seed)
        assert c.network.n_colors == 1
        assert c.verify() is True


def test_mono_growth():
    """Section 5: K5 with 5 colors plus nodes attached to 3 distinct colors stays
    mono-chromatic robust (engine over seeds)."""
    for seed in range(8):
        c = mono_robust_growth(14, seed=seed, n_attach=3 + seed % 2)
        assert c.network.n_colors <= 5
        assert c.verify() is True


def test_mono_growth_with_more_colors_stays_mono_robust_and_fewer_is_refused():
    """New nodes may draw from more than five colors (the rule never reads their own
    color); fewer than five is refused with Theorem 4's reason."""
    for seed in range(6):
        c = mono_robust_growth(15, seed=seed, n_colors=6 + seed % 3)
        assert 5 <= c.network.n_colors <= 6 + seed % 3
        assert c.verify() is True
    with pytest.raises(GraphInputError, match="at least 5 colors"):
        mono_robust_growth(10, n_colors=4)


@pytest.mark.parametrize("F", [1, 2, 3])
@pytest.mark.parametrize("tree", ["path", "star", "random"])
def test_f_elemental(F, tree):
    """F-elemental graphs: 4F+1 nodes, (2F+1)-robust, 2F nodes adjacent to all, 3F(2F+1)
    edges (sparsest); for F >= 3 the five-coloring is mono-chromatic robust (Theorem 4)."""
    c = f_elemental_graph(F, tree=tree, seed=F)
    net = c.network
    assert net.n == 4 * F + 1 and net.n_edges == 3 * F * (2 * F + 1)
    deg = net.in_degree
    assert sum(int(d) == net.n - 1 for d in deg) >= 2 * F
    assert parse_target(f"r={2 * F + 1}", classic=True).is_met(net)[0]
    assert not parse_target(f"r={2 * F + 2}", classic=True).is_met(net)[0]
    if F >= 3:
        assert str(c.guarantee) == "mono" and c.verify() is True
        assert net.n_colors == 5
    else:
        assert c.verify() is True


def test_theorem5_counterexample_k2222():
    """K_{2,2,2,2} is 3-robust and every vertex lies in a K4, yet its proper 4-coloring is
    not mono-chromatic robust (Theorem 4 needs 5 colors): Theorem 5 as stated fails, and
    the function says so instead of claiming a guarantee."""
    g = nx.complete_multipartite_graph(2, 2, 2, 2)
    assert brute_holds(as_network(g), Notion.CLASSIC_R, 3)
    c = theorem5_coloring(g)
    cond = c.details["conditions"]
    assert cond["three_robust"] and cond["triangle_condition"]
    assert cond["proper_colors"] == 4 and not cond["monochromatic_robust"]
    assert c.guarantee is None
    assert any("counterexample" in n for n in c.notes)


def test_the_13_node_counterexample_refutes_only_any_proper_coloring():
    """The second Theorem 5 counterexample: its proper 5-coloring is not mono-chromatic
    robust, yet another 5-coloring is (as the README and reproduce docstring now say), so
    it does not refute "at most the chromatic number of colors"."""
    from rescon.design import design_coloring
    from rescon.experiments.reproduce import theorem5_counterexamples

    g = theorem5_counterexamples()["circulant8_k5"]
    assert not brute_holds(g, Notion.MONO)
    res = design_coloring(g, 5, "mono", seed=0)
    assert res.feasible is True and brute_holds(res.network, Notion.MONO)


def test_theorem5_conditions_reported():
    """A cycle is not 3-robust (certificate given); the octahedron has no triangle in a
    vertex neighbourhood (the vertex is named); K7 gets 7 colors and is mono robust."""
    c = theorem5_coloring(nx.cycle_graph(6))
    cond = c.details["conditions"]
    assert not cond["three_robust"] and cond["certificate"] is not None
    assert cond["vertex_without_triangle"] is not None
    c = theorem5_coloring(nx.octahedral_graph())
    assert c.details["conditions"]["vertex_without_triangle"] is not None
    c = theorem5_coloring(nx.complete_graph(7))
    assert c.details["conditions"]["proper_colors"] == 7
    assert str(c.guarantee) == "mono" and c.verify() is True
    for u, v in nx.complete_graph(7).edges:
        assert c.network.color_of(u) != c.network.color_of(v)


def test_mixed_growth_starts_from_the_smallest_seed_any_rule_allows():
    """rs=2,2 with 3 colors: rule iii starts from K3 (three colors), so mixed growth does
    not take rule i's K7; a too-small n then blames the seed, not a --start graph."""
    con = grow_rs_colored(2, 2, 6, rule="mixed", n_colors=3, seed=1)
    assert con.network.n == 6
    assert con.notes[0].startswith("seed: K3 ")
    with pytest.raises(GraphInputError, match="smaller than the seed graph"):
        grow_rs_colored(3, 3, 2, rule="mixed", n_colors=3, seed=1)


def test_growth_from_string_labels_keeps_label_types():
    """A start graph with string ids (as GraphML gives) grows string ids and colors that
    do not print like the start's, so the result writes to GraphML."""
    g = nx.complete_graph(["0", "1", "2"])
    nx.set_node_attributes(g, {"0": "0", "1": "1", "2": "2"}, "color")
    con = grow_rs_colored(2, 2, 10, rule="iii", n_colors=4, start=g, seed=3)
    labels = con.network.labels
    assert all(isinstance(v, str) for v in labels) and len({str(v) for v in labels}) == 10
    assert all(isinstance(c, str) for c in con.network.color_labels)


def test_seed_graph_and_theorem5_check_their_parameters():
    """seed_graph with 0 colors and theorem5_coloring with a negative time limit are
    one-line errors (they were a ZeroDivisionError and silently accepted)."""
    from rescon.design import seed_graph, theorem5_coloring

    with pytest.raises(GraphInputError, match="`n_colors` must be >= 1"):
        seed_graph("rs=2,2", 0)
    with pytest.raises(GraphInputError, match="time_limit"):
        theorem5_coloring(nx.complete_graph(5), time_limit=-1)


def test_growth_with_a_huge_number_of_colors_is_cheap():
    """New nodes draw from n_colors colors; a huge n_colors used to allocate one counter
    (and one label) per color: MemoryError at 10**11, minutes at 10**8."""
    c = grow_rs_colored(2, 2, 10, rule="iii", n_colors=10**11, seed=1)
    assert c.network.n == 10
    assert c.verify() is True
    colors = [c.network.to_networkx().nodes[v]["color"] for v in c.network.labels]
    assert len({str(x) for x in colors}) == len(set(colors))  # no two print alike


def test_a_rule_the_start_graph_cannot_take_says_what_it_needs():
    """Rule iii needs three colors: a two-color start is refused with that reason, not
    only its class sizes."""
    g = nx.complete_graph(4)
    nx.set_node_attributes(g, {0: "a", 1: "a", 2: "b", 3: "b"}, "color")
    with pytest.raises(GraphInputError) as info:
        grow_rs_colored(2, 2, 8, rule="iii", seed=0, start=g)
    msg = str(info.value)
    assert "cannot be applied to the start graph" in msg and "[2, 2] nodes" in msg
    assert "rule iii: nodes of three colors" in msg
