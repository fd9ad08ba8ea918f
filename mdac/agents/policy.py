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
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule, TensorDictModuleBase, TensorDictSequential
from torch import nn

from envs.compilation import CompiledOrEager
from mdac.agents.exploration import SeedNoise, explores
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


class OneCallPolicy(TensorDictModuleBase):
    """A hierarchical actor (``make_policy``'s ``TensorDictSequential``, which stays its
    definition) run as one call: its modules' own code, in its order, in one function that
    ``torch.compile`` makes one kernel sequence, instead of seven tensordict round trips a
    step (about 0.6 ms of a 2.7 ms mdac step when measured).

    The exploration noise's draws are the one thing taken outside: each noise module's
    stream is advanced here, before the call, exactly as the sequential would advance it
    (its draws are Python state a compiled function must not hold), and its sigma passed in.
    Eagerly (``compile=False``) the call is bitwise the sequential's.
    """

    def __init__(self, policy: TensorDictSequential, compile: bool = True):
        super().__init__()
        self.definition = policy
        self.steps = list(policy.module)
        self.in_keys = list(policy.in_keys)
        self.out_keys = list(policy.out_keys)
        self._noise = {
            i: s.module for i, s in enumerate(self.steps) if isinstance(s.module, SeedNoise)
        }
        self._act = CompiledOrEager(self.act) if compile else self.act

    def act(self, observation: torch.Tensor, draws: dict[int, tuple] | None):
        """Every step of the definition on ``observation``; ``draws``: per noise step its
        (eps, sigma), or None for no noise (exploration off)."""
        values = {self.in_keys[0]: observation}
        for i, step in enumerate(self.steps):
            inputs = [values[k] for k in step.in_keys]
            if isinstance(step.module, SeedNoise):
                out = inputs[0] if draws is None else SeedNoise.perturb(inputs[0], *draws[i])
            else:
                out = step.module(*inputs)
            values[step.out_keys[0]] = out
        return tuple(values[k] for k in self.out_keys)

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        draws = None
        if explores():
            draws = {i: (noise.stream.next(), noise.sigma) for i, noise in self._noise.items()}
        outputs = self._act(tensordict.get(self.in_keys[0]), draws)
        for key, value in zip(self.out_keys, outputs, strict=True):
            tensordict.set(key, value)
        return tensordict
