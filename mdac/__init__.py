"""MDAC agents and training on TorchRL: modules, hierarchical actor, learners, loop."""
