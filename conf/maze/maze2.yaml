name: ${layout_name:${maze.layout},${maze.family}}  # maze2, or a layout file's stem
layout: maze2            # a shipped layout name or the path to a layout .yaml file
family: null             # or generated levels instead (conf/maze/corridor.yaml)
levels: null
family_parameters: {}
episodes: 1000            # the paper's episode budget for this maze
noise_anneal_episodes: 800  # exploration noise reaches sigma_end after this many episodes
settings:                 # overrides of the layout's settings; null keeps the layout's value
  step_reward: null       # reward of an ordinary step
  collision_reward: null  # reward of a collision (terminates)
  success_divisor: null   # success reward is -steps / success_divisor (terminates)
  max_steps: null         # truncation limit
  pose_in_obs: null       # append x, y, theta, v to the 25 readings
  max_turn_deg: null      # heading change per step at |steer| = 1 (paper mazes: 5; 6 = the old world)
