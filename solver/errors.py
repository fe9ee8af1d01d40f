"""The one error tree of pipechain.

::

    PipeError
    ├── InvalidInput (ValueError)         bad user input; ``field`` names where
    │   ├── InvalidNumber                 a number text that is not allowed
    │   ├── InvalidChain                  lengths, turns or exit kind
    │   │   └── SelfIntersection          two segments overlap or touch
    │   ├── InvalidNetwork                a network's rectangles or openings
    │   └── InvalidStart                  y0, slope, heading, point, velocity
    ├── LimitReached (RuntimeError)       a stated cap was reached; ``limit`` names it
    ├── SolverFailure (RuntimeError)      Z3 crashed or answered nonsense
    │   └── NotPortable                   a formula has no standard SMT-LIB2 text
    ├── EngineInvariant (AssertionError)  a proven invariant failed: a bug, never a verdict
    └── ReplayMismatch (AssertionError)   a counterexample did not replay: a bug

Every error carries ``field`` (a dotted path such as ``chain.lengths[2]``, or
``""``) and ``message``.  ``as_dict()`` gives the JSON shape used by the CLI and
the service.
"""

from __future__ import annotations

import re
from typing import Any

__all__ = [
    "EngineInvariant",
    "InvalidChain",
    "InvalidInput",
    "InvalidNetwork",
    "InvalidNumber",
    "InvalidStart",
    "LimitReached",
    "NotPortable",
    "PipeError",
    "ReplayMismatch",
    "SelfIntersection",
    "SolverFailure",
]


class PipeError(Exception):
    """Root of every error pipechain raises on purpose."""

    def __init__(self, message: str, *, field: str = "") -> None:
        super().__init__(f"{field}: {message}" if field else message)
        self.message = message
        self.field = field

    def as_dict(self) -> dict[str, Any]:
        return {"type": type(self).__name__, "field": self.field, "message": self.message}

    @property
    def root(self) -> str:
        """The first name of ``field``: the member or option at fault.

        >>> InvalidInput("bad", field="limits.rlimit").root, InvalidInput("x", field="y[2]").root
        ('limits', 'y')
        """
        return re.split(r"[.\[]", self.field, maxsplit=1)[0]

    def at(self, prefix: str) -> PipeError:
        """Return this error with ``prefix`` put in front of its field path."""
        if prefix:
            self.field = f"{prefix}.{self.field}" if self.field else prefix
            self.args = (f"{self.field}: {self.message}",)
        return self


class InvalidInput(PipeError, ValueError):
    """The input is not a valid spec; ``field`` says where."""


class InvalidNumber(InvalidInput):
    """A number text is malformed, too large, or not an allowed kind of number."""


class InvalidChain(InvalidInput):
    """The chain's lengths, turns or exit kind are invalid."""


class SelfIntersection(InvalidChain):
    """Two segments of the chain overlap or touch; ``segments`` names them (1-based)."""

    def __init__(self, first: int, second: int) -> None:
        super().__init__(
            f"segments R{first} and R{second} overlap or touch; the pipe must be a simple polygon",
            field="chain.lengths",
        )
        self.segments = (first, second)

    def as_dict(self) -> dict[str, Any]:
        return {**super().as_dict(), "segments": list(self.segments)}


class InvalidNetwork(InvalidInput):
    """A network's rectangles, openings or constructor numbers are invalid
    (docs/networks.md); ``field`` names the rectangle or opening at fault."""


class InvalidStart(InvalidInput):
    """The start (y0, slope, heading, or a free start's point and velocity) is invalid."""


class LimitReached(PipeError, RuntimeError):
    """A stated cap (pieces of a partition, cells of an atlas, ...) was reached.

    ``limit`` names the cap and its value, so that the answer can say which one it was.
    """

    def __init__(self, message: str, *, limit: dict[str, int]) -> None:
        super().__init__(message)
        self.limit = limit

    def as_dict(self) -> dict[str, Any]:
        return {**super().as_dict(), "limit": dict(self.limit)}


class EngineInvariant(PipeError, AssertionError):
    """An invariant that the code proves (such as the crossing bound) failed: a bug.

    It is never caught as a limit or turned into a verdict.
    """


class SolverFailure(PipeError, RuntimeError):
    """The SMT solver failed in a way that is not an honest ``unknown``."""


class NotPortable(SolverFailure):
    """A Z3 formula uses a symbol outside standard SMT-LIB2, so a second solver cannot read it."""


class ReplayMismatch(PipeError, AssertionError):
    """A solver model did not replay in the engine. This is a bug, and is reported as one."""
