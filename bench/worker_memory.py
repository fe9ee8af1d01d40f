"""A heavy worker's resident memory over many proofs, without and with recycling on memory.

``python -m bench.worker_memory [--tasks N]``: one worker of the heavy pool (as the
service starts it: Z3 and the solver preloaded, ``nice``) runs ``TASKS`` slope-range
proofs in turn (the soak's proof, a different ``steps`` each, a short Z3 timeout), once
with ``recycle_mb`` 0 (recycled only after ``max_tasks``) and once with the service's
default ``PIPECHAIN_WORKER_RECYCLE_MB``.  After each task the RSS of the pool's worker
processes is read from ``/proc``; the report gives the series and, per run, the first,
last and highest RSS and how many workers were recycled.

Measured (issue 11, the shared 2-core machine at a load average of 8-14): in one
process, five such proofs leave 97, 118, 123, 127, 131 MiB (no Python object is left over
between them and Z3's own allocation estimate is back at zero: native memory the
allocator keeps), so a worker that is never recycled grows for as long as it serves.  In
the pool, without recycling, ten proofs left 131, 134, 135, 136, 137, 137, 145, 146,
146, 154 MiB: the first proof's working set (about 130 MiB) and then 2-3 MiB more with
each.  A limit of 128 MiB recycled the worker after every proof (a Z3 import each: too
often); at 136 MiB six proofs left 121, 133, (recycled) 19, 125, 134, (recycled) 14 MiB,
every one answered; the default of 192 MiB recycles it after some 25.
"""

from __future__ import annotations

import argparse
import asyncio
import os
from pathlib import Path
from typing import Any

from bench.common import report
from bench.soak import PROVE
from service.config import Settings
from service.facade import HEAVY_NICE, HEAVY_PRELOAD
from service.tasks import prove_task
from service.workers import WorkerPool
from solver.budgets import Bounds
from solver.query import ProveQuery, parse_query

TASKS = 16
TIMEOUT_MS = 8000


def _rss_mib(pool: WorkerPool) -> float:
    page = os.sysconf("SC_PAGE_SIZE")
    total = 0
    for worker in [*pool._idle, *pool._busy]:
        try:
            total += int(Path(f"/proc/{worker.process.pid}/statm").read_text().split()[1])
        except (OSError, IndexError, ValueError):
            continue
    return total * page / (1 << 20)


def _message(n: int) -> dict[str, Any]:
    body = {k: v for k, v in PROVE.items() if k != "kind"} | {
        "steps": 20 + n, "limits": {"timeout_ms": TIMEOUT_MS}}
    query = parse_query(body, kind="prove", bounds=Bounds.from_env())
    assert isinstance(query, ProveQuery)
    return prove_task(query, body).as_json()


async def _series(tasks: int, recycle_mb: int) -> list[dict[str, Any]]:
    pool = WorkerPool(size=1, max_tasks=Settings().worker_tasks, memory_mb=2048,
                      runner=Settings().task_runner, nice=HEAVY_NICE, preload=HEAVY_PRELOAD,
                      recycle_mb=recycle_mb)
    await pool.start()
    rows = []
    try:
        for n in range(tasks):
            outcome = await pool.run(_message(n), wall_s=600)
            await asyncio.sleep(0.2)  # a recycled worker's replacement is under way
            rows.append({"recycle_mb": recycle_mb, "task": n, "ending": outcome.ending.value,
                         "seconds": round(outcome.seconds, 1), "rss_mib": round(_rss_mib(pool)),
                         "recycled": pool.stats()["recycled"]})
            print(rows[-1], flush=True)
    finally:
        await pool.close()
    return rows


def main(tasks: int = TASKS, limits: tuple[int, ...] | None = None) -> None:
    series = []
    for recycle_mb in (0, Settings().worker_recycle_mb) if limits is None else limits:
        series += asyncio.run(_series(tasks, recycle_mb))
    summary = []
    for recycle_mb in sorted({r["recycle_mb"] for r in series}):
        rows = [r for r in series if r["recycle_mb"] == recycle_mb]
        rss = [r["rss_mib"] for r in rows if r["rss_mib"]]
        summary.append({"recycle_mb": recycle_mb, "tasks": len(rows), "rss_first_mib": rss[0],
                        "rss_last_mib": rss[-1], "rss_max_mib": max(rss),
                        "recycled": rows[-1]["recycled"]})
    report("worker_memory", summary)
    report("worker_memory_series", series)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tasks", type=int, default=TASKS)
    parser.add_argument("--recycle-mb", type=int, action="append", default=None,
                        help="a run's limit, 0 for none (default: 0, then "
                             "PIPECHAIN_WORKER_RECYCLE_MB's)")
    args = parser.parse_args()
    main(args.tasks, None if args.recycle_mb is None else tuple(args.recycle_mb))
