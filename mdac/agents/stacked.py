"""The fast path: S independent agents of one method (S seeds, K modules each) as stacked tensors.

A training step of the paper is tiny (batch 16, 100-20 networks), so its cost is per-call
overhead, not arithmetic. This path pays that overhead once per step for every module of
every seed: the parameters of the K modules of the S seeds live as ``(S, K, ...)`` tensors,
the hierarchical policy acts for all S robots through the real actor modules under
``torch.vmap``, every module's replay memory is one slice of a stacked ring buffer, and one
``StackedUpdate.step`` updates all S x K modules. ``S = 1`` is a single run; ``S > 1`` is the
seed-batched mode (``train.py seeds=16``).

What keeps the S agents independent, and seed k of a batched run equal to a separate run of
seed k (tested bitwise on the CPU):

- seed k's networks are initialised from ``torch.manual_seed(k)``, exactly as a single run's;
- every random number (each module's exploration noise, each module's batch indices) comes
  from a per-seed stream (``SeedStream``) indexed by the step, never from a shared generator;
- each seed has its own episode counter, noise annealing, evaluations and budget; a seed that
  has spent its budget is frozen (stores and learns nothing) while the others go on;
- no operation gives a seed bits that depend on where it sits in the stack (the Adam bias
  correction's pow: ``stacked_update.elementwise_pow``).

The seeds of one stack may also be members of different configs (a sweep's conditions):
every value that changes no tensor's shape (``mdac.config.members.MEMBER_VALUES``) is then
per seed. The learner's values and the actor's pre-activation penalty enter the update as
per-module tensors (``learner_values``), each seed's noise schedules its exploration, its
progress weights and arrival bonus the reward it stores; the world's speed is the env's,
per robot. Seed j of member k equals a
run of member k alone (tested bitwise on the CPU), and a stack whose members share every
value equals a seed-batched run of them.

The policy is still the design's hierarchical actor (``make_policy``): manager, steering
worker and speed worker are each a ``TensorDictModule``, followed by its noise, then the
speed gate; only their weights are slices of the stacked tensors, updated in place.

Every module's replay memory is a slice of one stacked table (``mdac.agents.memory``).
"""

from __future__ import annotations

import copy
import dataclasses
import functools

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule
from torch import nn

from envs.compilation import CompiledOrEager
from mdac.agents.agent import Losses, SeedBookkeeping
from mdac.agents.exploration import SeedStream
from mdac.agents.memory import StackedMemory, sample_rows, write
from mdac.agents.networks import make_actors, make_networks
from mdac.agents.policy import OneCallPolicy, make_policy
from mdac.agents.stacked_update import (
    Params,
    StackedModule,
    StackedUpdate,
    learner_values,
    stack_parameters,
)
from mdac.agents.storage import Weight, stored_steps
from mdac.config import AlgorithmConfig, LearnerConfig, NetworkConfig
from mdac.methods import ACTION_KEYS, Method
from mdac.record.upgrade import stacked_state

_SAMPLE_SALT = 2000  # salt of the batch-index stream (noise streams: mdac.agents.exploration)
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


class StackedAgent(SeedBookkeeping):
    """S agents of one method: stacked modules, memories, noise and one update.

    ``learner``, ``noise``, ``algorithm``, ``progress_weights`` and ``arrival`` are each one
    value for every seed, or a list of one per seed (the seeds of a group's members); the
    learners' shapes (``buffer_size``, ``batch_size``) must agree, and the algorithms in
    everything but their ``preactivation_l2``."""

    def __init__(
        self,
        method: Method,
        seeds: list[int],
        obs_dim: int,
        network: NetworkConfig,
        learner: LearnerConfig | list[LearnerConfig],
        noise: dict[str, dict] | list[dict[str, dict]],  # per module: sigma_init, ...
        robots_per_seed: int = 1,
        device: str | torch.device = "cpu",
        compile_update: bool = False,
        algorithm: AlgorithmConfig | list[AlgorithmConfig] | None = None,
        progress_weights: dict[str, float] | list[dict[str, float]] | None = None,
        arrival: float | list[float] = 0.0,
    ):
        learners = _per_seed(learner, len(seeds), "learner")
        super().__init__(method, seeds, robots_per_seed, noise, device, learners)
        for key in ("buffer_size", "batch_size"):
            if len({getattr(c, key) for c in learners}) > 1:
                raise ValueError(f"learner.{key} differs between the seeds of one stack")
        algorithms = _per_seed(algorithm or AlgorithmConfig(), len(self.seeds), "algorithm")
        self.config, self.algorithm = learners[0], _shared_algorithm(algorithms)
        self.progress_weights = self._robot_weights(
            _per_seed(progress_weights or {}, len(self.seeds), "progress_weights"),
            list(method.modules),
        )
        self.arrival = self._per_robot(_per_seed(arrival, len(self.seeds), "arrival"))
        self.modules = list(method.modules)
        self.network, self.obs_dim = network, obs_dim
        S, K = len(self.seeds), len(self.modules)
        nets: dict[str, list[nn.Module]] = {}
        for seed in self.seeds:  # the same draws, in the same order, as a single run's
            torch.manual_seed(seed)
            made = make_networks(method, obs_dim, network, self.algorithm.twin_critics, device)
            for group, by_module in made.items():
                nets.setdefault(group, []).extend(by_module[m].module for m in self.modules)
        # The networks are these modules: the update and the policy call them with stacked
        # parameters; the modules themselves only lend their code (and initial weights).
        self.update_step = StackedUpdate(nets["actor"][0], nets["critic"][0], self.algorithm)
        # Each module's learner values, (S*K,) as the update sees the modules (seed-major);
        # the learning rates scaled by each seed's share of them (``scale_learning_rates``).
        self.values = {
            k: v.repeat_interleave(K)
            for k, v in learner_values(learners, algorithms, self.device).items()
        }
        # Each seed's share of its rates, in double (the scale a single run multiplies its
        # floats by); on the device as every per-seed part of the state, which one cat joins.
        self.lr_scale = torch.ones(S, dtype=torch.float64, device=self.device)
        self.groups = ("actor", *self.update_step.critic_groups)
        by_seed = lambda ps: {n: p.view(S, K, *p.shape[1:]) for n, p in ps.items()}  # noqa: E731
        self.params = {g: by_seed(stack_parameters(nets[g])) for g in self.groups}  # (S, K, .)
        self.target = _map(self.params, torch.clone)
        self.adam = {k: _map(self.params, torch.zeros_like) for k in ("exp_avg", "exp_avg_sq")}
        self.updates = torch.zeros(S, K, dtype=torch.int64, device=self.device)  # Adam steps
        self.memory = StackedMemory(S, K, self.config.buffer_size, obs_dim, self.device)

        batch_shape = (K, self.config.batch_size)
        self.streams = {"sample": SeedStream(seeds, _SAMPLE_SALT, batch_shape, "uniform", device)}
        if self.algorithm.policy_noise > 0:  # TD3's target smoothing, drawn per seed
            self.streams["smoothing"] = SeedStream(
                seeds, _SMOOTHING_SALT, (*batch_shape, 1), "normal", device
            )
        self._actor_template, self._compile = nets["actor"][0], compile_update
        # Compiled, the training policy is one call (``OneCallPolicy``) over actors that are
        # not compiled themselves; eagerly it is the TensorDictSequential itself.
        policy = make_policy(
            method,
            self._actor_modules(self.params["actor"], compile=False),
            self.exploration.modules,
        )
        self.policy = OneCallPolicy(policy) if compile_update else policy
        # Greedy evaluations are snapshots of a seed's actors at its evaluation episode, run
        # later as one batched rollout of S snapshots (the world and greedy policy are
        # deterministic and evaluation draws no random numbers, so the result is the same).
        self.eval_actor = {n: torch.zeros_like(p) for n, p in self.params["actor"].items()}
        self.eval_policy = make_policy(method, self._actor_modules(self.eval_actor), None)
        step = self.update_step.step
        self._step = CompiledOrEager(step) if compile_update else step
        if compile_update:
            self._store_and_step = CompiledOrEager(
                functools.partial(
                    store_and_step,
                    self.update_step,
                    self._stored_fields,
                    self.memory.slices,
                    self.config.batch_size,
                )
            )
        # The update sees every module of every seed as one (S*K, ...) stack: views, built
        # once (loading a checkpoint copies into the tensors, so they stay valid).
        flat = lambda ps: {n: p.view(S * K, *p.shape[2:]) for n, p in ps.items()}  # noqa: E731
        self._flat = {
            "live": {g: flat(self.params[g]) for g in self.groups},
            "target": {g: flat(self.target[g]) for g in self.groups},
            "adam": {k: {g: flat(v[g]) for g in self.groups} for k, v in self.adam.items()},
        }

    def _robot_weights(self, per_seed: list[dict[str, float]], modules: list[str]):
        """Per module its progress weight (``_per_robot``)."""
        return {m: self._per_robot([float(w.get(m, 0.0)) for w in per_seed]) for m in modules}

    def _per_robot(self, per_seed: list[float]) -> Weight:
        """A float where every seed has the same, else an (S * robots, 1) tensor of each
        robot's seed's (``mdac.agents.storage.Weight``)."""
        if len(set(per_seed)) == 1:
            return float(per_seed[0])
        rows = torch.tensor(per_seed, device=self.device).repeat_interleave(self.robots)
        return rows.unsqueeze(-1)

    def _actor_modules(self, stacked: Params, compile: bool | None = None):
        compile = self._compile if compile is None else compile
        return {
            m: TensorDictModule(
                StackedActor(
                    self._actor_template, {n: p[:, k] for n, p in stacked.items()}, compile
                ),
                in_keys=["observation"],
                out_keys=[ACTION_KEYS[m]],
            )
            for k, m in enumerate(self.modules)
        }

    # -- acting and remembering ---------------------------------------------------------

    def store(self, steps: TensorDictBase) -> None:
        """Every module of every live seed stores its share of one env step (``steps``:
        flat, S x robots; ``stored_steps``), each into its slice of the stacked memory."""
        self.memory.extend(*self._stored(steps))

    def _stored(self, steps: TensorDictBase) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
        """``steps`` as the memory's fields (S, E, ...) and which module stores which (S, K, E)."""
        return self._stored_fields(steps, self.live)

    @property
    def _stored_fields(self):
        """``stored_fields`` with this stack's method, weights and shape bound: a function of
        a step and the live seeds alone, to call eagerly or inside the compiled update."""
        return functools.partial(
            stored_fields,
            self.method,
            self.progress_weights,
            self.arrival,
            self.config.time_limit,
            self.robots,
        )

    def update(self) -> Losses:
        """One gradient step of every module (of every live seed) whose memory holds a batch."""
        uniform, smoothing = self._draws()  # drawn every step, ready or not
        memory = self.memory
        ready, batch = ready_batches(
            memory.rows,
            memory.size,
            memory.slices,
            self.config.batch_size,
            self.live,
            uniform,
            smoothing,
        )
        if not bool(ready.any()):
            return {}
        return self.update_on(batch, ready)

    def store_and_update(self, steps: TensorDictBase, updates: int = 1) -> Losses:
        """``store``, then ``updates`` times ``update``. Compiled, the store and the first
        update are one call (``store_and_step``: the same memory rule and the same step),
        which spares a step its separate store, sample and readiness calls."""
        if not self._compile:
            return super().store_and_update(steps, updates)
        uniform, smoothing = self._draws()
        f, memory = self._flat, self.memory
        loss_actor, loss_value, ready, memory.cursor, memory.size = self._store_and_step(
            memory.rows,
            memory.cursor,
            memory.size,
            steps,
            uniform,
            smoothing,
            f["live"],
            f["target"],
            f["adam"],
            self.updates.view(-1),
            self.live,
            self.values,
        )
        losses = self._per_module(loss_actor, loss_value) if bool(ready.any()) else {}
        for _ in range(updates - 1):
            losses = self.update()
        return losses

    def _draws(self) -> tuple[torch.Tensor, torch.Tensor | None]:
        """This step's batch-index uniforms (S, K, B) and TD3's smoothing noise (or None)."""
        uniform = self.streams["sample"].next()
        smoothing = self.streams["smoothing"].next() if "smoothing" in self.streams else None
        return uniform, smoothing

    def update_on(self, batch: dict[str, torch.Tensor], active: torch.Tensor) -> Losses:
        """``update``'s gradient step on given batches (S*K, B, ...) for the ``active`` (S, K)
        modules."""
        f = self._flat
        loss_actor, loss_value = self._step(
            f["live"],
            f["target"],
            f["adam"],
            self.updates.view(-1),
            active.reshape(-1),
            batch,
            self.values,
        )
        return self._per_module(*learned_losses(loss_actor, loss_value, active))

    def _per_module(self, actor: torch.Tensor, value: torch.Tensor) -> Losses:
        """Per module its (S,) actor and value losses, of (S, K) ``learned_losses``."""
        return {
            m: {"loss_actor": actor[:, k], "loss_value": value[:, k]}
            for k, m in enumerate(self.modules)
        }

    # -- per-seed bookkeeping -------------------------------------------------------------

    def module_updates(self, i: int) -> dict[str, int]:
        return dict(zip(self.modules, self.updates[i].tolist(), strict=True))

    def scale_learning_rates(self, i: int, scale: float) -> None:
        """Seed i's modules' rates in the update's values: the learner's rate x ``scale``,
        multiplied in double and rounded once to float32, as a single run's optimiser sees
        the float (``learner_values``)."""
        self.lr_scale[i] = scale
        K, learner = len(self.modules), self.learner_configs[i]
        for key in ("lr_actor", "lr_critic"):
            self.values[key][i * K : (i + 1) * K] = getattr(learner, key) * scale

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
            "params": self.params,
            "target": self.target,
            "adam": self.adam,
            "updates": self.updates,
            "memory": self.memory.state_dict(),
            "exploration": self.exploration.state_dict(),
            "streams": {k: v.state_dict() for k, v in self.streams.items()},
            "lr_scale": self.lr_scale,
        }

    def upgraded(self, state: dict) -> dict:
        return stacked_state(state, self.params)

    def load_state_dict(self, state: dict) -> None:
        state = stacked_state(state, self.params)  # a checkpoint of an earlier layout too
        for mine, saved in (
            (self.params, state["params"]),
            (self.target, state["target"]),
            *((self.adam[k], state["adam"][k]) for k in self.adam),
        ):
            for g in self.groups:
                for name, p in mine[g].items():
                    p.copy_(saved[g][name])
        self.updates.copy_(state["updates"])
        self.memory.load_state_dict(state["memory"])
        # Which seeds still learn is not restored (``SeedBookkeeping.freeze``).
        self.exploration.load_state_dict(state["exploration"])
        for key, stream in self.streams.items():
            stream.load_state_dict(state["streams"][key])
        self.lr_scale.copy_(state["lr_scale"])  # one per seed, as every part above
        for i, scale in enumerate(self.lr_scale.tolist()):
            self.scale_learning_rates(i, scale)


def _per_seed(value, seeds: int, name: str) -> list:
    """One value for every seed, or a list of one per seed, as a list of one per seed."""
    if not isinstance(value, (list, tuple)):
        return [value] * seeds
    if len(value) != seeds:
        raise ValueError(f"{name}: {len(value)} entries for {seeds} seeds")
    return list(value)


def _shared_algorithm(algorithms: list[AlgorithmConfig]) -> AlgorithmConfig:
    """The stack's one algorithm: its seeds' own where they agree, which they must but in
    ``preactivation_l2`` (a per-module value of the update); that holds the largest, the
    switch that puts the penalty into every module's loss, each with its own weight."""
    first = dataclasses.asdict(algorithms[0])
    differ = sorted(
        {k for a in algorithms for k, v in dataclasses.asdict(a).items() if v != first[k]}
        - {"preactivation_l2"}
    )
    if differ:
        raise ValueError(f"worker.{differ[0]} differs between the seeds of one stack")
    penalty = max(a.preactivation_l2 for a in algorithms)
    return dataclasses.replace(algorithms[0], preactivation_l2=penalty)


def _map(groups: dict[str, Params], fn) -> dict[str, Params]:
    return {g: {n: fn(p) for n, p in ps.items()} for g, ps in groups.items()}


def stored_fields(
    method: Method,
    progress_weights: dict[str, Weight],
    arrival: Weight,
    time_limit: str,
    robots: int,
    steps: TensorDictBase,
    seeds_live: torch.Tensor,
) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
    """A step of S seeds x ``robots`` (``steps``: flat, seed after seed) as the stacked
    memory's fields (S, E, ...), each module's own action and reward side by side (S, E, K),
    and which module of which seed stores which robot's transition (S, K, E): what
    ``stored_steps`` says each module keeps, for the ``seeds_live`` (S,) seeds. ``steps``
    may also come as the Collector yields them, (N, 1): flattened here, inside the compiled
    update, where it costs nothing (eagerly a TensorDict reshape is ~50 us a step)."""
    if steps.batch_dims > 1:
        steps = steps.reshape(-1)
    S, E, K = seeds_live.shape[0], robots, len(method.modules)
    nxt = steps.get("next")
    mine = stored_steps(method, steps, progress_weights, arrival, time_limit)
    fields = {
        "observation": steps.get("observation").view(S, E, -1),
        "action": torch.cat([mine[m].action for m in method.modules], -1).view(S, E, K),
        "reward": torch.cat([mine[m].reward for m in method.modules], -1).view(S, E, K),
        "next_observation": nxt.get("observation").view(S, E, -1),
        "terminated": mine[method.modules[0]].terminated.view(S, E, 1),  # every module's
    }
    mask = seeds_live.view(S, 1, 1).expand(S, K, E).clone()
    for k, m in enumerate(method.modules):
        if mine[m].keep is not None:
            mask[:, k] &= mine[m].keep.view(S, E)
    return fields, mask


def store_and_step(
    update: StackedUpdate,
    stored,
    slices: dict[str, slice],
    batch_size: int,
    rows: torch.Tensor,
    cursor: torch.Tensor,
    size: torch.Tensor,
    step: TensorDictBase,
    uniform: torch.Tensor,
    smoothing: torch.Tensor | None,
    live: dict[str, Params],
    target: dict[str, Params],
    adam: dict[str, dict[str, Params]],
    steps: torch.Tensor,
    seeds_live: torch.Tensor,
    values: dict[str, torch.Tensor],
):
    """A step's store and update as one function (to compile as one): what each module
    stores of ``step`` (``stored``: ``stored_fields`` bound to the stack), the memory
    ``write``, then one ``StackedUpdate.step`` of every module whose memory holds a batch (a
    module that does not is masked out of the step, which leaves it bitwise as it was).
    Returns the (S, K) losses (``learned_losses``), which modules learned (S, K), and the
    memories' cursor and size."""
    fields, mask = stored(step, seeds_live)
    cursor, size = write(rows, cursor, size, fields, mask)
    ready, batch = ready_batches(rows, size, slices, batch_size, seeds_live, uniform, smoothing)
    loss_actor, loss_value = update.step(
        live, target, adam, steps, ready.reshape(-1), batch, values
    )
    return *learned_losses(loss_actor, loss_value, ready), ready, cursor, size


def learned_losses(
    loss_actor: torch.Tensor, loss_value: torch.Tensor, active: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """The (S*K,) losses of a step as (S, K), NaN for a module that did not learn (not
    ``active``)."""
    S, K = active.shape
    nan = torch.full_like(loss_actor, float("nan"))
    on = active.reshape(-1)
    return torch.where(on, loss_actor, nan).view(S, K), torch.where(on, loss_value, nan).view(S, K)


def ready_batches(
    rows: torch.Tensor,
    size: torch.Tensor,
    slices: dict[str, slice],
    batch_size: int,
    seeds_live: torch.Tensor,
    uniform: torch.Tensor,
    smoothing: torch.Tensor | None,
) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
    """Which modules learn this step, (S, K): those of a live seed whose memory holds a batch;
    and every module's batch (S*K, B, ...) at ``uniform``'s slots, with TD3's smoothing noise."""
    ready = (size >= batch_size) & seeds_live.unsqueeze(1)
    batch = sample_rows(rows, size, uniform, slices)
    if smoothing is not None:  # TD3: (S, K, B, 1) -> (S*K, B, 1)
        batch["smoothing"] = smoothing.reshape(-1, *smoothing.shape[2:])
    return ready, batch
