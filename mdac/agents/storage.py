"""What each module stores, and under which reward: the paper's rule, written once.

Every acting module stores the transition of every step with its *own* action, under the
shared reward, as (s_t, a_t, r_t, s_t+1, terminated); the module a gate gates (MDAC's speed
worker) stores only the steps on which its gate opened, i.e. on which it acted (MAZES.md,
"The three methods"; the gate: ``mdac.methods.GATES``). With ``reward=per_module`` a
module's stored reward is the shared one plus its weight x the env's ``progress`` of that
step (``module_reward``).

Both update paths call ``stored_steps`` and only lay its answer out their own way: the
reference path into one TorchRL ``ReplayBuffer`` per module, the stacked path into one
slice each of a stacked memory.
"""

from __future__ import annotations

from typing import NamedTuple

import torch
from tensordict import TensorDictBase

from mdac.methods import ACTION_KEYS, GATE_KEY, Method


class StoredSteps(NamedTuple):
    """One module's share of a flat batch of N env steps."""

    action: torch.Tensor  # (N, 1) the module's own action
    reward: torch.Tensor  # (N, 1) the reward it learns from
    keep: torch.Tensor | None  # (N,) bool: the steps it stores; None: all of them


def module_reward(reward: torch.Tensor, progress: torch.Tensor | None, weight: float):
    """The shared reward plus this module's own term, ``weight`` x geodesic progress."""
    return reward if not weight else reward + weight * progress


def stored_steps(
    method: Method, steps: TensorDictBase, progress_weights: dict[str, float]
) -> dict[str, StoredSteps]:
    """Per module of ``method``, in acting order: what it stores of ``steps`` (flat, N)."""
    nxt = steps.get("next")
    reward = nxt.get("reward")
    progress = nxt.get("progress") if any(progress_weights.values()) else None
    out = {}
    for m in method.modules:
        keep = steps.get(GATE_KEY).reshape(-1) if m == method.gated else None
        weight = progress_weights.get(m, 0.0)
        out[m] = StoredSteps(
            steps.get(ACTION_KEYS[m]), module_reward(reward, progress, weight), keep
        )
    return out
