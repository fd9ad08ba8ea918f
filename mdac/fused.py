"""The fast path: all modules' DDPG updates as one batched computation.

The paper's modules (manager, steering worker, speed worker) are the same network shape,
so their parameters can live stacked, ``(K, ...)``, and one update step of all K is a few
batched matmuls instead of K separate ``DDPGLoss`` calls. At batch 16 with 100-20 networks
the cost of a step is almost all per-call overhead, so this is where the time goes.

It keeps the design's semantics, and a test pins them to the reference path (per-module
``DDPGLoss`` + ``torch.optim.Adam`` + ``SoftUpdate``), parameter for parameter after N steps:

- each module samples its own batch from its own replay buffer, in the same order;
- a module whose buffer does not yet hold a batch is masked out of the step entirely;
- the critic regresses on r + gamma * (1 - terminated) * Q'(s', mu'(s')) with target nets;
  the actor ascends Q(s, mu(s)) with the critic held fixed;
- Adam per module, then soft target updates (tau).

The module parameters stay the ``nn.Parameter`` objects the policy and the ``DDPGLoss``
objects use: their storage is re-pointed into the stacked tensors, so the collector's policy
acts with the updated weights with no copies per step, and the checkpoint's parameters and
target networks keep their format. The Adam moments of this path are saved beside them
(``Agent.state_dict()["fused"]``); a run resumes on the path it was trained with.

Adam is written out here (15 lines) rather than taken from ``torch.optim`` on purpose: the
modules start learning at different steps (MDAC's speed worker stores fewer transitions),
so each module needs its own step count inside one stacked tensor, which ``torch.optim``
keeps per tensor. The formulas are ``torch.optim.Adam``'s (defaults betas 0.9/0.999, eps 1e-8).
"""

from __future__ import annotations

import torch
from tensordict import TensorDict

from envs.physics import CompiledOrEager
from mdac.learner import LearnerConfig, ModuleLearner

BETA1, BETA2, EPS = 0.9, 0.999, 1e-8


def _tensors(params) -> list[torch.Tensor]:
    return list(params.values(True, True))


def _stack_into(tensors_per_module: list[list[torch.Tensor]]) -> list[torch.Tensor]:
    """Stack the k-th tensors of every module and re-point each module's storage at its row."""
    stacked = []
    for group in zip(*tensors_per_module, strict=True):
        big = torch.stack([t.detach() for t in group]).contiguous()
        for k, t in enumerate(group):
            t.data = big[k]  # shares storage: updating `big` in place updates the module
        stacked.append(big)
    return stacked


def _mlp(x: torch.Tensor, params: list[torch.Tensor]) -> torch.Tensor:
    """(K, B, in) through Linear-ReLU-...-Linear with stacked (K, out, in) weights."""
    n = len(params) // 2
    for i in range(n):
        weight, bias = params[2 * i], params[2 * i + 1]
        x = torch.baddbmm(bias.unsqueeze(1), x, weight.transpose(1, 2))
        if i < n - 1:
            x = torch.relu(x)
    return x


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
    """
    with torch.no_grad():
        next_action = torch.tanh(_mlp(next_obs, target_actor))
        next_q = _mlp(torch.cat([next_obs, next_action], -1), target_critic)
        target = reward + gamma * (~terminated).to(reward.dtype) * next_q
    params = [p.detach().requires_grad_() for p in actor + critic]
    actor_p, critic_p = params[: len(actor)], params[len(actor) :]
    q = _mlp(torch.cat([obs, action], -1), critic_p)
    loss_value = (q - target).pow(2).mean(dim=(1, 2))  # (K,)
    policy_action = torch.tanh(_mlp(obs, actor_p))
    frozen_critic = [p.detach() for p in critic_p]
    loss_actor = -_mlp(torch.cat([obs, policy_action], -1), frozen_critic).mean(dim=(1, 2))
    mask = active.to(obs.dtype)
    ((loss_value + loss_actor) * mask).sum().backward()

    with torch.no_grad():
        steps += active.to(steps.dtype)
        t = steps.clamp_min(1).to(obs.dtype)
        bias1, bias2 = 1 - BETA1**t, 1 - BETA2**t
        for i, (live, grad_src) in enumerate(zip(actor + critic, params, strict=True)):
            lr = lr_actor if i < len(actor) else lr_critic
            shape = (-1,) + (1,) * (live.dim() - 1)
            on = active.view(shape)
            grad = grad_src.grad
            m, v = adam_state["exp_avg"][i], adam_state["exp_avg_sq"][i]
            m.copy_(torch.where(on, m * BETA1 + grad * (1 - BETA1), m))
            v.copy_(torch.where(on, v * BETA2 + grad * grad * (1 - BETA2), v))
            denom = (v.sqrt() / bias2.sqrt().view(shape)) + EPS
            update = (lr / bias1).view(shape) * m / denom
            live.sub_(torch.where(on, update, torch.zeros_like(update)))
        for target_p, live in zip(target_actor + target_critic, actor + critic, strict=True):
            shape = (-1,) + (1,) * (live.dim() - 1)
            target_p.lerp_(live, tau * mask.view(shape))
    return loss_actor.detach(), loss_value.detach()


class FusedLearners:
    """Drives the K ``ModuleLearner``s' updates as one ``fused_step`` (optionally compiled)."""

    def __init__(
        self, learners: dict[str, ModuleLearner], config: LearnerConfig, compile: bool = False
    ):
        self.learners = learners
        self.names = list(learners)
        self.config = config
        losses = [lrn.loss for lrn in learners.values()]
        if any(getattr(x, "_fused", False) for x in losses):
            # A second stacking would re-point the parameters away from the first one.
            raise RuntimeError("these learners are already driven by a FusedLearners")
        for x in losses:
            x._fused = True
        self.actor = _stack_into([_tensors(x.actor_network_params) for x in losses])
        self.critic = _stack_into([_tensors(x.value_network_params) for x in losses])
        self.target_actor = _stack_into([_tensors(x.target_actor_network_params) for x in losses])
        self.target_critic = _stack_into([_tensors(x.target_value_network_params) for x in losses])
        live = self.actor + self.critic
        self.adam = {
            "exp_avg": [torch.zeros_like(p) for p in live],
            "exp_avg_sq": [torch.zeros_like(p) for p in live],
        }
        device = self.actor[0].device
        self.steps = torch.zeros(len(self.names), dtype=torch.int64, device=device)
        self._step = CompiledOrEager(fused_step) if compile else fused_step

    def update(self) -> dict[str, dict[str, float]]:
        """One gradient step for every module whose memory holds a batch."""
        ready = [lrn.ready() for lrn in self.learners.values()]
        if not any(ready):
            return {}
        # Each module's action key differs: rename to common keys so the batches stack.
        batches = [self._common_keys(lrn, lrn.buffer.sample()) if ok else None
                   for lrn, ok in zip(self.learners.values(), ready, strict=True)]  # fmt: skip
        filler = torch.zeros_like(next(b for b in batches if b is not None))  # masked out
        stacked = TensorDict.stack([b if b is not None else filler for b in batches])
        active = torch.tensor(ready, device=self.steps.device)
        c = self.config
        loss_actor, loss_value = self._run(
            active, stacked["observation"], stacked["action"], stacked["reward"],
            stacked["next_observation"], stacked["terminated"], c,
        )  # fmt: skip
        out = {}
        loss_actor, loss_value = loss_actor.tolist(), loss_value.tolist()  # one sync each
        for k, (name, lrn) in enumerate(self.learners.items()):
            if ready[k]:
                lrn.updates += 1
                out[name] = {"loss_actor": loss_actor[k], "loss_value": loss_value[k]}
        return out

    @staticmethod
    def _common_keys(lrn: ModuleLearner, batch: TensorDict) -> TensorDict:
        return TensorDict({
            "observation": batch["observation"],
            "action": batch[lrn.action_key],
            "reward": batch["next", "reward"],
            "next_observation": batch["next", "observation"],
            "terminated": batch["next", "terminated"],
        }, batch_size=batch.batch_size)  # fmt: skip

    def _run(self, active, obs, action, reward, next_obs, terminated, c):
        args = (
            self.actor, self.critic, self.target_actor, self.target_critic, self.adam,
            self.steps, active, obs, action, reward, next_obs, terminated,
            c.gamma, c.tau, c.lr_actor, c.lr_critic,
        )  # fmt: skip
        return self._step(*args)

    def state_dict(self) -> dict:
        return {"adam": self.adam, "steps": self.steps}

    def load_state_dict(self, state: dict) -> None:
        for key in ("exp_avg", "exp_avg_sq"):
            for mine, saved in zip(self.adam[key], state["adam"][key], strict=True):
                mine.copy_(saved)
        self.steps.copy_(state["steps"])
