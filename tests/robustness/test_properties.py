"""Structural properties of the notions (SPEC §2), checked with hypothesis on the engine."""

from __future__ import annotations

import networkx as nx
import pytest
from brute3n import params_of
from graph_strategies import colored_graphs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rescon.network import as_network
from rescon.robustness import _kernels, exact
from rescon.robustness.api import is_robust, robustness_report, verify_certificate

SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow])


@settings(max_examples=300, **SETTINGS)
@given(G=colored_graphs(max_nodes=9, max_colors=1), r=st.integers(1, 6), s=st.integers(1, 6))
def test_one_color_equals_classic(G, r, s):
    """With one color, (r, s) with coloring is classic (r, s) and r with coloring is classic
    r (SPEC §2, required test)."""
    assert is_robust(G, "colored_rs", r, s).holds == is_robust(G, "classic_rs", r, s).holds
    assert is_robust(G, "colored_r", r).holds == is_robust(G, "classic_r", r).holds
    rep = robustness_report(G)
    assert rep.colored_r.value == rep.classic_r.value or rep.nodes == 1
    assert rep.colored_F_total.value == rep.classic_F_total.value
    assert rep.colored_F_local.value == rep.classic_F_local.value


@settings(max_examples=300, **SETTINGS)
@given(G=colored_graphs(max_nodes=9, max_colors=2))
def test_two_colors_colored_r_equals_classic_r(G):
    """With at most two colors k <= 2 < 3, so r-robustness with coloring is classic
    r-robustness (SPEC §2)."""
    rep = robustness_report(G)
    assert rep.colored_r.value == rep.classic_r.value


@settings(max_examples=300, **SETTINGS)
@given(G=colored_graphs(min_nodes=2, max_nodes=9, max_colors=4))
def test_at_most_four_colors_never_monochromatic_robust(G):
    """With at most four colors no graph is mono-chromatic robust (split the colors into
    two pairs, SPEC §2 / Theorem 4); the certificate re-checks."""
    res = is_robust(G, "mono")
    assert res.holds is False
    assert verify_certificate(G, res.certificate, "mono")


@settings(max_examples=300, **SETTINGS)
@given(
    G=colored_graphs(min_nodes=4, max_nodes=9),
    notion=st.sampled_from(["classic_rs", "colored_rs"]),
    r=st.integers(1, 4),
    s=st.integers(1, 4),
)
def test_monotone_in_r_and_s(G, notion, r, s):
    """Robust at (r, s) implies robust at (r-1, s) and (r, s-1) (SPEC §2). Small r and s on
    four or more nodes, so that the premise holds often enough to matter."""
    if is_robust(G, notion, r, s).holds:
        if r > 1:
            assert is_robust(G, notion, r - 1, s).holds
        if s > 1:
            assert is_robust(G, notion, r, s - 1).holds


@settings(max_examples=200, **SETTINGS)
@given(
    G=colored_graphs(min_nodes=4, max_nodes=9),
    notion=st.sampled_from(["classic_r", "colored_r"]),
    r=st.integers(2, 5),
)
def test_monotone_in_r(G, notion, r):
    """r-robust implies (r-1)-robust, classic and with coloring."""
    if is_robust(G, notion, r).holds:
        assert is_robust(G, notion, r - 1).holds


@settings(max_examples=200, **SETTINGS)
@given(G=colored_graphs(min_nodes=4, max_nodes=9), r=st.integers(1, 4), s=st.integers(1, 4))
def test_coloring_only_helps(G, r, s):
    """Valid sets only grow with coloring, so classic robustness implies the colored one
    (Definitions 4, 5 extend the classic clauses)."""
    if is_robust(G, "classic_rs", r, s).holds:
        assert is_robust(G, "colored_rs", r, s).holds
    if is_robust(G, "classic_r", r).holds:
        assert is_robust(G, "colored_r", r).holds


@settings(max_examples=200, **SETTINGS)
@given(G=colored_graphs(max_nodes=9))
def test_rs_at_s1_is_r_robustness(G):
    """(r, 1)-robustness is r-robustness (classic): a pair fails s = 1 exactly when no node
    of either set counts."""
    rep = robustness_report(G)
    if rep.classic_r.value is not None:
        r = rep.classic_r.value
        assert is_robust(G, "classic_rs", r + 1, 1).holds is False
        if r >= 1:
            assert is_robust(G, "classic_rs", r, 1).holds


@settings(max_examples=200, **SETTINGS)
@given(G=colored_graphs(max_nodes=9), data=st.data())
def test_colored_r_at_n_is_mono(G, data):
    """r-robustness with coloring at r >= n is exactly mono-chromatic robustness (SPEC §2)."""
    n = G.number_of_nodes()
    r = data.draw(st.integers(n, n + 5))
    assert is_robust(G, "colored_r", r).holds == is_robust(G, "mono").holds


@pytest.mark.parametrize("block_bits,chunk,tile", [(2, 8, 32), (4, 32, 64), (6, 256, 1024)])
@settings(max_examples=25, **SETTINGS)
@given(G=colored_graphs(min_nodes=10, max_nodes=14, max_colors=4), data=st.data())
def test_blocked_layout_settings_agree(block_bits, chunk, tile, G, data):
    """The engine gives the same answers whatever the lane width and cache-block sizes
    (n = 10-14 with small blocks exercises the high-bit paths of the kernels); every
    certificate re-checks with the plain checker."""
    notion = data.draw(
        st.sampled_from(["classic_r", "classic_rs", "colored_rs", "colored_r", "mono"])
    )
    r = data.draw(st.integers(1, 6))
    s = data.draw(st.integers(1, 6))
    net = as_network(G)
    want = exact.exact_check(net, notion, r, s)[0]
    saved = (exact.BLOCK_BITS, _kernels.CHUNK, _kernels.TILE)
    try:
        exact.BLOCK_BITS, _kernels.CHUNK, _kernels.TILE = block_bits, chunk, tile
        res = exact.check(net, notion, r, s)
        rep = exact.report(net)
    finally:
        exact.BLOCK_BITS, _kernels.CHUNK, _kernels.TILE = saved
    assert res.holds == want
    if not want:
        assert verify_certificate(net, res.certificate, notion, *params_of(notion, r, s))
    assert _values(rep) == _values(exact.report(net))


def _values(rep) -> dict:
    """Figure values of a report (certificates may legitimately differ)."""
    out = {k: f.value for k, f in rep.figures().items()}
    out["mono"] = rep.monochromatic_robust
    return out


def test_medium_graph_blocks_agree():
    """At n = 18 (arrays past one cache chunk) the default and a small lane width agree on
    the full report of a random colored graph."""
    G = nx.gnm_random_graph(18, 54, seed=3)
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    net = as_network(G)
    base = exact.report(net)
    saved = exact.BLOCK_BITS
    try:
        exact.BLOCK_BITS = 3
        other = exact.report(net)
    finally:
        exact.BLOCK_BITS = saved
    assert _values(base) == _values(other)
    for fig in other.figures().values():
        assert fig.proven


def test_verify_certificate_keeps_true_and_1_apart_as_the_engines_do():
    """Colors True and 1 are two colors to the engines (K5 colored True, 1, 2, 3, 4 is
    mono-chromatic robust) but equal in Python: verify_certificate compared the labels
    and "verified" a mono pair of that robust graph."""
    import networkx as nx

    G = nx.complete_graph(5)
    nx.set_node_attributes(G, {0: True, 1: 1, 2: 2, 3: 3, 4: 4}, "color")
    assert is_robust(G, "mono").holds
    assert not verify_certificate(G, ([0, 1, 2], [3, 4]), "mono")


def test_a_report_proving_mono_robustness_closes_colored_r_as_unbounded():
    """Colored max r is unbounded exactly when mono-chromatic robust (SPEC §2): a report
    whose mono decision held while the colored r search was left open said
    monochromatic_robust=True next to an open colored r (a time-dependent CP-SAT case,
    forced here by a decision oracle that never answers)."""
    import networkx as nx

    from rescon.network import as_network
    from rescon.robustness import _ip_common as ipc

    G = nx.complete_graph(6)
    nx.set_node_attributes(G, dict(enumerate(range(6))), "color")
    rep = ipc.build_report(
        as_network(G),
        method="cpsat",
        decide=lambda notion, r, s, tl, hint: (ipc.UNKNOWN, None),
        pairs=[],
        clock=ipc.Clock(5.0),
        progress=False,
        mono_decide=lambda tl: (ipc.HOLDS, None),
    )
    assert rep.monochromatic_robust is True
    assert rep.colored_r.proven and rep.colored_r.value is None
    assert rep.colored_F_local.proven and rep.colored_F_local.value is None
