"""The contract of an exported policy: the JSON beside the file that says what each input
and output number means and which world and code the weights came from (``mdac.export``'s
file format; docs/export.md). ``mdac.export.reading`` checks it where it is read.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import re
from pathlib import Path

import numpy as np
import torch

from envs.layout import layout_digest, layout_to_dict
from envs.physics import CLOCK_DIM, POSE_DIM, TARGET_DIM
from envs.registration import CORRIDOR_ID, GYM_IDS
from envs.robot import N_RAYS, RAY_FAN, RAY_RANGE, SPEED_RATE_MIN, SPEED_RATE_SPAN
from mdac.export.reading import CONTRACT_VERSION, INPUT_NAME, contract_path
from mdac.methods import ACTION_KEYS, GATE_KEY, GATES, get_method
from mdac.record.checkpoint import read_checkpoint
from mdac.record.directory import RunDirectory, checkpoint_of

log = logging.getLogger(__name__)

FORMATS = ("pt2", "onnx")


# -- the contract (the JSON) ------------------------------------------------------------


def observation_layout(
    width: int, pose_in_obs: bool, target_in_obs: bool, clock_in_obs: bool = False
) -> dict:
    """Which entries of the observation are which (``envs.physics.MazePhysics.observe``)."""
    parts = [
        {
            "name": "rays",
            "start": 0,
            "stop": N_RAYS,
            "meaning": f"{N_RAYS} ray readings: distance to the first wall / {RAY_RANGE:g} "
            f"(1 = nothing within range), rays at heading + linspace("
            f"{-np.degrees(RAY_FAN):g}, {np.degrees(RAY_FAN):g}, {N_RAYS}) degrees, "
            "from the robot's right to its left",
        }
    ]
    at = N_RAYS
    if pose_in_obs:
        parts.append(
            {
                "name": "pose",
                "start": at,
                "stop": at + POSE_DIM,
                "meaning": "x / world_size, y / world_size, theta / (2 pi), "
                f"v / ({SPEED_RATE_MIN + SPEED_RATE_SPAN:g} v0), each clipped to [0, 1]",
            }
        )
        at += POSE_DIM
    if target_in_obs:
        parts.append(
            {
                "name": "target",
                "start": at,
                "stop": at + TARGET_DIM,
                "meaning": "the target centre's bearing in the robot's frame as (cos + 1) / 2 "
                "and (sin + 1) / 2, and its distance / world_size clipped to [0, 1]",
            }
        )
        at += TARGET_DIM
    if clock_in_obs:
        parts.append(
            {
                "name": "clock",
                "start": at,
                "stop": at + CLOCK_DIM,
                "meaning": "the episode's elapsed steps / max_steps (0 at the start)",
            }
        )
        at += CLOCK_DIM
    if at != width:
        raise ValueError(f"observation layout adds up to {at} entries, the env gives {width}")
    return {
        "width": width,
        "dtype": "float32",
        "shape": ["B", width],
        "range": [0.0, 1.0],
        "parts": parts,
    }


def action_contract(method_name: str, v0: float) -> list[dict]:
    """Each output: its name, dtype, shape, range and meaning, in output order."""
    method = get_method(method_name)
    rate_max = SPEED_RATE_MIN + SPEED_RATE_SPAN
    outputs = [
        {
            "name": ACTION_KEYS["steer"],
            "dtype": "float32",
            "shape": ["B", 1],
            "range": [-1.0, 1.0],
            "meaning": "steering: heading change = steer x max_turn_deg this step",
        }
    ]
    if not method.speed_control:
        return outputs
    gate = GATES[method.gate]
    rule = {
        "always": "always True (double DDPG: the speed worker acts every step)",
        "manager": "manager > 0 (MDAC: the manager lets the speed worker act)",
    }
    outputs += [
        {
            "name": ACTION_KEYS["speed"],
            "dtype": "float32",
            "shape": ["B", 1],
            "range": [-1.0, 1.0],
            "meaning": f"speed command u: v = v0 x ({SPEED_RATE_MIN:g} + "
            f"{0.5 * SPEED_RATE_SPAN:g} (u + 1)), i.e. {SPEED_RATE_MIN:g} .. "
            f"{rate_max:g} x v0 (v0 = {v0:g}; u = 0.2 keeps v0); applies only "
            "where speed_on is True",
        },
        {
            "name": GATE_KEY,
            "dtype": "bool",
            "shape": ["B", 1],
            "range": [False, True],
            "meaning": "does the speed command apply this step? False: the speed is held. "
            f"Here: {rule.get(method.gate, f'the {gate.gates} gate of {gate.reads}')}",
        },
    ]
    return outputs


def gymnasium_contract(
    world_name: str,
    settings: dict,
    speed_control: bool,
    target_in_obs: bool,
    levels=None,
    clock_in_obs: bool = False,
) -> dict:
    """How to make the Gymnasium env of this world and feed it the outputs.

    The Gymnasium env applies a speed command on every step and has no ``speed_on``. Where
    the gate is closed, a driver sends the command that keeps the current speed, which it
    reads from ``info["speed"]``.
    """
    env_id = {maze: gym_id for gym_id, maze in GYM_IDS.items()}.get(world_name)
    overrides = {k: v for k, v in settings.items() if k != "v0"}
    if levels is not None:  # the run's training levels of its family (split="test": held out)
        env_id = CORRIDOR_ID
        overrides.update(levels=levels.count or "infinite", family=levels.family.to_dict())
    return {
        "id": env_id,  # None: not a shipped maze; pass the recorded world as ``maze``
        "kwargs": {
            "speed": settings["v0"],
            "speed_control": speed_control,
            "target_in_obs": target_in_obs,
            "clock_in_obs": clock_in_obs,
            **overrides,
        },
        "action": "[steer, u] with speed control, else [steer]; where speed_on is False, "
        "u = hold_command(info['speed'])"
        if speed_control
        else "[steer]",
        "hold_command": f"u = 2 (v / v0 - {SPEED_RATE_MIN:g}) / {SPEED_RATE_SPAN:g} - 1",
        "speed_rate_min": SPEED_RATE_MIN,
        "speed_rate_span": SPEED_RATE_SPAN,
    }


def weights_digest(policy: torch.nn.Module) -> str:
    """A short hash of the policy's weights: it tells one export's JSON from another's."""
    h = hashlib.sha256()
    for name, p in sorted(policy.state_dict().items()):
        h.update(name.encode())
        h.update(p.detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()[:16]


def build_contract(run_dir: Path, settings, env, counters, policy) -> dict:
    """The JSON beside the file: the input and outputs, the world and the run it came from."""
    method = get_method(settings.method)
    layout = env.layout  # of a level set: its first level (the settings are the set's)
    checkpoint = checkpoint_of(run_dir)  # as ``load_run`` finds it
    record = read_checkpoint(checkpoint, mmap=True)  # data only, as evaluate
    digest = layout_digest(layout) if env.levels is None else env.levels.record()["digest"]
    recorded = record.get("world", {}).get("digest")
    if recorded is not None and recorded != digest:
        raise RuntimeError(
            f"{run_dir}: the rebuilt world has digest {digest}, the run recorded {recorded}"
        )
    width = env.observation_spec["observation"].shape[-1]
    outputs = action_contract(method.name, layout.settings.v0)
    seeds = RunDirectory.of(checkpoint.parent, settings.seed_list).seed_dirs()
    seed = next((d.seed for d in seeds if d.path == run_dir), settings.seed)
    world_settings = dataclasses.asdict(layout.settings)
    return {
        "contract_version": CONTRACT_VERSION,
        "method": method.name,
        "modules": list(method.modules),
        "input_names": [INPUT_NAME],
        "output_names": [o["name"] for o in outputs],
        "observation": observation_layout(
            width, layout.settings.pose_in_obs, settings.obs.target, settings.obs.clock
        ),
        "outputs": outputs,
        "world": {
            "name": layout.name if env.levels is None else env.levels.name,
            "digest": digest,
            "settings": world_settings,
            "target_in_obs": settings.obs.target,
            "clock_in_obs": settings.obs.clock,
            # the exact world, to rebuild it anywhere: the layout, or the level set's family
            **(
                {"layout": layout_to_dict(layout)}
                if env.levels is None
                else {"levels": env.levels.record()}
            ),
        },
        "gymnasium": gymnasium_contract(
            layout.name if env.levels is None else env.levels.name,
            world_settings,
            method.speed_control,
            settings.obs.target,
            env.levels,
            settings.obs.clock,
        ),
        "run": {
            "run_dir": str(run_dir.resolve()),
            "seed": seed,
            "trained_episodes": counters.episodes,
            "worker": settings.worker.name,
            "reward": settings.reward.name,
            "code": record.get("code"),  # the commit the run trained from, and a dirty flag
            "world_digest": recorded,  # as the run recorded it (None: an early run)
        },
        "weights_digest": weights_digest(policy),
        "exported_with": {"torch": torch.__version__},
    }


# -- the graph --------------------------------------------------------------------------


def contract_json(contract: dict) -> str:
    """Indented JSON with each list of numbers on one line: the walls stay readable."""
    text = json.dumps(contract, indent=2)
    numbers = re.compile(r"\[\s*(-?[\d.eE+-]+(?:,\s*-?[\d.eE+-]+)*)\s*\]")
    return numbers.sub(lambda m: "[" + ", ".join(re.split(r",\s*", m.group(1))) + "]", text) + "\n"


def refuse_foreign_contract(out: Path, contract: dict) -> None:
    """The JSON is shared by ``x.pt2`` and ``x.onnx``. Refuse to overwrite it with another
    policy's contract (or with anything, where it cannot be read) while the other format's
    file still relies on it."""
    json_path = contract_path(out)
    if not json_path.exists():
        return
    try:
        old = json.loads(json_path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        old = None
    old = old if isinstance(old, dict) else {}
    siblings = [out.with_suffix(f".{f}") for f in FORMATS if out.with_suffix(f".{f}") != out]
    if old.get("weights_digest") != contract["weights_digest"] and any(
        s.exists() for s in siblings
    ):
        raise FileExistsError(
            f"{json_path} describes another policy, and {[str(s) for s in siblings if s.exists()]}"
            " still uses it: choose another --out"
        )
