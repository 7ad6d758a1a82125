"""Search training across a two-node Ray cluster on loopback, at a tiny size."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from .test_training import SHORT


def test_training_spreads_its_ray_actors_over_two_nodes(tmp_path):
    pytest.importorskip("ray")
    env = {**os.environ, "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}  # a fresh process, loopback only
    small = [f"--set={key}={value}" for key, value in SHORT.items()]
    command = [sys.executable, "-m", "vigil.cli", "bench", "ray-scaling", "--nodes", "2", "--actors", "2",
               "--steps", "200", "--out", str(tmp_path), *small]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    result = json.loads((tmp_path / "ray_scaling.json").read_text())["nodes"]["2"]
    assert result["actors"] == 2 and result["nodes_used"] == 2  # one actor on each node
    assert result["steps"] == 200 and result["updates"] > 0
    assert result["env_steps_per_s"] > 0 and result["learner_updates_per_s"] > 0
