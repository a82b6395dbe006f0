collinear_polygon:
  direction:
  - 0.0
  - 0.0
  - 0.0
  disturbance_bound: 0.0
  dt: 0.005
  duration: 12.0
  expect: safe
  hysteresis: 0.29959908746877195
  law: saturation
  mode: uniform
  seed: 0
  sensor_noise: 0.0
  sensor_range: 0.5231016486396396
  slip: 0.0
  v_limit: 1.9654335073823763
  why: three collinear vertices made a zero-area triangle in the polygon's FCL mesh,
    whose distance then read 0 everywhere; fixed in the world (collinear vertices
    dropped)
lateral_slip:
  direction:
  - 0.0
  - -1.0
  - 0.0
  disturbance_bound: 0.25
  dt: 0.005
  duration: 12.0
  expect: outside_assumptions
  hysteresis: 0.25
  law: sensor_noise
  mode: constant
  seed: 0
  sensor_noise: 0.0
  sensor_range: 0.754375
  slip: null
  v_limit: 0.375
  why: 'a constant sideways slip of 0.25 m/s abeam of the obstacle: the guard sets
    only the forward speed, so it cannot counter it; assumption: no lateral slip (the
    proof''s non-holonomic constraint; see lateral_slip_toward for 0.03 m/s)'
lateral_slip_toward:
  direction:
  - 0.0
  - 0.0
  - 0.0
  disturbance_bound: 0.25
  dt: 0.01
  duration: 12.0
  enters: false
  expect: outside_assumptions
  hysteresis: 0.125
  law: sensor_noise
  mode: toward
  seed: 0
  sensor_noise: 0.0
  sensor_range: 0.6325
  slip: 0.03
  v_limit: 1.5
  why: 'hypothesis campaign (seed 41), shrunk: sensor-noise law, three overlapping
    circles on the start-goal line, adversarial disturbance toward the nearest surface
    with a lateral slip of 0.03 m/s (the thesis''s bound), dt 0.01 s (found at 0.005
    s): the guard stops the robot beside the wall in tracking mode and the slip carries
    it 2.3 cm in (0 slip: +12.5 cm); assumption: no lateral slip (the proof''s non-holonomic
    constraint). Since the guard hand-over (issue 14) a braked tracking command switches
    to avoidance, the robot is no longer parked beside the wall and keeps +11 cm: still
    outside the assumptions, no longer entering (enters: false)'
