# quad_field_1000's 1,000 trials (same master seed, map, limits, spheres, planners) flown with
# the thesis's avoidance law (5.9) alone: braking away from the single worst point p_n, no
# multi-obstacle command, no slide. The first quad_field_1000 report (hash d2273b1ba1e8c629,
# made before the multi-obstacle command existed) was this run under quad_field_1000's name;
# this spec names it. Run: navstack montecarlo experiments/montecarlo/quad_field_thesis_law.yaml --workers 1
name: quad_field_thesis_law
description: >
  quad_field_1000 with the thesis's avoidance law (5.9) alone (avoidance: thesis): Fig 6.7's
  rectangular field, the chapter-5 controller (translational model, the Q-Drone limits
  u_max = (1, 1, 1.5) m/s^2, v_max = (0.4, 0.4, 0.5) m/s, alpha = (0.1, 0.1, 0.2) m/s^2,
  r = 0.25 m) from (-1.5, -1.5, 0.5) to (1.5, 1.5, 0.5) past the two walls, three unplanned
  spheres at random per trial at least 2r from every other surface, the disturbance uniform
  within alpha; half the trials fly at the goal, half an RRT plan.
kind: quad_mission
master_seed: 2020
trials: 500            # per combination: 2 planners -> 1,000 trials
batch_size: 20
scenarios: [maps/fig6_7.yaml]
laws: [chapter5]
planners: [none, rrt]
params:
  follow: waypoints
  replan: false
  slide: false
  avoidance: thesis           # (5.9) alone
  plant: translational
  disturbance: uniform
  unplanned: {placement: random, count: 3, radius: {uniform: [0.08, 0.2]}, margin: 0.3, gap: 0.5}
