"""service.malloc: the arena cap and the trim are glibc's calls, made where glibc is."""

from __future__ import annotations

import platform

import pytest

from service import malloc

glibc = pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="glibc only")


@glibc
def test_the_arena_cap_is_set_unless_the_environment_sets_it(monkeypatch):
    monkeypatch.delenv("MALLOC_ARENA_MAX", raising=False)
    assert malloc.limit_arenas(16)  # generous: this test process keeps its arenas
    monkeypatch.setenv("MALLOC_ARENA_MAX", "4")
    assert not malloc.limit_arenas(16)


@glibc
def test_trim_gives_freed_pages_back():
    """Blocks under the mmap threshold live in the heap; every other one freed leaves
    holes of whole pages there, which malloc_trim(0) returns to the system."""
    blocks = [bytearray(64 << 10) for _ in range(400)]
    del blocks[::2]
    assert malloc.trim()
