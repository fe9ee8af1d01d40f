"""The record of one step of the path search: every branch its formula takes, as data.

A step formula of :mod:`solver.smt.encode` is a tree of ``If``s over comparisons of the
current state.  Its *record* fixes every branch:

* a corridor step: whether it moves (``dist > 0``) and, if it does, its fold count
  ``last`` (with ``m`` and ``p``, ``last = 2m + p``, so no integer is left to search for);
* then every ``If`` met, from the root down (the ``If``s inside a condition first): the
  comparisons its condition needs, left to right (an ``And`` stops at a false part, an
  ``Or`` at a true one), each by sign.  An equality ``a == b`` is recorded as ``a < b``,
  ``a == b`` or ``a > b``, an inequality as itself or its negation, so that every literal
  of a record is a half-space or a hyperplane of the state.

With the record fixed the formula *resolves*: each ``If`` is replaced by the branch it
takes.  What is left is a conjunction of linear constraints on the current state
(:attr:`Resolved.constraints`, e.g. the fold's bracket) and equalities giving the next
state as an affine image of it (:attr:`Resolved.image`).  So on the set of states with
one record the step is one affine map, and that set (the literals and the constraints) is
an intersection of half-spaces and hyperplanes: *convex*.  Under the literals the
resolved formula is equivalent to the formula (an ``If`` whose condition is known is its
branch), so a search may assert it instead: linear, without ``If`` and without integers.

The comparisons are met in a fixed order, that of the formula's structure, which is the
same for any two states at one location.  So a record is a tuple of values; two steps at
one location with equal tuples take the same branches; and :func:`resolve` given a record
instead of a model rebuilds the same literals and the same resolved formula for any other
state (an unrolling from a symbolic state).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import z3

from solver.errors import EngineInvariant
from solver.smt.encode import State, model_fraction

__all__ = ["Record", "Resolved", "resolve"]

Record = tuple[Any, ...]   # bools (inequalities, moving), signs -1/0/1 (equalities), folds


@dataclass(frozen=True)
class Resolved:
    """A step formula with its record fixed (module docstring)."""

    record: Record
    literals: tuple[z3.BoolRef, ...]     # the record, as constraints on the current state
    constraints: tuple[z3.BoolRef, ...]  # what is left of the formula on the current state
    image: tuple[z3.BoolRef, ...]        # the next state's fields, affine in the current one
    folds: tuple[z3.BoolRef, ...] = ()   # last, m, p at their values: gone from the
    #   resolved formula (the bracket in ``constraints`` says it), so only the unresolved
    #   formula's search needs them (to block the record)

    def blocking(self) -> tuple[z3.BoolRef, ...]:
        """The record under the unresolved formula: the literals and the fold values."""
        return self.literals + self.folds

    def holds(self) -> z3.BoolRef:
        """The current state has this record (literals and constraints)."""
        return z3.And(*self.literals, *self.constraints)

    def step(self) -> z3.BoolRef:
        """The whole resolved step: the record holds and the next state is its image."""
        return z3.And(self.holds(), *self.image)


class _Values:
    """Where a record's values come from: a model (read) or a record (replayed)."""

    def __init__(self, source: Any) -> None:
        """``source``: a record (a tuple) or a model (Z3's, or any with Z3's ``eval``)."""
        self.given = source if isinstance(source, tuple) else None
        self.model = None if self.given is not None else source
        self.values: list[Any] = []
        self.literals: list[z3.BoolRef] = []

    def _next(self, read: Any) -> Any:
        if self.given is None:
            value = read()
        elif len(self.values) < len(self.given):
            value = self.given[len(self.values)]
        else:
            raise EngineInvariant("a record replayed on a step of another shape")
        self.values.append(value)
        return value

    def truth(self, atom: z3.BoolRef) -> bool:
        v = self._next(lambda: z3.is_true(self._eval(atom)))
        self.literals.append(atom if v else z3.Not(atom))
        return bool(v)

    def sign(self, a: z3.ArithRef, b: z3.ArithRef) -> int:
        def read() -> int:
            d = model_fraction(self.model, a - b)  # type: ignore[arg-type]
            if d is None:
                raise EngineInvariant("an irrational difference in a linear model")
            return (d > 0) - (d < 0)

        v = self._next(read)
        self.literals.append(a < b if v < 0 else a == b if v == 0 else a > b)
        return int(v)

    def fold(self, last: z3.ArithRef) -> int:
        v = self._next(lambda: self._eval(last).as_long())
        return int(v)

    def _eval(self, e: z3.ExprRef) -> Any:
        assert self.model is not None
        return self.model.eval(e, model_completion=True)


def resolve(formula: z3.BoolRef, nxt: State, source: Any, *,
            moving: z3.BoolRef | None = None,
            folds: Sequence[z3.ArithRef] | None = None) -> Resolved:
    """``formula`` (a step to ``nxt``) with every branch fixed by ``source``: a model of
    it (its record is read) or a record (replayed).  ``moving`` and ``folds = (last, m,
    p)`` are a corridor step's (module docstring)."""
    vals = _Values(source)
    fixed: tuple[z3.BoolRef, ...] = ()
    if moving is not None:
        is_moving = vals.truth(moving)
        formula = z3.substitute(formula, (moving, z3.BoolVal(is_moving)))
        if is_moving and folds is not None:
            last, m, p = folds
            v = vals.fold(last)
            fixed = (last == v, m == v // 2, p == v % 2)
            formula = z3.substitute(formula, (last, z3.IntVal(v)), (m, z3.IntVal(v // 2)),
                                    (p, z3.IntVal(v % 2)))
    resolved = _Resolver(vals).walk(formula)
    conjuncts = _conjuncts(z3.simplify(resolved))
    names = {f.decl().name() for f in nxt.fields()}
    image = tuple(c for c in conjuncts if _mentions(c, names))
    rest = tuple(c for c in conjuncts if not _mentions(c, names))
    return Resolved(tuple(vals.values), tuple(vals.literals), rest, image, fixed)


class _Resolver:
    """Replace every ``If`` by its branch, reading each condition's comparisons."""

    def __init__(self, vals: _Values) -> None:
        self.vals = vals
        self.memo: dict[int, z3.ExprRef] = {}
        self.atoms: dict[int, bool] = {}

    def walk(self, e: z3.ExprRef) -> z3.ExprRef:
        key = e.get_id()
        if key in self.memo:
            return self.memo[key]
        if z3.is_app_of(e, z3.Z3_OP_ITE):
            cond = self.walk(e.arg(0))
            out = self.walk(e.arg(1) if self._value(cond) else e.arg(2))
        elif z3.is_app(e) and e.num_args() > 0:
            kids = [self.walk(k) for k in e.children()]
            same = all(k.eq(o) for k, o in zip(kids, e.children()))
            out = e if same else e.decl()(*kids)
        else:
            out = e
        self.memo[key] = out
        return out

    def _value(self, cond: z3.ExprRef) -> bool:
        """The condition's truth, reading only the comparisons it needs, left to right
        (``And`` stops at a false part, ``Or`` at a true one)."""
        if z3.is_true(cond) or z3.is_false(cond):
            return z3.is_true(cond)
        if z3.is_not(cond):
            return not self._value(cond.arg(0))
        if z3.is_and(cond):
            return all(self._value(k) for k in cond.children())
        if z3.is_or(cond):
            return any(self._value(k) for k in cond.children())
        if z3.is_implies(cond):
            return not self._value(cond.arg(0)) or self._value(cond.arg(1))
        if z3.is_eq(cond) and z3.is_bool(cond.arg(0)):
            return self._value(cond.arg(0)) == self._value(cond.arg(1))
        if (z3.is_eq(cond) and z3.is_arith(cond.arg(0))) or any(
                z3.is_app_of(cond, op) for op in _COMPARISONS):
            return self._atom(cond)  # type: ignore[arg-type]
        raise EngineInvariant(f"a condition of an unexpected shape: {cond}")

    def _atom(self, atom: z3.BoolRef) -> bool:
        key = atom.get_id()
        if key not in self.atoms:
            if z3.is_eq(atom):
                self.atoms[key] = self.vals.sign(atom.arg(0), atom.arg(1)) == 0
            else:
                self.atoms[key] = self.vals.truth(atom)
        return self.atoms[key]


_COMPARISONS = (z3.Z3_OP_LE, z3.Z3_OP_LT, z3.Z3_OP_GE, z3.Z3_OP_GT)


def _conjuncts(e: z3.ExprRef) -> list[z3.BoolRef]:
    if z3.is_and(e):
        return [c for k in e.children() for c in _conjuncts(k)]
    if z3.is_true(e):
        return []
    return [e]  # type: ignore[list-item]


def _mentions(e: z3.ExprRef, names: set[str]) -> bool:
    todo, seen = [e], set()
    while todo:
        x = todo.pop()
        if x.get_id() in seen:
            continue
        seen.add(x.get_id())
        if z3.is_const(x) and x.decl().kind() == z3.Z3_OP_UNINTERPRETED:
            if x.decl().name() in names:
                return True
        else:
            todo.extend(x.children())
    return False
