"""``hydra/launcher=batched``: a multirun's jobs that can share one process trained as one
stack (mdac's own Hydra launcher plugin; docs/sweeps.md)."""
