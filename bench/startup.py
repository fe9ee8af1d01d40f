"""``pipechain decide`` from process start to its first answer, rational and quadratic.

Each run is a fresh ``python -m cli decide FILE`` (the ``pipechain`` entry point) on the
README chain; the figure is the child's CPU time (user + system, from
``RUSAGE_CHILDREN``), which other work on a shared machine inflates less than the wall
time (also reported).  Interleaved rounds, medians of ``ROUNDS``.  The issue's goal:
under 0.2 s.  ``imports_sympy`` says whether the process loaded sympy: it should not for
a rational slope, nor for one in a quadratic field, which the parser's fast path reads
(:mod:`solver.numbers.surds`).  ``PIPECHAIN_BENCH_TREE`` runs the command
from another source tree (to time an older checkout the same way).
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.common import report

ROUNDS = 7
CHAIN = {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"}
SPECS = {t: {"chain": CHAIN, "start": {"y0": "1/3", "slope": t, "heading": "up"}}
         for t in ("3/2", "sqrt(2)", "1+sqrt(2)", "(1+sqrt(5))/2", "sqrt(8)/3")}
_PROBE = ("import sys, runpy; sys.argv = ['pipechain', 'decide', sys.argv[1]];"
          " from cli.main import main; status = main(sys.argv[1:]);"
          " print('sympy' in sys.modules, file=sys.stderr); sys.exit(status)")


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _once(path: Path, *, probe: bool = False) -> tuple[float, float, str]:
    argv = ([sys.executable, "-c", _PROBE, str(path)] if probe
            else [sys.executable, "-m", "cli", "decide", str(path)])
    c0, t0 = _children_cpu(), time.perf_counter()
    out = subprocess.run(argv, check=True, capture_output=True, text=True,
                         cwd=os.environ.get("PIPECHAIN_BENCH_TREE") or None)
    return _children_cpu() - c0, time.perf_counter() - t0, out.stderr.strip() or out.stdout


def _rows() -> list[dict[str, object]]:
    with tempfile.TemporaryDirectory() as tmp:
        paths: dict[str, Path] = {}
        for t, spec in SPECS.items():
            paths[t] = Path(tmp) / f"{len(paths)}.json"
            paths[t].write_text(json.dumps(spec))
        cpu: dict[str, list[float]] = {t: [] for t in SPECS}
        wall: dict[str, list[float]] = {t: [] for t in SPECS}
        answers = {}
        for _ in range(ROUNDS):  # interleaved
            for t, path in paths.items():
                c, w, out = _once(path)
                cpu[t].append(c)
                wall[t].append(w)
                answers[t] = json.loads(out)["outcome"]
        return [{"slope": t, "outcome": answers[t], "cpu_seconds": statistics.median(cpu[t]),
                 "wall_seconds": statistics.median(wall[t]),
                 "imports_sympy": _once(paths[t], probe=True)[2]} for t in SPECS]


def main() -> None:
    report("cli_startup", _rows())


if __name__ == "__main__":
    main()
