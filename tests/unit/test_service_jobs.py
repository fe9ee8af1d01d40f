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
    assert store.cached(rec.id) is not None


def test_retryable_and_failed_jobs_are_queued_again(store):
    rec, _ = store.submit(_task())
    store.start(rec.id)
    store.finish(rec.id, {"verdict": "unknown"}, retryable=True)
    assert store.cached(rec.id) is None
    assert store.submit(_task())[1]
    store.start(rec.id)
    store.fail(rec.id, {"error": {"type": "WorkerCrashed", "field": "", "message": "x"}})
    assert store.get(rec.id).status == "failed"
    assert store.submit(_task())[1]


def test_cancel_only_what_has_not_ended(store):
    rec, _ = store.submit(_task())
    assert store.cancel(rec.id)
    assert store.get(rec.id).status == "cancelled"
    assert not store.cancel(rec.id)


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
    assert rec.as_json()["links"]["self"] == f"/v1/jobs/{task.key()}"
