"""Where a training step goes, this checkout against another, measured side by side.

    python scripts/bench_pair.py --base /path/to/other/checkout --methods mdac ddpg

This VM's speed moves by 1.5-3x within minutes, so two figures taken one after the other
compare the machine's phases as much as the code. Here both checkouts train at once, each
in a process of its own pinned to one of two cores (one torch thread each), and they swap
cores every repetition: both see the same phase of the machine, and a faster core favours
neither. Each process prints ``bench_train.step_parts`` (the median microseconds of each
part of a step, over the last three quarters of ``--frames`` steps); the script prints every
repetition and, per part, the median over repetitions and their ratio (this / base).

Linux only (``os.sched_setaffinity``); needs two cores free. The other checkout is usually a
git worktree of the commit to compare with (``git worktree add --detach ../base <commit>``).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parents[1]

# Run inside each checkout: its own scripts/bench_train.py and its own packages.
# Both wait at their first step (after every compile) until the other is there too, so that
# neither's timed steps overlap the other's compiling (a compile slows the other core's
# steps up to 3x here).
CHILD = """
import json, os, sys, time
from pathlib import Path
os.sched_setaffinity(0, {{{cpu}}})
sys.path.insert(0, "scripts")
import bench_train as bt
from mdac.training.run import TrainingRun
record, waited = TrainingRun.record_episodes, []
def record_after_barrier(self, *args, **kwargs):
    if not waited:
        Path("{barrier}", "{name}").touch()
        deadline = time.monotonic() + 900
        while len(list(Path("{barrier}").iterdir())) < 2:
            if time.monotonic() > deadline:
                sys.exit("the other checkout never reached its first step (see its error)")
            time.sleep(0.005)
        waited.append(True)
    return record(self, *args, **kwargs)
TrainingRun.record_episodes = record_after_barrier
base = (*bt.one_robot("maze1", "{method}", {speed}), *bt.TIMED, *bt.PATHS[bt.FAST], "threads=1")
print("PARTS " + json.dumps(bt.step_parts(base, {frames})))
"""


def start(checkout: Path, name: str, barrier: str, cpu: int, method, speed, frames: int):
    code = CHILD.format(
        cpu=cpu, name=name, barrier=barrier, method=method, speed=speed, frames=frames
    )
    env = {**os.environ, "PYTHONPATH": str(checkout)}  # this checkout's mdac and envs first
    return subprocess.Popen(
        [sys.executable, "-c", code],
        cwd=checkout,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def parts_of(process: subprocess.Popen, checkout: Path) -> dict[str, float]:
    out, err = process.communicate()
    for line in out.splitlines():
        if line.startswith("PARTS "):
            return json.loads(line[len("PARTS ") :])
    raise RuntimeError(f"{checkout}: no figures (exit {process.returncode}):\n{err[-2000:]}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", type=Path, required=True, help="the checkout to compare with")
    parser.add_argument("--methods", nargs="+", default=["mdac", "ddpg"], help="methods to time")
    parser.add_argument("--speed", type=float, default=20.0, help="the robot's speed v0")
    parser.add_argument("--frames", type=int, default=4000, help="env steps a process")
    parser.add_argument("--reps", type=int, default=4, help="repetitions (cores swap each)")
    args = parser.parse_args()
    base = args.base.resolve()
    if not (base / "scripts" / "bench_train.py").is_file():
        parser.error(f"--base {base}: not a checkout of this project (no scripts/bench_train.py)")
    if len(os.sched_getaffinity(0)) < 2:
        parser.error("needs two cores: one for each checkout")
    cores = sorted(os.sched_getaffinity(0))[:2]
    checkouts = {"this": HERE, "base": base}
    for method in args.methods:
        runs: dict[str, list[dict[str, float]]] = {"this": [], "base": []}
        for rep in range(args.reps):
            pinned = dict(zip(checkouts, cores if rep % 2 == 0 else cores[::-1], strict=True))
            with tempfile.TemporaryDirectory() as barrier:
                procs = {
                    name: start(path, name, barrier, pinned[name], method, args.speed, args.frames)
                    for name, path in checkouts.items()
                }
                figures = {name: parts_of(proc, checkouts[name]) for name, proc in procs.items()}
            for name, parts in figures.items():
                runs[name].append(parts)
                shown = ", ".join(f"{k} {v:.0f}" for k, v in parts.items())
                print(f"{method:5s} rep {rep + 1} {name:4s} cpu {pinned[name]}: {shown}")
        print(f"{method}: median us per step over {args.reps} reps (this / base)")
        for part in runs["this"][0]:
            this = float(np.median([r[part] for r in runs["this"]]))
            other = float(np.median([r[part] for r in runs["base"]]))
            print(f"  {part:13s} {this:7.0f} {other:7.0f}  {this / other:.3f}")


if __name__ == "__main__":
    main()
