"""The one set of options: engine :class:`Limits` and Z3 :class:`Budgets`, layered.

Every budget is layered the same way, whatever the entry point (CLI, HTTP, a job):

1. the embedded defaults and maxima below (:data:`DEFAULT_BUDGETS`, :data:`MAX_BUDGETS`,
   :data:`DEFAULT_LIMITS`, :data:`MAX_LIMITS`);
2. the environment, ``PIPECHAIN_*`` (:meth:`Bounds.from_env`), which may change a default
   or a maximum;
3. the request (a JSON object such as ``{"timeout_ms": 5000}``, or the CLI's flags), which
   may lower a budget or raise it up to the maximum.  Above the maximum is an
   :class:`~solver.errors.InvalidInput` that names the field.

So the same prove query gets the same Z3 budget from ``pipechain prove`` and from
``POST /v1/prove`` on a server with the same environment.

=============================  ===============================  ===============
variable                       meaning                          default
=============================  ===============================  ===============
``PIPECHAIN_TIMEOUT_MS``       Z3 timeout per check, default    10000
``PIPECHAIN_MAX_TIMEOUT_MS``   Z3 timeout per check, maximum    600000
``PIPECHAIN_RLIMIT``           Z3 rlimit per check, default     50000000
``PIPECHAIN_MAX_RLIMIT``       Z3 rlimit per check, maximum     2000000000
``PIPECHAIN_CROSSINGS``        engine steps, default            100000
``PIPECHAIN_MAX_CROSSINGS``    engine steps, maximum            10000000
``PIPECHAIN_MAX_PIECES``       pieces of one partition          200000
``PIPECHAIN_MAX_TRACE``        bounce points in a trace         100000
=============================  ===============================  ===============

The OpenAPI document states the embedded maxima (a server's environment may lower them).

The engine budget (``crossings``, the ``budget`` option of a decision) counts the exact
steps of the engine in use (docs/model.md, "The budget"): for the accelerated engine (the
default) a live junction crossing, a jump over a repeated pattern or a learnt map, each
covering at least one crossing; for ``PIPECHAIN_ENGINE=reference`` a junction crossing.
The name stays ``crossings`` (the reference's step, and the served schema's word); the
answer's ``crossings`` is always the true crossing count, and an ``undecided`` answer
names the budget that ran out (``{"steps": N}`` or ``{"crossings": N}``).  Steps are what
bound a request's time, so every irrational decision is bounded by its budget; a rational
one by the crossing bound of :func:`solver.engine.crossing_bound`.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping
from dataclasses import dataclass
from decimal import Decimal
from typing import Any

from solver.engine import DEFAULT_BUDGET, MAX_BUDGET
from solver.errors import InvalidInput
from solver.jsonexact import json_integer, shown

__all__ = [
    "DEFAULT_BUDGETS",
    "DEFAULT_LIMITS",
    "MAX_BUDGETS",
    "MAX_LIMITS",
    "Bounds",
    "Budgets",
    "Limits",
    "bounded_int",
]


def bounded_int(value: object, *, where: str, lo: int, hi: int, scope: str = "") -> int:
    """``value`` as an integer in ``[lo, hi]``, or an :class:`InvalidInput` naming ``where``.

    >>> bounded_int(5, where="period", lo=1, hi=64)
    5
    >>> bounded_int(0, where="period", lo=1, hi=64)
    Traceback (most recent call last):
    solver.errors.InvalidInput: period: must be an integer in [1, 64] (got 0)
    >>> bounded_int(4.0, where="period", lo=1, hi=64)   # JSON Schema's integer 4.0
    4
    """
    whole = json_integer(value)
    if whole is None:
        got = shown(value) if isinstance(value, float | Decimal) else repr(value)
        raise InvalidInput(f"must be an integer in [{lo}, {hi}]{scope} (got {got})",
                           field=where)
    if not lo <= whole <= hi:
        raise InvalidInput(f"must be an integer in [{lo}, {hi}]{scope} (got {whole})",
                           field=where)
    return whole


@dataclass(frozen=True)
class Budgets:
    """Z3's budgets for one check: a wall-clock ``timeout_ms`` and a deterministic ``rlimit``.

    A search over several checks (an orbit search) spends ``timeout_ms`` on the whole
    search and ``rlimit`` on each check.
    """

    timeout_ms: int = 10_000
    rlimit: int = 50_000_000

    def as_dict(self) -> dict[str, int]:
        """``{"timeout_ms": ..., "rlimit": ...}``, the JSON of a request and of a task."""
        return {"timeout_ms": self.timeout_ms, "rlimit": self.rlimit}


@dataclass(frozen=True)
class Limits:
    """The engine's limits: its exact steps, ``crossings`` (irrational slopes only; see the
    module docstring for what a step is), the ``pieces``
    of one partition, and the bounce points of a ``trace``.

    ``trace`` is the length a trace gets when one is asked for without a length (the
    CLI's ``--trace``); ``pieces`` is stated here and enforced by the partition.
    """

    crossings: int = DEFAULT_BUDGET
    pieces: int = 200_000
    trace: int = 10_000

    def as_dict(self) -> dict[str, int]:
        return {"crossings": self.crossings, "pieces": self.pieces, "trace": self.trace}


DEFAULT_BUDGETS = Budgets()
MAX_BUDGETS = Budgets(timeout_ms=600_000, rlimit=2_000_000_000)
DEFAULT_LIMITS = Limits()
MAX_LIMITS = Limits(crossings=MAX_BUDGET, pieces=200_000, trace=100_000)

_ENV: dict[tuple[str, str], str] = {
    ("budgets", "timeout_ms"): "PIPECHAIN_TIMEOUT_MS",
    ("max_budgets", "timeout_ms"): "PIPECHAIN_MAX_TIMEOUT_MS",
    ("budgets", "rlimit"): "PIPECHAIN_RLIMIT",
    ("max_budgets", "rlimit"): "PIPECHAIN_MAX_RLIMIT",
    ("limits", "crossings"): "PIPECHAIN_CROSSINGS",
    ("max_limits", "crossings"): "PIPECHAIN_MAX_CROSSINGS",
    ("max_limits", "pieces"): "PIPECHAIN_MAX_PIECES",
    ("max_limits", "trace"): "PIPECHAIN_MAX_TRACE",
}


@dataclass(frozen=True)
class Bounds:
    """Defaults and maxima that a request is overlaid on (layers 1 and 2 of the docstring)."""

    budgets: Budgets = DEFAULT_BUDGETS
    max_budgets: Budgets = MAX_BUDGETS
    limits: Limits = DEFAULT_LIMITS
    max_limits: Limits = MAX_LIMITS

    def __post_init__(self) -> None:
        for kind in ("budgets", "limits"):
            default, maximum = getattr(self, kind), getattr(self, f"max_{kind}")
            for name, value in dataclasses.asdict(default).items():
                top = getattr(maximum, name)
                if value < 1:
                    raise ValueError(f"setting {name} must be >= 1 (got {value})")
                if value > top:
                    raise ValueError(f"setting {name} ({value}) is above max_{name} ({top})")

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None) -> Bounds:
        """The embedded defaults, overlaid by the ``PIPECHAIN_*`` variables of ``env``.

        >>> Bounds.from_env({"PIPECHAIN_TIMEOUT_MS": "5000"}).budgets.timeout_ms
        5000
        """
        env = os.environ if env is None else env
        parts: dict[str, dict[str, int]] = {"budgets": {}, "max_budgets": {}, "limits": {},
                                            "max_limits": {}}
        for (part, name), var in _ENV.items():
            text = env.get(var)
            if text is None or text == "":
                continue
            try:
                parts[part][name] = int(text)
            except ValueError as exc:
                raise ValueError(f"{var} must be an integer (got {text!r})") from exc
        base = cls()
        return cls(**{part: dataclasses.replace(getattr(base, part), **values)
                      for part, values in parts.items()})

    def with_budgets(self, *, default: Budgets, maximum: Budgets) -> Bounds:
        """The same bounds with other Z3 defaults and maxima (a server's settings)."""
        return dataclasses.replace(self, budgets=default, max_budgets=maximum)

    def budgets_for(self, request: Mapping[str, Any] | None, *, where: str = "limits"
                    ) -> Budgets:
        """The request's Z3 budgets: absent members take the defaults; each is checked
        against the maximum, and a fault names ``where.timeout_ms`` / ``where.rlimit``."""
        values = self._overlay(request, where, self.budgets, self.max_budgets)
        return Budgets(**values)

    def limits_for(self, request: Mapping[str, Any] | None, *, where: str = "") -> Limits:
        """The request's engine limits (``crossings``, ``pieces``, ``trace``), checked."""
        return Limits(**self._overlay(request, where, self.limits, self.max_limits))

    def crossings(self, value: object | None, *, where: str = "budget") -> int:
        """A request's engine budget in exact steps (the ``budget`` option), checked."""
        if value is None:
            return self.limits.crossings
        return bounded_int(value, where=where, lo=1, hi=self.max_limits.crossings)

    def trace(self, value: object | None, *, where: str = "trace") -> int | None:
        """A request's trace length (``None``: no trace), checked."""
        if value is None:
            return None
        return bounded_int(value, where=where, lo=0, hi=self.max_limits.trace)

    @staticmethod
    def _overlay(request: Mapping[str, Any] | None, where: str, default: Any, maximum: Any
                 ) -> dict[str, int]:
        names = [f.name for f in dataclasses.fields(default)]
        given = {} if request is None else request
        if not isinstance(given, Mapping):
            raise InvalidInput(f"must be a JSON object (got {type(given).__name__})",
                               field=where)
        unknown = sorted(set(given) - set(names))
        if unknown:
            raise InvalidInput(f"unknown key (allowed: {', '.join(names)})",
                               field=f"{where}.{unknown[0]}" if where else unknown[0])
        out: dict[str, int] = {}
        for name in names:
            path = f"{where}.{name}" if where else name
            value = given.get(name)
            if value is None:
                out[name] = getattr(default, name)
            else:
                out[name] = bounded_int(value, where=path, lo=1, hi=getattr(maximum, name),
                                        scope=" on this server")
        return out
