"""The paper's evaluation of visual search: a fixed budget of steps per searcher, episodes
ending on success or after the step limit, and SPL against a privileged oracle."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
import torch
from tqdm import tqdm

from vigil.envs.visual_search import VisualSearchEnv

from .baselines import OracleSearcher, Searcher

EVAL_SEED_BASE = 1_000_001  # evaluation episodes use odd seeds; training draws even ones


def eval_seed(k: int) -> int:
    return EVAL_SEED_BASE + 2 * k


@dataclass
class EpisodeResult:
    seed: int
    success: bool
    steps: int
    target: str


@dataclass
class SearcherResult:
    name: str
    episodes: list[EpisodeResult] = field(default_factory=list)
    spl: float = 0.0

    def summary(self) -> dict[str, float | int]:
        wins = [e for e in self.episodes if e.success]
        return {
            "episodes": len(self.episodes),
            "successful": len(wins),
            "unsuccessful": len(self.episodes) - len(wins),
            "success_rate": len(wins) / max(1, len(self.episodes)),
            "mean_success_steps": float(np.mean([e.steps for e in wins])) if wins else 0.0,
            "spl": self.spl,
            "steps": sum(e.steps for e in self.episodes),
            "by_target": self.by_target(),
        }

    def by_target(self) -> dict[str, dict[str, float | int]]:
        """Episodes and success rate per target class."""
        targets = sorted({e.target for e in self.episodes})
        rows = {}
        for target in targets:
            found = [e.success for e in self.episodes if e.target == target]
            rows[target] = {"episodes": len(found), "success_rate": sum(found) / len(found)}
        return rows


def run_episode(env: VisualSearchEnv, searcher: Searcher, seed: int) -> EpisodeResult:
    observation = env.reset(env.reset_input(seed))
    searcher.reset(env, seed)
    for step in range(1, env.config.episode_steps + 1):
        action = searcher.act(env, observation)
        observation["action"] = torch.nn.functional.one_hot(
            torch.tensor(int(action)), env.action_spec.shape[-1]
        )
        observation = env.step(observation)["next"]
        if bool(observation["success"]):
            return EpisodeResult(seed, True, step, env.target)
    return EpisodeResult(seed, False, env.config.episode_steps, env.target)


def evaluate(
    make_env: Callable[[], VisualSearchEnv],
    searchers: list[Searcher],
    budget_steps: int,
    progress: bool = True,
    first_episode: int = 0,
) -> dict[str, SearcherResult]:
    """Run each searcher on the same seed sequence, from episode `first_episode` on (tuning
    runs start past where benchmarks reach), until it has used `budget_steps` steps, each
    in a fresh environment from `make_env`: the physics engine keeps sub-millimetre traces of
    earlier episodes, so in a shared one a searcher's results would depend on those run before
    it. The oracle's shortest paths for SPL come from one more fresh environment."""
    results = {}
    for searcher in searchers:
        with _opened(make_env) as env:
            results[searcher.name] = _run_searcher(env, searcher, budget_steps, progress, first_episode)
    oracle_run = results.get(OracleSearcher.name)
    shortest = {e.seed: e.steps for e in oracle_run.episodes} if oracle_run else {}
    missing = sorted({e.seed for r in results.values() for e in r.episodes} - set(shortest))
    if missing:
        with _opened(make_env) as env:
            oracle = OracleSearcher()
            shortest.update({seed: run_episode(env, oracle, seed).steps for seed in missing})
    for result in results.values():
        result.spl = spl(result.episodes, shortest)
    return results


@contextmanager
def _opened(make_env: Callable[[], VisualSearchEnv]) -> Iterator[VisualSearchEnv]:
    env = make_env()
    try:
        if env.config.mode != "eval":
            raise ValueError("evaluate needs an environment in eval mode (env.mode: eval)")
        yield env
    finally:
        env.robot.close()


def _run_searcher(env: VisualSearchEnv, searcher: Searcher, budget_steps: int,
                  progress: bool, first_episode: int) -> SearcherResult:
    result = SearcherResult(searcher.name)
    used, k = 0, first_episode
    with tqdm(total=budget_steps, desc=f"eval {searcher.name}", disable=not progress, unit="step") as bar:
        while used < budget_steps:
            episode = run_episode(env, searcher, eval_seed(k))
            result.episodes.append(episode)
            used += episode.steps
            bar.update(episode.steps)
            k += 1
    return result


def spl(episodes: list[EpisodeResult], shortest: dict[int, int]) -> float:
    """Success weighted by path length (Anderson et al. 2018), path length in actions."""
    if not episodes:
        return 0.0
    return float(np.mean([e.success * shortest[e.seed] / max(shortest[e.seed], e.steps) for e in episodes]))
