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
  reproduced at nu_d = 0. The sweep gives the virtual target a constant forward speed
  (target_speed, added to nu_d) and finds from which nu_d the thesis's ordering appears.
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
    condition: true
  - quote: >
      The forward velocity plot shows that the input disturbance and saturation controller
      has a higher velocity than the sensor noise controller
    why: mean forward speed command over the run, m/s
    run: saturation
    metric: mean_speed
    op: ">"
    than: sensor_noise
    reason: the same cause (nu_d = 0 caps (2.25) at 0.6 m/s; (2.19) runs at its 0.8 m/s cut-off)
    condition: true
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
      the run has no sensor noise (the thesis's figure does not give its size) and the
      disturbance acts on the robot, not on the error the law sees; (2.19)'s sign terms
      α² sgn(·) ε_y²/λ² vanish as ε_y -> 0 once the robot heads at the goal, so ω changes
      sign only at |ω| below 0.1 rad/s outside avoidance
sweep:
  setting: target_speed
  from: 0.0
  to: 0.8
  step: 0.02
  runs: [sensor_noise, saturation]
  why: >
    the virtual target's forward speed nu_d (2.13), the same for both laws; 0 is the static
    goal of the runs above
