name: tiny
dimension: 2
bounds: {low: [-2, -2], high: [8, 8]}
robot_radius: 0.5
start: {position: [0, 0], heading_deg: 0}
goal: [6, 6]
obstacles:
  - {id: rock, type: circle, center: [3, 3], radius: 0.8}
unplanned:
  - {id: u, type: circle, center: [0.1, 0.1], radius: 0.3}
