"""The integer-programming models must be right on their own, not only behind the heuristics.

In the backends' ``check`` and ``report`` the heuristic pairs come first: they usually
find the violating pair, so a solver is mostly asked to *prove* that a notion holds one
step below a known pair. A model that is too weak (a missing row: the solver returns a
pair that does not violate) or too strong (a wrong redundant row or symmetry-breaking
row: the solver proves a notion that does not hold) is then rarely exercised on small
graphs. These tests ask the bare models (``decide``, no hint) every question.
"""

from __future__ import annotations

import random

import networkx as nx
import pytest
from brute3n import BruteGraph, brute_violates_labels

from rescon.network import as_network
from rescon.robustness import _ip_common as ipc
from rescon.robustness import cpsat, exact, heuristic, milp
from rescon.robustness.notions import Notion
from rescon.robustness.results import FIGURES as FIGS


def _all_params(n):
    for notion in Notion:
        for r in range(1, n + 2) if notion.uses_r else [1]:
            for s in range(1, n + 2) if notion.uses_s else [1]:
                yield notion, r, s


def _sweep(backend, G):
    """Every decision of the bare model on G equals the exact engine's; pairs violate."""
    net = as_network(G)
    gd = ipc.GraphData.of(net)
    bg = BruteGraph(G)
    for notion, r, s in _all_params(net.n):
        want, _ = exact.exact_check(net, notion, r, s)
        status, pair = backend.decide(gd, notion, r, s)
        assert status == (ipc.HOLDS if want else ipc.VIOLATED), (notion.value, r, s)
        if pair is not None:
            cert = ipc.to_certificate(gd, pair)
            assert brute_violates_labels(bg, cert.S1, cert.S2, notion.value, r, s)


def _random_graph(seed, n_lo=3, n_hi=7, max_colors=6):
    rnd = random.Random(seed)
    n = rnd.randint(n_lo, n_hi)
    G = nx.gnp_random_graph(
        n, rnd.choice([0.3, 0.5, 0.7, 0.9, 1.0]), seed=seed, directed=seed % 3 == 0
    )
    C = rnd.randint(1, max_colors)
    nx.set_node_attributes(G, {v: rnd.randrange(C) for v in G}, "color")
    return G


@pytest.mark.parametrize("seed", range(24))
def test_cpsat_model_decides_every_question_like_exact(seed):
    _sweep(cpsat, _random_graph(seed))


@pytest.mark.parametrize("seed", range(6))
def test_milp_model_decides_every_question_like_exact(seed):
    _sweep(milp, _random_graph(seed, n_hi=6))


def test_colored_rs_model_keeps_the_valid_set_monochromatic_at_s_3():
    """(2, 3) with coloring holds on K4 minus an edge colored 0, 1, 0, 1: the pairs with
    two valid nodes have them in two colors. The model must not return one of them."""
    G = nx.Graph([(0, 1), (0, 2), (0, 3), (1, 2), (1, 3)])
    nx.set_node_attributes(G, {0: 0, 1: 1, 2: 0, 3: 1}, "color")
    _sweep(cpsat, G)
    _sweep(milp, G)


def test_rotation_symmetry_is_only_used_when_it_preserves_colors():
    """A 7-cycle listed as circulant(7, [2]) is rotation invariant as a graph but not with
    these colors: pinning node 0 into S1 loses every pair breaking colored (1, 5)."""
    G = nx.circulant_graph(7, [2])
    nx.set_node_attributes(G, {0: 2, 1: 4, 2: 4, 3: 0, 4: 0, 5: 4, 6: 4}, "color")
    net = as_network(G)
    gd = ipc.GraphData.of(net)
    want, _ = exact.exact_check(net, Notion.COLORED_RS, 1, 5)
    assert want is False
    assert cpsat.decide(gd, Notion.COLORED_RS, 1, 5)[0] == ipc.VIOLATED
    _sweep(cpsat, G)


@pytest.mark.parametrize("seed", range(40))
def test_colored_circulants_with_random_colors(seed):
    rnd = random.Random(seed)
    n = rnd.randint(5, 9)
    offs = sorted(rnd.sample(range(1, n // 2 + 1), rnd.randint(1, min(3, n // 2))))
    G = nx.circulant_graph(n, offs)
    nx.set_node_attributes(G, {v: rnd.randrange(rnd.randint(2, 6)) for v in G}, "color")
    net = as_network(G)
    gd = ipc.GraphData.of(net)
    for notion in (Notion.COLORED_R, Notion.COLORED_RS, Notion.MONO):
        for _, r, s in (p for p in _all_params(n) if p[0] is notion):
            want, _ = exact.exact_check(net, notion, r, s)
            status, _ = cpsat.decide(gd, notion, r, s)
            assert status == (ipc.HOLDS if want else ipc.VIOLATED), (notion.value, r, s)


@pytest.fixture
def no_heuristics(monkeypatch):
    """Every heuristic pair source returns nothing: the solver has to do all the work."""
    monkeypatch.setattr(heuristic, "all_pairs", lambda *a, **k: [])
    monkeypatch.setattr(heuristic, "candidate_pairs", lambda *a, **k: [])
    monkeypatch.setattr(heuristic, "figure_pairs", lambda *a, **k: [])
    monkeypatch.setattr(heuristic, "find_pair", lambda *a, **k: None)
    monkeypatch.setattr(heuristic, "intensify_classic_r", lambda *a, **k: [])


@pytest.mark.parametrize("seed", range(20))
def test_cpsat_report_without_heuristic_pairs_equals_exact(no_heuristics, seed):
    """With no heuristic pair to start from, the CP-SAT report (its searches, its lower
    bounds, its models) still gives the exact figures."""
    net = as_network(_random_graph(seed, n_lo=2, n_hi=9))
    got, want = cpsat.report(net), exact.report(net)
    for name in FIGS:
        g, w = getattr(got, name), getattr(want, name)
        assert (g.value, g.proven) == (w.value, w.proven), name
    assert got.monochromatic_robust == want.monochromatic_robust


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.parametrize("backend", [cpsat, milp])
def test_checks_without_heuristic_pairs_equal_exact(no_heuristics, backend, seed):
    """``check`` with the pair searches switched off: the exact answer for every
    parameter, including r >= n and s > n (clamped by ``effective_params``)."""
    net = as_network(_random_graph(100 + seed, n_lo=2, n_hi=6))
    for notion, r, s in _all_params(net.n):
        want = exact.check(net, notion, r, s)
        got = backend.check(net, notion, r, s)
        assert got.holds == want.holds and got.proven, (notion.value, r, s)
