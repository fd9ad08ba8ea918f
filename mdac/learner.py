"""Per-module learning: each DDPG module owns a replay memory, a ``DDPGLoss``, target
networks with soft updates and its optimizers.

What a module stores is the paper's rule: every acting module stores the transition with
its own action, under the shared reward; the speed worker of MDAC stores only the steps on
which it acted (``speed_on``), as (s_t, a2_t, r_t, s_t+1, done). With ``reward=per_module``
a module's stored reward is the shared one plus its ``progress_weight`` x the env's
``progress`` of that step.
"""

from __future__ import annotations

import dataclasses
import math

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModule
from torchrl.data import Bounded, LazyTensorStorage, ReplayBuffer
from torchrl.data.replay_buffers import RandomSampler
from torchrl.objectives import DDPGLoss, SoftUpdate, TD3Loss, ValueEstimators

from mdac.hierarchy import ACTION_KEYS, GATE_KEY

# What an update returns, on both paths: per module, per loss name, one value per seed (S,),
# NaN where that module did not learn for that seed. Tensors, so no device sync per step.
Losses = dict[str, dict[str, torch.Tensor]]


@dataclasses.dataclass
class LearnerConfig:
    buffer_size: int = 1000  # replay memory per module (transitions)
    batch_size: int = 16  # transitions per gradient step
    gamma: float = 0.9  # discount
    tau: float = 0.1  # soft target update: target <- (1 - tau) target + tau online
    lr_actor: float = 1e-4
    lr_critic: float = 1e-4
    adam_betas: tuple[float, float] = (0.9, 0.999)  # Adam's moment decay rates
    adam_eps: float = 1e-8  # Adam's denominator term

    def __post_init__(self):
        self.adam_betas = tuple(self.adam_betas)

    def check(self) -> None:
        """Refuse values that would train nothing or diverge, naming ``learner.<key>``."""
        if self.buffer_size < 1:
            raise ValueError(f"learner.buffer_size must be >= 1, got {self.buffer_size}")
        if not 1 <= self.batch_size <= self.buffer_size:
            raise ValueError(
                f"learner.batch_size must be in [1, learner.buffer_size = {self.buffer_size}] "
                f"(a batch is drawn from the memory), got {self.batch_size}"
            )
        if not 0 <= self.gamma <= 1:  # also refuses nan
            raise ValueError(f"learner.gamma must be in [0, 1], got {self.gamma}")
        if not 0 < self.tau <= 1:
            raise ValueError(f"learner.tau must be in (0, 1], got {self.tau}")
        for name in ("lr_actor", "lr_critic"):
            lr = getattr(self, name)
            if not (math.isfinite(lr) and lr > 0):
                raise ValueError(f"learner.{name} must be a finite number > 0, got {lr}")
        if len(self.adam_betas) != 2 or not all(0 <= b < 1 for b in self.adam_betas):
            raise ValueError(
                f"learner.adam_betas must be two numbers in [0, 1), got {list(self.adam_betas)}"
            )
        if not (math.isfinite(self.adam_eps) and self.adam_eps > 0):
            raise ValueError(f"learner.adam_eps must be a finite number > 0, got {self.adam_eps}")


@dataclasses.dataclass
class WorkerConfig:
    """What every module learns with: DDPG (the paper) or TD3, which is DDPG with three
    tricks switched on (Fujimoto et al. 2018); each is a switch of its own."""

    name: str = "ddpg"  # ddpg | td3 (conf/worker/): a label; the switches below decide
    twin_critics: bool = False  # two critics; the target takes the smaller of their values
    policy_noise: float = 0.0  # std of the noise on the target action (target smoothing)
    noise_clip: float = 0.5  # ... clipped to +-noise_clip, then the action to [-1, 1]
    policy_delay: int = 1  # the actor and the targets update every policy_delay critic steps

    @property
    def is_ddpg(self) -> bool:
        return not self.twin_critics and self.policy_noise == 0

    def check(self) -> None:
        if self.name not in ("ddpg", "td3"):
            raise ValueError(f"worker.name={self.name!r}: expected 'ddpg' or 'td3'")
        if self.policy_delay < 1:
            raise ValueError(f"worker.policy_delay must be >= 1, got {self.policy_delay}")
        for key in ("policy_noise", "noise_clip"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"worker.{key} must be a finite number >= 0, got {value}")
        if self.policy_noise > 0 and self.noise_clip == 0:
            raise ValueError("worker.noise_clip=0 would switch worker.policy_noise off: set it > 0")
        tricks = [k for k, on in (("twin_critics", self.twin_critics),
                                  ("policy_noise", self.policy_noise > 0),
                                  ("policy_delay", self.policy_delay > 1)) if on]  # fmt: skip
        if self.name == "ddpg" and tricks:  # the label names the run (directories, reports)
            raise ValueError(
                f"worker.name=ddpg with TD3's {', '.join(f'worker.{k}' for k in tricks)}: "
                "use worker=td3 (and switch off the tricks you do not want)"
            )


class ModuleLearner:
    """One module (manager, steer or speed): memory, loss, targets, optimizers."""

    def __init__(
        self,
        name: str,
        actor: TensorDictModule,
        critic: TensorDictModule,
        config: LearnerConfig,
        device: torch.device | str = "cpu",
        gated: bool = False,
        worker: WorkerConfig | None = None,
        critic2: TensorDictModule | None = None,
        progress_weight: float = 0.0,
    ):
        self.name = name
        self.worker = worker = worker or WorkerConfig()
        self.progress_weight = float(progress_weight)
        self.action_key = ACTION_KEYS[name]
        self.gated = gated  # store only the steps where the speed gate was open
        self.config = config
        self.keys = [
            "observation",
            self.action_key,
            ("next", "observation"),
            ("next", "reward"),
            ("next", "done"),
            ("next", "terminated"),
        ]
        self.buffer = ReplayBuffer(
            storage=LazyTensorStorage(config.buffer_size, device=device),
            sampler=RandomSampler(),
            batch_size=config.batch_size,
        )
        # Target copies of both actor and critic(s), soft-updated.
        if worker.is_ddpg:
            self.loss = DDPGLoss(actor, critic, delay_actor=True, delay_value=True)
            critic_params = self.loss.value_network_params
        else:
            self.loss = _td3_loss(actor, critic, critic2, worker, self.action_key)
            critic_params = self.loss.qvalue_network_params
        self.loss.make_value_estimator(ValueEstimators.TD0, gamma=config.gamma)
        self.target_update = SoftUpdate(self.loss, tau=config.tau)
        self.actor_optim = torch.optim.Adam(
            self.loss.actor_network_params.values(True, True),
            lr=config.lr_actor,
            betas=config.adam_betas,
            eps=config.adam_eps,
        )
        self.critic_optim = torch.optim.Adam(
            critic_params.values(True, True),
            lr=config.lr_critic,
            betas=config.adam_betas,
            eps=config.adam_eps,
        )
        self.updates = 0

    def store(self, steps: TensorDictBase) -> int:
        """Add the transitions this module must remember from a flat batch of steps."""
        data = steps.select(*self.keys)
        if self.progress_weight:  # this module's own reward term
            reward = data.get(("next", "reward"))
            progress = steps.get(("next", "progress"))
            data.set(("next", "reward"), reward + self.progress_weight * progress)
        if self.gated:
            data = data[steps.get(GATE_KEY).reshape(-1)]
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
        loss_value = losses["loss_value" if self.worker.is_ddpg else "loss_qvalue"]
        self.critic_optim.zero_grad(set_to_none=True)
        self.actor_optim.zero_grad(set_to_none=True)
        (loss_value + losses["loss_actor"]).backward()
        self.critic_optim.step()
        self.updates += 1
        if self.updates % self.worker.policy_delay == 0:
            self.actor_optim.step()
            self.target_update.step()
        return {"loss_actor": losses["loss_actor"].detach().reshape(1),
                "loss_value": loss_value.detach().reshape(1)}  # fmt: skip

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


def _td3_loss(actor, critic, critic2, worker: WorkerConfig, action_key: str) -> TD3Loss:
    """TorchRL's ``TD3Loss`` (MSE, as the paper's DDPG) with its critics set to the modules'
    own initial weights: ``TD3Loss`` makes its copies by resampling each tensor uniformly
    between its min and max, which would give the two paths different starting critics."""
    twin = worker.twin_critics
    loss = TD3Loss(
        actor, critic, action_spec=Bounded(-1.0, 1.0, shape=(1,)),
        num_qvalue_nets=2 if twin else 1, policy_noise=worker.policy_noise,
        noise_clip=worker.noise_clip, loss_function="l2", delay_actor=True, delay_qvalue=True,
    )  # fmt: skip
    loss.set_keys(action=action_key)
    critics = [critic, critic2] if twin else [critic]
    if twin and critic2 is None:
        raise ValueError("twin critics need the second critic module")
    with torch.no_grad():
        for params in (loss.qvalue_network_params, loss.target_qvalue_network_params):
            for i, module in enumerate(critics):
                params[i].update_(TensorDict.from_module(module))
    return loss
