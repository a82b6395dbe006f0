name: quad_field_tight
description: >
  Thesis Fig 6.7's rectangular field as a study: the chapter-5 shared controller (translational
  model, the Q-Drone limits u_max = (1, 1, 1.5) m/s^2, v_max = (0.4, 0.4, 0.5) m/s,
  alpha = (0.1, 0.1, 0.2) m/s^2, r = 0.25 m) from (-1.5, -1.5, 0.5) to (1.5, 1.5, 0.5) past the
  two walls, with three unplanned spheres placed at random per trial and the disturbance drawn
  uniformly within alpha, the spheres only 0.1 m clear of other obstacles: most trials break
  the 2r spacing assumption and are reported in their own rows. Half the trials fly at the goal (planner none), half fly an RRT plan.
kind: quad_mission
master_seed: 2020
trials: 500            # per combination: 2 planners -> 1,000 trials
batch_size: 20
scenarios: [maps/fig6_7.yaml]
laws: [chapter5]
planners: [none, rrt]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  slide: false                # the thesis's avoidance: no slide, no bounds
  plant: translational
  disturbance: uniform
  unplanned: {placement: random, count: 3, radius: {uniform: [0.08, 0.2]}, margin: 0.3}
