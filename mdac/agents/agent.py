"""What ``train`` drives: an agent of S seeds of one method (``TrainingAgent``), and the
per-seed bookkeeping both update paths share (``SeedBookkeeping``). ``mdac.agents.make_agent``
picks the path:

- the stacked path (``mdac.agents.stacked``, the default): every module of every seed
  stacked, one update for all; any S.
- the reference path (``mdac.agents.reference_agent``, ``train.stacked=false``): one seed,
  each module a TorchRL loss with its own ``ReplayBuffer``, ``torch.optim.Adam`` and
  ``SoftUpdate``. The stacked path is tested against it.

Both take what each module stores from ``mdac.agents.storage``, their networks from
``mdac.agents.networks.make_networks``, their losses from ``mdac.agents.algorithms``.
"""

from __future__ import annotations

from typing import Protocol

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase, TensorDictSequential

from mdac.agents.exploration import Exploration
from mdac.config import LearnerConfig
from mdac.methods import ACTION_KEYS, Method
from mdac.record.upgrade import exploration_state

# What an update returns, on both paths: per module, per loss name, one value per seed (S,),
# NaN where that module did not learn for that seed. Tensors, so no device sync per step.
Losses = dict[str, dict[str, torch.Tensor]]


class TrainingAgent(Protocol):
    """S seeds (index i) of one method, as ``train`` uses them."""

    method: Method
    policy: TensorDictModuleBase  # exploring, acts for every robot of every seed
    eval_policy: TensorDictSequential  # greedy, acts for the S evaluation slots

    def store(self, steps: TensorDictBase) -> None:
        """Every module stores its transitions of one env step (flat, seed after seed)."""

    def update(self) -> Losses:
        """One gradient step of every module whose memory holds a batch."""

    def store_and_update(self, steps: TensorDictBase, updates: int = 1) -> Losses:
        """``store``, then ``updates`` times ``update`` (how the loop calls them); ``steps``
        flat or as the Collector yields them, (N, 1)."""

    def noise_scale(self, i: int, module: str = "steer") -> float: ...

    def anneal(self, i: int, frames: int) -> None:
        """Seed i finished an episode at ``frames`` env steps (its exploration noise decays)."""

    def freeze(self, i: int) -> None:
        """Seed i spent its budget: it stores and learns nothing more."""

    def snapshot(self, i: int, slot: int) -> None:
        """Seed i's current actors into evaluation slot ``slot`` of ``eval_policy``."""

    def module_updates(self, i: int) -> dict[str, int]: ...

    def single_policy(self, i: int) -> TensorDictSequential:
        """Seed i's policy as ordinary modules, for one robot (evaluation, pictures)."""

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...

    def upgraded(self, state: dict) -> dict:
        """A checkpoint's state (of this path, any release) in today's format: jobs' states
        are put together only once each is (``mdac.agents.seed_slices.concat_seeds``)."""


class SeedBookkeeping:
    """What both paths keep per seed: the exploration noise (a schedule, a sigma and a
    random stream per module and seed), the learner's config (its learning rates'
    schedule) and which seeds still learn (``live``)."""

    def __init__(
        self,
        method: Method,
        seeds: list[int],
        robots_per_seed: int,
        noise: dict[str, dict] | list[dict[str, dict]],  # for every seed, or one per seed
        device,
        learner_configs: list[LearnerConfig],  # one per seed
    ):
        self.method, self.seeds, self.robots = method, list(seeds), robots_per_seed
        if len(learner_configs) != len(self.seeds):
            raise ValueError(f"learner: {len(learner_configs)} entries for {len(seeds)} seeds")
        self.learner_configs = list(learner_configs)
        self.device = torch.device(device)
        action_keys = {m: ACTION_KEYS[m] for m in method.modules}
        self.exploration = Exploration(action_keys, seeds, robots_per_seed, noise, device)
        self.live = torch.ones(len(self.seeds), dtype=torch.bool, device=self.device)

    def store_and_update(self, steps: TensorDictBase, updates: int = 1) -> Losses:
        """``store`` the step, then ``updates`` gradient steps (the last one's losses)."""
        self.store(steps.reshape(-1))
        losses = {}
        for _ in range(updates):
            losses = self.update()
        return losses

    def noise_scale(self, i: int, module: str = "steer") -> float:
        return self.exploration.scale(i, module)

    def anneal(self, i: int, frames: int) -> None:
        """Seed i finished an episode at ``frames`` env steps: its noise decays linearly
        towards sigma_end, and its learning rates follow their schedule
        (``LearnerConfig.lr_scale``), both set here and held until its next episode ends."""
        self.exploration.anneal(i, frames)
        learner = self.learner_configs[i]
        if learner.lr_anneal_frames is not None:
            self.scale_learning_rates(i, learner.lr_scale(frames))

    def scale_learning_rates(self, i: int, scale: float) -> None:
        """Seed i learns from now on at ``scale`` x its lr_actor and lr_critic."""
        raise NotImplementedError

    def upgraded(self, state: dict) -> dict:
        return {**state, "exploration": exploration_state(state["exploration"])}

    def freeze(self, i: int) -> None:
        """Seed i spent its budget: it stores and learns nothing more. Which seeds learn is
        not saved: a run decides it from its counters and the budget it resumes with, so a
        finished run given more episodes learns again."""
        self.live[i] = False


def losses_of(losses: Losses, i: int) -> dict[str, dict[str, float]]:
    """Seed i's losses of the modules that learned (for the logger)."""
    out = {}
    for module, values in losses.items():
        seed_values = {k: float(v[i]) for k, v in values.items()}
        if all(x == x for x in seed_values.values()):  # NaN: it did not learn this step
            out[module] = seed_values
    return out
