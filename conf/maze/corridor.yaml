# Generated corridor levels (envs/generation.py; docs/generalization.md): each level a seed,
# training on seeds [0, levels), testing on held-out seeds from 1,000,000
# (python -m mdac.evaluate RUN --levels test).
#   python train.py maze=corridor maze.levels=200 method=mdac
name: corridor
layout: null              # no drawn layout: the family's levels are the world
family: corridor          # the generated family (envs.generation.FAMILIES)
levels: 200               # training levels: seeds [0, levels); infinite: a new seed each episode
# Changes to the family's parameters (envs.generation.CorridorFamily, every field with its
# help there): turns, angle_deg, width, straight, obstacle_rate, room_widening, block,
# room_length, gap, margin, world_size, and its world settings (v0 40, the paper's maze1
# rewards, max_steps 1000, max_turn_deg 5). Added with a +, as the mapping starts empty:
# python train.py maze=corridor +maze.family_parameters.width=[40,60]
family_parameters: {}
episodes: 2000            # episode budget (each episode a level drawn from the set)
noise_anneal_episodes: 1600  # exploration noise reaches sigma_end after this many episodes
settings:                 # overrides of the levels' world settings; null keeps the family's
  step_reward: null
  collision_reward: null
  success_divisor: null
  max_steps: null
  pose_in_obs: null
  max_turn_deg: null
