"""The results database: refusing foreign and corrupted files, config checks, resume."""

from __future__ import annotations

import hashlib
import sqlite3
import textwrap
from pathlib import Path

import pytest

from rescon.experiments import views
from rescon.experiments.config import parse_config
from rescon.experiments.db import (
    DETERMINISTIC_COLUMNS,
    SCHEMA_VERSION,
    DatabaseError,
    ResultsDB,
    probe,
)
from rescon.experiments.sweep import run_sweep

CONFIG = textwrap.dedent("""\
    seed: 11
    seeds: 3
    graphs:
      - family: k_circulant
        n: 8
        k: [2, 3]
    colors: [1, 2]
    strategies: [random]
    F: [1, 2]
    attacks: [worst_case]
    algorithms: [wmsr, rcpc]
    simulation: {steps: 100}
    """)


def _run(path: Path, text: str = CONFIG, **kw):
    return run_sweep(
        parse_config(text, source="c.yaml"),
        path,
        workers=0,
        progress=False,
        log=lambda m: None,
        **kw,
    )


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _edit(path: Path, *statements: str) -> None:
    """Run SQL on a results database behind rescon's back, folded into the main file (so
    that _digest sees the edit and a refusal that leaves the file untouched is checked)."""
    con = sqlite3.connect(path)
    with con:
        for sql in statements:
            con.execute(sql)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()


def _foreign_sqlite(path: Path) -> None:
    con = sqlite3.connect(path)
    con.execute("CREATE TABLE invoices (id INTEGER, total REAL)")
    con.execute("INSERT INTO invoices VALUES (1, 9.5)")
    con.commit()
    con.close()


def _corrupted_rescon(path: Path) -> None:
    _run(path)
    con = sqlite3.connect(path)  # fold the WAL into the main file, then garble it
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()
    data = bytearray(path.read_bytes())
    for i in range(4096 + 100, len(data), 97):
        data[i] = 0xA5
    path.write_bytes(bytes(data))
    for suffix in ("-wal", "-shm"):
        Path(f"{path}{suffix}").unlink(missing_ok=True)


FOREIGN = {
    "text file": lambda p: p.write_text("id,total\n1,9.5\n"),
    "empty file": lambda p: p.write_bytes(b""),
    "other program's SQLite": _foreign_sqlite,
    "corrupted rescon database": _corrupted_rescon,
    "truncated SQLite header": lambda p: p.write_bytes(b"SQLite format 3\x00" + b"\x00" * 40),
}


@pytest.mark.parametrize("kind", list(FOREIGN))
@pytest.mark.parametrize("flags", [{}, {"force_new": True}, {"resume": True}])
def test_foreign_or_corrupted_files_are_refused_and_untouched(tmp_path, kind, flags):
    """A file that is not a healthy rescon database is refused with a clear message, even
    with --force-new or --resume, and stays byte-for-byte the same (no WAL files either)."""
    path = tmp_path / "results.sqlite"
    FOREIGN[kind](path)
    before = _digest(path)
    listing = sorted(p.name for p in tmp_path.iterdir())
    with pytest.raises(DatabaseError) as err:
        _run(path, **flags)
    msg = str(err.value)
    assert str(path) in msg and "refusing" in msg
    assert "\n" not in msg
    assert _digest(path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == listing


def test_views_refuse_foreign_files_too(tmp_path):
    """load_results refuses a foreign SQLite file instead of reading garbage from it."""
    path = tmp_path / "other.sqlite"
    _foreign_sqlite(path)
    before = _digest(path)
    with pytest.raises(DatabaseError, match="not a rescon results database"):
        views.load_results(path)
    assert _digest(path) == before


def test_other_config_is_refused_unless_force_new(tmp_path):
    """A database of another config is refused (naming both hashes); --force-new replaces
    it with a fresh database of the new config."""
    path = tmp_path / "r.sqlite"
    _run(path)
    other = CONFIG.replace("steps: 100", "steps: 101")
    before = _digest(path)
    with pytest.raises(DatabaseError, match="different config.*--force-new"):
        _run(path, other, resume=True)
    assert _digest(path) == before
    summary = _run(path, other, force_new=True)
    assert summary.replaced and summary.ran == summary.total
    assert probe(path).meta["config_hash"] == parse_config(other).hash


def test_same_config_needs_resume(tmp_path, task_rows):
    """Re-running into a finished database without --resume is refused; with --resume
    nothing runs again and no row is duplicated."""
    path = tmp_path / "r.sqlite"
    first = _run(path)
    with pytest.raises(DatabaseError, match="--resume"):
        _run(path)
    again = _run(path, resume=True)
    assert again.ran == 0 and again.already_done == first.total
    assert len(task_rows(path)) == first.total


def test_resume_of_rows_seeded_by_the_32_bit_scheme_is_refused(tmp_path, task_rows):
    """A database from before 63-bit seeds (no meta seed_scheme): resuming would mix two
    seed schemes in one sweep, so it is refused; it stays readable, --force-new restarts."""
    path = tmp_path / "r.sqlite"
    first = _run(path)
    _edit(
        path, "DELETE FROM meta WHERE key = 'seed_scheme'", "DELETE FROM tasks WHERE rowid % 2 = 0"
    )
    before = _digest(path)
    with pytest.raises(DatabaseError, match="earlier rescon.*mix two seed schemes.*--force-new"):
        _run(path, resume=True)
    assert _digest(path) == before
    assert len(views.load_results(path)) == len(task_rows(path))
    assert _run(path, force_new=True).ran == first.total


def test_resume_runs_only_missing_tasks_with_the_same_values(tmp_path, task_rows):
    """Deleting rows and resuming recomputes exactly those rows, with the same values."""
    path = tmp_path / "r.sqlite"
    full = _run(path)
    reference = task_rows(path)
    con = sqlite3.connect(path)
    with con:
        con.execute("DELETE FROM tasks WHERE rowid % 3 = 0")
    left = con.execute("SELECT COUNT(*) FROM tasks").fetchone()[0]
    con.close()
    summary = _run(path, resume=True)
    assert summary.ran == full.total - left
    assert task_rows(path) == reference


def test_write_rows_never_duplicates_a_task(tmp_path, task_rows):
    """Writing the same task twice keeps one row (UNIQUE task key)."""
    path = tmp_path / "r.sqlite"
    _run(path)
    cfg = parse_config(CONFIG)
    meta = {"n_tasks": "0"}
    with ResultsDB.open_for_sweep(path, config_hash=cfg.hash, meta=meta, resume=True) as db:
        row = dict(zip(DETERMINISTIC_COLUMNS, task_rows(path)[0], strict=True))
        n = db.count()
        assert db.write_rows([row, row]) == 0
        assert db.count() == n


def test_new_database_is_complete_before_it_appears(tmp_path):
    """A created database carries the format, schema version, config hash and task count,
    and no temporary file is left behind."""
    path = tmp_path / "r.sqlite"
    _run(path)
    meta = probe(path).meta
    cfg = parse_config(CONFIG)
    assert meta["format"] == "rescon-sweep" and meta["schema_version"] == str(SCHEMA_VERSION)
    assert meta["config_hash"] == cfg.hash and meta["n_tasks"] == str(len(cfg.tasks()))
    assert not [p for p in tmp_path.iterdir() if "creating" in p.name]


def test_other_schema_version_needs_force_new(tmp_path):
    """A rescon database of another schema version is refused (naming both versions) and
    untouched; --force-new may replace it, since it is ours."""
    path = tmp_path / "r.sqlite"
    _run(path)
    _edit(path, "UPDATE meta SET value = '99' WHERE key = 'schema_version'")
    before = _digest(path)
    with pytest.raises(DatabaseError, match=f"schema version '99'.*reads version {SCHEMA_VERSION}"):
        _run(path, resume=True)
    with pytest.raises(DatabaseError, match="schema version '99'"):
        views.load_results(path)
    assert _digest(path) == before
    assert _run(path, force_new=True).replaced
    assert probe(path).meta["schema_version"] == str(SCHEMA_VERSION)


@pytest.mark.parametrize(
    "params,must",
    [
        ("{not json", "is not JSON"),
        ("[1, 2]", "is not a JSON object"),
        ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
    ],
)
def test_a_hand_edited_params_cell_is_a_one_line_error(tmp_path, params, must):
    """load_results on a database whose params column was edited into bad JSON, a
    non-object or deeply nested lists: a one-line error naming the database and the task,
    not a traceback."""
    from rescon.errors import GraphInputError

    path = tmp_path / "r.sqlite"
    _run(path)
    con = sqlite3.connect(path)
    with con:
        key = con.execute("SELECT task_key FROM tasks ORDER BY rowid LIMIT 1").fetchone()[0]
        con.execute("UPDATE tasks SET params = ? WHERE task_key = ?", (params, key))
    con.close()
    with pytest.raises(GraphInputError) as info:
        views.load_results(path)
    assert must in str(info.value) and f"task {key}" in str(info.value)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize(
    "sql,must",
    [
        ("UPDATE tasks SET colored_F_total = 'abc' WHERE task_key = ?", "colored_F_total"),
        ("UPDATE tasks SET agreement = 7 WHERE task_key = ?", "agreement holds 7"),
        ("UPDATE tasks SET mono = 'maybe' WHERE task_key = ?", "mono holds 'maybe'"),
        ("ALTER TABLE tasks DROP COLUMN largest_class", "no column 'largest_class'"),
    ],
)
@pytest.mark.parametrize("errors", [False, True])
def test_a_hand_edited_tasks_table_is_a_one_line_error(tmp_path, sql, must, errors):
    """load_results (rescon plot, rescon plot --errors) on a database whose tasks table
    lost a column or holds text / a 7 where a number or yes/no belongs was a pandas
    traceback (KeyError, ValueError, TypeError); now a one-line DatabaseError naming the
    database, the column and, for a bad value, the task."""
    path = tmp_path / "r.sqlite"
    _run(path)
    con = sqlite3.connect(path)
    with con:
        key = con.execute("SELECT task_key FROM tasks ORDER BY rowid LIMIT 1").fetchone()[0]
        con.execute(sql, (key,) if "?" in sql else ())
    con.close()
    with pytest.raises(DatabaseError) as info:
        views.load_results(path, errors=errors)
    text = str(info.value)
    assert must in text and str(path) in text and "\n" not in text
    assert "DROP" in sql or f"task {key}" in text


def test_a_second_sweep_on_an_open_database_is_refused(tmp_path, task_rows):
    """While one sweep holds a database open (created or resumed), a second sweep on the
    same path, of the same or another config and with any flag, is refused and changes
    nothing: it can neither replace the file under the first (whose rows would then go to
    an unlinked file) nor compute the same tasks twice. Once the first closes, the
    database is free again and no lock file is left."""
    path = tmp_path / "r.sqlite"
    cfg = parse_config(CONFIG)
    other = CONFIG.replace("steps: 100", "steps: 101")
    meta = {"n_tasks": str(len(cfg.tasks()))}
    with ResultsDB.open_for_sweep(path, config_hash=cfg.hash, meta=meta):
        for text, kw in ((CONFIG, {}), (CONFIG, {"resume": True}), (other, {"force_new": True})):
            with pytest.raises(DatabaseError, match="another rescon sweep is using"):
                _run(path, text, **kw)
    assert task_rows(path) == []
    assert _run(path, resume=True).ran == len(cfg.tasks())
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.endswith(".lock")) == []


def test_a_database_locked_by_another_program_is_a_one_line_error(tmp_path, task_rows):
    """A write the SQLite file refuses (here: locked by another program past the busy
    timeout) is a DatabaseError naming the database and --resume, not a traceback."""
    path = tmp_path / "r.sqlite"
    _run(path)
    cfg = parse_config(CONFIG)
    with ResultsDB.open_for_sweep(path, config_hash=cfg.hash, meta={}, resume=True) as db:
        db.con.close()
        db.con = sqlite3.connect(path, timeout=0.05)
        row = dict(zip(DETERMINISTIC_COLUMNS, task_rows(path)[0], strict=True))
        row["task_key"] = "a new task"
        blocker = sqlite3.connect(path, isolation_level=None)
        blocker.execute("BEGIN EXCLUSIVE")
        try:
            with pytest.raises(DatabaseError, match="cannot write the results.*locked.*--resume"):
                db.write_rows([row])
        finally:
            blocker.execute("ROLLBACK")
            blocker.close()
