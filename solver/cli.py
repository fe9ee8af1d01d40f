"""The ``pipechain`` command line.

``pipechain decide FILE`` reads one spec (a JSON object), a JSON array of specs, or
JSON Lines, from a path or ``-`` for stdin, and prints one JSON result per line in
input order.  An invalid spec prints ``{"error": {...}}`` on its line, and the
process exits 2 if any line was invalid.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Iterator
from typing import Any

from solver.errors import PipeError

__all__ = ["main", "read_specs"]

EXIT_INVALID = 2


class _BadJSON:
    """A line of input that is not JSON: reported on its line, never fatal."""

    def __init__(self, message: str) -> None:
        self.message = message


def read_specs(text: str) -> Iterator[object]:
    """Yield the specs of a JSON object, a JSON array, or JSON Lines (bad lines as errors)."""
    stripped = text.strip()
    if not stripped:
        return
    try:
        whole = json.loads(stripped)
    except json.JSONDecodeError:
        whole = None
    else:
        if isinstance(whole, list):
            yield from whole
        else:
            yield whole
        return
    for n, line in enumerate(stripped.splitlines(), 1):
        if not line.strip():
            continue
        try:
            yield json.loads(line)
        except json.JSONDecodeError as exc:
            yield _BadJSON(f"line {n} is not JSON: {exc.msg} (column {exc.colno})")


def _read(path: str) -> str:
    if path == "-":
        return sys.stdin.read()
    with open(path, encoding="utf-8") as f:
        return f.read()


def _each(path: str, answer: Callable[[object], dict[str, Any]]) -> int:
    status = 0
    for spec in read_specs(_read(path)):
        if isinstance(spec, _BadJSON):
            out: dict[str, Any] = {"error": {"type": "InvalidJSON", "field": "",
                                             "message": spec.message}}
            status = EXIT_INVALID
        else:
            try:
                out = answer(spec)
            except PipeError as exc:
                out = {"error": exc.as_dict()}
                status = EXIT_INVALID
        print(json.dumps(out), flush=True)
    return status


def _decide(args: argparse.Namespace) -> int:
    from solver.answer import decision_json
    from solver.decide import decide

    def answer(spec: object) -> dict[str, Any]:
        return decision_json(decide(spec, budget=args.budget,
                                    trace=args.trace_cap if args.trace else None))

    return _each(args.file, answer)


def _serve(args: argparse.Namespace) -> int:
    import os

    import uvicorn

    port = args.port if args.port is not None else int(os.environ.get("PORT", "8000"))
    # a line per request costs about a third of a quick decision's time; opt in
    access_log = args.access_log or os.environ.get("PIPECHAIN_ACCESS_LOG", "") == "1"
    uvicorn.run("service.app:app", host=args.host, port=port, log_level="info",
                access_log=access_log)
    return 0


def _parser() -> argparse.ArgumentParser:
    from solver.engine import DEFAULT_BUDGET

    p = argparse.ArgumentParser(prog="pipechain", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)

    d = sub.add_parser("decide", help="decide the outcome of each spec")
    d.add_argument("file", help="a JSON / JSON Lines file, or - for stdin")
    d.add_argument("--trace", action="store_true", help="add the bounce points")
    d.add_argument("--trace-cap", type=int, default=10_000, help="at most this many points")
    d.add_argument("--budget", type=int, default=DEFAULT_BUDGET,
                   help="junction crossings allowed for an irrational slope")
    d.set_defaults(run=_decide)

    s = sub.add_parser("serve", help="start the HTTP service")
    s.add_argument("--host", default="127.0.0.1")
    s.add_argument("--port", type=int, default=None, help="default: $PORT or 8000")
    s.add_argument("--access-log", action="store_true",
                   help="log every request (also PIPECHAIN_ACCESS_LOG=1)")
    s.set_defaults(run=_serve)

    _add_more(sub)
    return p


def _add_more(sub: Any) -> None:
    """Subcommands that live next to their solver module."""
    from solver import cli_more, cli_render

    cli_more.register(sub, _each)
    cli_render.register(sub)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return int(args.run(args))
    except PipeError as exc:
        print(json.dumps({"error": exc.as_dict()}), flush=True)
        return EXIT_INVALID
    except (OSError, KeyboardInterrupt) as exc:
        print(f"pipechain: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
