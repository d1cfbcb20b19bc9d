"""The robustness front door: input handling, method dispatch, errors, certificates."""

from __future__ import annotations

import subprocess
import sys

import networkx as nx
import numpy as np
import pytest
from graph_strategies import colored_graphs
from hypothesis import HealthCheck, given, settings

from rescon.errors import GraphInputError
from rescon.network import as_network
from rescon.robustness import api, exact
from rescon.robustness.notions import Notion
from rescon.robustness.results import Certificate, CheckResult, RobustnessReport


def _k5_colored():
    G = nx.complete_graph(["a", "b", "c", "d", "e"])
    nx.set_node_attributes(G, dict(zip(G, "xxyyz", strict=False)), "kind")
    return G


def test_networkx_and_network_give_the_same_answer():
    """A networkx graph and its Network are the same input (one normaliser)."""
    G = _k5_colored()
    net = as_network(G, color_attr="kind")
    a = api.is_robust(G, "colored_rs", 3, 2, color_attr="kind")
    b = api.is_robust(net, "colored_rs", 3, 2)
    assert isinstance(a, CheckResult) and a.holds == b.holds
    assert a.method == "exact" and a.proven


def test_color_attr_is_used():
    """Colors come from ``color_attr``; without it the graph is one-color."""
    G = _k5_colored()
    assert api.robustness_report(G, color_attr="kind").n_colors == 3
    assert api.robustness_report(G).n_colors == 1


@pytest.mark.parametrize(
    "r,s,name", [(0, 1, "`r`"), (2, 0, "`s`"), (-3, 2, "`r`"), (2.5, 1, "`r`"), ("x", 1, "`r`")]
)
def test_bad_parameters_name_the_parameter(r, s, name):
    """r < 1 or s < 1 (or not an integer) is a GraphInputError naming the parameter."""
    with pytest.raises(GraphInputError, match=name):
        api.is_robust(nx.path_graph(3), "classic_rs", r, s)


def test_missing_r_is_an_error():
    """r is required for r-type notions."""
    with pytest.raises(GraphInputError, match="`r`"):
        api.is_robust(nx.path_graph(3), "classic_r")


def test_unknown_method_lists_valid_ones():
    """An unknown method is a ValueError listing every valid method."""
    with pytest.raises(ValueError, match="'auto', 'exact', 'cpsat', 'milp', 'heuristic'"):
        api.is_robust(nx.path_graph(3), "classic_r", 1, method="magic")


def test_unknown_notion_lists_valid_ones():
    """An unknown notion names the valid notions."""
    with pytest.raises(GraphInputError, match="classic_r"):
        api.is_robust(nx.path_graph(3), "robustish", 1)


def test_auto_uses_exact_on_small_graphs():
    """method='auto' resolves to the exact engine up to AUTO_EXACT_MAX_NODES nodes."""
    net = as_network(nx.path_graph(5))
    assert api.resolve_method("auto", net) == "exact"
    assert api.is_robust(net, "classic_r", 1).method == "exact"


def test_auto_keeps_the_exact_engine_on_dense_graphs_up_to_its_limit():
    """Past AUTO_EXACT_MAX_NODES, 'auto' stays exact on dense graphs (mean in-degree at least
    AUTO_EXACT_DENSITY of n - 1) up to EXACT_MAX_NODES and takes the MILP backend on them
    past the limit; sparse graphs go to CP-SAT."""
    n = api.AUTO_EXACT_MAX_NODES + 1
    dense = nx.complete_graph(n)
    dense.remove_edges_from(list(dense.edges())[: n // 2])
    assert api.resolve_method("auto", as_network(dense)) == "exact"
    assert api.resolve_method("auto", as_network(nx.cycle_graph(n))) == "cpsat"
    big = nx.complete_graph(exact.EXACT_MAX_NODES + 1)
    assert api.resolve_method("auto", as_network(big)) == "milp"
    sparse_big = nx.cycle_graph(exact.EXACT_MAX_NODES + 1)
    assert api.resolve_method("auto", as_network(sparse_big)) == "cpsat"


def test_density_threshold_is_the_mean_in_degree():
    """is_dense compares the mean in-degree with AUTO_EXACT_DENSITY * (n - 1), on directed
    graphs with in-degrees: exactly at the threshold counts as dense, one edge less not."""
    n = 40
    need = int(np.ceil(api.AUTO_EXACT_DENSITY * n * (n - 1)))  # in-edges in total
    D = nx.DiGraph()
    D.add_nodes_from(range(n))
    pairs = [(u, v) for u in range(n) for v in range(n) if u != v]
    D.add_edges_from(pairs[:need])
    assert api.is_dense(as_network(D))
    D.remove_edge(*pairs[need - 1])
    assert not api.is_dense(as_network(D))
    assert api.resolve_method("auto", as_network(D)) == "cpsat"
    assert not api.is_dense(as_network(nx.empty_graph(1)))


def test_graph_over_the_exact_limit_names_the_alternative():
    """A graph above EXACT_MAX_NODES is refused by the exact method with the limit and
    method="cpsat" / --method cpsat named."""
    G = nx.path_graph(exact.EXACT_MAX_NODES + 1)
    with pytest.raises(GraphInputError, match=str(exact.EXACT_MAX_NODES)) as info:
        api.is_robust(G, "classic_r", 1, method="exact")
    assert "cpsat" in str(info.value) and "--method cpsat" in str(info.value)
    with pytest.raises(GraphInputError, match="cpsat"):
        api.robustness_report(G, method="exact")


def test_empty_graph_is_refused():
    """An empty graph is an input error (from the one normaliser)."""
    with pytest.raises(GraphInputError, match="empty"):
        api.robustness_report(nx.Graph())


def test_certificates_use_user_labels_and_verify():
    """A "no" carries a certificate in the user's labels that verify_certificate accepts;
    the same sets fail to violate a notion that holds."""
    G = _k5_colored()
    res = api.is_robust(G, "classic_r", 4, color_attr="kind")
    assert res.holds is False
    cert = res.certificate
    assert set(cert.S1) | set(cert.S2) <= set("abcde")
    assert api.verify_certificate(G, cert, "classic_r", 4, color_attr="kind")
    assert not api.verify_certificate(G, cert, "classic_r", 3, color_attr="kind")
    assert api.verify_certificate(G, cert.to_dict(), "classic_r", 4)
    assert api.verify_certificate(G, (list(cert.S1), list(cert.S2)), "classic_r", 4)


@pytest.mark.parametrize(
    "bad,match",
    [
        (({"a"}, {"a", "b"}), "overlap"),
        ((set(), {"a"}), "non-empty"),
        (({"zz"}, {"a"}), "unknown node"),
        ({"S1": ["a"]}, "S2"),
        (42, "certificate"),
    ],
)
def test_bad_certificates_are_input_errors(bad, match):
    """Malformed certificates are GraphInputErrors saying what is wrong."""
    with pytest.raises(GraphInputError, match=match):
        api.verify_certificate(_k5_colored(), bad, "classic_r", 1)


def test_report_json_keys():
    """The report's JSON has the keys the CLI promises (issue 2)."""
    d = api.robustness_report(_k5_colored(), color_attr="kind").to_dict()
    assert {
        "nodes",
        "edges",
        "directed",
        "colors",
        "classic",
        "colored",
        "method",
        "seconds",
    } <= set(d)
    assert set(d["colors"]) == {"count", "largest_class"}
    assert {"r", "s", "F_total", "F_local"} <= set(d["classic"])
    assert {"r", "F_total", "F_local", "monochromatic_robust"} <= set(d["colored"])
    assert d["method"] == "exact" and d["colors"] == {"count": 3, "largest_class": 2}


def test_figure_helpers_agree_with_report():
    """max_r, max_s, f_total, f_local and is_monochromatic_robust agree with the report."""
    G = nx.gnm_random_graph(11, 30, seed=5)
    nx.set_node_attributes(G, {v: v % 4 for v in G}, "color")
    rep = api.robustness_report(G)
    for colored in (False, True):
        assert (
            api.max_r(G, colored=colored).value
            == (rep.colored_r if colored else rep.classic_r).value
        )
        assert (
            api.f_total(G, colored=colored).value
            == (rep.colored_F_total if colored else rep.classic_F_total).value
        )
        assert (
            api.f_local(G, colored=colored).value
            == (rep.colored_F_local if colored else rep.classic_F_local).value
        )
    if rep.classic_r.value:
        assert api.max_s(G, rep.classic_r.value).value == rep.classic_s.value
    assert api.is_monochromatic_robust(G).holds == rep.monochromatic_robust


def test_backend_protocol_of_exact():
    """exact.check and exact.report follow the backend protocol (types, method name)."""
    net = as_network(_k5_colored(), color_attr="kind")
    res = exact.check(net, Notion.COLORED_R, 2, time_limit=5.0, progress=False)
    assert isinstance(res, CheckResult) and res.method == "exact"
    rep = exact.report(net, time_limit=60.0)
    assert isinstance(rep, RobustnessReport) and rep.method == "exact"
    holds, pair = exact.exact_check(net, "classic_r", 4)
    assert holds is False and len(pair[0]) and len(pair[1])
    assert isinstance(
        Certificate.from_labels(net.label_list(pair[0]), net.label_list(pair[1])), Certificate
    )


def test_certificate_order_follows_the_labels():
    """Integer labels come out in numeric order (2, 10, 100); mixed label types grouped by
    type name, each group in its own order; both independent of the order given."""
    cert = Certificate.from_labels([100, 2, 10], [11, 3])
    assert cert.S1 == (2, 10, 100) and cert.S2 == (3, 11)
    mixed = Certificate.from_labels(["b", 10, "a", 2], [(1, 2)])
    assert mixed.S1 == (2, 10, "a", "b")
    assert Certificate.from_labels([2, "a", 10, "b"], [(1, 2)]) == mixed


def test_progress_reports_to_stderr(capsys):
    """progress=True prints the passes to stderr (nothing on stdout)."""
    api.robustness_report(nx.complete_graph(6), progress=True)
    captured = capsys.readouterr()
    assert "pass" in captured.err and captured.out == ""


def test_time_limit_zero_gives_bounds_not_made_up_values():
    """With no time for the searches the F_total figures are bounds, never presented as
    exact values; what is reported stays true."""
    G = nx.gnm_random_graph(14, 40, seed=1)
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    full = api.robustness_report(G)
    rep = api.robustness_report(G, time_limit=0)
    for name in ("classic_F_total", "colored_F_total"):
        fig, ref = getattr(rep, name), getattr(full, name)
        if not fig.proven:
            assert fig.value is None
            assert fig.lower <= (ref.value if ref.value is not None else 10**9)
            if fig.upper is not None and ref.value is not None:
                assert ref.value <= fig.upper
        else:
            assert fig.value == ref.value


@pytest.mark.parametrize("bad", [-1, float("nan"), True, "3"])
def test_bad_time_limit_is_refused_by_every_front_door(bad):
    """A negative, NaN or non-numeric time limit is a one-line error naming `time_limit`
    (it used to be accepted and ignored by the exact engine)."""
    from rescon.design import design_coloring, min_colors, min_edge_augmentation

    G = nx.cycle_graph(5)
    calls = [
        lambda: api.is_robust(G, "classic_r", r=2, time_limit=bad),
        lambda: api.robustness_report(G, time_limit=bad),
        lambda: api.max_r(G, time_limit=bad),
        lambda: api.max_s(G, 1, time_limit=bad),
        lambda: api.f_total(G, time_limit=bad),
        lambda: api.f_local(G, time_limit=bad),
        lambda: design_coloring(G, 2, "F_total=0", time_limit=bad),
        lambda: min_colors(G, "F_total=0", time_limit=bad),
        lambda: min_edge_augmentation(G, "F_total=1", time_limit=bad),
    ]
    for call in calls:
        with pytest.raises(GraphInputError, match=r"`time_limit` must be a number >= 0"):
            call()


def test_numpy_time_limits_are_numbers():
    """numpy scalars (from a config array or a computation) are time limits like any other."""
    import numpy as np

    G = nx.cycle_graph(5)
    for tl in (np.int64(5), np.float32(2.5)):
        assert api.is_robust(G, "classic_r", r=1, time_limit=tl).holds is True


def test_import_is_light():
    """Importing rescon.robustness (and its api) neither imports numba nor compiles."""
    code = (
        "import sys, rescon.robustness, rescon.robustness.api, rescon.robustness.exact; "
        "print('numba' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("bad", ["3", 3.0, float("inf"), float("nan"), 2.5, True])
def test_parameters_must_be_integers(bad):
    """r given as text, a float (even 3.0, as F), inf, NaN or a bool is a one-line error;
    numpy ints are accepted."""
    K5 = nx.complete_graph(5)
    with pytest.raises(GraphInputError, match="`r` must be"):
        api.is_robust(K5, "classic_r", r=bad)
    assert api.is_robust(K5, "classic_r", r=np.int64(3)).holds


def test_verify_certificate_refuses_unhashable_members():
    """A certificate whose sets hold lists is a one-line error, not a TypeError."""
    with pytest.raises(GraphInputError, match="collections of node labels"):
        api.verify_certificate(nx.complete_graph(5), ([[0]], [1]), "classic_r", r=2)


def test_max_s_past_the_exact_engine_shares_one_time_limit(monkeypatch):
    """max_s on a backend: s = 1 (plain r-robustness) is checked first, then a binary
    search, and every check gets what is left of the one time limit, not all of it."""
    import networkx as nx

    from rescon.robustness import api
    from rescon.robustness.results import Certificate, CheckResult

    asked: list[tuple[int, float]] = []

    def fake(net, notion, r, s, *, method, time_limit):
        asked.append((s, time_limit))
        if s <= 3:
            return CheckResult(notion, r, s, True, None, True, method, 0.0)
        return CheckResult(
            notion, r, s, False, Certificate.from_labels([0], [1]), True, method, 0.0
        )

    monkeypatch.setattr(api, "is_robust", fake)
    fig = api.max_s(nx.complete_graph(40), 2, method="cpsat", time_limit=50.0)
    assert fig.value == 3 and fig.proven
    assert asked[0][0] == 1
    limits = [t for _, t in asked]
    assert all(b < a for a, b in zip(limits, limits[1:], strict=False)) and limits[0] <= 50.0


@pytest.mark.parametrize("fn", ["max_r", "max_s", "f_total", "f_local"])
def test_colored_must_be_a_bool(fn):
    """colored="yes" (or 1) is refused by name rather than read by truthiness."""
    import networkx as nx

    from rescon.robustness import api

    args = (nx.complete_graph(4), 1) if fn == "max_s" else (nx.complete_graph(4),)
    with pytest.raises(GraphInputError, match="`colored` must be True or False, got 'yes'"):
        getattr(api, fn)(*args, colored="yes")


def test_certificates_list_text_labels_in_natural_order():
    """Labels read from files are text: a certificate lists '2', '4', '10' (and 'n2' before
    'n10'), not '10', '2', '4'."""
    from rescon.robustness.results import Certificate

    cert = Certificate.from_labels(["10", "4", "2"], ["n10", "n2"])
    assert cert.S1 == ("2", "4", "10") and cert.S2 == ("n2", "n10")


# ---------------------------------------------------------------------------- one figure
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(colored_graphs(max_nodes=9))
def test_robustness_figure_is_the_report_figure(G):
    """robustness_figure(G, name) gives each figure of the exact report (value, bounds,
    proven), and the CP-SAT backend gives the same values: classic_s is taken at the max r,
    as in the report."""
    from rescon.robustness.results import FIGURES

    rep = api.robustness_report(G, method="exact")
    for name in FIGURES:
        want = getattr(rep, name)
        got = api.robustness_figure(G, name)
        assert (got.value, got.proven) == (want.value, want.proven), name
        sat = api.robustness_figure(G, name, method="cpsat")
        assert (sat.value, sat.proven) == (want.value, want.proven), name


def test_robustness_figure_classic_s_at_a_given_r():
    """With ``r``, classic_s is max s at that r (max_s), not at the max r."""
    G = nx.circulant_graph(8, [1, 2])  # max r = 2
    assert api.max_r(G).value == 2
    assert api.robustness_figure(G, "classic_s", r=1) == api.max_s(G, 1)
    assert api.robustness_figure(G, "classic_s").value == api.max_s(G, 2).value
    assert api.max_s(G, 1).value != api.max_s(G, 2).value


@pytest.mark.parametrize(
    "name,kw,must",
    [
        ("classic_max_r", {}, "unknown figure 'classic_max_r'; valid: classic_r, classic_s"),
        ("colored_r", {"r": 2}, "`r` applies only to the figure 'classic_s'"),
        ("classic_s", {"r": 0}, "r"),
    ],
)
def test_robustness_figure_bad_input(name, kw, must):
    """An unknown figure lists the valid ones; ``r`` with another figure, or out of range,
    is an error naming it."""
    with pytest.raises(GraphInputError, match=must):
        api.robustness_figure(nx.cycle_graph(5), name, **kw)


def test_robustness_figure_classic_s_on_the_exact_engine_ignores_a_short_limit():
    """The exact engine always proves, so classic_s on a small graph comes out proven
    however short the time limit (it used to give [0, None] once the limit was shorter
    than the max-r pass)."""
    G = nx.cycle_graph(8)
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    want = api.robustness_report(G).classic_s
    got = api.robustness_figure(G, "classic_s", time_limit=1e-6)
    assert got.proven and got.value == want.value


def test_classic_s_without_a_proven_max_r_says_why(monkeypatch):
    """When max r is left open, classic_s is [0, None] with the report's note; at a
    proven max r of 0 it is unbounded with the r = 0 note; otherwise the r used comes
    back."""
    from rescon.robustness.results import S_AT_R0_NOTE, S_WITHOUT_R_NOTE, Figure

    net = as_network(nx.circulant_graph(30, [1, 2, 3]))
    monkeypatch.setattr(api, "max_r", lambda *a, **k: Figure.bounds(1, 3))
    fig, r, notes = api._classic_s_figure(net, None, method="cpsat", time_limit=5)
    assert (fig.lower, fig.upper, fig.proven, r, notes) == (
        0,
        None,
        False,
        None,
        [S_WITHOUT_R_NOTE],
    )
    monkeypatch.setattr(api, "max_r", lambda *a, **k: Figure.exact(0))
    fig, r, notes = api._classic_s_figure(net, None, method="cpsat", time_limit=5)
    assert fig.unbounded and r == 0 and notes == [S_AT_R0_NOTE]


@pytest.mark.parametrize(
    "notion,r,s,name",
    [("classic_r", 2, 2, "`s`"), ("colored_r", 2, 3, "`s`"), ("mono", 2, None, "`r`")],
)
def test_a_parameter_the_notion_does_not_use_is_refused(notion, r, s, name):
    """is_robust and verify_certificate refuse an r or s the notion ignores, as the CLI
    does, rather than answer another question: s=2 with "classic_r" would be plain
    2-robustness to someone asking about (2, 2). The placeholder 1 passes (callers that
    hand every notion the same (r, s))."""
    G = _k5_colored()
    assert api.is_robust(G, "classic_r", 2, 1, color_attr="kind").holds
    assert api.is_robust(G, "mono", 1, 1, color_attr="kind").holds is False
    with pytest.raises(GraphInputError, match=f"takes no {name}"):
        api.is_robust(G, notion, r, s, color_attr="kind")
    cert = Certificate.from_labels(["a"], ["b"])
    with pytest.raises(GraphInputError, match=f"takes no {name}"):
        api.verify_certificate(G, cert, notion, r, s, color_attr="kind")


@pytest.mark.parametrize(
    "cert", [("ab", ["c"]), {"S1": ["a"], "S2": "cd"}, ("a", "b"), (b"ab", ["c"])]
)
def test_a_certificate_set_given_as_a_string_is_refused(cert):
    """A string is iterable, so ("ab", ["c"]) would have been the sets {a, b} and {c}: it
    is refused, naming the set and how to write one node."""
    G = nx.complete_graph(["a", "b", "c", "d", "ab"])
    with pytest.raises(GraphInputError, match="not a string"):
        api.verify_certificate(G, cert, "classic_r", 4)
    # the label "ab" in a list is one node: ({ab, a}, {b, c, d}) breaks 4-robustness of K5
    assert api.verify_certificate(G, (["ab", "a"], ["b", "c", "d"]), "classic_r", 4)


def test_auto_without_the_solvers_falls_back_to_the_exact_engine(monkeypatch):
    """The backend modules import without their solvers, so "auto" asks for the solver
    itself: without OR-Tools and HiGHS a sparse graph of 27-30 nodes goes to the exact
    engine (it used to resolve to CP-SAT and then fail on the missing package), a dense one
    keeps the exact engine whatever the time limit, and past 30 nodes the error names the
    extra to install."""
    import sys

    for name in ("ortools", "ortools.sat", "ortools.sat.python", "ortools.sat.python.cp_model"):
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "highspy", None)
    assert not api.backend_available("cpsat") and not api.backend_available("milp")
    assert api.backend_available("exact") and api.backend_available("heuristic")
    n = api.AUTO_EXACT_MAX_NODES + 1
    sparse = as_network(nx.cycle_graph(n))
    assert api.resolve_method("auto", sparse, time_limit=1.0) == "exact"
    assert api.robustness_report(sparse, time_limit=1.0).method == "exact"
    dense = as_network(nx.complete_graph(n))
    assert api.resolve_method("auto", dense, time_limit=0.0) == "exact"
    with pytest.raises(GraphInputError, match=r"rescon\[solvers\]"):
        api.resolve_method("auto", as_network(nx.cycle_graph(exact.EXACT_MAX_NODES + 1)))
