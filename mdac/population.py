"""The fast path: S independent agents of one method (S seeds, K modules each) as stacked tensors.

A training step of the paper is tiny (batch 16, 100-20 networks), so its cost is per-call
overhead, not arithmetic. This path pays that overhead once per step for every module of
every seed: the parameters of the K modules of the S seeds live as ``(S, K, ...)`` tensors,
the hierarchical policy acts for all S robots through the real actor modules under
``torch.vmap``, every module's replay memory is one slice of a stacked ring buffer, and one
``StackedDDPG.step`` updates all S x K modules. ``S = 1`` is a single run; ``S > 1`` is the
seed-batched mode (``train.py seeds=16``).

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

import copy

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule
from torch import nn

from envs.physics import CompiledOrEager
from mdac.exploration import Exploration, SeedStream
from mdac.fused import Params, StackedDDPG, StackedModule, stack_parameters
from mdac.hierarchy import ACTION_KEYS, GATE_KEY, Method, make_actors, make_critics, make_policy
from mdac.learner import LearnerConfig, Losses, WorkerConfig
from mdac.modules import NetworkConfig

_SAMPLE_SALT = 2000  # salt of the batch-index stream (noise streams: mdac.exploration)
_SMOOTHING_SALT = 3000  # salt of TD3's target-smoothing noise stream


class StackedActor(nn.Module):
    """One module's actor for every seed: robots of seed s act with seed s's weights, the
    real actor module called on each seed's slice under ``torch.vmap`` (``StackedModule``).

    One exception, for speed: a single seed with compilation on acts through a copy of the
    module itself whose parameters are views of the stacked ones (``param.data = view``, so
    the update's in-place steps and a loaded checkpoint show through). At this size a plain
    eager call (~50 us) beats any compiled call (~130 us of guards and wrappers), and
    compiled kernels differ by shape anyway. Eager runs keep vmap also for one seed: seed k
    of a batched run is bitwise a separate run of seed k only through the same kernels.
    """

    def __init__(self, module: nn.Module, weights: Params, compile: bool = False):
        super().__init__()
        self.weights = weights  # (S, ...) views into the stacked tensors; not copied
        self.seeds = next(iter(weights.values())).shape[0]
        self.single = self.stacked = None
        if self.seeds == 1 and compile:
            self.single = copy.deepcopy(module).requires_grad_(False)
            for name, p in self.single.named_parameters():
                p.data = weights[name][0]
        else:
            stacked = StackedModule(module)
            self.stacked = CompiledOrEager(stacked) if compile else stacked

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        if self.single is not None:
            return self.single(observation)
        x = observation.reshape(self.seeds, -1, observation.shape[-1])  # (S, robots, obs)
        return self.stacked(self.weights, x).reshape(*observation.shape[:-1], -1)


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
        """``rows``: per field (S, E, ...) with ``action`` and ``reward`` (S, E, K) (each
        module's own); ``mask`` (S, K, E): which robot's transition each module stores."""
        seeds, modules, robots = mask.shape
        s, k, e = mask.nonzero(as_tuple=True)
        if s.numel() == 0:
            return
        shared = lambda x: x.unsqueeze(2).expand(seeds, robots, modules, x.shape[-1])  # noqa: E731
        transitions = torch.cat([
            shared(rows["observation"]), rows["action"].unsqueeze(-1), rows["reward"].unsqueeze(-1),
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


class Population:
    """S agents of one method: stacked modules, memories, noise and one update."""

    def __init__(
        self,
        method: Method,
        seeds: list[int],
        obs_dim: int,
        network: NetworkConfig,
        learner: LearnerConfig,
        noise: dict[str, dict],  # per module: sigma_init, sigma_end, anneal_episodes
        robots_per_seed: int = 1,
        device: str | torch.device = "cpu",
        compile_update: bool = False,
        worker: WorkerConfig | None = None,
        progress_weights: dict[str, float] | None = None,
    ):
        self.method, self.seeds, self.config = method, list(seeds), learner
        self.worker = worker = worker or WorkerConfig()
        weights = [(progress_weights or {}).get(m, 0.0) for m in method.modules]
        # reward=per_module: each module's weight of the env's progress in its own reward
        self.progress_weights = torch.tensor(weights, device=device) if any(weights) else None
        self.modules = list(method.modules)
        self.robots = robots_per_seed
        self.device = torch.device(device)
        self.network, self.obs_dim = network, obs_dim
        S, K = len(self.seeds), len(self.modules)
        nets = {"actor": [], "critic": [], "critic2": []}
        for seed in self.seeds:  # the same draws, in the same order, as a single run's
            torch.manual_seed(seed)
            for group, make in (("actor", make_actors), ("critic", make_critics),
                                ("critic2", make_critics)):  # fmt: skip
                if group != "critic2" or worker.twin_critics:  # TD3's second critic last
                    made = make(method, obs_dim, network, device)
                    nets[group] += [made[m].module for m in self.modules]
        # The networks are these modules: the update and the policy call them with stacked
        # parameters; the modules themselves only lend their code (and initial weights).
        self.ddpg = StackedDDPG(nets["actor"][0], nets["critic"][0], learner, worker)
        self.groups = ("actor", *self.ddpg.critic_groups)
        by_seed = lambda ps: {n: p.view(S, K, *p.shape[1:]) for n, p in ps.items()}  # noqa: E731
        self.params = {g: by_seed(stack_parameters(nets[g])) for g in self.groups}  # (S, K, .)
        actors = nets["actor"]
        self.target = _map(self.params, torch.clone)
        self.adam = {k: _map(self.params, torch.zeros_like) for k in ("exp_avg", "exp_avg_sq")}
        self.updates = torch.zeros(S, K, dtype=torch.int64, device=self.device)  # Adam steps
        self.memory = StackedMemory(S, K, learner.buffer_size, obs_dim, self.device)
        self.live = torch.ones(S, dtype=torch.bool, device=self.device)  # not yet frozen

        action_keys = {m: ACTION_KEYS[m] for m in self.modules}
        self.exploration = Exploration(action_keys, seeds, robots_per_seed, noise, device)
        batch_shape = (K, learner.batch_size)
        self.streams = {"sample": SeedStream(seeds, _SAMPLE_SALT, batch_shape, "uniform", device)}
        if worker.policy_noise > 0:
            self.streams["smoothing"] = SeedStream(seeds, _SMOOTHING_SALT, (*batch_shape, 1),
                                                   "normal", device)  # fmt: skip
        self._actor_template, self._compile = actors[0], compile_update
        self.policy = make_policy(method, self._actor_modules(self.params["actor"]),
                                  self.exploration.modules)  # fmt: skip
        # Greedy evaluations are snapshots of a seed's actors at its evaluation episode, run
        # later as one batched rollout of S snapshots (the world and greedy policy are
        # deterministic and evaluation draws no random numbers, so the result is the same).
        self.eval_actor = {n: torch.zeros_like(p) for n, p in self.params["actor"].items()}
        self.eval_policy = make_policy(method, self._actor_modules(self.eval_actor), None)
        self._step = CompiledOrEager(self.ddpg.step) if compile_update else self.ddpg.step
        # The update sees every module of every seed as one (S*K, ...) stack: views, built
        # once (loading a checkpoint copies into the tensors, so they stay valid).
        flat = lambda ps: {n: p.view(S * K, *p.shape[2:]) for n, p in ps.items()}  # noqa: E731
        self._flat = {
            "live": {g: flat(self.params[g]) for g in self.groups},
            "target": {g: flat(self.target[g]) for g in self.groups},
            "adam": {k: {g: flat(v[g]) for g in self.groups} for k, v in self.adam.items()},
        }

    def _actor_modules(self, stacked: Params) -> dict[str, TensorDictModule]:
        return {
            m: TensorDictModule(
                StackedActor(
                    self._actor_template, {n: p[:, k] for n, p in stacked.items()}, self._compile
                ),  # fmt: skip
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
            "reward": nxt.get("reward").view(S, E, 1).expand(S, E, K),
            "next_observation": nxt.get("observation").view(S, E, -1),
            "terminated": nxt.get("terminated").view(S, E, 1),
        }
        if self.progress_weights is not None:  # each module's own reward term
            progress = nxt.get("progress").view(S, E, 1)
            rows["reward"] = rows["reward"] + self.progress_weights * progress
        mask = self.live.view(S, 1, 1).expand(S, K, E).clone()
        if self.method.gate == "manager":
            mask[:, self.modules.index("speed")] &= steps.get(GATE_KEY).view(S, E)
        self.memory.extend(rows, mask)

    def update(self) -> Losses:
        """One gradient step of every module (of every live seed) whose memory holds a batch."""
        uniform = self.streams["sample"].next()  # drawn every step, ready or not
        smoothing = self.streams["smoothing"].next() if "smoothing" in self.streams else None
        ready = (self.memory.size >= self.config.batch_size) & self.live.unsqueeze(1)
        if not bool(ready.any()):
            return {}
        batch = self.memory.sample(uniform)
        if smoothing is not None:  # TD3: (S, K, B, 1) -> (S*K, B, 1)
            batch["smoothing"] = smoothing.reshape(-1, *smoothing.shape[2:])
        return self.learn(batch, ready)

    def learn(self, batch: dict[str, torch.Tensor], active: torch.Tensor) -> Losses:
        """The stacked DDPG step on given batches (S*K, B, ...) for the ``active`` (S, K)
        modules."""
        f = self._flat
        loss_actor, loss_value = self._step(
            f["live"], f["target"], f["adam"], self.updates.view(-1), active.reshape(-1), batch
        )
        S, K = active.shape
        nan = torch.full_like(loss_actor, float("nan"))
        on = active.reshape(-1)
        actor = torch.where(on, loss_actor, nan).view(S, K)
        value = torch.where(on, loss_value, nan).view(S, K)
        return {m: {"loss_actor": actor[:, k], "loss_value": value[:, k]}
                for k, m in enumerate(self.modules)}  # fmt: skip

    # -- per-seed bookkeeping -------------------------------------------------------------

    def noise_scale(self, i: int, module: str = "steer") -> float:
        return self.exploration.scale(i, module)

    def anneal(self, i: int) -> None:
        """Seed i finished an episode: its noise decays linearly towards sigma_end."""
        self.exploration.anneal(i)

    def freeze(self, i: int) -> None:
        """Seed i spent its budget: it stores and learns nothing more."""
        self.live[i] = False

    def module_updates(self, i: int) -> dict[str, int]:
        return dict(zip(self.modules, self.updates[i].tolist(), strict=True))

    def snapshot(self, i: int, slot: int) -> None:
        """Copy seed i's current actors into evaluation slot ``slot``."""
        for name, dst in self.eval_actor.items():
            dst[slot].copy_(self.params["actor"][name][i])

    def single_policy(self, i: int):
        """Seed i's greedy hierarchical actor as ordinary modules (for one robot)."""
        actors = make_actors(self.method, self.obs_dim, self.network, self.device)
        with torch.no_grad():
            for k, m in enumerate(self.modules):
                weights = {n: p[i, k] for n, p in self.params["actor"].items()}
                actors[m].module.load_state_dict(weights)
        return make_policy(self.method, actors, None)

    def state_dict(self) -> dict:
        return {
            "params": self.params, "target": self.target, "adam": self.adam,
            "updates": self.updates, "memory": self.memory.state_dict(),
            "exploration": self.exploration.state_dict(),
            "streams": {k: v.state_dict() for k, v in self.streams.items()},
        }  # fmt: skip

    def load_state_dict(self, state: dict) -> None:
        if "params" not in state:
            state = _from_lists(state, self.params)
        for mine, saved in ((self.params, state["params"]), (self.target, state["target"]),
                            *((self.adam[k], state["adam"][k]) for k in self.adam)):  # fmt: skip
            for g in self.groups:
                for name, p in mine[g].items():
                    p.copy_(saved[g][name])
        self.updates.copy_(state["updates"])
        self.memory.load_state_dict(state["memory"])
        # Which seeds still learn is not restored: the run decides it from the counters and
        # the budget it resumes with (``Run.freeze_spent``), so a finished run given more
        # episodes learns again (it once stayed frozen, silently).
        self.exploration.load_state_dict(state["exploration"])
        for key, stream in self.streams.items():
            stream.load_state_dict(state["streams"][key])


def _map(groups: dict[str, Params], fn) -> dict[str, Params]:
    return {g: {n: fn(p) for n, p in ps.items()} for g, ps in groups.items()}


def _from_lists(state: dict, names: dict[str, Params]) -> dict:
    """A checkpoint of the earlier layout (parameters as lists in module order, one noise
    stream dict) in today's (by name): runs trained before 2026-12-14 stay loadable."""

    def named(actor: list, critic: list) -> dict[str, Params]:
        return {"actor": dict(zip(names["actor"], actor, strict=True)),
                "critic": dict(zip(names["critic"], critic, strict=True))}  # fmt: skip

    n = len(names["actor"])
    streams = state["streams"]
    return {
        **state,
        "params": named(state["actor"], state["critic"]),
        "target": named(state["target_actor"], state["target_critic"]),
        "adam": {k: named(v[:n], v[n:]) for k, v in state["adam"].items()},
        "exploration": {"episodes": state["episodes"], "streams": {
            k.removeprefix("noise/"): v for k, v in streams.items() if k.startswith("noise/")}},
        "streams": {"sample": streams["sample"]},
    }  # fmt: skip
