"""Search training on a Ray cluster: `vigil train-search` with `train.collector: ray`, its
collector actors first on one Ray node, then spread over two, the same number of actors both
ways. Each node is a raylet started on loopback by `ray.cluster_utils.Cluster`, as a second
machine's `ray start --address` would join. Reports the environment steps per second the
learner receives (collection, weight sync and learning together, the first batch left out: it
holds the actors' start) and the learner's gradient updates per second. The nodes of one
machine share its cores, so the two-node figure measures what spreading costs, not a speed-up.
`vigil bench ray-scaling` (the `distributed` extra)."""

from __future__ import annotations

import argparse
import itertools
import os
import tempfile
from pathlib import Path

from vigil.bench import RESULTS_DIR, write_result
from vigil.commands.overrides import add_set_argument, parse_overrides
from vigil.config import ConfigError

LOOPBACK = "127.0.0.1"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--steps", type=int, default=4000, help="environment steps trained per cluster")
    parser.add_argument("--actors", type=int, default=2, help="collector actors, the same on every cluster")
    parser.add_argument("--nodes", type=int, nargs="+", default=[1, 2], help="cluster sizes measured")
    parser.add_argument("--config", default="search/fast", help="search training config")
    add_set_argument(parser)


def start_cluster(nodes: int, cpus: int):
    """A Ray cluster of `nodes` raylets on loopback with `cpus` CPUs each."""
    from ray.cluster_utils import Cluster

    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": cpus, "node_ip_address": LOOPBACK})
    for _ in range(nodes - 1):
        cluster.add_node(num_cpus=cpus, node_ip_address=LOOPBACK)
    cluster.wait_for_nodes()
    return cluster


def measure(config_name: str, overrides: dict, nodes: int, actors: int, steps: int) -> dict:
    """Train `steps` steps with `actors` Ray actors spread over a `nodes`-node cluster."""
    from vigil.policies.config import load_search_config
    from vigil.policies.train import SearchTrainer

    if actors % nodes:
        raise ConfigError(f"--actors {actors} does not split evenly over {nodes} nodes")
    cluster = start_cluster(nodes, actors // nodes)
    try:
        config = load_search_config(config_name, {
            **overrides, "train.collector": "ray", "train.workers": actors,
            "train.ray_address": cluster.address, "train.total_steps": steps,
            "train.checkpoint_every": steps, "train.journal_replay": False})
        with tempfile.TemporaryDirectory(prefix="vigil-ray-") as run_dir:
            trainer = SearchTrainer(config, Path(run_dir))
            trainer.train(progress=False)
    finally:
        import ray

        ray.shutdown()  # the driver leaves first: Ray refuses to remove the node it is connected to
        cluster.shutdown()
    batches = list(itertools.pairwise(trainer.history))  # (the one before, this one)
    frames = sum(r["step"] - p["step"] for p, r in batches)
    seconds = sum((r["step"] - p["step"]) / r["steps_per_s"] for p, r in batches)
    return {"actors": actors, "nodes_used": len(set(trainer.collector_nodes)), "steps": trainer.steps,
            "env_steps_per_s": round(frames / seconds, 1) if seconds else None,
            "updates": trainer.updates,
            "learner_updates_per_s": round(trainer.updates / trainer.learn_s, 1) if trainer.learn_s else None}


def run(args: argparse.Namespace) -> int:
    # Ray turns 127.0.0.1 into the machine's network address unless told, before it is first
    # imported, that this is not a multi-machine cluster: so every node and the driver stay on
    # loopback.
    os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
    try:
        import ray
    except ImportError:
        raise ConfigError("bench ray-scaling needs Ray: pip install -e .[distributed]") from None
    if ray.is_initialized():
        raise ConfigError("bench ray-scaling starts its own Ray clusters: run it in a fresh process")
    measured, overrides = {}, parse_overrides(args.overrides)
    for nodes in args.nodes:
        measured[str(nodes)] = measure(args.config, overrides, nodes, args.actors, args.steps)
        m = measured[str(nodes)]
        print(f"{nodes} node(s): {m['actors']} actors on {m['nodes_used']} node(s), "
              f"{m['env_steps_per_s']} env steps/s, {m['learner_updates_per_s']} updates/s")
    result = {"config": args.config, "overrides": args.overrides, "steps_per_cluster": args.steps,
              "nodes": measured,  # the learner runs in this process either way: its rate on the fewest nodes
              "learner_updates_per_s": measured[str(min(args.nodes))]["learner_updates_per_s"]}
    path = write_result("ray_scaling", result, args.out)
    print(f"wrote {path}")
    return 0
