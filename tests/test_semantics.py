"""MDAC's semantics on recorded rollouts: who acts, what each buffer stores, what the env does."""

from __future__ import annotations

import pytest
import torch
from configs import config
from torchrl.collectors import Collector

from mdac.agents import make_agent
from mdac.agents.storage import stored_steps
from mdac.methods import GATE_KEY, get_method
from mdac.training.builders import make_env


def rollout(method: str, steps: int = 120, num_envs: int = 4):
    # The reference path: TorchRL ReplayBuffers one can read (the fast path's memories are
    # checked against the same rule in test_stacked_path.py).
    s = config(
        f"method={method}",
        f"train.num_envs={num_envs}",
        "noise.sigma_init=0.8",
        "train.stacked=false",
    )
    env = make_env(s)
    agent = make_agent(s, env.observation_spec["observation"].shape[-1])
    collector = Collector(
        env,
        agent.policy,
        frames_per_batch=num_envs * steps,
        total_frames=-1,
        trust_policy=True,
        auto_register_policy_transforms=False,
    )
    data = next(iter(collector))
    collector.shutdown()
    flat = data.reshape(-1)
    # What each module stores: the one rule (mdac.agents.storage), into its TorchRL buffer.
    shares = stored_steps(agent.method, flat, {})
    stored = {m: lrn.store(flat, shares[m]) for m, lrn in agent.learners.items()}
    return agent, data, flat, stored


def test_mdac_speed_buffer_holds_exactly_the_steps_the_manager_enabled():
    agent, data, flat, stored = rollout("mdac")
    enabled = flat[GATE_KEY].reshape(-1)
    assert 0 < enabled.sum() < enabled.numel()  # a real mix of acting and holding steps
    speed = agent.learners["speed"].buffer
    assert stored["speed"] == len(speed) == int(enabled.sum())
    held = speed[:]
    torch.testing.assert_close(held["observation"], flat["observation"][enabled])
    torch.testing.assert_close(held["speed_cmd"], flat["speed_cmd"][enabled])
    torch.testing.assert_close(held["next", "reward"], flat["next", "reward"][enabled])
    # The gate is the manager's decision: m > 0.
    assert torch.equal(flat[GATE_KEY], flat["manager"] > 0)
    # Manager and steering worker store every transition, with the same rewards.
    assert (
        len(agent.learners["manager"].buffer) == len(agent.learners["steer"].buffer) == flat.numel()
    )
    torch.testing.assert_close(
        agent.learners["manager"].buffer[:]["next", "reward"],
        agent.learners["steer"].buffer[:]["next", "reward"],
    )


def test_mdac_speed_is_held_where_the_speed_worker_did_not_act():
    _, data, _, _ = rollout("mdac")
    speed_before = data["speed"]  # robots x time
    speed_after = data["next", "speed"]
    held = ~data[GATE_KEY]
    torch.testing.assert_close(speed_after[held], speed_before[held])
    v0 = 40.0
    expected = v0 * (0.4 + 0.5 * (data["speed_cmd"].clamp(-1, 1) + 1))
    torch.testing.assert_close(speed_after[~held], expected[~held])


def test_ddpg_never_changes_the_speed():
    agent, data, _, _ = rollout("ddpg")
    assert set(agent.learners) == {"steer"}
    assert GATE_KEY not in data.keys() and "speed_cmd" not in data.keys()
    assert (data["next", "speed"] == 40.0).all()


def test_double_ddpg_buffers_grow_together_and_act_every_step():
    agent, data, flat, stored = rollout("double_ddpg")
    assert stored["steer"] == stored["speed"] == flat.numel()
    assert data[GATE_KEY].all()
    torch.testing.assert_close(
        agent.learners["speed"].buffer[:]["observation"],
        agent.learners["steer"].buffer[:]["observation"],
    )


def test_each_module_is_the_papers_network():
    agent = make_agent(config("method=mdac", "train.stacked=false"), 29)
    for lrn in agent.learners.values():
        actor, critic = lrn.loss.actor_network, lrn.loss.value_network
        shapes = [tuple(p.shape) for p in lrn.loss.actor_network_params.values(True, True)]
        assert shapes == [(100, 29), (100,), (20, 100), (20,), (1, 20), (1,)]
        shapes = [tuple(p.shape) for p in lrn.loss.value_network_params.values(True, True)]
        assert shapes == [(100, 30), (100,), (20, 100), (20,), (1, 20), (1,)]
        assert isinstance(actor.module[-1], torch.nn.Tanh)
        assert critic.out_keys == ["state_action_value"]


def test_terminal_transitions_do_not_bootstrap_and_truncated_ones_do():
    from tensordict import TensorDict

    agent = make_agent(config("method=ddpg", "train.stacked=false"), 25)
    loss = agent.learners["steer"].loss
    obs, next_obs = torch.rand(1, 25), torch.rand(1, 25)

    def target(terminated: bool, truncated: bool) -> float:
        td = TensorDict(
            {
                "observation": obs,
                "steer": torch.zeros(1, 1),
                "next": {
                    "observation": next_obs,
                    "reward": torch.ones(1, 1),
                    "done": torch.tensor([[terminated or truncated]]),
                    "terminated": torch.tensor([[terminated]]),
                    "truncated": torch.tensor([[truncated]]),
                },
            },
            batch_size=[1],
        )
        return loss.value_estimator.value_estimate(td).item()

    assert target(True, False) == pytest.approx(1.0)  # r only
    assert target(False, True) != pytest.approx(1.0)  # r + gamma Q'(s', mu'(s'))
    assert target(False, True) == pytest.approx(target(False, False))


@pytest.mark.parametrize("stacked", [True, False])
def test_greedy_policy_is_deterministic_and_noise_anneals_per_episode(stacked):
    from tensordict import TensorDict
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    s = config(
        "method=mdac",
        "noise.sigma_init=0.5",
        "noise.sigma_end=0.0",
        "noise.anneal_episodes=4",
        f"train.stacked={stacked}",
    )
    agent = make_agent(s, obs_dim=25)
    td = TensorDict({"observation": torch.rand(1, 25)}, batch_size=[1])
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        a, b = agent.policy(td.clone()), agent.policy(td.clone())
    torch.testing.assert_close(a["steer"], b["steer"])
    noisy = agent.policy(td.clone())["steer"]
    assert not torch.equal(noisy, a["steer"])  # exploration on outside evaluation
    assert agent.noise_scale(0) == pytest.approx(0.5)
    for frames in (300, 600):  # the steps are not its unit: anneal_frames is null
        agent.anneal(0, frames)
    assert agent.noise_scale(0) == pytest.approx(0.25)
    for _ in range(10):
        agent.anneal(0, 10**6)
    assert agent.noise_scale(0) == pytest.approx(0.0)


@pytest.mark.parametrize("stacked", [True, False])
def test_noise_anneals_over_a_seeds_env_steps_where_anneal_frames_is_set(stacked):
    s = config(
        "method=mdac",
        f"seeds={2 if stacked else 1}",  # the reference path trains one seed
        "noise.sigma_init=0.4",
        "noise.sigma_end=0.1",
        "noise.anneal_episodes=1",  # set aside: the schedule is in steps
        "noise.anneal_frames=1000",
        "noise.per_module.speed.anneal_frames=500",
        f"train.stacked={stacked}",
    )
    agent = make_agent(s, obs_dim=25)
    agent.anneal(0, 250)  # seed 0, one episode of 250 steps; seed 1 still at the start
    assert agent.noise_scale(0) == pytest.approx(0.4 - 0.3 * 0.25)
    assert agent.noise_scale(0, "speed") == pytest.approx(0.4 - 0.3 * 0.5)
    if stacked:
        assert agent.noise_scale(1) == pytest.approx(0.4)
    resumed = make_agent(s, obs_dim=25)
    resumed.load_state_dict(agent.state_dict())
    assert resumed.noise_scale(0) == agent.noise_scale(0)  # mid-anneal: the steps were kept
    agent.anneal(0, 5000)
    assert agent.noise_scale(0) == pytest.approx(0.1)  # flat after the anneal


def test_gated_method_rejects_a_missing_module():
    with pytest.raises(ValueError, match="goes with modules"):
        get_method({"name": "x", "modules": ["steer"], "gate": "always"})
