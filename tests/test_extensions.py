"""The paper's future work as switches of the one code path: TD3 workers, per-module
rewards, the target in the observation, per-module exploration noise, an arrival bonus. Each
composes with every method and maze, trains and resumes exactly on both paths, and is refused
where it makes no sense (the TD3 update itself is pinned to TorchRL's TD3Loss in
test_stacked_path.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from configs import config, resumed
from jobs import rows
from omegaconf import OmegaConf
from tensordict import TensorDict

from envs import MazeEnv
from envs.layout import geodesic_field, resolve_layout
from envs.robot import ROBOT_RADIUS
from mdac.agents import make_agent
from mdac.composition import compose, without_hydra
from mdac.config import ConfigError
from mdac.training import run_job

SWITCHES = {
    "worker=td3": ["worker=td3"],
    "reward=per_module": ["reward=per_module"],
    "obs.target=true": ["obs.target=true"],
    "noise.per_module": [
        "noise.per_module.speed.sigma_init=0.2",
        "noise.per_module.speed.anneal_episodes=2",
    ],
    "reward.arrival": ["reward.arrival=2.0"],
    "noise.anneal_frames": ["noise.per_module.steer.anneal_frames=60"],
    "obs.clock": ["obs.clock=true", "learner.time_limit=terminal"],
    "worker.preactivation_l2": ["worker.preactivation_l2=0.5"],
    "learner.lr_anneal_frames": ["learner.lr_anneal_frames=150", "learner.lr_end_scale=0.2"],
}
# The same switches as make_config overrides (no Hydra groups there).
AS_KEYS = {
    "worker=td3": [
        "worker.name=td3",
        "worker.twin_critics=true",
        "worker.policy_noise=0.2",
        "worker.policy_delay=2",
    ],
    "reward=per_module": ["reward.name=per_module", "reward.progress.speed=1.0"],
    "obs.target=true": ["obs.target=true"],
    "noise.per_module": SWITCHES["noise.per_module"],
    "reward.arrival": SWITCHES["reward.arrival"],
    "noise.anneal_frames": SWITCHES["noise.anneal_frames"],
    "obs.clock": SWITCHES["obs.clock"],
    "worker.preactivation_l2": SWITCHES["worker.preactivation_l2"],
    "learner.lr_anneal_frames": SWITCHES["learner.lr_anneal_frames"],
}


def composed(*overrides):
    """The typed config of ``python train.py <overrides>``, not yet range-checked."""
    return OmegaConf.to_object(without_hydra(compose(*overrides)))


@pytest.mark.parametrize("switch", list(SWITCHES))
@pytest.mark.parametrize("method", ["ddpg", "double_ddpg", "mdac"])
@pytest.mark.parametrize("maze", ["maze1", "maze2", "maze3"])
def test_every_switch_composes_with_every_method_and_maze(maze, method, switch):
    s = composed(f"maze={maze}", f"method={method}", *SWITCHES[switch])
    if method == "ddpg" and switch in ("reward=per_module", "noise.per_module"):
        # ddpg has no speed worker: a speed worker's reward or noise is refused, by key
        key = "reward.progress.speed" if switch == "reward=per_module" else "noise.per_module"
        with pytest.raises(ConfigError, match=rf"{key}.*method ddpg has no speed module"):
            s.check()
        return
    s.check()
    assert s.maze.name == maze and s.method.name == method


def test_the_td3_worker_is_ddpg_with_its_three_tricks_on():
    ddpg, td3 = composed().worker, composed("worker=td3").worker
    assert ddpg.is_ddpg and (ddpg.twin_critics, ddpg.policy_noise, ddpg.policy_delay) == (
        False,
        0.0,
        1,
    )
    assert (td3.twin_critics, td3.policy_noise, td3.noise_clip, td3.policy_delay) == (
        True,
        0.2,
        0.5,
        2,
    )


@pytest.mark.parametrize(
    "overrides, message",
    [
        (["reward.progress.speed=1.0"], r"reward.progress.speed=1.0 needs reward=per_module"),
        (["reward=per_module", "reward.progress.speed=0"], r"reward=per_module needs a"),
        (["reward.name=mine"], r"reward.name='mine': expected one of"),
        (
            ["method=double_ddpg", "reward=per_module", "reward.progress.manager=1"],
            r"reward.progress.manager is set, but method double_ddpg has no manager",
        ),
        (["worker=td3", "worker.policy_delay=0"], r"worker.policy_delay must be >= 1"),
        (["worker=td3", "worker.policy_noise=-0.1"], r"worker.policy_noise must be a finite"),
        (
            ["noise.per_module.manager.sigma_init=0.1", "noise.per_module.manager.sigma_end=0.3"],
            r"noise.per_module.manager: need 0 <= sigma_end <= sigma_init",
        ),
        (
            ["method=double_ddpg", "noise.per_module.manager.sigma_init=0.1"],
            r"noise.per_module.manager is set, but method double_ddpg has no manager",
        ),
        (["worker.twin_critics=true"], r"worker.name=ddpg with TD3's worker.twin_critics"),
        (["worker=td3", "worker.noise_clip=0"], r"worker.noise_clip=0 would switch"),
        (["worker=td3", "worker.name=sac"], r"worker.name='sac': expected"),
        (["noise.sigma_end=0.9"], r"^noise: need 0 <= sigma_end <= sigma_init"),
        (
            ["noise.per_module.speed.anneal_episodes=-1"],
            r"noise.per_module.speed.anneal_episodes must be >= 0",
        ),
        (["noise.anneal_frames=0"], r"^noise.anneal_frames must be >= 1 or null"),
        (
            ["noise.per_module.steer.anneal_frames=-5"],
            r"noise.per_module.steer.anneal_frames must be >= 1 or null",
        ),
        (
            ["noise.anneal_frames=500", "noise.per_module.speed.anneal_episodes=2"],
            r"noise.per_module.speed.anneal_episodes=2 would be set aside: speed's noise "
            r"anneals over anneal_frames=500",
        ),
        (["maze.episodes=0"], r"maze.episodes must be >= 1"),
        (["learner.time_limit=end"], r"learner.time_limit='end': expected one of"),
        (["worker.preactivation_l2=-1"], r"worker.preactivation_l2 must be a finite number >= 0"),
        (["learner.lr_anneal_frames=0"], r"learner.lr_anneal_frames must be >= 1 or null"),
        (["learner.lr_end_scale=1.5"], r"learner.lr_end_scale must be in \[0, 1\], got 1.5"),
    ],
)
def test_bad_combinations_are_refused_before_training_naming_the_keys(overrides, message):
    with pytest.raises(ConfigError, match=message):
        composed(*overrides).check()


# By default every switch at once, on the default (stacked) path: a switch whose state a
# checkpoint lost (TD3's second critic and delay, a module's own reward or noise schedule, the
# observation's target) breaks that run's equality too. The same on the reference path, and
# each switch alone on both paths, under -m slow (the reference path's own resume stays in
# the default suite: test_training.py).
ALL_SWITCHES = "all-switches"
AS_KEYS[ALL_SWITCHES] = [key for switch in SWITCHES for key in AS_KEYS[switch]]
PATH_CASES = [
    (sw, stacked)
    if (sw, stacked) == (ALL_SWITCHES, "true")
    else pytest.param(sw, stacked, marks=pytest.mark.slow)
    for sw in (ALL_SWITCHES, *SWITCHES)
    for stacked in ("true", "false")
]


@pytest.mark.parametrize("switch, stacked", PATH_CASES)
def test_each_switch_trains_and_resumes_exactly_on_both_paths(tmp_path, switch, stacked):
    """8 + 8 episodes (checkpoint, new process state, resume) give the rows, the update
    counts and the weights of 16 straight ones (a few hundred frames)."""
    args = ("method=mdac", f"train.stacked={stacked}", "checkpoint.interval=3", *AS_KEYS[switch])
    first = run_job(config(*args, "train.episodes=8"), tmp_path / "split")
    continued = run_job(resumed(config(*args, "train.episodes=16")), tmp_path / "split")
    straight = run_job(config(*args, "train.episodes=16"), tmp_path / "straight")
    assert first["episodes"] == 8 and continued["episodes"] == 16
    assert continued["frames"] >= 200 and continued["updates"] == straight["updates"]
    assert rows(tmp_path / "split" / "episodes.csv") == rows(tmp_path / "straight" / "episodes.csv")
    a, b = (
        weights(torch.load(d / "checkpoint.pt", weights_only=False)["agent"])
        for d in (tmp_path / "split", tmp_path / "straight")
    )
    torch.testing.assert_close(a, b, rtol=0, atol=0)


def weights(agent_state: dict) -> dict:
    """The learned state: parameters, targets and optimizer moments (not the memories)."""
    if "params" in agent_state:  # the fast path
        return {k: agent_state[k] for k in ("params", "target", "adam", "updates")}
    return {
        m: {k: v for k, v in lrn.items() if k != "buffer"}
        for m, lrn in agent_state["learners"].items()
    }


def test_the_learning_rates_fall_linearly_as_episodes_end_then_hold_on_both_paths():
    scheduled = (
        "method=mdac",
        "learner.lr_actor=1e-3",
        "learner.lr_critic=2e-3",
        "learner.lr_anneal_frames=1000",
        "learner.lr_end_scale=0.1",
    )
    learner = config(*scheduled).learner
    assert [learner.lr_scale(f) for f in (1000, 4000)] == [0.1, 0.1]  # the end, exactly
    assert learner.lr_scale(250) == pytest.approx(0.775) and config().learner.lr_scale(9) == 1
    # Stacked: a group of a scheduled member and a constant one; each seed's own rates.
    agent = make_agent([config(*scheduled), config("method=mdac", "seed=1")], 25)
    agent.anneal(0, 250)
    agent.anneal(1, 250)
    K = len(agent.modules)
    for key, lr in (("lr_actor", 1e-3), ("lr_critic", 2e-3)):
        rates = agent.values[key]
        assert torch.equal(rates[:K], torch.full((K,), lr * learner.lr_scale(250)))
        assert torch.equal(rates[K:], torch.full((K,), 1e-4))  # the paper's, untouched
    # Reference: every optimiser's rate, as a float
    reference = make_agent(config(*scheduled, "train.stacked=false"), 25)
    reference.anneal(0, 250)
    for lrn in reference.learners.values():
        assert lrn.actor_optim.param_groups[0]["lr"] == 1e-3 * learner.lr_scale(250)
        assert lrn.critic_optim.param_groups[0]["lr"] == 2e-3 * learner.lr_scale(250)


def test_a_run_whose_rates_have_fallen_to_zero_stops_moving_its_weights(tmp_path):
    """The scaled rates reach the update: at lr_end_scale=0 a seed's weights after its
    first episode are its weights for good (its Adam moments still move)."""
    args = ("method=mdac", "learner.lr_anneal_frames=1", "learner.lr_end_scale=0.0")
    short = run_job(config(*args, "train.episodes=3"), tmp_path / "short")
    long = run_job(config(*args, "train.episodes=6"), tmp_path / "long")
    assert long["updates"]["steer"] > short["updates"]["steer"] > 0
    a, b = (
        torch.load(tmp_path / d / "checkpoint.pt", weights_only=False)["agent"]
        for d in ("short", "long")
    )
    torch.testing.assert_close(a["params"], b["params"], rtol=0, atol=0)
    moments = a["adam"]["exp_avg"]["critic"]
    assert any(not torch.equal(v, b["adam"]["exp_avg"]["critic"][k]) for k, v in moments.items())


def test_td3_trains_a_second_critic_and_delays_the_actor():
    s = config("method=ddpg", *AS_KEYS["worker=td3"])
    for stacked in (True, False):
        s.train.stacked = stacked
        agent = make_agent(s, 25)
        if stacked:
            assert agent.groups == ("actor", "critic", "critic2")
            before = agent.params["actor"]["0.4.weight"].clone()
            batch = {
                "observation": torch.rand(1, 16, 25),
                "action": torch.rand(1, 16, 1),
                "reward": torch.rand(1, 16, 1),
                "next_observation": torch.rand(1, 16, 25),
                "terminated": torch.zeros(1, 16, 1, dtype=torch.bool),
                "smoothing": torch.randn(1, 16, 1),
            }
            active = torch.ones(1, 1, dtype=torch.bool)
            agent.update_on(batch, active)  # critic step 1: the actor waits
            assert torch.equal(agent.params["actor"]["0.4.weight"], before)
            agent.update_on(batch, active)  # step 2: the actor moves
            assert not torch.equal(agent.params["actor"]["0.4.weight"], before)
        else:
            loss = agent.learners["steer"].loss
            assert type(loss).__name__ == "TD3Loss" and loss.num_qvalue_nets == 2


@pytest.mark.parametrize("stacked", [True, False])
def test_only_the_preactivation_penalty_moves_an_actor_saturated_past_tanh_s_slope(stacked):
    """A ddpg steering actor whose last bias is -50 outputs exactly -1, and tanh's gradient
    there is exactly 0 in float32: 20 updates leave it where it is, unless
    worker.preactivation_l2 pulls its pre-activation back (on both paths)."""
    batch = {
        "observation": torch.rand(1, 16, 25),
        "action": torch.rand(1, 16, 1) * 2 - 1,
        "reward": torch.rand(1, 16, 1),
        "next_observation": torch.rand(1, 16, 25),
        "terminated": torch.zeros(1, 16, 1, dtype=torch.bool),
    }
    biases = {}
    for weight in (0.0, 0.5):
        s = config("method=ddpg", f"worker.preactivation_l2={weight}")
        s.train.stacked = stacked
        agent = make_agent(s, 25)
        if stacked:
            bias = agent.params["actor"]["0.4.bias"]
            bias.fill_(-50.0)
            for _ in range(20):
                agent.update_on(batch, torch.ones(1, 1, dtype=torch.bool))
        else:
            learner = agent.learners["steer"]
            bias = learner.loss.actor_network_params["module", "0", "4", "bias"]
            with torch.no_grad():
                bias.fill_(-50.0)
            rows = TensorDict(
                {
                    "observation": batch["observation"][0],
                    "steer": batch["action"][0],
                    "next": {
                        "observation": batch["next_observation"][0],
                        "reward": batch["reward"][0],
                        "terminated": batch["terminated"][0],
                        "done": batch["terminated"][0],
                    },
                },
                batch_size=[16],
            )
            for _ in range(20):
                learner.update(rows)
        biases[weight] = float(bias.reshape(-1)[0])
    assert biases[0.0] == -50.0  # no slope, no step: Adam's update of a zero gradient is 0
    assert biases[0.5] > -50.0 + 1e-3  # the penalty's gradient 2 x 0.5 x z moves it


def test_the_target_in_the_observation_is_its_bearing_and_distance():
    """maze1: start (40, 40) heading 90deg, target centre (280, 180); the spec and the
    Gymnasium space grow by 3."""
    import gymnasium as gym

    env = MazeEnv("maze1", batch_size=[1], target_in_obs=True)
    obs = env.reset()["observation"][0]
    assert env.observation_spec["observation"].shape[-1] == 28 and obs.shape == (28,)
    bearing = math.atan2(180 - 40, 280 - 40) - math.pi / 2
    distance = math.hypot(240, 140) / env.layout.world_size
    want = [(math.cos(bearing) + 1) / 2, (math.sin(bearing) + 1) / 2, distance]
    np.testing.assert_allclose(obs[25:].numpy(), want, rtol=1e-5)
    assert torch.equal(obs[:25], MazeEnv("maze1").reset()["observation"])  # rays unchanged
    assert gym.make("mdac/Maze1-v0", target_in_obs=True).observation_space.shape == (28,)


def test_the_progress_reward_on_maze1_against_hand_computed_values():
    """g(start), the free-space geodesic from (40, 40) to the target (x >= 260 in the top
    corridor), by hand: the robot's centre keeps r = 10 from the inner corner C = (60, 160),
    so the shortest path is the tangent from the start to the circle of radius r about C,
    the arc over it to (60, 170), and 200 along the corridor. The 8-neighbour grid's length
    of the same path lies between that and its octile length (a 1-unit grid: +-1.5). A
    straight step up the first corridor at v0 = 40 covers 4 of it; a collision step none;
    an episode that arrives sums to 1."""
    env = MazeEnv("maze1", batch_size=[1], progress=True)
    xs0, ys0 = env.physics.grid_origin.tolist()
    _, _, dist = geodesic_field(resolve_layout("maze1"))
    g_start = dist[int(round(40 - xs0)), int(round(40 - ys0))]
    r, (cx, cy) = ROBOT_RADIUS, (60.0, 160.0)
    to_centre = math.hypot(cx - 40, cy - 40)
    tangent = math.sqrt(to_centre**2 - r**2)
    t_angle = math.atan2(40 - cy, 40 - cx) - math.acos(r / to_centre)  # the left tangent point
    t_angle %= 2 * math.pi
    arc = r * (t_angle - math.pi / 2)  # from the tangent point over to the top, (60, 170)
    tx, ty = cx + r * math.cos(t_angle), cy + r * math.sin(t_angle)
    dx, dy = abs(tx - 40), abs(ty - 40)
    octile = max(dx, dy) + (math.sqrt(2) - 1) * min(dx, dy)
    lower = tangent + arc + 200
    upper = octile + arc * (2 * math.sqrt(2 - math.sqrt(2)) * 8 / (2 * math.pi)) + 200
    assert lower - 1.5 <= g_start <= upper + 1.5, (lower, g_start, upper)

    td = env.reset()
    td["steer"] = torch.zeros(1, 1)
    out = env.step(td)["next"]
    assert float(out["progress"]) == pytest.approx(4.0 / g_start, rel=1e-4)
    # Into the wall ahead: the robot stays, no progress, the collision ends the episode.
    env2 = MazeEnv("maze1", batch_size=[1], progress=True, speed=40)
    td = env2.reset()
    total, collided = 0.0, False
    for _ in range(60):
        td["steer"] = torch.full((1, 1), 1.0)  # full left turn: into the left wall
        nxt = env2.step(td)["next"]
        total += float(nxt["progress"])
        if bool(nxt["collision"]):
            collided = True
            assert float(nxt["progress"]) == 0.0
            break
        td = nxt
    assert collided
    # A whole successful episode: a reactive driver's pass sums to 1.
    from drivers import reactive_steer

    env3 = MazeEnv("maze1", batch_size=[1], progress=True, speed=20)
    td, total = env3.reset(), 0.0
    for _ in range(1000):
        td["steer"] = torch.full((1, 1), reactive_steer(td["observation"][0].numpy()))
        nxt = env3.step(td)["next"]
        total += float(nxt["progress"])
        if bool(nxt["done"]):
            break
        td = nxt
    assert bool(nxt["success"]) and total == pytest.approx(1.0, abs=1e-5)


def test_noise_per_module_sets_each_modules_schedule_apart():
    s = config(
        "method=mdac",
        "noise.sigma_init=0.5",
        "noise.anneal_episodes=10",
        "noise.per_module.manager.sigma_init=0.2",
        "noise.per_module.speed.anneal_episodes=2",
    )
    for stacked in (True, False):
        s.train.stacked = stacked
        agent = make_agent(s, 25)
        scale = agent.exploration.scale
        assert (scale(0, "manager"), scale(0, "steer"), scale(0, "speed")) == pytest.approx(
            (0.2, 0.5, 0.5)
        )
        agent.anneal(0, 100)
        assert scale(0, "manager") == pytest.approx(0.18)
        assert scale(0, "steer") == pytest.approx(0.45)
        assert scale(0, "speed") == pytest.approx(0.25)  # its own, shorter horizon
        assert agent.noise_scale(0) == pytest.approx(0.45)  # the CSVs': the steering's


def test_a_run_anneals_its_noise_over_the_steps_its_episodes_took(tmp_path):
    """Each episode's noise_scale in episodes.csv is sigma at the frames the seed had
    driven when its previous episode ended: its robots' env steps (two robots here, so
    not the loop's steps), the unit of train.frames."""
    s = config(
        "noise.sigma_init=0.5",
        "noise.sigma_end=0.1",
        "noise.anneal_frames=150",
        "train.episodes=12",
        "train.num_envs=2",
    )
    run_job(s, tmp_path)
    episodes = rows(tmp_path / "episodes.csv")
    frames_before = [0] + [int(r["frames"]) for r in episodes[:-1]]
    expected = [0.5 - 0.4 * min(f / 150, 1.0) for f in frames_before]
    assert [float(r["noise_scale"]) for r in episodes] == pytest.approx(expected, abs=1e-6)
    assert frames_before[-1] > 150 and float(episodes[-1]["noise_scale"]) == pytest.approx(0.1)


def test_make_config_refuses_the_groups_it_cannot_read():
    from mdac.config import make_config

    for override in ("maze=maze3", "worker=td3", "reward=per_module"):
        with pytest.raises(ConfigError, match=rf"{override}: make_config does not read"):
            make_config(override)


def mdac_steps(n: int, **after: torch.Tensor):
    """``n`` flat env steps of an mdac policy whose gate is open, ``after`` the next step's
    keys beside its observation."""
    return TensorDict(
        {
            "observation": torch.rand(n, 25),
            "manager": torch.ones(n, 1),
            "steer": torch.zeros(n, 1),
            "speed_cmd": torch.zeros(n, 1),
            "speed_on": torch.ones(n, 1, dtype=torch.bool),
            "next": {"observation": torch.rand(n, 25), **after},
        },
        batch_size=[n],
    )


def test_the_arrival_bonus_goes_to_every_module_on_the_arriving_step_only():
    """reward.arrival is added to the shared reward where a step reaches the target, before a
    module's own progress term; 0 keeps the paper's reward bit for bit, on both paths."""
    from tensordict import TensorDict

    from mdac.agents.storage import stored_steps
    from mdac.methods import get_method

    n = 4
    reward = torch.tensor([[0.001], [-1.0], [-0.3], [0.001]])
    success = torch.tensor([[False], [False], [True], [False]])
    progress = torch.full((n, 1), 0.01)
    steps = TensorDict(
        {
            "manager": torch.zeros(n, 1),
            "steer": torch.zeros(n, 1),
            "speed_cmd": torch.zeros(n, 1),
            "speed_on": torch.ones(n, 1, dtype=torch.bool),
            "next": {
                "reward": reward,
                "success": success,
                "progress": progress,
                "terminated": success | (reward == -1.0),
            },
        },
        batch_size=[n],
    )
    mdac = get_method("mdac")
    paper = stored_steps(mdac, steps, {})
    assert all(torch.equal(paper[m].reward, reward) for m in mdac.modules)
    bonus = stored_steps(mdac, steps, {"speed": 0.5}, arrival=2.0)
    want = reward + 2.0 * success.float()
    assert torch.equal(bonus["steer"].reward, want) and torch.equal(bonus["manager"].reward, want)
    assert torch.equal(bonus["speed"].reward, want + 0.5 * progress)
    # A bonus per robot (the members of a stack): the robots whose bonus is 0 keep the bits.
    for arrival, bits in (([0.0, 0.0, 2.0, 0.0], want), ([2.0, 2.0, 0.0, 2.0], reward)):
        per_robot = stored_steps(mdac, steps, {}, arrival=torch.tensor(arrival).unsqueeze(-1))
        assert all(torch.equal(per_robot[m].reward, bits) for m in mdac.modules)
    # What each path's memory holds of one arriving step: the bonus, in every module's row.
    arriving = mdac_steps(
        1,
        reward=torch.full((1, 1), -0.25),
        success=torch.ones(1, 1, dtype=torch.bool),
        terminated=torch.ones(1, 1, dtype=torch.bool),
        done=torch.ones(1, 1, dtype=torch.bool),
    )
    for stacked in (True, False):
        s = config("method=mdac", "reward.arrival=2.0")
        s.train.stacked = stacked
        agent = make_agent(s, 25)
        agent.store(arriving)
        if stacked:
            held = [float(agent.memory.data["reward"][0, k, 0, 0]) for k in range(3)]
        else:
            held = [float(agent.learners[m].buffer[0]["next", "reward"]) for m in mdac.modules]
        assert held == [1.75, 1.75, 1.75], stacked
    # Two members of one stack, with the bonus and without: each seed's rows its own reward.
    group = [config("method=mdac", "reward.arrival=2.0"), config("method=mdac", "seed=1")]
    agent = make_agent(group, 25)
    both = mdac_steps(
        2,
        reward=torch.full((2, 1), -0.25),
        success=torch.ones(2, 1, dtype=torch.bool),
        terminated=torch.ones(2, 1, dtype=torch.bool),
        done=torch.ones(2, 1, dtype=torch.bool),
    )
    agent.store(both)
    held = agent.memory.data["reward"][:, :, 0, 0]
    assert held.tolist() == [[1.75] * 3, [-0.25] * 3]


def test_the_clock_in_the_observation_is_the_elapsed_share_of_the_time_limit():
    """obs.clock appends steps / max_steps, last: 0 at the start, 1 on the step that
    truncates; the rays are those of the env without it, and the Gymnasium space grows by 1.
    maze1 with max_steps=5: five steps straight up the first corridor touch no wall."""
    import gymnasium as gym

    env = MazeEnv("maze1", batch_size=[2], clock_in_obs=True, max_steps=5)
    plain = MazeEnv("maze1", batch_size=[2], max_steps=5)
    td, ref = env.reset(), plain.reset()
    assert env.observation_spec["observation"].shape[-1] == 26
    assert torch.equal(td["observation"][:, -1], torch.zeros(2))
    clocks = []
    for _ in range(5):
        td["steer"] = torch.zeros(2, 1)
        ref["steer"] = torch.zeros(2, 1)
        td, ref = env.step(td)["next"], plain.step(ref)["next"]
        assert torch.equal(td["observation"][:, :25], ref["observation"])
        clocks.append(td["observation"][0, -1].item())
    assert clocks == pytest.approx([0.2, 0.4, 0.6, 0.8, 1.0], abs=1e-7)
    assert bool(td["truncated"].all()) and not bool(td["terminated"].any())
    assert gym.make("mdac/Maze1-v0", clock_in_obs=True).observation_space.shape == (26,)


def test_the_time_limit_is_stored_as_an_end_only_when_asked_on_both_paths():
    """learner.time_limit=terminal stores the step that truncates as its episode's end, in
    every module's memory; by default it is stored as it came (bootstrapped), and an arrival
    or a collision is an end either way."""

    from mdac.agents.storage import stored_steps
    from mdac.methods import get_method

    truncated = torch.tensor([[False], [True], [False]])
    terminated = torch.tensor([[False], [False], [True]])
    steps = mdac_steps(
        3,
        reward=torch.full((3, 1), 0.001),
        success=torch.zeros(3, 1, dtype=torch.bool),
        terminated=terminated,
        truncated=truncated,
        done=terminated | truncated,
    )
    mdac = get_method("mdac")
    assert torch.equal(stored_steps(mdac, steps, {})["speed"].terminated, terminated)
    ended = stored_steps(mdac, steps, {}, time_limit="terminal")
    assert all(torch.equal(ended[m].terminated, terminated | truncated) for m in mdac.modules)
    for time_limit in ("bootstrap", "terminal"):
        want = (terminated | truncated) if time_limit == "terminal" else terminated
        for stacked in (True, False):
            s = config("method=mdac", "train.num_envs=3", f"learner.time_limit={time_limit}")
            s.train.stacked = stacked
            agent = make_agent(s, 25)
            agent.store(steps)
            if stacked:
                held = [agent.memory.data["terminated"][0, k, :3, 0] > 0.5 for k in range(3)]
            else:
                held = [
                    agent.learners[m].buffer[:3]["next", "terminated"][:, 0] for m in mdac.modules
                ]
            assert all(torch.equal(h, want[:, 0]) for h in held), (time_limit, stacked)
