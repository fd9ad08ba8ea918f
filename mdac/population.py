"""The fast path: S independent agents of one method (S seeds, K modules each) as stacked tensors.

A training step of the paper is tiny (batch 16, 100-20 networks), so its cost is per-call
overhead, not arithmetic. This path pays that overhead once per step for every module of
every seed: the K modules of the S seeds live as ``(S, K, ...)`` tensors, the hierarchical
policy acts for all S robots with batched matmuls, every module's replay memory is one slice
of a stacked ring buffer, and one ``fused_step`` updates all S x K modules. ``S = 1`` is a
single run; ``S > 1`` is the seed-batched mode (``train.py seeds=16``).

What keeps the S agents independent, and seed k of a batched run equal to a separate run of
seed k (tested bitwise on the CPU):

- seed k's networks are initialised from ``torch.manual_seed(k)``, exactly as a single run's;
- every random number (each module's exploration noise, each module's batch indices) comes
  from a per-seed stream (``SeedStream``) indexed by the step, never from a shared generator;
- each seed has its own episode counter, noise annealing, evaluations and budget; a seed that
  has spent its budget is frozen (stores and learns nothing) while the others go on.

The policy is still the design's hierarchical actor (``make_policy``): manager, steering
worker and speed worker are each a ``TensorDictModule``, followed by its noise, then the
speed gate; only their weights are slices of the stacked tensors, updated in place.

The replay memories are written here (``StackedMemory``) rather than taken from TorchRL on
purpose: a ``ReplayBuffer`` has one write cursor, and MDAC's speed worker stores a different
number of transitions per seed each step, so S x K separate ``ReplayBuffer``s would be
needed, i.e. S x K extend and sample calls per step (0.1-0.2 ms each, measured). Their
semantics are TorchRL's ``LazyTensorStorage`` + ``RandomSampler`` (cyclic overwrite, uniform
with replacement); the reference path (``train.fused_update=false``) uses TorchRL's own.
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.envs.utils import ExplorationType, exploration_type

from envs.physics import CompiledOrEager
from mdac.fused import fused_step, mlp
from mdac.hierarchy import ACTION_KEYS, GATE_KEY, Method, make_actors, make_critics, make_policy
from mdac.learner import LearnerConfig

# Salts of the per-seed random streams: one per (purpose, module).
_NOISE_SALT, _SAMPLE_SALT = 1000, 2000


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


class StackedActor(nn.Module):
    """Actor of one module for every seed: robots of seed s act with seed s's weights."""

    def __init__(self, weights: list[torch.Tensor]):
        super().__init__()
        self.weights = weights  # (S, ...) views into the stacked tensors; not copied

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        seeds = self.weights[0].shape[0]
        x = observation.reshape(seeds, -1, observation.shape[-1])  # (S, robots per seed, obs)
        return torch.tanh(mlp(x, self.weights)).reshape(*observation.shape[:-1], 1)


class SeedNoise(nn.Module):
    """Gaussian exploration noise with its own sigma per seed (seeds anneal on their own
    episodes), clipped to the action range as ``AdditiveGaussianModule`` does."""

    def __init__(self, stream: SeedStream, sigma: torch.Tensor):
        super().__init__()
        self.stream, self.sigma = stream, sigma

    def forward(self, action: torch.Tensor) -> torch.Tensor:
        if exploration_type() not in (ExplorationType.RANDOM, None):
            return action
        eps = self.stream.next()  # (S, robots per seed, 1)
        noisy = action.reshape(eps.shape) + self.sigma.view(-1, 1, 1) * eps
        return noisy.clamp(-1.0, 1.0).reshape(action.shape)


class StackedMemory:
    """Every module's replay memory for every seed: ring buffers as one (S, K, capacity, F)
    table, a transition per row (so a step's writes and a batch's reads are one index each)."""

    def __init__(self, seeds: int, modules: int, capacity: int, obs_dim: int, device):
        widths = {"observation": obs_dim, "action": 1, "reward": 1,
                  "next_observation": obs_dim, "terminated": 1}  # fmt: skip
        self.table = torch.zeros(seeds, modules, capacity, sum(widths.values()), device=device)
        self.slices, start = {}, 0
        for name, width in widths.items():
            self.slices[name] = slice(start, start + width)
            start += width
        self.data = {name: self.table[..., sl] for name, sl in self.slices.items()}  # views
        self.capacity = capacity
        self.cursor = torch.zeros(seeds, modules, dtype=torch.int64, device=device)
        self.size = torch.zeros(seeds, modules, dtype=torch.int64, device=device)

    def extend(self, rows: dict[str, torch.Tensor], mask: torch.Tensor) -> None:
        """``rows``: per field (S, E, ...) with ``action`` (S, E, K); ``mask`` (S, K, E):
        which robot's transition each module stores."""
        seeds, modules, robots = mask.shape
        s, k, e = mask.nonzero(as_tuple=True)
        if s.numel() == 0:
            return
        shared = lambda x: x.unsqueeze(2).expand(seeds, robots, modules, x.shape[-1])  # noqa: E731
        transitions = torch.cat([
            shared(rows["observation"]), rows["action"].unsqueeze(-1), shared(rows["reward"]),
            shared(rows["next_observation"]), shared(rows["terminated"].to(self.table.dtype)),
        ], -1)  # (S, E, K, F)  # fmt: skip
        rank = (mask.cumsum(-1) - 1)[s, k, e]  # order within this step, as an extend writes
        slot = (s * modules + k) * self.capacity + (self.cursor[s, k] + rank) % self.capacity
        self.table.view(-1, self.table.shape[-1])[slot] = transitions[s, e, k]
        count = mask.sum(-1)
        self.cursor = (self.cursor + count) % self.capacity
        self.size = (self.size + count).clamp_max(self.capacity)

    def indices(self, uniform: torch.Tensor) -> torch.Tensor:
        """``uniform`` (S, K, B) in [0, 1) -> slots (S, K, B) of each memory's filled part."""
        size = self.size.unsqueeze(-1)
        return (uniform.double() * size).long().clamp(max=(size - 1).clamp_min(0))

    def sample(self, uniform: torch.Tensor) -> dict[str, torch.Tensor]:
        """``uniform`` (S, K, B) in [0, 1) -> batches (S*K, B, ...), uniform with replacement."""
        seeds, modules, batch = uniform.shape
        index = self.indices(uniform)
        base = torch.arange(seeds * modules, device=index.device).view(seeds, modules, 1)
        flat = (base * self.capacity + index).reshape(-1)
        rows = self.table.view(-1, self.table.shape[-1])[flat].view(seeds * modules, batch, -1)
        out = {name: rows[..., sl] for name, sl in self.slices.items()}
        out["terminated"] = out["terminated"] > 0.5
        return out

    def state_dict(self) -> dict:
        return {"table": self.table, "cursor": self.cursor, "size": self.size}

    def load_state_dict(self, state: dict) -> None:
        self.table.copy_(state["table"])
        self.cursor = state["cursor"].to(self.cursor.device)
        self.size = state["size"].to(self.size.device)


def _stack(per_seed: list[list[list[torch.Tensor]]]) -> list[torch.Tensor]:
    """[seed][module][tensor] -> per tensor (S, K, ...)."""
    by_tensor = zip(*[zip(*modules, strict=True) for modules in per_seed], strict=True)
    return [torch.stack([torch.stack(mods) for mods in group]).contiguous() for group in by_tensor]


class Population:
    """S agents of one method: stacked modules, memories, noise and one fused update."""

    def __init__(
        self,
        method: Method,
        seeds: list[int],
        obs_dim: int,
        hidden,
        learner: LearnerConfig,
        noise: dict,  # sigma_init, sigma_end, anneal_episodes
        robots_per_seed: int = 1,
        device: str | torch.device = "cpu",
        compile_update: bool = False,
    ):
        self.method, self.seeds, self.config = method, list(seeds), learner
        self.modules = list(method.modules)
        self.robots = robots_per_seed
        self.device = torch.device(device)
        self.hidden, self.obs_dim = tuple(hidden), obs_dim
        S, K = len(self.seeds), len(self.modules)
        actors, critics = [], []
        for seed in self.seeds:  # the same draws, in the same order, as a single run's
            torch.manual_seed(seed)
            a = make_actors(method, obs_dim, hidden, device)
            c = make_critics(method, obs_dim, hidden, device)
            actors.append([[p.detach() for p in a[m].parameters()] for m in self.modules])
            critics.append([[p.detach() for p in c[m].parameters()] for m in self.modules])
        self.actor, self.critic = _stack(actors), _stack(critics)  # (S, K, ...)
        self.target_actor = [p.clone() for p in self.actor]
        self.target_critic = [p.clone() for p in self.critic]
        live = self.actor + self.critic
        self.adam = {
            "exp_avg": [torch.zeros_like(p) for p in live],
            "exp_avg_sq": [torch.zeros_like(p) for p in live],
        }
        self.updates = torch.zeros(S, K, dtype=torch.int64, device=self.device)  # Adam steps
        self.memory = StackedMemory(S, K, learner.buffer_size, obs_dim, self.device)
        self.live = torch.ones(S, dtype=torch.bool, device=self.device)  # not yet frozen

        self.noise_init, self.noise_end = float(noise["sigma_init"]), float(noise["sigma_end"])
        self.noise_episodes = max(1, int(noise["anneal_episodes"]))
        self.episodes = [0] * S  # each seed's finished episodes (drives its annealing)
        self.sigma = torch.full((S,), self.noise_init, device=self.device)
        self.streams = {
            f"noise/{m}": SeedStream(seeds, _NOISE_SALT + k, (robots_per_seed, 1), "normal", device)
            for k, m in enumerate(self.modules)
        }  # fmt: skip
        self.streams["sample"] = SeedStream(
            seeds, _SAMPLE_SALT, (K, learner.batch_size), "uniform", device
        )
        self.policy = make_policy(
            method,
            self._actor_modules(self.actor),
            {
                m: TensorDictModule(
                    SeedNoise(self.streams[f"noise/{m}"], self.sigma),
                    in_keys=[ACTION_KEYS[m]],
                    out_keys=[ACTION_KEYS[m]],
                )
                for k, m in enumerate(self.modules)
            },
        )
        # Greedy evaluations are snapshots of a seed's actors at its evaluation episode, run
        # later as one batched rollout of S snapshots (the world and greedy policy are
        # deterministic and evaluation draws no random numbers, so the result is the same).
        self.eval_actor = [torch.zeros_like(p) for p in self.actor]
        self.eval_policy = make_policy(method, self._actor_modules(self.eval_actor), None)
        self._step = CompiledOrEager(fused_step) if compile_update else fused_step
        # The update sees every module of every seed as one (S*K, ...) stack: views, built
        # once (loading a checkpoint copies into the tensors, so they stay valid).
        flat = lambda ps: [p.view(S * K, *p.shape[2:]) for p in ps]  # noqa: E731
        self._flat = {
            "actor": flat(self.actor), "critic": flat(self.critic),
            "target_actor": flat(self.target_actor), "target_critic": flat(self.target_critic),
            "adam": {k: flat(v) for k, v in self.adam.items()},
        }  # fmt: skip

    def _actor_modules(self, stacked: list[torch.Tensor]) -> dict[str, TensorDictModule]:
        return {
            m: TensorDictModule(
                StackedActor([p[:, k] for p in stacked]),
                in_keys=["observation"],
                out_keys=[ACTION_KEYS[m]],
            )
            for k, m in enumerate(self.modules)
        }

    # -- acting and remembering ---------------------------------------------------------

    def store(self, steps: TensorDictBase) -> None:
        """Every module of every live seed stores its transitions from one env step
        (``steps``: flat, S x robots); MDAC's speed worker only where it acted."""
        S, E, K = len(self.seeds), self.robots, len(self.modules)
        nxt = steps.get("next")
        rows = {
            "observation": steps.get("observation").view(S, E, -1),
            "action": torch.cat([steps.get(ACTION_KEYS[m]) for m in self.modules], -1).view(
                S, E, K
            ),
            "reward": nxt.get("reward").view(S, E, 1),
            "next_observation": nxt.get("observation").view(S, E, -1),
            "terminated": nxt.get("terminated").view(S, E, 1),
        }
        mask = self.live.view(S, 1, 1).expand(S, K, E).clone()
        if self.method.gate == "manager":
            mask[:, self.modules.index("speed")] &= steps.get(GATE_KEY).view(S, E)
        self.memory.extend(rows, mask)

    def update(self) -> tuple[torch.Tensor, torch.Tensor] | None:
        """One gradient step of every module (of every live seed) whose memory holds a batch.
        Returns (S, K) actor and value losses (NaN where a module did not learn)."""
        uniform = self.streams["sample"].next()  # drawn every step, ready or not
        ready = (self.memory.size >= self.config.batch_size) & self.live.unsqueeze(1)
        if not bool(ready.any()):
            return None
        batch = self.memory.sample(uniform)
        return self.learn(batch, ready)

    def learn(self, batch: dict[str, torch.Tensor], active: torch.Tensor):
        """The fused DDPG step on given batches (S*K, B, ...) for the ``active`` (S, K) modules."""
        S, K = active.shape
        f, c = self._flat, self.config
        loss_actor, loss_value = self._step(
            f["actor"], f["critic"], f["target_actor"], f["target_critic"],
            f["adam"], self.updates.view(-1), active.reshape(-1), batch["observation"],
            batch["action"], batch["reward"], batch["next_observation"], batch["terminated"],
            c.gamma, c.tau, c.lr_actor, c.lr_critic,
        )  # fmt: skip
        nan = torch.full_like(loss_actor, float("nan"))
        on = active.reshape(-1)
        return torch.where(on, loss_actor, nan).view(S, K), torch.where(on, loss_value, nan).view(
            S, K
        )

    # -- per-seed bookkeeping -------------------------------------------------------------

    def losses_of(self, i: int, losses) -> dict[str, dict[str, float]]:
        """Seed i's modules' last losses (from ``update``'s result), for the logger."""
        if losses is None:
            return {}
        actor, value = (x[i].tolist() for x in losses)
        return {
            m: {"loss_actor": a, "loss_value": v}
            for m, a, v in zip(self.modules, actor, value, strict=True)
            if a == a  # NaN: that module did not learn on this step
        }

    def noise_scale(self, i: int) -> float:
        return float(self.sigma[i])

    def anneal(self, i: int) -> None:
        """Seed i finished an episode: its noise decays linearly towards sigma_end."""
        self.episodes[i] += 1
        self._set_sigma(i)

    def _set_sigma(self, i: int) -> None:
        frac = min(self.episodes[i] / self.noise_episodes, 1.0)
        self.sigma[i] = self.noise_init + (self.noise_end - self.noise_init) * frac

    def freeze(self, i: int) -> None:
        """Seed i spent its budget: it stores and learns nothing more."""
        self.live[i] = False

    def module_updates(self, i: int) -> dict[str, int]:
        return dict(zip(self.modules, self.updates[i].tolist(), strict=True))

    def snapshot(self, i: int, slot: int) -> None:
        """Copy seed i's current actors into evaluation slot ``slot``."""
        for dst, src in zip(self.eval_actor, self.actor, strict=True):
            dst[slot].copy_(src[i])

    def single_policy(self, i: int):
        """Seed i's greedy hierarchical actor as ordinary modules (for one robot)."""
        actors = make_actors(self.method, self.obs_dim, self.hidden, self.device)
        with torch.no_grad():
            for k, m in enumerate(self.modules):
                for p, src in zip(actors[m].parameters(), self.actor, strict=True):
                    p.copy_(src[i, k])
        return make_policy(self.method, actors, None)

    def state_dict(self) -> dict:
        return {
            "actor": self.actor, "critic": self.critic, "target_actor": self.target_actor,
            "target_critic": self.target_critic, "adam": self.adam, "updates": self.updates,
            "memory": self.memory.state_dict(), "live": self.live, "episodes": self.episodes,
            "streams": {k: v.state_dict() for k, v in self.streams.items()},
        }  # fmt: skip

    def load_state_dict(self, state: dict) -> None:
        for key in ("actor", "critic", "target_actor", "target_critic"):
            for mine, saved in zip(getattr(self, key), state[key], strict=True):
                mine.copy_(saved)
        for key in ("exp_avg", "exp_avg_sq"):
            for mine, saved in zip(self.adam[key], state["adam"][key], strict=True):
                mine.copy_(saved)
        self.updates.copy_(state["updates"])
        self.memory.load_state_dict(state["memory"])
        self.live.copy_(state["live"])
        self.episodes = list(state["episodes"])
        for i in range(len(self.episodes)):
            self._set_sigma(i)
        for key, stream in self.streams.items():
            stream.load_state_dict(state["streams"][key])
