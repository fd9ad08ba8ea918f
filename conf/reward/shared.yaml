# Every module learns from the maze's one reward (the paper).
name: shared
progress: {manager: 0.0, steer: 0.0, speed: 0.0}
arrival: 0.0  # no bonus on arriving (the paper's reward)
