"""Regenerate the maze pictures in docs/: ``python scripts/render_mazes.py [OUT_DIR]``."""

from __future__ import annotations

import argparse
from pathlib import Path

from PIL import Image

from envs import available_mazes, load_layout
from envs.rendering import render_layout


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split(":")[0])
    parser.add_argument(
        "out_dir", nargs="?", default="docs", help="where <maze>.png go (default: docs)"
    )
    out = Path(parser.parse_args(argv).out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for maze in available_mazes():
        path = out / f"{maze}.png"
        Image.fromarray(render_layout(load_layout(maze))).save(path)
        print(path)


if __name__ == "__main__":
    main()
