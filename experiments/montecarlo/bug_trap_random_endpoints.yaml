# Random valid start and goal anywhere on the Bug Trap map (at least 10 m apart, 1 m beyond r
# from every wall), random heading, five random unplanned obstacles, disturbance within the thesis's bound 0.03.
name: bug_trap_random_endpoints
description: Bug Trap map, random start, goal and unplanned obstacles, RRT + saturation law
kind: unicycle_mission
master_seed: 5
trials: 200
batch_size: 20
scenarios: [maps/bug_trap.yaml]
laws: [saturation]
planners: [rrt]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  start: random
  goal: random
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: {placement: random, count: 5, radius: {uniform: [0.5, 0.8]}}
