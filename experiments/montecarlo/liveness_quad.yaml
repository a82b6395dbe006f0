# Liveness suite, quad-rotor (issue 14): a flat plate head-on (behind a
# plan), a window in a wall off the straight line (behind a plan), thesis Figs 6.3 and 6.7
# behind a plan; disturbance drawn within alpha per trial; the translational plant.
name: liveness_quad
description: Liveness classes for the quad-rotor (plate head-on, window in a wall, Figs 6.3 and 6.7)
kind: quad_mission
master_seed: 2026
trials: 20
batch_size: 5
scenarios:
  - maps/liveness/plate.yaml
  - maps/liveness/window.yaml
  - maps/fig6_3.yaml
  - maps/fig6_7.yaml
laws: [chapter5]
planners: [rrt]
params:
  plant: translational
  disturbance: uniform
  unplanned: map
