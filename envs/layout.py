"""Maze layouts as data: load a YAML file, validate it, refuse a bad one by name.

A layout is the walls (closed polygons), the start pose, the target rectangle and the
per-maze settings of MAZES.md; optionally also where its turns are (``turns``: an annotation
for the report, no part of the world's physics or digest). The three mazes of the paper
ship as ``envs/layouts/*.yaml``; a user's own file goes through the same loader and the same
checks, so a typo in a coordinate fails at load time with the file and the problem named,
not as a robot that silently drives through a wall.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
from pathlib import Path

import numpy as np
import yaml

from envs.robot import DT, ROBOT_RADIUS, SPEED_RATE_MAX

LAYOUT_DIR = Path(__file__).parent / "layouts"
# Validation floods the free space on a 1-unit grid (world_size^2 cells): 2000 keeps that to
# seconds and a few hundred MB; the paper's world is 500.
MAX_WORLD_SIZE = 2000.0
# The crossing check compares every pair of a ring's edges and the free-space grid measures
# every node against every edge: the work grows with the vertices (5,000 in one wall took
# 23 s and 1.4 GB). The paper's mazes have 7 to 37; a hand-drawn or generated maze has a few
# hundred at most.
MAX_VERTICES = 1000
FLOAT32_MAX = float(np.finfo(np.float32).max)


class LayoutError(ValueError):
    """A layout file that cannot describe a drivable maze."""


@dataclasses.dataclass(frozen=True)
class MazeSettings:
    """Per-maze rewards and limits (MAZES.md "Rewards and limits")."""

    step_reward: float
    collision_reward: float
    success_divisor: float  # success reward = -steps / success_divisor
    max_steps: int
    v0: float  # default speed, units/s
    pose_in_obs: bool  # append x, y, theta, v to the 25 readings
    max_turn_deg: float  # heading change per step at |steer| = 1 (5 in the paper's mazes)

    def replace(self, what: str = "overrides", **overrides) -> MazeSettings:
        unknown = set(overrides) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            allowed = ", ".join(f.name for f in dataclasses.fields(self))
            raise TypeError(f"unknown maze setting(s) {sorted(unknown)}; allowed: {allowed}")
        new = dataclasses.replace(self, **overrides)
        _check_settings(new, what)
        return new


@dataclasses.dataclass(frozen=True)
class MazeLayout:
    name: str
    source: str  # the file it came from, for error messages and provenance
    walls: tuple[np.ndarray, ...]  # closed rings, each (n + 1, 2) with last == first
    start: tuple[float, float, float]  # x, y, heading in degrees
    target: tuple[float, float, float, float]  # x_min, y_min, x_max, y_max
    settings: MazeSettings
    world_size: float = 500.0
    # Annotations, not physics (kept out of ``layout_digest``): the inner corner of every
    # turn and of the tightest turn(s), {"corners": ((x, y), ...), "tightest": (...)}, where
    # the report measures corner and straight speeds. None: the file lists no turns.
    turns: dict[str, tuple[tuple[float, float], ...]] | None = None
    # Also an annotation: for a generated level (envs.generation), its family, seed and the
    # bounds of its turns and blocks. None: a drawn maze.
    generated: dict | None = None

    @property
    def segments(self) -> np.ndarray:
        """All wall edges as an (S, 4) array of (ax, ay, bx, by)."""
        return np.concatenate([np.hstack([ring[:-1], ring[1:]]) for ring in self.walls])


def resolve_layout(
    maze: str | Path | MazeLayout,
    speed: float | None = None,
    overrides_key: str = "overrides",
    **overrides,
):
    """A layout with its settings overridden by keyword (``speed`` is v0), as both env faces
    take them; a bad override is reported as ``<overrides_key>.<setting>``."""
    layout = maze if isinstance(maze, MazeLayout) else load_layout(maze)
    if speed is not None:
        overrides["v0"] = speed
    if not overrides:
        return layout
    settings = layout.settings.replace(what=overrides_key, **overrides)
    key = "speed" if speed is not None else f"{overrides_key}.v0"
    check_step(settings, layout.world_size, key)
    return dataclasses.replace(layout, settings=settings)


def layout_to_dict(layout: MazeLayout) -> dict:
    """The layout as the mapping a layout file holds (``parse_layout`` reads it back): what a
    run stores so that it can rebuild, and recognise, the exact world it trained in."""
    world = {
        "name": layout.name,
        "walls": [ring.tolist() for ring in layout.walls],
        "start": list(layout.start),
        "target": list(layout.target),
        "settings": dataclasses.asdict(layout.settings),
        "world_size": layout.world_size,
    }
    if layout.turns is not None:
        world["turns"] = {k: [list(p) for p in points] for k, points in layout.turns.items()}
    if layout.generated is not None:
        world["generated"] = layout.generated
    return world


def layout_digest(layout: MazeLayout | dict) -> str:
    """A short hash of the world (walls, start, target, settings; not the name, the file or
    the ``turns`` and ``generated`` annotations, which annotate the world rather than make
    it: runs recorded before layouts listed their turns keep their digests), of a layout or
    of its ``layout_to_dict`` mapping. Numbers are hashed as floats (max_steps as an
    integer), so ``v0: 40`` and ``v0: 40.0`` are the same world."""
    world = layout_to_dict(layout) if isinstance(layout, MazeLayout) else layout
    settings = {
        k: v if isinstance(v, bool) or k == "max_steps" else float(v)
        for k, v in world["settings"].items()
    }
    canonical = {
        "walls": [[[float(c) for c in v] for v in ring] for ring in world["walls"]],
        "start": [float(c) for c in world["start"]],
        "target": [float(c) for c in world["target"]],
        "settings": settings,
        "world_size": float(world["world_size"]),
    }
    text = json.dumps(canonical, sort_keys=True, allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def available_mazes() -> list[str]:
    return sorted(p.stem for p in LAYOUT_DIR.glob("*.yaml"))


def load_layout(maze: str | Path) -> MazeLayout:
    """Load a maze by name (``"maze1"``) or by path to a YAML layout file."""
    path = Path(maze)
    if path.suffix not in (".yaml", ".yml"):
        path = LAYOUT_DIR / f"{maze}.yaml"
        if not path.exists():
            raise LayoutError(
                f"unknown maze {str(maze)!r}: expected one of {available_mazes()} "
                "or the path to a .yaml layout file"
            )
    path = path.resolve()
    if not path.exists():
        raise LayoutError(f"layout file {str(path)!r} does not exist")
    if not path.is_file():
        raise LayoutError(f"layout file {str(path)!r} is not a file")
    return _load_cached(str(path), path.stat().st_mtime_ns)


@functools.lru_cache(maxsize=32)
def _load_cached(path: str, _mtime_ns: int) -> MazeLayout:
    # Validation grids the free space (~0.1 s): cache per file version.
    try:
        raw = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except UnicodeDecodeError as err:
        raise LayoutError(
            f"{path}: not a text file in UTF-8 ({err.reason} at byte {err.start})"
        ) from None
    except OSError as err:
        raise LayoutError(f"{path}: cannot be read ({err.strerror})") from None
    except yaml.YAMLError as err:
        raise LayoutError(f"{path}: not valid YAML: {err}") from err
    try:
        return parse_layout(raw, source=path)
    except LayoutError as err:
        raise LayoutError(f"{path}: {err}") from None


def parse_layout(raw: object, source: str = "<dict>") -> MazeLayout:
    """Build and validate a layout from the parsed YAML mapping."""
    if not isinstance(raw, dict):
        raise LayoutError("a layout must be a mapping with walls, start, target, settings")
    missing = {"walls", "start", "target", "settings"} - set(raw)
    if missing:
        raise LayoutError(f"missing key(s) {sorted(missing)}")
    walls_raw = raw["walls"]
    if not isinstance(walls_raw, list) or not walls_raw:
        raise LayoutError("'walls' must be a non-empty list of polygons")
    vertices = sum(len(poly) if isinstance(poly, list) else 0 for poly in walls_raw)
    if vertices > MAX_VERTICES:
        raise LayoutError(
            f"walls have {vertices} vertices in all; at most {MAX_VERTICES} are allowed "
            "(validating a layout costs time and memory that grow with them)"
        )
    walls = tuple(_ring(poly, f"walls[{i}]") for i, poly in enumerate(walls_raw))
    start = tuple(_numbers(raw["start"], "start", 3))
    target = tuple(_numbers(raw["target"], "target", 4))
    if not (target[0] < target[2] and target[1] < target[3]):
        raise LayoutError(f"target {list(target)} must be (x_min, y_min, x_max, y_max), min < max")
    settings_raw = raw["settings"]
    if not isinstance(settings_raw, dict):
        raise LayoutError("'settings' must be a mapping")
    fields = {f.name for f in dataclasses.fields(MazeSettings)}
    if set(settings_raw) != fields:
        raise LayoutError(
            f"settings must have exactly {sorted(fields)}; "
            f"missing {sorted(fields - set(settings_raw))}, "
            f"unknown {sorted(set(settings_raw) - fields)}"
        )
    settings = MazeSettings(
        step_reward=_number(settings_raw["step_reward"], "settings.step_reward"),
        collision_reward=_number(settings_raw["collision_reward"], "settings.collision_reward"),
        success_divisor=_number(settings_raw["success_divisor"], "settings.success_divisor"),
        max_steps=settings_raw["max_steps"],
        v0=_number(settings_raw["v0"], "settings.v0"),
        pose_in_obs=settings_raw["pose_in_obs"],
        max_turn_deg=_number(settings_raw["max_turn_deg"], "settings.max_turn_deg"),
    )
    _check_settings(settings, "settings")
    world_size = _number(raw.get("world_size", 500.0), "world_size")
    check_world(settings, world_size)
    _check_inside_world(walls, start, target, world_size)
    turns = _turns(raw["turns"], world_size) if raw.get("turns") is not None else None
    generated = raw.get("generated")
    if generated is not None and not (
        isinstance(generated, dict) and {"family", "seed"} <= set(generated)
    ):
        raise LayoutError(f"'generated' must be a mapping with family and seed, got {generated!r}")
    layout = MazeLayout(
        name=str(raw.get("name", Path(source).stem)),
        source=source,
        walls=walls,
        start=start,
        target=target,
        settings=settings,
        world_size=world_size,
        turns=turns,
        generated=generated,
    )
    _check_crossings(layout)
    _check_start(layout)
    _check_reachable(layout)
    return layout


def check_world(settings: MazeSettings, world_size: float, what: str = "") -> None:
    """A world's size, and its speed against that size: of a layout, and of a generated
    family before it draws a level (``what`` prefixes the keys named)."""
    if not 0 < world_size <= MAX_WORLD_SIZE:
        raise LayoutError(
            f"{what}world_size must be in (0, {MAX_WORLD_SIZE:g}], got {world_size:g}"
        )
    check_step(settings, world_size, f"{what}settings.v0")


def check_step(settings: MazeSettings, world_size: float, key: str) -> None:
    """One step may not cross more than the world: beyond that a speed means nothing, and a
    large enough one overflows the pose (``speed=1e38`` once drove a robot to inf)."""
    v_max = world_size / (SPEED_RATE_MAX * DT)
    if settings.v0 > v_max:
        raise LayoutError(
            f"{key}={settings.v0:g}: at most {v_max:g} in a world of size {world_size:g} (the "
            f"fastest step, {SPEED_RATE_MAX:g} v0 x {DT:g} s, may not exceed the world)"
        )


def _number(value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise LayoutError(f"{what} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise LayoutError(f"{what} is not finite: {value!r}")
    return float(value)


def _numbers(value: object, what: str, n: int) -> list[float]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise LayoutError(f"{what} must be a list of {n} numbers, got {value!r}")
    return [_number(v, f"{what}[{i}]") for i, v in enumerate(value)]


def _ring(poly: object, what: str) -> np.ndarray:
    if not isinstance(poly, list) or len(poly) < 4:
        raise LayoutError(
            f"{what} must list at least 4 vertices (a triangle closed back to its start)"
        )
    ring = np.array([_numbers(v, f"{what}[{j}]", 2) for j, v in enumerate(poly)], dtype=np.float64)
    if not np.array_equal(ring[0], ring[-1]):
        raise LayoutError(
            f"{what} is an open polygon: last vertex {ring[-1].tolist()} must repeat the first "
            f"{ring[0].tolist()}"
        )
    lengths = np.linalg.norm(np.diff(ring, axis=0), axis=1)
    if (lengths == 0).any():
        j = int(np.argmax(lengths == 0))
        raise LayoutError(f"{what} repeats vertex {j} ({ring[j].tolist()}): a zero-length edge")
    return ring


TURN_KEYS = ("corners", "tightest")


def _turns(raw: object, world_size: float) -> dict[str, tuple[tuple[float, float], ...]]:
    """The ``turns`` annotation: for each of TURN_KEYS a non-empty list of [x, y] points
    inside the world; the tightest turn's corners must be among all the turns' corners (the
    report measures "on a straight" away from every corner, "at the corner" near these)."""
    if not isinstance(raw, dict):
        raise LayoutError(f"'turns' must be a mapping with {list(TURN_KEYS)}, got {raw!r}")
    if set(raw) != set(TURN_KEYS):
        raise LayoutError(
            f"turns must have exactly {list(TURN_KEYS)}; "
            f"missing {sorted(set(TURN_KEYS) - set(raw))}, "
            f"unknown {sorted(set(raw) - set(TURN_KEYS), key=str)}"
        )
    turns = {}
    for key in TURN_KEYS:
        points = raw[key]
        if not isinstance(points, list) or not points:
            raise LayoutError(f"turns.{key} must be a non-empty list of [x, y] points")
        turns[key] = tuple(tuple(_numbers(p, f"turns.{key}[{i}]", 2)) for i, p in enumerate(points))
        for i, point in enumerate(turns[key]):
            if not all(0 <= c <= world_size for c in point):
                raise LayoutError(
                    f"turns.{key}[{i}] {list(point)} lies outside the world [0, {world_size:g}]^2"
                )
    for i, point in enumerate(turns["tightest"]):
        if point not in turns["corners"]:
            raise LayoutError(f"turns.tightest[{i}] {list(point)} is not one of turns.corners")
    return turns


def _check_settings(s: MazeSettings, what: str) -> None:
    for name in ("step_reward", "collision_reward", "success_divisor", "v0", "max_turn_deg"):
        value = getattr(s, name)
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
            or abs(value) > FLOAT32_MAX  # the physics computes in float32
        ):
            raise LayoutError(
                f"{what}.{name} must be a finite number (in float32, |x| <= "
                f"{FLOAT32_MAX:.4g}), got {value!r}"
            )
    if s.v0 <= 0:
        raise LayoutError(f"{what}.v0 must be > 0, got {s.v0}")
    if not 0 < s.max_turn_deg <= 90:
        raise LayoutError(f"{what}.max_turn_deg must be in (0, 90], got {s.max_turn_deg}")
    if s.success_divisor <= 0:
        raise LayoutError(f"{what}.success_divisor must be > 0, got {s.success_divisor}")
    if isinstance(s.max_steps, bool) or not isinstance(s.max_steps, int) or s.max_steps < 1:
        raise LayoutError(f"{what}.max_steps must be a positive integer, got {s.max_steps!r}")
    if not isinstance(s.pose_in_obs, bool):
        raise LayoutError(f"{what}.pose_in_obs must be true or false, got {s.pose_in_obs!r}")


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def segments_touch(p, q) -> np.ndarray:
    """(n, m) matrix: does edge i of p intersect or touch edge j of q (both (k, 4) arrays)?"""
    a, b = p[:, None, :2], p[:, None, 2:]
    c, d = q[None, :, :2], q[None, :, 2:]

    def orient(o, u, v):
        return _cross(
            u[..., 0] - o[..., 0],
            u[..., 1] - o[..., 1],
            v[..., 0] - o[..., 0],
            v[..., 1] - o[..., 1],
        )

    def on_segment(o, u, v):  # v collinear with o-u: is it within the bounding box of o-u?
        lo, hi = np.minimum(o, u), np.maximum(o, u)
        return ((v >= lo) & (v <= hi)).all(-1)

    d1, d2 = orient(c, d, a), orient(c, d, b)
    d3, d4 = orient(a, b, c), orient(a, b, d)
    proper = (d1 * d2 < 0) & (d3 * d4 < 0)
    touch = (
        ((d1 == 0) & on_segment(c, d, np.broadcast_to(a, d1.shape + (2,))))
        | ((d2 == 0) & on_segment(c, d, np.broadcast_to(b, d1.shape + (2,))))
        | ((d3 == 0) & on_segment(a, b, np.broadcast_to(c, d1.shape + (2,))))
        | ((d4 == 0) & on_segment(a, b, np.broadcast_to(d, d1.shape + (2,))))
    )
    return proper | touch


def _check_inside_world(walls, start, target, world_size: float) -> None:
    """Everything within [0, world_size]^2: the pose observation divides by world_size."""
    for i, ring in enumerate(walls):
        outside = np.argwhere(((ring < 0) | (ring > world_size)).any(-1))
        if len(outside):
            j = int(outside[0][0])
            raise LayoutError(
                f"walls[{i}][{j}] {ring[j].tolist()} lies outside the world "
                f"[0, {world_size:g}] x [0, {world_size:g}] (set world_size to enlarge it)"
            )
    for what, point in (("start", start[:2]), ("target", target[:2]), ("target", target[2:])):
        if not all(0 <= c <= world_size for c in point):
            raise LayoutError(f"{what} {list(point)} lies outside the world [0, {world_size:g}]^2")


def _check_crossings(layout: MazeLayout) -> None:
    edges = [np.hstack([r[:-1], r[1:]]) for r in layout.walls]
    for i, e in enumerate(edges):
        hits = segments_touch(e, e)
        n = len(e)
        idx = np.arange(n)
        # Neighbouring edges share a vertex by construction; anything else touching is a crossing.
        adjacent = (np.abs(idx[:, None] - idx[None, :]) <= 1) | (
            np.abs(idx[:, None] - idx[None, :]) == n - 1
        )
        bad = np.argwhere(hits & ~adjacent)
        if len(bad):
            j, k = bad[0]
            raise LayoutError(f"walls[{i}] is self-crossing: edge {j} meets edge {k}")
        for m in range(i + 1, len(edges)):
            bad = np.argwhere(segments_touch(e, edges[m]))
            if len(bad):
                raise LayoutError(
                    f"walls[{i}] edge {bad[0][0]} crosses walls[{m}] edge {bad[0][1]}"
                )


def wall_distance(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Distance from each point (n, 2) to the nearest wall segment (s, 4), float64."""
    best = np.full(len(points), np.inf)
    for ax, ay, bx, by in segments:
        ex, ey = bx - ax, by - ay
        t = ((points[:, 0] - ax) * ex + (points[:, 1] - ay) * ey) / (ex * ex + ey * ey)
        t = np.clip(t, 0.0, 1.0)
        dist = np.hypot(points[:, 0] - (ax + t * ex), points[:, 1] - (ay + t * ey))
        np.minimum(best, dist, out=best)
    return best


def _check_start(layout: MazeLayout) -> None:
    x, y, _ = layout.start
    tx0, ty0, tx1, ty1 = layout.target
    if tx0 <= x <= tx1 and ty0 <= y <= ty1:
        raise LayoutError(
            f"start ({x}, {y}) lies inside the target {list(layout.target)}: an episode would "
            "be over before its first step (and the progress toward the target undefined)"
        )
    dist = wall_distance(np.array([[x, y]]), layout.segments)[0]
    if dist < ROBOT_RADIUS:
        raise LayoutError(
            f"start ({x}, {y}) is {dist:.3g} from a wall, "
            f"closer than the robot radius {ROBOT_RADIUS}"
        )


def free_space_grid(layout: MazeLayout, step: float = 1.0):
    """Grid nodes ``xs`` (nx,), ``ys`` (ny,) aligned on the start, and the (nx, ny) mask of
    where the robot's centre may be (at least ROBOT_RADIUS from every wall)."""
    segs = layout.segments
    x0, y0, _ = layout.start
    pts = np.vstack([segs.reshape(-1, 2), [[x0, y0]]])
    lo, hi = pts.min(0) - step, pts.max(0) + step
    # Grid aligned on the start so the start is a node.
    xs = x0 + step * np.arange(np.floor((lo[0] - x0) / step), np.ceil((hi[0] - x0) / step) + 1)
    ys = y0 + step * np.arange(np.floor((lo[1] - y0) / step), np.ceil((hi[1] - y0) / step) + 1)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    free = wall_distance(np.column_stack([gx.ravel(), gy.ravel()]), segs) >= ROBOT_RADIUS
    return xs, ys, free.reshape(gx.shape)


def grid_node(xs: np.ndarray, ys: np.ndarray, x: float, y: float) -> tuple[int, int]:
    """The index of the grid node nearest to (x, y)."""
    return int(np.argmin(np.abs(xs - x))), int(np.argmin(np.abs(ys - y)))


def _in_target(layout: MazeLayout, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """(nx, ny) mask of the grid nodes inside the target rectangle."""
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    tx0, ty0, tx1, ty1 = layout.target
    return (gx >= tx0) & (gx <= tx1) & (gy >= ty0) & (gy <= ty1)


def _check_reachable(layout: MazeLayout, step: float = 1.0) -> None:
    """Flood-fill the robot's free space on a grid from the start; the target must be in it."""
    from scipy import ndimage  # deferred: only loading pays for it

    xs, ys, free = free_space_grid(layout, step)
    labels, _ = ndimage.label(free)
    # > 0: _check_start put the start in free space
    start_label = labels[grid_node(xs, ys, *layout.start[:2])]
    if not (labels[_in_target(layout, xs, ys)] == start_label).any():
        raise LayoutError(
            f"target {list(layout.target)} cannot be reached "
            f"from the start {list(layout.start[:2])} "
            f"by a disk of radius {ROBOT_RADIUS}"
        )


def geodesic_field(layout: MazeLayout) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance to the target through the robot's free space (a disk of ROBOT_RADIUS) at every
    node of a 1-unit grid, ``xs`` (nx,), ``ys`` (ny,), ``dist`` (nx, ny): inf where walled.
    8-neighbour Dijkstra from every free node inside the target rectangle. The constant-speed
    search (scripts/speed_limits.py) and the progress reward (``MazePhysics``) use it."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    xs, ys, free = free_space_grid(layout, 1.0)
    nx, ny = free.shape
    index = np.arange(nx * ny).reshape(nx, ny)
    rows, cols, weights = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):  # 8-neighbourhood, each edge once
        js = slice(max(0, -dj), ny - max(0, dj))  # node (i, j) -> neighbour (i + di, j + dj)
        a = (slice(0, nx - di), js)
        b = (slice(di, nx), slice(js.start + dj, js.stop + dj))
        both = free[a] & free[b]
        rows.append(index[a][both])
        cols.append(index[b][both])
        weights.append(np.full(both.sum(), math.hypot(di, dj)))
    rows, cols, weights = map(np.concatenate, (rows, cols, weights))
    graph = coo_matrix((weights, (rows, cols)), shape=(nx * ny, nx * ny)).tocsr()
    sources = index[free & _in_target(layout, xs, ys)]
    dist = dijkstra(graph, directed=False, indices=sources, min_only=True)
    return xs, ys, dist.reshape(nx, ny)
