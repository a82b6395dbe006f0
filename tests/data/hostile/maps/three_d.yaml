name: cube
dimension: 3
bounds: {low: [-2, -2, -2], high: [8, 8, 8]}
robot_radius: 0.25
start: {position: [0, 0, 0]}
goal: [6, 6, 6]
obstacles:
  - {id: ball, type: sphere, center: [3, 3, 3], radius: 0.8}
