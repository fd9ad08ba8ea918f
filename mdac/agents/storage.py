"""What each module stores, and under which reward: the paper's rule, written once.

Every acting module stores the transition of every step with its *own* action, under the
shared reward, as (s_t, a_t, r_t, s_t+1, terminated); the module a gate gates (MDAC's speed
worker) stores only the steps on which its gate opened, i.e. on which it acted (MAZES.md,
"The three methods"; the gate: ``mdac.methods.GATES``). With ``reward=per_module`` a
module's stored reward is the shared one plus its weight x the env's ``progress`` of that
step (``module_reward``). A module's weight is a float, or (the seeds of a stacked group
weighting it differently) a tensor of one weight per step's robot. ``reward.arrival``
(``arrived``; a float, or a tensor of each robot's) adds its bonus to the shared reward of
every step that reaches the target, before any module's own term (why: docs/world-notes.md,
"The rewards pay a timeout more than an arrival"). A module stores an arrival or a collision
as the end of its episode (no bootstrap) and, with ``learner.time_limit=terminal``
(``stored_terminal``), the step that reaches ``max_steps`` too; by default that step is a
truncation, bootstrapped like any other.

Both update paths call ``stored_steps`` and only lay its answer out their own way: the
reference path into one TorchRL ``ReplayBuffer`` per module, the stacked path into one
slice each of a stacked memory.
"""

from __future__ import annotations

from typing import NamedTuple

import torch
from tensordict import TensorDictBase

from mdac.config.sections import TIME_LIMITS
from mdac.methods import ACTION_KEYS, GATE_KEY, Method


class StoredSteps(NamedTuple):
    """One module's share of a flat batch of N env steps."""

    action: torch.Tensor  # (N, 1) the module's own action
    reward: torch.Tensor  # (N, 1) the reward it learns from
    keep: torch.Tensor | None  # (N,) bool: the steps it stores; None: all of them
    terminated: torch.Tensor  # (N, 1) bool: the steps it stores as an episode's end


Weight = float | torch.Tensor  # a float, or (N, 1): each robot's


def plus_weighted(reward: torch.Tensor, weight: Weight, term) -> torch.Tensor:
    """``reward`` plus ``weight`` x ``term()``, the one rule of both additions to the stored
    reward (``module_reward``, ``arrived``): ``term`` is read only where a weight is not 0;
    with a weight per robot, the reward itself where a robot's weight is 0 (as a float
    weight of 0 leaves it: the same bits)."""
    if isinstance(weight, torch.Tensor):
        return torch.where(weight != 0, reward + weight * term(), reward)
    return reward if not weight else reward + weight * term()


def module_reward(reward: torch.Tensor, progress: torch.Tensor | None, weight: Weight):
    """The shared reward plus this module's own term, ``weight`` x geodesic progress."""
    return plus_weighted(reward, weight, lambda: progress)


def arrived(next_step: TensorDictBase, arrival: Weight) -> torch.Tensor:
    """The shared reward plus ``arrival`` on the steps that reach the target (the env's
    ``success`` flag, read only with a bonus to add); 0 leaves the paper's reward, the same
    bits."""
    reward = next_step.get("reward")
    return plus_weighted(reward, arrival, lambda: next_step.get("success").to(reward.dtype))


def stored_terminal(next_step: TensorDictBase, time_limit: str) -> torch.Tensor:
    """Where a stored transition ends its episode (its target does not bootstrap): an arrival
    or a collision (the env's ``terminated``) and, with ``time_limit="terminal"``, the step
    that reaches ``max_steps`` (``truncated``). Pardo et al. (2018, "Time Limits in
    Reinforcement Learning") pair that with a clock in the observation (``obs.clock``): a
    robot that cannot see the time otherwise learns the end of a state it cannot tell apart
    from one earlier in the episode."""
    if time_limit not in TIME_LIMITS:
        raise ValueError(f"time_limit={time_limit!r}: expected one of {list(TIME_LIMITS)}")
    terminated = next_step.get("terminated")
    if time_limit == "bootstrap":
        return terminated
    return terminated | next_step.get("truncated")


def weighted(progress_weights: dict[str, Weight]) -> bool:
    """Does any module learn from progress? (A weight per robot is one that differs between
    robots, so some robot's is not 0: no look at its values, no device sync per step.)"""
    return any(isinstance(w, torch.Tensor) or w for w in progress_weights.values())


def stored_steps(
    method: Method,
    steps: TensorDictBase,
    progress_weights: dict[str, Weight],
    arrival: Weight = 0.0,
    time_limit: str = "bootstrap",
) -> dict[str, StoredSteps]:
    """Per module of ``method``, in acting order: what it stores of ``steps`` (flat, N)."""
    nxt = steps.get("next")
    reward = arrived(nxt, arrival)
    terminated = stored_terminal(nxt, time_limit)
    progress = nxt.get("progress") if weighted(progress_weights) else None
    out = {}
    for m in method.modules:
        keep = steps.get(GATE_KEY).reshape(-1) if m == method.gated else None
        weight = progress_weights.get(m, 0.0)
        out[m] = StoredSteps(
            steps.get(ACTION_KEYS[m]), module_reward(reward, progress, weight), keep, terminated
        )
    return out
