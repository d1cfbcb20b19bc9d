"""The backends beyond exact reach (CP-SAT, MILP, heuristic) against the exact engine.

Every backend must give the exact engine's figures on small graphs (directed and
undirected, 1-6 colors), its certificates must violate the notion (re-checked by the plain
3^n brute force of ``tests/brute.py``), a time limit must leave *consistent* proven bounds
(lower <= exact <= upper), and bad input must get a clear message.
"""

from __future__ import annotations

import sys

import networkx as nx
import numpy as np
import pytest
from brute3n import BruteGraph, brute_violates_labels
from graph_strategies import colored_graphs, two_halves
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rescon.errors import GraphInputError, MissingDependencyError
from rescon.network import as_network
from rescon.robustness import api, cpsat, exact, heuristic, milp
from rescon.robustness.notions import Notion
from rescon.robustness.results import FIGURES as FIGS

FIG_NOTION = {
    "classic_r": lambda v: (Notion.CLASSIC_R, v + 1, 1),
    "classic_F_local": None,
    "colored_F_local": None,
    "classic_F_total": lambda v: (Notion.CLASSIC_RS, v + 2, v + 2),
    "colored_r": lambda v: (Notion.COLORED_R, v + 1, 1),
    "colored_F_total": lambda v: (Notion.COLORED_RS, v + 2, v + 2),
}

SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _assert_report_matches(G, rep, ex):
    bg = BruteGraph(G)
    for name in FIGS:
        got, want = getattr(rep, name), getattr(ex, name)
        assert (got.value, got.proven) == (want.value, want.proven), name
        assert got.lower == got.upper == got.value or got.value is None
        spec = FIG_NOTION.get(name)
        if spec is not None and got.value is not None and got.certificate is not None:
            notion, r, s = spec(got.value)
            assert brute_violates_labels(
                bg, got.certificate.S1, got.certificate.S2, notion.value, r, s
            ), name
    assert rep.monochromatic_robust == ex.monochromatic_robust
    if rep.classic_s.certificate is not None:
        r = rep.classic_r.value
        assert brute_violates_labels(
            bg,
            rep.classic_s.certificate.S1,
            rep.classic_s.certificate.S2,
            "classic_rs",
            r,
            rep.classic_s.value + 1,
        )


@settings(max_examples=60, **SETTINGS)
@given(colored_graphs(min_nodes=1, max_nodes=14))
def test_cpsat_report_equals_exact(G):
    """CP-SAT gives every figure of the exact engine (proven), certificates violate."""
    net = as_network(G)
    _assert_report_matches(G, cpsat.report(net), exact.report(net))


@settings(max_examples=25, **SETTINGS)
@given(colored_graphs(min_nodes=2, max_nodes=10))
def test_milp_report_equals_exact(G):
    """The HiGHS backend gives every figure of the exact engine."""
    net = as_network(G)
    _assert_report_matches(G, milp.report(net), exact.report(net))


def test_cpsat_colored_f_total_beyond_exact_reach():
    """On 70 nodes CP-SAT proves F_total with coloring; the certificate breaks
    (F + 2, F + 2) with coloring and the figure is at least the classic one."""
    G = nx.gnp_random_graph(70, 12 / 69, seed=4)
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    net = as_network(G)
    fig = cpsat.figure(net, "colored_F")
    classic = cpsat.figure(net, "classic_F")
    assert fig.proven and classic.proven and fig.value >= classic.value
    assert api.verify_certificate(G, fig.certificate, "colored_rs", fig.value + 2, fig.value + 2)
    assert api.is_robust(G, "colored_rs", fig.value + 1, fig.value + 1, method="cpsat").holds


@pytest.mark.parametrize("seed", range(10))
def test_cpsat_report_equals_exact_up_to_16_nodes(seed):
    """At 13-16 nodes (random G(n, p), half directed, 1-4 colors) CP-SAT equals exact
    (and so does the MILP backend on three of them)."""
    import random

    rnd = random.Random(seed)
    n = 13 + seed % 4
    G = nx.gnp_random_graph(n, rnd.choice([0.25, 0.4, 0.6]), seed=seed, directed=seed % 2 == 1)
    C = 1 + seed % 4
    nx.set_node_attributes(G, {v: rnd.randrange(C) for v in G}, "color")
    net = as_network(G)
    ex = exact.report(net)
    _assert_report_matches(G, cpsat.report(net), ex)
    if seed < 3:
        _assert_report_matches(G, milp.report(net), ex)


@pytest.mark.parametrize("seed", range(3))
def test_cpsat_classic_r_on_dense_graphs_equals_exact(seed):
    """Dense graphs (api.is_dense) get their own CP-SAT classic-r linearization; the
    figure still equals the exact engine's, directed or not."""
    G = nx.gnp_random_graph(14 + seed, 0.75, seed=seed, directed=seed == 1)
    net = as_network(G)
    assert api.is_dense(net)
    got = cpsat.figure(net, "classic_r")
    want = exact.report(net).classic_r
    assert got.proven and got.value == want.value


notion_params = st.tuples(st.sampled_from(list(Notion)), st.integers(1, 6), st.integers(1, 6))


@settings(max_examples=80, **SETTINGS)
@given(
    colored_graphs(min_nodes=1, max_nodes=12),
    notion_params,
    st.sampled_from(["cpsat", "milp", "heuristic"]),
)
def test_check_agrees_with_exact(G, params, method):
    """Every backend's check agrees with the exact engine; a "no" carries a certificate
    that the brute force confirms; the heuristic never claims robustness it cannot prove."""
    notion, r, s = params
    net = as_network(G)
    want = exact.check(net, notion, r, s)
    got = api.get_backend(method, net).check(net, notion, r, s)
    if method == "heuristic":
        assert got.holds in (False, None) or net.n < 2
        if got.holds is None:
            assert not got.proven and want.holds is not None
    else:
        assert got.holds == want.holds and got.proven
    if got.holds is False:
        assert want.holds is False
        assert brute_violates_labels(
            BruteGraph(G), got.certificate.S1, got.certificate.S2, notion.value, r, s
        )


@settings(max_examples=25, **SETTINGS)
@given(
    colored_graphs(min_nodes=1, max_nodes=8),
    st.sampled_from([Notion.CLASSIC_RS, Notion.COLORED_RS, Notion.CLASSIC_R, Notion.COLORED_R]),
    st.sampled_from([(2**62, 3), (3, 2**63), (2**64, 2**64), (2**31, 1)]),
    st.sampled_from(["cpsat", "milp", "heuristic"]),
)
def test_huge_parameters_decide_like_the_clamped_ones(G, notion, rs, method):
    """r >= n counts no node by degree and s > n lets any number of nodes through, so an
    absurd r or s is answered as the exact engine answers it (solver models would
    overflow), and the result still reports the parameters asked for."""
    r, s = rs
    net = as_network(G)
    want = exact.check(net, notion, r, s)
    got = api.get_backend(method, net).check(net, notion, r, s)
    assert got.r == r and (got.s == s or not notion.uses_s)
    if method == "heuristic":
        assert got.holds in (want.holds, None)
    else:
        assert got.holds == want.holds and got.proven


@settings(max_examples=30, **SETTINGS)
@given(colored_graphs(min_nodes=2, max_nodes=12))
def test_heuristic_bounds_contain_exact(G):
    """Heuristic figures are bounds around the exact value; upper-bound pairs violate."""
    net = as_network(G)
    rep, ex = heuristic.report(net), exact.report(net)
    bg = BruteGraph(G)
    for name in FIGS:
        got, want = getattr(rep, name), getattr(ex, name)
        if want.value is None:  # unbounded: no finite upper bound may be claimed
            assert got.upper is None
            continue
        assert got.lower <= want.value
        assert got.upper is None or want.value <= got.upper
        if got.proven:
            assert got.value == want.value
        spec = FIG_NOTION.get(name)
        if spec is not None and got.upper is not None and got.certificate is not None:
            notion, r, s = spec(got.upper)
            assert brute_violates_labels(
                bg, got.certificate.S1, got.certificate.S2, notion.value, r, s
            )


@pytest.mark.parametrize("backend", [cpsat, milp])
def test_time_limited_report_gives_consistent_bounds(backend):
    """With a tiny time limit every figure is a proven bound pair around the exact value
    (never an unproven number presented as exact), on a 22-node 3-colored graph."""
    G = nx.random_regular_graph(6, 22, seed=3)
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    net = as_network(G)
    ex = exact.report(net)
    rep = backend.report(net, time_limit=1e-3)
    for name in FIGS:
        got, want = getattr(rep, name), getattr(ex, name)
        if got.proven:
            assert got.value == want.value, name
            continue
        assert got.value is None
        if want.value is not None:
            assert got.lower <= want.value, name
            assert got.upper is None or want.value <= got.upper, name
    d = rep.to_dict()
    assert d["method"] == backend.__name__.rsplit(".", 1)[1]
    for name in ("r", "F_total", "F_local"):
        b = d["classic"][f"{name}_bounds"]
        assert set(b) >= {"value", "lower", "upper", "proven"}
        assert d["classic"][name] == (b["value"] if b["proven"] else None)


def test_time_limited_check_is_undecided_not_wrong():
    """A CP-SAT check stopped by its time limit says holds=None, proven=False, or is right."""
    G = nx.random_regular_graph(8, 40, seed=5)
    net = as_network(G)
    res = cpsat.check(net, "classic_r", 4, time_limit=1e-3)
    assert res.holds in (True, None, False)
    if res.holds is None:
        assert not res.proven and res.certificate is None
    if res.holds is False:
        assert api.verify_certificate(G, res.certificate, "classic_r", 4)


def test_cpsat_beyond_exact_reach_certificate_verifies():
    """On 60 nodes (beyond the exact engine) CP-SAT proves max r of a random 6-regular
    graph and its certificate breaks r = value + 1; the UP MILP baseline agrees."""
    G = nx.random_regular_graph(6, 60, seed=11)
    net = as_network(G)
    fig = cpsat.figure(net, "classic_r")
    assert fig.proven and 1 <= fig.value <= 6  # <= min degree (pair ({v}, V - {v}))
    assert api.verify_certificate(G, fig.certificate, "classic_r", fig.value + 1)
    assert not api.is_robust(G, "classic_r", fig.value + 1, method="cpsat").holds
    assert api.is_robust(G, "classic_r", fig.value, method="cpsat").holds


def test_usevitch_panagou_baseline_equals_exact():
    """The plain Usevitch-Panagou MILP (arXiv:1810.01784) optimum is the exact max r."""
    for seed in range(4):
        G = nx.gnp_random_graph(9 + seed, 0.45, seed=seed, directed=seed % 2 == 0)
        net = as_network(G)
        assert milp.usevitch_panagou_max_r(net).value == exact.r_figure(net).value


def test_complete_graph_with_distinct_colors_is_unbounded():
    """K_n with n distinct colors holds for every r and s (SPEC §2): the colored figures
    are unbounded, not a made-up number; K_6 is classic 3-robust (ceil(n/2), LeBlanc 2013)."""
    G = nx.complete_graph(6)
    nx.set_node_attributes(G, {v: v for v in G}, "color")
    for backend in (cpsat, milp):
        rep = backend.report(as_network(G))
        assert rep.colored_r.unbounded and rep.colored_F_total.unbounded
        assert rep.monochromatic_robust is True
        assert rep.classic_r.value == 3


def test_exact_over_limit_names_the_alternative():
    """method="exact" on a graph over EXACT_MAX_NODES says so and names --method cpsat."""
    G = nx.cycle_graph(exact.EXACT_MAX_NODES + 1)
    with pytest.raises(GraphInputError, match="cpsat"):
        api.is_robust(G, "classic_r", 1, method="exact")


def test_unknown_method_lists_valid_ones():
    """An unknown method is a ValueError listing every valid method."""
    with pytest.raises(ValueError, match="'auto'.*'exact'.*'cpsat'.*'milp'.*'heuristic'"):
        api.is_robust(nx.path_graph(3), "classic_r", 1, method="gurobi")


def test_auto_uses_cpsat_beyond_exact_limit():
    """method="auto" answers a 40-node question through CP-SAT (beyond the exact engine)."""
    G = nx.cycle_graph(40)
    res = api.is_robust(G, "classic_r", 2)
    assert res.method == "cpsat" and res.holds is False
    assert api.verify_certificate(G, res.certificate, "classic_r", 2)


@pytest.mark.parametrize(
    ("backend", "module"), [(cpsat, "ortools.sat.python.cp_model"), (milp, "highspy")]
)
def test_missing_solver_names_the_extra(monkeypatch, backend, module):
    """Without the optional solver the backend says which extra to install."""
    monkeypatch.setitem(sys.modules, module, None)  # makes the import fail
    with pytest.raises(MissingDependencyError, match=r"rescon\[solvers\]"):
        backend.check(as_network(nx.path_graph(4)), "classic_r", 1)


def test_progress_goes_to_stderr(capsys):
    """With progress=True the search reports its steps on stderr, nothing on stdout."""
    G = nx.random_regular_graph(4, 40, seed=1)
    cpsat.report(as_network(G), progress=True)
    out, err = capsys.readouterr()
    assert out == ""
    assert "[rescon cpsat] classic_r at" in err


@pytest.mark.parametrize("method", ["cpsat", "milp", "heuristic"])
def test_single_figure_front_doors_match_exact(method):
    """max_r / f_total / f_local with a non-exact method agree with the exact engine
    (heuristic: as bounds around it)."""
    for seed in range(3):
        G = nx.gnp_random_graph(12, 0.5, seed=seed, directed=seed == 1)
        nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
        for colored in (False, True):
            for fn in (api.max_r, api.f_total, api.f_local):
                want = fn(G, colored=colored, method="exact")
                got = fn(G, colored=colored, method=method)
                if method == "heuristic":
                    assert got.lower <= (want.value if want.value is not None else got.lower)
                    assert want.value is None or got.upper is None or want.value <= got.upper
                else:
                    assert (got.value, got.proven) == (want.value, want.proven)


@pytest.mark.parametrize(
    ("n", "offsets", "directed"),
    [
        (9, [1, 2], False),
        (12, [1, 3], False),
        (13, [1, 2, 4], False),
        (10, [1], True),
        (11, [1, 3], True),
        (14, [2, 5], False),
    ],
)
def test_rotation_symmetric_graphs_match_exact(n, offsets, directed):
    """On circulant graphs (rotation v -> v + 1 is an automorphism, so the CP-SAT and MILP
    models fix node 0 in S1) every figure still equals the exact engine's; directed
    circulants (arcs v -> v + k) and disconnected ones (offsets sharing a factor with n)
    included."""
    from rescon.robustness._ip_common import GraphData, is_rotation_invariant

    if directed:
        G = nx.DiGraph()
        G.add_nodes_from(range(n))
        G.add_edges_from((v, (v + k) % n) for v in range(n) for k in offsets)
    else:
        G = nx.circulant_graph(n, offsets)
    net = as_network(G)
    assert is_rotation_invariant(GraphData.of(net))
    ex = exact.report(net)
    _assert_report_matches(G, cpsat.report(net), ex)
    _assert_report_matches(G, milp.report(net), ex)


def test_rotation_invariance_detection():
    """The rotation test accepts circulants only: a path, a relabelled cycle and a
    circulant with two colors are rejected."""
    from rescon.robustness._ip_common import GraphData, is_rotation_invariant

    def rot(G):
        return is_rotation_invariant(GraphData.of(as_network(G)))

    assert rot(nx.circulant_graph(15, [1, 4]))
    assert not rot(nx.path_graph(8))
    C = nx.Graph()
    C.add_nodes_from([1, 0, 2, 3, 4, 5, 6, 7])  # a cycle whose node order is not the ring
    C.add_edges_from(nx.cycle_graph(8).edges())
    assert not rot(C)
    G = nx.circulant_graph(12, [1, 2])
    nx.set_node_attributes(G, {v: v % 2 for v in G}, "color")
    assert not rot(G)
    # the classic notions ignore colors: for them the rotation still is a symmetry
    assert is_rotation_invariant(GraphData.of(as_network(G)), colored=False)


@pytest.mark.parametrize("n, offsets, seed", [(11, [1, 3], 0), (12, [1, 2], 1), (13, [1, 5], 2)])
def test_colored_circulants_match_exact(n, offsets, seed):
    """A circulant with random colors: the classic models fix node 0 in S1 (the rotation
    preserves the graph), the colored ones must not (it does not preserve the colors);
    every figure still equals the exact engine's."""
    import numpy as np

    G = nx.circulant_graph(n, offsets)
    rng = np.random.default_rng(seed)
    nx.set_node_attributes(G, {v: int(rng.integers(3)) for v in G}, "color")
    net = as_network(G)
    ex = exact.report(net)
    _assert_report_matches(G, cpsat.report(net), ex)
    _assert_report_matches(G, milp.report(net), ex)


def test_rotated_hint_still_violates_and_fits_the_symmetry_row():
    """On a circulant the CP-SAT hint is rotated so that node 0 lies in S1 (the row the
    model adds there); rotation is an automorphism, so the hint still violates."""
    import numpy as np

    from rescon.robustness._ip_common import GraphData, pair_violates_idx, swapped_hint

    G = nx.circulant_graph(16, [1, 2])
    gd = GraphData.of(as_network(G))
    A = np.zeros(16, dtype=bool)
    B = np.zeros(16, dtype=bool)
    A[9:13] = True  # two arcs of a 4-regular ring: every node sees <= 2 outside
    B[3:7] = True
    assert pair_violates_idx(gd, (A, B), Notion.CLASSIC_R, 3, 1)
    A2, B2 = swapped_hint(gd, (A, B))
    assert A2[0] and not B2[0]
    assert pair_violates_idx(gd, (A2, B2), Notion.CLASSIC_R, 3, 1)


@settings(max_examples=60, **SETTINGS)
@given(colored_graphs(min_nodes=3, max_nodes=12, directed=False))
def test_exact_violating_pairs_obey_the_fiedler_size_bound(G):
    """Every pair the exact engine finds satisfies the Fiedler cardinality rows of the IP
    models (``|S_i| >= n - floor((r-1) n / lambda_2)`` for classic / colored r; the same
    for the invalid parts W_i with r + s - 2 for the (r, s) notions), and a size refutation
    (two such disjoint sets would need more than n nodes) only happens where the notion
    really holds. Fiedler: e(S, V - S) >= lambda_2 |S| |V - S| / n."""
    import numpy as np

    from rescon.robustness._ip_common import (
        GraphData,
        fiedler_refutes,
        fiedler_size_bound,
        side_stats,
    )

    net = as_network(G)
    gd = GraphData.of(net)
    n = net.n
    for notion in (Notion.CLASSIC_R, Notion.COLORED_R, Notion.CLASSIC_RS, Notion.COLORED_RS):
        for r in range(1, n + 1):
            for s in (1, 2, 3) if notion in (Notion.CLASSIC_RS, Notion.COLORED_RS) else (1,):
                holds, pair = exact.exact_check(net, notion, r, s)
                if fiedler_refutes(gd, notion, r, s):
                    assert holds, (notion, r, s)
                if pair is None:
                    continue
                A = np.zeros(n, dtype=bool)
                B = np.zeros(n, dtype=bool)
                A[np.asarray(pair[0], dtype=np.int64)] = True
                B[np.asarray(pair[1], dtype=np.int64)] = True
                if notion in (Notion.CLASSIC_R, Notion.COLORED_R):
                    lb = fiedler_size_bound(gd, r - 1)
                    sizes = (int(A.sum()), int(B.sum()))
                else:
                    # the nodes with d <= r - 1 include every invalid one (W_i)
                    lb = fiedler_size_bound(gd, r + s - 2)
                    dA, _ = side_stats(gd, A)
                    dB, _ = side_stats(gd, B)
                    sizes = (int((A & (dA < r)).sum()), int((B & (dB < r)).sum()))
                assert min(sizes) >= lb, (notion, r, s, sizes, lb)


def test_fiedler_size_bound_on_the_complete_graph():
    """K_n has lambda_2 = n, so the bound is n - floor(out) (every set S with nodes seeing
    <= out nodes outside has |V - S| <= out); directed graphs get no bound."""
    from rescon.robustness._ip_common import GraphData, fiedler_refutes, fiedler_size_bound

    gd = GraphData.of(as_network(nx.complete_graph(10)))
    assert [fiedler_size_bound(gd, out) for out in (0, 1, 4, 9)] == [10, 9, 6, 1]
    # K_10 is 5-robust (max r = ceil(n / 2)) and the bound proves r = 5 directly
    assert fiedler_refutes(gd, Notion.CLASSIC_R, 5, 1)
    assert not fiedler_refutes(gd, Notion.CLASSIC_R, 6, 1)
    dg = GraphData.of(as_network(nx.complete_graph(10, create_using=nx.DiGraph)))
    assert fiedler_size_bound(dg, 1) == 0


def test_intensify_first_stops_at_the_first_better_pair():
    """With ``first=True`` the classic-r pair search returns one pair as soon as it beats
    the starting bound (here the weak pair ({v}, V - {v}), bound 7), and that pair really
    breaks r = its bound + 1. Graph: :func:`two_halves`."""
    import numpy as np

    from rescon.robustness._ip_common import GraphData, first_failure, pair_violates_idx

    G = two_halves()
    gd = GraphData.of(as_network(G))
    A = np.zeros(60, dtype=bool)
    A[0] = True
    weak = (A, ~A)
    assert first_failure(gd, weak, "classic_r") - 1 == 7
    found = heuristic.intensify_classic_r(gd, [weak], budget=30.0, first=True)
    assert len(found) == 1
    b = first_failure(gd, found[0], "classic_r") - 1
    assert b < 7
    assert pair_violates_idx(gd, found[0], Notion.CLASSIC_R, b + 1, 1)


def test_intensify_sizes_each_run_to_the_time_left(monkeypatch):
    """A search run cannot be cut short, so each is sized to the time left: with a 1 s
    budget no annealer run gets more moves, and no tabu run more iterations, than the slow
    speed guesses allow in 1 s, fewer than full runs (which took about 1 s each at n = 200
    and made a 2 s report take 3.9 s). The kernels are wrapped to record their arguments."""
    import networkx as nx
    import numpy as np

    from rescon.robustness import _heuristic_kernels as k
    from rescon.robustness._ip_common import GraphData

    G = nx.random_regular_graph(10, 200, seed=1)
    gd = GraphData.of(as_network(G))
    A = np.zeros(200, dtype=bool)
    A[0] = True
    runs: dict[str, list[int]] = {"anneal": [], "tabu": []}

    def wrap(name, kernel, pos):
        def run(*a):
            runs[name].append(a[pos])
            return kernel(*a)

        return run

    # (indptr, indices, optr, oidx, side, t, iters/moves, ...)
    monkeypatch.setattr(k, "anneal_three", wrap("anneal", k.anneal_three, 6))
    monkeypatch.setattr(k, "tabu_three", wrap("tabu", k.tabu_three, 6))
    monkeypatch.setattr(k, "tabu_partition", wrap("tabu", k.tabu_partition, 6))
    budget = 1.0
    heuristic.intensify_classic_r(gd, [(A, ~A)], budget=0.01, seed=3)  # loads the kernels
    runs["tabu"].clear()
    heuristic.intensify_classic_r(gd, [(A, ~A)], budget=budget, seed=3)
    assert runs["tabu"], "no tabu run"
    work = gd.n + len(gd.indices)
    # the first run by the guess; later ones by measured rates, within the time left
    assert runs["tabu"][0] <= max(200, heuristic._TABU_VISITS_PER_S * budget / work)
    assert runs["tabu"][0] < heuristic._tabu_iters(gd, 20000)
    # with time to spare the runs keep their full length
    runs["tabu"].clear()
    heuristic.intensify_classic_r(gd, [(A, ~A)], budget=30.0, first=True, seed=3)
    assert runs["tabu"][0] == heuristic._tabu_iters(gd, 20000)

    # the annealer, which takes most turns after the first quarter of the budget: the
    # tabu searches are replaced by ones that give up at once, so that it gets its turn
    def give_up(*a):
        return 1 << 60, a[4].copy()

    monkeypatch.setattr(k, "tabu_three", give_up)
    monkeypatch.setattr(k, "tabu_partition", give_up)
    heuristic.intensify_classic_r(gd, [(A, ~A)], budget=budget, seed=4)
    assert runs["anneal"], "no annealer run"
    assert runs["anneal"][0] <= heuristic._ANNEAL_MOVES_PER_S * budget
    assert all(m < 50_000 * 200 for m in runs["anneal"])


def test_a_failed_proof_from_below_searches_pairs_once_more():
    """When the proof at the top and then the first proof from below fail, the figure
    search runs the pair search again, and a pair from that second run sets the bound.
    ``decide`` never decides (a stand-in for hopeless proofs); the second search returns
    the halves of :func:`two_halves`, which break r = 2, so max r = 1."""
    import numpy as np

    from rescon.robustness._ip_common import UNKNOWN, Clock, GraphData, PairPool, search_figure

    G = two_halves()
    gd = GraphData.of(as_network(G))
    A = np.zeros(60, dtype=bool)
    A[0] = True
    halves = np.arange(60) < 30
    calls = []

    def intensify(left):
        assert left is None  # no time limit
        calls.append(len(calls))
        return [] if len(calls) == 1 else [(halves, ~halves)]

    fig, _ = search_figure(
        gd,
        "classic_r",
        lambda notion, r, s, t, hint: (UNKNOWN, None),
        PairPool(gd, [(A, ~A)]),
        lo=1,
        top=60,
        clock=Clock(None),
        steps_left=2,
        method="test",
        progress=False,
        probe=1.0,
        intensify=intensify,
    )
    assert len(calls) == 2
    assert fig.proven and fig.value == 1
    assert api.verify_certificate(G, fig.certificate, "classic_r", 2, 1)


@pytest.mark.parametrize("quick_below", [True, False])
def test_short_proofs_climb_from_below_before_the_top_gets_its_time(quick_below):
    """The figure search first tries short proofs just above the lower bound and climbs
    while they hold, so that a dear top one step above gets all the time left (not half of
    it). When the first short proof fails, the climb stops there and the top comes next.
    The stand-in ``decide`` records (p, seconds); the pool's pair ({0}, rest) gives the
    upper bound 7 (degree 8) above the known lower bound 1."""
    from rescon.robustness._ip_common import (
        HOLDS,
        LADDER_SECONDS,
        UNKNOWN,
        Clock,
        GraphData,
        PairPool,
        search_figure,
    )

    gd = GraphData.of(as_network(two_halves()))
    A = np.zeros(60, dtype=bool)
    A[0] = True
    calls = []

    def decide(notion, r, s, t, hint):
        calls.append((r, t))
        if r < 7 and quick_below:
            return HOLDS, None
        return (HOLDS, None) if t > 60 else (UNKNOWN, None)

    fig, _ = search_figure(
        gd,
        "classic_r",
        decide,
        PairPool(gd, [(A, ~A)]),
        lo=1,
        top=60,
        clock=Clock(100.0),
        steps_left=2,
        method="test",
        progress=False,
    )
    short = [t <= LADDER_SECONDS for _, t in calls]
    if quick_below:
        assert [p for p, _ in calls] == [2, 3, 4, 5, 6, 7]
        assert short == [True] * 5 + [False]
        assert calls[-1][1] > 60  # the top's proof had (nearly) the whole 100 s
        assert fig.proven and fig.value == 7
    else:
        assert calls[0] == (2, LADDER_SECONDS) and calls[1][0] == 7 and not short[1]
        assert 40 < calls[1][1] < 60  # the first proof at the top gets its share, as before


@settings(max_examples=80, **SETTINGS)
@given(
    colored_graphs(min_nodes=2, max_nodes=10),
    st.sampled_from([Notion.CLASSIC_R, Notion.CLASSIC_RS, Notion.COLORED_RS]),
    st.integers(1, 4),
    st.integers(1, 4),
    st.integers(0, 2**31 - 1),
)
def test_closed_pairs_still_violate_and_are_closed(G, notion, r, s, seed):
    """close_pair (the CP-SAT hint) keeps a violating pair violating, and afterwards no
    node outside both sets would be invalid in S1 + u or S2 + u (the maximality rows)."""
    import numpy as np

    from rescon.robustness._ip_common import GraphData, close_pair, pair_violates_idx

    gd = GraphData.of(as_network(G))
    side = np.random.default_rng(seed).integers(0, 3, gd.n)
    pair = (side == 1, side == 2)
    if notion is Notion.CLASSIC_R:
        s = 1
    A, B = close_pair(gd, pair, notion, r)
    assert not (A & B).any() and (pair[0] <= A).all() and (pair[1] <= B).all()
    if pair[0].any() and pair[1].any() and pair_violates_idx(gd, pair, notion, r, s):
        assert pair_violates_idx(gd, (A, B), notion, r, s)
    for u in np.flatnonzero(~(A | B)):
        for S in (A, B):
            out = [int(w) for w in gd.nbrs[u] if not S[w]]
            colors = {int(gd.colors[w]) for w in out}
            invalid = len(out) <= r - 1 and (notion is not Notion.COLORED_RS or len(colors) <= 1)
            assert not invalid


@settings(max_examples=150, **SETTINGS)
@given(colored_graphs(min_nodes=2, max_nodes=10), st.data())
def test_first_failure_of_F_figures_is_the_smallest_breaking_F(G, data):
    """first_failure for F_total (monotone thresholds, no scan) against the plain checker:
    the smallest F whose (F+1, F+1) notion the pair breaks, INF when none up to n."""
    from rescon.robustness._ip_common import INF, GraphData, first_failure

    n = G.number_of_nodes()
    labels = data.draw(st.lists(st.integers(0, 2), min_size=n, max_size=n))
    lab = np.array(labels)
    A, B = lab == 1, lab == 2
    gd = GraphData.of(as_network(G))
    bg = BruteGraph(G)
    S1, S2 = [v for v in G if lab[v] == 1], [v for v in G if lab[v] == 2]
    for fig, notion in (("classic_F", "classic_rs"), ("colored_F", "colored_rs")):
        want = INF
        if S1 and S2:
            want = next(
                (
                    F
                    for F in range(n + 1)
                    if brute_violates_labels(bg, S1, S2, notion, F + 1, F + 1)
                ),
                INF,
            )
        assert first_failure(gd, (A, B), fig) == want, fig


def _same_pairs(a, b):
    key = lambda ps: sorted(np.concatenate([A, B]).tobytes() for A, B in ps)  # noqa: E731
    return key(a) == key(b)


def test_a_passed_deadline_skips_the_costly_pair_searches_but_keeps_the_cheap_ones():
    """Past its deadline the heuristic phase still peels every partition (min-degree and
    spectral bounds), but runs no tabu refinement and no intensification."""
    import time

    G = nx.random_regular_graph(6, 60, seed=2)
    from rescon.robustness._ip_common import GraphData

    gd = GraphData.of(as_network(G))
    past = time.perf_counter() - 1.0
    cheap = heuristic.candidate_pairs(gd, effort=0)
    assert _same_pairs(heuristic.candidate_pairs(gd, effort=2, deadline=past), cheap)
    full = heuristic.candidate_pairs(gd, effort=2)
    assert len(full) > len(cheap)
    late = heuristic.all_pairs(gd, effort=2, deadline=past)
    assert len(late) >= len(cheap)
    assert all(A.any() and B.any() and not (A & B).any() for A, B in late)


@pytest.mark.parametrize("backend", [cpsat, milp, heuristic])
def test_reports_give_their_heuristic_phase_a_share_of_the_time_limit(monkeypatch, backend):
    """The pair search before the solver gets a deadline inside the time limit (none
    without one), and the report runs on the clock that started before it."""
    from rescon.robustness import _ip_common as ipc

    seen = {}
    real_pairs, real_build = heuristic.all_pairs, ipc.build_report

    def pairs(gd, **kw):
        seen["deadline"] = kw.get("deadline")
        return real_pairs(gd, **kw)

    def build(net, **kw):
        seen["clock"] = kw.get("clock")
        return real_build(net, **kw)

    monkeypatch.setattr(heuristic, "all_pairs", pairs)
    monkeypatch.setattr(backend, "build_report", build, raising=False)
    monkeypatch.setattr(ipc, "build_report", build)
    net = as_network(nx.random_regular_graph(4, 20, seed=1))
    backend.report(net, time_limit=40.0)
    clock = seen["clock"]
    assert clock is not None and clock.deadline is not None
    assert seen["deadline"] == clock.at(ipc.HEURISTIC_SHARE if backend is not heuristic else 1.0)
    backend.report(net)
    assert seen["deadline"] is None and seen["clock"].deadline is None


def test_a_classic_r_check_runs_the_pair_search_when_the_solver_does_not_decide(monkeypatch):
    """A classic r check whose cheap pairs do not break r and whose solver does not decide
    runs the reports' intensified pair search aimed at r: on :func:`two_halves`, starting
    from the weak pair ({0}, V - {0}) only, it finds a pair breaking r = 2 (max r = 1)."""
    import numpy as np

    from rescon.robustness._ip_common import UNKNOWN, check_with_solver

    G = two_halves()
    A = np.zeros(60, dtype=bool)
    A[0] = True
    monkeypatch.setattr(heuristic, "candidate_pairs", lambda gd, **kw: [(A, ~A)])
    calls = []

    def undecided(gd, notion, r, s, seconds, hint):
        calls.append(seconds)
        return UNKNOWN, None

    res = check_with_solver(
        as_network(G),
        "classic_r",
        2,
        None,
        method="test",
        decide=undecided,
        time_limit=120.0,
        progress=False,
    )
    assert (res.holds, res.proven, len(calls)) == (False, True, 1)  # only the quick proof ran
    assert api.verify_certificate(G, res.certificate, "classic_r", 2, 1)


@pytest.mark.parametrize("method", ["cpsat", "milp", "heuristic"])
@pytest.mark.parametrize("colored", [False, True])
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(G=colored_graphs(min_nodes=3, max_nodes=9), r=st.integers(1, 3))
def test_max_s_backends_bound_the_exact_value(method, colored, G, r):
    """max_s through each backend: a proven value is the exact engine's; bounds contain it
    (unbounded counts as above every bound); the certificate breaks (r, upper + 1)."""
    want = api.max_s(G, r, colored=colored, method="exact")
    got = api.max_s(G, r, colored=colored, method=method, time_limit=20)
    if got.proven:
        assert got.value == want.value
        return
    true = float("inf") if want.value is None else want.value
    assert got.lower <= true
    if got.upper is not None:
        assert true <= got.upper
        notion = "colored_rs" if colored else "classic_rs"
        assert api.verify_certificate(G, got.certificate, notion, r, got.upper + 1)


class _SpentAfter:
    """A clock whose time runs out after ``calls`` decisions (no real waiting)."""

    def __init__(self, calls: int) -> None:
        from rescon.robustness._ip_common import Clock

        self._clock = Clock(100.0)
        self.calls, self.budget = 0, calls

    def left(self):
        return 100.0 if self.calls < self.budget else 0.0

    def share(self, k=1):
        return self.left() / max(1, k)

    def expired(self):
        return self.left() <= 0.0

    def elapsed(self):
        return 0.0

    def at(self, fraction):
        return self._clock.at(fraction)

    def slice(self, seconds):
        return self  # one budget of decisions for every pass and figure


def _spent_report(net, pairs=()):
    """build_report on a clock spent after one decision, with an oracle answering "holds"
    where the exact engine says so (else undecided): (report, the questions asked)."""
    from rescon.robustness._ip_common import HOLDS, UNKNOWN, build_report

    clock, asked = _SpentAfter(1), []

    def decide(notion, r, s, seconds, hint):
        clock.calls += 1
        asked.append((notion, r, s))
        return (HOLDS if exact.check(net, notion, r, s).holds else UNKNOWN), None

    rep = build_report(
        net, method="test", decide=decide, pairs=list(pairs), clock=clock, progress=False
    )
    return rep, asked


def test_colored_F_total_unbounded_is_asked_first_and_survives_a_spent_clock():
    """The reports decide (n+1, n+1)-robustness with coloring before anything else: when
    the time then runs out, an unbounded colored F_total is still proven (it used to be
    reached last and left as "at least ..."). One color, or a pair that already bounds the
    figure, skips the question."""
    from rescon.robustness import _ip_common as ipc

    G = nx.complete_graph(6)
    nx.set_node_attributes(G, {v: v for v in G}, "color")  # six colors: unbounded
    rep, asked = _spent_report(as_network(G))
    assert asked == [(Notion.COLORED_RS, 7, 7)]
    assert rep.colored_F_total.proven and rep.colored_F_total.value is None
    assert not rep.classic_r.proven  # the spent clock left the rest open

    _, asked = _spent_report(as_network(nx.complete_graph(6)))  # one color: bounded
    assert Notion.COLORED_RS not in {a[0] for a in asked}

    C = nx.cycle_graph(8)
    nx.set_node_attributes(C, {v: v % 2 for v in C}, "color")
    cnet = as_network(C)
    gd = ipc.GraphData.of(cnet)
    A = np.zeros(8, dtype=bool)
    A[:4] = True
    assert ipc.first_failure(gd, (A, ~A), "colored_F") < ipc.INF
    _, asked = _spent_report(cnet, [(A, ~A)])
    assert (Notion.COLORED_RS, 9, 9) not in asked


class _VirtualClock:
    """A time limit on a virtual clock that only the oracle below advances (no waiting);
    slices share it, each with its own deadline, as :meth:`Clock.slice` does."""

    def __init__(self, limit: float, now: list[float] | None = None) -> None:
        self.now = [0.0] if now is None else now
        self.deadline = limit

    def left(self):
        return max(0.0, self.deadline - self.now[0])

    def share(self, k=1):
        return self.left() / max(1, k)

    def expired(self):
        return self.left() <= 0.0

    def elapsed(self):
        return self.now[0]

    def slice(self, seconds):
        if seconds is None:
            return self
        return _VirtualClock(min(self.deadline, self.now[0] + seconds), self.now)


def _exact_answer(net, notion, r, s):
    """The exact engine's answer as a decision oracle gives it: (status, internal pair)."""
    from rescon.robustness import _ip_common as ipc

    res = exact.check(net, notion, r, s)
    if res.holds:
        return ipc.HOLDS, None
    idx = {lab: i for i, lab in enumerate(net.labels)}
    A, B = np.zeros(net.n, dtype=bool), np.zeros(net.n, dtype=bool)
    A[[idx[v] for v in res.certificate.S1]] = True
    B[[idx[v] for v in res.certificate.S2]] = True
    return ipc.VIOLATED, (A, B)


def test_a_hard_figure_does_not_starve_the_easy_ones_under_a_time_limit():
    """With a time limit the report spreads it over its figures: an oracle that spends every
    second it is given on classic (r, s) questions (classic s and F_total) and answers every
    other question exactly and at once still leaves classic r and every colored figure
    proven, with the values of the exact engine; the classic (r, s) figures come out as
    bounds that contain the exact ones, and the whole limit is used. (The report used to
    give the hard figures all the time, so the colored ones, searched last, stayed
    open.)"""
    from rescon.robustness import _ip_common as ipc

    G = nx.circulant_graph(12, [1, 2, 3])
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    net = as_network(G)
    clock = _VirtualClock(100.0)
    hard = []

    def decide(notion, r, s, seconds, hint):
        if notion is Notion.CLASSIC_RS:
            hard.append(seconds)
            clock.now[0] += seconds
            return ipc.UNKNOWN, None
        clock.now[0] += 0.01
        return _exact_answer(net, notion, r, s)

    rep = ipc.build_report(net, method="test", decide=decide, pairs=[], clock=clock, progress=False)
    truth = exact.report(net)
    assert hard and 0 < max(hard) < 100.0  # the hard questions ran out of their own slices
    assert clock.left() < 1.0  # later passes gave the open figures what the first left
    for name in ("classic_r", "colored_r", "colored_F_total", "colored_F_local"):
        fig, want = getattr(rep, name), getattr(truth, name)
        assert fig.proven and fig.value == want.value, name
    for name in ("classic_s", "classic_F_total"):
        fig, want = getattr(rep, name), getattr(truth, name)
        assert fig.lower <= (want.value if want.value is not None else fig.lower), name
        assert fig.upper is None or want.value is None or want.value <= fig.upper, name


def test_classic_F_total_lower_bound_from_an_unproven_max_s():
    """(r, m)-robustness proven at the proven max r gives F_total >= min(r, m) - 1 even when
    max s itself is left open: an oracle that answers only classic r and the (4, s <= 3)
    questions of the max-s search (circulant C_12(1, 2, 3, 4): max r = 4, max s = 4,
    F_total = 3) leaves F_total at least 2, above what F_local = 1 gives, and the colored
    F_total (at least the classic one) too. The report used to take this bound only from a
    proven max s."""
    from rescon.robustness import _ip_common as ipc

    net = as_network(nx.circulant_graph(12, [1, 2, 3, 4]))
    truth = exact.report(net)
    assert (truth.classic_r.value, truth.classic_s.value, truth.classic_F_total.value) == (4, 4, 3)

    def decide(notion, r, s, seconds, hint):
        if notion is Notion.CLASSIC_R or (notion is Notion.CLASSIC_RS and r == 4 and s <= 3):
            return _exact_answer(net, notion, r, s)
        return ipc.UNKNOWN, None

    rep = ipc.build_report(
        net, method="test", decide=decide, pairs=[], clock=ipc.Clock(None), progress=False
    )
    assert rep.classic_r.proven and rep.classic_r.value == 4
    assert not rep.classic_s.proven and rep.classic_s.lower == 3
    assert rep.classic_F_local.value == 1
    assert rep.classic_F_total.lower == 2 and rep.colored_F_total.lower >= 2


def test_report_bounds_carry_between_figures_and_two_colors_share_r():
    """Under a time limit, a proven F_total raises classic max r's lower bound to
    F_total + 1 ((F+1, F+1)-robust implies (F+1)-robust) when r's own proofs fail; with two
    colors r with coloring is classic r (no node can see three colors), so it is never
    searched and equals the classic figure."""
    from rescon.robustness import _ip_common as ipc

    G = nx.circulant_graph(12, [1, 2, 3, 4])  # max r = 4, F_total = 3
    nx.set_node_attributes(G, {v: v % 2 for v in G}, "color")
    net = as_network(G)
    clock = _VirtualClock(100.0)
    asked = []

    def decide(notion, r, s, seconds, hint):
        asked.append(notion)
        if notion is Notion.CLASSIC_R:
            clock.now[0] += seconds  # r's proofs always run out of time
            return ipc.UNKNOWN, None
        clock.now[0] += 0.01
        return _exact_answer(net, notion, r, s)

    rep = ipc.build_report(net, method="test", decide=decide, pairs=[], clock=clock, progress=False)
    assert rep.classic_F_total.proven and rep.classic_F_total.value == 3
    assert rep.classic_r.lower == 4  # from F_total, not from any proof of r
    assert rep.colored_r == rep.classic_r and Notion.COLORED_R not in asked
