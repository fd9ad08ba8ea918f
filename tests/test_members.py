"""Members of one stacked group: configs that differ in values (learning rates, gamma, tau,
Adam's settings, the noise schedule, the progress weights, the arrival bonus, the actor's
pre-activation penalty, the world's speed) share a
process, and each member's seed equals its own run bitwise; configs that differ in a shape
make separate groups."""

from __future__ import annotations

import logging

import pytest
import torch
from configs import config
from torchrl.collectors import Collector

from mdac.agents import make_agent
from mdac.config import ConfigError
from mdac.config.members import (
    MEMBER_VALUES,
    SCHEMA_KEYS,
    group_configs,
    group_key,
    group_seeds,
    is_member_value,
    separating_keys,
)
from mdac.record.checkpoint import read_checkpoint
from mdac.record.directory import checkpoint_of
from mdac.training import run_job
from mdac.training.builders import make_env

BASE = ("method=mdac", "learner.buffer_size=256", "eval.interval=0")

# One member per kind of value, each also moved off the defaults' seed 0 where it can be.
MEMBERS = {
    "defaults, two seeds": ("seed=0", "seeds=2"),
    "learning rates": ("seed=0", "learner.lr_actor=3e-4", "learner.lr_critic=5e-4"),
    "gamma and tau": ("seed=1", "learner.gamma=0.97", "learner.tau=0.05"),
    "adam": ("seed=2", "learner.adam_betas=[0.8,0.99]", "learner.adam_eps=1e-6"),
    "noise": (
        "seed=3",
        "noise.sigma_init=0.3",
        "noise.anneal_episodes=5",
        "noise.per_module.manager.sigma_init=0.8",
    ),
    "noise in steps": ("seed=6", "noise.anneal_frames=40", "noise.sigma_end=0.1"),
    "progress": ("seed=4", "reward.name=per_module", "reward.progress.steer=1.0"),
    "speed": ("seed=5", "speed=30"),
    "speed as a maze setting": ("seed=1", "maze.settings.v0=50"),
    "arrival bonus": ("seed=7", "reward.arrival=2.0"),
    # the others take the penalty's branch with a weight of 0 (mdac.agents.stacked)
    "pre-activation penalty": ("seed=8", "worker.preactivation_l2=0.5"),
    "learning-rate schedule": (
        "seed=9",
        "learner.lr_anneal_frames=100",
        "learner.lr_end_scale=0.25",
    ),
}


def member(name: str, *more: str):
    return config(*BASE, *MEMBERS[name], *more)


def drive(members, steps: int) -> tuple[dict[str, torch.Tensor], object]:
    """What ``mdac.training.train`` does with a group's members for ``steps`` env steps,
    without the records: one env and one agent for every member's seeds, the collector,
    store, update, and each finished episode's noise annealing. Returns per robot its
    (steps, ...) trajectory, and the agent."""
    env = make_env(members)
    agent = make_agent(members, env.observation_spec["observation"].shape[-1])
    robots = members[0].train.num_envs
    collector = Collector(
        env,
        agent.policy,
        frames_per_batch=env.batch_size.numel(),
        total_frames=-1,
        trust_policy=True,
        auto_register_policy_transforms=False,
        track_traj_ids=False,
    )
    seen = []
    try:
        for t, data in enumerate(collector):
            flat = data.reshape(-1)
            agent.store(flat)
            for _ in range(members[0].train.updates_per_step):
                agent.update()
            for robot in flat["next", "done"].reshape(-1).nonzero().flatten().tolist():
                agent.anneal(robot // robots, (t + 1) * robots)
            seen.append(
                {
                    "observation": flat["next", "observation"],
                    "reward": flat["next", "reward"],
                    "steer": flat["steer"],
                    "speed": flat["next", "speed"],
                }
            )
            if t + 1 == steps:
                break
    finally:
        collector.shutdown()
    return {k: torch.stack([s[k] for s in seen], 1) for k in seen[0]}, agent


def slot_state(agent, i: int) -> dict[str, torch.Tensor]:
    """Seed slot i's trained weights (live and target), Adam moments and memory."""
    out = {}
    for kind, stacked in (("", agent.params), ("target_", agent.target), *agent.adam.items()):
        for group, params in stacked.items():
            for name, p in params.items():
                out[f"{kind}/{group}/{name}"] = p[i]
    out["memory"] = agent.memory.table[i]
    out["updates"] = agent.updates[i]
    return out


def assert_slot_equals(got: tuple, i: int, want: tuple, j: int, what: str) -> None:
    (seen_a, agent_a), (seen_b, agent_b) = got, want
    robots = agent_a.robots
    for key in seen_a:
        a = seen_a[key][i * robots : (i + 1) * robots]
        b = seen_b[key][j * robots : (j + 1) * robots]
        assert torch.equal(a, b), f"{what}: {key}"
    a, b = slot_state(agent_a, i), slot_state(agent_b, j)
    for key in a:
        assert torch.equal(a[key], b[key]), f"{what}: {key}"


@pytest.mark.parametrize(
    "steps, memory", [(150, 64), pytest.param(400, 256, marks=pytest.mark.slow)]
)
def test_each_member_of_a_group_equals_its_own_run_bitwise(steps, memory):
    """Every step of every robot (observation, reward, action, speed), and every seed's
    weights, targets, Adam moments, memory and update counts after ``steps`` steps: past
    the memories' size (their rings have wrapped), with many finished episodes."""
    names = list(MEMBERS)
    members = [member(n, f"learner.buffer_size={memory}") for n in names]
    group = drive(members, steps)
    assert group[0]["observation"].shape[0] == len(group_seeds(members))
    slot = 0
    for name, m in zip(names, members, strict=True):
        alone = drive([m], steps)
        for j in range(m.seeds):
            assert_slot_equals(group, slot, alone, j, f"{name}, seed {m.seed + j}")
            slot += 1
    # The members did different things (the values reached the step, not only the config).
    first = group[0]["reward"]
    assert all(not torch.equal(first[0], first[k]) for k in range(1, slot))
    assert int(group[1].updates.min()) > 0
    in_steps = names.index("noise in steps")  # its 40 steps' anneal has ended (in episodes
    in_steps_slot = sum(m.seeds for m in members[:in_steps])  # it would be at about 0.5)
    assert group[1].noise_scale(in_steps_slot) == pytest.approx(0.1)


def test_the_driver_is_the_training_loop(tmp_path):
    """``drive`` for one config ends where ``train`` does (its checkpoint's agent), so a
    member equal to ``drive`` of its config alone equals its run."""
    m = config(*BASE, "seed=3", "seeds=2", "speed=30", "learner.gamma=0.95", "train.frames=100")
    run_job(m, tmp_path)
    saved = read_checkpoint(checkpoint_of(tmp_path))["agent"]
    _, agent = drive([m], 100)
    for kind in ("params", "target"):
        for group, params in saved[kind].items():
            for name, p in params.items():
                assert torch.equal(p, getattr(agent, kind)[group][name]), (kind, group, name)
    assert torch.equal(saved["memory"]["table"], agent.memory.table)


def test_a_group_of_equal_members_is_the_seed_batched_run():
    """Members that share every value: the stack of a seeds=3 run, bitwise."""
    split = drive([member("defaults, two seeds"), config(*BASE, "seed=2")], 80)
    batched = drive([config(*BASE, "seed=0", "seeds=3")], 80)
    for i in range(3):
        assert_slot_equals(split, i, batched, i, f"seed {i}")


@pytest.mark.parametrize(
    "override",
    [
        "learner.buffer_size=512",
        "learner.batch_size=32",
        "network.hidden=[64]",
        "network.activation=tanh",
        "method=double_ddpg",
        "maze.layout=maze2",
        "maze.settings.step_reward=0.01",
        "train.num_envs=2",
        "train.updates_per_step=2",
        "worker.name=td3",
        "obs.target=true",
        "obs.clock=true",
        "learner.time_limit=terminal",
        "train.episodes=50",
        "threads=2",
    ],
)
def test_a_shape_or_any_other_key_makes_separate_groups(override, caplog):
    """A job that cannot batch with the others gets a group of its own, logged with the
    key that separates it."""
    base, other = config(*BASE), config(*BASE, override)
    key = override.split("=")[0]
    assert group_key(base) != group_key(other)
    separating = separating_keys(base, other)
    assert separating and all(k == key or k.startswith(key + ".") for k in separating)
    with caplog.at_level(logging.INFO, logger="mdac.config.members"):
        groups = group_configs([base, other, config(*BASE, "seed=7")])
    assert [len(g) for g in groups] == [2, 1]
    assert f"job 1: a group of its own (differs from job 0 in {separating[0]}" in caplog.text
    with pytest.raises(ConfigError, match=f"differ in {separating[0]}"):
        make_agent([base, other], 25)


@pytest.mark.parametrize(
    "override",
    [
        "seed=9",
        "seeds=4",
        "speed=30",
        "maze.settings.v0=45",
        "learner.lr_actor=1e-3",
        "learner.gamma=0.99",
        "learner.tau=0.005",
        "learner.adam_betas=[0.5,0.9]",
        "learner.adam_eps=1e-5",
        "noise.sigma_end=0.1",
        "noise.per_module.speed.anneal_episodes=3",
        "maze.noise_anneal_episodes=10",
    ],
)
def test_values_share_a_group(override):
    assert group_key(config(*BASE)) == group_key(config(*BASE, override))
    assert is_member_value(override.split("=")[0])


def test_a_reference_path_job_is_a_group_of_its_own():
    on_stack = config(*BASE)
    groups = group_configs([on_stack, config(*BASE, "train.stacked=false"), on_stack])
    assert [len(g) for g in groups] == [2, 1]
    alone = config(*BASE, "train.stacked=false")
    assert len(group_configs([alone, alone])) == 2


def test_a_bad_key_fails_by_name():
    with pytest.raises(ConfigError, match="learner.gama: not a key"):
        is_member_value("learner.gama")
    with pytest.raises(ConfigError, match="learner.gama"):
        config("learner.gama=0.5")
    with pytest.raises(ConfigError, match="learner.gamma must be in"):  # a bad value too
        group_configs([config(*BASE), config(*BASE, "learner.gamma=2")])


def test_member_values_are_keys_of_the_schema_and_sections_answer_for_all_their_keys():
    assert all(is_member_value(k) for k in MEMBER_VALUES)
    assert is_member_value("learner") is False  # buffer_size and batch_size are shapes
    assert is_member_value("noise") is True
    assert is_member_value("maze.settings.max_steps") is False
    assert {"learner.buffer_size", "network.hidden", "method.name"} <= set(SCHEMA_KEYS)
    assert not any(is_member_value(k) for k in ("learner.buffer_size", "network.hidden"))
