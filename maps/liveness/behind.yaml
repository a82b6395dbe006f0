# Liveness class "goal behind an obstacle near the straight line": the goal sits 1.6 m
# behind a round obstacle that covers the straight line; r = 0.5 m.
name: behind
dimension: 2
bounds: {low: [-2, -5], high: [12, 5]}
robot_radius: 0.5
start: {position: [0, 0], heading_deg: 0}
goal: [8.6, 0.3]
obstacles:
  - {id: rock, type: circle, center: [6, 0], radius: 1.0}
