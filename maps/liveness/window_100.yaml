# Liveness class "windows in a wall" (quad-rotor): a 0.2 m wall across the whole flight
# space with a 1.0 m x 1.0 m window 0.3 m to the left of the straight line, its sill 0.1 m
# above the floor; r = 0.25 m. Only a path through the window reaches the goal.
name: window_100
dimension: 3
bounds: {low: [-1, -3, 0], high: [9, 3, 3]}
robot_radius: 0.25
start: {position: [0, 0, 1.5]}
goal: [8, 0, 1.5]
obstacles:
  - {id: left, type: box, center: [4, -1.6, 1.5], size: [0.2, 2.8, 3]}
  - {id: right, type: box, center: [4, 1.9, 1.5], size: [0.2, 2.2, 3]}
  - {id: below, type: box, center: [4, 0.3, 0.05], size: [0.2, 1, 0.1]}
  - {id: above, type: box, center: [4, 0.3, 2.05], size: [0.2, 1, 1.9]}
