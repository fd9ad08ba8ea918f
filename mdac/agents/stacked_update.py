"""One update step of many stacked modules, computed from the real modules.

The paper's modules (manager, steering worker, speed worker) are the same network shape,
so the parameters of K modules (here: every module of every seed) can live stacked,
``(K, ...)``, and one update step of all K is one batched computation instead of K separate
TorchRL loss calls. At batch 16 with 100-20 networks a step's cost is per-call overhead.

Nothing of the networks or the losses is written here: the actor and critic are the
modules the config describes (``mdac.agents.networks``), called with
``torch.func.functional_call`` on each module's slice of the stacked parameters under
``torch.vmap``; the loss is the learning algorithm's ``functional_loss``
(``mdac.agents.algorithms``, beside the TorchRL loss it equals); the gradients come from
``torch.func.grad`` (one graph for ``torch.compile``, no ``.backward()``). What is here is
the mechanism: Adam per module, then soft target updates (tau), with a module whose memory
does not yet hold a batch masked out of the step entirely.

The learner's values (learning rates, gamma, tau, Adam's betas and eps, and the weight of
the actor's pre-activation penalty) come in per module as float32 tensors
(``learner_values``), so the modules of one stack may each have their member's. Each is
the float a single run uses, rounded once to float32 as a float is when it meets a float32
tensor, and it enters the same operation in the same order (``1 - beta``
computed in double first, as the float expression is; ``lr / bias`` as
``bias.reciprocal() * lr``, which is what ``float / Tensor`` computes): a module's step is
bitwise the step with floats (eager, on the CPU).

Adam is written out (a dozen lines) rather than taken from ``torch.optim`` on purpose: the
modules start learning at different steps (MDAC's speed worker stores fewer transitions),
so each module needs its own step count inside one stacked tensor, which ``torch.optim``
keeps per tensor. The formulas are ``torch.optim.Adam``'s, with each module's betas and
eps; the reference path uses ``torch.optim.Adam`` itself, and a test pins the whole step to
the TorchRL loss + ``torch.optim.Adam`` + ``SoftUpdate`` parameter for parameter.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence

import torch
from torch import nn
from torch.func import functional_call, grad, stack_module_state, vmap

from mdac.agents.algorithms import algorithm_module
from mdac.agents.algorithms.ddpg import Params
from mdac.agents.networks import pre_tanh, pre_tanh_params
from mdac.config import AlgorithmConfig, LearnerConfig


def stack_parameters(modules: list[nn.Module]) -> Params:
    """The modules' parameters stacked along a new leading dim (copies, no grad)."""
    if any(True for m in modules for _ in m.buffers()):
        raise ValueError(
            "the stacked update stacks parameters only; a network with buffers (e.g. batch "
            "norm) needs train.stacked=false"
        )
    params, _ = stack_module_state(modules)
    return {name: p.detach() for name, p in params.items()}


def learner_values(
    learners: Sequence[LearnerConfig], algorithms: Sequence[AlgorithmConfig], device=None
) -> dict[str, torch.Tensor]:
    """Each learner's values as (len(learners),) float32 tensors, one entry per module: the
    learning rates, gamma, tau, Adam's betas, 1 - betas (in double, then rounded, as a
    single run's float expression) and eps; and its algorithm's ``preactivation_l2``."""
    if len(algorithms) != len(learners):
        raise ValueError(f"{len(learners)} learners but {len(algorithms)} algorithms")
    rows = [
        {
            "lr_actor": c.lr_actor,
            "lr_critic": c.lr_critic,
            "gamma": c.gamma,
            "tau": c.tau,
            "beta1": c.adam_betas[0],
            "beta2": c.adam_betas[1],
            "one_minus_beta1": 1 - c.adam_betas[0],
            "one_minus_beta2": 1 - c.adam_betas[1],
            "eps": c.adam_eps,
            "preactivation_l2": a.preactivation_l2,
        }
        for c, a in zip(learners, algorithms, strict=True)
    ]
    return {
        k: torch.tensor([float(r[k]) for r in rows], dtype=torch.float32, device=device)
        for k in rows[0]
    }


def elementwise_pow(base: torch.Tensor, exponent: torch.Tensor) -> torch.Tensor:
    """``base ** exponent`` with one kernel for every element, wherever it sits in the stack.

    ATen's CPU pow computes the elements of whole vector chunks (16 floats with AVX2) with
    a vectorized pow and the rest with the C library's, and the two differ in the last bit
    for some exponents (``0.9 ** 31``): a module's Adam bias correction, and so its whole
    run, would depend on how many modules are stacked before and beside it (seeds x
    modules >= 16). Strided operands take the elementwise loop for every element, the one
    a small stack (a single run) always took, so the bits are a single run's."""
    strided = lambda x: torch.stack([x, x], -1)[..., 0]  # noqa: E731
    return torch.pow(strided(base), strided(exponent))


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


class ActorNet:
    """One module's actor called with its own parameters, and (``pre``) the same actor
    before its final tanh (``mdac.agents.networks.pre_tanh``), for the actor's loss
    (``mdac.agents.algorithms.ddpg.actor_loss``)."""

    def __init__(self, actor: StackedModule):
        self.actor = actor

    def __call__(self, params: Params, obs: torch.Tensor) -> torch.Tensor:
        return self.actor.one(params, obs)

    def pre(self, params: Params, obs: torch.Tensor) -> torch.Tensor:
        return functional_call(pre_tanh(self.actor.template), pre_tanh_params(params), (obs,))


class StackedUpdate:
    """The losses, gradients and update of K stacked actor-critic modules, with the loss of
    the learning algorithm ``algorithm`` calls for (DDPG, or TD3 with its switches on). Its
    ``preactivation_l2`` only switches the actor's penalty on (not 0: some module has one);
    each module's weight comes with its values."""

    def __init__(
        self, actor: nn.Module, critic: nn.Module, algorithm: AlgorithmConfig | None = None
    ):
        self.actor, self.critic = StackedModule(actor), StackedModule(critic)
        self.algorithm = algorithm or AlgorithmConfig()
        self.critic_groups = ("critic", "critic2") if self.algorithm.twin_critics else ("critic",)
        self._loss = algorithm_module(self.algorithm).functional_loss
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
        gamma: torch.Tensor,
        penalty_weight: torch.Tensor,
    ):
        """One module's summed loss and (actor loss, value loss); ``gamma`` and the actor's
        ``penalty_weight`` its own (0-dim)."""
        q, mu = self.critic.one, ActorNet(self.actor)
        return self._loss(
            q,
            mu,
            self.algorithm,
            gamma,
            actor,
            critics,
            fixed_critic,
            target_actor,
            target_critics,
            batch,
            penalty_weight,
        )

    def step(
        self,
        live: dict[str, Params],
        target: dict[str, Params],
        adam: dict[str, dict[str, Params]],
        steps: torch.Tensor,
        active: torch.Tensor,
        batch: dict[str, torch.Tensor],
        values: dict[str, torch.Tensor],
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """One step of every active module; in place. Returns per-module (actor, value)
        losses. Everything is (K, ...): ``live``/``target`` {"actor", "critic"[, "critic2"]}
        parameters, ``adam`` {"exp_avg", "exp_avg_sq"} of the same, ``steps`` (K,) critic
        step counts, ``active`` (K,) bool, batches (K, B, ...), ``values`` (K,) each
        module's learner values (``learner_values``)."""
        groups = self.critic_groups
        (grad_actor, grad_critics), (loss_actor, loss_value) = self._grads(
            live["actor"],
            tuple(live[g] for g in groups),
            live["critic"],
            target["actor"],
            tuple(target[g] for g in groups),
            batch,
            values["gamma"],
            values["preactivation_l2"],
        )
        grads = {"actor": grad_actor, **dict(zip(groups, grad_critics, strict=True))}
        lrs = {"actor": values["lr_actor"], **{g: values["lr_critic"] for g in groups}}
        beta1, beta2 = values["beta1"], values["beta2"]
        steps += active.to(steps.dtype)
        delayed = active & (steps % self.algorithm.policy_delay == 0)  # the actor's and targets'
        ons = {"actor": delayed, **{g: active for g in groups}}
        counts = {"actor": steps // self.algorithm.policy_delay, **{g: steps for g in groups}}
        for group, params in live.items():
            on_k = ons[group]
            t = counts[group].clamp_min(1).to(loss_actor.dtype)  # this group's Adam steps
            bias1 = 1 - elementwise_pow(beta1, t)
            bias2 = 1 - elementwise_pow(beta2, t)
            step_size = bias1.reciprocal() * lrs[group]  # what lr / bias1 is of a float lr
            for name, p in params.items():
                g = grads[group][name]
                shape = (-1,) + (1,) * (p.dim() - 1)
                on = on_k.view(shape)
                b1, b2 = beta1.view(shape), beta2.view(shape)
                m, v = adam["exp_avg"][group][name], adam["exp_avg_sq"][group][name]
                m.copy_(torch.where(on, m * b1 + g * values["one_minus_beta1"].view(shape), m))
                v.copy_(torch.where(on, v * b2 + g * g * values["one_minus_beta2"].view(shape), v))
                denom = v.sqrt() / bias2.sqrt().view(shape) + values["eps"].view(shape)
                update = step_size.view(shape) * m / denom
                p.sub_(torch.where(on, update, torch.zeros_like(update)))
                weight = values["tau"].view(shape) * delayed.to(p.dtype).view(shape)
                target[group][name].lerp_(p, weight)  # soft target update
        return loss_actor, loss_value
