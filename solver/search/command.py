"""``pipechain search``: the options, their parsing (at the edge, naming the option), the bar.

With ``-o OUT`` the hits go to ``OUT`` (JSON Lines, progress beside it in
``OUT.progress.json``) and stdout gets one summary line; without it the hits go to
stdout and the summary to stderr.  The progress bar is tqdm's, on stderr.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from gmpy2 import mpq

from solver.engine import DEFAULT_BUDGET
from solver.errors import InvalidInput
from solver.numbers.parse import parse_rational
from solver.search.slopes import parse_slopes
from solver.search.space import SearchSpace, make_space
from solver.search.sweep import DEFAULT_BATCH, sweep
from solver.search.targets import parse_target

__all__ = ["add_arguments", "run", "space_from_args"]

EXAMPLE = """example:
  pipechain search --k 1:2 --lengths 1:6 --denominator 2 --exits end,right \\
      --slopes grid:1/2:3:6 --target some-y0:returned --hits 3 --seed 1 -o hits.jsonl
"""


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``pipechain search`` (see ``pipechain search --help``)."""
    p.epilog = EXAMPLE
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    a = p.add_argument
    a("--target", required=True,
      help="some-y0:O, all-y0:O, not-all-y0:O, y0:Y:O, corner-at:Y or claim:ID; O is an "
           "outcome (exit, returned, corner, trapped, undecided)")
    a("--k", default="1:3", metavar="MIN:MAX", help="number of segments (default 1:3)")
    a("--lengths", default="1:5", metavar="MIN:MAX", help="segment lengths, rationals "
      "(default 1:5)")
    a("--denominator", type=int, default=1, metavar="D",
      help="largest denominator of a length (default 1)")
    a("--exits", default="end", help="comma list of end,left,right (default end)")
    a("--slopes", action="append", metavar="SPEC",
      help="grid:A:B:N, surds, angles:pi/8,pi/5, or a comma list of exact slopes; "
           "repeat to combine (default grid:1/4:4:16)")
    a("--heading", choices=("up", "down", "both"), default="up")
    a("--mode", choices=("random", "enumerate"), default="random")
    a("--seed", type=int, default=0, help="task i is drawn from (seed, i) alone")
    a("--hits", type=int, default=None, metavar="N", help="stop when the output holds N hits")
    a("--seconds", type=float, default=None, metavar="T", help="stop after T seconds")
    a("--tasks", type=int, default=None, metavar="N", help="sweep task indices below N only")
    a("-o", "--output", default=None, metavar="OUT.jsonl",
      help="hits as JSON Lines, with OUT.jsonl.progress.json beside it (default: stdout)")
    a("--resume", action="store_true", help="continue the sweep recorded in --output")
    a("--workers", type=int, default=None, metavar="N",
      help="local worker processes (default: one per core; 0: in this process)")
    a("--scheduler", default=None, metavar="ADDRESS",
      help="run on the Dask distributed cluster at ADDRESS instead (tcp://host:8786)")
    a("--budget", type=int, default=DEFAULT_BUDGET,
      help="junction crossings per run (or partition piece) for an irrational slope")
    a("--batch", type=int, default=DEFAULT_BATCH, help="tasks per unit of work")
    a("--progress", choices=("auto", "always", "never"), default="auto",
      help="the progress bar on stderr (auto: when stderr is a terminal)")


def space_from_args(args: argparse.Namespace) -> SearchSpace:
    """The :class:`SearchSpace` of parsed ``pipechain search`` options."""
    k = _int_range(args.k, "k")
    lengths = _rational_range(args.lengths, "lengths")
    exits = tuple(e.strip() for e in args.exits.split(",") if e.strip())
    headings = ("up", "down") if args.heading == "both" else (args.heading,)
    slopes = parse_slopes(args.slopes or ["grid:1/4:4:16"])
    return make_space(k=k, lengths=lengths, denominator=args.denominator, exits=exits,
                      slopes=slopes, headings=headings, mode=args.mode, seed=args.seed)


def run(args: argparse.Namespace) -> int:
    space = space_from_args(args)
    target = parse_target(args.target)
    out = None if args.output is None else Path(args.output)
    bar = _Bar(args.progress, space, args.tasks)
    echo = None if out is not None else (lambda r: print(json.dumps(r), flush=True))
    try:
        report = sweep(space, target, out=out, resume=args.resume, hits=args.hits,
                       seconds=args.seconds, tasks=args.tasks, workers=args.workers,
                       scheduler=args.scheduler, budget=args.budget, batch=args.batch,
                       on_progress=bar.update, on_hit=echo)
    finally:
        bar.close()
    summary: dict[str, Any] = {**report.as_json(), "target": target.text}
    if out is not None:
        summary["output"] = str(out)
    print(json.dumps(summary), file=sys.stdout if out is not None else sys.stderr, flush=True)
    return 0


class _Bar:
    """tqdm over task indices, made at the first report so a resumed sweep starts part-way."""

    def __init__(self, mode: str, space: SearchSpace, tasks: int | None) -> None:
        self.disable = {"auto": None, "always": False, "never": True}[mode]
        size = space.size
        total = tasks if size is None else (size if tasks is None else min(size, tasks))
        self.total = total if total is not None and total < 10**15 else None
        self.bar: Any = None

    def update(self, next_task: int, hits: int) -> None:
        if self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=self.total, initial=next_task, unit="task", file=sys.stderr,
                            disable=self.disable, dynamic_ncols=True, smoothing=0.1)
        self.bar.set_postfix_str(f"hits={hits}", refresh=False)
        if next_task > self.bar.n:
            self.bar.update(next_task - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _int_range(text: str, field: str) -> tuple[int, int]:
    parts = text.split(":")
    try:
        lo, hi = (int(p) for p in parts) if len(parts) == 2 else (int(text),) * 2
    except ValueError:
        raise InvalidInput(f"must be MIN:MAX with integers (got {text!r})", field=field) from None
    return lo, hi


def _rational_range(text: str, field: str) -> tuple[mpq, mpq]:
    parts = text.split(":")
    if len(parts) == 1:
        parts *= 2
    if len(parts) != 2:
        raise InvalidInput(f"must be MIN:MAX with exact rationals (got {text!r})", field=field)
    lo, hi = (mpq(parse_rational(p.strip(), field=field)) for p in parts)
    return lo, hi
