"""One DDPG update of many stacked modules as one batched computation.

The paper's modules (manager, steering worker, speed worker) are the same network shape,
so the parameters of K modules (here: every module of every seed) can live stacked,
``(K, ...)``, and one update step of all K is a few batched matmuls instead of K separate
``DDPGLoss`` calls. At batch 16 with 100-20 networks a step's cost is per-call overhead.

It keeps the semantics of the reference path (per-module ``DDPGLoss`` + ``torch.optim.Adam``
+ ``SoftUpdate``), and a test pins them parameter for parameter after N steps:

- a module whose memory does not yet hold a batch is masked out of the step entirely;
- the critic regresses on r + gamma * (1 - terminated) * Q'(s', mu'(s')) with target nets;
  the actor ascends Q(s, mu(s)) with the critic held fixed;
- Adam per module, then soft target updates (tau).

Adam is written out here (15 lines) rather than taken from ``torch.optim`` on purpose: the
modules start learning at different steps (MDAC's speed worker stores fewer transitions),
so each module needs its own step count inside one stacked tensor, which ``torch.optim``
keeps per tensor. The formulas are ``torch.optim.Adam``'s (defaults betas 0.9/0.999, eps 1e-8).
"""

from __future__ import annotations

import torch

BETA1, BETA2, EPS = 0.9, 0.999, 1e-8


def mlp(x: torch.Tensor, params: list[torch.Tensor], keep: list | None = None) -> torch.Tensor:
    """(K, B, in) through Linear-ReLU-...-Linear with stacked (K, out, in) weights.
    ``keep`` collects each layer's input, for ``mlp_backward``."""
    n = len(params) // 2
    for i in range(n):
        if keep is not None:
            keep.append(x)
        weight, bias = params[2 * i], params[2 * i + 1]
        x = torch.baddbmm(bias.unsqueeze(1), x, weight.transpose(1, 2))
        if i < n - 1:
            x = torch.relu(x)
    return x


def mlp_backward(
    grad_out: torch.Tensor,
    inputs: list[torch.Tensor],
    params: list[torch.Tensor],
    weights: bool = True,
    input_columns: slice | None = None,
) -> tuple[list[torch.Tensor], torch.Tensor | None]:
    """Gradients of an ``mlp`` given the gradient at its (pre-activation) output: per
    parameter (if ``weights``) and at its input (only ``input_columns`` of it; None: not
    needed). ``inputs``: what ``mlp`` kept."""
    n = len(params) // 2
    grads: list[torch.Tensor] = [grad_out] * len(params)
    g = grad_out  # (K, B, out)
    for i in reversed(range(n)):
        if weights:
            grads[2 * i] = torch.bmm(g.transpose(1, 2), inputs[i])  # (K, out, in)
            grads[2 * i + 1] = g.sum(1)
        if i > 0:
            g = torch.bmm(g, params[2 * i]) * (inputs[i] > 0).to(g.dtype)  # through the ReLU
        elif input_columns is not None:
            return grads, torch.bmm(g, params[0][:, :, input_columns])
    return grads, None


def fused_step(
    actor: list[torch.Tensor],
    critic: list[torch.Tensor],
    target_actor: list[torch.Tensor],
    target_critic: list[torch.Tensor],
    adam_state: dict[str, list[torch.Tensor]],
    steps: torch.Tensor,
    active: torch.Tensor,
    obs: torch.Tensor,
    action: torch.Tensor,
    reward: torch.Tensor,
    next_obs: torch.Tensor,
    terminated: torch.Tensor,
    gamma: float,
    tau: float,
    lr_actor: float,
    lr_critic: float,
) -> tuple[torch.Tensor, torch.Tensor]:
    """One DDPG step of every active module; in place. Returns per-module (actor, value) loss.

    Batch tensors are (K, B, ...); ``active`` (K,) bool; ``steps`` (K,) Adam step counts.

    The gradients are written out (``mlp_backward``) instead of taken from autograd on
    purpose: at this size autograd's bookkeeping costs more than the arithmetic, and without
    it the whole step is one graph for ``torch.compile`` (``.backward()`` breaks the graph).
    The test against ``DDPGLoss`` checks them.
    """
    batch = obs.shape[1]
    next_action = torch.tanh(mlp(next_obs, target_actor))
    next_q = mlp(torch.cat([next_obs, next_action], -1), target_critic)
    target = reward + gamma * (~terminated).to(reward.dtype) * next_q
    # Critic: minimise mean (Q(s, a) - target)^2.
    kept: list[torch.Tensor] = []
    q = mlp(torch.cat([obs, action], -1), critic, kept)
    error = q - target
    loss_value = error.pow(2).mean(dim=(1, 2))  # (K,)
    critic_grads, _ = mlp_backward(error * (2.0 / batch), kept, critic)  # (no input grad)
    # Actor: maximise Q(s, mu(s)) through the critic as it was before this step.
    kept_actor: list[torch.Tensor] = []
    policy_action = torch.tanh(mlp(obs, actor, kept_actor))
    kept_q: list[torch.Tensor] = []
    q_policy = mlp(torch.cat([obs, policy_action], -1), critic, kept_q)
    loss_actor = -q_policy.mean(dim=(1, 2))
    action_columns = slice(obs.shape[-1], None)
    _, grad_action = mlp_backward(
        torch.full_like(q_policy, -1.0 / batch), kept_q, critic, False, action_columns
    )
    actor_grads, _ = mlp_backward(grad_action * (1 - policy_action.pow(2)), kept_actor, actor)
    mask = active.to(obs.dtype)
    grads = actor_grads + critic_grads

    # Adam per module (masked), then soft target updates; all in place.
    steps += active.to(steps.dtype)
    t = steps.clamp_min(1).to(obs.dtype)
    bias1, bias2 = 1 - BETA1**t, 1 - BETA2**t
    for i, (live, grad) in enumerate(zip(actor + critic, grads, strict=True)):
        lr = lr_actor if i < len(actor) else lr_critic
        shape = (-1,) + (1,) * (live.dim() - 1)
        on = active.view(shape)
        m, v = adam_state["exp_avg"][i], adam_state["exp_avg_sq"][i]
        m.copy_(torch.where(on, m * BETA1 + grad * (1 - BETA1), m))
        v.copy_(torch.where(on, v * BETA2 + grad * grad * (1 - BETA2), v))
        denom = (v.sqrt() / bias2.sqrt().view(shape)) + EPS
        update = (lr / bias1).view(shape) * m / denom
        live.sub_(torch.where(on, update, torch.zeros_like(update)))
    for target_p, live in zip(target_actor + target_critic, actor + critic, strict=True):
        shape = (-1,) + (1,) * (live.dim() - 1)
        target_p.lerp_(live, tau * mask.view(shape))
    return loss_actor, loss_value
