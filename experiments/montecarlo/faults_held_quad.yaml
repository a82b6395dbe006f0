# A held disturbance on the quad-rotor (issue 7): faults_quad.yaml's disturbance fault is
# drawn afresh each tick; here every component is held at +- its bound for the whole run
# (signs drawn once per trial, the disturbance kind "constant"), at 1 (inside the
# assumptions), 2, 3, 5, 10 and 30 times the preset's alpha. Same scenario as faults_quad.yaml:
# thesis Fig 6.3, translational model, thesis_sim limits, dt = 0.01 s, flying at the goal;
# {} is the unfaulted baseline (uniform draws within alpha).
name: faults_held_quad
description: Fig 6.3, translational model, the disturbance held at its bound (6 sizes + none)
kind: quad_mission
master_seed: 13
trials: 280
batch_size: 10
scenarios: [maps/fig6_3.yaml]
laws: [chapter5]
planners: [none]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  slide: false                # the thesis's avoidance: no slide, no bounds
  faults:
    choice:
      - {}
      - {disturbance_hold: true}
      - {disturbance_hold: true, disturbance: 2}
      - {disturbance_hold: true, disturbance: 3}
      - {disturbance_hold: true, disturbance: 5}
      - {disturbance_hold: true, disturbance: 10}
      - {disturbance_hold: true, disturbance: 30}
