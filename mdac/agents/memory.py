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
    table, a transition per row (so a step's writes and a batch's reads are one index each).

    Each memory has one row more after its ring, a scratch row, never sampled nor saved: the
    transitions a module does not store this step are written there, so a step's write has
    a shape that depends on the robots only (no ``nonzero``, no sync) and compiles with the
    update (``StackedAgent.store_and_update``). ``write`` and ``sample_rows`` are the whole
    rule, as functions of tensors; the methods here apply them to this memory."""

    def __init__(self, seeds: int, modules: int, capacity: int, obs_dim: int, device):
        widths = {
            "observation": obs_dim,
            "action": 1,
            "reward": 1,
            "next_observation": obs_dim,
            "terminated": 1,
        }
        self.rows = torch.zeros(seeds, modules, capacity + 1, sum(widths.values()), device=device)
        self.table = self.rows[:, :, :capacity]  # the rings, without the scratch rows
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
        self.cursor, self.size = write(self.rows, self.cursor, self.size, rows, mask)

    def indices(self, uniform: torch.Tensor) -> torch.Tensor:
        """``uniform`` (S, K, B) in [0, 1) -> slots (S, K, B) of each memory's filled part."""
        return indices(self.size, uniform)

    def sample(self, uniform: torch.Tensor) -> dict[str, torch.Tensor]:
        """``uniform`` (S, K, B) in [0, 1) -> batches (S*K, B, ...), uniform with replacement."""
        return sample_rows(self.rows, self.size, uniform, self.slices)

    def state_dict(self) -> dict:
        # A copy of the rings alone: torch.save writes a view's whole storage.
        return {"table": self.table.clone(), "cursor": self.cursor, "size": self.size}

    def load_state_dict(self, state: dict) -> None:
        self.table.copy_(state["table"])
        self.cursor = state["cursor"].to(self.cursor.device)
        self.size = state["size"].to(self.size.device)


def write(
    rows: torch.Tensor,
    cursor: torch.Tensor,
    size: torch.Tensor,
    fields: dict[str, torch.Tensor],
    mask: torch.Tensor,
) -> tuple[torch.Tensor, torch.Tensor]:
    """One step's transitions into the memories ``rows`` (S, K, capacity + 1, F), in place:
    module k of seed s stores robot e's where ``mask[s, k, e]``, in robot order from its
    ``cursor``, overwriting the oldest (a ring); the rest go to the scratch row. ``fields``
    as ``StackedMemory.extend``'s. Returns the new cursor and size (S, K)."""
    seeds, modules, robots = mask.shape
    capacity, width = rows.shape[2] - 1, rows.shape[3]
    shared = lambda x: x.unsqueeze(2).expand(seeds, robots, modules, x.shape[-1])  # noqa: E731
    transitions = torch.cat(
        [
            shared(fields["observation"]),
            fields["action"].unsqueeze(-1),
            fields["reward"].unsqueeze(-1),
            shared(fields["next_observation"]),
            shared(fields["terminated"].to(rows.dtype)),
        ],
        -1,
    )  # (S, E, K, F)
    rank = mask.cumsum(-1) - 1  # order within this step, as an extend writes
    slot = torch.where(mask, (cursor.unsqueeze(-1) + rank) % capacity, capacity)
    memory = torch.arange(seeds * modules, device=rows.device).view(seeds, modules, 1)
    flat = (memory * (capacity + 1) + slot).reshape(-1)  # (S*K*E,) seed, module, robot
    rows.view(-1, width)[flat] = transitions.transpose(1, 2).reshape(-1, width)
    count = mask.sum(-1)
    return (cursor + count) % capacity, (size + count).clamp_max(capacity)


def indices(size: torch.Tensor, uniform: torch.Tensor) -> torch.Tensor:
    """``uniform`` (S, K, B) in [0, 1) -> slots (S, K, B) of each memory's filled part."""
    size = size.unsqueeze(-1)
    return (uniform.double() * size).long().clamp(max=(size - 1).clamp_min(0))


def sample_rows(
    rows: torch.Tensor, size: torch.Tensor, uniform: torch.Tensor, slices: dict[str, slice]
) -> dict[str, torch.Tensor]:
    """Batches (S*K, B, ...) per field of the memories ``rows``, at ``uniform``'s slots."""
    seeds, modules, batch = uniform.shape
    index = indices(size, uniform)
    stride = rows.shape[2]  # capacity + 1
    memory = torch.arange(seeds * modules, device=index.device).view(seeds, modules, 1)
    flat = (memory * stride + index).reshape(-1)
    picked = rows.view(-1, rows.shape[-1])[flat].view(seeds * modules, batch, -1)
    out = {name: picked[..., sl] for name, sl in slices.items()}
    out["terminated"] = out["terminated"] > 0.5
    return out
