"""A recipe search's report: every trial's result and Optuna's own figures (docs/tuning.md).

    python scripts/tune_report.py multirun/tune_maze3_mdac        # the study in its sweep dir
    python scripts/tune_report.py multirun/tune_maze3_mdac --storage postgresql://host/db

Reads the study (``<sweep dir>/study.db`` unless ``--storage`` names the database; the study
is the sweep directory's name unless ``--study`` says otherwise) and each trial's own record
(``<sweep dir>/trial<k>/summary.json``), and writes into ``--out`` (default
``<sweep dir>/report``):

- ``trials.csv`` and ``trials.md``: every trial, its state, its objective, its figures on each
  validation world (success rate and mean speed, the mean over the trial's seeds), its
  minutes and its parameters;
- ``optimization_history.png`` and ``param_importances.png``: Optuna's figures
  (``optuna.visualization.matplotlib``; the importances by Optuna's default evaluator,
  PED-ANOVA in Optuna 5, from at least two completed trials);
- ``best.yaml``: the best trial, its objective and its parameters as overrides;
- ``study.json``: the study in figures (its trials, how many completed, the best trial and
  its objective, the training cost in core-hours), what docs quote (scripts/docs_figures.py).

Needs the ``tune`` extra (pip install -e '.[tune]').
"""

from __future__ import annotations

import argparse
import csv
import io
import logging
import math
import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # this checkout's mdac, plugins
log = logging.getLogger("tune_report")

FIGURES = (("success_rate", "success"), ("mean_speed", "speed"))


def load(sweep_dir: Path, storage: str | None, study_name: str | None):
    import optuna

    storage = storage or f"sqlite:///{sweep_dir.resolve() / 'study.db'}"
    if storage.startswith("sqlite:///") and not Path(storage.removeprefix("sqlite:///")).exists():
        raise SystemExit(f"no study database at {storage} (is {sweep_dir} a search's sweep dir?)")
    names = [s.study_name for s in optuna.get_all_study_summaries(storage)]
    name = study_name or (names[0] if len(names) == 1 else sweep_dir.name)
    if name not in names:
        raise SystemExit(f"no study {name!r} in {storage}: it holds {names} (--study NAME)")
    return optuna.load_study(study_name=name, storage=storage)


def trial_record(trial, sweep_dir: Path) -> dict | None:
    """The trial's run summary (None where the run wrote none: failed, or still running)."""
    from mdac.record.directory import SUMMARY
    from mdac.record.files import UnreadableRun, read_summary

    directory = Path(trial.user_attrs.get("directory") or sweep_dir / f"trial{trial.number}")
    if not directory.is_dir():  # a sweep dir moved since: its trial<k>/ beside the study
        directory = sweep_dir / directory.name
    try:
        return read_summary(directory / SUMMARY)
    except UnreadableRun as err:
        log.warning("trial %d: %s", trial.number, err)
        return None


def rows(study, sweep_dir: Path) -> tuple[list[dict], list[str], list[str]]:
    """One row per trial; the validation worlds and the parameters seen, in order."""
    out, worlds, params = [], [], []
    for trial in study.get_trials(deepcopy=False):
        summary = trial_record(trial, sweep_dir) or {}
        validation = summary.get("validation") or {}
        row = {
            "trial": trial.number,
            "state": trial.state.name,
            "objective": trial.value,
            "minutes": trial.duration.total_seconds() / 60 if trial.duration else None,
            "train minutes": summary["seconds"] / 60 if "seconds" in summary else None,
        }
        for world, figures in validation.items():
            if not isinstance(figures, dict):
                continue  # the objective itself
            worlds += [world] if world not in worlds else []
            for key, short in FIGURES:
                row[f"{world} {short}"] = figures.get(key)
        for name, value in trial.params.items():
            params += [name] if name not in params else []
            row[name] = value
        out.append(row)
    return out, worlds, params


def columns(worlds: list[str], params: list[str]) -> list[str]:
    figures = [f"{w} {short}" for w in worlds for _, short in FIGURES]
    return ["trial", "state", "objective", *figures, "minutes", "train minutes", *params]


def core_hours(table: list[dict], n_jobs: int) -> float:
    """The search's training cost: each batch of ``n_jobs`` trials (numbers k*n_jobs ..) is
    one process of one thread until its last trial ends, so the sum over batches of its
    longest trial's training time (its summary's seconds, over every process that trained
    it; start-up and compiles not counted)."""
    batches: dict[int, float] = {}
    for row in table:
        minutes = row.get("train minutes") or 0.0
        batch = row["trial"] // n_jobs
        batches[batch] = max(batches.get(batch, 0.0), minutes)
    return sum(batches.values()) / 60


def batch_size(sweep_dir: Path) -> int:
    """The search's trials per batch, from its multirun.yaml (1 where it holds none)."""
    import yaml

    path = sweep_dir / "multirun.yaml"
    config = yaml.safe_load(path.read_text()) if path.exists() else {}
    return int(((config.get("hydra") or {}).get("sweeper") or {}).get("n_jobs") or 1)


def text(value) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def write_csv(path: Path, table: list[dict], names: list[str]) -> None:
    buffer = io.StringIO(newline="")
    writer = csv.DictWriter(buffer, fieldnames=names, extrasaction="ignore")
    writer.writeheader()
    for row in table:
        writer.writerow({k: "" if row.get(k) is None else row[k] for k in names})
    path.write_text(buffer.getvalue())


def write_markdown(
    path: Path, study, table: list[dict], names: list[str], notes: list[str], cost: tuple
):
    states = {}
    for row in table:
        states[row["state"]] = states.get(row["state"], 0) + 1
    counts = ", ".join(f"{n} {s.lower()}" for s, n in sorted(states.items()))
    lines = [
        f"# Study {study.study_name}",
        "",
        f"{len(table)} trials ({counts or 'none'}); direction {study.direction.name.lower()}.",
        "",
        f"Training cost: {cost[0]:.2f} core-hours ({cost[1]} trials a batch, each batch one "
        "process of one thread: the sum over batches of its longest trial's training time).",
        "",
    ]
    done = [r for r in table if r["state"] == "COMPLETE"]
    if done:
        best = study.best_trial
        lines += [f"Best: trial {best.number}, objective {best.value:.4g}.", ""]
    lines += [f"- {note}" for note in notes] + ([""] if notes else [])
    short = [n.lstrip("+") for n in names]
    lines += ["| " + " | ".join(short) + " |", "|" + "---|" * len(names)]
    lines += ["| " + " | ".join(text(row.get(k)) for k in names) + " |" for row in table]
    path.write_text("\n".join(lines) + "\n")


def write_figures(study, out: Path) -> list[str]:
    """Optuna's optimisation history and parameter importances as PNG; a note for each
    figure that could not be made (too few completed trials)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import optuna
    from optuna.visualization import matplotlib as figures

    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    notes = []
    done = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    for name, plot, needs in (
        ("optimization_history.png", figures.plot_optimization_history, 1),
        ("param_importances.png", figures.plot_param_importances, 2),
    ):
        if len(done) < needs:
            notes.append(f"{name}: not made, {len(done)} completed trial(s) (needs {needs})")
            continue
        try:
            ax = plot(study)
        except (ValueError, RuntimeError) as err:  # e.g. every completed value the same
            notes.append(f"{name}: not made ({err})")
            continue
        ax.figure.set_size_inches(8, 5)
        ax.figure.tight_layout()
        ax.figure.savefig(out / name, dpi=120)
        plt.close(ax.figure)
    return notes


def write_best(path: Path, study) -> None:
    import yaml

    from hydra_plugins.mdac_optuna_sweeper.overrides import override_text

    best = study.best_trial
    record = {
        "study": study.study_name,
        "trial": best.number,
        "objective": best.value,
        "overrides": [override_text(k, v) for k, v in best.params.items()],
    }
    path.write_text(yaml.safe_dump(record, sort_keys=False))


def write_study(
    path: Path, study, table: list[dict], complete: list[dict], hours: float, n_jobs: int
) -> None:
    """``complete``: the rows of ``table`` whose trial completed."""
    from mdac.analysis.formatting import strict_json

    best = study.best_trial if complete else None
    record = {
        "study": study.study_name,
        "trials": len(table),
        "complete": len(complete),
        "trials_a_batch": n_jobs,
        "core_hours": hours,
        "best_trial": None if best is None else best.number,
        "best_objective": None if best is None else best.value,
        # ties: Optuna's best_trial is the first trial to reach the best value
        "trials_at_best": sum(r["objective"] == best.value for r in complete) if best else 0,
    }
    path.write_text(strict_json(record) + "\n")


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep_dir", type=Path, help="the search's sweep directory")
    parser.add_argument("--storage", default=None, help="the study's database URL")
    parser.add_argument("--study", default=None, help="the study's name")
    parser.add_argument("--out", type=Path, default=None, help="default: <sweep dir>/report")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        import optuna
    except ImportError:
        parser.error("needs Optuna: pip install -e '.[tune]'")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = load(args.sweep_dir, args.storage, args.study)
    out = args.out or args.sweep_dir / "report"
    out.mkdir(parents=True, exist_ok=True)
    table, worlds, params = rows(study, args.sweep_dir)
    names = columns(worlds, params)
    notes = write_figures(study, out)
    write_csv(out / "trials.csv", table, names)
    n_jobs = batch_size(args.sweep_dir)
    hours = core_hours(table, n_jobs)
    write_markdown(out / "trials.md", study, table, names, notes, (hours, n_jobs))
    complete = [r for r in table if r["state"] == "COMPLETE"]
    if complete:
        write_best(out / "best.yaml", study)
    write_study(out / "study.json", study, table, complete, hours, n_jobs)
    log.info("%d trials of study %r: %s", len(table), study.study_name, out)
    for note in notes:
        log.info(note)
    log.info("training cost: %.2f core-hours", hours)
    return {"trials": table, "notes": notes, "out": str(out), "core_hours": hours}


if __name__ == "__main__":
    main()
