# @package _global_
# The paper's future work as switches (docs/extensions.md): mdac and double_ddpg on maze2 and
# maze3 (the 5deg world), each in the paper's setup and with one switch on: TD3 modules,
# the speed worker's own (geodesic progress) reward, the target in the observation. 5 seeds
# per job, batched; 1000 episodes on both mazes (the paper gives maze3 3000). One job per
# maze x method x variant, resumable:
#   python train.py -m +experiment=extensions threads=1 resume=true
experiment: extensions
seeds: 5

train:
  episodes: 1000
noise:
  anneal_episodes: 800  # 80% of the budget on both mazes, as the paper's presets (maze3 alone
                        # would keep its 2400 of 3000 and end at sigma 0.29)

hydra:
  sweep:
    dir: multirun/${experiment}
    subdir: ${maze.name}/${method.name}/${worker.name}-${reward.name}-target_${obs.target}/v0_${speed_tag:${speed}}${overrides_tag:${hydra.job.override_dirname}}/${seed_tag:${seed},${seeds}}
  sweeper:
    params:
      maze: maze2,maze3
      method: double_ddpg,mdac
      +variant: paper,td3,per_module,target
