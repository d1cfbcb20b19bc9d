"""CLI leaves that write results: an infeasible design writes nothing, errata that hold are
unexpected, directed files need no --directed flag; inputs nested too deeply are bad input."""

from __future__ import annotations

import json
from importlib.resources import files

import networkx as nx
import pytest

from rescon.cli.main import main
from rescon.experiments.reproduce import Claim, Report


def test_infeasible_design_with_out_writes_nothing_and_exits_1(tmp_path, capsys):
    """An infeasible target with --out: exit 1 with the JSON answer ("out": null) and no
    file, not a crash trying to write a graph that does not exist."""
    g = tmp_path / "w.graphml"
    nx.write_graphml(nx.wheel_graph(7), g)
    out = tmp_path / "c.graphml"
    code = main(
        ["design", str(g), "--colors", "2", "--target", "F_total=3", "--out", str(out), "--json"]
    )
    d = json.loads(capsys.readouterr().out)
    assert code == 1
    assert d["feasible"] is False and d["out"] is None
    assert not out.exists()


def test_an_erratum_that_holds_is_unexpected(tmp_path):
    """A statement known to be wrong (expected=False) that now holds is not ok: the
    counterexample is gone, and the report must say so."""
    erratum_holds = Claim("c", "Thm 9", "x", "y", True, expected=False)
    assert not erratum_holds.ok
    rep = Report(tmp_path, (erratum_holds,), False, 0.0)
    assert not rep.ok
    assert rep.table_rows()[0][3] == "UNEXPECTED"


def test_directed_graph_file_is_read_without_the_directed_flag(tmp_path, capsys):
    """A GraphML file that declares itself directed is read as directed by the CLI
    without --directed (the flag is for edge lists); it is not refused."""
    g = nx.DiGraph([(0, 1), (1, 2), (2, 0), (0, 2)])
    p = tmp_path / "d.graphml"
    nx.write_graphml(g, p)
    code = main(["robustness", str(p), "--json"])
    cap = capsys.readouterr()
    assert code == 0, cap.err
    d = json.loads(cap.out)
    assert d["directed"] is True and d["nodes"] == 3 and d["edges"] == 4


_EXAMPLE = str(files("rescon") / "data" / "example.graphml")


@pytest.mark.parametrize(
    ("name", "args", "where"),
    [
        ("deep.json", ["robustness", "{file}"], "deep.json:"),
        ("deep.json", ["robustness", _EXAMPLE, "--colors", "{file}"], "colors file '"),
        ("deep.json", ["simulate", _EXAMPLE, "--F", "1", "--init", "{file}"], "--init "),
        (
            "deep.json",
            ["design", _EXAMPLE, "--colors", "3", "--target", "rs=2,2", "--fixed", "{file}"],
            "--fixed: colors file '",
        ),
        ("deep.yaml", ["sweep", "{file}"], "deep.yaml:"),
    ],
    ids=["graph", "colors", "init", "fixed", "sweep"],
)
def test_deeply_nested_input_file_exits_2_with_one_line(tmp_path, capsys, name, args, where):
    """A JSON or YAML input nested thousands of levels deep (a graph file, --colors,
    --init, --fixed, a sweep config) is one stderr line naming the file or flag and exit
    code 2, not a RecursionError traceback and exit 1."""
    path = tmp_path / name
    if name.endswith(".yaml"):
        path.write_text("name: " + "[" * 3000 + "]" * 3000 + "\n")
    else:
        path.write_text("[" * 100_000 + "]" * 100_000)
    code = main([a.replace("{file}", str(path)) for a in args])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "nested too deeply" in err
    assert where in err and str(path) in err


def test_deeply_nested_adversaries_list_exits_2_with_one_line(capsys):
    """A JSON --adversaries list nested thousands of levels deep is one stderr line naming
    --adversaries and exit code 2. (Python 3.13's json reads 5,000 levels; 100,000 it
    does not.)"""
    deep = "[" * 100_000 + "]" * 100_000
    code = main(["simulate", _EXAMPLE, "--F", "1", "--adversaries", deep])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "--adversaries: nested too deeply" in err


def test_deeply_nested_previous_report_is_ignored(tmp_path):
    """A report.json in the output folder nested too deeply to parse lists no previous
    outputs (as any unreadable report does), so `rescon reproduce` neither crashes nor
    deletes anything on its word."""
    from rescon.experiments.reproduce import _previous_outputs

    (tmp_path / "report.json").write_text("[" * 100_000 + "]" * 100_000)
    assert _previous_outputs(tmp_path) == set()
