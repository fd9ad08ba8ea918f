"""Plain float64 numpy implementation of the maze world of ``shared/spec/MAZES.md``, one robot.

This module is an oracle and a benchmark baseline, not used by the simulator: tests compare the
fast batched torch simulator against it, and benchmarks time it as the "plain single-robot numpy
loop". It is written to be obviously correct first (float64, no batching, no caching beyond the
wall arrays); numpy only vectorizes over rays x wall segments.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

TWO_PI = 2.0 * math.pi

LAYOUT_DIR = Path(__file__).parent / "layouts"


def _spec_layout(name: str) -> dict:
    """A shipped maze as this oracle takes it, read from its layout file (the one home of a
    maze's geometry; tests/test_layouts.py pins the files to the worlds checked against
    MAZES.md by their digests). Read with yaml alone, not with ``envs.layout``'s loader: the
    oracle shares no code with the simulator it checks. Rings lose their closing vertex."""
    raw = yaml.safe_load((LAYOUT_DIR / f"{name}.yaml").read_text())
    walls = [
        [tuple(v) for v in (ring[:-1] if ring[0] == ring[-1] else ring)] for ring in raw["walls"]
    ]
    return {
        "walls": walls,
        "start": tuple(float(c) for c in raw["start"]),
        "target": tuple(float(c) for c in raw["target"]),
        **raw["settings"],
    }


LAYOUTS: dict[str, dict] = {name: _spec_layout(name) for name in ("maze1", "maze2", "maze3")}


def _cross(ax, ay, bx, by):
    """2D cross product, elementwise; the sign says on which side b lies of a."""
    return ax * by - ay * bx


def _point_segment_distance(px, py, ax, ay, ex, ey):
    """Distance from points (px, py) to segments a -> a + e, broadcasting; e may be zero."""
    len2 = ex * ex + ey * ey
    safe = np.where(len2 > 0.0, len2, 1.0)
    s = np.clip(((px - ax) * ex + (py - ay) * ey) / safe, 0.0, 1.0)
    s = np.where(len2 > 0.0, s, 0.0)
    return np.hypot(px - (ax + s * ex), py - (ay + s * ey))


def _wrap(theta: float) -> float:
    """Wrap into [0, 2pi); float ``%`` can return exactly 2pi for tiny negative inputs."""
    theta = theta % TWO_PI
    return 0.0 if theta >= TWO_PI else theta


class ReferenceMaze:
    """One robot in one maze, stepped exactly as the spec says (see the module docstring)."""

    def __init__(
        self,
        walls,
        start,
        target,
        *,
        step_reward,
        collision_reward,
        success_divisor,
        max_steps,
        v0,
        pose_in_obs,
        speed_control=False,
        world_size=500.0,
        n_rays=25,
        ray_range=50.0,
        radius=10.0,
        dt=0.1,
        max_turn_deg,
    ):
        segments = []
        for polygon in walls:
            pts = np.asarray(polygon, dtype=np.float64)
            segments.append(np.concatenate([pts, np.roll(pts, -1, axis=0)], axis=1))
        seg = np.concatenate(segments, axis=0)  # (n_walls, 4): ax, ay, bx, by
        self._ax, self._ay = seg[:, 0], seg[:, 1]
        self._ex, self._ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
        self.start = tuple(float(v) for v in start)
        self.target = tuple(float(v) for v in target)
        self.step_reward = float(step_reward)
        self.collision_reward = float(collision_reward)
        self.success_divisor = float(success_divisor)
        self.max_steps = int(max_steps)
        self.v0 = float(v0)
        self.pose_in_obs = bool(pose_in_obs)
        self.speed_control = bool(speed_control)
        self.world_size = float(world_size)
        self.ray_range = float(ray_range)
        self.radius = float(radius)
        self.dt = float(dt)
        self.max_turn = math.radians(max_turn_deg)
        self.ray_offsets = np.linspace(-math.pi / 2, math.pi / 2, int(n_rays))
        self.reset()

    @classmethod
    def from_name(cls, name: str, **overrides) -> ReferenceMaze:
        """Build a spec maze by name; ``overrides`` replace any layout or keyword setting."""
        settings = {**LAYOUTS[name], **overrides}
        return cls(settings.pop("walls"), settings.pop("start"), settings.pop("target"), **settings)

    def reset(self) -> np.ndarray:
        """Put the robot at the start pose with speed v0 and step count 0."""
        self.x, self.y = self.start[0], self.start[1]
        self.theta = _wrap(math.radians(self.start[2]))
        self.speed = self.v0
        self.steps = 0
        return self.observation()

    def readings(self) -> np.ndarray:
        """The normalized ray readings at the current pose: first wall crossing / range."""
        angles = self.theta + self.ray_offsets
        dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]  # (rays, 1)
        ox, oy = self._ax - self.x, self._ay - self.y  # (walls,)
        denom = _cross(dx, dy, self._ex, self._ey)  # (rays, walls)
        parallel = denom == 0.0
        safe = np.where(parallel, 1.0, denom)
        t = _cross(ox, oy, self._ex, self._ey) / safe  # distance along the (unit) ray
        s = _cross(ox, oy, dx, dy) / safe  # position on the wall segment
        hit = ~parallel & (t >= 0.0) & (s >= 0.0) & (s <= 1.0)
        dist = np.where(hit, t, np.inf).min(axis=1)
        return np.minimum(dist, self.ray_range) / self.ray_range

    def observation(self) -> np.ndarray:
        """Readings, then the normalized pose and speed when the maze puts them in."""
        obs = self.readings()
        if self.pose_in_obs:
            pose = [
                self.x / self.world_size,
                self.y / self.world_size,
                self.theta / TWO_PI,
                self.speed / (1.4 * self.v0),
            ]
            obs = np.concatenate([obs, np.asarray(pose)])
        return obs

    def wall_distance(self, x, y) -> float:
        """Minimum distance from the point (x, y) to any wall segment."""
        d = _point_segment_distance(float(x), float(y), self._ax, self._ay, self._ex, self._ey)
        return float(d.min())

    def _sweep_distance(self, x0, y0, x1, y1) -> float:
        """Minimum distance between the move segment p0 -> p1 and any wall segment.

        Two segments either cross (distance 0) or are closest at an endpoint of one of them;
        collinear overlaps put an endpoint on the other segment, so only crossings need solving.
        """
        mx, my = x1 - x0, y1 - y0
        ax, ay, ex, ey = self._ax, self._ay, self._ex, self._ey
        d = np.minimum.reduce(
            [
                _point_segment_distance(x0, y0, ax, ay, ex, ey),
                _point_segment_distance(x1, y1, ax, ay, ex, ey),
                _point_segment_distance(ax, ay, x0, y0, mx, my),
                _point_segment_distance(ax + ex, ay + ey, x0, y0, mx, my),
            ]
        )
        denom = _cross(mx, my, ex, ey)
        safe = np.where(denom == 0.0, 1.0, denom)
        u = _cross(ax - x0, ay - y0, ex, ey) / safe  # position on the move
        s = _cross(ax - x0, ay - y0, mx, my) / safe  # position on the wall
        cross = (denom != 0.0) & (u >= 0.0) & (u <= 1.0) & (s >= 0.0) & (s <= 1.0)
        return float(np.where(cross, 0.0, d).min())

    def step(
        self, steer: float, speed_cmd: float | None = None
    ) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Advance one step; returns obs, reward, terminated, truncated, info."""
        self.steps += 1
        if self.speed_control and speed_cmd is not None:
            u = min(max(float(speed_cmd), -1.0), 1.0)
            self.speed = self.v0 * (0.4 + 0.5 * (u + 1.0))
        steer = min(max(float(steer), -1.0), 1.0)
        self.theta = _wrap(self.theta + steer * self.max_turn)
        nx = self.x + self.speed * self.dt * math.cos(self.theta)
        ny = self.y + self.speed * self.dt * math.sin(self.theta)
        collision = self._sweep_distance(self.x, self.y, nx, ny) < self.radius
        success = False
        truncated = False
        if collision:
            terminated, reward = True, self.collision_reward
        else:
            self.x, self.y = nx, ny
            x_min, y_min, x_max, y_max = self.target
            success = x_min <= nx <= x_max and y_min <= ny <= y_max
            if success:
                terminated, reward = True, -self.steps / self.success_divisor
            else:
                terminated, reward = False, self.step_reward
                truncated = self.steps >= self.max_steps
        info = {
            "x": self.x,
            "y": self.y,
            "theta": self.theta,
            "speed": self.speed,
            "success": success,
            "collision": collision,
            "steps": self.steps,
        }
        return self.observation(), reward, terminated, truncated, info
