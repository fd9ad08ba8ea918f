# maze2: a long path whose width changes (50, then 35), turns of several angles, narrowing
# from the upper right, a right-angle turn at the upper left, then down to the target.
# Each wall polygon is a closed ring: its last vertex repeats its first (as in GeoJSON).
name: maze2
walls:
  - [[20, 20], [260, 20], [310, 70], [310, 260], [270, 320], [20, 320], [20, 140], [55, 140],
     [55, 285], [250, 285], [260, 255], [260, 90], [240, 70], [20, 70], [20, 20]]
start: [45, 45, 0]
target: [20, 140, 55, 180]
settings:
  step_reward: 0.0001
  collision_reward: -1.0
  success_divisor: 600
  max_steps: 1000
  v0: 50.0
  pose_in_obs: false
  max_turn_deg: 5.0        # heading change per step at |steer| = 1 (MAZES.md, revised)
# Where the report measures corner and straight speeds (an annotation, not physics: no
# part of the world's digest): the inner corner of every turn, and of the tightest turn(s).
turns:
  corners: [[250, 80], [260, 255], [250, 285], [55, 285]]
  tightest: [[55, 285]]
