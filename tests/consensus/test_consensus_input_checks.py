"""Input checks at the simulator's doors: user mistakes give one-line rescon errors naming the
parameter, and labelled or numpy inputs are read the way the user meant."""

from __future__ import annotations

import dataclasses
import re

import networkx as nx
import numpy as np
import pytest

import rescon
from rescon.consensus import (
    CallableAttack,
    Constant,
    Extremes,
    Oscillating,
    Ramp,
    RandomAttack,
    Split,
    TimeVaryingNetwork,
    run_trials,
    simulate,
    worst_case_attack,
)
from rescon.errors import GraphInputError, ResconError, ThreatModelError
from rescon.network import as_network
from rescon.robustness.results import Certificate

K4, K5 = nx.complete_graph(4), nx.complete_graph(5)
P2 = nx.path_graph(2)


def pendant_k4():
    # K4 plus node 4 hanging off node 0: ({4, 0}, {1, 2, 3}) violates (2, 2)-robustness
    G = nx.complete_graph(4)
    G.add_edge(4, 0)
    return G


def _sim(G=K5, **kw):
    return lambda: simulate(G, **{"F": 1, "steps": 2, **kw})


def _trials(**kw):
    return lambda: run_trials(K5, **{"F": 1, "n_trials": 2, "steps": 2, "as_frame": False, **kw})


def _no_trajectories():
    return simulate(K5, F=1, steps=2, keep_trajectories=False)


class _NoExecutor:
    pass


BAD_INPUTS = {
    # 1. dim and empty state
    "dim-text": (_sim(dim="a"), "`dim` must be an integer >= 1, got 'a'"),
    "dim-float": (_sim(dim=2.7), "`dim` must be an integer >= 1, got 2.7"),
    "dim-bool": (_sim(dim=True), "`dim` must be an integer >= 1"),
    "dim-zero": (_sim(dim=0), "`dim` must be an integer >= 1, got 0"),
    "init-0-columns": (_sim(K4, init=np.zeros((4, 0))), "`init` has 0 columns"),
    "init-empty-value": (_sim(K4, init={0: []}), "`init` value for node 0 is empty"),
    # 2. init that is no array of numbers
    "init-ragged": (_sim(K4, init=[[1.0], [1.0, 2.0], 3.0, 4.0]), "`init` must be"),
    "init-strings": (_sim(K4, init=["a", "b", "c", "d"]), "`init` must be"),
    "init-set": (_sim(K4, init={1.0, 2.0, 3.0, 4.0}), "`init` must be"),
    # 4. weights mapping
    "weight-text": (
        _sim(P2, F=0, weights={0: {0: "x", 1: 0.5}, 1: {0: 0.5, 1: 0.5}}),
        "node 0 gives a non-numeric weight 'x'",
    ),
    "weight-row-not-mapping": (
        _sim(P2, F=0, weights={0: 0.5, 1: {0: 0.5, 1: 0.5}}),
        "row of node 0 must be a mapping",
    ),
    # 5. F
    "F-text": (_sim(F="2"), "`F` must be a non-negative integer, got '2'"),
    "F-bool": (_sim(F=True), "`F` must be a non-negative integer, got True"),
    # 6. batches
    "init-low-above-high": (
        _trials(init_low=5, init_high=1),
        "`init_low` must be <= `init_high`",
    ),
    "init-low-nan": (_trials(init_low=np.nan), "`init_low` must be finite"),
    "init-high-text": (_trials(init_high="x"), "`init_high` must be a number"),
    "chunk-size-zero": (
        _trials(chunk_size=0, executor=_NoExecutor()),
        "`chunk_size` must be an integer >= 1, got 0",
    ),
    "executor-without-submit": (_trials(executor=_NoExecutor()), "`executor` must be"),
    "n-adversaries-float": (_trials(n_adversaries=1.5), "`n_adversaries` must be an integer"),
    # 7. attack parameters
    "extremes-high": (lambda: Extremes(high="abc"), "extremes attack: `high` must be a number"),
    "oscillating-period": (
        lambda: Oscillating(period="x"),
        "oscillating attack: `period` must be a number",
    ),
    "ramp-rate": (lambda: Ramp(rate=[1, 2]), "ramp attack: `rate` must be a number"),
    "random-low": (lambda: RandomAttack(low="a"), "random attack: `low` must be a number"),
    "split-high": (lambda: Split(high=None), "split attack: `high` must be a number"),
    "constant-text": (lambda: Constant("abc"), "constant attack: `value` must be a number"),
    "constant-seq": (lambda: Constant(["a", 1]), "constant attack: `value` must be a number"),
    "constant-map": (lambda: Constant({0: "a"}), "constant attack: `value[0]` must be"),
    "callable-returns-text": (
        _sim(adversaries=[0], attack=CallableAttack(lambda t, c: ["x"] * c.n_adv)),
        "callable attack 'callable:<lambda>' returned ['x']",
    ),
    # complex values were cast to real, the imaginary part dropped with a ComplexWarning
    "callable-returns-complex": (
        _sim(adversaries=[0], attack=CallableAttack(lambda t, c: np.array([1j] * c.n_adv))),
        "callable attack 'callable:<lambda>' returned array([0.+1.j])",
    ),
    "constant-complex-array": (
        lambda: Constant(np.array([1 + 0j])),
        "constant attack: `value` must be a number, a sequence of numbers",
    ),
    # 8. a single graph for a sequence
    "tv-one-network": (lambda: TimeVaryingNetwork(as_network(K5)), "wrap one graph in a list"),
    "tv-one-nx-graph": (lambda: TimeVaryingNetwork(K5), "wrap one graph in a list"),
    # 9. user certificates
    "certificate-not-violating": (
        lambda: worst_case_attack(nx.complete_graph(6), 1, certificate=([0], [1])),
        "certificate: the pair S1=['0'], S2=['1'] does not violate (2,2)-robustness",
    ),
    "certificate-unknown-node": (
        lambda: worst_case_attack(K5, 1, certificate=([0], [99])),
        "certificate: unknown node 99",
    ),
    "worst-case-a-text": (
        lambda: worst_case_attack(pendant_k4(), 1, a="x"),
        "worst-case attack: `a` must be a number, got 'x'",
    ),
    "worst-case-b-none": (
        lambda: worst_case_attack(pendant_k4(), 1, b=None),
        "worst-case attack: `b` must be a number, got None",
    ),
    "worst-case-on-another-graph": (
        lambda: worst_case_attack(nx.Graph([(0, 1)]), 1).simulate(nx.path_graph(3)),
        "not the graph the attack was built for (it has node '2', which the attack does not",
    ),
    "worst-case-on-a-smaller-graph": (
        lambda: worst_case_attack(nx.path_graph(3), 1).simulate(nx.Graph([(0, 1)])),
        "not the graph the attack was built for (it lacks node '2')",
    ),
    "worst-case-width-overflows": (
        lambda: worst_case_attack(nx.path_graph(6), 1, a=-1e308, b=1e308),
        "with a finite b - a",
    ),
    # 10. the attack's own parameters
    "worst-case-fixed-F": (
        lambda: worst_case_attack(pendant_k4(), 1, certificate=([4, 0], [1, 2, 3])).simulate(
            pendant_k4(), F=2
        ),
        "`F` is fixed by the worst-case attack",
    ),
    # 11. exports without trajectories
    "to-pandas-no-trajectories": (
        lambda: _no_trajectories().to_pandas(),
        "keep_trajectories=True",
    ),
    "to-csv-no-trajectories": (
        lambda: _no_trajectories().to_csv("unused.csv"),
        "keep_trajectories=True",
    ),
    "plot-no-trajectories": (lambda: _no_trajectories().plot(), "keep_trajectories=True"),
    "adversary-bool": (
        lambda: simulate(nx.complete_graph(6), F=2, adversaries=[True], steps=2),
        "adversaries: unknown node True (a bool names no node 0 or 1)",
    ),
    "adversary-bool-mask": (
        lambda: simulate(nx.complete_graph(6), F=2, adversaries=np.arange(6) == 2, steps=2),
        "adversaries: a boolean mask is not a list of nodes",
    ),
    "to-csv-bad-sep": (
        lambda: simulate(K5, F=1, steps=2).to_csv("unused.csv", sep="|"),
        "sep must be ',', ';' or a tab, got '|'",
    ),
}


@pytest.mark.parametrize(("call", "needle"), BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
def test_user_mistake_is_one_line_rescon_error_naming_it(call, needle):
    """Each mistake raises GraphInputError (a ResconError and ValueError), not a numpy or
    Python traceback, with a single-line message naming the parameter at fault."""
    with pytest.raises(GraphInputError) as info:
        call()
    msg = str(info.value)
    assert isinstance(info.value, ResconError)
    assert needle in msg, msg
    assert "\n" not in msg


def test_numpy_integers_are_accepted_where_ints_are():
    """``F``, ``dim``, ``n_adversaries`` and ``chunk_size`` take numpy integers like ints."""
    r = simulate(K5, F=np.int64(1), dim=np.int32(2), steps=2, seed=0)
    assert r.F == 1 and r.dim == 2 and r.trajectories.shape == (3, 5, 2)
    rows = run_trials(
        K5, F=np.int64(2), n_adversaries=np.int64(2), chunk_size=np.int64(1), n_trials=2,
        steps=2, as_frame=False,
    )  # fmt: skip
    assert [row["n_adversaries"] for row in rows] == [2, 2]


def test_pandas_init_is_read_by_index_labels():
    """A Series (or DataFrame) is matched to nodes by its index, like an init dict, not by
    position: a reversed index gives node 6 the first value."""
    pd = pytest.importorskip("pandas")
    G = nx.complete_graph(7)
    s = pd.Series(np.arange(7.0), index=range(6, -1, -1))
    r = simulate(G, F=0, init=s, steps=1)
    np.testing.assert_array_equal(r.trajectories[0], np.arange(7.0)[::-1])
    part = simulate(G, F=0, init=pd.Series({3: 9.0}), steps=1, seed=1)
    assert part.trajectories[0, 3] == 9.0
    df = pd.DataFrame(np.arange(14.0).reshape(7, 2), index=range(6, -1, -1))
    v = simulate(G, F=0, init=df, steps=1)
    np.testing.assert_array_equal(v.trajectories[0, 0], [12.0, 13.0])
    with pytest.raises(GraphInputError, match="node 1 appears twice"):
        simulate(G, F=0, init=pd.Series([0.0, 1.0], index=[1, 1]), steps=1)
    with pytest.raises(GraphInputError, match="unknown node 'q'"):
        simulate(G, F=0, init=pd.Series({"q": 1.0}), steps=1)


@pytest.mark.parametrize(
    "certificate",
    [
        ([4, 0], [1, 2, 3]),
        {"S1": [4, 0], "S2": [1, 2, 3]},
        Certificate((0, 4), (1, 2, 3)),
    ],
    ids=["pair", "mapping", "Certificate"],
)
def test_worst_case_accepts_every_certificate_form(certificate):
    """worst_case_attack takes the certificate forms verify_certificate accepts and builds
    the same attack from each (Theorem 1a, necessity: node 0 is the one valid node)."""
    wc = worst_case_attack(pendant_k4(), 1, certificate=certificate)
    assert wc.adversaries == (0,) and wc.S1 == (0, 4) and wc.S2 == (1, 2, 3)


def test_worst_case_runs_under_the_local_model_too():
    """Its at most F adversaries meet F-local as well, so model="local" runs the same attack
    and still blocks consensus."""
    G = pendant_k4()
    wc = worst_case_attack(G, 1, certificate=([4, 0], [1, 2, 3]))
    local = wc.simulate(G, model="local", steps=30)
    total = wc.simulate(G, steps=30)
    assert local.model == "local" and not local.agreement
    np.testing.assert_array_equal(local.trajectories, total.trajectories)


def test_worst_case_simulates_with_the_colors_it_was_built_from():
    """A graph whose colors live in another attribute than ``color``: the attack is built
    from that coloring, and WorstCase.simulate reads the same attribute, so it still blocks
    (under the ``color`` attribute node 6 would see two colors outside and count)."""
    G = nx.complete_graph(6)
    G.add_edges_from([(6, 0), (6, 1)])
    nx.set_node_attributes(G, {0: "a", 1: "a", 2: "b", 3: "b", 4: "b", 5: "b", 6: "b"}, "type")
    nx.set_node_attributes(G, {0: "x", 1: "y", 2: "x", 3: "y", 4: "x", 5: "x", 6: "x"}, "color")
    wc = worst_case_attack(G, 2, color_attr="type")
    assert wc is not None and wc.color_attr == "type"
    assert not wc.simulate(G, steps=50).agreement


def test_results_and_worst_case_init_are_read_only():
    """Returned arrays (and WorstCase.init) cannot be changed in place; the caller's own
    array handed to SimulationResult keeps its flags."""
    r = simulate(K5, F=1, adversaries=[0], steps=3, dim=2, seed=0)
    for name in ("trajectories", "spread", "normal_mask", "normal_min", "initial_max"):
        arr = getattr(r, name)
        assert not arr.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            arr[...] = 0
    s = simulate(K5, F=1, steps=3, seed=0, early_stop=True, tol=1.0)
    assert not s.trajectories.flags.writeable and not s.spread.flags.writeable
    mine = np.zeros(4)
    copy = dataclasses.replace(s, spread=mine)
    assert mine.flags.writeable and not copy.spread.flags.writeable
    wc = worst_case_attack(pendant_k4(), 1, certificate=([4, 0], [1, 2, 3]))
    with pytest.raises(TypeError):
        wc.init[4] = 0.5  # type: ignore[index]
    assert dict(wc.init)[4] == 0.0


def test_f_local_on_a_time_varying_network_names_the_graph():
    """An adversary set that breaks F-local in one graph of the sequence is refused, naming
    that graph; a set that respects every graph runs."""
    import networkx as nx

    import rescon
    from rescon.consensus import TimeVaryingNetwork
    from rescon.errors import ThreatModelError

    tv = TimeVaryingNetwork([nx.cycle_graph(6), nx.complete_graph(6)])
    with pytest.raises(ThreatModelError, match=r"^graph 1 of the time-varying network: F-local"):
        rescon.simulate(tv, F=1, model="local", adversaries=[0, 3])
    ok = TimeVaryingNetwork([nx.cycle_graph(6), nx.cycle_graph(6)])
    assert rescon.simulate(ok, F=1, model="local", adversaries=[0, 3], steps=5).steps == 5


@pytest.mark.parametrize(
    "spec, needle",
    [
        ("hold:x=1", "attack 'hold' has no parameter 'x'; accepted: none"),
        ("hold:args=1", "has no parameter 'args'"),
        ("extremes:hi=5", "accepted: high, low, mode"),
        ("constant:value=1,value=2", "parameter 'value' is given twice"),
        ("nan:value=inf", "attack 'nan' fixes value=nan"),
    ],
)
def test_attack_spec_errors_name_the_parameter(spec, needle):
    """An unknown attack parameter is named with the accepted ones (never 'args, kwargs'),
    and a parameter given twice is refused rather than silently keeping the last."""
    from rescon.consensus.attacks import parse_attack

    with pytest.raises(GraphInputError, match=re.escape(needle)):
        parse_attack(spec)


def test_a_seed_sequence_seeds_the_same_run_each_time_it_is_passed():
    # simulate and run_trials spawned from the caller's SeedSequence itself, which advanced
    # it: the same object passed twice gave two different runs
    ss = np.random.SeedSequence(5)
    first = simulate(K5, F=1, adversaries=[0], steps=3, seed=ss).trajectories
    again = simulate(K5, F=1, adversaries=[0], steps=3, seed=ss).trajectories
    assert np.array_equal(first, again)
    assert ss.n_children_spawned == 0
    rows = run_trials(K5, F=1, n_trials=3, steps=5, seed=ss, as_frame=False)
    assert rows == run_trials(K5, F=1, n_trials=3, steps=5, seed=ss, as_frame=False)
    # the documented rerun recipe: trial k's initial values come from child k of
    # seed.spawn(n_trials), which the caller's untouched SeedSequence still gives
    child = ss.spawn(3)[1]
    x0 = np.random.default_rng(child.spawn(3)[1]).uniform(0.0, 1.0, size=(5, 1))[:, 0]
    rerun = simulate(
        K5, F=1, adversaries=rows[1]["adversaries"], init=x0, steps=5, early_stop=True, tol=1e-9
    )
    assert rerun.final_spread == rows[1]["final_spread"]


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"allow_any_adversaries": "no"}, "allow_any_adversaries"),
        ({"byzantine": "False"}, "byzantine"),
        ({"early_stop": "no"}, "early_stop"),
        ({"keep_trajectories": 0}, "keep_trajectories"),
    ],
)
def test_flags_must_be_bools_not_truthy_values(kwargs, name):
    # read by truthiness, allow_any_adversaries="no" skipped the threat-model check (these
    # two adversaries of one color are too many for F=1) and byzantine="False" ran and
    # reported a Byzantine run
    with pytest.raises(GraphInputError, match=f"`{name}` must be True or False"):
        simulate(K5, F=1, adversaries=[0, 1], steps=3, seed=0, **kwargs)
    with pytest.raises(GraphInputError, match="`as_frame` must be True or False"):
        run_trials(K5, F=1, n_trials=1, steps=3, as_frame="no")
    # numpy's bools are bools
    r = simulate(K5, F=2, adversaries=[0, 1], steps=3, seed=0, byzantine=np.bool_(False))
    assert r.byzantine is False


def test_weights_given_as_a_dataframe_are_read_by_their_labels():
    # read by position, the same matrix with its rows and columns in another order gave
    # each node the weights meant for another, silently
    pd = pytest.importorskip("pandas")
    G = nx.path_graph(["a", "b", "c"])
    rows = [[0.6, 0.4, 0.0], [0.25, 0.5, 0.25], [0.0, 0.5, 0.5]]
    W = pd.DataFrame(rows, index=list("abc"), columns=list("abc"))
    init = {"a": 0.0, "b": 1.0, "c": 2.0}
    want = simulate(G, F=0, weights=np.array(rows), init=init, steps=2).trajectories
    shuffled = W.loc[list("cab"), list("bca")]
    got = simulate(G, F=0, weights=shuffled, init=init, steps=2).trajectories
    assert np.array_equal(got, want)
    with pytest.raises(GraphInputError, match="weights: node 'c' is missing from the columns"):
        simulate(G, F=0, weights=W.loc[:, ["a", "b"]], steps=2)
    with pytest.raises(GraphInputError, match=r"weights \(index\): unknown node 0"):
        simulate(G, F=0, weights=pd.DataFrame(rows), steps=2)


def test_an_int_past_the_float_range_is_a_one_line_error_naming_where():
    # float(10**400) raises OverflowError: it came out as a bare traceback naming no node
    with pytest.raises(GraphInputError, match="`init` value for node 0 is too large"):
        simulate(K5, F=1, init={0: 10**400}, steps=2)
    W = {i: {j: 0.2 for j in range(5)} for i in range(5)}
    W[3][1] = 10**400
    with pytest.raises(GraphInputError, match="node 3 gives a non-numeric weight"):
        simulate(K5, F=1, weights=W, steps=2)
    with pytest.raises(GraphInputError, match="`value` must be a number"):
        Constant(10**400)


@pytest.mark.parametrize("adaptive", [False, True])
@pytest.mark.parametrize("byzantine", [False, True])
def test_a_user_attack_of_the_wrong_shape_is_refused_not_reshaped(adaptive, byzantine):
    # values() of shape (d, n_adv) = (3, 2) for (n_adv, d) = (2, 3): reshaped, adversary 0
    # was recorded (and sent) as (10, 30, 20), a row of another layout; junk from a
    # non-adaptive attack was a numpy ValueError traceback from Attack.schedule
    from rescon.consensus import Attack

    class Transposed(Attack):
        name = "transposed"

        def values(self, t, ctx):
            return np.array([[10.0, 30.0], [20.0, 40.0], [50.0, 60.0]])

    class Junk(Attack):
        name = "junk"

        def values(self, t, ctx):
            return None

    Transposed.adaptive = Junk.adaptive = adaptive
    kw = dict(F=2, adversaries=[0, 1], dim=3, steps=2, seed=0, byzantine=byzantine)
    with pytest.raises(GraphInputError, match=r"shape \(2, 3\), got shape \(3, 2\)"):
        simulate(K5, attack=Transposed(), **kw)
    with pytest.raises(GraphInputError, match=r"'junk': values\(\) .* got None"):
        simulate(K5, attack=Junk(), **kw)

    class Right(Attack):
        name = "right"

        def values(self, t, ctx):
            return np.array([[10.0, 20.0, 50.0], [30.0, 40.0, 60.0]])

    Right.adaptive = adaptive
    r = simulate(K5, attack=Right(), **{**kw, "byzantine": False})
    assert r.trajectories[0, 0].tolist() == [10.0, 20.0, 50.0]


def test_color_attr_that_a_time_varying_network_did_not_read_is_refused():
    # the colors of a time-varying network are read when it is built: simulate's own
    # color_attr was silently ignored, so a graph colored by 'kind' ran as one color and
    # adversaries of two kinds passed the one-color rule
    G = nx.complete_graph(5)
    nx.set_node_attributes(G, {v: "AB"[v % 2] for v in G}, "kind")
    tv = TimeVaryingNetwork([G, nx.cycle_graph(5)])
    with pytest.raises(GraphInputError, match="read its colors from 'color'"):
        simulate(tv, F=2, adversaries=[0, 1], steps=2, color_attr="kind")
    with pytest.raises(GraphInputError, match="read its colors from 'color'"):
        run_trials(tv, F=1, n_trials=1, steps=2, color_attr="kind")
    tv = TimeVaryingNetwork([G, nx.cycle_graph(5)], color_attr="kind")
    with pytest.raises(ThreatModelError, match="must share one color"):
        simulate(tv, F=2, adversaries=[0, 1], steps=2, color_attr="kind")
    assert simulate(tv, F=1, adversaries=[0], steps=2).colors == tuple("ABABA")


@pytest.mark.parametrize("adaptive", [False, True])
def test_an_attack_cannot_write_the_states_it_reads(adaptive):
    """ctx.x (the live states) and ctx.init are read-only views: an attack writing into
    them changed the normal nodes' states outside every rule of the algorithm."""
    from rescon.consensus import Attack

    class Vandal(Attack):
        name = "vandal"

        def values(self, t, ctx):
            target = ctx.x if ctx.x is not None else ctx.init
            target[2] = 1e9  # a normal node
            return np.zeros((ctx.n_adv, ctx.d))

    Vandal.adaptive = adaptive
    with pytest.raises(ValueError, match="read-only"):
        simulate(K5, F=1, adversaries=[0], attack=Vandal(), steps=3, seed=0)


def test_f_local_counts_only_what_normal_nodes_hear():
    """Adversaries that hear each other are no breach of F-local: the bound is on the
    in-neighbours of each *normal* node. A triangle of adversaries, each heard by one
    normal node, is a valid 1-local set; a normal node hearing two is not."""
    G = nx.Graph([(0, 1), (1, 2), (2, 0), (0, 3), (1, 4), (2, 5), (3, 4), (4, 5), (5, 3)])
    nx.set_node_attributes(G, 0, "color")
    res = rescon.simulate(G, F=1, model="local", adversaries=[0, 1, 2], steps=5)
    assert res.steps == 5 and res.model == "local"
    G.add_edge(1, 3)
    with pytest.raises(ThreatModelError, match=r"node 3 has 2"):
        rescon.simulate(G, F=1, model="local", adversaries=[0, 1, 2], steps=5)
