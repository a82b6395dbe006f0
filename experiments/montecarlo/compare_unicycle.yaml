# Issue 6, item 3: the avoidance layers side by side on the unicycle. This spec: the thesis's
# Fig 3.1 (one rock on the line to the goal) and Fig 3.2 (the obstacle field) as the thesis
# runs them, the controller alone fed the goal (planner none): the layer does all the avoiding.
# The same range sensor, robot, disturbance and seeds for every layer: trial i of one layer and
# trial i of another differ only in the layer. The other unicycle specs of the study (same
# layers, same database, same report): compare_planned.yaml (the Bug Trap and a narrow
# passage, RRT plan and waypoint sequencer), compare_forest.yaml (a random forest) and
# compare_moving.yaml (eight obstacles crossing the path).
#
# dt = 0.02 s for the study (the unicycle's stated assumptions allow dt <= 0.05 s): it halves
# the cost of a trial; the thesis runs use 0.01 s.
#
# The whole study and its report, one command (resumable: run it again to continue; trial i
# belongs to cell i mod C, so a run cut short covers every cell evenly; the report states how
# many trials of those planned were stored):
#   python -m navstack.experiments.compare out/montecarlo/compare.sqlite \
#       --out experiments/montecarlo/reports/compare --workers 2 --run \
#       experiments/montecarlo/compare_{unicycle,planned,forest,moving,quad,quad_field}.yaml
# (each spec also runs alone: navstack montecarlo SPEC --db out/montecarlo/compare.sqlite)
name: compare_unicycle
description: Avoidance layers (shared, apf, dwa, cbf) on Fig 3.1 and the Fig 3.2 field, the controller alone fed the goal, saturation law, disturbance within the thesis's bound 0.03, dt 0.02 s
kind: unicycle_mission
master_seed: 2026
trials: 500
batch_size: 8
scenarios:
  - maps/fig3_1.yaml
  - maps/obstacle_field.yaml
laws: [saturation]
planners: [none]
layers: [shared, apf, dwa, cbf]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  dt: 0.02
  duration: 120.0             # s
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: map
