"""What ``train`` drives: an agent of S seeds of one method (``TrainingAgent``), on one of two
paths that share the module definitions, the noise and the losses' semantics:

- ``Population`` (mdac/population.py), the fast path: every module of every seed stacked,
  one update for all; any S.
- ``Agent`` (here), the reference path (``train.fused_update=false``): one seed, each module
  a TorchRL ``DDPGLoss`` with its own ``ReplayBuffer``, ``torch.optim.Adam`` and
  ``SoftUpdate`` (``mdac.learner.ModuleLearner``). The fast path is tested against it.
"""

from __future__ import annotations

from typing import Protocol

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictSequential

from mdac.exploration import Exploration
from mdac.hierarchy import ACTION_KEYS, Method, make_actors, make_critics, make_policy
from mdac.learner import LearnerConfig, Losses, ModuleLearner, WorkerConfig
from mdac.modules import NetworkConfig


class TrainingAgent(Protocol):
    """S seeds (index i) of one method, as ``train`` uses them."""

    method: Method
    policy: TensorDictSequential  # exploring, acts for every robot of every seed
    eval_policy: TensorDictSequential  # greedy, acts for the S evaluation slots

    def store(self, steps: TensorDictBase) -> None:
        """Every module stores its transitions of one env step (flat, seed after seed)."""

    def update(self) -> Losses:
        """One gradient step of every module whose memory holds a batch."""

    def noise_scale(self, i: int, module: str = "steer") -> float: ...

    def anneal(self, i: int) -> None:
        """Seed i finished an episode (its exploration noise decays)."""

    def freeze(self, i: int) -> None:
        """Seed i spent its budget: it stores and learns nothing more."""

    def snapshot(self, i: int, slot: int) -> None:
        """Seed i's current actors into evaluation slot ``slot`` of ``eval_policy``."""

    def module_updates(self, i: int) -> dict[str, int]: ...

    def single_policy(self, i: int) -> TensorDictSequential:
        """Seed i's policy as ordinary modules, for one robot (evaluation, pictures)."""

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...


class Agent:
    """The reference path: one seed, one ``ModuleLearner`` per module."""

    def __init__(self, method: Method, seed: int, obs_dim: int, network: NetworkConfig,
                 learner: LearnerConfig, noise: dict[str, dict], robots_per_seed: int = 1,
                 device: str | torch.device = "cpu", worker: WorkerConfig | None = None,
                 progress_weights: dict[str, float] | None = None):  # fmt: skip
        self.method, worker = method, worker or WorkerConfig()
        actors = make_actors(method, obs_dim, network, device)
        critics = make_critics(method, obs_dim, network, device)
        # TD3's second critics are drawn last (as the fast path draws them).
        critics2 = make_critics(method, obs_dim, network, device) if worker.twin_critics else {}
        action_keys = {m: ACTION_KEYS[m] for m in method.modules}
        self.exploration = Exploration(action_keys, [seed], robots_per_seed, noise, device)
        self.policy = make_policy(method, actors, self.exploration.modules)
        self.eval_policy = self.policy  # evaluation turns the noise modules off
        self.learners = {
            m: ModuleLearner(
                m,
                actors[m],
                critics[m],
                learner,
                device,
                gated=(m == "speed" and method.gate == "manager"),
                worker=worker,
                critic2=critics2.get(m),
                progress_weight=(progress_weights or {}).get(m, 0.0),
            )  # fmt: skip
            for m in method.modules
        }

    def store(self, steps: TensorDictBase) -> None:
        for learner in self.learners.values():
            learner.store(steps)

    def update(self) -> Losses:
        return {m: lrn.update() for m, lrn in self.learners.items() if lrn.ready()}

    def noise_scale(self, i: int = 0, module: str = "steer") -> float:
        return self.exploration.scale(i, module)

    def anneal(self, i: int = 0) -> None:
        self.exploration.anneal(i)

    def freeze(self, i: int) -> None:
        """Nothing to do: a single run stops when its seed is done."""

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


def losses_of(losses: Losses, i: int) -> dict[str, dict[str, float]]:
    """Seed i's losses of the modules that learned (for the logger)."""
    out = {}
    for module, values in losses.items():
        seed_values = {k: float(v[i]) for k, v in values.items()}
        if all(x == x for x in seed_values.values()):  # NaN: it did not learn this step
            out[module] = seed_values
    return out
