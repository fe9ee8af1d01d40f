"""A bare FastAPI JSON endpoint, the yardstick of ``bench/service.py``: the same route path,
the body read, a fixed small JSON answer, no solver."""

from __future__ import annotations

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse

app = FastAPI()


@app.post("/v1/decide")
async def decide(request: Request) -> JSONResponse:
    await request.body()
    return JSONResponse({"outcome": "exit", "bounces": 8, "at": ["19/4", "0"]})


@app.get("/healthz")
async def healthz() -> JSONResponse:
    return JSONResponse({"status": "ok"})
