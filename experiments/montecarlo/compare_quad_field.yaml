# Issue 6, item 3, quad-rotor: the avoidance layers in a random field: Fig 6.7's two walls plus
# three spheres (radius 0.08-0.2 m) placed at random per trial, at least 2r = 0.5 m from every
# other obstacle surface (quad_field_1000's placement), flying at the goal on the translational
# model with the Q-Drone limits. Commands: see compare_quad.yaml.
name: compare_quad_field
description: Quad-rotor avoidance layers (shared, apf, cbf) in Fig 6.7's field with three random spheres, translational model, flying at the goal, disturbance within alpha
kind: quad_mission
master_seed: 2029
trials: 500
batch_size: 6
scenarios: [maps/fig6_7.yaml]
laws: [chapter5]
planners: [none]
layers: [shared, apf, cbf]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  slide: false                # the thesis's avoidance: no slide, no bounds
  plant: translational
  disturbance: uniform
  unplanned: {placement: random, count: 3, radius: {uniform: [0.08, 0.2]}, margin: 0.3, gap: 0.5}
