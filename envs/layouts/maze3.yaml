# maze3: a longer serpentine, road width 40, blocks that narrow the road to 30, two hairpins.
# Each wall polygon is a closed ring: its last vertex repeats its first (as in GeoJSON).
name: maze3
walls:
  - [[20, 20], [150, 20], [150, 30], [170, 30], [170, 20], [460, 20], [460, 180], [150, 180],
     [150, 170], [130, 170], [130, 180], [60, 180], [60, 260], [200, 260], [200, 270],
     [220, 270], [220, 260], [460, 260], [460, 300], [340, 300], [340, 290], [320, 290],
     [320, 300], [20, 300], [20, 140], [250, 140], [250, 150], [270, 150], [270, 140],
     [420, 140], [420, 60], [320, 60], [320, 50], [300, 50], [300, 60], [20, 60], [20, 20]]
start: [40, 40, 0]
target: [420, 260, 460, 300]
settings:
  step_reward: 0.0002
  collision_reward: -4.0
  success_divisor: 800
  max_steps: 800
  v0: 40.0
  pose_in_obs: true
  max_turn_deg: 5.0        # heading change per step at |steer| = 1 (MAZES.md, revised)
# Where the report measures corner and straight speeds (an annotation, not physics: no
# part of the world's digest): the inner corner of every turn, and of the tightest turn(s).
turns:
  corners: [[420, 60], [420, 140], [60, 180], [60, 260]]
  tightest: [[420, 60], [420, 140], [60, 180], [60, 260]]  # the two hairpins
