# @package _global_
# The paper's settings (the schema's defaults, mdac/config/): the reproduction's recipe, and
# the default. Another recipe (conf/recipe/<name>.yaml) is a training recipe found by a
# search (docs/recipe.md):  python train.py recipe=<name> [method=...]
