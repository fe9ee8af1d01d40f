"""Tasks: the solver calls that the service makes, as plain JSON that a worker can run.

A :class:`Task` is built in the server from a validated request (so invalid input is a
422 before any worker is involved) and run by :func:`run_task`, in a worker process or,
for a quick decision, in a thread of the server.  It holds

* ``request``: what the worker parses again (the spec as sent, and the options);
* ``canonical``: the normalized request (:meth:`solver.spec.Spec.canonical`, exact
  number strings) that, with the parameters and the solver's version, makes the
  job key (:meth:`Task.key`).

Solver calls are shaped as in :mod:`cli.commands`; there is no solver logic here.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from functools import cache
from typing import Any

from gmpy2 import mpq

from service.config import Settings
from service.models import Limits, OrbitsRequest, ProveRequest, Spec
from solver.engine import FreeStart
from solver.errors import InvalidInput, InvalidStart, PipeError
from solver.numbers.exact import to_text
from solver.numbers.parse import parse_rational
from solver.spec import Spec as ParsedSpec
from solver.spec import parse_chain, parse_spec

__all__ = ["Task", "claim_task", "decide_task", "orbits_task", "partition_task", "prove_task",
           "render_task", "run_task", "versions"]


@cache
def versions() -> dict[str, str]:
    """The versions that a result depends on: pipechain's and Z3's."""
    import z3

    return {"pipechain": _package_version(), "z3": z3.get_version_string()}


def _package_version() -> str:
    from importlib import metadata

    try:
        return metadata.version("pipechain")
    except metadata.PackageNotFoundError:  # running from a source tree that is not installed
        import tomllib
        from pathlib import Path

        pyproject = Path(__file__).resolve().parent.parent / "pyproject.toml"
        try:
            return str(tomllib.loads(pyproject.read_text())["project"]["version"])
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            return "unknown"


@dataclass(frozen=True)
class Task:
    """One solver call as JSON: ``kind`` is decide, partition, prove or orbits."""

    kind: str
    request: dict[str, Any]
    canonical: dict[str, Any]
    params: dict[str, Any] = field(default_factory=dict)

    def key(self) -> str:
        """sha256 of the canonical request, the parameters and the solver's versions."""
        text = json.dumps({"kind": self.kind, "request": self.canonical, "params": self.params,
                           "versions": versions()}, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def as_json(self) -> dict[str, Any]:
        return {"kind": self.kind, "request": self.request, "canonical": self.canonical,
                "params": self.params}

    @classmethod
    def from_json(cls, obj: dict[str, Any]) -> Task:
        return cls(obj["kind"], obj["request"], obj["canonical"], obj.get("params", {}))


def _parsed(spec: Spec, prefix: str, *, need_y0: bool) -> ParsedSpec:
    try:
        return parse_spec(spec.as_obj(), need_y0=need_y0)
    except PipeError as exc:
        raise exc.at(prefix) from None


def _no_y0(parsed: ParsedSpec, prefix: str, what: str) -> None:
    where = f"{prefix}.start" if prefix else "start"
    if isinstance(parsed.start, FreeStart):
        raise InvalidStart(f"{what} is over entry heights: give slope and heading, not a free "
                           "start", field=f"{where}.point")
    if parsed.start is not None:
        raise InvalidStart(f"must be absent for {what}", field=f"{where}.y0")


def decide_task(spec: Spec, *, budget: int, trace: int | None) -> tuple[Task, ParsedSpec]:
    """A decision; the parsed spec comes back too, so a rational one can run at once."""
    parsed = _parsed(spec, "", need_y0=True)
    params: dict[str, Any] = {"budget": budget, "trace": trace}
    return Task("decide", {"spec": spec.as_obj(), **params}, parsed.canonical(), params), parsed


def partition_task(spec: Spec, *, budget: int, prefix: str = "") -> Task:
    """A partition of all entry heights (the spec has no ``y0``)."""
    parsed = _parsed(spec, prefix, need_y0=False)
    _no_y0(parsed, prefix, "a partition")
    params = {"budget": budget}
    return Task("partition", {"spec": spec.as_obj(), **params}, parsed.canonical(), params)


def limits_of(limits: Limits | None, settings: Settings) -> dict[str, int]:
    """Z3 budgets: the server's defaults, overlaid by the request, within the server's caps."""
    timeout_ms = settings.timeout_ms if limits is None or limits.timeout_ms is None \
        else limits.timeout_ms
    rlimit = settings.rlimit if limits is None or limits.rlimit is None else limits.rlimit
    if timeout_ms > settings.max_timeout_ms:
        raise InvalidInput(f"must be <= {settings.max_timeout_ms} on this server (got "
                           f"{timeout_ms})", field="limits.timeout_ms")
    if rlimit > settings.max_rlimit:
        raise InvalidInput(f"must be <= {settings.max_rlimit} on this server (got {rlimit})",
                           field="limits.rlimit")
    return {"timeout_ms": timeout_ms, "rlimit": rlimit}


def prove_task(req: ProveRequest, settings: Settings) -> Task:
    """A for-all / exists proof, at a fixed rational slope or over a slope range."""
    params: dict[str, Any] = {"quantifier": req.quantifier,
                              "outcomes": sorted(set(req.outcomes)),
                              "limits": limits_of(req.limits, settings)}
    start = req.spec.start
    if req.slope_range is not None:
        lo, hi = (mpq(parse_rational(x, field=f"slope_range[{j}]"))
                  for j, x in enumerate(req.slope_range))
        if not 0 < lo < hi:
            raise InvalidInput("must satisfy 0 < A < B", field="slope_range")
        for name in ("y0", "slope", "angle", "point", "velocity"):
            if getattr(start, name) is not None:
                raise InvalidStart("must be absent when slope_range is given",
                                   field=f"spec.start.{name}")
        try:
            chain = parse_chain(req.spec.chain.model_dump(mode="json"))
        except PipeError as exc:
            raise exc.at("spec") from None
        heading = start.heading or "up"
        params |= {"slope_range": [to_text(lo), to_text(hi)], "steps": req.steps}
        canonical = {"chain": chain.as_json(), "start": {"heading": heading}}
    else:
        if req.steps is not None:
            raise InvalidInput("applies only with slope_range (a fixed slope finds its own "
                               "depth)", field="steps")
        parsed = _parsed(req.spec, "spec", need_y0=False)
        _no_y0(parsed, "spec", "a proof")
        if parsed.field is not None:
            raise InvalidStart("Z3 queries at a fixed slope need a rational slope; give an "
                               "irrational one as a slope range", field="spec.start.slope")
        params |= {"slope_range": None, "steps": None}
        canonical = parsed.canonical()
    request = {"spec": req.spec.as_obj(), **params}
    return Task("prove", request, canonical, params)


def orbits_task(req: OrbitsRequest, settings: Settings) -> Task:
    """A search for trapped periodic orbits of period <= ``req.period``."""
    parsed = _parsed(req.spec, "spec", need_y0=False)
    _no_y0(parsed, "spec", "an orbit search")
    if parsed.field is not None:
        raise InvalidStart("orbit search needs a rational slope", field="spec.start.slope")
    params = {"period": req.period, "limits": limits_of(req.limits, settings)}
    return Task("orbits", {"spec": req.spec.as_obj(), **params}, parsed.canonical(), params)


def render_task(spec: Spec) -> Task:
    """An SVG picture of a spec: its trajectory, or without ``y0`` the partition strip."""
    parsed = _parsed(spec, "", need_y0=False)
    return Task("render", {"spec": spec.as_obj()}, parsed.canonical(), {})


def claim_task(claim_id: str) -> Task:
    """The result of one claim of the proofs_check catalogue (its check runs in a worker)."""
    request = {"claim_id": claim_id}
    return Task("claim", request, request, {})


def _claim(claim_id: str) -> dict[str, Any]:
    from proofs_check import api
    from service.errors import NotFound

    try:
        return api.get_claim(claim_id)
    except KeyError:
        raise NotFound(f"claim {claim_id!r} has no result: the catalogue has no check for it",
                       field="claim_id") from None


def run_task(message: dict[str, Any]) -> dict[str, Any]:
    """Run a task (``Task.as_json()``) and return the solver's JSON answer.

    This is what a worker process calls; it raises :class:`PipeError` for bad input.
    """
    task = Task.from_json(message)
    req = task.request
    if task.kind == "decide":
        from solver.answer import decision_json
        from solver.decide import decide

        return decision_json(decide(req["spec"], budget=req["budget"], trace=req["trace"]))
    if task.kind == "claim":
        return _claim(req["claim_id"])
    if task.kind == "render":
        from solver.render import spec_svg

        return {"svg": spec_svg(req["spec"])}
    if task.kind == "partition":
        from solver.partition import partition, partition_json

        spec = parse_spec(req["spec"], need_y0=False)
        return partition_json(partition(spec.chain, spec.slope, spec.heading,
                                        budget=req["budget"]))
    from solver.smt import Limits as Z3Limits
    from solver.smt import find_orbits, prove

    limits = Z3Limits(**req["limits"])
    if task.kind == "orbits":
        spec = parse_spec(req["spec"], need_y0=False)
        return find_orbits(spec.chain, spec.slope, req["period"], limits=limits).as_json()
    if task.kind == "prove":
        if req["slope_range"] is not None:
            chain = parse_chain(req["spec"]["chain"])
            heading = req["spec"]["start"].get("heading", "up")
            rng = (mpq(req["slope_range"][0]), mpq(req["slope_range"][1]))
            return prove(chain, None, heading, req["outcomes"], quantifier=req["quantifier"],
                         slope_range=rng, steps=req["steps"], limits=limits).as_json()
        spec = parse_spec(req["spec"], need_y0=False)
        return prove(spec.chain, spec.slope, spec.heading, req["outcomes"],
                     quantifier=req["quantifier"], limits=limits).as_json()
    raise InvalidInput(f"unknown task kind {task.kind!r}", field="kind")
