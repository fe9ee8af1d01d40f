"""``python -m proofs_check [--only ID] [--json FILE] [--markdown FILE]``.

Prints one line per claim with its computed verdict, then the details.  Exits 0 when
every claim got a verdict (proved, refuted, checked or unknown), 1 when a claim has no
check.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from proofs_check.catalogue import ids, missing, run_all
from proofs_check.report import as_json, markdown, text


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m proofs_check", description=__doc__)
    p.add_argument("--only", action="append", help="check only this claim id (repeatable)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON")
    p.add_argument("--markdown", metavar="FILE", help="write docs/claims.md-style page")
    args = p.parse_args(argv)
    unknown_ids = [i for i in args.only or [] if i not in ids()]
    if unknown_ids:
        print(f"unknown claim id: {', '.join(unknown_ids)}", file=sys.stderr)
        return 2
    results = run_all(args.only)
    lacking = [] if args.only else missing()
    print(text(results, missing=lacking))
    if args.json:
        Path(args.json).write_text(json.dumps(as_json(results), indent=1), encoding="utf-8")
    if args.markdown:
        markdown(results, Path(args.markdown))
    return 1 if lacking else 0


if __name__ == "__main__":
    sys.exit(main())
