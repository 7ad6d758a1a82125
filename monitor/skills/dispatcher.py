"""The skills as the monitor calls them: each plan action goes to the skill that carries it
out, over `hal.Robot` alone (so on either backend); object positions come from the monitor's
world model (what perception last saw)."""

from __future__ import annotations

from collections.abc import Callable

from vigil.envs.actions import SearchAction, apply_search_action
from vigil.hal import Robot
from vigil.hal.language import ROBOT

from ..loop import SkillError
from ..navigation import Box, Navigator
from ..planner import Atom, Step
from .approach import Approach
from .arm import ArmMotion
from .config import SkillConfig
from .container_view import ContainerView
from .errors import reported_as
from .grasp import GraspSkill
from .grasp_planning import GraspPlanner
from .hand_over import HandOverSkill
from .lid import LidSkill
from .memory import SkillMemory
from .place import PlaceSkill
from .scene import Scene, WorldModel

SEARCH_ACTIONS = {a.name.lower(): a for a in SearchAction}


class HalSkills:
    """The monitor's skills: each plan action goes to the skill that carries it out, a search
    action to the search's own motions."""

    def __init__(self, robot: Robot, world: WorldModel, config: SkillConfig | None = None) -> None:
        self.robot = robot
        self.config = c = config or SkillConfig()
        self.navigator = Navigator(robot, c.navigation)
        self.memory = SkillMemory()
        self.scene = Scene(robot, world, self.navigator)
        self.arm = ArmMotion(self.scene, c.arm)
        planner = GraspPlanner(c.grasp_planning, self.scene)
        self.container_view = view = ContainerView(self.scene, self.arm, c.container_view)
        self.approach = Approach(self.scene, self.memory, self.arm, planner, view, c.approach)
        self.grasp = GraspSkill(self.scene, self.memory, self.arm, self.approach, planner, c.grasp)
        self.place = PlaceSkill(self.scene, self.memory, self.arm, self.approach, view, c.place)
        self.hand_over = HandOverSkill(self.scene, self.memory, self.arm, self.approach, c.hand_over)
        self.lid = LidSkill(self.scene, self.memory, self.arm, view, c.lid)
        self._handlers: dict[str, Callable[..., None]] = {
            "approach": self.approach.approach,
            "leave": self.approach.leave,
            "rise_arm": self.arm.rise,
            "lower_arm": self.arm.lower,
            "open_hand": self.arm.open_hand,
            "close_hand": self.arm.close_hand,
            "grasp_start": self.grasp.reach_and_close,
            "grasp_from_inside_start": self.grasp.reach_and_close,
            "grasp_end": self.grasp.lift_and_carry,
            "grasp_from_inside_end": self.grasp.lift_and_carry,
            "lift_start": self.grasp.lift,
            "place_start": self.place.hover_over,
            "put_inside_start": self.place.hover_over,
            "dispose_start": self.place.hover_over,
            "place_end": self.place.lower_and_release,
            "put_inside_end": self.place.lower_and_release,
            "dispose_end": self.place.lower_and_release,
            "hand_over_start": self.hand_over.offer,
            "hand_over_end": self.hand_over.release_and_retract,
            "open_start": self.lid.open_lid,
            "open_end": self.lid.let_go_of_lid,
            "close_start": self.lid.close_lid,
            "close_end": self.lid.let_go_of_lid,
        }

    @property
    def focus(self) -> str | None:
        """The task's item, set by whoever runs the task."""
        return self.memory.focus

    @focus.setter
    def focus(self, name: str | None) -> None:
        self.memory.focus = name

    # -- the Skills protocol -------------------------------------------------------------
    def execute(self, step: Step) -> None:
        name, args = step.name, step.action[1:]
        with reported_as(self.robot, f"{name}({', '.join(args)})"):
            if name in SEARCH_ACTIONS:
                apply_search_action(self.robot, SEARCH_ACTIONS[name], self.config.search_steps)
            elif name in self._handlers:
                self._handlers[name](*args[1:])
            elif name.endswith("_end"):
                return  # the end of a durable action with no motion of its own
            else:
                raise SkillError(f"no skill carries out {name!r} in this version")

    def robot_state(self) -> frozenset[Atom]:
        gripper = self.robot.arm.gripper_state()
        atoms: set[Atom] = set()
        if not gripper.holding:
            atoms.add(("hand_free", ROBOT))
        wide = gripper.opening >= self.config.arm.open_fraction * self.robot.arm.gripper_config.max_opening
        if wide and not gripper.holding:
            atoms.add(("hand_open", ROBOT))
        if self.arm.is_raised(gripper.holding):
            atoms.add(("arm_raised", ROBOT))
        return frozenset(atoms)

    def stop(self) -> None:
        self.robot.estop()

    def go_to(self, x: float, y: float) -> None:
        with reported_as(self.robot, f"go_to({x:.2f}, {y:.2f})"):
            self.navigator.drive_to(x, y)

    def look_from_another_side(self, name: str) -> None:
        """Stand off `name` at a side it was not looked at from before (nor where the robot
        stands now), facing it; look into a container from close enough to see its bottom."""
        self.approach.look_from_another_side(name)

    def look_where_slipped(self, name: str) -> bool:
        """Stand back from where item `name` slipped from the hand, looking at the floor there;
        False when it did not slip."""
        return self.approach.look_where_slipped(name)

    def obstacles(self, target: str = "") -> list[Box]:
        """Extents (low, high) of what the base goes round on its way to `target` (the search
        guard's too)."""
        return self.scene.obstacles(target)
