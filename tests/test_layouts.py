"""Layouts are data: the shipped files are the spec's worlds, user files load, bad files are
refused."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import yaml

from envs import LayoutError, MazeEnv, available_mazes, load_layout
from envs.layout import LAYOUT_DIR, layout_digest
from envs.reference import LAYOUTS

# maze1's wall ring, read from its layout file: the bad layouts below are variants of it.
MAZE1_RING = yaml.safe_load((LAYOUT_DIR / "maze1.yaml").read_text())["walls"][0]

# The shipped worlds as they were checked against MAZES.md, vertex by vertex, against a
# transcription of the spec (7407ec7's envs/reference.py): the layout files are the one
# home of the geometry (the oracle reads them too), so their digests pin them to that check.
SPEC_DIGESTS = {
    "maze1": "7098c1a4ff431ae2",
    "maze2": "5cd269ec5ea7eda1",
    "maze3": "dd7a17968caf240f",
}


@pytest.mark.parametrize("maze", ["maze1", "maze2", "maze3"])
def test_shipped_layout_files_are_the_worlds_checked_against_the_spec(maze):
    layout = load_layout(maze)
    assert layout_digest(layout) == SPEC_DIGESTS[maze]
    assert len(layout.walls) == 1 and layout.settings.max_turn_deg == 5.0  # MAZES.md, revised
    spec = LAYOUTS[maze]  # ... and the float64 oracle reads the same world
    np.testing.assert_array_equal(layout.walls[0][:-1], np.asarray(spec["walls"][0], float))
    assert layout.start == spec["start"] and layout.target == spec["target"]
    assert dataclasses.asdict(layout.settings) == {
        k: spec[k] for k in dataclasses.asdict(layout.settings)
    }


def test_available_mazes_lists_the_three_paper_mazes():
    assert available_mazes() == ["maze1", "maze2", "maze3"]


def test_a_user_layout_file_builds_an_env(write_layout):
    path = write_layout(
        settings="{step_reward: 0.5, collision_reward: -2, success_divisor: 10, "
        "max_steps: 50, v0: 30, pose_in_obs: true, max_turn_deg: 5}"
    )
    env = MazeEnv(path, batch_size=[2])
    assert env.layout.settings.max_steps == 50
    assert env.reset()["observation"].shape == (2, 29)


def test_unknown_maze_name_lists_the_known_ones():
    with pytest.raises(LayoutError, match=r"unknown maze 'maze9'.*maze1"):
        load_layout("maze9")


def test_missing_layout_file_is_named(tmp_path):
    with pytest.raises(LayoutError, match="does not exist"):
        load_layout(tmp_path / "nope.yaml")


BAD_LAYOUTS = {
    "open polygon": (
        {"walls": json.dumps([MAZE1_RING[:-1]])},  # maze1's ring without its closing vertex
        r"walls\[0\] is an open polygon",
    ),
    "self-crossing polygon": (
        # A bow tie: edges (20,20)-(300,200) and (300,20)-(20,200) cross.
        {"walls": "[[[20, 20], [300, 200], [300, 20], [20, 200], [20, 20]]]"},
        r"walls\[0\] is self-crossing",
    ),
    "NaN coordinate": (
        {
            "walls": "[[[20, 20], [60, 20], [60, .nan], [300, 160], [300, 200], [20, 200], [20, 20]]]"
        },
        r"walls\[0\]\[2\]\[1\] is not finite",
    ),
    "infinite setting": (
        {
            "settings": "{step_reward: .inf, collision_reward: -1, success_divisor: "
            "700, max_steps: 1000, v0: 40, pose_in_obs: false, max_turn_deg: 5}"
        },
        r"settings.step_reward is not finite",
    ),
    "start on a wall": ({"start": "[55, 40, 90]"}, r"start \(55.0, 40.0\) is 5 from a wall"),
    "start outside the maze": ({"start": "[400, 400, 0]"}, r"cannot be reached"),
    "unreachable target": (
        # A wall across the road (as a second polygon, a thin box) blocks the way.
        {
            "walls": json.dumps(
                [MAZE1_RING, [[150, 161], [152, 161], [152, 199], [150, 199], [150, 161]]]
            )
        },
        r"target \[260.0, 160.0, 300.0, 200.0\] cannot be reached",
    ),
    "target too narrow for the disk": ({"target": "[20, 20, 25, 25]"}, r"cannot be reached"),
    "inverted target": ({"target": "[300, 160, 260, 200]"}, r"min < max"),
    "missing key": ({"target": None}, r"missing key\(s\) \['target'\]"),
    "negative v0": (
        {
            "settings": "{step_reward: 0, collision_reward: -1, success_divisor: 700, "
            "max_steps: 1000, v0: -4, pose_in_obs: false, max_turn_deg: 5}"
        },
        r"settings.v0 must be > 0",
    ),
    "unknown setting": (
        {
            "settings": "{step_reward: 0, collision_reward: -1, success_divisor: 700, "
            "max_steps: 1000, v0: 4, pose_in_obs: false, max_turn_deg: 5, gravity: 9}"
        },
        r"unknown \['gravity'\]",
    ),
    "turn rate of zero": (
        {
            "settings": "{step_reward: 0, collision_reward: -1, success_divisor: 700, "
            "max_steps: 1000, v0: 4, pose_in_obs: false, max_turn_deg: 0}"
        },
        r"settings.max_turn_deg must be in \(0, 90\], got 0",
    ),
    "turn rate missing": (
        {
            "settings": "{step_reward: 0, collision_reward: -1, success_divisor: 700, "
            "max_steps: 1000, v0: 4, pose_in_obs: false}"
        },
        r"missing \['max_turn_deg'\]",
    ),
    "wall outside the world": (
        {"walls": "[[[20, 20], [30000, 20], [30000, 200], [20, 200], [20, 20]]]"},
        r"walls\[0\]\[1\] \[30000.0, 20.0\] lies outside the world \[0, 500\]",
    ),
    "world size of zero": ({"world_size": "0"}, r"world_size must be in \(0, 2000\], got 0"),
    "too few vertices": ({"walls": "[[[0, 0], [10, 0], [0, 0]]]"}, r"at least 4 vertices"),
    "not YAML": ({"start": "[40, 40"}, r"not valid YAML"),
}


@pytest.mark.parametrize("case", list(BAD_LAYOUTS))
def test_bad_layout_is_refused_naming_file_and_problem(write_layout, case):
    fields, message = BAD_LAYOUTS[case]
    path = write_layout(name=case.replace(" ", "_"), **fields)
    with pytest.raises(LayoutError, match=message) as err:
        load_layout(path)
    assert path in str(err.value)


def test_walls_of_two_polygons_crossing_are_refused(write_layout):
    path = write_layout(
        walls=json.dumps([MAZE1_RING, [[100, 150], [120, 150], [120, 170], [100, 170], [100, 150]]])
    )
    with pytest.raises(LayoutError, match=r"walls\[0\] edge \d+ crosses walls\[1\]"):
        load_layout(path)


@pytest.mark.parametrize(
    "override, message",
    [
        ({"v0": 0.0}, "v0 must be > 0"),
        ({"max_steps": 0}, "max_steps must be a positive integer"),
        ({"step_reward": float("nan")}, "step_reward must be a finite number"),
        ({"max_turn_deg": 91}, r"max_turn_deg must be in \(0, 90\]"),
        ({"max_turn_deg": float("inf")}, "max_turn_deg must be a finite number"),
    ],
)
def test_bad_keyword_overrides_are_refused(override, message):
    with pytest.raises(LayoutError, match=message):
        MazeEnv("maze1", **override)


def test_unknown_keyword_override_names_the_allowed_ones():
    with pytest.raises(TypeError, match=r"unknown maze setting\(s\) \['gravity'\].*max_steps"):
        MazeEnv("maze1", gravity=9.8)
