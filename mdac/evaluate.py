"""Evaluate a trained run: greedy success rate and steps, and the paper's pictures.

    python -m mdac.evaluate outputs/maze1/mdac/v0_default/seed0 --episodes 5 --video gif
    python -m mdac.evaluate RUN --levels train test --episodes 100   # generated levels
    python -m mdac.evaluate RUN --maze maze2                         # zero-shot elsewhere

``--levels``: one greedy episode on each of ``--episodes`` levels of the corridor family,
the run's training levels (``train``: seeds 0, 1, ...) and/or held-out ones (``test``:
seeds from 1,000,000), with success, steps and speed per set and the train - test gap; a
run trained on a paper maze is evaluated on the family's levels at its own speed. ``--maze``
evaluates in another maze (a name or a layout file) at the run's speed and turn rate. The
observation must have the width the policy was trained on.

The architecture and the world come from the run's own checkpoint (its saved settings),
not from today's defaults, so an old run evaluates as it was trained. Writes into
``<run>/eval/``: ``route.png`` (the greedy route drawn on the maze), ``speed.png`` (speed per
step), optionally ``episode.gif`` / ``episode.mp4``, and ``report.json``.

The policy and its episodes come from ``mdac.analysis.rollouts``; this module is the
command: its options, its pictures and its report.json.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from envs.layout import layout_digest
from mdac.analysis.formatting import strict_json
from mdac.methods import get_method
from mdac.record.directory import evaluation_dir


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_route(picture: np.ndarray, extent, path: Path, title: str) -> None:
    """route.png: the rendered route (``envs.rendering.render_frame``) on the world's x and y
    axes, titled with the run, the world and the episode's outcome."""
    plt = _pyplot()
    height, width = picture.shape[:2]
    fig, ax = plt.subplots(figsize=(6, 6 * height / width + 0.6), dpi=120)
    ax.imshow(picture, extent=extent)
    ax.set(xlabel="x", ylabel="y", title=title)
    ax.title.set_fontsize(9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_speed(speeds: np.ndarray, v0: float, path: Path, title: str) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3), dpi=120)
    ax.plot(np.arange(1, len(speeds) + 1), speeds, lw=1.5)
    ax.axhline(v0, color="grey", lw=0.8, ls="--", label=f"v0 = {v0:g}")
    ax.set(xlabel="step", ylabel="speed", title=title)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def episode_frames(episode: dict, layout, size: int = 400) -> list[np.ndarray]:
    """Frames of one evaluated episode (``greedy_summary``'s record), with the route so far."""
    from envs.rendering import render_frame

    poses, readings = episode["poses"], episode["readings"]
    return [
        render_frame(layout, poses[t], readings[t], size=size, route=poses[: t + 1, :2])
        for t in range(len(poses))
    ]


def _figures(result: dict) -> dict:
    keys = ("success_rate", "mean_steps", "mean_return", "mean_speed")
    return {k: result[k] for k in keys}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(
        prog="python -m mdac.evaluate", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("run_dir", help="a training run directory (holds checkpoint.pt)")
    parser.add_argument(
        "--episodes",
        type=int,
        default=None,
        help="greedy episodes to run (default 1; with --levels: levels per set, default 100)",
    )
    parser.add_argument(
        "--levels",
        nargs="+",
        choices=["train", "test"],
        default=None,
        help="evaluate on generated levels: the training and/or test set",
    )
    parser.add_argument(
        "--maze",
        default=None,
        help="evaluate in this maze (name or layout file) instead of the run's",
    )
    parser.add_argument("--video", choices=["gif", "mp4"], help="also save an episode video")
    parser.add_argument("--device", default=None, help="override the run's device")
    parser.add_argument(
        "--out",
        default=None,
        help="output folder (default <run>/eval, or <run>/eval/<world> for --maze and --levels)",
    )
    args = parser.parse_args(argv)
    episodes = args.episodes if args.episodes is not None else (100 if args.levels else 1)
    if episodes < 1:
        parser.error(f"--episodes must be >= 1, got {episodes}")
    if args.levels and args.maze:
        parser.error("--levels and --maze: one evaluation world at a time")

    if not Path(args.run_dir).is_dir():
        parser.error(f"{args.run_dir} is not a directory")
    # torch and the policies: after the command line is read (--help, a usage error at once)
    from mdac.analysis.rollouts import evaluate_levels, load_run, zero_shot_env
    from mdac.training.greedy import greedy_summary

    try:
        settings, policy, env, counters = load_run(args.run_dir, args.device)
        world = env.levels if env.levels is not None else env.layout
        if args.maze:
            env = zero_shot_env(settings, env, args.maze)
        sets = {
            split: evaluate_levels(settings, policy, world, split, episodes)
            for split in args.levels or ()
        }
    except (FileNotFoundError, ValueError) as err:
        parser.error(str(err))
    method = get_method(settings.method)
    other = args.maze or ("levels-" + "-".join(args.levels) if args.levels else None)
    out = Path(args.out) if args.out else evaluation_dir(args.run_dir, other)
    out.mkdir(parents=True, exist_ok=True)
    report = {
        "run_dir": str(args.run_dir),
        "trained_episodes": counters.episodes,
        "settings": dataclasses.asdict(settings),
    }
    if sets:  # generated levels: the figures per set, the gap, a route per set
        for split, result in sets.items():
            level_env = result.pop("env")
            first = result["episodes"][0]
            _pictures(
                first,
                level_env.robot_layout(0),
                out,
                f"{split}_",
                method.name,
                f"{split} level {first['level']}",
                level_env.layout.settings.v0,
                args.video,
            )
            report[split] = {
                **_figures(result),
                "levels": result["levels"],
                "per_level": [
                    {k: e[k] for k in ("level", "success", "steps", "mean_speed")}
                    for e in result["episodes"]
                ],
            }
        if len(sets) == 2:
            report["gap"] = {
                k: report["train"][k] - report["test"][k]
                for k in ("success_rate", "mean_steps", "mean_speed")
            }
        summary = "; ".join(
            f"{split} levels {r['levels'][0]}..{r['levels'][1] - 1}: greedy "
            f"success {r['success_rate']:.2f}"
            for split, r in ((s, report[s]) for s in sets)
        )
        world_name = "corridor"
    else:
        result = greedy_summary(policy, env, episodes)
        first = result["episodes"][0]
        _pictures(
            first,
            env.layout,
            out,
            "",
            method.name,
            env.layout.name,
            env.layout.settings.v0,
            args.video,
        )
        report.update(
            {
                "world": {
                    "name": env.layout.name,
                    "digest": layout_digest(env.layout),
                    "settings": dataclasses.asdict(env.layout.settings),
                },
                **_figures(result),
            }
        )
        summary = (
            f"greedy success rate {result['success_rate']:.2f} over {episodes} "
            f"episode(s), mean steps {result['mean_steps']:.1f}, mean speed "
            f"{result['mean_speed']:.1f}"
        )
        world_name = env.layout.name
    (out / "report.json").write_text(strict_json(report))
    print(
        f"{method.name} (trained on {settings.maze.name}) on {world_name}: {summary}; "
        f"pictures and report.json in {out}"
    )
    return report


def _pictures(
    episode: dict,
    layout,
    out: Path,
    prefix: str,
    method: str,
    where: str,
    v0: float,
    video: str | None = None,
) -> None:
    """route.png (the greedy route on the maze), speed.png, and optionally a video."""
    from envs.rendering import frame_extent, render_frame

    title = f"{method} on {where}, v0 = {v0:g}"
    poses = episode["poses"]
    route_img = render_frame(layout, poses[-1], None, size=500, route=poses[:, :2])
    steps = episode["steps"]
    outcome = (
        f"reached the target in {steps} steps"
        if episode["success"]
        else f"ended after {steps} steps, short of the target"
    )
    plot_route(
        route_img,
        frame_extent(layout),
        out / f"{prefix}route.png",
        f"{title}: greedy route, {outcome}",
    )
    plot_speed(episode["speeds"], v0, out / f"{prefix}speed.png", title)
    if video:
        from envs.rendering import save_episode

        save_episode(episode_frames(episode, layout), out / f"{prefix}episode.{video}")


if __name__ == "__main__":
    main()
