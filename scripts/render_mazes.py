"""Regenerate the maze pictures in docs/: ``python scripts/render_mazes.py [OUT_DIR]``."""

from __future__ import annotations

import sys
from pathlib import Path

from PIL import Image

from envs import available_mazes, load_layout
from envs.rendering import render_layout


def main(out_dir: str = "docs") -> None:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for maze in available_mazes():
        path = out / f"{maze}.png"
        Image.fromarray(render_layout(load_layout(maze))).save(path)
        print(path)


if __name__ == "__main__":
    main(*sys.argv[1:])
