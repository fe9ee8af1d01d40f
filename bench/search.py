"""Sweep throughput of ``pipechain search``, in tasks (chain x slope pairs) per second.

Two workloads over the same random chains (k 1..4, lengths 1..8 with denominators <= 2,
every exit kind, heading up) with the target ``not-all-y0:exit``, so every task is one
exact partition: eight rational slopes, and the six surds.  Each runs in this process,
on 1 and 2 local worker processes, and on a Dask ``LocalCluster`` of 2 worker processes.
``tasks_per_s`` is over the wall-clock time, which includes spawning the local pool
(about a second: each worker imports sympy) and connecting to the cluster, but not
starting the cluster; ``steady_tasks_per_s`` starts when the first batch is back.
Speed-ups are against one local worker.  Every backend must write the same hits.
"""

from __future__ import annotations

import time
from typing import Any

from gmpy2 import mpq

from bench.common import report
from sweeps import make_space, parse_slopes, parse_target, sweep

TARGET = parse_target("not-all-y0:exit")
WORKLOADS = [("rational grid:1/2:4:8", ["grid:1/2:4:8"], 2400),
             ("surds", ["surds"], 120)]
BUDGET = 10_000


def _space(slopes: list[str]) -> Any:
    return make_space(k=(1, 4), lengths=(mpq(1), mpq(8)), denominator=2,
                      exits=("end", "left", "right"), slopes=parse_slopes(slopes),
                      headings=("up",), mode="random", seed=1)


def _row(name: str, backend: str, workers: int, tasks: int, run: Any) -> dict[str, Any]:
    marks: list[tuple[float, int]] = []

    def progress(next_task: int, hits: int) -> None:
        marks.append((time.perf_counter(), next_task))

    t0 = time.perf_counter()
    result = run(progress)
    seconds = time.perf_counter() - t0
    # steady state: from the first batch back (the pool is up) to the end
    first = next(m for m in marks if m[1] > 0)
    steady = (tasks - first[1]) / (marks[-1][0] - first[0]) if marks[-1][0] > first[0] else None
    return {"workload": name, "backend": backend, "workers": workers, "tasks": tasks,
            "hits": result.hits, "seconds": seconds, "tasks_per_s": tasks / seconds,
            "steady_tasks_per_s": steady, "_hits": result.new_hits}


def main() -> None:
    from dask.distributed import LocalCluster

    rows: list[dict[str, Any]] = []
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                      dashboard_address=None) as cluster:
        for name, slopes, tasks in WORKLOADS:
            space = _space(slopes)

            def go(space: Any = space, tasks: int = tasks, **kw: Any) -> Any:
                return sweep(space, TARGET, tasks=tasks, budget=BUDGET, **kw)

            group = [_row(name, "this process", 0, tasks,
                          lambda p, go=go: go(workers=0, on_progress=p))]
            for n in (1, 2):
                group.append(_row(name, "local processes", n, tasks,
                                  lambda p, go=go, n=n: go(workers=n, on_progress=p)))
            group.append(_row(name, "dask LocalCluster", 2, tasks,
                              lambda p, go=go: go(scheduler=cluster.scheduler_address,
                                                  on_progress=p)))
            same = group[0]["_hits"]
            base = group[1]
            for r in group:
                if r.pop("_hits") != same:
                    raise AssertionError(f"{r['backend']} x{r['workers']} wrote other hits")
                r["speedup"] = r["tasks_per_s"] / base["tasks_per_s"]
                r["steady_speedup"] = r["steady_tasks_per_s"] / base["steady_tasks_per_s"]
            rows += group
    report("search_throughput", rows)


if __name__ == "__main__":
    main()
