# quad_field_1000.yaml without its pins (issue 14): the defaults a user gets from
# `navstack run` (follow the plan's path, replan on stall or a blocked path, the slide and
# bound rows on). Same master seed, so the same maps and spheres per trial.
# Run: navstack montecarlo experiments/montecarlo/quad_field_navigation.yaml --workers 2
name: quad_field_navigation
description: >
  quad_field_1000 on the navigation defaults (path following along the plan, replanning, the
  avoidance slide and the map's bounds as barrier rows). Thesis Fig 6.7's rectangular field as a study: the chapter-5 shared controller (translational
  model, the Q-Drone limits u_max = (1, 1, 1.5) m/s^2, v_max = (0.4, 0.4, 0.5) m/s,
  alpha = (0.1, 0.1, 0.2) m/s^2, r = 0.25 m) from (-1.5, -1.5, 0.5) to (1.5, 1.5, 0.5) past the
  two walls, with three unplanned spheres placed at random per trial and the disturbance drawn
  uniformly within alpha. The spheres keep at least 2r = 0.5 m from every other obstacle surface
  (room for the robot between them). Half the trials fly at the goal (planner none), half
  fly an RRT plan.
kind: quad_mission
master_seed: 2020
trials: 500            # per combination: 2 planners -> 1,000 trials
batch_size: 20
scenarios: [maps/fig6_7.yaml]
laws: [chapter5]
planners: [none, rrt]
params:
  plant: translational
  disturbance: uniform
  unplanned: {placement: random, count: 3, radius: {uniform: [0.08, 0.2]}, margin: 0.3, gap: 0.5}
