"""Per-episode accounting of a batch of robots: running sums per robot, a row for each
robot whose episode ended (the run writes it to episodes.csv: ``mdac.record``)."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase

from mdac.methods import GATE_KEY


class EpisodeTracker:
    """Running sums per robot; a row per robot whose episode ended."""

    def __init__(self, n_robots: int, device: torch.device | str = "cpu"):
        zeros = lambda: torch.zeros(n_robots, dtype=torch.float64, device=device)
        self.ret, self.steps, self.speed, self.acted = zeros(), zeros(), zeros(), zeros()

    def state_dict(self) -> dict[str, torch.Tensor]:
        """The sums of the episodes in progress (a checkpoint's: a resumed run finishes them)."""
        return {"return": self.ret, "steps": self.steps, "speed": self.speed, "acted": self.acted}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        for mine, key in ((self.ret, "return"), (self.steps, "steps"), (self.speed, "speed")):
            mine.copy_(state[key])
        self.acted.copy_(state["acted"])

    def add(self, steps: TensorDictBase) -> list[dict]:
        """``steps``: one env step of every robot, flat ``[n_robots]`` or as the Collector
        yields it, ``[n_robots, 1]``."""
        nxt = steps.get("next")
        self.ret += nxt.get("reward").reshape(-1).double()
        self.steps += 1
        self.speed += nxt.get("speed").reshape(-1).double()
        if GATE_KEY in steps.keys():
            self.acted += steps.get(GATE_KEY).reshape(-1).double()
        done = nxt.get("done").reshape(-1)
        if not done.any():
            return []
        rows = []
        success, collision = nxt.get("success").reshape(-1), nxt.get("collision").reshape(-1)
        for i in done.nonzero().flatten().tolist():
            n = self.steps[i].item()
            rows.append(
                {
                    "robot": i,
                    "return": self.ret[i].item(),
                    "steps": int(n),
                    "success": int(success[i]),
                    "collision": int(collision[i]),
                    "mean_speed": self.speed[i].item() / n,
                    "speed_worker_fraction": self.acted[i].item() / n,
                }
            )
            self.ret[i] = self.steps[i] = self.speed[i] = self.acted[i] = 0.0
        return rows
