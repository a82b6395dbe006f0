# Issue 6, item 3, quad-rotor: the avoidance layers side by side on the thesis's quad scenarios,
# flown as the thesis flies them (straight at the goal, planner none; the layer does all the
# avoiding) on the translational model (4.1): Fig 6.3 (two spheres, the section-6.1 limits)
# and Fig 6.7 (two walls, the Q-Drone limits; the thesis flies it with the rigid body, here the
# translational model: the rigid body costs about 5 ms a tick). Layers: the chapter-5 shared
# controller, the potential field (quad_apf) and the second-order CBF-QP filter (quad_cbf).
# The disturbance is drawn uniformly within alpha per trial. The random field of spheres is
# compare_quad_field.yaml (same database and report).
#
# The commands of the whole study (one database, one report): see compare_unicycle.yaml.
name: compare_quad
description: Quad-rotor avoidance layers (shared, apf, cbf) on Fig 6.3 and Fig 6.7, translational model, flying at the goal, disturbance within alpha
kind: quad_mission
master_seed: 2028
trials: 500
batch_size: 6
scenarios: [maps/fig6_3.yaml, maps/fig6_7.yaml]
laws: [chapter5]
planners: [none]
layers: [shared, apf, cbf]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  slide: false                # the thesis's avoidance: no slide, no bounds
  plant: translational
  disturbance: uniform
  unplanned: map
