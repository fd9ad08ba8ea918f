"""The modules' replay memories, both kinds side by side: a TorchRL ``ReplayBuffer`` per
module (the reference path) and one stacked table of every module of every seed (the
stacked path). Both are uniform with replacement over a ring of ``learner.buffer_size``
transitions; what goes in is ``mdac.agents.storage``'s rule.

The stacked memory is written here rather than taken from TorchRL on purpose: a
``ReplayBuffer`` has one write cursor, and MDAC's speed worker stores a different number of
transitions per seed each step, so S x K separate ``ReplayBuffer``s would be needed, i.e.
S x K extend and sample calls per step (0.1-0.2 ms each, measured). Its semantics are
TorchRL's ``LazyTensorStorage`` + ``RandomSampler`` (cyclic overwrite, uniform with
replacement), which the reference path (``train.stacked=false``) uses itself.
"""

from __future__ import annotations

import torch
from torchrl.data import LazyTensorStorage, ReplayBuffer
from torchrl.data.replay_buffers import RandomSampler

from mdac.config import LearnerConfig


def module_buffer(config: LearnerConfig, device) -> ReplayBuffer:
    """One module's memory on the reference path: TorchRL's, sampled ``batch_size`` at a time."""
    return ReplayBuffer(
        storage=LazyTensorStorage(config.buffer_size, device=device),
        sampler=RandomSampler(),
        batch_size=config.batch_size,
    )


class StackedMemory:
    """Every module's replay memory for every seed: ring buffers as one (S, K, capacity, F)
    table, a transition per row (so a step's writes and a batch's reads are one index each)."""

    def __init__(self, seeds: int, modules: int, capacity: int, obs_dim: int, device):
        widths = {
            "observation": obs_dim,
            "action": 1,
            "reward": 1,
            "next_observation": obs_dim,
            "terminated": 1,
        }
        self.table = torch.zeros(seeds, modules, capacity, sum(widths.values()), device=device)
        self.slices, start = {}, 0
        for name, width in widths.items():
            self.slices[name] = slice(start, start + width)
            start += width
        self.data = {name: self.table[..., sl] for name, sl in self.slices.items()}  # views
        self.capacity = capacity
        self.cursor = torch.zeros(seeds, modules, dtype=torch.int64, device=device)
        self.size = torch.zeros(seeds, modules, dtype=torch.int64, device=device)

    def extend(self, rows: dict[str, torch.Tensor], mask: torch.Tensor) -> None:
        """``rows``: per field (S, E, ...) with ``action`` and ``reward`` (S, E, K) (each
        module's own); ``mask`` (S, K, E): which robot's transition each module stores."""
        seeds, modules, robots = mask.shape
        s, k, e = mask.nonzero(as_tuple=True)
        if s.numel() == 0:
            return
        shared = lambda x: x.unsqueeze(2).expand(seeds, robots, modules, x.shape[-1])  # noqa: E731
        transitions = torch.cat(
            [
                shared(rows["observation"]),
                rows["action"].unsqueeze(-1),
                rows["reward"].unsqueeze(-1),
                shared(rows["next_observation"]),
                shared(rows["terminated"].to(self.table.dtype)),
            ],
            -1,
        )  # (S, E, K, F)
        rank = (mask.cumsum(-1) - 1)[s, k, e]  # order within this step, as an extend writes
        slot = (s * modules + k) * self.capacity + (self.cursor[s, k] + rank) % self.capacity
        self.table.view(-1, self.table.shape[-1])[slot] = transitions[s, e, k]
        count = mask.sum(-1)
        self.cursor = (self.cursor + count) % self.capacity
        self.size = (self.size + count).clamp_max(self.capacity)

    def indices(self, uniform: torch.Tensor) -> torch.Tensor:
        """``uniform`` (S, K, B) in [0, 1) -> slots (S, K, B) of each memory's filled part."""
        size = self.size.unsqueeze(-1)
        return (uniform.double() * size).long().clamp(max=(size - 1).clamp_min(0))

    def sample(self, uniform: torch.Tensor) -> dict[str, torch.Tensor]:
        """``uniform`` (S, K, B) in [0, 1) -> batches (S*K, B, ...), uniform with replacement."""
        seeds, modules, batch = uniform.shape
        index = self.indices(uniform)
        base = torch.arange(seeds * modules, device=index.device).view(seeds, modules, 1)
        flat = (base * self.capacity + index).reshape(-1)
        rows = self.table.view(-1, self.table.shape[-1])[flat].view(seeds * modules, batch, -1)
        out = {name: rows[..., sl] for name, sl in self.slices.items()}
        out["terminated"] = out["terminated"] > 0.5
        return out

    def state_dict(self) -> dict:
        return {"table": self.table, "cursor": self.cursor, "size": self.size}

    def load_state_dict(self, state: dict) -> None:
        self.table.copy_(state["table"])
        self.cursor = state["cursor"].to(self.cursor.device)
        self.size = state["size"].to(self.size.device)
