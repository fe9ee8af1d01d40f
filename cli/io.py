"""Reading specs and writing answers: JSON, a JSON array, or JSON Lines; ``-`` is stdio.

``pipechain decide FILE`` and its siblings read one spec (a JSON object), a JSON array
of specs, or JSON Lines, from a path or ``-`` for stdin, and print one JSON answer per
line in input order.  An invalid spec prints ``{"error": {...}}`` on its line, and the
command exits 2 (:data:`cli.exits.EXIT_INVALID`) if any line was invalid.

:func:`answer_each` is how every spec-reading command answers: it builds the request body
of each spec with the command's flags, validates it with
:func:`solver.query.parse_query` (the HTTP routes' parser, with ``Bounds.from_env()``) and
prints :func:`solver.answer.answer_json`.  A fault in a flag (its field is one of the
flags' names, such as ``budget`` or ``slope_range``) is the same for every spec, so it is
raised once, as the one ``{"error"}`` line of a bad option, instead of on every line.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

from cli.exits import EXIT_INVALID, EXIT_OK
from solver.errors import InvalidInput, PipeError
from solver.jsonexact import loads

__all__ = ["STDIO", "BadJSON", "answer_each", "each", "first_spec", "print_json", "read_specs",
           "read_text", "write_output"]

STDIO = "-"

Answer = Callable[[object], dict[str, Any]]


class BadJSON:
    """A line of input that is not JSON: reported on its line, never fatal."""

    def __init__(self, message: str) -> None:
        self.message = message


def read_specs(text: str) -> Iterator[object]:
    """Yield the specs of a JSON object, a JSON array, or JSON Lines (bad lines as errors).

    >>> list(read_specs('{"a": 1}\\n{"b": 2}'))
    [{'a': 1}, {'b': 2}]
    """
    stripped = text.strip()
    if not stripped:
        return
    try:
        whole = loads(stripped)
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
            yield loads(line)
        except json.JSONDecodeError as exc:
            yield BadJSON(f"line {n} is not JSON: {exc.msg} (column {exc.colno})")


def read_text(path: str) -> str:
    """The whole text of ``path``, or of stdin for ``-``."""
    if path == STDIO:
        return sys.stdin.read()
    return Path(path).read_text(encoding="utf-8")


def print_json(obj: object, *, err: bool = False) -> None:
    """One JSON line on stdout (``err``: stderr), flushed at once."""
    print(json.dumps(obj), file=sys.stderr if err else sys.stdout, flush=True)


def each(path: str, answer: Answer, *, flags: Iterable[str] = ()) -> int:
    """Print ``answer(spec)`` for every spec of ``path``, errors on their line; the status.

    An error whose field starts with one of ``flags`` is a bad option: it is raised.
    """
    fatal = frozenset(flags)
    status = EXIT_OK
    for spec in read_specs(read_text(path)):
        if isinstance(spec, BadJSON):
            out: dict[str, Any] = {"error": {"type": "InvalidJSON", "field": "",
                                             "message": spec.message}}
            status = EXIT_INVALID
        else:
            try:
                out = answer(spec)
            except PipeError as exc:
                if exc.root in fatal:
                    raise
                out = {"error": exc.as_dict()}
                status = EXIT_INVALID
        print_json(out)
    return status


def answer_each(path: str, kind: str | Callable[[object], str], *,
                options: Mapping[str, object] | None = None,
                flags: Mapping[str, object] | Callable[[object], Mapping[str, object]]
                | None = None, flag_names: Iterable[str] | None = None) -> int:
    """Answer every spec of ``path`` as a query of ``kind``; the status.

    ``kind`` may be a function of the spec (``pipechain decide`` reads a network spec
    as kind ``network``, docs/networks.md).

    ``options`` are the flags outside the body (``budget``, ``trace``); ``flags`` are the
    members a flag puts in the body beside the spec (``{"spec": spec, **flags}``, for
    prove and orbits), or None when the body is the spec itself; they too may be a
    function of the spec (``pipechain orbits`` on a network spec), and then
    ``flag_names`` lists the members a bad flag names (an error there is raised, not
    printed on the spec's line).
    """
    from solver.answer import answer_json
    from solver.budgets import Bounds
    from solver.query import parse_query

    bounds = Bounds.from_env()

    def answer(spec: object) -> dict[str, Any]:
        given = flags(spec) if callable(flags) else flags
        body = spec if given is None else {"spec": spec, **given}
        which = kind(spec) if callable(kind) else kind
        return answer_json(parse_query(body, kind=which, options=options, bounds=bounds))

    names = ([*flag_names] if flag_names is not None else ["budget", "limits", "period"]
             if callable(flags) else [*(flags or {})])
    return each(path, answer, flags=[*(options or {}), *names])


def first_spec(path: str) -> object:
    """The first spec of ``path`` (``-``: stdin); ``InvalidInput`` when there is none."""
    for spec in read_specs(read_text(path)):
        if isinstance(spec, BadJSON):
            raise InvalidInput(spec.message, field="")
        return spec
    raise InvalidInput("no spec in the input", field="")


def write_output(path: str, data: str | bytes) -> None:
    """Write ``data`` to ``path``, or to stdout for ``-``."""
    if path != STDIO:
        if isinstance(data, bytes):
            Path(path).write_bytes(data)
        else:
            Path(path).write_text(data, encoding="utf-8")
        return
    if isinstance(data, bytes):
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
    else:
        sys.stdout.write(data)
        sys.stdout.flush()
