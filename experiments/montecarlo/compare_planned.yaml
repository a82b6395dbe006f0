# Issue 6, item 3: the avoidance layers side by side on the unicycle behind a plan: the Bug Trap
# (thesis Figs 3.5/3.6: RRT over the static walls, the waypoint sequencer, the map's unplanned
# rocks sensed only at run time) and a narrow passage (maps/narrow_passage.yaml: a 1.5 m gap in
# a wall, 2r = 0.7 m; the plan goes through the gap and the layer must let the robot through).
# The same plan (RRT seed), sequencer, sensor, robot, disturbance and seeds for every layer.
# dt = 0.02 s, and the commands of the whole study: see compare_unicycle.yaml.
name: compare_planned
description: Avoidance layers (shared, apf, dwa, cbf) on the Bug Trap and a narrow passage behind an RRT plan, saturation law, disturbance within the thesis's bound 0.03, dt 0.02 s
kind: unicycle_mission
master_seed: 2030
trials: 500
batch_size: 16
scenarios:
  - maps/bug_trap.yaml
  - maps/narrow_passage.yaml
laws: [saturation]
planners: [rrt]
layers: [shared, apf, dwa, cbf]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  dt: 0.02
  duration: 120.0             # s, lengthened for long plans (length / 0.3 m/s)
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: map
