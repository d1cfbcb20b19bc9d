"""``rescon simulate``: flags, JSON keys, CSV output, worst-case attack, exit codes."""

from __future__ import annotations

import csv
import json
import os

import networkx as nx
import pytest

from rescon.cli.main import main
from rescon.errors import GraphInputError
from rescon.io import write_graph


@pytest.fixture
def graph_file(tmp_path):
    G = nx.complete_graph(["n0", "n1", "n2", "n3", "n4", "n5"])
    nx.set_node_attributes(G, {v: "A" if v in ("n0", "n1") else "B" for v in G}, "color")
    path = tmp_path / "g.graphml"
    write_graph(G, path)
    return path


def pendant_file(tmp_path):
    G = nx.complete_graph(4)
    G.add_edge(4, 0)
    path = tmp_path / "pendant.graphml"
    write_graph(G, path)
    return path


def run_cli(capsys, *argv):
    code = main(["simulate", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_has_the_public_keys(capsys, graph_file):
    """--json prints agreement, agreement_step, final_spread, safety_held, normal_min/max."""
    code, out, _ = run_cli(
        capsys,
        graph_file,
        "--algorithm",
        "rcpc",
        "--F",
        2,
        "--adversaries",
        "n0,n1",
        "--attack",
        "constant:value=1000",
        "--steps",
        200,
        "--seed",
        1,
        "--json",
    )
    assert code == 0
    d = json.loads(out)
    assert d["agreement"] is True and isinstance(d["agreement_step"], int)
    assert d["safety_held"] is True
    assert {"final_spread", "normal_min", "normal_max"} <= d.keys()
    assert d["adversaries"] == ["n0", "n1"]


def test_save_csv_and_init_file(capsys, graph_file, tmp_path):
    """--init fixes the listed nodes; --save writes step rows and one column per label."""
    init = tmp_path / "init.json"
    init.write_text(json.dumps({"n2": 0.25, "n3": 0.75}))
    traj = tmp_path / "traj.csv"
    code, out, _ = run_cli(
        capsys,
        graph_file,
        "--F",
        1,
        "--adversaries",
        "n0",
        "--attack",
        "split:high=5,low=-5",
        "--steps",
        10,
        "--seed",
        3,
        "--init",
        init,
        "--save",
        traj,
    )
    assert code == 0 and "agreement" in out
    rows = list(csv.reader(traj.open()))
    assert rows[0] == ["step", "n0", "n1", "n2", "n3", "n4", "n5"]
    assert len(rows) == 12 and rows[1][0] == "0"
    assert float(rows[1][3]) == 0.25 and float(rows[1][4]) == 0.75
    assert rows[1][1] == ""  # Byzantine adversary: no single value


def test_plot_writes_png(capsys, graph_file, tmp_path):
    """--plot saves a PNG of the trajectories."""
    png = tmp_path / "p.png"
    code, _, _ = run_cli(
        capsys, graph_file, "--F", 1, "--adversaries", "n1", "--steps", 5, "--plot", png
    )
    assert code == 0 and png.read_bytes()[:4] == b"\x89PNG"


def test_worst_case_blocks_and_robust_graph_says_none_exists(capsys, graph_file, tmp_path):
    """--adversaries worst-case: on a non-robust graph the certificate attack prevents
    agreement; on a proven robust graph it says none exists and exits 0."""
    code, out, _ = run_cli(
        capsys,
        pendant_file(tmp_path),
        "--F",
        1,
        "--adversaries",
        "worst-case",
        "--steps",
        50,
        "--json",
    )
    d = json.loads(out)
    assert code == 0 and d["agreement"] is False and d["worst_case"]["S1"] and d["simulated"]
    code, out, _ = run_cli(capsys, graph_file, "--F", 1, "--adversaries", "worst-case")
    assert code == 0 and "no worst-case attack exists" in out
    code, out, _ = run_cli(capsys, graph_file, "--F", 1, "--adversaries", "worst-case", "--json")
    d = json.loads(out)
    assert code == 0 and d["simulated"] is False and d["worst_case"] is None
    keys = ("agreement", "agreement_step", "final_spread", "safety_held", "normal_min")
    assert all(k in d and d[k] is None for k in (*keys, "normal_max"))
    assert "no worst-case attack exists" in d["message"]
    assert d["notes"] == []


def test_worst_case_without_a_simulation_keeps_the_notes_on_the_input(capsys, tmp_path):
    """What reading the file dropped is said in every output, also when the graph is robust
    enough that nothing is simulated."""
    p = tmp_path / "k4.txt"
    p.write_text("a b\na c\na d\nb c\nb d\nc d\na a\nb a\n")
    argv = (p, "--F", 0, "--adversaries", "worst-case")
    code, out, _ = run_cli(capsys, *argv, "--json")
    d = json.loads(out)
    assert code == 0 and d["simulated"] is False
    assert d["notes"] == ["ignored 1 self-loop(s)", "ignored 1 duplicate edge(s)"]
    code, out, _ = run_cli(capsys, *argv)
    assert code == 0 and "note: ignored 1 self-loop(s)" in out


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--adversaries", "zz"], "unknown node 'zz'"),
        (["--adversaries", "n0,n2"], "one color"),
        (["--F", "-1"], "--F must be between 0"),
        (["--F", "99999999999999999999"], "--F must be between 0"),
        (["--steps", "0"], "--steps must be >= 1"),
        (["--steps", "10000000000000"], "GiB for the run's per-round arrays"),
        (["--attack", "nope"], "unknown attack 'nope'"),
        (["--adversaries", "n0,n1", "--model", "local"], "F-local model allows at most F=1"),
        (["--adversaries", "n0,n0"], "--adversaries: node 'n0' is listed twice"),
        (["--adversaries", "n0,,n2"], "--adversaries: an empty entry in 'n0,,n2'"),
        (["--adversaries", "n0,"], "--adversaries: an empty entry in 'n0,'"),
        (["--adversaries", '["n0", "n0"]'], "--adversaries: node 'n0' is listed twice"),
        (["--tol", "-1"], "--tol must be a finite number >= 0"),
        (["--tol", "nan"], "--tol must be a finite number >= 0"),
        (["--seed", "-3"], "--seed must be a non-negative integer, got -3"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, graph_file, extra, needle):
    """Bad input: one line on stderr naming the value, exit code 2."""
    argv = [graph_file, "--F", 1, "--steps", 5, *extra]
    code, _, err = run_cli(capsys, *argv)
    assert code == 2
    assert needle in err and err.count("\n") == 1


def test_bad_init_file_exits_2(capsys, graph_file, tmp_path):
    """An --init value that is not a number or names an unknown node: exit 2."""
    init = tmp_path / "init.json"
    init.write_text(json.dumps({"ghost": 1.0}))
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--init", init)
    assert code == 2 and "unknown node 'ghost'" in err
    init.write_bytes(b"\xff\xfe")
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--init", init)
    assert code == 2 and err.strip().endswith(f"--init {init}: not UTF-8 text")
    missing = tmp_path / "nope.json"
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--init", missing)
    assert code == 2 and err.strip().endswith(f"--init {missing}: No such file or directory")
    # a value the engine refuses names the file too, not the Python parameter `init`
    init.write_text('{"n0": NaN}')
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--init", init)
    assert code == 2
    assert err.strip().endswith(f"--init {init}: the value for node 'n0' is not finite (nan)")


def test_init_file_naming_a_node_twice_is_refused(capsys, graph_file, tmp_path):
    # json keeps the last of two equal keys, so n0 silently started at 2.0
    init = tmp_path / "init.json"
    init.write_text('{"n0": 1.0, "n1": 0.5, "n0": 2.0}')
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--init", init)
    assert code == 2
    assert err.strip().endswith(f"--init {init}: node 'n0' has two values (1.0 and 2.0)")
    assert err.count("\n") == 1
    # the same value twice says nothing new: read as once
    init.write_text('{"n0": 1.0, "n0": 1.0}')
    code, out, _ = run_cli(capsys, graph_file, "--F", 1, "--init", init, "--steps", 1, "--json")
    assert code == 0 and json.loads(out)["simulated"]


def test_init_file_with_a_utf8_bom_is_read(capsys, graph_file, tmp_path):
    # every other JSON input (colors, --fixed, graphs) accepted a BOM; --init refused it
    init = tmp_path / "init.json"
    init.write_bytes(b'\xef\xbb\xbf{"n0": 5.0}')
    code, out, err = run_cli(capsys, graph_file, "--F", 1, "--init", init, "--steps", 1, "--json")
    assert code == 0, err
    assert json.loads(out)["simulated"]


def test_allow_any_adversaries_flag(capsys, graph_file):
    """--allow-any-adversaries runs a set of two colors."""
    code, out, _ = run_cli(
        capsys,
        graph_file,
        "--F",
        2,
        "--adversaries",
        "n0,n2",
        "--allow-any-adversaries",
        "--steps",
        5,
        "--json",
    )
    assert code == 0 and json.loads(out)["adversaries"] == ["n0", "n2"]


def test_worst_case_time_limit_is_passed_on_and_undecided_exits_3(capsys, graph_file, monkeypatch):
    """--time-limit bounds the robustness search behind worst-case; a search it leaves
    undecided is exit 3 (as for `rescon robustness --check`), not a bad-input error."""
    from rescon.consensus import worst_case
    from rescon.errors import SolverError

    seen = {}

    def undecided(G, F, *, time_limit=None, **kw):
        seen["time_limit"] = time_limit
        raise SolverError("could not decide (2,2)-robustness (colored_rs) within the time limit")

    monkeypatch.setattr(worst_case, "worst_case_attack", undecided)
    argv = [graph_file, "--F", 1, "--adversaries", "worst-case", "--time-limit", 7.5]
    code, out, err = run_cli(capsys, *argv)
    assert (code, out, seen["time_limit"]) == (3, "", 7.5)
    assert err.startswith("rescon simulate: undecided: could not decide (2,2)-robustness")
    code, out, _ = run_cli(capsys, *argv, "--json")
    d = json.loads(out)
    assert code == 3 and d["simulated"] is False and d["agreement"] is None
    assert d["message"].startswith("undecided: could not decide")
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--time-limit", 0)
    refusal = "--time-limit must be > 0 seconds"
    assert code == 2 and refusal in err


@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [
        ("--plot", "run.xyz", "--plot 'run.xyz': unknown figure format 'xyz'"),
        ("--plot", "run", "unknown figure format '(no extension)'"),
        ("--save", "no-dir/t.csv", "directory 'no-dir' does not exist"),
    ],
)
def test_bad_output_paths_fail_before_the_run(
    capsys, graph_file, tmp_path, monkeypatch, flag, value, message
):
    """A figure path matplotlib would rename, or a CSV into a missing folder, is one line
    (exit 2) before the simulation, and neither output is written."""
    monkeypatch.chdir(tmp_path)
    save = tmp_path / "t.csv"
    extra = [flag, value] if flag == "--plot" else [flag, value, "--plot", "ok.png"]
    if flag == "--plot":
        extra += ["--save", str(save)]
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--adversaries", "n0", *extra)
    assert code == 2
    assert message in err and err.count("\n") == 1
    assert not save.exists() and not (tmp_path / "ok.png").exists()
    assert not (tmp_path / "run.png").exists()


def test_random_attack_with_an_infinite_width_is_refused(capsys, graph_file):
    """uniform(-1e308, 1e308) overflows in numpy: refused up front with one line."""
    code, _, err = run_cli(
        capsys,
        graph_file,
        "--F",
        1,
        "--adversaries",
        "n0",
        "--attack",
        "random:low=-1e308,high=1e308",
    )
    assert code == 2
    assert "high - low must be finite" in err


def test_worst_case_without_an_attack_says_plot_was_not_written(tmp_path, capsys):
    """On a graph robust enough that no worst-case attack exists, --plot writes nothing,
    and a note says so (exit 0: the answer is that no attack exists)."""
    from rescon.experiments.paper_graphs import paper_graph_path

    out = tmp_path / "wc.png"
    argv = [
        "simulate",
        str(paper_graph_path("fig3a")),
        "--algorithm",
        "rcpc",
        "--F",
        "3",
        "--adversaries",
        "worst-case",
        "--plot",
        str(out),
    ]
    assert main(argv) == 0
    cap = capsys.readouterr()
    assert "no worst-case attack exists" in cap.out
    assert "--plot wrote no file" in cap.err and not out.exists()


def test_text_node_names_that_several_labels_print_as_are_refused(tmp_path, capsys):
    """With nodes 1 and "1", '--adversaries 1' and an --init key "1" cannot say which one is
    meant: an error, never a silent pick."""
    p = tmp_path / "amb.json"
    p.write_text(
        '{"nodes": [{"id": 1}, {"id": "1"}, {"id": "x"}], "edges": [{"source": 1, '
        '"target": "1"}, {"source": "1", "target": "x"}, {"source": 1, "target": "x"}]}'
    )
    code, _, err = run_cli(capsys, p, "--F", 1, "--adversaries", "1", "--steps", 3)
    assert code == 2 and "ambiguous" in err
    init = tmp_path / "init.json"
    init.write_text('{"1": 5}')
    code, _, err = run_cli(capsys, p, "--F", 1, "--adversaries", "x", "--init", init)
    assert code == 2 and "ambiguous" in err


def test_worst_case_refuses_attack_flags_and_init_overflow_is_one_line(
    capsys, graph_file, tmp_path
):
    """--attack/--byzantine would be ignored by the worst case (its adversaries hold): an
    error; an --init value too large for a float is a one-line error naming the node."""
    for extra in (["--attack", "extremes"], ["--byzantine"]):
        code, _, err = run_cli(capsys, graph_file, "--F", 1, "--adversaries", "worst-case", *extra)
        assert code == 2 and "cannot be combined with --adversaries worst-case" in err
    init = tmp_path / "init.json"
    init.write_text('{"n2": 1' + "0" * 400 + "}")
    code, _, err = run_cli(capsys, graph_file, "--F", 1, "--adversaries", "n0", "--init", init)
    assert code == 2 and "too large for a float" in err and "'n2'" in err


def test_adversaries_as_a_json_list_keep_commas_spaces_and_types(tmp_path, capsys):
    """--adversaries '[...]' names labels with commas or spaces, and the int 1 apart from
    the string "1"; a malformed list is a one-line error."""
    p = tmp_path / "sp.json"
    p.write_text(
        '{"nodes": [{"id": "a b"}, {"id": "c,d"}, {"id": 1}, {"id": "1"}], "edges": ['
        '{"source": "a b", "target": "c,d"}, {"source": 1, "target": "c,d"}, '
        '{"source": "1", "target": "a b"}, {"source": 1, "target": "a b"}]}'
    )
    for text, want in (('["c,d"]', ["c,d"]), ("[1]", [1]), ('["1", "a b"]', ["a b", "1"])):
        code, out, _ = run_cli(capsys, p, "--F", 2, "--adversaries", text, "--json")
        assert code == 0 and json.loads(out)["adversaries"] == want
    code, _, err = run_cli(capsys, p, "--F", 1, "--adversaries", "[1")
    assert code == 2 and "not a valid JSON list" in err


def test_worst_case_json_refuses_labels_printing_alike(tmp_path, capsys):
    """The worst case's init is a JSON object keyed by node text: the int 1 and the
    string "1" shared one key, which held one node's value for both. --json refuses such
    labels before the search, WorstCase.to_dict refuses them, and the text report runs."""
    from rescon.consensus import worst_case_attack

    p = tmp_path / "clash.json"
    p.write_text(
        '{"nodes": [{"id": 1}, {"id": "1"}, {"id": 2}, {"id": 3}], "links": ['
        '{"source": 1, "target": "1"}, {"source": 1, "target": 2}, '
        '{"source": "1", "target": 3}, {"source": 2, "target": 3}]}'
    )
    code, out, err = run_cli(capsys, p, "--F", 1, "--adversaries", "worst-case", "--json")
    assert code == 2 and out == "" and "print as '1'" in err
    code, out, _ = run_cli(capsys, p, "--F", 1, "--adversaries", "worst-case")
    assert code == 0 and "worst-case attack from the pair" in out
    G = nx.path_graph([1, "1", 2, 3])
    wc = worst_case_attack(G, 1)
    assert set(wc.init) == {1, "1", 2, 3}
    with pytest.raises(GraphInputError, match="node .* prints as '1', as another node does"):
        wc.to_dict()
    assert set(worst_case_attack(nx.path_graph(4), 1).to_dict()["init"]) == {"0", "1", "2", "3"}


def test_save_refuses_labels_that_would_repeat_a_csv_column(tmp_path, capsys):
    """A node labelled 'step', or two labels printing alike, would repeat a CSV column
    name: --save is refused before the run, and SimulationResult.to_csv refuses too."""
    from rescon.consensus import simulate

    G = nx.complete_graph(["step", "a", "b", "c"])
    p = tmp_path / "s.graphml"
    write_graph(G, p)
    out = tmp_path / "t.csv"
    code, _, err = run_cli(capsys, p, "--F", 1, "--adversaries", "a", "--save", out)
    assert code == 2 and "'step'" in err and not out.exists()
    assert err.startswith(f"rescon simulate: error: --save {out}: ") and "to_pandas" not in err
    res = simulate(nx.complete_graph([1, "1", "x"]), F=0, steps=2, seed=0)
    with pytest.raises(GraphInputError, match="share its column name '1'"):
        res.to_csv(tmp_path / "u.csv")


def test_a_run_without_seed_reports_the_drawn_seed_which_reproduces_it(capsys, graph_file):
    """Without --seed a seed is drawn and reported (JSON "seed", a text line); passing it
    back as --seed gives the same run, in JSON and in text."""
    argv = [graph_file, "--F", 1, "--adversaries", "n0", "--attack", "random", "--steps", 30]
    code, out, _ = run_cli(capsys, *argv, "--json")
    assert code == 0
    first = json.loads(out)
    assert isinstance(first["seed"], int) and first["seed"] >= 0
    code, out, _ = run_cli(capsys, *argv, "--seed", first["seed"], "--json")
    assert code == 0 and json.loads(out) == first

    code, text, _ = run_cli(capsys, *argv)
    assert code == 0
    line = next(x for x in text.splitlines() if x.startswith("random seed: "))
    seed = int(line.split()[2])
    assert f"(rerun with --seed {seed})" in line
    code, again, _ = run_cli(capsys, *argv, "--seed", seed)
    assert code == 0
    assert again.replace(f"random seed: {seed}\n", "") == text.replace(line + "\n", "")


def test_not_simulated_json_has_a_null_seed(capsys, tmp_path):
    """A worst-case run that simulates nothing reports "seed": null (no seed was used)."""
    path = tmp_path / "k5.graphml"
    write_graph(nx.complete_graph(5), path)
    code, out, _ = run_cli(capsys, path, "--F", 1, "--adversaries", "worst-case", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["simulated"] is False and d["seed"] is None


def test_worst_case_runs_draw_no_seed_and_json_notes_a_multicolor_attack(capsys, tmp_path):
    """A worst-case run uses nothing random: no drawn seed (JSON null, no seed line) unless
    --seed is given. A W-MSR worst case whose adversaries span two colors says in the JSON
    "notes", as in the text, that the run is outside the one-color threat model."""
    edges = [(0, 1), (0, 2), (0, 3), (0, 4), (0, 5), (0, 6), (1, 2), (1, 3), (1, 4), (1, 5)]
    edges += [(1, 6), (2, 4), (2, 5), (3, 5), (3, 6), (4, 5), (4, 6)]
    G = nx.Graph(edges)
    nx.set_node_attributes(G, {v: v % 2 for v in G}, "color")
    path = tmp_path / "two_colors.graphml"
    write_graph(G, path)
    argv = [path, "--F", 2, "--adversaries", "worst-case", "--algorithm", "wmsr", "--steps", 20]
    code, out, _ = run_cli(capsys, *argv, "--json")
    d = json.loads(out)
    assert code == 0 and d["simulated"] and d["worst_case"]["one_color"] is False
    assert d["seed"] is None
    assert any("outside the one-color threat model" in note for note in d["notes"])
    code, text, _ = run_cli(capsys, *argv)
    assert code == 0 and "random seed" not in text
    assert "W-MSR, F=2" in text and "outside the one-color threat model" in text
    code, out, _ = run_cli(capsys, *argv, "--seed", 7, "--json")
    assert code == 0 and json.loads(out)["seed"] == 7


@pytest.mark.parametrize("name", ["traj.json", "traj.GraphML", "traj.png", "traj.yml"])
def test_save_to_a_name_of_another_format_is_refused_before_the_run(
    capsys, graph_file, tmp_path, name
):
    """--save writes CSV, so a name whose extension says JSON, GraphML, an image or YAML
    is a one-line error naming --save, exit 2, with no file written."""
    target = tmp_path / name
    code, out, err = run_cli(
        capsys, graph_file, "--F", 1, "--adversaries", "n0", "--seed", 1, "--save", target
    )
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "--save" in err and "writes CSV" in err
    assert not target.exists()


@pytest.mark.parametrize("name", ["traj.csv", "traj.tsv", "traj.txt", "traj"])
def test_save_to_a_csv_like_name_still_writes(capsys, graph_file, tmp_path, name):
    """CSV-like names (and none at all) are still written, one row per step; a .tsv name
    gets tab-separated fields, which pandas.read_table reads back."""
    target = tmp_path / name
    code, _, _ = run_cli(
        capsys,
        graph_file,
        "--F",
        1,
        "--adversaries",
        "n0",
        "--seed",
        1,
        "--steps",
        3,
        "--save",
        target,
    )
    assert code == 0
    sep = "\t" if name.endswith(".tsv") else ","
    assert target.read_text().splitlines()[0] == sep.join(
        ["step", "n0", "n1", "n2", "n3", "n4", "n5"]
    )
    assert len(target.read_text().splitlines()) == 5
    import pandas as pd

    frame = pd.read_csv(target, sep=sep)
    assert list(frame.columns) == ["step", "n0", "n1", "n2", "n3", "n4", "n5"]
    assert frame["step"].tolist() == [0, 1, 2, 3] and frame["n3"].dtype == float


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs Linux's /dev/full")
@pytest.mark.parametrize("flag, name", [("--save", "/dev/full"), ("--plot", "full.png")])
def test_a_write_on_a_full_device_names_the_flag_and_path(capsys, graph_file, tmp_path, flag, name):
    """An OSError while writing an output (here ENOSPC from /dev/full, reached through a
    link for the figure) is one line naming the flag and the path, exit 2; not the empty
    file name of 'error:: No space left on device'."""
    if name != "/dev/full":
        (tmp_path / name).symlink_to("/dev/full")
        name = str(tmp_path / name)
    code, _, err = run_cli(capsys, graph_file, "--F", "1", "--adversaries", "n0", flag, name)
    assert code == 2
    assert err == f"rescon simulate: error: {flag} {name!r}: No space left on device\n"


def test_plot_without_matplotlib_fails_before_the_run(capsys, graph_file, tmp_path, monkeypatch):
    # the run went by and --save was written before --plot found matplotlib missing
    import sys

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    save, plot = tmp_path / "t.csv", tmp_path / "run.png"
    code, out, err = run_cli(
        capsys, graph_file, "--F", 1, "--adversaries", "n0", "--save", save, "--plot", plot
    )
    assert code == 2 and out == ""
    assert "optional dependency 'matplotlib' is missing" in err and err.count("\n") == 1
    assert not save.exists() and not plot.exists()


def test_time_limit_without_worst_case_is_refused(capsys, graph_file):
    # it bounds only the search behind worst-case: with given adversaries it was unread
    code, out, err = run_cli(
        capsys, graph_file, "--F", 1, "--adversaries", "n0", "--time-limit", 5, "--steps", 3
    )
    assert code == 2 and out == ""
    assert "--time-limit bounds the robustness search behind --adversaries worst-case" in err
    assert err.count("\n") == 1
