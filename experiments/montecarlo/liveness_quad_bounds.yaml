# Liveness suite, quad-rotor (issue 14), class "along the map's bounds": maps/liveness/quad_edge
# (flown low along a floor edge of a room) with three unplanned spheres on each trial's own RRT
# plan, up to 0.3 m off its line (so many rest against the floor or the side face). A path with clearance >= r always exists
# (over a sphere, or away from the face). The navigation defaults: path following,
# replanning, the slide and the bounds' rows; disturbance drawn within alpha per trial.
# Run: navstack montecarlo experiments/montecarlo/liveness_quad_bounds.yaml --workers 2
name: liveness_quad_bounds
description: Quad-rotor along the map's bounds (a room's floor edge, spheres on the plan)
kind: quad_mission
master_seed: 2027
trials: 100
batch_size: 5
scenarios:
  - maps/liveness/quad_edge.yaml
laws: [chapter5]
planners: [rrt]
params:
  plant: translational
  disturbance: uniform
  unplanned:
    placement: on_plan
    count: 3
    radius: {uniform: [0.15, 0.3]}
    offset: {uniform: [-0.3, 0.3]}
    margin: 0.3
    gap: 0.5
