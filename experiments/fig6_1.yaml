figure: "6.1/6.2"
title: "Quad-rotor, translational model: a static goal past one sphere"
kind: quad
map: ../maps/fig6_1.yaml
notes: >
  u_max = (3, 3, 5) m/s^2, v_max = (4, 4, 6) m/s, alpha = (0.1, 0.1, 0.05) m/s^2, r = 0.2 m,
  start (0, 0, 0), goal (17, 20, 10), a sphere of radius 3 at (10, 10, 9). The margin beyond r
  is large because the switch (5.2) brakes on ||v||^2 cos(theta) / (2 ||U_max||).
defaults: {scenario: fig6_1, seed: 0}
runs:
  # (an "rrt + translational" run was dropped: over this map the plan is the straight line to
  # the goal, so it flew the same path with every number identical)
  - {label: translational}
claims:
  - {run: all, metric: status, op: "==", value: reached_goal}
  - {run: all, metric: min_clearance_minus_r, op: ">=", value: -0.001,
     why: "never inside the avoidance region"}
  - {run: translational, metric: switches, op: ">=", value: 1, why: "the sphere forces avoidance"}
  - {run: translational, metric: lyapunov_rise_max_tracking, op: "<=", value: 1.0e-9,
     why: "V (5.7) never rises between ticks in tracking mode with the same goal, m^2"}
  - {run: translational, metric: lyapunov_rise_bound_ratio_avoidance, op: "<=", value: 1.0,
     why: "every rise of V (5.7) between two avoidance ticks is within |eps| s + |eps_nu| |dv| + (s^2 + |dv|^2) / 2, s = dt |v| + |dp_n| (the expansion of (5.7) over one tick): V grows no faster than the robot's own motion and its reference's step allow (largest rise / bound)"}
thesis:
  - quote: >
      This Lyapunov derivative is monotonically decreasing and therefore shows that the system
      is stable
    why: >
      V (5.7) of the error to the goal, recorded each tick, does not rise between two ticks
      of one avoidance spell (largest tick-to-tick rise, m^2); Fig 6.1's V plot marks the
      switches with dashed lines
    run: translational
    metric: lyapunov_rise_max_avoidance
    op: "<="
    value: 1.0e-9
    reason: >
      in avoidance V is the unsafe mode's (5.7), of eps = (p_n - p, eps_nu); the proof of
      (5.10)-(5.11) takes eps_nu and U_n,max to point the same way and p_n to move with the
      robot's tangential velocity. Neither holds at every tick: once the braking has reversed
      the normal velocity the robot recedes (eps . eps_nu > 0, counted in
      lyapunov_rising_ticks_avoidance_receding), and the package holds or re-chooses p_n, so
      a tangential step lengthens p_n - p while the robot still closes in
      (lyapunov_rising_ticks_avoidance_closing, largest rise lyapunov_rise_max_avoidance_closing);
      the largest rise is the tick at which p_n is re-chosen on the sphere
      (lyapunov_rising_ticks_avoidance_rechosen), a new reference as a new waypoint is.
      Every rise stays within the one-tick bound of a guarantee above
      (lyapunov_rise_bound_ratio_avoidance <= 1); in tracking V never rises (a guarantee)
  - quote: >
      It is clear that although the robot is reaching maximum acceleration and velocity it
      always stays out of the avoidance region around the obstacle and reaches the goal
    why: the largest |u_i| / u_i,max over the run reaches 1 (Fig 6.2's acceleration plots)
    run: translational
    metric: peak_acceleration
    op: ">="
    value: 0.999
  - quote: >
      It is clear that although the robot is reaching maximum acceleration and velocity it
      always stays out of the avoidance region around the obstacle and reaches the goal
    why: the largest |v_i| / v_i,max over the run reaches 1 (Fig 6.2's velocity plots)
    run: translational
    metric: peak_velocity_ratio
    op: ">="
    value: 0.999
