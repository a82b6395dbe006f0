# Liveness suite, unicycle (issue 14): does the robot arrive where a path with clearance >= r
# exists? One scenario per failure class, both laws, the plan-and-execute default (RRT, path
# following, replanning, adaptive margin), each trial with its own disturbance bound and
# realisation within the bound 0.03 and its own planner seed:
#   graze_*: the straight line passes 0, 5, 30, 100 mm from a round obstacle's surface;
#   behind: the goal just behind an obstacle near the straight line;
#   hole_10 / hole_14: a 1.0 m / 1.4 m gap in a wall (r = 0.25 m; 1.0 m needs a lower margin);
#   l_corridor: a 1.2 m corridor east, then north;
#   blocked_corridor: an unplanned plug closes the corridor the plan takes (replanning);
#   bug_trap: the thesis's trap with five unplanned rocks placed at random;
#   obstacle_field: thesis Fig 3.2's field.
# The controller alone on the grazing and behind maps is liveness_unicycle_alone.yaml.
# Run: navstack montecarlo experiments/montecarlo/liveness_unicycle.yaml --workers 2
name: liveness_unicycle
description: Liveness classes for the unicycle behind a plan (path following, replanning, adaptive margin)
kind: unicycle_mission
master_seed: 2026
trials: 20
batch_size: 5
scenarios:
  - maps/liveness/graze_000mm.yaml
  - maps/liveness/graze_005mm.yaml
  - maps/liveness/graze_030mm.yaml
  - maps/liveness/graze_100mm.yaml
  - maps/liveness/behind.yaml
  - maps/liveness/hole_10.yaml
  - maps/liveness/hole_14.yaml
  - maps/liveness/l_corridor.yaml
  - maps/liveness/blocked_corridor.yaml
  - maps/obstacle_field.yaml
laws: [saturation, sensor_noise]
planners: [rrt]
params:
  duration: 120.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: map
