"""``pipechain search``: the options, their parsing (at the edge, naming the option), the bar.

``--heading`` is validated by :func:`solver.query.parse_query` (kind ``search``) and
``--budget`` by the layered bounds of :mod:`solver.budgets`, like every other command.

With ``-o OUT`` the hits go to ``OUT`` (JSON Lines, progress beside it in
``OUT.progress.json``) and stdout gets one summary line; without it (or with ``-o -``)
the hits go to stdout and the summary to stderr.  The progress bar is tqdm's, on stderr.
The claim targets of :mod:`proofs_check` are registered with :mod:`sweeps.targets` when
the command starts: sweeps know no claims of their own.
"""

from __future__ import annotations

import contextlib
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

import click

from cli.io import STDIO, print_json
from cli.params import RangeType, output_option
from solver.budgets import DEFAULT_LIMITS, Bounds
from solver.numbers.ranges import Range

if TYPE_CHECKING:
    from sweeps.space import SearchSpace

__all__ = ["register_claim_targets", "search", "space_of"]

EXAMPLE = """\b
Example:
  pipechain search --k 1:2 --lengths 1:6 --denominator 2 --exits end,right \\
      --slopes grid:1/2:3:6 --target some-y0:returned --hits 3 --seed 1 -o hits.jsonl
"""


def _default_batch() -> int:
    from sweeps.sweep import DEFAULT_BATCH  # sweeps are loaded by this command alone

    return DEFAULT_BATCH


def register_claim_targets() -> None:
    """Hand the claim targets of :mod:`proofs_check` to the sweeps (``claim:ID``)."""
    from proofs_check.targets import TARGETS
    from sweeps.targets import register

    for claim_id, check in TARGETS.items():
        register(claim_id, check)


def space_of(*, k: Range, lengths: Range, denominator: int, exits: str,
             slopes: tuple[str, ...], headings: tuple[str, ...], mode: str, seed: int
             ) -> SearchSpace:
    """The :class:`SearchSpace` of the ``pipechain search`` options."""
    from sweeps.slopes import parse_slopes
    from sweeps.space import make_space

    return make_space(k=(int(k.lo), int(k.hi)), lengths=(lengths.lo, lengths.hi),
                      denominator=denominator,
                      exits=tuple(e.strip() for e in exits.split(",") if e.strip()),
                      slopes=parse_slopes(slopes or ("grid:1/4:4:16",)),
                      headings=headings,
                      mode=mode, seed=seed)


@click.command(epilog=EXAMPLE)
@click.option("--target", required=True,
              help="some-y0:O, all-y0:O, not-all-y0:O, y0:Y:O, corner-at:Y or claim:ID; O is "
                   "an outcome (exit, returned, corner, trapped, undecided); or "
                   "network:SHAPE[:OPENING|:free] (t-junction, cross, ring, variable-width: "
                   "docs/networks.md)")
@click.option("--k", type=RangeType(single=True, integer=True), default="1:3",
              show_default=True, help="number of segments, MIN:MAX (or one N)")
@click.option("--lengths", type=RangeType(single=True), default="1:5", show_default=True,
              help="segment lengths, MIN:MAX of exact rationals (or one L)")
@click.option("--denominator", type=int, default=1, metavar="D", show_default=True,
              help="largest denominator of a length")
@click.option("--exits", default="end", show_default=True,
              help="comma list of end, left, right")
@click.option("--slopes", multiple=True, metavar="SPEC",
              help="grid:A:B:N, surds, angles:pi/8,pi/5, or a comma list of exact slopes; "
                   "repeat to combine (default grid:1/4:4:16)")
@click.option("--heading", default="up", metavar="up|down|both", show_default=True,
              help="the heading of each start")
@click.option("--mode", type=click.Choice(["random", "enumerate"]), default="random",
              show_default=True, help="draw chains at random, or enumerate them all in order")
@click.option("--seed", type=int, default=0, show_default=True,
              help="task i is drawn from (seed, i) alone")
@click.option("--hits", type=int, default=None, metavar="N",
              help="stop when the output holds N hits")
@click.option("--seconds", type=float, default=None, metavar="T", help="stop after T seconds")
@click.option("--tasks", type=int, default=None, metavar="N",
              help="sweep task indices below N only")
@output_option(required=False, help="hits as JSON Lines, with OUT.progress.json beside it "
                                    "(default: stdout)")
@click.option("--resume", is_flag=True, help="continue the sweep recorded in --output")
@click.option("--workers", type=int, default=None, metavar="N",
              help="local worker processes (default: one per core; 0: in this process)")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="run on the Dask cluster at ADDRESS instead (tcp://host:8786); needs "
                   "pip install 'pipechain[dask]'")
@click.option("--budget", type=int, default=None,
              help="junction crossings per run (or partition piece) for an irrational slope "
                   f"(default: $PIPECHAIN_CROSSINGS, else {DEFAULT_LIMITS.crossings})")
@click.option("--batch", type=int, default=_default_batch,
              help="tasks per unit of work (default: sweeps.sweep.DEFAULT_BATCH)")
@click.option("--progress", type=click.Choice(["auto", "always", "never"]), default="auto",
              show_default=True,
              help="the progress bar on stderr (auto: when stderr is a terminal)")
def search(target: str, k: Range, lengths: Range, denominator: int, exits: str,
           slopes: tuple[str, ...], heading: str, mode: str, seed: int, hits: int | None,
           seconds: float | None, tasks: int | None, output: str | None, resume: bool,
           workers: int | None, scheduler: str | None, budget: int | None, batch: int,
           progress: str) -> int:
    """Sweep chains x slopes for a target: counterexamples, each a replayable spec.

    Hits go to -o (JSON Lines) and a summary line to stdout; without -o (or with -o -)
    the hits go to stdout and the summary to stderr.
    """
    from solver.query import SearchQuery, parse_query
    from sweeps.sweep import sweep
    from sweeps.targets import parse_target

    bounds = Bounds.from_env()
    query = parse_query({"heading": heading}, kind="search", bounds=bounds)
    assert isinstance(query, SearchQuery)
    crossings = bounds.crossings(budget)
    if target.strip().startswith("network:"):
        return _network_search(target, slopes, query.headings, hits, output, crossings)
    register_claim_targets()
    space = space_of(k=k, lengths=lengths, denominator=denominator, exits=exits,
                     slopes=slopes, headings=query.headings, mode=mode, seed=seed)
    goal = parse_target(target)
    out = None if output in (None, STDIO) else Path(output)
    bar = _Bar(progress, space, tasks)
    echo = None if out is not None else print_json
    try:
        report = sweep(space, goal, out=out, resume=resume, hits=hits, seconds=seconds,
                       tasks=tasks, workers=workers, scheduler=scheduler, budget=crossings,
                       batch=batch, on_progress=bar.update, on_hit=echo)
    finally:
        bar.close()
    summary: dict[str, Any] = {**report.as_json(), "target": goal.text}
    if out is not None:
        summary["output"] = str(out)
    print_json(summary, err=out is None)
    return 0


_NETWORK_OPTIONS = ("slopes", "heading", "hits", "output", "budget", "target", "progress")


def _network_search(target: str, slopes: tuple[str, ...], headings: tuple[str, ...],
                    hits: int | None, output: str | None, budget: int) -> int:
    """``--target network:...``: the network sweeps of :mod:`sweeps.networks`.

    From an opening, one JSON line per slope (where its starts end); from ``free``, one
    line per trapped free start (a replayed network spec), up to ``--hits``.  The chain
    options (``--k``, ``--lengths``, ``--workers``...) do not apply, and are refused
    when given.
    """
    from click.core import ParameterSource

    from sweeps.networks import opening_rows, parse_network_target, trapped_orbits
    from sweeps.slopes import parse_slopes

    ctx = click.get_current_context()
    for name in ctx.params:
        if name not in _NETWORK_OPTIONS \
                and ctx.get_parameter_source(name) is not ParameterSource.DEFAULT:
            raise click.UsageError(f"--{name.replace('_', '-')} does not apply to a network "
                                   "target (it sweeps a named network: --slopes, --heading, "
                                   "--hits, --budget, -o)")
    goal = parse_network_target(target)
    if goal.start == "free":
        lines = trapped_orbits(goal)
    else:
        chosen = [s.as_json() for s in parse_slopes(slopes or ("grid:1/4:4:16",))]
        lines = opening_rows(goal, chosen, headings, budget=budget)
    out = None if output in (None, STDIO) else Path(output)
    written = 0
    with (out.open("w", encoding="utf-8") if out is not None else _stdout()) as sink:
        for line in lines:
            if hits is not None and written >= hits:
                break
            sink.write(json.dumps(line) + "\n")
            written += 1
    summary: dict[str, Any] = {"target": goal.text, "lines": written,
                               "kind": "trapped" if goal.start == "free" else "by-slope"}
    if out is not None:
        summary["output"] = str(out)
    print_json(summary, err=out is None)
    return 0


@contextlib.contextmanager
def _stdout() -> Iterator[TextIO]:
    yield sys.stdout
    sys.stdout.flush()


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
