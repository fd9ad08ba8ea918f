"""One process per run directory: an exclusive lock held for the run's life.

Two processes appending to one run's CSVs and overwriting each other's checkpoints produce
a record that looks fine and is wrong (episodes twice, interleaved). ``fcntl.flock`` is
released by the kernel when its holder exits in any way, SIGKILL included, so a lock left
by a killed run never blocks the next one; the pid in the file is only for the message.
Not re-entrant: a run is started in one place (``mdac.training.start.start_run``), and a
second take of the lock, in this process or another, is refused.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from pathlib import Path

from mdac.record.directory import LOCK


class RunDirectoryBusy(RuntimeError):
    """Another live process is training in this run directory."""


@contextlib.contextmanager
def run_lock(run_dir: str | Path):
    run_dir = Path(run_dir).resolve()
    created = not run_dir.exists()
    run_dir.mkdir(parents=True, exist_ok=True)
    f = (run_dir / LOCK).open("a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        holder = f.read().strip() or "unknown"
        f.close()
        who = "this process" if holder == str(os.getpid()) else "another training process"
        raise RunDirectoryBusy(
            f"{run_dir} is in use by {who} (pid {holder}); wait for it to finish or stop it, "
            "or choose another directory with hydra.run.dir=..."
        ) from None
    f.seek(0)
    f.truncate()
    f.write(str(os.getpid()))
    f.flush()
    try:
        yield
    finally:
        fcntl.flock(f, fcntl.LOCK_UN)
        f.close()
        # A job refused under the lock (a bad layout, a resume of another run) leaves no
        # directory behind that it made only to hold the lock.
        if created and {p.name for p in run_dir.iterdir()} == {LOCK}:
            (run_dir / LOCK).unlink(missing_ok=True)
            run_dir.rmdir()
