# bug_trap_stress.yaml at the controller's own alpha = 0.3 with the guard told 0.3 (issue 17
# item 2): four unplanned circles on each trial's own RRT plan, the saturation law (no
# lateral slip), every disturbance component held at +-0.3 m/s, rad/s for the whole run, or
# drawn afresh each tick within +-0.3. bug_trap_stress's "10 x" cell instead tells the guard
# delta-bar = 0.03 while realising 0.3. Between a wall and a circle 0.8 m apart a held push
# can leave the guard's rate-kappa interval empty; the guard then relaxes its rate (gamma up
# to 1) instead of taking a least-violation speed. The Monte Carlo claim line is stated within
# delta-bar (0.3 is "outside" there); the per-cell violation counts are the result.
# Run: navstack montecarlo experiments/montecarlo/held_alpha_bug_trap.yaml --workers 2
name: held_alpha_bug_trap
description: Bug Trap, RRT + saturation law, 4 unplanned circles on each trial's plan, disturbance at the controller's alpha 0.3 held or per tick (guard told 0.3)
kind: unicycle_mission
master_seed: 17
trials: 60
batch_size: 5
scenarios: [maps/bug_trap.yaml]
laws: [saturation]
planners: [rrt]
params:
  follow: path
  replan: false
  duration: 120.0
  extend_duration: true
  disturbance_bound: 0.3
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
      - {disturbance_hold: true}
      - {}
