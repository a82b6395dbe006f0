# Fault injection on the unicycle (issue 7): the obstacle field of thesis Fig 3.2, the
# saturation law (2.25) alone (no planner), designed at its stated bounds (disturbance
# bound 0.03 (delta-bar), sensor noise 0.1 r = 0.035 m, dt = 0.01 s). Each trial draws one fault and
# size from the list below (about 60 trials each); {} is the unfaulted baseline. Sizes:
# dropout and latency in ticks (dropouts start with probability 0.02 per delivered
# reading), noise in multiples of 0.1 r, disturbance in multiples of delta-bar = 0.03, accel as a
# fraction of the 2 v_limit / dt the proof needs (0.01 = 3 m/s^2), period in ticks.
name: faults_unicycle
description: Obstacle field, saturation law alone, one fault per trial (6 faults x 4 sizes + none)
kind: unicycle_mission
master_seed: 7
trials: 1500
batch_size: 20
scenarios: [maps/obstacle_field.yaml]
laws: [saturation]
planners: [none]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  duration: 90
  sensor_noise: 0.035
  faults:
    choice:
      - {}
      - {dropout: 5}
      - {dropout: 10}
      - {dropout: 20}
      - {dropout: 40}
      - {latency: 5}
      - {latency: 10}
      - {latency: 20}
      - {latency: 50}
      - {noise: 2}
      - {noise: 4}
      - {noise: 8}
      - {noise: 16}
      - {disturbance: 3}
      - {disturbance: 10}
      - {disturbance: 30}
      - {disturbance: 100}
      - {accel: 0.01}
      - {accel: 0.003}
      - {accel: 0.002}
      - {accel: 0.001}
      - {period: 5}
      - {period: 20}
      - {period: 50}
      - {period: 100}
