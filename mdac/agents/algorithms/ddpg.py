"""DDPG (Lillicrap et al. 2016), the paper's learner for every module.

- the critic regresses on r + gamma * (1 - terminated) * Q'(s', mu'(s')) with target nets
  (mean squared error);
- the actor ascends Q(s, mu(s)) with the critic held fixed; with
  ``worker.preactivation_l2`` > 0 its loss gains that weight x the mean square of mu's
  pre-tanh output z (``actor_loss``: a tanh saturated at +-1 has no slope left to carry the
  critic's gradient, the square's gradient 2z has).

``reference_loss`` is TorchRL's ``DDPGLoss``; ``functional_loss`` is the same loss of one
module as a pure function of its parameters, for ``torch.func.grad`` under ``vmap`` (the
stacked path: ``DDPGLoss``'s TensorDict plumbing costs more per call than the whole step).
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from torchrl.objectives import DDPGLoss

from mdac.agents.networks import pre_tanh
from mdac.config import AlgorithmConfig

Params = dict[str, torch.Tensor]  # parameter name (as ``named_parameters``) -> tensor
Weight = float | torch.Tensor  # a loss's weight: a float, or (stacked, under vmap) 0-dim
Net = Callable[..., torch.Tensor]  # a module called with its parameters: net(params, *inputs)

VALUE_LOSS = "loss_value"  # the key of the critic's loss in the TorchRL loss's output


def reference_loss(actor, critics: list, algorithm: AlgorithmConfig, action_key: str):
    """(TorchRL loss, its critic parameters) with target copies of actor and critic."""
    loss = DDPGLoss(actor, critics[0], delay_actor=True, delay_value=True)
    return loss, loss.value_network_params


def actor_loss(
    q: Net,
    mu: Net,
    algorithm: AlgorithmConfig,
    actor: Params,
    critic: Params,
    obs: torch.Tensor,
    penalty_weight: Weight | None = None,
) -> torch.Tensor:
    """-Q(s, mu(s)), plus a weight x mean(z^2) of mu's pre-tanh z (``mu.pre``) where
    ``algorithm.preactivation_l2`` is not 0; both paths' one definition (the reference path
    adds the same term to TorchRL's loss: ``reference_actor_penalty``). The weight is
    ``algorithm.preactivation_l2``, or ``penalty_weight``: this module's own, where the
    modules of a stack differ in it (``algorithm`` then holds the largest, so the term is
    there for all; a weight of 0 adds exact zeros, the same bits as no term)."""
    if not algorithm.preactivation_l2:
        return -q(critic, obs, mu(actor, obs)).mean()
    weight = algorithm.preactivation_l2 if penalty_weight is None else penalty_weight
    z = mu.pre(actor, obs)
    penalty = weight * z.pow(2).mean()
    return -q(critic, obs, torch.tanh(z)).mean() + penalty


def reference_actor_penalty(loss, algorithm: AlgorithmConfig, obs: torch.Tensor):
    """``actor_loss``'s penalty for a TorchRL loss's actor (its own parameters, which its
    optimizer steps), or None without one."""
    if not algorithm.preactivation_l2:
        return None
    actor = loss.actor_network
    with loss.actor_network_params.to_module(actor):
        z = pre_tanh(actor.module)(obs)
    return algorithm.preactivation_l2 * z.pow(2).mean()


def bellman_losses(
    q: Net,
    mu: Net,
    gamma: float,
    next_action: torch.Tensor,
    actor: Params,
    critics: tuple[Params, ...],
    fixed_critic: Params,
    target_critics: tuple[Params, ...],
    batch: dict,
    algorithm: AlgorithmConfig,
    penalty_weight: Weight | None = None,
):
    """(summed loss, (actor loss, value loss)) given the target action: the TD target takes
    the smallest target critic's value; the value loss sums every critic's MSE; the actor
    ascends ``fixed_critic`` (the first critic, held fixed: not differentiated;
    ``actor_loss``)."""
    next_obs = batch["next_observation"]
    next_q = torch.stack([q(c, next_obs, next_action) for c in target_critics]).amin(0)
    alive = (~batch["terminated"]).to(next_q.dtype)
    target = batch["reward"] + gamma * alive * next_q
    obs, action = batch["observation"], batch["action"]
    loss_value = sum((q(c, obs, action) - target).pow(2).mean() for c in critics)
    loss_actor = actor_loss(q, mu, algorithm, actor, fixed_critic, obs, penalty_weight)
    return loss_actor + loss_value, (loss_actor, loss_value)


def functional_loss(
    q: Net,
    mu: Net,
    algorithm: AlgorithmConfig,
    gamma: float,
    actor: Params,
    critics: tuple[Params, ...],
    fixed_critic: Params,
    target_actor: Params,
    target_critics: tuple[Params, ...],
    batch: dict,
    penalty_weight: Weight | None = None,
):
    """One module's DDPG loss, as ``DDPGLoss`` has it (``penalty_weight``: ``actor_loss``'s)."""
    next_action = mu(target_actor, batch["next_observation"])
    return bellman_losses(
        q,
        mu,
        gamma,
        next_action,
        actor,
        critics,
        fixed_critic,
        target_critics,
        batch,
        algorithm,
        penalty_weight,
    )
