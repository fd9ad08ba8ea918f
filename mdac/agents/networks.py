"""The networks of one DDPG module of the paper: a deterministic actor and its Q critic.

MDAC's manager, steering worker and speed worker, and the baselines' modules, are all this
same pair with a different action key. Sizes come from the env's observation spec and the
config's ``network`` section; these modules are the only definition of the networks: both
update paths and evaluation derive from them.
"""

from __future__ import annotations

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.modules import MLP, ValueOperator

from mdac.config import ACTIVATIONS, NetworkConfig
from mdac.methods import ACTION_KEYS, Method


def _mlp(in_features: int, network: NetworkConfig | None) -> MLP:
    network = network or NetworkConfig()
    return MLP(
        in_features=in_features,
        out_features=1,
        num_cells=list(network.hidden),
        activation_class=getattr(nn, ACTIVATIONS[network.activation]),
    )


def make_actor(
    obs_dim: int,
    action_key: str,
    network: NetworkConfig | None = None,
    obs_key: str = "observation",
) -> TensorDictModule:
    """obs -> hidden... -> 1, tanh output: one action in [-1, 1] (``pre_tanh``: the same
    net before its tanh)."""
    net = nn.Sequential(_mlp(obs_dim, network), nn.Tanh())
    return TensorDictModule(net, in_keys=[obs_key], out_keys=[action_key])


def pre_tanh(net: nn.Sequential) -> nn.Module:
    """An actor's net (``make_actor``'s module) before its final tanh: its pre-activation."""
    return net[0]


def pre_tanh_params(params: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """An actor's parameters, by ``make_actor``'s module's names, as ``pre_tanh``'s names
    them (the tanh has none)."""
    return {k.removeprefix("0."): v for k, v in params.items() if k.startswith("0.")}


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
    return ValueOperator(
        QNet(obs_dim, network), in_keys=[obs_key, action_key], out_keys=[value_key]
    )


def make_actors(
    method: Method, obs_dim: int, network: NetworkConfig, device: torch.device | str = "cpu"
) -> dict[str, TensorDictModule]:
    return {m: make_actor(obs_dim, ACTION_KEYS[m], network).to(device) for m in method.modules}


def make_networks(
    method: Method,
    obs_dim: int,
    network: NetworkConfig,
    twin_critics: bool,
    device: torch.device | str = "cpu",
) -> dict[str, dict[str, nn.Module]]:
    """Every module's actor, critic and (TD3) second critic: ``{"actor": {module: net},
    "critic": ..., "critic2": ...}``. The one order of the initial weights' random draws
    (every actor, then every critic, then the second critics), which both update paths
    use, so a seed starts from the same weights on either."""
    critics = lambda: {
        m: make_critic(obs_dim, ACTION_KEYS[m], network).to(device)  # noqa: E731
        for m in method.modules
    }
    nets = {"actor": make_actors(method, obs_dim, network, device), "critic": critics()}
    if twin_critics:
        nets["critic2"] = critics()
    return nets
