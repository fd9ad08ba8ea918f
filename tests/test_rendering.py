"""Frames show the maze, target, robot and rays; episodes save as GIF and MP4."""

from __future__ import annotations

import imageio.v2 as imageio
import numpy as np
import pytest

from envs import MazeEnv, MazeGymEnv, save_episode
from envs.rendering import ROBOT, TARGET, WALL


def count(frame, color):
    return int((frame == np.array(color, np.uint8)).all(-1).sum())


def test_rgb_array_frame_draws_walls_target_and_robot():
    env = MazeGymEnv("maze2", render_mode="rgb_array")
    env.reset()
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert count(frame, WALL) > 1000 and count(frame, TARGET) > 1000 and count(frame, ROBOT) > 100


def test_robot_is_drawn_where_it_is():
    env = MazeGymEnv("maze1", render_mode="rgb_array", speed=20.0)
    env.reset()
    before = env.render()
    for _ in range(30):
        env.step(np.zeros(1, np.float32))  # straight up the first corridor
    after = env.render()
    rows_before = np.nonzero((before == ROBOT).all(-1).any(1))[0]
    rows_after = np.nonzero((after == ROBOT).all(-1).any(1))[0]
    assert rows_after.mean() < rows_before.mean() - 50  # y up in the world is up in the image


def test_torchrl_env_renders_a_chosen_robot():
    env = MazeEnv("maze3", batch_size=[3])
    env.reset()
    assert count(env.render(index=2), ROBOT) > 50


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_episode_saves_as_video(tmp_path, suffix):
    env = MazeGymEnv("maze1", render_mode="rgb_array", render_size=200)
    env.reset()
    frames = [env.render()]
    for _ in range(6):
        env.step(np.array([0.5], np.float32))
        frames.append(env.render())
    path = save_episode(frames, tmp_path / f"episode{suffix}", fps=5)
    back = imageio.mimread(path)
    assert len(back) == len(frames)


def test_unknown_video_suffix_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"unsupported video suffix '\.avi'"):
        save_episode([np.zeros((4, 4, 3), np.uint8)], tmp_path / "x.avi")


def test_a_frame_s_extent_puts_each_wall_pixel_at_its_world_coordinates():
    """``frame_extent`` is what the evaluation's route.png draws the frame on: maze1's
    target, [260, 300] x [160, 200], is where its green pixels are."""
    from envs import load_layout
    from envs.rendering import frame_extent, render_frame

    layout = load_layout("maze1")
    frame = render_frame(layout, (40.0, 40.0, 0.0))
    x0, x1, y0, y1 = frame_extent(layout)
    height, width = frame.shape[:2]
    ys, xs = np.nonzero((frame == TARGET).all(-1))
    world_x = x0 + (xs + 0.5) / width * (x1 - x0)
    world_y = y1 - (ys + 0.5) / height * (y1 - y0)  # image rows run down, y up
    assert abs(world_x.min() - 260) < 1.5 and abs(world_x.max() - 300) < 1.5
    assert abs(world_y.min() - 160) < 1.5 and abs(world_y.max() - 200) < 1.5
