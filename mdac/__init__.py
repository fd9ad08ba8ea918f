"""MDAC agents and training on TorchRL (see the issues for what is built so far)."""
