"""The hierarchical actor: manager M0, steering worker M1 and speed worker M2 as
``TensorDictModule``s in one ``TensorDictSequential``, closed by the method's speed gate.

The three methods are one machinery with a different set of modules and a different gate
(``mdac.methods.GATES``: the module it reads, the module it gates). The gate writes the
env's ``speed_on`` action; where it is closed the env holds the speed, i.e. the speed
worker's output is masked out before it reaches the env. Each module's action is noised
*before* the gate reads it, so the manager explores too.
"""

from __future__ import annotations

import torch
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn

from mdac.methods import ACTION_KEYS, GATE_KEY, GATES, Gate, Method


class _GateModule(nn.Module):
    """A gate rule of ``GATES`` as a module (its output: ``speed_on``)."""

    def __init__(self, gate: Gate):
        super().__init__()
        self.gate = gate

    def forward(self, decision: torch.Tensor) -> torch.Tensor:
        return self.gate.open(decision)


def make_gate(method: Method) -> TensorDictModule | None:
    gate = GATES[method.gate]
    if gate is None:
        return None
    return TensorDictModule(
        _GateModule(gate), in_keys=[ACTION_KEYS[gate.reads]], out_keys=[GATE_KEY]
    )


def make_policy(
    method: Method,
    actors: dict[str, TensorDictModule],
    noise: dict[str, TensorDictModule] | None = None,
) -> TensorDictSequential:
    """Manager, then workers (each followed by its noise), then the speed gate.

    Evaluation runs this same policy under ``ExplorationType.DETERMINISTIC``, which turns the
    noise modules off; ``noise=None`` builds a policy with no noise modules at all.
    """
    steps: list[nn.Module] = []
    for m in method.modules:  # manager first: the gate reads its (noisy) decision
        steps.append(actors[m])
        if noise is not None:
            steps.append(noise[m])
    gate = make_gate(method)
    if gate is not None:
        steps.append(gate)
    return TensorDictSequential(*steps)
