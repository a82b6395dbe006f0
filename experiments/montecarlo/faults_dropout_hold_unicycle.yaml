# The unicycle's dropout faults of faults_unicycle.yaml with the mitigation switched on
# (dropout_hold: the missed readings are flagged and the last delivered one is re-used, stale
# by up to the dropout's length), so the two reports compare blind against held dropouts.
# Same scenario and settings as faults_unicycle.yaml: the obstacle field, the saturation law
# alone, disturbance bound 0.03 (delta-bar), sensor noise 0.1 r = 0.035 m, dt = 0.01 s.
name: faults_dropout_hold_unicycle
description: Obstacle field, saturation law alone, dropouts with the last reading held (4 sizes)
kind: unicycle_mission
master_seed: 10
trials: 240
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
      - {dropout: 5, dropout_hold: true}
      - {dropout: 10, dropout_hold: true}
      - {dropout: 20, dropout_hold: true}
      - {dropout: 40, dropout_hold: true}
