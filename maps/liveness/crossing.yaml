# Liveness class "fast crossers": an empty 34 m x 100 m arena, start and goal 30 m apart on
# the x axis. The crossers are placed per Monte Carlo trial (`unplanned: {placement: random,
# speed: 2.5, heading: crossing}`, liveness_crossers.yaml): uniformly over the arena, so
# they reach the robot's line at any time in the first 20 s. r = 0.35 m.
name: crossing
dimension: 2
bounds: {low: [-2, -50], high: [32, 50]}
robot_radius: 0.35
start: {position: [0, 0], heading_deg: 0}
goal: [30, 0]
obstacles: []
