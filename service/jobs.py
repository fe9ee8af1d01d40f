"""The job store: SQLite under the data directory, so that a restart loses nothing.

A job's id is random (``secrets``, 256 bits: unguessable); its dedupe *key* is
:meth:`service.tasks.WorkerTask.key`, the sha256 of the canonical request (exact number
texts), the parameters and the solver's versions.  So the same query is one job, and a
repeated query is answered from the store.  Submitting a job returns a *token*, stored
only as its sha256; cancelling needs it.  States::

    queued ──> running ──> done        (result; a proof that ran out of wall clock is
       │          │                     done with verdict unknown, and is retryable)
       │          ├──────> failed      (error: invalid input, a crash, a solver failure)
       └──────────┴──────> cancelled   (DELETE, with the token)

A job left ``running`` by a server that died is queued again by :meth:`JobStore.recover`
at the next start, or failed once it has been started ``max_attempts`` times (a graceful
stop gives the attempt back).  The store takes an exclusive lock on its directory: one
server per data directory.

Bounded: at most ``max_client_jobs`` queued or running jobs per client (429 beyond), a
database of at most ``max_bytes`` (507 beyond; synchronous answers are then not stored),
and ended jobs expire ``retention_s`` after they end (:meth:`JobStore.expire`).

Results are stored compact and zlib-compressed (:func:`pack_result`); ``GET
/v1/jobs/{id}/result`` serves their bytes by range or by page (:meth:`result_json`).

Never silently replaced: :meth:`JobStore.open` runs ``PRAGMA quick_check`` and refuses a
corrupt file, and a marker file (``store.json``) written once the store holds data makes
a missing or empty database at the next start an error (:class:`StoreCorrupt`), not a
fresh empty store.  :meth:`JobStore.check` is ``/healthz?deep=1``'s check.

The methods block (briefly); async code calls them through ``asyncio.to_thread``.
"""

from __future__ import annotations

import dataclasses
import fcntl
import hashlib
import hmac
import json
import os
import secrets
import sqlite3
import threading
import time
import zlib
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from service.tasks import WorkerTask

__all__ = ["STATUSES", "JobRecord", "JobStore", "StoreCorrupt", "StoreLocked"]

STATUSES = ("queued", "running", "done", "failed", "cancelled")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    id        TEXT PRIMARY KEY,
    kind      TEXT NOT NULL,
    task      TEXT NOT NULL,
    status    TEXT NOT NULL,
    result    TEXT,
    error     TEXT,
    smtlib    TEXT,
    retryable INTEGER NOT NULL DEFAULT 0,
    attempts  INTEGER NOT NULL DEFAULT 0,
    created   REAL NOT NULL,
    started   REAL,
    finished  REAL
);
CREATE INDEX IF NOT EXISTS jobs_status ON jobs (status, created);
"""

# columns added after the first release; an older store gets them at open (ALTER TABLE)
_ADDED = (("key", "TEXT"), ("token", "TEXT"), ("client", "TEXT NOT NULL DEFAULT ''"))
_INDEXES = """
CREATE UNIQUE INDEX IF NOT EXISTS jobs_key ON jobs (key);
CREATE INDEX IF NOT EXISTS jobs_client ON jobs (client, status);
CREATE INDEX IF NOT EXISTS jobs_finished ON jobs (finished);
"""
_ENDED = "('done', 'failed', 'cancelled')"

_COLUMNS = "id, kind, task, status, result, error, smtlib, retryable, attempts, created, " \
           "started, finished"


class StoreLocked(RuntimeError):
    """Another server holds the data directory."""


class StoreCorrupt(RuntimeError):
    """The database fails its check, or is missing or empty where there was data."""


def _token_hash(token: str) -> str:
    return hashlib.sha256(token.encode()).hexdigest()


@dataclass(frozen=True)
class JobRecord:
    """One row of the store."""

    id: str
    kind: str
    task: WorkerTask
    status: str
    result: dict[str, Any] | None
    error: dict[str, Any] | None
    smtlib: str | None
    retryable: bool
    attempts: int
    created: float
    started: float | None
    finished: float | None
    token: str | None = None  # only on the record that :meth:`JobStore.submit` issued it to

    @classmethod
    def from_row(cls, row: tuple[Any, ...]) -> JobRecord:
        (id_, kind, task, status, result, error, smtlib, retryable, attempts, created, started,
         finished) = row
        return cls(id_, kind, WorkerTask.from_json(json.loads(task)), status,
                   load_result(result), json.loads(error) if error else None,
                   smtlib, bool(retryable), attempts, created, started, finished)

    def as_json(self) -> dict[str, Any]:
        """The job as ``GET /v1/jobs/{id}`` shows it (the query text is a separate link)."""
        return {
            "id": self.id, "kind": self.kind, "status": self.status, "attempts": self.attempts,
            "created": _iso(self.created), "started": _iso(self.started),
            "finished": _iso(self.finished), "request": self.task.request,
            "result": self.result, "error": self.error,
            "links": {"self": f"/v1/jobs/{self.id}",
                      "query": f"/v1/jobs/{self.id}/query.smt2",
                      "result": f"/v1/jobs/{self.id}/result"},
        }


def pack_result(answer: dict[str, Any]) -> bytes:
    """A result as stored: compact JSON, zlib-compressed (exact numbers are digit strings,
    which compress several times over)."""
    return zlib.compress(json.dumps(answer, separators=(",", ":")).encode(), 6)


def result_bytes(stored: bytes | str | None) -> bytes | None:
    """A stored result's JSON bytes (a store of an older release kept it as text)."""
    if stored is None or stored == "":
        return None
    if isinstance(stored, bytes):
        return zlib.decompress(stored)
    return stored.encode()


def load_result(stored: bytes | str | None) -> dict[str, Any] | None:
    text = result_bytes(stored)
    return None if text is None else json.loads(text)  # type: ignore[no-any-return]


def _iso(t: float | None) -> str | None:
    if t is None:
        return None
    return datetime.fromtimestamp(t, UTC).isoformat(timespec="milliseconds").replace("+00:00",
                                                                                      "Z")


class JobStore:
    """Jobs and their results in ``DATA_DIR/jobs.sqlite3``."""

    def __init__(self, data_dir: Path, *, shared: bool = False) -> None:
        self.data_dir = Path(data_dir)
        self.path = self.data_dir / "jobs.sqlite3"
        self.shared = shared
        self._lock = threading.Lock()
        self._db: sqlite3.Connection | None = None
        self._lockfile: int | None = None

    @property
    def owner(self) -> bool:
        """Whether this process holds the directory's lock (and so runs the jobs)."""
        return self._lockfile is not None

    def open(self) -> None:
        """Create the directory and the schema, and lock the directory for this process.

        With ``shared`` (several server processes on one directory) a second process opens
        the store too, without the lock: it stores and reads jobs, the lock's holder runs
        them (:meth:`try_own` takes the lock over when its holder is gone).  Without, a
        second server is :class:`StoreLocked`.
        """
        self.data_dir.mkdir(parents=True, exist_ok=True)
        opening = os.open(self.data_dir / "open.lock", os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(opening, fcntl.LOCK_EX)  # one process checks and migrates at a time
            if not self.try_own() and not self.shared:
                raise StoreLocked(f"{self.data_dir} is in use by another pipechain server; "
                                  "give each server its own PIPECHAIN_DATA")
            try:
                self._db = self._connect()
            except BaseException:
                self._release()
                raise
        finally:
            os.close(opening)

    def try_own(self) -> bool:
        """Take the directory's lock if no process holds it; True if this one holds it."""
        if self._lockfile is not None:
            return True
        fd = os.open(self.data_dir / "server.lock", os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            return False
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._lockfile = fd
        return True

    def _release(self) -> None:
        if self._lockfile is not None:
            os.close(self._lockfile)  # releases the flock
            self._lockfile = None

    @property
    def marker(self) -> Path:
        return self.data_dir / "store.json"

    def _connect(self) -> sqlite3.Connection:
        had_data = self.marker.exists()
        empty = self.path.exists() and self.path.stat().st_size == 0  # sqlite never leaves one
        if empty or (had_data and not self.path.exists()):
            raise StoreCorrupt(
                f"{self.path} is {'missing' if not self.path.exists() else 'empty'}, but "
                "where a job store was; refusing to start with an empty one: restore the "
                "file, or move the directory aside")
        try:
            db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None,
                                 timeout=10.0)  # another process may hold the write lock
            problems = self._quick_check(db)
            if problems:
                db.close()
                raise StoreCorrupt(f"{self.path} fails PRAGMA quick_check: {problems}; "
                                   "refusing to use it (restore it from a backup, or move "
                                   "it aside)")
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA synchronous=NORMAL")
            db.executescript(_SCHEMA)
            have = {row[1] for row in db.execute("PRAGMA table_info(jobs)")}
            for name, kind in _ADDED:
                if name not in have:
                    db.execute(f"ALTER TABLE jobs ADD COLUMN {name} {kind}")
            db.execute("UPDATE jobs SET key = id WHERE key IS NULL")  # rows of an older store
            db.executescript(_INDEXES)
        except sqlite3.DatabaseError as exc:
            raise StoreCorrupt(f"{self.path} is not a usable SQLite database ({exc}); "
                               "refusing to replace it") from exc
        if not had_data:
            self.marker.write_text(json.dumps({"created": time.time(),
                                               "database": self.path.name}) + "\n")
        return db

    @staticmethod
    def _quick_check(db: sqlite3.Connection) -> str:
        rows = [str(r[0]) for r in db.execute("PRAGMA quick_check").fetchall()]
        return "" if rows == ["ok"] else "; ".join(rows[:5])

    def check(self) -> str:
        """``PRAGMA quick_check``: ``""`` when the database is sound, else the problems."""
        try:
            with self._lock:
                return self._quick_check(self._conn())
        except sqlite3.DatabaseError as exc:
            return str(exc)

    def size(self) -> int:
        """Bytes in use by the database (pages in use times the page size)."""
        with self._lock:
            db = self._conn()
            pages = db.execute("PRAGMA page_count").fetchone()[0]
            free = db.execute("PRAGMA freelist_count").fetchone()[0]
            page = db.execute("PRAGMA page_size").fetchone()[0]
        return int((pages - free) * page)

    def close(self) -> None:
        with self._lock:
            if self._db is not None:
                self._db.close()
                self._db = None
            self._release()

    def _conn(self) -> sqlite3.Connection:
        if self._db is None:
            raise RuntimeError("the job store is not open")
        return self._db

    def get(self, job_id: str) -> JobRecord | None:
        with self._lock:
            row = self._conn().execute(f"SELECT {_COLUMNS} FROM jobs WHERE id = ?",
                                       (job_id,)).fetchone()
        return JobRecord.from_row(row) if row else None

    def submit(self, task: WorkerTask, *, client: str = "", max_client_jobs: int | None = None,
               max_bytes: int | None = None) -> tuple[JobRecord, bool]:
        """Queue ``task`` unless the store already has it; True when it is (re)queued.

        A job that is queued, running, or done (and not retryable) is returned as it is,
        without a token.  A (re)queued job's record carries the new token.  Raises
        :class:`service.errors.QuotaExceeded` past ``max_client_jobs`` queued or running
        jobs of ``client``, and :class:`service.errors.StoreFull` past ``max_bytes``.
        """
        from service.errors import QuotaExceeded, StoreFull

        key = task.key()
        now = time.time()
        token = secrets.token_urlsafe(32)
        if max_bytes is not None and self.size() >= max_bytes:
            existing = self._by_key(key)
            if existing is None or existing.status not in ("queued", "running", "done"):
                raise StoreFull(f"the job store holds {self.size()} bytes, its cap is "
                                f"{max_bytes} (PIPECHAIN_STORE_MAX_BYTES); try again once "
                                "old jobs have expired")
        with self._lock:
            db = self._conn()
            db.execute("BEGIN IMMEDIATE")
            try:
                row = db.execute("SELECT id, status, retryable FROM jobs WHERE key = ?",
                                 (key,)).fetchone()
                queued = row is None or row[1] in ("failed", "cancelled") or (
                    row[1] == "done" and row[2])
                if queued and max_client_jobs is not None:
                    mine = db.execute("SELECT COUNT(*) FROM jobs WHERE client = ? AND status "
                                      "IN ('queued', 'running')", (client,)).fetchone()[0]
                    if mine >= max_client_jobs:
                        raise QuotaExceeded(
                            f"this client has {mine} queued or running jobs, the most it may "
                            f"have (PIPECHAIN_CLIENT_JOBS={max_client_jobs}); wait for one "
                            "to end")
                job_id = row[0] if row is not None else secrets.token_hex(32)
                if row is None:
                    db.execute("INSERT INTO jobs (id, key, token, client, kind, task, status, "
                               "created) VALUES (?, ?, ?, ?, ?, ?, 'queued', ?)",
                               (job_id, key, _token_hash(token), client, task.kind,
                                json.dumps(task.as_json()), now))
                elif queued:
                    db.execute("UPDATE jobs SET status = 'queued', result = NULL, error = NULL, "
                               "smtlib = NULL, retryable = 0, attempts = 0, created = ?, "
                               "started = NULL, finished = NULL, token = ?, client = ? "
                               "WHERE id = ?", (now, _token_hash(token), client, job_id))
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
        record = self.get(job_id)
        assert record is not None
        if queued:
            record = dataclasses.replace(record, token=token)
        return record, queued

    def _by_key(self, key: str) -> JobRecord | None:
        with self._lock:
            row = self._conn().execute(f"SELECT {_COLUMNS} FROM jobs WHERE key = ?",
                                       (key,)).fetchone()
        return JobRecord.from_row(row) if row else None

    def result_json(self, job_id: str) -> tuple[str, bytes | None] | None:
        """A job's status and its result's JSON bytes (None before it is done); None if
        there is no such job.  The bytes are those stored, decompressed: never re-encoded."""
        with self._lock:
            row = self._conn().execute("SELECT status, result FROM jobs WHERE id = ?",
                                       (job_id,)).fetchone()
        if row is None:
            return None
        return row[0], result_bytes(row[1])

    def start(self, job_id: str) -> bool:
        """Mark a queued job running (one more attempt); False if it is not queued."""
        with self._lock:
            cur = self._conn().execute(
                "UPDATE jobs SET status = 'running', attempts = attempts + 1, started = ? "
                "WHERE id = ? AND status = 'queued'", (time.time(), job_id))
        return cur.rowcount == 1

    def finish(self, job_id: str, result: dict[str, Any], *, retryable: bool = False) -> None:
        """Store a running job's answer; the query text goes to its own column."""
        answer = dict(result)
        smtlib = answer.pop("smtlib", None)
        with self._lock:
            self._conn().execute(
                "UPDATE jobs SET status = 'done', result = ?, smtlib = ?, retryable = ?, "
                "error = NULL, finished = ? WHERE id = ? AND status = 'running'",
                (pack_result(answer), smtlib or None, int(retryable), time.time(), job_id))

    def fail(self, job_id: str, error: dict[str, Any]) -> None:
        """Store why a job failed (``error`` is the error body ``{"error": {...}}``)."""
        with self._lock:
            self._conn().execute(
                "UPDATE jobs SET status = 'failed', error = ?, finished = ? "
                "WHERE id = ? AND status IN ('queued', 'running')",
                (json.dumps(error), time.time(), job_id))

    def cancel(self, job_id: str, token: str | None) -> bool:
        """Cancel a queued or running job; False if it had already ended.

        Raises :class:`service.errors.Forbidden` unless ``token`` is the job's.
        """
        from service.errors import Forbidden

        with self._lock:
            db = self._conn()
            row = db.execute("SELECT token FROM jobs WHERE id = ?", (job_id,)).fetchone()
            stored = row[0] if row else None
            if not token or not stored or not hmac.compare_digest(stored, _token_hash(token)):
                raise Forbidden("cancelling a job needs the token returned when it was "
                                "submitted (header X-Pipechain-Token)", field="token")
            cur = db.execute(
                "UPDATE jobs SET status = 'cancelled', finished = ? "
                "WHERE id = ? AND status IN ('queued', 'running')", (time.time(), job_id))
        return cur.rowcount == 1

    def queued(self) -> list[str]:
        """The queued jobs' ids, oldest first (another process may have queued them)."""
        with self._lock:
            rows = self._conn().execute("SELECT id FROM jobs WHERE status = 'queued' "
                                        "ORDER BY created").fetchall()
        return [r[0] for r in rows]

    def statuses(self, job_ids: list[str]) -> dict[str, str]:
        """The status of each job of ``job_ids`` that exists."""
        if not job_ids:
            return {}
        marks = ", ".join("?" * len(job_ids))
        with self._lock:
            rows = self._conn().execute(f"SELECT id, status FROM jobs WHERE id IN ({marks})",
                                        job_ids).fetchall()
        return {r[0]: r[1] for r in rows}

    def expire(self, retention_s: float) -> int:
        """Delete the jobs that ended more than ``retention_s`` ago; how many went."""
        with self._lock:
            cur = self._conn().execute(f"DELETE FROM jobs WHERE status IN {_ENDED} AND "
                                       "finished < ?", (time.time() - retention_s,))
        return int(cur.rowcount)

    def requeue(self, job_id: str) -> None:
        """Put a running job back in the queue (the server is stopping): the attempt that
        a graceful stop interrupted is not counted."""
        with self._lock:
            self._conn().execute("UPDATE jobs SET status = 'queued', started = NULL, "
                                 "attempts = MAX(attempts - 1, 0) "
                                 "WHERE id = ? AND status = 'running'", (job_id,))

    def recover(self, max_attempts: int) -> list[str]:
        """After a restart: requeue jobs left running (or fail them); return the queue in order."""
        with self._lock:
            db = self._conn()
            message = (f"the server stopped while this job ran, {max_attempts} times; it is not "
                       "started again")
            body = json.dumps({"error": {"type": "WorkerCrashed", "field": "",
                                         "message": message}})
            db.execute("UPDATE jobs SET status = 'failed', error = ?, finished = ? "
                       "WHERE status = 'running' AND attempts >= ?",
                       (body, time.time(), max_attempts))
            db.execute("UPDATE jobs SET status = 'queued', started = NULL "
                       "WHERE status = 'running'")
            rows = db.execute("SELECT id FROM jobs WHERE status = 'queued' "
                              "ORDER BY created").fetchall()
        return [r[0] for r in rows]

    def cached(self, key: str) -> JobRecord | None:
        """The stored answer for ``key``, if there is one that need not be recomputed."""
        record = self._by_key(key)
        if record is None or record.status != "done" or record.retryable:
            return None
        return record

    def put_answer(self, task: WorkerTask, result: dict[str, Any], *,
                   max_bytes: int | None = None) -> bool:
        """Store the answer of a synchronous call as a done job (so it is served next time);
        False, storing nothing, when the store is at ``max_bytes``."""
        if max_bytes is not None and self.size() >= max_bytes:
            return False
        answer = dict(result)
        smtlib = answer.pop("smtlib", None)
        now = time.time()
        with self._lock:
            self._conn().execute(
                "INSERT INTO jobs (id, key, kind, task, status, result, smtlib, attempts, "
                "created, started, finished) VALUES (?, ?, ?, ?, 'done', ?, ?, 1, ?, ?, ?) "
                "ON CONFLICT (key) DO UPDATE SET status = 'done', result = excluded.result, "
                "smtlib = excluded.smtlib, retryable = 0, error = NULL, "
                "finished = excluded.finished WHERE jobs.status != 'running'",
                (secrets.token_hex(32), task.key(), task.kind, json.dumps(task.as_json()),
                 pack_result(answer), smtlib or None, now, now, now))
        return True

    def counts(self) -> dict[str, int]:
        with self._lock:
            rows = self._conn().execute("SELECT status, COUNT(*) FROM jobs "
                                        "GROUP BY status").fetchall()
        out = dict.fromkeys(STATUSES, 0)
        out.update({status: n for status, n in rows})
        return out
