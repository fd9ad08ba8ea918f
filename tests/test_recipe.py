"""A training recipe (docs/recipe.md): ``recipe=<name>`` trains each method with the values
of the best trial of that method's own search, in the shapes the searches fixed;
``recipe=paper``, the default, is the paper's settings."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from mdac.composition import CONF_DIR, compose, missing_plugin, typed
from mdac.record.directory import CONFIG
from mdac.record.files import recorded_config
from mdac.record.upgrade import stored_config

ROOT = Path(__file__).resolve().parents[1]
SEARCHES = ROOT / "docs" / "results" / "search"
sys.path.insert(0, str(ROOT / "scripts"))
make_recipe = importlib.import_module("make_recipe")

METHODS = sorted(p.stem for p in (CONF_DIR / "method").glob("*.yaml"))
RECIPES = sorted(p.stem for p in (CONF_DIR / "recipe").glob("*.yaml") if p.stem != "paper")
# What a recipe sets: every key that shapes how a method learns, not its world or budget.
TRAINING_KEYS = ("learner", "worker", "reward", "network", "obs", "noise")


def as_recorded(config) -> dict:
    """A typed config as config.yaml holds it: lists, not tuples."""
    return json.loads(json.dumps(dataclasses.asdict(config)))


def values_files() -> list[tuple[str, str]]:
    """(recipe, method) of every recipe's values file."""
    return [
        (recipe, method)
        for recipe in RECIPES
        for method in METHODS
        if (CONF_DIR / "recipe_values" / f"{recipe}_{method}.yaml").exists()
    ]


def search_of(recipe: str, method: str) -> Path:
    return SEARCHES / f"tune_{recipe}_{method}"


@pytest.mark.parametrize("method", METHODS)
def test_the_paper_recipe_is_the_default_and_the_schema_s_settings(method):
    default, paper = (typed(compose(f"method={method}", *r)) for r in ((), ("recipe=paper",)))
    assert default == paper


@pytest.mark.parametrize(("recipe", "method"), values_files())
def test_a_recipe_trains_a_method_as_the_best_trial_of_its_search_did(recipe, method):
    best = make_recipe.best_trial(search_of(recipe, method))
    # The trial's record read as a resume reads it: today's schema, a key added since at its
    # default (reward.arrival: 0, what the trial trained with).
    record = search_of(recipe, method) / f"trial{best['trial']}" / CONFIG
    trial = as_recorded(stored_config(recorded_config(record)))
    config = as_recorded(typed(compose(f"recipe={recipe}", f"method={method}")))
    for key in TRAINING_KEYS:
        assert config[key] == trial[key], key
    assert config["train"]["updates_per_step"] == trial["train"]["updates_per_step"]


@pytest.mark.parametrize("recipe", RECIPES)
def test_a_recipe_s_values_files_are_what_its_searches_say(recipe):
    searches = [search_of(recipe, m) for r, m in values_files() if r == recipe]
    assert searches, f"recipe {recipe} has no values file (scripts/make_recipe.py)"
    assert make_recipe.main([recipe, *map(str, searches), "--check"]) == 0


def test_a_recipe_without_a_method_s_values_names_the_file_that_would_hold_them():
    line = missing_plugin("recipe_values/maze3_double_ddpg", ["maze3_mdac"])
    assert line.startswith("recipe=maze3: it has no values for method=double_ddpg")
    assert "conf/recipe_values/maze3_double_ddpg.yaml" in line


recipe_ladder = importlib.import_module("recipe_ladder")
greedy_curves = importlib.import_module("greedy_curves")
REPORTS = ROOT / "docs" / "results"


def test_the_ladder_figure_draws_each_report_s_seeds_and_names_a_report_without_the_condition(
    tmp_path,
):
    out = tmp_path / "ladder.png"
    reports = [str(REPORTS / n) for n in ("recipe_maze3", "recipe_maze3_preactivation")]
    assert recipe_ladder.main([*reports, "--v0", "40", "--goal", "0.8", "--out", str(out)]) == 0
    assert out.read_bytes().startswith(b"\x89PNG")
    with pytest.raises(
        SystemExit, match=r"recipe_maze3/results.json: 0 conditions of mdac at v0 55"
    ):
        recipe_ladder.main([reports[0], "--v0", "55", "--out", str(out)])


def test_the_greedy_curves_draw_each_method_s_seeds_and_name_a_folder_without_the_speed(tmp_path):
    out = tmp_path / "curves.png"
    runs = str(REPORTS / "recipe_maze3_preactivation" / "runs")
    assert greedy_curves.main([runs, "--v0", "40", "--mark", "80000", "--out", str(out)]) == 0
    assert out.read_bytes().startswith(b"\x89PNG")
    # ... and its means beside it, the report's final figure at the budget's end
    means = json.loads(out.with_suffix(".json").read_text())["methods"]
    assert set(means) == {"ddpg", "double_ddpg", "mdac"} and means["mdac"]["seeds"] == 10
    assert means["ddpg"]["mean"] == [0.0] * len(means["ddpg"]["steps"])
    assert means["mdac"]["steps"][:2] == [10000, 20000]
    with pytest.raises(SystemExit, match=r"runs: no run at v0 55 with evaluations"):
        greedy_curves.main([runs, "--v0", "55", "--out", str(out)])


def test_a_curve_point_averages_the_evaluations_up_to_it_and_a_stopped_seed_keeps_its_last():
    share = greedy_curves.moving_average(np.array([0.0, 1.0, 1.0, 0.0, 1.0]), window=2)
    assert share.tolist() == [0.0, 0.5, 1.0, 0.5, 0.5]
    grid = np.array([0.0, 5.0, 10.0, 25.0, 40.0])
    held = greedy_curves.on_grid(np.array([5.0, 20.0]), np.array([0.25, 0.75]), grid)
    assert np.isnan(held[0]) and held[1:].tolist() == [0.25, 0.25, 0.75, 0.75]
