# Liveness class "window in a wall" (quad-rotor): a 0.2 m wall across the whole flight space
# with a 1.2 m x 1.2 m window 1 m off the straight line; r = 0.25 m. Only a plan through the
# window reaches the goal.
name: window
dimension: 3
bounds: {low: [-1, -3, 0], high: [9, 3, 3]}
robot_radius: 0.25
start: {position: [0, 0, 1.5]}
goal: [8, 0, 1.5]
obstacles:
  - {id: left, type: box, center: [4, -1.2, 1.5], size: [0.2, 3.6, 3]}
  - {id: right, type: box, center: [4, 2.4, 1.5], size: [0.2, 1.2, 3]}
  - {id: below, type: box, center: [4, 1.2, 0.45], size: [0.2, 1.2, 0.9]}
  - {id: above, type: box, center: [4, 1.2, 2.55], size: [0.2, 1.2, 0.9]}
