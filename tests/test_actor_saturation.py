"""scripts/actor_saturation.py reads a trained seed's actors and critics from its checkpoint
and measures, over its greedy episode, how saturated each actor's tanh is."""

from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path

import torch
from jobs import train_job

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
actor_saturation = importlib.import_module("actor_saturation")


def test_a_speed_actor_pushed_past_tanh_s_slope_reads_as_saturated_at_the_lowest_speed(tmp_path):
    """The same tiny two-seed mdac run (its second seed) twice: as trained, and with its speed actor's last bias moved to
    -50 in the checkpoint (every pre-activation far below -9: tanh is -1 and its slope 0 on
    every step of its greedy episode)."""
    run = tmp_path / "sweep" / "run"
    train_job(run, "method=mdac", "seeds=2", "train.episodes=2", "eval.interval=0")
    as_trained = tmp_path / "as_trained.json"
    assert actor_saturation.main([str(tmp_path / "sweep"), "--out", str(as_trained)]) == 0
    path = run / "checkpoint.pt"
    state = torch.load(path, weights_only=False)
    speed = state["agent"]["params"]["actor"]
    k = ["manager", "steer", "speed"].index("speed")
    speed["0.4.bias"][:, k] = -50.0  # both seeds'
    torch.save(state, path)
    pushed = tmp_path / "pushed.json"
    assert actor_saturation.main([str(tmp_path / "sweep"), "--out", str(pushed)]) == 0
    before, after = (json.loads(p.read_text())["run/seed1"] for p in (as_trained, pushed))
    assert after["speed"]["saturated_share"] == 1.0 and after["speed"]["mean_action"] == -1.0
    assert after["speed"]["mean_tanh_slope"] == 0.0
    assert before["speed"]["saturated_share"] < 1.0  # two episodes of training: not yet
    assert set(after) == {"method", "steps", "end", "manager", "steer", "speed"}
    assert after["method"] == "mdac" and after["steps"] >= 1
    assert 0.0 <= after["speed"]["critic_raises_share"] <= 1.0
