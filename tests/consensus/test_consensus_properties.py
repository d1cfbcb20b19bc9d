"""Properties of W-MSR / RCP-C (SPEC §3; Theorem 1 of the paper; LeBlanc et al. 2013)."""

from __future__ import annotations

import itertools

import networkx as nx
import numpy as np
import pytest
from brute3n import BruteGraph, brute_check, brute_one_color_classic
from graph_strategies import colored_graphs
from hypothesis import given, settings
from hypothesis import strategies as st

from rescon.consensus import CallableAttack, simulate, worst_case_attack
from rescon.consensus.batch import draw_adversaries
from rescon.network import as_network
from rescon.robustness.api import is_robust

ALL_ATTACKS = [
    "constant:value=1e300",
    "extremes",
    "oscillating",
    "ramp:rate=50",
    "random",
    "hold",
    "nonfinite:value=nan",
    "nonfinite:value=inf",
    "nonfinite:value=-inf",
    "nonfinite:value=mixed",
    "split:high=1e9,low=-1e9",
    "split:by=initial",
]


def byz_nonfinite(t, ctx):
    pick = np.array([np.inf, -np.inf, np.nan, 1e308, -1e308])
    k = (t + ctx.edge_sender + 2 * ctx.edge_receiver) % 5
    return np.repeat(pick[k][:, None], ctx.d, axis=1)


@settings(max_examples=120, deadline=None)
@given(
    colored_graphs(min_nodes=2, max_nodes=9),
    st.integers(0, 3),
    st.sampled_from(["total", "local"]),
    st.sampled_from(["wmsr", "rcpc"]),
    st.sampled_from([*ALL_ATTACKS, "byz-callable"]),
    st.booleans(),
    st.integers(0, 2**31),
)
def test_safety_holds_within_the_threat_model(G, F, model, algorithm, attack, byz, seed):
    """Normal values never leave [m(0), M(0)] and stay finite, for any graph and any attack
    (incl. inf/NaN, Byzantine) when the adversaries meet the threat model (SPEC §3)."""
    net = as_network(G)
    rng = np.random.default_rng(seed)
    adv = draw_adversaries(net, F, model, rng)
    labels = [net.labels[int(i)] for i in adv]
    if attack == "byz-callable":
        attack, byz = CallableAttack(byz_nonfinite, per_edge=True), True
    res = simulate(
        G,
        algorithm=algorithm,
        F=F,
        adversaries=labels,
        model=model,
        attack=attack,
        byzantine=byz or None,
        steps=25,
        seed=seed,
    )
    assert res.safety_held, res.first_violation
    normal = res.trajectories[:, res.normal_mask]
    assert np.isfinite(normal).all()
    assert (normal >= res.initial_min).all() and (normal <= res.initial_max).all()


@settings(max_examples=60, deadline=None)
@given(
    colored_graphs(min_nodes=2, max_nodes=9, max_colors=1),
    st.integers(0, 3),
    st.sampled_from(["extremes", "random", "split", "oscillating"]),
    st.integers(0, 99),
)
def test_one_color_rcpc_equals_wmsr(G, F, attack, seed):
    """With one color RCP-C's only group is the whole R̄ / R̲, so it is W-MSR (Sec. 4)."""
    net = as_network(G)
    adv = [
        net.labels[int(i)] for i in draw_adversaries(net, F, "total", np.random.default_rng(seed))
    ]
    runs = [
        simulate(G, algorithm=a, F=F, adversaries=adv, attack=attack, steps=20, seed=seed)
        for a in ("rcpc", "wmsr")
    ]
    np.testing.assert_array_equal(runs[0].trajectories, runs[1].trajectories)


@st.composite
def dense_colored(draw):
    n = draw(st.integers(3, 7))
    pairs = list(itertools.combinations(range(n), 2))
    removed = draw(st.sets(st.sampled_from(pairs), max_size=max(1, len(pairs) // 3)))
    G = nx.Graph()
    G.add_nodes_from(range(n))
    G.add_edges_from(p for p in pairs if p not in removed)
    colors = draw(st.lists(st.integers(0, 2), min_size=n, max_size=n))
    nx.set_node_attributes(G, dict(enumerate(colors)), "color")
    return G


MALICIOUS = [
    "constant:value=1000",
    "extremes",
    "oscillating:amplitude=5,period=3",
    "ramp",
    "random:low=-10,high=10",
    "nonfinite:value=mixed",
    "hold",
]


@settings(max_examples=40, deadline=None)
@given(dense_colored(), st.integers(1, 2), st.integers(0, 2**31))
def test_theorem_1a_both_directions(G, F, seed):
    """Theorem 1a: where the engine proves (F+1,F+1)-robustness with coloring, RCP-C reaches
    agreement for every malicious F-total attack tried (and no worst-case attack exists);
    where it does not hold, the certificate attack blocks agreement forever."""
    check = is_robust(G, "colored_rs", F + 1, F + 1)
    assert check.proven
    wc = worst_case_attack(G, F)
    if check.holds:
        assert wc is None
        net = as_network(G)
        rng = np.random.default_rng(seed)
        for attack in MALICIOUS:
            adv = [net.labels[int(i)] for i in draw_adversaries(net, F, "total", rng)]
            res = simulate(
                G,
                algorithm="rcpc",
                F=F,
                adversaries=adv,
                attack=attack,
                steps=3000,
                tol=1e-6,
                early_stop=True,
                seed=seed,
            )
            assert res.agreement, (attack, adv, res.final_spread)
    else:
        assert wc is not None and len(wc.adversaries) <= F and wc.one_color
        res = wc.simulate(G, steps=300)
        assert res.safety_held and not res.agreement
        assert res.final_spread >= wc.b - wc.a


def test_worst_case_from_brute_force_pairs_blocks_both_algorithms():
    """The certificate attack built from a brute-force pair keeps RCP-C (colored pair) and
    W-MSR (classic pair) apart: S1 stays at a and S2 at b (Theorem 1a necessity). F = 2
    too, where a node can count by its outside colors alone (d = 2 < r = 3, two colors):
    an attack that missed such a node would let the sets meet."""
    rng = np.random.default_rng(11)
    found = by_colors = 0
    for trial in range(40):
        G = nx.gnp_random_graph(7, 0.55 if trial % 2 else 0.7, seed=trial)
        nx.set_node_attributes(G, {v: int(rng.integers(3)) for v in G}, "color")
        bg = BruteGraph(G)
        for F in (1, 2):
            for alg, notion in (("rcpc", "colored_rs"), ("wmsr", "classic_rs")):
                holds, pair = brute_check(bg, notion, F + 1, F + 1)
                if holds:
                    continue
                found += 1
                masks = [bg.mask(S) for S in pair]
                colored_only = [
                    bg.counting(m, "colored_rs", F + 1) & ~bg.counting(m, "classic_rs", F + 1)
                    for m in masks
                ]
                by_colors += notion == "colored_rs" and any(colored_only)
                wc = worst_case_attack(G, F, algorithm=alg, certificate=[sorted(S) for S in pair])
                res = wc.simulate(G, steps=200)
                assert not res.agreement and res.safety_held
                T = res.trajectories
                normal1 = [i for i in sorted(pair[0]) if i not in wc.adversaries]
                normal2 = [i for i in sorted(pair[1]) if i not in wc.adversaries]
                assert (T[:, normal1] == wc.a).all() and (T[:, normal2] == wc.b).all()
    assert found >= 20 and by_colors >= 3, (found, by_colors)


def test_wmsr_worst_case_uses_one_color_whenever_a_one_color_pair_exists():
    """W-MSR's worst case picks adversaries of one color whenever some classic (F+1, F+1)
    violating pair has one-color valid nodes (brute force), whatever the node order; the
    attack then blocks W-MSR inside the paper's threat model."""
    rng = np.random.default_rng(5)
    seen = 0
    for trial in range(60):
        G = nx.gnp_random_graph(7, 0.6, seed=100 + trial)
        nx.set_node_attributes(G, {v: int(rng.integers(3)) for v in G}, "color")
        F = 1 + trial % 2
        bg = BruteGraph(G)
        brute = brute_one_color_classic(bg, F + 1, F + 1)
        wc = worst_case_attack(G, F, algorithm="wmsr")
        if wc is None:
            assert brute_check(bg, "classic_rs", F + 1, F + 1)[0]
            continue
        assert wc.one_color == (brute is not None)
        if wc.one_color:
            seen += 1
            res = wc.simulate(G, steps=200, allow_any_adversaries=False)
            assert not res.agreement and res.safety_held
    assert seen >= 10


def test_rcpc_tolerates_what_wmsr_cannot_on_a_colored_graph():
    """Step 3 of RCP-C (Sec. 4): of R̄, only the color group holding the maximum is dropped,
    so RCP-C keeps a value of another color that W-MSR drops."""
    # node 0 (x=0) hears 1 (color A, 1.0) and 2 (color B, 0.8); F = 2
    G = nx.Graph([(0, 1), (0, 2)])
    nx.set_node_attributes(G, {0: "A", 1: "A", 2: "B"}, "color")
    init = {0: 0.0, 1: 1.0, 2: 0.8}
    w = simulate(G, algorithm="wmsr", F=2, init=init, steps=1).trajectories[1, 0]
    r = simulate(G, algorithm="rcpc", F=2, init=init, steps=1).trajectories[1, 0]
    assert w == 0.0  # both values above x_0 are in R̄ and dropped
    assert r == (0.0 + 0.8) / 2  # only the group holding the max (color A) is dropped


@pytest.mark.parametrize(("F", "n_range"), [(1, (5, 9)), (2, (8, 12))])
def test_theorem_1b_local_model_agreement(F, n_range):
    """Theorem 1b: on graphs the engine proves (2F+1)-robust with coloring, RCP-C reaches
    agreement under F-local malicious adversaries (maximal one-color sets, several attacks).
    At F = 2 only graphs that are not classic 5-robust count, so the colors carry the
    hypothesis (at F = 1 colored 3-robustness is classic 3-robustness)."""
    r = 2 * F + 1
    rng = np.random.default_rng(21)
    checked = 0
    for trial in range(200):
        if checked >= 8:
            break
        n = int(rng.integers(*n_range))
        G = nx.gnp_random_graph(n, 0.8, seed=trial)
        nx.set_node_attributes(G, {v: int(rng.integers(3)) for v in G}, "color")
        check = is_robust(G, "colored_r", r)
        if not check.holds or (F > 1 and is_robust(G, "classic_r", r).holds):
            continue
        checked += 1
        net = as_network(G)
        for attack in ("extremes", "random:low=-50,high=50", "nonfinite:value=mixed"):
            adv = [net.labels[int(i)] for i in draw_adversaries(net, F, "local", rng)]
            res = simulate(
                G,
                F=F,
                model="local",
                adversaries=adv,
                attack=attack,
                steps=3000,
                tol=1e-6,
                early_stop=True,
                seed=trial,
            )
            assert res.agreement and res.safety_held, (trial, attack, adv)
    assert checked >= 8


@settings(max_examples=40, deadline=None)
@given(
    st.integers(18, 30),
    st.integers(0, 4),
    st.sampled_from(["wmsr", "rcpc"]),
    st.booleans(),
    st.integers(0, 2**31),
)
def test_huge_finite_states_average_as_their_scaled_copies(n, F, algorithm, weighted, seed):
    """The rule is scale invariant: states near the float64 limit (whose plain sums
    overflow) give exactly 2^1020 times the trajectory of the unscaled states, since the
    kernels then sum by an exact power of two; W-MSR and RCP-C, uniform or user weights."""
    G = nx.complete_graph(n)
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    init = np.random.default_rng(seed).uniform(0.5, 1.5, n)
    W = np.full((n, n), 1.0 / n) if weighted else None
    runs = [
        simulate(
            G, algorithm=algorithm, F=F, adversaries=[], steps=3, init=init * k, weights=W
        ).trajectories
        for k in (1.0, 2.0**1020)
    ]
    assert np.isfinite(runs[1]).all()
    assert np.array_equal(np.asarray(runs[1]), np.asarray(runs[0]) * 2.0**1020)


def test_wmsr_one_color_fallback_past_the_exact_size_uses_a_colored_pair(monkeypatch):
    """Past the exact pass's size the one-color W-MSR search takes a pair violating
    (F+1, F+1) with coloring; its classic valid nodes share one color, so the attack it
    builds blocks W-MSR inside the one-color threat model (forced here on 7 nodes, F = 2,
    where engine certificates needing two colors occur; a method other than the exact one,
    which would run the exact pass at any size it allows)."""
    from rescon.consensus import worst_case as W
    from rescon.robustness import api

    monkeypatch.setattr(api, "AUTO_EXACT_MAX_NODES", 3)
    found = []
    real = W._one_color_wmsr_pair

    def spy(*args):
        pair = real(*args)
        found.append(pair)
        return pair

    monkeypatch.setattr(W, "_one_color_wmsr_pair", spy)
    rng = np.random.default_rng(9)
    used = 0
    for trial in range(120):
        G = nx.gnp_random_graph(7, 0.7, seed=300 + trial)
        nx.set_node_attributes(G, {v: int(rng.integers(2)) for v in G}, "color")
        before = len(found)
        wc = worst_case_attack(G, 2, algorithm="wmsr", method="cpsat")
        if len(found) == before or found[-1] is None:
            continue
        used += 1
        assert wc.one_color and len(wc.adversaries) <= 2
        res = wc.simulate(G, steps=200, allow_any_adversaries=False)
        assert not res.agreement and res.safety_held
    assert used >= 3


def test_wmsr_one_color_search_runs_the_exact_pass_wherever_the_method_is_exact(monkeypatch):
    """Past AUTO_EXACT_MAX_NODES, a method resolving to the exact engine (method="exact",
    or "auto" on a dense graph up to 30 nodes) still gets the exact one-color pass, which
    finds a one-color blocking pair whenever one exists."""
    from rescon.consensus import worst_case as W
    from rescon.robustness import api, exact

    monkeypatch.setattr(api, "AUTO_EXACT_MAX_NODES", 3)
    calls = []
    real = exact.one_color_classic_pair

    def spy(*args):
        calls.append(args)
        return real(*args)

    monkeypatch.setattr(exact, "one_color_classic_pair", spy)
    dense = as_network(nx.gnp_random_graph(7, 0.9, seed=1))
    assert api.is_dense(dense)
    for method in ("exact", "auto"):
        W._one_color_wmsr_pair(dense, 3, method, None)
    assert len(calls) == 2
    W._one_color_wmsr_pair(dense, 3, "cpsat", None)
    assert len(calls) == 2
