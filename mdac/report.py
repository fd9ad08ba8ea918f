"""``python -m mdac.report SWEEP``: the report command (``mdac.analysis.report``), kept at the
name the docs and every committed result's README use."""

from mdac.analysis.report import main

if __name__ == "__main__":
    import logging

    logging.basicConfig(level=logging.INFO)
    main()
