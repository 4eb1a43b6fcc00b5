"""Benchmarks of pkblc_ros: each figure beside a ceiling measured in the same run.

Not part of the installed package: run from the repository root (``python -m
benchmarks.bench_core``); see benchmarks/README.md.
"""
