"""One update step of many stacked modules, computed from the real modules.

The paper's modules (manager, steering worker, speed worker) are the same network shape,
so the parameters of K modules (here: every module of every seed) can live stacked,
``(K, ...)``, and one update step of all K is one batched computation instead of K separate
TorchRL loss calls. At batch 16 with 100-20 networks a step's cost is per-call overhead.

Nothing of the networks or the losses is written here: the actor and critic are the
modules the config describes (``mdac.agents.networks``), called with
``torch.func.functional_call`` on each module's slice of the stacked parameters under
``torch.vmap``; the loss is the worker algorithm's ``functional_loss``
(``mdac.agents.workers``, beside the TorchRL loss it equals); the gradients come from
``torch.func.grad`` (one graph for ``torch.compile``, no ``.backward()``). What is here is
the mechanism: Adam per module, then soft target updates (tau), with a module whose memory
does not yet hold a batch masked out of the step entirely.

Adam is written out (a dozen lines) rather than taken from ``torch.optim`` on purpose: the
modules start learning at different steps (MDAC's speed worker stores fewer transitions),
so each module needs its own step count inside one stacked tensor, which ``torch.optim``
keeps per tensor. The formulas are ``torch.optim.Adam``'s, with the config's betas and
eps; the reference path uses ``torch.optim.Adam`` itself, and a test pins the whole step to
the TorchRL loss + ``torch.optim.Adam`` + ``SoftUpdate`` parameter for parameter.
"""

from __future__ import annotations

import copy

import torch
from torch import nn
from torch.func import functional_call, grad, stack_module_state, vmap

from mdac.agents.workers import algorithm
from mdac.agents.workers.ddpg import Params
from mdac.config import LearnerConfig, WorkerConfig


def stack_parameters(modules: list[nn.Module]) -> Params:
    """The modules' parameters stacked along a new leading dim (copies, no grad)."""
    if any(True for m in modules for _ in m.buffers()):
        raise ValueError(
            "the stacked update stacks parameters only; a network with buffers (e.g. batch "
            "norm) needs train.fused_update=false"
        )
    params, _ = stack_module_state(modules)
    return {name: p.detach() for name, p in params.items()}


class StackedModule:
    """K (or (S, K)) stacked copies of one module: called with their own parameters."""

    def __init__(self, module: nn.Module):
        # The template only lends its code: its own (meta) weights are never used.
        self.template = copy.deepcopy(module).to("meta")

    def one(self, params: Params, *inputs: torch.Tensor) -> torch.Tensor:
        return functional_call(self.template, params, inputs)

    def __call__(self, params: Params, *inputs: torch.Tensor) -> torch.Tensor:
        """``params`` (K, ...), ``inputs`` (K, B, ...) -> (K, B, ...)."""
        return vmap(self.one)(params, *inputs)


class StackedUpdate:
    """The losses, gradients and update of K stacked actor-critic modules, with the loss of
    the worker algorithm ``worker`` calls for (DDPG, or TD3 with its switches on)."""

    def __init__(
        self,
        actor: nn.Module,
        critic: nn.Module,
        config: LearnerConfig,
        worker: WorkerConfig | None = None,
    ):
        self.actor, self.critic = StackedModule(actor), StackedModule(critic)
        self.config, self.worker = config, worker or WorkerConfig()
        self.critic_groups = ("critic", "critic2") if self.worker.twin_critics else ("critic",)
        self._loss = algorithm(self.worker).functional_loss
        # d(loss)/d(actor params, critic params), per module; the critic enters the actor's
        # loss as a separate, undifferentiated argument (the TorchRL losses hold it fixed).
        self._grads = vmap(grad(self.losses, argnums=(0, 1), has_aux=True))

    def losses(
        self,
        actor: Params,
        critics: tuple[Params, ...],
        fixed_critic: Params,
        target_actor: Params,
        target_critics: tuple[Params, ...],
        batch: dict,
    ):
        """One module's summed loss and (actor loss, value loss)."""
        q, mu = self.critic.one, self.actor.one
        return self._loss(
            q,
            mu,
            self.worker,
            self.config.gamma,
            actor,
            critics,
            fixed_critic,
            target_actor,
            target_critics,
            batch,
        )

    def step(
        self,
        live: dict[str, Params],
        target: dict[str, Params],
        adam: dict[str, dict[str, Params]],
        steps: torch.Tensor,
        active: torch.Tensor,
        batch: dict[str, torch.Tensor],
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """One step of every active module; in place. Returns per-module (actor, value)
        losses. Everything is (K, ...): ``live``/``target`` {"actor", "critic"[, "critic2"]}
        parameters, ``adam`` {"exp_avg", "exp_avg_sq"} of the same, ``steps`` (K,) critic
        step counts, ``active`` (K,) bool, batches (K, B, ...)."""
        c, groups = self.config, self.critic_groups
        (grad_actor, grad_critics), (loss_actor, loss_value) = self._grads(
            live["actor"],
            tuple(live[g] for g in groups),
            live["critic"],
            target["actor"],
            tuple(target[g] for g in groups),
            batch,
        )
        grads = {"actor": grad_actor, **dict(zip(groups, grad_critics, strict=True))}
        lrs = {"actor": c.lr_actor, **{g: c.lr_critic for g in groups}}
        beta1, beta2 = c.adam_betas
        steps += active.to(steps.dtype)
        delayed = active & (steps % self.worker.policy_delay == 0)  # the actor's and targets'
        ons = {"actor": delayed, **{g: active for g in groups}}
        counts = {"actor": steps // self.worker.policy_delay, **{g: steps for g in groups}}
        for group, params in live.items():
            on_k = ons[group]
            t = counts[group].clamp_min(1).to(loss_actor.dtype)  # this group's Adam steps
            bias1, bias2 = 1 - beta1**t, 1 - beta2**t
            for name, p in params.items():
                g = grads[group][name]
                shape = (-1,) + (1,) * (p.dim() - 1)
                on = on_k.view(shape)
                m, v = adam["exp_avg"][group][name], adam["exp_avg_sq"][group][name]
                m.copy_(torch.where(on, m * beta1 + g * (1 - beta1), m))
                v.copy_(torch.where(on, v * beta2 + g * g * (1 - beta2), v))
                denom = v.sqrt() / bias2.sqrt().view(shape) + c.adam_eps
                update = (lrs[group] / bias1).view(shape) * m / denom
                p.sub_(torch.where(on, update, torch.zeros_like(update)))
                weight = c.tau * delayed.to(p.dtype).view(shape)
                target[group][name].lerp_(p, weight)  # soft target update
        return loss_actor, loss_value
