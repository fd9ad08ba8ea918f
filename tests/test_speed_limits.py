"""What constant speeds the mazes allow: steering sequences found by
``scripts/speed_limits.py`` pass at constant speed, replayed through MazeEnv and the float64
reference. ``turn5/``: the revised world, near each maze's found limit (maze1 66, maze2 51,
maze3 60; bounds 68.3, 53.4, 61.1). ``turn6/``: the first spec's world, where passes far
above its claimed limits showed those claims wrong (docs/world-notes.md). And the bounds'
arithmetic."""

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


def speed_limits():
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "speed_limits", Path(__file__).parents[1] / "scripts" / "speed_limits.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_sensing_limit_is_400_times_the_turn_in_radians():
    sl = speed_limits()
    assert sl.sensing_limit(5.0) == pytest.approx(400 * np.radians(5.0))  # 34.9
    assert sl.sensing_limit(6.0) == pytest.approx(41.89, abs=0.01)


@pytest.mark.parametrize(
    "turn, radius, bound_5deg",
    [("right:40", 78.28, 68.3), ("right:35", 61.21, 53.4), ("hairpin:40:80", 70.0, 61.1)],
)
def test_turning_radius_bounds_of_the_paper_mazes(turn, radius, bound_5deg):
    """MAZES.md: about 68 (maze1), 53 (maze2, road 35), 61 (maze3) at 5deg."""
    sl = speed_limits()
    assert sl.turn_radius(turn) == pytest.approx(radius, abs=0.01)
    assert sl.radius_bound(turn, 5.0) == pytest.approx(bound_5deg, abs=0.05)
    # The arc really fits a right-angle turn: tangent to both outer lanes, 10 off the corner.
    if turn.startswith("right"):
        w = float(turn.split(":")[1])
        r = sl.turn_radius(turn)
        centre = np.array([10 + r, 10 + r])  # outer walls on the axes, inner corner at (w, w)
        assert r - np.linalg.norm(centre - [w, w]) == pytest.approx(10.0, abs=1e-9)


def test_a_bad_turn_description_is_refused():
    sl = speed_limits()
    with pytest.raises(ValueError, match="expected right:W or hairpin:W:G"):
        sl.turn_radius("zigzag:3")


@pytest.mark.slow
def test_speed_limits_prints_one_json_object_per_speed():
    """`python scripts/speed_limits.py maze1 --speeds 30 70 --json`: a pass at 30, none at 70
    (the turning-radius bound at 5deg is 68.3)."""
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "scripts/speed_limits.py", "maze1", "--speeds", "30", "70", "--json"],
        cwd=Path(__file__).parents[1],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    result = __import__("json").loads(out.stdout)
    assert [r["speed"] for r in result] == [30.0, 70.0]
    assert result[0]["passed"] and 110 <= result[0]["steps"] <= 120  # spec: about 116-119
    assert result[1] == {"speed": 70.0, "passed": False, "steps": None, "complete": True}
