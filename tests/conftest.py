"""Test configuration: deterministic hypothesis profiles (``ci`` when CI is set, else ``dev``),
the cyclic collector kept off what the collection made, the guard of ``make test-fast``
against tests that start processes unmarked, how pytest-xdist shares the modules out (the
claims catalogue's modules together, first), and CPU seconds per test when
``PIPECHAIN_TEST_CPU`` asks (:mod:`tests.cpu_time`)."""

from __future__ import annotations

import contextlib
import gc
import multiprocessing.process
import os
import re
import subprocess
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci" if os.environ.get("CI") else os.environ.get("HYPOTHESIS_PROFILE", "dev"))


FORBID_PROCESSES = os.environ.get("PIPECHAIN_TEST_FAST") == "1"
CPU_TOP = os.environ.get("PIPECHAIN_TEST_CPU", "")


def pytest_configure(config):
    """matplotlib builds its font cache once per machine by running ``fc-list``: under
    ``make test-fast`` that process starts here, before any test, rather than inside the
    first test that draws; not in pytest-xdist's controller, which runs no test (the
    import alone is 0.2-0.4 s).  ``PIPECHAIN_TEST_CPU=N``: the CPU time plugin, in the
    controller and in each worker."""
    workers = config.getoption("numprocesses", None)
    controller = bool(workers) and not hasattr(config, "workerinput")
    if CPU_TOP:
        from tests.cpu_time import CpuTime

        config.pluginmanager.register(CpuTime(int(CPU_TOP)), "pipechain-cpu-time")
    if FORBID_PROCESSES and not controller:
        with contextlib.suppress(ImportError):
            import matplotlib.font_manager  # noqa: F401


# the collector's first threshold during the tests (Python's default is 700 allocations)
YOUNG_THRESHOLD = 20_000


def pytest_collection_finish(session: pytest.Session) -> None:
    """What the imports and the collection made (the project's modules, sympy's, Z3's, the
    test modules and their items: some 250,000 objects) lives until the process ends, so it
    is frozen out of the cyclic collector's reach, as a server does after its start-up
    (:func:`service.app.freeze_startup_objects`), and the youngest generation is collected
    every 20,000 allocations rather than 700.  The tests allocate sympy and exact numbers
    by the million: a worker of ``make test-fast`` spent about 3 s of its 55 s of CPU in
    the collector, 1.8 s of it in some twenty full collections over 400,000 objects.
    Cycles made later are still collected; no test's outcome depends on when."""
    gc.collect()
    gc.freeze()
    _, middle, old = gc.get_threshold()
    gc.set_threshold(YOUNG_THRESHOLD, middle, old)


# make test-fast's marker expression (the Makefile), and a module mark that it deselects
FAST_MARKERS = "not processes and not slow"
LEFT_OUT = re.compile(r"^pytestmark\s*=.*\bpytest\.mark\.(processes|slow)\b", re.MULTILINE)


def pytest_ignore_collect(collection_path: Path, config: pytest.Config) -> bool | None:
    """Under ``make test-fast``, a module whose every test its own ``pytestmark`` marks
    ``processes`` or ``slow`` (a line ``pytestmark = ...pytest.mark.processes...`` at the
    top level, which marks every test of the module) is not imported: every one of its
    tests would be deselected, and importing the twenty service and subprocess modules in
    each worker cost about 0.5 s of its collection.  Any other run collects them."""
    if (not FORBID_PROCESSES or config.getoption("markexpr", "") != FAST_MARKERS
            or collection_path.suffix != ".py" or not collection_path.name.startswith("test_")):
        return None
    return True if LEFT_OUT.search(collection_path.read_text(encoding="utf-8")) else None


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


def pytest_collection_modifyitems(items):
    """Give each schemathesis test its operation in its node id.

    schemathesis names its items ``test_x[POST /v1/decide]``, but under pytest 9 (node ids
    built from the original name and the parametrisation, not the name) they all get the
    id ``...::test_x``.  pytest-xdist schedules by node id, and with ``--dist loadscope``
    it ran one of the 26 items and reported one pass: the 23 "missing" tests of the
    fifth session.  The operation label is put back as the id's parameters.
    """
    for item in items:
        node_id = getattr(item, "_id", None)
        if (type(item).__name__ == "SchemathesisFunction" and node_id is not None
                and node_id.params is None and item.name.startswith(f"{item.originalname}[")):
            item._id = node_id.with_params(item.name[len(item.originalname) + 1:-1])


# The modules that run the claims catalogue (:func:`proofs_check.catalogue.run_claim`, whose
# checks keep their results in per-process caches): one pytest-xdist scope, so that the
# catalogue is computed once, on one worker, and not once per module on either worker.
CATALOGUE_MODULES = "tests/integration/test_claims_"
CATALOGUE_SCOPE = "the claims catalogue"
# What costs most starts first (longest first), so that no worker is left with a tail:
# the catalogue, then the costliest modules (ordering only; every module still runs; the
# schemathesis module, minutes under ``make test``, is not collected by ``make test-fast``).
# (measured under ``make test``: the quorum about 155 s, schemathesis about 150 s and
# since the ninth session about 45 s more, its tests built when they run rather than at
# every worker's collection, the jumping path search about 130 s, the random atlases about
# 70 s, the atlas replay and the 2,000 mixed-joint chains about 50 s each)
FIRST = (CATALOGUE_SCOPE, "tests/integration/test_quorum_agreement.py",
         "tests/integration/test_service_schemathesis.py",
         "tests/property/test_paths_accelerate.py", "tests/property/test_atlas_random.py",
         "tests/property/test_atlas_accelerate.py", "tests/property/test_joints_reference.py",
         "tests/property/test_certificates.py", "tests/property/test_network_prove.py")


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """Under ``--dist loadscope``: a module is a scope, as there, except that the catalogue's
    modules are one scope; the scopes of ``FIRST`` are handed out before the others."""
    if config.getvalue("dist") != "loadscope":
        return None
    from xdist.scheduler import LoadScopeScheduling

    class CatalogueTogether(LoadScopeScheduling):
        def _split_scope(self, nodeid: str) -> str:
            if nodeid.startswith(CATALOGUE_MODULES):
                return CATALOGUE_SCOPE
            return super()._split_scope(nodeid)

        def _assign_work_unit(self, node) -> None:
            for scope in reversed(FIRST):
                if scope in self.workqueue:
                    self.workqueue.move_to_end(scope, last=False)
            super()._assign_work_unit(node)

    return CatalogueTogether(config, log)
