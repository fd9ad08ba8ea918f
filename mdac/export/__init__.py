"""Exporting a trained run's greedy policy to one standalone file (``exporter``: the graph,
pt2 or onnx, and loading it back) with its JSON contract (``contract``); docs/export.md.

    python -m mdac.export outputs/maze1/mdac/v0_default/seed0 --format pt2
"""

from mdac.export.contract import ObservationWidthError, check_observation, contract_path
from mdac.export.exporter import ExportedPolicy, export_run, load_exported, main

__all__ = [
    "ExportedPolicy",
    "ObservationWidthError",
    "check_observation",
    "contract_path",
    "export_run",
    "load_exported",
    "main",
]
