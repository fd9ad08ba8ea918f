"""The fused update equals the per-module DDPGLoss reference, parameter for parameter."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict

from mdac.fused import FusedLearners
from mdac.training import Agent, TrainSettings


def transitions(n: int, obs_dim: int, gate_p: float, seed: int) -> TensorDict:
    g = torch.Generator().manual_seed(seed)
    r = lambda *shape: torch.rand(*shape, generator=g)
    terminated = r(n, 1) < 0.2
    return TensorDict({
        "observation": r(n, obs_dim), "manager": r(n, 1) * 2 - 1, "steer": r(n, 1) * 2 - 1,
        "speed_cmd": r(n, 1) * 2 - 1, "speed_on": r(n, 1) < gate_p,
        "next": {"observation": r(n, obs_dim), "reward": r(n, 1) - 0.5,
                 "terminated": terminated, "done": terminated | (r(n, 1) < 0.1)},
    }, batch_size=[n])  # fmt: skip


def all_params(agent: Agent) -> dict[str, torch.Tensor]:
    out = {}
    for name, lrn in agent.learners.items():
        for group in (
            "actor_network_params",
            "value_network_params",
            "target_actor_network_params",
            "target_value_network_params",
        ):
            for key, value in getattr(lrn.loss, group).items(True, True):
                out[f"{name}/{group}/{'.'.join(key)}"] = value.detach().clone()
    return out


@pytest.mark.parametrize("method", ["mdac", "double_ddpg", "ddpg"])
@pytest.mark.parametrize("compile", [False, pytest.param(True, marks=pytest.mark.slow)])
def test_fused_update_equals_per_module_ddpg_loss(method, compile):
    torch.manual_seed(0)
    reference = Agent(TrainSettings(method=method, fused_update=False), obs_dim=25)
    assert reference.fused is None
    torch.manual_seed(0)
    fused_agent = Agent(TrainSettings(method=method, compile_update=compile), obs_dim=25)
    assert fused_agent.fused is not None
    start = all_params(reference)
    assert all(torch.equal(start[k], v) for k, v in all_params(fused_agent).items())

    for round_ in range(30):
        # Few gated steps early: MDAC's speed worker becomes ready rounds after the others.
        data = transitions(4, 25, gate_p=0.05 if round_ < 8 else 0.5, seed=round_)
        for agent in (reference, fused_agent):
            for lrn in agent.learners.values():
                lrn.store(data)
        torch.manual_seed(100 + round_)
        for lrn in reference.learners.values():
            if lrn.ready():
                lrn.update()
        torch.manual_seed(100 + round_)
        fused_agent.update()  # what the training loop calls

    got, want = all_params(fused_agent), all_params(reference)
    for key in want:
        torch.testing.assert_close(got[key], want[key], rtol=1e-4, atol=1e-6, msg=key)
    moved = max((want[k] - start[k]).abs().max().item() for k in want)
    assert moved > 1e-4  # the comparison is of trained parameters, not of the initial ones
    counts = {n: lrn.updates for n, lrn in fused_agent.learners.items()}
    assert counts == {n: lrn.updates for n, lrn in reference.learners.items()}
    if method == "mdac":
        assert counts["speed"] < counts["steer"]  # the masked, later-starting module was hit


def test_policy_acts_with_the_fused_weights():
    agent = Agent(TrainSettings(method="mdac"), obs_dim=25)
    td = TensorDict({"observation": torch.rand(8, 25)}, batch_size=[8])
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    with set_exploration_type(ExplorationType.DETERMINISTIC):
        before = agent.policy(td.clone())["steer"]
        for lrn in agent.learners.values():
            lrn.store(transitions(32, 25, 0.9, seed=1))
        for _ in range(5):
            agent.update()
        after = agent.policy(td.clone())["steer"]
    assert not torch.allclose(before, after)


def test_learners_cannot_be_stacked_twice():
    agent = Agent(TrainSettings(method="mdac"), obs_dim=25)
    with pytest.raises(RuntimeError, match="already driven"):
        FusedLearners(agent.learners, agent.fused.config)
