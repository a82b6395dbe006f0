# Test fixture: every 2-D shape, default ids, a closed polygon and an unplanned section.
dimension: 2
bounds: {low: [0, 0], high: [20, 10]}
robot_radius: 0.25
start: {position: [1, 1], heading_deg: 90}
goal: [19, 9]
obstacles:
  - {type: circle, center: [5, 5], radius: 1}
  - {type: polygon, vertices: [[8, 2], [10, 2], [9, 4], [8, 2]]}   # closing vertex repeated
  - {id: wall, type: box, center: [14, 5], size: [1, 4], yaw_deg: 30}
unplanned:
  - {type: circle, center: [12, 8], radius: 0.3}
  - {id: crate, type: box, center: [16, 2], size: [0.5, 0.5]}
