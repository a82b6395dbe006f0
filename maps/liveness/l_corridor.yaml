# Liveness class "L-shaped corridor": a 1.2 m wide corridor east, then north; r = 0.25 m.
name: l_corridor
dimension: 2
bounds: {low: [-1, -1], high: [13, 13]}
robot_radius: 0.25
start: {position: [0.5, 0.6], heading_deg: 0}
goal: [10.6, 10]
obstacles:
  - {id: south, type: box, center: [6, -0.1], size: [12, 0.2]}
  - {id: north, type: box, center: [5, 1.3], size: [10, 0.2]}
  - {id: east, type: box, center: [11.3, 6], size: [0.2, 12.4]}
  - {id: west, type: box, center: [9.9, 7], size: [0.2, 11.4]}
  - {id: back, type: box, center: [-0.1, 0.6], size: [0.2, 1.6]}
