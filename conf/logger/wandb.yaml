backend: wandb
project: mdac        # wandb project
mode: offline        # offline (default; `wandb sync <run dir>/wandb/offline-run-*` later), online, disabled
group: ${first:${experiment},${maze.name}-${method.name}-v0_${speed_tag:${speed}}}  # an experiment's sweep is one group; else one per maze/method/speed
