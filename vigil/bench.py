"""What every benchmark result records: the machine, the commit, and an atomic JSON write."""

from __future__ import annotations

import os
import platform
import subprocess
from pathlib import Path
from typing import Any

from vigil.io import write_json_atomic

PROJECT_ROOT = Path(__file__).resolve().parent.parent
RESULTS_DIR = Path("benchmarks/results")


def machine_info() -> dict[str, Any]:
    model = ""
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        model = next((line.split(":", 1)[1].strip() for line in cpuinfo.read_text().splitlines()
                      if line.startswith("model name")), "")
    return {"cpu": model or platform.processor(), "cores": os.cpu_count(),
            "python": platform.python_version(), "system": platform.platform(),
            "matmul_gflops": matmul_gflops()}


def matmul_gflops(size: int = 1024, repeats: int = 5) -> float:
    """The machine's speed when a result is written, right after its run (best of `repeats`
    float32 matrix products): the same machine type has run at a third of its usual speed on
    some days, so timings in results are read against it."""
    import time

    import numpy as np

    a = np.random.default_rng(0).standard_normal((size, size), dtype=np.float32)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        a @ a
        best = min(best, time.perf_counter() - start)
    return round(2 * size**3 / best / 1e9, 1)


def git_commit(root: Path = PROJECT_ROOT) -> str:
    """The checked-out commit, with "+changes" when tracked files differ from it (results under
    benchmarks/results do not count: a rerun rewrites them)."""
    def git(*args: str) -> str:
        done = subprocess.run(["git", *args], capture_output=True, text=True, check=True, cwd=root)
        return done.stdout.strip()

    try:
        head = git("rev-parse", "--short", "HEAD")
        changed = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!benchmarks/results")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return f"{head}+changes" if changed else head


def write_result(name: str, data: dict[str, Any], results_dir: Path = RESULTS_DIR) -> Path:
    """Write `data` plus commit and machine to ``results_dir/name.json``."""
    return write_json_atomic(results_dir / f"{name}.json",
                             {**data, "commit": git_commit(), "machine": machine_info()})
