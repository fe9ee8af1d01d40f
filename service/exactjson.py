"""Request bodies decoded with exact numbers (:func:`solver.jsonexact.loads`).

``ExactRoute`` is the route class of the query routers: FastAPI and the routes' own
dependencies read the body through :meth:`ExactRequest.json`, so ``1.0`` reaches every
field as the integer 1 (a JSON Schema integer) and ``0.5`` as an exact ``Decimal`` that the
field rejects by name; no float decides whether a number is an integer.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from typing import Any

from fastapi import Request, Response
from fastapi.routing import APIRoute

from solver.jsonexact import loads

__all__ = ["ExactRequest", "ExactRoute"]


class ExactRequest(Request):
    """A request whose JSON body has exact numbers."""

    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            self._json = loads(await self.body())
        return self._json


class ExactRoute(APIRoute):
    """A route that hands its handler an :class:`ExactRequest`."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def exact(request: Request) -> Response:
            return await handler(ExactRequest(request.scope, request.receive))

        return exact
