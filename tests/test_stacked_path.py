"""The stacked path (mdac/agents/stacked.py): equal to the reference path (a TorchRL loss per
module) parameter for parameter, and S seeds in one process are S independent runs."""

from __future__ import annotations

import pytest
import torch
from configs import config
from jobs import rows
from tensordict import TensorDict

from mdac.agents import make_agent
from mdac.agents.exploration import SeedStream
from mdac.agents.reference_agent import ReferenceAgent
from mdac.agents.stacked import StackedAgent
from mdac.config import AlgorithmConfig, LearnerConfig, NetworkConfig
from mdac.methods import get_method
from mdac.training import run_job

NOISE = {
    m: dict(sigma_init=0.5, sigma_end=0.0, anneal_episodes=10)
    for m in ("manager", "steer", "speed")
}


def transitions(n: int, obs_dim: int, gate_p: float, seed: int) -> TensorDict:
    g = torch.Generator().manual_seed(seed)
    r = lambda *shape: torch.rand(*shape, generator=g)  # noqa: E731
    terminated = r(n, 1) < 0.2
    return TensorDict(
        {
            "observation": r(n, obs_dim),
            "manager": r(n, 1) * 2 - 1,
            "steer": r(n, 1) * 2 - 1,
            "speed_cmd": r(n, 1) * 2 - 1,
            "speed_on": r(n, 1) < gate_p,
            "next": {
                "observation": r(n, obs_dim),
                "reward": r(n, 1) - 0.5,
                "terminated": terminated,
                "done": terminated | (r(n, 1) < 0.1),
            },
        },
        batch_size=[n],
    )


def reference_params(agent: ReferenceAgent) -> dict[str, list[torch.Tensor]]:
    """Per module: actor, critic(s), and their targets; TD3Loss's (2, ...) critics as two."""
    out = {}
    for m, lrn in agent.learners.items():
        for kind in ("", "target_"):
            actor = getattr(lrn.loss, f"{kind}actor_network_params").values(True, True)
            out[f"{m}/{kind}actor"] = [p.detach().clone() for p in actor]
            if lrn.algorithm.name == "ddpg":
                critic = getattr(lrn.loss, f"{kind}value_network_params").values(True, True)
                out[f"{m}/{kind}critic"] = [p.detach().clone() for p in critic]
            else:
                critics = list(getattr(lrn.loss, f"{kind}qvalue_network_params").values(True, True))
                for j, group in enumerate(("critic", "critic2")[: critics[0].shape[0]]):
                    out[f"{m}/{kind}{group}"] = [p[j].detach().clone() for p in critics]
    return out


def stacked_params(stack: StackedAgent, i: int) -> dict[str, list[torch.Tensor]]:
    return {
        f"{m}/{kind}{g}": [p[i, k].clone() for p in stacked[g].values()]
        for k, m in enumerate(stack.modules)
        for kind, stacked in (("", stack.params), ("target_", stack.target))
        for g in stack.groups
    }


NETWORKS = {
    "relu-100-20": NetworkConfig((100, 20), "relu"),  # the paper's
    "tanh-100-20": NetworkConfig((100, 20), "tanh"),
    "relu-32": NetworkConfig((32,), "relu"),
    "elu-64-32-16": NetworkConfig((64, 32, 16), "elu"),
}


WORKERS = {
    "ddpg": AlgorithmConfig(),
    "td3": AlgorithmConfig(
        "td3", twin_critics=True, policy_noise=0.2, noise_clip=0.5, policy_delay=2
    ),  # conf/worker/td3.yaml
    "ddpg+preactivation_l2": AlgorithmConfig(preactivation_l2=0.5),
}
# Every network with DDPG; TD3 with the paper's network and a deeper ELU one.
CASES = [(n, "ddpg") for n in NETWORKS] + [("relu-100-20", "td3"), ("elu-64-32-16", "td3")]
CASES += [("relu-100-20", "ddpg+preactivation_l2")]
# By default: the paper's modules for each method (ddpg: one module, double_ddpg: two that
# act every step, mdac: three, one masked), and mdac with a deeper ELU network and TD3's
# workers. The rest of the grid, and every compiled case, under -m slow.
DEFAULT = {
    ("mdac", "relu-100-20", "ddpg"),
    ("double_ddpg", "relu-100-20", "ddpg"),
    ("ddpg", "relu-100-20", "ddpg"),
    ("mdac", "elu-64-32-16", "td3"),
    ("mdac", "relu-100-20", "ddpg+preactivation_l2"),
}
UPDATE_CASES = [
    pytest.param(
        compile,
        method,
        network,
        worker,
        marks=() if not compile and (method, network, worker) in DEFAULT else pytest.mark.slow,
    )
    for compile in (False, True)
    for method in ("mdac", "double_ddpg", "ddpg")
    for network, worker in CASES
]


@pytest.mark.parametrize("compile, method, network, worker", UPDATE_CASES)
def test_stacked_update_equals_per_module_torchrl_loss(
    method, compile, network, worker, monkeypatch
):
    """Two seeds stacked vs two reference agents (DDPGLoss, or TD3Loss for worker=td3, +
    torch Adam + SoftUpdate, TorchRL buffers) fed the same transitions, the same batch
    indices and (TD3) the same target-smoothing noise, for 30 rounds; for networks of
    several depths and activations (the fast path derives from the modules); halfway, each
    seed's learning rates scaled as a schedule does."""
    seeds, net, work = [0, 1], NETWORKS[network], WORKERS[worker]
    learner = LearnerConfig()
    references = []
    for seed in seeds:
        torch.manual_seed(seed)
        references.append(
            ReferenceAgent(get_method(method), seed, 25, net, learner, NOISE, 4, algorithm=work)
        )
    stack = StackedAgent(
        get_method(method),
        seeds,
        25,
        net,
        learner,
        NOISE,
        robots_per_seed=4,
        compile_update=compile,
        algorithm=work,
    )
    initial = stacked_params(stack, 0)
    for i, ref in enumerate(references):
        start = stacked_params(stack, i)
        for key, tensors in reference_params(ref).items():
            assert all(torch.equal(a, b) for a, b in zip(start[key], tensors, strict=True)), key

    for round_ in range(30):
        if round_ == 15:  # a learning-rate schedule's step, on both paths
            for i, ref in enumerate(references):
                stack.scale_learning_rates(i, 0.5 + 0.25 * i)
                ref.scale_learning_rates(0, 0.5 + 0.25 * i)
        # Few gated steps early: MDAC's speed worker becomes ready rounds after the others.
        data = [
            transitions(4, 25, 0.05 if round_ < 8 else 0.5, seed=10 * round_ + i)
            for i in range(len(seeds))
        ]
        stack.store(torch.stack(data, 0).reshape(-1))  # seed after seed, as the env batches
        for i, ref in enumerate(references):
            ref.store(data[i])
        uniform = stack.streams["sample"].next()
        smoothing = stack.streams["smoothing"].next() if worker == "td3" else None
        ready = (stack.memory.size >= 16) & stack.live.unsqueeze(1)
        index = stack.memory.indices(uniform)
        if ready.any():
            batch = stack.memory.sample(uniform)
            if smoothing is not None:
                batch["smoothing"] = smoothing.reshape(-1, 16, 1)
            stack.update_on(batch, ready)
        for i, ref in enumerate(references):
            for k, lrn in enumerate(ref.learners.values()):
                if lrn.ready():
                    assert ready[i, k]
                    if smoothing is not None:  # TD3Loss draws it with torch.randn_like
                        monkeypatch.setattr(torch, "randn_like", lambda x, e=smoothing[i, k]: e)
                    lrn.update(lrn.buffer.storage[index[i, k]])  # the same transitions
                    monkeypatch.undo()
                else:
                    assert not ready[i, k]

    for i, ref in enumerate(references):
        got, want = stacked_params(stack, i), reference_params(ref)
        for key, tensors in want.items():
            for a, b in zip(got[key], tensors, strict=True):
                torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-6, msg=key)
        assert stack.module_updates(i) == ref.module_updates()
    trained = stacked_params(stack, 0)
    moved = max(
        (a - b).abs().max().item()
        for key in trained
        for a, b in zip(trained[key], initial[key], strict=True)
    )
    assert moved > 1e-4  # the comparison is of trained parameters, not of the initial ones
    if method == "mdac":
        counts = stack.module_updates(0)
        assert counts["speed"] < counts["steer"]  # the masked, later-starting module was hit


def test_speed_memory_of_each_seed_holds_exactly_its_enabled_steps():
    stack = StackedAgent(
        get_method("mdac"),
        [0, 1, 2],
        25,
        NetworkConfig(),
        LearnerConfig(),
        NOISE,
        robots_per_seed=2,
    )
    data = [transitions(2, 25, 0.5, seed=i) for i in range(3)]
    flat = torch.stack(data, 0).reshape(-1)
    stack.store(flat)
    speed = stack.modules.index("speed")
    for i, d in enumerate(data):
        on = d["speed_on"].reshape(-1)
        n = int(on.sum())
        assert int(stack.memory.size[i, speed]) == n
        assert int(stack.memory.size[i, stack.modules.index("steer")]) == 2
        stored = stack.memory.data["observation"][i, speed, :n]
        torch.testing.assert_close(stored, d["observation"][on])
        torch.testing.assert_close(stack.memory.data["action"][i, speed, :n], d["speed_cmd"][on])


def test_memory_overwrites_its_oldest_transitions_like_a_ring():
    stack = StackedAgent(
        get_method("ddpg"), [0], 25, NetworkConfig((8,)), LearnerConfig(), NOISE, 3
    )
    stack.memory = type(stack.memory)(1, 1, 5, 25, "cpu")
    batches = [transitions(3, 25, 1.0, seed=i) for i in range(3)]  # 9 rows into 5 slots
    for b in batches:
        stack.store(b)
    every = torch.cat([b["observation"] for b in batches])
    assert int(stack.memory.size[0, 0]) == 5 and int(stack.memory.cursor[0, 0]) == 9 % 5
    torch.testing.assert_close(stack.memory.data["observation"][0, 0, :4], every[5:9])
    torch.testing.assert_close(stack.memory.data["observation"][0, 0, 4], every[4])


def test_a_frozen_seed_stores_and_learns_nothing():
    stack = StackedAgent(
        get_method("ddpg"), [0, 1], 25, NetworkConfig((8,)), LearnerConfig(), NOISE, 2
    )
    stack.freeze(1)
    before = [p[1].clone() for p in stack.params["actor"].values()]
    for r in range(20):
        stack.store(torch.stack([transitions(2, 25, 1, seed=r)] * 2, 0).reshape(-1))
        stack.update()
    assert int(stack.memory.size[1, 0]) == 0 and stack.module_updates(1) == {"steer": 0}
    assert stack.module_updates(0)["steer"] > 0
    after = stack.params["actor"].values()
    assert all(torch.equal(a, p[1]) for a, p in zip(before, after, strict=True))


def test_a_seeds_updates_do_not_depend_on_how_many_seeds_share_the_stack():
    """Seed 0 alone and beside five others (18 modules: the update's vector kernels and
    their tails both carry modules), fed the same transitions: bitwise the same weights,
    targets and Adam moments after 220 rounds (ATen's vector and scalar float32 pow once
    gave bias corrections that differ in the last bit, first at step 168 of beta 0.999)."""
    alone, stacked = (
        StackedAgent(get_method("mdac"), seeds, 25, NetworkConfig(), LearnerConfig(), NOISE)
        for seeds in ([0], [0, 1, 2, 3, 4, 5])
    )
    for r in range(220):
        data = [transitions(1, 25, 0.5, seed=100 * r + i) for i in range(6)]
        alone.store(data[0])
        stacked.store(torch.cat(data))
        alone.update()
        stacked.update()
    assert int(alone.updates.min()) > 170
    for kind in ("params", "target"):
        for group, params in getattr(alone, kind).items():
            for name, p in params.items():
                assert torch.equal(p[0], getattr(stacked, kind)[group][name][0]), (kind, name)
    for moment, groups in alone.adam.items():
        for group, params in groups.items():
            for name, p in params.items():
                assert torch.equal(p[0], stacked.adam[moment][group][name][0]), (moment, name)


def test_elementwise_pow_gives_each_element_what_it_gets_alone():
    from mdac.agents.stacked_update import elementwise_pow

    t = torch.arange(1, 3001, dtype=torch.float32)
    for beta in (0.9, 0.999):
        base = torch.full_like(t, beta)
        alone = torch.stack([base[i : i + 1] ** t[i : i + 1] for i in range(len(t))]).flatten()
        assert torch.equal(elementwise_pow(base, t), alone), beta


@pytest.mark.parametrize("steps_before", [0, 5, 8, 13])
def test_seed_stream_resumes_where_it_stopped(steps_before):
    stream = SeedStream([3, 4], salt=7, shape=(2,), kind="normal", device="cpu", chunk=4)
    for _ in range(steps_before):
        stream.next()
    state = stream.state_dict()
    expected = [stream.next() for _ in range(6)]
    resumed = SeedStream([3, 4], salt=7, shape=(2,), kind="normal", device="cpu", chunk=4)
    resumed.load_state_dict(state)
    for want in expected:
        torch.testing.assert_close(resumed.next(), want, rtol=0, atol=0)


def test_a_seeds_stream_does_not_depend_on_its_companions():
    alone = SeedStream([5], 1, (3,), "uniform", "cpu", chunk=4)
    batched = SeedStream([2, 5, 9], 1, (3,), "uniform", "cpu", chunk=4)
    for _ in range(9):
        assert torch.equal(alone.next()[0], batched.next()[1])


# mdac (three modules, one masked) by default; double_ddpg, the same equality, under -m slow.
@pytest.mark.parametrize("method", ["mdac", pytest.param("double_ddpg", marks=pytest.mark.slow)])
def test_seed_k_of_a_batched_run_equals_a_separate_run_of_seed_k(tmp_path, method):
    """Bitwise on the CPU: every episode row, every evaluation, the final greedy route,
    the update counts and the trained weights. 600 frames into memories of 256: past the
    ring's end, so every memory of seed 2 has overwritten its oldest transitions."""
    common = (f"method={method}", "train.frames=600", "eval.interval=4", "learner.buffer_size=256")
    batched = run_job(config("seed=0", "seeds=3", *common), tmp_path / "batched")
    single = run_job(config("seed=2", *common), tmp_path / "single")
    seed2 = tmp_path / "batched" / "seed2"
    for name in ("episodes.csv", "eval.csv", "greedy_episode.csv"):
        assert rows(seed2 / name) == rows(tmp_path / "single" / name), name
    assert len(rows(seed2 / "episodes.csv")) >= 20 and len(rows(seed2 / "eval.csv")) >= 5
    assert batched["per_seed"][2]["updates"] == single["updates"]
    # The seeds did not all do the same thing (independent agents, not copies).
    assert rows(tmp_path / "batched" / "seed0" / "episodes.csv") != rows(seed2 / "episodes.csv")
    a = torch.load(tmp_path / "batched" / "checkpoint.pt", weights_only=False)["agent"]
    b = torch.load(tmp_path / "single" / "checkpoint.pt", weights_only=False)["agent"]
    for group in ("actor", "critic"):
        for name, x in a["params"][group].items():
            assert torch.equal(x[2], b["params"][group][name][0]), name
    assert (a["memory"]["size"][2] == 256).all() and torch.equal(
        a["memory"]["cursor"][2], b["memory"]["cursor"][0]
    )


def test_seeds_need_the_stacked_path():
    with pytest.raises(ValueError, match="seeds=4 needs train.stacked=true"):
        config("seeds=4", "train.stacked=false").check()
    assert isinstance(make_agent(config("seeds=4"), 25), StackedAgent)


# tanh by default (the fast path once hard-coded ReLU: a ReLU network cannot show it).
@pytest.mark.parametrize("activation", ["tanh", pytest.param("relu", marks=pytest.mark.slow)])
def test_training_and_evaluate_act_alike_for_any_configured_network(tmp_path, activation):
    """The stacked policy that trains and the ordinary modules ``mdac.evaluate`` rebuilds
    from the checkpoint give the same actions and the same greedy episode (once they did
    not: the fast path hard-coded ReLU)."""
    from tensordict import TensorDict
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    from mdac.analysis.rollouts import load_run
    from mdac.training.greedy import greedy_summary

    s = config(
        "method=mdac",
        "seeds=2",
        "train.frames=600",
        "eval.interval=0",
        "network.hidden=[32,16]",
        f"network.activation={activation}",
    )
    summary = run_job(s, tmp_path)
    state = torch.load(tmp_path / "checkpoint.pt", weights_only=False)
    stack = make_agent(s, state["obs_dim"])
    stack.load_state_dict(state["agent"])
    obs = torch.rand(2, 25, generator=torch.Generator().manual_seed(0))
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        stacked = stack.policy(TensorDict({"observation": obs}, batch_size=[2]))
        for i in range(2):
            _, policy, env, _ = load_run(tmp_path / f"seed{i}")
            single = policy(TensorDict({"observation": obs[i : i + 1]}, batch_size=[1]))
            for key in ("manager", "steer", "speed_cmd"):
                torch.testing.assert_close(single[key][0], stacked[key][i], rtol=1e-5, atol=1e-6)
            greedy = greedy_summary(policy, env)["episodes"][0]
            final = summary["per_seed"][i]["final_greedy"]
            assert (greedy["steps"], greedy["success"]) == (final["steps"], final["success"])
            assert greedy["return"] == pytest.approx(final["return"], abs=1e-5)


def test_both_paths_implement_the_training_agent_interface_with_the_same_return_types():
    import inspect

    from mdac.agents import TrainingAgent

    wanted = [
        n for n, v in vars(TrainingAgent).items() if inspect.isfunction(v) and not n.startswith("_")
    ]
    assert {"store", "update", "anneal", "snapshot", "state_dict"} <= set(wanted)
    results = {}
    for stacked_path in (True, False):
        agent = make_agent(config("method=mdac", f"train.stacked={stacked_path}"), 25)
        for name in wanted:
            assert callable(getattr(agent, name)), (type(agent).__name__, name)
        for r in range(20):
            agent.store(transitions(1, 25, 1.0, seed=r))
        results[stacked_path] = agent.update()
    for losses in results.values():
        assert set(losses) == {"manager", "steer", "speed"}
        for per_module in losses.values():
            assert set(per_module) == {"loss_actor", "loss_value"}
            assert all(v.shape == (1,) and torch.isfinite(v).all() for v in per_module.values())


def _stacked(method: str, compile: bool) -> StackedAgent:
    return StackedAgent(
        get_method(method),
        [0, 1],
        25,
        NetworkConfig(),
        LearnerConfig(),
        NOISE,
        robots_per_seed=4,
        compile_update=compile,
        algorithm=AlgorithmConfig(),
    )


def test_the_one_call_policy_is_its_sequential_definition_run_in_one_function():
    """Eagerly bitwise the TensorDictSequential it is built from, noise draws included, and
    both advance the noise streams alike (exploration on, then off)."""
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    from mdac.agents.policy import OneCallPolicy

    definition = _stacked("mdac", compile=False)
    one_call = _stacked("mdac", compile=False)
    one_call.policy = OneCallPolicy(one_call.policy, compile=False)
    obs = torch.rand(8, 25, generator=torch.Generator().manual_seed(3))
    for mode in (ExplorationType.RANDOM, ExplorationType.RANDOM, ExplorationType.DETERMINISTIC):
        with set_exploration_type(mode):
            a = definition.policy(TensorDict({"observation": obs}, batch_size=[8]))
            b = one_call.policy(TensorDict({"observation": obs}, batch_size=[8]))
        for key in ("manager", "steer", "speed_cmd", "speed_on"):
            assert torch.equal(a[key], b[key]), (mode, key)
    streams = lambda agent: [s.step for s in agent.exploration.streams.values()]  # noqa: E731
    assert streams(definition) == streams(one_call) == [2, 2, 2]


@pytest.mark.parametrize("method", ["mdac", pytest.param("double_ddpg", marks=pytest.mark.slow)])
@pytest.mark.slow  # two compiles (~30 s)
def test_the_compiled_store_and_update_follows_the_eager_store_then_update(method):
    """One compiled call (memory write, sample, step) against ``store`` + ``update`` eagerly:
    the same memories bitwise (the write is a copy), the same modules learning on the same
    steps, weights equal to float tolerance (the compiler may fuse float operations)."""
    eager, compiled = _stacked(method, compile=False), _stacked(method, compile=True)
    for round_ in range(40):
        data = [
            transitions(4, 25, 0.05 if round_ < 8 else 0.5, seed=10 * round_ + i) for i in range(2)
        ]
        steps = torch.stack(data, 0).reshape(-1)
        want = eager.store_and_update(steps.clone())
        got = compiled.store_and_update(steps.clone())
        assert want.keys() == got.keys(), round_
        assert torch.equal(eager.memory.table, compiled.memory.table), round_
        assert torch.equal(eager.memory.size, compiled.memory.size)
        assert torch.equal(eager.updates, compiled.updates), round_
    assert compiled._store_and_step.fn is not compiled._store_and_step.eager  # it compiled
    for group, params in eager.params.items():
        for name, p in params.items():
            torch.testing.assert_close(compiled.params[group][name], p, rtol=1e-4, atol=1e-5)
