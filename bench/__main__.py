"""``make bench``: run every benchmark in turn; each writes bench/results/*.json."""

from __future__ import annotations

import importlib
import sys

MODULES = ["bench.engine", "bench.accelerate", "bench.step_growth", "bench.answers",
           "bench.numbers", "bench.symbolic",
           "bench.startup", "bench.scaled", "bench.partition_smt", "bench.partition_accelerate",
           "bench.quorum", "bench.service", "bench.search", "bench.atlas", "bench.atlas_map",
           "bench.atlas_accelerate", "bench.atlas_vs_z3", "bench.certificates",
           "bench.certificate_size",
           "bench.certificate_jumps", "bench.certificate_cubic",
           "bench.prove_fixed_slope", "bench.paths_accelerate", "bench.networks",
           "bench.network_partition",
           "bench.network_accelerate", "bench.network_atlas", "bench.network_certificate",
           "bench.network_atlas_certificate",
           "bench.schemathesis_strict", "bench.joints", "bench.healthz_load", "bench.soak",
           "bench.worker_memory", "bench.iet", "bench.induction", "bench.induction_partition"]

if __name__ == "__main__":
    only = sys.argv[1:]
    for name in MODULES:
        if not only or any(o in name for o in only):
            importlib.import_module(name).main()
