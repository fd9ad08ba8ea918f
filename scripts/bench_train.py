"""Training throughput at the paper's setting, the seed-batched mode, the peer, and full runs.

    python scripts/bench_train.py                 # everything (about 25 minutes on 2 cores)
    python scripts/bench_train.py --skip-full     # without the three full maze1 runs
    python scripts/bench_train.py --mazes maze1 --paths fused --seeds 16 --no-peer
    python scripts/bench_train.py --mazes maze1 --paths fused+compiled --seeds 16 \
        --batched-methods ddpg double_ddpg mdac --no-peer --skip-full   # docs/performance.md
    python scripts/bench_train.py --mazes maze1 --methods mdac ddpg --paths fused+compiled \
        --seeds 16 --speed 20 --threads 1 --frames 6000 --skip-full [--busy]  # against SB3
    python scripts/bench_train.py --mazes maze1 --methods mdac ddpg --paths fused+compiled \
        --seeds --speed 20 --threads 1 --frames 6000 --skip-full --floor  # the Collector alone
    python scripts/bench_train.py --mazes maze1 --methods mdac ddpg --paths fused+compiled \
        --seeds --speed 20 --threads 1 --frames 6000 --skip-full --floor --parts  # and per part

Prints frames/s of ddpg, double_ddpg and mdac (1 robot, one gradient step per module per
env step, batch 16) on each update path; of seed-batched runs at S seeds (aggregate over
the seeds, and the ratio to the single-seed run of that method); of Stable-Baselines3 DDPG
on the same Gymnasium maze with the paper's hyperparameters (the peer, with every ratio to
it); and the wall clock of one full maze1 run (1000 episodes, the default config) per method.

Each frames/s figure is marginal, as train.py's: real ``mdac.training.run_job`` runs of
``--warmup`` and of ``--frames`` env steps (evaluation and checkpoints off, after one more
run that pays any compile), their difference in frames over their difference in wall clock.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch

from mdac.config import RunConfig, make_config
from mdac.training import run_job

EAGER = ("train.compile_update=false", "train.compile_physics=false")
PATHS = {
    "reference": ("train.stacked=false", *EAGER),
    "fused": ("train.stacked=true", *EAGER),
    "fused+compiled": ("train.stacked=true",),  # the default: both compiled
}
TIMED = (
    "train.progress=false",
    "eval.interval=0",
    "checkpoint.interval=0",
    "train.episodes=1000000000",
)
FAST = "fused+compiled"


def one_robot(maze: str, method: str, speed: float | None) -> tuple[str, ...]:
    """The overrides of one robot of ``method`` on ``maze`` (at ``speed``, else the maze's)."""
    return (
        f"maze.layout={maze}",
        f"maze.name={maze}",
        f"method={method}",
        *((f"speed={speed:g}",) if speed else ()),
    )


def run(settings: RunConfig) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        return run_job(settings, tmp)


def fps(base: tuple[str, ...], frames: int, warmup: int, seeds: int = 1) -> float:
    """Marginal frames/s of whole runs: (frames - warmup) / (wall(frames) - wall(warmup)),
    after an untimed run that pays the compiles, so each run's fixed costs (building the
    env and agent, the final checkpoint and greedy episode) cancel out."""
    run(make_config(*base, f"train.frames={warmup}"))  # frames count per seed
    walls = []
    for n in (warmup, frames):
        start = time.perf_counter()
        run(make_config(*base, f"train.frames={n}"))
        walls.append(time.perf_counter() - start)
    return seeds * (frames - warmup) / (walls[1] - walls[0])  # all seeds together


def sb3_ddpg_fps(maze: str, frames: int, warmup: int, speed: float | None = None) -> float:
    """The peer: Stable-Baselines3 DDPG on the same Gymnasium maze with the paper's settings."""
    import gymnasium as gym
    import numpy as np
    from stable_baselines3 import DDPG
    from stable_baselines3.common.noise import NormalActionNoise

    env = gym.make(f"mdac/Maze{maze[-1]}-v0", speed=speed)
    model = DDPG(
        "MlpPolicy",
        env,
        learning_rate=1e-4,
        buffer_size=1000,
        learning_starts=16,
        batch_size=16,
        tau=0.1,
        gamma=0.9,
        train_freq=1,
        gradient_steps=1,
        action_noise=NormalActionNoise(np.zeros(1), 0.5 * np.ones(1)),
        policy_kwargs={"net_arch": {"pi": [100, 20], "qf": [100, 20]}},
        device="cpu",
        seed=0,
    )
    model.learn(total_timesteps=warmup)
    start = time.perf_counter()
    model.learn(total_timesteps=frames, reset_num_timesteps=False)
    return frames / (time.perf_counter() - start)


def collector_floor_fps(maze: str, method: str, frames: int, speed: float | None) -> float:
    """The pipeline's floor: TorchRL's Collector as training builds it (``make_collector``),
    over the same compiled env, with a policy that returns a constant action and no store or
    update. No agent trained through this collector can be faster; against the peer's
    frames/s it is the ratio within reach before any learning is paid for."""
    from tensordict.nn import TensorDictModule

    from mdac.training.builders import make_collector, make_env

    settings = make_config(*one_robot(maze, method, speed))
    env = make_env(settings)
    keys = list(env.action_spec.keys())
    zeros = env.action_spec.zero()

    def constant(observation: torch.Tensor):
        return tuple(zeros[k] for k in keys)

    policy = TensorDictModule(constant, in_keys=["observation"], out_keys=keys)
    collector = make_collector(env, policy, frames_per_batch=1)
    stream = iter(collector)
    for _ in range(max(frames // 4, 100)):  # untimed: pays the physics' compile
        next(stream)
    start = time.perf_counter()
    for _ in range(frames):
        next(stream)
    wall = time.perf_counter() - start
    collector.shutdown()
    return frames / wall


@contextlib.contextmanager
def timed_parts(times: dict[str, list[float]]):
    """Wall time of each part of a training step, appended to ``times`` per call: the
    compiled policy (``OneCallPolicy.forward``), the env's step (``MazeEnv._step``, the
    physics and its TensorDict), the store and update and the record of finished episodes
    (``TrainingRun``); ``"step"`` is the time between two records, a whole step. Patched on
    the classes for the ``with`` only: instrumentation for this script, not a hook the
    library offers."""
    from envs.maze_env import MazeEnv
    from mdac.agents.policy import OneCallPolicy
    from mdac.training.run import TrainingRun

    parts = {
        "policy": (OneCallPolicy, "forward"),
        "env step": (MazeEnv, "_step"),
        "store+update": (TrainingRun, "store_and_update"),
        "record": (TrainingRun, "record_episodes"),
    }
    originals = {name: getattr(cls, attr) for name, (cls, attr) in parts.items()}

    def timer(name, fn):
        def call(*args, **kwargs):
            start = time.perf_counter()
            out = fn(*args, **kwargs)
            times.setdefault(name, []).append(time.perf_counter() - start)
            if name == "record":
                times.setdefault("stamps", []).append(start)
            return out

        return call

    for name, (cls, attr) in parts.items():
        setattr(cls, attr, timer(name, originals[name]))
    try:
        yield
    finally:
        for name, (cls, attr) in parts.items():
            setattr(cls, attr, originals[name])
    stamps = times.pop("stamps", [])
    times["step"] = list(np.diff(stamps))


def step_parts(base: tuple[str, ...], frames: int) -> dict[str, float]:
    """The median of each part of a step (``timed_parts``), in microseconds, over the last
    three quarters of a run of ``frames`` env steps (the first quarter pays the compiles);
    ``"other"`` is the step less its parts: the Collector's own bookkeeping."""
    times: dict[str, list[float]] = {}
    with timed_parts(times):
        run(make_config(*base, f"train.frames={frames}"))
    medians = {k: 1e6 * float(np.median(v[len(v) // 4 :])) for k, v in times.items() if v}
    medians["other"] = medians["step"] - sum(v for k, v in medians.items() if k != "step")
    return medians


def update_arithmetic(method: str, seeds: int, speed: float | None) -> tuple[float, float]:
    """What one store-and-update of ``seeds`` stacked seeds of ``method`` on maze1 computes
    (eager, once every module's memory holds a batch): its FLOPs (``FlopCounterMode``), and
    how long its matrix products alone take on this machine, each replayed 200 times on
    random operands of its shapes. No step of that many seeds can be shorter than the
    second figure, however little else it does."""
    from torch.utils._python_dispatch import TorchDispatchMode
    from torch.utils.flop_counter import FlopCounterMode

    from mdac.agents.stacked import StackedAgent

    products = (torch.ops.aten.bmm.default, torch.ops.aten.mm.default)
    shapes: list[tuple] = []

    class Products(TorchDispatchMode):
        def __torch_dispatch__(self, func, types, args=(), kwargs=None):
            if func in products:
                shapes.append((func, tuple(tuple(a.shape) for a in args[:2])))
            return func(*args, **(kwargs or {}))

    counted, store_and_update, calls = {}, StackedAgent.store_and_update, [0]

    def counting(self, steps, updates=1):  # instrumentation for this script only
        calls[0] += 1
        if calls[0] != 300 or not bool((self.memory.size >= self.config.batch_size).all()):
            return store_and_update(self, steps, updates)
        with FlopCounterMode(display=False) as flops, Products():
            out = store_and_update(self, steps, updates)
        counted["flops"] = flops.get_total_flops()
        return out

    StackedAgent.store_and_update = counting
    try:
        eager = ("train.stacked=true", *EAGER, f"seeds={seeds}", "train.frames=301")
        run(make_config(*one_robot("maze1", method, speed), *TIMED, *eager))
    finally:
        StackedAgent.store_and_update = store_and_update
    if "flops" not in counted:
        raise RuntimeError(f"{method}, {seeds} seeds: a memory held no batch at step 300")
    seconds = 0.0
    for func, (a, b) in shapes:
        x, y = torch.randn(a), torch.randn(b)
        for _ in range(20):
            func(x, y)
        start = time.perf_counter()
        for _ in range(200):
            func(x, y)
        seconds += (time.perf_counter() - start) / 200
    return counted["flops"], seconds


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--mazes", nargs="+", default=["maze1", "maze3"])
    parser.add_argument("--methods", nargs="+", default=["ddpg", "double_ddpg", "mdac"])
    parser.add_argument("--paths", nargs="+", default=list(PATHS), choices=list(PATHS))
    parser.add_argument(
        "--seeds",
        nargs="*",
        type=int,
        default=[4, 16, 64],
        help="seed-batched runs at these S (maze1, fast path)",
    )
    parser.add_argument(
        "--batched-methods",
        nargs="+",
        default=["mdac"],
        help="the methods of the seed-batched runs",
    )
    parser.add_argument("--frames", type=int, default=3000, help="timed env steps per figure")
    parser.add_argument(
        "--warmup", type=int, default=1000, help="env steps of the shorter run (and the compile)"
    )
    parser.add_argument("--threads", type=int, default=None, help="torch.set_num_threads")
    parser.add_argument(
        "--speed", type=float, default=None, help="v0 of every run and the peer (the maze's)"
    )
    parser.add_argument("--no-peer", action="store_true", help="skip Stable-Baselines3 DDPG")
    parser.add_argument(
        "--busy",
        action="store_true",
        help="a second process keeps one core busy all along (a shared machine)",
    )
    parser.add_argument("--skip-full", action="store_true", help="skip the full maze1 runs")
    parser.add_argument(
        "--floor",
        action="store_true",
        help="also the Collector and env alone (constant action, no learning) per method",
    )
    parser.add_argument(
        "--parts",
        action="store_true",
        help="also where a step goes: the median time of each part (default path)",
    )
    parser.add_argument(
        "--arithmetic",
        action="store_true",
        help="also each seed-batched update's FLOPs and its matrix products' own time",
    )
    args = parser.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    if args.busy:  # a plain Python loop: one core's worth of load, ended with this process
        spin = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        atexit.register(spin.kill)

    load = ", a second process busy" if args.busy else ""
    print(
        f"# {platform.machine()}, {torch.get_num_threads()} threads, torch {torch.__version__}"
        f"{load}"
    )
    print(f"{'maze':6} {'method':12} {'path':15} {'frames/s':>9}  ratio")
    single = {}
    for maze in args.mazes:
        peer = None if args.no_peer else sb3_ddpg_fps(maze, args.frames, args.warmup, args.speed)
        if peer:
            print(f"{maze:6} {'sb3 DDPG':12} {'(peer)':15} {peer:9.1f}", flush=True)
        for method in args.methods:
            robot = one_robot(maze, method, args.speed)
            for path in args.paths:
                base = (*robot, *TIMED, *PATHS[path])
                single[maze, method, path] = f = fps(base, args.frames, args.warmup)
                ratio = f"{f / peer:.2f}x sb3" if peer else ""
                print(f"{maze:6} {method:12} {path:15} {f:9.1f}  {ratio}", flush=True)
            if args.parts:
                parts = step_parts((*robot, *TIMED, *PATHS[FAST]), args.frames)
                shown = ", ".join(f"{k} {v:.0f}" for k, v in parts.items())
                print(f"{maze:6} {method:12} {'us per step':15} {shown}", flush=True)
            if args.floor:
                f = collector_floor_fps(maze, method, args.frames, args.speed)
                ratio = f"{f / peer:.2f}x sb3" if peer else ""
                print(f"{maze:6} {method:12} {'collector only':15} {f:9.1f}  {ratio}", flush=True)

    for method in args.batched_methods:
        for seeds in args.seeds:
            base = (f"method={method}", f"seeds={seeds}", *TIMED, *PATHS[FAST])
            short = max(args.warmup // 4, 100)  # per seed: frames count per seed
            f = fps(base, short + max(args.frames // seeds * 4, 500), short, seeds)
            one = single.get(("maze1", method, FAST))
            ratio = f"{f / one:.2f}x single-seed {method}" if one else ""
            print(f"{'maze1':6} {method:12} {f'S={seeds} seeds':15} {f:9.1f}  {ratio}", flush=True)
            if args.arithmetic:
                flops, seconds = update_arithmetic(method, seeds, args.speed)
                print(
                    f"{'maze1':6} {method:12} {f'S={seeds} update':15} {flops / 1e6:.1f} MFLOP, "
                    f"its products alone {1e6 * seconds:.0f} us "
                    f"({flops / seconds / 1e9:.1f} GFLOP/s): at most "
                    f"{seeds / seconds:.0f} frames/s",
                    flush=True,
                )

    if not args.skip_full:
        print("# full maze1 runs: 1000 episodes, the default config (eval every 10 episodes)")
        for method in args.methods:
            s = make_config(f"method={method}", "train.progress=false", *PATHS[FAST])
            start = time.perf_counter()
            summary = run(s)
            wall = time.perf_counter() - start
            print(
                f"maze1  {method:12} {'full run':15} {summary['frames_per_second']:9.1f}  "
                f"{wall:.0f} s wall clock, {summary['frames']} frames, first greedy success "
                f"at episode {summary['first_greedy_success']}",
                flush=True,
            )


if __name__ == "__main__":
    main()
