"""JSON responses encoded by orjson (the extra ``pipechain[fast]``), else by the standard library.

Starlette's ``JSONResponse`` calls ``json.dumps``; orjson writes the same compact JSON
several times faster (a decision of the 5-segment chain of ``bench/service.py``: about
20 us instead of 60 us).  orjson refuses an integer beyond 64 bits (a bounce count can
be one) and a non-string key; such an answer is encoded by ``json.dumps`` as before, so
the bytes are valid JSON either way.
"""

from __future__ import annotations

import json
from typing import Any

from starlette.responses import JSONResponse as _StarletteJSON

try:  # the extra pipechain[fast]
    import orjson
except ImportError:  # pragma: no cover - without the extra: the standard library
    orjson = None  # type: ignore[assignment]

__all__ = ["JSONResponse", "dumps"]


def dumps(content: Any) -> bytes:
    """``content`` as compact UTF-8 JSON (orjson when it can, else ``json.dumps``)."""
    if orjson is not None:
        try:
            return orjson.dumps(content)
        except TypeError:  # an integer past 64 bits, a non-string key
            pass
    return json.dumps(content, ensure_ascii=False, allow_nan=False, indent=None,
                      separators=(",", ":")).encode("utf-8")


class JSONResponse(_StarletteJSON):
    """Starlette's ``JSONResponse``, encoded by :func:`dumps`."""

    def render(self, content: Any) -> bytes:
        return dumps(content)
