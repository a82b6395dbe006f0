# An empty 30 m x 30 m arena for random maps (liveness_stuck.yaml draws the obstacles, the
# start and the goal per trial). r = 0.3 m.
name: arena_30
dimension: 2
bounds: {low: [0, 0], high: [30, 30]}
robot_radius: 0.3
start: {position: [2, 2], heading_deg: 45}
goal: [28, 28]
obstacles: []
