"""Tests of rescon.io: graph files, colors files, hostile input, atomic writes."""

from __future__ import annotations

import errno
import json
import os
from pathlib import Path

import networkx as nx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rescon.errors import GraphInputError
from rescon.io import (
    FORMATS,
    check_labels_writable,
    read_colors,
    read_graph,
    write_colors,
    write_graph,
)
from rescon.network import as_network

GRAPHML_NS = 'xmlns="http://graphml.graphdrawing.org/xmlns"'


def colored_graph(directed: bool = False) -> nx.Graph:
    """A small graph with string labels, mixed-size color classes and an isolated node."""
    g = nx.DiGraph() if directed else nx.Graph()
    colors = {"a": "red", "b": "red", "c": "blue", "d": "green", "e": "blue", "iso": "red"}
    for v, c in colors.items():
        g.add_node(v, color=c)
    g.add_edges_from([("a", "b"), ("b", "c"), ("c", "d"), ("d", "a"), ("a", "e"), ("e", "c")])
    return g


def same_network(x, y) -> bool:
    """Same labels (as a set), same coloring, same edges, same direction."""
    nx_, ny_ = as_network(x), as_network(y)
    ex = {(nx_.labels[u], nx_.labels[v]) for u, v in nx_.edge_list()}
    ey = {(ny_.labels[u], ny_.labels[v]) for u, v in ny_.edge_list()}
    if not nx_.directed:
        ex = {frozenset(e) for e in ex}
        ey = {frozenset(e) for e in ey}
    return (
        set(nx_.labels) == set(ny_.labels)
        and nx_.coloring() == ny_.coloring()
        and ex == ey
        and nx_.directed == ny_.directed
    )


# ---------------------------------------------------------------------------- round trips
@pytest.mark.parametrize("ext", [".graphml", ".gml", ".json"])
@pytest.mark.parametrize("directed", [False, True])
def test_round_trip_keeps_labels_colors_edges(tmp_path, ext, directed):
    """Writing and reading back GraphML, GML and JSON keeps labels, colors, edges, direction."""
    g = colored_graph(directed)
    path = tmp_path / f"g{ext}"
    write_graph(g, path)
    net = read_graph(path)
    assert same_network(g, net)
    assert net.notes == ()


@pytest.mark.parametrize("ext", [".edgelist", ".txt", ".edges", ".csv", ".tsv"])
@pytest.mark.parametrize("directed", [False, True])
def test_edgelist_round_trip_with_colors_file(tmp_path, ext, directed):
    """Edge lists carry no colors: graph + colors file (JSON and CSV) round-trip, isolated
    nodes and the direction included."""
    g = colored_graph(directed)
    path = tmp_path / f"g{ext}"
    write_graph(g, path)
    for cext in (".json", ".csv"):
        cpath = tmp_path / f"colors{cext}"
        write_colors(g, cpath)
        net = read_graph(path, colors=cpath)
        assert same_network(g, net)


def test_int_labels_json_keep_type_graphml_gives_strings(tmp_path):
    """Node-link JSON keeps int labels; GraphML ids are strings (documented coercion)."""
    g = nx.cycle_graph(5)
    nx.set_node_attributes(g, {i: i % 2 for i in g}, "color")
    write_graph(g, tmp_path / "g.json")
    write_graph(g, tmp_path / "g.graphml")
    assert read_graph(tmp_path / "g.json").labels == (0, 1, 2, 3, 4)
    net = read_graph(tmp_path / "g.graphml")
    assert net.labels == ("0", "1", "2", "3", "4")
    # GraphML keeps the type of the color attribute (attr.type="long")
    assert net.coloring() == {"0": 0, "1": 1, "2": 0, "3": 1, "4": 0}


def test_network_object_can_be_written(tmp_path):
    """write_graph accepts a Network as well as a networkx graph."""
    net = as_network(colored_graph())
    write_graph(net, tmp_path / "n.graphml")
    assert same_network(net, read_graph(tmp_path / "n.graphml"))


def test_unknown_extension_writes_graphml(tmp_path):
    """write_graph falls back to GraphML for an unknown extension."""
    path = tmp_path / "g.out"
    write_graph(colored_graph(), path)
    assert same_network(colored_graph(), read_graph(path, fmt="graphml"))


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    n=st.integers(1, 9),
    directed=st.booleans(),
    data=st.data(),
)
def test_round_trip_property(tmp_path, n, directed, data):
    """Random small colored graphs survive every format (edge lists with a colors file)."""
    labels = data.draw(
        st.lists(
            st.from_regex(r"[A-Za-z0-9_.-]{1,6}", fullmatch=True),
            min_size=n,
            max_size=n,
            unique=True,
        )
    )
    edges = data.draw(
        st.lists(st.tuples(st.sampled_from(labels), st.sampled_from(labels)), max_size=20)
    )
    k = data.draw(st.integers(1, 4))
    g = nx.DiGraph() if directed else nx.Graph()
    for v in labels:
        g.add_node(v, color=f"c{data.draw(st.integers(0, k - 1))}")
    g.add_edges_from((u, v) for u, v in edges if u != v)
    for ext in (".graphml", ".gml", ".json", ".edgelist"):
        path = tmp_path / f"p{ext}"
        write_graph(g, path)
        if ext == ".edgelist":
            write_colors(g, tmp_path / "pc.json")
            back = read_graph(path, colors=tmp_path / "pc.json")
        else:
            back = read_graph(path)
        assert same_network(g, back), ext


# ---------------------------------------------------------------------------- edge lists
def test_edgelist_comments_isolated_nodes_extra_columns(tmp_path):
    """'#' comments are skipped, a one-token line is an isolated node, weights are ignored
    with a note, and labels stay strings in order of first appearance."""
    p = tmp_path / "g.txt"
    p.write_text("# a comment\n1 2 0.5\n2 3  # trailing\n\n7\n3 1\n8 1\n")
    net = read_graph(p)
    assert net.labels == ("1", "2", "3", "7", "8")
    assert net.n_edges == 4
    assert net.in_degree.tolist() == [3, 2, 2, 0, 1]
    assert any("extra columns" in x for x in net.notes)


@pytest.mark.parametrize("ext", [".edges", ".csv"])
def test_edgelist_percent_lines_are_comments(tmp_path, ext):
    """KONECT and networkrepository files open with '%' lines; read as edges, '% 3 3' was
    the edge % -- 3, a node '%' too many. They are comments now, with a note, and a label
    starting with '%' cannot be written (it would read back as a comment)."""
    sep = "," if ext == ".csv" else " "
    p = tmp_path / f"g{ext}"
    p.write_text(f"% sym unweighted\n  % 3 3\n1{sep}2\n2{sep}3\n")
    net = read_graph(p)
    assert net.labels == ("1", "2", "3") and net.n_edges == 2
    assert any("2 line(s) starting with '%'" in x for x in net.notes)
    with pytest.raises(GraphInputError, match="'%a'"):
        write_graph(nx.Graph([("%a", "b")]), tmp_path / f"out{ext}")


@pytest.mark.parametrize("ext", [".txt", ".csv"])
def test_a_hash_inside_a_label_is_text_and_said_so(tmp_path, ext):
    """Comments start at a '#' at the start of a line or after a space or tab, as in colors
    files; cutting at any '#' read the triangle "n#1 n#2 ..." as one node without edges."""
    sep = "," if ext == ".csv" else " "
    p = tmp_path / f"g{ext}"
    p.write_text(f"# a triangle\nn#1{sep}n#2  # first edge\nn#2{sep}n#3\nn#3{sep}n#1\t#x\n")
    net = read_graph(p)
    assert net.labels == ("n#1", "n#2", "n#3") and net.n_edges == 3
    assert [x for x in net.notes if "'#'" in x] == [
        "line 2: the '#' in 'n#1' is part of the label (a comment starts at a '#' at the "
        "start of a line or after a space or tab; networkx.read_edgelist would cut the "
        "label there)"
    ]
    p.write_text(f"a{sep}b # c#d\n")
    assert read_graph(p).notes == ()


@pytest.mark.parametrize("sep", [";", "\t", " "])
def test_csv_edgelist_without_commas_is_refused(tmp_path, sep):
    """A .csv separated by ';', tabs or spaces was read as isolated nodes named 'a;b' (no
    edges)."""
    p = tmp_path / "g.csv"
    p.write_text(f"a{sep}b\nb{sep}c\n")
    with pytest.raises(GraphInputError, match="line 1: .* has no comma"):
        read_graph(p)
    p.write_text("a,b\nc;d\n")  # with edges, a one-cell line is an isolated node
    assert read_graph(p).labels == ("a", "b", "c;d")


@pytest.mark.parametrize("ext", [".txt", ".edges", ".tsv", ".edgelist"])
def test_whitespace_edgelist_of_comma_lines_is_refused(tmp_path, ext):
    """A comma-separated file under a whitespace edge-list extension (or fmt="edgelist")
    was read as isolated nodes named 'a,b' (no edges), without a word; it is refused and
    the message points to .csv / --format csv, which read it."""
    p = tmp_path / f"g{ext}"
    p.write_text("source,target\na,b\nb,c\n")
    with pytest.raises(GraphInputError, match=r"line 1: .* has no space or tab.*--format csv"):
        read_graph(p)
    assert read_graph(p, fmt="csv").labels == ("a", "b", "c")
    p.write_text("a b\nc,d\n")  # with edges, a one-token line is an isolated node
    assert read_graph(p).labels == ("a", "b", "c,d")
    q = tmp_path / "g.dat"
    q.write_text("a,b\n")
    with pytest.raises(GraphInputError, match="has no space or tab"):
        read_graph(q, fmt="edgelist")
    g = nx.Graph()
    g.add_nodes_from(["a,b", "c"])  # an edgeless graph rescon wrote still reads back
    write_graph(g, tmp_path / f"iso{ext}")
    assert read_graph(tmp_path / f"iso{ext}").labels == ("a,b", "c")


def test_matrix_market_under_an_edge_list_extension_is_refused(tmp_path):
    """A Matrix Market file's size line ('3 3 2') would be read as an edge: refused."""
    p = tmp_path / "g.txt"
    p.write_text("%%MatrixMarket matrix coordinate pattern symmetric\n3 3 2\n2 1\n3 2\n")
    with pytest.raises(GraphInputError, match="Matrix Market"):
        read_graph(p)


def test_whitespace_edgelist_header_line_is_an_edge_with_a_note(tmp_path):
    """A .tsv/.txt list has no header row: 'source<TAB>target' on line 1 is an edge, as
    documented, but it used to add the two nodes without a word; a note now says so."""
    p = tmp_path / "g.tsv"
    p.write_text("# exported\nsource\ttarget\na\tb\n")
    net = read_graph(p)
    assert net.n == 4
    assert any("line 2 'source target' was read as an edge" in x for x in net.notes)
    p.write_text("u v\nv w\n")  # a natural edge, no note
    assert read_graph(p).notes == ()


def test_edgelist_directed_flag_uses_in_neighbours(tmp_path):
    """With directed=True a line 'u v' is u -> v: u is an in-neighbour of v (SPEC §1)."""
    p = tmp_path / "g.edgelist"
    p.write_text("u v\n")
    net = read_graph(p, directed=True)
    assert net.directed
    assert net.label_list(net.in_neighbors(net.index_of("v"))) == ["u"]
    assert net.label_list(net.in_neighbors(net.index_of("u"))) == []
    assert not read_graph(p).directed


def test_csv_edgelist_with_header(tmp_path):
    """A .csv edge list may start with a 'source,target' header row."""
    p = tmp_path / "g.csv"
    p.write_text("source,target\na,b\nb,c\n")
    net = read_graph(p)
    assert net.labels == ("a", "b", "c")


@pytest.mark.parametrize(
    ("row", "column"), [(",c", 1), ("d,", 2), ('"",c', 1)], ids=["first", "second", "quoted"]
)
def test_csv_edgelist_row_with_an_empty_cell_is_refused(tmp_path, row, column):
    """A CSV edge-list row with an empty endpoint (",c", "d,") is an error naming the file,
    the line and the column: an empty label is not a node, and the row is no isolated
    node of its other cell either."""
    p = tmp_path / "e.csv"
    p.write_text(f"source,target\na,b\n{row}\nb,c\n")
    with pytest.raises(GraphInputError, match=f"line 3: column {column} is empty") as info:
        read_graph(p)
    assert str(p) in str(info.value)


def test_csv_edgelist_one_cell_line_and_empty_extra_columns_still_read(tmp_path):
    """A CSV line with one label still declares an isolated node, and empty cells after
    the two endpoints ("a,b,") are neither an error nor an extra-columns note."""
    p = tmp_path / "e.csv"
    p.write_text("source,target\na,b,\nd\nb,c\n")
    net = read_graph(p)
    assert net.labels == ("a", "b", "d", "c") and net.n_edges == 2
    assert net.in_degree.tolist() == [1, 2, 0, 1]
    assert not any("extra columns" in x for x in net.notes)


def test_whitespace_edgelist_has_no_empty_labels(tmp_path):
    """In a whitespace edge list a run of spaces or tabs is one separator, so leading,
    trailing or doubled whitespace never makes an empty label: "\tc" and "d " are the
    one-token lines of isolated nodes, "a \t b" the edge a-b."""
    p = tmp_path / "e.tsv"
    p.write_text("a \t b\n\tc\nd \n")
    net = read_graph(p)
    assert net.labels == ("a", "b", "c", "d") and net.n_edges == 1


def test_self_loops_and_duplicates_are_noted(tmp_path):
    """Self-loops and duplicate edges are ignored with a note, in every reader."""
    p = tmp_path / "g.edgelist"
    p.write_text("a a\na b\nb a\na b\nb c\n")
    net = read_graph(p)
    assert net.n_edges == 2
    assert "ignored 1 self-loop(s)" in net.notes
    assert "ignored 2 duplicate edge(s)" in net.notes

    gml = tmp_path / "g.gml"
    gml.write_text(
        'graph [ node [ id 0 label "x" ] node [ id 1 label "y" ] '
        "edge [ source 0 target 1 ] edge [ source 0 target 1 ] edge [ source 1 target 1 ] ]"
    )
    net = read_graph(gml)
    assert net.labels == ("x", "y") and net.n_edges == 1
    assert "ignored 1 self-loop(s)" in net.notes and "ignored 1 duplicate edge(s)" in net.notes

    gm = tmp_path / "g.graphml"
    gm.write_text(
        f'<graphml {GRAPHML_NS}><graph edgedefault="undirected"><node id="x"/><node id="y"/>'
        '<edge source="x" target="y"/><edge source="y" target="x"/></graph></graphml>'
    )
    assert read_graph(gm).notes == ("ignored 1 duplicate edge(s)",)

    js = tmp_path / "g.json"
    js.write_text(
        json.dumps(
            {
                "directed": False,
                "multigraph": False,
                "graph": {},
                "nodes": [{"id": 1}, {"id": 2}],
                "edges": [{"source": 1, "target": 2}, {"source": 2, "target": 1}],
            }
        )
    )
    assert read_graph(js).notes == ("ignored 1 duplicate edge(s)",)


def test_gml_without_labels_uses_ids(tmp_path):
    """A GML file without node labels keys nodes by their integer ids (no renumbering)."""
    p = tmp_path / "g.gml"
    p.write_text("graph [ node [ id 10 ] node [ id 20 ] edge [ source 10 target 20 ] ]")
    net = read_graph(p)
    assert net.labels == (10, 20)


def test_gml_with_repeated_labels_uses_ids(tmp_path):
    """Labels that repeat (yEd writes label "" for unnamed nodes) cannot name the nodes: the
    ids do, with a note (the file was refused as 'node label '' is duplicated'), also
    when an edge is listed twice."""
    p = tmp_path / "g.gml"
    p.write_text(
        'graph [ node [ id 0 label "" ] node [ id 1 label "" ] node [ id 2 label "x" ] '
        "edge [ source 0 target 1 ] edge [ source 1 target 0 ] edge [ source 1 target 2 ] ]"
    )
    net = read_graph(p)
    assert net.labels == (0, 1, 2) and net.n_edges == 2
    assert net.notes[0] == "GML node labels repeat (''): used the node ids"


def test_gml_without_labels_and_with_a_duplicate_edge(tmp_path):
    """No labels and an edge listed twice (a--b and b--a): the ids are the labels and the
    duplicate is ignored with a note, as with labels (it was refused as 'node #0 has no
    label')."""
    p = tmp_path / "g.gml"
    p.write_text(
        "graph [ node [ id 10 ] node [ id 20 ] node [ id 30 ] edge [ source 10 target 20 ] "
        "edge [ source 20 target 10 ] edge [ source 20 target 30 ] ]"
    )
    net = read_graph(p)
    assert net.labels == (10, 20, 30) and net.n_edges == 2
    assert net.notes == (
        "GML nodes without labels: used the node ids",
        "ignored 1 duplicate edge(s)",
    )


def test_json_adjacency_format_is_refused(tmp_path):
    """networkx's adjacency JSON also has a 'nodes' list: it was read as isolated nodes
    (every edge lost, no note); it is refused with a one-line error naming the file."""
    p = tmp_path / "adj.json"
    p.write_text(json.dumps(nx.adjacency_data(nx.cycle_graph(4))))
    with pytest.raises(GraphInputError, match=r"adj\.json: networkx adjacency JSON"):
        read_graph(p)


def test_json_links_key_and_tuple_ids(tmp_path):
    """Node-link JSON with the older 'links' key is read; list ids become tuples."""
    p = tmp_path / "g.json"
    p.write_text(
        json.dumps(
            {
                "directed": True,
                "nodes": [{"id": [0, 1], "color": 1}, {"id": "z", "color": 2}],
                "links": [{"source": [0, 1], "target": "z"}],
            }
        )
    )
    net = read_graph(p)
    assert net.directed and net.labels == ((0, 1), "z")
    assert net.label_list(net.in_neighbors(1)) == [(0, 1)]


def test_directed_true_on_undirected_file_and_false_on_directed(tmp_path):
    """directed=True turns an undirected file into the equivalent digraph; directed=False on
    a directed file is an error naming the file."""
    write_graph(colored_graph(False), tmp_path / "u.graphml")
    write_graph(colored_graph(True), tmp_path / "d.graphml")
    net = read_graph(tmp_path / "u.graphml", directed=True)
    assert net.directed and net.n_edges == 12
    with pytest.raises(GraphInputError, match="d.graphml"):
        read_graph(tmp_path / "d.graphml", directed=False)


# ---------------------------------------------------------------------------- colors
def test_colors_json_overrides_attribute_and_matches_str_labels(tmp_path):
    """A JSON colors file overrides the attribute node by node; its string keys find int
    labels by str(label)."""
    g = nx.path_graph(3)
    nx.set_node_attributes(g, {0: "a", 1: "a", 2: "a"}, "color")
    write_graph(g, tmp_path / "g.json")
    (tmp_path / "c.json").write_text(json.dumps({"2": "b"}))
    net = read_graph(tmp_path / "g.json", colors=tmp_path / "c.json")
    assert net.coloring() == {0: "a", 1: "a", 2: "b"}


@pytest.mark.parametrize("header", ["", "node,color\n", "id, colour\n"])
def test_colors_csv_with_and_without_header(tmp_path, header):
    """Two-column CSV colors files work with or without a header row."""
    p = tmp_path / "c.csv"
    p.write_text(header + "a,1\nb, 2\n# comment\n\nc,1\n")
    assert read_colors(p) == {"a": "1", "b": "2", "c": "1"}


def test_write_colors_json_takes_numpy_colors(tmp_path):
    """Colors taken from a numpy array (np.int64) were a TypeError traceback in JSON."""
    import numpy as np

    g = nx.path_graph(3)
    nx.set_node_attributes(g, {0: np.int64(1), 1: np.float32(2.5), 2: (1, 2)}, "color")
    write_colors(g, tmp_path / "c.json")
    assert read_colors(tmp_path / "c.json") == {"0": 1, "1": 2.5, "2": (1, 2)}


@pytest.mark.parametrize(
    ("colors", "must"),
    [
        ([1, "1", "x"], "both print as '1'"),
        ([1, " x", "y"], "color ' x' of node 1"),
        (["", "a", "b"], "color '' of node 0"),
        (["a #b", "c", "d"], "color 'a #b' of node 0"),
    ],
)
def test_write_colors_csv_refuses_what_it_cannot_give_back(tmp_path, colors, must):
    """A CSV colors file holds stripped text with '#' comments: colors printing alike would
    merge, and outer spaces, empty colors or ' #' be lost on reading. Such a coloring is a
    one-line error pointing to .json, and no file is written."""
    g = nx.path_graph(3)
    nx.set_node_attributes(g, dict(enumerate(colors)), "color")
    with pytest.raises(GraphInputError, match=must) as info:
        write_colors(g, tmp_path / "c.csv")
    assert ".json" in str(info.value) and not (tmp_path / "c.csv").exists()
    write_colors(g, tmp_path / "c.json")
    assert read_colors(tmp_path / "c.json") == {str(k): v for k, v in enumerate(colors)}
    h = nx.path_graph(["#a", "b"])
    with pytest.raises(GraphInputError, match="node label '#a'"):
        write_colors(h, tmp_path / "h.csv")


def test_colors_csv_hex_colors_are_not_comments(tmp_path):
    """'#ff0000' in a colors CSV is a color, bare (as write_colors writes it) or quoted:
    the '#' cut the row to one cell ('expected two cells'); a '#' at the start of a line
    or after a space still starts a comment."""
    g = nx.path_graph(["a", "b", "c"])
    nx.set_node_attributes(g, {"a": "#ff0000", "b": "#00ff00", "c": "#ff0000"}, "color")
    write_graph(g, tmp_path / "g.edgelist")
    write_colors(g, tmp_path / "c.csv")
    net = read_graph(tmp_path / "g.edgelist", colors=tmp_path / "c.csv")
    assert net.coloring() == {"a": "#ff0000", "b": "#00ff00", "c": "#ff0000"}
    (tmp_path / "q.csv").write_text(
        '# team colors\nnode,color\na,"#ff0000"  # red\nb,#00ff00 # green\nc,#f00#\n'
    )
    net = read_graph(tmp_path / "g.edgelist", colors=tmp_path / "q.csv")
    assert net.coloring() == {"a": "#ff0000", "b": "#00ff00", "c": "#f00#"}


def test_colors_csv_node_named_id_is_not_a_header(tmp_path):
    """A first row naming an actual node 'id' is data, not a header."""
    p = tmp_path / "c.csv"
    p.write_text("id,x\nb,y\n")
    (tmp_path / "g.txt").write_text("id b\n")
    net = read_graph(tmp_path / "g.txt", colors=p)
    assert net.coloring() == {"id": "x", "b": "y"}


def test_colors_csv_of_a_node_named_node_reads_back(tmp_path):
    """write_colors heads every CSV with 'node,color': for a graph with a node called
    'node' that row was read as its color, and the file's own row for it as a second
    color ("node 'node' has two colors"). A header word that comes again as a node
    further down is the header."""
    g = nx.Graph([("node", "a"), ("a", "b")])
    nx.set_node_attributes(g, {"node": "x", "a": "y", "b": "x"}, "color")
    write_colors(g, tmp_path / "c.csv")
    write_graph(nx.Graph(g.edges), tmp_path / "g.txt")
    net = read_graph(tmp_path / "g.txt", colors=tmp_path / "c.csv")
    assert net.coloring() == {"node": "x", "a": "y", "b": "x"}


def test_colors_mapping_and_color_attr(tmp_path):
    """colors= may be a mapping; color_attr= picks another node attribute."""
    g = nx.Graph()
    g.add_node("a", os="linux", color="z")
    g.add_node("b", os="bsd", color="z")
    g.add_edge("a", "b")
    write_graph(g, tmp_path / "g.gml")
    # write_graph writes only the coloring, so write the extra attribute via networkx
    nx.write_graphml(g, tmp_path / "h.graphml")
    net = read_graph(tmp_path / "h.graphml", color_attr="os")
    assert net.coloring() == {"a": "linux", "b": "bsd"}
    net = read_graph(tmp_path / "g.gml", colors={"a": 1, "b": 2})
    assert net.coloring() == {"a": 1, "b": 2}


def test_colors_file_unknown_node_names_node_and_file(tmp_path):
    """A colors file naming a node not in the graph is an error naming both."""
    (tmp_path / "g.txt").write_text("a b\n")
    (tmp_path / "c.json").write_text(json.dumps({"a": 1, "b": 1, "ghost": 2}))
    with pytest.raises(GraphInputError, match=r"c\.json.*unknown node 'ghost'"):
        read_graph(tmp_path / "g.txt", colors=tmp_path / "c.json")


def test_partial_colors_name_node_and_file(tmp_path):
    """A node without a color while others have one is an error naming node and file."""
    (tmp_path / "g.txt").write_text("a b\nb c\n")
    (tmp_path / "c.csv").write_text("a,1\nb,2\n")
    with pytest.raises(GraphInputError, match=r"g\.txt.*c\.csv.*node 'c' has no color"):
        read_graph(tmp_path / "g.txt", colors=tmp_path / "c.csv")
    p = tmp_path / "g.graphml"
    p.write_text(
        f'<graphml {GRAPHML_NS}><key id="k" for="node" attr.name="color" attr.type="string"/>'
        '<graph edgedefault="undirected"><node id="x"><data key="k">r</data></node>'
        '<node id="y"/><edge source="x" target="y"/></graph></graphml>'
    )
    with pytest.raises(GraphInputError, match=r"g\.graphml.*node 'y' has no color"):
        read_graph(p)


def test_colors_json_key_given_two_colors_is_refused(tmp_path):
    """A JSON colors file naming a node twice with two colors is an error, as in a CSV
    file (the last value was taken silently); twice with one color is fine."""
    (tmp_path / "g.edgelist").write_text("a b\nb c\n")
    (tmp_path / "c.json").write_text('{"a": 1, "b": 2, "c": 1, "a": 2}')
    with pytest.raises(GraphInputError, match=r"c\.json.*node 'a' has two colors \(1 and 2\)"):
        read_graph(tmp_path / "g.edgelist", colors=tmp_path / "c.json")
    (tmp_path / "c.json").write_text('{"a": 1, "b": 2, "c": 1, "a": 1}')
    assert read_graph(tmp_path / "g.edgelist", colors=tmp_path / "c.json").n_colors == 2


def test_colors_csv_malformed_rows(tmp_path):
    """A CSV row without two cells, or a node given two colors, names file and line."""
    p = tmp_path / "c.csv"
    p.write_text("a,1\nb\n")
    with pytest.raises(GraphInputError, match=r"c\.csv.*line 2"):
        read_colors(p)
    for row in ("c,", "c,,", "c,1,2", ",1"):
        p.write_text(f"a,1\n{row}  # note\n")
        with pytest.raises(GraphInputError, match=f"line 2: .* got '{row}'$"):
            read_colors(p)
    p.write_text("a,1\na,2\n")
    with pytest.raises(GraphInputError, match=r"line 2: node 'a' has two colors"):
        read_colors(p)


def test_uncolored_file_is_one_color(tmp_path):
    """A graph file without any color is a one-color network (SPEC §1)."""
    (tmp_path / "g.txt").write_text("a b\nb c\n")
    assert read_graph(tmp_path / "g.txt").n_colors == 1


# ---------------------------------------------------------------------------- bad input
def test_missing_file_named(tmp_path):
    """A missing graph or colors file is an error naming the file."""
    with pytest.raises(GraphInputError, match="nope.graphml.*not found"):
        read_graph(tmp_path / "nope.graphml")
    # without a known extension too (it was "cannot tell the graph format")
    for name in ("nope", "nope.foo"):
        with pytest.raises(GraphInputError, match=rf"graph file '.*{name}' not found"):
            read_graph(tmp_path / name)
    (tmp_path / "g.txt").write_text("a b\n")
    with pytest.raises(GraphInputError, match="colors file.*nocolors.json.*not found"):
        read_graph(tmp_path / "g.txt", colors=tmp_path / "nocolors.json")


def test_unreadable_file_named(tmp_path, monkeypatch):
    """A file that cannot be read (permission denied) is an error naming the file.

    Simulated, because CI runs as root and root reads files without read permission."""
    p = tmp_path / "g.txt"
    p.write_text("a b\n")

    def denied(self):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "read_bytes", denied)
    with pytest.raises(GraphInputError, match="cannot read graph file.*g.txt.*Permission denied"):
        read_graph(p)


def test_directory_and_non_utf8_named(tmp_path):
    """A directory or undecodable bytes are errors naming the file."""
    d = tmp_path / "dir.graphml"
    d.mkdir()
    with pytest.raises(GraphInputError, match="dir.graphml.*directory"):
        read_graph(d)
    p = tmp_path / "bin.txt"
    p.write_bytes(b"\xff\xfe\x00a b")
    with pytest.raises(GraphInputError, match="bin.txt.*not UTF-8"):
        read_graph(p)


def test_unknown_format_lists_formats(tmp_path):
    """An unknown extension or fmt= lists the valid formats."""
    p = tmp_path / "g.xyz"
    p.write_text("a b\n")
    with pytest.raises(GraphInputError, match="g.xyz.*valid formats: graphml"):
        read_graph(p)
    with pytest.raises(GraphInputError, match="unknown graph format 'dot'.*gml.*json.*edgelist"):
        read_graph(p, fmt="dot")
    assert read_graph(p, fmt="edgelist").n == 2
    assert set(FORMATS) == {"graphml", "gml", "json", "edgelist"}


@pytest.mark.parametrize(
    "ext,content",
    [
        (".txt", "# only a comment\n"),
        (".graphml", f'<graphml {GRAPHML_NS}><graph edgedefault="undirected"/></graphml>'),
        (".json", '{"nodes": [], "edges": []}'),
        (".gml", "graph [ ]"),
    ],
)
def test_empty_graph_named(tmp_path, ext, content):
    """An empty graph is an error naming the file, in every format."""
    p = tmp_path / f"empty{ext}"
    p.write_text(content)
    with pytest.raises(GraphInputError, match=rf"empty\{ext}.*empty"):
        read_graph(p)


@pytest.mark.parametrize(
    "ext,content",
    [
        (".graphml", "<graphml><graph"),
        (".json", "{not json"),
        (".json", "[1, 2]"),
        (".json", '{"nodes": [{"name": 1}]}'),
        (".json", '{"nodes": [{"id": 1}], "edges": [{"source": 1, "target": null}]}'),
        (".gml", "graph [ node [ id 0 ] edge [ source 0 target 5 ] ]"),
        (
            ".graphml",
            f'<graphml {GRAPHML_NS}><key id="k" for="node" attr.name="color" attr.type="int"/>'
            '<graph><node id="a"><data key="k">red</data></node></graph></graphml>',
        ),
        (
            ".graphml",
            f'<graphml {GRAPHML_NS}><graph edgedefault="directed"><node id="a"/><node id="b"/>'
            '<edge source="a" target="b" directed="false"/></graph></graphml>',
        ),
        (
            ".graphml",
            f'<graphml {GRAPHML_NS}><graph><node id="a"/><hyperedge/></graph></graphml>',
        ),
        # a value where networkx expects a list or a text (an AttributeError traceback)
        (".gml", "graph [ node [ id 0 ] node [ id 1 ] edge 5 ]"),
        (".gml", 'graph [ node "a" ]'),
        (".gml", "graph 5"),
        # ... also on the retry that reads a file with a duplicate edge as a multigraph
        (
            ".gml",
            'graph [ node [ id 0 label "a" ] edge [ source 0 target 0 ] '
            "edge [ source 0 target 0 ] edge 5 ]",
        ),
        (
            ".graphml",
            f'<graphml {GRAPHML_NS}><key id="k" for="node" attr.name="color" '
            'attr.type="boolean"><default></default></key><graph><node id="a"/></graph>'
            "</graphml>",
        ),
    ],
)
def test_malformed_files_named(tmp_path, ext, content):
    """Malformed content is a GraphInputError naming the file."""
    p = tmp_path / f"bad{ext}"
    p.write_text(content)
    with pytest.raises(GraphInputError, match=r"bad\."):
        read_graph(p)


# ---------------------------------------------------------------------------- hostile XML
BILLION_LAUGHS = f"""<?xml version="1.0"?>
<!DOCTYPE lolz [
 <!ENTITY lol "lol">
 <!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
 <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
 <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
 <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
 <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
 <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<graphml {GRAPHML_NS}><graph edgedefault="undirected">
<node id="&lol9;"/><node id="b"/><edge source="&lol9;" target="b"/></graph></graphml>
"""


def test_billion_laughs_refused(tmp_path):
    """An entity-expansion bomb is refused with an error naming the file, not expanded."""
    p = tmp_path / "bomb.graphml"
    p.write_text(BILLION_LAUGHS)
    with pytest.raises(GraphInputError, match=r"bomb\.graphml: refused unsafe GraphML"):
        read_graph(p)


def test_external_entity_refused(tmp_path):
    """An external entity (XXE) is refused; the secret it points to never reaches a label."""
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    p = tmp_path / "xxe.graphml"
    p.write_text(
        f'<?xml version="1.0"?><!DOCTYPE g [<!ENTITY xxe SYSTEM "{secret.as_uri()}">]>'
        f'<graphml {GRAPHML_NS}><graph edgedefault="undirected"><node id="&xxe;"/>'
        "</graph></graphml>"
    )
    with pytest.raises(GraphInputError, match=r"xxe\.graphml: refused unsafe") as info:
        read_graph(p)
    assert "TOPSECRET" not in str(info.value)


def test_external_dtd_never_loaded(tmp_path):
    """An external DTD is never fetched: the entity it would define is not expanded."""
    dtd = tmp_path / "evil.dtd"
    dtd.write_text('<!ENTITY e "EXPANDED">')
    p = tmp_path / "dtd.graphml"
    p.write_text(
        f'<?xml version="1.0"?><!DOCTYPE graphml SYSTEM "{dtd.as_uri()}">'
        f'<graphml {GRAPHML_NS}><graph edgedefault="undirected"><node id="&e;"/>'
        "</graph></graphml>"
    )
    net = read_graph(p)
    # expat skips an entity it cannot resolve without the external subset
    assert net.labels == ("",)


def test_plain_doctype_is_fine(tmp_path):
    """A DOCTYPE without entities (some tools write one) does not block a valid file."""
    p = tmp_path / "ok.graphml"
    p.write_text(
        f'<?xml version="1.0"?><!DOCTYPE graphml><graphml {GRAPHML_NS}>'
        '<graph edgedefault="directed"><node id="a"/><node id="b"/>'
        '<edge source="a" target="b"/></graph></graphml>'
    )
    net = read_graph(p)
    assert net.directed and net.labels == ("a", "b")


# ---------------------------------------------------------------------------- atomic write
def test_write_is_atomic_on_failure(tmp_path, monkeypatch):
    """If the final move fails, the old file is untouched and no temp file is left."""
    p = tmp_path / "g.graphml"
    write_graph(colored_graph(), p)
    before = p.read_bytes()

    def boom(src, dst):
        raise OSError("disk on fire")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError, match="disk on fire"):
        write_graph(nx.path_graph(3), p)
    assert p.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["g.graphml"]


def test_write_into_a_missing_folder_names_the_file_asked_for(tmp_path):
    """The error names the user's path, not the temporary file created next to it."""
    p = tmp_path / "no-such-dir" / "g.graphml"
    with pytest.raises(OSError) as info:
        write_graph(colored_graph(), p)
    assert info.value.filename == str(p)


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs Linux's /dev/full")
def test_atomic_write_on_a_full_device_names_the_file(tmp_path):
    """A write that fails for want of space (/dev/full, written in place, or through a
    link to it) raises an OSError whose filename is the path asked for: the error alone
    names no file."""
    from rescon.io import atomic_write

    link = tmp_path / "full.csv"
    link.symlink_to("/dev/full")
    for path in ("/dev/full", link):
        with pytest.raises(OSError) as info:
            atomic_write(path, b"x" * 10_000)
        assert info.value.errno == errno.ENOSPC and info.value.filename == os.fspath(path)


def test_failed_replace_names_the_file_not_the_temporary_one(tmp_path, monkeypatch):
    """When moving the temporary file into place fails, the error names the target (and
    only it), not the hidden temporary file, and keeps its type."""
    p = tmp_path / "g.graphml"

    def deny(src, dst):
        raise PermissionError(errno.EACCES, "Permission denied", src, dst)

    monkeypatch.setattr(os, "replace", deny)
    with pytest.raises(PermissionError) as info:
        write_graph(colored_graph(), p)
    assert info.value.filename == str(p) and info.value.filename2 is None
    assert list(tmp_path.iterdir()) == []


def test_cli_write_into_a_missing_folder_is_one_line_exit_2(tmp_path, capsys):
    """A missing output folder is caught before the growth runs: one line naming it."""
    from rescon.cli.main import main

    out = tmp_path / "no-such-dir" / "g.graphml"
    assert main(["grow", "--target", "rs=2,2", "--nodes", "9", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"rescon grow: error: --out '{out}': directory '{out.parent}' does not exist")


def test_an_unwritable_output_folder_is_caught_before_the_work(tmp_path, capsys, monkeypatch):
    """An output folder that refuses new files (here: the temporary file atomic_write
    needs) is one line naming --out and the folder, before the growth runs; a folder that
    takes it is left as it was (the probe file is removed)."""
    import tempfile

    import rescon.design
    from rescon.cli.main import main
    from rescon.io import check_output_path

    check_output_path(tmp_path / "fine.graphml", "--out")
    assert list(tmp_path.iterdir()) == []

    def refuse(*a, **k):
        raise PermissionError(13, "Permission denied")

    grown = []
    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    monkeypatch.setattr(rescon.design, "grow_rs_colored", lambda *a, **k: grown.append(1))
    out = tmp_path / "g.graphml"
    assert main(["grow", "--target", "rs=2,2", "--nodes", "9", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"rescon grow: error: --out '{out}': cannot write in '{tmp_path}' (Permission denied)"
    )
    assert grown == [] and not out.exists()
    # devices are written in place, never probed
    check_output_path("/dev/null", "--save")


def test_written_file_has_normal_permissions(tmp_path):
    """The atomic write does not leave the temp file's private 0600 mode behind."""
    p = tmp_path / "g.json"
    write_graph(colored_graph(), p)
    umask = os.umask(0)
    os.umask(umask)
    assert p.stat().st_mode & 0o777 == 0o666 & ~umask


def test_edgelist_refuses_unwritable_labels(tmp_path):
    """A label with whitespace cannot go into a space-separated edge list: error, not a
    silently different graph."""
    g = nx.Graph([("a b", "c")])
    with pytest.raises(GraphInputError, match="'a b'"):
        write_graph(g, tmp_path / "g.edgelist")
    assert not (tmp_path / "g.edgelist").exists()


def test_csv_edgelist_round_trips_labels_with_commas_and_quotes(tmp_path):
    """A .csv edge list quotes cells: "Paris, FR" was written bare and read back as the
    nodes Paris and FR (a different graph, with a note on extra columns). Labels the
    reader would strip or split (outer spaces, a line break) are refused instead."""
    g = nx.Graph([("Paris, FR", "Lyon, FR"), ("Lyon, FR", 'say "hi"')])
    g.add_node("Nice, FR")
    p = tmp_path / "g.csv"
    write_graph(g, p)
    net = read_graph(p)
    assert set(net.labels) == set(g) and net.notes == ()
    assert {frozenset(net.label_list(e)) for e in net.edge_list()} == {
        frozenset(e) for e in g.edges()
    }
    for label in (" lead", "trail ", "a\nb"):
        with pytest.raises(GraphInputError, match="cannot be written to an edge list"):
            write_graph(nx.Graph([(label, "c")]), tmp_path / "h.csv")
    assert not (tmp_path / "h.csv").exists()


def test_bundled_example_reads():
    """The bundled example graph is found through importlib.resources and is colored."""
    from importlib.resources import files

    net = read_graph(Path(str(files("rescon") / "data" / "example.graphml")))
    assert net.n == 8 and net.n_colors == 3


@pytest.mark.parametrize("ext", [".graphml", ".gml", ".edgelist"])
def test_labels_that_print_alike_are_refused(tmp_path, ext):
    """Text formats would merge the labels 1 and "1" into one node: refused, naming both."""
    g = nx.Graph([(1, "1")])
    with pytest.raises(GraphInputError, match="node labels 1 and '1'"):
        write_graph(g, tmp_path / f"g{ext}")
    write_graph(g, tmp_path / "g.json")
    assert read_graph(tmp_path / "g.json").labels == (1, "1")


def test_text_formats_write_a_tuple_label_alike(tmp_path):
    """GML wrote the label (1, 2) as "(1,2)" (networkx's own stringizer) where GraphML and
    edge lists write "(1, 2)": one graph read back under other labels by format."""
    g = nx.Graph([((1, 2), "a"), (3, "a")])
    for ext in (".gml", ".graphml", ".csv"):
        write_graph(g, tmp_path / f"g{ext}")
        assert read_graph(tmp_path / f"g{ext}").labels == ("(1, 2)", "a", "3"), ext


def test_graphml_mixed_and_tuple_colors_become_strings(tmp_path):
    """GraphML has one scalar type per key: mixed-type or tuple colors are written as
    strings (still one color per distinct value)."""
    g = nx.path_graph(3)
    nx.set_node_attributes(g, {0: 1, 1: "1x", 2: (2, 3)}, "color")
    write_graph(g, tmp_path / "g.graphml")
    net = read_graph(tmp_path / "g.graphml")
    assert net.coloring() == {"0": "1", "1": "1x", "2": "(2, 3)"}
    g.nodes[1]["color"] = "1"
    with pytest.raises(GraphInputError, match="two colors print alike"):
        write_graph(g, tmp_path / "h.graphml")


@pytest.mark.parametrize("ext", [".gml", ".json", ".graphml"])
def test_bool_and_tuple_colors_keep_their_classes_in_every_format(tmp_path, ext):
    """GML wrote True as 1, merging it with a color 1 (3 colors read back as 2), and wrote
    tuples as lists, which no reader took back; node-link JSON wrote tuples as lists too.
    Every format now gives back as many colors, each on the same nodes."""

    def classes(net):
        return {
            frozenset(str(lab) for lab, c in zip(net.labels, net.colors, strict=True) if c == k)
            for k in set(net.colors.tolist())
        }

    for colors in ({0: True, 1: 1, 2: 2}, {0: (1, 2), 1: (1, 2), 2: 3}, {0: False, 1: 0, 2: 0}):
        g = nx.path_graph(3)
        nx.set_node_attributes(g, colors, "color")
        write_graph(g, tmp_path / f"g{ext}")
        back = read_graph(tmp_path / f"g{ext}")
        assert classes(back) == classes(as_network(g))
        if ext == ".json":
            assert back.coloring() == colors and back.color_labels == as_network(g).color_labels


@pytest.mark.parametrize("header", ["u,v", "from,to", "src,dst", "node1,node2", "to,from"])
def test_csv_edgelist_header_words_that_are_nodes_make_a_first_edge(tmp_path, header):
    """A first row of header words ("u,v") was always dropped, so "u,v / v,w / w,x" lost
    node u and its edge without a word. When a cell of that row is a node further down,
    the row is a first edge (with a note); otherwise it is a header, with a note (only
    rescon's own source,target header goes without one)."""
    a, b = header.split(",")
    p = tmp_path / "g.csv"
    p.write_text(f"{header}\n{b},w\nw,x\n")
    net = read_graph(p)
    assert set(net.labels) == {a, b, "w", "x"} and net.n_edges == 3
    assert any("could be a header" in x and "read as an edge" in x for x in net.notes)
    p.write_text(f"{header}\n1,2\n2,3\n")
    net = read_graph(p)
    assert set(net.labels) == {"1", "2", "3"} and net.n_edges == 2
    assert net.notes and ("read as a header row" in net.notes[0] or "reverse" in net.notes[0])
    p.write_text("source,target\n1,2\n")
    assert read_graph(p).notes == ()


def test_tsv_cells_may_hold_spaces(tmp_path):
    """A .tsv whose two-column lines all use tabs is split at the tabs: "New York<TAB>Boston"
    was the edge New - York with Boston dropped as a 'weight'. Elsewhere (.txt) the split
    stays at any whitespace, and the note on the dropped column points at the tabs."""
    text = "New York\tBoston\nBoston\tSan Jose\nSan Jose\tNew York\tt3\nLone\n"
    p = tmp_path / "cities.tsv"
    p.write_text(text)
    net = read_graph(p)
    assert net.labels == ("New York", "Boston", "San Jose", "Lone") and net.n_edges == 3
    assert any("'New York' is one label" in note for note in net.notes)
    assert any("extra columns" in note and "name the file" not in note for note in net.notes)
    q = tmp_path / "cities.txt"
    q.write_text(text)
    net = read_graph(q)
    assert "New" in net.labels
    assert any("if 'New York' is one label, name the file .tsv" in note for note in net.notes)
    # a .tsv with a space-separated line is read at any whitespace, as before
    p.write_text("a b\nb\tc\n")
    assert read_graph(p).labels == ("a", "b", "c")
    # rescon writes .tsv with tabs, and reads it back
    write_graph(nx.path_graph(3), tmp_path / "w.tsv")
    assert "0\t1" in (tmp_path / "w.tsv").read_text()
    assert read_graph(tmp_path / "w.tsv").n_edges == 2


def test_tsv_labels_with_spaces_are_written_and_read_back(tmp_path):
    """What a .tsv reads it also writes: labels with inner spaces (an isolated one too,
    whose line gets a trailing tab so that the file stays split at tabs); a tab inside a
    label, or a .txt label with a space, is still refused."""
    g = nx.Graph([("node 1", "node 2"), ("node 2", "node 3")])
    g.add_nodes_from(["lone one", "x"])
    write_graph(g, tmp_path / "s.tsv")
    net = read_graph(tmp_path / "s.tsv")
    assert set(net.labels) == set(g.nodes) and net.n_edges == 2
    check_labels_writable(g.nodes, tmp_path / "t.tsv")
    with pytest.raises(GraphInputError, match=r"'a\\tb' cannot be written"):
        write_graph(nx.Graph([("a\tb", "c")]), tmp_path / "t.tsv")
    with pytest.raises(GraphInputError, match="'node 1' cannot be written"):
        check_labels_writable(g.nodes, tmp_path / "s.txt")


def test_csv_edgelist_first_edge_named_like_a_header_survives(tmp_path):
    """write_graph puts its own header in .csv edge lists, so an edge source -> target
    is not mistaken for one on reading."""
    g = nx.Graph([("source", "target"), ("target", "x")])
    write_graph(g, tmp_path / "g.csv")
    assert read_graph(tmp_path / "g.csv").n_edges == 2


def test_format_csv_splits_on_commas_whatever_the_extension(tmp_path):
    """--format csv (fmt="csv") reads comma-separated lines even without a .csv name,
    instead of taking each line as one node called 'a,b'."""
    p = tmp_path / "t.dat"
    p.write_text("source,target\na,b\nb,c\nc,a\n")
    net = read_graph(p, fmt="csv")
    assert net.n == 3 and net.n_edges == 3
    write_graph(net, tmp_path / "w.dat", fmt="csv")
    assert "a,b" in (tmp_path / "w.dat").read_text()


def test_graphml_key_without_a_type_is_a_note_not_a_warning(tmp_path, recwarn):
    """A <key> without attr.type made networkx print a two-line UserWarning on stderr; the
    values are read as text and a note on the network says so."""
    p = tmp_path / "g.graphml"
    p.write_text(
        f'<graphml {GRAPHML_NS}><key id="d0" for="node" attr.name="color"/>'
        '<graph edgedefault="undirected"><node id="a"><data key="d0">1</data></node>'
        '<node id="b"><data key="d0">2</data></node><edge source="a" target="b"/>'
        "</graph></graphml>"
    )
    net = read_graph(p)
    assert net.coloring() == {"a": "1", "b": "2"}
    assert any("'d0' declare no attr.type" in x for x in net.notes)
    assert not [w for w in recwarn if "key type" in str(w.message)]


def test_graphml_under_an_unknown_extension_reads_back(tmp_path):
    """write_graph writes GraphML when the extension is unknown; read_graph reads it back
    by its XML content (other unknown files stay an error naming the extension)."""
    write_graph(colored_graph(), tmp_path / "g.xyz")
    assert same_network(colored_graph(), read_graph(tmp_path / "g.xyz"))
    (tmp_path / "h.xyz").write_text("a b\n")
    with pytest.raises(GraphInputError, match="cannot tell the graph format"):
        read_graph(tmp_path / "h.xyz")


@pytest.mark.skipif(not os.path.isdir("/dev/fd"), reason="needs /dev/fd")
def test_graphml_through_a_pipe_without_extension_reads(tmp_path):
    """GraphML given as /dev/stdin or <(...) (a pipe, no extension): the XML sniff opened
    it a second time and consumed its head, so the file read after it was refused as
    'not well-formed XML'; the file is now read once."""
    write_graph(colored_graph(), tmp_path / "g.graphml")
    payload = (tmp_path / "g.graphml").read_bytes()
    r, w = os.pipe()
    try:
        os.write(w, payload)  # small enough for the pipe's buffer
        os.close(w)
        net = read_graph(f"/dev/fd/{r}")
    finally:
        os.close(r)
    assert same_network(colored_graph(), net)


def test_json_nan_id_is_refused(tmp_path):
    """NaN != NaN, so a NaN id would split into several nodes: refused, naming the node."""
    p = tmp_path / "g.json"
    p.write_text('{"nodes": [{"id": NaN}, {"id": 2}], "edges": [{"source": NaN, "target": 2}]}')
    with pytest.raises(GraphInputError, match="node #0 has the id nan"):
        read_graph(p)


def test_undeclared_and_repeated_nodes_are_noted(tmp_path):
    """GraphML and node-link JSON edges to undeclared nodes, and nodes declared twice, are
    accepted (as networkx does) but said in the notes."""
    gml = tmp_path / "g.graphml"
    gml.write_text(
        f'<?xml version="1.0"?><graphml {GRAPHML_NS}><graph edgedefault="undirected">'
        '<node id="a"/><node id="a"/><node id="b"/><edge source="a" target="c"/>'
        '<edge source="a" target="b"/></graph></graphml>'
    )
    notes = " ".join(read_graph(gml).notes)
    assert "1 node id(s) declared more than once" in notes
    assert "1 edge endpoint(s) not declared as nodes, added (e.g. 'c')" in notes
    js = tmp_path / "g.json"
    js.write_text('{"nodes": [{"id": 1}], "edges": [{"source": 1, "target": 2}]}')
    assert "not declared as nodes, added (e.g. 2)" in " ".join(read_graph(js).notes)


def test_atomic_write_onto_a_directory_names_it(tmp_path):
    """Writing onto a directory names that path, not the temporary file beside it."""
    d = tmp_path / "out"
    d.mkdir()
    with pytest.raises(IsADirectoryError) as info:
        write_graph(colored_graph(), d)
    assert info.value.filename == str(d)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_atomic_write_goes_through_symlinks_and_into_fifos(tmp_path):
    """Like a plain open(): a symlink is written through (the link stays a link, its
    target gets the graph), a FIFO gets the bytes in place instead of being replaced by a
    regular file, and an existing file keeps its mode."""
    import stat
    import threading

    from rescon.io import atomic_write

    target = tmp_path / "target.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    atomic_write(link, b"new")
    assert link.is_symlink() and target.read_bytes() == b"new"

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    atomic_write(fifo, b"through the pipe")
    reader.join()
    assert got == [b"through the pipe"]
    assert stat.S_ISFIFO(fifo.stat().st_mode)

    private = tmp_path / "private.json"
    private.write_text("x")
    private.chmod(0o600)
    atomic_write(private, b"y")
    assert private.stat().st_mode & 0o777 == 0o600 and private.read_bytes() == b"y"


@pytest.mark.parametrize("into", ["file", "pipe"])
def test_atomic_write_to_dev_stdout_keeps_what_was_printed(tmp_path, into):
    """--out /dev/stdout, with stdout a file or a pipe: the payload goes through the
    descriptor, between what the program printed before and after (the file is neither
    replaced nor truncated)."""
    import subprocess
    import sys

    code = (
        "from rescon.io import atomic_write\n"
        "print('before', flush=True)\n"
        "atomic_write('/dev/stdout', b'PAYLOAD\\n')\n"
        "print('after')\n"
    )
    if into == "file":
        out = tmp_path / "out.txt"
        with open(out, "wb") as fh:
            subprocess.run([sys.executable, "-c", code], stdout=fh, check=True)
        text = out.read_text()
    else:
        text = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout
    assert text == "before\nPAYLOAD\nafter\n"


def test_atomic_write_to_a_symlink_loop_is_an_error(tmp_path):
    """A symlink loop is refused as open() would refuse it, naming the path; it is not
    replaced by a regular file."""
    from rescon.io import atomic_write

    a, b = tmp_path / "a", tmp_path / "b"
    a.symlink_to(b)
    b.symlink_to(a)
    with pytest.raises(OSError, match="symbolic links") as info:
        atomic_write(a, b"x")
    assert info.value.filename == str(a) and a.is_symlink()


@pytest.mark.parametrize(
    "content, name",
    [
        ('<?xml version="1.0"?>\n<graphml></graphml>\n', "GraphML"),
        ('{"nodes": [], "edges": []}\n', "JSON"),
        ("graph [\n  node [ id 0 ]\n]\n", "GML"),
        ('Creator "x"\ngraph [\n  node [ id 0 ]\n]\n', "GML"),
    ],
)
def test_edge_list_extension_holding_another_format_is_refused(tmp_path, content, name):
    """A GraphML, JSON or GML document saved as .txt/.edges is refused with the format it
    looks like, instead of being read as an edge list of its tokens."""
    for ext in (".txt", ".edges", ".csv"):
        p = tmp_path / f"g{ext}"
        p.write_text(content)
        with pytest.raises(GraphInputError, match=f"looks like {name}"):
            read_graph(p)
    # a format given explicitly reads the file as asked, but says what it looks like
    for fmt in ("edgelist", "csv"):
        try:
            notes = read_graph(tmp_path / "g.txt", fmt=fmt).notes
        except GraphInputError:
            continue  # refused for another reason (e.g. a header-only CSV): not silent
        assert any(f"looks like {name}" in x and "read as an edge list" in x for x in notes)


def test_a_partial_colors_file_is_merged_with_a_note(tmp_path):
    """A colors file over a colored graph overrides node by node; one naming only some
    nodes (or none) says so, as it changes less than it seems. A full one needs no note."""
    G = nx.path_graph(4)
    nx.set_node_attributes(G, {0: "a", 1: "b", 2: "a", 3: "b"}, "color")
    path = tmp_path / "p.graphml"
    nx.write_graphml(G, path)
    for content, k in (('{"1": "A"}', 1), ("{}", 0)):
        c = tmp_path / "c.json"
        c.write_text(content)
        net = read_graph(path, colors=c)
        assert net.coloring()["0"] == "a"
        assert f"gives the colors of {k} of 4 nodes; the others keep the graph's 'color'" in (
            " ".join(net.notes)
        )
    c.write_text('{"0": "x", "1": "x", "2": "y", "3": "y"}')
    assert read_graph(path, colors=c).notes == ()
    assert "the colors mapping gives" in read_graph(path, colors={"1": "A"}).notes[0]


def test_csv_color_override_uses_the_graphs_own_color_values(tmp_path):
    """A CSV cell is text: overriding one node of a graph whose colors are integers with
    "1" gives the graph's color 1, not a third color "1"."""
    G = nx.Graph([("a", "b"), ("b", "c"), ("a", "c")])
    nx.set_node_attributes(G, {"a": 1, "b": 1, "c": 2}, "color")
    path = tmp_path / "typed.graphml"
    nx.write_graphml(G, path)
    csv_path = tmp_path / "c1.csv"
    csv_path.write_text("a,2\n")
    net = read_graph(path, colors=csv_path)
    assert net.n_colors == 2 and net.coloring() == {"a": 2, "b": 1, "c": 2}
    csv_path.write_text("a,7\n")
    assert read_graph(path, colors=csv_path).coloring() == {"a": "7", "b": 1, "c": 2}


@pytest.mark.parametrize(
    "name, content, needle",
    [
        (
            "d.json",
            '{"directed": "false", "nodes": [{"id": "a"}, {"id": "b"}], '
            '"edges": [{"source": "a", "target": "b"}]}',
            "'directed' must be true or false",
        ),
        ("d.gml", 'graph [\n  directed "0"\n  node [ id 0 label "a" ]\n]\n', "must be 0 or 1"),
        (
            "d.graphml",
            '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
            '<graph edgedefault="Directed"><node id="a"/></graph></graphml>',
            "edgedefault must be",
        ),
        (
            "b.json",
            '{"nodes": [{"id": 1}, {"id": true}], "edges": [{"source": 1, "target": true}]}',
            "would be one node",
        ),
        (
            "c.json",
            '{"nodes": [{"id": "a", "color": 1}, {"id": "a", "color": 2}, {"id": "b"}], '
            '"edges": []}',
            "declared twice with different 'color' values",
        ),
        (
            "c.graphml",
            '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
            '<key id="d0" for="node" attr.name="color" attr.type="string"/>'
            '<graph edgedefault="undirected"><node id="a"><data key="d0">r</data></node>'
            '<node id="a"><data key="d0">g</data></node><node id="b"/></graph></graphml>',
            "declared twice with different 'color' values",
        ),
        (
            "n.graphml",
            '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
            '<graph edgedefault="undirected"><node id="a"/><node/></graph></graphml>',
            "has no 'id'",
        ),
    ],
)
def test_ambiguous_or_conflicting_declarations_are_refused(tmp_path, name, content, needle):
    """A direction flag that is not a boolean (networkx reads "false" as true), ids that
    are one node in Python (1 and true), a node declared twice with different colors, and
    a GraphML node without an id are one-line errors, not silent merges."""
    p = tmp_path / name
    p.write_text(content)
    with pytest.raises(GraphInputError, match=needle):
        read_graph(p)


@pytest.mark.parametrize(
    ("edge", "missing"),
    [('<edge target="a"/>', "source"), ('<edge source="a"/>', "target")],
    ids=["no-source", "no-target"],
)
def test_graphml_edge_without_an_endpoint_is_refused(tmp_path, edge, missing):
    """A GraphML <edge> without its source (or target) is an error naming the file and
    the missing endpoint, not an edge to a node named 'None' mentioned only in a note."""
    p = tmp_path / "e.graphml"
    p.write_text(
        '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
        '<graph edgedefault="undirected"><node id="a"/><node id="b"/>'
        f'<edge source="a" target="b"/>{edge}</graph></graphml>'
    )
    with pytest.raises(GraphInputError, match=f"edge #1 .*has no '{missing}'") as info:
        read_graph(p)
    assert str(p) in str(info.value)


def test_graphml_two_values_of_one_key_and_a_bad_boolean_name_the_element(tmp_path):
    """networkx keeps the last of two <data> of one key (a node with two colors got the
    second without a word) and says only KeyError('maybe') for a boolean 'maybe'."""
    head = (
        '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
        '<key id="c" for="node" attr.name="color" attr.type="string"/>'
        '<key id="w" for="edge" attr.name="ok" attr.type="boolean"/>'
        '<graph edgedefault="undirected">'
    )
    p = tmp_path / "d.graphml"
    for body, needle in (
        (
            '<node id="a"><data key="c">red</data><data key="c">blue</data></node>'
            '<node id="b"/><edge source="a" target="b"/>',
            "node 'a' has two values for 'color': 'red' and 'blue'",
        ),
        (
            '<node id="a"/><node id="b"/><edge source="a" target="b"><data key="w">maybe'
            "</data></edge>",
            "edge ('a', 'b'): a <data> value does not fit its key's attr.type ('maybe')",
        ),
    ):
        p.write_text(f"{head}{body}</graph></graphml>")
        with pytest.raises(GraphInputError) as info:
            read_graph(p)
        assert str(info.value) == f"{p}: {needle}"
    # the same value twice is harmless
    p.write_text(
        f'{head}<node id="a"><data key="c">red</data><data key="c">red</data></node>'
        '<node id="b"><data key="c">red</data></node>'
        '<edge source="a" target="b"><data key="w">true</data></edge>'
        "</graph></graphml>"
    )
    assert read_graph(p).n == 2


def test_a_node_declared_twice_alike_is_merged_with_a_note(tmp_path):
    """Two identical declarations of one node are harmless: merged, with a note."""
    p = tmp_path / "ok.json"
    p.write_text(
        '{"nodes": [{"id": "a"}, {"id": "a"}, {"id": "b"}], '
        '"edges": [{"source": "a", "target": "b"}]}'
    )
    net = read_graph(p)
    assert net.n == 2 and any("declared more than once" in n for n in net.notes)


def test_graphml_key_default_gives_nodes_without_data_their_color(tmp_path):
    """A GraphML <key> with a <default> colors every node that has no <data> of its own
    (GraphML spec), instead of failing with "node has no color"."""
    p = tmp_path / "def.graphml"
    p.write_text(
        '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
        '<key id="d0" for="node" attr.name="color" attr.type="string">'
        "<default>red</default></key>"
        '<graph edgedefault="undirected"><node id="a"><data key="d0">blue</data></node>'
        '<node id="b"/><node id="c"/><edge source="a" target="b"/>'
        '<edge source="b" target="c"/></graph></graphml>'
    )
    assert read_graph(p).coloring() == {"a": "blue", "b": "red", "c": "red"}


@pytest.mark.parametrize("ctype", ["int", "long", "double", "boolean"])
def test_graphml_empty_data_of_a_typed_key_is_no_color(tmp_path, ctype):
    """An empty <data/> of a numeric or boolean color key is no value: the node has no
    color (an error while others have one) or the key's <default>; networkx reads it as
    the text "", which was taken as one more color."""
    head = (
        '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
        f'<key id="d0" for="node" attr.name="color" attr.type="{ctype}">'
    )
    body = (
        '<graph edgedefault="undirected"><node id="a"><data key="d0">1</data></node>'
        '<node id="b"><data key="d0"/></node><node id="c"><data key="d0"></data></node>'
        '<edge source="a" target="b"/><edge source="b" target="c"/></graph></graphml>'
    )
    p = tmp_path / "g.graphml"
    p.write_text(head + "</key>" + body)
    with pytest.raises(GraphInputError, match=r"g\.graphml: node 'b' has no color"):
        read_graph(p)
    p.write_text(head + "<default>0</default></key>" + body)
    coloring = read_graph(p).coloring()
    assert "" not in coloring.values()
    assert coloring["b"] == coloring["c"] != coloring["a"]


@pytest.mark.parametrize("folder", ["", ' yfiles.foldertype="folder"'])
def test_graphml_nested_graph_is_refused_unless_a_yed_group(tmp_path, folder):
    """networkx reads a nested <graph> only inside a yEd group node: elsewhere (a yEd
    folder too) its nodes and edges were dropped without a word."""

    def nested(attrs: str) -> str:
        return (
            f'<graphml {GRAPHML_NS}><graph edgedefault="undirected"><node id="a"/>'
            f'<node id="g"{attrs}><graph id="g:" edgedefault="undirected">'
            '<node id="g::x"/><node id="g::y"/><edge source="g::x" target="g::y"/></graph>'
            '</node><edge source="a" target="g::x"/></graph></graphml>'
        )

    p = tmp_path / "nested.graphml"
    p.write_text(nested(folder))
    with pytest.raises(GraphInputError, match=r"nested\.graphml: node 'g' holds a nested graph"):
        read_graph(p)
    p.write_text(nested(' yfiles.foldertype="group"'))
    net = read_graph(p)
    assert set(net.labels) == {"a", "g::x", "g::y"} and net.n_edges == 2


def test_a_yed_group_is_a_container_not_a_node(tmp_path):
    """networkx reads a yEd group as a node besides its members: an isolated extra node
    that made a grouped triangle "not even 1-robust". A group without edges of its own is
    dropped, with a note; one with edges is a node the file means, kept, with a note."""
    from rescon import robustness_report

    def grouped(extra: str = "") -> str:
        return (
            f'<graphml {GRAPHML_NS}><graph edgedefault="undirected">'
            '<node id="g" yfiles.foldertype="group"><graph id="g:" edgedefault="undirected">'
            '<node id="g::n0"/><node id="g::n1"/></graph></node><node id="n2"/>'
            '<edge source="g::n0" target="g::n1"/><edge source="g::n1" target="n2"/>'
            f'<edge source="n2" target="g::n0"/>{extra}</graph></graphml>'
        )

    p = tmp_path / "grouped.graphml"
    p.write_text(grouped())
    net = read_graph(p)
    assert sorted(net.labels) == ["g::n0", "g::n1", "n2"]
    assert any("yEd group node(s) without edges" in note and "'g'" in note for note in net.notes)
    assert robustness_report(net).to_dict()["classic"]["r"] == 2
    p.write_text(grouped('<edge source="g" target="n2"/>'))
    net = read_graph(p)
    assert "g" in net.labels and net.n_edges == 4
    assert any("with edges of their own kept as nodes" in note for note in net.notes)


def test_legitimate_files_the_new_checks_must_not_refuse(tmp_path):
    """Valid input stays valid: edge lists whose labels start with '[' or '<' (and any file
    read with fmt="edgelist"), GML node/edge attributes named 'directed', repeated node
    declarations that agree (no data, a default spelled out, 1 and 1.0 for a double), a
    JSON 'directed' of 0, 1 or null, and an igraph-style GML file refused as an edge list
    only under an edge-list extension."""
    p = tmp_path / "brackets.edgelist"
    nx.write_edgelist(nx.Graph([("[a]", "[b]")]), p, data=False)
    assert sorted(read_graph(p).labels) == ["[a]", "[b]"]
    angle = tmp_path / "angle.txt"
    angle.write_text("<in> <out>\n")
    assert sorted(read_graph(angle).labels) == ["<in>", "<out>"]
    odd = tmp_path / "odd.txt"
    odd.write_text('{"a" b\n')
    with pytest.raises(GraphInputError, match="looks like JSON"):
        read_graph(odd)
    assert sorted(read_graph(odd, fmt="edgelist").labels) == ["b", '{"a"']
    G = nx.Graph([(0, 1), (1, 2)])
    G.nodes[0]["directed"] = "yes"
    G.edges[0, 1]["directed"] = 2.5
    gml = tmp_path / "g.gml"
    nx.write_gml(G, gml)
    assert not read_graph(gml).directed
    ns = 'xmlns="http://graphml.graphdrawing.org/xmlns"'
    for body in (
        '<key id="d0" for="node" attr.name="color" attr.type="string"/>'
        '<graph edgedefault="undirected"><node id="a"><data key="d0">red</data></node>'
        '<node id="a"/><node id="b"><data key="d0">red</data></node></graph>',
        '<key id="d0" for="node" attr.name="color" attr.type="string"><default>red</default>'
        '</key><graph edgedefault="undirected"><node id="a"/>'
        '<node id="a"><data key="d0">red</data></node><node id="b"/></graph>',
        '<key id="d0" for="node" attr.name="color" attr.type="double"/>'
        '<graph edgedefault="undirected"><node id="a"><data key="d0">1</data></node>'
        '<node id="a"><data key="d0">1.0</data></node><node id="b"><data key="d0">1</data>'
        "</node></graph>",
    ):
        f = tmp_path / "dup.graphml"
        f.write_text(f"<graphml {ns}>{body}</graphml>")
        net = read_graph(f)
        assert net.n == 2 and net.n_colors == 1
    for flag, directed in (("0", False), ("1", True), ("null", False)):
        j = tmp_path / "d.json"
        j.write_text(
            f'{{"directed": {flag}, "nodes": [{{"id": "a"}}, {{"id": "b"}}], '
            '"edges": [{"source": "a", "target": "b"}]}'
        )
        assert read_graph(j).directed is directed
    igraph = (
        'Creator "igraph version 0.10"\nVersion 1\ngraph\n[\n  directed 0\n  node [ id 0 ]\n]\n'
    )
    (tmp_path / "ig.txt").write_text(igraph)
    with pytest.raises(GraphInputError, match="looks like GML"):
        read_graph(tmp_path / "ig.txt")


def test_gml_directed_is_read_from_the_graph_itself(tmp_path):
    """The GML direction check looks at the graph's own 'directed' key, also on one line."""
    p = tmp_path / "one.gml"
    p.write_text('graph [ directed "0" node [ id 0 label "a" ] node [ id 1 label "b" ] ]')
    with pytest.raises(GraphInputError, match="must be 0 or 1"):
        read_graph(p)


def test_unhashable_json_ids_and_graphml_all_defaults(tmp_path):
    """A JSON id that is an object is a one-line input error; a GraphML key default declared
    for="all" colors nodes too."""
    j = tmp_path / "j.json"
    j.write_text('{"nodes": [{"id": {"x": 1}}, {"id": "a"}], "edges": []}')
    with pytest.raises(GraphInputError, match="not a usable label"):
        read_graph(j)
    g = tmp_path / "all.graphml"
    g.write_text(
        '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
        '<key id="d0" for="all" attr.name="color" attr.type="string"><default>red</default>'
        '</key><graph edgedefault="undirected"><node id="a"><data key="d0">blue</data>'
        '</node><node id="b"/></graph></graphml>'
    )
    assert read_graph(g).coloring() == {"a": "blue", "b": "red"}


def test_color_alignment_of_csv_cells_and_json_colors(tmp_path):
    """A CSV cell '2' becomes the graph's numeric color 2.0; a JSON colors file's string
    "2" keeps its type there, as it does not print as 2.0; but a JSON "0" on a graph with
    the int color 0 is that color, not a fourth one printing alike (it made simulate say
    "'0' has color '0' but '3' has color 0")."""
    G = nx.Graph([("a", "b"), ("b", "c")])
    nx.set_node_attributes(G, {"a": 1.0, "b": 2.0, "c": 2.0}, "color")
    path = tmp_path / "f.graphml"
    nx.write_graphml(G, path)
    (tmp_path / "c.csv").write_text("a,2\n")
    assert read_graph(path, colors=tmp_path / "c.csv").coloring()["a"] == 2.0
    (tmp_path / "c.json").write_text('{"a": "2"}')
    assert read_graph(path, colors=tmp_path / "c.json").coloring()["a"] == "2"
    C = nx.circulant_graph(9, [1, 2, 3])
    nx.set_node_attributes(C, {v: v % 3 for v in C}, "color")
    nx.write_graphml(C, tmp_path / "c9.graphml")
    (tmp_path / "one.json").write_text('{"0": "0", "1": 7, "2": "x"}')
    net = read_graph(tmp_path / "c9.graphml", colors=tmp_path / "one.json")
    col = net.coloring()  # GraphML ids are text
    assert col["0"] == 0 and type(col["0"]) is int and col["3"] == 0
    assert col["1"] == 7 and col["2"] == "x"
    assert net.n_colors == 5  # 0, 1, 2 of the graph, then 7 and "x"


def test_colors_file_keys_several_labels_print_as_are_ambiguous(tmp_path):
    """A colors file's key "1" on a graph with nodes 1 and "1" is an error (a file cannot
    say which); a Python mapping's keys are the caller's own objects and match exactly."""
    p = tmp_path / "amb.json"
    p.write_text('{"nodes": [{"id": 1}, {"id": "1"}], "edges": [{"source": 1, "target": "1"}]}')
    c = tmp_path / "c.json"
    c.write_text('{"1": "red"}')
    with pytest.raises(GraphInputError, match="ambiguous"):
        read_graph(p, colors=c)
    net = read_graph(p, colors={1: "red", "1": "blue"})
    assert net.coloring() == {1: "red", "1": "blue"}


def test_output_paths_that_cannot_be_written_are_refused_up_front(tmp_path):
    """A symlink loop, and a new file where /proc takes none, are one-line errors before
    the work (they used to fail only at the final write, losing the result); a directory
    given as a figure path says so rather than complaining about its extension."""
    from rescon.io import check_output_path
    from rescon.plotting import check_figure_path

    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    with pytest.raises(GraphInputError, match="--out .*a'.*symbolic links"):
        check_output_path(tmp_path / "a", "--out")
    if os.path.isdir("/proc/self"):
        with pytest.raises(GraphInputError, match="--out '/proc/rescon-no-such.graphml'"):
            check_output_path("/proc/rescon-no-such.graphml", "--out")
    with pytest.raises(GraphInputError, match="is a directory, not a file"):
        check_figure_path(tmp_path, "--plot")


@pytest.mark.parametrize("header", ["target,source", "to,from", "dst,src", "Target, Source"])
def test_csv_edgelist_reversed_header_keeps_the_direction(tmp_path, header):
    """A .csv edge list under a 'target,source' header names the sender in the second
    column. It was read as an edge 'target -> source' (two nodes that are not in the
    network) and every row as first -> second, so a directed list came out reversed
    without a word; each row is now the edge second -> first, with a note."""
    p = tmp_path / "g.csv"
    p.write_text(f"{header}\nb,a\nc,a\n")
    net = read_graph(p, directed=True)
    assert set(net.labels) == {"a", "b", "c"}
    assert net.labels == ("b", "a", "c")  # order of first appearance in the file
    assert sorted(net.label_list(net.in_neighbors(net.index_of("b")))) == ["a"]
    assert sorted(net.label_list(net.in_neighbors(net.index_of("c")))) == ["a"]
    assert net.label_list(net.in_neighbors(net.index_of("a"))) == []
    assert any("reverse order" in x for x in net.notes)
    und = read_graph(p)  # undirected: the same two edges
    assert {frozenset(und.label_list(e)) for e in und.edge_list()} == {
        frozenset("ab"),
        frozenset("ac"),
    }


def test_whitespace_edgelist_reversed_header_line_says_it_reads_u_to_v(tmp_path):
    """A whitespace list has no header row: 'target source' is an edge, and the note also
    says that the lines under it are read u -> v, against what the header claims."""
    p = tmp_path / "g.txt"
    p.write_text("target source\nb a\n")
    net = read_graph(p, directed=True)
    assert any("read reversed" in x for x in net.notes)
    p.write_text("v u\nu w\n")  # one-letter labels: a natural edge, no note
    assert read_graph(p).notes == ()
