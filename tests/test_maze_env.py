"""MazeEnv against the contract of MAZES.md, the float64 oracle, and itself batched."""

from __future__ import annotations

import logging
import math
import re

import numpy as np
import pytest
import torch
from drivers import reactive_steer
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.path import Path as PolygonPath
from tensordict import TensorDict
from torchrl.envs.utils import check_env_specs

from envs import MazeEnv, load_layout
from envs.layout import wall_distance
from envs.reference import ReferenceMaze

MAZES = ["maze1", "maze2", "maze3"]


def actions(env: MazeEnv, steer, speed_cmd=None, speed_on=None, dtype=torch.float32):
    shape = (*env.batch_size, 1)
    td = {"steer": torch.as_tensor(steer, dtype=dtype).reshape(shape)}
    if env.speed_control:
        td["speed_cmd"] = torch.as_tensor(speed_cmd, dtype=dtype).reshape(shape)
        td["speed_on"] = torch.as_tensor(speed_on, dtype=torch.bool).reshape(shape)
    return TensorDict(td, batch_size=env.batch_size)


def step(env, **kw):
    return env.step(actions(env, **kw))["next"]


@pytest.mark.parametrize("maze", MAZES)
@pytest.mark.parametrize("batch_size", [[], [1], [7]])
@pytest.mark.parametrize("speed_control", [False, True])
def test_specs_pass_torchrl_check(maze, batch_size, speed_control):
    check_env_specs(MazeEnv(maze, batch_size=batch_size, speed_control=speed_control), seed=0)


def test_maze1_start_readings_match_the_spec():
    expected = (
        "20.0 20.2 20.7 21.6 23.1 25.2 28.3 32.9 40.0 50.0 50.0 50.0 50.0 50.0 50.0 50.0 "
        "40.0 32.9 28.3 25.2 23.1 21.6 20.7 20.2 20.0"
    )
    obs = MazeEnv("maze1").reset()["observation"]
    assert " ".join(f"{v:.1f}" for v in (obs * 50).tolist()) == expected


@pytest.mark.parametrize("maze", MAZES)
def test_observation_size_follows_pose_in_obs(maze):
    obs = MazeEnv(maze, batch_size=[2]).reset()["observation"]
    assert obs.shape == (2, 29 if maze == "maze3" else 25)


def assert_same_observation(actual: np.ndarray, expected: np.ndarray) -> None:
    """Within 1e-4; the heading entry (index 27 with pose) on the circle, where a heading a
    hair below 2pi in one precision is 0 in the other (0 and 1 are the same direction)."""
    diff = np.abs(actual.astype(np.float64) - expected)
    if len(diff) > 25:
        diff[27] = min(diff[27], 1.0 - diff[27])
    assert diff.max() <= 1e-4, f"max difference {diff.max():.3g} at index {diff.argmax()}"


@pytest.mark.parametrize("maze", MAZES)
def test_every_step_agrees_with_the_float64_reference(maze):
    """Per step, from the same state: readings within 1e-4, rewards and ends exact."""
    rng = np.random.default_rng(0)
    n = 16
    env = MazeEnv(maze, batch_size=[n], speed_control=True)
    refs = [ReferenceMaze.from_name(maze, speed_control=True) for _ in range(n)]
    td = env.reset()
    np.testing.assert_allclose(td["observation"].numpy()[0], refs[0].reset(), atol=1e-4)
    checked_ends = 0
    for _ in range(150):
        state = env.state.numpy().astype(np.float64)
        steer = rng.uniform(-1.3, 1.3, n)  # a little outside [-1, 1]: clipping is checked too
        cmd = rng.uniform(-1.2, 1.2, n)
        on = rng.random(n) < 0.5
        out = step(env, steer=steer, speed_cmd=cmd, speed_on=on)
        for i, ref in enumerate(refs):
            ref.x, ref.y, ref.theta, ref.speed, ref.steps = *state[i, :4], int(state[i, 4])
            obs, reward, terminated, truncated, info = ref.step(steer[i], cmd[i] if on[i] else None)
            assert_same_observation(out["observation"][i].numpy(), obs)
            assert out["reward"][i].item() == np.float32(reward)
            assert out["terminated"][i].item() == terminated
            assert out["truncated"][i].item() == truncated
            assert out["success"][i].item() == info["success"]
            assert out["collision"][i].item() == info["collision"]
            np.testing.assert_allclose(out["speed"][i].item(), info["speed"], rtol=1e-6)
            checked_ends += terminated
        done = out["done"]
        if done.any():
            env.reset(TensorDict({"_reset": done}, batch_size=[n]))
    assert checked_ends > 20  # collisions (and ends) were really compared, not just steps


@pytest.mark.parametrize("maze", MAZES)
def test_reactive_driver_reaches_the_target_at_speed_20(maze):
    env = MazeEnv(maze, speed=20.0)
    obs = env.reset()["observation"]
    for _ in range(env.layout.settings.max_steps):
        out = step(env, steer=reactive_steer(obs.numpy()))
        obs = out["observation"]
        if out["done"].item():
            break
    steps = int(env.state[4])
    assert out["success"].item(), f"stopped at {out['pose'].tolist()} after {steps} steps"
    assert out["reward"].item() == np.float32(-steps / env.physics.success_divisor)


@pytest.mark.parametrize("maze", MAZES)
@pytest.mark.parametrize("v0", [20.0, 40.0, 60.0])
def test_random_batched_rollouts_never_touch_or_cross_a_wall(maze, v0):
    torch.manual_seed(0)
    layout = load_layout(maze)
    inside = PolygonPath(layout.walls[0])
    env = MazeEnv(maze, batch_size=[128], speed=v0, speed_control=True)
    env.reset()
    for _ in range(200):
        td = env.rand_action()
        td["steer"] = (td["steer"] * 0.3).clamp(-1, 1)  # mostly ahead: long runs into corners
        out = env.step(td)["next"]
        xy = out["pose"][:, :2].double().numpy()
        assert wall_distance(xy, layout.segments).min() >= 10.0 - 1e-3
        assert inside.contains_points(xy).all()
        if out["done"].any():
            env.reset(TensorDict({"_reset": out["done"]}, batch_size=[128]))


@settings(max_examples=300, deadline=None)
@given(
    x=st.floats(25, 295),
    y=st.floats(25, 195),
    heading=st.floats(-4 * math.pi, 4 * math.pi),
    speed=st.floats(1.0, 2000.0),
)
def test_swept_disk_collision_matches_the_exact_segment_distance(x, y, heading, speed):
    """Any speed, any pose in maze1's box: collision iff the float64 swept distance < 10."""
    ref = ReferenceMaze.from_name("maze1")
    if ref.wall_distance(x, y) < 10.0:
        return  # not a legal pose
    env = MazeEnv("maze1", speed=speed)
    env._state.copy_(torch.tensor([[x, y, heading, speed, 0.0]]))
    theta = heading  # steer 0: the heading is kept (up to wrapping)
    x1, y1 = x + speed * 0.1 * math.cos(theta), y + speed * 0.1 * math.sin(theta)
    exact = ref._sweep_distance(x, y, x1, y1)
    if abs(exact - 10.0) < 1e-2:
        return  # float32 cannot decide a graze this close
    out = step(env, steer=0.0)
    assert out["collision"].item() == (exact < 10.0)
    if exact < 10.0:
        assert out["pose"][:2].tolist() == pytest.approx([x, y], abs=1e-3)


def test_a_fast_robot_does_not_tunnel_through_a_wall():
    env = MazeEnv("maze1", speed=3000.0)  # 300 units per step: past the far wall
    out = step(env, steer=0.0)
    assert out["collision"].item() and out["reward"].item() == -1.0
    assert out["pose"][:2].tolist() == pytest.approx([40.0, 40.0])


def test_batched_robots_match_separate_single_robot_envs():
    n, rng = 5, np.random.default_rng(1)
    batched = MazeEnv("maze3", batch_size=[n], speed_control=True)
    singles = [MazeEnv("maze3", speed_control=True) for _ in range(n)]
    batched.reset()
    for env in singles:
        env.reset()
    for _ in range(120):
        steer, cmd, on = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.random(n) < 0.5
        out = step(batched, steer=steer, speed_cmd=cmd, speed_on=on)
        for i, env in enumerate(singles):
            single = step(env, steer=steer[i], speed_cmd=cmd[i], speed_on=on[i])
            for key in ("observation", "reward", "terminated", "truncated", "pose", "speed"):
                torch.testing.assert_close(out[key][i], single[key], rtol=0, atol=0)
            if single["done"].item():
                env.reset()
        if out["done"].any():
            batched.reset(TensorDict({"_reset": out["done"]}, batch_size=[n]))


def test_partial_reset_resets_only_the_masked_robots():
    env = MazeEnv("maze2", batch_size=[4])
    start = env.reset()
    for _ in range(5):
        moved = step(env, steer=[0.3, -0.2, 0.1, 0.0])
    before = env.state
    mask = torch.tensor([[True], [False], [True], [False]])
    # As a collector does: the reset input carries the current data and the mask.
    td = env.reset(moved.exclude("reward", "done", "terminated", "truncated").set("_reset", mask))
    after = env.state
    torch.testing.assert_close(after[[1, 3]], before[[1, 3]])
    torch.testing.assert_close(
        after[[0, 2]], start["pose"].new_tensor([[45.0, 45.0, 0.0, 50.0, 0.0]] * 2)
    )
    torch.testing.assert_close(td["observation"][[0, 2]], start["observation"][[0, 2]])
    torch.testing.assert_close(td["observation"][[1, 3]], moved["observation"][[1, 3]])


def test_speed_command_sets_rate_and_speed_on_false_holds_it():
    env = MazeEnv("maze1", speed_control=True)  # v0 = 40
    env.reset()
    assert step(env, steer=0, speed_cmd=0.2, speed_on=True)["speed"].item() == pytest.approx(40.0)
    assert step(env, steer=0, speed_cmd=-1.0, speed_on=True)["speed"].item() == pytest.approx(16.0)
    assert step(env, steer=0, speed_cmd=1.0, speed_on=False)["speed"].item() == pytest.approx(16.0)
    assert step(env, steer=0, speed_cmd=9.0, speed_on=True)["speed"].item() == pytest.approx(56.0)


def test_without_speed_control_the_speed_stays_v0():
    env = MazeEnv("maze1", speed=25.0, batch_size=[3])
    assert set(env.action_keys) == {"steer"}
    env.reset()
    for _ in range(20):
        out = step(env, steer=[1.0, -1.0, 0.0])
    assert out["speed"].flatten().tolist() == [25.0, 25.0, 25.0]


def test_out_of_range_steer_is_clipped():
    a, b = MazeEnv("maze1"), MazeEnv("maze1")
    a.reset(), b.reset()
    torch.testing.assert_close(step(a, steer=7.0)["pose"], step(b, steer=1.0)["pose"])


def test_truncation_at_max_steps_and_step_reward():
    env = MazeEnv("maze1", speed=10.0, max_steps=3)
    env.reset()
    outs = [step(env, steer=0.0) for _ in range(3)]
    assert [o["truncated"].item() for o in outs] == [False, False, True]
    assert not any(o["terminated"].item() for o in outs)
    assert outs[0]["reward"].item() == np.float32(0.001)


@pytest.mark.parametrize(
    "bad, message",
    [
        (
            lambda td: td.set("steer", torch.zeros(3, 2)),
            r"'steer' has shape \(3, 2\), expected \(3, 1\)",
        ),
        (
            lambda td: td.set("steer", torch.tensor([[0.0], [math.nan], [0.0]])),
            r"'steer' is not finite for robot\(s\) \[1\]",
        ),
        (
            lambda td: td.set("speed_cmd", torch.tensor([[0.0], [0.0], [math.inf]])),
            r"'speed_cmd' is not finite for robot\(s\) \[2\]",
        ),
    ],
)
def test_bad_actions_raise_naming_the_problem(bad, message):
    env = MazeEnv("maze1", batch_size=[3], speed_control=True)
    env.reset()
    td = env.rand_action()
    bad(td)
    with pytest.raises(ValueError, match=message):
        env.step(td)


def test_missing_speed_action_is_named():
    env = MazeEnv("maze1", speed_control=True)
    env.reset()
    with pytest.raises(KeyError, match="needs action 'speed_cmd'"):
        env.step(TensorDict({"steer": torch.zeros(1)}, batch_size=[]))


def test_compiled_physics_falls_back_to_eager_when_compiling_fails(monkeypatch, caplog):
    def broken_compile(fn, **kwargs):
        def fail(*args):
            raise RuntimeError("no C++ compiler")

        return fail

    monkeypatch.setattr(torch, "compile", broken_compile)
    env, eager = MazeEnv("maze1", compile_physics=True), MazeEnv("maze1")
    env.reset(), eager.reset()
    with caplog.at_level(logging.WARNING):
        out = step(env, steer=0.5)
    assert "torch.compile failed" in caplog.text
    torch.testing.assert_close(out["observation"], step(eager, steer=0.5)["observation"])


def test_compiled_physics_matches_eager():
    rng = np.random.default_rng(2)
    compiled = MazeEnv("maze3", batch_size=[8], speed_control=True, compile_physics=True)
    eager = MazeEnv("maze3", batch_size=[8], speed_control=True)
    compiled.reset(), eager.reset()
    for _ in range(30):
        kw = dict(
            steer=rng.uniform(-1, 1, 8),
            speed_cmd=rng.uniform(-1, 1, 8),
            speed_on=rng.random(8) < 0.5,
        )
        a, b = step(compiled, **kw), step(eager, **kw)
        torch.testing.assert_close(a["observation"], b["observation"], atol=1e-5, rtol=0)
        assert torch.equal(a["done"], b["done"])


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA device")
def test_runs_on_cuda():
    env = MazeEnv("maze3", batch_size=[64], device="cuda", speed_control=True)
    td = env.rollout(20)
    assert td.device.type == "cuda"
    check_env_specs(env)


@pytest.mark.parametrize("turn, expected_deg", [(None, 5.0), (6.0, 6.0), (2.5, 2.5)])
def test_a_full_steer_turns_by_the_layouts_max_turn_in_every_face(turn, expected_deg):
    """MAZES.md (revised): 5deg per step in the paper's mazes; ``max_turn_deg`` sets it."""
    import gymnasium as gym

    overrides = {} if turn is None else {"max_turn_deg": turn}
    start = math.radians(90.0)  # maze1 starts heading up
    env = MazeEnv("maze1", **overrides)
    env.reset()
    theta = step(env, steer=1.0)["pose"][2].item()
    ref = ReferenceMaze.from_name("maze1", **({"max_turn_deg": 5.0} | overrides))
    ref.reset()
    ref.step(1.0)
    gym_env = gym.make("mdac/Maze1-v0", **overrides)
    gym_env.reset()
    gym_theta = gym_env.step(np.array([1.0], np.float32))[4]["theta"]
    for got in (theta, ref.theta, gym_theta):
        assert math.degrees(got - start) == pytest.approx(expected_deg, abs=1e-4)


def test_actions_that_require_grad_leave_no_autograd_history_in_the_env():
    """A policy's graph must not enter the state (it grew every step, memory without bound)."""
    env = MazeEnv("maze1", batch_size=[4], speed_control=True)
    weight = torch.ones(1, requires_grad=True)

    def policy(td):
        td["steer"] = torch.tanh(td["observation"][:, :1] * weight)
        td["speed_cmd"] = torch.tanh(td["observation"][:, 1:2] * weight)
        td["speed_on"] = torch.ones(4, 1, dtype=torch.bool)
        return td

    rollout = env.rollout(30, policy, break_when_any_done=False)
    assert rollout["steer"].requires_grad  # the caller's actions do carry a graph
    assert not env._state.requires_grad and env._state.grad_fn is None
    assert not env._obs.requires_grad
    for key in ("observation", "reward", "pose", "speed"):
        assert not rollout["next", key].requires_grad, key


def test_float64_actions_give_the_specs_float32_observations():
    env = MazeEnv("maze1", batch_size=[2], speed_control=True)
    env.reset()
    out = step(
        env,
        steer=np.array([0.3, -0.2]),
        speed_cmd=np.array([0.5, 0.1]),
        speed_on=np.array([True, False]),
        dtype=torch.float64,
    )
    for key in ("observation", "reward", "pose", "speed"):
        assert out[key].dtype == torch.float32, key
    assert env._state.dtype == torch.float32


@pytest.mark.parametrize(
    "mask, shown",
    [
        (torch.ones(4, 1), "torch.float32 of shape (4, 1)"),
        (torch.ones(4, 1, dtype=torch.int64), "torch.int64 of shape (4, 1)"),
        (torch.ones(4, 2, dtype=torch.bool), "torch.bool of shape (4, 2)"),
    ],
)
def test_a_reset_mask_of_the_wrong_dtype_or_shape_is_refused_by_name(mask, shown):
    env = MazeEnv("maze1", batch_size=[4])
    env.reset()
    with pytest.raises(
        ValueError, match=rf"_reset must be a bool mask of shape \(4, 1\), got {re.escape(shown)}"
    ):
        env.reset(TensorDict({"_reset": mask}, batch_size=[4]))


# -- a speed per robot -------------------------------------------------------------------

SPEEDS = [20.0, 30.0, 40.0, 55.0, 62.5, 35.0]  # cycled over the robots


def _rows(td) -> torch.Tensor:
    nxt = td["next"]
    keys = ("observation", "pose", "speed", "reward", "done", "success", "collision")
    keys += ("progress",) if "progress" in nxt.keys() else ()
    return torch.cat([nxt[k].float() for k in keys], -1)


def _lockstep(multi: MazeEnv, singles: list[MazeEnv], steps: int) -> int:
    """Step the env of many robots and one env per robot with the same random actions
    (resets as a collector does them); every robot's rows must be equal bitwise. Returns
    the episodes the robots finished."""
    g, n = torch.Generator().manual_seed(3), multi.batch_size.numel()
    td, tds, ended = multi.reset(), [e.reset() for e in singles], 0
    for i, first in enumerate(tds):  # the start, at each robot's own speed
        assert torch.equal(td["observation"][i], first["observation"][0]), i
    for t in range(steps):
        td["steer"] = torch.rand(n, 1, generator=g) * 2 - 1
        td["speed_cmd"] = torch.rand(n, 1, generator=g) * 2 - 1
        td["speed_on"] = torch.rand(n, 1, generator=g) < 0.5
        out, td = multi.step_and_maybe_reset(td)
        rows = _rows(out)
        for i, single in enumerate(singles):
            mine = tds[i]
            for key in ("steer", "speed_cmd", "speed_on"):
                mine[key] = out[key][i : i + 1]
            alone, tds[i] = single.step_and_maybe_reset(mine)
            assert torch.equal(rows[i], _rows(alone)[0]), (t, i)
        ended += int(out["next", "done"].sum())
    return ended


@pytest.mark.parametrize("maze", ["maze1", "maze3"])  # maze3 observes the speed / v0
def test_robots_at_their_own_speeds_step_bitwise_like_envs_of_one_speed(maze):
    """Eager: every reading, pose, speed, reward and flag of every step, across resets; 18
    robots, so the physics' vector kernels and their tails both carry robots."""
    speeds = [SPEEDS[i % len(SPEEDS)] for i in range(18)]
    kw = dict(speed_control=True, progress=True)
    multi = MazeEnv(maze, batch_size=[18], speed=speeds, **kw)
    singles = [MazeEnv(maze, batch_size=[1], speed=v, **kw) for v in speeds]
    assert _lockstep(multi, singles, 60) > 6
    assert [multi.robot_layout(i).settings.v0 for i in range(18)] == speeds


def test_robots_in_their_own_levels_at_their_own_speeds_step_like_one_env_each():
    """Each new level a robot draws starts at the robot's own speed (and observes it)."""
    from envs.generation import CorridorFamily
    from envs.levels import LevelSet

    levels = LevelSet.train(CorridorFamily(), 20)
    kw = dict(speed_control=True, pose_in_obs=True)
    speeds = SPEEDS[:5]
    multi = MazeEnv(levels, batch_size=[5], speed=speeds, level_streams=range(5), **kw)
    singles = [
        MazeEnv(levels, batch_size=[1], speed=v, level_streams=[i], **kw)
        for i, v in enumerate(speeds)
    ]
    assert _lockstep(multi, singles, 120) > 10
    assert int(multi.level_episodes.min()) > 1  # every robot has drawn a new level
    assert multi.robot_layout(3).settings.v0 == speeds[3]


def test_one_speed_for_every_robot_is_the_env_of_that_speed():
    """A list of equal speeds is the single-speed env itself (v0 a float, as always)."""
    env = MazeEnv("maze3", batch_size=[3], speed=[30.0] * 3)
    assert not env.physics.per_robot_speed and env.physics.v0 == 30.0
    assert MazeEnv("maze3", batch_size=[3], speed=[30.0, 31.0, 30.0]).physics.per_robot_speed


def test_a_bad_speed_per_robot_is_named():
    with pytest.raises(ValueError, match="speed has 2 entries for 3 robots"):
        MazeEnv("maze1", batch_size=[3], speed=[30.0, 40.0])
    with pytest.raises(Exception, match=r"speed=1e\+06"):
        MazeEnv("maze1", batch_size=[2], speed=[30.0, 1e6])


@pytest.mark.parametrize("world", ["maze3", "levels"])
def test_an_env_resumed_from_its_saved_state_steps_on_as_if_it_had_not_stopped(world):
    """What a checkpoint saves of the robots (``state_dict``) and a resumed run's first reset
    puts back (``resume_at``): mid-episode robots, each in its level, step on bitwise."""
    from envs.generation import CorridorFamily
    from envs.levels import LevelSet

    def make():
        if world == "levels":
            levels = LevelSet.train(CorridorFamily(), 5)
            return MazeEnv(levels, batch_size=[6], speed_control=True, level_streams=list(range(6)))
        return MazeEnv(world, batch_size=[6], speed_control=True)

    gen = torch.Generator().manual_seed(0)
    straight = make()

    def uniform() -> torch.Tensor:
        return torch.rand(6, 1, generator=gen) * 2 - 1

    moves = [actions(straight, uniform(), uniform(), uniform() > 0) for _ in range(60)]
    td = straight.reset()
    for move in moves[:30]:
        td = straight.step_and_maybe_reset(td.update(move))[1]
    saved = straight.state_dict()
    resumed = make()
    resumed.resume_at(saved)
    td_resumed = resumed.reset()
    assert torch.equal(td_resumed["observation"], td["observation"])
    for move in moves[30:]:
        out, td = straight.step_and_maybe_reset(td.update(move))
        out_r, td_resumed = resumed.step_and_maybe_reset(td_resumed.update(move))
        assert torch.equal(out["next", "observation"], out_r["next", "observation"])
        assert torch.equal(out["next", "reward"], out_r["next", "reward"])
    assert torch.equal(straight.state, resumed.state)
