"""Trained policies run, in one place: a run's checkpoint as a greedy policy in the world it
trained in (``load_run``), its greedy episodes on a split of levels or in another maze, and
each seed's evaluation on held-out levels that the generalization report reads.

The evaluation command (``python -m mdac.evaluate``), the export and the report all take
their policies from here; nothing else of ``mdac.analysis`` runs one. A seed's evaluation is
cached beside its CSVs (``levels_eval.json``, evaluated again when its checkpoint changes),
and the log says which seeds were evaluated from their checkpoints and which were read from
their caches.
"""

from __future__ import annotations

import dataclasses
import hashlib
import logging
from pathlib import Path

from envs.levels import LevelSet
from mdac.agents import make_agent
from mdac.analysis.metrics import corner_speeds
from mdac.analysis.runs import RunRecord
from mdac.record.checkpoint import counters_of, read_checkpoint
from mdac.record.directory import CHECKPOINT, LEVELS_EVAL, RunDirectory, checkpoint_of
from mdac.record.files import UnreadableRun, greedy_columns, read_json, write_json
from mdac.record.provenance import world_from_record
from mdac.record.upgrade import stored_config
from mdac.training.builders import (
    check_observation_width,
    evaluation_levels,
    make_env,
    zero_shot_layout,
)
from mdac.training.greedy import greedy_episodes, greedy_summary, summarize

log = logging.getLogger(__name__)

TEST_LEVELS = 100  # held-out levels each seed is evaluated on (and as many training levels)
ZERO_SHOT = ("maze1", "maze2")  # the paper's mazes with the same observation (no pose)
ROUTES_KEPT = 4  # test levels whose routes the cache keeps (the route figure's)
FIGURES = ("success_rate", "mean_steps", "mean_speed")
# What a seed's cached evaluation means; raise it when the same keys come to hold other
# figures (a cache of another version, or lacking a key this code writes, is done again).
EVALUATION_VERSION = 1


def load_run(run_dir: str | Path, device: str | None = None):
    """(settings, greedy policy, env, counters) of one seed of a run, from its checkpoint.

    ``run_dir`` is a run directory, or one seed's directory ``<run>/seed<k>`` of a
    seed-batched run (its checkpoint is in ``<run>``).
    """
    settings, agent, i, env, counters = load_agent(run_dir, device)
    return settings, agent.single_policy(i), env, counters


def load_agent(run_dir: str | Path, device: str | None = None):
    """(settings, training agent, the seed's index in it, env, counters): ``load_run``'s
    parts before the seed's policy is taken out, for a look at its critics too."""
    run_dir = Path(run_dir)
    path = checkpoint_of(run_dir)
    state = read_checkpoint(path)  # data only; copied to the device below
    settings = stored_config(state["settings"])
    settings.device = device or settings.device
    settings.train.compile_physics = settings.train.compile_update = False
    i = RunDirectory.of(path.parent, settings.seed_list).seed_index(run_dir)
    agent = make_agent(settings, state["obs_dim"])
    agent.load_state_dict(state["agent"])
    # The world the run trained in, as it stored it (not what the layout file says today).
    layout = world_from_record(state["world"]) if "world" in state else None
    if isinstance(layout, LevelSet):  # one robot on the first training level
        env = one_seed_env(settings, layout.replace(draw_mode="fixed"), streams=[0])
    else:
        env = one_seed_env(settings, layout)
    return settings, agent, i, env, counters_of(state).seeds[i]


def one_seed_env(settings, layout, batch: int = 1, streams: list[int] | None = None):
    """An env for one seed's policy: a run may train several seeds in one process, but an
    evaluation drives one seed's robots (``batch`` of them, robot i on level stream
    ``streams[i]`` of a level set)."""
    return make_env(
        dataclasses.replace(settings, seeds=1), batch=batch, layout=layout, streams=streams
    )


def zero_shot_env(settings, run_env, maze: str):
    """One robot in ``maze`` with the speed and turn rate of the run's world (``run_env``'s;
    the maze's own rewards and limits), refused unless its observation has the width the
    policy reads."""
    world = run_env.levels if run_env.levels is not None else run_env.layout
    env = one_seed_env(settings, zero_shot_layout(world, maze))
    width = run_env.observation_spec["observation"].shape[-1]
    check_observation_width(env, width, f"--maze {maze}")
    return env


def evaluate_levels(settings, policy, world, split: str, episodes: int) -> dict:
    """One greedy episode on each level of ``evaluation_levels(world, split, episodes)``."""
    levels = evaluation_levels(world, split, episodes)
    env = one_seed_env(settings, levels, batch=levels.count, streams=list(range(levels.count)))
    seeds = env.level.tolist()
    result = summarize(greedy_episodes(policy, env))
    for seed, episode in zip(seeds, result["episodes"], strict=True):
        episode["level"] = seed
    return {
        "split": split,
        "levels": [levels.start, levels.start + levels.count],
        **result,
        "env": env,
    }


def is_level_run(run: RunRecord) -> bool:
    """Did the run train on a family's levels (``maze=corridor``), not on one maze?"""
    return "family" in (run.config.get("world") or {})


def _checkpoint_digest(path: Path) -> str:
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()[:16]


def seed_evaluations(runs: list[RunRecord], levels: int = TEST_LEVELS) -> dict[Path, dict]:
    """Each seed's evaluation (``seed_evaluation``), by its path; a seed that cannot be
    evaluated is left out, named. The log says how many were evaluated from their
    checkpoints (each one named as it starts) and how many read from their caches."""
    evaluations, evaluated = {}, 0
    for run in runs:
        try:
            evaluations[run.path], ran = seed_evaluation(run, levels)
        except (UnreadableRun, ValueError) as err:  # one run that cannot be evaluated
            log.warning("generalization: skipping %s: %s", run.path, err)
            continue
        evaluated += ran
    if evaluations:
        log.info(
            "generalization: %d seed(s) evaluated from their checkpoints (greedy episodes "
            "on %d test and training levels), %d read from their %s",
            evaluated,
            levels,
            len(evaluations) - evaluated,
            LEVELS_EVAL,
        )
    return evaluations


def seed_evaluation(run: RunRecord, levels: int = TEST_LEVELS) -> tuple[dict, bool]:
    """One seed's greedy figures on ``levels`` test and training levels (a paper-maze run:
    one episode on its maze) and zero-shot on the paper's other mazes, with every level
    episode's corner speeds, and whether its policy ran for them: cached in the seed's
    folder, and evaluated again where the checkpoint, the number of levels or what the
    evaluation holds (``_evaluated``) changed."""
    checkpoint, cache = run.job / CHECKPOINT, run.files.levels_eval
    try:
        saved = read_json(cache)
    except UnreadableRun as err:  # a damaged cache is no result: evaluated again below
        log.warning("generalization: %s", err)
        saved = None
    if saved is not None and not isinstance(saved, dict):
        log.warning("generalization: %s is not an evaluation; evaluated again", cache)
        saved = None
    current = (
        saved is not None
        and saved.get("levels") == levels
        and (saved.get("version", 1) == EVALUATION_VERSION)
    )
    if not checkpoint.exists():  # a kept copy (--keep-runs): its evaluation was kept with it
        if not current:
            raise UnreadableRun(
                f"{run.path}: no {CHECKPOINT} to evaluate and no {LEVELS_EVAL} "
                f"of {levels} levels (version {EVALUATION_VERSION})"
            )
        if missing := [k for k in _evaluated(run) if k not in saved]:
            log.warning(
                "generalization: %s/%s holds no %s (kept by older code; no "
                "checkpoint to evaluate again)",
                run.path,
                LEVELS_EVAL,
                ", ".join(missing),
            )
        log.debug("generalization: %s: its kept %s", run.path, LEVELS_EVAL)
        return saved, False
    digest = _checkpoint_digest(checkpoint)
    if current and saved.get("checkpoint") == digest and set(_evaluated(run)) <= set(saved):
        log.debug("generalization: %s: its %s (checkpoint unchanged)", run.path, LEVELS_EVAL)
        return saved, False
    log.info("generalization: evaluating the checkpoint of %s", run.path)
    settings, policy, env, counters = load_run(run.path)
    out = {
        "version": EVALUATION_VERSION,
        "checkpoint": digest,
        "levels": levels,
        "trained_episodes": counters.episodes,
    }
    if is_level_run(run):
        world, splits = env.levels, ("train", "test")
    else:  # a paper-maze run: its own maze is what it trained on
        world, splits = env.layout, ("test",)
        result = greedy_summary(policy, env, 1)
        out["train"] = {k: result[k] for k in FIGURES}
    for split in splits:
        result = evaluate_levels(settings, policy, world, split, levels)
        level_env = result.pop("env")
        per_level = []
        for k, episode in enumerate(result["episodes"]):
            layout = level_env.levels.layout(episode["level"])
            corners = corner_speeds(layout.turns, greedy_columns(episode))
            per_level.append(
                {
                    "level": episode["level"],
                    "success": episode["success"],
                    "steps": episode["steps"],
                    "mean_speed": episode["mean_speed"],
                    **corners,
                    **({"route": _route(episode)} if split == "test" and k < ROUTES_KEPT else {}),
                }
            )
        out[split] = {**{k: result[k] for k in FIGURES}, "per_level": per_level}
    for maze in _evaluated(run)[2:]:
        result = greedy_summary(policy, zero_shot_env(settings, env, maze), 1)
        out[maze] = {k: result[k] for k in FIGURES}
    write_json(cache, out, indent=None)
    return out, True


def _evaluated(run: RunRecord) -> tuple[str, ...]:
    """What a seed's evaluation holds: its training levels (a paper-maze run: its maze) and
    the test levels, then each paper maze it did not train on, zero-shot."""
    return ("train", "test", *(m for m in ZERO_SHOT if is_level_run(run) or m != run.maze))


def _route(episode: dict) -> list[list[float]]:
    """x, y, speed after every step (``greedy_columns``' rows 1..; rounded: the cache stays
    small), for the route figures."""
    columns = greedy_columns(episode)
    rows = zip(*(columns[k][1:] for k in ("x", "y", "speed")), strict=True)
    return [[round(float(v), 1) for v in row] for row in rows]
