figure: "3.1"
title: "One obstacle: the sensor-noise law (2.19) against the saturation law (2.25)"
kind: unicycle
map: ../maps/fig3_1.yaml
notes: >
  The goal is fed straight to the controller (no planner), as in the thesis. The controller's
  α is the laws' 0.3 (section 3.1); the realised disturbance is drawn within the thesis's
  bound 0.03 m/s, rad/s (a tenth of α). With a static goal the virtual target does not move,
  so nu_d = 0 in (2.13), and (2.25)'s forward speed is then at most k_x + α = 0.6 m/s while
  (2.19) runs at its 0.8 m/s cut-off: the thesis's "the saturation law is faster" is not
  reproduced at nu_d = 0. One sweep gives the virtual target a constant forward speed
  (target_speed, added to nu_d) and finds from which nu_d the thesis's ordering appears; the
  other adds sensor noise (the closest-point error bound, m), which the thesis names as the
  cause of (2.19)'s switching angular velocity. The runs themselves have no sensor noise (the
  thesis does not give its size).
defaults: {planner: none, seed: 0, duration: 60}
runs:
  - {label: sensor_noise, law: sensor_noise}
  - {label: saturation, law: saturation}
claims:
  - {run: all, metric: status, op: "==", value: reached_goal, why: "both laws reach the goal"}
  - {run: all, metric: min_clearance_minus_r, op: ">=", value: -0.001,
     why: "never inside the avoidance region (1 mm tolerance)"}
  - {run: all, metric: switches, op: ">=", value: 1, why: "the obstacle forces avoidance"}
thesis:
  - quote: >
      The figure shows that both controllers result in very similar paths around the
      obstacle to the goal
    why: driven path lengths within 5 % of each other, m
    run: saturation
    metric: path_length
    op: "=="
    than: sensor_noise
    rel_tol: 0.05
  - quote: >
      The sensor noise controller is not designed with maximum velocities in mind and is
      therefore almost always providing velocities at the cutoff value
    why: fraction of ticks whose forward command is within 1 mm/s of the 0.8 m/s cut-off, >= 0.9
    run: sensor_noise
    metric: v_at_cutoff_fraction
    op: ">="
    value: 0.9
  - quote: >
      The sensing noise also causes the angular velocity to rapidly switch between positive
      and negative
    why: >
      sign reversals of ω between values of |ω| >= 0.1 rad/s (visible on the thesis's ω
      plot), at least one per second
    run: sensor_noise
    metric: omega_reversals_per_s
    op: ">="
    value: 1.0
    reason: >
      the runs have no sensor noise (the thesis's figure does not give its size), and the
      disturbance acts on the robot, not on the error the law sees: (2.19)'s sign terms
      α² sgn(·) ε_y²/λ² vanish as ε_y -> 0 once the robot heads at the goal, so ω changes
      sign only at |ω| below 0.1 rad/s outside avoidance
    condition: sensor_noise
  - quote: >
      The input disturbance and saturation controller is more consistently at low rotational
      velocity
    why: fraction of ticks with |ω| < 0.1 rad/s, higher for (2.25) than for (2.19)
    run: saturation
    metric: low_omega_fraction
    op: ">"
    than: sensor_noise
    reason: >
      without sensor noise (2.19)'s ω is near 0 whenever the robot heads at the goal, and the
      slower saturation law spends longer going round the obstacle (its fraction_unsafe in
      the table); with sensor noise both laws' ω switch, and the ordering stays over the
      whole sensor_noise sweep (the condition below finds no value where it holds)
    condition: sensor_noise
  - quote: >
      The input disturbance and saturation controller shows rapid changes in the velocity
      input while the robot is avoiding the obstacle
    why: >
      90th percentile of |dω/dt| in avoidance over that in tracking, at least 2 (ω changes
      at least twice as fast while avoiding)
    run: saturation
    metric: omega_rate_ratio
    op: ">="
    value: 2.0
  - quote: >
      The forward velocity plot shows that the input disturbance and saturation controller
      has a higher velocity than the sensor noise controller
    why: mean forward speed command over the run, m/s
    run: saturation
    metric: mean_speed
    op: ">"
    than: sensor_noise
    reason: the same cause as below (nu_d = 0 caps (2.25) at 0.6 m/s; (2.19) runs at its 0.8 m/s cut-off)
    condition: target_speed
  - quote: >
      This results in the input disturbance and saturation controller reaching the goal
      faster than the sensor noise controller
    run: saturation
    metric: time_to_goal
    op: "<"
    than: sensor_noise
    reason: >
      with a static goal nu_d = 0 in (2.13), so (2.25)'s desired-velocity term
      v_max σ(nu_d) vanishes and its forward speed is at most k_x + α = 0.3 + 0.3 = 0.6 m/s,
      while (2.19) is cut off at 0.8 m/s and runs there; the thesis does not state the nu_d
      its figure ran with
    condition: target_speed
sweeps:
  - setting: target_speed
    from: 0.0
    to: 0.8
    step: 0.02
    runs: [sensor_noise, saturation]
    why: >
      the virtual target's forward speed nu_d (2.13), the same for both laws; 0 is the static
      goal of the runs above
  - setting: sensor_noise
    from: 0.0
    to: 0.05
    step: 0.0025
    runs: [sensor_noise, saturation]
    why: >
      the sensor's closest-point error bound, m (the stated bound is 0.1 r = 0.05 m); 0 is
      the runs above
