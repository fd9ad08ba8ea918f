"""Exporting a trained run's greedy policy to one standalone file (``exporter``: the graph,
pt2 or onnx, and loading it back) with its JSON contract (``contract``), and reading both
so that nothing in the file can run code (``reading``); docs/export.md.

    python -m mdac.export outputs/maze1/mdac/v0_default/seed0 --format pt2
"""

from mdac.export.exporter import ExportedPolicy, export_run, load_exported, main
from mdac.export.reading import (
    ExportFileError,
    ObservationWidthError,
    check_observation,
    contract_path,
)

__all__ = [
    "ExportFileError",
    "ExportedPolicy",
    "ObservationWidthError",
    "check_observation",
    "contract_path",
    "export_run",
    "load_exported",
    "main",
]
