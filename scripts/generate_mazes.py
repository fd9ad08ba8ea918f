"""Write generated levels as layout files, and one picture sheet of them.

    python scripts/generate_mazes.py --family corridor --seeds 0 1 2 3 --out DIR
    python scripts/generate_mazes.py --family corridor --seeds 0-15 --out DIR --set width=[40,50]

Each level becomes ``DIR/<family>-<seed>.yaml``, a layout file that ``MazeEnv`` (and
``python train.py maze.layout=DIR/corridor-3.yaml``) loads like any drawn maze; its
``generated`` entry lists each turn and block with its speed bounds. ``DIR/sheet.png`` shows
them side by side, the robot at its start with its rays, each titled with its seed and its
tightest bound. The same command writes the same bytes every time.
"""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

import numpy as np
import yaml
from PIL import Image, ImageDraw

from envs.generation import FAMILIES
from envs.layout import LayoutError, layout_to_dict
from envs.rendering import render_layout

log = logging.getLogger(__name__)
TILE = 300  # pixels per level in the sheet
COLUMNS = 4


def parse_seeds(values: list[str]) -> list[int]:
    """``0 1 2`` and ``0-15`` (both ends included)."""
    seeds = []
    for value in values:
        lo, _, hi = value.partition("-")
        try:
            seeds += list(range(int(lo), int(hi) + 1)) if hi else [int(lo)]
        except ValueError:
            raise SystemExit(f"--seeds: {value!r} is not a seed or a range like 0-15") from None
    return seeds


def sheet(tiles: list[np.ndarray], titles: list[str]) -> Image.Image:
    rows = -(-len(tiles) // COLUMNS)
    image = Image.new("RGB", (COLUMNS * TILE, rows * (TILE + 16)), (255, 255, 255))
    draw = ImageDraw.Draw(image)
    for k, (tile, title) in enumerate(zip(tiles, titles, strict=True)):
        x, y = (k % COLUMNS) * TILE, (k // COLUMNS) * (TILE + 16)
        picture = Image.fromarray(tile)
        picture.thumbnail((TILE, TILE))
        image.paste(picture, (x, y + 16))
        draw.text((x + 4, y + 2), title, fill=(0, 0, 0))
    return image


def main(argv: list[str] | None = None) -> list[Path]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--family", default="corridor", choices=sorted(FAMILIES))
    parser.add_argument("--seeds", nargs="+", default=["0-3"], help="level seeds, or ranges a-b")
    parser.add_argument("--out", required=True, help="folder for the layout files and sheet.png")
    parser.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="family parameters, as YAML values (width=[40,50])",
    )
    args = parser.parse_args(argv)
    overrides = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            parser.error(f"--set {item!r}: expected KEY=VALUE")
        overrides[key] = yaml.safe_load(value)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        parser.error(f"--out {out}: exists and is not a folder")
    try:
        family = FAMILIES[args.family].from_dict(overrides)
        seeds = parse_seeds(args.seeds)
        layouts = [family.generate(seed) for seed in seeds]  # refused parameters: nothing written
    except LayoutError as err:
        parser.error(str(err))
    written, tiles, titles = [], [], []
    path = out  # what is being written, for the error
    try:
        out.mkdir(parents=True, exist_ok=True)
        for seed, layout in zip(seeds, layouts, strict=True):
            path = out / f"{layout.name}.yaml"
            path.write_text(yaml.safe_dump(layout_to_dict(layout), sort_keys=False))
            written.append(path)
            bound = min((f["speed_bound"] for f in layout.generated["features"]), default=None)
            tiles.append(render_layout(layout, size=TILE))
            titles.append(f"seed {seed}: tightest bound {bound:.0f}" if bound else f"seed {seed}")
        path = out / "sheet.png"
        sheet(tiles, titles).save(path)
    except OSError as err:  # a full disk, a read-only folder, a file where a folder belongs
        parser.error(f"could not write {path} ({err.strerror or err})")
    log.info("wrote %d levels and sheet.png to %s", len(written), out)
    print(f"wrote {len(written)} level file(s) and {out / 'sheet.png'}")
    return written


if __name__ == "__main__":
    main()
