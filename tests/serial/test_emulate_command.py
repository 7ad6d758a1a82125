"""`vigil emulate` serves every device and writes a driver config that reaches them."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from vigil.cli import main
from vigil.hal import load_robot_config, make_robot


def test_emulate_serves_the_robot_described_by_the_config_it_writes(tmp_path, udp_port):
    runner = threading.Thread(target=main, args=(["emulate", "--dir", str(tmp_path), "--udp-port",
                                                  str(udp_port), "--duration", "2.5"],))
    runner.start()
    try:
        deadline = time.monotonic() + 2.0
        while not (tmp_path / "robot.yaml").is_file() and time.monotonic() < deadline:
            time.sleep(0.02)
        with make_robot(load_robot_config(tmp_path / "robot.yaml")) as robot:
            end = robot.base.drive(0.3, 0.0, 0.3)
            assert end.x == pytest.approx(0.09, abs=0.02)
            robot.pan_tilt.set_angles(0.3, 0.0)
            assert robot.camera.read().depth.max() > 0.3
            assert np.isfinite(robot.arm.joint_positions()).all()
    finally:
        runner.join(timeout=5.0)


def test_the_sapien_mode_emulates_the_mavlink_gimbal_only(tmp_path, capsys):
    config = tmp_path / "ptu.yaml"
    config.write_text("backend: serial\nserial:\n  pan_tilt:\n    driver: ptu46\n")
    argv = ["emulate", "--dir", str(tmp_path), "--duration", "0.1", "--mode", "sapien"]
    assert main([*argv, "--config", str(config)]) == 2
    assert "the SAPIEN-backed mode emulates the MAVLink gimbal only" in capsys.readouterr().err


def test_emulate_lists_the_faults_it_can_inject(capsys):
    with pytest.raises(SystemExit):
        main(["emulate", "--fault", "gremlins"])
    assert "invalid choice: 'gremlins' (choose from 'nominal', 'corrupted_crc'" in capsys.readouterr().err
