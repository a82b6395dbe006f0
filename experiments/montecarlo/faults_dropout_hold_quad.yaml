# The quad-rotor's dropout faults of faults_quad.yaml with the mitigation switched on
# (dropout_hold: the missed readings are flagged and the last delivered one is re-used, stale
# by up to the dropout's length), so the two reports compare blind against held dropouts.
# Same scenario and settings as faults_quad.yaml: thesis Fig 6.3, translational model,
# flying at the goal; dropouts start with probability 0.02 per delivered reading.
name: faults_dropout_hold_quad
description: Fig 6.3, translational model, dropouts with the last reading held (4 sizes)
kind: quad_mission
master_seed: 9
trials: 160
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
      - {dropout: 2, dropout_hold: true}
      - {dropout: 5, dropout_hold: true}
      - {dropout: 10, dropout_hold: true}
      - {dropout: 30, dropout_hold: true}
