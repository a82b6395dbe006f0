# A quad-rotor field study that stresses the switch (issue 17; the idea of bug_trap_stress):
# quad_field_1000.yaml places its three unplanned spheres at random over Fig 6.7's room, so
# many trials never meet one. Here each trial's three spheres are placed on that trial's own
# RRT plan (planned over the two walls with a seed drawn for the trial, the plan the run then
# follows), at uniform arc lengths, at most 0.15 m off the plan's line in a direction drawn
# about it (inside radius + r, so the line crosses every avoidance region), 0.5 m (2r, the
# spacing the claim assumes) clear of the walls and of each other, and more than r + 0.3 m
# from the start and the goal. The disturbance is at its bound alpha on every trial, two ways:
# drawn afresh each tick within +-alpha_i, and held at a corner +-alpha_i for the whole run.
# Held, the unit-gain tracking law settles at |eps_i| = alpha_i (the UUB bound; 0.245 m for
# the Q-Drone's alpha = (0.1, 0.1, 0.2)), above the default 0.15 m goal tolerance, so the goal
# tolerance is 0.3 m for every trial.
# Path following along the plan without replanning (with replanning the robot plans round
# each sphere once sensed and the switch is never tested). The Q-Drone limits of
# quad_field_1000, translational model, and the package's default avoidance: the
# multi-obstacle command with the slide and the room's bounds as barrier rows (slide: true).
# With the thesis's avoidance (slide: false, as quad_field_1000 pins it) a first run of these
# 40 trials (hash bb17fac1c7c9c709) had 0 violations in 38 (worst +0.031 m) but 9 left the
# room (out_of_bounds: spheres on a plan that climbs over the 1.5 m walls sit near the 2 m
# ceiling or the side walls, and braking away from them has no bound to respect), so 4
# trials met only one sphere before their run ended.
# 400 trials (the first run had 40, at ~10 CPU-s a trial in the interpreted quad controller;
# about 2 CPU-s with the compiled one); the report counts the spheres met per trial.
# Run: navstack montecarlo experiments/montecarlo/quad_field_stress.yaml --workers 2
name: quad_field_stress
description: Fig 6.7's room, RRT + chapter-5 controller, 3 unplanned spheres on each trial's own plan, disturbance at its bound (per tick, held)
kind: quad_mission
master_seed: 1717
trials: 400
batch_size: 10
scenarios: [maps/fig6_7.yaml]
laws: [chapter5]
planners: [rrt]
params:
  follow: path
  replan: false
  slide: true
  plant: translational
  disturbance: uniform
  goal_tolerance: 0.3
  unplanned:
    placement: on_plan
    count: 3
    radius: {uniform: [0.08, 0.2]}
    offset: {uniform: [-0.15, 0.15]}
    margin: 0.3
    gap: 0.5
  faults:
    choice:
      - {}
      - {disturbance_hold: true}
