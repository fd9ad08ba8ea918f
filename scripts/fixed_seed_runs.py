"""Fixed-seed runs of every method on both update paths (and with each extension switch):
the digests of their ``episodes.csv`` and ``eval.csv``, to show a change leaves training
bitwise as it was.

    python scripts/fixed_seed_runs.py --out before.json --tree /path/to/old/checkout
    python scripts/fixed_seed_runs.py --out after.json --compare before.json

Each case is a real ``python train.py`` run (compilation off, so the figures do not depend
on the compiler's kernels; one thread) of the checkout given by ``--tree`` (default: this
one), run as a user runs it: the command line is the only interface both trees share.
``--compare`` exits 1 naming every case whose files differ.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from mdac.record.directory import EPISODES, EVALS

SHORT = (
    "train.episodes=12",
    "eval.interval=3",
    "checkpoint.interval=5",
    "threads=1",
    "train.compile_physics=false",
    "train.compile_update=false",
    "train.progress=false",
    "logger.backend=none",
)
# train.stacked under its earlier name, the one every tree reads (today's reads it too, with a
# warning): the runs of a checkout from before the rename stay comparable.
PATHS = {"stacked": "train.fused_update=true", "reference": "train.fused_update=false"}
SWITCHES = {
    "td3": ("worker=td3",),
    "per_module": ("reward=per_module",),
    "target": ("obs.target=true",),
    "noise_per_module": (
        "noise.per_module.manager.sigma_init=0.2",
        "noise.per_module.speed.sigma_end=0.1",
    ),
}


def cases() -> dict[str, tuple[str, ...]]:
    out = {}
    for path, flag in PATHS.items():
        for method in ("ddpg", "double_ddpg", "mdac"):
            out[f"{method}/{path}"] = (f"method={method}", flag)
        for name, switch in SWITCHES.items():
            out[f"mdac+{name}/{path}"] = ("method=mdac", flag, *switch)
    out["mdac/stacked/seeds=3"] = ("method=mdac", PATHS["stacked"], "seeds=3")
    out["double_ddpg/stacked/maze3"] = (
        "method=double_ddpg",
        "maze=maze3",
        PATHS["stacked"],
        "train.episodes=6",
    )
    return out


def digests(run_dir: Path) -> dict[str, str]:
    found = {}
    for name in (EPISODES, EVALS):
        for path in sorted(run_dir.rglob(name)):
            found[str(path.relative_to(run_dir))] = hashlib.sha256(path.read_bytes()).hexdigest()
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--tree",
        default=str(Path(__file__).resolve().parent.parent),
        help="the checkout whose train.py runs",
    )
    parser.add_argument("--out", required=True, help="JSON file of the digests")
    parser.add_argument("--compare", help="a digests JSON to compare with (exit 1 on a change)")
    parser.add_argument("--only", nargs="*", help="run only these cases")
    args = parser.parse_args(argv)
    tree = Path(args.tree).resolve()
    result = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, overrides in cases().items():
            if args.only and name not in args.only:
                continue
            run_dir = Path(tmp) / name.replace("/", "_").replace("=", "-")
            start = time.perf_counter()
            cmd = [
                sys.executable,
                str(tree / "train.py"),
                *SHORT,
                *overrides,
                f"hydra.run.dir={run_dir}",
            ]
            # PYTHONPATH first: the tree's own packages, also for what starts with the interpreter
            env = {**os.environ, "PYTHONPATH": str(tree)}
            done = subprocess.run(cmd, cwd=tree, capture_output=True, text=True, env=env)
            if done.returncode != 0:
                print(done.stderr[-3000:], file=sys.stderr)
                raise SystemExit(f"{name}: train.py failed ({done.returncode})")
            result[name] = digests(run_dir)
            print(
                f"{name}: {len(result[name])} files, {time.perf_counter() - start:.1f} s",
                flush=True,
            )
    Path(args.out).write_text(json.dumps(result, indent=2, sort_keys=True) + "\n")
    if not args.compare:
        return 0
    before = json.loads(Path(args.compare).read_text())
    changed = [n for n in result if before.get(n) != result[n]]
    missing = [n for n in before if n not in result and not args.only]
    for n in changed:
        print(f"DIFFERS: {n}")
    for n in missing:
        print(f"NOT RUN: {n}")
    print(f"{len(result) - len(changed)} of {len(result)} cases identical to {args.compare}")
    return 1 if changed or missing else 0


if __name__ == "__main__":
    raise SystemExit(main())
