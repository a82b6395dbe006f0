# Test fixture: a 3-D map with two spheres and a rotated box (yaw, pitch and roll).
dimension: 3
bounds: {low: [-5, -5, 0], high: [5, 5, 6]}
robot_radius: 0.3
start: {position: [0, -4, 1], heading_deg: 90}
goal: [3, 3, 4]
obstacles:
  - {id: ball, type: sphere, center: [2, 0, 2], radius: 0.8}
  - {id: beam, type: box, center: [0, 0, 3], size: [4, 0.5, 0.5], yaw_deg: 45, pitch_deg: 10, roll_deg: 5}
unplanned:
  - {type: sphere, center: [-2, 2, 3], radius: 0.5}
