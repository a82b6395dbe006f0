figure: "6.6"
title: "Quad-rotor, rigid body in the loop: a take-off, then following a target on a circle past a small sphere"
kind: quad
notes: >
  Section 6.2 flies the circle "after take-off": the main runs (scenario fig6_6_takeoff, map
  maps/fig6_6_takeoff.yaml) start on the ground below the circle's start (the body centre at
  half the Q-Drone's 0.139 m height), the target climbs to 0.5 m in 2.5 s (minimum jerk, peak
  0.32 m/s and 0.40 m/s^2) and then moves on the circle of radius 1 m at 0.4 rad/s for 32 s; a
  sphere of radius 0.1 at (0, 1, 0.5) sits on it. u_max = (1, 1, 1.5), v_max = (0.4, 0.4, 0.5),
  alpha = (0.1, 0.1, 0.2) m/s^2, r = 0.25 m. The rigid body (4.7)-(4.13) with its inner loop
  flies the shared controller's desired state (Fig 6.5). The "at height" runs are the earlier
  ones (scenario fig6_6: starting on the circle at 0.5 m, no climb), kept so their numbers
  stay comparable.
defaults: {scenario: fig6_6_takeoff, seed: 0}
runs:
  - {label: take-off + rigid body, plant: rigid}
  - {label: take-off + translational, plant: translational}
  - {label: rigid body at height, plant: rigid, scenario: fig6_6}
  - {label: translational at height, plant: translational, scenario: fig6_6}
claims:
  - {run: all, metric: min_clearance_minus_r, op: ">=", value: -0.001,
     why: "the flown body centre never enters the avoidance region"}
  - {run: all, metric: switches, op: ">=", value: 1, why: "the sphere on the circle forces avoidance"}
  - {run: all, metric: status, op: "==", value: reached_goal,
     why: "back within the goal tolerance of the target at the end"}
  - {run: take-off + rigid body, metric: takeoff_error_max, op: "<=", value: 0.1,
     why: "the flown body follows the climbing target within 0.1 m until the circle starts, m"}
  - {run: take-off + translational, metric: takeoff_error_max, op: "<=", value: 0.1,
     why: "the model follows the climbing target within 0.1 m until the circle starts, m"}
thesis:
  - quote: >
      The experimental data shows the robot is able to effectively track a moving trajectory
      while avoiding obstacles
    why: >
      RMS distance from the flown body centre to the moving target after the transient (from
      the first tick within 0.25 m of it once the climb has ended and the target moves on the
      circle), at most r = 0.25 m: an error within the robot's own avoidance radius, the
      scale at which the thesis's 3.5 m room plots would show it as close; m
    run: take-off + rigid body
    metric: tracking_error_rms_settled
    op: "<="
    value: 0.25
    reason: >
      the sphere sits on the target's circle, so every lap the robot leaves the target to go
      round it, and its v_max of 0.4 m/s per axis equals the target's speed (1 m x 0.4 rad/s):
      after a detour it catches up only slowly (faster only moving diagonally); the thesis's
      figure gives no error to compare with
