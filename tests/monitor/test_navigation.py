"""Stand-off points keep the base clear of the walls; a blocked side gives way to the next."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from vigil.hal.config import BaseConfig
from vigil.hal.errors import DeviceTimeoutError
from vigil.monitor.navigation import DroppedError, NavigationConfig, Navigator, _crosses

pytestmark = pytest.mark.fast


class StillBase:
    config = BaseConfig()

    def odometry(self):
        from types import SimpleNamespace

        return SimpleNamespace(x=0.0, y=0.0, yaw=0.0)


def navigator() -> Navigator:
    from types import SimpleNamespace

    return Navigator(SimpleNamespace(base=StillBase()), NavigationConfig())


def test_an_object_by_the_wall_is_approached_from_a_point_the_turning_base_clears():
    nav, c = navigator(), NavigationConfig()
    low, high = np.array([-2.85, -1.4, 0.0]), np.array([-2.7, -1.1, 0.05])  # a tool lying along the wall
    faces = [(False, 0.15, 1, 1.0, high[1]), (False, 0.07, 0, 1.0, high[0]), (True, 0.07, 0, -1.0, low[0])]
    points = nav._standing_points(sorted(faces), (low[:2] + high[:2]) / 2, low, high, 0.33)
    limit = c.room_half_size - c.base_radius - c.wall_clearance
    goal, axis, sign = points[0]
    assert np.all(np.abs(goal) <= limit + 1e-9)
    assert (axis, sign) == (0, 1.0)  # in front of the side facing the room, square to it
    goal, axis, _ = points[1]
    assert axis == 1 and goal[0] == pytest.approx(-limit)  # slid along the face, off the wall
    assert len(points) == 2  # no room between the tool and the wall


def test_a_blocked_side_gives_way_to_the_next_and_all_blocked_raises(monkeypatch):
    nav = navigator()
    tried = []

    def blocked_first(goal, axis, sign, extent):
        tried.append((axis, sign))
        if len(tried) == 1:
            raise DeviceTimeoutError("base", "blocked on the way: position not reached")

    monkeypatch.setattr(nav, "_stand_at", blocked_first)
    nav.stand_off(np.array([1.0, 1.0, 0.0]), np.array([1.2, 1.3, 0.1]))
    assert len(tried) == 2 and tried[0] != tried[1]

    def always_blocked(goal, axis, sign, extent):
        raise DeviceTimeoutError("base", "blocked on the way: position not reached")

    monkeypatch.setattr(nav, "_stand_at", always_blocked)
    with pytest.raises(DeviceTimeoutError, match="blocked"):
        nav.stand_off(np.array([1.0, 1.0, 0.0]), np.array([1.2, 1.3, 0.1]))


def test_the_way_to_the_far_side_of_an_object_goes_round_it_the_shorter_way():
    nav, c = navigator(), NavigationConfig()
    low, high = np.array([1.7, -0.23, 0.0]), np.array([2.0, 0.23, 0.44])  # a toolbox
    start, end = np.array([1.4, 0.0]), np.array([2.9 - 0.6, -0.1])  # from its -x side to beyond its +x side
    way = nav.way_round(start, end, [(low, high)])
    widened = c.base_radius + c.round_clearance
    assert len(way) == 2 and all(p[1] == pytest.approx(low[1] - widened) for p in way)  # round the -y corners
    assert nav.way_round(start, np.array([1.4, 1.0]), [(low, high)]) == []  # nothing between: straight


def test_no_way_round_an_object_whose_both_sides_touch_the_walls():
    nav = navigator()
    low, high = np.array([-0.3, -3.0, 0.0]), np.array([0.3, 3.0, 0.5])  # a wall-to-wall barrier
    assert nav.way_round(np.array([-1.0, 0.0]), np.array([1.0, 0.0]), [(low, high)]) is None


def test_the_way_goes_round_other_furniture_between_and_leaves_out_what_the_base_stands_in():
    nav, c = navigator(), NavigationConfig()
    table = np.array([1.0, -0.5, 0.0]), np.array([1.8, 0.5, 0.75])
    chair = np.array([-0.8, -0.35, 0.0]), np.array([-0.4, 0.25, 0.9])  # between the robot and the table
    start = np.array([-2.0, 0.0])
    end = np.array([1.0 - c.standoff - nav.half_size[0] - c.entry_distance, 0.1])  # the table's entry
    way = nav.way_round(start, end, [table, chair])
    assert len(way) == 2
    legs = list(zip([start, *way], [*way, end], strict=True))
    for low, high in (table, chair):
        body = low[:2] - nav.half_size[0], high[:2] + nav.half_size[0]
        assert not any(_crosses(a, b, *body) for a, b in legs)
    # standing by the chair, the way to the table's far side goes round the table, not the chair
    way = nav.way_round(np.array([-0.5, 0.0]), np.array([2.3, 0.0]), [table, chair])
    widened = c.base_radius + c.round_clearance
    assert [p[0] for p in way] == pytest.approx([1.0 - widened, 1.8 + widened])


TABLE = np.array([1.13, -2.93, 0.0]), np.array([2.38, -2.22, 0.75])
CHAIR = np.array([2.40, -1.84, 0.0]), np.array([2.87, -1.38, 0.9])  # off the table's corner, by the wall


def test_beside_an_extent_the_way_keeps_clear_of_it_and_of_every_other_widened_one():
    nav = navigator()
    start = np.array([1.76, -2.05])  # close beside the table's long side, the chair on the right
    end = np.array([2.55, -0.95])  # beyond the chair
    way = nav.way_round(start, end, [TABLE, CHAIR])
    assert way, "the chair is between"
    legs = list(zip([start, *way], [*way, end], strict=True))
    for low, high in (TABLE, CHAIR):
        body = low[:2] - nav.half_size[0], high[:2] + nav.half_size[0]
        assert not any(_crosses(a, b, *body) for a, b in legs[1:])
        assert not any(np.all(p > body[0]) and np.all(p < body[1]) for p in way)
        assert not _crosses(*legs[0], low[:2], high[:2])  # the first leg drives away from the table


def test_a_corner_the_turning_base_cannot_leave_has_no_way_out_and_is_tried_last(monkeypatch):
    nav = navigator()
    pocket = np.array([2.58, -2.37])  # between the table's end, the chair and the walls
    assert nav.way_round(pocket, np.array([0.29, 2.27]), [TABLE, CHAIR]) is None
    assert nav.way_round(np.array([1.76, -1.95]), pocket, [TABLE, CHAIR]) is None
    tried = []
    monkeypatch.setattr(nav, "_stand_at", lambda goal, axis, sign, extents: tried.append((axis, sign)))
    monkeypatch.setattr(nav.robot.base, "odometry", lambda: SimpleNamespace(x=1.76, y=-1.95, yaw=0.0))
    nav.stand_off(*TABLE, obstacles=[CHAIR])
    assert tried == [(1, 1.0)]  # the side facing the room, not the end in the corner


def test_a_step_into_an_extent_is_not_clear_one_away_from_it_is():
    nav = navigator()  # at the origin, facing +x; the front 0.225 m ahead
    ahead = (np.array([0.5, -0.3, 0.0]), np.array([0.8, 0.3, 0.45]))  # 0.275 m in front of the base
    assert not nav.step_is_clear(0.25, 0.0, [ahead], 0.05)
    assert nav.step_is_clear(-0.25, 0.0, [ahead], 0.05)
    assert nav.step_is_clear(0.25, 0.0, [(ahead[0] + [0.0, 0.8, 0.0], ahead[1] + [0.0, 0.8, 0.0])], 0.05)
    assert nav.step_is_clear(0.0, np.radians(30), [ahead], 0.05)  # the corners sweep 0.29 m out at most
    close = (np.array([0.28, -0.6, 0.0]), np.array([0.6, 0.6, 0.75]))  # a table 5.5 cm off the front
    assert not nav.step_is_clear(0.0, np.radians(30), [close], 0.0)  # a front corner swings into it
    beside = (np.array([-0.3, 0.25, 0.0]), np.array([0.3, 0.6, 0.45]))  # 0.06 m off the base's left side
    assert not nav.step_is_clear(0.0, np.radians(30), [beside], 0.05)
    assert nav.step_is_clear(0.25, 0.0, [beside], 0.05)  # driving along it, not into it
    post = (np.array([0.24, -0.2, 0.0]), np.array([0.34, -0.1, 1.0]))  # just ahead of the front right corner
    assert not nav.step_is_clear(0.0, np.radians(30), [post], 0.0)  # turning left swings the corner into it
    assert nav.step_is_clear(0.0, np.radians(-30), [post], 0.0)  # turning right draws it back


def test_a_side_where_work_was_blocked_comes_before_one_that_leaves_the_focus_out_of_reach(monkeypatch):
    nav = navigator()
    tried = []
    monkeypatch.setattr(nav, "_stand_at", lambda goal, axis, sign, extent: tried.append((axis, sign)))
    low, high = np.array([-1.0, 0.5, 0.0]), np.array([1.0, 1.5, 0.75])  # a table, 1 m deep
    near_far_edge = np.array([0.0, 1.45, 0.8])  # a bottle at the edge away from the room's middle
    nav.stand_off(low, high, near_far_edge, avoid=frozenset({(1, 1.0)}))
    assert tried == [(1, 1.0)]  # from the room's side the arm would not reach it
    tried.clear()
    nav.stand_off(low, high, np.array([0.0, 1.0, 0.8]), avoid=frozenset({(1, 1.0)}))
    assert tried == [(1, -1.0)]  # in the middle: the avoided side comes last


class DriftingBase:
    """A unicycle base whose turn rate is off by `drift` rad/s, as worn wheels are."""

    config = BaseConfig()

    def __init__(self, drift: float) -> None:
        self.pose, self.command, self.drift = np.zeros(3), (0.0, 0.0), drift

    def set_velocity(self, v: float, omega: float) -> None:
        self.command = (v, omega)

    def stop(self) -> None:
        self.command = (0.0, 0.0)

    def odometry(self):
        return SimpleNamespace(x=self.pose[0], y=self.pose[1], yaw=self.pose[2])

    def advance(self, dt: float) -> None:
        v, omega = self.command
        self.pose += dt * np.array([v * np.cos(self.pose[2]), v * np.sin(self.pose[2]), omega + self.drift])


def driving(base: DriftingBase, slips_at_s: float | None = None,
            config: NavigationConfig | None = None) -> Navigator:
    """A navigator over `base` on a simulated clock, the hand holding something until
    `slips_at_s` (None: empty all along)."""
    clock = SimpleNamespace(t=0.0)

    def sleep(dt: float) -> None:
        clock.t += dt
        base.advance(dt)

    def gripper_state() -> SimpleNamespace:
        return SimpleNamespace(holding=slips_at_s is not None and clock.t < slips_at_s)

    robot = SimpleNamespace(base=base, clock=SimpleNamespace(now=lambda: clock.t), sleep=sleep,
                            arm=SimpleNamespace(gripper_state=gripper_state))
    return Navigator(robot, config or NavigationConfig())


def test_a_drive_ends_on_its_heading_not_spun_towards_a_goal_a_little_aside():
    base = DriftingBase(drift=0.2)
    driving(base).drive_to(1.0, 0.0)
    assert np.hypot(base.pose[0] - 1.0, base.pose[1]) < 0.05
    assert abs(base.pose[2]) < np.radians(10)  # steering to the end spun it by 30 degrees


def test_a_base_carrying_something_stops_when_the_hand_loses_it():
    base = DriftingBase(drift=0.0)
    with pytest.raises(DroppedError, match="lost what it carried"):
        driving(base, slips_at_s=1.0).drive_to(2.0, 0.0)
    assert 0.2 < base.pose[0] < 0.5 and base.command == (0.0, 0.0)  # stopped by where it slipped
    base = DriftingBase(drift=0.0)
    driving(base, slips_at_s=1.0, config=NavigationConfig(stop_when_dropped=False)).drive_to(2.0, 0.0)
    assert base.pose[0] == pytest.approx(2.0, abs=0.05)
