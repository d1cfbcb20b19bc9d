"""Sweeps: the config hash covers every section, resume and --retry-errors count and rerun
exactly what they should, a killed or corrupted database is never trusted, config values
that would plan nothing sensible are refused, and the stored figures are the measured ones."""

from __future__ import annotations

import sqlite3
import textwrap

import pytest

from rescon.cli.main import main
from rescon.experiments import views
from rescon.experiments.config import parse_config
from rescon.experiments.db import DatabaseError
from rescon.experiments.sweep import run_sweep

# C_7(1) (a cycle: W-MSR's worst case blocks it, agreement 0) and C_7(1,2,3) = K7, which has
# no proper 2-coloring (error rows); one color works on both.
MIXED = textwrap.dedent("""\
    seed: 5
    seeds: 1
    graphs:
      - family: k_circulant
        n: 7
        k: [1, 3]
    colors: [1, 2]
    strategies: [proper]
    F: [1]
    attacks: [worst_case]
    algorithms: [wmsr]
    simulation: {steps: 60}
    """)


def _run(path, text=MIXED, **kw):
    return run_sweep(
        parse_config(text, source="m.yaml"),
        path,
        workers=0,
        progress=False,
        log=lambda m: None,
        **kw,
    )


def _rows(path):
    con = sqlite3.connect(path)
    try:
        return {
            k: (f, e, a)
            for k, f, e, a in con.execute(
                "SELECT task_key, finished_at, error, agreement FROM tasks"
            )
        }
    finally:
        con.close()


def test_every_settings_section_is_part_of_the_config_hash():
    """Configs that differ in any setting (robustness, simulation, design) compute other
    rows, so their hashes differ: a database of one is never resumed with the other."""
    base = parse_config(MIXED)
    variants = [
        MIXED + "robustness: {method: exact}\n",
        MIXED.replace("simulation: {steps: 60}", "simulation: {steps: 60, tol: 1.0e-3}"),
        MIXED + "design: {target: 'F_total=2'}\n",
        MIXED + "design: {method: heuristic}\n",
    ]
    hashes = {base.hash} | {parse_config(v).hash for v in variants}
    assert len(hashes) == 1 + len(variants)


def test_resume_with_another_design_target_is_refused(tmp_path):
    """A database of one design target is not resumed under another (mixed rows)."""
    path = tmp_path / "r.sqlite"
    _run(path)
    with pytest.raises(DatabaseError, match="different config"):
        _run(path, text=MIXED + "design: {target: 'F_total=2'}\n", resume=True)


def test_resume_counts_error_rows_as_done_and_still_reports_them(tmp_path, capsys):
    """--resume does not run again tasks whose row holds an error (only --retry-errors
    does), and the summary and exit code still report the errors the database holds."""
    path = tmp_path / "r.sqlite"
    first = _run(path)
    assert first.errors > 0 and first.ran == first.total
    before = _rows(path)
    again = _run(path, resume=True)
    assert again.ran == 0 and again.already_done == again.total
    assert again.errors == first.errors
    assert _rows(path) == before
    # the command line: exit 1 while the database holds error rows
    cfg = tmp_path / "m.yaml"
    cfg.write_text(MIXED)
    db = tmp_path / "cli.sqlite"
    assert main(["sweep", str(cfg), "--db", str(db), "--workers", "0", "--no-progress"]) == 1
    assert (
        main(["sweep", str(cfg), "--db", str(db), "--workers", "0", "--no-progress", "--resume"])
        == 1
    )
    capsys.readouterr()


def test_retry_errors_reruns_only_the_failed_tasks(tmp_path):
    """--retry-errors runs again exactly the error rows; successful rows (including runs
    that did not reach agreement) are kept as they were."""
    path = tmp_path / "r.sqlite"
    first = _run(path)
    before = _rows(path)
    assert any(a == 0 for _, e, a in before.values() if e is None)  # a blocked W-MSR run
    n_err = sum(e is not None for _, e, _ in before.values())
    again = _run(path, resume=True, retry_errors=True)
    assert again.ran == n_err == first.errors
    after = _rows(path)
    assert set(after) == set(before)
    for k, (f, e, a) in before.items():
        if e is None:
            assert after[k] == (f, e, a)


def test_force_new_after_a_killed_sweep_ignores_the_old_wal(tmp_path):
    """A sweep killed mid-run leaves r.sqlite-wal (committed frames not yet checkpointed).
    --force-new must start from an empty database: the old WAL is not replayed into it."""
    import shutil

    path = tmp_path / "r.sqlite"
    _run(path)
    n_old = len(_rows(path))
    assert n_old > 0
    # recreate the state of a killed writer: a -wal file holding frames of the old database
    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_autocheckpoint=0")
    with con:
        con.execute("UPDATE tasks SET finished_at = finished_at + 1")
    wal = tmp_path / "r.sqlite-wal"
    shutil.copy(wal, tmp_path / "saved-wal")
    con.close()
    shutil.copy(tmp_path / "saved-wal", wal)
    other = MIXED.replace("seed: 5", "seed: 6")
    summary = _run(path, text=other, force_new=True)
    assert summary.replaced
    cfg = parse_config(other)
    con = sqlite3.connect(path)
    try:
        assert con.execute("PRAGMA quick_check").fetchone()[0] == "ok"
        meta = dict(con.execute("SELECT key, value FROM meta"))
        assert meta["config_hash"] == cfg.hash
        keys = {r[0] for r in con.execute("SELECT task_key FROM tasks")}
    finally:
        con.close()
    assert keys == {t.key for t in cfg.tasks()}
    df = views.load_results(path, errors=True)
    assert len(df) == len(cfg.tasks())


@pytest.mark.parametrize(
    ("old", "new", "needle"),
    [
        ("F: [1]", "F: [1, 1]", "repeated values"),
        ("colors: [1, 2]", "colors: [2, 2]", "repeated values"),
        ("algorithms: [wmsr]", "algorithms: [wmsr, wmsr]", "repeated values"),
        ("k: [1, 3]", "k: [3, 3]", "repeated values"),
        # two spellings of one attack: the same runs under other seeds, two lines per view
        (
            "attacks: [worst_case]",
            'attacks: ["constant:value=1000", worst_case, "constant:value=1e3"]',
            r"attacks\[2\]: 'constant:value=1e3' is the attack 'constant:value=1000' again",
        ),
        ("attacks: [worst_case]", 'attacks: ["ramp", "ramp:rate=1"]', "is the attack 'ramp'"),
    ],
)
def test_repeated_axis_values_are_refused(old, new, needle):
    """A value repeated on an axis would plan the same task twice (counted twice in the
    totals, computed twice); the config is refused instead."""
    with pytest.raises(Exception, match=needle):
        parse_config(MIXED.replace(old, new))


@pytest.mark.parametrize(
    "extra",
    [
        "robustness: {time_limit: 0}\n",
        "design: {time_limit: 0}\n",
    ],
)
def test_zero_time_limits_are_refused(extra):
    """A time limit must be > 0 seconds (0 would leave every figure undecided)."""
    with pytest.raises(Exception, match="must be > 0"):
        parse_config(MIXED + extra)


def test_negative_tolerance_is_refused_and_zero_is_exact_agreement():
    """simulation.tol must be >= 0, as for simulate() and `rescon simulate --tol` (it was
    > 0 here alone): agreement is spread <= tol, so 0 asks for exact agreement."""
    with pytest.raises(Exception, match="must be >= 0"):
        parse_config(MIXED.replace("simulation: {steps: 60}", "simulation: {steps: 60, tol: -1}"))
    cfg = parse_config(MIXED.replace("simulation: {steps: 60}", "simulation: {steps: 60, tol: 0}"))
    assert cfg.simulation["tol"] == 0.0


@pytest.mark.parametrize("p", [1.5, -0.1])
def test_probability_outside_0_1_is_refused(p):
    """erdos_renyi's p is a probability."""
    text = MIXED.replace("family: k_circulant", "family: erdos_renyi").replace(
        "k: [1, 3]", f"p: [{p}]"
    )
    with pytest.raises(Exception, match="probability"):
        parse_config(text)


def test_measured_degree_and_density_columns():
    """measured_avg_degree is 2m/n for an undirected graph (m/n directed) and
    measured_density m / (n(n-1)/2) (m / (n(n-1)) directed): C_8(1,2) is 4-regular."""
    import networkx as nx

    from rescon.experiments.tasks import graph_columns

    und = as_network_(nx.circulant_graph(8, [1, 2]))
    cols = graph_columns(und)
    assert cols["edges"] == 16
    assert cols["measured_avg_degree"] == pytest.approx(4.0)
    assert cols["measured_density"] == pytest.approx(16 / 28)
    di = as_network_(nx.DiGraph([(0, 1), (1, 2), (2, 0)]))
    cols = graph_columns(di)
    assert cols["measured_avg_degree"] == pytest.approx(1.0)
    assert cols["measured_density"] == pytest.approx(3 / 6)


def as_network_(g):
    from rescon.network import as_network

    return as_network(g)


def test_figures_proven_is_false_when_a_figure_is_only_bounded():
    """figures_proven says whether every stored figure is proven: with the heuristic
    method some figure is only bounded (value NULL) and the flag must be false; with the
    exact engine it is true."""
    import networkx as nx

    from rescon.experiments.tasks import figures

    g = nx.circulant_graph(10, [1, 2])
    nx.set_node_attributes(g, {v: v % 3 for v in g}, "color")
    net = as_network_(g)
    heur = figures(net, {"method": "heuristic"})
    unproven = [
        f
        for f in ("classic_r", "classic_F_total", "colored_F_total")
        if heur[f] is None and not heur[f"{f}_unbounded"]
    ]
    assert unproven, heur
    assert heur["figures_proven"] is False
    exact = figures(net, {"method": "exact"})
    assert exact["figures_proven"] is True


def test_non_certificate_attacks_use_F_adversaries_when_a_color_class_allows():
    """F adversaries of one color class are drawn among the classes with at least F
    nodes: never fewer than F when such a class exists."""
    import networkx as nx
    import numpy as np

    from rescon.experiments.tasks import _one_color_adversaries

    g = nx.complete_graph(7)
    nx.set_node_attributes(g, {v: ("big" if v < 5 else f"tiny{v}") for v in g}, "color")
    net = as_network_(g)
    for seed in range(30):
        adv = _one_color_adversaries(net, 3, np.random.default_rng(seed))
        assert len(adv) == 3 and {net.color_of(a) for a in adv} == {"big"}


def test_F_at_least_n_on_one_color_leaves_a_normal_node(tmp_path):
    """One color and F >= n: every node was an adversary and each task an error row
    ("nothing to simulate"), where run_trials keeps one normal node; the sweep now does
    too."""
    text = textwrap.dedent("""\
        seeds: 1
        graphs:
          - family: k_circulant
            n: 4
            k: 1
        colors: [1]
        F: [4]
        attacks: ["constant:value=1000"]
        algorithms: [rcpc]
        simulation: {steps: 20}
        """)
    path = tmp_path / "f.sqlite"
    _run(path, text)
    con = sqlite3.connect(path)
    try:
        rows = con.execute("SELECT error, n_adversaries FROM tasks").fetchall()
    finally:
        con.close()
    assert rows == [(None, 3)]


def _varint(b, i):
    v = 0
    for k in range(9):
        c = b[i + k]
        if k == 8:
            return (v << 8) | c, i + 9
        v = (v << 7) | (c & 0x7F)
        if not c & 0x80:
            return v, i + k + 1
    raise AssertionError


def _garble_one_task_record(path):
    """Give one row of ``tasks`` a reserved serial type (a malformed record): the meta table
    and COUNT(*) still read fine, only an integrity check (or reading that row) sees it."""
    from pathlib import Path

    con = sqlite3.connect(path)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    root = con.execute("SELECT rootpage FROM sqlite_master WHERE name='tasks'").fetchone()[0]
    con.close()
    for suffix in ("-wal", "-shm"):
        Path(f"{path}{suffix}").unlink(missing_ok=True)
    data = bytearray(Path(path).read_bytes())
    ps = int.from_bytes(data[16:18], "big")
    ps = 65536 if ps == 1 else ps

    def leaves(pg):
        off = 100 if pg == 1 else 0
        base = (pg - 1) * ps
        kind = data[base + off]
        n = int.from_bytes(data[base + off + 3 : base + off + 5], "big")
        if kind == 0x0D:
            return [pg]
        assert kind == 0x05
        out = []
        for c in range(n):
            at = base + off + 12 + 2 * c
            cp = int.from_bytes(data[at : at + 2], "big")
            out += leaves(int.from_bytes(data[base + cp : base + cp + 4], "big"))
        return out + leaves(int.from_bytes(data[base + off + 8 : base + off + 12], "big"))

    pg = leaves(root)[0]
    off = 100 if pg == 1 else 0
    base = (pg - 1) * ps
    cp = int.from_bytes(data[base + off + 8 : base + off + 10], "big")
    i = base + cp
    _, i = _varint(data, i)  # payload size
    _, i = _varint(data, i)  # rowid
    _, j = _varint(data, i)  # record header size
    data[j] = 10  # reserved serial type
    Path(path).write_bytes(bytes(data))
    con = sqlite3.connect(path)
    try:
        assert con.execute("PRAGMA quick_check").fetchone()[0] != "ok"
        assert con.execute("SELECT COUNT(*) FROM tasks").fetchone()[0] > 0
    finally:
        con.close()


def test_a_subtly_corrupted_database_is_refused_and_untouched(tmp_path):
    """A results database with one malformed row (its meta table intact) is refused as
    corrupted by probe, resume, force-new and the views, and left byte-for-byte as it was."""
    import hashlib
    from pathlib import Path

    from rescon.experiments.db import probe

    path = tmp_path / "r.sqlite"
    _run(path)
    _garble_one_task_record(path)
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()
    with pytest.raises(DatabaseError, match="corrupted"):
        probe(path)
    for kw in ({"resume": True}, {"force_new": True}):
        with pytest.raises(DatabaseError, match="corrupted"):
            _run(path, **kw)
    with pytest.raises(DatabaseError, match="corrupted"):
        views.load_results(path)
    assert hashlib.sha256(Path(path).read_bytes()).hexdigest() == digest
