"""What a training run writes into its directory, in one place: its config, its CSV rows,
its checkpoints and, at the end, its summaries and final greedy episodes.

Nothing is written when a ``RunWriter`` is made; ``open`` (once the run's settings and world
are accepted) cuts the CSVs back to the checkpoint the run continues from, or removes those
of a fresh run, and writes config.yaml.
"""

from __future__ import annotations

from mdac.record.checkpoint import save_checkpoint
from mdac.record.counters import RunCounters
from mdac.record.directory import RunDirectory
from mdac.record.files import (
    EPISODE_FIELDS,
    EVAL_FIELDS,
    CsvLog,
    batched_summary,
    truncate_csv,
    write_config,
    write_greedy,
    write_json,
)


class RunWriter:
    """``resolved``: the run's resolved config as config.yaml holds it (world and code
    included), or None for a run started from code without one (no config.yaml)."""

    def __init__(self, directory: RunDirectory, counters: RunCounters, resolved: dict | None):
        self.directory, self.counters, self.resolved = directory, counters, resolved
        self.episode_logs: list[CsvLog] = []
        self.eval_logs: list[CsvLog] = []

    def open(self) -> None:
        for d, c in zip(self.directory.seed_dirs(), self.counters.seeds, strict=True):
            d.path.mkdir(parents=True, exist_ok=True)
            if c.episodes == 0:  # a fresh run owns its CSVs
                d.episodes.unlink(missing_ok=True)
                d.evals.unlink(missing_ok=True)
            truncate_csv(d.episodes, c.episodes)  # rows written after the checkpoint go
            truncate_csv(d.evals, c.episodes)
            self.episode_logs.append(CsvLog(d.episodes, EPISODE_FIELDS))
            self.eval_logs.append(CsvLog(d.evals, EVAL_FIELDS))
        self.write_config()

    def write_config(self) -> None:
        """config.yaml with the history so far, replaced atomically (at each checkpoint)."""
        if self.resolved is not None:
            write_config(self.directory.config, self.resolved, self.counters.history_dicts())

    def episode(self, i: int, row: dict) -> None:
        self.episode_logs[i].write(row)

    def evaluation(self, i: int, row: dict) -> None:
        self.eval_logs[i].write(row)

    def checkpoint(self, payload: dict) -> None:
        self.write_config()
        save_checkpoint(self.directory.checkpoint, payload)

    def summaries(
        self,
        per_seed: list[dict],
        final: list[dict],
        provenance: dict,
        validation: dict | None = None,
    ) -> dict:
        """Each seed's summary.json and final greedy episode; of a seed-batched run also the
        run's summary.json (with ``validation``, the run's figures over its seeds). Returns
        the run's summary."""
        for d, summary, episode in zip(self.directory.seed_dirs(), per_seed, final, strict=True):
            write_greedy(d.greedy, episode)
            write_json(d.summary, summary)
        if not self.directory.batched:
            return per_seed[0]
        seeds = list(self.directory.seeds)
        summary = batched_summary(self.counters, per_seed, seeds, provenance, validation)
        write_json(self.directory.summary, summary)
        return summary

    def close(self) -> None:
        for log_file in self.episode_logs + self.eval_logs:
            log_file.close()
