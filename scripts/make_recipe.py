"""Write a recipe's values from its searches: each method's best trial as
conf/recipe_values/<recipe>_<method>.yaml (docs/recipe.md).

    python scripts/make_recipe.py maze3 docs/results/search/tune_maze3_{ddpg,double_ddpg,mdac}
    python scripts/make_recipe.py maze3 docs/results/search/tune_maze3_* --check

Each search's sweep directory holds ``report/best.yaml`` (``scripts/tune_report.py``: the
study's best trial and its objective) and the trial's own record (its ``config.yaml``: every
value it trained with, its method). The values file holds, as that record has them, every
value of how a method learns that may differ between the members of one stack (the
learner's, the noise schedule, the progress weights, the arrival bonus, the pre-activation
penalty: ``recipe_values``), the ones the search
drew and the ones its preset fixed alike; the recipe's own file (conf/recipe/<recipe>.yaml)
holds what every method shares (the shapes). ``--check`` writes nothing and fails where a
committed file differs from what the searches say.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's mdac

VALUES_DIR = ROOT / "conf" / "recipe_values"


def recipe_values() -> list[str]:
    """The keys of a method's values: the member values (``mdac.config.members``) of its
    learner, noise, reward and worker, but the reward's name (the recipe's own file picks
    it)."""
    from mdac.config.members import MEMBER_VALUES

    return [
        k
        for k in MEMBER_VALUES
        if k.split(".")[0] in ("learner", "noise", "reward", "worker") and k != "reward.name"
    ]


def best_trial(sweep_dir: Path) -> dict:
    """The search's best trial: study, trial, objective, and its record (``config``), read
    as a resume reads it: today's schema, a key added since the search at its default (the
    behaviour the trial trained with)."""
    from mdac.config import ConfigError
    from mdac.record.directory import CONFIG
    from mdac.record.files import recorded_config
    from mdac.record.upgrade import stored_config

    path = sweep_dir / "report" / "best.yaml"
    if not path.exists():
        raise SystemExit(f"{path}: missing (python scripts/tune_report.py {sweep_dir} writes it)")
    best = yaml.safe_load(path.read_text())
    if not isinstance(best, dict) or not {"study", "trial", "objective", "overrides"} <= set(best):
        raise SystemExit(f"{path}: not a search's best trial (study, trial, objective, overrides)")
    config = sweep_dir / f"trial{best['trial']}" / CONFIG  # the sweeper's trial_subdir
    try:
        record = stored_config(recorded_config(config))
        best["config"] = json.loads(json.dumps(dataclasses.asdict(record)))  # lists, not tuples
        best["method"] = best["config"]["method"]["name"]
    except (OSError, yaml.YAMLError, ValueError, ConfigError, KeyError, TypeError) as err:
        raise SystemExit(f"{config}: cannot read the trial's record ({err})") from None
    return best


def values_text(recipe: str, sweep_dir: Path, best: dict) -> str:
    """The values file: each of ``recipe_values``' keys as the best trial's record has it."""
    from mdac.config import put, select

    values: dict = {}
    for key in recipe_values():
        try:
            put(values, key, select(best["config"], key))
        except KeyError:
            raise SystemExit(
                f"trial {best['trial']} of {sweep_dir}: its record has no {key}"
            ) from None
    where = (
        sweep_dir.resolve().relative_to(ROOT)
        if sweep_dir.resolve().is_relative_to(ROOT)
        else sweep_dir
    )
    head = (
        "# @package _global_\n"
        f"# The {recipe} recipe's values for {best['method']} (conf/recipe/{recipe}.yaml): trial"
        f" {best['trial']} of study {best['study']},\n"
        f"# objective {best['objective']:.4f}, the best of its search ({where}).\n"
        f"# Written by scripts/make_recipe.py {recipe} ...: run it again, do not edit by hand.\n"
    )
    return head + yaml.safe_dump(values, sort_keys=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("recipe", help="the recipe's name: conf/recipe/<recipe>.yaml")
    parser.add_argument("sweep_dirs", nargs="+", type=Path, help="each method's search")
    parser.add_argument("--check", action="store_true", help="compare, write nothing")
    args = parser.parse_args(argv)
    if not (ROOT / "conf" / "recipe" / f"{args.recipe}.yaml").exists():
        parser.error(f"recipe {args.recipe!r}: no conf/recipe/{args.recipe}.yaml")
    written, stale, methods = [], [], set()
    for sweep_dir in args.sweep_dirs:
        best = best_trial(sweep_dir)
        if best["method"] in methods:
            parser.error(f"two searches of {best['method']} ({sweep_dir}): one a method")
        methods.add(best["method"])
        path = VALUES_DIR / f"{args.recipe}_{best['method']}.yaml"
        text = values_text(args.recipe, sweep_dir, best)
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(path)
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
            written.append(path)
    for path in written:
        print(f"wrote {path.relative_to(ROOT)}")
    for path in stale:
        print(f"{path.relative_to(ROOT)}: differs from its search", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    raise SystemExit(main())
