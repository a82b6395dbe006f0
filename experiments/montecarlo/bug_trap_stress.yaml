# A Bug Trap study that stresses the switch (issue 17): bug_trap_1000.yaml scatters its five
# unplanned obstacles over the whole 70 m x 60 m map, so its median trial switches 0 times.
# Here each trial's four unplanned circles are placed on that trial's own RRT plan (planned
# over the static walls with a seed drawn for the trial, the plan the run then follows), at
# uniform arc lengths, at most 0.5 m off the plan's line (inside radius + r, so the line
# crosses every avoidance region), 0.8 m (more than 2r) clear of the walls and of each other.
# The disturbance is at its bound on every trial, drawn three ways: afresh each tick within
# the thesis's 0.03 m/s, rad/s (delta-bar), held at +-0.03 for the whole run, and held at the
# controller's own alpha = 0.3 (10 x delta-bar with the guard told delta-bar: outside the
# stated claim, reported apart; held_alpha_bug_trap.yaml tells the guard 0.3).
# Path following along the plan, without replanning: with it the robot plans round each
# circle as soon as it is sensed (3 m ahead) and keeps r + 0.25 m from it, so the switch is
# never tested (a 2-trial try met 1 circle and switched 0 times). 600 trials (first run 40,
# before the compiled loop took held disturbances); the report counts the obstacles met per
# trial. Run: navstack montecarlo experiments/montecarlo/bug_trap_stress.yaml --workers 2
name: bug_trap_stress
description: Bug Trap, RRT + saturation law, 4 unplanned circles on each trial's own plan, disturbance at its bound (per tick, held at 0.03, held at the controller's alpha 0.3)
kind: unicycle_mission
master_seed: 17
trials: 600
batch_size: 10
scenarios: [maps/bug_trap.yaml]
laws: [saturation]
planners: [rrt]
params:
  follow: path
  replan: false
  duration: 120.0
  extend_duration: true
  disturbance_bound: 0.03
  sensor_noise: 0.0
  unplanned:
    placement: on_plan
    count: 4
    radius: {uniform: [0.5, 0.8]}
    offset: {uniform: [-0.5, 0.5]}
    margin: 0.5
    gap: 0.8
  faults:
    choice:
      - {}
      - {disturbance_hold: true}
      - {disturbance_hold: true, disturbance: 10}
