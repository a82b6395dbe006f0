# A held disturbance on the unicycle (issue 7): faults_unicycle.yaml's disturbance fault is
# drawn afresh each tick and averages out over a manoeuvre; here every component is held at
# +- its bound for the whole run (signs drawn once per trial), at 1 (inside the assumptions:
# a constant delta within the bound), 2, 3, 5, 10 and 30 times delta-bar = 0.03 m/s, rad/s
# (10 times is the controller's alpha = 0.3). Same
# scenario and settings as faults_unicycle.yaml: the obstacle field, the saturation law
# alone, sensor noise 0.1 r = 0.035 m, dt = 0.01 s; {} is the unfaulted baseline.
name: faults_held_unicycle
description: Obstacle field, saturation law alone, the disturbance held at its bound (6 sizes + none)
kind: unicycle_mission
master_seed: 12
trials: 420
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
      - {disturbance_hold: true}
      - {disturbance_hold: true, disturbance: 2}
      - {disturbance_hold: true, disturbance: 3}
      - {disturbance_hold: true, disturbance: 5}
      - {disturbance_hold: true, disturbance: 10}
      - {disturbance_hold: true, disturbance: 30}
