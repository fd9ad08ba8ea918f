# @package _global_
# +experiment=recipe_maze3_switches_lr_anneal with the longer budget of
# +experiment=recipe_maze3_long (250,000 env steps a seed instead of 100,000, still at most the
# paper's 3000 episodes), the learning rates annealed to 0 over those 250,000 steps, on seeds
# 20-29, which no search and no earlier run trained. Why: 2 of the fresh seeds 10-19 never
# arrived in their 100,000 steps, while in the recipe_maze3_long run (constant rates) two
# seeds arrived for the first time after 100,000 steps (docs/recipe.md, "The switches recipe
# with a longer budget"). The budget and the schedule's length were chosen after seeds 10-19
# were seen; these seeds never were. The noise anneals as the search found it:
#   python train.py -m +experiment=recipe_maze3_switches_lr_anneal_long hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze3_switches_lr_anneal_long
defaults:
  - recipe_maze3_switches_lr_anneal

experiment: recipe_maze3_switches_lr_anneal_long
train:
  frames: 250000
learner:
  lr_anneal_frames: 250000

hydra:
  sweeper:
    params:
      seed: range(20,30)
