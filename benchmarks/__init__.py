"""Benchmarks: speed and quality figures, run from the repo root (python -m benchmarks.NAME); not installed."""
