"""The error path, after ros2_control, on loopback links: a lost device goes to FAULT and only
reconnect() brings it back; a motion the world holds back raises BlockedError and leaves the
device ACTIVE. The skills back the base off for the one and never for the other."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from vigil.config import replace
from vigil.hal import BlockedError, DeviceLostError, DeviceState, EmergencyStopError, make_robot
from vigil.hal.serial.faults import Fault
from vigil.monitor.loop import SkillError
from vigil.monitor.planner import Step
from vigil.monitor.skills import HalSkills
from vigil.monitor.tasks import ROBOT

FAULT_WAIT = 2.0  # s: a lost link is noticed within link_timeout (0.35 s)


def _wait(condition, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


@pytest.fixture
def robot(robot_config, emulators):
    with make_robot(robot_config) as connected:
        yield connected


def _jam(arm_emulator) -> None:
    """The arm still answers, but its joints no longer follow targets (held by what they touch)."""
    handle = arm_emulator.handle

    def jammed(kind, message, now):
        if kind != "ARM_JOINT_TARGET":
            handle(kind, message, now)

    arm_emulator.handle = jammed


def test_a_lost_base_stays_in_fault_until_reconnect(robot, emulators):
    robot.base.set_velocity(0.2, 0.0)
    assert _wait(lambda: emulators.base.body.moving, 1.0)
    emulators.base.inject(Fault.DISCONNECT)
    assert _wait(lambda: robot.base.state is DeviceState.FAULT, FAULT_WAIT)
    assert robot.state is DeviceState.FAULT
    assert _wait(lambda: not emulators.base.body.moving, FAULT_WAIT)
    refused = r"\[base\] in FAULT: link to .* is down: .*; call reconnect\(\) once the device is back"
    with pytest.raises(DeviceLostError, match=refused):
        robot.base.set_velocity(0.2, 0.0)
    with pytest.raises(DeviceLostError, match=r"\[base\] in FAULT"):
        robot.base.odometry()  # no stale odometry either
    robot.base.stop()  # stopping is always allowed

    emulators.base.clear_fault()
    assert _wait(lambda: robot.base.link.healthy, 5.0)
    time.sleep(0.1)
    assert robot.base.state is DeviceState.FAULT  # the link came back; the device did not
    with pytest.raises(DeviceLostError, match=r"reset_estop\(\) does not clear a fault; call reconnect\(\)"):
        robot.base.reset_estop()
    assert robot.base.state is DeviceState.FAULT
    with pytest.raises(DeviceLostError, match=refused):
        robot.base.set_velocity(0.2, 0.0)
    assert not emulators.base.body.moving

    robot.reconnect()
    assert robot.base.state is DeviceState.ACTIVE and robot.state is DeviceState.ACTIVE
    assert emulators.base.armed  # re-checked and armed again
    start = emulators.base.body.x
    robot.base.drive(0.4, 0.0, 0.5)
    assert emulators.base.body.x - start == pytest.approx(0.2, abs=0.03)


@pytest.mark.parametrize("transport", ["pty"])
def test_reconnect_while_the_device_is_still_gone_fails_and_stays_in_fault(robot, emulators):
    emulators.base.inject(Fault.DISCONNECT)
    assert _wait(lambda: robot.base.state is DeviceState.FAULT, FAULT_WAIT)
    with pytest.raises(DeviceLostError, match=r"\[base\] cannot open"):
        robot.reconnect()
    assert robot.base.state is DeviceState.FAULT
    with pytest.raises(DeviceLostError, match=r"\[base\] in FAULT: cannot open .*call reconnect\(\)"):
        robot.base.set_velocity(0.1, 0.0)
    emulators.base.clear_fault()
    robot.base.reconnect()
    assert robot.base.state is DeviceState.ACTIVE


def test_an_estopped_device_lost_and_reconnected_is_still_estopped(robot, emulators):
    robot.estop()
    emulators.pan_tilt.inject(Fault.SILENT)
    assert _wait(lambda: robot.pan_tilt.state is DeviceState.FAULT, FAULT_WAIT)
    assert robot.state is DeviceState.FAULT
    emulators.pan_tilt.clear_fault()
    assert _wait(lambda: robot.pan_tilt.link.healthy, 5.0)
    robot.reconnect()
    assert robot.pan_tilt.state is DeviceState.ESTOPPED and robot.state is DeviceState.ESTOPPED
    with pytest.raises(EmergencyStopError):
        robot.pan_tilt.set_angles(0.2, 0.0)
    for device in robot.devices:
        device.reset_estop()
    robot.pan_tilt.set_angles(0.2, 0.0)
    assert robot.pan_tilt.angles() == pytest.approx((0.2, 0.0), abs=np.deg2rad(0.2))


def test_a_motion_the_world_holds_back_raises_blocked_and_the_device_stays_active(robot, emulators):
    _jam(emulators.arm)
    target = np.array([0.3, -0.2, 1.5, 0.1, 0.5, 0.2])
    with pytest.raises(BlockedError, match=r"\[arm\] joint target not reached within 0.30 s"):
        robot.arm.move_joints(target, timeout=0.3)
    assert robot.arm.state is DeviceState.ACTIVE
    robot.arm.open_gripper()  # it still takes commands


class NothingPerceived:
    """A world model that knows nothing (the skills under test need no object)."""

    def geometry(self, name):
        return None

    def forget(self, name):
        pass

    def took(self, name):
        pass

    def known(self):
        return {}

    def perceive(self, attend=()):
        return frozenset()


RISE_ARM = Step(("rise_arm", ROBOT), frozenset(), frozenset(), frozenset(), frozenset())


@pytest.fixture
def skill_robot(robot_config, emulators):
    config = replace(robot_config, {"arm.timeout": 0.3})  # a blocked arm gives up quickly
    with make_robot(config) as connected:
        yield connected


@pytest.mark.parametrize("transport", ["udp"])
def test_a_blocked_arm_makes_the_skill_back_the_base_off_and_try_again(skill_robot, emulators):
    _jam(emulators.arm)
    skills = HalSkills(skill_robot, NothingPerceived())
    with pytest.raises(SkillError, match=r"rise_arm.*\[arm\] joint target not reached") as raised:
        skills.execute(RISE_ARM)
    assert isinstance(raised.value.__cause__, BlockedError)  # blocked on the second try too
    back = skills.config.arm.blocked_back_off
    assert emulators.base.body.x == pytest.approx(-back, abs=0.05)  # backed off in between
    assert skill_robot.state is DeviceState.ACTIVE


@pytest.mark.parametrize("transport", ["udp"])
def test_a_lost_arm_stops_the_robot_and_the_skill_does_not_back_off(robot_config, emulators):
    config = replace(robot_config, {"arm.timeout": 3.0})
    with make_robot(config) as robot:
        _jam(emulators.arm)  # the move is still under way when the link goes
        skills = HalSkills(robot, NothingPerceived())
        threading.Timer(0.2, emulators.arm.inject, (Fault.DISCONNECT,)).start()
        started = time.monotonic()
        with pytest.raises(DeviceLostError, match=r"\[arm\] in FAULT: link to .* is down"):
            skills.execute(RISE_ARM)  # the lost device itself, not a SkillError to recover from
        assert time.monotonic() - started < 2.0  # it did not wait out the arm's timeout
        assert robot.arm.state is DeviceState.FAULT
        assert robot.base.state is DeviceState.ESTOPPED  # the rest of the robot is stopped
        time.sleep(0.2)
        assert emulators.base.body.stop_reason == "never moved" and emulators.base.body.x == 0.0
