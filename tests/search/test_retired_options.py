"""Policy files written before an option tried and not adopted was removed read without it,
unless they were trained with it."""

from __future__ import annotations

import pytest

from vigil.config import ConfigError, to_dict
from vigil.policies.config import load_search_config, search_config_of


def stored(**retired) -> dict:
    """The fast recipe as a policy file stores it, with retired options written in."""
    config = to_dict(load_search_config("search/fast"))
    config["env"]["last_action"] = {"enabled": retired.get("last_action", False), "still_m": 0.02,
                                    "still_deg": 2.0}
    config["env"]["reward"]["success_bonus"] = retired.get("success_bonus", 0.0)
    config["qnet"]["conv"] = retired.get("conv", "paper")
    return {"config": config}


def test_a_policy_stored_with_the_retired_options_off_reads_without_them():
    assert search_config_of(stored()) == load_search_config("search/fast")


@pytest.mark.parametrize("option, value, name", [("last_action", True, "env.last_action"),
                                                 ("success_bonus", 0.5, "env.reward.success_bonus"),
                                                 ("conv", "nature", "qnet.conv")])
def test_a_policy_trained_with_a_retired_option_is_refused_naming_it(option, value, name):
    with pytest.raises(ConfigError, match=f"{name}: this policy was trained with an option since removed"):
        search_config_of(stored(**{option: value}))
