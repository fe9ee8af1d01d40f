"""``pipechain serve``: the HTTP service (:mod:`service.app`) under uvicorn."""

from __future__ import annotations

import os

import click

__all__ = ["serve"]


@click.command()
@click.option("--host", default="127.0.0.1", show_default=True, help="the address to bind")
@click.option("--port", type=int, default=None, help="the port to bind (default: $PORT or 8000)")
@click.option("--access-log", is_flag=True,
              help="log every request (also PIPECHAIN_ACCESS_LOG=1)")
def serve(host: str, port: int | None, access_log: bool) -> int:
    """Start the HTTP service: the viewer page at /, the API under /v1.

    Connections are bounded (PIPECHAIN_MAX_CONNECTIONS, PIPECHAIN_HEAD_TIMEOUT_S, ...), and
    SIGTERM stops it within PIPECHAIN_GRACE_S seconds.
    """
    from service.config import load_settings
    from service.server import run

    chosen = port if port is not None else int(os.environ.get("PORT", "8000"))
    # a line per request costs about a third of a quick decision's time; opt in
    logged = access_log or os.environ.get("PIPECHAIN_ACCESS_LOG", "") == "1"
    run(load_settings(), host=host, port=chosen, access_log=logged)
    return 0
