"""The agents: the hierarchical policy and its modules, what each module stores, the learning
algorithms, and the two update paths over them; ``make_agent`` is the one place that picks
the path."""

from collections.abc import Sequence

from mdac.agents.agent import Losses, TrainingAgent
from mdac.agents.reference_agent import ReferenceAgent
from mdac.agents.stacked import StackedAgent
from mdac.config import RunConfig
from mdac.config.members import check_group, group_seeds, per_seed
from mdac.methods import get_method


def make_agent(config: RunConfig | Sequence[RunConfig], obs_dim: int) -> TrainingAgent:
    """The stacked path (any number of seeds) or the reference path (one seed).

    ``config`` may be a list of member configs of one group (``mdac.config.members``):
    one stack of every member's seeds, member after member (``group_seeds``), each seed
    with its member's learner values, noise schedules, progress weights, arrival bonus and
    pre-activation penalty."""
    members = check_group([config] if isinstance(config, RunConfig) else config)
    first = members[0]
    method, robots = get_method(first.method), first.train.num_envs
    slots = per_seed(members)  # each seed's member
    noise = [{m: c.noise.schedule(m) for m in method.modules} for c in slots]
    common = dict(network=first.network, robots_per_seed=robots, device=first.device)
    if not first.train.stacked:
        return ReferenceAgent(
            method,
            first.seed,
            obs_dim,
            learner=first.learner,
            noise=noise[0],
            algorithm=first.worker,
            progress_weights=first.reward.weights(),
            arrival=first.reward.arrival,
            **common,
        )
    return StackedAgent(
        method,
        group_seeds(members),
        obs_dim,
        learner=[c.learner for c in slots],
        noise=noise,
        algorithm=[c.worker for c in slots],
        progress_weights=[c.reward.weights() for c in slots],
        arrival=[c.reward.arrival for c in slots],
        compile_update=first.train.compile_update,
        **common,
    )


__all__ = ["Losses", "TrainingAgent", "make_agent"]
