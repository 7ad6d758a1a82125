"""What every benchmark result records: the machine, the commit, and an atomic JSON write."""

from __future__ import annotations

import os
import platform
import subprocess
from pathlib import Path
from typing import Any

from vigil.io import write_json_atomic

RESULTS_DIR = Path("benchmarks/results")


def machine_info() -> dict[str, Any]:
    model = ""
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        model = next((line.split(":", 1)[1].strip() for line in cpuinfo.read_text().splitlines()
                      if line.startswith("model name")), "")
    return {"cpu": model or platform.processor(), "cores": os.cpu_count(),
            "python": platform.python_version(), "system": platform.platform()}


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def write_result(name: str, data: dict[str, Any], results_dir: Path = RESULTS_DIR) -> Path:
    """Write `data` plus commit and machine to ``results_dir/name.json``."""
    return write_json_atomic(results_dir / f"{name}.json",
                             {**data, "commit": git_commit(), "machine": machine_info()})
