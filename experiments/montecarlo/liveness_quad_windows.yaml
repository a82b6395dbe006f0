# Liveness suite, quad-rotor (issue 14), class "windows in walls of several sizes and
# offsets": a 0.2 m wall across the whole flight space with one square window, 0.7 m (2r + 0.2)
# below and right of the straight line, 0.8 m far to its left and above it, 1.0 m near the
# floor (maps/liveness/window_*.yaml; liveness_quad has the 1.2 m one). Behind an RRT plan on
# the navigation defaults; disturbance drawn within alpha per trial; the translational plant.
# Planning dominates the cost: the margin ladder gives each margin the full effort budget (300,000
# validity checks, repeatable; it was 10 s of wall clock, which was not); 0.25 m cannot
# fit any of them, 0.125 m not the 0.7 m window (and RRT seldom finds the 5 cm square it leaves
# the 0.8 m window's centre).
# Run: navstack montecarlo experiments/montecarlo/liveness_quad_windows.yaml --workers 2
name: liveness_quad_windows
description: Quad-rotor through windows of 0.7, 0.8 and 1.0 m at several offsets, behind a plan
kind: quad_mission
master_seed: 2028
trials: 10
batch_size: 5
scenarios:
  - maps/liveness/window_070.yaml
  - maps/liveness/window_080.yaml
  - maps/liveness/window_100.yaml
laws: [chapter5]
planners: [rrt]
params:
  plant: translational
  disturbance: uniform
  unplanned: map
