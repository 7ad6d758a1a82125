"""`vigil sim-check` writes its images and summary and grasps an object."""

from __future__ import annotations

import json

import cv2

from vigil.cli import main


def test_sim_check_writes_images_and_summary(tmp_path, capsys):
    assert main(["sim-check", "--out", str(tmp_path), "--seed", "1"]) == 0
    for name in ("rgb.png", "depth.png", "segmentation.png", "rgb_after_lift.png"):
        image = cv2.imread(str(tmp_path / name))
        assert image is not None and image.shape == (240, 320, 3), name
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["grasp"]["holding"] and summary["grasp"]["lifted_m"] > 0.08
    assert abs(summary["drive"]["distance_m"] - 0.5) < 0.025
    assert "timings_s" in summary and "wrote" in capsys.readouterr().out


def test_cli_reports_bad_config_without_a_traceback(capsys):
    assert main(["sim-check", "--config", "backend/ros"]) == 2
    assert "no built-in config named 'backend/ros'" in capsys.readouterr().err
