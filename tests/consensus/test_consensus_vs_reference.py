"""The numba kernels against the plain per-node Python twin (``reference.py``), SPEC §3.

Trajectories of every normal node must agree to 1e-12 on random graphs, colorings,
adversary sets and attacks (malicious and Byzantine), with uniform and user weights, vector
states and time-varying graphs.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
from consensus_reference import run as ref_run
from graph_strategies import colored_graphs
from hypothesis import given, settings
from hypothesis import strategies as st

from rescon.consensus import CallableAttack, TimeVaryingNetwork, simulate
from rescon.network import as_network

MALICIOUS = [
    "constant:value=1000",
    "extremes",
    "oscillating:amplitude=3,period=4",
    "ramp",
    "random:low=-2,high=3",
    "hold",
    "nonfinite:value=mixed",
    "constant:value=0.5",
]
STEPS = 12


def in_nbrs(net):
    return {i: [int(j) for j in net.in_neighbors(i)] for i in range(net.n)}


def reference_normal(algorithm, net, init, adv, F, steps, sent, *, weights=None, graphs=None):
    """The twin's trajectories of the normal nodes, shape (steps + 1, #normal), and their
    indices; ``graphs`` (in-neighbour dicts used periodically) replaces ``net``'s edges."""
    ref = ref_run(
        algorithm,
        in_nbrs(net) if graphs is None else None,
        {i: int(c) for i, c in enumerate(net.colors)},
        dict(enumerate(init)),
        set(adv),
        F,
        steps,
        sent,
        weights=weights,
        graphs=graphs,
    )
    normal = [i for i in range(net.n) if i not in adv]
    return normal, np.array([[row[i] for i in normal] for row in ref])


def edge_value(t, j, i):
    """Deterministic per-edge Byzantine value, including non-finite ones."""
    k = (7 * t + 13 * j + 5 * i) % 11
    if k == 0:
        return math.inf
    if k == 1:
        return math.nan
    if k == 2:
        return -math.inf
    return 4.0 * math.sin(1.7 * t + 0.9 * j - 0.4 * i)


def byz_fn(t, ctx):
    return np.array(
        [
            [edge_value(t, int(j), int(i))] * ctx.d
            for j, i in zip(ctx.edge_sender, ctx.edge_receiver, strict=True)
        ]
    ).reshape(-1, ctx.d)


@st.composite
def scenarios(draw):
    G = draw(colored_graphs(min_nodes=2, max_nodes=9))
    n = G.number_of_nodes()
    adv = sorted(draw(st.sets(st.integers(0, n - 1), max_size=n - 1)))
    ints = draw(st.booleans())
    init = draw(st.lists(st.integers(0, 3) if ints else st.floats(-5, 5), min_size=n, max_size=n))
    return G, adv, [float(v) for v in init]


@settings(max_examples=80, deadline=None)
@given(
    scenarios(), st.integers(0, 3), st.sampled_from(["wmsr", "rcpc"]), st.sampled_from(MALICIOUS)
)
def test_malicious_trajectories_match_reference(scn, F, algorithm, attack):
    """Malicious attacks (incl. random and non-finite): kernel == per-node Python, 1e-12."""
    G, adv, init = scn
    net = as_network(G)
    res = simulate(
        G,
        algorithm=algorithm,
        F=F,
        adversaries=adv,
        attack=attack,
        init=init,
        steps=STEPS,
        seed=3,
        allow_any_adversaries=True,
    )
    T = res.trajectories

    def sent(t, j, i, x):
        return float(T[t, j])

    normal, want = reference_normal(algorithm, net, init, adv, F, STEPS, sent)
    np.testing.assert_allclose(T[:, normal], want, rtol=0, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(scenarios(), st.integers(0, 3), st.sampled_from(["wmsr", "rcpc"]), st.booleans())
def test_byzantine_trajectories_match_reference(scn, F, algorithm, use_split):
    """Byzantine attacks (per-edge values with inf/NaN; the split attack) match the twin."""
    G, adv, init = scn
    net = as_network(G)
    attack = "split:high=5,low=-5" if use_split else CallableAttack(byz_fn, per_edge=True)
    res = simulate(
        G,
        algorithm=algorithm,
        F=F,
        adversaries=adv,
        attack=attack,
        init=init,
        steps=STEPS,
        byzantine=True,
        allow_any_adversaries=True,
    )
    normal = [i for i in range(net.n) if i not in adv]

    def sent(t, j, i, x):
        if not use_split:
            return edge_value(t, j, i)
        med = float(np.median([x[k] for k in normal]))
        return 5.0 if x[i] >= med else -5.0

    _, want = reference_normal(algorithm, net, init, adv, F, STEPS, sent)
    np.testing.assert_allclose(res.trajectories[:, normal], want, rtol=0, atol=1e-12)
    assert np.isnan(res.trajectories[:, adv]).all()


@settings(max_examples=40, deadline=None)
@given(
    scenarios(),
    st.integers(0, 2),
    st.sampled_from(["wmsr", "rcpc"]),
    st.lists(st.floats(0.1, 5.0), min_size=100, max_size=100),
)
def test_user_weights_match_reference(scn, F, algorithm, raw):
    """User weights (renormalised over the kept set each round) match the twin."""
    G, adv, init = scn
    net = as_network(G)
    n = net.n
    W = np.zeros((n, n))
    it = iter(raw * 2)
    for i in range(n):
        for j in [i, *net.in_neighbors(i).tolist()]:
            W[i, j] = next(it)
        W[i] /= W[i].sum()
    res = simulate(
        G,
        algorithm=algorithm,
        F=F,
        adversaries=adv,
        attack="extremes",
        init=init,
        steps=STEPS,
        weights=W,
        allow_any_adversaries=True,
    )
    T = res.trajectories
    wd = {i: {j: float(W[i, j]) for j in range(n) if W[i, j] > 0} for i in range(n)}
    normal, want = reference_normal(
        algorithm, net, init, adv, F, STEPS, lambda t, j, i, x: float(T[t, j]), weights=wd
    )
    np.testing.assert_allclose(T[:, normal], want, rtol=0, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(
    scenarios(),
    st.integers(0, 3),
    st.sampled_from(["wmsr", "rcpc"]),
    st.lists(st.floats(-3, 3), min_size=9, max_size=9),
)
def test_vector_states_filter_coordinatewise(scn, F, algorithm, second):
    """Vector states: each coordinate evolves as its own scalar run (Byzantine per edge)."""
    G, adv, init = scn
    n = len(init)
    X = np.column_stack([init, second[:n]])
    attack = CallableAttack(byz_fn, per_edge=True)
    res = simulate(
        G,
        algorithm=algorithm,
        F=F,
        adversaries=adv,
        attack=attack,
        init=X,
        steps=STEPS,
        byzantine=True,
        allow_any_adversaries=True,
    )
    assert res.trajectories.shape == (STEPS + 1, n, 2)
    for c in range(2):
        one = simulate(
            G,
            algorithm=algorithm,
            F=F,
            adversaries=adv,
            attack=attack,
            init=X[:, c],
            steps=STEPS,
            byzantine=True,
            allow_any_adversaries=True,
        )
        normal = ~np.isnan(one.trajectories[0])
        np.testing.assert_allclose(
            res.trajectories[:, normal, c], one.trajectories[:, normal], rtol=0, atol=1e-12
        )


@settings(max_examples=40, deadline=None)
@given(
    scenarios(),
    colored_graphs(min_nodes=9, max_nodes=9),
    st.integers(0, 2),
    st.sampled_from(["wmsr", "rcpc"]),
    st.booleans(),
)
def test_time_varying_periodic_matches_reference(scn, H, F, algorithm, byzantine):
    """A periodic sequence of two graphs: round t uses graph t mod 2; colors stay put;
    Byzantine per-edge values follow the edges of the current graph."""
    G, adv, init = scn
    n = G.number_of_nodes()
    G2 = nx.DiGraph() if G.is_directed() else nx.Graph()
    G2.add_nodes_from(G.nodes)
    G2.add_edges_from((u, v) for u, v in H.edges() if u < n and v < n)
    tv = TimeVaryingNetwork([G, G2])
    attack = CallableAttack(byz_fn, per_edge=True) if byzantine else "oscillating"
    res = simulate(
        tv,
        algorithm=algorithm,
        F=F,
        adversaries=adv,
        attack=attack,
        init=init,
        steps=STEPS,
        allow_any_adversaries=True,
    )
    T = res.trajectories
    base = as_network(G)
    graphs = [in_nbrs(base), in_nbrs(as_network(G2))]

    def sent(t, j, i, x):
        return edge_value(t, j, i) if byzantine else float(T[t, j])

    normal, want = reference_normal(algorithm, base, init, adv, F, STEPS, sent, graphs=graphs)
    np.testing.assert_allclose(T[:, normal], want, rtol=0, atol=1e-12)


def test_large_F_and_high_degree_match_reference():
    """F larger than 2 (the general min/max network) on denser graphs matches the twin."""
    rng = np.random.default_rng(5)
    for trial in range(6):
        G = nx.gnp_random_graph(30, 0.5, seed=trial, directed=trial % 2 == 1)
        for v in G:
            G.nodes[v]["color"] = int(rng.integers(3))
        net = as_network(G)
        adv = sorted(rng.choice(30, size=6, replace=False).tolist())
        init = rng.integers(0, 5, 30).astype(float).tolist()
        F = int(rng.integers(3, 9))
        alg = "rcpc" if trial % 2 else "wmsr"
        res = simulate(
            G,
            algorithm=alg,
            F=F,
            adversaries=adv,
            attack="random:low=-3,high=8",
            init=init,
            steps=8,
            seed=trial,
            allow_any_adversaries=True,
        )
        T = res.trajectories
        normal, want = reference_normal(
            alg, net, init, adv, F, 8, lambda t, j, i, x, T=T: float(T[t, j])
        )
        np.testing.assert_allclose(T[:, normal], want, rtol=0, atol=1e-12)


def test_reference_rule_does_not_overflow_on_huge_finite_states():
    """The plain rule averages 1.7e308, -1.7e308 and 1e308 to 1e308 / 3, as the kernels
    do, instead of overflowing the sum (SPEC §3: the average of the kept values)."""
    from rescon.consensus.algorithms import reference_update

    got = reference_update("wmsr", 1.7e308, [-1.7e308, 1e308], [0, 0], 0)
    assert got == pytest.approx(1e308 / 3, rel=1e-15)


def test_kernels_run_as_plain_python_read_inside_their_arrays():
    """Compiled numba code does not check bounds, so a read past an array goes unseen as
    long as the value read is masked out (the F <= 2 RCP-C path read one color past the
    end for an isolated last node). With NUMBA_DISABLE_JIT=1 the kernels run as Python,
    where such a read is an IndexError: every path runs there on graphs with isolated
    nodes and must give the compiled results."""
    import json
    import os
    import subprocess
    import sys

    cases = [
        (algorithm, F, byz, edges)
        for algorithm in ("wmsr", "rcpc")
        for F in (0, 1, 2, 3)
        for byz in (False, True)
        for edges in ([(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)], [])
    ]
    code = """
import json, sys
import networkx as nx
from rescon.consensus import simulate
out = []
for algorithm, F, byz, edges in json.loads(sys.argv[1]):
    g = nx.Graph(edges)
    g.add_nodes_from(range(6))  # isolated nodes 4 and 5, the last in CSR order
    nx.set_node_attributes(g, {v: v % 2 for v in g}, "color")
    res = simulate(g, algorithm=algorithm, F=F, steps=3, init=[0, 1, 2, 3, 4, 5],
                   adversaries=[0] if F else [], attack="extremes" if byz else "constant:value=9",
                   byzantine=byz)
    out.append(res.trajectories.tolist())
print(json.dumps(out))
"""
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    proc = subprocess.run(
        [sys.executable, "-c", code, json.dumps(cases)], capture_output=True, text=True, env=env
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    plain = json.loads(proc.stdout)
    for (algorithm, F, byz, edges), got in zip(cases, plain, strict=True):
        g = nx.Graph(edges)
        g.add_nodes_from(range(6))
        nx.set_node_attributes(g, {v: v % 2 for v in g}, "color")
        res = simulate(
            g,
            algorithm=algorithm,
            F=F,
            steps=3,
            init=[0, 1, 2, 3, 4, 5],
            adversaries=[0] if F else [],
            attack="extremes" if byz else "constant:value=9",
            byzantine=byz,
        )
        assert np.array_equal(np.array(got), res.trajectories, equal_nan=True), (algorithm, F, byz)
