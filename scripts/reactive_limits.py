"""How fast can a robot go that only reacts to what its rays show? The sensing limit, measured.

    python scripts/reactive_limits.py                 # speeds 30..45, 5deg and 6deg
    python scripts/reactive_limits.py --speeds 20 25 30 --turns 5

Drives the tests' reactive driver (``tests/drivers.py``: steer toward the open rays, away from
near walls) at each constant speed through the float64 reference, and prints per maze and
speed S (reached the target), c (collided) or t (ran out of steps). docs/world-notes.md
compares the result with the sensing limit ``400 * max_turn`` of ``scripts/speed_limits.py``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from drivers import reactive_steer  # noqa: E402

from envs.reference import ReferenceMaze  # noqa: E402

# Printed first: what a row's entries mean.
LEGEND = (
    "each row: turn rate, maze, then speed:outcome of the reactive driver at that constant "
    "speed; S reached the target, c collided, t ran out of steps (max_steps)"
)


def drive(maze: str, speed: float, turn: float) -> str:
    env = ReferenceMaze.from_name(maze, v0=speed, max_turn_deg=turn)
    obs = env.reset()
    while True:
        obs, _, terminated, truncated, info = env.step(reactive_steer(obs, turn))
        if terminated or truncated:
            return "S" if info["success"] else ("c" if info["collision"] else "t")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--speeds", type=float, nargs="+", default=list(range(30, 46)))
    parser.add_argument("--turns", type=float, nargs="+", default=[5.0, 6.0])
    parser.add_argument("--mazes", nargs="+", default=["maze1", "maze2", "maze3"])
    args = parser.parse_args(argv)
    print(LEGEND, flush=True)
    for turn in args.turns:
        for maze in args.mazes:
            row = " ".join(f"{v:g}:{drive(maze, float(v), turn)}" for v in args.speeds)
            print(f"{turn:g}deg {maze}: {row}", flush=True)


if __name__ == "__main__":
    main()
