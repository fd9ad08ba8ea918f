"""Drive the project's Gymnasium maze from an exported policy file, without importing mdac.

    python scripts/drive_exported.py run/export/policy.pt2 --maze maze1 --episodes 5 --json
    python scripts/drive_exported.py run/export/policy.onnx --video gif

This script shows that ``python -m mdac.export`` produces something usable outside the
package. It uses only the file, the JSON beside it (same stem), gymnasium (the installed
project registers ``mdac/Maze{1,2,3}-v0`` when the interpreter starts) and torch
(``.pt2``) or onnxruntime (``.onnx``). Everything the script needs to know about the
policy is read from the JSON: the observation width, the output names, and how to make
the Gymnasium env and feed it the outputs.

The Gymnasium env applies a speed command on every step and has no ``speed_on``. Where
the policy's gate is closed, this script sends the command that keeps the current speed
(the JSON's ``gymnasium.hold_command``, computed from ``info["speed"]``). That is what the
TorchRL env does with ``speed_on = False``, up to float32 rounding of the speed.

``--maze``: ``recorded`` (the default) is the exact world the run trained in, which the
JSON holds. The name of the maze the run trained in gives the shipped maze with the run's
settings. Any other maze, shipped or a layout .yaml, keeps its own rewards and limits and
takes the run's speed, pose observation and turn rate, because these decide what the
policy's inputs and outputs mean.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import gymnasium
import numpy as np

SHIPPED = {"maze1": "mdac/Maze1-v0", "maze2": "mdac/Maze2-v0", "maze3": "mdac/Maze3-v0"}
# Settings that define what the policy's numbers mean: a maze it drives must share them.
MEANING = ("pose_in_obs", "max_turn_deg")


class ObservationWidthError(ValueError):
    """An observation whose width is not the one the exported policy was traced with."""


def load_contract(path: str | Path) -> dict:
    json_path = Path(path).with_suffix(".json")
    if not json_path.exists():
        raise FileNotFoundError(
            f"no {json_path.name} beside {path}: export with "
            "python -m mdac.export, which writes both"
        )
    return json.loads(json_path.read_text())


def check_width(obs: np.ndarray, contract: dict) -> None:
    width = contract["observation"]["width"]
    if obs.ndim != 2 or obs.shape[1] != width:
        got = f"width {obs.shape[-1]}" if obs.ndim == 2 else f"shape {obs.shape}"
        raise ObservationWidthError(
            f"observation has {got}, the policy expects {width} (the JSON's observation layout)"
        )


def load_policy(path: str | Path, contract: dict):
    """The file as a function: ``(B, width)`` float32 array -> ``{output name: (B, 1)}``."""
    path, names = Path(path), contract["output_names"]
    if path.suffix == ".pt2":
        import torch

        module = torch.export.load(str(path)).module()

        def run(obs: np.ndarray) -> dict[str, np.ndarray]:
            check_width(obs, contract)
            with torch.no_grad():
                out = module(observation=torch.from_numpy(obs))
            out = out if isinstance(out, tuple) else (out,)  # one output: a bare tensor
            return {n: o.numpy() for n, o in zip(names, out, strict=True)}

    elif path.suffix == ".onnx":
        import onnxruntime

        session = onnxruntime.InferenceSession(str(path), providers=["CPUExecutionProvider"])

        def run(obs: np.ndarray) -> dict[str, np.ndarray]:
            check_width(obs, contract)
            return dict(zip(names, session.run(names, {"observation": obs}), strict=True))

    else:
        raise ValueError(f"{path}: expected a .pt2 or .onnx file")
    return run


def make_env(contract: dict, maze: str = "recorded", render: bool = False, tmp: Path | None = None):
    """The Gymnasium env the policy drives (see the module's note on ``--maze``)."""
    gym, world = contract["gymnasium"], contract["world"]
    speed_io = {
        "speed_control": gym["kwargs"]["speed_control"],
        "target_in_obs": gym["kwargs"]["target_in_obs"],
    }
    extra = {"render_mode": "rgb_array"} if render else {}
    if maze == "recorded":
        # JSON is YAML: the recorded world is a layout file as it is, settings included.
        layout = Path(tmp or tempfile.mkdtemp()) / f"{world['name']}_recorded.yaml"
        layout.write_text(json.dumps(world["layout"]))
        env = gymnasium.make(SHIPPED["maze1"], maze=str(layout), **speed_io, **extra)
    elif maze == world["name"] and maze in SHIPPED:
        env = gymnasium.make(SHIPPED[maze], **gym["kwargs"], **extra)
    else:
        meaning = {k: world["settings"][k] for k in MEANING}
        where = {"maze": maze} if maze not in SHIPPED else {}
        speed = world["settings"]["v0"]
        env = gymnasium.make(
            SHIPPED.get(maze, SHIPPED["maze1"]),
            **where,
            speed=speed,
            **speed_io,
            **meaning,
            **extra,
        )
    width = env.observation_space.shape[0]
    if width != contract["observation"]["width"]:
        raise ObservationWidthError(
            f"the env observes width {width}, the policy expects "
            f"{contract['observation']['width']} (the JSON's observation layout)"
        )
    return env


def gym_action(out: dict[str, np.ndarray], speed: float, contract: dict) -> np.ndarray:
    """One robot's outputs as the Gymnasium action: ``[steer]`` or ``[steer, u]``. Where
    ``speed_on`` is False, ``u`` is the command that keeps the current speed."""
    steer = float(out["steer"][0, 0])
    if "speed_cmd" not in out:
        return np.array([steer], dtype=np.float32)
    g = contract["gymnasium"]
    if bool(out["speed_on"][0, 0]):
        u = float(out["speed_cmd"][0, 0])
    else:
        v0 = contract["world"]["settings"]["v0"]
        u = 2 * (speed / v0 - g["speed_rate_min"]) / g["speed_rate_span"] - 1
    return np.array([steer, u], dtype=np.float32)


def drive(policy, env, contract: dict, episodes: int = 1, render: bool = False) -> list[dict]:
    """Episodes of the policy in the Gymnasium env: success, steps, return, mean speed, the
    poses (T + 1, 3: x, y, theta), the speeds after each step (T,), the gate of each step
    (empty without speed control) and, if asked, the frames."""
    results = []
    for _ in range(episodes):
        obs, info = env.reset()
        poses, speeds, gate, total = [(info["x"], info["y"], info["theta"])], [], [], 0.0
        frames = [env.render()] if render else []
        done = False
        while not done:
            out = policy(obs[None].astype(np.float32))
            if "speed_on" in out:
                gate.append(bool(out["speed_on"][0, 0]))
            obs, reward, terminated, truncated, info = env.step(
                gym_action(out, info["speed"], contract)
            )
            total += reward
            poses.append((info["x"], info["y"], info["theta"]))
            speeds.append(info["speed"])
            if render:
                frames.append(env.render())
            done = terminated or truncated
        results.append(
            {
                "success": bool(info["success"]),
                "steps": len(speeds),
                "return": total,
                "mean_speed": float(np.mean(speeds)),
                "poses": np.array(poses),
                "speeds": np.array(speeds),
                "speed_on": gate,
                "frames": frames,
            }
        )
    return results


def save_gif(frames: list[np.ndarray], path: Path, fps: int = 10) -> Path:
    import imageio.v2 as imageio

    imageio.mimsave(path, frames, duration=1000 / fps, loop=0)
    return path


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file", help="an exported .pt2 or .onnx file (its .json beside it)")
    parser.add_argument(
        "--maze",
        default="recorded",
        help="recorded (default: the run's own world), maze1/2/3 or a .yaml",
    )
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--video", choices=["gif"], help="save the first episode as a GIF")
    parser.add_argument(
        "--video-out",
        default=None,
        help="where the GIF goes (default <file stem>_episode.gif beside it)",
    )
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")
    if not Path(args.file).is_file():
        parser.error(f"{args.file} is not a file")
    try:
        contract = load_contract(args.file)
        policy = load_policy(args.file, contract)
        with tempfile.TemporaryDirectory() as tmp:
            env = make_env(contract, args.maze, render=bool(args.video), tmp=Path(tmp))
    except (FileNotFoundError, ValueError, ImportError) as err:
        parser.error(str(err))
    episodes = drive(policy, env, contract, args.episodes, render=bool(args.video))
    env.close()
    result = {
        "file": str(args.file),
        "method": contract["method"],
        "maze": args.maze if args.maze != "recorded" else f"{contract['world']['name']} (recorded)",
        "episodes": args.episodes,
        "success_rate": float(np.mean([e["success"] for e in episodes])),
        "mean_steps": float(np.mean([e["steps"] for e in episodes])),
        "mean_speed": float(np.mean([e["mean_speed"] for e in episodes])),
        "mean_return": float(np.mean([e["return"] for e in episodes])),
    }
    if args.video:
        out = Path(
            args.video_out or Path(args.file).with_name(f"{Path(args.file).stem}_episode.gif")
        )
        result["video"] = str(save_gif(episodes[0]["frames"], out))
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(
            f"{result['method']} from {args.file} on {result['maze']}: success rate "
            f"{result['success_rate']:.2f} over {args.episodes} episode(s), mean steps "
            f"{result['mean_steps']:.1f}, mean speed {result['mean_speed']:.1f}"
            + (f"; video {result['video']}" if args.video else "")
        )
    return result


if __name__ == "__main__":
    main()
