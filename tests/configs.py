"""Run configs for tests: the schema's defaults with Hydra-style overrides, eager and quiet."""

from __future__ import annotations

import dataclasses

from mdac.config import RunConfig, make_config

EAGER = ("train.compile_physics=false", "train.compile_update=false", "train.progress=false")


def config(*overrides: str) -> RunConfig:
    """``make_config`` with compilation and the progress bar off (later overrides win)."""
    return make_config(*EAGER, *overrides)


def resumed(settings: RunConfig) -> RunConfig:
    """``settings`` with ``resume=true``: continue the run in its directory."""
    return dataclasses.replace(settings, resume=True)
