"""A soak: minutes of mixed load on one server, its memory and file descriptors sampled.

``python -m bench.soak --minutes 3`` (``make bench`` runs it for ``MINUTES``, or
``PIPECHAIN_SOAK_MINUTES``).  A server as ``bench/service.py`` starts it (loopback only,
a temporary data directory, ``PROCESSES`` server processes), under these loops at once:

* quick decides: ``QUICK_CONNECTIONS`` keep-alive clients, the 5-segment chain at
  ``HEIGHTS`` heights (more than the answer cache holds: it fills to its bound, and
  its evictions go on for the whole run);
* heavy decides: one client, chain A of issue 11 at slope ``1/612028`` (seconds of work,
  answered or cut off at the server's decide wall clock);
* prove jobs: a slope-range proof of a few seconds, a different one each time; every
  other job is cancelled (DELETE with its token) while it runs, the rest are polled to
  their end;
* bad input: a body that is not JSON, a wrong content type, a field out of range, a
  costly slope text (``tan(pi/1000)``), an unknown job id.

Every request has a client timeout (``TIMEOUT_S``): a request that times out or loses its
connection counts as *unanswered*.  Every ``SAMPLE_S`` the resident memory (RSS) and the
open file descriptors of all server processes (the server, its server processes and
their workers, from ``/proc``) are summed, and the RSS of the server processes alone
(without the workers) besides.  The report gives the counts by kind and
status, and the samples' first, last and extreme values after a warm-up
(``WARMUP_S``); memory is *flat* when the last fifth of the samples is within
``FLAT_RSS`` of the first fifth, file descriptors when within ``FLAT_FDS``.

Measured (issue 11, 10 minutes each, the shared 2-core machine at a load average of
6-10): the server processes' RSS (supervisor and two server processes) rose by about
2 MiB/min for the first six or seven minutes and then stayed level: 288, 298, 300, 300
MiB at 1, 6, 8 and 10 minutes (+4 % last fifth over first fifth), no request unanswered;
with glibc's arenas capped at two (``mallopt(M_ARENA_MAX, 2)`` at start-up) the same
curve (287, 300, 298, 301 MiB; +4 %), so the cap was not kept.  The workers' summed RSS
still rose at 10 minutes (278 to 403 MiB from 1 minute on, +41 % last fifth over first),
which is what ``rss_flat`` reported false for.  The cause is the heavy pool's Z3 worker:
its RSS rises by a few MiB with every proof and never comes down (native memory, no
Python object left: ``bench/worker_memory.py``), and at a proof a minute it was never
recycled (after 100 tasks).  A worker is now recycled after a task that leaves it at
``PIPECHAIN_WORKER_RECYCLE_MB`` (192) or more, so each is bounded by that and one task's
growth; in the run before
decisions left the in-process lane it rose from 288 to 350 MiB in the first 200 s and
then stayed level, until an unrelated OOM kill on the machine restarted a server process.

Measured (issue 11, session 6, 10 minutes, load average 7-10): at the default
``RECYCLE_MB`` of 128, five proofs ran and the Z3 worker reached 102 MiB, so nothing was
recycled (33,889 requests, none unanswered; RSS 614 to 645 MiB, +5.1 %).  With the
shorter proofs and ``RECYCLE_MB`` 96 (what the output's ``recycle_mb`` says): 44,992
requests, none unanswered; eleven proofs, five of them cancelled by DELETE; two heavy
workers recycled, after tasks that left them at 97 and 100 MiB (``/healthz``: recycled 2,
killed 0), each replaced at once by one of about 30 MiB; total RSS 624 to 646 MiB
(+3.4 %), the server processes 278 to 299 MiB (+7.5 %, level from about 340 s on; the
answer cache of the process that served the quick decides full at 4,096 entries and
2.1 MB from 340 s on); descriptors 151 to 150.
"""

from __future__ import annotations

import argparse
import asyncio
import collections
import contextlib
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

import httpx

from bench.common import report
from bench.service import CHAIN, free_port, start_server
from service.facade import HEAVY_NICE

MINUTES = 10.0
RECYCLE_MB = int(os.environ.get("PIPECHAIN_SOAK_RECYCLE_MB", "96"))
"""The server's ``PIPECHAIN_WORKER_RECYCLE_MB`` in the soak (``PIPECHAIN_SOAK_RECYCLE_MB``):
lower than the default 192, so that the heavy pool's Z3 worker, which grows a few MiB
with every proof (about one a minute here), is recycled within the ten minutes."""
PROCESSES = 2
HEIGHTS = 9973
QUICK_CONNECTIONS = 4
TIMEOUT_S = 60.0
SAMPLE_S = 5.0
WARMUP_S = 30.0
FLAT_RSS = 0.10   # relative growth of memory, last fifth over first fifth
FLAT_FDS = 8      # open descriptors more, last fifth over first fifth

HEAVY = {"chain": {"lengths": ["4", "20/1", "22/7", "30/6", "6"],
                   "turns": ["right", "right", "left", "right"]},
         "start": {"y0": "63/1000", "slope": "1/612028"}}
PROVE = {"kind": "prove", "quantifier": "for-all", "outcomes": ["exit"],
         "slope_range": ["1/3", "3"], "limits": {"timeout_ms": 60000},
         "spec": {"chain": {"lengths": ["7/3", "5/2", "11/4", "3"],
                            "turns": ["left", "right", "left"]}, "start": {"heading": "up"}}}
JSON = {"content-type": "application/json"}
BAD = [  # (what, method, path, body bytes or None, headers)
    ("not JSON", "POST", "/v1/decide", b"{\"chain\": ", JSON),
    ("wrong content type", "POST", "/v1/decide", b"{}", {"content-type": "text/plain"}),
    ("field out of range", "POST", "/v1/decide",
     b'{"chain": {"lengths": ["-5"]}, "start": {"y0": "1/2", "slope": "1"}}', JSON),
    ("costly slope text", "POST", "/v1/decide",
     b'{"chain": {"lengths": ["5"]}, "start": {"y0": "1/2", "slope": "tan(pi/1000)"}}', JSON),
    ("unknown job", "GET", "/v1/jobs/" + "0" * 64, None, {}),
]


def _tree(root: int) -> list[tuple[int, int]]:
    """``root`` and all its descendants (from /proc), each with its depth below ``root``."""
    children: dict[int, list[int]] = collections.defaultdict(list)
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            children[int(stat.rsplit(")", 1)[1].split()[1])].append(int(entry.name))
    out, todo = [], [(root, 0)]
    while todo:
        pid, depth = todo.pop()
        out.append((pid, depth))
        todo.extend((child, depth + 1) for child in children.get(pid, []))
    return out


def _nice(pid: int) -> int:
    """The nice value of ``pid`` (the 19th field of ``/proc/<pid>/stat``)."""
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[16])


def _sample(root: int, heavy: dict[int, list[float]] | None = None) -> dict[str, int]:
    """Summed RSS (KiB) and open descriptors of ``root``'s process tree; the RSS also of
    the server alone (the supervisor and its server processes, depth <= 1 with
    ``PROCESSES`` > 1) apart from the worker processes below them, which are started,
    recycled and killed (a cancelled job) and so come and go with their own sizes.

    ``heavy`` receives, for each worker of the heavy pool (the Z3 workers: ``nice`` 10
    above the server, ``service.facade.HEAVY_NICE``), its RSS in MiB at each sample."""
    rss = fds = procs = server = 0
    page_kib = os.sysconf("SC_PAGE_SIZE") // 1024
    base = _nice(root)
    for pid, depth in _tree(root):
        try:
            kib = int(Path(f"/proc/{pid}/statm").read_text().split()[1]) * page_kib
            fds += len(os.listdir(f"/proc/{pid}/fd"))
            niced = _nice(pid) - base
        except OSError:
            continue  # it ended meanwhile
        rss += kib
        procs += 1
        if depth <= (1 if PROCESSES > 1 else 0):
            server += kib
        elif heavy is not None and niced >= HEAVY_NICE:
            heavy.setdefault(pid, []).append(kib / 1024)
    return {"rss_kib": rss, "server_rss_kib": server, "workers_rss_kib": rss - server,
            "fds": fds, "processes": procs}


def _recycles(heavy: dict[int, list[float]], alive: set[int], samples: list[dict[str, Any]]
              ) -> dict[str, Any]:
    """What became of the heavy pool's workers: those that ended with their last sampled
    RSS at ``RECYCLE_MB`` or more (recycled after the task that crossed it: the server
    recycles exactly then, and kills only a cancelled or overdue task's worker), and the
    others that ended (killed by a DELETE, or recycled after their 100th task); and the
    most recycles one server process reported (``/healthz``)."""
    ended = {pid: rss for pid, rss in heavy.items() if pid not in alive}
    seen = [s.get("pool_recycled", 0) for s in samples]
    recycled = [round(rss[-1]) for rss in ended.values() if rss[-1] >= RECYCLE_MB]
    return {"recycle_mb": RECYCLE_MB, "heavy_workers_seen": len(heavy),
            "heavy_recycled": len(recycled), "heavy_ended_below": len(ended) - len(recycled),
            "recycled_last_rss_mib": recycled, "healthz_recycled_max": max(seen, default=0),
            "heavy_rss_first_max_last_mib": [[round(r[0]), round(max(r)), round(r[-1])]
                                             for r in heavy.values()],
            "heavy_rss_max_mib": round(max((max(r) for r in heavy.values()), default=0.0))}


class Tally:
    """Requests by (kind, status); ``unanswered`` holds the ones that got no response."""

    def __init__(self) -> None:
        self.counts: collections.Counter[tuple[str, str]] = collections.Counter()
        self.unanswered: collections.Counter[str] = collections.Counter()

    async def call(self, http: httpx.AsyncClient, kind: str, method: str, path: str,
                   **kw: Any) -> httpx.Response | None:
        try:
            r = await http.request(method, path, **kw)
        except httpx.HTTPError as exc:
            self.unanswered[f"{kind}: {type(exc).__name__}"] += 1
            return None
        self.counts[(kind, str(r.status_code))] += 1
        return r


async def _quick(url: str, tally: Tally, stop: float, n: int) -> None:
    async with httpx.AsyncClient(base_url=url, timeout=TIMEOUT_S) as http:
        j = n
        while time.monotonic() < stop:
            j += 1
            spec = {"chain": CHAIN, "start": {"y0": f"{j % HEIGHTS + 1}/{HEIGHTS + 1}",
                                              "slope": "3/7",
                                              "heading": "up"}}
            await tally.call(http, "quick decide", "POST", "/v1/decide", json=spec)


async def _heavy(url: str, tally: Tally, stop: float) -> None:
    async with httpx.AsyncClient(base_url=url, timeout=TIMEOUT_S) as http:
        while time.monotonic() < stop:
            await tally.call(http, "heavy decide", "POST", "/v1/decide", json=HEAVY)


async def _jobs(url: str, tally: Tally, stop: float) -> None:
    n = 0
    async with httpx.AsyncClient(base_url=url, timeout=TIMEOUT_S) as http:
        while time.monotonic() < stop:
            n += 1
            r = await tally.call(http, "prove job", "POST", "/v1/jobs",
                                 json={**PROVE, "steps": 10 + n % 40})
            if r is None or r.status_code not in (200, 202):
                await asyncio.sleep(1.0)
                continue
            location, token = r.headers["location"], r.json().get("token")
            while time.monotonic() < stop + TIMEOUT_S:
                got = await tally.call(http, "job status", "GET", location)
                status = got.json()["status"] if got is not None else "gone"
                if status in ("done", "failed", "cancelled", "gone"):
                    break
                if n % 2 == 0 and status == "running" and token:
                    await tally.call(http, "delete", "DELETE", location,
                                     headers={"X-Pipechain-Token": token})
                    token = None
                await asyncio.sleep(0.25)


async def _bad(url: str, tally: Tally, stop: float) -> None:
    async with httpx.AsyncClient(base_url=url, timeout=TIMEOUT_S) as http:
        n = 0
        while time.monotonic() < stop:
            what, method, path, body, headers = BAD[n % len(BAD)]
            n += 1
            await tally.call(http, f"bad: {what}", method, path, content=body,
                             headers=headers)
            await asyncio.sleep(0.05)


async def _sampler(url: str, root: int, stop: float, samples: list[dict[str, Any]],
                   heavy: dict[int, list[float]]) -> None:
    """Every ``SAMPLE_S``: the process tree's figures, and the heavy pool's counts as one
    server process reports them (``/healthz``'s ``workers``: whichever process answers)."""
    start = time.monotonic()
    async with httpx.AsyncClient(base_url=url, timeout=TIMEOUT_S) as http:
        while True:
            row: dict[str, Any] = {"t_s": round(time.monotonic() - start, 1),
                                   **_sample(root, heavy)}
            with contextlib.suppress(httpx.HTTPError, ValueError, KeyError):
                health = (await http.get("/healthz")).json()
                pool, cache = health["workers"], health["inline"]["answer_cache"] or {}
                row.update({f"pool_{k}": pool[k] for k in ("spawned", "recycled", "killed")})
                row.update({f"cache_{k}": cache.get(k) for k in ("entries", "bytes")})
            samples.append(row)
            if time.monotonic() >= stop:
                return
            await asyncio.sleep(SAMPLE_S)


async def _soak(url: str, root: int, seconds: float
                ) -> tuple[Tally, list[dict[str, Any]], dict[str, Any]]:
    tally = Tally()
    samples: list[dict[str, Any]] = []
    heavy: dict[int, list[float]] = {}
    stop = time.monotonic() + seconds
    await asyncio.gather(*(_quick(url, tally, stop, n) for n in range(QUICK_CONNECTIONS)),
                         _heavy(url, tally, stop), _jobs(url, tally, stop),
                         _bad(url, tally, stop), _sampler(url, root, stop, samples, heavy))
    return tally, samples, _recycles(heavy, {pid for pid, _ in _tree(root)}, samples)


def _flatness(samples: list[dict[str, Any]]) -> dict[str, Any]:
    steady = [s for s in samples if s["t_s"] >= WARMUP_S] or samples
    fifth = max(1, len(steady) // 5)
    first, last = steady[:fifth], steady[-fifth:]
    rss0, rss1 = (statistics.mean(s["rss_kib"] for s in part) for part in (first, last))
    srv0, srv1 = (statistics.mean(s["server_rss_kib"] for s in part) for part in (first, last))
    fds0, fds1 = (statistics.mean(s["fds"] for s in part) for part in (first, last))
    return {"samples": len(samples), "rss_first_mib": rss0 / 1024, "rss_last_mib": rss1 / 1024,
            "rss_max_mib": max(s["rss_kib"] for s in steady) / 1024,
            "rss_growth": rss1 / rss0 - 1, "rss_flat": rss1 <= rss0 * (1 + FLAT_RSS),
            "server_rss_first_mib": srv0 / 1024, "server_rss_last_mib": srv1 / 1024,
            "server_rss_growth": srv1 / srv0 - 1,
            "fds_first": fds0, "fds_last": fds1, "fds_max": max(s["fds"] for s in steady),
            "fds_flat": fds1 <= fds0 + FLAT_FDS,
            "processes_last": steady[-1]["processes"]}


def run(minutes: float = MINUTES) -> dict[str, Any]:
    """The soak's figures (see the module docstring)."""
    port = free_port()
    with tempfile.TemporaryDirectory(prefix="pipechain-soak-") as data:
        proc = start_server(port, data, http="httptools", loop="uvloop", processes=PROCESSES,
                            env={"PIPECHAIN_DECIDE_WALL_S": "5",
                                 "PIPECHAIN_WORKER_RECYCLE_MB": str(RECYCLE_MB)})
        try:
            tally, samples, recycles = asyncio.run(_soak(f"http://127.0.0.1:{port}", proc.pid,
                                               60 * minutes))
        finally:
            proc.terminate()
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
    total = sum(tally.counts.values())
    return {"minutes": minutes, "requests": total, "unanswered": sum(tally.unanswered.values()),
            "unanswered_by_kind": dict(tally.unanswered),
            "by_kind": {f"{k} {s}": n for (k, s), n in sorted(tally.counts.items())},
            **_flatness(samples), **recycles, "series": samples}


def main(minutes: float | None = None) -> None:
    if minutes is None:
        minutes = float(os.environ.get("PIPECHAIN_SOAK_MINUTES", MINUTES))
    figures = run(minutes)
    series = figures.pop("series")
    by_kind = figures.pop("by_kind")
    report("soak", [figures])
    report("soak_requests", [{"kind and status": k, "requests": n} for k, n in by_kind.items()])
    report("soak_series", series)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--minutes", type=float, default=None,
                        help=f"how long (default {MINUTES:g}, or PIPECHAIN_SOAK_MINUTES)")
    main(parser.parse_args().minutes)
