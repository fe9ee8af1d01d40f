"""Tasks: the solver calls that the service makes, as plain JSON that a worker can run.

A :class:`WorkerTask` is built in the server from a query that :func:`solver.query.parse_query`
validated (so invalid input is a 422 before any worker is involved) and run by
:func:`run_worker_task`, in a worker process or, for a quick decision, in a thread of the server.
It holds

* ``request``: what the worker parses again, with the same ``parse_query`` (the spec as
  sent, and the resolved options);
* ``canonical``: the normalized request (:meth:`solver.spec.Spec.canonical`, exact
  number strings) that, with the parameters and the solver's version, makes the
  job key (:meth:`WorkerTask.key`).

The answer's JSON comes from :func:`solver.answer.answer_json`, the builder the CLI uses
too; there is no solver logic here.
"""

from __future__ import annotations

import functools
import hashlib
import json
import signal
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from typing import Any

from solver.answer import answer_json, atlas_map
from solver.budgets import Bounds, Budgets
from solver.errors import InvalidInput, LimitReached
from solver.networks.render import network_spec_svg
from solver.networks.spec import is_network_spec
from solver.numbers.exact import to_text
from solver.query import (
    AtlasQuery,
    DecideQuery,
    GuaranteeQuery,
    NetworkDecideQuery,
    OrbitsQuery,
    PartitionQuery,
    ProveQuery,
    Query,
    RenderQuery,
    parse_query,
)

__all__ = ["WorkerTask", "atlas_task", "claim_task", "decide_task", "orbits_task",
           "parse_message", "partition_task", "prove_task", "render_task", "run_worker_task",
           "versions"]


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
class WorkerTask:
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
    def from_json(cls, obj: dict[str, Any]) -> WorkerTask:
        return cls(obj["kind"], obj["request"], obj["canonical"], obj.get("params", {}))


def decide_task(query: DecideQuery, spec: object) -> WorkerTask:
    """A decision of ``query`` (parsed from the body ``spec`` by :func:`parse_query`)."""
    params: dict[str, Any] = {"budget": query.crossings, "trace": query.trace}
    return WorkerTask("decide", {"spec": spec, **params}, query.spec.canonical(), params)


def partition_task(query: PartitionQuery, spec: object) -> WorkerTask:
    """A partition of all entry heights (the spec has no ``y0``)."""
    params = {"budget": query.crossings}
    return WorkerTask("partition", {"spec": spec, **params}, query.spec.canonical(), params)


def prove_task(query: ProveQuery, body: Mapping[str, Any]) -> WorkerTask:
    """A for-all / exists proof, at a fixed rational slope or over a slope range."""
    rng = query.slope_range
    params: dict[str, Any] = {
        "quantifier": query.quantifier, "outcomes": list(query.outcomes),
        "limits": query.budgets.as_dict(),
        "slope_range": None if rng is None else [to_text(rng[0]), to_text(rng[1])],
        "steps": query.steps}
    if query.method is not None:  # absent at a fixed slope, so those keys are unchanged
        params |= {"method": query.method, "budget": query.cells}
    return WorkerTask("prove", {"spec": body["spec"], **params}, query.canonical, params)


def orbits_task(query: OrbitsQuery, body: Mapping[str, Any]) -> WorkerTask:
    """A search for trapped periodic orbits of period <= ``query.period``."""
    params = {"period": query.period, "limits": query.budgets.as_dict()}
    return WorkerTask("orbits", {"spec": body["spec"], **params}, query.spec.canonical(), params)


def atlas_task(query: AtlasQuery, *, picture: bool = False) -> WorkerTask:
    """An atlas of a slope range, or (a :class:`GuaranteeQuery`) its guarantee; with
    ``picture``, the exact escape map drawn from the atlas (kind ``atlas_map``)."""
    kind = "atlas_map" if picture else (
        "guarantee" if isinstance(query, GuaranteeQuery) else "atlas")
    params = {"slopes": [to_text(query.slopes[0]), to_text(query.slopes[1])],
              "budget": query.budget}
    return WorkerTask(kind, {"spec": query.canonical, **params}, query.canonical, params)


def render_task(query: RenderQuery, spec: object) -> WorkerTask:
    """An SVG picture of a spec: its trajectory, or without ``y0`` the partition strip."""
    return WorkerTask("render", {"spec": spec}, query.spec.canonical(), {})


def claim_task(claim_id: str) -> WorkerTask:
    """The result of one claim of the proofs_check catalogue (its check runs in a worker)."""
    request = {"claim_id": claim_id}
    return WorkerTask("claim", request, request, {})


def parse_message(body: object, *, kind: str, options: dict[str, object], where: str,
                  bounds: Bounds, cpu_s: float, field: str) -> dict[str, Any]:
    """A task that parses a request in a worker (:func:`parse_query` with the server's
    ``bounds``) within ``cpu_s`` of the worker's CPU time (past it, a
    :class:`~solver.errors.LimitReached` naming ``field``) and answers ``{"query": the
    Query}``: the worker pool's pipe pickles it, so this task is only for a pool's
    synchronous call, never a stored job."""
    return {"kind": "parse", "request": {"body": body, "kind": kind, "options": options,
                                         "where": where, "bounds": bounds, "cpu_s": cpu_s,
                                         "field": field},
            "canonical": {}, "params": {}}


class _OutOfTime(BaseException):
    """Raised by the CPU-time alarm into a parse (a BaseException: no ``except Exception``
    of sympy's swallows it)."""


def _cpu_bounded(call: Callable[[], Query], seconds: float, field: str) -> Query:
    """``call()`` within ``seconds`` of this process's CPU time (``ITIMER_PROF``: time
    waiting for a core on a loaded machine does not count), else ``LimitReached``."""
    def out_of_time(signum: int, frame: object) -> None:
        raise _OutOfTime

    previous = signal.signal(signal.SIGPROF, out_of_time)
    try:
        try:
            signal.setitimer(signal.ITIMER_PROF, seconds)
            return call()
        finally:
            signal.setitimer(signal.ITIMER_PROF, 0)
    except _OutOfTime:
        exc = LimitReached(
            f"parsing the number took more than {seconds:g} s of a worker's CPU time "
            "(PIPECHAIN_PARSE_WALL_S): it is too costly to represent exactly on this "
            "server", limit={"parse_wall_ms": round(seconds * 1000)})
        exc.field = field
        raise exc from None
    finally:
        signal.signal(signal.SIGPROF, previous)


def _claim(claim_id: str) -> dict[str, Any]:
    from proofs_check import api
    from service.errors import NotFound

    try:
        return api.get_claim(claim_id)
    except KeyError:
        raise NotFound(f"claim {claim_id!r} has no result: the catalogue has no check for it",
                       field="claim_id") from None


def _query(task: WorkerTask) -> Query:
    """Parse a task's request again, in the worker, through the same edge parser.

    The Z3 budgets were resolved in the server (its maxima applied); here they are taken as
    they are.
    """
    req = task.request
    if task.kind in ("decide", "render") and is_network_spec(req["spec"]):
        given: dict[str, object] = {k: req[k] for k in ("budget", "trace") if k in req}
        return parse_query(req["spec"], kind="network", options=given, bounds=_bounds())
    if task.kind == "partition" and is_network_spec(req["spec"]):
        return parse_query(req["spec"], kind="network_partition",
                           options={"budget": req.get("budget")}, bounds=_bounds())
    if task.kind == "orbits" and is_network_spec(req["spec"]):
        return parse_query(req, kind="network_orbits", bounds=_bounds())
    if task.kind in ("atlas", "prove") and is_network_spec(req["spec"]):
        return parse_query(req, kind=f"network_{task.kind}", bounds=_bounds())
    if task.kind in ("decide", "partition"):
        options: dict[str, object] = {k: req[k] for k in ("budget", "trace") if k in req}
        return parse_query(req["spec"], kind=task.kind, options=options, bounds=_bounds())
    if task.kind == "render":
        return parse_query(req["spec"], kind="render")
    if task.kind in ("atlas", "guarantee", "atlas_map"):
        return parse_query(req, kind="atlas" if task.kind == "atlas_map" else task.kind)
    budgets = Budgets(**req["limits"])
    body = {k: v for k, v in req.items() if k != "limits"}
    return parse_query(body, kind=task.kind,
                       bounds=_bounds().with_budgets(default=budgets, maximum=budgets))


@cache
def _bounds() -> Bounds:
    return Bounds.from_env()


def run_worker_task(message: dict[str, Any]) -> dict[str, Any]:
    """Run a task (``WorkerTask.as_json()``) and return the solver's JSON answer.

    This is what a worker process calls; it raises :class:`PipeError` for bad input.
    """
    task = WorkerTask.from_json(message)
    if task.kind == "parse":
        r = task.request
        return {"query": _cpu_bounded(functools.partial(
            parse_query, r["body"], kind=r["kind"], options=r["options"], bounds=r["bounds"],
            where=r["where"]), r["cpu_s"], r["field"])}
    if task.kind == "claim":
        return _claim(task.request["claim_id"])
    if task.kind not in ("decide", "partition", "render", "prove", "orbits", "atlas",
                         "guarantee", "atlas_map"):
        raise InvalidInput(f"unknown task kind {task.kind!r}", field="kind")
    query = _query(task)
    if task.kind == "atlas_map":
        assert isinstance(query, AtlasQuery)
        return atlas_map(query)
    if task.kind == "render" and isinstance(query, NetworkDecideQuery):
        return {"svg": network_spec_svg(query.spec, budget=query.events, trace_cap=query.trace)}
    return answer_json(query)
