# Thesis Fig 3.1: one round obstacle on the straight line from start to goal.
# The robot starts at the origin facing +x and must reach (10, 10); the rock at (5, 5)
# sits exactly on the straight path, so a goal-seeking robot has to avoid it once.
name: fig3_1
dimension: 2
bounds: {low: [-2, -2], high: [12, 12]}   # m
robot_radius: 0.5                          # avoidance radius r, m
start: {position: [0, 0], heading_deg: 0}
goal: [10, 10]
obstacles:
  - {id: rock, type: circle, center: [5, 5], radius: 1.0}
