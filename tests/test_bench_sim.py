"""Smoke runs of the simulation benchmarks: they measure and write their JSON."""

from __future__ import annotations

import json

import pytest

from vigil.cli import main


def test_hal_sim_benchmark_writes_every_resolution(tmp_path, capsys):
    assert main(["bench", "hal-sim", "--frames", "2", "--steps", "50", "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "hal_sim.json").read_text())
    assert set(result["frame_ms"]) == {"84x84", "160x120", "320x240", "640x480"}
    assert result["hal_steps_per_s"] > 0 and result["first_frame_s"] > 0
    assert result["commit"] and result["machine"]["cores"] >= 1
    assert "raw SAPIEN ms" in capsys.readouterr().out


def test_search_env_benchmark_compares_loops(tmp_path):
    assert main(["bench", "search-env", "--steps", "60", "--workers", "2", "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "search_env.json").read_text())
    assert result["env_steps_per_s"] > 0 and result["collector_2_workers_steps_per_s"] > 0
    assert result["env_default_shader_steps_per_s"] > 0 and result["shader"] == "minimal"
    assert result["env_baseline_steps_per_s"] > 0 and result["env_60hz_steps_per_s"] > 0
    assert result["hal_loop_60hz_steps_per_s"] > 0 and result["physics_hz"] == 30.0
    assert 0 < result["env_over_hal"] <= 1.5


def test_search_physics_benchmark_runs_the_shipped_policy_at_both_rates(tmp_path, capsys):
    assert main(["bench", "search-physics", "--steps", "20", "--actions", "16", "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "search_physics.json").read_text())
    assert set(result["rates_hz"]) == {"60", "30"} and result["search_robot_hz"] == 30.0
    for row in result["rates_hz"].values():
        assert 0.0 <= row["policy"]["success_rate"] <= 1.0 and row["policy"]["steps"] >= 20
        assert sum(a["count"] for a in row["actions"].values()) == 16
    assert "30 Hz" in capsys.readouterr().out


def test_floor_items_benchmark_gives_the_same_weights_the_same_rates_and_names_a_missing_file(tmp_path):
    from vigil.perception.learned_detector import DEFAULT_WEIGHTS

    args = ["bench", "floor-items", "--layouts", "1", "--out", str(tmp_path)]
    assert main([*args, "--weights", str(DEFAULT_WEIGHTS)]) == 0
    result = json.loads((tmp_path / "floor_items.json").read_text())
    assert result["detectors"] == ["shipped", "candidate"] and result["all"]["views"] >= 10
    assert result["all"]["shipped"] == result["all"]["candidate"]
    assert set(result["by_distance"]) == {"0.5", "0.65", "0.8", "1.2", "1.6", "2.2", "3.0"}
    below = [band["depression_deg"] for band in result["by_distance"].values()]
    assert below == sorted(below, reverse=True) and below[0] > 55 > below[-1]  # nearer looks down more
    assert result["weights"]["shipped"] == "perception/weights/detector.pt"
    assert (tmp_path / "floor_items.md").read_text().startswith("# Items dropped on the floor")
    with pytest.raises(SystemExit, match="is not a file"):
        main([*args, "--weights", str(tmp_path / "missing.pt")])
