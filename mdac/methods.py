"""The paper's three methods as data: which modules act, and which module the speed gate
lets act (MAZES.md, "The three methods").

This is vocabulary, not machinery: the schema (``mdac.config``) validates a method against
it, the hierarchical policy (``mdac.agents.policy``) builds its gate from it, and the
storage rule (``mdac.agents.storage``) reads from it which module stores only the steps it
acted on. A new gate rule is one entry of ``GATES``.

- ``ddpg``: steering only; the env has no speed actions at all (speed fixed at v0).
- ``double_ddpg``: steering and speed both act on every step (gate always open).
- ``mdac``: the manager's output m opens the gate where m > 0; elsewhere the env holds the
  speed, i.e. the speed worker's output is masked out before it reaches the env.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the gates work on tensors, but the config (train.py --help) needs no torch
    import torch

# The paper's module names (M0 manager, M1 steering worker, M2 speed worker), and the
# tensordict key each one writes (the env's action keys, and the manager's decision).
ACTION_KEYS = {"manager": "manager", "steer": "steer", "speed": "speed_cmd"}
GATE_KEY = "speed_on"  # the env's action: does the speed command of this step count?


@dataclasses.dataclass(frozen=True)
class Gate:
    """A speed gate: from the module it reads, whether the module it gates acts this step.
    The gated module also *stores* only the steps its gate opened."""

    reads: str  # the module whose output the gate reads
    gates: str  # the module that acts (and stores) only where the gate is open
    open: Callable[[torch.Tensor], torch.Tensor]  # reads' output (N, 1) -> bool (N, 1)


def _always(steer: torch.Tensor) -> torch.Tensor:
    import torch  # loaded by then; here, so that the config needs no torch to load

    return torch.ones_like(steer, dtype=torch.bool)


def _manager_enables(manager: torch.Tensor) -> torch.Tensor:
    return manager > 0


GATES: dict[str, Gate | None] = {
    "none": None,  # no speed actions: the speed stays v0
    "always": Gate(reads="steer", gates="speed", open=_always),
    "manager": Gate(reads="manager", gates="speed", open=_manager_enables),  # m > 0
}


@dataclasses.dataclass
class Method:
    """What acts, and through which gate."""

    name: str  # its name in run directories and reports (conf/method/<name>.yaml)
    modules: tuple[str, ...]  # among manager, steer, speed; in acting order
    gate: str  # a key of GATES: none, always, or manager (the speed acts where m > 0)

    def __post_init__(self):
        self.modules = tuple(self.modules)
        unknown = set(self.modules) - set(ACTION_KEYS)
        if unknown or "steer" not in self.modules or len(set(self.modules)) != len(self.modules):
            raise ValueError(
                f"method {self.name!r}: modules {list(self.modules)} must include 'steer', "
                f"once each, from {list(ACTION_KEYS)}"
            )
        if self.gate not in GATES:
            raise ValueError(
                f"method {self.name!r}: gate={self.gate!r}, expected one of {tuple(GATES)}"
            )
        gate = GATES[self.gate]
        needs = set() if gate is None else {gate.reads, gate.gates}
        if needs | {"steer"} != set(self.modules):
            raise ValueError(
                f"method {self.name!r}: gate {self.gate!r} goes with modules "
                f"{sorted(needs | {'steer'})}, got {list(self.modules)}"
            )

    @property
    def speed_control(self) -> bool:
        """Does the env get speed actions at all (ddpg: no, the speed stays v0)."""
        return GATES[self.gate] is not None

    @property
    def gated(self) -> str | None:
        """The module that acts and stores only where the gate is open (None: no gate)."""
        gate = GATES[self.gate]
        return None if gate is None else gate.gates


METHODS = {
    "ddpg": Method("ddpg", ("steer",), gate="none"),
    "double_ddpg": Method("double_ddpg", ("steer", "speed"), gate="always"),
    "mdac": Method("mdac", ("manager", "steer", "speed"), gate="manager"),
}


def get_method(method: str | dict | Method) -> Method:
    """A built-in method by name, or one described as ``{name, modules, gate}``."""
    if isinstance(method, Method):
        return method
    if isinstance(method, dict):
        return Method(**method)
    if method not in METHODS:
        raise ValueError(f"method={method!r}: expected one of {sorted(METHODS)}")
    return METHODS[method]
