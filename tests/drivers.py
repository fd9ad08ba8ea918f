"""Scripted drivers for tests: a known-good policy shows a simulator's mazes are solvable.

``reactive_steer`` is stateless, so a batched simulator can apply it row by row and match the
single-robot reference step for step.
"""

from __future__ import annotations

import numpy as np

N_RAYS = 25
_OFFSETS = np.linspace(-np.pi / 2, np.pi / 2, N_RAYS)  # ray 0 right, 12 ahead, 24 left
_SIN, _COS = np.sin(_OFFSETS), np.cos(_OFFSETS)
_NEAR = 0.8  # readings below this (40 units) push the robot away
_PUSH = 10.0  # strength of that push, in full-steer units per ray


def reactive_steer(readings: np.ndarray, max_turn_deg: float = 5.0) -> float:
    """Steer toward the open rays and away from near walls; returns a steer in [-1, 1].

    Attraction: the heading of the ray directions weighted by reading squared (smooth, so tiny
    perturbations of the readings move the steer only slightly, unlike picking the longest ray).
    Repulsion: every ray closer than ``_NEAR`` pushes sideways away from its side, in proportion
    to how close it is, which keeps the disk off inner corners at turns and centred in corridors.
    Extra entries (pose, speed) after the first 25 are ignored, so a whole observation works.
    """
    r = np.asarray(readings, dtype=np.float64)[:N_RAYS]
    w = r * r
    heading = np.arctan2(w @ _SIN, w @ _COS)
    push = np.clip((_NEAR - r) / _NEAR, 0.0, None) @ _SIN
    return float(np.clip(heading / np.radians(max_turn_deg) - _PUSH * push, -1.0, 1.0))
