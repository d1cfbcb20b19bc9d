"""Tests of the ``rescon`` entry point (rescon.cli.main): help, version, error handling."""

from __future__ import annotations

import subprocess
import sys

import pytest

import rescon
from rescon.cli import main as cli_main
from rescon.errors import GraphInputError

HEAVY = ("numba", "ortools", "matplotlib", "dask", "pandas", "scipy")


def test_version(capsys):
    """--version prints the package version and exits 0."""
    with pytest.raises(SystemExit) as info:
        cli_main.main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"rescon {rescon.__version__}"


def test_no_command_prints_help_and_exits_2(capsys):
    """Without a subcommand the help is printed and the exit code is 2."""
    assert cli_main.main([]) == 2
    out = capsys.readouterr().out
    assert "usage: rescon" in out and "robustness" in out


def test_robustness_is_registered():
    """The robustness subcommand is listed in the parser."""
    parser = cli_main.build_parser()
    args = parser.parse_args(["robustness", "g.graphml"])
    assert args.command == "robustness" and callable(args.run)


def test_rescon_error_becomes_one_line_exit_2(monkeypatch, capsys):
    """A ResconError raised by a subcommand is one stderr line and exit code 2."""
    import rescon.cli.robustness as mod

    def boom(args):
        raise GraphInputError("`r` must be >= 1, got 0")

    monkeypatch.setattr(mod, "run", boom)
    assert cli_main.main(["robustness", "x.graphml"]) == 2
    err = capsys.readouterr().err
    assert err == "rescon robustness: error: `r` must be >= 1, got 0\n"


def test_ctrl_c_inside_a_numba_dispatch_is_an_abort_exit_130(monkeypatch, capsys):
    """A Ctrl-C that lands while numba's dispatcher unpickles a cached kernel surfaces as
    "SystemError: CPUDispatcher(...) returned a result with an exception set" caused by
    the KeyboardInterrupt (seen with `rescon augment` on a 120-node graph): it printed a
    traceback and exited 1, the code of "target infeasible". It is an abort: exit 130."""
    import rescon.cli.augment as mod

    def interrupted_in_numba(args):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise SystemError(
                "CPUDispatcher(<function tabu_partition>) returned a result with an exception set"
            ) from exc

    monkeypatch.setattr(mod, "run", interrupted_in_numba)
    assert cli_main.main(["augment", "x.graphml", "--target", "r=2"]) == 130
    assert capsys.readouterr().err == "rescon augment: interrupted\n"

    def other_system_error(args):
        raise SystemError("a real internal error")

    monkeypatch.setattr(mod, "run", other_system_error)
    with pytest.raises(SystemError, match="a real internal error"):
        cli_main.main(["augment", "x.graphml", "--target", "r=2"])


def test_oserror_becomes_one_line_exit_2(monkeypatch, capsys):
    """An OSError (e.g. a full disk while writing) names the file, one line, exit 2."""
    import rescon.cli.robustness as mod

    def boom(args):
        raise PermissionError(13, "Permission denied", "/root/out.json")

    monkeypatch.setattr(mod, "run", boom)
    assert cli_main.main(["robustness", "x.graphml"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "/root/out.json" in err and "Permission denied" in err


def test_oserror_without_a_file_name_is_its_reason_alone(monkeypatch, capsys):
    """An OSError that names no file is printed as its reason, without the empty name of
    'error:: reason'."""
    import rescon.cli.robustness as mod

    def boom(args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(mod, "run", boom)
    assert cli_main.main(["robustness", "x.graphml"]) == 2
    assert capsys.readouterr().err == "rescon robustness: error: No space left on device\n"


def test_oserror_on_a_flag_s_file_names_the_flag(monkeypatch, capsys):
    """An OSError on the file an option gave (the same path, spelt differently) names the
    option and the path as typed; on another file, the path alone."""
    import rescon.cli.simulate as mod

    def boom(args):
        raise OSError(28, "No space left on device", "out/./traj.csv")

    monkeypatch.setattr(mod, "run", boom)
    argv = ["simulate", "g.graphml", "--F", "1", "--save", "out/traj.csv"]
    assert cli_main.main(argv) == 2
    err = capsys.readouterr().err
    assert err == "rescon simulate: error: --save 'out/traj.csv': No space left on device\n"
    assert cli_main.main([*argv[:-1], "other.csv"]) == 2
    err = capsys.readouterr().err
    assert err == "rescon simulate: error: 'out/./traj.csv': No space left on device\n"


def test_cli_import_stays_light():
    """Building the parser (every subcommand registered) imports no heavy dependency, so
    that ``rescon ... --help`` and short commands start fast."""
    code = (
        "import sys; from rescon.cli.main import build_parser; build_parser(); "
        f"print(','.join(m for m in {HEAVY!r} if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == ""


def test_python_dash_m_help():
    """``python -m rescon --help`` runs as a real process and exits 0."""
    proc = subprocess.run(
        [sys.executable, "-m", "rescon", "--help"], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 0 and "robustness" in proc.stdout


def test_an_output_that_is_an_input_or_another_output_is_refused(tmp_path, capsys):
    """--save/--plot/--out naming the input graph (also through a symlink) or each other are
    refused before any work, and the input survives."""
    import networkx as nx

    g = tmp_path / "in.graphml"
    nx.write_graphml(nx.complete_graph(5), g)
    before = g.read_bytes()
    link = tmp_path / "link.graphml"
    link.symlink_to(g)
    runs = [
        (["simulate", str(g), "--F", "1", "--adversaries", "1", "--save", str(g)], "input FILE"),
        (["simulate", str(link), "--F", "1", "--adversaries", "1", "--save", str(g)], "input"),
        (
            ["simulate", str(g), "--F", "1", "--adversaries", "1"]
            + ["--save", str(tmp_path / "x.png"), "--plot", str(tmp_path / "x.png")],
            "output --save",
        ),
        (["design", str(g), "--colors", "2", "--target", "F_total=1", "--out", str(g)], "FILE"),
        (["augment", str(g), "--target", "r=2", "--out", str(link)], "FILE"),
    ]
    for argv, needle in runs:
        assert cli_main.main(argv) == 2
        err = capsys.readouterr().err
        assert "same file" in err and needle in err and len(err.strip().splitlines()) == 1
    assert g.read_bytes() == before


def test_argparse_errors_are_one_line_naming_the_command(capsys):
    """A missing required flag or an invalid choice is one stderr line naming the command,
    exit 2, like rescon's own input errors."""
    for argv, needle in (
        (["simulate", "g.graphml"], "required: --F"),
        (["robustness", "g.graphml", "--method", "foo"], "invalid choice: 'foo'"),
        (
            ["simulate", "g.graphml", "--F", "1", "--bogus"],
            "arguments: --bogus (see rescon simulate",
        ),
    ):
        with pytest.raises(SystemExit) as exc:
            cli_main.main(argv)
        err = capsys.readouterr().err
        assert exc.value.code == 2 and len(err.strip().splitlines()) == 1
        assert err.startswith(f"rescon {argv[0]}: error: ") and needle in err


def test_method_help_states_the_auto_switch_points(capsys):
    """The --method help of robustness, design and augment names the sizes at which
    "auto" switches, and they are the code's constants."""
    from rescon.design.augment import EXACT_AUGMENT_MAX_NODES
    from rescon.design.coloring import EXACT_DESIGN_MAX_NODES
    from rescon.robustness.api import AUTO_EXACT_MAX_NODES

    for cmd, n in (
        ("robustness", AUTO_EXACT_MAX_NODES),
        ("design", EXACT_DESIGN_MAX_NODES),
        ("augment", EXACT_AUGMENT_MAX_NODES),
    ):
        with pytest.raises(SystemExit):
            cli_main.main([cmd, "--help"])
        out = " ".join(capsys.readouterr().out.split())
        assert f"auto = exact up to {n} nodes" in out or f"search up to {n} nodes" in out


def test_paths_that_are_directories_or_under_a_file_say_so(tmp_path, capsys):
    """A directory given as the graph, an output under a plain file, a reproduce --out that
    is a file, a --fixed directory and a repeated --capacity color get messages that say
    what is wrong with them."""
    import networkx as nx

    g = tmp_path / "in.graphml"
    nx.write_graphml(nx.complete_graph(4), g)
    plain = tmp_path / "old.csv"
    plain.write_text("x\n")
    design = ["design", str(g), "--colors", "3", "--target", "F_total=1"]
    runs = [
        (["robustness", str(tmp_path)], "is a directory, not a file"),
        (
            ["simulate", str(g), "--F", "1", "--adversaries", "1", "--save", f"{plain}/x.csv"],
            "is not a directory",
        ),
        (["reproduce", "--quick", "--out", str(plain)], "is a file"),
        ([*design, "--fixed", str(tmp_path)], "--fixed: colors file"),
        ([*design, "--capacity", "a=4,a=4,c=4"], "color 'a' is given twice"),
    ]
    for argv, needle in runs:
        assert cli_main.main(argv) == 2
        err = capsys.readouterr().err
        assert needle in err and len(err.strip().splitlines()) == 1, err


def test_a_file_named_dash_is_an_ordinary_path(tmp_path, capsys, monkeypatch):
    """rescon reads and writes '-' as a file name, so '--out -' next to the input '-' is
    the same file and refused."""
    import networkx as nx

    monkeypatch.chdir(tmp_path)
    nx.write_graphml(nx.path_graph(4), tmp_path / "-")
    before = (tmp_path / "-").read_bytes()
    argv = ["augment", "-", "--format", "graphml", "--target", "r=2", "--out", "-"]
    assert cli_main.main(argv) == 2
    assert "same file" in capsys.readouterr().err and (tmp_path / "-").read_bytes() == before


def test_reproduce_help_lists_every_only_key(capsys):
    """``rescon reproduce --help`` names every key --only accepts, not just an example."""
    from rescon.experiments.reproduce import CLAIM_KEYS

    with pytest.raises(SystemExit):
        cli_main.main(["reproduce", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    for key in CLAIM_KEYS:
        assert key in help_text.split("--only KEY", 1)[1]
    assert "thm1a-sufficiency, thm1a-necessity" in help_text


@pytest.mark.parametrize(
    ("cmd", "needles"),
    [
        ("robustness", ["default: no limit"]),
        ("design", ["default: no limit for the exact search", "60 s for the local search"]),
        ("augment", ["default: no limit for the exact search", "60 s for greedy"]),
    ],
)
def test_time_limit_help_states_the_default(cmd, needles, capsys):
    """--help says what happens without --time-limit, not only what inf means."""
    with pytest.raises(SystemExit):
        cli_main.main([cmd, "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    entry = help_text.split("--time-limit SEC", 1)[1]
    for needle in needles:
        assert needle in entry


def test_a_value_starting_with_a_dash_gets_a_hint(capsys, tmp_path):
    """argparse reads `--capacity -1,4,4` as a flag and says only 'expected one argument';
    the error now says how to pass such a value, and only when one was passed."""
    g = tmp_path / "g.txt"
    g.write_text("0 1\n1 2\n2 0\n")
    base = ["design", str(g), "--colors", "3", "--target", "r=1"]
    with pytest.raises(SystemExit) as exc:
        cli_main.main([*base, "--capacity", "-1,4,4"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "expected one argument (a value starting with '-' is written --capacity=VALUE)" in err
    with pytest.raises(SystemExit):
        cli_main.main([*base, "--capacity"])
    assert "written" not in capsys.readouterr().err
    assert cli_main.main([*base, "--capacity=-1,4,4"]) == 2
    assert "capacity of color 0 must be an integer >= 0, got -1" in capsys.readouterr().err
