"""The sweep results database: one SQLite file, one row per task.

Layout (``SCHEMA_VERSION`` 2)
-----------------------------
``meta(key TEXT PRIMARY KEY, value TEXT)``
    ``format`` = ``"rescon-sweep"`` (what marks a file as ours), ``schema_version``,
    ``seed_scheme`` (:data:`SEED_SCHEME`; a resume needs the same), ``config_hash``
    (:attr:`SweepConfig.hash`), ``config`` (the normalised config as JSON),
    ``config_source``, ``rescon_version``, ``created``, ``n_tasks``.
``tasks``
    one row per finished task, ``task_key`` UNIQUE (a hash of the task's parameters and
    seed, :attr:`Task.key`): the parameters, the derived seeds, the robustness figures
    (each as ``<figure>``, ``<figure>_unbounded``, ``<figure>_lower``, ``<figure>_upper``:
    a proven figure has value = lower = upper; an unproven one, e.g. from
    ``method: heuristic`` or a time limit, has value NULL and its proven bounds; an
    unbounded one has value NULL and ``_unbounded`` 1), the simulation outcome, timings,
    and ``error`` (the exception text if the task raised; the figures or outcome are then
    NULL).

Durability: the file is in WAL mode and each finished job (the tasks of one colored graph)
is written in one transaction, so a sweep killed at any point (even SIGKILL) keeps every
row it had written and never leaves half a row. ``synchronous=NORMAL``: a killed *process* loses nothing committed; a
power cut may lose the last commits, which ``--resume`` simply recomputes.

Concurrency: a sweep holds an exclusive lock (``flock`` on a ``.<name>.lock`` file beside the
database, removed when it closes) from before it decides to create, resume or replace the
database until it closes it, so a second sweep on the same database is refused instead of
replacing the file under the first (whose rows would be lost) or computing the same tasks
twice. Readers (:func:`connect_readonly`, ``rescon plot``) take no lock.

Safety: :func:`probe` inspects a file **read-only** before anything writes to it; a file that
is not SQLite, is corrupted, or is SQLite without our ``meta`` table is refused and never
touched. A new database is built under a temporary name and renamed into place, so a
half-created database never exists under the final name.
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rescon.errors import ResconError
from rescon.robustness.results import FIGURES

__all__ = [
    "COLUMNS",
    "DETERMINISTIC_COLUMNS",
    "FORMAT",
    "SCHEMA_VERSION",
    "DatabaseError",
    "ResultsDB",
    "connect_readonly",
    "probe",
]

FORMAT = "rescon-sweep"
#: 2: adds coloring_key and the proven bounds *_lower / *_upper of every figure
SCHEMA_VERSION = 2
#: how the rows' seeds are derived (``meta.seed_scheme``; absent = the 32-bit seeds of
#: rescon before 63-bit seeds): a resume under another scheme would mix two in one sweep
SEED_SCHEME = "seedsequence-63"
_SQLITE_MAGIC = b"SQLite format 3\x00"

_FIGURES = FIGURES

#: ``(name, SQL type)`` of every column of ``tasks``, in order.
COLUMNS: tuple[tuple[str, str], ...] = (
    # parameters (the task key hashes family..algorithm)
    ("task_key", "TEXT NOT NULL UNIQUE"),
    ("graph_key", "TEXT NOT NULL"),
    ("coloring_key", "TEXT NOT NULL"),
    ("family", "TEXT NOT NULL"),
    ("n", "INTEGER NOT NULL"),
    ("params", "TEXT NOT NULL"),
    ("seed", "INTEGER NOT NULL"),
    ("colors", "INTEGER NOT NULL"),
    ("strategy", "TEXT NOT NULL"),
    ("F", "INTEGER NOT NULL"),
    ("attack", "TEXT NOT NULL"),
    ("algorithm", "TEXT NOT NULL"),
    # seeds actually used (derived from the root seed and the keys)
    ("graph_seed", "INTEGER"),
    ("coloring_seed", "INTEGER"),
    ("sim_seed", "INTEGER"),
    # the colored graph
    ("nodes", "INTEGER"),
    ("edges", "INTEGER"),
    ("measured_avg_degree", "REAL"),
    ("measured_density", "REAL"),
    ("n_colors", "INTEGER"),
    ("largest_class", "INTEGER"),
    ("coloring", "TEXT"),
    ("coloring_proven", "INTEGER"),
    # robustness figures: value NULL + *_unbounded = 1 means "holds for every value";
    # value NULL + *_unbounded = 0: not proven (time limit, heuristic), known to lie in
    # [*_lower, *_upper] (upper NULL: no finite upper bound found)
    *((f, "INTEGER") for f in _FIGURES),
    *((f"{f}_unbounded", "INTEGER") for f in _FIGURES),
    *((f"{f}_lower", "INTEGER") for f in _FIGURES),
    *((f"{f}_upper", "INTEGER") for f in _FIGURES),
    ("mono", "INTEGER"),
    ("figures_proven", "INTEGER"),
    ("robustness_method", "TEXT"),
    # simulation outcome
    ("attack_used", "TEXT"),
    ("adversaries", "TEXT"),
    ("n_adversaries", "INTEGER"),
    ("agreement", "INTEGER"),
    ("agreement_step", "INTEGER"),
    ("final_spread", "REAL"),
    ("safety_held", "INTEGER"),
    ("normal_min", "REAL"),
    ("normal_max", "REAL"),
    # bookkeeping (not deterministic)
    ("t_graph", "REAL"),
    ("t_coloring", "REAL"),
    ("t_robustness", "REAL"),
    ("t_simulation", "REAL"),
    ("t_total", "REAL"),
    ("worker", "TEXT"),
    ("finished_at", "REAL"),
    ("error", "TEXT"),
)
COLUMN_NAMES = tuple(c for c, _ in COLUMNS)
_NONDETERMINISTIC = {
    "t_graph",
    "t_coloring",
    "t_robustness",
    "t_simulation",
    "t_total",
    "worker",
    "finished_at",
}
#: Columns that must be equal between two runs of the same config (timings excluded).
DETERMINISTIC_COLUMNS = tuple(c for c in COLUMN_NAMES if c not in _NONDETERMINISTIC)


class DatabaseError(ResconError):
    """A results database that rescon refuses to use (foreign, corrupted, other config)."""


@dataclass(frozen=True)
class Probe:
    """What :func:`probe` found at a path.

    ``state`` is ``"missing"``, ``"rescon"`` or ``"old-schema"`` (a rescon database of
    another schema version, which only ``--force-new`` may replace).
    """

    state: str
    meta: Mapping[str, str]
    rows: int = 0


#: what a sweep says when the --db path holds a file that is not its database
_REFUSE_WRITE = "refusing to use or overwrite it (choose another --db)"


def connect_readonly(path: str | Path) -> sqlite3.Connection:
    """Open an existing rescon results database read-only (after :func:`probe` accepts it)."""
    p = probe(path)
    if p.state == "missing":
        raise DatabaseError(f"{path}: no such results database")
    if p.state == "old-schema":
        raise DatabaseError(_schema_message(path, p.meta))
    return _ro(Path(path))


def _schema_message(path: str | Path, meta: Mapping[str, str]) -> str:
    return (
        f"{path}: rescon results database of schema version "
        f"{meta.get('schema_version')!r} (written by rescon "
        f"{meta.get('rescon_version', '?')}); this rescon reads version {SCHEMA_VERSION}"
    )


def _ro(path: Path) -> sqlite3.Connection:
    # Without a -wal file the main file is the whole database: open it immutable, which
    # takes no lock and creates no -wal/-shm file next to a file that may not be ours. With
    # a -wal file (e.g. a sweep killed mid-run) its frames must be read: plain read-only.
    wal = Path(f"{path}-wal").exists()
    uri = f"{path.resolve().as_uri()}?{'mode=ro' if wal else 'immutable=1'}"
    return sqlite3.connect(uri, uri=True, timeout=30)


def probe(path: str | Path, *, refuse: str = "refusing to use it") -> Probe:
    """Inspect ``path`` without writing to it.

    Returns ``Probe("missing")`` when there is no file, ``Probe("rescon", meta, rows)`` for a
    rescon results database, ``Probe("old-schema", meta)`` for one of another schema
    version. ``refuse`` ends the message of a refusal (a sweep's names its ``--db`` flag).

    Raises
    ------
    DatabaseError
        The path is a directory, an empty or non-SQLite file, a corrupted SQLite file, an
        SQLite database of someone else (no rescon ``meta`` table). The file is left
        untouched.
    """
    path = Path(path)
    if not path.exists():
        return Probe("missing", {})
    if path.is_dir():
        raise DatabaseError(f"{path}: is a directory, not a results database")
    with open(path, "rb") as fh:
        head = fh.read(len(_SQLITE_MAGIC))
    if not head:
        raise DatabaseError(f"{path}: is an empty file, not a rescon results database; {refuse}")
    if head != _SQLITE_MAGIC:
        raise DatabaseError(
            f"{path}: is not an SQLite file (so not a rescon results database); {refuse}"
        )
    try:
        con = _ro(path)
    except sqlite3.Error as exc:
        raise DatabaseError(f"{path}: cannot open the SQLite file ({exc}); {refuse}") from None
    try:
        try:
            status = [r[0] for r in con.execute("PRAGMA quick_check(5)")]
            if status != ["ok"]:
                detail = " ".join(" ".join(status).split())[:160] or "no answer"
                raise DatabaseError(f"{path}: the SQLite file is corrupted ({detail}); {refuse}")
            tables = {
                r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")
            }
            if "meta" not in tables or "tasks" not in tables:
                raise DatabaseError(
                    f"{path}: is an SQLite database but not a rescon results database "
                    f"(no rescon meta table); {refuse}"
                )
            meta = dict(con.execute("SELECT key, value FROM meta").fetchall())
            if meta.get("format") != FORMAT:
                raise DatabaseError(
                    f"{path}: is an SQLite database but not a rescon results database "
                    f"(meta.format is {meta.get('format')!r}); {refuse}"
                )
            if meta.get("schema_version") != str(SCHEMA_VERSION):
                return Probe("old-schema", meta)
            rows = con.execute("SELECT COUNT(*) FROM tasks").fetchone()[0]
        except sqlite3.DatabaseError as exc:
            detail = " ".join(str(exc).split())
            raise DatabaseError(
                f"{path}: the SQLite file is corrupted ({detail}); {refuse}"
            ) from None
    finally:
        con.close()
    return Probe("rescon", meta, int(rows))


def _create(path: Path, meta: Mapping[str, str]) -> None:
    """Build a fresh database under a temporary name, then rename it to ``path``."""
    tmp = path.with_name(f".{path.name}.creating-{os.getpid()}")
    for suffix in ("", "-journal", "-wal", "-shm"):
        Path(f"{tmp}{suffix}").unlink(missing_ok=True)
    try:
        con = sqlite3.connect(tmp)
        con.execute("PRAGMA user_version")  # sqlite opens lazily: fail here, not half-way
    except sqlite3.Error as exc:
        Path(tmp).unlink(missing_ok=True)
        raise DatabaseError(f"{path}: cannot create the results database ({exc})") from None
    try:
        cols = ",\n  ".join(f"{name} {typ}" for name, typ in COLUMNS)
        with con:
            con.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
            con.execute(f"CREATE TABLE tasks (\n  {cols}\n)")
            con.execute("CREATE INDEX tasks_graph ON tasks (graph_key)")
            con.executemany("INSERT INTO meta (key, value) VALUES (?, ?)", sorted(meta.items()))
        con.execute("PRAGMA journal_mode=WAL")
    finally:
        con.close()
    # the old database (if --force-new) goes with its WAL files, or they would be replayed
    # into the new one
    for suffix in ("-wal", "-shm"):
        Path(f"{path}{suffix}").unlink(missing_ok=True)
    os.replace(tmp, path)


class ResultsDB:
    """A rescon results database opened for writing by one sweep.

    Use :meth:`open_for_sweep`; it decides between creating, resuming and refusing.
    """

    def __init__(
        self,
        path: Path,
        con: sqlite3.Connection,
        meta: Mapping[str, str],
        *,
        created: bool,
        replaced: bool,
    ) -> None:
        self.path = path
        self.con = con
        self.meta = dict(meta)
        self.created = created
        self.replaced = replaced
        self._insert = (
            f"INSERT OR IGNORE INTO tasks ({', '.join(COLUMN_NAMES)}) "
            f"VALUES ({', '.join('?' * len(COLUMN_NAMES))})"
        )
        self._lock: tuple[Path, int] | None = None

    @classmethod
    def open_for_sweep(
        cls,
        path: str | Path,
        *,
        config_hash: str,
        meta: Mapping[str, str],
        resume: bool = False,
        force_new: bool = False,
    ) -> ResultsDB:
        """Open (or create) the database of a sweep.

        * no file: create it;
        * a rescon database of the same config: refused unless ``resume`` (run the missing
          tasks) or ``force_new`` (start over);
        * a rescon database of another config: refused unless ``force_new``, which replaces
          it;
        * anything else (not SQLite, corrupted, another program's SQLite): always refused,
          the file is left byte-for-byte unchanged.

        Raises
        ------
        DatabaseError
            When refused; the message says why and which flag would change the decision.
        """
        path = Path(path)
        # a foreign file is refused before anything (the lock file) appears next to it
        probe(path, refuse=_REFUSE_WRITE)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise DatabaseError(
                f"{path}: cannot create the results database (folder {str(path.parent)!r}: "
                f"{exc.strerror or exc})"
            ) from None
        lock = _acquire_lock(path)
        try:
            db = cls._open_locked(
                path, config_hash=config_hash, meta=meta, resume=resume, force_new=force_new
            )
        except BaseException:
            _release_lock(lock)
            raise
        db._lock = lock
        return db

    @classmethod
    def _open_locked(
        cls,
        path: Path,
        *,
        config_hash: str,
        meta: Mapping[str, str],
        resume: bool,
        force_new: bool,
    ) -> ResultsDB:
        # probed again under the lock: another sweep may have created or replaced it since
        found = probe(path, refuse=_REFUSE_WRITE)
        replaced = False
        if found.state == "old-schema":
            if not force_new:
                raise DatabaseError(
                    _schema_message(path, found.meta) + "; use --force-new to replace it"
                )
            replaced = True
        elif found.state == "rescon":
            same = found.meta.get("config_hash") == config_hash
            if force_new:
                replaced = True
            elif not same:
                raise DatabaseError(
                    f"{path}: holds results of a different config "
                    f"(config hash {found.meta.get('config_hash')} from "
                    f"{found.meta.get('config_source', '?')}, this config is {config_hash}); "
                    "use --force-new to replace it, or --db to write elsewhere"
                )
            elif not resume:
                total = found.meta.get("n_tasks", "?")
                raise DatabaseError(
                    f"{path}: already holds {found.rows} of {total} tasks of this config; "
                    "use --resume to run the missing ones, or --force-new to start over"
                )
            elif found.meta.get("seed_scheme", "32-bit") != SEED_SCHEME:
                raise DatabaseError(
                    f"{path}: its rows were seeded by an earlier rescon "
                    f"({found.meta.get('seed_scheme', '32-bit')} seeds, here {SEED_SCHEME}), "
                    "so resuming would mix two seed schemes in one sweep; use --force-new "
                    "to start over (the file stays readable by rescon plot)"
                )
        created = found.state == "missing" or replaced
        if created:
            full = {
                **meta,
                "config_hash": config_hash,
                "format": FORMAT,
                "schema_version": str(SCHEMA_VERSION),
                "seed_scheme": SEED_SCHEME,
                "created": f"{time.time():.3f}",
            }
            _create(path, full)
            found = probe(path)
        try:
            con = sqlite3.connect(path, timeout=30)
            con.execute("PRAGMA journal_mode=WAL")
            con.execute("PRAGMA synchronous=NORMAL")
        except sqlite3.Error as exc:
            raise DatabaseError(f"{path}: cannot open the results database ({exc})") from None
        return cls(path, con, found.meta, created=created, replaced=replaced)

    def done_keys(self, *, include_errors: bool = True) -> set[str]:
        """Keys of the tasks already in the database."""
        sql = "SELECT task_key FROM tasks"
        if not include_errors:
            sql += " WHERE error IS NULL"
        return {r[0] for r in self.con.execute(sql)}

    def delete_errors(self) -> int:
        """Remove the rows of failed tasks (so that they run again); returns how many."""
        with self.con:
            cur = self.con.execute("DELETE FROM tasks WHERE error IS NOT NULL")
        return cur.rowcount

    def write_rows(self, rows: Iterable[Mapping[str, Any]]) -> int:
        """Insert the rows of one finished job in **one** transaction; returns rows added.

        A row whose key is already present is ignored (UNIQUE ``task_key``), so a task is
        never stored twice.
        """
        values = [tuple(_sql_value(r.get(c)) for c in COLUMN_NAMES) for r in rows]
        try:
            with self.con:
                before = self.con.total_changes
                self.con.executemany(self._insert, values)
                return self.con.total_changes - before
        except sqlite3.Error as exc:  # locked by another program for 30 s, disk full, ...
            raise DatabaseError(
                f"{self.path}: cannot write the results ({exc}); the rows written before "
                "are kept, rerun with --resume to continue"
            ) from None

    def count(self) -> int:
        """Number of rows."""
        return int(self.con.execute("SELECT COUNT(*) FROM tasks").fetchone()[0])

    def close(self) -> None:
        """Close the connection (committed rows are safe either way) and let other sweeps
        open the database."""
        try:
            self.con.close()
        finally:
            _release_lock(self._lock)
            self._lock = None

    def __enter__(self) -> ResultsDB:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _lock_path(path: Path) -> Path:
    return path.with_name(f".{path.name}.lock")


def _acquire_lock(path: Path) -> tuple[Path, int] | None:
    """Take the exclusive lock of the database ``path`` (a ``.<name>.lock`` file beside
    it), so that two sweeps never write, create or replace the same database at once:
    the second is refused. ``None`` where the platform or file system has no ``flock``."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        return None
    lock = _lock_path(path)
    for _ in range(100):
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise DatabaseError(
                f"{path}: cannot create its lock file {str(lock)!r} ({exc.strerror or exc})"
            ) from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise DatabaseError(
                f"{path}: another rescon sweep is using this database right now; wait for it "
                "to finish (then --resume), or choose another --db"
            ) from None
        except OSError:  # a file system without flock: no lock, as before
            os.close(fd)
            return None
        # the holder before us unlinks the file when it is done: a lock on that old inode
        # locks nothing, so retry on the file now at that path
        try:
            current = os.stat(lock).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            current = False
        if current:
            return lock, fd
        os.close(fd)
    raise DatabaseError(f"{path}: cannot take its lock file {str(lock)!r}")  # pragma: no cover


def _release_lock(lock: tuple[Path, int] | None) -> None:
    if lock is None:
        return
    path, fd = lock
    try:
        path.unlink(missing_ok=True)
    finally:
        os.close(fd)


def _sql_value(v: Any) -> Any:
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, dict | list | tuple):
        return json.dumps(v, sort_keys=True, default=str)
    if hasattr(v, "item") and callable(v.item):  # numpy scalars
        return v.item()
    return v
