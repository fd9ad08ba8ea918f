"""Drawing the maze, kept apart from the simulation: Pillow for frames, imageio for videos.

Frames show what the paper's figures show: walls, the target, the robot disk, its heading
and its 25 rays cut at the first wall. Headless: no display, no window toolkit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from envs.layout import MazeLayout
from envs.robot import N_RAYS, RAY_FAN, RAY_RANGE, ROBOT_RADIUS

WALL = (20, 20, 20)
TARGET = (120, 200, 120)
ROBOT = (40, 90, 200)
HEADING = (250, 250, 250)
RAY = (230, 120, 110)
ROUTE = (200, 60, 40)
MARGIN = 15.0  # world units around the walls' bounding box


class _View:
    """World -> pixel transform on the walls' bounding box, y up in the world."""

    def __init__(self, layout: MazeLayout, size: int):
        pts = np.concatenate(layout.walls)
        self.lo = pts.min(0) - MARGIN
        span = pts.max(0) + MARGIN - self.lo
        self.scale = size / span.max()
        self.width, self.height = (int(round(v)) for v in span * self.scale)

    def __call__(self, x: float, y: float) -> tuple[float, float]:
        return (x - self.lo[0]) * self.scale, self.height - (y - self.lo[1]) * self.scale


def _draw_maze(layout: MazeLayout, size: int) -> tuple[Image.Image, ImageDraw.ImageDraw, _View]:
    view = _View(layout, size)
    image = Image.new("RGB", (view.width, view.height), (255, 255, 255))
    draw = ImageDraw.Draw(image)
    x0, y0, x1, y1 = layout.target
    (px0, py1), (px1, py0) = view(x0, y0), view(x1, y1)
    draw.rectangle([px0, py0, px1, py1], fill=TARGET)
    width = max(2, int(round(2 * view.scale)))
    for ring in layout.walls:
        draw.line([view(x, y) for x, y in ring], fill=WALL, width=width, joint="curve")
    return image, draw, view


def render_frame(
    layout: MazeLayout,
    state: Sequence[float],
    readings: Sequence[float] | None = None,
    size: int = 500,
    route: Sequence[Sequence[float]] | None = None,
) -> np.ndarray:
    """An (H, W, 3) uint8 picture of one robot; ``state`` is (x, y, theta, ...).

    ``readings`` (normalized, 25) draws the rays; ``route`` ((T, 2) positions) the path so far.
    """
    image, draw, view = _draw_maze(layout, size)
    x, y, theta = (float(v) for v in state[:3])
    if route is not None and len(route) > 1:
        draw.line([view(px, py) for px, py in route], fill=ROUTE, width=2)
    if readings is not None:
        for k, reading in enumerate(readings[:N_RAYS]):
            angle = theta - RAY_FAN + k * (2 * RAY_FAN / (N_RAYS - 1))
            d = float(reading) * RAY_RANGE
            draw.line(
                [view(x, y), view(x + d * math.cos(angle), y + d * math.sin(angle))], fill=RAY
            )
    cx, cy = view(x, y)
    r = ROBOT_RADIUS * view.scale
    draw.ellipse([cx - r, cy - r, cx + r, cy + r], fill=ROBOT)
    hx, hy = view(x + ROBOT_RADIUS * math.cos(theta), y + ROBOT_RADIUS * math.sin(theta))
    draw.line([(cx, cy), (hx, hy)], fill=HEADING, width=max(1, int(round(view.scale))))
    return np.asarray(image)


def frame_extent(layout: MazeLayout, size: int = 500) -> tuple[float, float, float, float]:
    """The world coordinates ``render_frame``'s picture spans, (x_min, x_max, y_min, y_max):
    what a plot takes to draw it on the world's axes (matplotlib's ``imshow(extent=...)``)."""
    view = _View(layout, size)
    (x0, y0), (x1, y1) = view.lo, view.lo + np.array([view.width, view.height]) / view.scale
    return float(x0), float(x1), float(y0), float(y1)


def render_layout(layout: MazeLayout, size: int = 500) -> np.ndarray:
    """The maze with the robot at its start pose and its start readings."""
    from envs.physics import MazePhysics

    physics = MazePhysics(layout)
    readings = physics.observe(physics.start_state[None])[0, :N_RAYS].numpy()
    x, y, heading = layout.start
    return render_frame(layout, (x, y, math.radians(heading)), readings, size=size)


def save_episode(frames: Sequence[np.ndarray], path: str | Path, fps: int = 10) -> Path:
    """Write frames as a GIF (Pillow) or MP4 (ffmpeg via imageio-ffmpeg), by the suffix."""
    import imageio.v2 as imageio

    path = Path(path)
    if not frames:
        raise ValueError("save_episode needs at least one frame")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".gif":
        imageio.mimsave(path, list(frames), duration=1000 / fps, loop=0)
    elif path.suffix == ".mp4":
        # libx264 wants even sizes: pad by one pixel where needed.
        h, w = frames[0].shape[:2]
        pad = ((0, h % 2), (0, w % 2), (0, 0))
        even = [np.pad(f, pad, mode="edge") for f in frames]
        imageio.mimsave(path, even, fps=fps, codec="libx264", macro_block_size=1)
    else:
        raise ValueError(
            f"save_episode: unsupported video suffix {path.suffix!r} (use .gif or .mp4)"
        )
    return path
