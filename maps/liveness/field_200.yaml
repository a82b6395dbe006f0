# Liveness class "random circle field" at the issue's scale: an empty 200 m x 200 m arena,
# start and goal at far corners; the circles are drawn per Monte Carlo trial (the `field`
# parameter of unicycle_mission). r = 0.25 m.
name: field_200
dimension: 2
bounds: {low: [0, 0], high: [200, 200]}
robot_radius: 0.25
start: {position: [1.5, 1.5], heading_deg: 45}
goal: [198.5, 198.5]
obstacles: []
