# Liveness suite, quad-rotor, the controller alone (planner none, flying at the goal): a flat
# plate 3 m x 3 m square across the straight line, where the chapter-5 avoidance law brakes
# along U_n only. Disturbance within alpha per trial; the translational plant.
name: liveness_quad_alone
description: The quad-rotor's controller alone head-on at a flat plate
kind: quad_mission
master_seed: 2029
trials: 20
batch_size: 5
scenarios: [maps/liveness/plate.yaml]
laws: [chapter5]
planners: [none]
params:
  plant: translational
  disturbance: uniform
  unplanned: map
