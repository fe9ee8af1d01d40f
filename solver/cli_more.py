"""Subcommands beyond ``decide``: partition, prove, orbits, render, search."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["register"]


def register(sub: Any, each: Callable[..., int]) -> None:
    """Add the subcommands that exist so far to the ``pipechain`` parser."""
