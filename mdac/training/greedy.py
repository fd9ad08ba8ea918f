"""Greedy episodes: the policy with exploration off, each robot to its own end.

The training loop's evaluations and the policies of ``mdac.analysis.rollouts`` (the
evaluation command, the report) both run these; the world and a greedy policy are
deterministic, so an episode's result depends on the weights alone.
"""

from __future__ import annotations

import math

import numpy as np
import torch
from torchrl.envs.utils import ExplorationType, set_exploration_type

from envs import MazeEnv
from envs.robot import N_RAYS


def greedy_episodes(policy, env: MazeEnv) -> list[dict]:
    """One greedy episode (exploration off) of every robot of ``env``, each to its own end:
    success, collision, steps, return, mean speed, poses and readings (T + 1 frames), the
    observations acted on (T), the speed it starts at and the speed of each step (T)."""
    n, max_steps = env.batch_size.numel(), env.layout.settings.max_steps
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        td = env.reset()
        start_speed = td["speed"].reshape(n).cpu()
        poses, obs, speeds, rewards = [td["pose"]], [td["observation"]], [], []
        success, collision = [], []
        ended_at = torch.full((n,), -1, dtype=torch.int64)
        for t in range(max_steps):
            td, root = env.step_and_maybe_reset(policy(td))  # a robot that ended restarts:
            nxt = td.get("next")  # ... its later steps are not read
            poses.append(nxt["pose"])
            obs.append(nxt["observation"])
            speeds.append(nxt["speed"])
            rewards.append(nxt["reward"])
            success.append(nxt["success"])
            collision.append(nxt["collision"])
            done = nxt["done"].reshape(-1).cpu()
            ended_at[done & (ended_at < 0)] = t
            if bool((ended_at >= 0).all()):
                break
            td = root
    stack = lambda xs: torch.stack(xs).reshape(len(xs), n, -1).cpu()  # noqa: E731 (T, robot, .)
    poses, obs, speeds = stack(poses), stack(obs), stack(speeds)
    rewards, success, collision = stack(rewards), stack(success), stack(collision)
    out = []
    for i in range(n):
        steps = int(ended_at[i]) + 1 if ended_at[i] >= 0 else len(speeds)
        out.append(
            {
                "success": bool(success[steps - 1, i, 0]),
                "collision": bool(collision[steps - 1, i, 0]),
                "steps": steps,
                # fsum: exact, so a robot's figures do not depend on how many share the batch
                "return": math.fsum(rewards[:steps, i, 0].tolist()),
                "mean_speed": math.fsum(speeds[:steps, i, 0].tolist()) / steps,
                "poses": poses[: steps + 1, i].numpy(),
                "readings": obs[: steps + 1, i, :N_RAYS].numpy(),
                "observations": obs[:steps, i].numpy(),
                "start_speed": float(start_speed[i]),
                "speeds": speeds[:steps, i, 0].numpy(),
            }
        )
    return out


def summarize(episodes: list[dict]) -> dict:
    """Greedy episodes -> the eval row's figures."""
    return {
        "success_rate": float(np.mean([r["success"] for r in episodes])),
        "mean_steps": float(np.mean([r["steps"] for r in episodes])),
        "mean_return": float(np.mean([r["return"] for r in episodes])),
        "mean_speed": float(np.mean([r["mean_speed"] for r in episodes])),
        "episodes": episodes,
    }


def greedy_summary(policy, env: MazeEnv, episodes: int = 1) -> dict:
    """``episodes`` greedy episodes of a one-robot policy (see ``greedy_episodes``)."""
    return summarize([greedy_episodes(policy, env)[0] for _ in range(episodes)])
