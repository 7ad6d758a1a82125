"""The skills' config, one part per skill, as run configs and `--set` overrides name it."""

from __future__ import annotations

import pytest

from vigil.config import ConfigError, from_dict
from vigil.monitor.skills import SkillConfig

pytestmark = pytest.mark.fast


def test_each_skill_reads_its_own_part_and_a_key_outside_the_parts_names_them():
    config = from_dict(SkillConfig, {"arm": {"slide_joint_jump": 0.5}, "hand_over": {"height": 1.1},
                                     "lid": {"open_deg": 100.0}}, "skills")
    assert (config.arm.slide_joint_jump, config.hand_over.height, config.lid.open_deg) == (0.5, 1.1, 100.0)
    assert config.place == SkillConfig().place
    with pytest.raises(ConfigError, match="unknown key.*'slide_joint_jump'.*valid keys: arm, approach"):
        from_dict(SkillConfig, {"slide_joint_jump": 0.5}, "skills")
    with pytest.raises(ConfigError, match="carry_joints: need 6 values"):
        from_dict(SkillConfig, {"arm": {"carry_joints": [0.0, 1.0]}}, "skills")
