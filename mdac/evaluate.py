"""``python -m mdac.evaluate RUN``: the evaluation command (``mdac.analysis.evaluate``), kept
at the name the docs use."""

from mdac.analysis.evaluate import main

if __name__ == "__main__":
    main()
