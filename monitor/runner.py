"""One task, start to finish: build the robot from its config, perception over the camera, the
visual-search service with the trained policy, the planner and plan selector, the skills and
(in simulation) the fault injector; run the execution monitor, keep everything it did and (in
simulation) judge the outcome by the simulator's ground truth.

The perception config names the detector (`detector.backend`): the learned one on the camera's
pixels, or the simulated one on the simulator's segmentation (an oracle ablation). The visual
search runs the same backend, at the reporting floor its policy was trained with."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from vigil.config import load_config, replace, resolve_config_path
from vigil.envs.config import SearchEnvConfig
from vigil.envs.scene import StaticScene
from vigil.envs.visual_search import VisualSearchEnv
from vigil.hal import Robot, load_robot_config, make_robot
from vigil.hal.language import type_of
from vigil.perception.detector_config import DetectorConfig, make_detector
from vigil.perception.pipeline import Perception, load_perception_config
from vigil.policies.actor import trained_actor
from vigil.policies.baselines import QSearcher, SweepSearcher
from vigil.policies.config import load_policy
from vigil.policies.searcher import SearchService

from .events import EventLog
from .faults import FaultConfig, FaultInjector, MissableDetector
from .judge import Judgement, judge
from .loop import ExecutionMonitor, MonitorConfig, MonitorResult
from .planner import Planner
from .recording import RunRecorder, true_base_pose
from .search_guard import SearchGuard
from .selection import load_selector, trained_selector
from .skills import HalSkills, SkillConfig
from .tasks import Task, parse_task
from .world_model import PerceivedWorld, WorldModelConfig


@dataclass(frozen=True)
class RunConfig:
    robot_config: str = "backend/sim"  # built-in name or YAML path of the robot
    seed: int = 0  # world layout (simulation) and detector noise
    perception: str = "perception/default"  # the perception config, its detector included
    world: WorldModelConfig = field(default_factory=WorldModelConfig)
    skills: SkillConfig = field(default_factory=SkillConfig)
    monitor: MonitorConfig = field(default_factory=MonitorConfig)
    faults: FaultConfig = field(default_factory=FaultConfig)
    policy: str = ""  # search policy checkpoint; empty: the shipped one
    search_steps: int = 50  # step budget of one visual search (per searcher)
    search_fallback: bool = True  # a pan-tilt sweep searches on when the policy has not found it
    sweep_tilts_deg: tuple[float, ...] = (-40.0, -20.0, 0.0)  # the sweep's passes, lowest first (drops)
    search_retrace: bool = True  # a search that does not find its object drives the base back
    search_clearance: float = 0.05  # m a search's base moves keep from what is perceived
    search_relocalise: bool = True  # re-localise the base after each of a search's moves (a floor plan's)
    search_confirm: bool = True  # a search's find counts once the world model's batch sees it too
    robot_overrides: dict[str, Any] = field(default_factory=dict)  # dotted keys for the robot config
    detector_threads: int | None = None  # torch threads of a learned detector (None: the weights')
    selector: str = ""  # plan selector model file (`vigil train-selector`); empty: the library's examples


def load_run_config(name_or_path: str = "tasks/default", overrides: dict | None = None) -> RunConfig:
    config = load_config(RunConfig, resolve_config_path(name_or_path), "run")
    return replace(config, overrides) if overrides else config


@dataclass
class RunRecord:
    task: Task
    result: MonitorResult
    log: EventLog
    duration_s: float
    seed: int
    snapshots: list[dict] = field(default_factory=list)  # frames and mental maps for the report
    truth: Judgement | None = None  # the outcome by the simulator's ground truth (None: no simulator)

    @property
    def success(self) -> bool:
        """The outcome: by ground truth where there is one, else as the monitor believes."""
        return self.truth.success if self.truth is not None else self.result.success


def search_service(robot: Robot, config: RunConfig, skills: HalSkills | None = None,
                   detector: DetectorConfig | None = None,
                   world: PerceivedWorld | None = None) -> tuple[SearchService, VisualSearchEnv]:
    """The visual search the policy was trained for, over this robot, on `detector`'s backend
    and weights (None: the policy's own); with `search_fallback`, a pan-tilt sweep takes over
    when the policy spends its budget; with `skills`, base moves into what they perceive are
    refused; with `world`, the base is re-localised after each of its moves and, with
    `search_confirm`, what it finds is found once the world model sees it in a batch."""
    state, trained = load_policy(config.policy or None)
    env_config: SearchEnvConfig = replace(trained.env, {"mode": "eval"})
    if detector is not None:
        env_config = replace(env_config, {"detector.backend": detector.backend,
                                          "detector.weights": detector.weights,
                                          "detector.threads": detector.threads})
    scene = StaticScene(env_config.targets)  # the monitor's searches leave the world as it is
    env = VisualSearchEnv(robot, MissableDetector(make_detector(env_config.detector), 1), scene, env_config)
    guard = SearchGuard(skills.navigator, skills.obstacles, env_config.steps,
                        config.search_clearance) if skills else None
    sweep = [SweepSearcher(config.sweep_tilts_deg)] if config.search_fallback else []
    return SearchService(env, [QSearcher(trained_actor(env, state)), *sweep], config.search_steps,
                         retrace=config.search_retrace, guard=guard,
                         after_move=world.relocalise if world and config.search_relocalise else None,
                         confirm=world.sees if world and config.search_confirm else None), env


def run_task(text: str, config: RunConfig, events_path: Path | None = None,
             recorder: RunRecorder | None = None) -> RunRecord:
    """Parse `text`, lay the world out (simulation), run the monitor; the robot is left stopped.
    With `recorder`, every perceived batch and event also goes to its Rerun recording."""
    task = parse_task(text)
    robot_config = load_robot_config(config.robot_config, config.robot_overrides)
    seed = config.seed
    if robot_config.backend == "sim":
        from vigil.hal.sim.staging import seed_with

        supports = (task.source,) if task.source else ("table_0", "shelf_0")
        seed = seed_with(robot_config.sim.layout, type_of(task.item), supports, config.seed)
        robot_config = replace(robot_config, {"sim.seed": seed})
    robot = make_robot(robot_config).connect()
    try:
        perception_config = replace(load_perception_config(config.perception),
                                    {"detector.threads": config.detector_threads})
        detector = make_detector(replace(perception_config.detector, {"sim.seed": seed}))
        perception = Perception(MissableDetector(detector, seed), perception_config)
        world = PerceivedWorld(robot, perception, config.world, task.named)
        skills = HalSkills(robot, world, config.skills)
        searcher, env = search_service(robot, config, skills, perception_config.detector, world)
        skills.focus = task.item
        log = EventLog(events_path, [recorder.event] if recorder else [])
        injector = FaultInjector(config.faults, robot, world, skills, [perception.detector, env.detector],
                                 log, seed)
        if config.selector:
            selector, trained_on = load_selector(Path(config.selector))
            log.emit("selector", model=config.selector, trained_on=trained_on)
        else:
            selector, accuracy = trained_selector()
            log.emit("selector", held_out_accuracy=accuracy)
        senses = RecordingSenses(world, searcher, env, recorder)
        monitor = ExecutionMonitor(Planner(), selector, senses, senses, injector, log, config.monitor)
        start = time.perf_counter()
        result = monitor.run(task)
        duration = time.perf_counter() - start
        truth = judge(robot, task)
        if truth is not None:
            log.emit("judged", success=truth.success, believed=result.success, item_is=truth.where)
        return RunRecord(task, result, log, duration, seed, senses.snapshots, truth)
    finally:
        robot.estop()
        robot.close()


class RecordingSenses:
    """The monitor's perception and visual search, keeping what each showed for the run
    report: the frame every perception decision ended on with its detections (masks bit-packed),
    the base's estimated and true position and the remembered extents (x, y) then, the mental
    map of every search; with `recorder`, each batch also goes to the run's Rerun recording."""

    def __init__(self, world: PerceivedWorld, service: SearchService, env: VisualSearchEnv,
                 recorder: RunRecorder | None = None) -> None:
        self.world, self.service, self.env, self.recorder = world, service, env, recorder
        self.snapshots: list[dict] = []

    def perceive(self, attend: tuple[str, ...] = ()):
        atoms = self.world.perceive(attend)
        view, robot = self.world.last_view, self.world.robot
        estimated, true = robot.base.odometry().pose(), true_base_pose(robot)
        objects = view.scene.objects
        self.snapshots.append({
            "kind": "view", "rgb": view.frame.rgb.copy(), "attend": list(attend),
            "objects": [o.name for o in objects], "forgotten": list(view.forgotten),
            "detections": [{"name": o.name, "label": o.label, "score": float(o.detection.score),
                            "box": tuple(map(float, o.detection.box)), "mask": np.packbits(o.mask)}
                           for o in objects],
            "estimated": estimated.position[:2].copy(),
            "true": None if true is None else true.position[:2].copy(),
            "memory": {n: (g.low[:2].copy(), g.high[:2].copy()) for n, g in self.world.memory.items()}})
        if self.recorder is not None:
            self.recorder.view(view.frame, objects, self.world.memory, estimated, true)
        return atoms

    def search(self, name: str) -> bool:
        found = self.service.search(name)
        self.snapshots.append({"kind": "search", "object": name, "found": found,
                               "by": self.service.last_searcher, "steps": self.service.last_steps,
                               "mental_map": self.env.mental_map.stack().copy()})
        return found


def summary(record: RunRecord) -> dict[str, Any]:
    """What a run did, for JSON: outcome, failures (action, object, phase, recovered), timing."""
    result = record.result
    plans = record.log.of("plan")
    truth = record.truth
    return {
        "task": record.task.kind, "item": record.task.item, "seed": record.seed,
        "success": record.success, "believed_success": result.success,
        "true_success": truth.success if truth else None, "item_is": truth.where if truth else None,
        "reason": result.reason, "duration_s": round(record.duration_s, 2),
        "faults": [e["fault"] for e in record.log.of("fault")],
        "failures": [{"action": f.action[0], "object": f.item, "phase": f.phase, "recovered": f.recovered}
                     for f in result.failures],
        "plans": len(plans),
        "planning_ms": [p["planning_ms"] for p in plans],
        "searches": [{"object": s["object"], "found": s["found"], "by": s["by"], "steps": s["steps"]}
                     for s in record.snapshots if s["kind"] == "search"],
        "base_position_error_m": position_error(record.snapshots),
    }


def position_error(snapshots: list[dict]) -> dict[str, float] | None:
    """How far the base's estimated position lay from the true one over the perceived batches
    (m, largest and last); None without a simulator."""
    errors = [float(np.linalg.norm(s["estimated"] - s["true"])) for s in snapshots
              if s["kind"] == "view" and s["true"] is not None]
    return {"max": round(max(errors), 3), "last": round(errors[-1], 3)} if errors else None
