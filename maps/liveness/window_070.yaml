# Liveness class "windows in a wall" (quad-rotor): a 0.2 m wall across the whole flight
# space with a 0.7 m x 0.7 m window (2r + 0.2 m) 0.8 m to the right of the
# straight line and 0.3 m below it; r = 0.25 m. Only a path through the window reaches the goal.
name: window_070
dimension: 3
bounds: {low: [-1, -3, 0], high: [9, 3, 3]}
robot_radius: 0.25
start: {position: [0, 0, 1.5]}
goal: [8, 0, 1.5]
obstacles:
  - {id: left, type: box, center: [4, -2.075, 1.5], size: [0.2, 1.85, 3]}
  - {id: right, type: box, center: [4, 1.275, 1.5], size: [0.2, 3.45, 3]}
  - {id: below, type: box, center: [4, -0.8, 0.425], size: [0.2, 0.7, 0.85]}
  - {id: above, type: box, center: [4, -0.8, 2.275], size: [0.2, 0.7, 1.45]}
