# Fault injection on the quad-rotor (issue 7): thesis Fig 6.3 (two spheres, translational
# model, thesis_sim limits u_max (3, 3, 5) m/s^2, alpha (0.1, 0.1, 0.05) m/s^2, dt = 0.01 s),
# flying at the goal. Each trial draws one fault and size (about 40 trials each); {} is the
# unfaulted baseline. Sizes: dropout and latency in ticks (dropouts start with probability
# 0.02 per delivered reading), disturbance in multiples of alpha, accel as the fraction of
# u_max the plant delivers (the controller brakes with the full u_max), period in ticks,
# noise in multiples of 0.1 r (each sensed obstacle displaced within a ball of that radius,
# fresh each reading; the quad's assumptions have exact sensing).
name: faults_quad
description: Fig 6.3, translational model, one fault per trial (6 faults x 4 sizes + none)
kind: quad_mission
master_seed: 8
trials: 1000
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
      - {dropout: 2}
      - {dropout: 5}
      - {dropout: 10}
      - {dropout: 30}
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
      - {accel: 0.75}
      - {accel: 0.5}
      - {accel: 0.35}
      - {accel: 0.25}
      - {period: 5}
      - {period: 20}
      - {period: 50}
      - {period: 100}
