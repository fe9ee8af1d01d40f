"""glibc's allocator in a server process: few arenas, so that freed memory is reused.

glibc gives a thread that finds the main arena locked an arena of its own, up to eight
per core; a server process has a dozen threads (the event loop, the in-process lane,
the worker pools' waiting threads, asyncio's default executor for the job store), and
each arena keeps the memory freed in it for that arena's next allocations, so freed
memory in one is not reused by another.  Under mixed load the resident memory of a
server process then creeps up while Python's own objects do not (tracemalloc sees no
growth: the bytes are in the allocator's free lists, and the numbers that GMP and
FLINT allocate are not Python's).  :func:`limit_arenas` caps them at
:data:`ARENA_MAX` (``mallopt(M_ARENA_MAX)``, the same as ``MALLOC_ARENA_MAX=2`` in the
environment), before the server starts its threads; :func:`trim` gives the free pages
back to the system (``malloc_trim(0)``).  Elsewhere than glibc both do nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
from typing import Any

__all__ = ["ARENA_MAX", "limit_arenas", "trim"]

ARENA_MAX = 2
_M_ARENA_MAX = -8  # glibc's malloc.h


@functools.cache
def _libc() -> Any:
    """glibc, or None (another C library: no mallopt or malloc_trim to call)."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        libc.gnu_get_libc_version  # noqa: B018 - glibc only
        libc.mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
        libc.malloc_trim.argtypes = [ctypes.c_size_t]
    except (OSError, AttributeError):
        return None
    return libc


def limit_arenas(arenas: int = ARENA_MAX) -> bool:
    """At most ``arenas`` malloc arenas in this process from now on; whether it took.

    Arenas already made stay (so call it before the threads start), and an environment
    that sets ``MALLOC_ARENA_MAX`` itself is left as it is."""
    import os

    libc = _libc()
    if libc is None or "MALLOC_ARENA_MAX" in os.environ:
        return False
    return bool(libc.mallopt(_M_ARENA_MAX, arenas))


def trim() -> bool:
    """Give the allocator's free pages back to the system; whether any were."""
    libc = _libc()
    return libc is not None and bool(libc.malloc_trim(0))
