"""Visual-search environment throughput with SimDetector at 84x84, and with the learned
detector on 320x240 frames (the size it was trained on), the mental maps drawn from them.

Measured side by side in one run: the environment on the search robot as it was (physics at
60 Hz, SAPIEN's default shader: the baseline) and with one of the two changed, the bare HAL
loop (the same actions and camera reads, no detector, mental map or TorchRL) at 60 Hz and at
the search robot's rate, one environment and a MultiSyncCollector over two worker processes on
the search robot's config. Run alone on the machine: `vigil bench search-env`.
"""

from __future__ import annotations

import argparse
import functools
import time
from pathlib import Path

import numpy as np

from vigil.bench import RESULTS_DIR, write_result
from vigil.config import replace, to_dict

BASELINE_HZ = 60.0  # the search robot's physics rate before it ran at 30 Hz


def hal_loop_rate(env, steps: int) -> float:
    from vigil.envs.actions import SearchAction

    rng = np.random.default_rng(0)
    env.reset()
    start = time.perf_counter()
    for _ in range(steps):
        env.apply(SearchAction(int(rng.integers(len(SearchAction)))))
        env.robot.camera.read()
    return steps / (time.perf_counter() - start)


def env_rate(env, steps: int) -> float:
    td = env.reset()
    env.rollout(50, break_when_any_done=False)  # warm up
    start = time.perf_counter()
    env.rollout(steps, break_when_any_done=False, tensordict=td)
    return steps / (time.perf_counter() - start)


def collector_rate(config, workers: int, steps: int) -> float:
    import multiprocessing

    from torchrl.collectors import MultiSyncCollector

    # torchrl asks for spawned workers when it is imported first; after the simulator has run
    # in this process the default (fork) would copy its threads' locks and hang the workers
    multiprocessing.set_start_method("spawn", force=True)

    from vigil.policies.collectors import env_from_dict

    makers = [functools.partial(env_from_dict, to_dict(config), k) for k in range(workers)]
    collector = MultiSyncCollector(makers, None, frames_per_batch=200, total_frames=steps + 400)
    batches = iter(collector)
    next(batches)  # workers start and compile shaders
    next(batches)
    start, collected = time.perf_counter(), 0
    for batch in batches:
        collected += batch.numel()
    rate = collected / (time.perf_counter() - start)
    collector.shutdown()
    return rate


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--steps", type=int, default=2000, help="steps timed per loop")
    parser.add_argument("--workers", type=int, default=2, help="collector worker processes")


def run(args: argparse.Namespace) -> int:
    from vigil.envs.config import SearchEnvConfig
    from vigil.envs.factory import make_search_env
    from vigil.hal import load_robot_config

    config = SearchEnvConfig()
    robot = load_robot_config(config.robot_config).sim
    variants = {"baseline": {"sim.physics_hz": BASELINE_HZ, "sim.shader": "default"},
                "60hz": {"sim.physics_hz": BASELINE_HZ}, "default_shader": {"sim.shader": "default"}}
    rates = {}
    for name, overrides in variants.items():
        env = make_search_env(config, seed=0, robot_overrides=overrides)
        rates[name] = env_rate(env, args.steps)
        if name == "60hz":
            rates["hal_60hz"] = hal_loop_rate(env, args.steps)
        env.robot.close()
    env = make_search_env(config, seed=0)
    hal = hal_loop_rate(env, args.steps)
    single = env_rate(env, args.steps)
    env.robot.close()
    multi = collector_rate(config, args.workers, args.steps)
    env = make_search_env(replace(config, {"detector.backend": "learned"}), seed=0)
    learned = env_rate(env, max(1, args.steps // 4))  # a detection costs ten times a SimDetector step
    env.robot.close()
    result = {
        "hal_loop_steps_per_s": round(hal, 1),
        "hal_loop_60hz_steps_per_s": round(rates["hal_60hz"], 1),
        "env_steps_per_s": round(single, 1),
        "env_baseline_steps_per_s": round(rates["baseline"], 1),
        "env_60hz_steps_per_s": round(rates["60hz"], 1),
        "env_default_shader_steps_per_s": round(rates["default_shader"], 1),
        "physics_hz": robot.physics_hz,
        "shader": robot.shader,
        f"collector_{args.workers}_workers_steps_per_s": round(multi, 1),
        "learned_env_steps_per_s": round(learned, 1),
        "learned_frame_size": list(env.detector.frame_size),
        "env_over_baseline": round(single / rates["baseline"], 3),
        "env_over_hal": round(single / hal, 3),
        "config": config.robot_config,
        "mental_map": to_dict(config.mental_map),
        "steps": args.steps,
    }
    path = write_result("search_env", result, args.out)
    rows = [("VisualSearchEnv, 60 Hz, default shader (baseline)", rates["baseline"]),
            (f"VisualSearchEnv, 60 Hz, {robot.shader} shader", rates["60hz"]),
            (f"VisualSearchEnv, {robot.physics_hz:g} Hz, default shader", rates["default_shader"]),
            (f"VisualSearchEnv, {robot.physics_hz:g} Hz, {robot.shader} shader", single),
            ("bare HAL, 60 Hz", rates["hal_60hz"]), (f"bare HAL, {robot.physics_hz:g} Hz", hal),
            (f"MultiSyncCollector x{args.workers}", multi),
            ("VisualSearchEnv, learned detector at {}x{}".format(*env.detector.frame_size), learned)]
    width = max(len(name) for name, _ in rows)
    print(f"{'loop':>{width}} {'steps/s':>9}")
    for name, rate in rows:
        print(f"{name:>{width}} {rate:>9.1f}")
    print(f"wrote {path}")
    return 0
