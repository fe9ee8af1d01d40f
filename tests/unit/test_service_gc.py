"""A server freezes what start-up made (service.app.freeze_startup_objects, issue 11):
a full collection then walks none of it, and what is made later is still collected."""

from __future__ import annotations

import gc
import weakref

from service.app import freeze_startup_objects


class _Node:
    def __init__(self) -> None:
        self.me = self  # a cycle: only the collector frees it


def test_startup_objects_are_frozen_and_later_cycles_still_collected():
    try:
        frozen = freeze_startup_objects()
        assert frozen == gc.get_freeze_count() > 0
        node = _Node()
        gone = weakref.ref(node)
        del node
        gc.collect()
        assert gone() is None
    finally:
        gc.unfreeze()
