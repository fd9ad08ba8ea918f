# @package _global_
# The switches a maze-3 search fixes on and the recipe it finds keeps (docs/recipe.md, "A
# search with the switches"), as conf/tune/shapes.yaml holds the shapes: the episode's
# elapsed share of its 800 steps in the observation, and the step that reaches the limit
# stored as its episode's end (Pardo et al. 2018). Their values (the arrival bonus, the
# pre-activation penalty, the noise's anneal in steps) are searched, not fixed here.
obs:
  clock: true
learner:
  time_limit: terminal
