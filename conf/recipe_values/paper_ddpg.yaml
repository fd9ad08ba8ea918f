# @package _global_
# The paper's settings have no values of their own (conf/recipe/paper.yaml).
