"""The job store: SQLite under the data directory, so that a restart loses nothing.

A job's id is its key, :meth:`service.tasks.WorkerTask.key`: the sha256 of the canonical
request, the parameters and the solver's versions.  So the same query is one job,
and a repeated query is answered from the store.  States::

    queued ──> running ──> done        (result; a proof that ran out of wall clock is
       │          │                     done with verdict unknown, and is retryable)
       │          ├──────> failed      (error: invalid input, a crash, a solver failure)
       └──────────┴──────> cancelled   (DELETE)

A job left ``running`` by a server that died is queued again by :meth:`JobStore.recover`
at the next start, or failed once it has been started ``max_attempts`` times.  The
store takes an exclusive lock on its directory: one server per data directory.

The methods block (briefly); async code calls them through ``asyncio.to_thread``.
"""

from __future__ import annotations

import fcntl
import json
import os
import sqlite3
import threading
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from service.tasks import WorkerTask

__all__ = ["STATUSES", "JobRecord", "JobStore", "StoreLocked"]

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

_COLUMNS = "id, kind, task, status, result, error, smtlib, retryable, attempts, created, " \
           "started, finished"


class StoreLocked(RuntimeError):
    """Another server holds the data directory."""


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

    @classmethod
    def from_row(cls, row: tuple[Any, ...]) -> JobRecord:
        (id_, kind, task, status, result, error, smtlib, retryable, attempts, created, started,
         finished) = row
        return cls(id_, kind, WorkerTask.from_json(json.loads(task)), status,
                   json.loads(result) if result else None, json.loads(error) if error else None,
                   smtlib, bool(retryable), attempts, created, started, finished)

    def as_json(self) -> dict[str, Any]:
        """The job as ``GET /v1/jobs/{id}`` shows it (the query text is a separate link)."""
        return {
            "id": self.id, "kind": self.kind, "status": self.status, "attempts": self.attempts,
            "created": _iso(self.created), "started": _iso(self.started),
            "finished": _iso(self.finished), "request": self.task.request,
            "result": self.result, "error": self.error,
            "links": {"self": f"/v1/jobs/{self.id}",
                      "query": f"/v1/jobs/{self.id}/query.smt2"},
        }


def _iso(t: float | None) -> str | None:
    if t is None:
        return None
    return datetime.fromtimestamp(t, UTC).isoformat(timespec="milliseconds").replace("+00:00",
                                                                                      "Z")


class JobStore:
    """Jobs and their results in ``DATA_DIR/jobs.sqlite3``."""

    def __init__(self, data_dir: Path) -> None:
        self.data_dir = Path(data_dir)
        self.path = self.data_dir / "jobs.sqlite3"
        self._lock = threading.Lock()
        self._db: sqlite3.Connection | None = None
        self._lockfile: int | None = None

    def open(self) -> None:
        """Create the directory and the schema, and lock the directory for this process."""
        self.data_dir.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.data_dir / "server.lock", os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise StoreLocked(f"{self.data_dir} is in use by another pipechain server; "
                              "give each server its own PIPECHAIN_DATA") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._lockfile = fd
        db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
        db.execute("PRAGMA journal_mode=WAL")
        db.execute("PRAGMA synchronous=NORMAL")
        db.executescript(_SCHEMA)
        self._db = db

    def close(self) -> None:
        with self._lock:
            if self._db is not None:
                self._db.close()
                self._db = None
            if self._lockfile is not None:
                os.close(self._lockfile)  # releases the flock
                self._lockfile = None

    def _conn(self) -> sqlite3.Connection:
        if self._db is None:
            raise RuntimeError("the job store is not open")
        return self._db

    def get(self, job_id: str) -> JobRecord | None:
        with self._lock:
            row = self._conn().execute(f"SELECT {_COLUMNS} FROM jobs WHERE id = ?",
                                       (job_id,)).fetchone()
        return JobRecord.from_row(row) if row else None

    def submit(self, task: WorkerTask) -> tuple[JobRecord, bool]:
        """Queue ``task`` unless the store already has it; True when it is (re)queued.

        A job that is queued, running, or done (and not retryable) is returned as it is.
        """
        key = task.key()
        now = time.time()
        with self._lock:
            db = self._conn()
            db.execute("BEGIN IMMEDIATE")
            try:
                row = db.execute("SELECT status, retryable FROM jobs WHERE id = ?",
                                 (key,)).fetchone()
                queued = row is None or row[0] in ("failed", "cancelled") or (
                    row[0] == "done" and row[1])
                if row is None:
                    db.execute("INSERT INTO jobs (id, kind, task, status, created) "
                               "VALUES (?, ?, ?, 'queued', ?)",
                               (key, task.kind, json.dumps(task.as_json()), now))
                elif queued:
                    db.execute("UPDATE jobs SET status = 'queued', result = NULL, error = NULL, "
                               "smtlib = NULL, retryable = 0, attempts = 0, created = ?, "
                               "started = NULL, finished = NULL WHERE id = ?", (now, key))
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
        record = self.get(key)
        assert record is not None
        return record, queued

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
                (json.dumps(answer), smtlib or None, int(retryable), time.time(), job_id))

    def fail(self, job_id: str, error: dict[str, Any]) -> None:
        """Store why a job failed (``error`` is the error body ``{"error": {...}}``)."""
        with self._lock:
            self._conn().execute(
                "UPDATE jobs SET status = 'failed', error = ?, finished = ? "
                "WHERE id = ? AND status IN ('queued', 'running')",
                (json.dumps(error), time.time(), job_id))

    def cancel(self, job_id: str) -> bool:
        """Cancel a queued or running job; False if it had already ended."""
        with self._lock:
            cur = self._conn().execute(
                "UPDATE jobs SET status = 'cancelled', finished = ? "
                "WHERE id = ? AND status IN ('queued', 'running')", (time.time(), job_id))
        return cur.rowcount == 1

    def requeue(self, job_id: str) -> None:
        """Put a running job back in the queue (the server is stopping)."""
        with self._lock:
            self._conn().execute("UPDATE jobs SET status = 'queued', started = NULL "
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
        record = self.get(key)
        if record is None or record.status != "done" or record.retryable:
            return None
        return record

    def put_answer(self, task: WorkerTask, result: dict[str, Any]) -> None:
        """Store the answer of a synchronous call as a done job (so it is served next time)."""
        answer = dict(result)
        smtlib = answer.pop("smtlib", None)
        now = time.time()
        with self._lock:
            self._conn().execute(
                "INSERT INTO jobs (id, kind, task, status, result, smtlib, attempts, created, "
                "started, finished) VALUES (?, ?, ?, 'done', ?, ?, 1, ?, ?, ?) "
                "ON CONFLICT (id) DO UPDATE SET status = 'done', result = excluded.result, "
                "smtlib = excluded.smtlib, retryable = 0, error = NULL, "
                "finished = excluded.finished WHERE jobs.status != 'running'",
                (task.key(), task.kind, json.dumps(task.as_json()), json.dumps(answer),
                 smtlib or None, now, now, now))

    def counts(self) -> dict[str, int]:
        with self._lock:
            rows = self._conn().execute("SELECT status, COUNT(*) FROM jobs "
                                        "GROUP BY status").fetchall()
        out = dict.fromkeys(STATUSES, 0)
        out.update({status: n for status, n in rows})
        return out
