"""`vigil eval-search`: evaluate the visual-search policy as the paper does (a fixed budget
of steps per searcher: random, scripted sweep, trained, privileged oracle) and write the
table, JSON and charts under benchmarks/results/."""

from __future__ import annotations

import argparse
from pathlib import Path

from .overrides import add_set_argument, parse_overrides


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "eval-search", help="evaluate visual search against baselines", description=__doc__
    )
    parser.add_argument(
        "--policy",
        type=Path,
        default=None,
        help="policy.pt from train-search (default: the policy shipped with vigil)",
    )
    parser.add_argument("--steps", type=int, default=100_000, help="step budget per searcher")
    parser.add_argument(
        "--searchers",
        default="oracle,random,sweep,trained",
        help="comma-separated subset of oracle,random,sweep,trained",
    )
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results"), help="results folder")
    parser.add_argument(
        "--train-log",
        type=Path,
        default=None,
        help="checkpoint.pt of the training run, for the learning curve",
    )
    parser.add_argument(
        "--epsilon",
        type=float,
        default=0.0,
        help="the trained policy's chance of a random action (0: greedy; DQN papers evaluate at 0.05)",
    )
    parser.add_argument(
        "--compare",
        type=Path,
        default=None,
        help="also evaluate this policy on the same seeds (searcher 'compare'), e.g. the one before "
             "fine-tuning",
    )
    parser.add_argument(
        "--first-episode",
        type=int,
        default=0,
        help="start at this held-out episode; tuning runs use 1000000 and on, which the benchmarks' "
             "budgets never reach",
    )
    add_set_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import time

    from vigil.bench import write_result
    from vigil.checkpoint import load_checkpoint
    from vigil.config import replace
    from vigil.envs.factory import make_search_env
    from vigil.policies.actor import trained_actor
    from vigil.policies.baselines import OracleSearcher, QSearcher, RandomSearcher, SweepSearcher
    from vigil.policies.config import SearchConfig, load_policy
    from vigil.policies.evaluate import evaluate
    from vigil.policies.report import (
        plot_learning_curve,
        plot_success_curves,
        table,
        target_table,
        training_hours,
    )

    names = [n.strip() for n in args.searchers.split(",") if n.strip()]
    known = {"oracle": OracleSearcher, "random": RandomSearcher, "sweep": SweepSearcher, "trained": None}
    unknown = sorted(set(names) - set(known))
    if unknown:
        raise SystemExit(f"eval-search: unknown searcher(s) {', '.join(unknown)}; valid: {', '.join(known)}")
    state, config = load_policy(args.policy) if "trained" in names else (None, SearchConfig())
    config = replace(config, {"env.mode": "eval", **parse_overrides(args.overrides)})

    def make_env():
        return make_search_env(config.env, seed=0)

    compared = load_policy(args.compare)[0] if args.compare else None
    searchers = []
    for name in names:
        if name == "trained":
            env = make_env()  # for the actor's specs
            searchers.append(QSearcher(trained_actor(env, state), args.epsilon))
            if compared:
                searchers.append(QSearcher(trained_actor(env, compared), args.epsilon, name="compare"))
            env.robot.close()
        else:
            searchers.append(known[name]())
    start = time.time()
    results = evaluate(make_env, searchers, args.steps, first_episode=args.first_episode)
    wall = time.time() - start
    summaries = {name: result.summary() for name, result in results.items()}
    detector = config.env.detector.backend
    policies = [s for s in searchers if isinstance(s, QSearcher)]
    gap = (transfer_gap(config, policies, summaries, args.steps, args.first_episode)
           if detector != "sim" and policies else None)
    stem = "visual_search" if detector == "sim" else f"visual_search_{detector}"
    args.out.mkdir(parents=True, exist_ok=True)
    markdown = "\n\n".join([
        table(summaries),
        *([gap_line(gap)] if gap else []),
        (f"The trained policy takes a random action with probability {args.epsilon}." if args.epsilon
         else "The trained policy acts greedily."),
        "Success per target class (episodes):",
        target_table(summaries),
    ])
    (args.out / f"{stem}.md").write_text(markdown + "\n")
    plot_success_curves(results, args.out / f"{stem}_success.png")
    train_state = load_checkpoint(args.train_log) if args.train_log else state
    history = train_state.get("history", []) if train_state else []
    if history:
        plot_learning_curve(history, args.out / f"{stem}_learning.png")
    total_eval_steps = sum(s["steps"] for s in summaries.values())
    write_result(
        stem,
        {
            "detector": detector,
            **({"transfer_gap": gap} if gap else {}),
            "policies": summaries,
            "eval_steps": args.steps,
            "first_episode": args.first_episode,
            "train_env_steps": state["steps"] if state else 0,
            "train_wall_h": training_hours(history),
            "env_steps_per_s": total_eval_steps / wall,
            "config": config.env.robot_config,
            "policy": str(args.policy or "shipped policy"),
            **({"compared_policy": str(args.compare)} if compared else {}),
            "trained_epsilon": args.epsilon,
        },
        args.out,
    )
    print(markdown)
    print(f"wrote {args.out}/{stem}.json, .md and charts")
    return 0


def transfer_gap(config, policies: list, summaries: dict[str, dict], steps: int, first_episode: int) -> dict:
    """Each policy's success with the simulator's detector beside its success with this one,
    on the same seeds and budget: what moving to detections from pixels costs it."""
    from vigil.config import replace
    from vigil.envs.factory import make_search_env
    from vigil.policies.evaluate import evaluate

    sim = replace(config.env, {"detector.backend": "sim"})
    on_sim = evaluate(lambda: make_search_env(sim, seed=0), policies, steps, first_episode=first_episode)
    gap = {}
    for name, result in on_sim.items():
        sim_rate, rate = result.summary()["success_rate"], summaries[name]["success_rate"]
        gap[name] = {"sim_detector_success_rate": sim_rate, "success_rate": rate, "gap": sim_rate - rate}
    return gap


def gap_line(gap: dict) -> str:
    return "Transfer gap (success with the simulator's detector, then with this one, same seeds): " + \
        "; ".join(f"{name} {100 * g['sim_detector_success_rate']:.2f}% -> {100 * g['success_rate']:.2f}%"
                  for name, g in gap.items()) + "."
