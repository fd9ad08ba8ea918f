"""A run's checkpoint: what it holds, writing it atomically, reading it safely.

A checkpoint is data, never code: it holds tensors, plain containers (dicts, lists, tuples,
strings, numbers) and numpy's RNG state (one uint32 array), and it is read with
``torch.load(weights_only=True)`` with exactly that numpy array allowed, so a shared run
directory can be evaluated or resumed without running anything from its files. A file that
needs more is refused, naming it.

What it holds (``checkpoint_payload``): the agent's state, the run's counters (as
``RunCounters.to_dict``), the RNG states, the typed settings (``dataclasses.asdict`` of the
run's config), where each robot is mid-episode (``robots``; checkpoints before it held none),
and the run's record: the resolved config, the world, the code and the observation width.
"""

from __future__ import annotations

import io
import os
import pickle
from pathlib import Path

import numpy as np
import torch

try:  # numpy 2
    from numpy._core.multiarray import _reconstruct
except ImportError:  # numpy 1.26
    from numpy.core.multiarray import _reconstruct

from mdac.record.counters import RunCounters

# Beyond tensors and plain containers, a checkpoint holds numpy's RNG state: an array of
# uint32. These rebuild such an array (and nothing that could call other code).
_NUMPY_ARRAY = [_reconstruct, np.ndarray, np.dtype, type(np.dtype(np.uint32))]
_RUN_KEYS = ("agent", "counters", "rng", "settings")


class CheckpointError(ValueError):
    """A checkpoint that cannot be read, or that would need code to be read."""


def checkpoint_payload(
    agent: dict, counters: RunCounters, rng: dict, settings: dict, record: dict, robots: dict
) -> dict:
    """``record``: ``config`` (the resolved config, or None), ``world``, ``code``, ``obs_dim``;
    ``robots``: where each robot is, mid-episode (the env's state and the episodes' sums)."""
    return {
        "agent": agent,
        "counters": counters.to_dict(),
        "rng": rng,
        "settings": settings,
        "robots": robots,
        **record,
    }


def save_checkpoint(path: Path, payload: dict) -> None:
    """Atomic: a kill (or a full disk) mid-write leaves the previous checkpoint intact."""
    tmp = path.with_suffix(".tmp")
    buffer = io.BytesIO()  # serialised in memory, written by Python: a failed write has errno
    torch.save(payload, buffer)
    try:
        with tmp.open("wb") as f:
            f.write(buffer.getbuffer())
    except OSError as err:
        tmp.unlink(missing_ok=True)
        raise OSError(
            err.errno,
            f"could not write the checkpoint {path} ({err.strerror}); the previous one is kept",
        ) from err
    os.replace(tmp, path)


def read_checkpoint(path: str | Path, mmap: bool = False) -> dict:
    """A run's checkpoint, read as data (on the CPU: RNG states must be CPU tensors);
    ``mmap``: tensors mapped from the file, read only where used (the replay memory not)."""
    path = Path(path)
    try:
        with torch.serialization.safe_globals(_NUMPY_ARRAY):
            state = torch.load(path, weights_only=True, map_location="cpu", mmap=mmap)
    except pickle.UnpicklingError as err:
        # A global the weights-only unpickler will not call (os.system, a class...): named in
        # its message. Anything else it cannot parse is a damaged file.
        unsupported = [line.strip() for line in str(err).splitlines() if "GLOBAL" in line]
        if not unsupported:
            raise CheckpointError(f"{path} is not a readable checkpoint (corrupt: {err})") from None
        first = unsupported[0]
        raise CheckpointError(
            f"{path} is refused: it holds more than tensors, plain containers and numpy's RNG "
            f"state, and reading it would run code from the file ({first})"
        ) from None
    except (EOFError, RuntimeError, OSError, ValueError) as err:
        raise CheckpointError(
            f"{path} is not a readable checkpoint (empty, truncated or corrupt: "
            f"{type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''})"
        ) from None
    missing = [k for k in _RUN_KEYS if not isinstance(state, dict) or k not in state]
    if missing:
        raise CheckpointError(f"{path} is not a training run's checkpoint (no {missing})")
    return state


def counters_of(state: dict) -> RunCounters:
    """The counters a checkpoint holds, typed (of any release's checkpoint)."""
    return RunCounters.from_dict(state["counters"], state.get("code"))
