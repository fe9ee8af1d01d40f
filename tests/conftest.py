"""Test configuration: deterministic hypothesis profiles (``ci`` when CI is set, else ``dev``),
and the guard of ``make test-fast`` against tests that start processes unmarked."""

from __future__ import annotations

import contextlib
import multiprocessing.process
import os
import subprocess

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci" if os.environ.get("CI") else os.environ.get("HYPOTHESIS_PROFILE", "dev"))


FORBID_PROCESSES = os.environ.get("PIPECHAIN_TEST_FAST") == "1"

if FORBID_PROCESSES:
    # matplotlib builds its font cache once per machine by running ``fc-list``; let that
    # process start here, before any test, rather than inside the first test that draws
    with contextlib.suppress(ImportError):
        import matplotlib.font_manager  # noqa: F401


class SpawnedAProcess(AssertionError):
    """A test without the ``processes`` marker started a process (``make test-fast``)."""


def _refuse(*args: object, **kwargs: object) -> None:
    raise SpawnedAProcess("this test starts a process: mark it @pytest.mark.processes")


@pytest.hookimpl(wrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """Under ``PIPECHAIN_TEST_FAST=1`` (``make test-fast``), a test not marked
    ``processes`` fails when it (or a fixture it sets up) starts a process."""
    if not FORBID_PROCESSES or item.get_closest_marker("processes") is not None:
        return (yield)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(subprocess.Popen, "__init__", _refuse)
        mp.setattr(multiprocessing.process.BaseProcess, "start", _refuse)
        return (yield)
