"""Exploration noise, one implementation for both update paths.

Each module's action gets Gaussian noise of scale sigma, clipped to the action range, and no
noise at all under ``ExplorationType.DETERMINISTIC`` (evaluation): the semantics of TorchRL's
``AdditiveGaussianModule``. It is not used itself because seeds batched in one process need
what it cannot give: a sigma per seed (each seed anneals on its own episodes) and random
numbers per seed that do not depend on the other seeds (``SeedStream``), so that seed k of a
batched run is a separate run of seed k. A single run is the case S = 1.

Sigma decays linearly from ``sigma_init`` to ``sigma_end`` over ``anneal_episodes`` of the
seed's finished episodes, or, where ``anneal_frames`` is set, over that many of the seed's
env steps (``sigma_at``, the one annealing formula). Either way sigma changes only when one
of the seed's episodes ends (with one robot a seed, each episode is played at one noise
scale, the CSVs' ``noise_scale``). A budget in steps (``train.frames``) ends a seed after
however many episodes its driving takes; a schedule of at most that many steps is sure to
have annealed by then, one in episodes is not. Each module has its own
schedule (the same for all by default; ``noise.per_module`` sets them apart), and the seeds
of a stacked group each their member's.
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.envs.utils import ExplorationType, exploration_type

from mdac.record.upgrade import exploration_state

_NOISE_SALT = 1000  # salts of the per-seed streams: one per (purpose, module)


class SeedStream:
    """Random numbers per seed, drawn in chunks of steps from one generator per seed.

    What seed s receives at step t depends on (s, salt, t) only, never on the other seeds
    that share the process. Only the generators' states at the last refill and the step are
    saved: a resumed stream regenerates its chunk and goes on identically.
    """

    def __init__(self, seeds, salt: int, shape: tuple[int, ...], kind: str, device, chunk=1024):
        self.seeds, self.salt, self.shape, self.kind = list(seeds), salt, tuple(shape), kind
        self.device, self.chunk = device, chunk
        mixed = [int(np.random.SeedSequence([s, salt]).generate_state(1)[0]) for s in self.seeds]
        self.generators = [torch.Generator().manual_seed(m) for m in mixed]
        self.step = 0
        self._states = None  # generator states before the current chunk was drawn
        self._chunk = None

    def _refill(self) -> None:
        self._states = [g.get_state() for g in self.generators]
        draw = torch.randn if self.kind == "normal" else torch.rand
        chunk = [draw((self.chunk, *self.shape), generator=g) for g in self.generators]
        self._chunk = torch.stack(chunk).to(self.device)  # (S, chunk, *shape)

    def next(self) -> torch.Tensor:
        """(S, *shape): this step's numbers for every seed."""
        i = self.step % self.chunk
        if self._chunk is None or (i == 0 and self.step > 0):
            self._refill()
        self.step += 1
        return self._chunk[:, i]

    def state_dict(self) -> dict:
        return {"step": self.step, "states": self._states}

    def load_state_dict(self, state: dict) -> None:
        self.step, self._chunk = state["step"], None
        if state["states"] is not None:  # regenerate the chunk the saved step is inside of;
            for g, saved in zip(self.generators, state["states"], strict=True):
                g.set_state(saved)
            self._refill()  # the generators are then where the next chunk starts


def sigma_at(
    episodes: int,
    frames: int,
    sigma_init: float,
    sigma_end: float,
    anneal_episodes: int,
    anneal_frames: int | None,
) -> float:
    """The noise scale after ``episodes`` finished episodes and ``frames`` env steps: linear
    in the schedule's unit (steps where ``anneal_frames`` is set, else episodes), then flat."""
    if anneal_frames is None:
        frac = min(episodes / max(1, anneal_episodes), 1.0)
    else:
        frac = min(frames / anneal_frames, 1.0)
    return sigma_init + (sigma_end - sigma_init) * frac


class SeedNoise(nn.Module):
    """action + sigma[s] * eps, clipped to [-1, 1], for the robots of every seed s."""

    def __init__(self, stream: SeedStream, sigma: torch.Tensor):
        super().__init__()
        self.stream, self.sigma = stream, sigma

    def forward(self, action: torch.Tensor) -> torch.Tensor:
        if not explores():
            return action
        return self.perturb(action, self.stream.next(), self.sigma)

    @staticmethod
    def perturb(action: torch.Tensor, eps: torch.Tensor, sigma: torch.Tensor) -> torch.Tensor:
        """The noisy action: ``eps`` (S, robots per seed, 1) this step's draws, ``sigma`` (S,)
        (a pure function of its inputs, so a compiled policy can call it with the draws)."""
        noisy = action.reshape(eps.shape) + sigma.view(-1, 1, 1) * eps
        return noisy.clamp(-1.0, 1.0).reshape(action.shape)


def explores() -> bool:
    """Is exploration on (TorchRL's exploration type: random, or unset)?"""
    return exploration_type() in (ExplorationType.RANDOM, None)


class Exploration:
    """The noise of every module of S seeds: per module and seed a schedule, a sigma per
    seed and a stream per module. ``schedules``: module -> {sigma_init, sigma_end,
    anneal_episodes, anneal_frames}, for every seed, or a list of such, one per seed."""

    def __init__(
        self,
        action_keys: dict[str, str],
        seeds: list[int],
        robots_per_seed: int,
        schedules: dict[str, dict] | list[dict[str, dict]],
        device,
    ):
        per_seed = [schedules] * len(seeds) if isinstance(schedules, dict) else list(schedules)
        if len(per_seed) != len(seeds):
            raise ValueError(f"{len(per_seed)} noise schedules for {len(seeds)} seeds")
        self.schedules = {  # module -> per seed (sigma_init, sigma_end, anneal_episodes, _frames)
            m: [
                (
                    float(seed[m]["sigma_init"]),
                    float(seed[m]["sigma_end"]),
                    int(seed[m]["anneal_episodes"]),
                    None if seed[m].get("anneal_frames") is None else int(seed[m]["anneal_frames"]),
                )
                for seed in per_seed
            ]
            for m in action_keys
        }
        for m, per in self.schedules.items():
            if any(frames is not None and frames < 1 for *_, frames in per):
                raise ValueError(f"{m}: anneal_frames must be >= 1 or None, got {per}")
        self.episodes = [0] * len(seeds)  # each seed's finished episodes
        self.frames = [0] * len(seeds)  # each seed's env steps when its last episode ended
        self.sigma = {
            m: torch.tensor([sched[0] for sched in self.schedules[m]], device=device)
            for m in action_keys
        }
        self.streams = {
            m: SeedStream(seeds, _NOISE_SALT + k, (robots_per_seed, 1), "normal", device)
            for k, m in enumerate(action_keys)
        }
        self.modules = {
            m: TensorDictModule(
                SeedNoise(self.streams[m], self.sigma[m]), in_keys=[key], out_keys=[key]
            )
            for m, key in action_keys.items()
        }

    def scale(self, i: int, module: str = "steer") -> float:
        """Seed i's noise scale of ``module`` (the CSVs' ``noise_scale``: the steering's)."""
        return float(self.sigma[module][i])

    def anneal(self, i: int, frames: int) -> None:
        """Seed i finished an episode, at ``frames`` env steps of its own."""
        self.episodes[i] += 1
        self.frames[i] = int(frames)
        self._set_sigma(i)

    def _set_sigma(self, i: int) -> None:
        for m, sigma in self.sigma.items():
            sigma[i] = sigma_at(self.episodes[i], self.frames[i], *self.schedules[m][i])

    def state_dict(self) -> dict:
        return {
            "episodes": self.episodes,
            "frames": self.frames,
            "streams": {m: s.state_dict() for m, s in self.streams.items()},
        }

    def load_state_dict(self, state: dict) -> None:
        state = exploration_state(state)  # a checkpoint's of an earlier format too
        self.episodes = list(state["episodes"])
        self.frames = list(state["frames"])
        for i in range(len(self.episodes)):
            self._set_sigma(i)
        for m, stream in self.streams.items():
            stream.load_state_dict(state["streams"][m])
