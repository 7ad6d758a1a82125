"""Visual-search environment throughput with SimDetector at 84x84.

Measured side by side in one run: the environment on SAPIEN's default shader (the baseline),
the bare HAL loop (the same actions and camera reads, no detector, mental map or TorchRL),
one environment and a MultiSyncCollector over two worker processes, on the search robot's
config. Run alone on the machine: `vigil bench search-env`.
"""

from __future__ import annotations

import argparse
import functools
import time
from pathlib import Path

import numpy as np

from vigil.bench import RESULTS_DIR, write_result
from vigil.config import to_dict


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
    baseline = make_search_env(config, seed=0, robot_overrides={"sim.shader": "default"})
    default_shader = env_rate(baseline, args.steps)
    baseline.robot.close()
    env = make_search_env(config, seed=0)
    hal = hal_loop_rate(env, args.steps)
    single = env_rate(env, args.steps)
    env.robot.close()
    multi = collector_rate(config, args.workers, args.steps)
    result = {
        "hal_loop_steps_per_s": round(hal, 1),
        "env_steps_per_s": round(single, 1),
        "env_default_shader_steps_per_s": round(default_shader, 1),
        "shader": load_robot_config(config.robot_config).sim.shader,
        f"collector_{args.workers}_workers_steps_per_s": round(multi, 1),
        "env_over_hal": round(single / hal, 3),
        "config": config.robot_config,
        "mental_map": to_dict(config.mental_map),
        "steps": args.steps,
    }
    path = write_result("search_env", result, args.out)
    print(f"{'loop':>28} {'steps/s':>9}")
    print(f"{'bare HAL (baseline)':>28} {hal:>9.1f}")
    print(f"{'VisualSearchEnv, default shader':>28} {default_shader:>9.1f}")
    print(f"{'VisualSearchEnv':>28} {single:>9.1f}")
    print(f"{f'MultiSyncCollector x{args.workers}':>28} {multi:>9.1f}")
    print(f"wrote {path}")
    return 0
