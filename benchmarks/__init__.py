"""Benchmarks: each prints a table and writes JSON with its commit, machine and config under
benchmarks/results/."""
