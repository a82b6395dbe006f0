# Liveness class "narrow passage": a 1.4 m gap in a wall across the map, r = 0.25 m
# (2 (r + 0.25 m margin) = 1.0 m: the preset's margin alone makes a 1.0 m gap unplannable).
name: hole_14
dimension: 2
bounds: {low: [-1, -6], high: [11, 6]}
robot_radius: 0.25
start: {position: [0, -2], heading_deg: 0}
goal: [10, 2]
obstacles:
  - {id: wall_low, type: box, center: [5, -3.35], size: [0.3, 5.3]}
  - {id: wall_high, type: box, center: [5, 3.35], size: [0.3, 5.3]}
