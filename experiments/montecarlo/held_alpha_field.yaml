# The disturbance held at the controller's own alpha = 0.3 (issue 17 item 2), with the guard
# told 0.3: faults_held_unicycle.yaml's "10 x" cell tells the guard the thesis's realised
# bound delta-bar = 0.03 and realises ten times it (outside every assumption); here the
# bound the guard assumes is the one realised (`disturbance_bound: 0.3`), every component
# held at +-0.3 m/s, rad/s for the whole run (signs drawn once per trial). Obstacle field,
# each law alone, sensor noise 0.1 r = 0.035 m, as faults_held_unicycle. The sensor-noise law
# realises its delta_2 as a sideways slip of 0.3 m/s, which no forward-speed guard can
# counter abeam (outside the claim: the assumptions' no-slip rule); it is run to show that.
# The Monte Carlo claim line is stated within delta-bar (held at 0.3 is "outside" there);
# the per-cell violation counts are the result.
# Run: navstack montecarlo experiments/montecarlo/held_alpha_field.yaml --workers 2
name: held_alpha_field
description: Obstacle field, each law alone, every disturbance component held at the controller's alpha 0.3 (guard told 0.3)
kind: unicycle_mission
master_seed: 12
trials: 150
batch_size: 10
scenarios: [maps/obstacle_field.yaml]
laws: [saturation, sensor_noise]
planners: [none]
params:
  follow: waypoints
  replan: false
  duration: 300             # a forward push held at -0.3 halves the speed: time to arrive, not a race
  sensor_noise: 0.035
  disturbance_bound: 0.3
  faults:
    choice:
      - {disturbance_hold: true}
