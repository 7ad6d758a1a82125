"""Configuration errors name the field and say what is valid."""

from __future__ import annotations

import pytest

from vigil.config import ConfigError
from vigil.hal import load_robot_config


@pytest.mark.parametrize("overrides, message", [
    ({"backend": "ros"}, "backend: 'ros' is not one of 'sim', 'serial'"),
    ({"camera.width": "wide"}, "camera.width: expected a number, got 'wide'"),
    ({"camera.width": 8}, r"camera: width: 8 is outside \[16, 4096\]"),
    ({"camera.widht": 84}, "camera: unknown key\\(s\\) 'widht'; valid keys: width"),
    ({"pan_tilt.tilt_limits_deg": [31, -47]}, "tilt_limits_deg: low 31.0 must be below high -47.0"),
    ({"sim.physics_hz": 5}, r"physics_hz: 5.0 is outside \[30, 2000\]"),
    ({"sim.shader": "fancy"}, "shader: 'fancy' is not one of default, minimal"),
    ({"arm.home": [0, 0, 0]}, "home: need 6 values, got 3"),
    ({"base.width": 0}, r"base: length and width \(the base's footprint\) must be > 0"),
])
def test_invalid_values_name_the_field(overrides, message):
    with pytest.raises(ConfigError, match=message):
        load_robot_config("backend/sim", overrides)


def test_unknown_config_name_lists_the_built_in_ones():
    known = "no built-in config named 'backend/ros'; known: backend/serial, backend/sim"
    with pytest.raises(ConfigError, match=known):
        load_robot_config("backend/ros")


def test_missing_config_file_is_reported(tmp_path):
    with pytest.raises(ConfigError, match="config file not found"):
        load_robot_config(tmp_path / "absent.yaml")


def test_malformed_yaml_is_reported(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("backend: [sim\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_robot_config(path)


def test_an_empty_config_file_is_an_error_not_the_defaults(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("")
    with pytest.raises(ConfigError, match="the file is empty"):
        load_robot_config(path)
    path.write_text("{}\n")
    assert load_robot_config(path).backend == load_robot_config().backend
