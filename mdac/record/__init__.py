"""The run record: everything a run directory holds, written and read here and nowhere else.

- ``directory``: the directory's files and seed directories (every file name is there);
- ``counters``: where a run stands and which processes trained it (typed);
- ``files``: the formats of the CSVs, summaries, the greedy episode and config.yaml;
- ``checkpoint``: the checkpoint's payload, its atomic write and its safe read;
- ``writer``: what a training run writes, in order;
- ``lock``: one process per run directory;
- ``provenance``: the code and the world a run records;
- ``upgrade``: readers of the formats earlier releases wrote.

Training, resume, evaluation, export, the report and its caches go through it, so the
directory's contract has one owner (docs/architecture.md, "The run directory").
"""
