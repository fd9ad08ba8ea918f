"""Evaluate a trained run: greedy success rate and steps, and the paper's pictures.

    python -m mdac.evaluate outputs/maze1/mdac/v0_default/seed0 --episodes 5 --video gif

The architecture and the world come from the run's own checkpoint (its saved settings),
not from today's defaults, so an old run evaluates as it was trained. Writes into
``<run>/eval/``: ``route.png`` (the greedy route drawn on the maze), ``speed.png`` (speed per
step), optionally ``episode.gif`` / ``episode.mp4``, and ``report.json``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
from pathlib import Path

import numpy as np

from envs.layout import layout_digest
from mdac.agents import make_agent
from mdac.compat import stored_config
from mdac.methods import get_method
from mdac.training.builders import make_env, seed_dirs
from mdac.training.checkpoint import CHECKPOINT, read_checkpoint
from mdac.training.greedy import evaluate
from mdac.training.provenance import world_from_record

log = logging.getLogger(__name__)


def load_run(run_dir: str | Path, device: str | None = None):
    """(settings, greedy policy, env, counters) of one seed of a run, from its checkpoint.

    ``run_dir`` is a run directory, or one seed's directory ``<run>/seed<k>`` of a
    seed-batched run (its checkpoint is in ``<run>``).
    """
    run_dir = Path(run_dir)
    path = run_dir / CHECKPOINT
    if not path.exists() and (run_dir.parent / CHECKPOINT).exists():
        path = run_dir.parent / CHECKPOINT
    if not path.exists():
        raise FileNotFoundError(f"no {CHECKPOINT} in {run_dir}: is it a training run directory?")
    state = read_checkpoint(path)  # data only; copied to the device below
    settings = stored_config(state["settings"])
    settings.device = device or settings.device
    settings.train.compile_physics = settings.train.compile_update = False
    dirs = seed_dirs(settings, path.parent)
    if run_dir not in dirs:
        seeds = ", ".join(str(d) for d in dirs)
        raise ValueError(f"{run_dir} holds {settings.seeds} seeds: evaluate one of {seeds}")
    i = dirs.index(run_dir)
    agent = make_agent(settings, state["obs_dim"])
    agent.load_state_dict(state["agent"])
    # The world the run trained in, as it stored it (not what the layout file says today).
    layout = world_from_record(state["world"]) if "world" in state else None
    env = make_env(dataclasses.replace(settings, seeds=1), batch=1, layout=layout)
    return settings, agent.single_policy(i), env, state["counters"]["seeds"][i]


def plot_speed(speeds: np.ndarray, v0: float, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3), dpi=120)
    ax.plot(np.arange(1, len(speeds) + 1), speeds, lw=1.5)
    ax.axhline(v0, color="grey", lw=0.8, ls="--", label=f"v0 = {v0:g}")
    ax.set(xlabel="step", ylabel="speed", title=title)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def episode_frames(episode: dict, layout, size: int = 400) -> list[np.ndarray]:
    """Frames of one evaluated episode (``evaluate``'s record), with the route so far."""
    from envs.rendering import render_frame

    poses, readings = episode["poses"], episode["readings"]
    return [
        render_frame(layout, poses[t], readings[t], size=size, route=poses[: t + 1, :2])
        for t in range(len(poses))
    ]


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", help="a training run directory (holds checkpoint.pt)")
    parser.add_argument("--episodes", type=int, default=1, help="greedy episodes to run")
    parser.add_argument("--video", choices=["gif", "mp4"], help="also save an episode video")
    parser.add_argument("--device", default=None, help="override the run's device")
    parser.add_argument("--out", default=None, help="output folder (default <run>/eval)")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")

    if not Path(args.run_dir).is_dir():
        parser.error(f"{args.run_dir} is not a directory")
    try:
        settings, policy, env, counters = load_run(args.run_dir, args.device)
    except (FileNotFoundError, ValueError) as err:
        parser.error(str(err))
    method = get_method(settings.method)
    out = Path(args.out) if args.out else Path(args.run_dir) / "eval"
    out.mkdir(parents=True, exist_ok=True)
    result = evaluate(policy, env, args.episodes)
    first = result["episodes"][0]
    title = f"{method.name} on {settings.maze.name}, v0 = {env.layout.settings.v0:g}"

    from PIL import Image

    from envs.rendering import render_frame

    poses = first["poses"]
    route_img = render_frame(env.layout, poses[-1], None, size=500, route=poses[:, :2])
    Image.fromarray(route_img).save(out / "route.png")
    plot_speed(first["speeds"], env.layout.settings.v0, out / "speed.png", title)
    if args.video:
        from envs.rendering import save_episode

        save_episode(episode_frames(first, env.layout), out / f"episode.{args.video}")
    report = {
        "run_dir": str(args.run_dir),
        "trained_episodes": counters["episodes"],
        "settings": dataclasses.asdict(settings),
        "world": {
            "name": env.layout.name,
            "digest": layout_digest(env.layout),
            "settings": dataclasses.asdict(env.layout.settings),
        },
        "success_rate": result["success_rate"],
        "mean_steps": result["mean_steps"],
        "mean_return": result["mean_return"],
        "mean_speed": result["mean_speed"],
    }
    (out / "report.json").write_text(json.dumps(report, indent=2, default=str))
    print(
        f"{title}: greedy success rate {result['success_rate']:.2f} over {args.episodes} "
        f"episode(s), mean steps {result['mean_steps']:.1f}, mean speed "
        f"{result['mean_speed']:.1f}; pictures in {out}"
    )
    return report


if __name__ == "__main__":
    main()
