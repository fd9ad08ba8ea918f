"""A run's checkpoint: what it holds, writing it atomically, reading it safely, and the
checks before a run continues from one (the same run, in the same world). The RNG states
travel with it, so a resumed run goes on exactly as if it had never stopped.

A checkpoint is data, never code: it holds tensors, plain containers (dicts, lists, tuples,
strings, numbers) and numpy's RNG state (one uint32 array), and it is read with
``torch.load(weights_only=True)`` with exactly that numpy array allowed, so a shared run
directory can be evaluated or resumed without running anything from its files. A file that
needs more is refused, naming it.
"""

from __future__ import annotations

import dataclasses
import io
import logging
import os
import pickle
import random
from pathlib import Path

import numpy as np
import torch

from mdac.compat import stored_config
from mdac.config import RunConfig, identity_keys, select
from mdac.training.provenance import world_changes

log = logging.getLogger(__name__)

CHECKPOINT = "checkpoint.pt"
try:  # numpy 2
    from numpy._core.multiarray import _reconstruct
except ImportError:  # numpy 1.26
    from numpy.core.multiarray import _reconstruct
# Beyond tensors and plain containers, a checkpoint holds numpy's RNG state: an array of
# uint32. These rebuild such an array (and nothing that could call other code).
_NUMPY_ARRAY = [_reconstruct, np.ndarray, np.dtype, type(np.dtype(np.uint32))]
_RUN_KEYS = ("agent", "counters", "rng", "settings")


class CheckpointError(ValueError):
    """A checkpoint that cannot be read, or that would need code to be read."""


def rng_state() -> dict:
    return {
        "torch": torch.get_rng_state(),
        "cuda": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
        "numpy": np.random.get_state(),
        "python": random.getstate(),
    }


def set_rng_state(state: dict) -> None:
    torch.set_rng_state(state["torch"])
    if state["cuda"] is not None and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(state["cuda"])
    np.random.set_state(state["numpy"])
    random.setstate(state["python"])


def seed_everything(seed: int) -> None:
    torch.manual_seed(seed)
    np.random.seed(seed)
    random.seed(seed)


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


def load_resume_point(run_dir: Path, config: RunConfig, world: dict, resume: bool) -> dict | None:
    """The checkpoint to continue from (None: start fresh), once it is known to be the same
    run in the same world. Refuses to start over a run that exists unless ``resume``."""
    path = Path(run_dir) / CHECKPOINT
    if not path.exists():
        if resume:
            log.info("resume=true but no checkpoint in %s: starting fresh", run_dir)
        return None
    if not resume:
        raise FileExistsError(
            f"{run_dir} already holds a run (checkpoint.pt). Pass resume=true to continue it, "
            "or choose another directory with hydra.run.dir=..."
        )
    restored = read_checkpoint(path)  # load_state_dict copies to the device
    _check_same_run(restored["settings"], config)
    _check_same_world(restored.get("world"), world)
    return restored


def _check_same_run(saved: dict, config: RunConfig) -> None:
    """Both read as today's config (so keys added since fill in alike), then compared on
    the keys that make a run what it is (``identity_keys``)."""
    before, now = dataclasses.asdict(stored_config(saved)), dataclasses.asdict(config)
    changed = {}  # the leaf keys (noise.per_module.manager.sigma_init), not whole sections
    for key in identity_keys():
        old, new = _leaves(select(before, key), key), _leaves(select(now, key), key)
        changed |= {
            k: (old.get(k), new.get(k)) for k in old.keys() | new.keys() if old.get(k) != new.get(k)
        }
    if changed:
        detail = ", ".join(f"{k}: {a!r} -> {b!r}" for k, (a, b) in sorted(changed.items()))
        raise ValueError(
            f"resume=true with settings that differ from the checkpoint's: {detail} (what "
            "shaped the run so far stays; only budgets and intervals may change)"
        )


def _leaves(node, key: str) -> dict:
    """A config value as ``{dotted key: leaf}``."""
    if not (isinstance(node, dict) and node):
        return {key: node}
    out = {}
    for name, sub in node.items():
        out |= _leaves(sub, f"{key}.{name}")
    return out


def _check_same_world(saved: dict | None, now: dict) -> None:
    if saved is None:
        raise ValueError(
            "the checkpoint records no world (written before runs stored theirs): "
            "it cannot be resumed safely; start a new run"
        )
    changes = world_changes(saved, now)
    if changes:
        raise ValueError(
            f"resume=true in a different world than the checkpoint's ({saved['source']}): "
            + "; ".join(changes)
        )
