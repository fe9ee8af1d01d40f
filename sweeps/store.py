"""The output of a sweep: hits as JSON Lines, and a sidecar progress record for resuming.

``OUT`` holds one JSON object per hit and nothing else, in task order.  Beside it,
``OUT.progress.json`` (see :func:`progress_path`) holds::

    {"format": "pipechain-search-progress/1",
     "header": {"space": {...}, "target": "...", "budget": N},
     "next_task": 120, "hits": 3, "counts": {"hit": 3, "miss": 117, ...},
     "stop": "hits", "seconds": 4.2}

``next_task`` is a watermark: every task below it is done.  Hits are written (and
flushed) before the record is replaced (atomically), so after a crash the file may hold
hits past the watermark, never fewer; resuming starts after the later of the watermark
and the last hit, and cuts a last line left half-written.  A resumed sweep must have the
same header, or it would number different tasks the same.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import IO, Any

from solver.errors import InvalidInput

__all__ = ["FORMAT", "Store", "progress_path"]

FORMAT = "pipechain-search-progress/1"


def progress_path(out: Path) -> Path:
    """``hits.jsonl`` -> ``hits.jsonl.progress.json``."""
    return out.with_name(out.name + ".progress.json")


class Store:
    """Where hits go; open it with :meth:`open`. ``out=None`` keeps hits in memory only."""

    def __init__(self, out: Path | None, header: dict[str, Any], start: int, hits: int,
                 counts: dict[str, int], seconds: float) -> None:
        self.out, self.header = out, header
        self.start, self.hits, self.counts, self.seconds = start, hits, counts, seconds
        self._file: IO[str] | None = None
        if out is not None:
            self._file = out.open("a", encoding="utf-8")

    @classmethod
    def open(cls, out: Path | None, header: dict[str, Any], *, resume: bool) -> Store:
        if out is None:
            if resume:
                raise InvalidInput("--resume needs an output file (-o)", field="resume")
            return cls(None, header, 0, 0, {}, 0.0)
        exists = out.exists() and out.stat().st_size > 0
        if not resume:
            if exists:
                raise InvalidInput(f"{out} exists; pass --resume to continue that sweep, or "
                                   "remove it", field="output")
            out.write_text("", encoding="utf-8")
            return cls(out, header, 0, 0, {}, 0.0)
        if not exists:
            out.write_text("", encoding="utf-8")
            return cls(out, header, 0, 0, {}, 0.0)
        record = _read_progress(out)
        if record.get("header") != header:
            raise InvalidInput(_mismatch(record.get("header"), header), field="resume")
        last, hits = _last_task(out)
        start = max(int(record["next_task"]), last + 1)
        counts = {str(k): int(v) for k, v in record.get("counts", {}).items()}
        counts["hit"] = hits
        return cls(out, header, start, hits, counts, float(record.get("seconds", 0.0)))

    def write(self, record: dict[str, Any]) -> None:
        self.hits += 1
        if self._file is not None:
            self._file.write(json.dumps(record) + "\n")
            self._file.flush()

    def save(self, next_task: int, counts: dict[str, int], *, stop: str | None,
             seconds: float) -> None:
        """Replace the progress record (atomically); ``counts`` are over all runs."""
        if self.out is None:
            return
        path = progress_path(self.out)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps({
            "format": FORMAT, "header": self.header, "next_task": next_task,
            "hits": self.hits, "counts": dict(sorted(counts.items())), "stop": stop,
            "seconds": round(self.seconds + seconds, 3)}) + "\n", encoding="utf-8")
        os.replace(tmp, path)

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


def _read_progress(out: Path) -> dict[str, Any]:
    path = progress_path(out)
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InvalidInput(f"no progress record {path}; cannot resume {out}",
                           field="resume") from None
    except json.JSONDecodeError as exc:
        raise InvalidInput(f"{path} is not JSON: {exc.msg}", field="resume") from exc
    if not isinstance(record, dict) or record.get("format") != FORMAT:
        raise InvalidInput(f"{path} is not a {FORMAT} record", field="resume")
    return record


def _last_task(out: Path) -> tuple[int, int]:
    """(task index of the last hit or -1, number of hits); cuts a half-written last line."""
    data = out.read_bytes()
    keep = data if data.endswith(b"\n") else data[: data.rfind(b"\n") + 1]
    lines = keep.decode("utf-8").splitlines()
    last = -1
    for n, line in enumerate(lines, 1):
        try:
            task = json.loads(line)["task"]
        except (json.JSONDecodeError, KeyError, TypeError):
            raise InvalidInput(f"line {n} of {out} is not a hit record", field="resume") from None
        last = max(last, int(task))
    if len(keep) != len(data):
        with out.open("r+b") as f:
            f.truncate(len(keep))
    return last, len(lines)


def _mismatch(old: object, new: dict[str, Any]) -> str:
    if isinstance(old, dict):
        for key in ("space", "target", "budget"):
            if old.get(key) != new.get(key):
                return (f"the sweep to resume has a different {key} "
                        f"({json.dumps(old.get(key))}, now {json.dumps(new.get(key))})")
    return "the progress record does not describe this sweep"
