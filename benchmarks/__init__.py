"""Benchmarks: ``python3 -m benchmarks`` prints one table per ``bench_*.py`` module."""
