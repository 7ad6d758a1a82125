"""`vigil sim-check`: build the lab from a seed, exercise every device, grasp and lift an
object, and write RGB, depth and segmentation images with a JSON summary."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from vigil.io import write_json_atomic, write_png

DEFAULT_OUT = Path("outputs/sim-check")


def register(subparsers) -> None:
    parser = subparsers.add_parser("sim-check", help="exercise the simulated robot and write images",
                                   description=__doc__)
    parser.add_argument("--config", default="backend/sim", help="built-in config name or YAML path")
    parser.add_argument("--seed", type=int, default=None, help="world seed (default: the config's)")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder")
    parser.set_defaults(func=run)


def _timed(timings: dict[str, float], key: str, action):
    start = time.perf_counter()
    result = action()
    timings[key] = round(time.perf_counter() - start, 4)
    return result


def _pick_target(world) -> str:
    """A movable object on the table or a shelf, preferring the table."""
    order = {"table_0": 0, "shelf_0": 1}
    candidates = sorted((p for p in world.layout.movables if p.support in order),
                        key=lambda p: (order[p.support], p.region, p.name))
    if not candidates:
        raise SystemExit("sim-check: this seed put no object on the table or shelf; try another --seed")
    return candidates[0].name


def run(args: argparse.Namespace) -> int:
    from vigil.hal import load_robot_config, make_robot
    from vigil.hal.motions import pick_from_above
    from vigil.hal.sim.ground_truth import ground_truth
    from vigil.hal.sim.staging import approach_pose, look_at, top_down_grasp
    from vigil.perception.palette import colorize_depth, colorize_segmentation

    overrides = {} if args.seed is None else {"sim.seed": args.seed}
    config = load_robot_config(args.config, overrides)
    timings: dict[str, float] = {}
    robot = _timed(timings, "build_world_s", lambda: make_robot(config))
    world = robot.world
    with robot:
        start = robot.base.odometry()
        forward = _timed(timings, "drive_0.5m_s", lambda: robot.base.drive(0.25, 0.0, 2.0))
        turned = _timed(timings, "turn_90deg_s", lambda: robot.base.drive(0.0, np.pi / 4, 2.0))
        _timed(timings, "pan_tilt_s", lambda: robot.pan_tilt.set_angles(0.6, -0.3))
        _timed(timings, "arm_joints_s", lambda: robot.arm.move_joints([0.4, -0.3, 1.6, 0.0, 0.6, 0.0]))
        _timed(timings, "first_frame_s", robot.camera.read)

        target = _pick_target(world)
        world.set_base_pose(*approach_pose(world, target))
        robot.arm.move_joints(config.arm.home)
        robot.pan_tilt.set_angles(*look_at(world, world.objects[target].pose.position))
        before = _timed(timings, "frame_s", robot.camera.read)
        height_before = world.objects[target].pose.position[2]
        base_pose = robot.base.odometry().pose()
        grasp = base_pose.inverse() @ top_down_grasp(world, target)
        gripper = _timed(timings, "pick_s", lambda: pick_from_above(robot, grasp, base_pose))
        lifted = float(world.objects[target].pose.position[2] - height_before)
        after = robot.camera.read()
        truth = ground_truth(world)

    out = args.out
    write_png(out / "rgb.png", before.rgb)
    write_png(out / "depth.png", colorize_depth(before.depth))
    write_png(out / "segmentation.png", colorize_segmentation(before.segmentation, before.labels))
    write_png(out / "rgb_after_lift.png", after.rgb)
    summary = {
        "seed": config.sim.seed,
        "drive": {"start": start.__dict__, "after_forward": forward.__dict__, "after_turn": turned.__dict__,
                  "distance_m": float(np.hypot(forward.x - start.x, forward.y - start.y)),
                  "turn_rad": float(turned.yaw - forward.yaw)},
        "grasp": {"object": target, "holding": gripper.holding, "lifted_m": lifted},
        "labels_in_view": sorted(set(before.labels.values())),
        "ground_truth": sorted(map(list, truth.relations)),
        "timings_s": timings,
        "sim_time_s": round(world.time, 3),
    }
    write_json_atomic(out / "summary.json", summary)
    print(json.dumps({k: summary[k] for k in ("drive", "grasp", "timings_s")}, indent=2))
    print(f"wrote {out}/rgb.png, depth.png, segmentation.png, rgb_after_lift.png, summary.json")
    return 0 if gripper.holding and lifted > 0.08 else 1
