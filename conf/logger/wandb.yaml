backend: wandb
project: mdac        # wandb project
mode: offline        # offline (default; `wandb sync <run dir>/wandb/offline-run-*` later), online, disabled
group: ${maze.name}-${method.name}-v0_${speed_tag:${speed}}  # one group per maze/method/speed: a sweep's seeds together
