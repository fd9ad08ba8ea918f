"""A generated family's parameters are bounded before any level is drawn, each refusal
naming the key and the bound; a level the layout checks refuse every time says why; the
level generator's script names what it cannot write; a level's record says what its stored
bounds are (each case failed on f799024: hung, grew to gigabytes, raised numpy's error or
"no drivable level" instead of the cause, or a FileExistsError traceback)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import gymnasium
import pytest
import yaml
from jobs import train_job

import envs.generation
from envs.generation import BOUNDS_NOTE, CorridorFamily
from envs.layout import MAX_VERTICES, LayoutError
from mdac.config import ConfigError

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "generate_mazes.py"


def generate_main(argv: list[str]) -> list[Path]:
    """``python scripts/generate_mazes.py ARGV``, in this process."""
    spec = importlib.util.spec_from_file_location("generate_mazes", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.main(argv)


@pytest.fixture
def no_draws(monkeypatch):
    """A refusal must come before the first draw: drawing one fails the test."""

    def never(*args):
        raise AssertionError("the family drew a level before its parameters were checked")

    monkeypatch.setattr(envs.generation, "_draw", never)


def test_more_turns_than_a_layout_may_hold_are_refused_before_any_draw(no_draws, tmp_path):
    with pytest.raises(LayoutError, match=r"turns \[3000, 3000\]: .* more than a layout may"):
        CorridorFamily.from_dict({"turns": [3000, 3000]})
    family, roomless = CorridorFamily(), CorridorFamily(obstacle_rate=0.0)
    for f in (family, roomless):  # the bound is the layouts' own vertex limit
        most = f.max_turns()
        assert f.max_vertices(most) <= MAX_VERTICES < f.max_vertices(most + 1)
    most = family.max_turns()
    for turns in ([most + 1, most + 1], [3000, 3000], [2, 10**9]):
        with pytest.raises(
            LayoutError, match=rf"turns \[.*more than a layout may have.*at most {most} turns"
        ):
            CorridorFamily.from_dict({"turns": turns})
    with pytest.raises(LayoutError, match=rf"at most {roomless.max_turns()} turns$"):
        CorridorFamily.from_dict({"turns": [3000, 3000], "obstacle_rate": 0.0})
    # Every way in: train.py's config, Gymnasium's family=, the level generator's script.
    with pytest.raises((ConfigError, LayoutError), match=r"turns \[3000, 3000\].*at most"):
        train_job(tmp_path / "run", "maze=corridor", "+maze.family_parameters.turns=[3000,3000]")
    assert not (tmp_path / "run").exists()
    with pytest.raises(LayoutError, match=r"turns \[3000, 3000\].*at most"):
        gymnasium.make("mdac/Corridor-v0", family={"turns": [3000, 3000]})
    with pytest.raises(SystemExit):
        generate_main(
            ["--seeds", "0", "--out", str(tmp_path / "levels"), "--set", "turns=[3000,3000]"]
        )
    assert not (tmp_path / "levels").exists()


def test_a_levels_walls_have_the_vertices_the_bound_counts():
    for family in (CorridorFamily(obstacle_rate=0.0), CorridorFamily(obstacle_rate=1.0)):
        for seed in range(6):
            level = family.generate(seed)
            features = level.generated["features"]
            turns = sum(f["kind"] == "turn" for f in features)
            vertices = sum(len(ring) for ring in level.walls)
            assert vertices <= family.max_vertices(turns)
            if family.obstacle_rate == 0:
                assert vertices == family.max_vertices(turns)


@pytest.mark.parametrize(
    "raw, message",
    [
        (
            {"margin": 1e9},
            r"margin=1e\+09 and width=\[35.0, 60.0\] leave no room in world_size=500",
        ),
        ({"width": [59, 1e300]}, r"margin=10 and width=\[59, 1e\+300\] leave no room"),
        ({"world_size": 3000}, r"corridor family: world_size must be in \(0, 2000\], got 3000"),
        ({"settings": {"v0": 1e30}}, r"corridor family: settings.v0=1e\+30: at most 3571.43"),
        ({"straight": [0, 100]}, r"straight=\[0, 100\]: the shortest straight must be > 0"),
        ({"straight": [700, 800]}, r"straight=\[700, 800\]: .*\(at most 678.82"),
        ({"gap": 500}, r"gap=500 is not below world_size=500"),
        ({"room_widening": 60}, r"room_widening=60: .*twice it may be at most room_length"),
        ({"block": 100}, r"block=100 must be below room_length=100"),
    ],
)
def test_family_parameters_no_draw_can_meet_are_refused_by_key_and_bound(no_draws, raw, message):
    with pytest.raises(LayoutError, match=message):
        CorridorFamily.from_dict(raw)


def test_when_every_draw_fails_the_layout_checks_the_last_refusal_is_named(monkeypatch):
    """A block wider than the narrow room it stands in crosses the room's walls: the draws
    pass the family's own checks and parse_layout refuses each (20 draws keep it short)."""
    monkeypatch.setattr(envs.generation, "MAX_ATTEMPTS", 20)
    family = CorridorFamily.from_dict(
        {
            "turns": [0, 0],
            "straight": [280, 300],
            "width": [35, 40],
            "obstacle_rate": 1.0,
            "room_widening": 10.0,
            "room_length": 200.0,
            "block": 60.0,
        }
    )
    with pytest.raises(
        LayoutError,
        match=r"no drivable level .* was refused: walls\[0\] edge \d+ crosses walls\[1\]",
    ):
        family.generate(0)


def test_the_level_generator_names_an_output_it_cannot_write(tmp_path, capsys):
    with pytest.raises(SystemExit):
        generate_main(["--seeds", "0", "--out", "/dev/full"])
    assert "--out /dev/full: exists and is not a folder" in capsys.readouterr().err
    out = tmp_path / "levels"
    out.mkdir()
    (out / "corridor-0.yaml").symlink_to("/dev/full")  # every write: ENOSPC
    with pytest.raises(SystemExit):
        generate_main(["--seeds", "0", "--out", str(out)])
    assert f"could not write {out / 'corridor-0.yaml'} (No space left on device)" in (
        capsys.readouterr().err
    )


def test_a_levels_record_says_its_stored_bounds_are_estimates(tmp_path):
    (path,) = generate_main(["--seeds", "0", "--out", str(tmp_path)])
    record = yaml.safe_load(path.read_text())["generated"]
    assert record["bounds"] == BOUNDS_NOTE
    assert "estimates" in BOUNDS_NOTE and "no guarantee above 0.4 v0" in BOUNDS_NOTE
    assert all("speed_bound" in f for f in record["features"])
