"""Front door of the simulator: input errors, tie-breaking, results, attacks, batches."""

from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor

import networkx as nx
import numpy as np
import pytest

from rescon.consensus import (
    ALGORITHMS,
    Constant,
    TimeVaryingNetwork,
    parse_attack,
    run_trials,
    simulate,
)
from rescon.consensus.attacks import ATTACKS, Split
from rescon.errors import GraphInputError, ThreatModelError


def colored_path():
    G = nx.path_graph(["a", "b", "c", "d", "e"])
    nx.set_node_attributes(G, {"a": "X", "b": "X", "c": "Y", "d": "X", "e": "Y"}, "color")
    return G


# ---------------------------------------------------------------- input errors
@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"adversaries": ["zz"]}, "'zz'"),
        ({"adversaries": ["a", "c"]}, "one color"),
        ({"F": -1}, "`F` must be >= 0"),
        ({"F": 1.5}, "`F` must be a non-negative integer"),
        ({"F": 2**40}, "`F` must be at most 2147483647"),
        ({"seed": -5}, "`seed` must be a non-negative integer, got -5"),
        ({"seed": True}, "`seed` must be None, an int or a SeedSequence, got True"),
        ({"init": [0.0, 1.0]}, "2 values for a graph of 5 nodes"),
        ({"init": [0.0, 1.0, np.nan, 0.0, 0.0]}, "node 'c' is not finite"),
        ({"init": {"b": np.inf}}, "node 'b' is not finite"),
        ({"init": {"q": 1.0}}, "unknown node 'q'"),
        ({"init": {"b": "1.5"}}, "node 'b' is not a number: '1.5'"),  # text, as in arrays
        ({"steps": 0}, "`steps` must be an integer >= 1, got 0"),
        ({"steps": 10**13}, "steps=10000000000000 needs about"),  # refused before allocating
        ({"algorithm": "msr"}, "unknown algorithm 'msr'"),
        ({"model": "global"}, "unknown threat model 'global'"),
        ({"attack": "boom"}, "unknown attack 'boom'"),
        ({"attack": "constant:volume=3"}, "no parameter 'volume'"),
        ({"attack": "split", "byzantine": False}, "needs byzantine=True"),
        ({"tol": -1}, "`tol`"),
        ({"adversaries": ["a", "a"]}, "listed twice"),
    ],
)
def test_bad_input_is_one_line_error_naming_the_value(kwargs, needle):
    """Each bad input raises a ValueError subclass whose single-line message names it."""
    args = {"F": 1, "steps": 5, **kwargs}
    with pytest.raises(ValueError) as info:
        simulate(colored_path(), **args)
    msg = str(info.value)
    assert needle in msg and "\n" not in msg


def test_threat_model_errors_say_which_rule():
    """Too many in total, too many in one node's in-neighbourhood, two colors (SPEC §3)."""
    G = nx.complete_graph(6)
    nx.set_node_attributes(G, {v: "A" if v < 4 else "B" for v in G}, "color")
    with pytest.raises(ThreatModelError, match="F-total model allows at most F=1"):
        simulate(G, F=1, adversaries=[0, 1], steps=2)
    with pytest.raises(ThreatModelError, match=r"node 2 has 2 \(0, 1\)"):
        simulate(G, F=1, adversaries=[0, 1], model="local", steps=2)
    with pytest.raises(ThreatModelError, match="share one color"):
        simulate(G, F=2, adversaries=[0, 5], steps=2)
    ok = simulate(G, F=1, adversaries=[0, 5], steps=2, allow_any_adversaries=True)
    assert ok.adversaries == (0, 5)


@pytest.mark.parametrize(
    ("W", "needle"),
    [
        ("row0-zero-self", "node 0 needs a self weight > 0"),
        ("edge-zero", "gives weight 0.0 to in-neighbour"),
        ("non-edge", "which is not an in-neighbour"),
        ("sum", "sums to"),
    ],
)
def test_weights_violating_the_rule_are_rejected(W, needle):
    """User weights: > 0 on N[i], zero elsewhere, rows summing to 1 (SPEC §3)."""
    G = nx.path_graph(3)
    M = np.array([[0.5, 0.5, 0.0], [0.25, 0.5, 0.25], [0.0, 0.5, 0.5]])
    if W == "row0-zero-self":
        M[0] = [0.0, 1.0, 0.0]
    elif W == "edge-zero":
        M[1] = [0.0, 0.5, 0.5]
    elif W == "non-edge":
        M[0] = [0.5, 0.25, 0.25]
    else:
        M[2] = [0.0, 0.5, 0.6]
    with pytest.raises(GraphInputError, match=needle):
        simulate(G, F=0, weights=M, steps=2)


def test_mapping_weights_equal_matrix_weights():
    """Weights given as node -> {node: w} behave exactly like the matrix form."""
    G = nx.path_graph(3)
    M = np.array([[0.5, 0.5, 0.0], [0.25, 0.5, 0.25], [0.0, 0.5, 0.5]])
    D = {i: {j: M[i, j] for j in range(3) if M[i, j]} for i in range(3)}
    a = simulate(G, F=0, weights=M, steps=5, seed=1).trajectories
    b = simulate(G, F=0, weights=D, steps=5, seed=1).trajectories
    np.testing.assert_array_equal(a, b)


# ---------------------------------------------------------------- tie-breaking
def tie_graph(first_color, second_color):
    # node 0 (x = 0) hears 1 and 2 (both 1.0, tie at the max), 3 (0.9) and 4 (0.1)
    G = nx.star_graph(4)
    colors = {0: "Z", 1: first_color, 2: second_color, 3: second_color, 4: first_color}
    nx.set_node_attributes(G, colors, "color")
    return G, {0: 0.0, 1: 1.0, 2: 1.0, 3: 0.9, 4: 0.1}


def test_tie_at_the_max_drops_the_group_of_the_first_node_in_node_order():
    """Two colors tie at the maximum: the color of the lower-indexed sender is dropped
    (documented rule in rescon.consensus.algorithms)."""
    G, init = tie_graph("A", "B")
    # R̄ (F=3) = {1, 2, 3}; node 1 ranks first -> color A = {1} dropped; keep 2, 3, 4
    x = simulate(G, algorithm="rcpc", F=3, init=init, steps=1).trajectories[1, 0]
    assert x == pytest.approx((0.0 + 1.0 + 0.9 + 0.1) / 4)
    G, init = tie_graph("B", "A")
    x = simulate(G, algorithm="rcpc", F=3, init=init, steps=1).trajectories[1, 0]
    assert x == pytest.approx((0.0 + 1.0 + 0.9 + 0.1) / 4)
    # same values, node order reversed: now the two-node group of node 1's color is first
    H = nx.relabel_nodes(tie_graph("A", "B")[0], {1: 2, 2: 1, 3: 3, 4: 4, 0: 0})
    H = nx.Graph(sorted(H.edges()))
    nx.set_node_attributes(H, {0: "Z", 1: "B", 2: "A", 3: "B", 4: "A"}, "color")
    x = simulate(
        H, algorithm="rcpc", F=3, init={0: 0.0, 1: 1.0, 2: 1.0, 3: 0.9, 4: 0.1}, steps=1
    ).trajectories[1, 0]
    assert x == pytest.approx((0.0 + 1.0 + 0.1) / 3)  # group B = {1, 3} dropped


def test_equal_values_enter_rbar_by_node_order():
    """Among equal values, R̄ takes the lower-indexed senders first: with F = 1 and two equal
    top values of different colors, only the first sender's group is dropped."""
    G = nx.star_graph(3)
    nx.set_node_attributes(G, {0: "Z", 1: "A", 2: "B", 3: "B"}, "color")
    init = {0: 0.0, 1: 2.0, 2: 2.0, 3: 1.0}
    x = simulate(G, algorithm="rcpc", F=1, init=init, steps=1).trajectories[1, 0]
    assert x == pytest.approx((0.0 + 2.0 + 1.0) / 3)  # R̄ = {1}; 2 and 3 kept


def test_same_input_same_trajectory():
    """Runs are deterministic for a seed (random initial values and random attacks)."""
    G = nx.random_regular_graph(4, 20, seed=3)
    kw = {"F": 1, "adversaries": [0], "attack": "random", "steps": 30, "seed": 7}
    np.testing.assert_array_equal(simulate(G, **kw).trajectories, simulate(G, **kw).trajectories)


# ---------------------------------------------------------------- result object
def test_result_shapes_exports_and_early_stop():
    """Trajectories (steps+1, n); adversary columns hold the sent value; JSON keys; pandas;
    early stop truncates at the first step with spread <= tol."""
    G = nx.complete_graph(6)
    r = simulate(
        G, algorithm="wmsr", F=1, adversaries=[5], attack="constant:value=7", steps=40, seed=2
    )
    assert r.trajectories.shape == (41, 6)
    assert (r.trajectories[:, 5] == 7.0).all()
    assert list(r.normal_mask) == [True] * 5 + [False]
    d = r.to_dict()
    for key in (
        "agreement",
        "agreement_step",
        "final_spread",
        "safety_held",
        "normal_min",
        "normal_max",
    ):
        assert key in d
    json.dumps(d)
    df = r.to_pandas()
    assert df.shape == (41, 6) and df.index.name == "step"
    e = simulate(
        G,
        algorithm="wmsr",
        F=1,
        adversaries=[5],
        attack="constant:value=7",
        steps=400,
        seed=2,
        early_stop=True,
        tol=1e-6,
    )
    assert e.agreement and e.steps_run == e.agreement_step
    assert e.trajectories.shape == (e.steps_run + 1, 6)
    assert e.spread[-1] <= 1e-6 < e.spread[-2]


def test_keep_trajectories_false_still_gives_verdicts():
    """Large runs may skip trajectories; the summary stays the same."""
    G = nx.cycle_graph(8)
    a = simulate(G, F=0, steps=50, seed=1)
    b = simulate(G, F=0, steps=50, seed=1, keep_trajectories=False)
    assert b.trajectories is None
    assert a.final_spread == b.final_spread and a.agreement_step == b.agreement_step


def test_plot_draws_normal_solid_and_adversaries_dashed():
    """.plot() returns an Axes: one solid line per normal node, dashed adversaries."""
    G = colored_path()
    r = simulate(G, F=1, adversaries=["c"], attack="oscillating", steps=10, seed=0)
    ax = r.plot()
    styles = [ln.get_linestyle() for ln in ax.get_lines()]
    assert styles.count("-") == 4 and styles.count("--") == 1


def test_plot_of_normal_values_near_the_largest_float_saves(tmp_path):
    """Outside the threat model normal values can be dragged to about 1e308, where
    matplotlib's tick locator overflowed and savefig raised a traceback; the "normal" zoom
    is clipped so that the figure is written."""
    G = nx.complete_graph(4)
    r = simulate(
        G,
        algorithm="wmsr",
        F=0,
        adversaries=[0],
        attack="ramp:rate=1e307",
        steps=30,
        allow_any_adversaries=True,
        init=[0, 0, 0.2, 0.4],
    )
    normal = r.trajectories[:, r.normal_mask]
    assert np.nanmax(normal) > 1e307  # the case at hand
    ax = r.plot()
    ax.figure.savefig(tmp_path / "huge.png")
    assert (tmp_path / "huge.png").stat().st_size > 0
    assert 0 < ax.get_ylim()[1] < 1e307


def test_safety_violation_is_reported_outside_the_threat_model():
    """Too many adversaries (opt-out) can drag a node out of [m0, M0]; the first violation is
    reported with its step and node."""
    G = nx.complete_graph(4)
    r = simulate(
        G,
        algorithm="wmsr",
        F=1,
        adversaries=[0, 1],
        attack="constant:value=100",
        steps=5,
        allow_any_adversaries=True,
        init=[0, 0, 0.2, 0.4],
    )
    assert not r.safety_held and r.first_violation == {"step": 1, "node": 2}


# ---------------------------------------------------------------- attacks
def test_attack_registry_parses_every_name():
    """Every registered attack parses from its name and round-trips through spec()."""
    for name in ATTACKS:
        a = parse_attack(name)
        assert parse_attack(a.spec()).spec() == a.spec()
    assert parse_attack("constant:value=1000").value == 1000.0
    s = parse_attack("split:high=5,low=-5")
    assert isinstance(s, Split) and (s.high, s.low) == (5.0, -5.0)


def test_constant_attack_per_adversary_mapping_and_hold():
    """Constant takes one value per adversary; Hold sends the initial value."""
    G = nx.complete_graph(5)
    r = simulate(G, F=2, adversaries=[0, 1], attack=Constant({0: 3.0, 1: -3.0}), steps=3)
    assert (r.trajectories[:, 0] == 3.0).all() and (r.trajectories[:, 1] == -3.0).all()
    h = simulate(G, F=2, adversaries=[0, 1], attack="hold", init=[9, 8, 0, 0, 0], steps=3)
    assert (h.trajectories[:, 0] == 9.0).all() and (h.trajectories[:, 1] == 8.0).all()


def test_callable_adaptive_attack_sees_current_state():
    """A user callable is called each round with the current states."""
    seen = []

    def fn(t, ctx):
        seen.append(ctx.x.copy())
        return np.full(ctx.n_adv, ctx.x[ctx.normal].max() + 1)

    G = nx.complete_graph(5)
    r = simulate(G, F=1, adversaries=[4], attack=fn, steps=4, seed=0)
    assert len(seen) == 5
    assert r.trajectories[1, 4] == seen[1][:4].max() + 1


# ---------------------------------------------------------------- time-varying
def test_time_varying_callable_matches_periodic_sequence():
    """A callable round -> graph gives the same run as the equivalent periodic sequence."""
    A, B = nx.cycle_graph(6), nx.complete_graph(6)
    seq = simulate(TimeVaryingNetwork([A, B]), F=1, adversaries=[0], steps=12, seed=4)
    fun = simulate(
        TimeVaryingNetwork(lambda t: [A, B][t % 2], base=A), F=1, adversaries=[0], steps=12, seed=4
    )
    np.testing.assert_array_equal(seq.trajectories, fun.trajectories)


def test_time_varying_local_model_checked_on_every_graph():
    """F-local is checked on each graph of the sequence."""
    A, B = nx.path_graph(5), nx.complete_graph(5)
    with pytest.raises(ThreatModelError, match="F-local"):
        simulate(TimeVaryingNetwork([A, B]), F=1, model="local", adversaries=[0, 4], steps=2)


def test_time_varying_later_graphs_colors_are_ignored():
    """Colors come from the base graph: a later graph's (even partial) color attribute is
    not read, as the module documents."""
    G0 = nx.complete_graph(4)
    nx.set_node_attributes(G0, {i: "rb"[i % 2] for i in range(4)}, "color")
    G1 = nx.cycle_graph(4)
    G1.nodes[0]["color"] = "zzz"
    tv = TimeVaryingNetwork([G0, G1])
    assert tv.base.coloring() == {0: "r", 1: "b", 2: "r", 3: "b"}
    res = simulate(tv, F=1, adversaries=[1], steps=5, seed=0)
    assert res.trajectories.shape == (6, 4)


# ---------------------------------------------------------------- batch
def test_run_trials_local_model_on_a_time_varying_network_meets_every_graph():
    """run_trials under F-local on a periodic time-varying network draws adversary sets that
    meet the rule in every graph of the sequence (a path and K4: one adversary), and refuses
    a callable network, whose rounds it cannot know."""
    tv = TimeVaryingNetwork([nx.path_graph(4), nx.complete_graph(4)])
    for seed in range(4):
        rows = run_trials(tv, F=1, model="local", n_trials=3, steps=10, seed=seed, as_frame=False)
        assert all(r["n_adversaries"] == 1 for r in rows)
    fun = TimeVaryingNetwork(lambda t: nx.complete_graph(4), base=nx.complete_graph(4))
    with pytest.raises(ThreatModelError, match="callable"):
        run_trials(fun, F=1, model="local", n_trials=1, steps=2, seed=0)
    assert (
        run_trials(fun, F=1, n_trials=1, steps=2, seed=0, as_frame=False)[0]["n_adversaries"] == 1
    )


def test_run_trials_table_seeds_and_threat_model():
    """One row per trial, adversaries of one color within the model, reproducible from the
    seed and independent of the executor."""
    G = nx.random_geometric_graph(40, 0.35, seed=2)
    nx.set_node_attributes(G, {v: v % 3 for v in G}, "color")
    for v in G:
        del G.nodes[v]["pos"]
    df = run_trials(G, F=2, model="local", n_trials=20, steps=60, seed=5)
    assert len(df) == 20 and df.safety_held.all()
    colors = nx.get_node_attributes(G, "color")
    for advs in df.adversaries:
        assert len({colors[a] for a in advs}) <= 1
        simulate(G, F=2, model="local", adversaries=advs, steps=1)  # passes the check
    again = run_trials(G, F=2, model="local", n_trials=20, steps=60, seed=5)
    assert df.equals(again)
    with ThreadPoolExecutor(2) as ex:
        par = run_trials(
            G, F=2, model="local", n_trials=20, steps=60, seed=5, executor=ex, chunk_size=7
        )
    assert df.equals(par)
    rows = run_trials(G, F=1, n_trials=3, steps=10, seed=5, as_frame=False, adversary_color=1)
    assert all(r["adversary_color"] == 1 and r["n_adversaries"] == 1 for r in rows)


def test_run_trials_passes_on_the_networks_notes():
    """A misspelt color_attr reads the graph as one color: simulate() says so in its
    notes, and run_trials, whose rows have no place for them, dropped the note silently.
    It warns now, and a DataFrame keeps the notes in attrs."""
    G = nx.cycle_graph(8)
    nx.set_node_attributes(G, {v: v % 2 for v in G}, "type")
    kw = {"F": 0, "n_trials": 2, "steps": 5, "seed": 1}
    with pytest.warns(UserWarning, match="run_trials: no node has the attribute 'colour'"):
        df = run_trials(G, color_attr="colour", **kw)
    assert any("'colour'" in note for note in df.attrs["notes"])
    G.add_edge(0, 0)
    with pytest.warns(UserWarning, match="ignored 1 self-loop"):
        rows = run_trials(G, color_attr="type", as_frame=False, **kw)
    assert len(rows) == 2
    G.remove_edge(0, 0)
    assert run_trials(G, color_attr="type", **kw).attrs["notes"] == []


def test_algorithm_registry_lists_both_rules():
    """The registry maps names to kernel codes; both rules are present."""
    assert {a.code for a in ALGORITHMS.values()} == {0, 1}
    assert set(ALGORITHMS) == {"wmsr", "rcpc"}


@pytest.mark.parametrize("module", ["attacks", "timevarying", "engine", "batch", "worst_case"])
def test_docstring_examples_run(module):
    """The numpydoc examples of the consensus modules are correct."""
    import doctest
    import importlib

    mod = importlib.import_module(f"rescon.consensus.{module}")
    result = doctest.testmod(mod)
    assert result.attempted > 0 and result.failed == 0


def test_package_reference_update_agrees_with_the_kernel():
    """``algorithms.reference_update`` (the readable rule, used by the benchmark) gives the
    kernel's first step on a random colored graph with ties."""
    from rescon.consensus.algorithms import reference_update
    from rescon.network import as_network

    rng = np.random.default_rng(4)
    G = nx.gnp_random_graph(25, 0.4, seed=4)
    nx.set_node_attributes(G, {v: int(rng.integers(3)) for v in G}, "color")
    net = as_network(G)
    init = rng.integers(0, 4, 25).astype(float)
    for alg in ("wmsr", "rcpc"):
        r = simulate(G, algorithm=alg, F=2, init=init, steps=1)
        for i in range(25):
            nb = net.in_neighbors(i)
            want = reference_update(alg, init[i], init[nb].tolist(), net.colors[nb].tolist(), 2)
            assert r.trajectories[1, i] == pytest.approx(want, abs=1e-12)
