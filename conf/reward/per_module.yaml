# The paper's future work, "modules with their own rewards": the speed worker also earns its
# step's progress along the free-space geodesic to the target (a fraction of the start's
# geodesic distance: ~1 over an episode that arrives), so driving faster toward the target
# pays while the shared reward's collision penalty still stops it at the walls. The other
# modules keep the shared reward. docs/training.md has the formula.
name: per_module
progress: {manager: 0.0, steer: 0.0, speed: 1.0}
arrival: 0.0  # no bonus on arriving (reward.arrival: docs/training.md)
