# maze1: one right-angle turn, road width 40 (MAZES.md "Layouts").
# Each wall polygon is a closed ring: its last vertex repeats its first (as in GeoJSON).
name: maze1
walls:
  - [[20, 20], [60, 20], [60, 160], [300, 160], [300, 200], [20, 200], [20, 20]]
start: [40, 40, 90]          # x, y, heading in degrees
target: [260, 160, 300, 200] # x_min, y_min, x_max, y_max
settings:
  step_reward: 0.001
  collision_reward: -1.0
  success_divisor: 700       # success reward = -steps / success_divisor
  max_steps: 1000
  v0: 40.0
  pose_in_obs: false
  max_turn_deg: 5.0        # heading change per step at |steer| = 1 (MAZES.md, revised)
# Where the report measures corner and straight speeds (an annotation, not physics: no
# part of the world's digest): the inner corner of every turn, and of the tightest turn(s).
turns:
  corners: [[60, 160]]
  tightest: [[60, 160]]
