"""The search environment's detector comes from config: the simulator's detector (an oracle on
ground-truth segmentation) or the learned one on the camera's pixels; bad files are refused."""

from __future__ import annotations

import pytest
import torch

from vigil.checkpoint import CheckpointError
from vigil.cli import main
from vigil.config import ConfigError, from_dict
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env
from vigil.envs.visual_search import SearchAction
from vigil.perception.learned_detector import LearnedDetector
from vigil.perception.sim_detector import SimDetectorConfig
from vigil.policies.config import load_policy, load_search_config, search_config_of

SMALL = {"mental_map": {"history": 4, "size": 32}}


def test_the_learned_backend_runs_the_detector_on_frames_of_its_training_size():
    config = from_dict(SearchEnvConfig, {**SMALL, "detector": {"backend": "learned"}})
    env = make_search_env(config, seed=1)
    try:
        assert isinstance(env.detector, LearnedDetector)
        td = env.reset(env.reset_input(4242))
        assert (env.last_frame.rgb.shape[1], env.last_frame.rgb.shape[0]) == env.detector.frame_size
        action = torch.tensor(int(SearchAction.LOOK_LEFT))
        td["action"] = torch.nn.functional.one_hot(action, len(SearchAction))
        out = env.step(td)["next"]
        assert out["mental_map"].shape == (4, 32, 32)
        assert all(d.mask is None and d.label in env.detector.classes for d in env.last_detections)
    finally:
        env.robot.close()


def test_the_sim_backend_on_frames_without_segmentation_is_refused_at_start_naming_the_key():
    config = from_dict(SearchEnvConfig, SMALL)
    with pytest.raises(ConfigError, match="env.detector.backend: 'sim' reads the simulator's ground-truth"):
        make_search_env(config, robot_overrides={"sim.segmentation": False})


def test_missing_detector_weights_are_refused_naming_the_file(tmp_path):
    missing = {"backend": "learned", "weights": str(tmp_path / "no.pt")}
    config = from_dict(SearchEnvConfig, {"detector": missing})
    with pytest.raises(CheckpointError, match="no detector weights at .*no.pt"):
        make_search_env(config)


def test_a_corrupt_policy_file_is_a_clear_error_on_the_command_line(tmp_path, capsys):
    corrupt = tmp_path / "policy.pt"
    corrupt.write_bytes(b"\x80\x02 truncated pickle")
    with pytest.raises(CheckpointError, match="search policy .*policy.pt cannot be read"):
        load_policy(corrupt)
    assert main(["eval-search", "--policy", str(corrupt), "--steps", "1", "--searchers", "trained"]) == 2
    assert "policy.pt cannot be read" in capsys.readouterr().err


def test_the_shipped_policy_names_its_detector_and_older_files_read_as_the_simulated_one():
    state, config = load_policy()
    assert (config.env.detector.backend, config.env.detector.score_threshold) == ("sim", 0.1)
    assert config.env.detector == load_search_config("search/fast").env.detector and "actor" in state
    legacy = {"config": {"env": {"detector": {"miss_rate": 0.2}}}}
    assert search_config_of(legacy).env.detector.sim == SimDetectorConfig(miss_rate=0.2)


def test_eval_search_on_the_learned_detector_writes_its_own_result_with_the_transfer_gap(tmp_path):
    import json

    from vigil.policies.config import DEFAULT_POLICY

    args = ["eval-search", "--steps", "3", "--searchers", "trained", "--compare", str(DEFAULT_POLICY),
            "--set", "env.detector.backend=learned", "--out", str(tmp_path)]
    assert main(args) == 0
    result = json.loads((tmp_path / "visual_search_learned.json").read_text())
    assert result["detector"] == "learned" and set(result["policies"]) == {"trained", "compare"}
    gap = result["transfer_gap"]
    assert set(gap) == {"trained", "compare"}
    for name, row in gap.items():
        assert row["success_rate"] == result["policies"][name]["success_rate"]
        assert row["gap"] == row["sim_detector_success_rate"] - row["success_rate"]
    assert not (tmp_path / "visual_search.json").exists()


def test_a_learned_detector_runs_the_threads_its_config_names():
    from vigil.config import ConfigError
    from vigil.perception.detector_config import DetectorConfig, make_detector

    assert make_detector(DetectorConfig(backend="learned", threads=1)).config.threads == 1
    with pytest.raises(ConfigError, match="threads: 0 must be >= 1"):
        DetectorConfig(backend="learned", threads=0)
