"""The statement files: they load and validate, and they cover every claim of the paper."""

from __future__ import annotations

import os
import re
import tomllib
from importlib import resources
from pathlib import Path

import pytest

from proofs_check.catalogue import missing
from proofs_check.claims import MODULES, checkers
from proofs_check.statements import (
    BY_ID,
    KINDS,
    SECTION_FILES,
    SECTIONS,
    STATEMENTS,
    StatementError,
    load,
)

PAPER_NAME = "guaranteed-escape-pipe-chains.tex"
ENVS = ("theorem", "lemma", "definition", "cor", "remark", "observation")


def _paper() -> Path:
    """The paper, kept beside the project in ``shared/paper`` (or ``$PIPECHAIN_PAPER``)."""
    if os.environ.get("PIPECHAIN_PAPER"):
        return Path(os.environ["PIPECHAIN_PAPER"])
    for parent in Path(__file__).resolve().parents:
        candidate = parent / "shared" / "paper" / PAPER_NAME
        if candidate.exists():
            return candidate
    pytest.fail(f"the paper {PAPER_NAME} is not beside the project; set PIPECHAIN_PAPER")


def test_every_statement_file_loads_and_validates():
    sections, statements = load()
    assert [s.name for s in sections] == list(SECTION_FILES)
    assert len(statements) == len(BY_ID) == 48
    for st in STATEMENTS:
        assert st.kind in KINDS
        assert st.statement.strip()
        assert st.formalization.strip()
        assert st.readings
        assert st.section in SECTIONS
        assert "\\" not in st.statement, st.id  # our own words, no LaTeX pasted from the paper
        if st.notation:
            assert st.notation_text


def test_every_file_is_one_section_and_every_section_has_its_module():
    files = {p.name for p in resources.files("proofs_check.statements").iterdir()
             if p.name.endswith(".toml")}
    assert files == {f"{n}.toml" for n in SECTION_FILES} | {"notation.toml"}
    assert [m.__name__.rsplit(".", 1)[1] for m in MODULES] == list(SECTION_FILES)
    for module in MODULES:
        name = module.__name__.rsplit(".", 1)[1]
        assert {BY_ID[c].section.name for c in module.CHECKS} == {name}, name


def test_every_claim_has_exactly_one_check():
    assert set(checkers()) == set(BY_ID)
    assert missing() == []


def test_every_labelled_claim_of_the_paper_has_a_statement():
    tex = _paper().read_text(encoding="utf-8")
    labels = re.findall(r"\\begin\{(?:%s)\}(?:\[[^\n]*?\])?\\label\{([^}]+)\}" % "|".join(ENVS),
                        tex)
    assert len(labels) >= 25
    assert sorted(set(labels) - set(BY_ID)) == []
    # the two tables: every row of Table 1 (nine cases) and Table 2 (five rows)
    assert {f"tab:robot_cases_final#case{i}" for i in range(1, 10)} <= set(BY_ID)
    assert {f"tab:chain_summary#row{i}" for i in range(1, 6)} <= set(BY_ID)


def test_statements_are_paraphrases_not_quotes_of_the_paper():
    tex = re.sub(r"\s+", " ", _paper().read_text(encoding="utf-8"))
    for st in STATEMENTS:
        words = st.statement.split()
        for i in range(max(0, len(words) - 9)):
            run = " ".join(words[i:i + 10])
            assert run not in tex, (st.id, run)


def test_a_bad_file_is_rejected_naming_the_field(tmp_path, monkeypatch):
    from proofs_check import statements

    good = tomllib.loads(resources.files("proofs_check.statements")
                         .joinpath("background.toml").read_text(encoding="utf-8"))
    assert good["claim"][0]["label"] == "def:symmetric_bounce"
    bad = {"section": good["section"], "claim": [{**good["claim"][0], "kind": "conjecture"}]}
    with pytest.raises(StatementError, match="kind"):
        statements._claim_of("background.toml claim[0]", bad["claim"][0], {}, SECTIONS[0])
