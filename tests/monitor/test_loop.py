"""The monitor loop against a scripted world: a drop during transport is detected, searched
for and re-planned around; an impossible task leaves the robot stopped."""

from __future__ import annotations

import pytest

from vigil.hal.language import kind_of
from vigil.monitor.belief import ROBOT_STATE, source_of
from vigil.monitor.events import EventLog
from vigil.monitor.loop import ExecutionMonitor, MonitorConfig, SkillError
from vigil.monitor.planner import Planner
from vigil.monitor.selection import trained_selector
from vigil.monitor.tasks import PERSON, ROBOT, parse_task

CUP = "cup_0"


class ScriptedWorld:
    """The true state; perception sees its relations, the robot's devices its own state."""

    def __init__(self, atoms, drop_on_approach_to=None):
        self.atoms = set(atoms)
        self.drop_on_approach_to = drop_on_approach_to
        self.searched: list[str] = []
        self.stopped = False

    # Perception
    def perceive(self, attend=()):
        return frozenset(a for a in self.atoms if source_of(a) == "perception")

    # Searcher
    def search(self, name):
        self.searched.append(name)
        self.atoms.add(("found", ROBOT, name))
        return True

    # Skills
    def execute(self, step):
        if step.name == "localize":
            self.atoms.add(("found", ROBOT, step.action[2]))
            return
        self.atoms -= step.deletes
        self.atoms |= {a for a in step.adds if source_of(a) != "plan" and a[0] != "away"}
        if step.name == "leave":
            self.atoms.discard(("close_to", ROBOT, step.action[2]))
        if (
            step.name == "approach"
            and step.action[2] == self.drop_on_approach_to
            and ("holding", ROBOT, CUP) in self.atoms
        ):
            self.drop_on_approach_to = None
            self.atoms -= {("holding", ROBOT, CUP), ("found", ROBOT, CUP)}
            self.atoms |= {
                ("on", CUP, "floor_0"),
                ("hand_free", ROBOT),
                ("hand_open", ROBOT),
                ("free", ROBOT, CUP),
            }

    def robot_state(self):
        return frozenset(a for a in self.atoms if a[0] in ROBOT_STATE)

    def stop(self):
        self.stopped = True

    def look_where_slipped(self, name):
        return False  # nothing slips in these scripts but as `drop_on_approach_to` says


START = {("hand_free", ROBOT), ("hand_open", ROBOT), ("on", CUP, "table_0"), ("free", ROBOT, CUP)}


def _monitor(world, tmp_path):
    selector, _ = trained_selector()
    log = EventLog(tmp_path / "events.jsonl")
    return ExecutionMonitor(Planner(), selector, world, world, world, log, MonitorConfig(max_replans=2)), log


def test_drop_in_transport_is_detected_searched_and_replanned(tmp_path):
    world = ScriptedWorld(START, drop_on_approach_to=PERSON)
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    assert ("holding", PERSON, CUP) in world.atoms
    [failure] = result.failures
    assert failure.item == CUP and ("holding", ROBOT, CUP) in failure.expected
    assert ("holding", ROBOT, CUP) not in failure.perceived and failure.recovered
    assert CUP in world.searched
    assert len(result.plans) == 3  # fetch, hand over, hand over again from the floor
    recovery = [e for e in log.of("search") if e.get("reason") == "recovery"]
    assert recovery and (tmp_path / "events.jsonl").read_text().count("\n") == len(log.events)


def test_unreachable_subgoal_gives_up_and_stops_the_robot(tmp_path):
    world = ScriptedWorld({("hand_free", ROBOT), ("hand_open", ROBOT)})  # the cup is nowhere
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert not result.success and world.stopped
    assert "no plan reaches the goal" in result.reason and log.of("give_up")


class LateSightedWorld(ScriptedWorld):
    """The first view after the hand-over misses that the person holds the cup."""

    def __init__(self, atoms):
        super().__init__(atoms)
        self.missed = False

    def perceive(self, attend=()):
        seen = super().perceive(attend)
        if ("holding", PERSON, CUP) in seen and not self.missed:
            self.missed = True
            return seen - {("holding", PERSON, CUP)}
        return seen


def test_a_failure_is_recovered_when_the_next_look_shows_the_subgoal_reached(tmp_path):
    monitor, log = _monitor(LateSightedWorld(START), tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    [failure] = result.failures
    assert failure.phase == "postcondition" and ("holding", PERSON, CUP) in failure.expected
    assert failure.recovered and len(result.plans) == 2  # no new plan: the look showed it done


class NearSightedWorld(ScriptedWorld):
    """Items are seen only from next to the table they lie on; furniture from anywhere."""

    def search(self, name):
        self.searched.append(name)
        if kind_of(name) == "item" and ("close_to", ROBOT, "table_0") not in self.atoms:
            return False
        self.atoms.add(("found", ROBOT, name))
        return True

    def execute(self, step):
        super().execute(step)
        if step.name == "approach":
            self.atoms.add(("close_to", ROBOT, step.action[2]))


def test_an_item_not_seen_from_afar_is_searched_for_from_the_places_it_may_lie_on(tmp_path):
    world = NearSightedWorld(START)
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the shelf and hand it to the person"))
    assert result.success, result.reason
    assert world.searched[:5] == [CUP, "shelf_0", CUP, "table_0", CUP]  # the task's source first
    found = [e["reason"] for e in log.of("search") if e["found"] and e["object"] == CUP]
    assert found[0] == "subgoal near table_0"


class FarSightedWorld(NearSightedWorld):
    """Items are seen from anywhere, but what they rest on only from next to it (from afar the
    cup's mask spreads over the table's front: it is seen resting on nothing)."""

    def search(self, name):
        self.searched.append(name)
        self.atoms.add(("found", ROBOT, name))
        return True

    def perceive(self, attend=()):
        near = {a[2] for a in self.atoms if a[0] == "close_to" and a[1] == ROBOT}
        return frozenset(a for a in super().perceive(attend)
                         if not (a[0] == "on" and a[1] == CUP and a[2] not in near))


def test_an_item_seen_resting_on_nothing_is_looked_at_from_near_the_places_it_may_lie_on(tmp_path):
    world = FarSightedWorld(START | {("found", ROBOT, "table_0"), ("found", ROBOT, "shelf_0")})
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    [no_plan] = log.of("no_plan")
    reasons = [e["reason"] for e in log.of("search") if e["object"] == CUP]
    assert reasons == ["subgoal", "no_plan near table_0"]  # the task's source first


class FlickeringWorld(ScriptedWorld):
    """The robot stands at the edge of CloseTo the person: one look in three shows it close
    until it approaches the person for real."""

    def __init__(self, atoms):
        super().__init__(atoms)
        self.looks, self.approached = 0, False

    def perceive(self, attend=()):
        self.looks += 1
        near = {("close_to", ROBOT, PERSON)} if self.looks % 3 == 1 and not self.approached else set()
        return super().perceive(attend) | near

    def execute(self, step):
        super().execute(step)
        self.approached |= step.action == ("approach", ROBOT, PERSON)


def test_atoms_a_failure_found_missing_are_not_planned_from_on_a_flickering_look(tmp_path):
    world = FlickeringWorld(START)
    monitor, log = _monitor(world, tmp_path)
    monitor.config = MonitorConfig(max_replans=5)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    assert world.approached and len(result.failures) <= 2


TOOL, TOOLBOX = "screwdriver_0", "toolbox_0"
LETTING_GO_INSIDE = ("put_inside_end", "dispose_end")  # a template may plan either
TOOL_ON_TABLE = {("hand_free", ROBOT), ("hand_open", ROBOT), ("on", TOOL, "table_0"), ("free", ROBOT, TOOL)}


def _put_away(world, tmp_path):
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("put away the screwdriver in the toolbox"))
    assert result.success, result.reason
    return result, log


class NearWallWorld(ScriptedWorld):
    """What is disposed of lands behind the toolbox's near wall: neither perception nor the
    search sees it there until the robot looks from another side of the toolbox."""

    def __init__(self, atoms):
        super().__init__(atoms)
        self.disposed, self.looked_from = False, []

    def hidden(self) -> bool:
        return self.disposed and not self.looked_from

    def perceive(self, attend=()):
        seen = super().perceive(attend)
        return seen - {("inside", TOOL, TOOLBOX), ("found", ROBOT, TOOL)} if self.hidden() else seen

    def search(self, name):
        if name == TOOL and self.hidden():
            self.searched.append(name)
            return False
        return super().search(name)

    def execute(self, step):
        super().execute(step)
        self.disposed |= step.name in LETTING_GO_INSIDE

    def look_from_another_side(self, name):
        self.looked_from.append(name)


def test_an_item_let_go_out_of_sight_is_looked_for_from_another_side_of_its_container(tmp_path):
    world = NearWallWorld(TOOL_ON_TABLE)
    result, log = _put_away(world, tmp_path)
    [failure] = result.failures
    assert failure.action[0] in LETTING_GO_INSIDE and failure.recovered
    assert world.looked_from == [TOOLBOX]
    found = [e["reason"] for e in log.of("search") if e["found"] and e["object"] == TOOL]
    assert found[-1] == "recovery around toolbox_0" and not log.of("no_plan")


class BesideThePersonWorld(ScriptedWorld):
    """The person comes to the robot once it holds the cup: from then on it always looks close
    to them. Held out from where the robot happens to stand, the cup falls to the floor; the
    person takes it once the robot has approached them."""

    def __init__(self, atoms):
        super().__init__(atoms)
        self.approached = self.person_came = False

    def perceive(self, attend=()):
        return super().perceive(attend) | ({("close_to", ROBOT, PERSON)} if self.person_came else set())

    def execute(self, step):
        self.approached |= step.action == ("approach", ROBOT, PERSON)
        self.person_came |= step.name == "grasp_end"
        if step.name == "hand_over_end" and not self.approached:
            self.atoms -= {("holding", ROBOT, CUP), ("found", ROBOT, CUP)}
            self.atoms |= {("on", CUP, "floor_0"), ("hand_free", ROBOT), ("hand_open", ROBOT),
                           ("free", ROBOT, CUP)}
            return
        super().execute(step)


def test_a_hand_over_the_person_did_not_take_is_tried_again_after_approaching_them(tmp_path):
    world = BesideThePersonWorld(START)
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    [failure] = result.failures
    assert failure.action[0] == "hand_over_end" and failure.recovered
    assert world.approached and ("holding", PERSON, CUP) in world.atoms


def _fumbling(world, fumbles, error):
    """`world`, whose first step that `fumbles` is true of raises SkillError(error) instead."""
    execute, world.fumbled = world.execute, False

    def fumbling_execute(step):
        if fumbles(step) and not world.fumbled:
            world.fumbled = True
            raise SkillError(error)
        execute(step)

    world.execute = fumbling_execute
    return world


def test_after_a_hand_over_not_taken_the_person_is_approached_again_even_past_other_failures(tmp_path):
    floor_grasp = ("grasp_start", ROBOT, CUP, "floor_0")
    world = _fumbling(BesideThePersonWorld(START), lambda step: step.action == floor_grasp,
                      "the gripper closed on nothing at cup_0")
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    assert [f.action[0] for f in result.failures] == ["hand_over_end", "grasp_start"]
    assert world.fumbled and world.approached and ("holding", PERSON, CUP) in world.atoms


def test_an_item_still_in_the_hand_is_not_searched_for_in_recovery(tmp_path):
    world = _fumbling(ScriptedWorld(START), lambda step: step.name == "hand_over_start",
                      "cannot hold the object out towards person_0 with this grasp")
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    [failure] = result.failures
    assert failure.action[0] == "hand_over_start" and ("holding", ROBOT, CUP) in failure.perceived
    assert [e["object"] for e in log.of("search") if e["reason"] == "recovery"] == [PERSON]


def test_a_tool_still_in_the_hand_is_not_looked_for_around_the_container(tmp_path):
    world = _fumbling(NearWallWorld(TOOL_ON_TABLE), lambda step: step.name in LETTING_GO_INSIDE,
                      "letting go: [arm] joint target not reached")
    result, _ = _put_away(world, tmp_path)
    assert [f.phase for f in result.failures] == ["skill", "postcondition"]
    assert world.looked_from == [TOOLBOX]  # only once the hand had let go


class MisplacedWorld(ScriptedWorld):
    """From where the robot first stands, the cup on the table is perceived as `misplaced`
    (under the table, or above it, its bottom hidden); another side of the table shows it on it."""

    def __init__(self, atoms, misplaced):
        super().__init__(atoms)
        self.looked_from: list[str] = []
        self.misplaced = misplaced

    def perceive(self, attend=()):
        seen = super().perceive(attend)
        if self.looked_from:
            return seen
        return seen - {("on", CUP, "table_0")} | {self.misplaced}

    def look_from_another_side(self, name):
        self.looked_from.append(name)


@pytest.mark.parametrize("misplaced", [("under", CUP, "table_0"), ("under", "table_0", CUP)])
def test_with_no_plan_from_what_is_seen_the_items_place_is_looked_at_from_another_side(tmp_path, misplaced):
    world = MisplacedWorld(START | {("found", ROBOT, "table_0")}, misplaced)
    monitor, log = _monitor(world, tmp_path)
    result = monitor.run(parse_task("collect the cup from the table and hand it to the person"))
    assert result.success, result.reason
    assert log.of("no_plan") and world.looked_from == ["table_0"]
    assert [e["reason"] for e in log.of("search") if e["object"] == CUP][-1] == "no_plan around table_0"


class LidShuttingWorld(ScriptedWorld):
    """The toolbox lid falls shut, once, while the robot leaves the toolbox to fetch the tool."""

    shut = False

    def execute(self, step):
        super().execute(step)
        if step.name == "leave" and ("lid_open", TOOLBOX) in self.atoms and not self.shut:
            self.atoms.discard(("lid_open", TOOLBOX))
            self.shut = True


def _actions_until_caught(log) -> int:
    """Actions begun after the first `leave` (the lid shut during it) before a failure or a
    sub-goal left with no plan showed it."""
    events = [e for e in log.events if e["event"] in ("action", "failure", "no_plan")]
    left = next(i for i, e in enumerate(events) if e["event"] == "action" and e["action"][0] == "leave")
    caught = next(i for i, e in enumerate(events) if i > left and e["event"] != "action")
    return sum(e["event"] == "action" for e in events[left + 1:caught])


@pytest.mark.parametrize("monitoring, delay, success",
                         [("state_sequence", 0, True), ("step_local", 3, False)])
def test_a_lid_shut_while_fetching_is_caught_when_it_happens_against_the_state_sequence(
        tmp_path, monitoring, delay, success):
    world = LidShuttingWorld({("hand_free", ROBOT), ("hand_open", ROBOT), ("on", "hammer_0", "shelf_0"),
                              ("free", ROBOT, "hammer_0")})
    selector, _ = trained_selector()
    log = EventLog()
    config = MonitorConfig(max_replans=2, monitoring=monitoring)
    result = ExecutionMonitor(Planner(), selector, world, world, world, log, config).run(
        parse_task("put away the hammer in the toolbox"))
    assert world.shut
    assert _actions_until_caught(log) == delay
    assert result.success is success
    if success:
        assert log.of("rewind")[0]["to"] == 0 and ("inside", "hammer_0", TOOLBOX) in world.atoms
        assert [f.phase for f in result.failures] == ["prediction"]
