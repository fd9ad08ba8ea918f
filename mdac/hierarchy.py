"""The hierarchical actor: manager M0, steering worker M1 and speed worker M2 as
``TensorDictModule``s in one ``TensorDictSequential``.

The three methods of the paper are one machinery with a different set of modules and a
different *speed gate*, the module that writes the env's ``speed_on`` action:

- ``ddpg``: steering only; the env has no speed actions at all (speed fixed at v0).
- ``double_ddpg``: steering and speed both act on every step (gate always open).
- ``mdac``: the manager's output m opens the gate where m > 0; elsewhere the env holds the
  speed, i.e. the speed worker's output is masked out before it reaches the env.

Each module's action is noised *before* the gate reads it, so the manager explores too.
"""

from __future__ import annotations

import dataclasses

import torch
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn

from mdac.modules import NetworkConfig, make_actor, make_critic

# The paper's module names, and the tensordict key each one writes.
ACTION_KEYS = {"manager": "manager", "steer": "steer", "speed": "speed_cmd"}
GATE_KEY = "speed_on"


GATES = ("none", "always", "manager")


@dataclasses.dataclass
class Method:
    """What acts and what is stored (MAZES.md, "The three methods")."""

    name: str
    modules: tuple[str, ...]  # among manager, steer, speed; in acting order
    gate: str  # "none" (no speed actions), "always", or "manager" (m > 0)

    def __post_init__(self):
        self.modules = tuple(self.modules)
        unknown = set(self.modules) - set(ACTION_KEYS)
        if unknown or "steer" not in self.modules or len(set(self.modules)) != len(self.modules):
            raise ValueError(
                f"method {self.name!r}: modules {list(self.modules)} must include 'steer', "
                f"once each, from {list(ACTION_KEYS)}"
            )
        if self.gate not in GATES:
            raise ValueError(f"method {self.name!r}: gate={self.gate!r}, expected one of {GATES}")
        needs = {"none": set(), "always": {"speed"}, "manager": {"manager", "speed"}}[self.gate]
        if needs != set(self.modules) - {"steer"}:
            raise ValueError(
                f"method {self.name!r}: gate {self.gate!r} goes with modules "
                f"{sorted(needs | {'steer'})}, got {list(self.modules)}"
            )

    @property
    def speed_control(self) -> bool:
        """Does the env get speed actions at all (ddpg: no, the speed stays v0)."""
        return self.gate != "none"


METHODS = {
    "ddpg": Method("ddpg", ("steer",), gate="none"),
    "double_ddpg": Method("double_ddpg", ("steer", "speed"), gate="always"),
    "mdac": Method("mdac", ("manager", "steer", "speed"), gate="manager"),
}


def get_method(method: str | dict | Method) -> Method:
    """A built-in method by name, or one described as ``{name, modules, gate}``."""
    if isinstance(method, Method):
        return method
    if isinstance(method, dict):
        return Method(**method)
    if method not in METHODS:
        raise ValueError(f"method={method!r}: expected one of {sorted(METHODS)}")
    return METHODS[method]


class _ManagerGate(nn.Module):
    """speed_on = m > 0: the speed worker acts only where the manager enables it."""

    def forward(self, manager: torch.Tensor) -> torch.Tensor:
        return manager > 0


class _OpenGate(nn.Module):
    def forward(self, steer: torch.Tensor) -> torch.Tensor:
        return torch.ones_like(steer, dtype=torch.bool)


def make_gate(method: Method) -> TensorDictModule | None:
    if method.gate == "manager":
        return TensorDictModule(_ManagerGate(), in_keys=["manager"], out_keys=[GATE_KEY])
    if method.gate == "always":
        return TensorDictModule(_OpenGate(), in_keys=["steer"], out_keys=[GATE_KEY])
    return None


def make_actors(
    method: Method, obs_dim: int, network: NetworkConfig, device: torch.device | str = "cpu"
) -> dict[str, TensorDictModule]:
    return {m: make_actor(obs_dim, ACTION_KEYS[m], network).to(device) for m in method.modules}


def make_critics(
    method: Method, obs_dim: int, network: NetworkConfig, device: torch.device | str = "cpu"
) -> dict[str, TensorDictModule]:
    return {m: make_critic(obs_dim, ACTION_KEYS[m], network).to(device) for m in method.modules}


def make_policy(
    method: Method,
    actors: dict[str, TensorDictModule],
    noise: dict[str, TensorDictModule] | None = None,
) -> TensorDictSequential:
    """Manager, then workers (each followed by its noise), then the speed gate.

    Evaluation runs this same policy under ``ExplorationType.DETERMINISTIC``, which turns the
    noise modules off; ``noise=None`` builds a policy with no noise modules at all.
    """
    steps: list[nn.Module] = []
    for m in method.modules:  # manager first: the gate reads its (noisy) decision
        steps.append(actors[m])
        if noise is not None:
            steps.append(noise[m])
    gate = make_gate(method)
    if gate is not None:
        steps.append(gate)
    return TensorDictSequential(*steps)
