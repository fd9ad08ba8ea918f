"""Generated maze families: a level is a seed.

The paper's three mazes are drawn by hand, so a policy trained on one is only known to drive
there. A family draws many mazes of one kind from a seed (Procgen's levels): the same family
parameters and seed give the same ``MazeLayout`` on every machine (numpy's PCG64 stream,
every coordinate rounded to 1/100 before the layout is built and checked).

``corridor``: a single corridor from start to target like the paper's mazes, straights and
turns of varied angle (both directions), one width per level, and on some long straights a
*room*: the corridor widens on both sides around a square block (maze 3's obstacles). There
are no dead ends and no branches: the robot cannot reverse, and a level it can enter it can
finish.

Each level is checked twice. Its geometry, by ``envs.layout.parse_layout`` like every layout
(inside the world, no crossing walls, start clear of the walls, target reachable by the
robot's disk). Its drivability, here, per feature (``Feature``): the largest circle the
robot's centre can follow through each turn and round each block (the turning-radius bound of
docs/world-notes.md, generalised to any angle and to the straights' lengths) must be at least
the slowest robot's tightest circle (speed 0.4 v0, full steer), or the draw is rejected and
the next one taken. The sensing limit of each turn (the fastest speed at which a robot that
starts turning only when the wall ahead comes into ray range still makes it) is stored beside
it: the family is tuned so that most levels have a turn that cannot be taken at v0 that way,
which is where speed control matters.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, ClassVar

import numpy as np

from envs.layout import (
    MAX_VERTICES,
    LayoutError,
    MazeLayout,
    MazeSettings,
    check_world,
    parse_layout,
    segments_touch,
    wall_distance,
)
from envs.robot import DT, RAY_RANGE, ROBOT_RADIUS, SPEED_RATE_MIN

# Bump when the way levels are drawn or built changes (a level of the same seed and
# parameters would differ): runs record it, and refuse to resume or evaluate under another.
GENERATOR_VERSION = 1

# Rejection sampling: a draw that leaves the world, overlaps itself or is not drivable at
# the slowest speed is replaced by the next one of the same stream. With the default family
# about a third of the draws pass; 1,000 attempts without one means the parameters ask for
# the impossible (e.g. more straights than the world holds).
MAX_ATTEMPTS = 1000
START_BACK = 25.0  # the start pose lies this far in front of the corridor's closed end
# What a level's stored bounds are, written into its record (``generated.bounds``) beside them.
BOUNDS_NOTE = (
    "speed_bound (radius_bound as a speed at full steer) and sensing_speed are estimates from "
    "the continuous geometry, no guarantee above 0.4 v0: the robot turns in whole steps and "
    "moves a full step between them, so a constant speed below a feature's bound may still "
    "fail it. Every level is drawn with room for the slowest robot's tightest circle (0.4 v0 "
    "at full steer)."
)
DECIMALS = 2  # coordinates are rounded to 1/100: the same layout file on every machine


@dataclasses.dataclass(frozen=True)
class CorridorFamily:
    """The parameters of the ``corridor`` family (conf/maze/corridor.yaml sets them)."""

    turns: tuple[int, int] = (2, 4)  # turns per level, both ends included
    angle_deg: tuple[float, float] = (30.0, 120.0)  # heading change of a turn, either way
    width: tuple[float, float] = (35.0, 60.0)  # the corridor's width, one per level
    straight: tuple[float, float] = (70.0, 190.0)  # centreline length of each straight
    obstacle_rate: float = 0.3  # chance that a straight long enough widens into a room
    room_widening: float = 30.0  # a room widens the corridor by this on each side
    block: float = 20.0  # side of the square block in a room's middle
    room_length: float = 100.0  # a room's length (a straight needs this plus its turns' arcs)
    gap: float = 15.0  # least wall-to-wall distance between non-adjacent corridor parts
    margin: float = 10.0  # walls keep this far from the world's edge
    world_size: float = 500.0
    # The world settings every level shares (MazeSettings); the paper's maze1 values.
    settings: dict[str, Any] = dataclasses.field(
        default_factory=lambda: {
            "step_reward": 0.001,
            "collision_reward": -1.0,
            "success_divisor": 700.0,
            "max_steps": 1000,
            "v0": 40.0,
            "pose_in_obs": False,
            "max_turn_deg": 5.0,
        }
    )

    name: ClassVar[str] = "corridor"  # the family's name (FAMILIES, records, conf/maze/)

    def __post_init__(self):
        for name in ("turns", "angle_deg", "width", "straight"):
            value, whole = getattr(self, name), name == "turns"
            kinds = (int,) if whole else (int, float)
            if (
                not isinstance(value, tuple)
                or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, kinds) for v in value)
                or not (
                    math.isfinite(value[0])
                    and math.isfinite(value[1])
                    and 0 <= value[0] <= value[1]
                )
            ):
                what = "whole numbers" if whole else "numbers"
                raise LayoutError(
                    f"corridor family: {name} must be [low, high], two {what} "
                    f"with 0 <= low <= high, got {value!r}"
                )
        for name in (
            "obstacle_rate",
            "room_widening",
            "block",
            "room_length",
            "gap",
            "margin",
            "world_size",
        ):
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not (math.isfinite(value) and value >= 0)
            ):
                raise LayoutError(f"corridor family: {name} must be a number >= 0, got {value!r}")
        known = {f.name for f in dataclasses.fields(MazeSettings)}
        if set(self.settings) != known:
            raise LayoutError(
                f"corridor family: settings: unknown maze setting(s) "
                f"{sorted(set(self.settings) - known)}, missing "
                f"{sorted(known - set(self.settings))}"
            )
        settings = MazeSettings(**self.settings).replace(what="corridor family: settings")
        check_world(settings, self.world_size, what="corridor family: ")
        if not (0 < self.angle_deg[0] and self.angle_deg[1] <= 150):
            raise LayoutError(
                f"corridor family: angle_deg must lie in (0, 150], got {list(self.angle_deg)}"
            )
        if self.width[0] <= 2 * ROBOT_RADIUS:
            raise LayoutError(
                f"corridor family: width {self.width[0]:g} leaves no room for "
                f"the robot's disk (diameter {2 * ROBOT_RADIUS:g})"
            )
        if not 0 <= self.obstacle_rate <= 1:
            raise LayoutError(
                f"corridor family: obstacle_rate must be in [0, 1], got {self.obstacle_rate}"
            )
        self._check_room()

    def _check_room(self) -> None:
        """Bounds of the parameters against each other and against a layout's limits, checked
        before any level is drawn: parameters that no draw can satisfy are named here, not
        found after MAX_ATTEMPTS draws (or never, where one draw is too large to make)."""
        most = self.max_turns()
        if self.turns[1] > most:
            rooms = " with rooms (obstacle_rate > 0)" if self.obstacle_rate > 0 else ""
            raise LayoutError(
                f"corridor family: turns {list(self.turns)}: a level of {self.turns[1]} turns "
                f"has up to {self.max_vertices(self.turns[1])} wall vertices, more than a "
                f"layout may have ({MAX_VERTICES}): at most {most} turns{rooms}"
            )
        size, margin, widest = self.world_size, self.margin, self.width[1]
        if 2 * (margin + widest) > size:
            raise LayoutError(
                f"corridor family: margin={margin:g} and width={list(self.width)} leave no "
                f"room in world_size={size:g}: a level starts at least margin + width from "
                f"each edge, so 2 (margin + width's high end) may be at most world_size"
            )
        longest = math.sqrt(2) * (size - 2 * margin)
        if not 0 < self.straight[0] <= longest:
            raise LayoutError(
                f"corridor family: straight={list(self.straight)}: the shortest straight must "
                f"be > 0 and fit the world inside its margins (at most {longest:.2f}, the "
                f"diagonal of world_size={size:g} less margin={margin:g} on each side)"
            )
        if self.gap >= size:
            raise LayoutError(f"corridor family: gap={self.gap:g} is not below world_size={size:g}")
        if self.obstacle_rate == 0:
            return  # no rooms: their parameters are never used
        w, length = self.room_widening, self.room_length
        if 2 * w > length:
            raise LayoutError(
                f"corridor family: room_widening={w:g}: a room widens and narrows again "
                f"within its room_length={length:g}, so twice it may be at most room_length"
            )
        if self.block >= length:
            raise LayoutError(
                f"corridor family: block={self.block:g} must be below room_length={length:g} "
                "(the block stands inside its room)"
            )
        if self.width[0] + 2 * (w + margin) > size:
            raise LayoutError(
                f"corridor family: room_widening={w:g}: a room of the narrowest width "
                f"{self.width[0]:g} is wider than world_size={size:g} within margin={margin:g}"
            )

    @classmethod
    def from_dict(cls, raw: dict[str, Any]) -> CorridorFamily:
        """From a mapping of some of the fields (the conf option's ``family``), naming an
        unknown key."""
        fields = {f.name for f in dataclasses.fields(cls)}
        unknown = set(raw) - fields
        if unknown:
            raise LayoutError(
                f"corridor family: unknown parameter(s) {sorted(unknown)}; known: {sorted(fields)}"
            )
        values = {k: tuple(v) if isinstance(v, (list, tuple)) else v for k, v in raw.items()}
        if "settings" in values:
            values["settings"] = {**cls().settings, **dict(values["settings"])}
        return cls(**values)

    def generate(self, seed: int) -> MazeLayout:
        """Level ``seed`` of this family (``generate_corridor``)."""
        return generate_corridor(self, seed)

    def max_vertices(self, turns: int) -> int:
        """Wall vertices of the largest level of ``turns`` turns, as ``parse_layout`` counts
        them (``_draw``'s rings, each closed: a miter point a turn, 4 points a room per side,
        the two ends; a 5-point block a room, a room on every straight)."""
        rooms = turns + 1 if self.obstacle_rate > 0 else 0
        return 2 * (turns + 2 + 4 * rooms) + 1 + 5 * rooms

    def max_turns(self) -> int:
        """The most turns a level may have: its walls within MAX_VERTICES."""
        per_turn = self.max_vertices(1) - self.max_vertices(0)
        return (MAX_VERTICES - self.max_vertices(0)) // per_turn

    def max_segments(self) -> int:
        """Wall segments of the largest level the family can make (``_draw``'s rings: a
        miter point a turn and 4 points a room per side, the two ends, and a 4-edge block a
        room)."""
        turns, straights = self.turns[1], self.turns[1] + 1
        return 2 * (turns + 2 + 4 * straights) + 4 * straights

    def to_dict(self) -> dict[str, Any]:
        return {
            k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()
        }


@dataclasses.dataclass(frozen=True)
class Feature:
    """A turn or a block of a generated level, with what bounds a robot's speed there.

    ``radius_bound``: the largest circle the robot's centre can follow through it; the
    robot at speed v turns on circles of radius >= v dt / max_turn, so ``speed_bound`` =
    radius_bound x max_turn / dt. ``sensing_speed`` (turns only): the fastest speed at which a
    robot that begins turning when the wall ahead first comes into ray range still clears it.
    Both are estimates of the continuous geometry (``BOUNDS_NOTE``): the robot's discrete
    steps can fail a feature at a constant speed below its bound.
    """

    kind: str  # "turn" or "block"
    at: tuple[float, float]  # a turn's inner corner; a block's centre
    angle_deg: float  # a turn's heading change (signed: + left); 0 for a block
    width: float  # the corridor's width there
    radius_bound: float
    speed_bound: float
    sensing_speed: float | None


def turn_radius_bound(angle_deg: float, width: float) -> float:
    """The largest circle the robot's centre can follow through a turn of ``angle_deg``
    (heading change) in a corridor of ``width``, ignoring the straights' lengths.

    The arc is tangent to both lanes ``d`` from the inner walls and passes ROBOT_RADIUS from
    the inner corner; with s = cos(angle / 2) that allows r <= (d - 10 s) / (1 - s), largest
    for the outer lanes d = width - 10 (docs/world-notes.md's right-angle formula is the case
    s = sqrt(1/2)). Any radius from 10 up to it fits (on the lane d = r (1 - s) + 10 s).
    """
    s = math.cos(math.radians(abs(angle_deg)) / 2)
    if s >= 1:
        return math.inf
    return (width - ROBOT_RADIUS - ROBOT_RADIUS * s) / (1 - s)


def sensing_radius(angle_deg: float, ray_range: float) -> float:
    """The largest turning circle of a robot that begins a turn of ``angle_deg`` when the
    wall ahead first comes into range (the forward ray reads ``ray_range``), and must still
    stay ROBOT_RADIUS clear of it: that wall is ray_range sin(a) away across, the turn closes
    r (1 - cos a) of it, so r <= (ray_range sin a - 10) / (1 - cos a). For a right angle
    this is docs/world-notes.md's 50 - 10 = 40."""
    a = math.radians(min(abs(angle_deg), 90.0))  # beyond 90deg the wall ahead is met head-on
    if a == 0:
        return math.inf
    return (ray_range * math.sin(a) - ROBOT_RADIUS) / (1 - math.cos(a))


def bypass_radius(shift: float, length: float) -> float:
    """The largest radius of the S-bend (two equal arcs) that moves the robot ``shift``
    sideways within ``length``: 2 sqrt(r shift - shift^2 / 4) = length."""
    return (length**2 / 4 + shift**2 / 4) / shift


def generate_corridor(family: CorridorFamily, seed: int) -> MazeLayout:
    """Level ``seed`` of ``family``: the first draw of its stream that passes every check."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise LayoutError(f"a level seed must be a non-negative integer, got {seed!r}")
    s = family.settings
    max_turn = math.radians(float(s["max_turn_deg"]))
    slowest_radius = SPEED_RATE_MIN * float(s["v0"]) * DT / max_turn
    rng = np.random.default_rng(int(seed))
    refused = None  # the last draw that parse_layout refused, and why
    for _ in range(MAX_ATTEMPTS):
        draw = _draw(family, rng)
        if draw is None:
            continue
        raw, features = draw
        features = [_with_speeds(f, max_turn, DT, RAY_RANGE) for f in features]
        if features and min(f.radius_bound for f in features) < slowest_radius:
            continue  # a turn or a block the slowest robot could not take
        raw["name"] = f"corridor-{int(seed)}"
        raw["settings"] = dict(s)
        raw["turns"] = _turns_annotation(features)
        raw["generated"] = {
            "family": "corridor",
            "seed": int(seed),
            "features": [_feature_dict(f) for f in features],
            "bounds": BOUNDS_NOTE,
        }
        try:
            return parse_layout(raw, source=f"corridor level {int(seed)}")
        except LayoutError as err:
            refused = err  # e.g. a block's corner too near a chamfer: rare, draw again
    why = f"; the last draw to reach the layout checks was refused: {refused}" if refused else ""
    raise LayoutError(
        f"corridor family: no drivable level for seed {seed} in {MAX_ATTEMPTS} "
        "draws: with these parameters no draw fits the world, or none is passable at the "
        f"slowest speed (0.4 v0){why}"
    )


FAMILIES = {"corridor": CorridorFamily}  # a family's name -> its parameters' class


def _with_speeds(f: Feature, max_turn: float, dt: float, ray_range: float) -> Feature:
    speed = lambda r: float(min(r * max_turn / dt, 1e9))  # noqa: E731 (inf -> a large finite value)
    sensing = speed(sensing_radius(f.angle_deg, ray_range)) if f.kind == "turn" else None
    return dataclasses.replace(
        f,
        speed_bound=round(speed(f.radius_bound), DECIMALS),
        radius_bound=round(float(min(f.radius_bound, 1e9)), DECIMALS),
        sensing_speed=None if sensing is None else round(sensing, DECIMALS),
    )


def _feature_dict(f: Feature) -> dict[str, Any]:
    d = dataclasses.asdict(f)
    d["at"] = list(f.at)
    return d


def _turns_annotation(features: list[Feature]) -> dict[str, list[list[float]]] | None:
    turns = [f for f in features if f.kind == "turn"]
    if not turns:
        return None
    tightest = min(f.speed_bound for f in turns)
    return {
        "corners": [list(f.at) for f in turns],
        "tightest": [list(f.at) for f in turns if f.speed_bound == tightest],
    }


def _unit(theta: float) -> np.ndarray:
    return np.array([math.cos(theta), math.sin(theta)])


def _draw(family: CorridorFamily, rng: np.random.Generator):
    """One candidate: (the layout mapping, its features), or None where it leaves the world
    or comes too close to itself. Every number is drawn in a fixed order (the stream is the
    level)."""
    f = family
    n_turns = int(rng.integers(f.turns[0], f.turns[1] + 1))
    # Drawn numbers are rounded as the layout file will hold them: the bounds stored with a
    # level are those of the numbers it lists.
    width = round(float(rng.uniform(*f.width)), DECIMALS)
    lengths = rng.uniform(*f.straight, size=n_turns + 1)
    angles = np.round(
        rng.uniform(*f.angle_deg, size=n_turns) * rng.choice([-1.0, 1.0], size=n_turns), DECIMALS
    )
    rooms = rng.random(n_turns + 1) < f.obstacle_rate
    heading = float(rng.uniform(0, 2 * math.pi))
    lo, hi = f.margin + width, f.world_size - f.margin - width
    origin = rng.uniform(lo, hi, size=2)
    half = width / 2

    # The centreline: origin (the closed end behind the start), then one vertex per turn.
    headings = [heading]
    for a in angles:
        headings.append(headings[-1] + math.radians(a))
    points = [origin]
    for length, h in zip(lengths, headings, strict=True):  # a heading per straight
        points.append(points[-1] + length * _unit(h))
    points = np.array(points)
    # Each centreline point lies midway between two wall vertices (an end's corners, a turn's
    # miter points), so one outside the margins by more than the rounding puts a wall outside
    # them: the draw is refused below anyway, and this spares the pairwise test its cost.
    slack = 10.0**-DECIMALS
    if points.min() < f.margin - slack or points.max() > f.world_size - f.margin + slack:
        return None

    # Rooms only where the straight leaves its turns' arcs room at both ends.
    arc_room = lambda k: (
        0.0
        if k < 0 or k >= n_turns
        else half
        / math.cos(  # noqa: E731
            math.radians(abs(angles[k])) / 2
        )
    )
    room = [
        bool(rooms[i])
        and lengths[i]
        >= f.room_length
        + 2 * max(arc_room(i - 1), arc_room(i), START_BACK + ROBOT_RADIUS if i == 0 else 0.0)
        for i in range(n_turns + 1)
    ]
    widening = [f.room_widening if r else 0.0 for r in room]

    # No part of the corridor near a part it is not joined to.
    for i in range(len(lengths)):
        for j in range(i + 2, len(lengths)):
            clearance = width + widening[i] + widening[j] + f.gap
            if _segment_distance(points[i], points[i + 1], points[j], points[j + 1]) < clearance:
                return None

    left, right, blocks, features = [], [], [], []
    normal = lambda h: _unit(h + math.pi / 2)  # noqa: E731 (left of the heading)
    for side, out in ((1.0, left), (-1.0, right)):
        out.append(points[0] + side * half * normal(headings[0]))
        for i in range(n_turns + 1):
            h, d = headings[i], _unit(headings[i])
            if room[i]:
                mid = (points[i] + points[i + 1]) / 2
                n = side * normal(h)
                a, w = f.room_length / 2, f.room_widening
                for along, across in ((-a, half), (-a + w, half + w), (a - w, half + w), (a, half)):
                    out.append(mid + along * d + across * n)
            if i < n_turns:  # the miter point of turn i + 1
                n1, n2 = normal(headings[i]), normal(headings[i + 1])
                out.append(points[i + 1] + side * half * (n1 + n2) / (1 + n1 @ n2))
        out.append(points[-1] + side * half * normal(headings[-1]))
    ring = left + right[::-1] + [left[0]]

    # Features: each turn (inner corner = the miter point on the inside), each room's block.
    for k in range(n_turns):
        inner = left if angles[k] > 0 else right
        corner = inner[1 + k + 4 * sum(room[: k + 1])]
        a = abs(angles[k])
        tangent = math.tan(math.radians(a) / 2)
        # The arc's tangent points must lie on the straights: each end of a straight is
        # shared with the turn at its other end (half each), the first one with the start.
        before = lengths[k] - (START_BACK if k == 0 else 0.0)
        after = lengths[k + 1]
        before = before / 2 if k > 0 else before
        after = after / 2 if k + 1 < n_turns else after - half
        if room[k]:
            before = (lengths[k] - f.room_length) / 2
        if room[k + 1]:
            after = (lengths[k + 1] - f.room_length) / 2
        radius = min(turn_radius_bound(a, width), min(before, after) / tangent)
        features.append(Feature("turn", tuple(corner), float(angles[k]), width, radius, 0, None))
    for i in range(n_turns + 1):
        if not room[i]:
            continue
        h, d, n = headings[i], _unit(headings[i]), normal(headings[i])
        mid = (points[i] + points[i + 1]) / 2
        b = f.block / 2
        square = [
            mid + sa * b * d + sb * b * n
            for sa, sb in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1))
        ]
        blocks.append(square)
        # Round the block: from the centreline sideways past it within the room's first half.
        shift = b + ROBOT_RADIUS + 1.0
        radius = bypass_radius(shift, f.room_length / 2 - b)
        features.append(
            Feature("block", tuple(mid), 0.0, width + 2 * f.room_widening, radius, 0, None)
        )

    rings = [ring, *blocks]
    start_xy = points[0] + START_BACK * _unit(headings[0])
    end_dir = _unit(headings[-1])
    centre = points[-1] - half * end_dir
    t = width / 4  # a square of side width / 2, its corners inside the corridor
    target = [centre[0] - t, centre[1] - t, centre[0] + t, centre[1] + t]
    r = lambda v: round(float(v), DECIMALS)  # noqa: E731
    walls = [[[r(x), r(y)] for x, y in rg] for rg in rings]
    for rg in walls:
        rg[-1] = list(rg[0])
    if any(not (f.margin <= c <= f.world_size - f.margin) for rg in walls for v in rg for c in v):
        return None  # outside the world, or nearer its edge than the margin
    features = [
        dataclasses.replace(
            ft, at=(r(ft.at[0]), r(ft.at[1])), width=r(ft.width), angle_deg=r(ft.angle_deg)
        )
        for ft in features
    ]
    raw = {
        "walls": walls,
        "start": [r(start_xy[0]), r(start_xy[1]), r(math.degrees(headings[0]) % 360)],
        "target": [r(v) for v in target],
        "world_size": f.world_size,
    }
    return raw, features


def _segment_distance(p0, p1, q0, q1) -> float:
    """Least distance between segments p0-p1 and q0-q1 (0 where they cross or touch): the
    layouts' own checks (``segments_touch``, ``wall_distance``), for two segments."""
    p, q = np.array([[*p0, *p1]]), np.array([[*q0, *q1]])
    if segments_touch(p, q)[0, 0]:
        return 0.0
    return float(
        min(wall_distance(np.array([p0, p1]), q).min(), wall_distance(np.array([q0, q1]), p).min())
    )
