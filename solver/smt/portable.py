"""Z3 formulas as standard SMT-LIB2 that another solver (cvc5) reads the same way.

Z3's ``sexpr()`` is standard for what the encodings build (``and``, ``ite``, ``to_real``,
``let``, rational literals such as ``(/ 1.0 3.0)``), but Z3 can also print symbols of its
own (``^``, pseudo-Boolean ``(_ pbge ..)``, ``root-obj``), and the scripts of
:mod:`solver.smt.check` carry Z3 options: ``:timeout`` is unknown to cvc5, and ``:rlimit`` is
worse -- cvc5 knows an option of that name with other units and a whole-session scope, so a
Z3 budget would silently stop cvc5 after a few steps.  So the portable text is rendered
here: :func:`features` walks the formulas (the AST, not the text), rejects a symbol outside
the SMT-LIB theories Core, Ints, Reals and Reals_Ints with :class:`NotPortable`, and
chooses the narrowest logic (``QF_LIA`` .. ``QF_NIRA``, ``ALL`` with quantifiers);
:func:`script` renders declarations, assertions and ``(check-sat)`` with budgets only as
comments.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import z3

from solver.errors import NotPortable

__all__ = ["Features", "constants", "declaration", "features", "script", "text_features"]


_STANDARD = {
    z3.Z3_OP_TRUE, z3.Z3_OP_FALSE, z3.Z3_OP_EQ, z3.Z3_OP_DISTINCT, z3.Z3_OP_ITE,
    z3.Z3_OP_AND, z3.Z3_OP_OR, z3.Z3_OP_NOT, z3.Z3_OP_IMPLIES, z3.Z3_OP_XOR, z3.Z3_OP_IFF,
    z3.Z3_OP_ANUM, z3.Z3_OP_LE, z3.Z3_OP_GE, z3.Z3_OP_LT, z3.Z3_OP_GT, z3.Z3_OP_ADD,
    z3.Z3_OP_SUB, z3.Z3_OP_UMINUS, z3.Z3_OP_MUL, z3.Z3_OP_DIV, z3.Z3_OP_IDIV, z3.Z3_OP_MOD,
    z3.Z3_OP_TO_REAL, z3.Z3_OP_TO_INT, z3.Z3_OP_IS_INT, z3.Z3_OP_ABS,
    z3.Z3_OP_UNINTERPRETED,
}


@dataclass(frozen=True)
class Features:
    """What a set of formulas needs: sorts, nonlinearity, quantifiers -> an SMT-LIB logic."""

    ints: bool = False
    reals: bool = False
    nonlinear: bool = False
    quantifiers: bool = False

    def __or__(self, other: Features) -> Features:
        return Features(self.ints or other.ints, self.reals or other.reals,
                        self.nonlinear or other.nonlinear,
                        self.quantifiers or other.quantifiers)

    def covers(self, other: Features) -> bool:
        return (self | other) == self

    @property
    def logic(self) -> str:
        """The narrowest standard logic, e.g. ``QF_LIRA`` for the path encodings."""
        if self.quantifiers:
            return "ALL"
        sorts = ("I" if self.ints else "") + ("R" if self.reals else "") or "R"
        return f"QF_{'N' if self.nonlinear else 'L'}{sorts}A"


def _is_value(e: z3.ExprRef) -> bool:
    return z3.is_int_value(e) or z3.is_rational_value(e) or z3.is_algebraic_value(e)


def features(formulas: Iterable[z3.ExprRef]) -> Features:
    """The logic the formulas need; :class:`NotPortable` names a non-standard symbol.

    >>> x, y = z3.Reals("x y")
    >>> features([x * y > 1]).logic, features([x + 2 * y > 1]).logic
    ('QF_NRA', 'QF_LRA')
    """
    ints = reals = nonlinear = quantifiers = False
    seen: set[int] = set()
    todo = list(formulas)
    while todo:
        e = todo.pop()
        if e.get_id() in seen:
            continue
        seen.add(e.get_id())
        if z3.is_quantifier(e):
            quantifiers = True
            todo.append(e.body())
            continue
        if z3.is_var(e):
            continue
        if z3.is_int(e):
            ints = True
        elif z3.is_real(e):
            reals = True
        elif not z3.is_bool(e):
            raise NotPortable(f"sort {e.sort()} is outside SMT-LIB arithmetic")
        kind = e.decl().kind()
        if kind not in _STANDARD:
            raise NotPortable(f"z3 symbol {e.decl().name()!r} is not standard SMT-LIB2")
        if kind == z3.Z3_OP_UNINTERPRETED and e.num_args() > 0:
            raise NotPortable(f"uninterpreted function {e.decl().name()!r}")
        if kind == z3.Z3_OP_MUL and sum(not _is_value(a) for a in e.children()) > 1:
            nonlinear = True
        if kind in (z3.Z3_OP_DIV, z3.Z3_OP_IDIV, z3.Z3_OP_MOD) and not _is_value(e.arg(1)):
            nonlinear = True
        if kind == z3.Z3_OP_ANUM and z3.is_algebraic_value(e):
            raise NotPortable("an irrational algebraic literal has no SMT-LIB2 syntax")
        todo.extend(e.children())
    return Features(ints, reals, nonlinear, quantifiers)


_NAMES = {"true", "false", "=", "distinct", "ite", "and", "or", "not", "=>", "xor", "<=", ">=",
          "<", ">", "+", "-", "*", "/", "div", "mod", "abs", "to_real", "to_int", "is_int",
          "let", "forall", "exists", "Int", "Real", "Bool"}
_HEAD = re.compile(r"\(\s*([^\s()]+)")
_LET_NAME = re.compile(r"a!\d+")


def text_features(text: str, sorts: Iterable[str] = ("Int", "Real")) -> Features:
    """:func:`features` from the rendered text and the constants' sorts: cheaper, and
    nonlinear is assumed (cvc5 then uses its complete procedure for QF_NRA).

    Only the symbols in head position are checked; Z3's ``let`` names (``a!1``) pass.

    >>> text_features("(and (> x 1) (< (to_real n) x))", ["Real", "Int"]).logic
    'QF_NIRA'
    >>> text_features("(= (* s inv) 1.0)", ["Real"]).logic
    'QF_NRA'
    """
    for head in set(_HEAD.findall(text)):
        if head not in _NAMES and not _LET_NAME.fullmatch(head):
            raise NotPortable(f"z3 symbol {head!r} is not standard SMT-LIB2")
    kinds = set(sorts)
    quantified = "(forall" in text or "(exists" in text
    ints = "Int" in kinds or "to_real" in text or "to_int" in text or "is_int" in text
    return Features(ints=ints, reals="Real" in kinds, nonlinear=True, quantifiers=quantified)


def constants(formulas: Iterable[z3.ExprRef]) -> Iterator[z3.ExprRef]:
    """The free constants (declared names) of the formulas, each once."""
    seen: set[int] = set()
    todo = list(formulas)
    while todo:
        e = todo.pop()
        if e.get_id() in seen:
            continue
        seen.add(e.get_id())
        if z3.is_quantifier(e):
            todo.append(e.body())
        elif z3.is_const(e) and e.decl().kind() == z3.Z3_OP_UNINTERPRETED:
            yield e
        elif z3.is_app(e):
            todo.extend(e.children())


def declaration(const: z3.ExprRef) -> str:
    return f"(declare-fun {const.sexpr()} () {const.sort().sexpr()})"


def script(formulas: Iterable[z3.BoolRef], *, timeout_ms: int | None = None,
           logic: str | None = None, comment: str = "") -> str:
    """A standard SMT-LIB2 script: logic, declarations, assertions, ``(check-sat)``.

    Budgets are solver-specific, so they appear only as comments; each solver is given its
    own (cvc5's ``tlimit-per`` and ``rlimit-per``, Z3's ``timeout`` and ``rlimit``).

    >>> x = z3.Int("x")
    >>> print(script([x > 2], comment="demo"), end="")
    ; demo
    (set-logic QF_LIA)
    (set-option :produce-models true)
    (declare-fun x () Int)
    (assert (> x 2))
    (check-sat)
    """
    fs = list(formulas)
    head = "".join(f"; {line}\n" for line in comment.splitlines())
    if timeout_ms is not None:
        head += f"; wall clock per solver: {timeout_ms} ms (each solver's own option)\n"
    lines = [f"(set-logic {logic or features(fs).logic})", "(set-option :produce-models true)"]
    lines += sorted(declaration(c) for c in constants(fs))
    lines += [f"(assert {f.sexpr()})" for f in fs]
    return head + "\n".join([*lines, "(check-sat)"]) + "\n"
