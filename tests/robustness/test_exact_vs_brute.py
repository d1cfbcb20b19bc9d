"""The exact engine against the plain 3^n brute force of ``tests/brute.py``.

Random colored graphs with n <= 9 nodes, directed and undirected, 1-6 colors; every
notion, every derived figure, and every certificate re-checked by the brute force.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from brute3n import (
    NOTIONS,
    BruteGraph,
    brute_check,
    brute_figures,
    brute_max_s,
    brute_one_color_classic,
    brute_violates_labels,
    params_of,
)
from graph_strategies import colored_graphs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rescon.network import as_network
from rescon.robustness import exact
from rescon.robustness.api import is_robust, max_s, robustness_report
from rescon.robustness.results import FIGURES

SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _params(draw_n):
    return st.tuples(
        st.sampled_from(NOTIONS), st.integers(1, draw_n + 1), st.integers(1, draw_n + 2)
    )


@settings(max_examples=1500, **SETTINGS)
@given(data=st.data())
def test_decision_matches_brute_force(data):
    """exact_check agrees with the 3^n enumeration on every notion and (r, s), and each
    violating pair it returns violates according to the brute force."""
    G = data.draw(colored_graphs(max_nodes=9))
    notion, r, s = data.draw(_params(G.number_of_nodes()))
    bg = BruteGraph(G)
    want, _ = brute_check(bg, notion, r, s)
    net = as_network(G)
    holds, pair = exact.exact_check(net, notion, r, s)
    assert holds == want
    if not holds:
        S1 = net.label_list(pair[0])
        S2 = net.label_list(pair[1])
        assert brute_violates_labels(bg, S1, S2, notion, r, s)
    else:
        assert pair is None


@settings(max_examples=600, **SETTINGS)
@given(G=colored_graphs(max_nodes=7))
def test_report_figures_match_brute_force(G):
    """Every derived figure of the exact report equals the brute-force scan (None =
    unbounded), and every figure's certificate breaks the figure's value + 1."""
    bg = BruteGraph(G)
    want = brute_figures(bg)
    rep = robustness_report(G, method="exact")
    got = {name: getattr(rep, name).value for name in FIGURES}
    got["monochromatic_robust"] = rep.monochromatic_robust
    assert got == want
    _assert_figure_certificates(bg, rep)


@settings(max_examples=40, **SETTINGS)
@given(G=colored_graphs(min_nodes=8, max_nodes=9))
def test_report_figures_match_brute_force_n8_n9(G):
    """As above at n = 8 and 9 (fewer examples: the brute force costs 3^n per check)."""
    bg = BruteGraph(G)
    want = brute_figures(bg)
    rep = robustness_report(G, method="exact")
    got = {name: getattr(rep, name).value for name in FIGURES}
    got["monochromatic_robust"] = rep.monochromatic_robust
    assert got == want
    _assert_figure_certificates(bg, rep)


def _assert_figure_certificates(bg: BruteGraph, rep) -> None:
    """Each finite figure carries a pair breaking value + 1 (SPEC: checkable "no")."""
    r = rep.classic_r
    checks = [
        (rep.classic_r, lambda v: ("classic_r", v + 1, 1)),
        (rep.classic_F_total, lambda v: ("classic_rs", v + 2, v + 2)),
        (rep.classic_F_local, lambda v: ("classic_r", 2 * v + 3, 1)),
        (rep.colored_r, lambda v: ("colored_r", v + 1, 1)),
        (rep.colored_F_total, lambda v: ("colored_rs", v + 2, v + 2)),
        (rep.colored_F_local, lambda v: ("colored_r", 2 * v + 3, 1)),
    ]
    if r.value:
        checks.append((rep.classic_s, lambda v: ("classic_rs", r.value, v + 1)))
    for fig, params in checks:
        assert fig.proven
        if fig.value is None:
            assert fig.certificate is None
            continue
        notion, rr, ss = params(fig.value)
        cert = fig.certificate
        assert cert is not None
        assert brute_violates_labels(bg, cert.S1, cert.S2, notion, rr, ss)


@settings(max_examples=300, **SETTINGS)
@given(data=st.data())
def test_max_s_matches_brute_force(data):
    """max_s at an arbitrary r (classic and with coloring) equals the brute-force scan."""
    G = data.draw(colored_graphs(max_nodes=7))
    n = G.number_of_nodes()
    r = data.draw(st.integers(1, n + 1))
    colored = data.draw(st.booleans())
    bg = BruteGraph(G)
    want = brute_max_s(bg, r, colored)
    fig = max_s(G, r, colored=colored, method="exact")
    assert fig.value == want
    if want is not None:
        notion = "colored_rs" if colored else "classic_rs"
        assert brute_violates_labels(
            bg, fig.certificate.S1, fig.certificate.S2, notion, r, want + 1
        )


@settings(max_examples=400, **SETTINGS)
@given(data=st.data())
def test_one_color_classic_pair_matches_brute_force(data):
    """one_color_classic_pair finds a pair violating classic (r, s) with valid nodes of one
    color exactly when the 3^n enumeration does (W-MSR under one-color adversaries)."""
    G = data.draw(colored_graphs(max_nodes=8))
    n = G.number_of_nodes()
    r = data.draw(st.integers(1, n + 1))
    s = data.draw(st.integers(1, n + 2))
    bg = BruteGraph(G)
    want = brute_one_color_classic(bg, r, s)
    net = as_network(G)
    pair = exact.one_color_classic_pair(net, r, s)
    assert (pair is None) == (want is None)
    if pair is not None:
        S1, S2 = net.label_list(pair[0]), net.label_list(pair[1])
        assert brute_violates_labels(bg, S1, S2, "classic_rs", r, s)
        X = bg.counting(bg.mask(S1), "classic_rs", r) | bg.counting(bg.mask(S2), "classic_rs", r)
        assert bg.n_colors_of(X) <= 1


@settings(max_examples=200, **SETTINGS)
@given(
    G=colored_graphs(max_nodes=8, labels="str"),
    notion=st.sampled_from(NOTIONS),
    r=st.integers(1, 5),
    s=st.integers(1, 5),
)
def test_is_robust_certificate_in_user_labels(G, notion, r, s):
    """is_robust answers with certificates in the user's (string) labels that the brute
    force confirms."""
    bg = BruteGraph(G)
    res = is_robust(G, notion, *params_of(notion, r, s), method="exact")
    want, _ = brute_check(bg, notion, r, s)
    assert res.holds == want and res.proven and res.method == "exact"
    if not want:
        assert all(isinstance(x, str) for x in res.certificate.S1 + res.certificate.S2)
        assert brute_violates_labels(bg, res.certificate.S1, res.certificate.S2, notion, r, s)


def test_brute_force_itself_on_hand_cases():
    """The brute force reproduces hand-checked facts, so that it can be trusted as oracle:
    the 4-cycle is 2-robust? no (two adjacent nodes vs the other two: each has 1 outside
    neighbour) but 1-robust; a single edge is 1-robust and not 2-robust."""
    bg = BruteGraph(nx.cycle_graph(4))
    assert brute_check(bg, "classic_r", 1)[0]
    holds, pair = brute_check(bg, "classic_r", 2)
    assert not holds and len(pair[0]) + len(pair[1]) >= 2
    bg = BruteGraph(nx.path_graph(2))
    assert brute_check(bg, "classic_r", 1)[0] and not brute_check(bg, "classic_r", 2)[0]


def _dense_colored(seed: int) -> nx.Graph:
    rng = np.random.default_rng(seed)
    n, p, k = int(rng.integers(6, 9)), float(rng.uniform(0.5, 0.95)), int(rng.integers(3, 6))
    G = nx.gnp_random_graph(n, p, seed=seed, directed=bool(seed % 2))
    nx.set_node_attributes(G, {v: int(rng.integers(0, k)) for v in G}, "color")
    return G


@pytest.mark.parametrize("seed", [15, 16, 82, 159])
def test_report_colored_r_where_it_differs_from_classic_r(seed):
    """Dense graphs with 3-5 colors whose colored r is finite and above the classic r
    (seeds found by search; 82 and 159 also differ in F_local): the random draws above
    almost never give one, so a report passing the classic r off as the colored one went
    unseen there."""
    G = _dense_colored(seed)
    bg = BruteGraph(G)
    want = brute_figures(bg)
    assert want["colored_r"] is not None and want["colored_r"] > want["classic_r"]
    rep = robustness_report(G, method="exact")
    got = {name: getattr(rep, name).value for name in FIGURES}
    got["monochromatic_robust"] = rep.monochromatic_robust
    assert got == want
    _assert_figure_certificates(bg, rep)
