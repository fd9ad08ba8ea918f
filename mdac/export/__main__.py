"""``python -m mdac.export RUN_DIR [--format pt2|onnx] [--out FILE]``."""

from mdac.export.exporter import main

main()
