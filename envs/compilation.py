"""``torch.compile`` with an eager fallback, for the maze step and the learners' update.

Compiling is an optimisation, never a requirement: on a machine with no C++ toolchain (or a
platform Inductor does not support) everything still runs, eagerly, with one warning.
"""

from __future__ import annotations

import logging

import torch

log = logging.getLogger(__name__)


class CompiledOrEager:
    """``torch.compile(fn)``, but if compiling fails (no C++ toolchain, unsupported
    platform...) warn once and run ``fn`` eagerly from then on. Compilation happens on the
    first call, so that call is where the fallback lives; later errors propagate."""

    def __init__(self, fn):
        # Dynamo caches graphs per code object, so every env (a new layout, batch size or v0)
        # is one more entry for MazePhysics.forward; at the default limit (8) the ninth env
        # of a process would silently run eager. Raise the limit, never lower it.
        dynamo_config = torch._dynamo.config
        dynamo_config.recompile_limit = max(dynamo_config.recompile_limit, 64)
        self.eager = fn
        self.fn = torch.compile(fn, dynamic=False)
        self._first = True

    def __call__(self, *args):
        if not self._first:
            return self.fn(*args)
        self._first = False
        try:
            return self.fn(*args)
        except Exception as err:  # noqa: BLE001 - any compiler failure means "run eagerly"
            log.warning("torch.compile failed (%s: %s); running eagerly", type(err).__name__, err)
            self.fn = self.eager
            return self.eager(*args)
