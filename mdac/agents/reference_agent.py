"""The reference path (``train.stacked=false``): one seed, each module of the method a
TorchRL loss (``DDPGLoss`` or ``TD3Loss``, ``mdac.agents.algorithms``) with its own
``ReplayBuffer``, ``torch.optim.Adam`` optimisers and ``SoftUpdate`` targets.

Nothing here is fast, on purpose: it is TorchRL's own parts, one call per module, and the
oracle the stacked path is tested against. What a module stores is
``mdac.agents.storage.stored_steps``'s answer, written into its buffer.
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule, TensorDictSequential
from torchrl.objectives import SoftUpdate, ValueEstimators

from mdac.agents.agent import Losses, SeedBookkeeping
from mdac.agents.algorithms import algorithm_module
from mdac.agents.algorithms.ddpg import reference_actor_penalty
from mdac.agents.memory import module_buffer
from mdac.agents.networks import make_networks
from mdac.agents.policy import make_policy
from mdac.agents.storage import StoredSteps, stored_steps
from mdac.config import AlgorithmConfig, LearnerConfig, NetworkConfig
from mdac.methods import ACTION_KEYS, Method


class ModuleLearner:
    """One module (manager, steer or speed): memory, loss, targets, optimisers."""

    def __init__(
        self,
        name: str,
        actor: TensorDictModule,
        critics: list[TensorDictModule],
        config: LearnerConfig,
        algorithm: AlgorithmConfig,
        device: torch.device | str = "cpu",
    ):
        self.name, self.config, self.algorithm = name, config, algorithm
        self.action_key = ACTION_KEYS[name]
        self.buffer = module_buffer(config, device)
        # Target copies of both actor and critic(s), soft-updated.
        loss_algorithm = algorithm_module(algorithm)
        self.loss, critic_params = loss_algorithm.reference_loss(
            actor, critics, algorithm, self.action_key
        )
        self.value_loss_key = loss_algorithm.VALUE_LOSS
        self.loss.make_value_estimator(ValueEstimators.TD0, gamma=config.gamma)
        self.target_update = SoftUpdate(self.loss, tau=config.tau)
        adam = dict(betas=config.adam_betas, eps=config.adam_eps)
        self.actor_optim = torch.optim.Adam(
            self.loss.actor_network_params.values(True, True), lr=config.lr_actor, **adam
        )
        self.critic_optim = torch.optim.Adam(
            critic_params.values(True, True), lr=config.lr_critic, **adam
        )
        self.updates = 0

    def store(self, steps: TensorDictBase, mine: StoredSteps) -> int:
        """Add this module's share of a flat batch of steps (``stored_steps``)."""
        data = steps.select(
            "observation", ("next", "observation"), ("next", "done"), ("next", "terminated")
        )
        data.set(self.action_key, mine.action)
        data.set(("next", "reward"), mine.reward)
        data.set(("next", "terminated"), mine.terminated)
        if mine.keep is not None:
            data = data[mine.keep]
        rows = data.batch_size[0]  # not numel(): a TensorDict reports at least 1
        if rows == 0:  # never extend with zero rows (storage would init wrongly)
            return 0
        self.buffer.extend(data)
        return rows

    def ready(self) -> bool:
        return len(self.buffer) >= self.config.batch_size

    def update(self, batch: TensorDictBase | None = None) -> dict[str, torch.Tensor]:
        """One gradient step on the critic(s) from a sampled (or the given) batch; on every
        ``policy_delay``-th one (every one for DDPG) also on the actor, then soft targets."""
        batch = self.buffer.sample() if batch is None else batch
        losses = self.loss(batch)
        loss_value, loss_actor = losses[self.value_loss_key], losses["loss_actor"]
        penalty = reference_actor_penalty(self.loss, self.algorithm, batch["observation"])
        if penalty is not None:
            loss_actor = loss_actor + penalty
        self.critic_optim.zero_grad(set_to_none=True)
        self.actor_optim.zero_grad(set_to_none=True)
        (loss_value + loss_actor).backward()
        self.critic_optim.step()
        self.updates += 1
        if self.updates % self.algorithm.policy_delay == 0:
            self.actor_optim.step()
            self.target_update.step()
        return {
            "loss_actor": loss_actor.detach().reshape(1),
            "loss_value": loss_value.detach().reshape(1),
        }

    def state_dict(self) -> dict:
        return {
            "loss": self.loss.state_dict(),
            "actor_optim": self.actor_optim.state_dict(),
            "critic_optim": self.critic_optim.state_dict(),
            "buffer": self.buffer.state_dict(),
            "updates": self.updates,
        }

    def load_state_dict(self, state: dict) -> None:
        self.loss.load_state_dict(state["loss"])
        self.actor_optim.load_state_dict(state["actor_optim"])
        self.critic_optim.load_state_dict(state["critic_optim"])
        self.buffer.load_state_dict(state["buffer"])
        self.updates = state["updates"]


class ReferenceAgent(SeedBookkeeping):
    """One seed, one ``ModuleLearner`` per module."""

    def __init__(
        self,
        method: Method,
        seed: int,
        obs_dim: int,
        network: NetworkConfig,
        learner: LearnerConfig,
        noise: dict[str, dict],
        robots_per_seed: int = 1,
        device: str | torch.device = "cpu",
        algorithm: AlgorithmConfig | None = None,
        progress_weights: dict[str, float] | None = None,
        arrival: float = 0.0,
    ):
        algorithm = algorithm or AlgorithmConfig()
        nets = make_networks(method, obs_dim, network, algorithm.twin_critics, device)
        super().__init__(method, [seed], robots_per_seed, noise, device, [learner])
        self.progress_weights, self.arrival = progress_weights or {}, arrival
        self.time_limit = learner.time_limit
        self.policy = make_policy(method, nets["actor"], self.exploration.modules)
        self.eval_policy = self.policy  # evaluation turns the noise modules off
        critic_groups = [g for g in ("critic", "critic2") if g in nets]
        self.learners = {
            m: ModuleLearner(
                m, nets["actor"][m], [nets[g][m] for g in critic_groups], learner, algorithm, device
            )
            for m in method.modules
        }

    def store(self, steps: TensorDictBase) -> None:
        if not bool(self.live[0]):
            return
        for m, mine in stored_steps(
            self.method, steps, self.progress_weights, self.arrival, self.time_limit
        ).items():
            self.learners[m].store(steps, mine)

    def update(self) -> Losses:
        if not bool(self.live[0]):
            return {}
        return {m: lrn.update() for m, lrn in self.learners.items() if lrn.ready()}

    def scale_learning_rates(self, i: int, scale: float) -> None:
        """Every module's optimisers at ``scale`` x the learner's rates (a checkpoint keeps
        them: an optimiser's state holds its learning rate)."""
        learner = self.learner_configs[i]
        for lrn in self.learners.values():
            rates = ((lrn.actor_optim, learner.lr_actor), (lrn.critic_optim, learner.lr_critic))
            for optim, lr in rates:
                for group in optim.param_groups:
                    group["lr"] = lr * scale

    def snapshot(self, i: int, slot: int) -> None:
        """Nothing to copy: with one seed an evaluation runs at once, on the live policy."""

    def module_updates(self, i: int = 0) -> dict[str, int]:
        return {m: lrn.updates for m, lrn in self.learners.items()}

    def single_policy(self, i: int = 0) -> TensorDictSequential:
        return self.policy

    def state_dict(self) -> dict:
        return {
            "learners": {m: lrn.state_dict() for m, lrn in self.learners.items()},
            "exploration": self.exploration.state_dict(),
        }

    def load_state_dict(self, state: dict) -> None:
        for m, lrn in self.learners.items():
            lrn.load_state_dict(state["learners"][m])
        self.exploration.load_state_dict(state["exploration"])
