name: quad_smoke
description: The quad_mission machinery in a few seconds (Fig 6.3, translational, both planners).
kind: quad_mission
master_seed: 1
trials: 3
batch_size: 3
scenarios: [maps/fig6_3.yaml]
laws: [chapter5]
planners: [none, rrt]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  slide: false                # the thesis's avoidance: no slide, no bounds
  unplanned: {placement: random, count: 2, radius: {uniform: [0.5, 1.0]}}
