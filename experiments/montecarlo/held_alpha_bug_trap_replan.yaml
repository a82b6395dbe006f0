# held_alpha_bug_trap.yaml on the navigation defaults: replanning on (held_alpha_bug_trap pins
# replan: false, as bug_trap_stress does). Same master seed, so its first 60 trials are the same
# maps, plans and pushes. With the single plan a held push stalls the robot in 6 of 60 trials
# (beside a circle 0.8 m from a wall, the push's sign unknown to the guard, the robot crawls);
# replanning on a stall takes another way round.
# Run: navstack montecarlo experiments/montecarlo/held_alpha_bug_trap_replan.yaml --workers 2
name: held_alpha_bug_trap_replan
description: Bug Trap, RRT + saturation law, replanning, 4 unplanned circles on each trial's plan, disturbance at the controller's alpha 0.3 held or per tick (guard told 0.3)
kind: unicycle_mission
master_seed: 17
trials: 300
batch_size: 5
scenarios: [maps/bug_trap.yaml]
laws: [saturation]
planners: [rrt]
params:
  follow: path
  replan: true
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
