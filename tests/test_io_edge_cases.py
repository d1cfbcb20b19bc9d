"""Reading and writing graphs and colors: cases where a wrong reading would lose an edge,
merge colors or drop a recoloring without a word."""

from __future__ import annotations

import itertools

import networkx as nx
import pytest

from rescon import as_network
from rescon._labels import fresh_labels
from rescon.errors import GraphInputError
from rescon.io import read_colors, read_graph, write_colors


def test_headerless_csv_edge_list_keeps_its_first_edge(tmp_path):
    """A .csv edge list without a header row: the first line is an edge, not a header
    (only the recognised header pairs such as source,target are skipped)."""
    p = tmp_path / "g.csv"
    p.write_text("a,b\nb,c\n")
    net = read_graph(p)
    assert set(net.labels) == {"a", "b", "c"}
    assert net.n_edges == 2
    assert {frozenset(net.label_list(e)) for e in net.edge_list()} == {
        frozenset("ab"),
        frozenset("bc"),
    }


def test_write_colors_json_keeps_color_types(tmp_path):
    """write_colors(.json) keeps the colors' JSON types: int colors come back as ints, and
    two colors that print alike (1 and "1") stay two colors."""
    g = nx.path_graph(["a", "b", "c"])
    nx.set_node_attributes(g, {"a": 1, "b": "1", "c": 2}, "color")
    net = as_network(g)
    assert net.n_colors == 3
    p = tmp_path / "colors.json"
    write_colors(net, p)
    back = read_colors(p)
    assert back == {"a": 1, "b": "1", "c": 2}
    assert type(back["a"]) is int and type(back["b"]) is str
    again = read_graph_from(net, tmp_path, p)
    assert again.n_colors == 3
    assert again.coloring() == {"a": 1, "b": "1", "c": 2}


def read_graph_from(net, tmp_path, colors_path):
    from rescon.io import write_graph

    gp = tmp_path / "g.json"
    write_graph(net, gp)
    return read_graph(gp, colors=colors_path, color_attr=None)


def test_recoloring_a_network_with_an_unknown_node_is_refused():
    """as_network(net, colors=...) naming a node the network does not have is an error, not
    a silently ignored override (the user's recoloring would be lost)."""
    net = as_network(nx.path_graph(3))
    with pytest.raises(GraphInputError, match="unknown node"):
        as_network(net, colors={"1": "red"})  # the labels are ints: "1" is no node
    with pytest.raises(GraphInputError, match="unknown node"):
        net.with_coloring({0: "a", 1: "b", 2: "a", 7: "b"})


def test_fresh_string_labels_continue_after_the_largest_number():
    """New string labels continue after the largest numeric label (a grown graph's new
    nodes follow the start graph's), they do not fill gaps below it."""
    assert list(itertools.islice(fresh_labels(["1", "5", "x"]), 2)) == ["6", "7"]
    assert list(itertools.islice(fresh_labels([3, 9]), 2)) == [10, 11]


@pytest.mark.parametrize("text", ["5", "1e3", b"7"])
def test_numbers_given_as_text_are_refused(text):
    """as_number refuses text even when float() would parse it (a misplaced argument);
    so does an attack parameter given as a numeric string."""
    from rescon._checks import as_number
    from rescon.consensus.attacks import Constant, Extremes

    with pytest.raises(GraphInputError, match="must be a number"):
        as_number(text, "`x` must be a number")
    if isinstance(text, str):
        with pytest.raises(GraphInputError, match="must be a number"):
            Constant(value=text)
        with pytest.raises(GraphInputError, match="must be a number"):
            Extremes(high=text)


_DEEP = 100_000


def _deep_graphml() -> str:
    # yEd group nodes hold a nested <graph>, which networkx reads by recursion
    opening = "".join(f'<node id="n{i}" yfiles.foldertype="group"><graph>' for i in range(3000))
    return (
        '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
        '<graph edgedefault="undirected"><node id="a"/>'
        f"{opening}{'</graph></node>' * 3000}</graph></graphml>"
    )


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("g.json", "[" * _DEEP + "]" * _DEEP),
        # parses, but the list id is turned into a tuple by recursion
        ("ids.json", '{"nodes": [{"id": ' + "[" * 900 + "]" * 900 + "}]}"),
        ("g.gml", 'graph [ node [ id 0 label "a" x ' + "[ y " * 5000 + "1" + " ]" * 5000 + " ] ]"),
        ("g.graphml", _deep_graphml()),
    ],
    ids=["json", "json-list-id", "gml", "graphml-groups"],
)
def test_deeply_nested_graph_file_is_a_one_line_error(tmp_path, name, text):
    """A graph file nested too deeply (thousands of levels for a parser, hundreds for the
    conversion of list ids into tuples) is a GraphInputError naming the file and saying it
    is nested too deeply, not a RecursionError."""
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(GraphInputError, match="nested too deeply") as info:
        read_graph(p)
    assert str(p) in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize("depth", [_DEEP, 900])
def test_deeply_nested_colors_file_is_a_one_line_error(tmp_path, depth):
    """A colors JSON file nested too deeply for the parser, or for the conversion of list
    colors into tuples after it, is a GraphInputError naming the colors file."""
    p = tmp_path / "colors.json"
    p.write_text('{"a": ' + "[" * depth + "]" * depth + "}")
    with pytest.raises(GraphInputError, match=r"colors file '.*colors\.json': nested too deeply"):
        read_colors(p)
