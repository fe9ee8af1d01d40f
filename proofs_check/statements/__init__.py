"""The paper's claims in the project's own words: one TOML file per paper section.

Each ``<section>.toml`` names its section (``[section]``: number, title, optional label)
and lists its claims (``[[claim]]``: label, kind, title, statement, formalization,
readings, optional notation).  ``notation.toml`` holds notation shared by several claims,
written once; a claim names it in ``notation`` and :attr:`Statement.notation_text` joins
it back.  The files are read with :mod:`tomllib` and validated on load into frozen
dataclasses: a missing or unknown field, an unknown kind, a duplicate label or an
unknown notation raises :class:`StatementError` naming the file and the field.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources
from typing import Any

__all__ = ["BY_ID", "KINDS", "NOTATION", "SECTIONS", "SECTION_FILES", "STATEMENTS", "Section",
           "Statement", "StatementError", "load"]

KINDS = ("theorem", "lemma", "corollary", "observation", "remark", "definition", "table-row")

# the paper's order; each name is a file <name>.toml here and a module proofs_check.claims.<name>
SECTION_FILES = ("background", "terminology", "endblock_classification", "periodicity",
                 "chains", "angle_propagation", "transition_maps", "exit_guarantees",
                 "backtracking", "circular", "appendix_figures")

_CLAIM_FIELDS = {"label": str, "kind": str, "title": str, "statement": str,
                 "formalization": str, "readings": list, "notation": list}
_REQUIRED = {"label", "kind", "title", "statement", "formalization", "readings"}


class StatementError(ValueError):
    """A statement file that does not validate; names the file and the field."""


@dataclass(frozen=True)
class Section:
    name: str          # the file and claims-module name
    number: str        # "3.1", "Appendix B"
    title: str
    label: str = ""    # the paper's \\label of the section, when it has one


@dataclass(frozen=True)
class Statement:
    id: str            # the paper's label (``#caseN``/``#rowN`` for table rows)
    kind: str
    title: str
    section: Section
    statement: str     # the project's statement in plain words (a paraphrase, never a quote)
    formalization: str  # the same under SPEC.md's model, as a formula
    readings: tuple[str, ...]  # readings where the paper is ambiguous; the first is primary
    notation: tuple[str, ...] = ()
    notation_text: str = ""    # the shared notation these names stand for

    @property
    def heading(self) -> str:
        """A reader's name: "Table 1, Case 4", "Theorem (thm:pi4_chain)"."""
        if self.id.startswith("tab:robot_cases_final#case"):
            return f"Table 1, Case {self.id.rsplit('case', 1)[1]}"
        if self.id.startswith("tab:chain_summary#row"):
            return f"Table 2, row {self.id.rsplit('row', 1)[1]}"
        return f"{self.kind.capitalize()} {self.title}"


def _field(where: str, table: dict[str, Any], name: str, kind: type) -> Any:
    got = table.get(name)
    if not isinstance(got, kind):
        raise StatementError(f"{where}: {name} must be a {kind.__name__} (got {got!r})")
    value: Any = got
    if kind is list and not all(isinstance(x, str) and x for x in value):
        raise StatementError(f"{where}: {name} must be a list of non-empty strings")
    if kind is str and not value.strip():
        raise StatementError(f"{where}: {name} must not be empty")
    return value


def _load_notation() -> dict[str, str]:
    data = tomllib.loads(resources.files(__package__).joinpath("notation.toml")
                         .read_text(encoding="utf-8"))
    return {name: _field(f"notation.toml [{name}]", table, "text", str)
            for name, table in data.items()}


def _claim_of(where: str, table: dict[str, Any], notation: dict[str, str],
              section: Section) -> Statement:
    """One ``[[claim]]`` table, validated."""
    extra = set(table) - set(_CLAIM_FIELDS)
    if extra or not set(table) >= _REQUIRED:
        raise StatementError(f"{where}: unknown fields {sorted(extra)} or missing "
                             f"{sorted(_REQUIRED - set(table))}")
    values = {k: _field(where, table, k, t) for k, t in _CLAIM_FIELDS.items() if k in table}
    if values["kind"] not in KINDS:
        raise StatementError(f"{where}: kind must be one of {KINDS} (got {values['kind']!r})")
    names = tuple(values.get("notation", ()))
    unknown = [x for x in names if x not in notation]
    if unknown:
        raise StatementError(f"{where}: unknown notation {unknown}")
    if not values["readings"]:
        raise StatementError(f"{where}: readings must not be empty")
    return Statement(values["label"], values["kind"], values["title"], section,
                     values["statement"], values["formalization"], tuple(values["readings"]),
                     names, " ".join(notation[x] for x in names))


def load() -> tuple[tuple[Section, ...], tuple[Statement, ...]]:
    """Read and validate every statement file, in the paper's order."""
    notation = _load_notation()
    sections: list[Section] = []
    statements: list[Statement] = []
    seen: set[str] = set()
    for name in SECTION_FILES:
        file = f"{name}.toml"
        data = tomllib.loads(resources.files(__package__).joinpath(file)
                             .read_text(encoding="utf-8"))
        if set(data) != {"section", "claim"}:
            raise StatementError(f"{file}: needs exactly [section] and [[claim]] "
                                 f"(got {sorted(data)})")
        head = data["section"]
        section = Section(name, _field(f"{file} [section]", head, "number", str),
                          _field(f"{file} [section]", head, "title", str),
                          head.get("label", ""))
        sections.append(section)
        for n, table in enumerate(data["claim"]):
            st = _claim_of(f"{file} claim[{n}]", table, notation, section)
            if st.id in seen:
                raise StatementError(f"{file} claim[{n}]: label {st.id!r} appears twice")
            seen.add(st.id)
            statements.append(st)
    return tuple(sections), tuple(statements)


SECTIONS, STATEMENTS = load()
NOTATION = _load_notation()
BY_ID: dict[str, Statement] = {s.id: s for s in STATEMENTS}
