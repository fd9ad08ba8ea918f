"""One DDPG module of the paper: a deterministic actor and its Q critic.

MDAC's manager, steering worker and speed worker, and the baselines' modules, are all this
same pair with a different action key. Sizes come from the env's observation spec and the
config's ``hidden`` list; nothing is written twice.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.modules import MLP, ValueOperator


def make_actor(
    obs_dim: int, action_key: str, hidden: Sequence[int] = (100, 20), obs_key: str = "observation"
) -> TensorDictModule:
    """obs -> 100 -> 20 -> 1 with ReLU, ReLU, tanh: one action in [-1, 1]."""
    net = nn.Sequential(
        MLP(in_features=obs_dim, out_features=1, num_cells=list(hidden), activation_class=nn.ReLU),
        nn.Tanh(),
    )
    return TensorDictModule(net, in_keys=[obs_key], out_keys=[action_key])


class _QNet(nn.Module):
    def __init__(self, obs_dim: int, hidden: Sequence[int]):
        super().__init__()
        self.mlp = MLP(
            in_features=obs_dim + 1,
            out_features=1,
            num_cells=list(hidden),
            activation_class=nn.ReLU,
        )

    def forward(self, observation: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.mlp(torch.cat([observation, action], dim=-1))


def make_critic(
    obs_dim: int,
    action_key: str,
    hidden: Sequence[int] = (100, 20),
    obs_key: str = "observation",
    value_key: str = "state_action_value",
) -> ValueOperator:
    """(obs + 1) -> 100 -> 20 -> 1 with ReLU: Q(s, a) for this module's action."""
    return ValueOperator(
        _QNet(obs_dim, hidden), in_keys=[obs_key, action_key], out_keys=[value_key]
    )
