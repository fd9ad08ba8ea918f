"""Constant-speed steering sequences found by beam search pass the mazes at speeds where
MAZES.md's "geometric speed limits" say they cannot (maze1 fails at 40, maze2 at 43, maze3 at
45). They pin down what this world, built to the spec's physics, really allows; the
discrepancy is reported in docs/world-notes.md rather than papered over."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from tensordict import TensorDict

from envs import MazeEnv
from envs.reference import ReferenceMaze

DATA = Path(__file__).parent / "data" / "steering"


@pytest.mark.parametrize(
    "name", sorted(str(p.relative_to(DATA).with_suffix("")) for p in DATA.glob("turn*/*.npy"))
)
def test_found_steering_passes_at_constant_speed(name):
    """``turn6/maze1_v80`` is a pass of maze1 at constant speed 80 with 6deg of turn a step."""
    folder, stem = name.split("/")
    turn = float(folder.removeprefix("turn"))
    maze, speed = stem.split("_v")
    steers = np.load(DATA / f"{name}.npy")
    ref = ReferenceMaze.from_name(maze, v0=float(speed), max_turn_deg=turn)
    ref.reset()
    env = MazeEnv(maze, speed=float(speed), max_turn_deg=turn)
    env.reset()
    for t, steer in enumerate(steers):
        _, _, ref_term, _, info = ref.step(steer)
        out = env.step(TensorDict({"steer": torch.tensor([steer], dtype=torch.float32)}, []))
        out = out["next"]
        assert not info["collision"] and not out["collision"].item(), f"collided at step {t}"
        assert out["done"].item() == ref_term
    assert info["success"] and out["success"].item()
    assert info["steps"] == len(steers)
