"""Reports of the catalogue: a readable text, JSON, and docs/claims.md with pictures."""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path
from typing import Any

from proofs_check.statements import BY_ID, NOTATION, Statement
from proofs_check.verdicts import METHODS, Check, ClaimResult, compact
from proofs_check.verdicts import _plain as _plain
from solver.verdicts import Verdict

__all__ = ["as_json", "counts", "markdown", "text"]

MARK = {v.value: v.value.upper().ljust(7) for v in Verdict}
LEGEND = {
    Verdict.PROVED: "holds for every case, by an argument the code checks (Z3 `unsat` over "
                    "symbolic quantities, or exact algebra over every case)",
    Verdict.REFUTED: "a concrete counterexample, replayed by the engine, outside what was "
                     "claimed",
    Verdict.CHECKED: "no counterexample in a finite class; the class is given (scope) so "
                     "anyone can rerun it.  Not a proof",
    Verdict.UNKNOWN: "not settled; the reason is given (timeout, rlimit, bound, budget, "
                     "outside the model, not computable)",
}


def counts(results: list[ClaimResult]) -> dict[str, dict[str, int]]:
    """Verdict counts for the claims, their readings and their repairs."""
    out: dict[str, Counter[str]] = {"claims": Counter(), "readings": Counter(),
                                    "repairs": Counter()}
    for r in results:
        out["claims"][r.verdict.value] += 1
        for rd in r.readings:
            out["readings"][rd.check.verdict.value] += 1
        if r.repair:
            out["repairs"][r.repair.check.verdict.value] += 1
    return {k: {v.value: c[v.value] for v in Verdict} for k, c in out.items()}


def text(results: list[ClaimResult], *, missing: list[str] | None = None) -> str:
    lines = []
    for r in results:
        repair = f"  [repair: {r.repair.check.verdict.value}]" if r.repair else ""
        lines.append(f"{MARK[r.verdict.value]}  {r.id:<40} {r.seconds:7.2f}s  "
                     f"{r.check.reason[:70]}{repair}")
    for m in missing or []:
        lines.append(f"NO CHECK {m}")
    total = sum(r.seconds for r in results)
    lines.append("")
    for what, c in counts(results).items():
        lines.append(f"{what}: " + ", ".join(f"{n} {v}" for v, n in c.items()))
    lines.append(f"{len(results)} claims in {total:.1f}s")
    lines.append("")
    for r in results:
        lines.append(f"== {r.id} ({r.kind}: {r.title})")
        lines.append(f"   verdict: {r.verdict.value} by {r.check.method} [{r.check.scope[:90]}]"
                     f": {r.check.reason}")
        if r.check.counterexample:
            lines.append(f"   counterexample: {compact(r.check.counterexample)}")
        for rd in r.readings:
            lines.append(f"   reading {rd.reading}: {rd.check.verdict.value}")
        if r.repair:
            lines.append(f"   repair: {r.repair.statement}")
            lines.append(f"           {r.repair.check.verdict.value}: {r.repair.check.reason}")
    return "\n".join(lines)


def as_json(results: list[ClaimResult]) -> dict[str, Any]:
    return {"counts": counts(results), "claims": [r.as_json() for r in results]}


def _slug(text_: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", text_).strip("-").lower()


def _picture(spec: dict[str, Any], path: Path) -> bool:
    from solver.decide import decide
    from solver.errors import PipeError
    from solver.render import trajectory_svg
    from solver.spec import parse_spec

    try:
        parsed = parse_spec(spec, joints=True)
    except PipeError:  # a spec that is not a trajectory (e.g. data only)
        return False
    if parsed.joints is not None:  # circular joints: the joints engine's trace, with arcs
        from solver.render import spec_svg

        path.write_text(spec_svg(parsed, trace_cap=2000), encoding="utf-8")
        return True
    d = decide(parsed, trace=2000)
    start = getattr(parsed.start, "point", None) or (0, parsed.start.y0)  # type: ignore[union-attr]
    path.write_text(trajectory_svg(parsed.chain, d, start=start), encoding="utf-8")
    return True


def _heading(st: Statement) -> str:
    return f"{st.heading} (`{st.id}`)"


def _verdict_line(c: Check, failure: str = "") -> str:
    fails = {"measure-zero": " — fails only at finitely many (measure-zero) corner heights",
             "open set": " — fails on an open set of starts"}.get(failure, "")
    return (f"**{c.verdict.value}**{fails} · method `{c.method}` · scope: "
            f"{_plain(c.scope)}")


def _short(s: str, n: int = 70) -> str:
    s = _plain(s)
    return s if len(s) <= n else s[: n - 1] + "…"


def markdown(results: list[ClaimResult], out: Path) -> str:
    """The paper annotated; counterexample pictures go beside ``out`` in ``claims/``."""
    pictures = out.parent / "claims"
    pictures.mkdir(parents=True, exist_ok=True)
    c = counts(results)
    lines = ["# The paper's claims, checked", "",
             "Generated by `make docs` (`python -m proofs_check --markdown docs/claims.md`) "
             "from the catalogue in `proofs_check/`; every verdict below was computed when "
             "this page was written.  The model is `SPEC.md` (corners stop the robot).  "
             "Statements are the project's own words; the paper is cited by label.", "",
             "## Verdicts", ""]
    lines += [f"- **{v.value}**: {LEGEND[v]}." for v in Verdict]
    lines += ["", "| | " + " | ".join(v.value for v in Verdict) + " |",
              "|---|" + "---|" * len(Verdict)]
    lines += [f"| {what} | " + " | ".join(str(n) for n in got.values()) + " |"
              for what, got in c.items()]
    lines += ["", "## Methods", ""]
    lines += [f"- `{name}` ({'universal' if universal else 'finite'}): {what}."
              for name, (what, universal) in METHODS.items()]
    lines += ["", "A method that names a finite family can give at most **checked**.  A refuted "
              "claim is marked *measure-zero* when it fails only at finitely many corner "
              "heights (its counterexample stops at a corner and the reading with corners "
              "ignored holds), and *open set* otherwise.", "",
              "## Shared notation", ""]
    lines += [f"- **{name}**: {_plain(text_)}" for name, text_ in NOTATION.items()]
    lines += ["", "## Summary", "",
              "| claim | section | verdict | fails on | scope | repair |",
              "|---|---|---|---|---|---|"]
    for r in results:
        st = BY_ID[r.id]
        rep = r.repair.check.verdict.value if r.repair else ""
        lines.append(f"| [{st.heading}](#{_slug(_heading(st))}) | {st.section.number} | "
                     f"**{r.verdict.value}** | {r.failure} | {_short(r.check.scope)} | "
                     f"{rep} |")
    section = ""
    for r in results:
        st = BY_ID[r.id]
        if st.section.name != section:
            section = st.section.name
            lines += ["", f"## Section {st.section.number}: {st.section.title}"]
        lines += ["", f"### {_heading(st)}", "",
                  f"*{st.kind}, Section {st.section.number}*", "",
                  f"**Formalisation.** {_plain(st.formalization)}"
                  + (f" (Notation: {', '.join(st.notation)}, above.)" if st.notation else ""),
                  "", f"**In words.** {_plain(st.statement)}", "",
                  f"**Verdict:** {_verdict_line(r.check, r.failure)} ({r.seconds:.2f} s).  "
                  f"{_plain(r.check.reason)}"]
        cex = r.check.counterexample
        if cex:
            lines += ["", f"Counterexample: `{compact(cex)}`"]
            if isinstance(cex.get("spec"), dict):
                name = f"{_slug(r.id)}.svg"
                if _picture(cex["spec"], pictures / name):
                    lines += ["", f"![counterexample of {r.id}](claims/{name})"]
        if r.readings:
            lines += ["", "Other readings:", ""]
            for rd in r.readings:
                extra = (f" Counterexample: `{compact(rd.check.counterexample)}`."
                         if rd.check.counterexample else "")
                lines.append(f"- *{_plain(rd.reading)}*: {_verdict_line(rd.check)}.  "
                             f"{_plain(rd.check.reason)}{extra}")
        if r.repair:
            lines += ["", f"**Repair.** {_plain(r.repair.statement)}", "",
                      f"Repair verdict: {_verdict_line(r.repair.check)}.  "
                      f"{_plain(r.repair.check.reason)}"]
            for art in r.repair.check.evidence.get("artifacts", ()):
                (pictures / art["name"]).write_text(art["text"], encoding="utf-8")
                lines += ["", f"Evidence: [{art['name']}](claims/{art['name']}) "
                              f"({_plain(art['what'])})."]
    page = "\n".join(lines) + "\n"
    out.write_text(page, encoding="utf-8")
    return page
