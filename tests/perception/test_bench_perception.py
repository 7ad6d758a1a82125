"""`vigil bench perception` on a tiny run: the results file has every key the issue asks for."""

from __future__ import annotations

import json

import numpy as np

from vigil.cli import main
from vigil.perception.relations import PREDICATES


def test_tiny_benchmark_writes_json_markdown_and_chart(tmp_path, capsys):
    out = tmp_path / "perception.json"
    assert main(["bench", "perception", "--scenes", "3", "--recognition-scenes", "2", "--detector", "sim",
                 "--out", str(out), "--set", "segmentation.seed=1"]) == 0
    result = json.loads(out.read_text())
    assert set(result["accuracy"]) == {"full", "bb", "gt_masks", "no_depth"}
    for column in result["accuracy"].values():
        assert set(column) == {*PREDICATES, "average"}
        assert all(v is None or 0.0 <= v <= 1.0 for v in column.values())
    assert result["scenes"] <= 3 and result["detector"] == "sim"
    assert result["settings"]["overrides"] == {"segmentation.seed": 1}
    assert result["latency_ms_320x240"] > 0 and result["batch_latency_ms_per_frame"]["sim"] > 0
    assert {"detector_map50", "commit", "machine"} <= set(result)
    recognition = result["recognition"]
    assert set(recognition) == {"robot", "person", "free"}
    assert sum(r["views"] for r in recognition.values()) >= 4  # some of the six staged views show the item
    # the simulated detector reads the segmentation: an item in full view is recognised
    assert all(r["accuracy"] is None or r["accuracy"] >= 0.5 for r in recognition.values())
    assert out.with_suffix(".md").read_text().startswith("# Predicate grounding")
    assert out.with_suffix(".png").read_bytes()[:4] == b"\x89PNG"
    assert "ours/paper" in capsys.readouterr().out


def test_scene_count_must_be_positive(capsys):
    assert main(["bench", "perception", "--scenes", "0"]) == 2
    assert "--scenes: 0 must be >= 1" in capsys.readouterr().err


def test_sensor_noise_makes_each_frame_of_a_batch_differ():
    from vigil.benchmarks.perception import SensorNoise, sensor_frame

    from .conftest import square_frame

    frame = square_frame()
    noise = SensorNoise(0.003, 3.0, np.random.default_rng(0), np.random.default_rng(1))
    first, second = (sensor_frame(frame, noise, None) for _ in range(2))
    assert first.rgb.dtype == np.uint8 and not np.array_equal(first.rgb, second.rgb)
    assert 2.0 < np.std(first.rgb.astype(float) - frame.rgb) < 4.0  # 3 grey levels, a few clipped
    assert not np.array_equal(first.depth, second.depth)
    assert abs(float(np.median(first.depth / frame.depth)) - 1.0) < 1e-3


def test_without_pixel_noise_the_image_is_untouched_and_depth_noise_is_unchanged():
    from vigil.benchmarks.perception import SensorNoise, sensor_frame

    from .conftest import square_frame

    def noise(rgb: float) -> SensorNoise:
        return SensorNoise(0.003, rgb, np.random.default_rng(0), np.random.default_rng(1))

    frame = square_frame()
    quiet, noisy = sensor_frame(frame, noise(0.0), None), sensor_frame(frame, noise(3.0), None)
    assert np.array_equal(quiet.rgb, frame.rgb)
    assert np.array_equal(quiet.depth, noisy.depth)  # pixel noise draws from its own generator


def test_pixel_noise_must_be_in_range(capsys):
    assert main(["bench", "perception", "--scenes", "1", "--rgb-noise", "-1"]) == 2
    assert "--rgb-noise: -1.0 grey levels is outside [0, 64]" in capsys.readouterr().err


def test_an_unknown_override_is_a_clear_error(capsys):
    assert main(["bench", "perception", "--scenes", "1", "--set", "segmentation.sead=1"]) == 2
    assert "unknown key(s) 'sead'" in capsys.readouterr().err
