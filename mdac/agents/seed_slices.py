"""A stacked agent's state cut into the seeds of each job, and put back together.

Jobs trained together (a group of the batched launcher, or one job alone) share one stack
of seeds; each job's checkpoint holds only its own seeds' state, exactly the state a stacked
agent of those seeds alone would hold, so a job resumes alone or in another group. Every
part of ``StackedAgent.state_dict`` is per seed along its first axis: a tensor whose first
dimension is the stack's size, or a list with one entry per seed (episode counts, the
random generators' states); what is not (a stream's step, shared by every seed of a stack)
is kept as it is, and must agree where states are put together.

A reference-path agent (one seed, TorchRL's own parts) has no stack: its state passes whole.
"""

from __future__ import annotations

import torch


def _is_per_seed(value, size: int) -> bool:
    if isinstance(value, torch.Tensor):
        return value.dim() > 0 and value.shape[0] == size
    return isinstance(value, list) and len(value) == size


def slice_seeds(state, offset: int, n: int, size: int):
    """The part of ``state`` (a stacked agent's, of ``size`` seeds) of seeds offset .. +n."""
    if n == size:
        return state
    if isinstance(state, dict):
        return {k: slice_seeds(v, offset, n, size) for k, v in state.items()}
    if _is_per_seed(state, size):
        part = state[offset : offset + n]
        # A copy that owns its elements: torch.save writes a view's whole storage, so a
        # view would put every job's memory into each job's checkpoint.
        return part.clone() if isinstance(part, torch.Tensor) else part
    if isinstance(state, torch.Tensor) and state.dim() > 0:
        raise ValueError(f"a state tensor of shape {tuple(state.shape)} is not per seed of {size}")
    return state


def take_seeds(state, indices: list[int], size: int):
    """The part of ``state`` (of ``size`` seeds) of the seeds ``indices``, in that order:
    ``slice_seeds`` where they are one run of seeds, else their slices put together."""
    if indices == list(range(indices[0], indices[0] + len(indices))):
        return slice_seeds(state, indices[0], len(indices), size)
    return concat_seeds([slice_seeds(state, i, 1, size) for i in indices], [1] * len(indices))


def concat_seeds(states: list, sizes: list[int], shared_from: int | None = None):
    """The state of one stack from its jobs' states (``slice_seeds``' inverse); ``sizes``:
    each job's seeds. Shared values (a stream's step) must agree, unless ``shared_from``
    names the state whose shared values hold for all (a job's seeds that left its stack
    earlier, frozen, put back beside those that trained on: ``mdac.training.run``)."""
    if len(states) == 1:
        return states[0]
    first = states[0]
    if isinstance(first, dict):
        return {k: concat_seeds([s[k] for s in states], sizes, shared_from) for k in first}
    if all(_is_per_seed(s, n) for s, n in zip(states, sizes, strict=True)):
        if isinstance(first, torch.Tensor):
            return torch.cat(states)
        return [x for s in states for x in s]
    if shared_from is not None:
        return states[shared_from]
    if any(s != first for s in states):
        raise ValueError(f"jobs that differ in a shared value ({states}) cannot train together")
    return first


def seeds_on(state, device):
    """``state`` with every tensor on ``device`` (a seed's part kept off the training device
    while it waits outside the stack: ``mdac.training.run.LeftSeed``)."""
    if isinstance(state, dict):
        return {k: seeds_on(v, device) for k, v in state.items()}
    if isinstance(state, torch.Tensor):
        return state.to(device)
    return state
