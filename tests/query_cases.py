"""One table of good and bad queries per kind, shared by the parse_query and HTTP tests.

A :class:`Case` is a request (``body``, and ``options`` outside the body: the query string
or the CLI's flags) and what ``parse_query`` must make of it: for a bad one the exact
``field`` and ``message`` of the error, for a good one a check of the query.  The HTTP and
CLI test (``tests/integration/test_edge_agreement.py``) sends the same requests to the
routes and to the ``pipechain`` commands and expects the same error, field for field and
word for word, and the same answer.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from gmpy2 import mpq

from solver.query import ALGEBRAIC_STEPS

CHAIN = {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"}
ONE = {"lengths": ["5"], "turns": [], "exit": "right"}
SPEC = {"chain": CHAIN, "start": {"y0": "1/3", "slope": "3/2", "heading": "up"}}
NO_Y0 = {"chain": ONE, "start": {"slope": "1", "heading": "up"}}
FREE = {"chain": CHAIN, "start": {"point": ["5/2", "1/3"], "velocity": ["1", "1"]}}
SIDEWAYS = {"heading": "sideways"}
# circular joints (docs/joints.md): decided and drawn with a y0; every other query refuses them
JOINTED = {**CHAIN, "joints": [{"inner_radius": "1/2"}]}
JOINT_SPEC = {"chain": JOINTED, "start": {"y0": "1/3", "slope": "sqrt(2)", "heading": "up"}}
JOINT_NO_Y0 = {"chain": JOINTED, "start": {"slope": "1", "heading": "up"}}
CIRCULAR_ONLY = ("circular joints are decided by 'decide' and drawn by 'render' with a y0 only "
                 "(not yet by partitions, proofs, orbits, atlases or maps)")
MAX_CROSSINGS = 10_000_000


@dataclass(frozen=True)
class Case:
    """A request of ``kind`` and the expected outcome of parsing it."""

    name: str
    kind: str
    body: Any
    options: dict[str, Any] = field(default_factory=dict)
    error: tuple[str, str] | None = None          # (field, message) of a bad request
    check: Callable[[Any], bool] | None = None    # a property of a good request's query

    @property
    def id(self) -> str:
        return f"{self.kind}-{self.name}"


def _prove(**members: Any) -> dict[str, Any]:
    return {"spec": NO_Y0, "quantifier": "exists", "outcomes": ["exit"], **members}


def _range(start: dict[str, Any], rng: list[str] | None = None, **members: Any
           ) -> dict[str, Any]:
    return _prove(spec={"chain": ONE, "start": start}, slope_range=rng or ["1", "2"],
                  **members)


ATLAS_SPEC = {"chain": ONE, "start": {"heading": "up"}}
T_RANGE = {"network": {"t_junction": {"bar": 5, "stem": 2}},
           "start": {"opening": "west", "heading": "up"}}


def _atlas(**members: Any) -> dict[str, Any]:
    return {"spec": ATLAS_SPEC, "slopes": ["1", "2"], **members}


HEADING = "must be 'up' or 'down' (got 'sideways')"
START_KEYS = "unknown key (allowed: angle, heading, point, slope, velocity, y0)"
SPEC_KEYS = "unknown key (allowed: chain, start)"
ONE_SLOPE = "give exactly one of 'slope' and 'angle'"
FRACTIONAL = "the JSON number {} is not an integer; give an exact string such as \"0.1\""

CASES: tuple[Case, ...] = (
    # -- decide ------------------------------------------------------------------------------
    Case("good", "decide", SPEC, check=lambda q: q.spec.heading == "up" and q.trace is None),
    Case("good-options", "decide", SPEC, {"budget": 5, "trace": 3},
         check=lambda q: (q.crossings, q.trace) == (5, 3)),
    Case("no-null-in-a-start", "decide",
         {"chain": CHAIN, "start": {"y0": "1/3", "slope": "3/2", "angle": None}},
         error=("start.angle", "must not be null (leave the member out)")),
    Case("no-null-heading", "decide",
         {"chain": CHAIN, "start": {"y0": "1/3", "slope": "3/2", "heading": None}},
         error=("start.heading", "must not be null (leave the member out)")),
    Case("bad-heading", "decide", {"chain": CHAIN, "start": {**SPEC["start"], **SIDEWAYS}},
         error=("start.heading", HEADING)),
    Case("unknown-key", "decide", {**SPEC, "extra": 1}, error=("extra", SPEC_KEYS)),
    Case("unknown-start-key", "decide",
         {"chain": CHAIN, "start": {**SPEC["start"], "speed": 1}},
         error=("start.speed", "unknown key (allowed: angle, heading, slope, y0)")),
    Case("missing-slope", "decide", {"chain": CHAIN, "start": {"y0": "1/3"}},
         error=("start.slope", ONE_SLOPE)),
    Case("missing-start", "decide", {"chain": CHAIN}, error=("start", "is required")),
    Case("y0-out-of-range", "decide", {"chain": CHAIN, "start": {"y0": "3/2", "slope": "1"}},
         error=("start.y0", "must satisfy 0 < y0 < 1 (got 3/2)")),
    Case("not-an-object", "decide", [1, 2], error=("", "must be a JSON object (got list)")),
    Case("budget-zero", "decide", SPEC, {"budget": 0},
         error=("budget", f"must be an integer in [1, {MAX_CROSSINGS}] (got 0)")),
    Case("budget-text", "decide", SPEC, {"budget": "lots"},
         error=("budget", f"must be an integer in [1, {MAX_CROSSINGS}] (got 'lots')")),
    Case("negative-trace", "decide", SPEC, {"trace": -1},
         error=("trace", "must be an integer in [0, 100000] (got -1)")),
    Case("joints", "decide", JOINT_SPEC,
         check=lambda q: q.spec.joints is not None and q.spec.joints.radii == (mpq(1, 2),)),
    Case("joints-rational", "decide",
         {"chain": JOINTED, "start": {"y0": "1/3", "slope": "3/4"}}, {"trace": 4},
         check=lambda q: q.spec.joints is not None and q.trace == 4),
    Case("joints-all-square", "decide", {**SPEC, "chain": {**CHAIN, "joints": ["square"]}},
         check=lambda q: q.spec.joints is None),
    Case("joints-negative-radius", "decide",
         {**JOINT_SPEC, "chain": {**CHAIN, "joints": [{"inner_radius": "-1"}]}},
         error=("chain.joints[0].inner_radius", "must be >= 0 (got -1)")),
    Case("joints-wrong-count", "decide",
         {**JOINT_SPEC, "chain": {**CHAIN, "joints": ["square", "square"]}},
         error=("chain.joints", "a chain of 2 segments needs 1 joints (got 2)")),
    Case("joints-bad-entry", "decide",
         {**JOINT_SPEC, "chain": {**CHAIN, "joints": ["round"]}},
         error=("chain.joints[0]", "must be 'square' or {\"inner_radius\": r}")),
    Case("joints-too-short", "decide",
         {**JOINT_SPEC, "chain": {**CHAIN, "joints": [{"inner_radius": "5"}]}},
         error=("chain.lengths[0]", "must be >= 6 to carry its joints (the straight part "
                                    "between them would be -1; got 5)")),
    Case("joints-free-start", "decide",
         {"chain": JOINTED, "start": {"point": ["5/2", "1/3"], "velocity": ["1", "1"]}},
         check=lambda q: q.spec.joints is not None and q.spec.start.point == (mpq(5, 2),
                                                                            mpq(1, 3))),
    Case("joints-free-start-in-a-joint", "decide",
         {"chain": JOINTED, "start": {"point": ["4", "1/2"], "velocity": ["1", "1"]}},
         error=("start.point", "must lie in a straight part or a square junction of the pipe: "
                               "a free start in or beside a circular joint is not supported "
                               "yet")),
    # a JSON number with a zero fractional part is an integer (JSON Schema's reading)
    Case("integral-float-lengths", "decide",
         {"chain": {**CHAIN, "lengths": [5.0, 3.0]}, "start": SPEC["start"]},
         check=lambda q: q.spec.chain.lengths == (mpq(5), mpq(3))),
    Case("fractional-float-length", "decide",
         {"chain": {**CHAIN, "lengths": [5.5, "3"]}, "start": SPEC["start"]},
         error=("chain.lengths[0]", FRACTIONAL.format("5.5"))),
    Case("fractional-float-slope", "decide",
         {"chain": CHAIN, "start": {"y0": "1/3", "slope": 1.5}},
         error=("start.slope", FRACTIONAL.format("1.5"))),
    # -- partition ---------------------------------------------------------------------------
    Case("joints", "partition", JOINT_NO_Y0, error=("chain.joints", CIRCULAR_ONLY)),
    Case("good", "partition", NO_Y0, {"budget": 7}, check=lambda q: q.crossings == 7),
    Case("y0-given", "partition", SPEC, error=("start.y0", "must be absent for a partition")),
    Case("free-start", "partition", FREE,
         error=("start.point", "a partition is over entry heights: give slope and heading, "
                               "not a free start")),
    Case("bad-heading", "partition", {"chain": ONE, "start": {"slope": "1", **SIDEWAYS}},
         error=("start.heading", HEADING)),
    Case("unknown-key", "partition", {**NO_Y0, "y0": "1/2"}, error=("y0", SPEC_KEYS)),
    # -- render ------------------------------------------------------------------------------
    Case("good", "render", SPEC, check=lambda q: q.spec.start is not None),
    Case("good-strip", "render", NO_Y0, check=lambda q: q.spec.start is None),
    Case("bad-heading", "render", {"chain": ONE, "start": {"slope": "1", **SIDEWAYS}},
         error=("start.heading", HEADING)),
    Case("unknown-chain-key", "render", {**NO_Y0, "chain": {**ONE, "width": 2}},
         error=("chain.width", "unknown key (allowed: exit, joints, lengths, turns)")),
    Case("joints", "render", JOINT_SPEC, check=lambda q: q.spec.joints is not None),
    Case("joints-strip", "render", JOINT_NO_Y0,
         error=("chain.joints", "the partition strip (a render without start.y0) is not drawn "
                                "with circular joints yet: give start.y0 to draw the "
                                "trajectory")),
    # -- prove, a fixed slope ----------------------------------------------------------------
    Case("joints", "prove", _prove(spec=JOINT_NO_Y0),
         error=("spec.chain.joints", CIRCULAR_ONLY)),
    Case("joints-range", "prove",
         _prove(spec={"chain": JOINTED, "start": {}}, slope_range=["1", "2"]),
         error=("spec.chain.joints", CIRCULAR_ONLY)),
    Case("good", "prove", _prove(outcomes=["exit", "corner", "exit"]),
         check=lambda q: q.slope == 1 and q.outcomes == ("corner", "exit")
         and q.budgets.timeout_ms == 10_000),
    Case("good-limits", "prove", _prove(limits={"timeout_ms": 2000}),
         check=lambda q: (q.budgets.timeout_ms, q.budgets.rlimit) == (2000, 50_000_000)),
    Case("missing-slope", "prove", _prove(spec={"chain": ONE, "start": {"heading": "up"}}),
         error=("spec.start.slope", ONE_SLOPE)),
    Case("irrational-slope", "prove", _prove(spec={"chain": ONE, "start": {"slope": "sqrt(2)"}}),
         error=("spec.start.slope", "Z3 queries at a fixed slope need a rational slope; give "
                                    "an irrational one as a slope range")),
    Case("y0-given", "prove", _prove(spec=SPEC),
         error=("spec.start.y0", "must be absent for a proof")),
    Case("steps-without-range", "prove", _prove(steps=10),
         error=("steps", "applies only with slope_range (a fixed slope finds its own depth)")),
    Case("bad-quantifier", "prove", _prove(quantifier="forall"),
         error=("quantifier", "must be 'for-all' or 'exists' (got 'forall')")),
    Case("bad-outcome", "prove", _prove(outcomes=["trapped"]),
         error=("outcomes[0]", "must be 'exit' or 'returned' or 'corner' (got 'trapped')")),
    Case("missing-quantifier", "prove", {"spec": NO_Y0, "outcomes": ["exit"]},
         error=("quantifier", "is required")),
    Case("unknown-key", "prove", _prove(depth=3),
         error=("depth", "unknown key (allowed: budget, limits, method, outcomes, quantifier, "
                         "slope_range, spec, steps)")),
    Case("rlimit-above-max", "prove", _prove(limits={"rlimit": 3_000_000_000}),
         error=("limits.rlimit",
                "must be an integer in [1, 2000000000] on this server (got 3000000000)")),
    Case("unknown-limit", "prove", _prove(limits={"memory": 1}),
         error=("limits.memory", "unknown key (allowed: timeout_ms, rlimit)")),
    # -- prove, a slope range (chain + heading, no slope) ------------------------------------
    Case("good-range", "prove", _range({"heading": "down"}, ["1/2", "3"], steps=4),
         check=lambda q: q.slope is None and q.slope_range == (mpq(1, 2), mpq(3))
         and q.heading == "down" and q.steps == 4),
    Case("range-empty-start", "prove", _range({}, steps=3), check=lambda q: q.heading == "up"),
    Case("range-bad-heading", "prove", _range(SIDEWAYS), error=("spec.start.heading", HEADING)),
    Case("range-unknown-key", "prove", _range({}) | {"spec": {"chain": ONE, "start": {},
                                                              "angle": 1}},
         error=("spec.angle", SPEC_KEYS)),
    Case("range-unknown-start-key", "prove", _range({"heading": "up", "speed": 1}),
         error=("spec.start.speed", START_KEYS)),
    Case("range-with-slope", "prove", _range({"slope": "3/2"}),
         error=("spec.start.slope", "must be absent when slope_range is given")),
    Case("range-lo-above-hi", "prove", _range({}, ["2", "1"]),
         error=("slope_range", "must satisfy 0 < A < B (got 2, 1)")),
    Case("range-lo-equals-hi", "prove", _range({}, ["1", "1"]),
         error=("slope_range", "must satisfy 0 < A < B (got 1, 1)")),
    Case("range-not-a-pair", "prove", _prove(slope_range=["1"]),
         error=("slope_range", "must be [A, B] (on the command line A:B)")),
    Case("range-algebraic-steps", "prove", _range({}, ["1", "sqrt(2)"], steps=4),
         error=("steps", ALGEBRAIC_STEPS)),
    Case("range-steps-zero", "prove", _range({}, steps=0),
         error=("steps", "must be an integer in [1, 1000] (got 0)")),
    Case("range-default-atlas", "prove", _range({}),
         check=lambda q: (q.method, q.cells, q.steps) == ("atlas", 20_000, None)),
    Case("range-atlas-budget", "prove", _range({}, method="atlas", budget=7),
         check=lambda q: (q.method, q.cells) == ("atlas", 7)),
    Case("range-z3-default-steps", "prove", _range({}, method="z3"),
         check=lambda q: (q.method, q.cells, q.steps) == ("z3", None, None)),
    Case("range-bad-method", "prove", _range({}, method="guess"),
         error=("method", "must be 'atlas' or 'z3' (got 'guess')")),
    Case("range-atlas-with-steps", "prove", _range({}, method="atlas", steps=3),
         error=("steps", "applies only with method 'z3' (the atlas needs no depth)")),
    Case("range-z3-with-budget", "prove", _range({}, steps=3, budget=5),
         error=("budget", "applies only with method 'atlas' (Z3's search has no cell budget)")),
    Case("range-budget-zero", "prove", _range({}, budget=0),
         error=("budget", "must be an integer in [1, 100000] (got 0)")),
    Case("method-without-range", "prove", _prove(method="atlas"),
         error=("method", "applies only with slope_range (a fixed slope finds its own depth)")),
    # -- orbits ------------------------------------------------------------------------------
    Case("good", "orbits", {"spec": NO_Y0, "period": 2}, check=lambda q: q.period == 2),
    Case("joints", "orbits", {"spec": JOINT_NO_Y0, "period": 2},
         error=("spec.chain.joints", CIRCULAR_ONLY)),
    Case("integral-float-period", "orbits",
         {"spec": {"chain": {**ONE, "lengths": [5.0]}, "start": {"slope": 1.0}},
          "period": 2.0, "limits": {"timeout_ms": 2000.0}},
         check=lambda q: (q.period, q.budgets.timeout_ms, q.spec.slope) == (2, 2000, 1)),
    Case("fractional-period", "orbits", {"spec": NO_Y0, "period": 2.5},
         error=("period", "must be an integer in [1, 64] (got 2.5)")),
    Case("fractional-limit", "orbits", {"spec": NO_Y0, "period": 2, "limits": {"rlimit": 1e-3}},
         error=("limits.rlimit", "must be an integer in [1, 2000000000] on this server "
                                 "(got 0.001)")),
    Case("period-zero", "orbits", {"spec": NO_Y0, "period": 0},
         error=("period", "must be an integer in [1, 64] (got 0)")),
    Case("y0-given", "orbits", {"spec": SPEC, "period": 2},
         error=("spec.start.y0", "must be absent for an orbit search")),
    Case("irrational", "orbits",
         {"spec": {"chain": ONE, "start": {"slope": "sqrt(2)"}}, "period": 2},
         error=("spec.start.slope", "orbit search needs a rational slope")),
    Case("unknown-key", "orbits", {"spec": NO_Y0, "periods": 2},
         error=("periods", "unknown key (allowed: limits, period, spec)")),
    Case("bad-heading", "orbits",
         {"spec": {"chain": ONE, "start": {"slope": "1", **SIDEWAYS}}, "period": 2},
         error=("spec.start.heading", HEADING)),
    # -- atlas and guarantee (a chain and a heading, and a slope range) --------------------
    *(c for kind in ("atlas", "guarantee") for c in (
        Case("good", kind, _atlas(slopes=["1/2", "2"], budget=40),
             check=lambda q: q.slopes == (mpq(1, 2), mpq(2)) and q.budget == 40
             and q.heading == "up" and q.chain.k == 1),
        Case("good-text-range", kind, _atlas(slopes="1:3"),
             check=lambda q: q.slopes == (mpq(1), mpq(3)) and q.budget == 20_000),
        Case("missing-slopes", kind, {"spec": ATLAS_SPEC}, error=("slopes", "is required")),
        Case("missing-spec", kind, {"slopes": ["1", "2"]}, error=("spec", "is required")),
        Case("lo-above-hi", kind, _atlas(slopes=["2", "1"]),
             error=("slopes", "must satisfy 0 < A < B (got 2, 1)")),
        Case("not-a-pair", kind, _atlas(slopes=["1"]),
             error=("slopes", "must be [A, B] (on the command line A:B)")),
        Case("bad-end", kind, _atlas(slopes=["1", "x"]),
             error=("slopes[1]", "unknown name 'x'; a rational number is required (an integer, "
                                "p/q or an exact decimal)")),
        Case("budget-zero", kind, _atlas(budget=0),
             error=("budget", "must be an integer in [1, 100000] (got 0)")),
        Case("slope-given", kind, _atlas(spec={"chain": ONE, "start": {"slope": "1"}}),
             error=("spec.start.slope", "must be absent for an atlas (it is over slopes and "
                                        "heights)")),
        Case("bad-heading", kind, _atlas(spec={"chain": ONE, "start": SIDEWAYS}),
             error=("spec.start.heading", HEADING)),
        Case("bad-length", kind, _atlas(spec={"chain": {"lengths": ["0"]}, "start": {}}),
             error=("spec.chain.lengths[0]", "must be > 0 (got 0)")),
        Case("joints", kind, _atlas(spec={"chain": JOINTED, "start": {}}),
             error=("spec.chain.joints", CIRCULAR_ONLY)),
        Case("unknown-key", kind, _atlas(steps=3),
             error=("steps", "unknown key (allowed: budget, slopes, spec)")),
    )),
    # -- map (CLI only) ----------------------------------------------------------------------
    Case("good", "map", {"chain": CHAIN, "start": {"heading": "down"}}, {"slopes": "1:2:3"},
         check=lambda q: q.slopes == (mpq(1), mpq(3, 2), mpq(2)) and q.heading == "down"),
    Case("good-list", "map", {"chain": CHAIN, "start": {}}, {"slopes": ["1", "2", 2]},
         check=lambda q: q.slopes == (mpq(1), mpq(2))),
    Case("bad-heading", "map", {"chain": CHAIN, "start": SIDEWAYS}, {"slopes": "1:2:3"},
         error=("start.heading", HEADING)),
    Case("unknown-key", "map", {"chain": CHAIN, "start": {}, "slope": 1}, {"slopes": "1:2:3"},
         error=("slope", SPEC_KEYS)),
    Case("unknown-start-key", "map", {"chain": CHAIN, "start": {"heading": "up", "speed": 1}},
         {"slopes": "1:2:3"}, error=("start.speed", START_KEYS)),
    Case("slope-given", "map", {"chain": CHAIN, "start": {"slope": "1"}}, {"slopes": "1:2:3"},
         error=("start.slope", "must be absent for an escape map (it is over slopes)")),
    Case("joints", "map", {"chain": JOINTED, "start": {}}, {"slopes": "1:2:3"},
         error=("chain.joints", CIRCULAR_ONLY)),
    Case("missing-slopes", "map", {"chain": CHAIN, "start": {}},
         error=("slopes", "is required: [A, B, N]")),
    Case("lo-above-hi", "map", {"chain": CHAIN, "start": {}}, {"slopes": "2:1:3"},
         error=("slopes", "must satisfy 0 < A < B (got 2, 1)")),
    Case("one-column", "map", {"chain": CHAIN, "start": {}}, {"slopes": "1:2:1"},
         error=("slopes[2]", "must be an integer in [2, 2000] (got 1)")),
    Case("unknown-option", "map", {"chain": CHAIN, "start": {}},
         {"slopes": "1:2:3", "budget": 4}, error=("budget", "unknown option (allowed: slopes)")),
    # -- search (CLI only) -------------------------------------------------------------------
    Case("good", "search", {"heading": "both"}, check=lambda q: q.headings == ("up", "down")),
    Case("default", "search", {}, check=lambda q: q.headings == ("up",)),
    Case("bad-heading", "search", SIDEWAYS,
         error=("heading", "must be 'up' or 'down' or 'both' (got 'sideways')")),
    Case("unknown-key", "search", {"headings": ["up"]},
         error=("headings", "unknown key (allowed: heading)")),
    # -- network (CLI only: pipechain decide on a network spec, docs/networks.md) ----------
    Case("good", "network", {"network": {"cross": {"east": 1, "north": 2, "west": 1,
                                                   "south": 2}},
                             "start": {"opening": "west", "offset": "1/2", "slope": "2"}},
         {"budget": 5}, check=lambda q: q.events == 5 and q.spec.start.opening == "west"),
    Case("no-start", "network", {"network": {"cross": {"east": 1, "north": 2, "west": 1,
                                                       "south": 2}}},
         error=("start", "is required")),
    Case("unknown-option", "network", {"network": {}, "start": {}}, {"slopes": "1:2:3"},
         error=("slopes", "unknown option (allowed: budget, trace)")),
    # -- network_partition (pipechain partition on a network spec, docs/networks.md) -------
    Case("good", "network_partition", {"network": {"t_junction": {"bar": 5, "stem": 2}},
                                       "start": {"opening": "south", "angle": "pi/4",
                                                 "heading": "down"}},
         {"budget": 7}, check=lambda q: q.events == 7 and q.spec.opening == "south"
         and q.spec.heading == "down"),
    Case("offset-given", "network_partition",
         {"network": {"t_junction": {"bar": 5, "stem": 2}},
          "start": {"opening": "south", "offset": "1/2", "slope": "1"}},
         error=("start.offset", "must be absent for a partition (it is over all the offsets "
                                "of start.opening)")),
    Case("free-start", "network_partition",
         {"network": {"t_junction": {"bar": 5, "stem": 2}},
          "start": {"point": ["1", "1/2"], "velocity": [1, 1]}},
         error=("start.point", "must be absent for a partition (it is over all the offsets "
                               "of start.opening)")),
    Case("no-such-opening", "network_partition",
         {"network": {"t_junction": {"bar": 5, "stem": 2}},
          "start": {"opening": "north", "slope": "1"}},
         error=("start.opening", "must name an opening (one of: west, east, south)")),
    Case("unknown-option", "network_partition", {"network": {}, "start": {}}, {"trace": 3},
         error=("trace", "unknown option (allowed: budget)")),
    # -- network_orbits (pipechain orbits on a network spec, docs/networks.md "Orbits") -----
    Case("good", "network_orbits", {"spec": {"network": {"t_junction": {"bar": 5, "stem": 2}},
                                             "start": {"slope": "3/2"}},
                                    "period": 8, "budget": 50},
         check=lambda q: q.period == 8 and q.runs == 50 and q.canonical["start"] == {
             "slope": "3/2"}),
    Case("period-zero", "network_orbits",
         {"spec": {"network": {"t_junction": {"bar": 5, "stem": 2}}, "start": {"slope": "1"}},
          "period": 0},
         error=("period", "must be an integer in [1, 64] (got 0)")),
    # -- network_atlas, network_prove (docs/networks.md "The atlas", "Proofs") -------------
    Case("good", "network_atlas", {"spec": T_RANGE, "slopes": "1/2:2", "budget": 9},
         check=lambda q: q.slopes == (mpq(1, 2), mpq(2)) and q.budget == 9
         and q.spec.opening == "west"),
    Case("algebraic-end", "network_atlas", {"spec": T_RANGE, "slopes": ["1", "sqrt(2)"]},
         error=("slopes[1]", "sqrt(2) is not allowed here; a rational number is required "
                             "(an integer, p/q or an exact decimal)")),
    Case("offset-given", "network_atlas",
         {"spec": {**T_RANGE, "start": {"opening": "west", "offset": "1/2"}},
          "slopes": "1:2"},
         error=("spec.start.offset", "must be absent for an atlas (it is over offsets and "
                                     "slopes)")),
    Case("good-slope", "network_prove",
         {"spec": {**T_RANGE, "start": {"opening": "west", "slope": "3/2"}},
          "quantifier": "exists", "outcomes": ["south", "corner"]},
         check=lambda q: q.slope == mpq(3, 2) and q.outcomes == ("corner", "south")),
    Case("good-range", "network_prove",
         {"spec": T_RANGE, "quantifier": "for-all", "outcomes": ["exit"],
          "slope_range": ["1", "2"], "budget": 7},
         check=lambda q: q.slope_range == (1, 2) and q.cells == 7),
    Case("z3", "network_prove",
         {"spec": T_RANGE, "quantifier": "for-all", "outcomes": ["exit"],
          "slope_range": ["1", "2"], "method": "z3"},
         error=("method", "a network is proved by its exact partition or atlas; Z3 encodes "
                          "chains only (method 'z3' is not available on networks)")),
    Case("no-such-outcome", "network_prove",
         {"spec": T_RANGE, "quantifier": "for-all", "outcomes": ["north"],
          "slope_range": ["1", "2"]},
         error=("outcomes[0]", "must be one of exit, returned, corner or an opening's name "
                               "(east, south, west); got 'north'")),
)
