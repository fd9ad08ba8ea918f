"""Simulator throughput: robot-steps per second of the TorchRL env (through TorchRL's
Collector), the Gymnasium env, and the plain float64 numpy loop they are measured against.

    python scripts/bench_env.py                      # maze1 and maze3, B = 1, 64, 1024, 4096
    python scripts/bench_env.py --mazes maze3 --batch-sizes 4096 --seconds 5
    python scripts/bench_env.py --levels 100 --batch-sizes 1 64 4096   # one maze per robot

Compile time is paid before timing starts (a warm-up batch) and reported apart. Actions
are uniform random steers from a one-line policy module, so the figures are the env's cost
plus the collector's, not a network's.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.collectors import Collector

from envs import MazeEnv, MazeGymEnv
from envs.generation import CorridorFamily
from envs.levels import LevelSet
from envs.reference import ReferenceMaze


class UniformSteer(nn.Module):
    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        return torch.rand(*observation.shape[:-1], 1, device=observation.device) * 2 - 1


def timed(run_once, seconds: float) -> float:
    """Calls ``run_once`` (returns robot-steps done) until ``seconds`` pass; steps/s."""
    steps, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        steps += run_once()
    return steps / elapsed


def bench_numpy(maze: str, seconds: float) -> float:
    env, rng = ReferenceMaze.from_name(maze), np.random.default_rng(0)
    env.reset()

    def run():
        for _ in range(200):
            _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1))
            if terminated or truncated:
                env.reset()
        return 200

    return timed(run, seconds)


def bench_gym(maze: str, seconds: float, compile_physics: bool) -> tuple[float, float]:
    env, rng = MazeGymEnv(maze, compile_physics=compile_physics), np.random.default_rng(0)
    t0 = time.perf_counter()
    env.reset()
    env.step(np.zeros(1, np.float32))
    warmup = time.perf_counter() - t0

    def run():
        for _ in range(200):
            _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 1).astype(np.float32))
            if terminated or truncated:
                env.reset()
        return 200

    return timed(run, seconds), warmup


def bench_collector(maze, batch: int, seconds: float, mode: str, device: str):
    env = MazeEnv(
        maze,
        batch_size=[batch],
        device=device,
        compile_physics=mode != "eager",
    )
    policy = TensorDictModule(UniformSteer(), in_keys=["observation"], out_keys=["steer"])
    frames = batch * max(1, 2000 // batch)
    collector = Collector(
        env,
        policy,
        frames_per_batch=frames,
        total_frames=-1,
        trust_policy=True,  # the policy has no parameters: nothing to place on a device
        auto_register_policy_transforms=False,
        track_traj_ids=False,  # per-step trajectory-id bookkeeping: ~15% at B=1, unused here
    )
    batches = iter(collector)
    t0 = time.perf_counter()
    next(batches)  # compile + warm-up
    warmup = time.perf_counter() - t0
    rate = timed(lambda: next(batches).numel(), seconds)
    collector.shutdown()
    return rate, warmup


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--mazes", nargs="+", default=["maze1", "maze3"])
    parser.add_argument("--batch-sizes", nargs="+", type=int, default=[1, 64, 1024, 4096])
    parser.add_argument(
        "--modes",
        nargs="+",
        default=["eager", "compiled"],
        choices=["eager", "compiled"],
    )
    parser.add_argument("--seconds", type=float, default=3.0, help="timing window per figure")
    parser.add_argument("--device", default="cpu")
    parser.add_argument(
        "--levels",
        type=int,
        default=None,
        help="instead: the corridor family's first N training levels, one maze "
        "per robot, against single-maze envs of its levels",
    )
    args = parser.parse_args()
    if args.levels:
        return bench_levels(args)

    print(
        f"# {platform.processor() or platform.machine()}, {torch.get_num_threads()} threads, "
        f"torch {torch.__version__}, device {args.device}"
    )
    print(f"{'maze':6} {'what':28} {'B':>5} {'robot-steps/s':>14} {'warm-up s':>9}")
    for maze in args.mazes:
        numpy_rate = bench_numpy(maze, args.seconds)
        print(f"{maze:6} {'numpy float64 loop':28} {1:5d} {numpy_rate:14,.0f} {'':>9}")
        for compiled in (False, True):
            rate, warmup = bench_gym(maze, args.seconds, compiled)
            what = f"gymnasium ({'compiled' if compiled else 'eager'})"
            print(f"{maze:6} {what:28} {1:5d} {rate:14,.0f} {warmup:9.1f}")
        with torch.no_grad():
            for mode in args.modes:
                for batch in args.batch_sizes:
                    rate, warmup = bench_collector(maze, batch, args.seconds, mode, args.device)
                    extra = f"  ({rate / numpy_rate:.2f}x numpy)" if batch == 1 else ""
                    print(
                        f"{maze:6} {'torchrl collector ' + mode:28} {batch:5d} {rate:14,.0f} "
                        f"{warmup:9.1f}{extra}",
                        flush=True,
                    )


def bench_levels(args) -> None:
    """The per-robot-world env (each robot its own level, redrawn on every reset: random
    steering ends episodes every few steps, so resets are far more frequent than in training)
    against one env per maze: the set's median level (by its walls), and its largest (the
    walls every robot of the set is padded to)."""
    levels = LevelSet.train(CorridorFamily(), args.levels)
    padded = levels.max_segments()
    by_size = sorted(levels.seeds, key=lambda seed: len(levels.layout(seed).segments))
    median, largest = by_size[len(by_size) // 2], by_size[-1]
    worlds = {
        f"single: level {median} ({len(levels.layout(median).segments)} walls)": levels.layout(
            median
        ),
        f"single: level {largest} ({padded} walls)": levels.layout(largest),
        f"{args.levels} levels, per robot ({padded})": levels,
    }
    print(
        f"# {platform.processor() or platform.machine()}, {torch.get_num_threads()} threads, "
        f"torch {torch.__version__}, device {args.device}"
    )
    print(f"{'world':34} {'mode':8} {'B':>5} {'robot-steps/s':>14} {'cost vs median':>15}")
    with torch.no_grad():
        for mode in args.modes:
            for batch in args.batch_sizes:
                base = None
                for name, world in worlds.items():
                    rate, _ = bench_collector(world, batch, args.seconds, mode, args.device)
                    base = base or rate
                    print(
                        f"{name:34} {mode:8} {batch:5d} {rate:14,.0f} {base / rate:14.2f}x",
                        flush=True,
                    )


if __name__ == "__main__":
    main()
