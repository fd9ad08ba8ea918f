"""The Gymnasium face: registered on install, passes Gymnasium's checker, equals MazeEnv."""

from __future__ import annotations

import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from tensordict import TensorDict

from envs import MazeEnv, MazeGymEnv

IDS = {"mdac/Maze1-v0": "maze1", "mdac/Maze2-v0": "maze2", "mdac/Maze3-v0": "maze3"}


def test_ids_are_registered_without_importing_the_package_first_even_after_an_availability_probe():
    """At interpreter start (the installed .pth), in a fresh interpreter: an availability
    probe of gymnasium first (as torchrl makes one) must not use up the hook, and the import
    after it registers the ids (three mazes and the corridor levels), which make an env."""
    code = (
        "import importlib.util\n"
        "assert importlib.util.find_spec('gymnasium') is not None\n"
        "import gymnasium\n"
        "print(sorted(k for k in gymnasium.registry if k.startswith('mdac/')))\n"
        "env = gymnasium.make('mdac/Maze1-v0', speed=40.0, speed_control=False)\n"
        "obs, info = env.reset()\n"
        "assert obs.shape == (25,), obs.shape\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == (
        "['mdac/Corridor-v0', 'mdac/Maze1-v0', 'mdac/Maze2-v0', 'mdac/Maze3-v0']"
    )


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("speed_control", [False, True])
def test_each_maze_passes_the_gymnasium_checker(env_id, speed_control):
    env = gym.make(env_id, speed_control=speed_control)
    check_env(env.unwrapped, skip_render_check=False)
    assert env.action_space.shape == ((2,) if speed_control else (1,))
    assert env.observation_space.dtype == np.float32


def test_info_carries_flags_pose_and_speed():
    env = gym.make("mdac/Maze1-v0", speed=3000.0)  # straight into the top wall
    _, info = env.reset()
    assert set(info) == {"success", "collision", "x", "y", "theta", "speed", "steps"}
    _, reward, terminated, truncated, info = env.step(np.zeros(1, np.float32))
    assert (terminated, truncated, info["collision"], info["success"], reward) == (
        True,
        False,
        True,
        False,
        -1.0,
    )
    assert (info["x"], info["y"], info["speed"]) == (40.0, 40.0, 3000.0)


@pytest.mark.parametrize("maze", ["maze1", "maze3"])
def test_gym_steps_equal_the_torchrl_env_for_one_robot(maze):
    rng = np.random.default_rng(3)
    gym_env = MazeGymEnv(maze, speed_control=True)
    rl_env = MazeEnv(maze, speed_control=True)
    obs, _ = gym_env.reset()
    np.testing.assert_array_equal(obs, rl_env.reset()["observation"].numpy())
    episodes = 0
    for _ in range(300):
        steer, cmd = rng.uniform(-1, 1, 2).astype(np.float32)
        obs, reward, terminated, truncated, info = gym_env.step(np.array([steer, cmd]))
        td = TensorDict(
            {
                "steer": torch.tensor([steer]),
                "speed_cmd": torch.tensor([cmd]),
                "speed_on": torch.tensor([True]),
            },
            batch_size=[],
        )
        out = rl_env.step(td)["next"]
        np.testing.assert_array_equal(obs, out["observation"].numpy())
        assert reward == out["reward"].item()
        assert (terminated, truncated) == (out["terminated"].item(), out["truncated"].item())
        assert [info["x"], info["y"], info["theta"]] == out["pose"].tolist()
        assert info["speed"] == out["speed"].item()
        if terminated or truncated:
            episodes += 1
            gym_env.reset(), rl_env.reset()
    assert episodes > 3


@pytest.mark.parametrize(
    "action, message",
    [
        (np.zeros(2, np.float32), r"shape \(2,\), expected \(1,\)"),
        (np.array([np.nan], np.float32), "not finite"),
    ],
)
def test_bad_gym_actions_raise(action, message):
    env = MazeGymEnv("maze1")
    env.reset()
    with pytest.raises(ValueError, match=message):
        env.step(action)


def test_unknown_render_mode_is_refused():
    with pytest.raises(ValueError, match="render_mode='human'"):
        MazeGymEnv("maze1", render_mode="human")
