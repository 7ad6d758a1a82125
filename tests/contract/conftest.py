"""The HAL contract suite runs once per backend; each backend supplies a harness."""

from __future__ import annotations

import pytest

from .harness_serial import SerialHarness
from .harness_sim import SimHarness

HARNESSES = {"serial": SerialHarness, "sim": SimHarness}


@pytest.fixture(params=sorted(HARNESSES), scope="module")
def harness(request):
    made = HARNESSES[request.param]()
    yield made
    made.close()


@pytest.fixture
def robot(harness):
    """The harness's robot, every device ACTIVE: one a test left in FAULT (a link lost on a
    loaded machine) is reconnected, so one lost link does not fail the tests after it too."""
    harness.robot.reconnect()
    return harness.robot
