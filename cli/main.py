"""The ``pipechain`` group and :func:`main`, which turns every outcome into an exit status.

:func:`main` runs click without its standalone handling, so that one place maps
errors to statuses (:mod:`cli.exits`): a :class:`~solver.errors.PipeError` outside a
spec's line (a bad option value, an empty input) is printed as one JSON
``{"error": ...}`` line on stdout with status 2; click's usage errors keep click's
message and status (2); a file that cannot be read or written is status 1, and so is a
closed stdout (``pipechain decide big.jsonl | head -1``), quietly.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

import click

from cli.commands.atlas import atlas, guarantee
from cli.commands.certify import certify
from cli.commands.decide import decide, partition
from cli.commands.queries import orbits, prove
from cli.commands.render import map_, render
from cli.commands.search import search
from cli.commands.serve import serve
from cli.exits import EXIT_HELP, EXIT_INVALID, EXIT_IO, EXIT_OK
from cli.io import print_json
from solver.errors import PipeError

__all__ = ["main", "pipechain"]


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pipechain")
    except PackageNotFoundError:  # run from a source tree that is not installed
        return "unknown"


@click.group(epilog=EXIT_HELP, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(_version(), "--version", prog_name="pipechain",
                      message="%(prog)s %(version)s", help="print the version and exit")
def pipechain() -> None:
    """Exact decisions for a billiard robot in a chain of orthogonal width-1 pipes."""


for command in (decide, partition, prove, orbits, render, map_, search, serve, certify):
    pipechain.add_command(command)
pipechain.add_command(atlas)
pipechain.add_command(guarantee)


def _quiet_stdout() -> None:
    """Point stdout at /dev/null, so the interpreter's last flush does not fail again."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    finally:
        os.close(devnull)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``pipechain`` with ``argv`` (default: ``sys.argv[1:]``); the exit status."""
    try:
        status = pipechain.main(args=None if argv is None else list(argv),
                                prog_name="pipechain", standalone_mode=False)
    except click.ClickException as exc:
        exc.show()
        return exc.exit_code
    except click.Abort:  # Ctrl-C
        print("pipechain: interrupted", file=sys.stderr)
        return EXIT_IO
    except PipeError as exc:
        try:
            print_json({"error": exc.as_dict()})
        except BrokenPipeError:
            _quiet_stdout()
        return EXIT_INVALID
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_IO
    except OSError as exc:
        print(f"pipechain: {exc}", file=sys.stderr)
        return EXIT_IO
    return EXIT_OK if status is None else int(status)


if __name__ == "__main__":
    sys.exit(main())
