# Liveness class "random circle field": an empty 40 m x 40 m arena, start and goal at far
# corners; the circles are drawn per Monte Carlo trial (the `field` parameter of
# unicycle_mission, e.g. liveness_field.yaml). r = 0.25 m.
name: field_40
dimension: 2
bounds: {low: [0, 0], high: [40, 40]}
robot_radius: 0.25
start: {position: [1.5, 1.5], heading_deg: 45}
goal: [38.5, 38.5]
obstacles: []
