"""TD3 (Fujimoto et al. 2018): DDPG with three switches of ``AlgorithmConfig`` on.

- twin critics: the target takes the smaller of the two target critics' values, the value
  loss is the sum of both critics' MSE, the actor ascends the first critic;
- target policy smoothing: noise ``batch["smoothing"]`` (standard normal, drawn by the
  caller), scaled by ``policy_noise`` and clipped to +-``noise_clip``, on the target action,
  which is then clipped to [-1, 1];
- delayed updates: the actor, its Adam step and all soft target updates only on every
  ``policy_delay``-th critic step (applied by the update step of either path).

``reference_loss`` is TorchRL's ``TD3Loss`` (MSE, as the paper's DDPG); ``functional_loss``
the same for the stacked path. Known and kept on both paths alike: the actor's gradient
sees the pre-update critic (Fujimoto's TD3 updates the critic first).
"""

from __future__ import annotations

import torch
from tensordict import TensorDict
from torchrl.data import Bounded
from torchrl.objectives import TD3Loss

from mdac.agents.algorithms.ddpg import Net, Params, Weight, bellman_losses
from mdac.config import AlgorithmConfig

VALUE_LOSS = "loss_qvalue"


def reference_loss(actor, critics: list, algorithm: AlgorithmConfig, action_key: str):
    """(``TD3Loss``, its critic parameters), the critics set to the modules' own initial
    weights: ``TD3Loss`` makes its copies by resampling each tensor uniformly between its
    min and max, which would give the two paths different starting critics."""
    twin = algorithm.twin_critics
    if twin and len(critics) < 2:
        raise ValueError("twin critics need the second critic module")
    loss = TD3Loss(
        actor,
        critics[0],
        action_spec=Bounded(-1.0, 1.0, shape=(1,)),
        num_qvalue_nets=2 if twin else 1,
        policy_noise=algorithm.policy_noise,
        noise_clip=algorithm.noise_clip,
        loss_function="l2",
        delay_actor=True,
        delay_qvalue=True,
    )
    loss.set_keys(action=action_key)
    with torch.no_grad():
        for params in (loss.qvalue_network_params, loss.target_qvalue_network_params):
            for i, module in enumerate(critics[: 2 if twin else 1]):
                params[i].update_(TensorDict.from_module(module))
    return loss, loss.qvalue_network_params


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
    """One module's TD3 loss, as ``TD3Loss`` has it (one or two critics; ``penalty_weight``:
    ``mdac.agents.algorithms.ddpg.actor_loss``'s)."""
    next_action = mu(target_actor, batch["next_observation"])
    if algorithm.policy_noise > 0:  # target policy smoothing
        smoothing = batch["smoothing"] * algorithm.policy_noise
        next_action = next_action + smoothing.clamp(-algorithm.noise_clip, algorithm.noise_clip)
        next_action = next_action.clamp(-1.0, 1.0)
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
