quad_field_406:
  avoidance: shared
  direction:
  - 0.0
  - 0.0
  - 0.0
  dt: 0.01
  duration: 40.0
  enters: false
  expect: safe
  mode: uniform
  preset: qdrone
  seed: 994650892
  slide: true
  why: 'quad_field_1000 trial 406 (planner none, seed_sim 994650892) with the slide
    on: entered by 3.05 mm; the robot hovered millimetres from wall_a''s end while
    braking away from a sphere (p_n), and wall_a''s barrier row was linearised at
    a worst point searched to 1 cm, whose direction was off by tens of degrees: the
    row said +22 mm/s where the margin fell at 5 mm/s, and the slide''s wish, which
    the row let through, pushed the robot into the wall; inside the region the row''s
    sign reversed. Fixed in the controller (barrier_row_point: rows refined to 0.1
    d within 10 cm of the surface, linearised on the inward normal inside; no slide
    once any row''s margin is negative): +4.3 mm. Without the slide: +50.8 mm, unchanged'
quad_field_826:
  avoidance: shared
  direction:
  - 0.0
  - 0.0
  - 0.0
  dt: 0.01
  duration: 40.0
  enters: false
  expect: safe
  mode: uniform
  preset: qdrone
  seed: 3386468312
  why: 'quad_field_1000 trial 826 with the multi-obstacle avoidance law: fixed in
    the controller (the QP keeps the sphere''s margin from falling while braking away
    from the wall)'
quad_field_826_thesis:
  avoidance: thesis
  direction:
  - 0.0
  - 0.0
  - 0.0
  dt: 0.01
  duration: 40.0
  enters: true
  expect: outside_assumptions
  mode: uniform
  preset: qdrone
  seed: 3386468312
  why: 'quad_field_1000 trial 826 (planner none): the thesis law (5.9) alone brakes
    away from the wall only and drives the robot into a sphere whose surface is 0.54
    m from it (r = 0.25 m); assumption: (5.9) alone is proven for one obstacle'
quad_toward_single_sphere:
  avoidance: shared
  direction: &id001
  - 0.0
  - 0.0
  - 0.0
  dt: 0.01
  duration: 4.0
  enters: false
  expect: safe
  mode: toward
  preset: thesis_sim
  seed: 0
  why: 'hypothesis quad campaign (seed 22), shrunk: thesis_sim, r = 0.25 m, one sphere
    (r 0.5 m) beside the start-goal line, adversarial push toward the nearest surface
    (every component of -delta at its bound), dt 0.01 s: entered by 1.2 cm; fixed
    in the controller: the box of limits turns ||U_n,max|| with the direction to p_n
    and (5.9) lost 4 cm/s of margin while braking; with p_n''s own margin held (QuadAvoidanceConfig.hold_pn)
    it keeps +4 mm'
quad_toward_single_sphere_thesis:
  avoidance: thesis
  direction: *id001
  dt: 0.01
  duration: 4.0
  enters: true
  expect: outside_assumptions
  mode: toward
  preset: thesis_sim
  seed: 0
  why: 'quad_toward_single_sphere with the thesis law (5.9) alone: enters by 1.2 cm;
    assumption: (5.9) alone is outside the claim (its proof holds ||U_n,max|| constant
    while braking, the box of limits does not)'
quad_toward_squeeze:
  avoidance: shared
  direction:
  - 0.0
  - 0.0
  - 0.0
  dt: 0.01
  duration: 6.0
  enters: false
  expect: outside_assumptions
  mode: toward
  preset: qdrone
  seed: 0
  why: 'hypothesis quad campaign (seed 12), shrunk: Q-Drone, r = 0.31 m, a sphere
    and a box that overlap (one non-convex wall with a crease), adversarial push toward
    the nearest surface (every component of -delta at its bound), dt 0.01 s: entered
    by 1.3 cm with the earlier law; each obstacle alone is safe; with p_n''s own margin
    held (hold_pn, the fix of quad_toward_single_sphere) it keeps +8.6 mm; assumption
    kept (too little evidence to relax it): quad obstacles that touch or overlap form
    a non-convex wall, outside the claim'
