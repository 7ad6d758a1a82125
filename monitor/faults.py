"""Fault injection for simulated runs, from config: each fault is injected once per run, at the
moment the paper's experiments describe, and logged. Detection and recovery are left to the
monitor: nothing here tells it what happened."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vigil.config import check
from vigil.hal import Robot
from vigil.hal.language import TOOLBOX
from vigil.hal.types import Frame
from vigil.perception.detection import Detection, Detector

from .events import EventLog
from .planner import Atom, Step
from .skills import HalSkills
from .world_model import PerceivedWorld

FAULTS = ("drop", "grasp_miss", "displace", "person_moves", "detector_miss", "disturb")


@dataclass(frozen=True)
class FaultConfig:
    inject: tuple[str, ...] = ()  # any of FAULTS
    drop_after_s: float = 1.0  # s of carrying before the object slips from the gripper
    grasp_miss_offset: float = 0.07  # m the first grasp is off (a localisation error)
    displace_distance: float = 0.12  # m the object is pushed just before the first grasp
    person_distance: float = 1.2  # m the person walks while the robot fetches
    detector_miss_rate: float = 0.5  # share of detections lost during the first search
    # disturb: during one action, what a later step needs changes: the lid falls shut as the
    # robot moves off from the opened toolbox to fetch the tool, or the person walks
    # `person_distance` away as the robot leaves with the item to hand it over

    def __post_init__(self) -> None:
        unknown = sorted(set(self.inject) - set(FAULTS))
        check(not unknown,
              f"faults.inject: unknown fault(s) {', '.join(unknown)}; valid: {', '.join(FAULTS)}")
        check(0.0 <= self.detector_miss_rate <= 1.0, "detector_miss_rate must be in [0, 1]")


class MissableDetector:
    """Any detector, losing each of its detections with probability `miss_rate` (0 unless a
    `detector_miss` fault sets it); everything else is the wrapped detector's."""

    def __init__(self, detector: Detector, seed: int) -> None:
        self.detector = detector
        self.miss_rate = 0.0
        self._rng = np.random.default_rng(seed + 104729)

    def detect(self, frame: Frame) -> list[Detection]:
        found = self.detector.detect(frame)
        return [d for d in found if self._rng.random() >= self.miss_rate] if self.miss_rate > 0 else found

    def __getattr__(self, name: str):
        return getattr(self.detector, name)


class FaultInjector:
    """The monitor's skills, with faults injected around them (simulated robots only)."""

    def __init__(self, config: FaultConfig, robot: Robot, world: PerceivedWorld, skills: HalSkills,
                 detectors: list[MissableDetector], log: EventLog, seed: int) -> None:
        if config.inject and robot.world is None:
            raise ValueError("fault injection needs a simulated robot (backend: sim)")
        self.config, self.robot, self.world, self.skills = config, robot, world, skills
        self.detectors, self.log = detectors, log
        self.rng = np.random.default_rng(seed + 7919)
        self.pending = set(config.inject)
        if self._take("detector_miss"):  # the detectors miss more until the robot first acts
            self._set_miss_rate(config.detector_miss_rate)
            self.log.emit("fault", fault="detector_miss", miss_rate=config.detector_miss_rate)

    # -- the Skills protocol -------------------------------------------------------------
    def execute(self, step: Step) -> None:
        self._set_miss_rate(0.0)
        if self.pending:
            self._inject(step)
        self.skills.execute(step)
        if "disturb" in self.pending and step.name in ("leave", "approach"):
            self._disturb(step)

    def robot_state(self) -> frozenset[Atom]:
        return self.skills.robot_state()

    def stop(self) -> None:
        self.skills.stop()

    def go_to(self, x: float, y: float) -> None:
        self._set_miss_rate(0.0)
        self.skills.go_to(x, y)

    def look_from_another_side(self, name: str) -> None:
        self._set_miss_rate(0.0)
        self.skills.look_from_another_side(name)

    def look_where_slipped(self, name: str) -> bool:
        self._set_miss_rate(0.0)
        return self.skills.look_where_slipped(name)

    # -- faults --------------------------------------------------------------------------
    def _inject(self, step: Step) -> None:
        from vigil.hal.sim.faults import move_person, push_aside, slip_after

        world = self.robot.world
        if step.name == "approach" and world.grasp.held is not None and self._take("drop"):
            self._injected("drop", step, item=world.grasp.held.name)
            slip_after(world, self.config.drop_after_s)
        elif step.name == "grasp_end" and self._take("person_moves"):
            pose = move_person(world, self.config.person_distance, self.rng)
            self._injected("person_moves", step, to=pose.position[:2].round(2).tolist())
        elif step.name in ("grasp_start", "grasp_from_inside_start") and self._take("displace"):
            shift = push_aside(world, step.action[2], self.config.displace_distance, self.rng)
            self._injected("displace", step, item=step.action[2], shift=shift[:2].round(3).tolist())
        elif step.name in ("grasp_start", "grasp_from_inside_start") and self._take("grasp_miss"):
            self._mislocate(step, step.action[2])

    def _disturb(self, step: Step) -> None:
        """At the end of a move away from the opened toolbox with the hand free, shut its lid;
        at the end of a `leave` with the item held, walk the person away (once)."""
        from vigil.hal.sim.faults import move_person

        world = self.robot.world
        away = step.name == "leave" or step.action[2] != TOOLBOX
        if away and world.grasp.held is None and world.lid_angle() > 0.5:
            self._take("disturb")
            world.set_lid(0.0)
            self._injected("disturb", step, what="lid_shut")
        elif step.name == "leave" and world.grasp.held is not None:
            self._take("disturb")
            pose = move_person(world, self.config.person_distance, self.rng)
            self._injected("disturb", step, what="person_leaves", to=pose.position[:2].round(2).tolist())

    def _mislocate(self, step: Step, item: str) -> None:
        """Shift the remembered position of `item`, as a localisation error would."""
        g = self.world.memory.get(item)
        if g is None:
            return
        signs = self.rng.choice([-1.0, 1.0], size=2)
        offset = np.r_[signs * self.config.grasp_miss_offset / np.sqrt(2), 0.0]
        self.world.memory[item] = g.shifted(offset)
        self._injected("grasp_miss", step, item=item, offset=offset[:2].round(3).tolist())

    def _take(self, fault: str) -> bool:
        taken = fault in self.pending
        self.pending.discard(fault)
        return taken

    def _injected(self, fault: str, step: Step, **fields) -> None:
        self.log.emit("fault", fault=fault, action=list(step.action), **fields)

    def _set_miss_rate(self, rate: float) -> None:
        for detector in self.detectors:
            detector.miss_rate = rate
