"""Drive the project's Gymnasium maze from an exported policy file, without importing mdac.

    python scripts/drive_exported.py run/export/policy.pt2 --maze maze1 --episodes 5 --json
    python scripts/drive_exported.py run/export/policy.onnx --video gif

This script shows that ``python -m mdac.export`` produces something usable outside the
package. It uses only the file, the JSON beside it (same stem), gymnasium (the installed
project registers ``mdac/Maze{1,2,3}-v0`` and ``mdac/Corridor-v0`` when the interpreter
starts) and torch (``.pt2``) or onnxruntime and onnx (``.onnx``). Everything the script
needs to know about the policy is read from the JSON: the observation width, the output
names, and how to make the Gymnasium env and feed it the outputs. The JSON and the file are
checked by ``mdac/export/reading.py``, which this script loads by its path (it imports
nothing of mdac): a file that could run code when loaded is refused before any of it runs.

The Gymnasium env applies a speed command on every step and has no ``speed_on``. Where
the policy's gate is closed, this script sends the command that keeps the current speed
(the JSON's ``gymnasium.hold_command``, computed from ``info["speed"]``). That is what the
TorchRL env does with ``speed_on = False``, up to float32 rounding of the speed.

``--maze``: ``recorded`` (the default) is the exact world the run trained in, which the
JSON holds: its layout, or its level set (the family's parameters and seeds); the world
built from it must have the JSON's digest. The name of the world the run trained in gives
the same: the shipped maze with the run's settings, or the run's levels. Any other maze --
shipped, ``corridor`` (the family's levels) or a layout .yaml -- keeps its own rewards and
limits and takes the run's speed, pose observation and turn rate, because these decide what
the policy's inputs and outputs mean.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
from pathlib import Path

import gymnasium
import numpy as np

SHIPPED = {"maze1": "mdac/Maze1-v0", "maze2": "mdac/Maze2-v0", "maze3": "mdac/Maze3-v0"}
FAMILIES = {"corridor": "mdac/Corridor-v0"}  # generated levels: a family's training levels
# Settings that define what the policy's numbers mean: a maze it drives must share them.
MEANING = ("pose_in_obs", "max_turn_deg")
# The outputs this script turns into a Gymnasium action: without and with speed control.
ACTIONS = (["steer"], ["steer", "speed_cmd", "speed_on"])
# Keyword arguments of a level set's Gymnasium env that the JSON may give, beside the
# world's settings: nothing that compiles, renders or picks another env.
LEVEL_KWARGS = ("speed", "speed_control", "target_in_obs", "clock_in_obs", "levels", "family")


def _load_reading():
    """mdac/export/reading.py, by its path beside this script's folder: the checks of the
    JSON and the file, with nothing of mdac imported."""
    path = Path(__file__).resolve().parents[1] / "mdac" / "export" / "reading.py"
    spec = importlib.util.spec_from_file_location("mdac_export_reading", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


reading = _load_reading()
ObservationWidthError = reading.ObservationWidthError


def load_contract(path: str | Path) -> dict:
    """The checked JSON beside ``path``, with outputs this script can drive."""
    contract = reading.read_contract(path)
    names, speed_control = contract["output_names"], contract["gymnasium"]["kwargs"]
    if names not in ACTIONS or (names == ACTIONS[1]) != speed_control["speed_control"]:
        raise ValueError(
            f"{reading.contract_path(path)}: output_names {names} with speed_control "
            f"{speed_control['speed_control']}: this script drives {ACTIONS[0]} without "
            f"speed control and {ACTIONS[1]} with it"
        )
    return contract


def load_policy(path: str | Path, contract: dict):
    """The file as a function: ``(B, width)`` float32 array -> ``{output name: (B, 1)}``."""
    path, names = Path(path), contract["output_names"]
    if path.suffix not in (".pt2", ".onnx"):
        raise ValueError(f"{path}: expected a .pt2 or .onnx file")
    data = reading.read_bytes(path)
    if path.suffix == ".pt2":
        import torch

        module = reading.load_pt2(data, contract, str(path))

        def run(obs: np.ndarray) -> dict[str, np.ndarray]:
            reading.check_observation(obs.shape, contract)
            with torch.no_grad():
                out = module(observation=torch.from_numpy(obs))
            out = out if isinstance(out, tuple) else (out,)  # one output: a bare tensor
            return {n: o.numpy() for n, o in zip(names, out, strict=True)}

    else:
        session = reading.load_onnx(data, contract, str(path))

        def run(obs: np.ndarray) -> dict[str, np.ndarray]:
            reading.check_observation(obs.shape, contract)
            return dict(zip(names, session.run(names, {"observation": obs}), strict=True))

    return run


def make_env(contract: dict, maze: str = "recorded", render: bool = False):
    """The Gymnasium env the policy drives (see the module's note on ``--maze``)."""
    gym, world = contract["gymnasium"], contract["world"]
    speed_io = {
        "speed_control": gym["kwargs"]["speed_control"],
        "target_in_obs": gym["kwargs"]["target_in_obs"],
        "clock_in_obs": gym["kwargs"].get("clock_in_obs", False),  # absent before the clock
    }
    extra = {"render_mode": "rgb_array"} if render else {}
    if maze in ("recorded", world["name"]) and "levels" in world:
        allowed = {*LEVEL_KWARGS, *world["settings"]}
        unknown = sorted(set(gym["kwargs"]) - allowed)
        if unknown:
            raise ValueError(f"gymnasium.kwargs: {unknown} are not a level set's arguments")
        family = FAMILIES.get(world["levels"].get("name"))
        if family is None:
            raise ValueError(f"world.levels.name: not a family this script knows ({FAMILIES})")
        env = gymnasium.make(family, **gym["kwargs"], **extra)
        _check_digest(env.unwrapped.levels.record()["digest"], world)
    elif maze == "recorded":
        from envs.layout import layout_digest, parse_layout  # the world's own reader

        # The layout is given to the env as it is: no file is written, so world.name is
        # never a path.
        layout = parse_layout(world["layout"], source="the JSON's world.layout")
        env = gymnasium.make(SHIPPED["maze1"], maze=layout, **speed_io, **extra)
        _check_digest(layout_digest(env.unwrapped.layout), world)
    elif maze == world["name"] and maze in SHIPPED:
        env = gymnasium.make(SHIPPED[maze], **gym["kwargs"], **extra)
    else:
        meaning = {k: world["settings"][k] for k in MEANING}
        where = {"maze": maze} if maze not in SHIPPED and maze not in FAMILIES else {}
        env_id = SHIPPED.get(maze, FAMILIES.get(maze, SHIPPED["maze1"]))
        speed = world["settings"]["v0"]
        env = gymnasium.make(env_id, **where, speed=speed, **speed_io, **meaning, **extra)
    width = env.observation_space.shape[0]
    if width != contract["observation"]["width"]:
        raise ObservationWidthError(
            f"the env observes width {width}, the policy expects "
            f"{contract['observation']['width']} (the JSON's observation layout)"
        )
    return env


def _check_digest(digest: str, world: dict) -> None:
    """The world built from the JSON must be the one it names: a layout or a level set
    edited after the export (or by hand) is refused, not driven as if it were the run's."""
    if digest != world["digest"]:
        raise ValueError(
            f"the world built from the JSON has digest {digest}, its world.digest says "
            f"{world['digest']}: the recorded world was changed after the export"
        )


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
        help="recorded (default: the run's own world), maze1/2/3, corridor or a .yaml",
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
        env = make_env(contract, args.maze, render=bool(args.video))
    except (FileNotFoundError, ValueError, TypeError, ImportError) as err:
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
