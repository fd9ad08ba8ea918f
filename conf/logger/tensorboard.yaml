backend: tensorboard  # TorchRL TensorboardLogger under <run dir>/logs (needs `pip install tensorboard`)
