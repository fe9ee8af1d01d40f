"""Benchmarks: each module measures and reports (JSON under bench/results/, and a table)."""
