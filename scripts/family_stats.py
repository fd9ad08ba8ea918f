"""What a generated family's levels are like, measured: the figures docs/generalization.md
quotes about the corridor family.

    python scripts/family_stats.py --levels 200 --out docs/results/corridor_family.json

Over levels 0 .. N-1: turns and blocks per level, walls, the angle and width drawn, each
turn's sensing limit and turning-radius bound against v0 and against the slowest speed
(0.4 v0), the tightest bound per level, and how long a level takes to generate. Then the
scripted reactive driver of the tests (tests/drivers.py: it steers by what its rays show)
at constant 0.4 v0 and v0 on the block-free levels among the first ``--driven`` ones: a
robot that only reacts finishes where it is slow, and mostly not at v0.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch

from envs import MazeEnv
from envs.generation import CorridorFamily, generate_corridor
from envs.robot import SPEED_RATE_MIN

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from drivers import reactive_steer  # noqa: E402 (the tests' scripted driver)


def drive(layout, speed: float) -> bool:
    env = MazeEnv(layout, speed=speed)
    td = env.reset()
    while not td["done"]:
        td["steer"] = torch.tensor([reactive_steer(td["observation"].numpy())])
        td = env.step(td)["next"]
    return bool(td["success"])


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--levels", type=int, default=200, help="levels 0 .. N-1 measured")
    parser.add_argument("--driven", type=int, default=50, help="levels the driver tries")
    parser.add_argument("--out", default=None, help="write the figures here (JSON)")
    args = parser.parse_args(argv)
    family = CorridorFamily()
    v0 = family.settings["v0"]
    slowest = SPEED_RATE_MIN * v0
    start = time.perf_counter()
    levels = [generate_corridor(family, seed) for seed in range(args.levels)]
    seconds = (time.perf_counter() - start) / args.levels
    turns = [[f for f in lv.generated["features"] if f["kind"] == "turn"] for lv in levels]
    blocks = [sum(f["kind"] == "block" for f in lv.generated["features"]) for lv in levels]
    tightest = [min(f["speed_bound"] for f in lv.generated["features"]) for lv in levels]
    every_turn = [f for ts in turns for f in ts]
    free = [s for s in range(min(args.driven, args.levels)) if blocks[s] == 0]
    driver = {f"{speed:g}": sum(drive(levels[s], speed) for s in free) for speed in (slowest, v0)}
    stats = {
        "levels": args.levels,
        "v0": v0,
        "slowest_speed": slowest,
        "seconds_per_level": round(seconds, 4),
        "turns_per_level": {
            str(k): sum(len(t) == k for t in turns)
            for k in range(family.turns[0], family.turns[1] + 1)
        },
        "levels_with_a_block": sum(b > 0 for b in blocks),
        "walls_per_level": {
            "min": int(min(len(lv.segments) for lv in levels)),
            "median": float(np.median([len(lv.segments) for lv in levels])),
            "max": int(max(len(lv.segments) for lv in levels)),
        },
        "turn_angle_deg": {
            "min": min(abs(f["angle_deg"]) for f in every_turn),
            "max": max(abs(f["angle_deg"]) for f in every_turn),
        },
        "levels_with_a_turn_over_the_sensing_limit_at_v0": sum(
            any(f["sensing_speed"] < v0 for f in ts) for ts in turns
        ),
        "levels_whose_tightest_bound_is_below_v0": sum(t < v0 for t in tightest),
        # ddpg's fixed speed in the benchmark (conf/arm/ddpg_30.yaml): levels it may not pass
        "levels_whose_tightest_bound_is_below_30": sum(t < 30 for t in tightest),
        "lowest_bound": min(tightest),
        "every_bound_at_least_the_slowest_speed": all(t >= slowest for t in tightest),
        "tightest_bound_quartiles": [float(q) for q in np.percentile(tightest, [25, 50, 75])],
        "driver": {"block_free_levels": len(free), "finished_at_speed": driver},
    }
    text = json.dumps(stats, indent=2)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    assert math.isfinite(seconds)
    return stats


if __name__ == "__main__":
    main()
