"""Tests of ``rescon robustness``: JSON keys (issues 2 and 4), checks, human output, bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from importlib.resources import files
from pathlib import Path

import networkx as nx
import pytest

from rescon.cli.main import main
from rescon.io import read_graph, write_graph
from rescon.robustness.notions import pair_violates

EXAMPLE = str(files("rescon") / "data" / "example.graphml")


def run_cli(capsys, *argv):
    """Run ``rescon robustness ARGV`` in-process; returns (exit code, stdout, stderr)."""
    code = main(["robustness", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def k5(tmp_path: Path, n_colors: int) -> Path:
    """K5 with colors 0..n_colors-1 (node i gets min(i, n_colors-1)), as GraphML."""
    g = nx.complete_graph(5)
    nx.set_node_attributes(g, {i: min(i, n_colors - 1) for i in g}, "color")
    path = tmp_path / f"k5_{n_colors}.graphml"
    write_graph(g, path)
    return path


def in_nbrs_and_colors(path):
    """The plain dict form pair_violates wants, read through rescon.io."""
    net = read_graph(path)
    nb = {net.labels[i]: set(net.label_list(net.in_neighbors(i))) for i in range(net.n)}
    return nb, net.coloring()


# ---------------------------------------------------------------------------- JSON report
FIGURE_BOUNDS_KEYS = {"value", "lower", "upper", "proven"}


def test_report_json_has_exactly_the_issue_keys(capsys):
    """--json prints one object with the keys of issue 2 plus the *_bounds of issue 4."""
    code, out, err = run_cli(capsys, EXAMPLE, "--json")
    assert code == 0, err
    d = json.loads(out)
    assert set(d) == {
        "nodes",
        "edges",
        "directed",
        "colors",
        "classic",
        "colored",
        "method",
        "seconds",
        "notes",
    }
    assert set(d["colors"]) == {"count", "largest_class"}
    assert set(d["classic"]) == {
        "r",
        "s",
        "F_total",
        "F_local",
        "r_bounds",
        "s_bounds",
        "F_total_bounds",
        "F_local_bounds",
    }
    assert set(d["colored"]) == {
        "r",
        "F_total",
        "F_local",
        "monochromatic_robust",
        "r_bounds",
        "F_total_bounds",
        "F_local_bounds",
    }
    for sec in ("classic", "colored"):
        for key, val in d[sec].items():
            if key.endswith("_bounds"):
                assert set(val) >= FIGURE_BOUNDS_KEYS
                assert val["proven"] is True  # exact method on 8 nodes
                assert val["value"] == d[sec][key[: -len("_bounds")]]
    runtime = d["seconds"]  # a JSON key of the report: its type, not a timing check
    assert isinstance(runtime, float)
    assert d["method"] == "exact"


def test_report_json_equals_api_report(capsys):
    """The CLI prints exactly RobustnessReport.to_dict() of the API (seconds aside)."""
    from rescon.robustness.api import robustness_report

    code, out, _ = run_cli(capsys, EXAMPLE, "--json")
    expect = robustness_report(read_graph(EXAMPLE)).to_dict()
    got = json.loads(out)
    got.pop("seconds")
    expect.pop("seconds")
    assert got == json.loads(json.dumps(expect))


def brute_robust(path, notion, r=1, s=1) -> bool:
    """Independent check: no pair of the 3^n assignments violates (plain enumeration)."""
    import itertools

    nb, col = in_nbrs_and_colors(path)
    nodes = list(nb)
    for assign in itertools.product((0, 1, 2), repeat=len(nodes)):
        S1 = [v for v, a in zip(nodes, assign, strict=True) if a == 1]
        S2 = [v for v, a in zip(nodes, assign, strict=True) if a == 2]
        if S1 and S2 and pair_violates(nb, col, S1, S2, notion, r, s):
            return False
    return True


def test_example_is_the_advertised_graph(capsys):
    """The bundled example (src/rescon/data/example.md): 8 nodes, 3 colors, classic
    (2,2)- but not (3,3)- or (2,3)-robust, (4,4)- but not (5,5)-robust with coloring, so
    W-MSR tolerates 1 malicious node and RCP-C 3 of one color. Checked by brute force and
    against the CLI report."""
    assert brute_robust(EXAMPLE, "classic_rs", 2, 2)
    assert not brute_robust(EXAMPLE, "classic_rs", 3, 3)
    assert not brute_robust(EXAMPLE, "classic_rs", 2, 3)
    assert brute_robust(EXAMPLE, "colored_rs", 4, 4)
    assert not brute_robust(EXAMPLE, "colored_rs", 5, 5)
    assert not brute_robust(EXAMPLE, "colored_r", 3)
    code, out, _ = run_cli(capsys, EXAMPLE, "--json")
    d = json.loads(out)
    assert (d["nodes"], d["edges"], d["colors"]) == (8, 14, {"count": 3, "largest_class": 4})
    assert {k: d["classic"][k] for k in ("r", "s", "F_total", "F_local")} == {
        "r": 2,
        "s": 2,
        "F_total": 1,
        "F_local": 0,
    }
    assert {k: d["colored"][k] for k in ("r", "F_total", "F_local", "monochromatic_robust")} == {
        "r": 2,
        "F_total": 3,
        "F_local": 0,
        "monochromatic_robust": False,
    }
    assert run_cli(capsys, EXAMPLE, "--check", "rs", "--r", 2, "--s", 2, "--classic")[0] == 0
    assert run_cli(capsys, EXAMPLE, "--check", "rs", "--r", 3, "--s", 3, "--classic")[0] == 1
    assert run_cli(capsys, EXAMPLE, "--check", "rs", "--r", 4, "--s", 4)[0] == 0


def test_k5_known_values(tmp_path, capsys):
    """K5: classic max r = ceil(5/2) = 3 with s unbounded at r = 3 (SPEC §2), so
    F_total = 2 and F_local = 1; with 5 distinct colors it is mono-chromatic robust and the
    colored max r is unbounded (Theorem 4 / SPEC §2), with 4 colors it is not."""
    code, out, _ = run_cli(capsys, k5(tmp_path, 5), "--json")
    d = json.loads(out)
    assert d["classic"]["r"] == 3 and d["classic"]["s"] is None
    assert d["classic"]["F_total"] == 2 and d["classic"]["F_local"] == 1
    assert d["colored"]["monochromatic_robust"] is True
    assert d["colored"]["r"] is None
    assert d["colors"] == {"count": 5, "largest_class": 1}
    _, out, _ = run_cli(capsys, k5(tmp_path, 4), "--json")
    assert json.loads(out)["colored"]["monochromatic_robust"] is False


# ---------------------------------------------------------------------------- checks
def test_check_json_and_certificate_verifies(tmp_path, capsys):
    """--check mono on K5 with 4 colors does not hold (Theorem 4): exit 1, JSON with a
    certificate that the independent pair checker confirms."""
    path = k5(tmp_path, 4)
    code, out, _ = run_cli(capsys, path, "--check", "mono", "--json")
    assert code == 1
    d = json.loads(out)
    assert d["holds"] is False
    assert set(d["certificate"]) == {"S1", "S2"}
    nb, col = in_nbrs_and_colors(path)
    assert pair_violates(nb, col, d["certificate"]["S1"], d["certificate"]["S2"], "mono")


def test_check_holds_json(tmp_path, capsys):
    """A check that holds prints holds true, certificate null, exit 0; a mono check prints
    null for the r and s it does not have (r used to read 1)."""
    code, out, _ = run_cli(capsys, k5(tmp_path, 5), "--check", "mono", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["holds"] is True and d["certificate"] is None
    assert d["r"] is None and d["s"] is None  # mono-chromatic robustness has neither


@pytest.mark.parametrize(
    "argv,notion",
    [
        (["--check", "rs", "--r", "2", "--s", "3"], "colored_rs"),
        (["--check", "rs", "--r", "2", "--s", "3", "--classic"], "classic_rs"),
        (["--check", "r", "--r", "2"], "colored_r"),
        (["--check", "r", "--r", "2", "--classic"], "classic_r"),
        (["--check", "mono"], "mono"),
    ],
)
def test_check_flags_pick_the_notion(capsys, argv, notion):
    """--check rs / r are colored unless --classic; the result names the notion and r, s."""
    code, out, _ = run_cli(capsys, EXAMPLE, *argv, "--json")
    d = json.loads(out)
    assert d["notion"] == notion
    assert code == (0 if d["holds"] else 1)
    if "--r" in argv:
        assert d["r"] == 2
    assert d["s"] == (3 if notion.endswith("rs") else None)


def test_check_human_output(tmp_path, capsys):
    """Without --json the check says 'does not hold' and prints the pair S1, S2."""
    code, out, _ = run_cli(capsys, k5(tmp_path, 4), "--check", "mono")
    assert code == 1
    assert "does not hold" in out and "mono-chromatic robust" in out
    assert "S1 = {" in out and "S2 = {" in out
    code, out, _ = run_cli(capsys, k5(tmp_path, 5), "--check", "r", "--r", "3", "--classic")
    assert code == 0 and "holds:" in out and "classic 3-robust" in out


def test_check_human_output_quotes_labels_that_would_be_ambiguous(tmp_path, capsys):
    """Labels printing alike (node-link JSON's 1 and "1") or holding a comma (a CSV
    label "Paris, FR") are printed as repr in the pair: bare, {2, 1, 2} or {Paris, FR}
    could not be read back. Plain labels stay bare."""
    g = tmp_path / "alike.json"
    g.write_text(
        json.dumps(
            {
                "nodes": [{"id": 1}, {"id": "1"}, {"id": 2}, {"id": "2"}],
                "edges": [
                    {"source": 1, "target": "1"},
                    {"source": "1", "target": 2},
                    {"source": 2, "target": "2"},
                ],
            }
        )
    )
    argv = (g, "--check", "r", "--r", 2, "--classic")
    cert = json.loads(run_cli(capsys, *argv, "--json")[1])["certificate"]
    code, out, _ = run_cli(capsys, *argv)
    assert code == 1
    for name in ("S1", "S2"):
        assert f"{name} = {{{', '.join(map(repr, cert[name]))}}}" in out
    assert "'1'" in out or "'2'" in out  # the pair holds some of the string labels
    c = tmp_path / "cities.csv"
    c.write_text('"Paris, FR","Lyon, FR"\n"Lyon, FR",Nice\n')
    code, out, _ = run_cli(capsys, c, "--check", "r", "--r", 2)
    assert code == 1 and "'Paris, FR'" in out and "Paris, FR," not in out
    code, out, _ = run_cli(capsys, k5(tmp_path, 4), "--check", "mono")
    assert "'" not in out


# ---------------------------------------------------------------------------- human report
def test_human_report_is_readable(tmp_path, capsys):
    """The table spells out 'unbounded', shows the largest color class with the attacker
    hint (SPEC §2), and repeats normalisation notes such as ignored self-loops."""
    p = tmp_path / "g.edgelist"
    p.write_text("0 1\n0 2\n0 3\n0 4\n1 2\n1 3\n1 4\n2 3\n2 4\n3 4\n3 3\n")
    c = tmp_path / "c.csv"
    c.write_text("node,color\n0,a\n1,b\n2,c\n3,d\n4,e\n")
    code, out, _ = run_cli(capsys, p, "--colors", c)
    assert code == 0
    assert "5 nodes, 10 edges, undirected, 5 colors" in out
    assert "largest color class: 1 nodes" in out
    assert "unbounded" in out
    assert "never exceed the largest color class" in out
    assert "ignored 1 self-loop(s)" in out
    assert "method: exact" in out


def test_directed_and_color_attr_flags(tmp_path, capsys):
    """--directed reads an edge list as a digraph; --color-attr picks another attribute."""
    p = tmp_path / "g.txt"
    p.write_text("a b\nb c\nc a\n")
    _, out, _ = run_cli(capsys, p, "--directed", "--json")
    d = json.loads(out)
    assert d["directed"] is True and d["edges"] == 3
    g = nx.path_graph(3)
    nx.set_node_attributes(g, {0: "x", 1: "y", 2: "z"}, "os")
    gp = tmp_path / "g.gml"
    nx.write_gml(g, gp)
    _, out, _ = run_cli(capsys, gp, "--color-attr", "os", "--json")
    assert json.loads(out)["colors"]["count"] == 3
    _, out, _ = run_cli(capsys, gp, "--json")
    assert json.loads(out)["colors"]["count"] == 1


def test_format_flag(tmp_path, capsys):
    """--format overrides the extension."""
    p = tmp_path / "graph.dat"
    p.write_text("a b\n")
    code, out, _ = run_cli(capsys, p, "--format", "edgelist", "--json")
    assert code == 0 and json.loads(out)["nodes"] == 2


# ---------------------------------------------------------------------------- bad input
def one_line_error(capsys, *argv, must: tuple[str, ...]):
    """Exit 2 with a single stderr line containing every string in ``must``."""
    code, out, err = run_cli(capsys, *argv)
    assert code == 2, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for m in must:
        assert m in lines[0], (m, lines[0])
    return lines[0]


def test_bad_missing_file(tmp_path, capsys):
    """A missing graph file: exit 2, one line naming the file."""
    one_line_error(capsys, tmp_path / "nope.graphml", must=("nope.graphml", "not found"))


def test_bad_unreadable_colors_file(tmp_path, capsys):
    """A missing colors file: exit 2, one line naming the colors file."""
    one_line_error(capsys, EXAMPLE, "--colors", tmp_path / "c.json", must=("c.json",))


def test_bad_unknown_format(tmp_path, capsys):
    """An unknown extension or --format: exit 2, one line listing the valid formats."""
    p = tmp_path / "g.dot"
    p.write_text("graph {}")
    one_line_error(capsys, p, must=("g.dot", "valid formats", "graphml", "edgelist"))
    one_line_error(capsys, EXAMPLE, "--format", "pajek", must=("'pajek'", "valid formats"))


def test_bad_node_without_color(tmp_path, capsys):
    """A node without a color while others have one: exit 2 naming node and file."""
    p = tmp_path / "g.txt"
    p.write_text("a b\nb c\n")
    c = tmp_path / "c.csv"
    c.write_text("a,1\nb,2\n")
    one_line_error(capsys, p, "--colors", c, must=("node 'c' has no color", "g.txt"))


def test_bad_colors_unknown_node(tmp_path, capsys):
    """A colors file naming an unknown node: exit 2 naming the node and the colors file."""
    c = tmp_path / "c.json"
    c.write_text('{"ghost": 1}')
    one_line_error(capsys, EXAMPLE, "--colors", c, must=("unknown node 'ghost'", "c.json"))


@pytest.mark.parametrize(
    "argv,must",
    [
        (["--check", "rs", "--r", "0", "--s", "1"], ("--r must be >= 1", "0")),
        (["--check", "rs", "--r", "1", "--s", "0"], ("--s must be >= 1",)),
        (["--check", "r", "--r", "-3"], ("--r must be >= 1",)),
        (["--check", "rs", "--s", "2"], ("--check rs needs --r",)),
        (["--check", "rs", "--r", "2"], ("--check rs needs --s",)),
        (["--check", "r"], ("--check r needs --r",)),
        (["--check", "r", "--r", "2", "--s", "2"], ("--check r takes no --s",)),
        (["--check", "mono", "--r", "2"], ("--check mono takes no --r",)),
        (["--check", "mono", "--classic"], ("--classic",)),
        (["--r", "2"], ("--r needs --check",)),
        (["--classic"], ("--classic needs --check",)),
        (["--time-limit", "0"], ("--time-limit must be > 0",)),
        (["--plot", "p.png"], ("--plot needs --check",)),
        (["--check", "mono", "--plot", "p.pnx"], ("--plot 'p.pnx'", "unknown figure format")),
        (["--check", "mono", "--plot", EXAMPLE], ("--plot", "same file as the input FILE")),
    ],
)
def test_bad_parameters(capsys, argv, must):
    """Out-of-range or inconsistent parameters: exit 2, one line naming the parameter."""
    one_line_error(capsys, EXAMPLE, *argv, must=must)


def test_bad_empty_graph(tmp_path, capsys):
    """An empty graph: exit 2 naming the file."""
    p = tmp_path / "empty.json"
    p.write_text('{"nodes": [], "edges": []}')
    one_line_error(capsys, p, must=("empty.json", "empty"))


def test_bad_too_large_for_exact(tmp_path, capsys):
    """--method exact beyond the exact limit: exit 2, the message gives the limit and the
    alternative (issue 4)."""
    from rescon.robustness.exact import EXACT_MAX_NODES

    n = EXACT_MAX_NODES + 1
    p = tmp_path / "big.edgelist"
    write_graph(nx.cycle_graph(n), p)
    line = one_line_error(
        capsys, p, "--method", "exact", "--check", "r", "--r", "1", must=(str(EXACT_MAX_NODES),)
    )
    assert "--method cpsat" in line and "big.edgelist" in line


def test_bad_hostile_graphml(tmp_path, capsys):
    """A GraphML entity bomb given to the CLI is refused: exit 2, one line."""
    p = tmp_path / "bomb.graphml"
    p.write_text(
        '<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "aaaaaaaaaa">'
        '<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>'
        '<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
        '<graph edgedefault="undirected"><node id="&b;"/></graph></graphml>'
    )
    one_line_error(capsys, p, must=("bomb.graphml", "refused unsafe GraphML"))


# ---------------------------------------------------------------------------- real processes
def test_subprocess_json_report():
    """``python -m rescon robustness FILE --json`` works as a real process: one JSON object."""
    proc = subprocess.run(
        [sys.executable, "-m", "rescon", "robustness", EXAMPLE, "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    assert d["nodes"] == 8


def test_subprocess_bad_input_exit_2(tmp_path):
    """A real process with bad input exits 2 with one stderr line and no traceback."""
    proc = subprocess.run(
        [sys.executable, "-m", "rescon", "robustness", str(tmp_path / "missing.gml")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.strip().count("\n") == 0
    assert "missing.gml" in proc.stderr and "Traceback" not in proc.stderr


# ---------------------------------------------------------------------------- bounds / undecided
def _undecided_check():
    """What a time-limited colored (3, 3) check that decided nothing returns."""
    from rescon.robustness.notions import Notion
    from rescon.robustness.results import CheckResult

    return CheckResult(
        notion=Notion.COLORED_RS,
        r=3,
        s=3,
        holds=None,
        certificate=None,
        proven=False,
        method="cpsat",
        seconds=5.0,
    )


def test_unproven_figures_and_undecided_check_are_not_presented_as_exact(monkeypatch, capsys):
    """A time-limited report shows proven bounds, never a bare number; an undecided check
    says so and exits 3 (issue 4)."""
    from rescon.robustness import api
    from rescon.robustness.results import Figure, RobustnessReport

    fig = Figure.bounds(1, 3)
    rep = RobustnessReport(
        nodes=8,
        edges=14,
        directed=False,
        n_colors=3,
        largest_class=4,
        classic_r=fig,
        classic_s=Figure.bounds(1, None),
        classic_F_total=fig,
        classic_F_local=fig,
        colored_r=fig,
        colored_F_total=Figure.exact(None),
        colored_F_local=fig,
        monochromatic_robust=None,
        method="cpsat",
        seconds=5.0,
    )
    monkeypatch.setattr(api, "robustness_report", lambda net, **kw: rep)
    code, out, _ = run_cli(capsys, EXAMPLE, "--time-limit", "5")
    assert code == 0
    assert "between 1 and 3 (not proven)" in out
    assert "at least 1, no upper bound found (not proven)" in out
    assert "unbounded" in out and "undecided" in out
    assert "In short" not in out  # no summary from unproven figures
    code, out, _ = run_cli(capsys, EXAMPLE, "--time-limit", "5", "--json")
    d = json.loads(out)
    assert d["classic"]["r"] is None and d["classic"]["r_bounds"] == {
        "value": None,
        "lower": 1,
        "upper": 3,
        "proven": False,
    }

    monkeypatch.setattr(api, "is_robust", lambda *a, **kw: _undecided_check())
    code, out, _ = run_cli(
        capsys, EXAMPLE, "--check", "rs", "--r", 3, "--s", 3, "--time-limit", "5"
    )
    assert code == 3
    assert out.startswith("undecided") and "(3,3)-robust with coloring" in out


def test_undecided_check_json_notes_say_the_time_limit_stopped_it(monkeypatch, capsys):
    """An undecided --check --time-limit --json carries the note the text output gives
    ("the time limit stopped the search"), not an empty notes list; a decided check gets
    no such note."""
    from rescon.robustness import api

    monkeypatch.setattr(api, "is_robust", lambda *a, **kw: _undecided_check())
    argv = [EXAMPLE, "--check", "rs", "--r", 3, "--s", 3, "--time-limit", "5"]
    code, text, _ = run_cli(capsys, *argv)
    assert code == 3 and text.startswith("undecided: the time limit stopped the search;")
    code, out, _ = run_cli(capsys, *argv, "--json")
    assert code == 3
    d = json.loads(out)
    assert d["holds"] is None
    assert d["notes"] == ["undecided: the time limit stopped the search"]
    monkeypatch.undo()
    code, out, _ = run_cli(capsys, EXAMPLE, "--check", "r", "--r", 1, "--json")
    assert code == 0 and not any("undecided" in n for n in json.loads(out)["notes"])


def test_method_and_time_limit_reach_the_api(monkeypatch, capsys):
    """--method and --time-limit are passed through unchanged to the API."""
    from rescon.robustness import api

    seen = {}
    real = api.is_robust

    def spy(net, notion, r=None, s=None, **kw):
        seen.update(kw, notion=notion)
        return real(net, notion, r, s, method="exact")

    monkeypatch.setattr(api, "is_robust", spy)
    run_cli(
        capsys, EXAMPLE, "--check", "r", "--r", 1, "--method", "heuristic", "--time-limit", "2.5"
    )
    assert seen["method"] == "heuristic" and seen["time_limit"] == 2.5
    assert seen["notion"] == "colored_r"


def test_check_json_carries_the_reading_notes(tmp_path, capsys):
    """--check --json reports what reading the file dropped, as the report does."""
    path = tmp_path / "g.txt"
    path.write_text("a b\nb a\na a\nb c\n")
    code, out, _ = run_cli(capsys, path, "--check", "r", "--r", "1", "--json")
    assert code == 0
    notes = " ".join(json.loads(out)["notes"])
    assert "self-loop" in notes and "duplicate" in notes


def test_json_is_strict_for_non_finite_labels(tmp_path, capsys):
    """A node labelled inf (node-link JSON allows it) prints as text: the output parses
    under a strict JSON reader."""
    path = tmp_path / "g.json"
    path.write_text('{"nodes": [{"id": Infinity}, {"id": 2}], "edges": []}')
    code, out, _ = run_cli(capsys, path, "--json")
    assert code == 0

    def refuse(token):
        raise ValueError(token)

    data = json.loads(out, parse_constant=refuse)
    assert "inf" in json.dumps(data)


# ---------------------------------------------------------------------------- --plot
@pytest.fixture
def drawn(monkeypatch):
    """The keyword arguments of the CLI's draw_network call, recorded as it draws."""
    from rescon.plotting import graphs

    seen: dict = {}
    real = graphs.draw_network

    def spy(net, *a, **kw):
        seen.update(kw)
        return real(net, *a, **kw)

    monkeypatch.setattr(graphs, "draw_network", spy)
    return seen


def test_plot_marks_the_violating_pair(tmp_path, capsys, drawn):
    """--plot draws the checked network with the printed pair marked (S1 squares, S2
    diamonds) and the verdict as title; the drawing gets exactly the printed certificate."""
    png = tmp_path / "pair.png"
    code, out, err = run_cli(
        capsys, EXAMPLE, "--check", "rs", "--r", 3, "--s", 3, "--classic", "--json", "--plot", png
    )
    assert code == 1, err
    cert = json.loads(out)["certificate"]
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert [list(drawn["certificate"].S1), list(drawn["certificate"].S2)] == [
        cert["S1"],
        cert["S2"],
    ]
    assert drawn["title"] == "example.graphml is not classic (3,3)-robust"


def test_plot_of_a_check_that_holds_has_no_pair(tmp_path, capsys, drawn):
    """A check that holds is drawn without a pair, titled with the verdict; exit 0."""
    svg = tmp_path / "holds.svg"
    code, _, err = run_cli(capsys, k5(tmp_path, 5), "--check", "mono", "--plot", svg)
    assert code == 0, err
    assert (
        drawn["certificate"] is None and drawn["title"] == "k5_5.graphml is mono-chromatic robust"
    )
    assert b"<svg" in svg.read_bytes()


# ---------------------------------------------------------------------------- --figure
def test_figure_json_is_the_report_figure(capsys):
    """--figure NAME --json prints that figure of the report (value, bounds, proven,
    certificate) with its name, the method and the seconds; the certificate verifies."""
    from rescon.robustness import api

    net = read_graph(EXAMPLE)
    rep = api.robustness_report(net)
    for name in ("classic_r", "classic_s", "classic_F_total", "colored_F_total", "colored_F_local"):
        code, out, err = run_cli(capsys, EXAMPLE, "--figure", name, "--json")
        assert code == 0, err
        d = json.loads(out)
        keys = {"figure", "value", "lower", "upper", "proven", "method", "seconds", "notes"}
        assert keys <= set(d)
        assert d["figure"] == name and d["method"] == "exact"
        want = getattr(rep, name).to_dict()
        assert {k: d[k] for k in want} == json.loads(json.dumps(want))
    cert = json.loads(run_cli(capsys, EXAMPLE, "--figure", "colored_F_total", "--json")[1])
    assert cert["value"] == 3  # the README's headline figure for this graph
    assert api.verify_certificate(
        net, (cert["certificate"]["S1"], cert["certificate"]["S2"]), "colored_rs", r=5, s=5
    )


def test_figure_json_has_a_null_certificate_when_no_pair_is_behind_it(tmp_path, capsys):
    """An unbounded figure (classic s of K5 at r = 3) has no pair: "certificate" is null,
    not missing (the README lists the key; a script reading it got a KeyError)."""
    g = tmp_path / "k5.graphml"
    write_graph(nx.complete_graph(5), g)
    code, out, err = run_cli(capsys, g, "--figure", "classic_s", "--json")
    d = json.loads(out)
    assert code == 0 and d["unbounded"] is True and d["r"] == 3
    assert "certificate" in d and d["certificate"] is None


def test_figure_classic_s_of_a_single_node_names_the_given_r(tmp_path, capsys):
    """A one-node graph's classic s is unbounded at any r; with --r 2 the JSON said
    "r": null and the text "at max r", not the r asked for."""
    g = tmp_path / "one.txt"
    g.write_text("a\n")
    code, out, _ = run_cli(capsys, g, "--figure", "classic_s", "--r", 2, "--json")
    d = json.loads(out)
    assert code == 0 and d["unbounded"] is True and d["r"] == 2
    code, out, _ = run_cli(capsys, g, "--figure", "classic_s", "--r", 2)
    assert "classic max s (at r = 2) = unbounded" in out


def test_figure_human_output_names_what_the_pair_breaks(capsys):
    """The text names the figure, its value, and what the printed pair violates."""
    code, out, _ = run_cli(capsys, EXAMPLE, "--figure", "colored_F_total")
    assert code == 0
    assert out.splitlines()[0].endswith("colored F_total = 3")
    assert "pair breaking (5, 5)-robustness with coloring:" in out
    code, out, _ = run_cli(capsys, EXAMPLE, "--figure", "classic_s", "--r", 1)
    assert "classic max s (at r = 1) = 6" in out and "pair breaking (1, 7)-robustness:" in out
    code, out, _ = run_cli(capsys, EXAMPLE, "--figure", "classic_s", "--json")
    d = json.loads(out)
    assert (d["value"], d["r"]) == (2, 2)  # at the max r, which the JSON names
    code, out, _ = run_cli(capsys, EXAMPLE, "--figure", "classic_s")
    assert "classic max s (at r = 2) = 2" in out and "pair breaking (2, 3)-robustness:" in out


def test_figure_time_limited_gives_bounds_with_a_note(monkeypatch, capsys):
    """A figure left open is printed as its proven bounds with a note, exit 0."""
    from rescon.robustness import api
    from rescon.robustness.results import Figure

    monkeypatch.setattr(api, "robustness_figure", lambda *a, **k: Figure.bounds(1, 3))
    code, out, _ = run_cli(capsys, EXAMPLE, "--figure", "classic_r", "--time-limit", 1, "--json")
    d = json.loads(out)
    assert code == 0 and d["proven"] is False and (d["lower"], d["upper"]) == (1, 3)
    assert d["notes"] == ["time limit reached: bounds only"]


@pytest.mark.parametrize(
    "argv,must",
    [
        (["--figure", "colored_r", "--check", "mono"], ("--figure and --check",)),
        (["--figure", "colored_r", "--r", "2"], ("--r goes only with --figure classic_s",)),
        (["--figure", "classic_s", "--s", "2"], ("--figure takes no --s",)),
        (["--figure", "classic_r", "--classic"], ("--classic does not apply to --figure",)),
    ],
)
def test_figure_bad_flags(capsys, argv, must):
    """Inconsistent --figure flags: exit 2, one line naming them."""
    one_line_error(capsys, EXAMPLE, *argv, must=must)


def test_figure_plot_marks_its_pair(tmp_path, capsys, drawn):
    """--figure with --plot draws the pair behind the figure's upper bound."""
    png = tmp_path / "f.png"
    code, out, _ = run_cli(capsys, EXAMPLE, "--figure", "colored_F_total", "--json", "--plot", png)
    assert code == 0 and png.read_bytes()[:4] == b"\x89PNG"
    assert drawn["certificate"].to_dict() == json.loads(out)["certificate"]
    assert drawn["title"] == "example.graphml: colored F_total = 3"


def test_plot_without_matplotlib_fails_before_the_check(capsys, tmp_path, monkeypatch):
    # the check ran (a solve, maybe long), printed its verdict, and then exited 2
    import sys

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    plot = tmp_path / "z.png"
    code, out, err = run_cli(capsys, EXAMPLE, "--check", "mono", "--plot", plot)
    assert code == 2 and out == ""
    assert "optional dependency 'matplotlib' is missing" in err and err.count("\n") == 1
    assert not plot.exists()


def test_summary_of_a_graph_without_any_guarantee(tmp_path, capsys):
    # "W-MSR is guaranteed against nothing (not even agreement ...) in total" read badly
    path = tmp_path / "two.edgelist"
    path.write_text("0 1\n2 3\n")
    code, out, _ = run_cli(capsys, path)
    assert code == 0
    assert (
        "In short: neither W-MSR nor RCP-C has a guarantee, not even of agreement without "
        "attackers (the largest color class has 4)." in out
    )
    assert "guaranteed against nothing" not in out
