"""The exit statuses of ``pipechain`` (also in ``pipechain --help`` and the README)."""

from __future__ import annotations

__all__ = ["EXIT_HELP", "EXIT_INVALID", "EXIT_IO", "EXIT_OK"]

EXIT_OK = 0
#: an input file that cannot be read, an output that cannot be written (a closed pipe
#: too), or an interruption (Ctrl-C)
EXIT_IO = 1
#: invalid input: a bad spec or input line (its ``{"error": ...}`` printed on its line),
#: a bad option value (the ``{"error": ...}`` line names the option), or a command line
#: click cannot parse (click's usage message on stderr)
EXIT_INVALID = 2

EXIT_HELP = f"""\b
Exit status:
  {EXIT_OK}  every answer was written
  {EXIT_IO}  a file could not be read or written (a closed pipe too), or Ctrl-C
  {EXIT_INVALID}  invalid input: a spec or input line (its {{"error": ...}} on its line), an
     option value ({{"error": ...}} names it), or the command line (usage on stderr)
"""
