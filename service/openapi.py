"""``python -m service.openapi`` prints the OpenAPI document; ``make openapi`` writes it.

The top-level ``openapi.json`` is this output, and a test fails when it differs from
``app.openapi()``.
"""

from __future__ import annotations

import json
from typing import Any

__all__ = ["document", "main", "render"]


def document() -> dict[str, Any]:
    """The OpenAPI document of :data:`service.app.app`."""
    from service.app import app

    return app.openapi()


def render(doc: dict[str, Any]) -> str:
    """The document as the golden file holds it: indented JSON and a final newline."""
    return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"


def main() -> None:
    print(render(document()), end="")


if __name__ == "__main__":
    main()
