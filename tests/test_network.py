"""Tests of rescon.network.as_network, the one input normaliser (SPEC §1)."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rescon.errors import GraphInputError
from rescon.network import DEFAULT_COLOR, Network, as_network


def in_sets(net: Network) -> dict:
    """label -> set of in-neighbour labels."""
    return {net.labels[i]: set(net.label_list(net.in_neighbors(i))) for i in range(net.n)}


def test_undirected_graph_in_neighbours_are_neighbours():
    """For an undirected graph N(v) is the neighbourhood, each edge counted once."""
    net = as_network(nx.path_graph(4))
    assert in_sets(net) == {0: {1}, 1: {0, 2}, 2: {1, 3}, 3: {2}}
    assert net.n_edges == 3 and not net.directed


def test_digraph_uses_in_neighbours():
    """An edge u -> v makes u an in-neighbour of v, not the reverse (SPEC §1)."""
    g = nx.DiGraph([("a", "b"), ("b", "c"), ("c", "a"), ("a", "c")])
    net = as_network(g)
    assert net.directed and net.n_edges == 4
    assert in_sets(net) == {"a": {"c"}, "b": {"a"}, "c": {"a", "b"}}
    # out_csr is the transpose of the in-CSR
    indptr, indices = net.out_csr()
    out = {
        net.labels[i]: set(net.label_list(indices[indptr[i] : indptr[i + 1]])) for i in range(net.n)
    }
    assert out == {"a": {"b", "c"}, "b": {"c"}, "c": {"a"}}


def test_labels_kept_in_node_order():
    """User labels of any hashable type are kept, in the graph's node order, never renumbered."""
    g = nx.Graph()
    g.add_nodes_from(["z", 7, (1, 2), "a"])
    g.add_edges_from([("z", 7), ((1, 2), "a")])
    net = as_network(g)
    assert net.labels == ("z", 7, (1, 2), "a")
    assert net.index_of((1, 2)) == 2
    with pytest.raises(GraphInputError, match="unknown node 'q'"):
        net.index_of("q")


def test_a_bool_names_only_a_bool_label():
    """True == 1 and hashes alike, so a dict lookup took True for node 1 (and a boolean
    mask for nodes 0 and 1); a bool now names only a bool label, and ints never a bool."""
    net = as_network(nx.path_graph(3))
    assert net.index_of(1) == 1 and net.index_of(np.int64(2)) == 2
    for flag in (True, np.True_, False):
        with pytest.raises(GraphInputError, match="a bool names no node 0 or 1"):
            net.index_of(flag)
    flags = as_network(nx.Graph([(True, "x"), (False, "x")]))
    assert flags.index_of(True) == 0 and flags.index_of(np.False_) == 2
    with pytest.raises(GraphInputError, match="unknown node 1"):
        flags.index_of(1)


def test_multigraph_self_loops_and_duplicates_noted():
    """MultiGraph parallel edges and self-loops are dropped and reported in notes."""
    g = nx.MultiGraph()
    g.add_edges_from([(0, 1), (0, 1), (1, 0), (1, 1), (1, 2)])
    net = as_network(g)
    assert net.n_edges == 2
    assert in_sets(net) == {0: {1}, 1: {0, 2}, 2: {1}}
    assert net.notes == ("ignored 1 self-loop(s)", "ignored 2 duplicate edge(s)")


def test_multidigraph_antiparallel_edges_are_distinct():
    """In a digraph u -> v and v -> u are two edges, not duplicates."""
    g = nx.MultiDiGraph([(0, 1), (1, 0), (0, 1)])
    net = as_network(g)
    assert net.n_edges == 2
    assert net.notes == ("ignored 1 duplicate edge(s)",)


def test_uncolored_graph_is_one_color():
    """A graph without any color attribute is a one-color network (SPEC §1)."""
    net = as_network(nx.complete_graph(4))
    assert net.n_colors == 1 and net.color_labels == (DEFAULT_COLOR,)
    assert net.largest_class == 4


def test_partial_colors_error_names_node():
    """Some nodes colored and others not is an error naming the first uncolored node."""
    g = nx.path_graph(3)
    g.nodes[0]["color"] = "r"
    g.nodes[2]["color"] = "b"
    with pytest.raises(GraphInputError, match="node 1 has no color"):
        as_network(g)


def test_nan_color_is_a_missing_color_not_a_color_of_its_own():
    """NaN (pandas' and numpy's missing value) is no color: with other colors present it is
    the missing-color error, never one extra color per NaN node (NaN != NaN)."""
    g = nx.path_graph(4)
    nx.set_node_attributes(g, {0: "r", 1: float("nan"), 2: np.float64("nan"), 3: "r"}, "color")
    with pytest.raises(GraphInputError, match="node 1 has no color"):
        as_network(g)
    nx.set_node_attributes(g, float("nan"), "color")
    assert as_network(g).n_colors == 1
    with pytest.raises(GraphInputError, match="node 2 has color nan, a missing value"):
        as_network(nx.path_graph(3)).with_coloring({0: 1, 1: 1, 2: float("nan")})


@pytest.mark.parametrize("dtype", [np.float32, np.float16])
def test_nan_of_a_narrow_numpy_float_is_a_missing_color(dtype):
    """A float32 / float16 NaN (not a float subclass, as float64 is) counts as no color
    too: each NaN node was a color of its own (4 colors here instead of an error)."""
    colors = np.array([0, 1, np.nan, np.nan], dtype=dtype)
    g = nx.path_graph(4)
    nx.set_node_attributes(g, dict(zip(g, colors, strict=True)), "color")
    with pytest.raises(GraphInputError, match="node 2 has no color"):
        as_network(g)
    with pytest.raises(GraphInputError, match="node 2 has no color"):
        as_network(nx.path_graph(4), colors=colors)


def test_colors_mapping_overrides_and_unknown_nodes():
    """colors= overrides the attribute; naming an unknown node is an error naming it."""
    g = nx.path_graph(3)
    nx.set_node_attributes(g, "r", "color")
    net = as_network(g, colors={1: "b"})
    assert net.coloring() == {0: "r", 1: "b", 2: "r"}
    assert net.color_labels == ("r", "b")
    assert net.color_class_sizes().tolist() == [2, 1]
    with pytest.raises(GraphInputError, match="unknown node 9"):
        as_network(g, colors={9: "b"})


def test_color_attr_picks_attribute():
    """color_attr= reads the coloring from another node attribute."""
    g = nx.Graph()
    g.add_node("a", os="linux")
    g.add_node("b", os="bsd")
    assert as_network(g, color_attr="os").coloring() == {"a": "linux", "b": "bsd"}
    assert as_network(g).n_colors == 1


def test_empty_graph_and_non_graph_refused():
    """An empty graph and a non-graph object are GraphInputErrors."""
    with pytest.raises(GraphInputError, match="empty"):
        as_network(nx.Graph())
    with pytest.raises(GraphInputError, match="expected a networkx graph"):
        as_network([(0, 1)])


def test_network_passes_through_and_recolors():
    """A Network is returned as is; colors= gives a recolored copy with the same graph."""
    net = as_network(nx.cycle_graph(4))
    assert as_network(net) is net
    net2 = as_network(net, colors={0: "x"})
    assert net2.coloring() == {0: "x", 1: 0, 2: 0, 3: 0}
    assert net2.indices is net.indices


def test_isolated_nodes_fine():
    """Isolated nodes are part of the network with in-degree 0."""
    g = nx.Graph()
    g.add_nodes_from([0, 1, 2])
    g.add_edge(0, 1)
    net = as_network(g)
    assert net.in_degree.tolist() == [1, 1, 0]


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 10), directed=st.booleans(), data=st.data())
def test_csr_matches_networkx_and_round_trips(n, directed, data):
    """The in-CSR equals networkx's predecessors/neighbours; to_networkx inverts as_network."""
    pairs = data.draw(
        st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=30)
    )
    g = nx.DiGraph() if directed else nx.Graph()
    g.add_nodes_from(range(n))
    for v in range(n):
        g.nodes[v]["color"] = data.draw(st.integers(0, 3))
    g.add_edges_from(pairs)
    net = as_network(g)
    for i, v in enumerate(net.labels):
        expect = set(g.predecessors(v) if directed else g.neighbors(v)) - {v}
        assert set(net.label_list(net.in_neighbors(i))) == expect
        assert np.all(np.diff(net.in_neighbors(i)) > 0)  # sorted, no repeats
    h = net.to_networkx()

    def edge_set(x):
        es = {(u, v) for u, v in x.edges if u != v}
        return es if directed else {frozenset(e) for e in es}

    assert edge_set(h) == edge_set(g)
    assert nx.utils.graphs_equal(as_network(h).to_networkx(), h)
    assert dict(h.nodes(data="color")) == dict(g.nodes(data="color"))


def test_boolean_colors_stay_apart_from_numbers():
    """True == 1 in Python, but a color true is not the color 1 (JSON colors files keep
    both types); 1 and 1.0 are the same number and the same color."""
    g = nx.path_graph(4)
    nx.set_node_attributes(g, {0: 1, 1: True, 2: 1.0, 3: "1"}, "color")
    net = as_network(g)
    assert net.n_colors == 3
    assert net.coloring()[1] is True


def test_network_arrays_are_read_only_views():
    """A Network's arrays cannot be written through it (results may share them with the
    caller's network), while the caller's own arrays stay writable."""
    indptr = np.array([0, 1, 2], dtype=np.int64)
    net = as_network(nx.path_graph(2))
    for arr in (net.indptr, net.indices, net.colors):
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 1
    other = Network(
        labels=(0, 1),
        indptr=indptr,
        indices=np.array([1, 0], dtype=np.int32),
        colors=np.zeros(2, dtype=np.int32),
        color_labels=(0,),
        directed=False,
        n_edges=1,
    )
    assert indptr.flags.writeable and not other.indptr.flags.writeable


def test_pandas_missing_values_count_as_no_color():
    """pd.NA and pd.NaT (pandas' nullable columns) are no color, as NaN is (README)."""
    pd = pytest.importorskip("pandas")
    for missing in (pd.NA, pd.NaT):
        g = nx.path_graph(3)
        nx.set_node_attributes(g, {0: "linux", 1: "win", 2: missing}, "color")
        with pytest.raises(GraphInputError, match="node 2 has no color"):
            as_network(g)


def test_colors_argument_takes_sequences_and_series():
    """colors= may be a mapping, a sequence in node order or a pandas Series (by its
    index); a wrong length or another type is a one-line error."""
    g = nx.path_graph(["a", "b", "c"])
    assert as_network(g, colors=[1, 2, 1]).coloring() == {"a": 1, "b": 2, "c": 1}
    pd = pytest.importorskip("pandas")
    series = pd.Series({"c": "x", "b": "y", "a": "x"})
    assert as_network(g, colors=series).coloring() == {"a": "x", "b": "y", "c": "x"}
    with pytest.raises(GraphInputError, match="3 entries for 2 nodes|has 2 entries for 3"):
        as_network(g, colors=[1, 2])
    with pytest.raises(GraphInputError, match="must be a mapping node -> color"):
        as_network(g, colors="abc")
    with pytest.raises(GraphInputError, match="has 2 entries for 4 nodes"):
        Network.from_edges(4, [(0, 1)], colors=["a", "b"])


def test_from_edges_takes_numpy_counts_and_refuses_text():
    """A numpy int count works like an int (it was iterated: a TypeError traceback), and
    a string, a float or None is a one-line error (a string was one node per character)."""
    net = Network.from_edges(np.int64(3), [(0, 1)])
    assert net.labels == (0, 1, 2) and net.n_edges == 1
    for bad in ("abc", 3.0, None, True):
        with pytest.raises(GraphInputError, match="`n_or_labels` must be a node count"):
            Network.from_edges(bad, [(0, 1)])
    with pytest.raises(GraphInputError, match="`n_or_labels` must be an integer >= 0"):
        Network.from_edges(-1, [(0, 1)])


def test_color_attr_none_ignores_the_graphs_colors():
    """color_attr=None reads a graph as one-colored, even with partial colors."""
    g = nx.path_graph(3)
    g.nodes[0]["color"] = "a"
    assert as_network(g, color_attr=None).n_colors == 1
    colored = as_network(nx.path_graph(3), colors=[0, 1, 2])
    assert as_network(colored, color_attr=None).n_colors == 1


def test_unknown_label_hints_at_the_text_label():
    """Labels read from files are text: asking for node 1 where the graph has '1' says so."""
    import networkx as nx
    import pytest

    import rescon
    from rescon.errors import GraphInputError

    g = nx.relabel_nodes(nx.complete_graph(5), str)
    with pytest.raises(
        GraphInputError, match=r"^adversaries: unknown node 1 \(the graph has '1'\)$"
    ):
        rescon.simulate(g, F=1, adversaries=[1])
    with pytest.raises(GraphInputError, match=r"^unknown node 9$"):
        rescon.as_network(g).index_of(9)


def test_a_misspelt_color_attribute_is_noted():
    """No node with the chosen color attribute: one color, and a note that says why."""
    import networkx as nx

    from rescon.network import as_network

    g = nx.path_graph(3)
    nx.set_node_attributes(g, {0: "a", 1: "b", 2: "a"}, "color")
    net = as_network(g, color_attr="colour")
    assert net.n_colors == 1 and "no node has the attribute 'colour'" in net.notes[0]
    assert as_network(nx.path_graph(3)).notes == ()


def test_color_attr_cannot_apply_to_a_network():
    """A Network holds its colors: simulate(net, color_attr="os") ran and checked the
    adversaries under "color", silently; the entry points now refuse it, and a networkx
    graph still reads the attribute named."""
    from rescon import simulate
    from rescon.errors import GraphInputError, ThreatModelError
    from rescon.robustness.api import max_r

    G = nx.complete_graph(4)
    nx.set_node_attributes(G, dict(enumerate("aabb")), "color")
    nx.set_node_attributes(G, dict(enumerate("xyxy")), "os")
    net = as_network(G)
    for call in (
        lambda: simulate(net, F=2, adversaries=[0, 1], color_attr="os", steps=2),
        lambda: max_r(net, colored=True, color_attr="os"),
    ):
        with pytest.raises(GraphInputError, match="color_attr='os' reads a networkx graph"):
            call()
    with pytest.raises(ThreatModelError, match="share one color"):
        simulate(G, F=2, adversaries=[0, 1], color_attr="os", steps=2)
    assert simulate(net, F=2, adversaries=[0, 1], steps=2).steps == 2
