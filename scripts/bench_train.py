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
    args = parser.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)

    print(f"# {platform.machine()}, {torch.get_num_threads()} threads, torch {torch.__version__}")
    print(f"{'maze':6} {'method':12} {'path':15} {'frames/s':>9}")
    for maze in args.mazes:
        for method in args.methods:
            for path in args.paths:
                base = TrainSettings(
                    maze=maze, method=method, progress=False, eval_interval=0,
                    checkpoint_interval=0, episodes=10**9, **PATHS[path],
                )  # fmt: skip
                run(dataclasses.replace(base, frames=args.warmup))
                fps = run(dataclasses.replace(base, frames=args.frames))
                print(f"{maze:6} {method:12} {path:15} {fps:9.1f}", flush=True)


if __name__ == "__main__":
    main()
