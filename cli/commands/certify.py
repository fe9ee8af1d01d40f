"""``pipechain certify FILE|-``: the independent checker on answers given as JSON Lines.

A thin wrapper of ``python -m certcheck`` (:func:`certcheck.__main__.run_lines`): one
``{"accepted": ..., "reason": ...}`` line per answer, exit status 0 only if every answer
was accepted (and there was at least one), else 1.  The answers are those of
``pipechain partition`` and of ``pipechain prove`` at a fixed slope, which carry their
``spec`` and ``certificate``::

    pipechain partition specs.jsonl | pipechain certify -
"""

from __future__ import annotations

import sys

import click

from cli.params import file_argument

__all__ = ["certify"]


@click.command()
@file_argument(what="answers with spec and certificate")
def certify(file: str) -> int:
    """Re-derive each answer's certificate with the small independent checker (certcheck);
    exit 0 only if every answer is accepted."""
    from certcheck.__main__ import run_lines

    if file == "-":
        return run_lines(sys.stdin, sys.stdout)
    with open(file, encoding="utf-8") as f:
        return run_lines(f, sys.stdout)
