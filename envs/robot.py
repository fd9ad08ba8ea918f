"""The robot of MAZES.md as numbers: its disk, its ray sensors, its time step and the range
of its speed rate.

The layout checks (a start clear of the walls, a step that fits the world), the physics,
the level generator and the pictures all read them here, so that each is written once and
the layout and the physics need not import each other.
"""

from __future__ import annotations

import math

ROBOT_RADIUS = 10.0  # MAZES.md "Robot": a disk of radius 10.
N_RAYS = 25
RAY_RANGE = 50.0
RAY_FAN = math.pi / 2  # rays at theta + linspace(-90deg, +90deg, 25)
DT = 0.1
SPEED_RATE_MIN = 0.4  # u = -1 -> 0.4 v0; u = +1 -> 1.4 v0
SPEED_RATE_SPAN = 1.0
SPEED_RATE_MAX = SPEED_RATE_MIN + SPEED_RATE_SPAN
