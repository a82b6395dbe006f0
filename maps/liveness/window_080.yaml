# Liveness class "windows in a wall" (quad-rotor): a 0.2 m wall across the whole flight
# space with a 0.8 m x 0.8 m window 1.6 m to the left of the straight line and 0.7 m above it;
# r = 0.25 m. Only a path through the window reaches the goal.
name: window_080
dimension: 3
bounds: {low: [-1, -3, 0], high: [9, 3, 3]}
robot_radius: 0.25
start: {position: [0, 0, 1.5]}
goal: [8, 0, 1.5]
obstacles:
  - {id: left, type: box, center: [4, -0.9, 1.5], size: [0.2, 4.2, 3]}
  - {id: right, type: box, center: [4, 2.5, 1.5], size: [0.2, 1, 3]}
  - {id: below, type: box, center: [4, 1.6, 0.9], size: [0.2, 0.8, 1.8]}
  - {id: above, type: box, center: [4, 1.6, 2.8], size: [0.2, 0.8, 0.4]}
