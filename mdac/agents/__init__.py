"""The agents: the hierarchical policy and its modules, what each module stores, the worker
algorithms, and the two update paths over them; ``make_agent`` is the one place that picks
the path."""

from mdac.agents.agent import Losses, TrainingAgent
from mdac.agents.reference import ReferenceAgent
from mdac.agents.stacked import StackedAgent
from mdac.config import RunConfig
from mdac.methods import get_method


def make_agent(config: RunConfig, obs_dim: int) -> TrainingAgent:
    """The stacked path (any number of seeds) or the reference path (one seed)."""
    method, robots = get_method(config.method), config.train.num_envs
    noise = {m: config.noise.schedule(m) for m in method.modules}
    common = dict(
        network=config.network,
        learner=config.learner,
        noise=noise,
        robots_per_seed=robots,
        device=config.device,
        worker=config.worker,
        progress_weights=config.reward.weights(),
    )
    if not config.train.fused_update:
        return ReferenceAgent(method, config.seed, obs_dim, **common)
    return StackedAgent(
        method, config.seed_list, obs_dim, compile_update=config.train.compile_update, **common
    )


__all__ = ["Losses", "TrainingAgent", "make_agent"]
