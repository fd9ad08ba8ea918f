backend: csv         # TorchRL CSVLogger under <run dir>/logs
