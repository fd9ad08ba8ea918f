"""Shared fixtures: layout files written to a temporary directory, logging quiet."""

from __future__ import annotations

import pytest


@pytest.fixture
def write_layout(tmp_path):
    """Write a layout YAML (maze1's by default, with fields replaced) and return its path."""

    def write(name: str = "custom", **fields) -> str:
        base = {
            "walls": "[[[20, 20], [60, 20], [60, 160], [300, 160], [300, 200], [20, 200], [20, 20]]]",
            "start": "[40, 40, 90]",
            "target": "[260, 160, 300, 200]",
            "settings": "{step_reward: 0.001, collision_reward: -1.0, success_divisor: 700, "
            "max_steps: 1000, v0: 40.0, pose_in_obs: false, max_turn_deg: 5}",
        }
        base.update(fields)
        text = "\n".join(f"{k}: {v}" for k, v in base.items() if v is not None) + "\n"
        path = tmp_path / f"{name}.yaml"
        path.write_text(text)
        return str(path)

    return write
