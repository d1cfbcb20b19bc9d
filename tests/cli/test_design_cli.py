"""``rescon design``, ``grow`` and ``augment``: JSON, files readable by ``rescon robustness``,
exit codes and one-line errors."""

from __future__ import annotations

import dataclasses
import json

import networkx as nx
import pytest

from rescon.cli.main import main
from rescon.io import read_graph, write_graph


@pytest.fixture
def wheel(tmp_path):
    path = tmp_path / "w.graphml"
    nx.write_graphml(nx.wheel_graph(7), path)
    return path


def _json(capsys):
    return json.loads(capsys.readouterr().out)


def test_design_writes_colored_graph(wheel, tmp_path, capsys):
    """design --out writes a GraphML with the color attribute and the same labels; the
    robustness CLI confirms the target on it."""
    out = tmp_path / "c.graphml"
    code = main(
        [
            "design",
            str(wheel),
            "--colors",
            "2",
            "--target",
            "F_total=2",
            "--out",
            str(out),
            "--json",
        ]
    )
    d = _json(capsys)
    assert code == 0 and d["feasible"] is True and d["figures"]["target_met"] is True
    net = read_graph(out)
    assert sorted(net.labels) == sorted(str(v) for v in range(7)) and net.n_colors == 2
    code = main(["robustness", str(out), "--check", "rs", "--r", "3", "--s", "3", "--json"])
    assert code == 0 and _json(capsys)["holds"] is True


def test_design_max_and_infeasible(wheel, capsys):
    """max:F_total reports the proven optimum; an unreachable target is a proof-backed
    infeasible answer with exit code 1 and "feasible": false."""
    assert main(["design", str(wheel), "--colors", "2", "--target", "max:F_total", "--json"]) == 0
    d = _json(capsys)
    assert d["figures"]["colored.F_total"] == 2 and d["proven_optimal"] is True
    assert main(["design", str(wheel), "--colors", "2", "--target", "F_total=3", "--json"]) == 1
    d = _json(capsys)
    assert d["feasible"] is False and d["reason"]


def test_design_fixed_capacity_cost(wheel, tmp_path, capsys):
    """--fixed FILE, --capacity and --cost as color=value lists are honoured."""
    fixed = tmp_path / "f.json"
    fixed.write_text(json.dumps({"0": "a"}))
    code = main(
        [
            "design",
            str(wheel),
            "--colors",
            "3",
            "--target",
            "F_total=1",
            "--fixed",
            str(fixed),
            "--capacity",
            "a=3,b=3,c=3",
            "--cost",
            "a=1,b=1,c=5",
            "--json",
        ]
    )
    d = _json(capsys)
    assert code == 0
    col = dict(d["coloring"])
    assert col["0"] == "a"
    assert max(list(col.values()).count(c) for c in "abc") <= 3


@pytest.mark.parametrize(
    ("argv", "msg"),
    [
        (["--colors", "0", "--target", "rs=2,2"], "--colors must be >= 1"),
        (["--colors", "2", "--target", "rs=2,2", "--capacity", "2,2"], "covers only 4"),
        (["--colors", "2", "--target", "bogus"], "valid forms"),
    ],
)
def test_design_bad_input(wheel, capsys, argv, msg):
    """Bad k, capacity or target: one line on stderr, exit code 2."""
    assert main(["design", str(wheel), *argv]) == 2
    err = capsys.readouterr().err
    assert msg in err and err.count("\n") == 1


def test_design_unknown_fixed_node(wheel, tmp_path, capsys):
    """A fixed file naming a node the graph lacks: exit 2 naming the node."""
    fixed = tmp_path / "f.json"
    fixed.write_text(json.dumps({"nope": 0}))
    assert (
        main(["design", str(wheel), "--colors", "2", "--target", "rs=2,2", "--fixed", str(fixed)])
        == 2
    )
    assert "nope" in capsys.readouterr().err


def test_grow_and_check(tmp_path, capsys):
    """grow writes a graph of --nodes nodes that rescon robustness confirms."""
    out = tmp_path / "g.graphml"
    code = main(
        [
            "grow",
            "--target",
            "rs=3,3",
            "--rule",
            "mixed",
            "--nodes",
            "16",
            "--colors",
            "3",
            "--seed",
            "4",
            "--out",
            str(out),
            "--json",
        ]
    )
    d = _json(capsys)
    assert code == 0 and d["nodes"] == 16
    assert main(["robustness", str(out), "--check", "rs", "--r", "3", "--s", "3", "--json"]) == 0
    assert _json(capsys)["holds"] is True
    out2 = tmp_path / "m.graphml"
    assert (
        main(["grow", "--target", "mono", "--nodes", "10", "--seed", "1", "--out", str(out2)]) == 0
    )
    capsys.readouterr()
    assert main(["robustness", str(out2), "--check", "mono", "--json"]) == 0
    assert _json(capsys)["holds"] is True


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--target", "mono", "--colors", "4"], "needs at least 5 colors (Theorem 4)"),
        (["--target", "rs=2,2", "--classic", "--colors", "3"], "it takes no --colors"),
    ],
)
def test_grow_refuses_a_color_count_it_would_ignore(tmp_path, capsys, extra, needle):
    """--colors that the growth could not honour is an error, not silently another count."""
    out = tmp_path / "x.graphml"
    assert main(["grow", "--nodes", "9", "--out", str(out), *extra]) == 2
    assert needle in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("command", ["design", "augment", "robustness"])
@pytest.mark.parametrize("value", ["0", "-2", "nan"])
def test_time_limit_flag_must_be_positive(tmp_path, capsys, command, value):
    path = tmp_path / "c.edgelist"
    path.write_text("1 2\n2 3\n3 1\n")
    extra = {"design": ["--colors", "2", "--target", "F_total=0"], "augment": ["--target", "r=1"]}
    argv = [command, str(path), *extra.get(command, []), "--time-limit", value]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    refusal = f"rescon {command}: error: --time-limit must be > 0 seconds, got {float(value):g}"
    assert err == refusal


def test_grow_bad_start(tmp_path, capsys):
    """A start graph that misses the target is refused (exit 2, one line)."""
    start = tmp_path / "p.graphml"
    nx.write_graphml(nx.path_graph(4), start)
    assert (
        main(
            [
                "grow",
                "--target",
                "rs=2,2",
                "--nodes",
                "8",
                "--start",
                str(start),
                "--out",
                str(tmp_path / "x.graphml"),
            ]
        )
        == 2
    )
    assert "start graph is not" in capsys.readouterr().err


def test_augment_json(tmp_path, capsys):
    """augment --json gives the proven minimum; the written graph meets the classic target."""
    path = tmp_path / "c.graphml"
    nx.write_graphml(nx.cycle_graph(6), path)
    out = tmp_path / "a.graphml"
    assert main(["augment", str(path), "--target", "rs=2,2", "--json", "--out", str(out)]) == 0
    d = _json(capsys)
    assert d["proven_optimal"] is True and d["k"] == len(d["added_edges"])
    assert (
        main(
            ["robustness", str(out), "--check", "rs", "--r", "2", "--s", "2", "--classic", "--json"]
        )
        == 0
    )
    assert _json(capsys)["holds"] is True
    assert main(["augment", str(path), "--target", "r=4", "--json"]) == 1
    assert _json(capsys)["feasible"] is False


@pytest.mark.parametrize("cmd", ["design", "grow"])
def test_colored_result_to_an_edge_list_is_refused_before_the_work(wheel, tmp_path, capsys, cmd):
    """An edge list cannot hold the coloring, which is the result of design and grow:
    refused with one line (exit 2) before any search, and no file is written."""
    out = tmp_path / "c.txt"
    if cmd == "design":
        argv = ["design", str(wheel), "--colors", "2", "--target", "F_total=1"]
    else:
        argv = ["grow", "--target", "rs=2,2", "--nodes", "9"]
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "an edge list cannot hold the node colors" in err and "\n" not in err
    assert not out.exists()


def test_grow_classic_to_an_edge_list_still_works(tmp_path):
    """A classic growth has one color: an edge list loses nothing and is allowed."""
    out = tmp_path / "g.txt"
    assert main(["grow", "--classic", "--target", "rs=2,2", "--nodes", "9", "--out", str(out)]) == 0
    assert read_graph(out).n == 9


def test_grow_classic_from_a_colored_start_to_an_edge_list_is_refused(tmp_path, capsys):
    """A classic growth keeps the --start file's colors: an edge list would drop them, so
    it is refused in one line (exit 2) as for augment, and no file is written (it used to
    be written without the colors)."""
    start = tmp_path / "start.graphml"
    g = nx.complete_graph(5)
    nx.set_node_attributes(g, {v: "ab"[v % 2] for v in g}, "color")
    nx.write_graphml(g, start)
    out = tmp_path / "g.txt"
    argv = ["grow", "--classic", "--target", "rs=2,2", "--nodes", "9", "--start", str(start)]
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "an edge list cannot hold the node colors" in err and "\n" not in err
    assert not out.exists()
    assert main([*argv, "--out", str(tmp_path / "g.graphml")]) == 0
    assert read_graph(tmp_path / "g.graphml").n_colors == 2


def test_grow_from_its_own_graphml_output(tmp_path, capsys):
    """A grown GraphML file (string ids) is a valid --start: the new nodes get labels that
    do not print like the start's, so the result can be written and read back."""
    seed = tmp_path / "seed.graphml"
    out = tmp_path / "g.graphml"
    assert (
        main(["grow", "--target", "rs=2,2", "--rule", "iii", "--nodes", "8", "--out", str(seed)])
        == 0
    )
    assert (
        main(
            ["grow", "--target", "rs=2,2", "--rule", "iii", "--nodes", "20"]
            + ["--start", str(seed), "--out", str(out), "--json"]
        )
        == 0
    )
    capsys.readouterr()
    net = read_graph(out)
    assert net.n == 20
    assert set(read_graph(seed).labels) < set(net.labels)
    assert main(["robustness", str(out), "--check", "rs", "--r", "2", "--s", "2"]) == 0


def test_design_fixed_csv_and_keys_match_the_graph(tmp_path, capsys):
    """--fixed colors from a CSV are text; they name the palette colors rather than adding
    a second "0" next to 0, and keys match int node labels of a node-link JSON graph."""
    g = nx.cycle_graph(6)
    path = tmp_path / "g.json"
    from rescon.io import write_graph

    write_graph(g, path)
    fixed = tmp_path / "fixed.csv"
    fixed.write_text("0,0\n1,1\n")
    out = tmp_path / "c.json"
    code = main(
        ["design", str(path), "--colors", "3", "--target", "r=1", "--fixed", str(fixed)]
        + ["--out", str(out), "--json"]
    )
    assert code == 0
    res = _json(capsys)
    colors = dict((v, c) for v, c in res["coloring"])
    assert colors[0] == "0" and colors[1] == "1"
    assert {type(c) for c in colors.values()} == {str}
    assert read_graph(out).n_colors <= 3


def test_design_fixed_unknown_node_names_the_file(wheel, tmp_path, capsys):
    """A --fixed key that is no node is one line naming the file and the key."""
    fixed = tmp_path / "fixed.json"
    fixed.write_text('{"nope": "a"}')
    argv = ["design", str(wheel), "--colors", "2", "--target", "F_total=1", "--fixed", str(fixed)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert f"--fixed file '{fixed}'" in err and "'nope'" in err


def test_design_more_colors_than_nodes_uses_at_most_n(wheel, capsys):
    """Unnamed colors are interchangeable, so k beyond n is capped at n instead of
    building a model over k colors per node."""
    code = main(["design", str(wheel), "--colors", "100000", "--target", "F_total=1", "--json"])
    assert code == 0
    res = _json(capsys)
    assert res["k"] == 7 and res["feasible"] is True


@pytest.mark.parametrize("cmd", ["design", "grow"])
def test_negative_seed_is_one_line_exit_2(wheel, capsys, cmd):
    """A negative --seed is refused like simulate's, naming the flag, not a numpy traceback."""
    if cmd == "design":
        argv = ["design", str(wheel), "--colors", "2", "--target", "F_total=1"]
    else:
        argv = ["grow", "--target", "rs=2,2", "--nodes", "9", "--out", "unused.graphml"]
    assert main([*argv, "--seed", "-1"]) == 2
    assert "--seed must be a non-negative integer, got -1" in capsys.readouterr().err


def test_augment_single_node_needs_no_edge(tmp_path, capsys):
    """One node has no pair of disjoint sets, so it meets every target with 0 edges."""
    path = tmp_path / "one.txt"
    path.write_text("a\n")
    assert main(["augment", str(path), "--target", "rs=3,3", "--json"]) == 0
    res = _json(capsys)
    assert res["k"] == 0 and res["proven_optimal"] is True


def test_augment_reads_a_directed_edge_list_with_directed(tmp_path, capsys):
    """--directed reads 'u v' as u -> v: the directed 3-cycle is only 1-robust (each node
    hears one neighbour), so r=2 needs edges; read undirected it would need none."""
    path = tmp_path / "cycle.edgelist"
    path.write_text("0 1\n1 2\n2 0\n")
    assert main(["augment", str(path), "--target", "r=2", "--directed", "--json"]) == 0
    assert _json(capsys)["k"] == 3
    assert main(["augment", str(path), "--target", "r=2", "--json"]) == 0
    assert _json(capsys)["k"] == 0


def test_design_and_augment_take_partial_colors_and_show_file_notes(tmp_path, capsys):
    """A file where some node has no color: design ignores the file's colors anyway;
    augment (colors kept when complete) drops them and says so. Notes on the input (an
    ignored self-loop) reach the JSON of both."""
    g = nx.wheel_graph(7)
    g.add_edge(3, 3)
    g.nodes[0]["color"] = "a"
    path = tmp_path / "partial.graphml"
    nx.write_graphml(g, path)
    assert main(["design", str(path), "--colors", "2", "--target", "F_total=1", "--json"]) == 0
    notes = _json(capsys)["notes"]
    assert any("self-loop" in n for n in notes)
    assert main(["augment", str(path), "--target", "r=3", "--json"]) == 0
    out = _json(capsys)
    assert any("self-loop" in n for n in out["notes"])
    assert any("colors are not kept" in n and "'1'" in n for n in out["notes"])


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--target", "mono", "--classic"], "no --classic growth"),
        (["--target", "rs=2,2", "--classic", "--rule", "iii"], "--classic grows by its own rule"),
        (["--target", "mono", "--rule", "i"], "--target mono grows by its own rule"),
        (["--target", "rs=2,2", "--format", "gml"], "give --start"),
    ],
)
def test_grow_refuses_flags_it_would_ignore(tmp_path, capsys, extra, needle):
    """A flag grow would not use is a one-line error, not silently dropped."""
    argv = ["grow", "--nodes", "8", "--out", str(tmp_path / "g.graphml"), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and needle in err
    assert not (tmp_path / "g.graphml").exists()


def test_grow_from_a_start_file_with_a_color_count(tmp_path, capsys):
    """grow --start FILE --colors K: K is the number of colors new nodes draw from, not a
    colors file; the start keeps its own colors."""
    start, out = tmp_path / "start.graphml", tmp_path / "g.graphml"
    grow = ["grow", "--target", "rs=2,2", "--seed", "1"]
    assert main([*grow, "--nodes", "10", "--out", str(start)]) == 0
    argv = [*grow, "--nodes", "14", "--colors", "3", "--start", str(start), "--out", str(out)]
    assert main(argv) == 0
    capsys.readouterr()
    grown, seed = read_graph(out), read_graph(start)
    assert grown.n == 14
    assert {v: grown.coloring()[v] for v in seed.labels} == seed.coloring()


def test_grow_from_a_start_of_many_colors_keeps_them_without_colors(tmp_path, capsys):
    """Without --colors, a start of 4 colors grows with 4 (it was refused as "more than
    n_colors=3", a flag never given); errors name --nodes and --colors, not the Python
    parameters."""
    start, out = tmp_path / "k4.graphml", tmp_path / "g.graphml"
    g = nx.complete_graph(4)
    nx.set_node_attributes(g, {v: v for v in g}, "color")
    nx.write_graphml(g, start)
    grow = ["grow", "--target", "r=1", "--seed", "1", "--start", str(start), "--out", str(out)]
    assert main([*grow, "--nodes", "8"]) == 0
    capsys.readouterr()
    assert read_graph(out).n == 8
    for extra, needle in (
        (["--nodes", "3"], "--nodes 3 is smaller than the start graph (4 nodes)"),
        (["--nodes", "8", "--colors", "3"], "more than --colors 3"),
    ):
        assert main([*grow, *extra]) == 2
        assert needle in capsys.readouterr().err
    assert main(["grow", "--target", "mono", "--nodes", "3", "--out", str(out)]) == 2
    assert "--nodes must be >= 5, got 3" in capsys.readouterr().err


def test_design_past_the_exact_engine_says_f_total_was_not_computed(tmp_path, capsys):
    """Past the exact engine's size design does not compute colored F_total: the text says
    "not computed" (never "unbounded") and the JSON marks the null as unproven."""
    path = tmp_path / "c.graphml"
    nx.write_graphml(nx.circulant_graph(32, [1, 2]), path)
    args = ["design", str(path), "--colors", "2", "--target", "F_total=0", "--time-limit", "30"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "colored F_total: not computed" in out and "unbounded" not in out
    assert main([*args, "--json"]) == 0
    figs = _json(capsys)["figures"]
    assert figs["colored.F_total"] is None and figs["colored.F_total_proven"] is False


def test_grow_refuses_a_node_count_no_run_could_reach(tmp_path, capsys):
    """--nodes beyond the construction's limit is refused at once (it used to run until
    killed); the API names its parameter."""
    from rescon.design import grow_rs_colored
    from rescon.design.constructions import MAX_GROWTH_NODES
    from rescon.errors import GraphInputError

    out = tmp_path / "g.graphml"
    argv = ["grow", "--target", "rs=2,2", "--nodes", str(10**20), "--out", str(out)]
    assert main(argv) == 2
    assert "--nodes must be between 1 and" in capsys.readouterr().err and not out.exists()
    with pytest.raises(GraphInputError, match="n_nodes"):
        grow_rs_colored(2, 2, MAX_GROWTH_NODES + 1)


def test_design_without_seed_reports_a_seed_that_reproduces_the_coloring(wheel, capsys):
    """design without --seed draws a seed, prints it (JSON "seed", a text line), and the
    same command with that --seed finds the same coloring."""
    argv = ["design", str(wheel), "--colors", "3", "--target", "F_total=1"]
    argv += ["--method", "heuristic"]
    assert main([*argv, "--json"]) == 0
    first = _json(capsys)
    assert isinstance(first["seed"], int)
    assert main([*argv, "--seed", str(first["seed"]), "--json"]) == 0
    again = _json(capsys)
    assert again["seed"] == first["seed"] and again["coloring"] == first["coloring"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "random seed: " in text and "(rerun with --seed " in text


def test_grow_without_seed_reports_a_seed_that_reproduces_the_graph(tmp_path, capsys):
    """grow without --seed draws a seed, prints it (JSON "seed", a text line), and the same
    command with that --seed writes the same graph."""
    a, b = tmp_path / "a.graphml", tmp_path / "b.graphml"
    argv = ["grow", "--target", "rs=2,2", "--nodes", "14"]
    assert main([*argv, "--out", str(a), "--json"]) == 0
    first = _json(capsys)
    assert isinstance(first["seed"], int)
    assert main([*argv, "--out", str(b), "--seed", str(first["seed"]), "--json"]) == 0
    assert _json(capsys) == {**first, "out": str(b)}
    ga, gb = read_graph(a), read_graph(b)
    assert ga.coloring() == gb.coloring()
    assert ga.labels == gb.labels and ga.edge_list() == gb.edge_list()
    assert main([*argv, "--out", str(a)]) == 0
    assert "(rerun with --seed " in capsys.readouterr().out


@pytest.mark.parametrize("cmd", ["simulate", "grow", "design"])
def test_seed_help_says_a_fresh_seed_is_drawn_and_printed(cmd, capsys):
    """--help of each seeded command states what happens without --seed."""
    with pytest.raises(SystemExit):
        main([cmd, "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert "without --seed a fresh seed is drawn and printed" in help_text


@pytest.mark.parametrize("cmd", ["design", "augment", "grow"])
def test_input_labels_the_out_format_cannot_hold_are_refused_before_the_search(
    tmp_path, capsys, monkeypatch, cmd
):
    """The result keeps the input's labels: a label an edge list cannot hold ("a b") ends
    the run in one line (exit 2) before the search, which used to run in full and then
    fail at the write."""
    import rescon.design as design

    def no_search(*args, **kwargs):
        raise AssertionError("the search ran")

    for name in ("design_coloring", "min_edge_augmentation", "grow_classic_rs"):
        monkeypatch.setattr(design, name, no_search)
    src = tmp_path / "spaced.graphml"
    nx.write_graphml(nx.relabel_nodes(nx.cycle_graph(5), {0: "a b"}), src)
    out = tmp_path / "out.txt"
    argv = {
        "design": ["design", str(src), "--colors", "1", "--target", "r=1"],
        "augment": ["augment", str(src), "--target", "r=2"],
        "grow": ["grow", "--classic", "--target", "r=2", "--nodes", "9", "--start", str(src)],
    }[cmd]
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "--out" in err and "'a b' cannot be written to an edge list" in err
    assert "\n" not in err and not out.exists()


def test_design_labels_printing_alike_are_refused_before_the_search(tmp_path, capsys, monkeypatch):
    """JSON keeps 1 and "1" apart; GraphML would write both as "1": refused up front."""
    import rescon.design as design

    def no_search(*args, **kwargs):
        raise AssertionError("the search ran")

    monkeypatch.setattr(design, "design_coloring", no_search)
    src = tmp_path / "mixed.json"
    g = nx.Graph([(1, "1"), ("1", 2), (2, 1)])
    src.write_text(json.dumps(nx.node_link_data(g, edges="edges")))
    out = tmp_path / "out.graphml"
    argv = ["design", str(src), "--colors", "2", "--target", "F_total=0", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "both written as '1'" in err and not out.exists()
    monkeypatch.undo()
    assert main([*argv[:-1], str(tmp_path / "out.json")]) == 0


def test_design_errors_name_the_flags_not_the_python_parameters(tmp_path, capsys):
    """design_coloring's errors name `fixed`, `cost`, k=...: the CLI says --fixed, --cost
    and --colors, and color=value pairs for the dict form."""
    graph = tmp_path / "p4.txt"
    graph.write_text("a b\nb c\nc d\n")
    fixed = tmp_path / "fixed.csv"
    fixed.write_text("node,color\na,red\nb,x\nc,y\n")
    base = ["design", str(graph), "--target", "r=1", "--fixed", str(fixed)]
    assert main([*base, "--colors", "3", "--cost", "0,1,2"]) == 2
    err = capsys.readouterr().err
    assert "--fixed gives node 'a' color 'red', but a list --cost names the colors 0..2" in err
    assert "give --cost as color=value pairs" in err and "`" not in err
    assert main([*base, "--colors", "2"]) == 2
    assert "--fixed uses 3 colors, more than --colors 2" in capsys.readouterr().err


def test_augment_colors_the_out_format_cannot_hold_are_refused_before_the_search(
    tmp_path, capsys, monkeypatch
):
    """augment keeps the input's colors: colors GraphML would merge (True and "True")
    end the run before the search, which used to run and then fail at the write."""
    import rescon.design as design

    def no_search(*args, **kwargs):
        raise AssertionError("the search ran")

    monkeypatch.setattr(design, "min_edge_augmentation", no_search)
    g = nx.cycle_graph(4)
    nx.set_node_attributes(g, {0: True, 1: "True", 2: 1, 3: 1}, "color")
    src = tmp_path / "colored.json"
    src.write_text(json.dumps(nx.node_link_data(g, edges="edges")))
    out = tmp_path / "out.graphml"
    assert main(["augment", str(src), "--target", "r=2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "two colors print alike" in err and not out.exists()


def test_augment_says_where_it_wrote_and_whether_it_is_verified(tmp_path, capsys, monkeypatch):
    """augment --out printed no "written to" line, even for an undecided result whose
    unverified graph it wrote (design and grow say where they write)."""
    import rescon.design as design

    src = tmp_path / "c6.edgelist"
    write_graph(nx.cycle_graph(6), src)
    out = tmp_path / "aug.graphml"
    assert main(["augment", str(src), "--target", "r=2", "--out", str(out)]) == 0
    assert f"  written to {out}\n" in capsys.readouterr().out and out.exists()
    real = design.min_edge_augmentation

    def undecided(*args, **kwargs):
        res = real(*args, **kwargs)
        return dataclasses.replace(res, feasible=None, proven_optimal=False)

    monkeypatch.setattr(design, "min_edge_augmentation", undecided)
    out.unlink()
    assert main(["augment", str(src), "--target", "r=2", "--out", str(out)]) == 1
    text = capsys.readouterr().out
    assert f"  written to {out} (not verified to meet the target)\n" in text and out.exists()


def test_an_unproven_colored_f_total_prints_as_a_lower_bound(wheel, capsys, monkeypatch):
    """A colored F_total the time limit ended is a proven lower bound, printed as such, not
    as the value (a 30-node design printed "colored F_total: 28" for an unbounded one)."""
    import rescon.design as design

    real = design.design_coloring

    def cut_short(*a, **k):
        res = real(*a, **k)
        figs = {**res.figures, "colored.F_total": 2, "colored.F_total_proven": False}
        return dataclasses.replace(res, figures=figs)

    monkeypatch.setattr(design, "design_coloring", cut_short)
    assert main(["design", str(wheel), "--colors", "3", "--target", "F_total=1"]) == 0
    assert "colored F_total: at least 2 (not proven)" in capsys.readouterr().out
