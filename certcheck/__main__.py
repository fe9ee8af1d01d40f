"""``python -m certcheck FILE|-``: check answers given as JSON Lines.

Prints one ``{"accepted": ..., "reason": ...}`` line per answer; the exit status is 0
only if every answer was accepted (and there was at least one).
"""

from __future__ import annotations

import json
import sys
from typing import IO

from certcheck import Result, check

__all__ = ["main", "run_lines"]


def run_lines(stream: IO[str], out: IO[str]) -> int:
    """Check each non-blank line of ``stream``; return the exit status (0: all accepted)."""
    seen, ok = 0, True
    for line in stream:
        if not line.strip():
            continue
        seen += 1
        try:
            answer = json.loads(line)
            result = check(answer) if isinstance(answer, dict) else \
                Result(False, "rejected: an answer must be a JSON object")
        except json.JSONDecodeError as exc:
            result = Result(False, f"rejected: not JSON ({exc.msg})")
        ok = ok and result.accepted
        out.write(json.dumps(result.as_json()) + "\n")
    return 0 if ok and seen else 1


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        sys.stderr.write("usage: python -m certcheck FILE|-\n")
        return 2
    if args[0] == "-":
        return run_lines(sys.stdin, sys.stdout)
    with open(args[0], encoding="utf-8") as f:
        return run_lines(f, sys.stdout)


if __name__ == "__main__":
    sys.exit(main())
