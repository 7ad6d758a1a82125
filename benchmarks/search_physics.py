"""The search robot's physics rate: what the actions do and how well the shipped policy
searches at the rate it was trained at (the baseline, 60 Hz) and at the search robot's.

Deterministic up to the physics: it may share the machine (no timings). `vigil bench
search-physics`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from vigil.bench import RESULTS_DIR, write_result

from .search_env import BASELINE_HZ  # the rate the shipped policy was trained at


def action_motion(env, actions: int, seed: int = 1) -> dict[str, dict[str, float]]:
    """Per action: the mean distance the base moves (m), its turn, pan and tilt (degrees) over
    random actions."""
    from vigil.envs.actions import SearchAction

    rng = np.random.default_rng(seed)
    env.reset()
    moved: dict[str, list[np.ndarray]] = {}
    for _ in range(actions):
        action = SearchAction(int(rng.integers(len(SearchAction))))
        before = _pose(env)
        env.apply(action)
        dx, dy, turn, pan, tilt = _pose(env) - before
        change = [np.hypot(dx, dy), np.degrees((turn + np.pi) % (2 * np.pi) - np.pi), np.degrees(pan),
                  np.degrees(tilt)]
        moved.setdefault(action.name.lower(), []).append(np.array(change))
    keys = ("move_m", "turn_deg", "pan_deg", "tilt_deg")
    return {name: {**{k: round(float(v), 3) for k, v in zip(keys, np.mean(rows, axis=0), strict=True)},
                   "turn_deg_std": round(float(np.std(rows, axis=0)[1]), 3), "count": len(rows)}
            for name, rows in sorted(moved.items())}


def _pose(env) -> np.ndarray:
    """x, y (m), yaw, pan, tilt (rad)."""
    o = env.robot.base.odometry()
    return np.array([o.x, o.y, o.yaw, *env.robot.pan_tilt.angles()])


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--steps", type=int, default=5000, help="evaluation step budget per rate")
    parser.add_argument("--actions", type=int, default=400, help="random actions timed per rate")


def run(args: argparse.Namespace) -> int:
    from vigil.config import replace
    from vigil.envs.factory import make_search_env
    from vigil.hal import load_robot_config
    from vigil.policies.actor import trained_actor
    from vigil.policies.baselines import QSearcher
    from vigil.policies.config import load_policy
    from vigil.policies.evaluate import evaluate

    state, trained = load_policy()
    config = replace(trained.env, {"mode": "eval"})
    rate = load_robot_config(config.robot_config).sim.physics_hz
    rows = {}
    for hz in dict.fromkeys((BASELINE_HZ, rate)):
        def make_env(hz=hz):
            return make_search_env(config, seed=0, robot_overrides={"sim.physics_hz": hz})

        env = make_env()
        motion = action_motion(env, args.actions)
        searcher = QSearcher(trained_actor(env, state))
        env.robot.close()
        found = evaluate(make_env, [searcher], args.steps)["trained"].summary()
        rows[f"{hz:g}"] = {"policy": found, "actions": motion}
    result = {"rates_hz": rows, "baseline_hz": BASELINE_HZ, "search_robot_hz": rate,
              "eval_steps": args.steps, "config": config.robot_config}
    path = write_result("search_physics", result, args.out)
    print(f"{'physics':>10} {'success':>8} {'steps':>6} {'SPL':>6} {'turn (deg)':>12} {'move (m)':>9}")
    for hz, row in rows.items():
        p = row["policy"]
        turn = row["actions"].get("turn_left", {"turn_deg": np.nan, "turn_deg_std": np.nan})
        move = row["actions"].get("move_forward", {"move_m": np.nan})["move_m"]
        print(f"{hz + ' Hz':>10} {p['success_rate']:>8.1%} {p['mean_success_steps']:>6.1f} {p['spl']:>6.3f} "
              f"{turn['turn_deg']:>6.2f}±{turn['turn_deg_std']:.2f} {move:>9.3f}")
    print(f"wrote {path}")
    return 0
