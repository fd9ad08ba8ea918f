"""Which constant speeds can pass a maze? A beam search over steering sequences, and bounds.

    python scripts/speed_limits.py maze1 --speeds 20 30 70
    python scripts/speed_limits.py path/to/my_maze.yaml --speeds 30 40 --json --save found/
    python scripts/speed_limits.py maze3 --speeds 40 --turn hairpin:40:80   # bound of a turn

For each speed the robot drives at that constant speed (no speed command) and only steers.
The search keeps up to ``--beam`` robot states, expands each with ``--actions`` steering
values per step, drops those that collide, and keeps the states closest to the target along
the free space (a geodesic distance field on a 1-unit grid), one per small cell of position
and heading so the beam stays diverse. A pass found is a real steering sequence (``--save``
writes it as ``<maze>_v<speed>.npy``), replayable in ``MazeEnv`` and the float64 reference;
no pass found within the beam is evidence, not proof, that none exists; a search cut short
by ``--budget`` says so (``"complete": false`` in the JSON).

Two bounds come with it (MAZES.md, "Facts to test against"):
- turning radius: at full steer the robot turns ``max_turn`` per step of length ``v * dt``,
  so its tightest circle has radius ``R = v * dt / max_turn``; a turn of the maze that only
  fits arcs of radius up to ``R_max`` caps the speed at ``R_max * max_turn / dt``;
- sensing limit: a policy that starts a right-angle turn only when the wall ahead comes
  within the ray range (50) has 50 - 10 (the robot's radius) = 40 of room, so it needs
  ``R <= 40``, i.e. ``v <= 40 * max_turn / dt = 400 * max_turn`` (radians).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from envs.layout import MazeLayout, geodesic_field, resolve_layout  # noqa: E402
from envs.physics import MazePhysics, X, Y  # noqa: E402
from envs.robot import DT, RAY_RANGE, ROBOT_RADIUS  # noqa: E402

# Beam settings tried in turn until one passes: (position cell, heading bins per max_turn).
# Merging states per cell keeps the beam diverse but is a heuristic: near a maze's limit a
# pass shows up for some cell sizes and not others, so several are tried.
LADDER = ((2.0, 2.0), (1.0, 2.0), (1.0, 1.0), (1.0, 4.0))

# The tightest turn of each paper maze, for the turning-radius bound (see ``turn_radius``).
PAPER_TURNS = {"maze1": "right:40", "maze2": "right:35", "maze3": "hairpin:40:80"}


def sensing_limit(max_turn_deg: float) -> float:
    """Highest speed whose full-steer radius fits in the room the rays show before a turn."""
    return (RAY_RANGE - ROBOT_RADIUS) * math.radians(max_turn_deg) / DT


def turn_radius(turn: str, r: float = ROBOT_RADIUS) -> float:
    """Largest arc radius the robot's centre can follow through a turn, ``kind:sizes``:

    - ``right:W``, a right-angle turn of a road of width W: the arc tangent to both outer
      lanes (at r from the outer walls) that passes r from the inner corner,
      ``R = (sqrt2 (W - r) - r) / (sqrt2 - 1)``;
    - ``hairpin:W:G``, a U-turn around the end of a block G thick, both lanes and the road
      round the end W wide: a half circle entering and leaving inside the lanes,
      ``R = G / 2 + W - r`` (it clears the block's corners when R is at least
      ``((W - r)^2 + G^2 / 4 - r^2) / (2 (W - 2 r))``).
    """
    kind, *sizes = turn.split(":")
    try:
        sizes = [float(s) for s in sizes]
    except ValueError:
        raise ValueError(f"--turn {turn!r}: sizes must be numbers") from None
    s2 = math.sqrt(2.0)
    if kind == "right" and len(sizes) == 1:
        (w,) = sizes
        return (s2 * (w - r) - r) / (s2 - 1)
    if kind == "hairpin" and len(sizes) == 2:
        w, g = sizes
        radius = g / 2 + w - r
        if radius < ((w - r) ** 2 + g**2 / 4 - r**2) / (2 * (w - 2 * r)):
            raise ValueError(f"--turn {turn!r}: no half circle clears the block's corners")
        return radius
    raise ValueError(f"--turn {turn!r}: expected right:W or hairpin:W:G")


def radius_bound(turn: str, max_turn_deg: float) -> float:
    """The speed whose full-steer radius equals the turn's largest arc."""
    return turn_radius(turn) * math.radians(max_turn_deg) / DT


def search(
    layout: MazeLayout,
    speed: float,
    beam: int = 4096,
    actions: int = 9,
    cell: float = 2.0,
    heading_div: float = 2.0,
    deadline: float = math.inf,
    field: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> list[float] | None:
    """A steering sequence that reaches the target at constant ``speed``, or None (also when
    ``time.perf_counter()`` passes ``deadline``)."""
    layout = resolve_layout(layout, speed)
    physics = MazePhysics(layout)  # float32, as MazeEnv steps it
    xs, ys, dist = field if field is not None else geodesic_field(layout)  # speed-independent
    dist_t = torch.as_tensor(np.where(np.isfinite(dist), dist, 1e9), dtype=torch.float32)
    x_lo, y_lo = xs[0], ys[0]
    steer_values = torch.linspace(-1.0, 1.0, actions)
    heading_bin = physics.max_turn / heading_div
    state = physics.start_state[None].clone()
    parents, steers = [], []  # per step: each kept state's parent row and its steer
    with torch.no_grad():
        for _ in range(layout.settings.max_steps):
            if time.perf_counter() > deadline:
                return None
            n = len(state)
            cand = state.repeat_interleave(actions, 0)
            steer = steer_values.repeat(n)
            out = physics(cand, steer, observe=False)
            parent = torch.arange(n).repeat_interleave(actions)
            success = out.success[:, 0]
            if success.any():
                k = int(success.nonzero()[0])
                sequence = [float(steer[k])]
                row = int(parent[k])
                for par, st in zip(reversed(parents), reversed(steers), strict=True):
                    sequence.append(float(st[row]))
                    row = int(par[row])
                return sequence[::-1]
            alive = ~out.done[:, 0]
            if not alive.any():
                return None
            new, parent, steer = out.state[alive], parent[alive], steer[alive]
            i = ((new[:, X] - x_lo).round().long()).clamp(0, dist_t.shape[0] - 1)
            j = ((new[:, Y] - y_lo).round().long()).clamp(0, dist_t.shape[1] - 1)
            score = dist_t[i, j]
            # One state per cell of position and heading: the one nearest the target.
            key = torch.stack(
                [
                    (new[:, X] / cell).floor(),
                    (new[:, Y] / cell).floor(),
                    (new[:, 2] / heading_bin).floor(),
                ],
                -1,
            ).long()
            order = torch.argsort(score, stable=True)
            _, first = np.unique(key[order].numpy(), axis=0, return_index=True)
            keep = order[torch.as_tensor(np.sort(first))][:beam]
            state = new[keep]
            parents.append(parent[keep])
            steers.append(steer[keep])
    return None


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("maze", help="a maze name (maze1, maze2, maze3) or a layout .yaml file")
    parser.add_argument("--speeds", type=float, nargs="+", required=True, help="speeds to try")
    parser.add_argument(
        "--max-turn-deg",
        type=float,
        default=None,
        help="override the layout's turn per step (e.g. 6 for the old world)",
    )
    parser.add_argument(
        "--turn",
        default=None,
        help="the maze's tightest turn for the radius bound: right:W or "
        "hairpin:W:G (default: known for the paper's mazes)",
    )
    parser.add_argument("--beam", type=int, default=5000, help="states kept per step")
    parser.add_argument("--actions", type=int, default=9, help="steering values per state")
    parser.add_argument(
        "--budget",
        type=float,
        default=300.0,
        help="seconds of search per speed before giving up (default 300)",
    )
    parser.add_argument("--json", action="store_true", help="print only the JSON result list")
    parser.add_argument(
        "--save",
        type=Path,
        default=None,
        help="folder for each found steering sequence (<maze>_v<speed>.npy)",
    )
    args = parser.parse_args(argv)
    bad = [s for s in args.speeds if not (math.isfinite(s) and s > 0)]
    if bad:
        parser.error(f"--speeds must be positive numbers, got {bad}")
    if args.beam < 1 or args.actions < 2:
        parser.error(f"--beam must be >= 1 and --actions >= 2, got {args.beam}, {args.actions}")
    overrides = {} if args.max_turn_deg is None else {"max_turn_deg": args.max_turn_deg}
    layout = resolve_layout(args.maze, **overrides)
    max_turn = layout.settings.max_turn_deg
    turn = args.turn or PAPER_TURNS.get(layout.name)
    say = (lambda *a: None) if args.json else print
    say(
        f"{layout.name}: max_turn {max_turn:g} deg per step, dt {DT:g}, robot radius "
        f"{ROBOT_RADIUS:g}, ray range {RAY_RANGE:g}"
    )
    say(
        f"  sensing limit: (ray range - radius) * max_turn / dt = {RAY_RANGE - ROBOT_RADIUS:g}"
        f" * {math.radians(max_turn):.5f} / {DT:g} = {sensing_limit(max_turn):.1f}"
    )
    if turn:
        say(
            f"  turning-radius bound ({turn}): largest arc {turn_radius(turn):.1f}, "
            f"speed {radius_bound(turn, max_turn):.1f}"
        )
    field = geodesic_field(layout)  # the same for every speed and beam setting
    results = []
    for speed in args.speeds:
        started = time.perf_counter()
        deadline = started + args.budget
        steers, tried = None, 0
        for cell, heading_div in LADDER:
            steers = search(
                layout, speed, args.beam, args.actions, cell, heading_div, deadline, field
            )
            tried += time.perf_counter() <= deadline
            if steers is not None or time.perf_counter() > deadline:
                break
        seconds = time.perf_counter() - started
        passed = steers is not None
        complete = passed or tried == len(LADDER)  # every beam setting searched to its end
        results.append(
            {
                "speed": speed,
                "passed": passed,
                "steps": len(steers) if passed else None,
                "complete": complete,
            }
        )
        verdict = f"passed in {len(steers)} steps" if passed else "no pass"
        if not complete:
            verdict += f" within the {args.budget:g} s budget (searched {tried}/{len(LADDER)})"
        say(f"  speed {speed:g}: {verdict} ({seconds:.0f} s)")
        if passed and args.save is not None:
            args.save.mkdir(parents=True, exist_ok=True)
            np.save(args.save / f"{layout.name}_v{speed:g}.npy", np.asarray(steers, np.float32))
    if args.json:
        print(json.dumps(results))
    return results


if __name__ == "__main__":
    main()
