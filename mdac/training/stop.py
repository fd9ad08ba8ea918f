"""A stop asked for by a signal: SIGTERM (what SLURM and most schedulers send before a
kill) or SIGINT (Ctrl-C) lets the loop finish its step, checkpoint every unfinished job
and leave by ``Stopped``; ``resume=true`` then continues exactly where it stopped. A second
signal acts at once, as it would have without this (a stuck step can still be broken off).
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

SIGNALS = (signal.SIGTERM, signal.SIGINT)


class Stopped(Exception):
    """Training stopped by a signal, after checkpointing; ``signum``: which."""

    def __init__(self, signum: int, directories: list):
        self.signum, self.directories = signum, directories
        name = signal.Signals(signum).name
        where = ", ".join(str(d) for d in directories)
        super().__init__(
            f"stopped by {name} after a checkpoint of {where}; the same command with "
            "resume=true continues it"
        )


@contextlib.contextmanager
def stop_requests() -> Iterator[list[int]]:
    """The signals received while the block runs (empty: go on). Outside the main thread
    (where Python cannot handle signals) nothing is caught."""
    requested: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield requested
        return

    def ask(signum, frame):
        requested.append(signum)
        signal.signal(signum, previous[signum])  # a second one acts at once

    previous = {s: signal.signal(s, ask) for s in SIGNALS}
    try:
        yield requested
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
