"""Training throughput at the paper's setting: frames/s of ddpg, double_ddpg and mdac
(1 robot, one gradient step per module per env step, batch 16), for the update paths.

    python scripts/bench_train.py                          # maze1 and maze3, every path
    python scripts/bench_train.py --mazes maze1 --frames 3000 --paths reference fused

Each figure is a real ``mdac.training.train`` run of ``--frames`` env steps (evaluation
and checkpoints off) after a warm-up run of ``--warmup`` frames that pays any compile.
"""

from __future__ import annotations

import argparse
import dataclasses
import platform
import tempfile

import torch

from mdac.training import TrainSettings, train

PATHS = {
    "reference": dict(fused_update=False),
    "fused": dict(fused_update=True),
    "fused+compiled": dict(fused_update=True, compile_update=True, compile_physics=True),
}


def run(settings: TrainSettings) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        return train(settings, tmp)["frames_per_second"]


def sb3_ddpg_fps(maze: str, frames: int, warmup: int) -> float:
    """The peer: Stable-Baselines3 DDPG on the same Gymnasium maze with the paper's settings."""
    import time

    import gymnasium as gym
    import numpy as np
    from stable_baselines3 import DDPG
    from stable_baselines3.common.noise import NormalActionNoise

    env = gym.make(f"mdac/Maze{maze[-1]}-v0")
    model = DDPG(
        "MlpPolicy", env, learning_rate=1e-4, buffer_size=1000, learning_starts=16,
        batch_size=16, tau=0.1, gamma=0.9, train_freq=1, gradient_steps=1,
        action_noise=NormalActionNoise(np.zeros(1), 0.5 * np.ones(1)),
        policy_kwargs={"net_arch": {"pi": [100, 20], "qf": [100, 20]}}, device="cpu", seed=0,
    )  # fmt: skip
    model.learn(total_timesteps=warmup)
    start = time.perf_counter()
    model.learn(total_timesteps=frames, reset_num_timesteps=False)
    return frames / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--mazes", nargs="+", default=["maze1", "maze3"])
    parser.add_argument("--methods", nargs="+", default=["ddpg", "double_ddpg", "mdac"])
    parser.add_argument("--paths", nargs="+", default=list(PATHS), choices=list(PATHS))
    parser.add_argument("--frames", type=int, default=3000, help="timed env steps per figure")
    parser.add_argument("--warmup", type=int, default=300, help="untimed env steps first")
    parser.add_argument("--threads", type=int, default=None, help="torch.set_num_threads")
    parser.add_argument(
        "--peer",
        action="store_true",
        help="also time Stable-Baselines3 DDPG (pip install stable-baselines3)",
    )
    args = parser.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)

    print(f"# {platform.machine()}, {torch.get_num_threads()} threads, torch {torch.__version__}")
    print(f"{'maze':6} {'method':12} {'path':15} {'frames/s':>9}")
    for maze in args.mazes:
        peer = sb3_ddpg_fps(maze, args.frames, args.warmup) if args.peer else None
        if peer:
            print(f"{maze:6} {'sb3 DDPG':12} {'(peer)':15} {peer:9.1f}", flush=True)
        for method in args.methods:
            for path in args.paths:
                base = TrainSettings(
                    maze=maze, method=method, progress=False, eval_interval=0,
                    checkpoint_interval=0, episodes=10**9, **PATHS[path],
                )  # fmt: skip
                run(dataclasses.replace(base, frames=args.warmup))
                fps = run(dataclasses.replace(base, frames=args.frames))
                ratio = f"  ({fps / peer:.2f}x sb3)" if peer else ""
                print(f"{maze:6} {method:12} {path:15} {fps:9.1f}{ratio}", flush=True)


if __name__ == "__main__":
    main()
