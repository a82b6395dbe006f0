figure: "6.6"
title: "Quad-rotor, rigid body in the loop: following a target on a circle past a small sphere"
kind: quad
map: ../maps/fig6_6.yaml
notes: >
  The reference moves on a circle of radius 1 m at height 0.5 m at 0.4 rad/s; a sphere of
  radius 0.1 at (0, 1, 0.5) sits on it. u_max = (1, 1, 1.5), v_max = (0.4, 0.4, 0.5),
  alpha = (0.1, 0.1, 0.2) m/s^2, r = 0.25 m. The rigid body (4.7)-(4.13) with its inner loop
  flies the shared controller's desired state (Fig 6.5).
defaults: {scenario: fig6_6, seed: 0}
runs:
  - {label: rigid body, plant: rigid}
  - {label: translational, plant: translational}
claims:
  - {run: all, metric: min_clearance_minus_r, op: ">=", value: -0.001,
     why: "the flown body centre never enters the avoidance region"}
  - {run: all, metric: switches, op: ">=", value: 1, why: "the sphere on the circle forces avoidance"}
  - {run: all, metric: status, op: "==", value: reached_goal,
     why: "back within the goal tolerance of the target at the end"}
thesis:
  - quote: >
      The experimental data shows the robot is able to effectively track a moving trajectory
      while avoiding obstacles
    why: >
      RMS distance from the flown body centre to the moving target after the transient (from
      the first tick within 0.25 m of it), at most r = 0.25 m, m
    run: rigid body
    metric: tracking_error_rms_settled
    op: "<="
    value: 0.25
    reason: >
      the sphere sits on the target's circle, so every lap the robot leaves the target to go
      round it, and its v_max of 0.4 m/s equals the target's speed (1 m x 0.4 rad/s): after a
      detour it cannot catch up; the thesis's figure gives no error to compare with
