"""The SQLite job store: keys, dedupe, states, recovery after a crash, the directory lock."""

from __future__ import annotations

import pytest

from service.jobs import JobStore, StoreLocked
from service.tasks import WorkerTask, partition_task
from solver.query import parse_query

SPEC = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"}, "start": {"slope": "1"}}


def _partition(spec: dict, budget: int) -> WorkerTask:
    return partition_task(parse_query(spec, kind="partition", options={"budget": budget}), spec)


def _task(budget: int = 10) -> WorkerTask:
    return _partition(SPEC, budget)


@pytest.fixture
def store(tmp_path):
    s = JobStore(tmp_path)
    s.open()
    yield s
    s.close()


def test_the_key_is_the_canonical_request_not_its_spelling():
    a = _partition({"chain": {"lengths": ["10/2"]}, "start": {"slope": "2/2"}}, 10)
    b = _partition({"chain": {"lengths": [5], "exit": "end"},
                    "start": {"slope": "1", "heading": "up"}}, 10)
    assert a.key() == b.key()
    assert len(a.key()) == 64
    assert a.key() != _task(budget=11).key()  # the parameters are part of the key


def test_a_repeated_submission_is_the_same_job(store):
    first, queued = store.submit(_task())
    again, queued_again = store.submit(_task())
    assert queued
    assert not queued_again
    assert first.id == again.id
    assert store.counts()["queued"] == 1


def test_states_and_the_query_text(store):
    rec, _ = store.submit(_task())
    assert store.start(rec.id)
    assert not store.start(rec.id)  # already running
    store.finish(rec.id, {"verdict": "proved", "smtlib": "(check-sat)"})
    done = store.get(rec.id)
    assert done.status == "done"
    assert done.result == {"verdict": "proved"}
    assert done.smtlib == "(check-sat)"
    assert done.attempts == 1
    assert store.cached(_task().key()) is not None


def test_retryable_and_failed_jobs_are_queued_again(store):
    rec, _ = store.submit(_task())
    store.start(rec.id)
    store.finish(rec.id, {"verdict": "unknown"}, retryable=True)
    assert store.cached(_task().key()) is None
    assert store.submit(_task())[1]
    store.start(rec.id)
    store.fail(rec.id, {"error": {"type": "WorkerCrashed", "field": "", "message": "x"}})
    assert store.get(rec.id).status == "failed"
    assert store.submit(_task())[1]


def test_cancel_only_what_has_not_ended(store):
    rec, _ = store.submit(_task())
    assert store.cancel(rec.id, rec.token)
    assert store.get(rec.id).status == "cancelled"
    assert not store.cancel(rec.id, rec.token)


def test_a_restart_requeues_running_jobs_and_fails_them_after_n_attempts(tmp_path):
    s = JobStore(tmp_path)
    s.open()
    rec, _ = s.submit(_task())
    s.start(rec.id)
    s.close()  # the server "died" with the job running
    for attempt in (1, 2):
        s = JobStore(tmp_path)
        s.open()
        assert s.recover(max_attempts=3) == [rec.id]
        assert s.get(rec.id).status == "queued"
        s.start(rec.id)
        assert s.get(rec.id).attempts == attempt + 1
        s.close()
    s = JobStore(tmp_path)
    s.open()
    assert s.recover(max_attempts=3) == []
    failed = s.get(rec.id)
    assert failed.status == "failed"
    assert failed.error["error"]["type"] == "WorkerCrashed"
    s.close()


def test_one_server_per_data_directory(store, tmp_path):
    other = JobStore(tmp_path)
    with pytest.raises(StoreLocked, match="in use by another pipechain server"):
        other.open()


def test_a_synchronous_answer_is_stored_as_a_done_job(store):
    task = _task()
    store.put_answer(task, {"intervals": [], "smtlib": ""})
    rec = store.cached(task.key())
    assert rec is not None
    assert rec.result == {"intervals": []}
    assert rec.as_json()["links"]["self"] == f"/v1/jobs/{rec.id}"


# -- issue 11: ids, tokens, quotas, retention, corruption ---------------------------------

def test_ids_are_random_and_the_query_hash_is_the_dedupe_key(store):
    rec, _ = store.submit(_task())
    assert rec.id != _task().key()
    assert len(rec.id) == 64
    assert rec.token
    assert len(rec.token) >= 32
    again, queued = store.submit(_task())
    assert (again.id, queued, again.token) == (rec.id, False, None)


def test_cancel_needs_the_token(store):
    from service.errors import Forbidden

    rec, _ = store.submit(_task())
    for wrong in (None, "", "x" * 43):
        with pytest.raises(Forbidden):
            store.cancel(rec.id, wrong)
    assert store.get(rec.id).status == "queued"
    assert store.cancel(rec.id, rec.token)


def test_a_client_quota_and_the_byte_cap(store):
    from service.errors import QuotaExceeded, StoreFull

    store.submit(_task(1), client="a", max_client_jobs=2)
    store.submit(_task(2), client="a", max_client_jobs=2)
    with pytest.raises(QuotaExceeded, match="PIPECHAIN_CLIENT_JOBS"):
        store.submit(_task(3), client="a", max_client_jobs=2)
    store.submit(_task(3), client="b", max_client_jobs=2)  # another client is not affected
    with pytest.raises(StoreFull, match="PIPECHAIN_STORE_MAX_BYTES"):
        store.submit(_task(4), client="c", max_bytes=1)
    assert not store.put_answer(_task(5), {"intervals": []}, max_bytes=1)


def test_ended_jobs_expire(store):
    rec, _ = store.submit(_task())
    store.start(rec.id)
    store.finish(rec.id, {"verdict": "none"})
    assert store.expire(3600) == 0
    assert store.expire(0) == 1
    assert store.get(rec.id) is None


def test_a_graceful_stop_does_not_count_an_attempt(store):
    rec, _ = store.submit(_task())
    store.start(rec.id)
    store.requeue(rec.id)
    assert store.get(rec.id).attempts == 0


def test_a_corrupt_store_is_refused_loudly(tmp_path):
    from service.jobs import StoreCorrupt

    s = JobStore(tmp_path)
    s.open()
    for n in range(200):
        s.submit(_task(n + 1))
    s.close()
    for extra in ("jobs.sqlite3-wal", "jobs.sqlite3-shm"):
        (tmp_path / extra).unlink(missing_ok=True)
    data = bytearray((tmp_path / "jobs.sqlite3").read_bytes())
    middle = len(data) // 2
    data[middle:middle + 4096] = bytes(range(256)) * 16
    (tmp_path / "jobs.sqlite3").write_bytes(bytes(data))
    with pytest.raises(StoreCorrupt, match=r"quick_check|not a usable"):
        JobStore(tmp_path).open()


def test_an_empty_or_missing_store_where_there_was_data_is_refused(tmp_path):
    from service.jobs import StoreCorrupt

    s = JobStore(tmp_path)
    s.open()
    s.submit(_task())
    s.close()
    (tmp_path / "jobs.sqlite3").write_bytes(b"")
    with pytest.raises(StoreCorrupt, match="empty"):
        JobStore(tmp_path).open()
    (tmp_path / "jobs.sqlite3").unlink()
    with pytest.raises(StoreCorrupt, match="missing"):
        JobStore(tmp_path).open()
    assert not (tmp_path / "jobs.sqlite3").exists()  # never replaced by an empty one
