"""MDAC on TorchRL: the paper's methods (``methods``), the run config (``config``), the
agents (``agents``), training (``training``) and reading results (``analysis``); the maze
world itself is the separate package ``envs``."""
