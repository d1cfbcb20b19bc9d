"""CLI leaves that write results: an infeasible design writes nothing, errata that hold are
unexpected, directed files need no --directed flag."""

from __future__ import annotations

import json

import networkx as nx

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
