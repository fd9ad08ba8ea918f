"""One DDPG module of the paper: a deterministic actor and its Q critic.

MDAC's manager, steering worker and speed worker, and the baselines' modules, are all this
same pair with a different action key. Sizes come from the env's observation spec and the
config's ``network`` section; these modules are the only definition of the networks: both
update paths and evaluation derive from them.
"""

from __future__ import annotations

import dataclasses

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.modules import MLP, ValueOperator

# network.activation: the hidden layers' nonlinearity (the actor's output is always tanh).
ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU,
               "gelu": nn.GELU, "silu": nn.SiLU}  # fmt: skip


@dataclasses.dataclass
class NetworkConfig:
    hidden: tuple[int, ...] = (100, 20)  # hidden widths of every actor and critic
    activation: str = "relu"  # hidden nonlinearity, one of ACTIVATIONS

    def __post_init__(self):
        self.hidden = tuple(self.hidden)

    def check(self) -> None:
        if not self.hidden or any(h < 1 for h in self.hidden):
            raise ValueError(
                f"network.hidden={list(self.hidden)}: need a non-empty list of positive widths"
            )
        if self.activation not in ACTIVATIONS:
            raise ValueError(
                f"network.activation={self.activation!r}: expected one of {sorted(ACTIVATIONS)}"
            )


def _mlp(in_features: int, network: NetworkConfig | None) -> MLP:
    network = network or NetworkConfig()
    return MLP(in_features=in_features, out_features=1, num_cells=list(network.hidden),
               activation_class=ACTIVATIONS[network.activation])  # fmt: skip


def make_actor(
    obs_dim: int, action_key: str, network: NetworkConfig | None = None,
    obs_key: str = "observation",
) -> TensorDictModule:  # fmt: skip
    """obs -> hidden... -> 1, tanh output: one action in [-1, 1]."""
    net = nn.Sequential(_mlp(obs_dim, network), nn.Tanh())
    return TensorDictModule(net, in_keys=[obs_key], out_keys=[action_key])


class QNet(nn.Module):
    """Q(s, a) of one module: the observation and this module's action, concatenated."""

    def __init__(self, obs_dim: int, network: NetworkConfig):
        super().__init__()
        self.mlp = _mlp(obs_dim + 1, network)

    def forward(self, observation: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.mlp(torch.cat([observation, action], dim=-1))


def make_critic(
    obs_dim: int,
    action_key: str,
    network: NetworkConfig | None = None,
    obs_key: str = "observation",
    value_key: str = "state_action_value",
) -> ValueOperator:
    """(obs + 1) -> hidden... -> 1: Q(s, a) for this module's action."""
    return ValueOperator(QNet(obs_dim, network), in_keys=[obs_key, action_key],
                         out_keys=[value_key])  # fmt: skip
