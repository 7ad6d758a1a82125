"""The collectors that feed training: one environment in this process, a MultiSyncCollector
over worker processes, or Ray actors through torchrl's distributed collector."""

from __future__ import annotations

import functools

import torch
from tensordict import TensorDictBase
from torchrl.collectors import Collector, MultiSyncCollector
from torchrl.envs import EnvBase
from torchrl.weight_update import SharedMemWeightSyncScheme

from vigil.config import ConfigError, from_dict, to_dict
from vigil.envs.config import SearchEnvConfig
from vigil.envs.factory import make_search_env

from .config import TrainConfig
from .replay import COLLECTOR_TRAJ


def env_from_dict(env_config: dict, seed: int) -> EnvBase:
    """Module-level factory so worker processes can rebuild the environment."""
    return make_search_env(from_dict(SearchEnvConfig, env_config), seed=seed)


def collects_elsewhere(train: TrainConfig) -> bool:
    """Collection runs in other processes (workers or Ray actors), which need the learner's
    weights sent to them; a single local collector shares the policy itself."""
    return train.collector != "local" or train.workers > 1


def make_collector(train: TrainConfig, env_config: SearchEnvConfig, env: EnvBase, policy, total: int,
                   first_seed: int):
    """The collector `train.collector` and `train.workers` ask for, over `total` steps; worker k's
    environment is seeded with `first_seed + k`."""
    if not collects_elsewhere(train):
        return Collector(env, policy, frames_per_batch=train.frames_per_batch, total_frames=total)
    factory = functools.partial(env_from_dict, to_dict(env_config))
    makers = [functools.partial(factory, first_seed + k) for k in range(train.workers)]
    if train.collector == "local":
        # torchrl sets this process to (its threads - workers) unless told: the learner's
        # `train.threads` would fall to one without a word. Atomic sync: a worker's policy call
        # reads one whole version of the weights, the one the learner last sent after a batch.
        return MultiSyncCollector(makers, policy, frames_per_batch=train.frames_per_batch, total_frames=total,
                                  num_threads=train.threads or None,
                                  weight_sync_schemes={"policy": SharedMemWeightSyncScheme(atomic=True)})
    return RayCollection(makers, policy, train, total)


class RayCollection:
    """torchrl's RayCollector, one actor per worker, collecting in lock step; each batch is
    flattened with trajectory ids made distinct across actors."""

    def __init__(self, makers: list, policy, train: TrainConfig, total: int) -> None:
        try:
            import ray
            from torchrl.collectors.distributed import RayCollector
        except ImportError as error:
            raise ConfigError("train.collector: ray needs Ray; install the extra with "
                              "`pip install -e .[distributed]`") from error
        init = {"address": train.ray_address} if train.ray_address else {
            "num_cpus": train.workers, "include_dashboard": False}
        self._ray, self._owns_ray = ray, not ray.is_initialized()
        if self._owns_ray:
            ray.init(**init, log_to_driver=False)
        # SPREAD: on a cluster, the actors go to as many nodes as have a CPU free
        self.collector = RayCollector(
            makers, policy, collector_class=Collector, frames_per_batch=train.frames_per_batch,
            total_frames=total, sync=True,
            remote_configs={"num_cpus": 1, "num_gpus": 0, "scheduling_strategy": "SPREAD"})
        self.policy = policy
        self.nodes = self._actor_nodes()
        self.update_policy_weights_()

    def _actor_nodes(self) -> list[str]:
        """The Ray node id each collector actor runs on."""
        actors = self.collector.remote_collectors
        return self._ray.get([actor.__ray_call__.remote(_node_id) for actor in actors])

    def __iter__(self):
        for batch in self.collector:
            yield self._distinct_trajectories(batch)

    @staticmethod
    def _distinct_trajectories(batch: TensorDictBase) -> TensorDictBase:
        """Per actor, trajectory ids count from 0: offset them by actor so they never collide."""
        if batch.ndim < 2:
            return batch
        traj = batch.get(COLLECTOR_TRAJ)
        actor = torch.arange(batch.shape[0]).view(-1, *([1] * (traj.ndim - 1)))
        batch.set(COLLECTOR_TRAJ, traj * batch.shape[0] + actor)
        return batch.reshape(-1)

    def update_policy_weights_(self) -> None:
        self.collector.update_policy_weights_(self.policy)

    def shutdown(self) -> None:
        self.collector.shutdown()
        if self._owns_ray:
            self._ray.shutdown()


def _node_id(_actor) -> str:
    """The Ray node the calling actor runs on (called inside the actor)."""
    import ray

    return ray.get_runtime_context().get_node_id()
