# Liveness class "flat plate head-on" (quad-rotor): a 3 m x 3 m plate, 0.2 m thick, square
# across the straight line from start to goal; r = 0.25 m.
name: plate
dimension: 3
bounds: {low: [-1, -4, -2], high: [9, 4, 4]}
robot_radius: 0.25
start: {position: [0, 0, 1]}
goal: [8, 0, 1]
obstacles:
  - {id: plate, type: box, center: [4, 0, 1], size: [0.2, 3, 3]}
