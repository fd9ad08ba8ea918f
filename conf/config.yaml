# python train.py [maze=maze1|maze2|maze3] [method=mdac|ddpg|double_ddpg] [speed=40] [seed=0]
defaults:
  - maze: maze1
  - method: mdac
  - logger: csv
  - _self_

seed: 0          # seeds torch, numpy and python's random (the first seed, with seeds > 1)
seeds: 1         # train seeds seed..seed+seeds-1 in one process: one batched env and update
speed: null      # default speed v0; null keeps the maze's own (maze1 40, maze2 50, maze3 40)
device: cpu      # torch device for the env, networks and replay buffers (e.g. cuda)
threads: null    # torch.set_num_threads for this job; null: torch's default (1 suits parallel jobs)
experiment: null # the experiment preset's name (conf/experiment/), set by +experiment=...
resume: false    # continue from the checkpoint in the run directory (same command + resume=true)

train:
  episodes: ${maze.episodes}  # episode budget; the paper's: 1000 (mazes 1, 2), 3000 (maze 3)
  frames: null                # optional cap on env steps x robots; whichever budget ends first
  num_envs: 1                 # robots collecting in parallel for the one agent (paper: 1)
  updates_per_step: 1         # gradient steps per module per env step (update-to-data ratio)
  compile_physics: true       # torch.compile the maze step (~10 s once; eager if no compiler)
  fused_update: true          # stacked fast path, all modules (and seeds) in one update;
                              # false: the reference path, one TorchRL DDPGLoss per module
  compile_update: true        # torch.compile the fused update (~10 s once; eager if no compiler)
  progress: true              # tqdm progress bar

learner:           # one set for every module (manager, steer worker, speed worker)
  buffer_size: 1000  # replay memory per module, in transitions
  batch_size: 16     # transitions per gradient step
  gamma: 0.9         # discount
  tau: 0.1           # soft target update rate
  lr_actor: 1.0e-4   # Adam learning rate of the actors
  lr_critic: 1.0e-4  # Adam learning rate of the critics
  adam_betas: [0.9, 0.999]  # Adam's decay rates of its gradient moments
  adam_eps: 1.0e-8   # Adam's term added to the denominator

network:
  hidden: [100, 20]  # hidden widths of every actor and critic (actor output: tanh)
  activation: relu   # hidden nonlinearity: relu, tanh, elu, leaky_relu, gelu or silu

noise:               # Gaussian exploration noise on every module's action
  sigma_init: 0.5    # standard deviation at the start
  sigma_end: 0.0     # ... decaying linearly to this
  anneal_episodes: ${maze.noise_anneal_episodes}  # over this many episodes

eval:
  interval: 10       # greedy evaluation every this many episodes (0: never)
  episodes: 1        # greedy episodes per evaluation (world and policy are deterministic)

checkpoint:
  interval: 50       # episodes between checkpoints; one is always written at the end

hydra:
  run:
    dir: outputs/${maze.name}/${method.name}/v0_${speed_tag:${speed}}/${seed_tag:${seed},${seeds}}
  sweep:
    dir: multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${maze.name}/${method.name}/v0_${speed_tag:${speed}}/${seed_tag:${seed},${seeds}}
  job:
    chdir: false     # never change the working directory: outputs go to the run dir
  output_subdir: null  # train.py writes .hydra/ itself, once the run's settings are accepted
