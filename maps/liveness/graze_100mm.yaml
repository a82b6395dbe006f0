# Liveness class "grazing line": the straight line from start to goal passes 100 mm
# from the surface of a round obstacle (radius 1 m, centre 1.1 m off the line); r = 0.5 m.
name: graze_100mm
dimension: 2
bounds: {low: [-2, -4], high: [14, 4]}
robot_radius: 0.5
start: {position: [0, 0], heading_deg: 0}
goal: [12, 0]
obstacles:
  - {id: rock, type: circle, center: [6, 1.1], radius: 1.0}
